"""Distant sources (``source``): the sun (light, small and bright) and skies (glow, 180 deg).

A direction belongs to the first matching source in this order: light-type sources before
glow-type ones, smaller cones before larger ones (so the sun's disc is the sun, not sky).
Emission is the material colour times its pattern chain evaluated on the ray direction.
"""

from __future__ import annotations

import numpy as np

from daylum.core import rows
from daylum.core.sampling import pick_rescaled
from daylum.core.units import RGB_Y_WEIGHTS
from daylum.errors import SceneError
from daylum.lights.spherical import sample_triangle, solid_angle
from daylum.materials import kinds


class DistantSet:
    """All distant sources of a scene.

    dirs (k, 3) unit directions towards the sources; cosh (k,) cos of the half angle; omega
    (k,) solid angles; mat (k,) material ids; kind (k,) LIGHT/GLOW/...; maxrad (k,).
    """

    def __init__(self, surfaces, mat_ids, mats):
        dirs, cosh, omega = [], [], []
        for s in surfaces:
            p = s.prim
            if len(p.rargs) != 4:
                raise SceneError(f"source '{p.id}' needs 4 real arguments, got {len(p.rargs)}",
                                 p.file, p.line)
            d = np.array(p.rargs[:3], float)
            ln = np.linalg.norm(d)
            if ln == 0:
                raise SceneError(f"source '{p.id}' has a zero direction", p.file, p.line)
            half = np.radians(min(float(p.rargs[3]), 360.0)) / 2
            if not (float(p.rargs[3]) > 0 and np.cos(half) < 1.0):  # rtrace: "zero size"
                raise SceneError(f"source '{p.id}' has a zero (or negative) angle: it would "
                                 "emit nothing (give its angular diameter in degrees, e.g. "
                                 "0.533 for the sun)", p.file, p.line)
            dirs.append(d / ln)
            cosh.append(np.cos(half))
            omega.append(2 * np.pi * (1 - np.cos(half)))
        self.mats = mats
        self.dirs = np.array(dirs).reshape(-1, 3)
        self.cosh = np.array(cosh)
        self.omega = np.array(omega)
        self.mat = np.array(mat_ids, int)
        self.kind = mats.kind[self.mat] if len(self.mat) else np.zeros(0, int)
        self.maxrad = mats.maxrad[self.mat] if len(self.mat) else np.zeros(0)
        order = sorted(range(len(self.mat)),
                       key=lambda i: (self.kind[i] == kinds.GLOW, self.omega[i]))
        self.order = np.array(order, int)
        self.light_idx = np.array([i for i in order if self.kind[i] in (kinds.LIGHT, kinds.SPOT,
                                                                       kinds.ILLUM)], int)
        self.glow_idx = np.array([i for i in order if self.kind[i] == kinds.GLOW], int)

    def __len__(self) -> int:
        return len(self.mat)

    def which(self, D: np.ndarray) -> np.ndarray:
        """Index (n,) of the distant source each direction D (n, 3) reaches, -1 for none."""
        out = np.full(len(D), -1, int)
        for i in self.order[::-1]:
            inside = D @ self.dirs[i] >= self.cosh[i] - 1e-12
            out[inside] = i
        return out

    def emission(self, D: np.ndarray, org: np.ndarray, src: np.ndarray) -> np.ndarray:
        """Radiance (n, 3) W/sr/m^2 of sources src (n,) seen along D from org (-1: zero)."""
        Le = np.zeros((len(D), 3))
        for i in np.unique(src[src >= 0]):
            sel = np.flatnonzero(src == i)
            m = self.mat[i]
            col = np.broadcast_to(self.mats.color[m], (len(sel), 3)).copy()
            chain = self.mats.chains[m]
            if chain:
                d = D[sel]
                col *= chain.evaluate(org[sel], d, -d, np.full(len(sel), 1e30))
            Le[sel] = col
        return Le


