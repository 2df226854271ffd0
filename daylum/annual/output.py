"""The results folder of ``daylum annual`` (the contract other tools read; docs/annual.md).

RESULTS/ holds ``illuminance.npy`` and ``direct_sun.npy`` (float32, hours x sensors, lux),
their ``.csv`` when there are at most 2,000 sensors, ``sensors.tsv`` (positions and per-sensor
metrics), ``metrics.json`` (grid metrics, weather, settings) and ``hours.csv`` (the calendar:
month, day, mid-hour, DNI, DHI, occupied, daylight hour). With standard errors from the tracer,
``illuminance_stderr.npy`` too. With view points (annual glare), ``view_illuminance.npy``,
``dgp.npy`` (their errors too), ``dgp.csv`` and ``views.tsv``. The folder is written beside
its final place and renamed into it, so it is complete or absent.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from daylum.annual.glare import dgps, dgps_stderr, glare_columns
from daylum.annual.metrics import daylight_hours
from daylum.errors import DataError, UsageError
from daylum.results.gridvalues import GridValues

FORMAT = "daylum annual results"
VERSION = 1
CSV_MAX_SENSORS = 2000
POSITION_COLUMNS = ("x", "y", "z", "dx", "dy", "dz")


def is_results_folder(folder: str | os.PathLike) -> bool:
    """True if ``folder`` holds a metrics.json written by write_results."""
    p = Path(folder) / "metrics.json"
    try:
        return json.loads(p.read_text()).get("format") == FORMAT
    except (OSError, ValueError, AttributeError):
        return False


def check_output_folder(folder: str | os.PathLike) -> None:
    """UsageError unless ``folder`` may be written: absent, empty, or earlier daylum results
    (call before the long work so that it is not lost at the end)."""
    p = Path(folder)
    if not p.exists():
        if not p.parent.resolve().is_dir():
            raise UsageError(f"-o {folder}: the folder {p.parent} does not exist")
        return
    if not p.is_dir():
        raise UsageError(f"-o {folder}: exists and is not a folder")
    if any(p.iterdir()) and not is_results_folder(p):
        raise UsageError(f"-o {folder}: the folder exists, is not empty and is not a daylum "
                         "annual results folder; choose another or empty it")


def _csv(path: Path, weather, m: np.ndarray, prefix: str = "s") -> None:
    ns = m.shape[1]
    head = "month,day,hour," + ",".join(f"{prefix}{i}" for i in range(ns))
    fmt = ",".join(["%.6g"] * ns)
    zero = ",".join(["0"] * ns)
    with open(path, "w") as f:
        f.write(head + "\n")
        for mo, d, h, row in zip(weather.month, weather.day, weather.hour, m):
            body = zero if not row.any() else fmt % tuple(row.tolist())
            f.write(f"{mo},{d},{h:.3f},{body}\n")


def _matrix(name: str, a, shape) -> np.ndarray:
    a = np.asarray(a, dtype=np.float32)
    if a.shape != shape:
        raise DataError(f"{name} has shape {a.shape}, expected {shape} (hours x sensors)")
    for i in range(0, len(a), 256):  # in blocks of hours: no full-size temporaries
        block = a[i:i + 256]
        if not np.all(np.isfinite(block)) or np.any(block < 0):
            raise DataError(f"{name} has values that are negative, NaN or infinite")
    return a


def _sensors_tsv(path: Path, sensors: np.ndarray, metrics, weather) -> None:
    cols = [c for c, _ in metrics.settings.columns()]
    units = [u for _, u in metrics.settings.columns()]
    names = list(POSITION_COLUMNS) + cols
    unit_row = ["m", "m", "m", "1", "1", "1"] + units
    table = [sensors] + [metrics.sensors[c][:, None] for c in cols]
    if metrics.sensors_se is not None:
        names += [f"{c}_stderr" for c in cols]
        unit_row += units
        table += [metrics.sensors_se[c][:, None] for c in cols]
    data = np.hstack(table)
    with open(path, "w") as f:
        f.write("# daylum annual: per-sensor metrics (docs/annual.md, 'Output folder')\n")
        f.write(f"# weather: {weather.place} ({os.path.basename(weather.path)})\n")
        f.write(f"# occupied_hours: {metrics.occupied_hours}\n")
        f.write(f"# daylight_hours: {metrics.daylight_hours}\n")
        f.write("# units: " + "\t".join(unit_row) + "\n")
        f.write("\t".join(names) + "\n")
        for row in data.tolist():
            f.write("\t".join(f"{v:.6g}" for v in row) + "\n")


def write_results(folder, weather, sensors, illuminance, direct_sun, occupied, metrics,
                  settings: dict, stderr=None, glare=None, view_illuminance=None,
                  view_stderr=None) -> Path:
    """Write the results folder atomically; returns its path.

    sensors : (ns, 6) float, x y z dx dy dz
    illuminance, direct_sun, stderr : (nh, ns) float, lux
    occupied : (nh,) bool; metrics : AnnualMetrics; settings : JSON-ready options
    glare : AnnualGlare of view points (``daylum.annual.glare``) or None, with
    view_illuminance and view_stderr (nh, nv) lux, the views' Ev and its standard error
    """

    dest = Path(folder)
    check_output_folder(dest)
    sensors = np.asarray(sensors, dtype=float)
    nh = len(weather.hour)
    if sensors.ndim != 2 or sensors.shape[1] != 6 or len(sensors) == 0:
        raise DataError(f"sensors have shape {sensors.shape}, expected (sensors, 6)")
    shape = (nh, len(sensors))
    ill = _matrix("illuminance", illuminance, shape)
    sun = _matrix("direct_sun", direct_sun, shape)
    se = None if stderr is None else _matrix("stderr", stderr, shape)
    occ = np.asarray(occupied, dtype=bool)
    if occ.shape != (nh,):
        raise DataError(f"occupancy has {occ.size} hours, the weather {nh}")
    day, _ = daylight_hours(weather)
    if glare is not None:
        vshape = (nh, len(glare.views))
        vill = _matrix("view illuminance", view_illuminance, vshape)
        vse = None if view_stderr is None else _matrix("view stderr", view_stderr, vshape)
    parent = dest.resolve().parent
    tmp = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", suffix=".part", dir=parent))
    try:
        files = ["illuminance.npy", "direct_sun.npy", "sensors.tsv", "metrics.json",
                 "hours.csv"]
        np.save(tmp / "illuminance.npy", ill)
        np.save(tmp / "direct_sun.npy", sun)
        if se is not None:
            np.save(tmp / "illuminance_stderr.npy", se)
            files.append("illuminance_stderr.npy")
        if shape[1] <= CSV_MAX_SENSORS:
            _csv(tmp / "illuminance.csv", weather, ill)
            _csv(tmp / "direct_sun.csv", weather, sun)
            files += ["illuminance.csv", "direct_sun.csv"]
        with open(tmp / "hours.csv", "w") as f:
            f.write("month,day,hour,dni,dhi,occupied,daylight\n")
            for row in zip(weather.month, weather.day, weather.hour, weather.dni, weather.dhi,
                           occ, day):
                f.write("{},{},{:.3f},{:g},{:g},{:d},{:d}\n".format(*row))
        _sensors_tsv(tmp / "sensors.tsv", sensors, metrics, weather)
        summary = metrics.summary()
        if glare is not None:
            files += _write_views(tmp, weather, glare, vill, vse, metrics)
            summary["grid"].update(glare.grid)
            if glare.grid_se is not None and "grid_stderr" in summary:
                summary["grid_stderr"].update(glare.grid_se)
            summary["glare"] = glare.summary()
        doc = {"format": FORMAT, "version": VERSION,
               "weather": {"file": os.path.basename(weather.path), "place": weather.place,
                           "latitude": weather.latitude, "longitude_west": weather.longitude,
                           "meridian_west": weather.meridian, "elevation": weather.elevation,
                           "format": getattr(weather, "source", ""), "hours": nh},
               "sensors": shape[1], "hours": nh,
               "names": {"sDA": f"sDA{metrics.settings.da:g}/{metrics.settings.sda_time:g}%",
                         "ASE": f"ASE{metrics.settings.ase_lux:g},"
                                f"{metrics.settings.ase_hours:g}"},
               **summary, "settings": settings, "files": sorted(files)}
        (tmp / "metrics.json").write_text(json.dumps(doc, indent=2, default=_plain) + "\n")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)
        for name in files:
            os.chmod(tmp / name, 0o666 & ~umask)
        _swap_in(tmp, dest)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return dest


def _write_views(tmp: Path, weather, glare, ev, ev_se, metrics) -> list[str]:
    """The views' files of annual glare: Ev, DGPs (and errors), dgp.csv, views.tsv."""

    files = ["view_illuminance.npy", "dgp.npy", "views.tsv"]
    np.save(tmp / "view_illuminance.npy", ev)
    d = np.empty(ev.shape, np.float32)
    for i in range(0, len(ev), 256):
        d[i:i + 256] = dgps(ev[i:i + 256])
    np.save(tmp / "dgp.npy", d)
    if ev_se is not None:
        np.save(tmp / "view_illuminance_stderr.npy", ev_se)
        np.save(tmp / "dgp_stderr.npy", dgps_stderr(ev, ev_se).astype(np.float32))
        files += ["view_illuminance_stderr.npy", "dgp_stderr.npy"]
    if ev.shape[1] <= CSV_MAX_SENSORS:
        _csv(tmp / "dgp.csv", weather, d, prefix="v")
        files.append("dgp.csv")
    cols = glare_columns()
    names = list(POSITION_COLUMNS) + [c for c, _ in cols]
    units = ["m", "m", "m", "1", "1", "1"] + [u for _, u in cols]
    table = [glare.views] + [glare.columns[c][:, None] for c, _ in cols]
    if glare.columns_se is not None:
        names += [f"{c}_stderr" for c, _ in cols]
        units += [u for _, u in cols]
        table += [glare.columns_se[c][:, None] for c, _ in cols]
    with open(tmp / "views.tsv", "w") as f:
        f.write("# daylum annual: per-view glare, simplified DGP (docs/annual.md, "
                "'Annual glare')\n")
        f.write(f"# weather: {weather.place} ({os.path.basename(weather.path)})\n")
        f.write(f"# occupied_hours: {metrics.occupied_hours}\n")
        f.write("# units: " + "\t".join(units) + "\n")
        f.write("\t".join(names) + "\n")
        for row in np.hstack(table).tolist():
            f.write("\t".join(f"{v:.6g}" for v in row) + "\n")
    return files


