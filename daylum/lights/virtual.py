"""Virtual sources: the sun and local sources seen in planar mirrors and through planar
prisms (Radiance's virtual light sources).

A planar mirror (polygon or ring) and a distant light source (the sun) make a virtual distant source
whose direction is the sun's reflected in the mirror plane. Points on the sun's side of the
mirror sample it like the sun itself; the shadow ray must reach that mirror and, from the
mirror, the sun. This is how a light shelf (mirror, often with an alternate material that all
other rays see) carries sunlight into a room with low noise. One reflection is followed;
only the front (normal side) of a mirror reflects, with the sun in front of it.

A planar prism1/prism2/direct1 surface (polygon or ring) makes one virtual source per
redirection and sun, from the redirection at the surface's centre of the sun's light (the
function evaluated with Dx.. = the light's travel direction, DxA.. = 0, T = 1, as Radiance
does): the sun's light leaves along e, so points on the side e points to see the virtual sun
in the direction -e. A shadow ray towards it must reach that surface; there the redirection
is evaluated again with DxA.. = the direction to the sun, and the redirected ray must reach
the sun (its coefficient multiplies the light). Virtual sources are skipped when the centre's
coefficient is <= 1e-6 or either direction is parallel to the plane.

Radiance (6.0a) places the virtual source of a prism that sends light back to the sun's side
of its plane (a reflecting redirection) mirrored along the plane, so that rtrace lights the
wrong side of such a reflector (a mirror-like prism1 lights where a real mirror does not);
daylum uses the direction the redirected light actually travels (docs/modifiers.md).

Local sources (light, spotlight, illum) get virtual sources in planar mirrors
(``VirtualLocal``: the mirror image) and through planar prisms (``PrismLocal``: the source
moved rigidly to where the redirection at the prism's centre puts it); both are sampled by
``daylum.trace.virtual_local``.
"""

from __future__ import annotations

import numpy as np

from daylum.core.sampling import frame as basis
from daylum.lights.planar import centre as _centre
from daylum.lights.planar import side_key
from daylum.lights.virtual_prism import prism_locals
from daylum.materials import kinds


class VirtualSun:
    """One (planar redirecting surface, redirection, distant light) triple.

    surf : surface index; mat : material id; sun : index into the DistantSet; normal (3,),
    point (3,) : the plane; dir (3,) : unit direction towards the virtual sun; side : +1 / -1,
    the side of the plane (along normal) where points see it; k : redirection index (prisms);
    key : ``surf + k * nsurf``, the tag the tracer's path state carries (``vm``) after one
    redirection by this surface, so that the sun reached that way is not counted twice.
    """

    def __init__(self, gs, mat, sun, vdir, side=1.0, k=0, nsurf=0, prism=None, frame=None):
        self.surf = gs.index
        self.mat = mat
        self.sun = sun
        self.normal = np.asarray(gs.normal, float)
        self.point = _centre(gs)
        self.dir = np.asarray(vdir, float) / np.linalg.norm(vdir)
        self.side = float(side)
        self.k = k
        self.key = side_key(gs.index, k, nsurf, self.side) if prism is not None else gs.index
        self.prism = prism
        self.frame = frame
        #: cos of the half angle of the cone light sampling draws from (None: the sun's; a
        #: prism that spreads directions makes the image larger than the sun)
        self.spread = None
        #: every surface (and its key) this virtual sun stands for: coplanar surfaces of one
        #: material with the same virtual direction are merged (one shadow-ray cast each)
        self.surfs = np.array([self.surf])
        self.keys = np.array([self.key])

    def usable(self, x: np.ndarray) -> np.ndarray:
        """(n,) bool: points x on the lit side of the plane (a mirror's back is black)."""
        return self.side * ((x - self.point) @ self.normal) > 0

    def signature(self) -> tuple:
        """What besides material and plane must agree for two of these to merge."""
        return (self.sun, self.k, self.side, *np.round(self.dir, 9), id(self.frame))

    def bounce(self, mats, sun_dir, wi, P, N, t):
        """Redirect shadow rays wi (k, 3) reaching the surface at P, N (front normals), t
        (k,) distances: (directions onward (k, 3), coefficients (k, 3))."""
        if self.prism is None:
            return wi - 2 * np.einsum("ij,ij->i", wi, N)[:, None] * N, np.broadcast_to(
                mats.color[self.mat], (len(wi), 3))
        target = np.broadcast_to(sun_dir, (len(wi), 3))
        coef, d, _ = self.prism.redirect(self.k, P, wi, N, t, target=target, frame=self.frame)
        return d, np.repeat(coef[:, None], 3, axis=1)


