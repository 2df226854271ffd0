"""``daylum annual``: climate-based annual daylight (hourly illuminance, DA, sDA, ASE, UDI)."""

from __future__ import annotations

import argparse
import os
import sys

HELP = "annual daylight: hourly illuminance from a weather file, sDA, ASE, UDI, DA, EN 17037"

DESCRIPTION = """\
Compute the illuminance at sensor points for every hour of a weather file, and the annual
metrics of IES LM-83 / LEED v4.1 (sDA300/50%, ASE1000,250), UDI, DA and EN 17037.

The scene holds no sky: each hour's sky is made from the weather file's direct-normal and
diffuse-horizontal irradiance with the Perez all-weather model, as 'gendaylit -W' does (sun
position as gendaylit, ground reflectance --ground-reflectance). A scene with its own sky or
sun is an error (--ignore-scene-sky leaves them out, with a warning).

Method: daylight coefficients from the path tracer. Each sensor's paths are traced once under
a sky of radiance 1; every path that reaches the sky adds its throughput to the sky bin it
leaves through (Reinhart subdivision MF:--sky-mf above the horizon). An hour is then a dot
product with that hour's sky. The sun's disc is never binned: shadow rays per sensor and
sun-up hour (to the disc's centre and rim, through glass at the hour's angle; spread over
the disc in a penumbra) give its direct light exactly; its interreflected light comes from
the coefficients, pooled over MF:--sun-mf patches. Each hour's standard error comes from
groups of passes. Large grids: the coefficients are traced in blocks of sensors, and
--scheduler sends them (and the sun rays) to a dask cluster. See docs/annual.md.

Occupancy: --occupancy 8-18 (default: 8:00-18:00 local standard time, every day: LEED/LM-83)
or --schedule FILE (one 0/1 per hour of the weather file).

Blinds: --shade FILE adds FILE (blinds drawn) to the scene for the hours in which more than
--shade-fraction (default 2 %) of the sensors receive more than --shade-lux (default 1,000 lx)
of direct sun, as LM-83 does. direct_sun is always without blinds.

Annual glare: --views FILE (x y z dx dy dz per line: the eye and the direction it looks in)
traces each view as a sensor facing the view direction, so its hourly illuminance is the
vertical illuminance at the eye Ev, and adds the simplified daylight glare probability
DGPs = 6.22e-5 Ev + 0.184 (Wienold 2009) of every hour with its standard error, and the EN
17037 glare classes: DGP 0.35 (high), 0.40 (medium), 0.45 (minimum) exceeded in at most 5 %
of the occupied hours. DGPs leaves out the contrast of glare sources: hours with the sun's
disc in front of the eye are counted apart (sun_in_view_hours). Files: dgp.npy, views.tsv.

Output folder (-o RESULTS/, written atomically): illuminance.npy and direct_sun.npy (hours x
sensors, float32 lux; .csv too for at most 2,000 sensors), sensors.tsv (per-sensor metrics),
metrics.json (grid metrics with standard errors, the place, the settings).

examples:
  daylum annual room.rad --points floor.pts --weather site.epw -o results/
  daylum annual office.rad -p office.pts --weather site.wea -o res/ --occupancy 7-19
  daylum annual office.rad -p office.pts --weather site.epw -o res/ --shade blinds.rad
  daylum annual office.rad -p office.pts --views desks.pts --weather site.epw -o res/
"""


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", nargs="+", help="scene files (.rad), read in order; no sky")
    p.add_argument("--points", "-p", metavar="FILE", required=True,
                   help="sensor points file (x y z dx dy dz per line)")
    p.add_argument("--weather", metavar="FILE", required=True,
                   help="weather file: EnergyPlus .epw, Radiance .wea or NREL TMY3 .csv")
    p.add_argument("-o", "--output", metavar="RESULTS", required=True,
                   help="results folder to write (new, empty, or earlier daylum annual "
                        "results, which it replaces)")
    occ = p.add_mutually_exclusive_group()
    occ.add_argument("--occupancy", metavar="H1-H2", default=None,
                     help="occupied hours of every day, local standard time (default 8-18; "
                          "several as 8-12,13-18)")
    occ.add_argument("--schedule", metavar="FILE",
                     help="occupancy schedule: one 0/1 per hour of the weather file")
    p.add_argument("--views", metavar="FILE", default=None,
                   help="view points for annual glare: x y z dx dy dz per line, the eye and "
                        "the direction it looks in; adds the hourly simplified DGP and the "
                        "EN 17037 glare classes to the results")
    p.add_argument("--ground-reflectance", type=float, default=0.2, metavar="RHO",
                   help="reflectance of the ground outside (default 0.2, as gendaylit -g)")
    p.add_argument("--shade", metavar="FILE", action="append", default=None,
                   help="scene file(s) added to the scene when the blinds are drawn "
                        "(LM-83's rule: see --shade-fraction, --shade-lux)")
    p.add_argument("--shade-fraction", type=float, default=0.02, metavar="F",
                   help="blinds drawn in an hour when more than this share of the sensors "
                        "(default 0.02) gets more than --shade-lux of direct sun")
    p.add_argument("--shade-lux", type=float, default=1000.0, metavar="LUX",
                   help="direct-sun illuminance of the blinds rule (default 1000)")
    p.add_argument("--ignore-scene-sky", action="store_true",
                   help="leave out the scene's own sky and sun (with a warning) instead of "
                        "stopping")
    from daylum.commands.options import add_tracing_options

    add_tracing_options(
        p, samples_help="paths per sensor for its coefficients (default 1024)",
        target_help="relative standard error of each sensor's illuminance summed over the "
                    "year to reach (default 0.01; 0: just --samples)",
        omit=("--cache", "--cache-accuracy", "--direct-only"))  # coefficients: full paths
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT", default=None,
                   help="trace the coefficients on this dask.distributed cluster (default: "
                        "$DAYLUM_SCHEDULER if set; 'local': this machine); the scene files "
                        "travel with the job; the sun rays and the hours run here")
    p.add_argument("--sky-mf", type=int, default=4, metavar="MF",
                   help="Reinhart subdivision of the sky bins (default 4: 2,305 bins)")
    p.add_argument("--sun-mf", type=int, default=1, metavar="MF",
                   help="subdivision the sun's interreflected light is pooled over "
                        "(default 1: the 145 Tregenza patches)")
    p.add_argument("--da", type=float, default=300.0, metavar="LUX",
                   help="daylight autonomy threshold (default 300)")
    p.add_argument("--udi", type=float, nargs=2, default=(100.0, 3000.0),
                   metavar=("LOW", "HIGH"), help="UDI limits (default 100 3000)")
    p.add_argument("--ase", type=float, nargs=2, default=(1000.0, 250.0),
                   metavar=("LUX", "HOURS"), help="ASE direct-sun lux and hours (default "
                                                  "1000 250)")
    p.add_argument("--quiet", "-q", action="store_true", help="no summary or warnings")


