"""Sensor grids and their results as files: .pts points, one value per line, or grid tsv.

Accepted result files (see docs/report.md, "Result files and metadata"):

- one number per line (``daylum grid`` default output, lux), or two (value, standard error);
- three numbers per line: R G B irradiance in W/m^2 (``rtrace -I -h``), turned into lux;
- ``daylum grid --format tsv``: ``#`` metadata lines ``# key: value`` (``quantity`` and
  ``unit`` say what the values are: ``illuminance``/``lx`` or ``daylight_factor``/``%``), a
  column header line (``x y z dx dy dz lux lux_stderr R G B``; ``df df_stderr`` for daylight
  factors), rows (``daylum.results.grid_output`` writes it);
- a Radiance information header (``#?RADIANCE`` ... blank line) in front of any of these.

A JSON file beside the results (``RESULTS.json`` or ``RESULTS.meta.json``) adds metadata.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from daylum.core.units import rgb_to_lux
from daylum.errors import DataError
from daylum.textfile import read_text, to_float

#: Column names understood in a tsv header, with their aliases.
COLUMN_ALIASES = {
    "lux_stderr": ("lux_stderr", "lux_err", "lux_se", "stderr", "lux_sigma"),
    "df_stderr": ("df_stderr", "df_err", "df_se"),
    "lux": ("lux", "illuminance"),
    "df": ("df", "daylight_factor", "df_percent"),
}
#: the ``# unit:`` metadata of each quantity
UNITS = {"illuminance": ("lx", "lux"), "daylight_factor": ("%", "percent")}
QUANTITIES = ("illuminance", "daylight_factor")


@dataclass(frozen=True)
class GridValues:
    """Values at the sensors of one grid, with their standard errors and metadata.

    values : (n,) float, lux (quantity "illuminance") or percent ("daylight_factor").
    stderr : (n,) float standard error of each value, or None when the file has none.
    points : (n, 6) float sensor positions and directions (x y z dx dy dz), or None.
    quantity : "illuminance" or "daylight_factor".
    meta : metadata read from the file's header and sidecar (str -> str).
    file : where the values came from.
    """

    values: np.ndarray
    stderr: np.ndarray | None
    points: np.ndarray | None
    quantity: str = "illuminance"
    meta: dict = field(default_factory=dict)
    file: str = "<values>"

    @property
    def unit(self) -> str:
        return "%" if self.quantity == "daylight_factor" else "lx"

    def with_points(self, points: np.ndarray) -> GridValues:
        """The same values attached to (n, 6) sensor points (checked for length)."""
        points = np.asarray(points, dtype=float)
        if len(points) != len(self.values):
            raise DataError(
                f"{len(self.values)} values but {len(points)} sensor points", self.file
            )
        return GridValues(self.values, self.stderr, points, self.quantity, self.meta, self.file)


def _floats(tokens: list[str], file: str, line: int) -> list[float]:
    try:
        out = [to_float(t) for t in tokens]
    except ValueError:
        bad = next(t for t in tokens if not _is_number(t))
        raise DataError(f"expected a number, got {bad!r}", file, line) from None
    if not all(math.isfinite(v) for v in out):
        raise DataError("value is not finite (nan or inf)", file, line)
    return out


def _is_number(token: str) -> bool:
    try:
        to_float(token)
    except ValueError:
        return False
    return True


def read_points(path: str | Path) -> np.ndarray:
    """Sensor points from a .pts file (x y z dx dy dz per line): (n, 6) float, metres."""
    path = str(path)
    rows = []
    try:
        text = read_text(path)
    except OSError as err:
        raise DataError(f"cannot read points: {err.strerror}", path) from None
    for lineno, raw in enumerate(text.splitlines(), 1):
        s = raw.split("#", 1)[0].strip()
        if not s:
            continue
        tok = s.split()
        if len(tok) < 6:
            raise DataError(f"a sensor needs 6 numbers (x y z dx dy dz), got {len(tok)}",
                            path, lineno)
        rows.append(_floats(tok[:6], path, lineno))
    if not rows:
        raise DataError("no sensor points in file", path)
    return np.array(rows, dtype=float)


def _split_meta(line: str) -> tuple[str, str] | None:
    body = line.lstrip("#").strip()
    for sep in (":", "="):
        key, s, value = body.partition(sep)
        key = key.strip()
        if s and key and " " not in key and not _is_number(key):
            return key.lower(), value.strip()
    return None


def _header_columns(tokens: list[str]) -> list[str] | None:
    names = [t.strip().lower() for t in tokens]
    known = {"x", "y", "z", "dx", "dy", "dz", "r", "g", "b"}
    for aliases in COLUMN_ALIASES.values():
        known.update(aliases)
    if names and not any(_is_number(t) for t in names) and sum(n in known for n in names) >= 1:
        if any(n in COLUMN_ALIASES["lux"] + COLUMN_ALIASES["df"] for n in names) or (
            {"r", "g", "b"} <= set(names)
        ):
            return names
    return None


def _column(names: list[str], key: str) -> int | None:
    for alias in COLUMN_ALIASES[key]:
        if alias in names:
            return names.index(alias)
    return None


def read_values(path: str | Path, *, quantity: str | None = None) -> GridValues:
    """Read a result file in any accepted form (see the module docstring).

    quantity : force "illuminance" or "daylight_factor" (default: from the file's columns or
    its ``quantity`` metadata, else illuminance).
    """
    path = str(path)
    try:
        text = read_text(path)
    except OSError as err:
        raise DataError(f"cannot read results: {err.strerror}", path) from None
    lines = text.splitlines()
    meta: dict[str, str] = {}
    start = _radiance_header(lines, meta, path)
    names, rows, row_lines = _table(lines, start, meta, path)
    meta.update(_sidecar_meta(path))
    table = np.array(rows, dtype=float)
    kind = _quantity(names, meta, quantity, path)
    values, stderr, points, kind = _columns(table, names, kind, path)
    if stderr is not None and np.any(stderr < 0):
        bad = row_lines[int(np.argmax(stderr < 0))]
        raise DataError("standard error is negative", path, bad)
    if np.any(values < 0):  # illuminance, irradiance and daylight factors are never negative
        bad = row_lines[int(np.argmax(values < 0))]
        raise DataError(f"negative value {values[values < 0][0]:g}: illuminance and daylight "
                        "factors are 0 or more", path, bad)
    return GridValues(np.ascontiguousarray(values), None if stderr is None else
                      np.ascontiguousarray(stderr), points, kind, meta, path)


def _radiance_header(lines: list[str], meta: dict, path: str) -> int:
    """The number of lines of a Radiance information header (0: none); its KEY=value lines
    go into meta."""
    if not (lines and lines[0].startswith("#?RADIANCE")):
        return 0
    for i, raw in enumerate(lines[1:], 2):
        if not raw.strip():
            return i
        kv = _split_meta(raw)
        if kv:
            meta.setdefault(kv[0], kv[1])
    raise DataError("Radiance header has no blank line ending it", path, 1)


def _table(lines: list[str], start: int, meta: dict, path: str):
    """(column names or None, rows of numbers, their line numbers) of the lines after
    ``start``; ``# key: value`` lines go into meta."""
    names: list[str] | None = None
    rows: list[list[float]] = []
    row_lines: list[int] = []
    for lineno in range(start + 1, len(lines) + 1):
        s = lines[lineno - 1].strip()
        if not s:
            continue
        tokens = s.lstrip("#").replace(",", " ").split()
        if names is None and not rows and ":" not in s and "=" not in s:
            cols = _header_columns(tokens)
            if cols is not None:
                names = cols
                continue
        if s.startswith("#"):
            kv = _split_meta(s)
            if kv:
                meta[kv[0]] = kv[1]
            continue
        vals = _floats(s.replace(",", " ").split(), path, lineno)
        if rows and len(vals) != len(rows[0]):
            raise DataError(f"expected {len(rows[0])} columns as on line {row_lines[0]}, "
                            f"got {len(vals)}", path, lineno)
        if names is not None and len(vals) != len(names):
            raise DataError(f"expected {len(names)} columns as the header names, "
                            f"got {len(vals)}", path, lineno)
        rows.append(vals)
        row_lines.append(lineno)
    if not rows:
        raise DataError("no values in file", path)
    return names, rows, row_lines


