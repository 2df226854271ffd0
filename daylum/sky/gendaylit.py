"""gendaylit's Perez all-weather sky: its command line, computation and scene text.

Inputs as in gendaylit: ``-W`` direct-normal and diffuse-horizontal irradiance (W/m^2), ``-L``
the same as illuminances (lux), ``-G`` direct-horizontal and diffuse-horizontal irradiance,
``-E`` global horizontal irradiance (Erbs split), ``-P`` Perez clearness and brightness;
``-O 0|1|2`` output in visible W/sr/m^2 (179 lm/W), solar W/sr/m^2, or cd/m^2. The scene text
uses daylum's own ``daylum/lib/perezlum.cal``.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field

import numpy as np

from daylum.errors import UsageError
from daylum.sky import options as opt
from daylum.sky import perez_model as pm
from daylum.sky.gendaylit_inputs import (
    Atmosphere,
    ErrorSky,
    from_illuminance,
    from_irradiance,
    from_perez,
)
from daylum.sky.gensky import CLEAR, INTERMEDIATE, clear_f2, intermediate_f2, norm_poly
from daylum.sky.sun import DEG, classic_declination, day_of_year, sun_position

WHITE_EFFICACY = 179.0  # lm/W, Radiance's white light efficacy
DEFAULT_DEW_POINT = 10.97353115  # deg C: gives 2.0 cm precipitable water


@dataclass
class GendaylitOptions:
    """A parsed gendaylit command line."""

    argv: list[str]
    when: opt.When
    kind: str = "P"  # P W L G E
    values: tuple[float, ...] = (0.0, 0.0)
    output: int = 0
    dosun: bool = True
    cloudy: int = 0
    ground_reflectance: float = 0.2
    latitude: float = opt.DEFAULT_LATITUDE
    longitude: float = opt.DEFAULT_LONGITUDE
    meridian: float = opt.DEFAULT_MERIDIAN
    year: int | None = None
    dew_point: float = DEFAULT_DEW_POINT
    quiet: bool = False
    algorithm: str | None = None  # sun position: None as gendaylit (classic, -y michalsky)


def parse_gendaylit(argv: list[str], prog: str = "gendaylit") -> GendaylitOptions:
    """gendaylit's command line (time words are read like C's atof, without time zones)."""
    if len(argv) < 3:
        raise UsageError(f"{prog}: expected 'month day hour' or '-ang altitude azimuth' first")
    if argv[0] == "-ang":
        when = opt.When(altitude=opt.number(argv[1], prog, "-ang"),
                        azimuth=opt.number(argv[2], prog, "-ang"))
    else:
        month, day = opt.c_atoi(argv[0]), opt.c_atoi(argv[1])
        if not 1 <= month <= 12:
            raise UsageError(f"{prog}: bad month {argv[0]!r} (1 to 12)")
        if not 1 <= day <= 31:
            raise UsageError(f"{prog}: bad day {argv[1]!r} (1 to 31)")
        hour = opt.c_atof(argv[2])
        if not 0 <= hour < 24:
            raise UsageError(f"{prog}: bad hour {argv[2]!r} (0 to 24)")
        when = opt.When(month=month, day=day, hour=hour, solar=argv[2].startswith("+"))
    o = GendaylitOptions(argv=list(argv), when=when)
    given = False
    i = 3
    while i < len(argv):
        w = argv[i]
        if w[:1] not in "-+" or len(w) < 2:
            raise UsageError(f"{prog}: bad option {w!r}")
        c = w[1]
        if c in "PWLG":
            a, b = opt.take(argv, i, 2, prog)
            o.kind, o.values = c, (opt.number(a, prog, w), opt.number(b, prog, w))
            given = True
            i += 2
        elif c == "E":
            o.kind, o.values = "E", (opt.number(opt.take(argv, i, 1, prog)[0], prog, w),)
            given = True
            i += 1
        elif c == "s":
            o.cloudy, o.dosun = 0, w[0] == "+"
        elif c == "c":
            o.cloudy, o.dosun = (2 if w[0] == "+" else 1), False
        elif c == "w":
            o.quiet = True
        elif c in "OgaomydtbR":
            val = opt.number(opt.take(argv, i, 1, prog)[0], prog, w)
            i += 1
            if opt.set_site(o, c, val):
                pass
            elif c == "O":
                if int(val) not in (0, 1, 2):
                    raise UsageError(f"{prog}: -O must be 0, 1 or 2, got {val:g}")
                o.output = int(val)
            elif c == "d":
                o.dew_point = val if -40 <= val <= 40 else DEFAULT_DEW_POINT
            # -t, -b and -R are read and ignored, as gendaylit does
        elif c in "Cli":
            raise UsageError(f"{prog}: option {w} (colour sky / time interval) is not supported")
        else:
            raise UsageError(f"{prog}: unknown option: {w}")
        i += 1
    if not given:
        raise UsageError(f"{prog}: give the sky with -W, -L, -G, -E or -P")
    return o


@dataclass
class PerezSky:
    """gendaylit's numbers for one sky; ``error_sky`` when it would print its zero sky."""

    options: GendaylitOptions
    altitude: float  # degrees
    azimuth: float
    solar_time: float
    direction: tuple[float, float, float]
    epsilon: float = 0.0
    delta: float = 0.0
    water: float = 2.0
    coef: tuple[float, ...] = (0.0,) * 5
    diffuse_norm: float = 0.0
    ground: float = 0.0
    solar: float = 0.0
    sun_printed: bool = False
    error_sky: bool = False
    target_diffuse: float = 0.0  # the horizontal diffuse level the normalisation aims at
    comments: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def _sunset_hours(lat_deg: float, month: int, day: int) -> tuple[float, float] | None:
    """(sunrise, sunset) in solar hours as gendaylit estimates them, or None if undefined."""
    w = float(np.float32(-math.tan(lat_deg * DEG) * math.tan(classic_declination(
        day_of_year(month, day)))))
    if abs(w) > 1:
        return None
    half = (math.pi / 2 - math.atan2(w, math.sqrt(1 - w * w))) * 180 / (math.pi * 15)
    return 12 - half, 12 + half


