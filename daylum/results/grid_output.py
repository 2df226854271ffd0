"""Grid result tables: lux per line, ``rtrace -I -h``-style RGB, or TSV with errors.

The TSV table is daylum's one results format (read by ``daylum report`` and ``daylum
falsecolor`` through ``daylum.results.gridvalues``): ``# key: value`` metadata lines, a column
header line, one row per sensor. Two metadata lines say what the numbers are, for programs:
``# quantity: illuminance`` or ``# quantity: daylight_factor``, and ``# unit: lx`` or
``# unit: %``; the value columns are named after the quantity (``lux lux_stderr`` or
``df df_stderr``). See docs/report.md, "Result files and metadata".
"""

from __future__ import annotations

import numpy as np

#: quantity -> (unit, value column, standard-error column)
QUANTITY_COLUMNS = {
    "illuminance": ("lx", "lux", "lux_stderr"),
    "daylight_factor": ("%", "df", "df_stderr"),
}


def format_grid(fmt: str, sensors: np.ndarray, rgb: np.ndarray, lux: np.ndarray,
                lux_stderr: np.ndarray, meta: dict | None = None,
                quantity: str = "illuminance") -> str:
    """Text of a grid result.

    fmt : "lux" (one value per line), "rgb" (R G B irradiance W/m^2 per line, as
        ``rtrace -I -h`` prints it) or "tsv" (metadata, a header, then x y z dx dy dz value
        value_stderr R G B).
    sensors : (n, 6); rgb : (n, 3) W/m^2; lux, lux_stderr : (n,) values of ``quantity``
    (lux for "illuminance", percent for "daylight_factor").
    meta : ``# key: value`` lines of the tsv; ``quantity`` and ``unit`` are written first.
    """
    if fmt == "lux":
        return "".join(f"{v:.6g}\n" for v in lux)
    if fmt == "rgb":
        return "".join(f"{r:.6e}\t{g:.6e}\t{b:.6e}\n" for r, g, b in rgb)
    if fmt == "tsv":
        unit, col, col_se = QUANTITY_COLUMNS[quantity]
        meta = {"quantity": quantity, "unit": unit,
                **{k: v for k, v in (meta or {}).items() if k not in ("quantity", "unit")}}
        head = "".join(f"# {k}: {v}\n" for k, v in meta.items())
        head += f"x\ty\tz\tdx\tdy\tdz\t{col}\t{col_se}\tR\tG\tB\n"
        cols = np.column_stack([sensors, lux, lux_stderr, rgb])
        body = "".join(
            "\t".join(f"{v:.6g}" for v in row) + "\n" for row in cols
        )
        return head + body
    raise ValueError(f"unknown grid format {fmt!r}")


def rms_relative_error(values: np.ndarray, stderr: np.ndarray) -> tuple[float, float]:
    """(rms, worst) relative standard error over the sensors with a positive value."""
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(values > 0, stderr / np.maximum(values, 1e-300), 0.0)
    if not len(rel):
        return 0.0, 0.0
    return float(np.sqrt(np.mean(rel**2))), float(np.max(rel))


def summary_line(lux: np.ndarray, lux_stderr: np.ndarray, seconds: float,
                 bounces: str = "") -> str:
    """One-line summary: sensors, mean/min/max lux, uniformity (min/mean), error, time and
    (when given) the bounce policy."""
    n = len(lux)
    mean = float(np.mean(lux)) if n else 0.0
    lo = float(np.min(lux)) if n else 0.0
    hi = float(np.max(lux)) if n else 0.0
    uni = lo / mean if mean > 0 else 0.0
    err, _ = rms_relative_error(lux, lux_stderr)
    return (
        f"daylum grid: {n} sensors, mean {mean:.1f} lux, min {lo:.1f}, max {hi:.1f}, "
        f"uniformity {uni:.2f}, est. error {100 * err:.2f}% (rms rel. std. error), "
        + (f"{bounces}, " if bounces else "") + f"{seconds:.1f} s"
    )


def bounce_policy(settings: dict) -> str:
    """The bounce policy of a run in words, for summary lines and result headers."""
    if settings.get("direct_only"):
        return "direct light only (no interreflection)"
    b = int(settings["bounces"])
    rr = settings.get("rr_depth", 3)
    if b >= 100:
        return f"bounces unlimited (-ab {b}, Russian roulette after {rr}; not rtrace's -ab 5)"
    return f"bounces -ab {b} (Russian roulette after {rr})"
