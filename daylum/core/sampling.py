"""Direction sampling helpers on (n, 3) arrays: frames, cosine hemisphere, cones."""

from __future__ import annotations

import numpy as np

from daylum.core import rows


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product of (n, 3) arrays -> (n,)."""
    return np.einsum("ij,ij->i", a, b)


def normalize(v: np.ndarray) -> np.ndarray:
    """Rows of v scaled to unit length (zero rows stay zero)."""
    n = rows.norm(v)[:, None]
    return v / np.where(n > 0, n, 1.0)


def frame(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents (n, 3) completing the unit normals n (n, 3) to a right-handed frame."""
    sign = np.where(n[:, 2] >= 0, 1.0, -1.0)
    a = -1.0 / (sign + n[:, 2])
    b = n[:, 0] * n[:, 1] * a
    t = np.column_stack([1.0 + sign * n[:, 0] ** 2 * a, sign * b, -sign * n[:, 0]])
    s = np.column_stack([b, sign + n[:, 1] ** 2 * a, -n[:, 1]])
    return t, s


def to_world(local: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Directions given in the frame (t, s, n) of normals n -> world (n, 3)."""
    t, s = frame(n)
    return local[:, :1] * t + local[:, 1:2] * s + local[:, 2:3] * n


def cosine_hemisphere(n: np.ndarray, u1: np.ndarray, u2: np.ndarray):
    """Cosine-weighted directions around unit normals n; returns (dirs (n, 3), cos (n,))."""
    r = np.sqrt(u1)
    phi = 2.0 * np.pi * u2
    z = np.sqrt(np.maximum(0.0, 1.0 - u1))
    local = np.column_stack([r * np.cos(phi), r * np.sin(phi), z])
    return to_world(local, n), z


def uniform_cone(axis: np.ndarray, cos_max: np.ndarray, u1: np.ndarray,
                 u2: np.ndarray) -> np.ndarray:
    """Directions uniform in solid angle within a cone of half-angle acos(cos_max) around axis."""
    cos_t = 1.0 - u1 * (1.0 - cos_max)
    sin_t = np.sqrt(np.maximum(0.0, 1.0 - cos_t * cos_t))
    phi = 2.0 * np.pi * u2
    local = np.column_stack([sin_t * np.cos(phi), sin_t * np.sin(phi), cos_t])
    return to_world(local, axis)


def reflect(d: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Mirror reflection of directions d about normals n."""
    return d - 2.0 * dot(d, n)[:, None] * n


def mis(pa: np.ndarray, pb: np.ndarray) -> np.ndarray:
    """Power-heuristic weight of strategy a against b (pdfs per steradian), 0 where both are 0."""
    a2 = pa * pa
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        w = a2 / (a2 + pb * pb)
    return np.where(np.isfinite(w), w, np.where(np.isinf(pa), 1.0, 0.0))


def pick_rescaled(c: np.ndarray, u: np.ndarray):
    """Choose column k (m,) of the cumulative probabilities c (m, K) with uniforms u (m,),
    and rescale u within k's share to a fresh uniform (m,) (so well-spread u stay well
    spread in both)."""
    k = np.minimum((u[:, None] >= c).sum(axis=1), c.shape[1] - 1)
    lo = np.where(k > 0, np.take_along_axis(c, np.maximum(k - 1, 0)[:, None], 1)[:, 0], 0.0)
    hi = np.take_along_axis(c, k[:, None], 1)[:, 0]
    return k, np.clip((u - lo) / np.maximum(hi - lo, 1e-300), 0.0, 1.0 - 1e-12)
