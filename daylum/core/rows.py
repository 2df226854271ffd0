"""Row-wise reductions of (n, 3) arrays, written out per column.

numpy's reductions along a short last axis (``np.max(v, axis=1)``, ``np.linalg.norm(v,
axis=1)``, ``np.any(b, axis=1)``) pay a per-row cost that makes them 4-60x slower than three
column operations on the hot paths of the tracer. These functions give the same bits: the
sums are taken in the same order ((x + y) + z) and max/min/any are exact.
"""

from __future__ import annotations

import numpy as np


def norm(v: np.ndarray) -> np.ndarray:
    """Euclidean length (n,) of the rows of v (n, 3): ``np.linalg.norm(v, axis=1)``."""
    x, y, z = v[:, 0], v[:, 1], v[:, 2]
    return np.sqrt(x * x + y * y + z * z)


def max3(v: np.ndarray) -> np.ndarray:
    """Largest entry (n,) of each row of v (n, 3): ``np.max(v, axis=1)``."""
    return np.maximum(np.maximum(v[:, 0], v[:, 1]), v[:, 2])


def min3(v: np.ndarray) -> np.ndarray:
    """Smallest entry (n,) of each row of v (n, 3): ``np.min(v, axis=1)``."""
    return np.minimum(np.minimum(v[:, 0], v[:, 1]), v[:, 2])


def any_pos(v: np.ndarray) -> np.ndarray:
    """Rows (n,) of v (n, 3) with an entry above 0: ``np.any(v > 0, axis=1)``."""
    return (v[:, 0] > 0) | (v[:, 1] > 0) | (v[:, 2] > 0)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross products (..., 3) of float64 3-vectors a, b (broadcast): ``np.cross(a, b)``, with
    its operations in its order, without its axis handling."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a0.shape, b0.shape) + (3,))
    c0, c1, c2 = out[..., 0], out[..., 1], out[..., 2]
    np.multiply(a1, b2, out=c0)
    c0 -= a2 * b1
    np.multiply(a2, b0, out=c1)
    c1 -= a0 * b2
    np.multiply(a0, b1, out=c2)
    c2 -= a1 * b0
    return out
