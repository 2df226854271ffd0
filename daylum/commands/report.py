"""``daylum report``: illuminance compliance report (self-contained HTML plus JSON summary)."""

from __future__ import annotations

import argparse

HELP = "illuminance compliance report against a standard (HTML + JSON)"
DESCRIPTION = """\
Judge grid results against a standard and write a report:
  daylum report office.tsv --criteria en12464-1:office-writing -o report.html
writes report.html (self-contained: falsecolour plans embedded) and report.json beside it.

RESULTS are files of 'daylum grid --format tsv' (points, lux and lux_stderr per sensor, and
'# key: value' metadata lines naming the scene, sky and settings), one grid per file. One
value per line works too (give --points for the positions; no error estimate then).

Per grid the report gives Emin, Eavg (area-weighted), Emax, median, U0 = Emin/Eavg,
Emin/Emax, the share of the area above each threshold, each with its estimated error
(the mean's error propagated from the sensors' standard errors; the others by a seeded
parametric bootstrap), and a verdict per rule: pass, fail, or marginal when the estimate is
within 2 standard errors of the limit (the calculation's error could change the verdict).

Criteria shipped in reports/criteria/: en12464-1 (targets office-filing, office-writing,
office-technical-drawing, office-meeting, classroom, classroom-adult, corridor,
school-corridor; --param maintenance_factor=0.8 for new-installation results), en17037
(levels minimum/medium/high, illuminance method), en17037-df (daylight factor method, needs
--param ev_d=LUX), leed-v4.1-daylight (option 2, 300-3,000 lx; use --combine all with the
9 a.m. and 3 p.m. results), breeam-hea01 (average daylight factor; targets office, school).
Your own criteria: a TOML or JSON file in the same schema (docs/report.md).

Annual results (the folder of 'daylum annual'):
  daylum report RESULTS/ --criteria leed-v4.1-daylight-option1 -o leed.html
  daylum report RESULTS/ --criteria en17037-annual -o en17037.html
judge metrics.json's sDA300/50%, ASE1000,250 and EN 17037 shares of daylight hours, and draw
the DA and ASE maps (docs/annual.md, "Reports").
"""


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("results", nargs="+", metavar="RESULTS", help="grid results, one per grid")
    p.add_argument("--criteria", required=True, metavar="NAME[:TARGET]",
                   help="shipped criteria name or a .toml/.json file, optionally :TARGET")
    p.add_argument("--target", help="target (task area, level) within the criteria")
    p.add_argument("-o", "--output", required=True, metavar="REPORT.html", help="HTML report")
    p.add_argument("--json", metavar="FILE.json",
                   help="JSON summary (default: the report's name with .json)")
    p.add_argument("--points", metavar="GRID.pts",
                   help="sensor positions for results that have none (one value per line)")
    p.add_argument("--scene", action="append", metavar="SCENE.rad",
                   help="scene file to draw under the plans, repeat for several (default: "
                        "the results' 'scene' metadata)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="set a parameter of the criteria file (e.g. ev_d=14900)")
    p.add_argument("--outside-lux", type=float, metavar="LUX",
                   help="unobstructed horizontal illuminance, to turn lux into daylight "
                        "factors or back when the criteria need the other")
    p.add_argument("--combine", choices=("none", "all"), default="none",
                   help="all: judge all results as one grid, a sensor counting only where "
                        "every result meets the rule (LEED 9 a.m. and 3 p.m.)")
    p.add_argument("--df", action="store_true", help="the results are daylight factors (%%)")
    p.add_argument("--thresholds", metavar="V1,V2,...",
                   help="extra thresholds for the area-share table (unit of the results)")
    p.add_argument("--title", default="", help="report title")
    p.add_argument("--views", default="plan", metavar="plan,3d",
                   help="falsecolour pictures per grid: plan, 3d or plan,3d (default plan)")
    p.add_argument("--no-pictures", action="store_true", help="leave out the falsecolour plans")


def run(args) -> int:
    from daylum.report import annual

    if any(annual.is_annual_results(r) for r in args.results) or \
            annual.is_annual_criteria(args.criteria):
        return annual.run(args)  # a 'daylum annual' results folder
    import os
    import shlex
    import sys
    from pathlib import Path

    import numpy as np

    from daylum.errors import UsageError
    from daylum.report.criteria import load_criteria, parse_params
    from daylum.report.document import draw_picture, grid_report, report_context, write_report
    from daylum.report.verdict import select_targets
    from daylum.results.gridvalues import load_grid

    views = tuple(v.strip() for v in args.views.split(",") if v.strip())
    if not views or any(v not in ("plan", "3d") for v in views):
        raise UsageError(f"--views must be plan, 3d or plan,3d, got {args.views!r}")
    if not args.output.lower().endswith((".html", ".htm")):
        raise UsageError(f"-o {args.output}: the report is HTML (name it .html)")
    from daylum.fileio import check_output

    check_output(args.output)
    check_output(args.json or os.path.splitext(args.output)[0] + ".json")
    name, _, target = args.criteria.partition(":")
    if target and args.target and target != args.target:
        raise UsageError(f"--criteria {args.criteria} and --target {args.target} disagree")
    criteria = load_criteria(name, parse_params(args.param))
    targets = select_targets(criteria, target or args.target)
    thresholds = ()
    if args.thresholds:
        try:
            thresholds = tuple(float(v) for v in args.thresholds.split(",") if v.strip())
        except ValueError:
            raise UsageError(f"--thresholds must be numbers, got {args.thresholds!r}") from None
    grids = [load_grid(r, args.points, quantity="daylight_factor" if args.df else None)
             for r in args.results]
    groups = [grids] if args.combine == "all" else [[g] for g in grids]
    from daylum.report.document import rule_marks
    from daylum.viz.palette import auto_scale

    tops = {}
    for unit in {g.unit for g in grids}:  # one legend per unit for the whole report
        values = np.concatenate([g.values for g in grids if g.unit == unit])
        tops[unit] = auto_scale(values, marks=rule_marks(targets, unit, args.outside_lux)).top
    reports = []
    for group in groups:
        g = group[0]
        label = g.meta.get("grid") or Path(g.file).stem
        if len(group) > 1:
            label = f"{label} (all of {len(group)} results)"
        rep = grid_report(label, group, targets, outside_lux=args.outside_lux,
                          thresholds=thresholds or _default_thresholds(g.unit),
                          combine=len(group) > 1)
        if not args.no_pictures:
            scene = args.scene
            if scene is None and g.meta.get("scene"):
                scene = [_scene_path(p, Path(g.file).parent)
                         for p in _scene_names(g.meta["scene"])]
            ol = args.outside_lux
            if ol is None and "outside_lux" in g.meta:
                try:
                    ol = float(g.meta["outside_lux"])
                except ValueError:
                    ol = None  # grid_report has already said what is wrong with it
            draw_picture(rep, g, targets, scene, views=views, top=tops[g.unit],
                         outside_lux=ol)
        reports.append(rep)
    title = args.title or f"Daylight and illuminance report: {criteria.name}"
    command = "daylum report " + " ".join(shlex.quote(a) for a in sys.argv[2:]) \
        if len(sys.argv) > 1 and sys.argv[1] == "report" else "daylum report"
    ctx = report_context(reports, criteria, targets, title=title, command=command)
    json_path = args.json or os.path.splitext(args.output)[0] + ".json"
    write_report(ctx, args.output, json_path)
    for caveat in ctx["caveats"]:
        print(f"daylum report: {caveat}", file=sys.stderr)
    for rep in reports:
        verdicts = ", ".join(f"{v.target.id}: {v.verdict}" for v in rep.verdicts)
        print(f"{rep.name}: {verdicts}", file=sys.stderr)
        for v in rep.verdicts:  # which rule failed, and by how much
            for why in v.failed():
                print(f"  {v.target.id} {v.verdict}: {why}", file=sys.stderr)
    return 0


def _scene_names(text: str) -> list[str]:
    """The scene files of a ``# scene:`` line: shell-quoted (as daylum grid writes them);
    a line from an older daylum with an unbalanced quote is split at blanks."""
    import shlex

    try:
        return shlex.split(text)
    except ValueError:
        return text.split()


def _scene_path(name: str, results_dir):
    """A scene file named in results metadata: absolute, else relative to the results file,
    else relative to the current directory (where 'daylum grid' wrote it as given)."""
    from pathlib import Path

    p = Path(name)
    if p.is_absolute() or not (results_dir / p).exists():
        return str(p)
    return str(results_dir / p)


def _default_thresholds(unit: str) -> tuple[float, ...]:
    return (0.5, 1.0, 2.0, 3.0, 5.0) if unit == "%" else (100.0, 300.0, 500.0, 750.0, 1000.0)
