"""Direct sampling of emitting cones, cups, cylinders, tubes and bubbles.

Radiance itself refuses light, illum, spotlight and glow (maxrad != 0) on cones, cups, tubes
and bubbles ("illegal material"); daylum samples them like any other source. The emitting
side is the front side, as for glow (maxrad 0) in rtrace: outward for cone, cylinder and
sphere, inward for cup, tube and bubble.

Cone family (the lateral surface of a frustum, axis p0 -> p1, radii r0 -> r1): a tangent
plane of a cone contains its whole generator line, so the generators whose front faces a
point x form one arc of azimuths, the same at every height. Points are sampled uniformly in
area over that arc only: the height by the frustum's area, the azimuth uniform in the arc of
half-width alpha. The area pdf is pi / (A alpha); A the lateral area. Inward kinds (cup,
tube) seen from outside their volume can hide part of that arc behind their own near wall,
which is tested exactly with the cone kernel of ``daylum.geometry.quadrics``.

Bubble: from inside, directions uniform over the sphere (pdf 1 / 4 pi), or over a spotlight's
beam only; from outside nothing of the inner side is visible (the near side's back hides it).
"""

from __future__ import annotations

import numpy as np

from daylum.core.sampling import dot, frame, uniform_cone
from daylum.geometry.quadrics import ConeTable

#: a hit on the source's own surface nearer than (1 - SELF_TOL) of the sampled distance hides
#: the sampled point (inward cones and cylinders seen from outside their volume)
SELF_TOL = 1e-6


class ConeFamily:
    """Lateral surface of a frustum for sampling: p0, p1 (3,), r0, r1 radii, sign +1 outward
    front (cone, cylinder) or -1 inward (cup, tube), area (m^2)."""

    def __init__(self, p0, p1, r0: float, r1: float, sign: float, area: float):
        self.p0 = np.asarray(p0, float)
        self.p1 = np.asarray(p1, float)
        ax = self.p1 - self.p0
        self.length = float(np.linalg.norm(ax))
        self.a = ax / self.length
        self.r0, self.r1 = float(r0), float(r1)
        self.k = (self.r1 - self.r0) / self.length  # dr/dh
        self.sign = float(sign)
        self.area = float(area)
        t, s = frame(self.a[None, :])
        self.t, self.s = t[0], s[0]
        self._table = None

    def arc(self, x: np.ndarray):
        """Azimuth of the arc centre (n,) and half-width alpha (n,) in [0, pi] of the front
        generators seen from points x (n, 3); alpha 0: no front visible."""
        w = x - self.p0
        hx = w @ self.a
        wp = w - hx[:, None] * self.a
        rho = np.linalg.norm(wp, axis=1)
        phx = np.arctan2(wp @ self.s, wp @ self.t)
        # outward front faces x where cos(phi - phx) > (radius of the cone at x's height) / rho
        num = self.r0 + self.k * hx
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.where(rho > 0, num / np.where(rho > 0, rho, 1.0), np.copysign(np.inf, num))
        c = np.nan_to_num(c, nan=1.0)
        a_out = np.arccos(np.clip(c, -1.0, 1.0))
        if self.sign > 0:
            return phx, a_out
        return phx + np.pi, np.pi - a_out

    def sample(self, x: np.ndarray, u1, u2):
        """Points on the front arc seen from x (n, 3): wi, dist, pdf (per sr), y, ny."""
        r0, r1 = self.r0, self.r1
        # height fraction v with density proportional to the radius (uniform area)
        v = u1 * (r0 + r1) / (r0 + np.sqrt(r0 * r0 + u1 * (r1 * r1 - r0 * r0)))
        v = np.clip(np.nan_to_num(v, nan=0.0), 0.0, 1.0)
        centre, alpha = self.arc(x)
        phi = centre + (2 * u2 - 1) * alpha
        radial = np.cos(phi)[:, None] * self.t + np.sin(phi)[:, None] * self.s
        r = r0 + (r1 - r0) * v
        y = self.p0 + (v * self.length)[:, None] * self.a + r[:, None] * radial
        ny = radial - self.k * self.a
        ny = self.sign * ny / np.linalg.norm(ny, axis=1, keepdims=True)
        vec = y - x
        d = np.linalg.norm(vec, axis=1)
        wi = vec / np.maximum(d, 1e-300)[:, None]
        pdf = self._solid_pdf(alpha, wi, d, ny)
        if self.sign < 0:
            pdf = np.where(self._hidden(x, wi, d), 0.0, pdf)
        return wi, d, pdf, y, ny

    def pdf(self, x, wi, dist, ny) -> np.ndarray:
        """Solid-angle pdf (n,) of the point at dist along wi from x (normal ny)."""
        return self._solid_pdf(self.arc(x)[1], wi, dist, ny)

    def _solid_pdf(self, alpha, wi, d, ny):
        cosl = np.abs(dot(wi, ny))
        ok = (alpha > 0) & (cosl > 1e-9)
        with np.errstate(divide="ignore", invalid="ignore"):
            p = d * d * np.pi / (self.area * np.where(ok, alpha * cosl, 1.0))
        return np.where(ok, p, 0.0)

    def _hidden(self, x, wi, d) -> np.ndarray:
        """True (n,) where the surface itself lies between x and the sampled point."""
        if self._table is None:
            self._table = ConeTable(self.p0[None], self.p1[None], [self.r0], [self.r1],
                                    [self.sign], [0])
        n = len(x)
        t = self._table.hit_pairs(x, wi, np.zeros(n, int), np.zeros(n), d * (1 - SELF_TOL))
        return np.isfinite(t)


class Bubble:
    """Inward sphere for sampling: centre c (3,), radius r; a spotlight bubble samples only
    the directions of its beam: ``axis`` (3,) unit (minus the spotlight's aim) and ``cosmax``
    the cosine of the beam's half-angle (-1: every direction)."""

    def __init__(self, c, r: float, axis=None, cosmax: float = -1.0):
        self.c = np.asarray(c, float)
        self.r = float(r)
        self.axis = np.array([0.0, 0.0, 1.0]) if axis is None else np.asarray(axis, float)
        self.cosmax = max(-1.0, min(float(cosmax), 1.0 - 1e-12))
        self.omega = 2 * np.pi * (1 - self.cosmax)

    def sample(self, x: np.ndarray, u1, u2):
        """Directions uniform in the beam (or the sphere) from inside x (n, 3); nothing from
        outside."""
        n = len(x)
        wi = uniform_cone(np.broadcast_to(self.axis, (n, 3)).copy(), np.full(n, self.cosmax),
                          u1, u2)
        f = x - self.c
        b = dot(f, wi)
        cc = dot(f, f) - self.r * self.r
        inside = cc < 0
        t = -b + np.sqrt(np.maximum(b * b - cc, 0.0))  # the far root: the one ahead
        y = x + t[:, None] * wi
        ny = (self.c - y) / self.r
        pdf = np.where(inside & (t > 0), 1 / self.omega, 0.0)
        return wi, t, pdf, y, ny

    def pdf(self, x, wi, dist, ny) -> np.ndarray:
        """Solid-angle pdf (n,): 1 / (beam solid angle) from inside, 0 outside or off it."""
        inside = ((x - self.c) ** 2).sum(axis=1) < self.r * self.r
        return np.where(inside & (wi @ self.axis >= self.cosmax), 1 / self.omega, 0.0)
