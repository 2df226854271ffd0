"""The options every tracing command shares (grid, image, annual, glare), in one table.

Radiance's names are used where they mean the same thing (``-ab`` bounces, ``-aa`` the
irradiance cache's accuracy, ``-n`` processes); Radiance options daylum has no use for are
answered with what daylum does instead (``RADIANCE_HINTS``), and any other unknown option
with the command's usage and the closest option names (``unknown_options``).

Standard library only: command modules import this at their top level.
"""

from __future__ import annotations

import argparse
import difflib

#: Radiance options (rtrace, rpict) that daylum does not take -> what daylum does instead.
RADIANCE_HINTS = {
    "-ad": "ambient divisions: daylum traces --samples paths per sensor or pixel and adds passes "
           "until --target-error is reached",
    "-as": "ambient super-samples: daylum adds sampling passes where a sensor's error is "
           "above --target-error",
    "-ar": "ambient resolution: the irradiance cache's density is set by --cache-accuracy "
           "(-aa) alone",
    "-av": "ambient value: daylum computes the interreflected light (--direct-only leaves "
           "it out)",
    "-aw": "ambient value weight: daylum has no ambient value",
    "-ac": "ambient cache size: daylum's cache holds every record",
    "-af": "ambient file: daylum's irradiance cache lives for one run",
    "-lw": "limit weight: paths end by Russian roulette (no bias); --bounces (-ab) caps "
           "their length",
    "-lr": "limit reflection: --bounces (-ab) caps diffuse and glossy bounces; specular "
           "bounces end by Russian roulette",
    "-dj": "source jitter: daylum always samples area sources and the sun's disc over their "
           "whole area",
    "-ds": "source substructuring: daylum samples every light source over its area",
    "-dt": "direct threshold: daylum tests every light source for every point",
    "-dc": "direct certainty: daylum tests every light source for every point",
    "-dr": "virtual source relays: mirrors and prisms redirect sources one level deep",
    "-dp": "virtual source pretest density: mirrors and prisms redirect sources exactly",
    "-dv": "light source visibility: use --direct-only for direct light only",
    "-st": "specular threshold: daylum follows every specular path (Russian roulette ends "
           "them)",
    "-ss": "specular sampling: glossy reflection is always sampled",
    "-sj": "specular jitter: glossy reflection is always sampled",
    "-ps": "pixel sample spacing: daylum image traces --pixel-rays N x N rays in every pixel",
    "-pt": "pixel sample tolerance: daylum image adds paths where --target-error is not met",
    "-pj": "pixel jitter: daylum image jitters its --pixel-rays N x N rays within each pixel",
    "-pm": "pixel motion blur: not supported",
    "-pd": "pixel depth of field: not supported",
    "-I": "daylum grid always computes irradiance at the sensors, as rtrace -I does",
    "-u": "uncorrelated sampling: daylum's sampling is seeded (--seed) and stratified per pass",
    "-e": "daylum writes errors to the standard error stream",
}


class _Hint(argparse.Action):
    """A Radiance option daylum does not take: stop with what daylum does instead.

    Registered by name, so that argparse does not read ``-ps`` as ``-p s`` or ``-ss`` as
    ``-s s``."""

    def __call__(self, parser, namespace, values, option_string=None):
        parser.error(f"{option_string} is a Radiance option daylum does not use "
                     f"({RADIANCE_HINTS[option_string]})")


