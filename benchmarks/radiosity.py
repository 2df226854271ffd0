#!/usr/bin/env python3
"""An independent radiosity solution of a closed box room lit by a rectangular ceiling panel.

Used as the reference of the interreflection validation case (scenes/validation/
17_radiosity_room, built by benchmarks/validation_cases/case17_radiosity_room.py). Nothing
here is shared with the tracer: the room's six faces are cut into square patches of uniform
radiosity; the form factor from patch i to patch j is the Gauss-Legendre average over patch i
of the exact point-to-rectangle factor (Lambert's contour integral, polygon_factor of
tests/support/closed_forms.py); (I - rho F) B = B_emit is solved directly.
A sensor's irradiance is then E = sum_j L_j * (exact clipped point-to-patch factor), with
L_j = B_j / pi; the panel's own part is exact. ``python benchmarks/radiosity.py`` prints the
sensors at two patch sizes, so the discretisation error of the reference can be seen.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # repository root
from tests.support.closed_forms import polygon_factor  # noqa: E402


def box_patches(lo, hi, size, panel):
    """Patches (origin (m,3), eu (m,3), ev (m,3), inward normal (m,3), face (m,), in_panel (m,)).

    panel: ((x0, y0), (x1, y1)) of the emitting rectangle in the ceiling plane; the grid of
    ``size`` must have lines on its edges.
    """
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    faces = [  # origin, u edge, v edge, inward normal
        ((x0, y0, z0), (x1 - x0, 0, 0), (0, y1 - y0, 0), (0, 0, 1)),     # floor
        ((x0, y0, z1), (x1 - x0, 0, 0), (0, y1 - y0, 0), (0, 0, -1)),    # ceiling
        ((x0, y0, z0), (0, y1 - y0, 0), (0, 0, z1 - z0), (1, 0, 0)),     # wall x0
        ((x1, y0, z0), (0, y1 - y0, 0), (0, 0, z1 - z0), (-1, 0, 0)),    # wall x1
        ((x0, y0, z0), (x1 - x0, 0, 0), (0, 0, z1 - z0), (0, 1, 0)),     # wall y0
        ((x0, y1, z0), (x1 - x0, 0, 0), (0, 0, z1 - z0), (0, -1, 0)),    # wall y1
    ]
    O, U, V, N, F = [], [], [], [], []
    for k, (o, u, v, n) in enumerate(faces):
        o, u, v = np.array(o, float), np.array(u, float), np.array(v, float)
        nu = max(1, round(np.linalg.norm(u) / size))
        nv = max(1, round(np.linalg.norm(v) / size))
        du, dv = u / nu, v / nv
        for a in range(nu):
            for b in range(nv):
                O.append(o + a * du + b * dv)
                U.append(du)
                V.append(dv)
                N.append(n)
                F.append(k)
    O, U, V, N, F = map(np.array, (O, U, V, N, F))
    c = O + 0.5 * (U + V)
    (px0, py0), (px1, py1) = panel
    in_panel = (F == 1) & (c[:, 0] > px0) & (c[:, 0] < px1) & (c[:, 1] > py0) & (c[:, 1] < py1)
    return O, U, V, N, F, in_panel


def _factor_points_to_rects(X, nX, O, U, V):
    """Exact point-to-rectangle factors (pi F, i.e. E/L) (k, m) for points X (k,3) with normals
    nX (k,3) and rectangles fully in front of them."""
    verts = np.stack([O, O + U, O + U + V, O + V], axis=1)  # (m, 4, 3)
    R = verts[None, :, :, :] - X[:, None, None, :]          # (k, m, 4, 3)
    Rn = np.roll(R, -1, axis=2)
    c = np.cross(R, Rn)
    cn = np.linalg.norm(c, axis=3)
    g = np.arctan2(cn, np.einsum("kmei,kmei->kme", R, Rn))
    dot = np.einsum("kmei,ki->kme", c, nX)
    s = np.where(cn > 1e-300, g * dot / np.maximum(cn, 1e-300), 0.0).sum(axis=2)
    return np.abs(0.5 * s)


def form_factors(O, U, V, N, F, order=4):
    """F[i, j]: form factor from patch i to patch j (Gauss-Legendre over patch i)."""
    t, w = np.polynomial.legendre.leggauss(order)
    t, w = 0.5 * (t + 1), 0.5 * w
    m = len(O)
    FF = np.zeros((m, m))
    for i in range(m):
        X = (O[i] + t[:, None, None] * U[i] + t[None, :, None] * V[i]).reshape(-1, 3)
        wts = (w[:, None] * w[None, :]).reshape(-1)
        other = F != F[i]
        f = _factor_points_to_rects(X, np.repeat(N[i][None], len(X), 0), O[other], U[other],
                                    V[other])
        FF[i, other] = (wts @ f) / np.pi
    return FF


def solve(lo, hi, size, panel, L, rho_of_face, order=4):
    """Patch radiosities B (m,) W/m^2 and the patch arrays."""
    O, U, V, N, F, inp = box_patches(lo, hi, size, panel)
    FF = form_factors(O, U, V, N, F, order)
    rho = np.array([rho_of_face[k] for k in F], float)
    rho[inp] = 0.0
    Be = np.where(inp, np.pi * L, 0.0)
    B = np.linalg.solve(np.eye(len(O)) - rho[:, None] * FF, Be)
    return B, (O, U, V, N, F, inp), FF


def sensor_irradiance(p, n, B, patches):
    """E (W/m^2) at point p, normal n: sum over patches of L_j times the clipped exact factor."""
    O, U, V, _, _, _ = patches
    E = 0.0
    for j in range(len(O)):
        if B[j] == 0:
            continue
        verts = [O[j], O[j] + U[j], O[j] + U[j] + V[j], O[j] + V[j]]
        if max(abs((np.asarray(v) - p) @ n) for v in verts) < 1e-12:
            continue  # a patch in the sensor's own plane sends it nothing (grazing)
        E += B[j] / np.pi * polygon_factor(p, n, verts)
    return E


ROOM = dict(lo=(0.0, 0.0, 0.0), hi=(4.0, 3.0, 2.5), panel=((1.5, 1.0), (2.5, 2.0)), L=100.0,
            rho={0: 0.2, 1: 0.7, 2: 0.5, 3: 0.5, 4: 0.5, 5: 0.5})


def main():
    pts = [((1.0, 1.0, 0.8), (0, 0, 1)), ((3.5, 2.5, 0.8), (0, 0, 1)),
           ((2.0, 1.5, 1.2), (1, 0, 0)), ((2.0, 1.5, 0.8), (0, 0, -1))]
    for size in (0.5, 0.25):
        B, patches, FF = solve(ROOM["lo"], ROOM["hi"], size, ROOM["panel"], ROOM["L"], ROOM["rho"])
        rows = FF.sum(axis=1)
        vals = [sensor_irradiance(p, n, B, patches) for p, n in pts]
        print(f"patch {size} m: {len(B)} patches, row sums {rows.min():.4f}..{rows.max():.4f}, "
              "E = " + " ".join(f"{v:.4f}" for v in vals))


if __name__ == "__main__":
    main()
