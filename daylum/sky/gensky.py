"""gensky's sky models (CIE clear, overcast, uniform, intermediate) and its scene text.

The numbers are gensky's (Radiance 6): the zenith luminance fits, luminous efficacies of 203
lm/W for the sky and 208 lm/W for the sun, the normalisation polynomials and the ground ambient
level. The output is the same scene text, read by daylum's own ``daylum/lib/skybright.cal``.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field

from daylum.errors import UsageError
from daylum.sky import options as opt
from daylum.sky.sun import DEG, SunPosition, sun_position

SKY_EFFICACY = 203.0  # lm/W: converts gensky's zenith luminance fits (cd/m^2) to W/sr/m^2
SUN_EFFICACY = 208.0  # lm/W: converts its solar luminance fit
SUN_SOLID_ANGLE = 6e-5  # sr: the 0.5 deg sun disc as gensky counts it for the ground
SUN_SOLID_ANGLE_R = 5.98e-5  # sr: the value gensky divides a -R irradiance by
DEFAULT_TURBIDITY = 2.45

CLEAR, OVERCAST, UNIFORM, INTERMEDIATE = 1, 2, 3, 4

# Polynomials in x = (altitude - pi/4)/(pi/4) giving E0*F2/L0 (horizontal irradiance per
# zenith radiance times F2), clear and intermediate: gensky's fits.
_NORM_POLY = {
    CLEAR: (2.766521, 0.547665, -0.369832, 0.009237, 0.059229),
    INTERMEDIATE: (3.5556, -2.7152, -1.3081, 1.0660, 0.60227),
}


def norm_poly(kind: int, altitude: float) -> float:
    """gensky's normalisation polynomial at solar altitude (radians)."""
    x = (altitude - math.pi / 4.0) / (math.pi / 4.0)
    return sum(c * x**i for i, c in enumerate(_NORM_POLY[kind]))


def clear_f2(altitude: float) -> float:
    """CIE clear sky zenith normalisation F2 (indicatrix and gradation at the zenith)."""
    sz = math.sin(altitude)
    return 0.274 * (0.91 + 10.0 * math.exp(-3.0 * (math.pi / 2.0 - altitude)) + 0.45 * sz * sz)


def intermediate_f2(altitude: float) -> float:
    """Intermediate sky zenith normalisation F2."""
    return (2.739 + 0.9891 * math.sin(0.3119 + 2.6 * altitude)) * math.exp(
        -(math.pi / 2.0 - altitude) * (0.4441 + 1.48 * altitude)
    )


@dataclass
class GenskyOptions:
    """A parsed gensky command line."""

    argv: list[str]
    when: opt.When
    skytype: int = CLEAR
    dosun: bool = True
    zenith: float = 0.0
    zenith_unit: int = 0  # 0 from the model, 1 given radiance (-b), -1 given irradiance (-B)
    solar: float = 0.0
    solar_unit: int = 0  # 0 model, 1 radiance (-r), -1 horizontal irradiance (-R)
    turbidity: float = DEFAULT_TURBIDITY
    ground_reflectance: float = 0.2
    latitude: float = opt.DEFAULT_LATITUDE
    longitude: float = opt.DEFAULT_LONGITUDE
    meridian: float = opt.DEFAULT_MERIDIAN
    year: int | None = None
    defaults: bool = False
    algorithm: str | None = None  # sun position: None as gensky (classic, -y michalsky)