def _swap_in(tmp: Path, dest: Path) -> None:
    """Rename tmp to dest; an earlier results folder or an empty one is replaced."""
    old = None
    if dest.exists():
        old = dest.with_name(f".{dest.name}.old-{os.getpid()}")
        os.rename(dest, old)
    try:
        os.rename(tmp, dest)
    except BaseException:
        if old is not None:
            os.rename(old, dest)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _plain(v):
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    return str(v)


@dataclass
class AnnualResults:
    """A results folder read back.

    columns : name -> (ns,) float from sensors.tsv; units : name -> unit
    points : (ns, 6) float; metrics : metrics.json as a dict
    illuminance, direct_sun, stderr : (nh, ns) float32 memory maps (stderr None if absent)
    hours : name -> (nh,) array from hours.csv (month, day, hour, dni, dhi, occupied, daylight)
    views : with view points (annual glare), the views.tsv columns (name -> (nv,) float, as
    ``columns``) and dgp the (nh, nv) DGPs memory map; else None
    """

    folder: str
    metrics: dict
    columns: dict[str, np.ndarray]
    units: dict[str, str]
    points: np.ndarray
    illuminance: np.ndarray
    direct_sun: np.ndarray
    stderr: np.ndarray | None
    hours: dict[str, np.ndarray]
    views: dict[str, np.ndarray] | None = None
    dgp: np.ndarray | None = None

    def column(self, name: str) -> tuple[np.ndarray, np.ndarray | None, str]:
        """(values, standard errors or None, unit) of a sensors.tsv column, by name
        (case-insensitive); UsageError naming the columns if there is none."""
        return sensor_column(self.columns, self.units, name, self.folder)


