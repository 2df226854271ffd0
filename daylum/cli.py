"""The ``daylum`` command line: argument parsing and dispatch, no logic.

Each subcommand lives in ``daylum/commands/<name>.py`` and exposes ``HELP`` (one line),
``DESCRIPTION`` (the ``--help`` text), ``add_arguments(parser)`` and ``run(args) -> int``.
Those modules import only the standard library at the top, so that ``daylum X --help`` is
fast; the heavy libraries are imported inside ``run``.
"""

from __future__ import annotations

import argparse
import importlib
import sys

COMMANDS = ("check", "calc", "grid", "annual", "sky", "image", "glare", "sunlight",
            "falsecolor", "report")


def _parser(argv: list[str]) -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(
        prog="daylum",
        description="Daylighting and illuminance analysis on Radiance scene files.",
        epilog="Run 'daylum COMMAND --help' for the options of one command.",
    )
    from daylum.core.version import __version__

    top.add_argument("--version", action="version", version=f"daylum {__version__}")
    sub = top.add_subparsers(dest="command", metavar="COMMAND")
    # Only the module of the command being run is imported (plus HELP lines for the listing).
    wanted = next((a for a in argv if not a.startswith("-")), None)
    for name in COMMANDS:
        try:
            mod = importlib.import_module(f"daylum.commands.{name}")
        except ModuleNotFoundError:
            continue
        p = sub.add_parser(
            name,
            help=mod.HELP,
            description=getattr(mod, "DESCRIPTION", mod.HELP),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        if name == wanted or wanted not in COMMANDS:
            mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return top


# Whole-number options above this are typing errors that only overflow later (2**53: the
# largest count a float64 still holds exactly).
MAX_INT = 2 ** 53


def _check_numbers(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """An argparse error for an option value that is NaN, infinite or an absurd count.

    One check for every command: ``float('nan')`` passes ``type=float``, and a NaN compares
    false with every bound, so it would reach scene text or the tracer.
    """
    import math

    for name, value in vars(args).items():
        for v in value if isinstance(value, (list, tuple)) else (value,):
            if isinstance(v, float) and not math.isfinite(v):
                parser.error(f"--{name.replace('_', '-')}: {v} is not a finite number")
            if isinstance(v, int) and not isinstance(v, bool) and abs(v) > MAX_INT:
                parser.error(f"--{name.replace('_', '-')}: {v} is too large")


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = _parser(argv)
    args, extras = parser.parse_known_args(argv)
    if extras:  # under the command's own usage, with a hint or the closest option names
        from daylum.commands.options import unknown_options

        sub = parser._subparsers._group_actions[0].choices.get(getattr(args, "command", None))
        (sub or parser).error(unknown_options(sub or parser, extras))
    _check_numbers(parser, args)
    if not getattr(args, "_run", None):
        parser.print_help()
        return 2
    from daylum.errors import DaylumError
    from daylum.guard import guarded

    return guarded(lambda: args._run(args), DaylumError, args.command)


if __name__ == "__main__":
    sys.exit(main())
