"""What ``daylum sky`` does with its parsed command line: one function per kind of sky."""

from __future__ import annotations

import math

from daylum.errors import UsageError
from daylum.sky import gendaylit as gd
from daylum.sky import gensky as gs
from daylum.sky.cie import cie_sky_text, make_cie_sky
from daylum.sky.epw import epw_sky_options, read_epw
from daylum.sky.luminance import horizontal_irradiance, perezlum, skybright
from daylum.sky.options import parse_time

WHITE_EFFICACY = 179.0
SUN_DISC = 2 * math.pi * (1 - math.cos(math.radians(0.25)))  # sr, 0.5 degree sun

GLOWS = """
skyfunc glow sky_glow
0
0
4 1 1 1 0

sky_glow source sky
0
0
4 0 0 1 180

skyfunc glow ground_glow
0
0
4 1 1 1 0

ground_glow source ground
0
0
4 0 0 -1 180
"""


def make_sky(args) -> tuple[str, list[str]]:
    """(scene text, warnings) for the parsed ``daylum sky`` arguments."""
    if args.epw:
        text, warns = epw_sky(args)
    elif args.perez:
        text, warns = perez_sky(args, list(args.skyargs))
    elif args.cie is not None:
        text, warns = cie_sky(args, list(args.skyargs))
    else:
        text, warns = gensky_sky(args, list(args.skyargs))
    if args.sun and not args.epw:  # say so: the first comment line names the Radiance tool
        head, _, rest = text.partition("\n")
        text = f"{head}\n# daylum: sun position by the {args.sun} algorithm (--sun)\n{rest}"
    if args.with_glows:
        text += GLOWS
    return text, warns


def _sky_args(sky: gs.GenskySky) -> tuple[float, ...]:
    d = sky.direction
    return (sky.options.skytype, sky.zenith, sky.ground, sky.f2, *d)


def gensky_sky(args, argv: list[str]) -> tuple[str, list[str]]:
    """gensky's sky; with --horizontal-lux the zenith radiance is solved for exactly."""
    o = gs.parse_gensky(argv, "daylum sky")
    if o.defaults:
        return gs.format_defaults(o), []
    if args.zenith_luminance is not None:
        raise UsageError("daylum sky: --zenith-luminance is for --cie; gensky takes -b")
    o.algorithm = args.sun
    sky = gs.compute_gensky(o, "daylum sky")
    extra = []
    if args.horizontal_lux is not None:
        target = args.horizontal_lux / WHITE_EFFICACY
        o.zenith_unit = 1
        o.zenith = 0.0
        e0 = horizontal_irradiance(skybright, _sky_args(gs.compute_gensky(o)))
        o.zenith = 1.0
        e1 = horizontal_irradiance(skybright, _sky_args(gs.compute_gensky(o)))
        if e1 - e0 <= 0:
            raise UsageError("daylum sky: this sky has no diffuse light to scale")
        o.zenith = (target - e0) / (e1 - e0)
        if o.zenith < 0:
            raise UsageError(f"daylum sky: {args.horizontal_lux:g} lux is less than the ground "
                             "alone gives near the horizon; lower -g or the sun")
        sky = gs.compute_gensky(o, "daylum sky")
        extra.append(f"# daylum: zenith radiance {o.zenith:.6g} W/sr/m2 so that the sky gives "
                     f"{args.horizontal_lux:g} lux on the unobstructed horizontal plane")
    text = gs.format_gensky(sky, "gensky")
    if extra:
        head, _, rest = text.partition("\n")
        text = head + "\n" + "\n".join(extra) + "\n" + rest
    return text, sky.warnings


def _rescale_perez(sky: gd.PerezSky, target: float) -> str:
    """Scale the diffuse normalisation so the sky hemisphere integrates to ``target``."""
    d = sky.direction
    # linear in the normalisation; the ground term enters through the horizon blend
    e0 = horizontal_irradiance(perezlum, (0.0, sky.ground, *sky.coef, *d))
    e1 = horizontal_irradiance(perezlum, (sky.diffuse_norm, sky.ground, *sky.coef, *d))
    if e1 - e0 <= 0 or target <= e0:
        raise UsageError("daylum sky: this Perez sky has no diffuse light to scale")
    factor = (target - e0) / (e1 - e0)
    sky.diffuse_norm *= factor
    return (f"# daylum: diffuse normalisation scaled by {factor:.5f} so the sky integrates to "
            f"exactly {target:.6g} on the unobstructed horizontal plane")


def _perez_text(sky: gd.PerezSky, args, argv0: str) -> str:
    note = None
    if not sky.error_sky and (args.exact or args.horizontal_lux is not None):
        out = sky.options.output
        if args.horizontal_lux is not None:
            if out == 1:
                raise UsageError("daylum sky: --horizontal-lux needs -O 0 or -O 2 (visible)")
            target = args.horizontal_lux / (WHITE_EFFICACY if out == 0 else 1.0)
        else:
            target = sky.target_diffuse
        note = _rescale_perez(sky, target)
    text = gd.format_gendaylit(sky, argv0)
    if note:
        head, _, rest = text.partition("\n")
        text = head + "\n" + note + "\n" + rest
    return text