def _quantity(names, meta: dict, quantity: str | None, path: str) -> str:
    """The quantity of the file: what its columns and its metadata say (they must agree),
    and what the caller asks for (it must be that one)."""
    kind = _quantity_from_meta(meta, path) or None
    if names is not None:  # the columns say it too: df, lux (or R G B: illuminance)
        has_df, has_lux = _column(names, "df") is not None, _column(names, "lux") is not None
        said = None if has_df and has_lux else "daylight_factor" if has_df else "illuminance"
        if said and kind and said != kind:
            raise DataError(f"metadata says {kind.replace('_', ' ')} but the columns hold "
                            f"{said.replace('_', ' ')}", path)
        kind = said or kind
    if quantity and kind and quantity != kind:
        raise DataError(f"the file holds {kind.replace('_', ' ')} ({UNITS[kind][0]}), not "
                        f"{quantity.replace('_', ' ')}"
                        + (": leave out --df" if quantity == "daylight_factor" else ""), path)
    return quantity or kind or "illuminance"


def _columns(table: np.ndarray, names, kind: str, path: str):
    """(values, stderr or None, points or None, quantity) from the table's columns."""
    points = stderr = None
    if names is not None:
        if all(c in names for c in ("x", "y", "z", "dx", "dy", "dz")):
            points = table[:, [names.index(c) for c in ("x", "y", "z", "dx", "dy", "dz")]]
        i_df, i_lux = _column(names, "df"), _column(names, "lux")
        if i_df is not None and (kind == "daylight_factor" or i_lux is None):
            values, i_se, kind = table[:, i_df], _column(names, "df_stderr"), "daylight_factor"
        elif i_lux is not None:
            values, i_se = table[:, i_lux], _column(names, "lux_stderr")
        else:
            rgb = table[:, [names.index(c) for c in ("r", "g", "b")]]
            values, i_se = rgb_to_lux(rgb), None
        if i_se is not None:
            stderr = table[:, i_se]
        return values, stderr, points, kind
    ncol = table.shape[1]
    if ncol == 1:
        return table[:, 0], None, None, kind
    if ncol == 2:
        return table[:, 0], table[:, 1], None, kind
    if ncol == 3:
        return rgb_to_lux(table), None, None, kind
    raise DataError(f"{ncol} columns and no header line naming them; expected 1 (value), 2 "
                    "(value stderr), 3 (R G B) or a tsv header", path)


