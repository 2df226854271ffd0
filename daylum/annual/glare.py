"""Annual glare at view points: simplified DGP from the vertical illuminance at the eye.

A view is a point and the direction the eye looks in (``x y z dx dy dz``, a points file); the
annual study traces it as a sensor whose normal is the view direction, so its hourly
illuminance is the vertical illuminance at the eye Ev. Each hour then has the simplified
daylight glare probability of Wienold (2009)

    DGPs = 6.22e-5 Ev + 0.184

(the DGP of Wienold and Christoffersen 2006 without its glare-source term). DGPs holds only
where no direct sun or specular reflection of it reaches the eye: the hours with the sun's disc
in the view's hemisphere (``direct_sun`` of the view > 0) are counted apart
(``sun_in_view_hours``), as hours whose DGPs underestimates the glare.

EN 17037 glare classes (docs/annual.md, "Annual glare"): a class is reached at a view when its
DGP limit (high 0.35, medium 0.40, minimum 0.45) is exceeded in at most 5 % of the occupied
hours; the space reaches a class when every view does.

Standard errors: the hourly Ev carries the tracer's standard error sigma, so DGPs carries
6.22e-5 sigma (DGPs is held at 1, as DGP is, above 13,119 lux). The hours of one view are
wrong together (the same daylight-coefficient paths), so the exceedance is recomputed with Ev
moved up and down by one sigma in every hour, as for the daylight metrics
(``daylum.annual.metrics``): half the difference is its standard error, which is half the
share of occupied hours whose DGPs lies within one standard error of the limit. A
class is marginal when the exceedance lies within 2 standard errors of 5 %.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from daylum.errors import DataError, UsageError

#: Wienold (2009): DGPs = SLOPE Ev + INTERCEPT, Ev in lux
DGPS_SLOPE = 6.22e-5
DGPS_INTERCEPT = 0.184
#: EN 17037 glare classes, best first: (name, DGP limit, level as in the daylight provision)
EN17037_GLARE = (("high", 0.35, 3), ("medium", 0.40, 2), ("minimum", 0.45, 1))
#: % of the occupied hours in which the limit may be exceeded
EXCEEDANCE_LIMIT = 5.0
MARGIN_SE = 2.0


def dgps(ev) -> np.ndarray:
    """Simplified DGP of vertical illuminances ev (lux), Wienold (2009), at most 1 (as DGP:
    a probability; 1 is reached at 13,119 lux)."""
    return np.minimum(DGPS_SLOPE * np.asarray(ev, dtype=float) + DGPS_INTERCEPT, 1.0)


def dgps_stderr(ev, ev_stderr) -> np.ndarray:
    """Standard error of DGPs from that of Ev: the formula is linear, so 6.22e-5 sigma (0 where
    DGPs is held at 1)."""
    ev = np.asarray(ev, dtype=float)
    return np.where(dgps(ev) < 1.0, DGPS_SLOPE * np.asarray(ev_stderr, dtype=float), 0.0)


def ev_limit(dgp: float) -> float:
    """The vertical illuminance (lux) above which DGPs exceeds ``dgp``."""
    return (dgp - DGPS_INTERCEPT) / DGPS_SLOPE


def glare_columns() -> list[tuple[str, str]]:
    """(name, unit) of the per-view columns of views.tsv, in order."""
    return ([("DGPs_max", "1"), ("DGPs_95", "1")]
            + [(f"DGP>{t:.2f}", "%") for _, t, _ in EN17037_GLARE]
            + [("sun_in_view_hours", "h"), ("glare_level", "1")])


@dataclass
class AnnualGlare:
    """Annual glare of views (see the module docstring).

    views : (nv, 6); columns : name -> (nv,) per view (glare_columns); columns_se likewise or
    None; classes : name -> dict (limit, worst exceedance %, its stderr, met, marginal);
    level : the best class every view reaches ("none" if not even minimum).
    """

    views: np.ndarray
    columns: dict[str, np.ndarray]
    classes: dict[str, dict]
    level: str
    occupied_hours: int
    columns_se: dict[str, np.ndarray] | None = None
    grid: dict[str, float] = field(default_factory=dict)
    grid_se: dict[str, float] | None = None

    def summary(self) -> dict:
        """The ``glare`` section of metrics.json."""
        return {"views": len(self.views), "formula": "DGPs = 6.22e-5 Ev + 0.184 (Wienold 2009)",
                "occupied_hours": self.occupied_hours,
                "exceedance_limit_percent": EXCEEDANCE_LIMIT, "classes": self.classes,
                "level": self.level,
                "sun_in_view_hours": self.columns["sun_in_view_hours"].astype(int).tolist()}


def annual_glare(ev, direct_sun, occupied, views, *, stderr=None) -> AnnualGlare:
    """Annual glare of views (nv, 6) from their hourly vertical illuminance.

    ev, direct_sun, stderr : (nh, nv) lux (the views' illuminance, its direct sun, the
    standard error of ev or None); occupied : (nh,) bool.
    """
    ev = np.asarray(ev, dtype=float)
    views = np.asarray(views, dtype=float).reshape(-1, 6)
    nh, nv = ev.shape
    if np.shape(direct_sun) != (nh, nv) or (stderr is not None and np.shape(stderr) != (nh, nv)):
        raise DataError(f"view results must all be (hours, views) = ({nh}, {nv})")
    if len(views) != nv or nv == 0:
        raise DataError(f"{len(views)} views but {nv} columns of results")
    occ = np.asarray(occupied, dtype=bool)
    if occ.shape != (nh,) or not occ.any():
        raise UsageError("no occupied hour: the occupancy or schedule selects none")
    n_occ = int(occ.sum())
    sig = None if stderr is None else np.asarray(stderr, dtype=float)[occ]
    e = ev[occ]
    shifts = (0.0,) if sig is None else (0.0, 1.0, -1.0)
    per = {}
    for k in shifts:
        d = dgps(e if k == 0 else np.maximum(e + k * sig, 0.0))
        cols = {"DGPs_max": d.max(axis=0), "DGPs_95": np.percentile(d, 95, axis=0)}
        for _, t, _ in EN17037_GLARE:
            cols[f"DGP>{t:.2f}"] = 100.0 * np.count_nonzero(d > t, axis=0) / n_occ
        per[k] = cols
    sun = np.count_nonzero(np.asarray(direct_sun)[occ] > 0, axis=0).astype(float)
    columns = dict(per[0.0])
    level = np.zeros(nv)
    for _, t, lv in reversed(EN17037_GLARE):  # minimum first: a better class overwrites
        level = np.where(columns[f"DGP>{t:.2f}"] <= EXCEEDANCE_LIMIT, lv, level)
    columns["sun_in_view_hours"] = sun
    columns["glare_level"] = level
    columns_se = None
    if sig is not None:
        columns_se = {c: np.abs(per[1.0][c] - per[-1.0][c]) / 2 for c in per[0.0]}
        columns_se["sun_in_view_hours"] = np.zeros(nv)  # the sun's rays are exact
        columns_se["glare_level"] = np.zeros(nv)
    classes, grid, grid_se = {}, {}, ({} if sig is not None else None)
    for name, t, _ in EN17037_GLARE:
        c = f"DGP>{t:.2f}"
        worst = float(columns[c].max())
        d = {"dgp_limit": t, "ev_limit_lux": round(ev_limit(t), 1),
             "worst_exceedance": worst, "worst_view": int(np.argmax(columns[c])),
             "met": bool(worst <= EXCEEDANCE_LIMIT)}
        grid[f"glare_{name}_exceedance"] = worst
        if sig is not None:
            se = abs(float(per[1.0][c].max()) - float(per[-1.0][c].max())) / 2
            d["worst_exceedance_stderr"] = se
            d["marginal"] = bool(se > 0 and abs(worst - EXCEEDANCE_LIMIT) <= MARGIN_SE * se)
            grid_se[f"glare_{name}_exceedance"] = se
        classes[name] = d
    met = [n for n, _, _ in EN17037_GLARE if classes[n]["met"]]
    return AnnualGlare(views, columns, classes, met[0] if met else "none", n_occ, columns_se,
                       grid, grid_se)
