"""Broad phase for bounded primitives (quadrics, placed instances): candidate (ray, box) pairs.

A few boxes are slab-tested against every ray at once. Many boxes go into an Embree scene of
box faces (12 triangles each, enlarged a little so float32 cannot lose them); each ray is cast
repeatedly, recording every box whose face it meets and moving on just past that face, until it
runs past ``stop`` (the nearest hit found so far, or tmax) or leaves the scene. The boxes
around each ray's start point come from a uniform grid of the boxes. A hit inside a box lies
beyond the box's first face along the ray unless the ray starts inside the box, so no box that
could hold a nearer hit is missed.
"""

from __future__ import annotations

import numpy as np

from daylum.geometry.triangles import FLOOR, K32, U32

#: up to this many boxes the dense slab test is cheaper than casting against box faces
DENSE_LIMIT = 3
#: passes of the repeated cast before the remaining lanes fall back to the dense test
MAX_PASSES = 128
#: rays x boxes per chunk of the dense test
CHUNK = 1 << 20

# the 12 triangles of a box from its 8 corners (bit 0: x, bit 1: y, bit 2: z)
_FACES = np.array(
    [
        [0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
        [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5],
    ]
)  # fmt: skip


class BoxSet:
    """Axis-aligned boxes lo, hi (k, 3) float64 with a pair query."""

    def __init__(self, lo: np.ndarray, hi: np.ndarray, dense_limit: int | None = None):
        self.lo = np.asarray(lo, dtype=np.float64).reshape(-1, 3)
        self.hi = np.asarray(hi, dtype=np.float64).reshape(-1, 3)
        k = len(self.lo)
        glo, ghi = self.lo.min(axis=0), self.hi.max(axis=0)
        self.centre = 0.5 * (glo + ghi)
        self.scale = max(float(np.max(ghi - glo)) * 0.5, 1e-300)
        # boxes grow by several offset lengths: a face can be skipped, never a whole box
        pad = 8 * K32 * U32 * self.scale + 1e-12 * float(np.max(np.abs(np.r_[glo, ghi])))
        self.plo, self.phi = self.lo - pad, self.hi + pad
        self._scene = None
        if k > (DENSE_LIMIT if dense_limit is None else dense_limit):
            # deferred: embreex (native Embree) loads only for a broad phase of many boxes
            from embreex import mesh_construction, rtcore_scene

            bits = np.arange(8)
            corners = np.where(
                ((bits[:, None] >> np.arange(3)) & 1)[None].astype(bool),
                self.phi[:, None, :],
                self.plo[:, None, :],
            )  # (k, 8, 3)
            tris = corners[:, _FACES].reshape(-1, 3, 3)
            local = ((tris - self.centre) / self.scale).astype(np.float32)
            self._scene = rtcore_scene.EmbreeScene(robust=True)
            self._mesh = mesh_construction.TriangleMesh(self._scene, local)
            self._grid = _BoxGrid(self.plo, self.phi)

    def __len__(self) -> int:
        return len(self.lo)

    def pairs(self, org, dirs, tmin, tmax, stop):
        """Candidate pairs (lanes (p,) int64, boxes (p,) int64), in no particular order.

        org, dirs : (n, 3) rays; tmin, tmax, stop : (n,). A pair is reported when the ray's
        segment (tmin, min(tmax, stop)) may meet the box; a pair may be reported twice.
        """
        end = np.minimum(tmax, stop)
        if self._scene is None:
            return self._dense(np.arange(len(org)), org, dirs, tmin, end)
        lanes = np.flatnonzero(end > tmin)
        # boxes around the start points: their first face along the ray may lie past stop
        il, ib = self._grid.containing(org[lanes] + dirs[lanes] * tmin[lanes, None])
        out_l, out_b = [lanes[il]], [ib]
        # start each cast where the ray enters the boxes' bounds (float32 precision there)
        glo, ghi = self.plo.min(axis=0), self.phi.max(axis=0)
        pad = K32 * U32 * self.scale
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            inv = 1.0 / np.where(dirs == 0.0, 1e-300, dirs)
            ta = (glo - pad - org) * inv
            tb = (ghi + pad - org) * inv
        t_in = np.max(np.minimum(ta, tb), axis=1)
        t_out = np.min(np.maximum(ta, tb), axis=1)
        t0 = np.maximum(tmin, t_in - pad)
        lanes = lanes[(t0[lanes] < np.minimum(end[lanes], t_out[lanes]))]
        last = np.full(len(org), -1, dtype=np.int64)  # box of the face met in the last pass
        for _ in range(MAX_PASSES):
            if len(lanes) == 0:
                break
            start = (org[lanes] - self.centre + dirs[lanes] * t0[lanes, None]) / self.scale
            span = (end[lanes] - t0[lanes]) / self.scale * (1 + 1e-6) + 1e-6
            span = np.where(np.isfinite(span), np.minimum(span, 1e30), 1e30).astype(np.float32)
            res = self._scene.run(
                np.ascontiguousarray(start, dtype=np.float32),
                np.ascontiguousarray(dirs[lanes], dtype=np.float32),
                dists=span,
                output=1,
            )
            prim = res["primID"]
            got = prim >= 0
            lanes = lanes[got]
            box = prim[got].astype(np.int64) // 12
            new = box != last[lanes]  # an exit face right after its entry face adds nothing
            out_l.append(lanes[new])
            out_b.append(box[new])
            last[lanes] = box
            tface = t0[lanes] + res["tfar"][got].astype(np.float64) * self.scale
            go = tface <= end[lanes]
            lanes, tface = lanes[go], tface[go]
            p = org[lanes] + dirs[lanes] * tface[:, None]
            q = np.max(np.abs(p - self.centre), axis=1) / self.scale
            t0[lanes] = tface + K32 * U32 * self.scale * np.maximum(q, FLOOR)
        if len(lanes):
            # very many boxes along these rays: test the rest of them against every box
            dl, db = self._dense(lanes, org[lanes], dirs[lanes], t0[lanes], end[lanes])
            out_l.append(dl)
            out_b.append(db)
        return np.concatenate(out_l), np.concatenate(out_b)

    def _dense(self, lanes, org, dirs, t0, t1):
        """Slab test of rays (m, 3) against every box: pairs (lane, box)."""
        k = len(self.lo)
        out_l, out_b = [], []
        step = max(1, CHUNK // max(k, 1))
        # a zero direction component gets a huge finite inverse: no nan, same answer
        safe = np.where(dirs == 0.0, 1e-300, dirs)
        inv = 1.0 / safe
        for s in range(0, len(org), step):
            sl = slice(s, s + step)
            near = np.broadcast_to(t0[sl, None], (len(org[sl]), k)).copy()
            far = np.broadcast_to(t1[sl, None], (len(org[sl]), k)).copy()
            for ax in range(3):
                o = org[sl, ax, None]
                iv = inv[sl, ax, None]
                with np.errstate(over="ignore"):
                    ta = (self.plo[None, :, ax] - o) * iv
                    tb = (self.phi[None, :, ax] - o) * iv
                np.maximum(near, np.minimum(ta, tb), out=near)
                np.minimum(far, np.maximum(ta, tb), out=far)
            r, b = np.nonzero(near <= far)
            out_l.append(lanes[sl][r])
            out_b.append(b)
        return np.concatenate(out_l).astype(np.int64), np.concatenate(out_b).astype(np.int64)


class _BoxGrid:
    """Uniform grid over boxes (k, 3) for point-in-box queries (CSR lists of boxes per cell)."""

    def __init__(self, lo: np.ndarray, hi: np.ndarray):
        self.lo, self.hi = lo, hi
        k = len(lo)
        self.g0 = lo.min(axis=0)
        ext = np.maximum(hi.max(axis=0) - self.g0, 1e-300)
        res = int(np.clip(round(2 * k ** (1 / 3)), 1, 64))
        self.res = np.full(3, res)
        self.cell = ext / res
        c0 = self._cell_of(lo)
        c1 = self._cell_of(hi)
        span = c1 - c0 + 1
        count = span.prod(axis=1)
        big = count > 4096  # huge boxes are tested against every point instead
        self.always = np.flatnonzero(big)
        sel = np.flatnonzero(~big)
        reps = count[sel]
        box = np.repeat(sel, reps)
        first = np.repeat(np.cumsum(reps) - reps, reps)
        r = np.arange(len(box)) - first  # rank of the cell within its box's range
        sp = span[box]
        ix = c0[box, 0] + r % sp[:, 0]
        iy = c0[box, 1] + (r // sp[:, 0]) % sp[:, 1]
        iz = c0[box, 2] + r // (sp[:, 0] * sp[:, 1])
        flat = (ix * res + iy) * res + iz
        order = np.argsort(flat, kind="stable")
        self.boxes = box[order]
        self.start = np.searchsorted(flat[order], np.arange(res**3 + 1))

    def _cell_of(self, p):
        return np.clip(((p - self.g0) / self.cell).astype(np.int64), 0, self.res - 1)

    def containing(self, p: np.ndarray):
        """Pairs (point index, box) with the point inside the box; p (m, 3)."""
        res = self.res[0]
        c = self._cell_of(p)
        flat = (c[:, 0] * res + c[:, 1]) * res + c[:, 2]
        a, b = self.start[flat], self.start[flat + 1]
        cnt = b - a
        pt = np.repeat(np.arange(len(p)), cnt)
        first = np.repeat(np.cumsum(cnt) - cnt, cnt)
        box = self.boxes[np.repeat(a, cnt) + np.arange(len(pt)) - first]
        if len(self.always):
            pt = np.concatenate([pt, np.repeat(np.arange(len(p)), len(self.always))])
            box = np.concatenate([box, np.tile(self.always, len(p))])
        q = p[pt]
        inside = np.all((q >= self.lo[box]) & (q <= self.hi[box]), axis=1)
        return pt[inside], box[inside]


def nearest_per_lane(lanes: np.ndarray, t: np.ndarray):
    """For pairs with distances t: (lanes with a finite t, index of their nearest pair)."""
    ok = np.isfinite(t)
    idx = np.flatnonzero(ok)
    if len(idx) == 0:
        return np.zeros(0, dtype=np.int64), idx
    order = idx[np.lexsort((t[idx], lanes[idx]))]
    first = np.r_[True, lanes[order][1:] != lanes[order][:-1]]
    pick = order[first]
    return lanes[pick], pick