def _quantity_from_meta(meta: dict, path: str) -> str:
    """The quantity the ``quantity`` and ``unit`` metadata name ("" when they are absent)."""
    q = meta.get("quantity", "").strip().lower().replace(" ", "_")
    q = {"df": "daylight_factor", "lux": "illuminance", "e": "illuminance"}.get(q, q)
    if q.startswith("daylight_factor_("):  # the free text of daylum 0.1: "daylight factor (%)"
        q = "daylight_factor"
    if q and q not in QUANTITIES:
        raise DataError(f"metadata 'quantity: {q}' is not one of {', '.join(QUANTITIES)}", path)
    unit = meta.get("unit", "").strip().lower()
    if unit:
        by_unit = next((k for k, names in UNITS.items() if unit in names), None)
        if by_unit is None:
            raise DataError(f"metadata 'unit: {unit}' is not lx or %", path)
        if q and q != by_unit:
            raise DataError(f"metadata 'quantity: {q}' and 'unit: {unit}' disagree", path)
        q = by_unit
    return q


def _sidecar_meta(path: str) -> dict[str, str]:
    p = Path(path)
    for side in (p.with_name(p.name + ".json"), p.with_suffix(".meta.json")):
        if side.is_file() and side != p:
            try:
                data = json.loads(read_text(side))
            except json.JSONDecodeError as err:
                raise DataError(f"metadata is not valid JSON: {err.msg}", str(side),
                                err.lineno) from None
            if not isinstance(data, dict):
                raise DataError("metadata JSON must be an object", str(side))
            return {str(k).lower(): v if isinstance(v, str) else json.dumps(v)
                    for k, v in data.items()}
    return {}


def load_grid(values_path: str | Path, points_path: str | Path | None = None,
              *, quantity: str | None = None) -> GridValues:
    """Values from ``values_path`` with points from the tsv itself or from ``points_path``."""
    gv = read_values(values_path, quantity=quantity)
    if points_path is not None:
        gv = gv.with_points(read_points(points_path))
    return gv
