"""Uniform sampling of the solid angle of triangles seen from points (Arvo 1995).

Used for polygon light sources seen at large solid angles, where area sampling is noisy: the
direct-light estimate then varies only with the receiver's cosine.
"""

from __future__ import annotations

import numpy as np

from daylum.core import rows


def _unit(v):
    return v / np.maximum(rows.norm(v), 1e-300)[:, None]


def _dot(a, b):
    return np.einsum("ij,ij->i", a, b)


def solid_angle(x: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Solid angles (n,) of triangle tri (3, 3) seen from points x (n, 3) (Van Oosterom)."""
    a = tri[0] - x
    b = tri[1] - x
    c = tri[2] - x
    la, lb, lc = (rows.norm(v) for v in (a, b, c))
    num = np.abs(_dot(a, rows.cross(b, c)))
    den = la * lb * lc + _dot(a, b) * lc + _dot(a, c) * lb + _dot(b, c) * la
    return 2 * np.arctan2(num, den)


def sample_triangle(x: np.ndarray, tri: np.ndarray, u1, u2) -> np.ndarray:
    """Unit directions (n, 3) from x uniformly distributed over the triangle's solid angle."""
    a = _unit(tri[0] - x)
    b = _unit(tri[1] - x)
    c = _unit(tri[2] - x)

    def angle(p, q, r):
        tq = _unit(q - _dot(p, q)[:, None] * p)
        tr = _unit(r - _dot(p, r)[:, None] * p)
        return np.arccos(np.clip(_dot(tq, tr), -1, 1))

    alpha = angle(a, b, c)
    beta = angle(b, c, a)
    gamma = angle(c, a, b)
    area = alpha + beta + gamma - np.pi
    ah = u1 * area
    s = np.sin(ah - alpha)
    t = np.cos(ah - alpha)
    u = t - np.cos(alpha)
    cos_c = np.clip(_dot(a, b), -1, 1)
    v = s + np.sin(alpha) * cos_c
    with np.errstate(divide="ignore", invalid="ignore"):
        q = ((v * t - u * s) * np.cos(alpha) - v) / ((v * s + u * t) * np.sin(alpha))
    q = np.clip(np.nan_to_num(q, nan=1.0), -1, 1)
    ch = q[:, None] * a + np.sqrt(1 - q * q)[:, None] * _unit(c - _dot(c, a)[:, None] * a)
    z = 1 - u2 * (1 - _dot(ch, b))
    z = np.clip(z, -1, 1)
    d = z[:, None] * b + np.sqrt(1 - z * z)[:, None] * _unit(ch - _dot(ch, b)[:, None] * b)
    return _unit(d)