def compute_gendaylit(o: GendaylitOptions, prog: str = "gendaylit") -> PerezSky:
    """gendaylit's computation; sets ``error_sky`` where gendaylit prints its zero sky."""
    w = o.when
    warns: list[str] = []
    if w.month:
        algo = o.algorithm or ("classic" if o.year is None else "michalsky")
        sun = sun_position(w.month, w.day, w.hour, o.latitude, o.longitude, o.meridian,
                           solar=w.solar, year=o.year, algorithm=algo)
        (alt, azi), st = sun.radians, sun.solar_time
        daynumber = float(day_of_year(w.month, w.day))
        if w.solar is False and abs(o.meridian - o.longitude) > 45:
            warns.append(f"{prog}: warning: {(o.longitude - o.meridian) / 15:.1f} hours btwn. "
                         "standard meridian and longitude")
    else:
        alt, azi = w.altitude * (math.pi / 180), w.azimuth * (math.pi / 180)
        st, daynumber = 0.0, 0.0
    sky = PerezSky(o, alt * (180 / math.pi), azi * (180 / math.pi), st, _direction(alt, azi),
                   warnings=warns)
    try:
        if w.month:
            rs = _sunset_hours(o.latitude, w.month, w.day)
            if o.algorithm == "noaa":  # its own altitude decides, not gendaylit's estimate
                rs = (-1.0, 25.0) if alt > 0 else (25.0, -1.0)
            if rs is not None and (st < rs[0] or st > rs[1]):
                warns.append(f"Warning: sun altitude below zero at time step {w.month} {w.day} "
                             f"{w.hour:.2f}, printing error sky")
                raise ErrorSky
        if not o.cloudy and alt > 87 * DEG:
            warns.append(f"{prog}: warning - sun too close to zenith, reducing altitude to 87 "
                         "degrees")
            alt = 87 * DEG
        sky.altitude = alt * (180 / math.pi)
        sky.direction = _direction(alt, azi)
        _perez(sky, o, alt, daynumber, warns)
    except ErrorSky:
        sky.error_sky = True
    return sky


def _direction(alt, azi):
    return (-math.sin(azi) * math.cos(alt), -math.cos(azi) * math.cos(alt), math.sin(alt))


def _perez(sky: PerezSky, o: GendaylitOptions, alt: float, daynumber: float, warns) -> None:
    """Fill in the Perez numbers of ``sky``: the input turned into clearness, brightness and
    direct/diffuse irradiance and illuminance, then the sky's coefficients and levels."""
    at = Atmosphere(o.dew_point, alt, daynumber, warns)
    sky.water = at.water
    dn_ill = dh_ill = 0.0
    if o.kind == "P":
        eps, dl, dn, dh = from_perez(at, o.values)
    elif o.kind == "L":
        eps, dl, dn, dh, dn_ill, dh_ill = from_illuminance(at, o.values)
    else:
        eps, dl, dn, dh = from_irradiance(at, o.kind, o.values, sky.comments)
    if o.kind != "L" and o.output in (0, 2):
        dh_ill = dh * at.diff_eff(eps, dl)
        dn_ill = dn * at.dir_eff(eps, dl)
        dn_ill, dh_ill = at.check_ill(dn_ill, dh_ill)
    sky.epsilon, sky.delta = eps, dl
    _levels(sky, o, at, eps, dl, dn, dh, dn_ill, dh_ill)


