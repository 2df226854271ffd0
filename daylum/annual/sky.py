"""The sky of every hour of a weather file, as daylight-coefficient vectors and a sun.

Each hour is ``gendaylit month day hour -W DNI DHI -a lat -o lon -m mer -g rho`` (daylum's
own gendaylit, ``daylum.sky.gendaylit``: Perez all-weather sky, gendaylit's classic sun
position, its default dew point): a sky brightness (``perezlum.cal``, blended into the
ground's below the horizon) and a sun disc of 0.533 deg. For the coefficients the sky is
the mean radiance over each bin of a ``daylum.trace.basis.SkyBins`` (k x k directions per
bin); the sun is its direction and its direct-normal illuminance (lux), and, for the sun's
interreflected light, the same energy spread over the coarse bin it falls in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from daylum.sky import perez_model as pm
from daylum.sky.gendaylit import (
    WHITE_EFFICACY,
    GendaylitOptions,
    compute_gendaylit,
    format_gendaylit,
)
from daylum.sky.options import When

SUN_OMEGA = 2 * math.pi * (1 - math.cos(math.radians(pm.HALF_SUN_ANGLE)))


@dataclass
class HourlySkies:
    """Skies of h hours: up (h,) bool (gendaylit prints a sky, not its zero sky), sky (h, nb)
    float32 mean radiance per bin (W/sr/m^2), sun_dir (h, 3) unit vectors, sun_lux (h,)
    direct-normal illuminance of the sun's disc (0 when gendaylit prints a black sun),
    args (h, 10) perezlum.cal arguments (norm, ground, a..e, sun direction)."""

    up: np.ndarray
    sky: np.ndarray
    sun_dir: np.ndarray
    sun_lux: np.ndarray
    args: np.ndarray


def hour_options(weather, i: int, ground_reflectance: float = 0.2):
    """gendaylit options (``-W``) for hour i of an AnnualWeather."""

    m, d, h = int(weather.month[i]), int(weather.day[i]), float(weather.hour[i])
    dn, dh = float(weather.dni[i]), float(weather.dhi[i])
    argv = [str(m), str(d), f"{h:g}", "-W", f"{dn:g}", f"{dh:g}", "-a", f"{weather.latitude:g}",
            "-o", f"{weather.longitude:g}", "-m", f"{weather.meridian:g}",
            "-g", f"{ground_reflectance:g}"]
    return GendaylitOptions(argv=argv, when=When(month=m, day=d, hour=h), kind="W",
                            values=(dn, dh), output=0, dosun=True,
                            ground_reflectance=ground_reflectance,
                            latitude=float(weather.latitude), longitude=float(weather.longitude),
                            meridian=float(weather.meridian))


def hour_sky(weather, i: int, ground_reflectance: float = 0.2):
    """daylum's gendaylit sky (``PerezSky``) of hour i."""

    return compute_gendaylit(hour_options(weather, i, ground_reflectance))


def hour_sky_text(weather, i: int, ground_reflectance: float = 0.2) -> str:
    """Scene text of hour i: gendaylit's output with its sky and ground glows (what a
    single-sky ``daylum grid`` run of that hour uses)."""

    text = format_gendaylit(hour_sky(weather, i, ground_reflectance))
    return text + ("\nskyfunc glow sky_glow\n0\n0\n4 1 1 1 0\n\nsky_glow source sky\n0\n0\n"
                   "4 0 0 1 180\n\nskyfunc glow ground_glow\n0\n0\n4 1 1 1 0\n\n"
                   "ground_glow source ground\n0\n0\n4 0 0 -1 180\n")


def perez_radiance(args: np.ndarray, D: np.ndarray) -> np.ndarray:
    """perezlum.cal's skybright for hours args (h, 10) at directions D (k, 3): (k, h).

    The same expression as ``daylum.sky.luminance.perezlum``, for many hours at once."""
    norm, gnd, a, b, c, d, e = (args[:, j][None, :] for j in range(7))
    S = args[:, 7:10]
    cg = D @ S.T
    gamma = np.arccos(np.clip(cg, -1.0, 1.0))
    dz = D[:, 2:3]
    with np.errstate(over="ignore", invalid="ignore"):
        grad = 1 + a * np.exp(b / np.where(dz > 0.01, dz, 0.01))
        ind = np.exp(d * gamma)
        ind *= c
        ind += 1
        ind += e * cg * cg
        ind *= norm * grad
    w = (dz + 1.01) ** 20
    ind *= w
    ind += gnd
    ind /= w + 1
    return ind


#: ground rows below this Dz get the ground's brightness alone (the horizon blend weight
#: (Dz + 1.01)^20 is below 2e-8 there)
GROUND_ONLY_DZ = -0.58


def hourly_skies(weather, bins, ground_reflectance: float = 0.2, k: int = 2,
                 hours=None) -> HourlySkies:
    """The skies of the weather file's hours (or of the indices ``hours``), binned on bins
    (each bin the mean of k x k directions)."""
    idx = np.arange(len(weather.month)) if hours is None else np.asarray(hours, int)
    h = len(idx)
    up = np.zeros(h, bool)
    args = np.zeros((h, 10))
    sun_dir = np.zeros((h, 3))
    sun_lux = np.zeros(h)
    for n, i in enumerate(idx):
        if weather.dni[i] <= 0 and weather.dhi[i] <= 0:
            continue  # night, or no light: gendaylit's zero sky
        s = hour_sky(weather, int(i), ground_reflectance)
        if s.error_sky:
            continue
        up[n] = True
        args[n] = (s.diffuse_norm, s.ground, *s.coef, *s.direction)
        sun_dir[n] = s.direction
        if s.sun_printed and s.epsilon > 1:
            sun_lux[n] = WHITE_EFFICACY * s.solar * SUN_OMEGA
    sub = bins.subsamples(k)
    # bins wholly in the deep ground are the ground's brightness; the rest is evaluated
    deep = (sub[:, 2] < GROUND_ONLY_DZ).reshape(bins.n, k * k).all(axis=1)
    ev = np.flatnonzero(~deep)
    dirs = sub.reshape(bins.n, k * k, 3)[ev].reshape(-1, 3).astype(np.float32)
    sky = np.zeros((h, bins.n), np.float32)
    on = np.flatnonzero(up)
    for a in range(0, len(on), 256):
        j = on[a:a + 256]
        L = perez_radiance(args[j].astype(np.float32), dirs)  # (len(ev)*k*k, len(j))
        sky[np.ix_(j, ev)] = L.reshape(len(ev), k * k, len(j)).mean(axis=1).T
        sky[np.ix_(j, np.flatnonzero(deep))] = args[j, 1:2].astype(np.float32)
    return HourlySkies(up, sky, sun_dir, sun_lux, args)
