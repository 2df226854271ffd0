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

from daylum.errors import CalError, SceneError

#: Radiance's FTINY: coefficients at or below it redirect nothing
FTINY = 1e-6


class PrismMaterial:
    """One prism1/prism2/direct1 material, compiled (``nredirect`` = 1 or 2)."""

    def __init__(self, mod):
        from daylum.modifiers.base import cal_program, file_arg, rargs, transform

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
        from daylum.modifiers.base import ray_env, to_local, vector_to_world
        from daylum.modifiers.data import guarded
        from daylum.modifiers.frames import to_local as inst_local
        from daylum.modifiers.frames import to_world as inst_world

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
    from daylum.materials import kinds

    return {"kind": kinds.PRISM, "prism": PrismMaterial(mod), "color": np.ones(3)}
