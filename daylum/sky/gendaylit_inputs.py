"""gendaylit's inputs -> sky clearness, brightness and direct/diffuse irradiance.

One step per input kind (``-P``, ``-L``, and ``-W``/``-G``/``-E``), over the ``Atmosphere`` of
one sky: its zenith angle, precipitable water, the eccentricity factor, and gendaylit's checks
of the values (warnings, and ``ErrorSky`` where gendaylit prints its zero sky). Used by
``daylum.sky.gendaylit.compute_gendaylit``.
"""

from __future__ import annotations

import math

from daylum.sky import perez_model as pm
from daylum.sky.sun import DEG


class ErrorSky(Exception):
    """gendaylit prints its zero sky (the reason is in the warnings)."""


class Atmosphere:
    """gendaylit's state for one sky: the zenith angle (clamped to 90 degrees the first time the
    air mass is asked for below the horizon), precipitable water, the eccentricity factor, and
    its checks of the input values. Warnings go to ``warns``; ``ErrorSky`` where gendaylit
    prints its zero sky."""

    def __init__(self, dew_point: float, alt: float, daynumber: float, warns: list[str]):
        self.alt = alt
        self.zen_deg = 90 - alt * (180 / math.pi)
        self.water = math.exp(0.07 * dew_point - 0.075)
        self.ecc = pm.eccentricity(daynumber)
        self.warns = warns

    def zrad(self) -> float:
        return self.zen_deg * DEG

    def mass(self) -> float:
        if self.zen_deg > 90:
            self.warns.append("Warning: air mass has reached the maximal value")
            self.zen_deg = 90.0
        return pm.air_mass(self.zen_deg)

    @staticmethod
    def clamp(eps, dl):
        if eps < pm.CLEARNESS_MIN:
            eps = pm.CLEARNESS_MIN
        if eps > pm.CLEARNESS_MAX:
            eps = pm.CLEARNESS_MAX - 0.001
        return eps, min(max(dl, pm.BRIGHTNESS_MIN), pm.BRIGHTNESS_MAX)

    def check(self, dn, dh, what, limit):
        """gendaylit's checks of direct/diffuse values (what: irradiance or illuminance)."""
        warns = self.warns
        if dn < 0:
            warns.append(f"Warning: direct {what} < 0. Using 0.0")
            dn = 0.0
        if dh < 0:
            warns.append(f"Warning: diffuse {what} < 0. Using 0.0")
            dh = 0.0
        if dn + dh == 0 and self.alt > 0:
            warns.append(f"Warning: zero {what} at sun altitude > 0, printing error sky")
            raise ErrorSky
        if dn > limit:
            warns.append(f"Warning: direct {what} exceeds solar constant")
            raise ErrorSky
        return dn, dh

    def check_irr(self, dn, dh):
        return self.check(dn, dh, "irradiance", pm.SOLAR_CONSTANT)

    def check_ill(self, dn, dh):
        return self.check(dn, dh, "illuminance", pm.SOLAR_CONSTANT_LUX)

    def diff_eff(self, eps, dl):
        if math.isnan(eps):  # no light at all with the sun down: 0/0 clearness
            return 1.0
        eps, dl = self.clamp(eps, dl)
        v = pm.diffuse_efficacy(eps, dl, self.zrad(), self.water)
        if v is None:
            self.warns.append(
                f"Warning: sky clearness (= {eps:.3f}) too high, printing error sky"
            )
            raise ErrorSky
        return v

    def dir_eff(self, eps, dl):
        return pm.direct_efficacy(eps, dl, self.zrad(), self.water)

    def from_irradiance(self, dn, dh):
        dl = dh * self.mass() / (pm.SOLAR_CONSTANT * self.ecc)
        eps = pm.clearness(dh, dn, self.zrad())
        return self.clamp(eps, dl)


def from_perez(at: Atmosphere, vals):
    """-P: clearness and brightness given; (eps, delta, direct-normal, diffuse) irradiance."""
    eps, dl = at.clamp(*vals)
    dh = dl / at.mass() * (pm.SOLAR_CONSTANT * at.ecc)
    dn = dh * ((eps - 1) * (1 + 1.041 * at.zrad() ** 3))
    dn, dh = at.check_irr(dn, dh)
    return eps, dl, dn, dh


def from_illuminance(at: Atmosphere, vals):
    """-L: direct-normal and diffuse illuminance given; the irradiances found as gendaylit
    does, by nine fixed-point steps through the luminous efficacies."""
    dn_ill, dh_ill = at.check_ill(*vals)
    dh = dh_ill * pm.SOLAR_CONSTANT / pm.SOLAR_CONSTANT_LUX
    dn = dn_ill * pm.SOLAR_CONSTANT / pm.SOLAR_CONSTANT_LUX
    eps, dl = at.from_irradiance(dn, dh)
    t1 = t2 = 0.1
    count = 0
    while (abs(dh - t1) > 10 or abs(dn - t2) > 10 or True) and count != 9:
        t1, t2 = dh, dn
        count += 1
        dh = dh_ill / at.diff_eff(eps, dl)
        de = at.dir_eff(eps, dl)
        dn = 0.0 if de < 0.1 else dn_ill / de
        eps, dl = at.from_irradiance(dn, dh)
    eps, dl = at.clamp(eps, dl)
    return eps, dl, dn, dh, dn_ill, dh_ill


def from_irradiance(at: Atmosphere, kind: str, vals, comments: list[str]):
    """-W (direct-normal, diffuse), -G (direct-horizontal, diffuse) or -E (global, split as
    Erbs; its notes go to ``comments``): (eps, delta, direct-normal, diffuse) irradiance."""
    alt = at.alt
    if kind == "E":
        dn, dh, notes = pm.erbs_split(vals[0], alt, at.ecc, at.warns)
        comments.extend(notes)
    else:
        dn, dh = vals[0], vals[1]
        if kind == "G":
            if alt <= 0:
                at.warns.append(
                    "Warning: sun altitude < 0, proceed with irradiance values of zero"
                )
                dn = dh = 0.0
            else:
                dn = dn / math.sin(alt)
    dn, dh = at.check_irr(dn, dh)
    eps, dl = at.from_irradiance(dn, dh)
    return eps, dl, dn, dh