def sensor_column(columns, units, name, where):
    by = {k.lower(): k for k in columns}
    key = by.get(name.lower())
    if key is None or key in POSITION_COLUMNS:
        avail = [k for k in columns if k not in POSITION_COLUMNS and not k.endswith("_stderr")]
        raise UsageError(f"--metric {name}: {where} has no such column; it has "
                         f"{', '.join(avail)}")
    return columns[key], columns.get(f"{key}_stderr"), units.get(key, "")


def read_sensors_tsv(path: str | os.PathLike):
    """(columns name -> (ns,) float, units name -> unit) from a sensors.tsv; DataError."""
    p = str(path)
    try:
        lines = Path(path).read_text().splitlines()
    except OSError as e:
        raise DataError(f"cannot read sensors table: {e.strerror}", p) from None
    units, names, rows = None, None, []
    for ln, raw in enumerate(lines, start=1):
        s = raw.strip()
        if not s:
            continue
        if s.startswith("#"):
            if s[1:].strip().startswith("units:"):
                units = s[1:].strip()[len("units:"):].split()
            continue
        if names is None:
            names = s.split()
            if names[:6] != list(POSITION_COLUMNS):
                raise DataError("the column header must start with x y z dx dy dz", p, ln)
            if units is not None and len(units) != len(names):
                raise DataError(f"{len(names)} column names but {len(units)} units", p, ln)
            continue
        tok = s.split()
        if len(tok) != len(names):
            raise DataError(f"expected {len(names)} columns as the header names, "
                            f"got {len(tok)}", p, ln)
        try:
            rows.append([float(t) for t in tok])
        except ValueError:
            raise DataError("expected numbers", p, ln) from None
    if names is None or not rows:
        raise DataError("no sensors in the table (a header line x y z dx dy dz ... and one "
                        "line per sensor are needed)", p)
    a = np.array(rows)
    if not np.all(np.isfinite(a)):
        raise DataError("the table holds NaN or infinite values", p)
    return ({n: a[:, i] for i, n in enumerate(names)},
            dict(zip(names, units or [""] * len(names))))


