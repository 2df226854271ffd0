"""Local light sources seen through planar prisms (prism1, prism2, direct1): virtual sources.

``PrismLocal`` is one (prism surface, redirection, local source) triple; ``find_virtual_locals``
(``daylum.lights.virtual``) makes them with ``prism_locals``; ``daylum.trace.virtual_local``
samples them. A scattered path redirected by a prism right after a diffuse event is tagged
(state ``vm``, ``path_tag``) with the prism's side key and, when its direction points into
one of these virtual sources (``covers``), that source's number: reaching the source, such a
path adds nothing (the virtual source counted it); any other path through the prism keeps
the light it finds (a function whose redirection varies across the panel sends light the
virtual source made at the centre does not cover).
"""

from __future__ import annotations

import numpy as np

from daylum.lights.planar import centre as _centre
from daylum.lights.planar import side_key


def cover_base(nsurf: int) -> int:
    """Tags ``vm`` >= this carry the number of a covering PrismLocal: side key + base * (1 + j),
    j its index in ``LightTable.virtual_local`` (side keys are below 4 * nsurf)."""
    return 4 * max(int(nsurf), 1)


class PrismLocal:
    """A local light source (light, spotlight, illum) seen through redirection k of a planar
    prism1/prism2/direct1 surface (polygon or ring): the prism's virtual source.

    As in Radiance, the function is evaluated once at the surface's centre c for the light
    from the source's centre S (Dx.. = rdir = unit(c - S), DxA.. = 0, T = t = |c - S|); the
    light leaves along e. The virtual source lies on the line back from c along -e at the
    source's distance from the plane: V = c - t |r / q| e (r = rdir.n, q = e.n). A prism
    "should not result in either light concentration or scattering" (the reference), so the
    virtual source is the source moved rigidly, T(p) = V + Q (p - S) with Q orthogonal: its
    solid angle and shape are the source's. Q turns a flat source's normal m the way the
    shear of the plane that takes S to V and keeps distances to the plane turns directions
    (m -> A m, A = I + g n^T, g = (|r / q| e - rdir) / r: what rtrace does), other sources
    along rdir -> e; for light sent back to the source's side Q first mirrors in the plane
    (a mirror-like prism gives a mirror's image; rtrace puts that virtual source on the
    source's side). Points on the side e points to (``usable``) sample the source from
    x* = T^-1(x); the direction w* from x* is Q w* from x, distance and density unchanged.
    A shadow ray towards T(y) must reach the surface; there the function is evaluated with
    DxA.. = the direction to S, and the redirected ray must reach the source.

    surf, mat : the prism surface; src : index into the LightTable's local sources; k : the
    redirection; key : the path-state tag (``side_key``); centre (3,) : S; virtual (3,) : V;
    Q (3, 3).
    """

    def __init__(self, gs, mat, src, k, centre, rdir, e, dist, nsurf, prism, frame, flat=None):
        self.surf = gs.index
        self.mat = mat
        self.src = src
        self.k = k
        n = self.normal = np.asarray(gs.normal, float)
        self.point = _centre(gs)
        self.centre = np.asarray(centre, float)
        r, q = float(rdir @ n), float(e @ n)
        self.side = float(np.sign(q))
        self.e = np.asarray(e, float)
        self.virtual = self.point - dist * abs(r / q) * self.e
        H = np.eye(3) - 2 * np.outer(n, n) if r * q < 0 else np.eye(3)
        a, b = H @ rdir, self.e
        if flat is not None:
            g = (abs(r / q) * self.e - rdir) / r
            if np.linalg.norm(flat + g * (n @ flat)) > 1e-9:
                a, b = H @ flat, flat + g * (n @ flat)
        self.Q = _rotation(a, b) @ H
        self.key = side_key(gs.index, k, nsurf, self.side)
        self.prism = prism
        self.frame = frame
        self.surfs = np.array([self.surf])
        self.keys = np.array([self.key])

    def signature(self) -> tuple:
        """What besides material and plane must agree for two of these to merge."""
        return (self.src, self.k, self.side, *np.round(self.e, 9), id(self.frame))

    def _s(self, x):
        return (x - self.point) @ self.normal

    def usable(self, x: np.ndarray) -> np.ndarray:
        """(n,) bool: points x (n, 3) on the side of the plane the light is sent to."""
        return self.side * self._s(x) > 0

    def behind(self, y: np.ndarray) -> np.ndarray:
        """(n,) bool: virtual source points y (n, 3) beyond the plane (seen through it)."""
        return self.side * self._s(y) < 0

    def preimage(self, x: np.ndarray) -> np.ndarray:
        """x* = T^-1(x) (n, 3) of points x (n, 3)."""
        return self.centre + (x - self.virtual) @ self.Q

    def forward(self, w: np.ndarray) -> np.ndarray:
        """Directions w (n, 3) from pre-images as directions (n, 3) from the points."""
        return w @ self.Q.T

    def covers(self, src, x, w) -> np.ndarray:
        """(n,) bool: rays from points x (n, 3) along w (n, 3) point into this virtual source
        (src: its LocalSource), so that its shadow rays would have sampled that direction."""
        return source_hit(src, self.preimage(x), self.forward_inv(w))

    def forward_inv(self, w: np.ndarray) -> np.ndarray:
        """Directions w (n, 3) from points as directions (n, 3) from their pre-images."""
        return w @ self.Q

    def bounce(self, P, wi, N, t):
        """Redirect shadow rays wi (k, 3) reaching the surface at P, N (front normals), t (k,):
        (coefficients (k,), unit directions onward (k, 3)), DxA.. aimed at the source."""
        tg = self.centre - P
        tg = tg / np.maximum(np.linalg.norm(tg, axis=1), 1e-300)[:, None]
        coef, d, _ = self.prism.redirect(self.k, P, wi, N, t, target=tg, frame=self.frame)
        return coef, d


