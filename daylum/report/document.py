"""Assemble a compliance report: figures, verdicts, pictures; write HTML (jinja2) and JSON.

The HTML is self-contained: falsecolour plans are embedded as base64 PNG data URIs and the
area charts as inline SVG, so the file can be mailed or archived alone. The JSON summary
beside it holds the same figures and verdicts for other tools.
"""

from __future__ import annotations

import base64
import datetime as _dt
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from daylum.core.version import __version__
from daylum.errors import DaylumError, UsageError
from daylum.fileio import atomic_write
from daylum.report.chart import exceedance_svg
from daylum.report.criteria import Criteria, Target
from daylum.report.stats import CombinedStats, GridStats, grid_stats
from daylum.report.verdict import TargetVerdict, best_level, judge_target
from daylum.results.gridvalues import GridValues
from daylum.viz.palette import Scale, auto_scale, nice_steps
from daylum.viz.plan_map import MapStyle, render_map
from daylum.viz.png import encode_png
from daylum.viz.scene_mesh import load_scene_mesh

#: Metadata keys shown first, in this order (others follow alphabetically).
META_ORDER = ("grid", "scene", "sky", "settings", "quantity", "outside_lux", "points",
              "command", "software", "date")


@dataclass
class GridReport:
    """One grid (one results file, or several combined) with everything the report shows."""

    name: str
    files: list[str]
    unit: str
    stats: GridStats | CombinedStats
    summary: dict
    verdicts: list[TargetVerdict]
    meta: dict
    pictures: list[tuple[str, bytes]] = field(default_factory=list)  # (view, PNG)
    picture_note: str = ""
    chart: str = ""
    notes: list[str] = field(default_factory=list)

    def picture_uris(self) -> list[tuple[str, str]]:
        """(view, data URI) of each embedded picture."""
        return [(view, "data:image/png;base64," + base64.b64encode(png).decode("ascii"))
                for view, png in self.pictures]

    def as_dict(self) -> dict:
        return {"name": self.name, "files": self.files, "unit": self.unit,
                "figures": self.summary, "verdicts": [v.as_dict() for v in self.verdicts],
                "best_level": _best(self.verdicts), "metadata": self.meta,
                "notes": self.notes + ([self.picture_note] if self.picture_note else [])}


def _best(verdicts: list[TargetVerdict]) -> str | None:
    b = best_level(verdicts)
    return b.target.title if b else None


def templates_dir() -> Path:
    """reports/templates of this checkout (or $DAYLUM_REPORTS/templates)."""
    root = os.environ.get("DAYLUM_REPORTS")
    base = Path(root) if root else Path(__file__).resolve().parents[2] / "reports"
    return base / "templates"


def rule_marks(targets: list[Target], unit: str, outside_lux: float | None = None
               ) -> tuple[float, ...]:
    """Values named by the rules (thresholds, ranges, mean limits) in the grid's unit (rules
    in the other quantity converted with ``outside_lux`` where it is known)."""
    want = "daylight_factor" if unit == "%" else "illuminance"
    marks = set()
    for t in targets:
        for r in t.rules:
            k = 1.0
            if r.quantity != want:
                if not outside_lux:
                    continue
                k = outside_lux / 100.0 if want == "illuminance" else 100.0 / outside_lux
            for v in (r.threshold, r.low, r.high):
                if v is not None:
                    marks.add(float(v) * k)
            if r.figure in ("mean", "min", "median"):
                marks.add(float(r.value) * k)
    return tuple(sorted(marks))


def _ordered_meta(meta: dict) -> dict:
    meta = dict(meta)
    for key in ("scene", "sky", "settings"):
        # A report must say what produced its numbers, or that the results do not say.
        meta.setdefault(key, "not recorded in the results (see docs/report.md, metadata)")
    keys = [k for k in META_ORDER if k in meta] + sorted(k for k in meta if k not in META_ORDER)
    return {k: meta[k] for k in keys}


def _outside_lux(meta: dict, given: float | None, file: str) -> float | None:
    if given is not None:
        return given
    if meta.get("sun", "none").strip().lower() not in ("", "none"):
        return None  # a daylight factor is defined under an overcast sky, without sun
    if "outside_lux" in meta:
        try:
            return float(meta["outside_lux"])
        except ValueError:
            raise DaylumError(f"metadata outside_lux must be a number, got "
                              f"{meta['outside_lux']!r}", file) from None
    return None


