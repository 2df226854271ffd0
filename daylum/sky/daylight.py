"""The CIE overcast sky that daylight factors are defined under, with its outside illuminance.

DF = E_in / E_out * 100, E_out the illuminance on an unobstructed horizontal plane under the
same sky. For the CIE overcast (Moon & Spencer) sky L(theta) = Lz (1 + 2 cos theta) / 3 the
integral over the hemisphere is exactly E_out = 7 pi Lz / 9, so no outside sensor is traced.
"""

from __future__ import annotations

import dataclasses
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import daylum.scene
from daylum.errors import UsageError


class _RangeError(UsageError, ValueError):
    """A value out of range: a usage error on the command line, a ValueError in Python."""


WHITE_EFFICACY = 179.0  # lm/W: lux = 179 * W/m^2 for a grey (white) sky

DF_SKY_ID = "daylum_df_sky"  # names used in the scene text, unlikely to clash with a scene's


@dataclass(frozen=True)
class DaylightFactorSky:
    """Scene text of the daylight-factor sky and the numbers a DF needs."""

    text: str  # brightfunc + sky and ground glows/sources, Radiance scene text
    outside_lux: float  # unobstructed horizontal illuminance from the sky hemisphere (lux)
    outside_irradiance: float  # the same in W/m^2 (Radiance units, = outside_lux / 179)
    zenith_radiance: float  # W/sr/m^2
    ground_radiance: float  # W/sr/m^2 of the ground glow below the horizon


def daylight_factor_sky(outside_lux: float = 10000.0,
                        ground_reflectance: float = 0.2) -> DaylightFactorSky:
    """CIE overcast sky giving ``outside_lux`` on the unobstructed horizontal plane, plus a
    ground glow of radiance ground_reflectance * E_out / pi below the horizon.

    ``outside_lux`` only scales everything (a DF does not depend on it); the ground is lit by
    the sky alone (an overcast sky has no sun). The text defines the modifier
    ``daylum_df_skyfunc`` and the sources ``daylum_df_sky`` (upper hemisphere) and
    ``daylum_df_ground`` (lower hemisphere), both glows with maxrad 0 as in Radiance practice.
    """
    if not outside_lux > 0:
        raise _RangeError(f"the outside illuminance must be positive lux, got {outside_lux}")
    if not 0 <= ground_reflectance <= 1:
        raise _RangeError("--ground-reflectance is between 0 and 1, got "
                          f"{ground_reflectance}")
    e_out = outside_lux / WHITE_EFFICACY
    lz = e_out * 9.0 / (7.0 * math.pi)
    lg = ground_reflectance * e_out / math.pi
    text = "\n".join([
        f"# daylum daylight-factor sky: CIE overcast, E_out = 7*pi*Lz/9 = {outside_lux:g} lux,",
        f"# zenith luminance {lz * WHITE_EFFICACY:.3f} cd/m2, ground reflectance "
        f"{ground_reflectance:g}",
        "",
        "void brightfunc daylum_df_skyfunc",
        "2 overcast ciestd.cal",
        "0",
        f"2 {lz:.9e} {lg:.9e}",
        "",
        "daylum_df_skyfunc glow daylum_df_sky_glow",
        "0",
        "0",
        "4 1 1 1 0",
        "",
        f"daylum_df_sky_glow source {DF_SKY_ID}",
        "0",
        "0",
        "4 0 0 1 180",
        "",
        "daylum_df_skyfunc glow daylum_df_ground_glow",
        "0",
        "0",
        "4 1 1 1 0",
        "",
        "daylum_df_ground_glow source daylum_df_ground",
        "0",
        "0",
        "4 0 0 -1 180",
        "",
    ])
    return DaylightFactorSky(text, float(outside_lux), e_out, lz, lg)


def daylight_factor_scene(paths, *, allow_exec: bool = False, search_path=None,
                          outside_lux: float = 10000.0, ground_reflectance: float = 0.2):
    """Load scene files for a daylight-factor run: (scene, DaylightFactorSky, notes).

    The files are loaded together with the DF sky; every distant ``source`` of the files (their
    sky, ground glow and sun) is left out, and each one left out is named in ``notes`` (for the
    command to print). Emitting geometry (luminaires) is kept, and a note says it adds to E_in.
    """
    df = daylight_factor_sky(outside_lux, ground_reflectance)
    with tempfile.TemporaryDirectory(prefix="daylum-df-") as tmp:
        sky_file = Path(tmp) / "daylight_factor_sky.rad"
        sky_file.write_text(df.text)
        full = daylum.scene.load(*paths, sky_file, allow_exec=allow_exec,
                                 search_path=search_path)
    notes, kept = [], []
    emitters = 0
    for s in full.surfaces:
        ours = str(s.prim.file) == str(sky_file)
        if s.prim.type == "source" and not ours:
            notes.append(f"{s.prim.file}:{s.prim.line}: --daylight-factor ignores source "
                         f"'{s.prim.id}' (the scene's own sky, ground or sun)")
            continue
        if not ours and s.modifier is not None and any(
                m.type in ("light", "glow", "spotlight") for m in s.modifier.chain()):
            emitters += 1
        kept.append(s)
    if emitters:
        notes.append(f"{emitters} light-emitting surfaces of the scene are kept: their light "
                     "adds to the inside illuminance of the daylight factor")
    surfaces = tuple(dataclasses.replace(s, index=i) for i, s in enumerate(kept))
    scene = dataclasses.replace(full, surfaces=surfaces)
    return scene, df, notes


def daylight_factor_summary(df_percent, df_stderr, seconds: float, outside_lux: float) -> str:
    """One line: sensors, mean/min/max DF %, uniformity, rms relative error, time."""
    n = len(df_percent)
    mean = float(np.mean(df_percent)) if n else 0.0
    lo = float(np.min(df_percent)) if n else 0.0
    hi = float(np.max(df_percent)) if n else 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(df_percent > 0, df_stderr / np.maximum(df_percent, 1e-300), 0.0)
    err = float(np.sqrt(np.mean(rel**2))) if n else 0.0
    return (f"daylum grid: daylight factor (CIE overcast sky, E_out {outside_lux:g} lux): "
            f"{n} sensors, mean {mean:.2f} %, min {lo:.2f} %, max {hi:.2f} %, uniformity "
            f"{lo / mean if mean > 0 else 0.0:.2f}, est. error {100 * err:.2f}% (rms rel. std. "
            f"error), {seconds:.1f} s")
