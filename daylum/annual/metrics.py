"""Annual daylight metrics from hourly illuminance: DA, cDA, UDI, ASE, sDA and EN 17037.

Per sensor (definitions in docs/annual.md, "Metrics"), over the occupied hours:

- ``DA300``: % of occupied hours with E >= 300 lx (daylight autonomy);
- ``cDA300``: continuous DA, an hour with E < 300 lx counting E / 300 (Rogers' partial credit);
- ``UDI<100``, ``UDI100-3000``, ``UDI>3000``: % of occupied hours with E < 100,
  100 <= E <= 3000 and E > 3000 lx (useful daylight illuminance; limits are settings);
- ``ASE1000_hours``: occupied hours with more than 1,000 lx of direct sunlight;

and over the daylight hours (EN 17037; below), ``EN100`` .. ``EN750``: % of daylight hours with
E >= 100 / 300 / 500 / 750 lx.

Over the grid: sDA300/50% (% of the area whose DA300 >= 50 %), ASE1000,250 (% of the area with
more than 250 ASE hours), the mean of each UDI band, and for each EN 17037 level the share of
daylight hours in which E_T is reached on 50 % of the area and E_TM on 95 % of it.

Standard errors: the tracer's per-hour per-sensor standard error ``sigma`` comes from the same
paths in every hour (daylight coefficients), so a sensor's hours are wrong together. Each metric
is recomputed with the whole matrix moved up by one standard error and down by one; half the
difference is its standard error (the fully correlated case, the honest one for coefficients).
A sensor's DA verdict is "marginal" when its DA300 lies within 2 standard errors of 50 %.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from daylum.errors import DataError, UsageError
from daylum.results.weights import sensor_weights

#: EN 17037 levels, Table A.1 (vertical and inclined openings): (name, E_T, E_TM) in lux.
EN17037_LEVELS = (("minimum", 300.0, 100.0), ("medium", 500.0, 300.0), ("high", 750.0, 500.0))
EN17037_TARGET_AREA = 0.50     # F_plane for E_T
EN17037_MINIMUM_AREA = 0.95    # F_plane for E_TM
EN17037_TIME = 0.50            # F_time: half of the daylight hours
MARGIN_SE = 2.0


@dataclass(frozen=True)
class MetricSettings:
    """Thresholds of the annual metrics (lux, hours, %)."""

    da: float = 300.0
    udi_low: float = 100.0
    udi_high: float = 3000.0
    ase_lux: float = 1000.0
    ase_hours: float = 250.0
    sda_time: float = 50.0  # % of occupied hours a sensor must reach DA for sDA
    en_thresholds: tuple[float, ...] = (100.0, 300.0, 500.0, 750.0)

    def __post_init__(self):
        if not 0 <= self.udi_low < self.udi_high:
            raise UsageError(f"UDI limits {self.udi_low:g}-{self.udi_high:g}: need "
                             "0 <= low < high")
        if self.da <= 0 or self.ase_lux <= 0 or self.ase_hours < 0:
            raise UsageError("DA and ASE thresholds must be positive")
        if not 0 < self.sda_time <= 100:
            raise UsageError(f"sDA time fraction {self.sda_time:g} % is outside 0..100")

    def columns(self) -> list[tuple[str, str]]:
        """(name, unit) of the per-sensor metrics, in sensors.tsv order."""
        g = _g
        return ([(f"DA{g(self.da)}", "%"), (f"cDA{g(self.da)}", "%"),
                 (f"UDI<{g(self.udi_low)}", "%"),
                 (f"UDI{g(self.udi_low)}-{g(self.udi_high)}", "%"),
                 (f"UDI>{g(self.udi_high)}", "%"), (f"ASE{g(self.ase_lux)}_hours", "h")]
                + [(f"EN{g(t)}", "%") for t in self.en_thresholds])


def _g(v: float) -> str:
    return f"{v:g}"


def daylight_hours(weather) -> tuple[np.ndarray, str]:
    """(n,) bool: EN 17037's daylight hours, and what they were ranked by.

    Half of the year's hours (4,380 of 8,760; 4,392 of a leap year), those with the highest
    diffuse horizontal illuminance; where the file does not give that illuminance for every
    hour (IWEC .epw, .wea), the diffuse horizontal irradiance ranks them instead. Ties keep
    the file's order.
    """
    ill = getattr(weather, "dhi_illuminance", None)
    if ill is not None and np.all(np.isfinite(ill)) and np.any(ill > 0):
        key, basis = np.asarray(ill, float), "diffuse horizontal illuminance"
    else:
        key, basis = np.asarray(weather.dhi, float), "diffuse horizontal irradiance"
    n = len(key)
    order = np.argsort(-key, kind="stable")[: n // 2]
    out = np.zeros(n, dtype=bool)
    out[order] = True
    return out, basis


def sensor_areas(sensors) -> np.ndarray:
    """(ns,) float: the floor area each sensor stands for, m^2 (its Voronoi cell bounded by
    the grid spacing, as ``daylum report`` weighs single-sky grids; docs/report.md)."""
    return sensor_weights(np.asarray(sensors, dtype=float))


def _per_sensor(E: np.ndarray, sun: np.ndarray, occ: np.ndarray, day: np.ndarray,
                s: MetricSettings) -> np.ndarray:
    """(ncols, ns) per-sensor metrics of a chunk; E, sun : (nh, ns) lux."""
    Eo = E[occ]
    n_occ = Eo.shape[0]
    rows = [100.0 * np.count_nonzero(Eo >= s.da, axis=0) / n_occ,
            100.0 * np.minimum(Eo / s.da, 1.0).sum(axis=0) / n_occ,
            100.0 * np.count_nonzero(Eo < s.udi_low, axis=0) / n_occ,
            100.0 * np.count_nonzero((Eo >= s.udi_low) & (Eo <= s.udi_high), axis=0) / n_occ,
            100.0 * np.count_nonzero(Eo > s.udi_high, axis=0) / n_occ,
            np.count_nonzero(sun[occ] > s.ase_lux, axis=0).astype(float)]
    Ed = E[day]
    rows += [100.0 * np.count_nonzero(Ed >= t, axis=0) / Ed.shape[0] for t in s.en_thresholds]
    return np.array(rows)


def _en_counts(E: np.ndarray, day: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(nd, 4) area (weights) at or above 100, 300, 500, 750 lx in each daylight hour."""
    Ed = E[day]
    levels = sorted({v for _, a, b in EN17037_LEVELS for v in (a, b)})
    return np.stack([(Ed >= t) @ w for t in levels], axis=1)