def _levels(sky: PerezSky, o, at: Atmosphere, eps, dl, dn, dh, dn_ill, dh_ill) -> None:
    """The Perez coefficients, the diffuse normalisation, the sun's radiance and the ground
    brightness of ``sky`` (in the unit of ``-O``)."""
    alt = at.alt
    z = at.zrad()
    coef = pm.coefficients(z, eps, dl)
    integral = pm.patch_integral(coef, z)
    target = (dh_ill / WHITE_EFFICACY, dh, dh_ill)[o.output]
    norm = target / integral
    omega = 2 * math.pi * (1 - math.cos(pm.HALF_SUN_ANGLE * DEG))
    if o.output == 0:
        solar = dn_ill / omega / WHITE_EFFICACY
    elif o.output == 1:
        solar = dn / omega
    else:
        solar = dn_ill / omega
    zenith = float(pm.relative_luminance(coef, 0.0, z)) * norm
    normfactor = 0.0
    if eps == 1:
        normfactor = 0.777778
    if eps >= 6:
        normfactor = norm_poly(CLEAR, alt) / clear_f2(alt) / math.pi
    if 1 < eps < 6:
        normfactor = norm_poly(INTERMEDIATE, alt) / intermediate_f2(alt) / math.pi
    ground = zenith * normfactor
    if o.dosun and eps > 1:
        ground += 6.8e-5 / math.pi * solar * sky.direction[2]
    ground *= o.ground_reflectance
    if coef[1] > 0:
        at.warns.append(
            f"Warning: positive Perez parameter B (= {coef[1]:f}), printing error sky"
        )
        raise ErrorSky
    sky.coef, sky.diffuse_norm, sky.ground, sky.solar = coef, norm, ground, solar
    sky.target_diffuse = target
    sky.sun_printed = o.dosun


def format_gendaylit(sky: PerezSky, argv0: str = "gendaylit", calfile: str = "perezlum.cal"):
    """The scene text gendaylit prints."""
    lines = ["# " + " ".join([argv0, *sky.options.argv])] + sky.comments
    lines.append(f"# Local solar time: {sky.solar_time:.2f}")
    lines.append(f"# Solar altitude and azimuth: {sky.altitude:.1f} {sky.azimuth:.1f}")
    dx, dy, dz = sky.direction
    if sky.error_sky:
        lines += ["", "void brightfunc skyfunc", f"2 skybright {calfile}", "0",
                  f"10 0.00 0.00  0.000 0.000 0.000 0.000 0.000  {dx:f} {dy:f} {dz:f} "]
        return "\n".join(lines) + "\n"
    eps = "-nan" if math.isnan(sky.epsilon) else f"{sky.epsilon:.4f}"
    lines.append("# epsilon, delta, atmospheric precipitable water content : "
                 f"{eps} {sky.delta:.4f} {sky.water:.4f} ")
    if sky.sun_printed:
        s = sky.solar
        bright = sky.epsilon > 1 or math.isnan(sky.epsilon)  # as gendaylit's build prints it
        rgb = f"3 {s:.3e} {s:.3e} {s:.3e}" if bright else "3 0.0 0.0 0.0"
        lines += ["", "void light solar", "0", "0", rgb]
        lines += ["", "solar source sun", "0", "0",
                  f"4 {dx:f} {dy:f} {dz:f} {2 * pm.HALF_SUN_ANGLE:f}"]
    a, b, c, d, e = sky.coef
    lines += ["", "void brightfunc skyfunc", f"2 skybright {calfile}", "0",
              f"10 {sky.diffuse_norm:.3e} {sky.ground:.3e} {a:f} {b:f} {c:f} {d:f} {e:f} "
              f"{dx:f} {dy:f} {dz:f} "]
    return "\n".join(lines) + "\n"


def gendaylit_text(argv: list[str], prog: str = "gendaylit", warn=None) -> str:
    """Scene text for a gendaylit command line; warnings go to ``warn`` (default: stderr)."""
    o = parse_gendaylit(argv, prog)
    sky = compute_gendaylit(o, prog)
    if not o.quiet:
        for msg in sky.warnings:
            (warn or (lambda m: print(m, file=sys.stderr)))(msg)
    return format_gendaylit(sky, prog)
