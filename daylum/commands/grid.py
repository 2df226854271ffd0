"""``daylum grid``: irradiance and illuminance at sensor points (the meaning of ``rtrace -I``)."""

from __future__ import annotations

import argparse
import os
import sys

HELP = "illuminance (lux) or irradiance at sensor points of a scene"

DESCRIPTION = """\
Compute the illuminance at sensor points of a Radiance scene, with an error estimate.

A points file has one sensor per line, 'x y z dx dy dz': a point and the direction it faces.
Each sensor measures the irradiance a small diffuse surface there would receive (the meaning
of 'rtrace -I'), from light sources, sky and every interreflection.

Output, one line per sensor in input order:
  lux (default)  illuminance in lux, 179 * (0.265 R + 0.670 G + 0.065 B)
  rgb            R G B irradiance in W/m2, as 'rtrace -I -h' prints it
  tsv            '# key: value' lines (quantity and unit, scene, sky with its outside
                 illuminance and sun, settings, bounce policy, error reached), a header,
                 then x y z dx dy dz lux lux_stderr R G B (df df_stderr for --daylight-factor)
The bare lux column is meant for pipes; on a terminal grid says so once.

Accuracy: every sensor is sampled in passes of paths; the spread of the passes gives its
standard error. By default (--target-error 0.01) each sensor is sampled until its standard
error is below 1 % (or --time-limit / 16x --samples is reached); --target-error 0 stops after
--samples paths; a warning gives the RMS and worst error when the target is missed. A summary
line (mean/min/max lux, uniformity, estimated error, bounce policy, time) goes to standard
error, after the scene's warnings that change the numbers (e.g. a sky no glow uses).

Bounces: by default paths go on until Russian roulette ends them (in effect unlimited), where
rtrace users often compare with -ab 5; at the back of a side-lit room daylum then reads a few
percent more. -ab 5 gives rtrace's truncation (docs/grid.md, "Bounces").

Radiance options daylum does not use (-ad, -as, -ar, -lw, -lr, -dj, ...) stop with a line
saying what daylum does instead.

Dense grids (--cache auto: 2,000 sensors or more) share the interreflected light through an
irradiance cache, as Radiance's ambient cache does: a sensor's paths end at the first plain
diffuse surface they meet, where the direct light is sampled and the rest is interpolated
from records traced with full paths. The records' noise is part of each sensor's error; the
interpolation (--cache-accuracy, like rtrace -aa) is an approximation. --cache off traces
every path in full. See docs/grid.md.

examples:
  daylum grid office.rad --points office.pts > office.lux
  daylum grid office.rad sky.rad --points grid.pts --format tsv -o grid.tsv
  daylum grid room.rad --points grid.pts --target-error 0.005 --time-limit 600
  cat grid.pts | daylum grid room.rad --bounces 3 --format rgb
  daylum grid floor.rad sky.rad -p floor.pts --scheduler tcp://10.0.0.5:8786 -o floor.lux

Cluster: --scheduler tcp://HOST:PORT (or DAYLUM_SCHEDULER) sends chunks of sensors to the
workers of a running dask.distributed scheduler; the scene files travel with the job (no
shared file system needed) and the numbers are the same as a local run with the same seed.
See docs/cluster.md.
"""


def add_arguments(p: argparse.ArgumentParser) -> None:
    from daylum.commands.options import add_tracing_options

    p.add_argument("scene", nargs="+", help="scene files (.rad), read in order")
    p.add_argument("--points", "-p", metavar="FILE",
                   help="sensor points file (x y z dx dy dz per line); default: standard input")
    p.add_argument("--format", "-f", choices=("lux", "rgb", "tsv"), default=None,
                   help="output: lux per line (default, for pipes), R G B W/m2, or a TSV "
                        "table with positions, errors and what sky and settings made them")
    p.add_argument("-o", "--output", metavar="FILE",
                   help="write the result to FILE (atomically) instead of standard output")
    add_tracing_options(
        p, samples_help="paths per sensor (default 1024)",
        target_help="relative standard error to reach per sensor (default 0.01; 0: just "
                    "--samples)",
        cache_help="irradiance cache for the interreflected light (default auto: on for "
                   "grids of 2,000 sensors or more)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT", default=None,
                   help="run on the dask.distributed cluster of this scheduler (default: "
                        "$DAYLUM_SCHEDULER if set, else this machine; 'local' forces this "
                        "machine); --workers does not apply there")
    p.add_argument("--quiet", "-q", action="store_true",
                   help="no summary line (warnings about the scene are still printed)")
    p.add_argument("--daylight-factor", action="store_true",
                   help="daylight factor in %% (DF = E_in / E_out * 100) under a CIE overcast "
                        "sky daylum makes; the scene's own sky and sun are ignored (named on "
                        "stderr). --format lux then prints DF %%, tsv the columns df df_stderr")
    p.add_argument("--ground-reflectance", type=float, default=0.2, metavar="RHO",
                   help="with --daylight-factor: reflectance of the outside ground (default 0.2)")