def _frame(mats, surf):
    si = getattr(mats, "surf_inst", None)
    if si is None or si[surf] < 0:
        return None
    return mats.inst_frames[si[surf]]


def prism_virtuals(gs, m, prism, s, sdir, nsurf, frame, cosh) -> list[VirtualSun]:
    """Virtual suns of one planar prism surface gs (material m) for distant light s."""
    n = np.asarray(gs.normal, float)
    cen = _centre(gs)
    d = -np.asarray(sdir, float)
    olddot = float(d @ n)
    if abs(olddot) <= 1e-6:
        return []
    out = []
    for k in range(prism.nredirect):
        coef, e, ok = prism.redirect(k, cen[None], d[None], n[None], np.ones(1),
                                     frame=frame)
        if not ok[0]:
            continue
        newdot = float(e[0] @ n)
        if abs(newdot) <= 1e-6:
            continue
        v = VirtualSun(gs, m, s, -e[0], side=np.sign(newdot), k=k, nsurf=nsurf,
                       prism=prism, frame=frame)
        v.spread = _image_spread(prism, k, cen, d, n, e[0], frame, cosh)
        out.append(v)
    return out


def _image_spread(prism, k, cen, d, n, e, frame, cosh) -> float:
    """cos of the half angle of a cone about -e that holds the sun's image through prism
    redirection k (at the centre cen): a redirection that spreads directions apart (solid
    angle grows) makes the image larger than the sun's disc, and light sampling must cover
    all of it (sampled directions outside the image find no sun and add nothing)."""

    a = float(np.arccos(np.clip(cosh, -1.0, 1.0)))
    t, b = basis(d[None])
    phi = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
    edge = np.cos(a) * d + np.sin(a) * (np.cos(phi)[:, None] * t + np.sin(phi)[:, None] * b)
    m = len(edge)
    _, eb, ok = prism.redirect(k, np.repeat(cen[None], m, 0), edge, np.repeat(n[None], m, 0),
                               np.ones(m), frame=frame)
    if not np.any(ok):
        return cosh
    widest = float(np.max(np.arccos(np.clip(eb[ok] @ e, -1.0, 1.0))))
    if widest <= 1.001 * a:  # the image is no larger than the sun: its own cone (exact)
        return cosh
    return float(np.cos(min(1.1 * widest, np.pi / 2)))


def _merged(vs: list) -> list:
    """Merge virtual sources that differ only by their (coplanar) surface.

    Same material, light source, redirection, side, direction and plane (and function frame):
    one virtual source whose shadow rays may reach any of the surfaces (``surfs``)."""
    out: dict = {}
    for v in vs:
        plane = np.round(np.r_[v.normal, v.normal @ v.point], 9)
        key = (type(v).__name__, v.mat, *v.signature(), *plane)
        if key in out:
            m = out[key]
            m.surfs = np.r_[m.surfs, v.surfs]
            m.keys = np.r_[m.keys, v.keys]
        else:
            out[key] = v
    return list(out.values())


def find_virtual_suns(geom, mats, distant) -> list[VirtualSun]:
    """Virtual suns for every planar mirror or prism and distant light source of a scene."""
    if distant is None or len(distant.light_idx) == 0:
        return []
    out = []
    nsurf = len(geom.surfaces)
    prisms = getattr(mats, "prisms", {})
    for gs, m in zip(geom.surfaces, mats.surf_mat):
        k = mats.kind[m]
        if k == kinds.MIRROR and gs.kind in ("polygon", "ring"):
            n = np.asarray(gs.normal, float)
            for s in distant.light_idx:
                d = distant.dirs[s]
                if d @ n > 0:  # sun in front
                    out.append(VirtualSun(gs, int(m), int(s), d - 2 * (d @ n) * n))
        elif k == kinds.PRISM and gs.kind in ("polygon", "ring"):
            frame = _frame(mats, gs.index)
            for s in distant.light_idx:
                out += prism_virtuals(gs, int(m), prisms[int(m)], int(s), distant.dirs[s],
                                      nsurf, frame, float(distant.cosh[s]))
    return _merged(out)


