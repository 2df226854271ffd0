"""Function- and data-driven materials: plasfunc, metfunc, transfunc, plasdata, metdata,
transdata and BRTDfunc.

Each becomes a material-table row of kind ``kinds.FUNC`` holding a :class:`FuncMaterial`;
at the hits the tracer asks :func:`lobes` for a BSDF object with the interface of
``daylum.materials.ward.Lobes`` (``eval(wi, sel)`` -> (f |cos| (k, 3), pdf (k,)),
``sample(u0, u1, u2)``). The BSDF is Lambertian diffuse reflection/transmission plus the
directional part given by the function (or data) of the direction towards the light, in the
material's coordinates (xform arguments after the function file):

- plasfunc/plasdata: rdiff = colour (1 - spec), specular spec * refl(l), uncoloured;
- metfunc/metdata: the same with the specular part coloured by the material colour;
- transfunc/transdata: trans' = trans (1 - spec), tspec' = trans' tspec, diffuse transmission
  colour (trans' - tspec'), diffuse reflection colour (1 - trans' - spec); directional
  reflection spec * f(l), transmission tspec' * colour * f(l);
- BRTDfunc: mirror reflection and straight transmission coefficients from expressions, front
  or back diffuse reflection (by the side hit), diffuse transmission, and the rbrtd/gbrtd/bbrtd
  functions of l for the directional part on both sides; functions see the unturned normal
  (Nx..) while NxP/RdotP are turned to the ray's side; CrP.. hold the pattern colour.

Radiance counts the directional part for light from sources only; daylum uses it as a full
BSDF (sampled cosine-weighted), which gives the same direct light (checked against rtrace
-ab 0) and also lets interreflected light see it.
"""

from __future__ import annotations

import numpy as np

from daylum.core.sampling import dot, frame, normalize
from daylum.core.units import RGB_Y_WEIGHTS as LUM
from daylum.materials import kinds
from daylum.materials.ashik import AshikMaterial
from daylum.materials.bsdf import data_form, refuse
from daylum.materials.families import LOBES, Family
from daylum.materials.klems import KlemsMaterial
from daylum.materials.wgmd import WGMDMaterial
from daylum.modifiers.base import (
    cal_program,
    data_program,
    fail,
    file_arg,
    rargs,
    ray_env,
    to_local,
    transform,
)
from daylum.modifiers.data import guarded, load_grid
from daylum.modifiers.patterns import PatternChain

TYPES = ("plasfunc", "metfunc", "transfunc", "plasdata", "metdata", "transdata", "BRTDfunc")


class FuncMaterial:
    """One function/data material, compiled."""

    def __init__(self, mod):
        p = mod.prim
        t = p.type
        self.mod = mod
        self.type = t
        self.rargs = rargs(mod)
        r = self.rargs
        if t == "BRTDfunc":
            if len(p.sargs) < 10 or len(r) < 9:
                raise fail(mod, "needs 10+ string and 9+ real arguments")
            self.prog = cal_program(mod, file_arg(mod, 0))
            self.refl = [self.prog.evaluator(e) for e in p.sargs[0:3]]
            self.trns = [self.prog.evaluator(e) for e in p.sargs[3:6]]
            names = p.sargs[6:9]
            self.brtd = None if all(x == "0" for x in names) else \
                [self.prog.function(f) for f in names]
            self.xf = transform(mod, 10)
            self.fdif, self.bdif, self.tdif = (np.array(r[k:k + 3]) for k in (0, 3, 6))
            return
        need = 6 if t.startswith("trans") else 4
        if len(r) < need:
            raise fail(mod, f"needs {need} or more real arguments")
        self.color = np.array(r[:3])
        self.spec = r[3]
        if t.startswith("trans"):
            self.trans = r[4] * (1.0 - self.spec)
            self.tspec = self.trans * r[5]
        else:
            self.trans = self.tspec = 0.0
        self.metal = t.startswith("met")
        if t.endswith("func"):
            if len(p.sargs) < 2:
                raise fail(mod, "needs 2 or more string arguments")
            self.prog = cal_program(mod, file_arg(mod, 0))
            self.func = self.prog.function(p.sargs[0])
            self.grid = None
            self.xf = transform(mod, 2)
        else:
            if len(p.sargs) < 4:
                raise fail(mod, "needs 4 or more string arguments")
            self.grid = load_grid(mod, file_arg(mod, 0))
            nd = self.grid.ndim
            self.prog = data_program(mod, file_arg(mod, 1), 3, nd, functions=True)
            self.func = self.prog.function(p.sargs[0])
            self.coords = [self.prog.function(x) for x in p.sargs[3:3 + nd]]
            self.xf = transform(mod, 3 + nd)

    @staticmethod
    def make_lobes(mats, fms, mm, P, D, Ng, n, col, T, surf):
        """The BSDF of plasfunc ... BRTDfunc materials mm at k hits."""
        return FuncLobes(fms, mm, P, D, Ng, n, col)

    def directional(self, env: dict, wi: np.ndarray) -> np.ndarray:
        """Directional function values (k, 3) (before spec/colour factors) for light
        directions wi (k, 3, world) at lanes env (world variables)."""
        loc = to_local(env, self.xf)
        lv = wi if self.xf is None else normalize(wi @ self.xf.inverse[:3, :3].T)
        x, y, z = lv[:, 0], lv[:, 1], lv[:, 2]
        m = self.mod
        # Radiance's arguments: the light direction and the source's solid angle (0 here:
        # daylum evaluates the function for single directions); data functions get the datum
        # first. Functions naming fewer arguments ignore the rest.
        w = np.zeros(len(x))
        if self.type == "BRTDfunc":
            return np.column_stack([guarded(m, f, loc, self.rargs, x, y, z, w)
                                    for f in self.brtd])
        if self.grid is None:
            v = guarded(m, self.func, loc, self.rargs, x, y, z, w)
        else:
            c = [guarded(m, f, loc, self.rargs, x, y, z, w) for f in self.coords]
            v = guarded(m, self.func, loc, self.rargs, self.grid(*c), x, y, z, w)
        return np.repeat(np.asarray(v, float).reshape(-1, 1), 3, axis=1)


