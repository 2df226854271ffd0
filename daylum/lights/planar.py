"""Planar surfaces that make virtual sources (mirrors, prisms): a point of their plane and
the path-state keys of their sides."""

from __future__ import annotations

import numpy as np


def side_key(surf: int, k: int, nsurf: int, side: float) -> int:
    """Path-state tag (``vm``) of redirection k of prism surface ``surf`` for points on the
    given side (+1: the side its normal points to) of its plane.

    The prism shader (``daylum.materials.prism``) tags a path with the key of the side its
    last diffuse point lies on; a virtual source usable on that side has that key."""
    return int(surf + k * nsurf + (2 * nsurf if side > 0 else 0))


def centre(gs) -> np.ndarray:
    """A point of the surface's plane: area-weighted centroid (polygon) or centre (ring)."""
    if gs.kind == "ring":
        return np.asarray(gs.centre, float)
    tri = np.asarray(gs.triangles, float)
    a = np.asarray(gs.tri_areas, float)
    c = tri.mean(axis=1)
    return (c * a[:, None]).sum(axis=0) / a.sum() if a.sum() > 0 else c[0]