def read_results(folder: str | os.PathLike) -> AnnualResults:
    """Read a results folder written by write_results; DataError if it is not one."""
    d = Path(folder)
    f = str(folder)
    if not (d / "metrics.json").is_file():
        raise DataError("not a daylum annual results folder (no metrics.json)", f)
    try:
        metrics = json.loads((d / "metrics.json").read_text())
    except ValueError as e:
        raise DataError(f"metrics.json is not valid JSON: {e}", str(d / "metrics.json")) \
            from None
    if not isinstance(metrics, dict) or metrics.get("format") != FORMAT:
        raise DataError(f"metrics.json does not say format '{FORMAT}'", str(d / "metrics.json"))
    if metrics.get("version", 0) > VERSION:
        raise DataError(f"results format version {metrics['version']} is newer than this "
                        f"daylum reads ({VERSION})", str(d / "metrics.json"))
    columns, units = read_sensors_tsv(d / "sensors.tsv")
    points = np.stack([columns[c] for c in POSITION_COLUMNS], axis=1)
    mats = {}
    for name in ("illuminance", "direct_sun", "illuminance_stderr"):
        p = d / f"{name}.npy"
        if not p.is_file():
            if name == "illuminance_stderr":
                mats[name] = None
                continue
            raise DataError(f"{name}.npy is missing", f)
        with contextlib.suppress(ValueError):
            mats[name] = np.load(p, mmap_mode="r")
        if name not in mats or mats[name].ndim != 2 or mats[name].shape[1] != len(points):
            raise DataError(f"{name}.npy is not an (hours, {len(points)}) array", str(p))
    hours = _read_hours(d / "hours.csv")
    nh = mats["illuminance"].shape[0]
    if len(hours["month"]) != nh:
        raise DataError(f"hours.csv has {len(hours['month'])} hours, illuminance.npy {nh}", f)
    views = dgp = None
    if (d / "views.tsv").is_file():
        views, _ = read_sensors_tsv(d / "views.tsv")
        with contextlib.suppress(ValueError, OSError):
            dgp = np.load(d / "dgp.npy", mmap_mode="r")
        if dgp is None or dgp.shape != (nh, len(views["x"])):
            raise DataError(f"dgp.npy is not an ({nh}, {len(views['x'])}) array",
                            str(d / "dgp.npy"))
    return AnnualResults(f, metrics, columns, units, points, mats["illuminance"],
                         mats["direct_sun"], mats["illuminance_stderr"], hours, views, dgp)


def _read_hours(path: Path) -> dict[str, np.ndarray]:
    try:
        lines = path.read_text().splitlines()
    except OSError as e:
        raise DataError(f"cannot read: {e.strerror}", str(path)) from None
    names = lines[0].split(",") if lines else []
    want = ["month", "day", "hour", "dni", "dhi", "occupied", "daylight"]
    if names != want:
        raise DataError(f"the header must be {','.join(want)}", str(path), 1)
    try:
        a = np.array([[float(v) for v in s.split(",")] for s in lines[1:] if s.strip()])
    except ValueError:
        raise DataError("expected numbers", str(path)) from None
    if a.ndim != 2 or a.shape[1] != len(want):
        raise DataError(f"every line needs {len(want)} numbers", str(path))
    out = {n: a[:, i] for i, n in enumerate(want)}
    for n in ("month", "day"):
        out[n] = out[n].astype(int)
    for n in ("occupied", "daylight"):
        out[n] = out[n].astype(bool)
    return out


def is_sensors_table(path: str) -> bool:
    """True for a results folder or a sensors.tsv that write_results made."""
    p = Path(path)
    if p.is_dir():
        return is_results_folder(p)
    try:
        with open(p) as f:
            return f.readline().startswith("# daylum annual:")
    except (OSError, UnicodeDecodeError):
        return False


def metric_grid(values: str, metric: str):
    """(GridValues of one sensors.tsv column, its unit) for ``daylum falsecolor --metric``;
    ``values`` is the sensors.tsv or the results folder holding it."""

    p = Path(values)
    if p.is_dir():
        p = p / "sensors.tsv"
    columns, units = read_sensors_tsv(p)
    vals, se, unit = sensor_column(columns, units, metric, str(p))
    points = np.stack([columns[c] for c in POSITION_COLUMNS], axis=1)
    return GridValues(np.ascontiguousarray(vals), se, points, "illuminance",
                      {"metric": metric}, str(p)), unit