#: at most this many (mirror, local source) pairs, and as many (prism redirection, local
#: source) pairs, get virtual sources (else none of that kind: scattered rays alone carry
#: the local light through those mirrors or prisms)
MAX_VIRTUAL_LOCAL = 256
_LOCAL_KINDS = (kinds.LIGHT, kinds.SPOT, kinds.ILLUM)


class VirtualLocal:
    """A local light source (light, spotlight, illum) seen in one planar mirror (polygon, ring).

    surf, mat : the mirror; src : index into the LightTable's local sources; normal, point :
    the mirror plane; key : the path-state tag (the mirror's surface index). Points in front
    of the mirror sample the source from their mirror image (``image``): the reflected path
    x -> mirror -> y is as long as the straight one from the image to y.
    """

    def __init__(self, gs, mat, src):
        self.surf = gs.index
        self.mat = mat
        self.src = src
        self.normal = np.asarray(gs.normal, float)
        self.point = _centre(gs)
        self.key = gs.index
        self.surfs = np.array([self.surf])
        self.keys = np.array([self.key])

    def usable(self, x: np.ndarray) -> np.ndarray:
        """(n,) bool: points x in front of the mirror."""
        return (x - self.point) @ self.normal > 0

    def signature(self) -> tuple:
        """What besides material and plane must agree for two of these to merge."""
        return (self.src,)

    def image(self, x: np.ndarray) -> np.ndarray:
        """Mirror images (n, 3) of points x (n, 3)."""
        return x - 2 * ((x - self.point) @ self.normal)[:, None] * self.normal

    def reflect(self, d: np.ndarray) -> np.ndarray:
        """Directions (n, 3) reflected in the mirror plane."""
        return d - 2 * (d @ self.normal)[:, None] * self.normal


def _source_extent(src):
    """Points (k, 3) and a radius that bound a local source (to test which side it is on)."""
    sp = src.sampler
    if getattr(sp, "tris", None) is not None:
        return np.asarray(sp.tris, float).reshape(-1, 3), 0.0
    if getattr(sp, "c", None) is not None:
        return np.asarray(sp.c, float)[None], float(getattr(sp, "r", 0.0) or
                                                   getattr(sp, "r1", 0.0))
    sh = src.shape
    if getattr(sh, "p0", None) is not None:
        return np.array([sh.p0, sh.p1], float), float(max(sh.r0, sh.r1))
    return np.asarray(sh.centre, float)[None], float(getattr(sh, "radius", 0.0))


def find_virtual_locals(geom, mats, local) -> list:
    """Virtual sources for every local light source in front of a planar mirror (polygon,
    ring) and for every local source and redirection of a planar prism."""
    if not local:
        return []
    mirrors, through = [], []
    nsurf = len(geom.surfaces)
    prisms = getattr(mats, "prisms", {})
    for gs, m in zip(geom.surfaces, mats.surf_mat):
        kind = mats.kind[m]
        if kind not in (kinds.MIRROR, kinds.PRISM) or gs.kind not in ("polygon", "ring"):
            continue
        n = np.asarray(gs.normal, float)
        p0 = _centre(gs)
        frame = _frame(mats, gs.index) if kind == kinds.PRISM else None
        for i, src in enumerate(local):
            if mats.kind[src.mat] not in _LOCAL_KINDS or src.surf == gs.index:
                continue
            if kind == kinds.PRISM:
                through += prism_locals(gs, int(m), prisms[int(m)], i, src, nsurf, frame)
                continue
            pts, r = _source_extent(src)
            if np.max((pts - p0) @ n) + r > 0:
                mirrors.append(VirtualLocal(gs, int(m), i))
    out = []
    for group in (_merged(mirrors), _merged(through)):  # the limit applies to each kind
        out += group if len(group) <= MAX_VIRTUAL_LOCAL else []
    return out
