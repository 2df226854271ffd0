"""Radiance's dielectric and interface: refraction with Fresnel reflection and absorption.

dielectric: rtn gtn btn n hc. The transmission colour is per unit distance travelled inside
(applied as colour^distance when a ray leaves the medium); hc (Hartmann dispersion) is ignored.
interface: rtn1 gtn1 btn1 n1 rtn2 gtn2 btn2 n2, medium 1 on the front (normal) side.
"""

from __future__ import annotations

import numpy as np

from daylum.core import rows
from daylum.core.rng import Dim, uniform
from daylum.core.sampling import dot, reflect
from daylum.errors import SceneError
from daylum.materials import kinds
from daylum.materials.families import SPECULAR, Family


def compile_params(mod) -> dict:
    """Front/back colours (3,) and indices of one dielectric or interface modifier."""
    p = mod.prim
    r = p.rargs
    if p.type == "dielectric":
        if len(r) != 5:
            raise SceneError(f"dielectric '{p.id}' needs 5 real arguments, got {len(r)}",
                             p.file, p.line)
        return {"out_color": np.ones(3), "out_n": 1.0, "in_color": np.array(r[:3], float),
                "in_n": float(r[3])}
    if len(r) != 8:
        raise SceneError(f"interface '{p.id}' needs 8 real arguments, got {len(r)}",
                         p.file, p.line)
    return {"out_color": np.array(r[:3], float), "out_n": float(r[3]),
            "in_color": np.array(r[4:7], float), "in_n": float(r[7])}


def fresnel(cosi: np.ndarray, eta: np.ndarray):
    """Unpolarised Fresnel reflectance (n,) and refracted cosine (n,) (0 where total reflection).

    cosi : incidence cosines (>0); eta : n_incident / n_transmitted.
    """
    sin2t = eta * eta * (1 - cosi * cosi)
    tir = sin2t >= 1
    cost = np.sqrt(np.maximum(0, 1 - sin2t))
    rs = (eta * cosi - cost) / (eta * cosi + cost)
    rp = (cosi - eta * cost) / (cosi + eta * cost)
    R = np.where(tir, 1.0, 0.5 * (rs * rs + rp * rp))
    return R, np.where(tir, 0.0, cost)


def refract(d: np.ndarray, n: np.ndarray, eta: np.ndarray, cost: np.ndarray) -> np.ndarray:
    """Refracted directions of d through a surface with normal n facing d's origin side."""
    cosi = -dot(d, n)
    return eta[:, None] * d + (eta * cosi - cost)[:, None] * n


def shadow_step(color, out_color, n_in, n_out, D, Ng, t):
    """A shadow ray meeting a dielectric face: refracted, never reflected (as rtrace).

    color, out_color : (n, 3) colours per unit length inside and on the front side; n_in, n_out
    (n,) indices; D (n, 3) unit directions; Ng (n, 3) front normals; t (n,) length of the
    segment just travelled (inside the medium the ray leaves). Returns (T (n, 3): the Fresnel
    transmission of this face times the absorption of that segment, 0 at total internal
    reflection; D2 (n, 3) the refracted unit directions).
    """
    entering = dot(D, Ng) < 0
    n = np.where(entering[:, None], Ng, -Ng)
    eta = np.where(entering, n_out / n_in, n_in / n_out)
    cosi = np.clip(-dot(D, n), 0.0, 1.0)
    R, cost = fresnel(cosi, eta)
    d2 = refract(D, n, eta, cost)
    d2 /= np.maximum(np.linalg.norm(d2, axis=1, keepdims=True), 1e-300)
    T = np.repeat((1.0 - R)[:, None], 3, axis=1) * absorption(color, out_color, entering, t)
    return np.where((cost > 0)[:, None], T, 0.0), d2


def absorption(color, out_color, entering, t):
    """Transmittance (n, 3) of a segment of length t (n,) in the medium a ray leaves: the
    front side's colour when it enters (ones for a dielectric: air), else the inside colour,
    raised to the power t (Radiance's colours are transmissions per unit length)."""
    col = np.where(entering[:, None], out_color, color)
    return np.power(np.clip(col, 1e-12, 1.0), np.asarray(t, float)[:, None])


class _Dielectric(Family):
    """Reflected (with the Fresnel probability) or refracted; shadow rays are refracted too
    (``daylum.trace.shadow``) with the face's transmission."""

    name, kind, event = "dielectric", kinds.DIELECTRIC, SPECULAR
    refracts = True

    def compile(self, builder, mod) -> dict:
        d = compile_params(mod)
        return {"color": d["in_color"], "index": d["in_n"], "out_color": d["out_color"],
                "out_index": d["out_n"]}

    def shade(self, b, i) -> None:
        S, H, new = b.S, b.H, b.new
        mats = b.ctx.mats
        D = S.d[i]
        Ng = H.N[i]
        mm = b.m[i]
        entering = dot(D, Ng) < 0
        n = np.where(entering[:, None], Ng, -Ng)
        n_in, n_out = mats.index[mm], mats.out_index[mm]
        eta = np.where(entering, n_out / n_in, n_in / n_out)
        R, cost = fresnel(np.clip(-dot(D, n), 0, 1), eta)
        refl = uniform(S.vkey[i], Dim.DIELECTRIC) < R
        d = np.where(refl[:, None], reflect(D, n), refract(D, n, eta, cost))
        d /= rows.norm(d)[:, None]
        att = absorption(mats.color[mm], mats.out_color[mm], entering, H.t[i])
        # refraction is what shadow rays follow too: the last vertex's MIS state stays, with
        # the direction that left it (a reflection is specular); read before the lanes' new
        # direction is written (``new`` shares S's arrays)
        S.record_bend(new, i, refl)
        b.go_on(i, d, S.beta[i] * att, Ng)
        new.delta[i[refl]] = True
        new.vm[i] = -2
        new.prev[i[refl]] = H.P[i[refl]]

    def shadow_pass(self, mats, m, D, N, P, t, colours):
        return np.ones((len(m), 3))  # replaced by ``shadow_refract``

    def shadow_refract(self, mats, m, D, N, t):
        """Transmission (k, 3) and refracted directions (k, 3) of shadow rays at the faces."""
        return shadow_step(mats.color[m], mats.out_color[m], mats.index[m], mats.out_index[m],
                           D, N, t)

    def see_through(self, mats, m: int) -> bool:
        return True


FAMILY = _Dielectric()