def run(args) -> int:
    import daylum.scene
    from daylum.annual.metrics import MetricSettings
    from daylum.annual.schedule import DEFAULT_OCCUPANCY, occupancy_hours, read_schedule
    from daylum.annual.trace import annual_trace, prepare
    from daylum.annual.weather import read_weather
    from daylum.errors import UsageError
    from daylum.results.points import read_points

    def say(msg):
        if not args.quiet:
            print(f"daylum annual: {msg}", file=sys.stderr)

    from daylum.annual.output import check_output_folder

    check_output_folder(args.output)  # before the long work
    metric_settings = MetricSettings(da=args.da, udi_low=args.udi[0], udi_high=args.udi[1],
                                     ase_lux=args.ase[0], ase_hours=args.ase[1])
    if not 0 <= args.shade_fraction < 1 or args.shade_lux <= 0:
        raise UsageError("--shade-fraction is a fraction between 0 and 1, --shade-lux positive")
    sensors = read_points(args.points)
    weather = read_weather(args.weather)
    if args.schedule:
        occupied = read_schedule(args.schedule, weather)
    else:
        occupied = occupancy_hours(args.occupancy or DEFAULT_OCCUPANCY, weather)
    kw = {"allow_exec": True} if args.allow_exec else {}
    loaded = [(list(args.scene), daylum.scene.load(*args.scene, **kw))]
    scene, warns = prepare(loaded[0][1], args.ignore_scene_sky)
    shade = None
    if args.shade:
        loaded.append(([*args.scene, *args.shade], daylum.scene.load(*args.scene, *args.shade,
                                                                     **kw)))
        shade, w2 = prepare(loaded[1][1], args.ignore_scene_sky, "scene with blinds")
        warns += [w for w in w2 if w not in warns]
    for w in warns:
        say(w)
    from daylum.commands.options import tracing_settings

    settings = tracing_settings(args)
    views = read_points(args.views) if args.views else None
    n_sensors = len(sensors)
    if views is not None:  # (an empty file is an error of read_points)
        import numpy as np

        sensors = np.vstack([sensors, views])  # a view is a sensor facing its direction
    if settings.get("workers") is None and len(sensors) < 16:
        settings["workers"] = 1  # not worth starting processes
    scheduler = args.scheduler if args.scheduler is not None else \
        os.environ.get("DAYLUM_SCHEDULER", "")
    runners = None
    if scheduler.strip() and scheduler.strip() != "local":
        from daylum.cluster import dask_runner

        def bound(paths, sc):
            """Each scene goes to the cluster as its files; the workers add the basis sky."""
            make = dask_runner(scheduler=scheduler.strip(), paths=paths,
                               allow_exec=args.allow_exec)
            return lambda st: make(sc, st)

        runners = [bound(paths, sc) for paths, sc in loaded]
    import tempfile
    from pathlib import Path

    # large hourly matrices live as memory maps beside the results until they are written
    scratch = tempfile.TemporaryDirectory(prefix=".daylum-annual-",
                                          dir=Path(args.output).resolve().parent)
    progress, bar = _progress_bar()
    try:
        res = annual_trace(scene, sensors, weather, shade=shade,
                           ground_reflectance=args.ground_reflectance, sky_mf=args.sky_mf,
                           sun_mf=args.sun_mf, shade_fraction=args.shade_fraction,
                           shade_lux=args.shade_lux, progress=progress, runners=runners,
                           out_dir=scratch.name, rule_sensors=n_sensors, **settings)
    except BaseException:
        scratch.cleanup()
        raise
    finally:
        if bar is not None:
            bar.stop()
    with scratch:
        return _finish(args, res, weather, sensors, occupied, metric_settings, say, n_sensors)