def compile_params(mod) -> dict:
    """Material-table row fields of a function/data material."""
    fm = FuncMaterial(mod)
    return {"funcmat": fm, "color": getattr(fm, "color", np.ones(3))}


class FuncLobes:
    """BSDF of function materials at k hits (interface of ward.Lobes)."""

    def __init__(self, fms, mm, P, D, Ng, n, col):
        k = len(D)
        self.n = n
        self.wo = -D
        self.cd = np.zeros((k, 3))
        self.ctd = np.zeros((k, 3))
        self.ks = np.zeros((k, 3))       # directional reflection factor
        self.kt = np.zeros((k, 3))       # directional transmission factor
        self.cs = np.zeros((k, 3))       # mirror reflection (BRTDfunc)
        self.cts = np.zeros((k, 3))      # straight transmission (BRTDfunc)
        self.groups = []
        T = np.full(k, 1.0)
        for mid in np.unique(mm):
            sel = np.flatnonzero(mm == mid)
            fm = fms[mid]
            c = col[sel]
            if fm.type == "BRTDfunc":
                env = ray_env(P[sel], D[sel], Ng[sel], T[sel])
                env.update(NxP=n[sel, 0], NyP=n[sel, 1], NzP=n[sel, 2],
                           RdotP=-dot(D[sel], n[sel]), CrP=c[:, 0], CgP=c[:, 1], CbP=c[:, 2])
                loc = to_local(env, fm.xf)
                front = dot(D[sel], Ng[sel]) < 0
                self.cd[sel] = np.where(front[:, None], fm.fdif, fm.bdif) * c
                self.ctd[sel] = fm.tdif * c
                self.cs[sel] = np.column_stack(
                    [np.broadcast_to(guarded(fm.mod, e, loc, fm.rargs), (len(sel),))
                     for e in fm.refl])
                self.cts[sel] = np.column_stack(
                    [np.broadcast_to(guarded(fm.mod, e, loc, fm.rargs), (len(sel),))
                     for e in fm.trns])
                if fm.brtd is not None:
                    self.ks[sel] = 1.0
                    self.kt[sel] = 1.0
            else:
                env = ray_env(P[sel], D[sel], n[sel], T[sel])
                env.update(CrP=c[:, 0], CgP=c[:, 1], CbP=c[:, 2])
                self.cd[sel] = c * (1.0 - fm.trans - fm.spec)
                self.ctd[sel] = c * (fm.trans - fm.tspec)
                self.ks[sel] = c * fm.spec if fm.metal else fm.spec
                self.kt[sel] = c * fm.tspec
            self.groups.append((sel, fm, env))
        self.rows = np.empty(k, np.int64)
        self.which = np.empty(k, np.int64)
        for g, (sel, _, _) in enumerate(self.groups):
            self.which[sel] = g
            self.rows[sel] = np.arange(len(sel))
        wd = np.column_stack([(self.cd + self.ks) @ LUM, (self.ctd + self.kt) @ LUM,
                              self.cs @ LUM, self.cts @ LUM])
        wd = np.maximum(wd, 0.0)
        tot = wd.sum(axis=1)
        self.alive = tot > 1e-9
        self.prob = wd / np.where(tot > 0, tot, 1.0)[:, None]

    def _directional(self, wi, lanes):
        out = np.zeros((len(lanes), 3))
        for g, (sel, fm, env) in enumerate(self.groups):
            if fm.type == "BRTDfunc" and fm.brtd is None:
                continue
            j = np.flatnonzero(self.which[lanes] == g)
            if len(j) == 0:
                continue
            r = self.rows[lanes[j]]
            sub = {key: (v[r] if isinstance(v, np.ndarray) and v.shape[:1] == (len(sel),)
                         else v) for key, v in env.items()}
            out[j] = fm.directional(sub, wi[j])
        return out

    def eval(self, wi, sel=None):
        """f |cos| (k, 3) and pdf (k,) for directions wi at lanes sel (all if None)."""
        lanes = np.arange(len(self.n)) if sel is None else np.asarray(sel)
        n = self.n[lanes]
        cosi = dot(n, wi)
        up = cosi > 0
        acos = np.abs(cosi)
        fd = np.where(up[:, None], self.cd[lanes], self.ctd[lanes]) / np.pi
        kdir = np.where(up[:, None], self.ks[lanes], self.kt[lanes])
        fc = fd * acos[:, None]
        need = np.flatnonzero(np.any(kdir != 0, axis=1) & (acos > 0))
        if len(need):
            fs = self._directional(wi[need], lanes[need])
            fc[need] += kdir[need] * fs * acos[need, None]
        p = self.prob[lanes]
        pdf = np.where(up, p[:, 0], p[:, 1]) * acos / np.pi
        return fc, pdf

    def sample(self, u0, u1, u2):
        """One event per lane: cosine-weighted on the chosen side, or a delta event."""
        c = np.cumsum(self.prob, axis=1)
        ev = (u0[:, None] >= c[:, :3]).sum(axis=1)
        t, s = frame(self.n)
        r = np.sqrt(u1)
        phi = 2 * np.pi * u2
        z = np.sqrt(np.maximum(0.0, 1 - u1))
        wi = (r * np.cos(phi))[:, None] * t + (r * np.sin(phi))[:, None] * s \
            + z[:, None] * self.n
        wi = np.where((ev == 1)[:, None], wi - 2 * z[:, None] * self.n, wi)
        mirror = 2 * dot(self.n, self.wo)[:, None] * self.n - self.wo
        wi = np.where((ev == 2)[:, None], mirror, wi)
        wi = np.where((ev == 3)[:, None], -self.wo, wi)
        wi = normalize(wi)
        delta = ev == 2
        passthru = ev == 3
        fc, pdf = self.eval(wi)
        with np.errstate(divide="ignore", invalid="ignore"):
            weight = fc / np.where(pdf > 0, pdf, 1.0)[:, None]
        pk = np.take_along_axis(self.prob, np.minimum(ev, 3)[:, None], axis=1)[:, 0]
        pk = np.where(pk > 0, pk, 1.0)
        dw = np.where(delta[:, None], self.cs, self.cts) / pk[:, None]
        special = delta | passthru
        weight = np.where(special[:, None], dw, weight)
        pdf = np.where(special, 0.0, pdf)
        ok = self.alive & (special | (pdf > 0)) & np.all(np.isfinite(weight), axis=1)
        weight = np.where(ok[:, None], weight, 0.0)
        return wi, weight, pdf, delta, passthru, ok



