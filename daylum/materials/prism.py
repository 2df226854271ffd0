"""Radiance's light-redirecting materials: prism1, prism2 and direct1 (= prism2).

``mod prism1 id  5+ coef dx dy dz funcfile transform  0  n A1 ..`` sends a ray that hits the
surface on in the direction (dx, dy, dz) (expressions of the function file, in its
coordinates; need not be unit) with the coefficient ``coef``; prism2 (and direct1, its other
name in the reference) has two such redirections whose results add. The surface itself
neither reflects nor transmits anything else. As in Radiance:

- an ordinary ray sees DxA = DyA = DzA = 0; a shadow ray aimed at a light source through the
  surface sees (DxA, DyA, DzA) = the unit direction to that source (function coordinates), so
  a function can aim such rays exactly at the source;
- a coefficient <= 0, or an invalid direction (zero length, or NaN: Radiance's "compute
  error"), redirects nothing;
- the function's variables are those of the hit (Dx.. the arriving direction, Nx.. the
  surface's front normal, not turned to the ray, Rdot = -D.N, T its distance);
- virtual light sources are made from the redirection at the centre of each planar prism
  surface (``daylum.lights.virtual``).
"""

from __future__ import annotations

import numpy as np

from daylum.core.rng import Dim, uniform
from daylum.errors import CalError, SceneError
from daylum.geometry.hits import offset_origins
from daylum.materials import kinds
from daylum.materials.families import SPECULAR, Family
from daylum.modifiers.base import (
    cal_program,
    file_arg,
    rargs,
    ray_env,
    to_local,
    transform,
    vector_to_world,
)
from daylum.modifiers.data import guarded
from daylum.modifiers.frames import to_local as inst_local
from daylum.modifiers.frames import to_world as inst_world

#: Radiance's FTINY: coefficients at or below it redirect nothing
FTINY = 1e-6


class PrismMaterial:
    """One prism1/prism2/direct1 material, compiled (``nredirect`` = 1 or 2)."""

    def __init__(self, mod):
        p = mod.prim
        self.mod = mod
        self.type = p.type
        self.nredirect = 1 if p.type == "prism1" else 2
        nfix = 4 * self.nredirect + 1
        if len(p.sargs) < nfix:
            raise SceneError(f"{p.type} '{p.id}' needs {nfix} or more string arguments "
                             f"({'coef dx dy dz ' * self.nredirect}funcfile [transform]), "
                             f"got {len(p.sargs)}", p.file, p.line)
        self.rargs = rargs(mod)
        self.prog = cal_program(mod, file_arg(mod, 0))
        self.xf = transform(mod, nfix)
        self.exprs = []
        for k in range(self.nredirect):
            words = p.sargs[4 * k:4 * k + 4]
            try:
                self.exprs.append([self.prog.evaluator(w, nan="keep") for w in words])
            except CalError as err:
                raise SceneError(f"{p.type} '{p.id}': {err}", p.file, p.line) from None

    def redirect(self, k: int, P, D, N, T, target=None, frame=None):
        """Redirection k at hits: (coef (n,), unit world directions (n, 3), ok (n,) bool).

        P, D, N (n, 3) world hit points, arriving unit directions, front normals; T (n,)
        distances; target (n, 3) unit world directions to the light source a shadow ray aims
        at (None: ordinary rays, DxA = 0); frame : (M, M^-1, scale) of an instance or None.
        """

        n = len(D)
        tg = np.zeros((n, 3)) if target is None else np.asarray(target, float)
        if frame is not None:
            P, D, N, T = inst_local(frame, P, D, N, T)
            if target is not None:
                tg = tg @ frame[1][:3, :3].T * frame[2]
        env = to_local(ray_env(P, D, N, T), self.xf)
        if self.xf is not None and target is not None:
            tg = tg @ self.xf.inverse[:3, :3].T * self.xf.scale
        env.update(DxA=tg[:, 0], DyA=tg[:, 1], DzA=tg[:, 2])
        ev = self.exprs[k]
        vals = [np.broadcast_to(np.asarray(guarded(self.mod, e, env, self.rargs, n), float),
                                (n,)) for e in ev]
        coef = np.array(vals[0], float)
        d = vector_to_world(np.column_stack(vals[1:]), self.xf)
        if frame is not None:
            d = inst_world(frame, d)
        ln = np.linalg.norm(d, axis=1)
        ok = (coef > FTINY) & (ln > 0) & np.isfinite(ln) & np.isfinite(coef)
        d = np.where(ok[:, None], d / np.where(ln > 0, ln, 1.0)[:, None], 0.0)
        return np.where(ok, coef, 0.0), d, ok


