"""Patch-importance sampling of a Klems BSDF: light directions drawn by the matrix column.

A Klems BSDF is constant over each (light patch, view patch) pair, so for the view patch j
(on either side) the light directions are drawn in two steps: a light patch i (of the 2 x N
patches of both hemispheres) with probability W[j, i] / sum_i W[j, i], W = f(i, j) * omega_i
(omega the patch's projected solid angle), then a direction within it uniformly in projected
solid angle (sin^2 theta uniform between the ring's bounds, azimuth uniform in the patch).
The density per solid angle is W[j, i] / sum W / omega_i * |cos|. View patches are keyed by
the view's own azimuth: every Klems ring has an even number of patches, so the reversed
azimuth the lookup uses maps whole patches onto whole patches. The table is built once per
material from ``KlemsMaterial.value`` at patch centres (so it follows the same block and
reciprocity rules); materials whose blocks use different angle bases are not tabulated.
"""

from __future__ import annotations

import numpy as np


class PatchTable:
    """Sampling table of one Klems material: rows (side of view, view patch)."""

    def __init__(self, fm):
        bases = {id(b): b for _, rb, cb in fm.data.blocks.values() for b in (rb, cb)}
        first = next(iter(bases.values()))
        self.ok = all(np.array_equal(b.nphi, first.nphi) and np.array_equal(b.hi, first.hi)
                      for b in bases.values())
        if not self.ok:
            return
        b = self.basis = first
        n = b.n
        ring = np.repeat(np.arange(len(b.nphi)), b.nphi)
        k = np.arange(n) - b.start[ring]
        lo, hi = np.radians(b.lo[ring]), np.radians(b.hi[ring])
        t = np.where(b.lo[ring] == 0, 0.0, 0.5 * (lo + hi))
        ph = 2 * np.pi * k / b.nphi[ring]
        c = np.column_stack([np.sin(t) * np.cos(ph), np.sin(t) * np.sin(ph), np.cos(t)])
        self.s2lo, self.s2hi = np.sin(lo) ** 2, np.sin(hi) ** 2
        self.phi0 = 2 * np.pi * (k - 0.5) / b.nphi[ring]
        self.dphi = 2 * np.pi / b.nphi[ring]
        light = np.concatenate([c, c * [1, 1, -1]])               # (2n, 3): front, back
        psa = np.concatenate([b.psa, b.psa])
        W = np.zeros((2, n, 2 * n))
        for s, sign in enumerate((1.0, -1.0)):
            view = c * [1, 1, sign]
            wl = np.repeat(light[None], n, axis=0).reshape(-1, 3)
            vl = np.repeat(view, 2 * n, axis=0)
            W[s] = fm.value(wl, vl).reshape(n, 2 * n) * psa
        self.psa = psa
        self.tot = W.sum(axis=2)
        with np.errstate(invalid="ignore", divide="ignore"):
            self.p = np.where(self.tot[..., None] > 0, W / self.tot[..., None], 0.0)
        self.cdf = np.cumsum(self.p, axis=2)

    def rows(self, vl):
        """Row (side, patch) per local view direction vl (k, 3): a pair of (k,) int arrays."""
        return (vl[:, 2] <= 0).astype(np.int64), self.basis.index(vl, 1.0)

    def usable(self, rows) -> np.ndarray:
        return self.tot[rows] > 0

    def density(self, rows, wl) -> np.ndarray:
        """Density per projected solid angle (k,) of local light directions wl (k, 3)."""
        i = self.basis.index(wl, 1.0) + np.where(wl[:, 2] > 0, 0, self.basis.n)
        return self.p[rows[0], rows[1], i] / self.psa[i]

    def sample(self, rows, u, u1, u2) -> np.ndarray:
        """Local light directions (k, 3) drawn for rows with uniforms u, u1, u2 (k,)."""
        cdf = self.cdf[rows[0], rows[1]]
        i = np.minimum((cdf < u[:, None]).sum(axis=1), 2 * self.basis.n - 1)
        back = i >= self.basis.n
        p = np.where(back, i - self.basis.n, i)
        s2 = self.s2lo[p] + u1 * (self.s2hi[p] - self.s2lo[p])
        ph = self.phi0[p] + u2 * self.dphi[p]
        st = np.sqrt(s2)
        ct = np.sqrt(np.maximum(0.0, 1.0 - s2))
        return np.column_stack([st * np.cos(ph), st * np.sin(ph), np.where(back, -ct, ct)])
