"""Per-grid figures with their estimated errors: Emin, Eavg, Emax, U0, area shares, DF.

Errors (docs/report.md, "Errors of the figures"): sensors are taken as independent, each
with the standard error its result file gives. The area-weighted mean's standard error is
exact to first order, sqrt(sum w_i^2 s_i^2) / sum w_i. Every other figure (minimum, maximum,
ratios, area shares, median) gets the standard deviation of that figure over a parametric
bootstrap: ``replicas`` copies of the grid with each value redrawn from N(E_i, s_i^2),
seeded, so a report is reproducible. The figures themselves are those of the data, not of
the bootstrap (a noisy minimum is biased low; the bootstrap shows how far it may move).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from daylum.errors import UsageError
from daylum.results.gridvalues import GridValues
from daylum.results.weights import sensor_weights

#: Figure names, what they mean, and their kind ("value": unit of the grid, "ratio", "share").
FIGURES = {
    "min": ("minimum", "value"),
    "mean": ("area-weighted mean", "value"),
    "max": ("maximum", "value"),
    "median": ("area-weighted median", "value"),
    "u0": ("uniformity U0 = min / mean", "ratio"),
    "min_max": ("min / max", "ratio"),
}


@dataclass(frozen=True)
class Figure:
    """One figure of a grid: value, standard error (None: not known) and how it was found."""

    value: float
    stderr: float | None
    method: str

    def as_dict(self) -> dict:
        return {"value": self.value, "stderr": self.stderr, "method": self.method}


@dataclass
class GridStats:
    """Figures of one grid, in the grid's unit (lux or DF %), computed from weights.

    values : (n,) float. stderr : (n,) float or None. weights : (n,) float area, m^2.
    """

    values: np.ndarray
    stderr: np.ndarray | None
    weights: np.ndarray
    unit: str
    replicas: int = 400
    seed: int = 0
    _boot: np.ndarray | None = field(default=None, repr=False)

    @property
    def area(self) -> float:
        return float(self.weights.sum())

    def _replicas(self) -> np.ndarray | None:
        if self.stderr is None or not np.any(self.stderr > 0):
            return None
        if self._boot is None:
            rng = np.random.default_rng(self.seed)
            z = rng.standard_normal((self.replicas, len(self.values)))
            self._boot = self.values[None, :] + z * self.stderr[None, :]
        return self._boot

    def _figure(self, fn, exact_se: float | None = None) -> Figure:
        """fn maps an (r, n) array of grids to (r,) figures."""
        value = float(fn(self.values[None, :])[0])
        if exact_se is not None:
            return Figure(value, exact_se, "first-order propagation of sensor errors")
        boot = self._replicas()
        if boot is None:
            return Figure(value, None, "no sensor errors in the results")
        se = float(np.std(fn(boot), ddof=1))
        return Figure(value, se, f"parametric bootstrap, {self.replicas} replicas")

    def _mean(self, v: np.ndarray) -> np.ndarray:
        return v @ self.weights / self.weights.sum()

    def _median(self, v: np.ndarray) -> np.ndarray:
        order = np.argsort(v, axis=1)
        cw = np.cumsum(self.weights[order], axis=1)
        k = np.argmax(cw >= 0.5 * self.weights.sum(), axis=1)
        return np.take_along_axis(v, order, axis=1)[np.arange(len(v)), k]

    def figure(self, name: str, threshold: float | None = None, low: float | None = None,
               high: float | None = None) -> Figure:
        """A figure by name: min mean max median u0 min_max share_above share_below
        share_in_range (shares are area fractions 0..1; thresholds in the grid's unit)."""
        if name == "mean":
            se = None
            if self.stderr is not None:
                se = float(np.sqrt(np.sum(self.weights**2 * self.stderr**2)) / self.area)
            value = float(self._mean(self.values[None, :])[0])
            if se is None:
                return Figure(value, None, "no sensor errors in the results")
            return Figure(value, se, "first-order propagation of sensor errors (exact)")
        if name == "min":
            return self._figure(lambda v: v.min(axis=1))
        if name == "max":
            return self._figure(lambda v: v.max(axis=1))
        if name == "median":
            return self._figure(self._median)
        if name == "u0":
            return self._figure(lambda v: v.min(axis=1) / self._mean(v))
        if name == "min_max":
            return self._figure(lambda v: v.min(axis=1) / v.max(axis=1))
        w = self.weights / self.weights.sum()
        if name == "share_above":
            return self._figure(lambda v: (v >= threshold) @ w)
        if name == "share_below":
            return self._figure(lambda v: (v < threshold) @ w)
        if name == "share_in_range":
            return self._figure(lambda v: ((v >= low) & (v <= high)) @ w)
        raise KeyError(name)

    def summary(self, thresholds: tuple[float, ...] = ()) -> dict:
        """Every standard figure, and the share above each threshold, as a dict."""
        out = {name: self.figure(name).as_dict() for name in FIGURES}
        out["share_above"] = {f"{t:g}": self.figure("share_above", t).as_dict()
                              for t in thresholds}
        out["area_m2"] = self.area
        out["sensors"] = int(len(self.values))
        out["unit"] = self.unit
        return out


def grid_stats(grid: GridValues, weights: np.ndarray | None = None, *, replicas: int = 400,
               seed: int = 0) -> GridStats:
    """GridStats of a grid; weights from the sensor positions (daylum.results.weights), or
    equal weights of 1 m^2 each when the grid has no positions."""
    if weights is None:
        if grid.points is not None and len(grid.values) >= 2:
            weights = sensor_weights(grid.points)
        else:
            weights = np.ones(len(grid.values))
    return GridStats(np.asarray(grid.values, float), None if grid.stderr is None else
                     np.asarray(grid.stderr, float), np.asarray(weights, float), grid.unit,
                     replicas, seed)


@dataclass
class CombinedStats:
    """Area shares over several results of one grid (e.g. 9 a.m. and 3 p.m.): a sensor's area
    counts only if the condition holds in every result. values, stderr : (k, n) arrays."""

    values: np.ndarray
    stderr: np.ndarray | None
    weights: np.ndarray
    unit: str
    replicas: int = 400
    seed: int = 0

    @property
    def area(self) -> float:
        return float(self.weights.sum())

    def figure(self, name: str, threshold: float | None = None, low: float | None = None,
               high: float | None = None) -> Figure:
        w = self.weights / self.weights.sum()
        if name == "share_above":
            def ok(v):
                return v >= threshold
        elif name == "share_below":
            def ok(v):
                return v < threshold
        elif name == "share_in_range":
            def ok(v):
                return (v >= low) & (v <= high)
        elif name in ("min", "max"):
            fn = np.min if name == "min" else np.max
            one = GridStats(fn(self.values, axis=0), None, self.weights, self.unit)
            return Figure(float(fn(self.values)), None,
                          f"{name} over all combined results (no error estimate)") \
                if self.stderr is None else one.figure(name)
        else:

            raise UsageError(f"figure '{name}' is not defined for combined results "
                             "(--combine all judges area shares only)")
        value = float(np.all(ok(self.values), axis=0) @ w)
        if self.stderr is None or not np.any(self.stderr > 0):
            return Figure(value, None, "no sensor errors in the results")
        rng = np.random.default_rng(self.seed)
        k, n = self.values.shape
        z = rng.standard_normal((self.replicas, k, n))
        boot = self.values[None] + z * self.stderr[None]
        shares = np.all(ok(boot), axis=1) @ w
        return Figure(value, float(np.std(shares, ddof=1)),
                      f"parametric bootstrap, {self.replicas} replicas")
