"""Antimatter: volumes that cut the listed objects away (holes in walls, openings).

A ray entering an antimatter volume (front side of its surface) passes on and ignores the
surfaces of the objects the antimatter subtracts until it leaves the volume. Where it leaves,
it is still inside a subtracted object if the next surface ahead is one of those objects seen
from its back; then it sees the antimatter surface with the first listed modifier (the cut
face), else it passes on. As in Radiance, antimatter volumes should be disjoint, and sensors
and views must lie outside them.
"""

from __future__ import annotations

import numpy as np

from daylum.core.sampling import dot
from daylum.geometry.hits import offset_origins
from daylum.materials import kinds


def subtract_matrix(mats) -> np.ndarray | None:
    """(m, m) bool: row a, column b true when antimatter a subtracts material b (None: none)."""
    if not mats.anti_sets:
        return None
    n = len(mats.kind)
    sub = np.zeros((n, n), bool)
    for a, targets in mats.anti_sets.items():
        for t in targets:
            if t is not None:
                sub[a, t] = True
    return sub


def resolve(geom, mats, sub, m, D, H, anti):
    """Apply antimatter at hits H (materials m) of rays with directions D.

    anti (n,) id of the antimatter volume each ray is in (-1: none). Returns (m_new,
    passes (n,) bool: continue straight on, anti_new).
    """
    front = dot(D, H.N) < 0
    k = mats.kind[m]
    is_anti = k == kinds.ANTIMATTER
    inside = anti >= 0
    subtracted = inside & ~is_anti & sub[np.maximum(anti, 0), m]
    enter = is_anti & front & ~inside
    leave = np.flatnonzero(is_anti & ~front & (anti == m))
    m_new = m.copy()
    cut = np.zeros(len(m), bool)
    if len(leave):
        # look ahead: inside a subtracted object if its back is the next thing met
        o = offset_origins(H.P[leave], H.N[leave], H.eps[leave], D[leave])
        h2 = geom.intersect(o, D[leave])
        m2 = mats.surf_mat[h2.surf]
        inside_obj = h2.hit & sub[m[leave], m2] & (dot(D[leave], h2.N) > 0)
        cut[leave] = inside_obj
        if np.any(inside_obj):
            ln = leave[inside_obj]
            m_new[ln] = [mats.anti_first.get(int(x), 0) for x in m[ln]]
    passes = (is_anti & ~cut) | subtracted
    anti_new = np.where(enter, m, anti)
    # a ray that sees the cut face is scattered back into the volume: it stays inside
    anti_new[leave[~cut[leave]]] = -1
    return m_new, passes, anti_new