def run(args) -> int:
    from daylum.commands.options import tracing_settings
    from daylum.errors import UsageError
    from daylum.fileio import check_output, write_output
    from daylum.results.grid_output import format_grid
    from daylum.results.points import read_points

    check_output(args.output)
    if args.points:
        sensors = read_points(args.points)
    else:
        if sys.stdin.isatty():
            raise UsageError("give --points FILE or pipe sensor points on standard input")
        sensors = read_points(sys.stdin)
    import daylum.drivers
    from daylum.sky.checks import number_warnings

    fmt = args.format or "lux"
    scene, df, sky = _scene_and_sky(args, fmt)
    # what 'daylum check' warns of and changes the numbers (our DF sky replaces the scene's)
    for w in number_warnings(scene, sky=df is None):
        print(f"daylum grid: warning: {w}", file=sys.stderr)
    settings = tracing_settings(args)
    if settings.get("workers") is None and len(sensors) < 64:
        settings["workers"] = 1  # not worth starting processes
    scheduler = args.scheduler if args.scheduler is not None else \
        os.environ.get("DAYLUM_SCHEDULER", "")
    if scheduler.strip() and scheduler.strip() != "local":
        from daylum.cluster import dask_runner

        settings["runner"] = dask_runner(scheduler=scheduler.strip(), paths=args.scene,
                                         allow_exec=args.allow_exec)
    from daylum.scene.checks import black_surfaces
    from daylum.trace.caustics import sampling_warnings

    notes, hidden = sampling_warnings(scene, sensors)  # light that sampling cannot follow
    for w in [*map(str, black_surfaces(scene)), *notes]:
        print(f"daylum grid: warning: {w}", file=sys.stderr)
    progress, bar = _progress_bar(len(sensors))
    try:
        res = daylum.drivers.irradiance(scene, sensors, progress=progress, **settings)
    finally:
        if bar is not None:
            bar.stop()
    for note in res.settings.get("notes", ()):
        print(f"daylum grid: warning: {note}", file=sys.stderr)
    import numpy as np

    meta = _metadata(args, res, sky)
    lux_err = np.hypot(res.lux_stderr, hidden / np.sqrt(12.0))  # daylum.trace.caustics
    values, errors = res.lux, lux_err
    quantity = "illuminance"
    if df is not None:  # DF % = E_in / E_out * 100, E_out = 7 pi Lz / 9 (daylum.sky.daylight)
        values, errors = values / df.outside_lux * 100, errors / df.outside_lux * 100
        quantity = "daylight_factor"
    text = format_grid(fmt, sensors, res.rgb, values, errors, meta, quantity=quantity)
    if not args.output and args.format is None and sys.stdout.isatty() and not args.quiet:
        print("daylum grid: one " + ("daylight factor (%)" if df is not None else
                                     "illuminance (lux)")
              + " per sensor, in the order of the points (for pipes); --format tsv "
              "adds positions, errors, the sky and the settings", file=sys.stderr)
    write_output(args.output, text)
    for w in _target_warnings(res, values, errors):
        print(f"daylum grid: warning: {w}", file=sys.stderr)
    if not args.quiet:
        print(_summary(res, values, errors, lux_err, df), file=sys.stderr)
    from daylum.results.target import unmet_target

    note = unmet_target(res.lux, lux_err, res.settings.get("target_error", 0), res.samples)
    if note:
        print(f"daylum grid: warning: {note}", file=sys.stderr)
    return 0