def _finish(args, res, weather, sensors, occupied, metric_settings, say, n) -> int:
    """Metrics, the results folder and the summary line of a finished run; sensors beyond
    the first n are the view points of annual glare."""
    import numpy as np

    from daylum.annual.metrics import annual_metrics
    from daylum.annual.output import write_results
    from daylum.annual.schedule import DEFAULT_OCCUPANCY

    for w in res.warnings:
        say(w)
    ill, sun, se = res.illuminance[:, :n], res.direct_sun[:, :n], \
        None if res.stderr is None else res.stderr[:, :n]
    metrics = annual_metrics(ill, sun, occupied, weather, settings=metric_settings, stderr=se)
    glare, views = None, {}
    if len(sensors) > n:
        from daylum.annual.glare import annual_glare

        vse = None if res.stderr is None else res.stderr[:, n:]
        glare = annual_glare(res.illuminance[:, n:], res.direct_sun[:, n:], occupied,
                             sensors[n:], stderr=vse)
        views = dict(glare=glare, view_illuminance=res.illuminance[:, n:], view_stderr=vse)
    info = dict(res.settings)
    info.update(scene=list(args.scene), shade=args.shade, weather=args.weather,
                occupancy=None if args.schedule else (args.occupancy or DEFAULT_OCCUPANCY),
                schedule=args.schedule, views=args.views,
                shaded_hours=int(np.count_nonzero(res.shaded)),
                seconds=round(res.seconds, 3),
                samples_per_sensor=[int(res.samples.min()), int(res.samples.max())])
    write_results(args.output, weather, sensors[:n], ill, sun, occupied, metrics, info,
                  stderr=se, **views)
    if not args.quiet:
        g = metrics.grid
        parts = [f"{k} {v:.1f}" for k, v in g.items() if isinstance(v, (int, float))][:4]
        if glare is not None:
            parts.append(f"{len(sensors) - n} views, glare class {glare.level}")
        print(f"daylum annual: {n} sensors x {len(weather.month)} hours in "
              f"{res.seconds:.1f} s; " + ", ".join(parts) + f"; written to {args.output}",
              file=sys.stderr)
    return 0


def _progress_bar():
    """A rich progress bar on stderr when it is a terminal, else (None, None)."""
    if not sys.stderr.isatty():
        return None, None
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    bar = Progress(TextColumn("daylight coefficients"), BarColumn(),
                   TextColumn("{task.percentage:>3.0f}%"), TimeRemainingColumn(),
                   console=Console(stderr=True), transient=True)
    task = bar.add_task("annual", total=1)
    bar.start()

    def progress(done, tot):
        bar.update(task, completed=done, total=tot)

    return progress, bar