def parse_gensky(argv: list[str], prog: str = "gensky") -> GenskyOptions:
    """gensky's command line (``month day time [options]`` / ``-ang alt azi [options]``)."""
    if len(argv) == 1 and argv[0] == "-defaults":
        return GenskyOptions(argv=list(argv), when=opt.When(), defaults=True)
    when = opt.parse_when(argv, prog, check_hour=False)
    o = GenskyOptions(argv=list(argv), when=when)
    if when.meridian is not None:
        o.meridian = when.meridian
    i = 3
    while i < len(argv):
        w = argv[i]
        if w[:1] not in "-+" or len(w) < 2:
            raise UsageError(f"{prog}: bad option {w!r}")
        c = w[1]
        if c == "s":
            o.skytype, o.dosun = CLEAR, w[0] == "+"
        elif c == "i":
            o.skytype, o.dosun = INTERMEDIATE, w[0] == "+"
        elif c == "c":
            o.skytype = OVERCAST
        elif c == "u":
            o.skytype = UNIFORM
        elif c in "rR":
            o.solar_unit = -1 if c == "R" else 1
            o.solar = opt.number(opt.take(argv, i, 1, prog)[0], prog, w)
            i += 1
        elif c in "bB":
            o.zenith_unit = -1 if c == "B" else 1
            o.zenith = opt.number(opt.take(argv, i, 1, prog)[0], prog, w)
            i += 1
        elif c in "tgaomy":
            val = opt.number(opt.take(argv, i, 1, prog)[0], prog, w)
            i += 1
            if not opt.set_site(o, c, val):  # -t
                o.turbidity = val
        else:
            raise UsageError(f"{prog}: unknown option: {w}")
        i += 1
    return o


@dataclass
class GenskySky:
    """The computed sky: what gensky prints, in numbers."""

    options: GenskyOptions
    sun: SunPosition
    altitude: float  # radians, after the 87 degree limit
    direction: tuple[float, float, float]
    zenith: float  # W/sr/m^2
    ground: float  # ground brightness (W/sr/m^2), after reflectance
    ambient: float  # 'ground ambient level': sky horizontal irradiance / pi, W/sr/m^2
    f2: float
    solar: float  # sun radiance W/sr/m^2 (0 without sun)
    dosun: bool
    comments: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def compute_gensky(o: GenskyOptions, prog: str = "gensky") -> GenskySky:
    """gensky's computation for parsed options."""
    w = o.when
    comments: list[str] = []
    warns: list[str] = []
    if abs(o.meridian - o.longitude) > 45.0:
        warns.append(
            f"{prog}: warning - {(o.longitude - o.meridian) / 15.0:.1f} hours btwn. "
            "standard meridian and longitude"
        )
    if w.month:
        algo = o.algorithm or ("classic" if o.year is None else "michalsky")
        sun = sun_position(
            w.month, w.day, w.hour, o.latitude, o.longitude, o.meridian,
            solar=w.solar, year=o.year, algorithm=algo,
        )
        alt, azi = sun.radians
        comments.append(f"# Local solar time: {sun.solar_time:.2f}")
        comments.append(f"# Solar altitude and azimuth: {180.0 / math.pi * alt:.1f} "
                        f"{180.0 / math.pi * azi:.1f}")
    else:
        alt, azi = w.altitude * (math.pi / 180), w.azimuth * (math.pi / 180)
        sun = SunPosition(w.altitude, w.azimuth, None, (alt, azi))
    overcast = o.skytype in (OVERCAST, UNIFORM)
    if not overcast and alt > 87.0 * DEG:
        warns.append(f"{prog}: warning - sun too close to zenith, reducing altitude to 87 degrees")
        comments.append("# warning - sun too close to zenith, reducing altitude to 87 degrees")
        alt = 87.0 * DEG
    d = (-math.sin(azi) * math.cos(alt), -math.cos(azi) * math.cos(alt), math.sin(alt))
    f2 = 0.0
    if o.skytype == UNIFORM:
        norm = 1.0
    elif o.skytype == OVERCAST:
        norm = 0.777778
    elif o.skytype == CLEAR:
        f2 = clear_f2(alt)
        norm = norm_poly(CLEAR, alt) / f2 / math.pi
    else:
        f2 = intermediate_f2(alt)
        norm = norm_poly(INTERMEDIATE, alt) / f2 / math.pi
    zen = o.zenith
    if o.zenith_unit == -1:
        zen = zen / (norm * math.pi)
    elif o.zenith_unit == 0:
        if overcast:
            zen = 8.6 * d[2] + 0.123
        else:
            zen = (1.376 * o.turbidity - 1.81) * math.tan(alt) + 0.38
        if o.skytype == INTERMEDIATE:
            zen = (zen + 8.6 * d[2] + 0.123) / 2.0
        zen = 0.0 if zen < 0.0 else zen * 1000.0 / SKY_EFFICACY
    ambient = zen * norm
    comments.append(f"# Ground ambient level: {ambient:.1f}")
    ground = ambient
    solar = o.solar
    dosun = o.dosun
    if not overcast and d[2] > 0.0 and (o.solar_unit == 0 or solar > 0.0):
        if o.solar_unit == -1:
            solar = solar / (SUN_SOLID_ANGLE_R * d[2])
        elif o.solar_unit == 0:
            solar = 1.5e9 / SUN_EFFICACY * (1.147 - 0.147 / max(d[2], 0.16))
            if o.skytype == INTERMEDIATE:
                solar *= 0.15  # gensky's subdued intermediate sun
        ground += SUN_SOLID_ANGLE / math.pi * solar * d[2]
    else:
        dosun = False
    ground *= o.ground_reflectance
    return GenskySky(o, sun, alt, d, zen, ground, ambient, f2, solar, dosun, comments, warns)