def _scene_and_sky(args, fmt: str):
    """(scene, daylight-factor sky or None, SkyRecord): the scene as given, or with a CIE
    overcast sky in place of its own for --daylight-factor."""
    import daylum.scene
    from daylum.errors import UsageError
    from daylum.sky.record import SkyRecord, sky_record

    kw = {"allow_exec": True} if args.allow_exec else {}
    if not args.daylight_factor:
        scene = daylum.scene.load(*args.scene, **kw)
        return scene, None, sky_record(scene)
    if fmt == "rgb" or (args.scheduler or os.environ.get("DAYLUM_SCHEDULER", "")
                        ).strip() not in ("", "local"):
        raise UsageError("--daylight-factor gives percentages (--format lux or tsv) and "
                         "runs on this machine only (no --scheduler)")
    from daylum.sky.daylight import daylight_factor_scene

    scene, df, notes = daylight_factor_scene(args.scene, ground_reflectance=(
        args.ground_reflectance), **kw)
    for note in notes:
        print(f"daylum grid: {note}", file=sys.stderr)
    sky = SkyRecord(f"daylum daylight-factor sky: CIE overcast (Moon & Spencer), ground "
                    f"reflectance {args.ground_reflectance:g}", df.outside_lux,
                    df.outside_lux, None)
    return scene, df, sky


def _summary(res, values, errors, lux_err, df) -> str:
    """The one summary line on standard error."""
    from daylum.results.grid_output import bounce_policy, summary_line

    if df is not None:
        from daylum.sky.daylight import daylight_factor_summary

        return (daylight_factor_summary(values, errors, res.seconds, df.outside_lux)
                + f"; {bounce_policy(res.settings)}")
    line = summary_line(res.lux, lux_err, res.seconds, bounce_policy(res.settings))
    if res.settings.get("cache_records"):
        line += f", irradiance cache of {res.settings['cache_records']} records"
    return line


def _target_warnings(res, values, errors) -> list[str]:
    """A warning when sensors end above the target error (time limit or sample cap)."""
    from daylum.results.grid_output import rms_relative_error

    st = res.settings
    target = st["target_error"]
    if not target:
        return []
    rms, worst = rms_relative_error(values, errors)
    if worst <= target:
        return []
    why = (f"--time-limit {st['time_limit']:g} s stopped the sampling" if st.get("timed_out")
           else f"sensors reached {st['max_samples']} paths")
    return [f"target error {100 * target:g} % not reached ({why}): rms {100 * rms:.2f} %, "
            f"worst {100 * worst:.2f} % (relative standard error)"]


def _metadata(args, res, sky) -> dict:
    """``# key: value`` lines of a TSV result (the convention docs/architecture.md gives)."""
    import datetime
    import shlex

    from daylum.core.version import __version__
    from daylum.results.grid_output import bounce_policy, rms_relative_error

    st = res.settings
    meta = {"scene": shlex.join(args.scene)}  # read back with shlex.split
    if sky is not None:
        meta.update(sky.meta())
    else:
        meta["sky"] = "none (no distant sources: electric light only)"
    meta["settings"] = (
        f"--bounces {st['bounces']} --samples {st['samples']} --seed {st['seed']}"
        + (f" --target-error {st['target_error']}" if st["target_error"] else " --target-error 0")
        + (f" --time-limit {st['time_limit']:g}" if st["time_limit"] else "")
        + (" --direct-only" if st["direct_only"] else "")
        + (f" --cache on --cache-accuracy {st['cache_accuracy']:g}"
           f" ({st['cache_records']} records)" if st.get("cache_records") else " --cache off"))
    meta["bounces"] = bounce_policy(st)
    rms, worst = rms_relative_error(res.lux, res.lux_stderr)
    reached = not st["target_error"] or worst <= st["target_error"]
    meta["error"] = (f"rms {100 * rms:.3g} %, worst {100 * worst:.3g} % (relative standard "
                     "error)" + ("" if reached else
                                 f"; target {100 * st['target_error']:g} % NOT reached"
                                 + (" (time limit)" if st.get("timed_out") else "")))
    meta["date"] = datetime.datetime.now().isoformat(timespec="seconds")
    meta["software"] = f"daylum {__version__}"
    return meta


def _progress_bar(total: int):
    """A rich progress bar on stderr when it is a terminal, else (None, None)."""
    if not sys.stderr.isatty():
        return None, None
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    bar = Progress(TextColumn("tracing"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
                   TimeRemainingColumn(), console=Console(stderr=True), transient=True)
    task = bar.add_task("trace", total=total)
    bar.start()

    def progress(done, tot):
        bar.update(task, completed=done, total=tot)

    return progress, bar