def add_tracing_options(p: argparse.ArgumentParser, *, samples_help: str,
                        target_help: str, cache_help: str = "",
                        omit: tuple[str, ...] = ()) -> None:
    """Add the tracer's options to a command's parser (the same names and meanings in every
    command; the defaults are the command's, left to ``daylum.trace.settings`` when None).
    omit : long names (e.g. "--cache") a command leaves out because they do not apply to it;
    ``tracing_settings`` leaves them at the tracer's defaults."""
    g = _Omitting(p.add_argument_group("tracing (the same in every command that traces)"), omit)
    g.add_argument("--bounces", "-ab", type=int, default=None, metavar="N",
                   help="diffuse and glossy interreflections to follow (default 1000 with "
                        "Russian roulette: in effect unlimited; rtrace users often compare "
                        "with -ab 5, see docs/grid.md)")
    g.add_argument("--samples", "-s", type=int, default=None, metavar="N", help=samples_help)
    g.add_argument("--target-error", type=float, default=None, metavar="REL", help=target_help)
    g.add_argument("--time-limit", type=float, default=None, metavar="SECONDS",
                   help="start no further sampling passes after this many seconds (the "
                        "results record the limit and warn if the target error was missed)")
    g.add_argument("--seed", type=int, default=None, help="random seed (default 1)")
    g.add_argument("--workers", "-w", "-n", type=int, default=None, metavar="N",
                   help="worker processes, like rtrace -n (default: every core); the "
                        "numbers do not depend on it")
    g.add_argument("--cache", choices=("auto", "on", "off"), default=None, help=cache_help)
    g.add_argument("--cache-accuracy", "-aa", type=float, default=None, metavar="A",
                   help="irradiance cache interpolation accuracy, like rtrace -aa (default "
                        "0.2; smaller: more records, closer to full paths)")
    g.add_argument("--direct-only", action="store_true",
                   help="only light arriving straight from sources and sky (no "
                        "interreflection)")
    g.add_argument("--allow-exec", action="store_true",
                   help="allow '!' commands in scene files to run external programs")
    for opt in RADIANCE_HINTS:
        if opt not in p._option_string_actions:
            p.add_argument(opt, nargs="?", action=_Hint, help=argparse.SUPPRESS)


class _Omitting:
    """An argument group that skips the options a command leaves out."""

    def __init__(self, group, omit):
        self.group, self.omit = group, set(omit)

    def add_argument(self, *names, **kw):
        if not self.omit.intersection(names):
            self.group.add_argument(*names, **kw)


def tracing_settings(args) -> dict:
    """The tracer's keyword settings from parsed options (None: the tracer's default)."""
    get = lambda name: getattr(args, name, None)  # noqa: E731 (omitted options are absent)
    settings = dict(bounces=args.bounces, samples=args.samples, target_error=args.target_error,
                    time_limit=args.time_limit, seed=args.seed, workers=args.workers,
                    direct_only=get("direct_only") or None, cache=get("cache"),
                    cache_accuracy=get("cache_accuracy"))
    return {k: v for k, v in settings.items() if v is not None}


def _option_strings(parser: argparse.ArgumentParser) -> list[str]:
    return [s for a in parser._actions for s in a.option_strings]


def unknown_options(parser: argparse.ArgumentParser, extras: list[str]) -> str:
    """The error message for arguments a command's parser did not recognise: a hint for
    Radiance options daylum does not use, else the closest option names."""
    name = parser.prog
    opts = _option_strings(parser)
    for a in extras:
        key = a.split("=", 1)[0]
        if key in RADIANCE_HINTS:
            return f"{key} is a Radiance option daylum does not use ({RADIANCE_HINTS[key]})"
    words = []
    for a in extras:
        key = a.split("=", 1)[0]
        if not key.startswith("-"):
            words.append(f"unexpected argument {a!r}")
            continue
        close = difflib.get_close_matches(key, opts, n=3, cutoff=0.6)
        words.append(f"unknown option {key}" + (f" (did you mean {' or '.join(close)}?)"
                                                 if close else ""))
    return "; ".join(words) + f"; see '{name} --help'"


#: Radiance's view options (rpict, rtrace -vf ...) and how many values each takes
VIEW_OPTS = {"-vp": 3, "-vd": 3, "-vu": 3, "-vh": 1, "-vv": 1, "-vo": 1, "-va": 1, "-vs": 1,
             "-vl": 1, "-vf": 1}
VIEW_TYPES = ("v", "l", "a", "h", "c", "s")


class _ViewOption(argparse.Action):
    """Collect view options in command-line order as (option, values) pairs."""

    def __call__(self, parser, namespace, values, option_string=None):
        items = list(getattr(namespace, "view_ops", None) or [])
        vals = [] if values is None else list(values) if isinstance(values, list) else [values]
        items.append((option_string, vals))
        namespace.view_ops = items


def add_view_options(p: argparse.ArgumentParser) -> None:
    """Radiance's view options on ``p``, collected in order into ``args.view_ops`` (the later
    option wins, as in rpict; ``daylum.trace.view.view_from_args`` reads them)."""
    p.set_defaults(view_ops=[])
    for opt, n in VIEW_OPTS.items():
        p.add_argument(opt, nargs=n if n > 1 else None, action=_ViewOption,
                       metavar="FILE" if opt == "-vf" else "V", dest="view_ops",
                       help=argparse.SUPPRESS)
    for t in VIEW_TYPES:
        p.add_argument(f"-vt{t}", nargs=0, action=_ViewOption, dest="view_ops",
                       help=argparse.SUPPRESS)