def _rotation(a, b) -> np.ndarray:
    """The smallest rotation (3, 3) taking the direction a onto the direction b."""
    a = np.asarray(a, float) / np.linalg.norm(a)
    b = np.asarray(b, float) / np.linalg.norm(b)
    v, c = np.cross(a, b), float(a @ b)
    if c < -1 + 1e-12:  # opposite: half a turn about an axis normal to a
        ax = np.cross(a, [1.0, 0, 0] if abs(a[0]) < 0.9 else [0, 1.0, 0])
        ax /= np.linalg.norm(ax)
        return 2 * np.outer(ax, ax) - np.eye(3)
    K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + K + K @ K / (1 + c)


def prism_locals(gs, m, prism, i, src, nsurf, frame) -> list[PrismLocal]:
    """Virtual sources of local source i (``src``) through planar prism surface gs (material
    m): one per redirection, none where the centre's coefficient is <= 1e-6 or a direction
    is parallel to the plane."""
    n = np.asarray(gs.normal, float)
    c = _centre(gs)
    S = np.asarray(src.sampler.centre(), float)
    d = c - S
    t = float(np.linalg.norm(d))
    if t == 0:
        return []
    rdir = d / t
    if abs(float(rdir @ n)) <= 1e-6:
        return []
    out = []
    for k in range(prism.nredirect):
        _, e, ok = prism.redirect(k, c[None], rdir[None], n[None], np.array([t]), frame=frame)
        if ok[0] and abs(float(e[0] @ n)) > 1e-6:
            out.append(PrismLocal(gs, m, i, k, S, rdir, e[0], t, nsurf, prism, frame,
                                  src.sampler.flat_normal()))
    return out


def source_hit(src, o, d) -> np.ndarray:
    """(n,) bool: rays o, d (n, 3) meet the local source src (sphere, polygon, mesh, ring;
    other shapes: True, the side of the plane alone decides)."""
    return src.sampler.hits(o, d)


def path_tag(ctx, prev, d, key):
    """Tags ``vm`` (k,) for paths from diffuse points prev (k, 3) along d (k, 3) redirected
    with side keys key (k,): the key, plus the covering PrismLocal's number if any."""
    vl = getattr(ctx.lights, "virtual_local", ())
    tag = np.asarray(key).copy()
    base = cover_base(len(ctx.geom.surfaces))
    free = np.ones(len(tag), bool)
    for j, v in enumerate(vl):
        if not isinstance(v, PrismLocal):
            continue
        at = np.flatnonzero(free & np.isin(key, v.keys))
        if len(at) == 0:
            continue
        cov = v.covers(ctx.lights.local[v.src], prev[at], d[at])
        tag[at[cov]] += base * (1 + j)
        free[at[cov]] = False
    return tag