def compile_material(mod) -> dict:
    """Material-table row fields of a function/data material, ashik2, a Klems BSDF or
    WGMDfunc (kind FUNC; the material object in ``funcmat``)."""
    t = mod.prim.type
    if t in ("BSDF", "aBSDF"):
        if data_form(file_arg(mod, 0)).startswith("Klems"):
            fm = KlemsMaterial(mod)
            return {"funcmat": fm, "color": fm.color}
        refuse(mod)
    if t == "WGMDfunc":
        fm = WGMDMaterial(mod)   # evaluates its own modifiers (unturned normal, per component)
        return {"funcmat": fm, "color": fm.color, "chain": PatternChain([])}
    if t == "ashik2":
        fm = AshikMaterial(mod)
        return {"funcmat": fm, "color": fm.color}
    return compile_params(mod)


def lobes(mats, mm, i, H, D, n, col):
    """BSDF at hits i (materials mm, ray dirs D, shading normals n, colours col): each
    material object's ``make_lobes``, behind one router when a slice holds several kinds."""
    fms = mats.funcmats
    P, Ng, T, surf = H.P[i], H.N[i], H.t[i], H.surf[i]
    cls = np.array([type(fms[x]).__name__ for x in mm])
    names = np.unique(cls)

    def make(a):
        return type(fms[mm[a[0]]]).make_lobes(mats, fms, mm[a], P[a], D[a], Ng[a], n[a],
                                               col[a], T[a], surf[a])

    if len(names) == 1:
        return make(np.arange(len(mm)))
    return _Router([(a, make(a)) for a in (np.flatnonzero(cls == c) for c in names)], len(mm))