def format_gensky(sky: GenskySky, argv0: str = "gensky", calfile: str = "skybright.cal") -> str:
    """The scene text gensky prints for a computed sky (header, sun, skyfunc)."""
    o = sky.options
    lines = ["# " + " ".join([argv0, *o.argv])] if o.argv else ["# " + argv0]
    lines += sky.comments
    dx, dy, dz = sky.direction
    if sky.dosun:
        s = sky.solar
        lines += ["", "void light solar", "0", "0", f"3 {s:.3e} {s:.3e} {s:.3e}"]
        lines += ["", "solar source sun", "0", "0", f"4 {dx:f} {dy:f} {dz:f} 0.5"]
    lines += ["", "void brightfunc skyfunc", f"2 skybr {calfile}", "0"]
    if o.skytype in (OVERCAST, UNIFORM):
        lines.append(f"3 {o.skytype} {sky.zenith:.3e} {sky.ground:.3e}")
    else:
        lines.append(
            f"7 {o.skytype} {sky.zenith:.3e} {sky.ground:.3e} {sky.f2:.3e} {dx:f} {dy:f} {dz:f}"
        )
    return "\n".join(lines) + "\n"


def format_defaults(o: GenskyOptions) -> str:
    """What ``gensky -defaults`` prints."""
    kind = {
        (CLEAR, True): "+s\t\t\t\t# Sunny sky with sun",
        (CLEAR, False): "-s\t\t\t\t# Sunny sky without sun",
        (INTERMEDIATE, True): "+i\t\t\t\t# Intermediate sky with sun",
        (INTERMEDIATE, False): "-i\t\t\t\t# Intermediate sky without sun",
        (OVERCAST, True): "-c\t\t\t\t# Cloudy sky",
        (UNIFORM, True): "-u\t\t\t\t# Uniform cloudy sky",
    }[(o.skytype, o.dosun)]
    return "\n".join([
        kind,
        f"-g {o.ground_reflectance:f}\t\t\t# Ground plane reflectance",
        f"-t {o.turbidity:f}\t\t\t# Atmospheric turbidity",
        f"-a {o.latitude:f}\t\t\t# Site latitude (degrees)",
        f"-o {o.longitude:f}\t\t\t# Site longitude (degrees)",
        f"-m {o.meridian:f}\t\t\t# Standard meridian (degrees)",
    ]) + "\n"


def gensky_text(argv: list[str], prog: str = "gensky", warn=None) -> str:
    """Scene text for a gensky command line; warnings go to ``warn`` (default: stderr)."""
    o = parse_gensky(argv, prog)
    if o.defaults:
        return format_defaults(o)
    sky = compute_gensky(o, prog)
    for msg in sky.warnings:
        (warn or (lambda m: print(m, file=sys.stderr)))(msg)
    return format_gensky(sky, prog)
