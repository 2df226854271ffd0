"""Synthetic rooms and grids shared by the viz and report tests (no tracer needed)."""

from __future__ import annotations

import numpy as np

from daylum.results.gridvalues import GridValues
from daylum.viz.scene_mesh import SceneMesh


def room_mesh(L: float = 6.0, W: float = 4.0, H: float = 3.0) -> SceneMesh:
    """A box room 0..L x 0..W x 0..H, a window 1..5 m x 0.9..2.4 m in the wall y = 0, a desk."""
    quads, kinds = [], []

    def q(a, b, c, d, k):
        quads.append((a, b, c, d))
        kinds.append(k)

    q((0, 0, 0), (L, 0, 0), (L, W, 0), (0, W, 0), "opaque")
    q((0, 0, H), (0, W, H), (L, W, H), (L, 0, H), "opaque")
    q((0, W, 0), (L, W, 0), (L, W, H), (0, W, H), "opaque")
    q((0, 0, 0), (0, W, 0), (0, W, H), (0, 0, H), "opaque")
    q((L, 0, 0), (L, 0, H), (L, W, H), (L, W, 0), "opaque")
    q((0, 0, 0), (L, 0, 0), (L, 0, 0.9), (0, 0, 0.9), "opaque")
    q((0, 0, 2.4), (L, 0, 2.4), (L, 0, H), (0, 0, H), "opaque")
    q((0, 0, 0.9), (1, 0, 0.9), (1, 0, 2.4), (0, 0, 2.4), "opaque")
    q((5, 0, 0.9), (L, 0, 0.9), (L, 0, 2.4), (5, 0, 2.4), "opaque")
    q((1, 0, 0.9), (5, 0, 0.9), (5, 0, 2.4), (1, 0, 2.4), "window")
    q((2, 2, 0), (3.5, 2, 0), (3.5, 2, 0.72), (2, 2, 0.72), "opaque")
    q((2, 2, 0.72), (3.5, 2, 0.72), (3.5, 3, 0.72), (2, 3, 0.72), "opaque")
    v = np.array([p for qq in quads for p in qq], float)
    faces, kind = [], []
    for i, k in enumerate(kinds):
        b = 4 * i
        faces += [(b, b + 1, b + 2), (b, b + 2, b + 3)]
        kind += [k, k]
    return SceneMesh(v, np.array(faces), np.array(kind), "test")


def room_points(L: float = 6.0, W: float = 4.0, h: float = 0.5, z: float = 0.8) -> np.ndarray:
    """(n, 6) sensors at the centres of h x h cells over the floor plan, facing up."""
    xs, ys = np.arange(h / 2, L, h), np.arange(h / 2, W, h)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    n = X.size
    return np.c_[X.ravel(), Y.ravel(), np.full(n, z), np.zeros(n), np.zeros(n), np.ones(n)]


def side_window_lux(points: np.ndarray, L: float = 6.0) -> np.ndarray:
    """A side-lit room's illuminance falling off from the window wall y = 0, lux."""
    x, y = points[:, 0], points[:, 1]
    return 2500 * np.exp(-y / 1.1) * (0.6 + 0.4 * np.sin(np.pi * x / L)) + 60


def room_grid(rel_err: float = 0.02) -> GridValues:
    """The side-lit room's values with a relative standard error on each sensor."""
    pts = room_points()
    lux = side_window_lux(pts)
    return GridValues(lux, rel_err * lux, pts, "illuminance", {}, "synthetic")


def write_tsv(path, grid: GridValues, meta: dict[str, str] | None = None) -> None:
    """Write a grid as 'daylum grid --format tsv' does (metadata lines, header, rows)."""
    lines = [f"# {k}: {v}" for k, v in (meta or {}).items()]
    lines.append("\t".join("x y z dx dy dz lux lux_stderr R G B".split()))
    for p, v, s in zip(grid.points, grid.values, grid.stderr):
        rgb = v / 179.0
        lines.append("\t".join(f"{x:.6g}" for x in (*p, v, s, rgb, rgb, rgb)))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