def perez_sky(args, argv: list[str]) -> tuple[str, list[str]]:
    """gendaylit's Perez sky."""
    if args.zenith_luminance is not None:
        raise UsageError("daylum sky: --zenith-luminance is for --cie")
    if len(argv) >= 3 and argv[0] != "-ang" and any(c.isalpha() or c == ":" for c in argv[2]):
        # gendaylit reads only decimal hours (10:30 would be 10); take gensky's time words and
        # pass the equivalent decimal hour (and a time zone's meridian) on
        hour, solar, mer = parse_time(argv[2], "daylum sky --perez")
        argv = [*argv[:2], ("+" if solar else "") + f"{hour:.10g}", *argv[3:]]
        if mer is not None and "-m" not in argv:
            argv += ["-m", f"{mer:g}"]
    o = gd.parse_gendaylit(argv, "daylum sky --perez")
    o.algorithm = args.sun
    sky = gd.compute_gendaylit(o, "daylum sky")
    return _perez_text(sky, args, "gendaylit"), ([] if o.quiet else sky.warnings)


def epw_sky(args) -> tuple[str, list[str]]:
    """The Perez sky of one hour of an EnergyPlus weather file."""
    if args.hour is None:
        raise UsageError("daylum sky: --epw needs --hour N (1 = first data line of the file)")
    weather = read_epw(args.epw)
    n = hour_index(weather, args.hour)
    output, rho, dosun = 0, None, True
    argv = list(args.skyargs)
    i = 0
    while i < len(argv):
        w = argv[i]
        if w in ("-O", "-g") and i + 1 < len(argv):
            try:
                v = float(argv[i + 1])
            except ValueError:
                raise UsageError(f"daylum sky: {w} needs a number, got {argv[i + 1]!r}") from None
            if w == "-O":
                if v not in (0, 1, 2):
                    raise UsageError("daylum sky: -O must be 0, 1 or 2")
                output = int(v)
            else:
                rho = v
            i += 2
        elif w in ("-s", "+s"):
            dosun = w == "+s"
            i += 1
        else:
            raise UsageError(f"daylum sky: with --epw only -O, -g and -s/+s may follow, got {w!r}")
    o = epw_sky_options(weather, n, algorithm=args.sun or "noaa", output=output,
                        ground_reflectance=rho, dosun=dosun)
    sky = gd.compute_gendaylit(o, "daylum sky")
    h = weather.hour(n)
    warns = list(sky.warnings)
    if sky.error_sky:
        warns.append(f"{weather.path}:{h.line}: hour {n} ({h.month}/{h.day} "
                     f"{h.hour}:00) has the sun below the horizon or no light: the sky is dark")
    argv0 = (f"daylum sky --epw {args.epw} --hour {n} ({weather.site.city}, "
             f"{h.year}-{h.month:02d}-{h.day:02d} hour ending {h.hour}:00, sun by "
             f"{o.algorithm}) = gendaylit")
    return _perez_text(sky, args, argv0), warns


def hour_index(weather, word) -> int:
    """The 1-based data line for ``--hour``: a line number, or month/day/hour (hour ending)."""
    text = str(word)
    if "/" in text:
        try:
            m, d, h = (int(x) for x in text.split("/"))
        except ValueError:
            raise UsageError(f"daylum sky: --hour {text}: give N or month/day/hour, "
                             "e.g. 6/21/13") from None
        for i, rec in enumerate(weather.hours, start=1):
            if (rec.month, rec.day, rec.hour) == (m, d, h):
                return i
        raise UsageError(f"daylum sky: {weather.path} has no hour {m}/{d}/{h}")
    try:
        return int(text)
    except ValueError:
        raise UsageError(f"daylum sky: --hour {text}: give N or month/day/hour") from None


def cie_sky(args, argv: list[str]) -> tuple[str, list[str]]:
    """A CIE general standard sky at the sun position of a gensky-style command line."""
    o = gs.parse_gensky(argv, "daylum sky --cie")
    if o.defaults:
        raise UsageError("daylum sky: -defaults is gensky's, not for --cie")
    for w in argv[3:]:
        if w in ("-s", "+s", "-i", "+i", "-c", "-u") or w[:2] == "-t":
            raise UsageError(f"daylum sky: {w} chooses a gensky sky; with --cie the type is N")
    o.algorithm = args.sun
    o.skytype = gs.OVERCAST  # no 87 degree limit: CIE skies take any sun position
    sky = gs.compute_gensky(o, "daylum sky --cie")
    sun = sky.direction
    levels = [x is not None for x in (args.horizontal_lux, args.zenith_luminance)]
    levels += [o.zenith_unit != 0]
    if sum(levels) > 1:
        raise UsageError("daylum sky: give one level: -b, -B, --zenith-luminance or "
                         "--horizontal-lux")
    zenith = diffuse = None
    if args.zenith_luminance is not None:
        zenith = args.zenith_luminance / WHITE_EFFICACY
    elif args.horizontal_lux is not None:
        diffuse = args.horizontal_lux / WHITE_EFFICACY
    elif o.zenith_unit == 1:
        zenith = o.zenith
    elif o.zenith_unit == -1:
        diffuse = o.zenith
    else:
        diffuse = 10000.0 / WHITE_EFFICACY
    solar = 0.0
    if o.solar_unit == 1:
        solar = o.solar
    elif o.solar_unit == -1 and sun[2] > 0:
        solar = o.solar / (SUN_DISC * sun[2])
    if solar < 0 or (diffuse is not None and diffuse <= 0) or (zenith is not None and zenith <= 0):
        raise UsageError("daylum sky: levels must be positive")
    cs = make_cie_sky(args.cie, sun, zenith=zenith, diffuse_horizontal=diffuse,
                      ground_reflectance=o.ground_reflectance, sun_radiance=solar,
                      sun_solid_angle=SUN_DISC)
    header = ["# daylum sky --cie " + " ".join([str(args.cie), *argv])]
    header += [c for c in sky.comments if not c.startswith("# Ground ambient")]
    return cie_sky_text(cs, header), [w for w in sky.warnings if "87 degrees" not in w]