class _Router:
    """Several lobe objects over disjoint lanes, seen as one."""

    def __init__(self, parts, k):
        self.parts = parts
        self.k = k
        self.where = np.empty(k, np.int64)
        self.row = np.empty(k, np.int64)
        for p, (lanes, _) in enumerate(parts):
            self.where[lanes] = p
            self.row[lanes] = np.arange(len(lanes))

    def eval(self, wi, sel=None):
        L = np.arange(self.k) if sel is None else np.asarray(sel)
        fc = np.zeros((len(L), 3))
        pdf = np.zeros(len(L))
        for p, (_, lob) in enumerate(self.parts):
            j = np.flatnonzero(self.where[L] == p)
            if len(j):
                fc[j], pdf[j] = lob.eval(wi[j], self.row[L[j]])
        return fc, pdf

    def sample(self, u0, u1, u2):
        out = [np.zeros((self.k, 3)), np.zeros((self.k, 3)), np.zeros(self.k),
               np.zeros(self.k, bool), np.zeros(self.k, bool), np.zeros(self.k, bool)]
        for lanes, lob in self.parts:
            res = lob.sample(u0[lanes], u1[lanes], u2[lanes])
            for o, r in zip(out, res):
                o[lanes] = r
        return tuple(out)


class _Functional(Family):
    """Function and data materials (plasfunc ... BRTDfunc), ashik2, Klems BSDFs, WGMDfunc:
    each material object brings its lobes (``make_lobes``) and, where shadow rays pass it,
    its straight transmission (``shadow_pass``)."""

    name, kind, event = "function", kinds.FUNC, LOBES

    def compile(self, builder, mod) -> dict:
        return compile_material(mod)

    def lobes(self, mats, mm, i, H, D, n, col):
        return lobes(mats, mm, i, H, D, n, col)

    def shadow_pass(self, mats, m, D, N, P, t, colours):
        """aBSDF's through part and WGMDfunc's smooth transmission (their ``shadow_pass``),
        BRTDfunc's straight transmission expressions (rtrace lets shadow rays through with
        them; negative values clip to 0); transfunc and transdata block shadow rays in
        rtrace, and so they do here."""
        T = np.zeros((len(m), 3))
        if P is None:
            return T
        for mid in np.unique(m):
            fm = mats.funcmats.get(int(mid))
            j = np.flatnonzero(m == mid)
            sp = getattr(fm, "shadow_pass", None)
            n = np.where((dot(D[j], N[j]) < 0)[:, None], N[j], -N[j])
            if sp is not None:
                T[j] = sp(P[j], D[j], N[j], t[j])
                if getattr(fm, "shadow_patterned", False):
                    T[j] *= colours(j, n)
            elif getattr(fm, "type", "") == "BRTDfunc":
                lob = FuncLobes(mats.funcmats, np.full(len(j), mid), P[j], D[j], N[j], n,
                                colours(j, n))
                T[j] = np.maximum(lob.cts, 0.0)
        return T

    def diffuses_through(self, mats, m: int) -> bool:
        return bool(getattr(mats.funcmats.get(int(m)), "scatters_through", False))


FAMILY = _Functional()