@dataclass
class AnnualMetrics:
    """Everything the annual study reports (see the module docstring).

    sensors : name -> (ns,) float, per sensor; sensors_se likewise (None without stderr).
    grid : name -> float, over the grid; grid_se likewise.
    en17037 : level -> {"target_share", "minimum_share" (% of daylight hours), "met"}.
    """

    settings: MetricSettings
    sensors: dict[str, np.ndarray]
    grid: dict[str, float]
    en17037: dict[str, dict]
    occupied_hours: int
    daylight_hours: int
    daylight_basis: str
    sensors_se: dict[str, np.ndarray] | None = None
    grid_se: dict[str, float] | None = None
    marginal: dict[str, int] = field(default_factory=dict)
    weighting: str = "equal"  # "equal": every sensor the same area; "area": given areas

    def summary(self) -> dict:
        """The grid figures as plain JSON-ready values (metrics.json)."""
        out = {"grid": dict(self.grid), "en17037": self.en17037,
               "occupied_hours": self.occupied_hours, "daylight_hours": self.daylight_hours,
               "daylight_hours_ranked_by": self.daylight_basis,
               "sensor_weighting": self.weighting,
               "thresholds": asdict(self.settings)}
        out["thresholds"]["en_thresholds"] = list(self.settings.en_thresholds)
        if self.grid_se is not None:
            out["grid_stderr"] = dict(self.grid_se)
            out["marginal_sensors"] = dict(self.marginal)
        return out


def _check(name: str, a, shape) -> np.ndarray:
    if a.ndim != 2 or a.shape != shape:
        raise DataError(f"{name} has shape {a.shape}, expected {shape} (hours x sensors)")
    return a