def grid_report(name: str, grids: list[GridValues], targets: list[Target], *,
                outside_lux: float | None = None, thresholds: tuple[float, ...] = (),
                combine: bool = False) -> GridReport:
    """Figures and verdicts of one grid (several results only with combine=True)."""
    first = grids[0]
    meta = dict(first.meta)
    files = [g.file for g in grids]
    if combine and len(grids) > 1:
        n = len(first.values)
        for g in grids[1:]:
            if len(g.values) != n or (g.points is not None and first.points is not None
                                      and not np.allclose(g.points, first.points)):
                raise UsageError(f"--combine all: {g.file} has other sensors than "
                                 f"{first.file}")
            if g.quantity != first.quantity:
                raise UsageError(f"--combine all: {g.file} is {g.quantity}, {first.file} is "
                                 f"{first.quantity}")
        base = grid_stats(first)
        values = np.stack([g.values for g in grids])
        stderr = None if any(g.stderr is None for g in grids) else \
            np.stack([g.stderr for g in grids])
        stats = CombinedStats(values, stderr, base.weights, first.unit)
        summary = {"area_m2": stats.area, "sensors": int(values.shape[1]), "unit": first.unit,
                   "combined": files, "min": stats.figure("min").as_dict(),
                   "max": stats.figure("max").as_dict()}
    else:
        stats = grid_stats(first)
        summary = stats.summary(thresholds)
    ol = _outside_lux(meta, outside_lux, first.file)
    verdicts = [judge_target(t, stats, ol) for t in targets]
    notes = []
    if first.points is None:
        notes.append("no sensor positions: every sensor counts the same, so the shares are "
                     "shares of the sensors and the area is not known (give --points)")
        summary["area_m2"] = None
    if first.stderr is None:
        notes.append("the results carry no standard errors: verdicts cannot say whether the "
                     "estimated error could change them")
    if first.points is not None and len(first.points) >= 2:
        rel = first.points[:, :3] - first.points[:, :3].mean(axis=0)
        sv = np.linalg.svd(rel, compute_uv=False)
        if len(sv) < 2 or sv[1] <= 1e-9 * max(sv[0], 1e-300):
            notes.append("the sensors lie on a line: each counts for its length along it, "
                         "so 'area' is a length in metres")
    rep = GridReport(name, files, first.unit, stats, summary, verdicts, _ordered_meta(meta),
                     notes=notes)
    base_values = stats.values if isinstance(stats, GridStats) else stats.values.min(axis=0)
    rep.chart = exceedance_svg(base_values, stats.weights,
                               "daylight factor (%)" if first.unit == "%" else "illuminance (lx)",
                               rule_marks(targets, first.unit, ol) or thresholds)
    return rep


def draw_picture(rep: GridReport, grid: GridValues, targets: list[Target],
                 scene_paths: list[str] | None, size=(900, 600),
                 views: tuple[str, ...] = ("plan",), top: float | None = None,
                 outside_lux: float | None = None) -> None:
    """Draw the grid's falsecolour pictures (plan and/or 3d) into rep.pictures (pyvista,
    off screen)."""

    if grid.points is None:
        rep.picture_note = "no picture: the results have no sensor positions (give --points)"
        return
    mesh = None
    if scene_paths:
        try:

            mesh = load_scene_mesh(scene_paths)
        except DaylumError as err:
            rep.picture_note = f"scene not drawn ({err})"
    # ``top``: one legend for every grid of a report, so that rooms compare at a glance; the
    # scale is chosen from the criteria's limits and the values' quantiles (auto_scale)
    marks = rule_marks(targets, grid.unit, outside_lux)
    if top is None:
        scale = auto_scale(grid.values, unit=grid.unit, marks=marks)
    else:

        scale = Scale(top=top, steps=nice_steps(top), unit=grid.unit,
                      over=bool(np.max(grid.values) > top))
    marks = tuple(m for m in marks if 0 < m < scale.top)
    for view in views:
        style = MapStyle(view=view, size=size, contours=marks or tuple(scale.levels()[1:-1]),
                         title=rep.name)
        try:
            rep.pictures.append((view, encode_png(render_map(grid, scale, style, mesh))))
        except DaylumError as err:  # e.g. sensors on a line: no surface to draw
            rep.picture_note = f"no picture: {err}"
            return


