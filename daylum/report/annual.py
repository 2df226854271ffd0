"""``daylum report RESULTS/``: annual results (a ``daylum annual`` folder) against criteria.

Annual criteria files have the schema of the single-sky ones (docs/report.md) with
``quantity = "annual"``; a rule's ``figure`` names a grid figure of metrics.json (``sDA``,
``ASE``, ``UDI_useful``, ``DA_mean``, ``EN17037_minimum_target_share``, ...) in its unit (%).
A rule passes or fails on the figure; it is "marginal" when the figure lies within 2 standard
errors of its limit (the errors metrics.json carries when the tracer gave them). The targets
with a ``level`` are the points or levels; the best one passed is reported.

Annual glare figures (``glare_high_exceedance`` ...: the worst view's % of occupied hours above
the class's DGP limit) exist only when the study had view points (``daylum annual --views``);
without them a rule on such a figure is "not assessed", and so is its target.
"""

from __future__ import annotations

import datetime as _dt
import os
from dataclasses import dataclass, field
from pathlib import Path

from daylum.annual.output import is_results_folder, read_results
from daylum.core.version import __version__
from daylum.errors import DataError, DaylumError, UsageError
from daylum.report.criteria import (
    OPS,
    Criteria,
    Rule,
    Target,
    _number,
    _parse_file,
    _unknown,
    criteria_table,
    find_criteria,
    parse_params,
    read_targets,
)
from daylum.report.document import write_report
from daylum.report.verdict import select_targets
from daylum.results.gridvalues import GridValues
from daylum.viz.palette import Scale, auto_scale
from daylum.viz.plan_map import MapStyle, render_map
from daylum.viz.png import encode_png
from daylum.viz.scene_mesh import load_scene_mesh

MARGIN_SE = 2.0
_TOP_KEYS = {"schema", "name", "title", "source", "quantity", "evaluate", "note", "params",
             "targets"}
_TARGET_KEYS = {"title", "ref", "level", "note", "rules"}
_RULE_KEYS = {"figure", "op", "value", "text", "ref"}


def is_annual_results(path: str) -> bool:

    return os.path.isdir(path) and is_results_folder(path)


def is_annual_criteria(name: str) -> bool:
    """True if the criteria file (path or shipped name) says ``quantity = "annual"``."""
    try:
        data = _parse_file(find_criteria(name.partition(":")[0]))
    except (UsageError, DataError, OSError):
        return False
    return isinstance(data, dict) and data.get("quantity") == "annual"


def load_annual_criteria(name: str, params: dict[str, float] | None = None) -> Criteria:
    """Read and check an annual criteria file; DataError naming the key on a bad one."""
    file, data = criteria_table(name, _TOP_KEYS)
    if data.get("quantity") != "annual":
        raise DataError("quantity: an annual criteria file says quantity = \"annual\"", file)
    p = {k: _number(v, f"params.{k}", file, {}) for k, v in dict(data.get("params", {})).items()}
    p.update(params or {})
    def rule(r, w):
        if not isinstance(r, dict):
            raise DataError(f"{w}: must be a table", file)
        _unknown(r, _RULE_KEYS, w, file)
        if not isinstance(r.get("figure"), str):
            raise DataError(f"{w}.figure: name a figure of metrics.json (sDA, ASE, ...)",
                            file)
        if r.get("op") not in OPS:
            raise DataError(f"{w}.op: must be one of {', '.join(OPS)}", file)
        if "value" not in r:
            raise DataError(f"{w}: missing key 'value'", file)
        value = _number(r["value"], f"{w}.value", file, p)
        text = str(r.get("text") or f"{r['figure']} {r['op']} {value:g} %")
        return Rule(r["figure"], r["op"], value, "annual", text, ref=str(r.get("ref", "")))

    targets = read_targets(data, file, _TARGET_KEYS, rule)
    return Criteria(str(data["name"]) if "name" in data else Path(file).stem,
                    str(data.get("title", "")), str(data.get("source", "")),
                    str(data.get("evaluate", "all")), targets, p, str(data.get("note", "")),
                    file)


@dataclass(frozen=True)
class AnnualVerdict:
    target: Target
    rules: tuple[dict, ...]
    verdict: str

    def as_dict(self) -> dict:
        t = self.target
        return {"target": t.id, "title": t.title, "ref": t.ref, "level": t.level,
                "note": t.note, "verdict": self.verdict, "rules": list(self.rules)}