def annual_metrics(illuminance, direct_sun, occupied, weather, *,
                   settings: MetricSettings | None = None, stderr=None, weights=None,
                   chunk: int = 4096) -> AnnualMetrics:
    """Annual metrics of hourly results.

    illuminance, direct_sun : (nh, ns) float, lux (numpy arrays or memory maps)
    occupied : (nh,) bool; weather : the AnnualWeather (daylight hours)
    stderr : (nh, ns) float lux or None, the standard error of ``illuminance``
    weights : (ns,) float area of each sensor (m^2) or None for equal areas
    chunk : sensors per pass (memory: a few (nh, chunk) float64 arrays)
    """
    s = settings or MetricSettings()
    nh, ns = np.shape(illuminance)
    _check("direct_sun", direct_sun, (nh, ns))
    if stderr is not None:
        _check("stderr", stderr, (nh, ns))
    occ = np.asarray(occupied, dtype=bool)
    if occ.shape != (nh,) or len(weather.hour) != nh:
        raise DataError(f"{nh} hours of results, {len(occ)} of occupancy and "
                        f"{len(weather.hour)} of weather: they must agree")
    if not occ.any():
        raise UsageError("no occupied hour: the occupancy or schedule selects none")
    if ns == 0:
        raise DataError("the grid has no sensor")
    day, basis = daylight_hours(weather)
    w = np.ones(ns) if weights is None else np.asarray(weights, dtype=float)
    if w.shape != (ns,) or np.any(w < 0) or w.sum() <= 0:
        raise DataError("sensor weights must be (sensors,) non-negative with a positive sum")
    shifts = (0.0,) if stderr is None else (0.0, 1.0, -1.0)
    cols = [c for c, _ in s.columns()]
    per = {k: np.zeros((len(cols), ns)) for k in shifts}
    counts = {k: np.zeros((int(day.sum()), 4)) for k in shifts}
    for a in range(0, ns, chunk):
        b = min(ns, a + chunk)
        E = np.asarray(illuminance[:, a:b], dtype=float)
        sun = np.asarray(direct_sun[:, a:b], dtype=float)
        sig = None if stderr is None else np.asarray(stderr[:, a:b], dtype=float)
        for k in shifts:
            Ek = E if k == 0 else np.maximum(E + k * sig, 0.0)
            per[k][:, a:b] = _per_sensor(Ek, sun, occ, day, s)
            counts[k] += _en_counts(Ek, day, w[a:b])
    grid = {k: _grid(per[k], counts[k], w, s) for k in shifts}
    sensors = dict(zip(cols, per[0.0]))
    out = AnnualMetrics(s, sensors, grid[0.0][0], grid[0.0][1], int(occ.sum()),
                        int(day.sum()), basis, weighting="equal" if weights is None else "area")
    if stderr is not None:
        out.sensors_se = {c: np.abs(hi - lo) / 2 for c, hi, lo in zip(cols, per[1.0], per[-1.0])}
        out.grid_se = {k: abs(grid[1.0][0][k] - grid[-1.0][0][k]) / 2 for k in out.grid}
        da, da_se = sensors[cols[0]], out.sensors_se[cols[0]]
        out.marginal = {"sDA": int(np.count_nonzero(
            (da_se > 0) & (np.abs(da - s.sda_time) <= MARGIN_SE * da_se)))}
        for lvl, d in out.en17037.items():
            if not isinstance(d, dict):
                continue  # "level": the name of the highest level met
            for part in ("target_share", "minimum_share"):
                d[part + "_stderr"] = abs(grid[1.0][1][lvl][part] - grid[-1.0][1][lvl][part]) / 2
            d["marginal"] = any(
                d[p + "_stderr"] > 0 and abs(d[p] - 100 * EN17037_TIME) <= MARGIN_SE *
                d[p + "_stderr"] for p in ("target_share", "minimum_share"))
    return out


def _grid(per: np.ndarray, counts: np.ndarray, w: np.ndarray, s: MetricSettings):
    """Grid figures and EN 17037 verdicts from per-sensor metrics and hourly area counts."""
    total = w.sum()
    da, udi_lo, udi_mid, udi_hi, ase = per[0], per[2], per[3], per[4], per[5]
    grid = {"sDA": 100.0 * w[da >= s.sda_time].sum() / total,
            "ASE": 100.0 * w[ase > s.ase_hours].sum() / total,
            "UDI_low": float(udi_lo @ w / total), "UDI_useful": float(udi_mid @ w / total),
            "UDI_high": float(udi_hi @ w / total), "DA_mean": float(da @ w / total),
            "cDA_mean": float(per[1] @ w / total)}
    levels = sorted({v for _, a, b in EN17037_LEVELS for v in (a, b)})
    en = {}
    nd = max(len(counts), 1)
    for name, et, etm in EN17037_LEVELS:
        # each hour counts when the level's area condition holds in it; the level is met
        # when that is so in at least half of the daylight hours
        t_share = 100.0 * np.count_nonzero(
            counts[:, levels.index(et)] >= EN17037_TARGET_AREA * total) / nd
        m_share = 100.0 * np.count_nonzero(
            counts[:, levels.index(etm)] >= EN17037_MINIMUM_AREA * total) / nd
        en[name] = {"target_lux": et, "minimum_lux": etm, "target_share": t_share,
                    "minimum_share": m_share,
                    "met": bool(t_share >= 100 * EN17037_TIME and m_share >= 100 * EN17037_TIME)}
        grid[f"EN17037_{name}_target_share"] = t_share
        grid[f"EN17037_{name}_minimum_share"] = m_share
    met = [n for n, _, _ in EN17037_LEVELS if en[n]["met"]]
    en["level"] = met[-1] if met else "none"
    return grid, en