class SkyMap:
    """Tabulated luminance of the glowing distant sources for importance sampling.

    Bins are equal in solid angle: ntheta bands of equal cos(theta) times nphi sectors over the
    whole sphere; within a bin directions are uniform.
    """

    def __init__(self, distant: DistantSet, ntheta: int = 48, nphi: int = 96):
        self.nt, self.np_ = ntheta, nphi
        z = 1 - 2 * (np.arange(ntheta) + 0.5) / ntheta
        phi = 2 * np.pi * (np.arange(nphi) + 0.5) / nphi
        zz, pp = np.meshgrid(z, phi, indexing="ij")
        s = np.sqrt(1 - zz**2)
        D = np.column_stack([(s * np.cos(pp)).ravel(), (s * np.sin(pp)).ravel(), zz.ravel()])
        # several directions per bin so small sky features are not missed
        lum = np.zeros(len(D))
        rng = np.random.default_rng(12345)
        nsub = 4
        for _ in range(nsub):
            dz = (rng.random(len(D)) - 0.5) * 2 / ntheta
            dp = (rng.random(len(D)) - 0.5) * 2 * np.pi / nphi
            z2 = np.clip(D[:, 2] + dz, -1, 1)
            p2 = np.arctan2(D[:, 1], D[:, 0]) + dp
            s2 = np.sqrt(1 - z2**2)
            D2 = np.column_stack([s2 * np.cos(p2), s2 * np.sin(p2), z2])
            src = distant.which(D2)
            glow = np.isin(src, distant.glow_idx) & (distant.maxrad[np.maximum(src, 0)] >= 0)
            src = np.where(glow, src, -1)
            Le = distant.emission(D2, np.zeros_like(D2), src)
            lum += np.maximum(Le @ RGB_Y_WEIGHTS, 0)
        lum /= nsub
        has = lum > 0
        w = np.where(has, lum + 0.05 * (lum[has].mean() if has.any() else 0), 0.0)
        self.total = w.sum()
        self.ok = self.total > 0
        self.p = w / self.total if self.ok else w
        self.cdf = np.cumsum(self.p)
        self.bin_omega = 4 * np.pi / (ntheta * nphi)
        #: the sky has bright spots worth importance sampling (max bin > 6x the mean)
        self.peaky = bool(has.any() and lum[has].max() > 6 * lum[has].mean())

    def sample(self, u0, u1, u2) -> np.ndarray:
        """Directions (n, 3) distributed like the tabulated sky."""
        k = np.minimum(np.searchsorted(self.cdf, u0 * self.cdf[-1], side="right"),
                       len(self.cdf) - 1)
        it, ip = np.divmod(k, self.np_)
        z = 1 - 2 * (it + u1) / self.nt
        phi = 2 * np.pi * (ip + u2) / self.np_
        s = np.sqrt(np.maximum(0, 1 - z * z))
        return np.column_stack([s * np.cos(phi), s * np.sin(phi), z])

    def pdf(self, D: np.ndarray) -> np.ndarray:
        """Solid-angle pdf (n,) of directions D."""
        it = np.clip(((1 - D[:, 2]) * self.nt / 2).astype(int), 0, self.nt - 1)
        phi = np.mod(np.arctan2(D[:, 1], D[:, 0]), 2 * np.pi)
        ip = np.clip((phi * self.np_ / (2 * np.pi)).astype(int), 0, self.np_ - 1)
        return self.p[it * self.np_ + ip] / self.bin_omega