def judge_rule(rule: Rule, value: float, stderr: float | None) -> dict:
    """pass / fail, or marginal within 2 standard errors of the limit."""
    ok = OPS[rule.op](value, rule.value)
    est = f"{value:.1f} %" + ("" if stderr is None else f" ± {float(f'{stderr:.2g}'):g} %")
    lim = f"{rule.value:g} %"
    if stderr and abs(value - rule.value) <= MARGIN_SE * stderr:
        verdict = "marginal"
        why = (f"{est}: {'meets' if ok else 'misses'} the limit {lim} by less than "
               f"{MARGIN_SE:g} standard errors; the estimated error could change the verdict")
    elif ok:
        verdict, why = "pass", f"{est} {rule.op} {lim}"
    else:
        verdict, why = "fail", f"{est} does not satisfy {rule.op} {lim}"
    if stderr is None:
        why += " (no error estimate in the results)"
    return {"rule": rule.text, "ref": rule.ref, "figure": rule.figure, "op": rule.op,
            "limit": rule.value, "value": value, "stderr": stderr, "verdict": verdict,
            "explanation": why}


NOT_ASSESSED = "not assessed"


def _not_assessed(rule: Rule) -> dict:
    return {"rule": rule.text, "ref": rule.ref, "figure": rule.figure, "op": rule.op,
            "limit": rule.value, "value": None, "stderr": None, "verdict": NOT_ASSESSED,
            "explanation": "the study has no view points (daylum annual --views VIEWS.pts "
                           "gives the annual glare figures)"}


def judge_results(metrics: dict, targets: list[Target], where: str) -> list[AnnualVerdict]:
    grid = metrics.get("grid", {})
    se = metrics.get("grid_stderr") or {}
    out = []
    for t in targets:
        rules = []
        for r in t.rules:
            if r.figure not in grid and r.figure.startswith("glare_") and \
                    "glare" not in metrics:
                rules.append(_not_assessed(r))
                continue
            if r.figure not in grid:
                raise DataError(f"criteria figure {r.figure!r} is not in metrics.json (it has "
                                f"{', '.join(grid)})", where)
            rules.append(judge_rule(r, float(grid[r.figure]),
                                    None if r.figure not in se else float(se[r.figure])))
        kinds = {r["verdict"] for r in rules}
        verdict = "fail" if "fail" in kinds else "marginal" if "marginal" in kinds else \
            NOT_ASSESSED if kinds == {NOT_ASSESSED} else "pass"
        out.append(AnnualVerdict(t, tuple(rules), verdict))
    return out


@dataclass
class AnnualReport:
    """One results folder: its figures, verdicts and pictures."""

    name: str
    folder: str
    metrics: dict
    verdicts: list[AnnualVerdict]
    best: str | None
    pictures: list[tuple[str, bytes]] = field(default_factory=list)  # (metric, PNG)
    notes: list[str] = field(default_factory=list)

    def picture_uris(self) -> list[tuple[str, str]]:
        import base64

        return [(m, "data:image/png;base64," + base64.b64encode(png).decode("ascii"))
                for m, png in self.pictures]

    def as_dict(self) -> dict:
        m = self.metrics
        return {"name": self.name, "folder": self.folder, "figures": m.get("grid", {}),
                "stderr": m.get("grid_stderr"), "en17037": m.get("en17037"),
                "occupied_hours": m.get("occupied_hours"),
                "daylight_hours": m.get("daylight_hours"), "weather": m.get("weather"),
                "settings": m.get("settings"), "verdicts": [v.as_dict() for v in self.verdicts],
                "best_level": self.best, "notes": self.notes}


def _best(verdicts: list[AnnualVerdict]) -> str | None:
    passed = [v for v in verdicts if v.verdict == "pass" and v.target.level is not None]
    return max(passed, key=lambda v: v.target.level).target.id if passed else None


def _glare_notes(rep: AnnualReport, glare: dict | None) -> None:
    """What the annual glare figures mean and where the simplified DGP is out of its depth."""
    if not glare:
        return
    rep.notes.append(
        f"annual glare at {glare['views']} view points: simplified DGP from the vertical "
        f"illuminance at the eye ({glare['formula']}); a class is reached when its DGP limit "
        f"is exceeded in at most {glare['exceedance_limit_percent']:g} % of the "
        f"{glare['occupied_hours']} occupied hours at every view; class reached: "
        f"{glare['level']}")
    sun = [h for h in glare.get("sun_in_view_hours", []) if h > 0]
    if sun:
        rep.notes.append(
            f"{len(sun)} of the views see the sun's disc in up to {max(sun)} occupied hours: "
            "the simplified DGP leaves out the contrast of glare sources and underestimates "
            "glare in those hours (evaluate them with daylum glare on a fisheye)")


