"""ashik2: the Ashikhmin-Shirley anisotropic material (as Radiance's ashik2).

``mod ashik2 id  4+ ux uy uz funcfile transform  0  8 dred dgrn dblu sred sgrn sblu u-power
v-power``. With F(x) = (1 - x)^5 (Schlick), n the (perturbed) normal turned to the viewer,
wo the direction to the viewer, l the direction to the light, h = normalize(l + wo):

- diffuse: colour (1 - F(n.l)) / pi (the colour modified by patterns);
- specular colour: s + (1 - s) F(n.wo), per channel;
- specular BRDF: sqrt((pu+1)(pv+1)) (n.h)^((pu (u.h)^2 + pv (v.h)^2) / (1 - (n.h)^2))
  / (8 pi (l.h) max(n.l, n.wo)), with u from the expressions (material coordinates),
  v = normalize(n x u), u = v x n.

Sampling: cosine-weighted diffuse, or the Ashikhmin-Shirley half-vector distribution
(pdf sqrt((pu+1)(pv+1)) / (2 pi) (n.h)^(pu cos^2 phi + pv sin^2 phi) / (4 h.wo)).
"""

from __future__ import annotations

import numpy as np

from daylum.core.sampling import dot, frame, normalize
from daylum.core.units import RGB_Y_WEIGHTS as LUM
from daylum.modifiers.base import fail
from daylum.modifiers.orient import Orientation


def _f5(x):
    return (1.0 - np.clip(x, 0.0, 1.0)) ** 5


class AshikMaterial:
    """One ashik2 primitive, compiled."""

    type = "ashik2"

    def __init__(self, mod):
        p = mod.prim
        if len(p.rargs) != 8:
            raise fail(mod, "needs exactly 8 real arguments")
        if len(p.sargs) < 4:
            raise fail(mod, "needs 4 or more string arguments (ux uy uz funcfile)")
        r = [float(x) for x in p.rargs]
        self.mod = mod
        self.color = np.array(r[0:3])
        self.spec = np.array(r[3:6])
        self.pu, self.pv = r[6], r[7]
        self.orient = Orientation(mod)

    @staticmethod
    def make_lobes(mats, fms, mm, P, D, Ng, n, col, T, surf):
        """The BSDF of ashik2 materials mm at k hits."""
        return AshikLobes(fms, mm, P, D, n, col, T)


class AshikLobes:
    """BSDF of ashik2 materials at k hits (interface of ward.Lobes)."""

    def __init__(self, fms, mm, P, D, n, col, T):
        k = len(D)
        self.n = n
        self.wo = -D
        self.cd = col.copy()
        self.cs = np.zeros((k, 3))
        self.pu = np.zeros(k)
        self.pv = np.zeros(k)
        u = np.zeros((k, 3))
        cosv = np.maximum(dot(n, self.wo), 0.001)
        self.cosv = cosv
        for mid in np.unique(mm):
            sel = np.flatnonzero(mm == mid)
            fm = fms[mid]
            s = fm.spec
            if s @ LUM > 1e-6:
                self.cs[sel] = s + (1 - s) * _f5(cosv[sel])[:, None]
            self.pu[sel], self.pv[sel] = fm.pu, fm.pv
            u[sel] = fm.orient.directions(P[sel], D[sel], n[sel], T[sel])
        v = np.cross(n, u)
        vn = np.linalg.norm(v, axis=1)
        bad = vn < 1e-9
        t0, s0 = frame(n)
        v = np.where(bad[:, None], s0, v / np.where(bad, 1.0, vn)[:, None])
        self.cs[bad] = 0.0                       # illegal orientation: no highlight
        self.v = v
        self.u = np.cross(v, n)
        w = np.column_stack([self.cd @ LUM, self.cs @ LUM])
        w = np.maximum(w, 0.0)
        tot = w.sum(axis=1)
        self.alive = tot > 1e-9
        self.prob = w / np.where(tot > 0, tot, 1.0)[:, None]

    def eval(self, wi, sel=None):
        L = np.arange(len(self.n)) if sel is None else np.asarray(sel)
        n, wo = self.n[L], self.wo[L]
        cosl = dot(n, wi)
        up = cosl > 0
        c = np.maximum(cosl, 0.0)
        fc = self.cd[L] * ((1 - _f5(c)) * c / np.pi)[:, None]
        h = normalize(wi + wo)
        nh = np.clip(dot(n, h), 1e-9, 1.0)
        uh, vh = dot(self.u[L], h), dot(self.v[L], h)
        pu, pv = self.pu[L], self.pv[L]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore", under="ignore"):
            e = (pu * uh * uh + pv * vh * vh) / np.maximum(1 - nh * nh, 1e-12)
            d = np.sqrt((pu + 1) * (pv + 1)) * nh ** e
            lh = np.maximum(dot(wi, h), 1e-9)
            fs = d / (8 * np.pi * lh * np.maximum(c, self.cosv[L]))
            ph = d / (2 * np.pi) / (4 * np.maximum(dot(h, wo), 1e-9))
        ok = up & np.isfinite(fs)
        fc += np.where(ok[:, None], self.cs[L] * (fs * c)[:, None], 0.0)
        p = self.prob[L]
        pdf = np.where(up, p[:, 0] * c / np.pi + p[:, 1] * np.where(ok, ph, 0.0), 0.0)
        return np.where(up[:, None], fc, 0.0), pdf

    def sample(self, u0, u1, u2):
        spec = u0 >= self.prob[:, 0]
        r = np.sqrt(u1)
        phi = 2 * np.pi * u2
        z = np.sqrt(np.maximum(0.0, 1 - u1))
        wi = (r * np.cos(phi))[:, None] * self.u + (r * np.sin(phi))[:, None] * self.v \
            + z[:, None] * self.n
        cph = np.sqrt(self.pu + 1) * np.cos(phi)
        sph = np.sqrt(self.pv + 1) * np.sin(phi)
        norm = np.sqrt(cph * cph + sph * sph)
        cph, sph = cph / norm, sph / norm
        with np.errstate(divide="ignore", over="ignore", under="ignore"):
            cth = np.power(np.maximum(u1, 1e-300),
                           1 / (self.pu * cph * cph + self.pv * sph * sph + 1))
        sth = np.sqrt(np.maximum(0.0, 1 - cth * cth))
        h = (cph * sth)[:, None] * self.u + (sph * sth)[:, None] * self.v + cth[:, None] * self.n
        refl = 2 * dot(h, self.wo)[:, None] * h - self.wo
        wi = normalize(np.where(spec[:, None], refl, wi))
        fc, pdf = self.eval(wi)
        with np.errstate(divide="ignore", invalid="ignore"):
            weight = fc / np.where(pdf > 0, pdf, 1.0)[:, None]
        k = len(u0)
        ok = self.alive & (pdf > 0) & np.all(np.isfinite(weight), axis=1)
        weight = np.where(ok[:, None], weight, 0.0)
        z = np.zeros(k, bool)
        return wi, weight, pdf, z, z.copy(), ok