class Portals:
    """Window openings (triangles of see-through surfaces) sampled towards the sky.

    With few triangles a point samples them by solid angle (a triangle chosen in proportion
    to the solid angle it subtends, then a direction uniform within it); with many, by area.
    """

    #: above this many portal triangles, area sampling is used
    MAX_SOLID = 32

    def __init__(self, tris: np.ndarray):
        self.tris = tris  # (m, 3, 3)
        e1 = tris[:, 1] - tris[:, 0]
        e2 = tris[:, 2] - tris[:, 0]
        cr = np.cross(e1, e2)
        a = 0.5 * np.linalg.norm(cr, axis=1)
        self.normal = cr / np.maximum(2 * a, 1e-300)[:, None]
        self.area = a.sum()
        self.cdf = np.cumsum(a) / self.area
        self.e1, self.e2 = e1, e2
        self.solid = len(tris) <= self.MAX_SOLID

    def _omegas(self, x):
        runs = _runs(x)
        if runs is not None:  # a sensor's paths share one point: once per run of equal rows
            head, inv = runs
            return self._omegas(x[head])[inv]
        return np.column_stack([solid_angle(x, t) for t in self.tris])

    def sample(self, x, ua, ub) -> np.ndarray:
        """Directions (n, 3) from points x towards the portals, for 2-d sample points (ua, ub).

        ua picks the triangle and is then rescaled within its share, so a well-spread set of
        (ua, ub) stays well spread over the portals.
        """
        if self.solid:
            om = self._omegas(x)
            tot = np.maximum(om.sum(axis=1), 1e-300)
            k, u1 = pick_rescaled(np.cumsum(om, axis=1) / tot[:, None], ua)
            out = np.empty((len(x), 3))
            for j in np.unique(k):
                sel = k == j
                out[sel] = sample_triangle(x[sel], self.tris[j], u1[sel], ub[sel])
            return out
        u0 = ua
        u1 = np.clip(ub, 0, 1)
        u2 = np.mod(ua * 7.0, 1.0)
        k = np.minimum(np.searchsorted(self.cdf, u0, side="right"), len(self.cdf) - 1)
        su = np.sqrt(u1)
        b1 = (1 - su)
        b2 = u2 * su
        y = self.tris[k, 0] + b1[:, None] * self.e1[k] + b2[:, None] * self.e2[k]
        v = y - x
        return v / np.maximum(rows.norm(v), 1e-300)[:, None]

    # ------------------------------------------------ projected-solid-angle sampling
    #: portals with up to this many triangles are split in four for the projected sampling
    REFINE_BELOW = 8
    #: least density of a triangle corner, relative to the brightest corner seen from x
    FLOOR = 0.05

    def _fine(self):
        if getattr(self, "_ft", None) is None:
            t = self.tris
            if len(t) <= self.REFINE_BELOW:
                a, b, c = t[:, 0], t[:, 1], t[:, 2]
                ab, bc, ca = (a + b) / 2, (b + c) / 2, (c + a) / 2
                t = np.concatenate([np.stack(q, axis=1) for q in
                                    ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
            e1, e2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
            cr = np.cross(e1, e2)
            ar = 0.5 * np.linalg.norm(cr, axis=1)
            self._ft = (t, e1, e2, cr / np.maximum(2 * ar, 1e-300)[:, None], ar)
        return self._ft

    def _corners(self, x, n):
        """Per point and fine triangle: bilinear density corners (m, K, 4) over the square of
        Arvo's uniform spherical-triangle map, the triangles' solid angles (m, K) and their
        selection probabilities (m, K). A sensor's paths share one point: computed once per
        distinct (x, n)."""
        runs = _runs(x, n)
        if runs is not None:
            head, inv = runs
            return tuple(a[inv] for a in self._corners_of(x[head], n[head]))
        return self._corners_of(x, n)

    def _corners_of(self, x, n):
        t = self._fine()[0]
        v = t[None, :, :, :] - x[:, None, None, :]  # (m, K, 3 vertices, 3)
        v = v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-300)
        f = np.abs(np.einsum("mkvj,mj->mkv", v, n))
        f = np.maximum(f, self.FLOOR * f.max(axis=(1, 2), keepdims=True))
        f = np.where(np.isfinite(f) & (f > 0), f, 1.0)
        # Arvo's square (u1, u2): (0, 0) and (1, 0) -> vertex 1, (0, 1) -> 0, (1, 1) -> 2
        sq = np.stack([f[..., 1], f[..., 1], f[..., 0], f[..., 2]], axis=-1)
        om = np.column_stack([solid_angle(x, tri) for tri in t])
        w = om * sq.mean(axis=-1)
        return sq, om, w / np.maximum(w.sum(axis=1, keepdims=True), 1e-300)

    def sample_proj(self, x, n, ua, ub):
        """Directions (m, 3) from points x with normals n towards the portals with density
        about proportional to |cos| at x (projected solid angle): a bilinear fit of the
        cosine over the square of Arvo's uniform spherical-triangle map, per triangle."""

        t = self._fine()[0]
        sq, _, pk = self._corners(x, n)
        k, u0 = pick_rescaled(np.cumsum(pk, axis=1), ua)
        m = np.arange(len(x))
        a, b, cc, d = (sq[m, k, i] for i in range(4))
        u1 = _linear(u0, a + cc, b + d)
        u2 = _linear(np.clip(ub, 0.0, 1.0 - 1e-12), (1 - u1) * a + u1 * b,
                     (1 - u1) * cc + u1 * d)
        out = np.empty((len(x), 3))
        for j in np.unique(k):
            sel = k == j
            out[sel] = sample_triangle(x[sel], t[j], u1[sel], u2[sel])
        return out

    def pdf_proj(self, x, n, D) -> np.ndarray:
        """Solid-angle density (m,) of direction D from x (normal n) under sample_proj."""
        t, e1, e2, _, _ = self._fine()
        sq, om, pk = self._corners(x, n)
        pdf = np.zeros(len(x))
        for k in range(len(t)):
            hit, b1, b2, _ = _ray_triangle(x, D, t[k, 0], e1[k], e2[k])
            if not np.any(hit):
                continue
            h = np.flatnonzero(hit)
            xh, d = x[h], D[h]
            A, B, C = (_unit_rows(t[k, i] - xh) for i in range(3))
            # invert Arvo's map: C' where the great circle through B and d meets arc AC
            cp = _unit_rows(rows.cross(rows.cross(B, d), rows.cross(A, C)))
            cp = np.where((np.einsum("ij,ij->i", cp, A + C) < 0)[:, None], -cp, cp)
            den = np.maximum(1 - np.einsum("ij,ij->i", cp, B), 1e-15)
            u2 = np.clip((1 - np.einsum("ij,ij->i", d, B)) / den, 0.0, 1.0)
            sub = np.stack([A, B, cp], axis=1)  # solid angle of (A, B, C') seen from origin
            u1 = np.clip(_omega_unit(sub) / np.maximum(om[h, k], 1e-300), 0.0, 1.0)
            a, b, c, dd = (sq[h, k, i] for i in range(4))
            bil = (1 - u1) * (1 - u2) * a + u1 * (1 - u2) * b + (1 - u1) * u2 * c + u1 * u2 * dd
            g = bil / ((a + b + c + dd) / 4)
            pdf[h] += pk[h, k] * g / np.maximum(om[h, k], 1e-300)
        return pdf

    #: share of the projected sampling in ``sample_mixed`` (the rest uniform solid angle)
    Q_PROJ = 0.75

    def sample_mixed(self, x, n, ua, ub, uc):
        """Projected-solid-angle sampling mixed with uniform solid angle (Q_PROJ): the first
        is far better where a window spans many incidence angles, the second keeps weights
        bounded close to a window (where a bilinear fit cannot follow 1/r^4)."""
        D = self.sample(x, ua, ub)
        pr = uc < self.Q_PROJ
        if np.any(pr):
            D[pr] = self.sample_proj(x[pr], n[pr], ua[pr], ub[pr])
        return D

    def pdf_mixed(self, x, n, D) -> np.ndarray:
        """Solid-angle density (m,) of D under sample_mixed."""
        return (1 - self.Q_PROJ) * self.pdf(x, D) + self.Q_PROJ * self.pdf_proj(x, n, D)

    def pdf(self, x: np.ndarray, D: np.ndarray) -> np.ndarray:
        """Solid-angle pdf (n,) of direction D from x under portal sampling (all portals)."""
        pdf = np.zeros(len(x))
        tot = self._omegas(x).sum(axis=1) if self.solid else None
        for k in range(len(self.tris)):
            hit, _, _, t = _ray_triangle(x, D, self.tris[k, 0], self.e1[k], self.e2[k])
            if np.any(hit):
                if self.solid:
                    pdf[hit] += 1.0 / np.maximum(tot[hit], 1e-300)
                else:
                    c = np.abs(D[hit] @ self.normal[k])
                    pdf[hit] += t[hit] ** 2 / (self.area * np.maximum(c, 1e-9))
        return pdf


def _runs(*arrays):
    """Runs of equal consecutive rows of the (n, 3) arrays (the lanes of one sensor are
    consecutive): (first row of each run (n,) bool, run of each row (n,)), or None when
    fewer than half of the n > 64 rows repeat the row before them. Row-wise results computed
    on the first rows and spread by the run index equal those computed on every row."""
    n = len(arrays[0])
    if n <= 64:
        return None
    head = np.ones(n, bool)
    same = np.ones(n - 1, bool)
    for a in arrays:
        for c in range(a.shape[1]):
            same &= a[1:, c] == a[:-1, c]
    head[1:] = ~same
    runs = np.count_nonzero(head)
    if runs >= n // 2:
        return None
    return head, np.cumsum(head) - 1


def _linear(u, p0, p1):
    """Samples t in [0, 1] with density proportional to (1 - t) p0 + t p1 (p0, p1 >= 0)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (p0 - np.sqrt((1 - u) * p0 * p0 + u * p1 * p1)) / (p0 - p1)
    flat = np.abs(p0 - p1) <= 1e-9 * (p0 + p1)
    return np.clip(np.where(flat, u, t), 0.0, 1.0)


def _unit_rows(v):
    return v / np.maximum(rows.norm(v), 1e-300)[:, None]


def _omega_unit(tri):
    """Solid angles (n,) of spherical triangles given by unit vertex rows tri (n, 3, 3)."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    num = np.abs(np.einsum("ij,ij->i", a, rows.cross(b, c)))
    den = 1 + np.einsum("ij,ij->i", a, b) + np.einsum("ij,ij->i", a, c) + \
        np.einsum("ij,ij->i", b, c)
    return 2 * np.arctan2(num, den)


def _ray_triangle(x, D, v0, e1, e2):
    """Moller-Trumbore of rays x + t D (m, 3) against one triangle (v0, edges e1, e2):
    hit (m,) bool, barycentrics b1, b2 (m,) along e1, e2, and the distance t (m,)."""
    p = rows.cross(D, e2)
    det = p @ e1
    ok = np.abs(det) > 1e-14
    inv = 1.0 / np.where(ok, det, 1.0)
    tv = x - v0
    b1 = np.einsum("ij,ij->i", tv, p) * inv
    q = rows.cross(tv, e1)
    b2 = np.einsum("ij,ij->i", q, D) * inv
    t = (q @ e2) * inv
    return ok & (b1 >= 0) & (b2 >= 0) & (b1 + b2 <= 1) & (t > 0), b1, b2, t