def compile_params(mod) -> dict:
    """Material-table row fields of a prism material."""
    return {"prism": PrismMaterial(mod), "color": np.ones(3)}


class _Prism(Family):
    """The ray goes on redirected.

    Radiance adds the light of both redirections of a prism2 (each times its coefficient); a
    path tracer follows one, chosen with probability proportional to its coefficient, and
    carries the sum of the coefficients as its weight (unbiased, the same mean). Ordinary rays
    see DxA = DyA = DzA = 0 (``daylum.materials.prism``). The event is specular: right after a
    diffuse or glossy event the path remembers the surface, redirection and the side of the
    plane the diffuse point lies on (state ``vm``, ``daylum.lights.planar.side_key``), so that
    the sun reached through it, already counted by a virtual sun usable on that side
    (``daylum.lights.virtual``), is not counted again; and likewise a local source when the
    arriving direction points into its virtual source (``daylum.lights.virtual_prism``).
    """

    name, kind, event = "prism", kinds.PRISM, SPECULAR

    def compile(self, builder, mod) -> dict:
        return compile_params(mod)

    def shade(self, b, i) -> None:
        S, H, m, new = b.S, b.H, b.m, b.new
        mats = b.ctx.mats
        nsurf = len(b.ctx.geom.surfaces)
        mm = m[i]
        surf = H.surf[i]
        si = getattr(mats, "surf_inst", None)
        fidx = si[surf] if si is not None else np.full(len(i), -1)
        coefs = np.zeros((len(i), 2))
        dirs = np.zeros((len(i), 2, 3))
        for mid in np.unique(mm):
            pr = mats.prisms[int(mid)]
            for f in np.unique(fidx[mm == mid]):
                sel = np.flatnonzero((mm == mid) & (fidx == f))
                j = i[sel]
                frame = mats.inst_frames[f] if f >= 0 else None
                for k in range(pr.nredirect):
                    c, d, _ = pr.redirect(k, H.P[j], S.d[j], H.N[j], H.t[j], frame=frame)
                    coefs[sel, k] = c
                    dirs[sel, k] = d
        tot = coefs.sum(axis=1)
        u = uniform(S.vkey[i], Dim.REDIRECT)
        k = (u * tot >= coefs[:, 0]).astype(int)
        d = dirs[np.arange(len(i)), k]
        ok = tot > 0
        new.beta[i] = S.beta[i] * tot[:, None]
        new.d[i] = np.where(ok[:, None], d, S.d[i])
        new.o[i] = offset_origins(H.P[i], H.N[i], H.eps[i], new.d[i])
        # one redirection after a diffuse/glossy event: tagged with the key of this surface,
        # redirection and the side of its plane the diffuse point (S.prev) lies on (a virtual
        # sun usable on that side has that key and counts the sun reached this way), and with
        # the number of a local source's virtual source the arriving direction points into
        # (which counts that source reached this way); elsewhere the path alone carries it
        side = np.einsum("ij,ij->i", S.prev[i] - H.P[i], H.N[i])
        key = surf + k * nsurf + np.where(side > 0, 2 * nsurf, 0)
        single = ~S.delta[i] & (S.vm[i] == -1)
        tag = np.full(len(i), -2)
        if np.any(single):
            js = np.flatnonzero(single)
            tag[js] = b.virtual_tag(S.prev[i[js]], S.d[i[js]], key[js])
        new.vm[i] = tag
        new.delta[i] = True
        new.prev[i] = H.P[i]
        b.keep[i] = ok


FAMILY = _Prism()
