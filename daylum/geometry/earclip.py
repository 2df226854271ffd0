"""Ear clipping of 2-D polygons (counter-clockwise, weakly simple: seams allowed).

``ear_clip`` tests every vertex with numpy at every clip (fast for the usual few vertices);
``ear_clip_linked`` keeps the outline as a linked ring and the reflex vertices in a grid, for
outlines of more than ``LINKED`` vertices. Both return the flat list of triangle vertex indices
and whether a fallback clip (a self-intersecting outline) was needed.
"""

from __future__ import annotations

import numpy as np


def _cross2(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


def ear_clip(p: np.ndarray, size: float) -> tuple[list[int], bool]:
    """Ear clipping of a counter-clockwise weakly simple 2-D polygon (n, 2).

    Returns the flat list of triangle vertex indices and whether a fallback clip was needed.
    """
    tol_len = 1e-9 * size
    tol_area = 1e-12 * size * size
    # drop consecutive duplicates (and a closing vertex equal to the first)
    ring = [0]
    for i in range(1, len(p)):
        if np.max(np.abs(p[i] - p[ring[-1]])) > tol_len:
            ring.append(i)
    while len(ring) > 1 and np.max(np.abs(p[ring[-1]] - p[ring[0]])) <= tol_len:
        ring.pop()
    out: list[int] = []
    stuck = False
    while len(ring) > 3:
        m = len(ring)
        pts = p[ring]
        prv = np.roll(pts, 1, axis=0)
        nxt = np.roll(pts, -1, axis=0)
        cr = (pts[:, 0] - prv[:, 0]) * (nxt[:, 1] - pts[:, 1]) - (pts[:, 1] - prv[:, 1]) * (
            nxt[:, 0] - pts[:, 0]
        )
        flat = np.flatnonzero(np.abs(cr) <= tol_area)
        if len(flat):
            # collinear vertex or a spike: remove it, it adds no area
            del ring[int(flat[0])]
            continue
        clipped = False
        # strict test first; then vertices within a small distance of an ear's sides stop
        # counting (nearly coincident seams that cross by a hair)
        for slack in (0.0, 1e-5 * size, 1e-3 * size):
            for a in np.flatnonzero(cr > 0):
                a = int(a)
                ia, ib, ic = (a - 1) % m, a, (a + 1) % m
                if _ear_is_empty(pts, cr <= 0, ia, ib, ic, tol_len, slack):
                    out += [ring[ia], ring[ib], ring[ic]]
                    del ring[ib]
                    clipped = True
                    break
            if clipped:
                stuck = stuck or slack > 1e-4 * size
                break
        if not clipped:
            # no valid ear (self-intersecting outline): clip the most convex corner anyway
            stuck = True
            a = int(np.argmax(cr))
            if cr[a] > 0:
                out += [ring[(a - 1) % m], ring[a], ring[(a + 1) % m]]
            del ring[a]
    if len(ring) == 3 and _cross2(p[ring[0]], p[ring[1]], p[ring[2]]) > tol_area:
        out += ring
    return out, stuck


# Polygons with more vertices than this are clipped by ear_clip_linked: a linked ring and a
# grid of reflex vertices, so a 20,000-vertex outline takes about linear time (the array
# clipper above re-tests every vertex at every clip: cubic).
LINKED = 256


class _LinkedRing:
    """The outline of a large 2-D polygon as a doubly linked ring, with its reflex vertices
    binned in a grid of about sqrt(n) x sqrt(n) cells over its bounding box."""

    def __init__(self, p: np.ndarray, size: float):
        self.tol_len = tol_len = 1e-9 * size
        self.tol_area = 1e-12 * size * size
        self.xs, self.ys = xs, ys = p[:, 0].tolist(), p[:, 1].tolist()
        # drop consecutive duplicates (and a closing vertex equal to the first)
        ring = [0]
        for i in range(1, len(p)):
            j = ring[-1]
            if max(abs(xs[i] - xs[j]), abs(ys[i] - ys[j])) > tol_len:
                ring.append(i)
        while len(ring) > 1 and max(abs(xs[ring[-1]] - xs[ring[0]]),
                                    abs(ys[ring[-1]] - ys[ring[0]])) <= tol_len:
            ring.pop()
        self.ring = ring
        self.m = m = len(ring)
        if m < 3:
            return
        self.nxt = nxt = {ring[k]: ring[(k + 1) % m] for k in range(m)}
        self.prv = prv = {ring[k]: ring[k - 1] for k in range(m)}
        self.x0, self.y0 = x0, y0 = min(xs[i] for i in ring), min(ys[i] for i in ring)
        cells = max(1, int(m ** 0.5))
        self.cw = max(max(xs[i] for i in ring) - x0, max(ys[i] for i in ring) - y0,
                      tol_len) / cells
        self.grid: dict = {}
        self.reflex: set = set()
        for i in ring:
            if self.cross(prv[i], i, nxt[i]) <= 0:
                self.reflex.add(i)
                self.grid.setdefault(self.cell(i), set()).add(i)

    def cross(self, a, b, c):
        xs, ys = self.xs, self.ys
        return (xs[b] - xs[a]) * (ys[c] - ys[b]) - (ys[b] - ys[a]) * (xs[c] - xs[b])

    def corner(self, i):
        """The turn at vertex i (> 0: convex)."""
        return self.cross(self.prv[i], i, self.nxt[i])

    def cell(self, i):
        return int((self.xs[i] - self.x0) / self.cw), int((self.ys[i] - self.y0) / self.cw)

    def unreflex(self, i):
        if i in self.reflex and self.corner(i) > 0:
            self.reflex.discard(i)
            self.grid[self.cell(i)].discard(i)

    def empty(self, a, b, c) -> bool:
        """True when no reflex vertex (other than ones coinciding with a corner) lies in the
        ear a, b, c."""
        xs, ys, x0, y0, cw, grid = self.xs, self.ys, self.x0, self.y0, self.cw, self.grid
        tol_len = self.tol_len
        ax, ay, bx, by, cx, cy = xs[a], ys[a], xs[b], ys[b], xs[c], ys[c]
        lo_x, hi_x = int((min(ax, bx, cx) - x0) / cw), int((max(ax, bx, cx) - x0) / cw)
        lo_y, hi_y = int((min(ay, by, cy) - y0) / cw), int((max(ay, by, cy) - y0) / cw)
        eps = self.tol_area
        for gx in range(lo_x, hi_x + 1):
            for gy in range(lo_y, hi_y + 1):
                for q in grid.get((gx, gy), ()):
                    if q in (a, b, c):
                        continue
                    qx, qy = xs[q], ys[q]
                    if ((bx - ax) * (qy - ay) - (by - ay) * (qx - ax) < -eps
                            or (cx - bx) * (qy - by) - (cy - by) * (qx - bx) < -eps
                            or (ax - cx) * (qy - cy) - (ay - cy) * (qx - cx) < -eps):
                        continue
                    if (max(abs(qx - ax), abs(qy - ay)) <= tol_len
                            or max(abs(qx - bx), abs(qy - by)) <= tol_len
                            or max(abs(qx - cx), abs(qy - cy)) <= tol_len):
                        continue  # coincides with a corner (a seam)
                    return False
        return True

    def remove(self, b):
        """Unlink vertex b; returns its neighbours (a, c)."""
        prv, nxt = self.prv, self.nxt
        a, c = prv[b], nxt[b]
        nxt[a], prv[c] = c, a
        if b in self.reflex:
            self.reflex.discard(b)
            self.grid[self.cell(b)].discard(b)
        self.unreflex(a)
        self.unreflex(c)
        return a, c


def ear_clip_linked(p: np.ndarray, size: float) -> tuple[list[int], bool]:
    """Ear clipping as :func:`ear_clip` for large polygons, in near-linear time.

    Only reflex vertices can lie inside an ear of a simple polygon, so an ear is tested
    against the reflex vertices in the grid cells its bounding box covers.
    """
    r = _LinkedRing(p, size)
    if r.m < 3:
        return [], False
    prv, nxt, cross, tol_area = r.prv, r.nxt, r.cross, r.tol_area
    out: list[int] = []
    stuck = False
    count = r.m
    cur = r.ring[0]
    since = 0  # vertices visited since the last clip
    while count > 3:
        a, c = prv[cur], nxt[cur]
        cr = cross(a, cur, c)
        if abs(cr) <= tol_area:
            r.remove(cur)  # collinear vertex or spike: no area
            count -= 1
            cur, since = a, 0
            continue
        if cr > 0 and r.empty(a, cur, c):
            out += [a, cur, c]
            r.remove(cur)
            count -= 1
            cur, since = c, 0
            continue
        cur = c
        since += 1
        if since > count:  # a whole turn without an ear: self-intersecting outline
            stuck = True
            best = max(_ring_of(nxt, cur, count), key=r.corner)
            if r.corner(best) > 0:
                out += [prv[best], best, nxt[best]]
            cur = r.remove(best)[1]
            count -= 1
            since = 0
    a = cur
    b, c = nxt[a], nxt[nxt[a]]
    if cross(a, b, c) > tol_area:
        out += [a, b, c]
    return out, stuck


def _ring_of(nxt: dict, start: int, count: int) -> list[int]:
    out, i = [], start
    for _ in range(count):
        out.append(i)
        i = nxt[i]
    return out


def _ear_is_empty(
    pts: np.ndarray, reflex: np.ndarray, ia: int, ib: int, ic: int, tol: float, slack=0.0
) -> bool:
    """True when no vertex (other than ones coinciding with the corners) blocks the ear.

    A vertex blocks when it lies strictly inside, or on the boundary while reflex (a reflex
    vertex touching the ear has its notch inside the ear). With ``slack`` > 0 only vertices
    deeper inside than slack block.
    """
    a, b, c = pts[ia], pts[ib], pts[ic]
    q = pts
    coincide = (
        (np.max(np.abs(q - a), axis=1) <= tol)
        | (np.max(np.abs(q - b), axis=1) <= tol)
        | (np.max(np.abs(q - c), axis=1) <= tol)
    )

    def side(o, e):
        return (e[0] - o[0]) * (q[:, 1] - o[1]) - (e[1] - o[1]) * (q[:, 0] - o[0])

    s1 = side(a, b)
    s2 = side(b, c)
    s3 = side(c, a)
    scale = max(float(np.max(np.abs(pts))), tol)
    eps = 1e-12 * scale * scale
    if slack > 0:
        # side values are edge length x distance: compare distances with the slack
        l1, l2, l3 = np.linalg.norm(b - a), np.linalg.norm(c - b), np.linalg.norm(a - c)
        inside = (s1 > slack * l1) & (s2 > slack * l2) & (s3 > slack * l3)
        far = (np.max(np.abs(q - a), axis=1) > slack) & (np.max(np.abs(q - b), axis=1) > slack)
        far &= np.max(np.abs(q - c), axis=1) > slack
        return not bool(np.any(inside & far))
    inside = (s1 > eps) & (s2 > eps) & (s3 > eps)
    touching = (s1 >= -eps) & (s2 >= -eps) & (s3 >= -eps) & reflex
    return not bool(np.any((inside | touching) & ~coincide))