def _pictures(rep: AnnualReport, results, scene: list[str] | None) -> None:
    """DA and ASE maps of the sensors (falsecolour plans, off screen)."""
    import numpy as np


    mesh = None
    if scene:
        try:

            mesh = load_scene_mesh(scene)
        except DaylumError as err:
            rep.notes.append(f"scene not drawn ({err})")
    names = [c for c in results.columns if c.startswith(("DA", "ASE")) and "_stderr" not in c]
    for name in names:
        vals, _, unit = results.column(name)
        grid = GridValues(np.asarray(vals, float), None, results.points)
        label = f"{name} ({unit})"
        scale = Scale(top=100.0, steps=10, unit="%", label=label) if unit == "%" else \
            auto_scale(vals, unit=unit, label=label)
        try:
            img = render_map(grid, scale, MapStyle(view="plan", size=(900, 600),
                                                   contours=tuple(scale.levels()[1:-1]),
                                                   title=f"{rep.name}: {name}"), mesh)
            rep.pictures.append((name, encode_png(img)))
        except DaylumError as err:
            rep.notes.append(f"no {name} picture: {err}")
            return


def run(args) -> int:
    """``daylum report`` on annual results folders (called from daylum.commands.report)."""
    import shlex
    import sys


    if not args.output.lower().endswith((".html", ".htm")):
        raise UsageError(f"-o {args.output}: the report is HTML (name it .html)")
    name, _, target = args.criteria.partition(":")
    if not is_annual_criteria(name):
        raise UsageError(f"--criteria {name}: annual results need annual criteria "
                         "(leed-v4.1-daylight-option1, en17037-annual or a file with "
                         "quantity = \"annual\")")
    for r in args.results:
        if not is_annual_results(r):
            raise UsageError(f"{r}: criteria {name} are for the results folder of "
                             "'daylum annual' (with metrics.json)")
    criteria = load_annual_criteria(name, parse_params(args.param))
    targets = select_targets(criteria, target or args.target)
    reports = []
    for folder in args.results:
        res = read_results(folder)
        m = res.metrics
        rep = AnnualReport(Path(folder.rstrip("/")).name, folder, m,
                           judge_results(m, targets, str(Path(folder) / "metrics.json")), None)
        rep.best = _best(rep.verdicts)
        if not m.get("grid_stderr"):
            rep.notes.append("the results carry no standard errors: verdicts cannot say "
                             "whether the estimated error could change them")
        if m.get("sensor_weighting") == "equal":
            rep.notes.append("every sensor counts for the same area (the grid's own spacing "
                             "is taken as uniform)")
        _glare_notes(rep, m.get("glare"))
        if not args.no_pictures:
            _pictures(rep, res, args.scene)
        reports.append(rep)
    overall = [v.verdict for r in reports for v in r.verdicts if v.target.level is not None]

    command = "daylum report " + " ".join(shlex.quote(a) for a in sys.argv[2:]) \
        if len(sys.argv) > 1 and sys.argv[1] == "report" else "daylum report"
    ctx = {"title": args.title or f"Annual daylight report: {criteria.name}",
           "generated": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
           "daylum_version": __version__, "command": command,
           "criteria": {"name": criteria.name, "title": criteria.title,
                        "source": criteria.source, "note": criteria.note,
                        "file": os.path.basename(criteria.file),
                        "targets": [{"id": t.id, "title": t.title, "ref": t.ref,
                                     "note": t.note} for t in targets]},
           "best_level": [r.best for r in reports],
           "overall": "fail" if "fail" in overall else "marginal" if "marginal" in overall
           else "pass",
           "grids": reports}
    json_path = args.json or os.path.splitext(args.output)[0] + ".json"
    write_report(ctx, args.output, json_path, template="annual.html.j2")
    for rep in reports:
        g = rep.metrics.get("grid", {})
        verdicts = ", ".join(f"{v.target.id}: {v.verdict}" for v in rep.verdicts)
        glare = rep.metrics.get("glare")
        judged = any(r["figure"].startswith("glare_") for v in rep.verdicts for r in v.rules)
        cls = f"; glare class: {glare['level']}" if glare and judged else ""
        print(f"{rep.name}: sDA {g.get('sDA', float('nan')):.1f} %, ASE "
              f"{g.get('ASE', float('nan')):.1f} %; {verdicts}; best: {rep.best or 'none'}"
              f"{cls}", file=sys.stderr)
    return 0