def report_context(reports: list[GridReport], criteria: Criteria, targets: list[Target],
                   *, title: str, command: str) -> dict:
    """Everything the template and the JSON need."""

    overall = [v.verdict for r in reports for v in r.verdicts]
    known = all(r.summary["area_m2"] is not None for r in reports)
    total = sum(r.summary["area_m2"] for r in reports) if known else 0.0
    # Share of the total area whose grid passes each target (BREEAM asks this of rooms).
    passing = [{"target": t.id, "title": t.title,
                "pass": sum(r.summary["area_m2"] for r in reports
                            if r.verdicts[i].verdict == "pass") / total if total else None,
                "pass_or_marginal": sum(r.summary["area_m2"] for r in reports
                                        if r.verdicts[i].verdict != "fail") / total
                if total else None}
               for i, t in enumerate(targets)]
    return {
        "caveats": single_sky_caveats(criteria),
        "area_known": known,
        "area_passing": passing,
        "title": title,
        "generated": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "daylum_version": __version__,
        "command": command,
        "criteria": {"name": criteria.name, "title": criteria.title, "source": criteria.source,
                     "note": criteria.note, "file": os.path.basename(criteria.file),
                     "params": criteria.params, "evaluate": criteria.evaluate,
                     "targets": [{"id": t.id, "title": t.title, "ref": t.ref} for t in targets]},
        "overall": "fail" if "fail" in overall else "marginal" if "marginal" in overall
        else "pass",
        "grids": reports,
    }


def single_sky_caveats(criteria: Criteria) -> list[str]:
    """What a verdict on single-sky results does not say, for criteria over a period."""
    if not criteria.annual:
        return []
    return [f"Single-sky verdict: {criteria.name} asks that a level be reached for "
            f"{criteria.annual}. Each results file here is one sky (named in its table), so "
            "a pass says that this sky condition reaches the level, not that the room "
            "complies; the standard's verdict needs a climate-based run over the year's "
            "daylight hours."]


def write_report(ctx: dict, html_path: str, json_path: str | None,
                 template: str = "report.html.j2") -> None:
    """Render the HTML template and the JSON summary, each written atomically."""
    import jinja2


    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates_dir())),
                             autoescape=jinja2.select_autoescape(["html", "j2"]),
                             undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True)
    env.filters["num"] = _num
    env.filters["pct"] = lambda v: "–" if v is None else f"{100 * v:.1f} %"
    # a share's standard error that no bootstrap replica moved is below its resolution
    env.filters["share_se"] = lambda v: "–" if v is None else (
        "none seen (no replica changes it)" if f"{100 * v:.1f}" == "0.0" else
        f"{100 * v:.1f} %")
    try:
        template = env.get_template(template)
    except jinja2.TemplateNotFound:
        raise UsageError(f"report template not found in {templates_dir()}") from None
    html = template.render(markup=jinja2.utils.markupsafe.Markup, **ctx)
    atomic_write(html_path, html)
    if json_path:
        data = {k: v for k, v in ctx.items() if k != "grids"}
        data["grids"] = [g.as_dict() for g in ctx["grids"]]
        # strict JSON: a value that is not finite (no sensor, 0/0) is null, never NaN
        text = json.dumps(_finite(json.loads(json.dumps(data, default=_jsonable))), indent=2,
                          allow_nan=False)
        atomic_write(json_path, text + "\n")


def _finite(v):
    """``v`` (parsed JSON) with every NaN or infinite number replaced by None."""
    if isinstance(v, float):
        return v if np.isfinite(v) else None
    if isinstance(v, dict):
        return {k: _finite(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_finite(x) for x in v]
    return v


def _jsonable(v):
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    return str(v)


def _num(v, digits: int = 3) -> str:
    if v is None:
        return "–"
    v = float(v)
    if abs(v) >= 1000:
        return f"{v:,.0f}"
    return f"{v:.{digits}g}"
