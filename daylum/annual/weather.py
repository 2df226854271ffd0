"""A year of hourly solar data for ``daylum annual``: .epw, Radiance .wea and NREL TMY3 .csv.

Every format becomes one :class:`AnnualWeather`: the site in Radiance's conventions (longitude
and standard meridian in degrees west, as ``gendaylit -o -m`` take them) and, per hour, the date,
the mid-hour in local standard time (``epw2wea``'s 0.5 .. 23.5), direct-normal and
diffuse-horizontal irradiance (W/m^2) and the file line it came from.

A file must hold one whole year of hourly data, in order, from 1 January 0:00 to 31 December
24:00: 8,760 hours, or 8,784 when it contains 29 February (a leap-year file is read with its
8,784 hours). Missing hours, repeated or unsorted hours and sub-hourly data are errors with the
file and line. Missing-value codes (9999 in .epw, negative values in TMY3) are errors only in the
fields daylum uses (direct normal and diffuse horizontal irradiance).
"""

from __future__ import annotations

import contextlib
import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from daylum.errors import DataError
from daylum.sky.epw import check_site, parse_number, read_epw

DAYS_IN_MONTH = (31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31)
MISSING_IRRADIANCE = 9999.0  # the .epw code; a .wea written from a bad .epw carries it too


@dataclass(frozen=True, eq=False)
class AnnualWeather:
    """One year of hourly weather, site in Radiance conventions.

    month, day : (n,) int
    hour : (n,) float, mid-hour local standard time (0.5 .. 23.5 for hourly data)
    dni, dhi : (n,) float, direct-normal and diffuse-horizontal irradiance, W/m^2
    line : (n,) int, 1-based line of each record in ``path``
    year : (n,) int, the record's year (0 where the format has none: .wea)
    dhi_illuminance : (n,) float, diffuse-horizontal illuminance in the file's unit (lux in
        .epw), NaN where the file has none or says missing (.wea never has it); used only to
        rank the EN 17037 daylight hours
    dew_point : (n,) float, degrees C, NaN where missing or absent (.wea)
    albedo : (n,) float, ground reflectance 0..1, NaN where missing or absent (.wea)
    """

    path: str
    place: str
    latitude: float  # degrees north
    longitude: float  # degrees WEST (Radiance's -o convention)
    meridian: float  # standard meridian, degrees WEST (Radiance's -m)
    elevation: float  # m
    month: np.ndarray
    day: np.ndarray
    hour: np.ndarray
    dni: np.ndarray
    dhi: np.ndarray
    line: np.ndarray
    source: str = "epw"  # "epw", "wea" or "tmy3"
    year: np.ndarray | None = None
    dhi_illuminance: np.ndarray | None = None
    dew_point: np.ndarray | None = None
    albedo: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.month)

    @property
    def leap(self) -> bool:
        """True when the file holds 29 February (then it has 8,784 hours)."""
        return bool(np.any((self.month == 2) & (self.day == 29)))

    @property
    def time_zone(self) -> float:
        """Hours east of Greenwich (the EnergyPlus convention), from the meridian."""
        return -self.meridian / 15.0

    def stamp(self, i: int) -> str:
        """The i-th record (0-based) as 'month/day hh:mm-hh:mm' for messages."""
        return _stamp(int(self.month[i]), int(self.day[i]), float(self.hour[i]))


def _stamp(month: int, day: int, hour: float) -> str:
    start = math.ceil(hour) - 1
    return f"{month}/{day} {start:02d}:00-{start + 1:02d}:00"


def read_weather(path: str | Path) -> AnnualWeather:
    """Read a weather file by its extension (.epw, .wea, .csv for TMY3); DataError on bad input."""
    p = Path(path)
    ext = p.suffix.lower()
    readers = {".epw": _read_epw, ".wea": _read_wea, ".csv": _read_tmy3}
    if ext not in readers:
        raise DataError("unknown weather format: daylum reads EnergyPlus .epw, Radiance .wea "
                        "(as epw2wea writes it) and NREL TMY3 .csv", str(path))
    if not p.is_file():
        raise DataError("weather file not found", str(path))
    return readers[ext](str(path))


# -- .epw: the existing reader of daylum sky --epw, then the annual checks ----------------------

def _read_epw(path: str) -> AnnualWeather:

    w = read_epw(path)
    hours = w.hours
    for h in hours:
        if h.direct_normal is None:
            raise DataError("direct normal radiation is missing (9999); daylum annual needs it "
                            "in every hour", path, h.line)
        if h.diffuse_horizontal is None:
            raise DataError("diffuse horizontal radiation is missing (9999); daylum annual "
                            "needs it in every hour", path, h.line)
    s = w.site
    place = "_".join(x for x in (s.city, s.country) if x and x != "-").replace(" ", "_")

    def col(name):
        return np.array([np.nan if getattr(h, name) is None else getattr(h, name)
                         for h in hours], dtype=float)

    weather = AnnualWeather(
        path=path, place=place, latitude=s.latitude, longitude=s.radiance_longitude,
        meridian=s.radiance_meridian, elevation=s.elevation,
        month=np.array([h.month for h in hours], dtype=int),
        day=np.array([h.day for h in hours], dtype=int),
        hour=np.array([h.mid_hour for h in hours], dtype=float),
        dni=np.array([h.direct_normal for h in hours], dtype=float),
        dhi=np.array([h.diffuse_horizontal for h in hours], dtype=float),
        line=np.array([h.line for h in hours], dtype=int), source="epw",
        year=np.array([h.year for h in hours], dtype=int),
        dhi_illuminance=col("diffuse_illuminance"), dew_point=col("dew_point"),
        albedo=col("albedo"))
    check_year(weather)
    return weather


# -- .wea ---------------------------------------------------------------------------------------

WEA_KEYS = ("place", "latitude", "longitude", "time_zone", "site_elevation",
            "weather_data_file_units")


def _read_wea(path: str) -> AnnualWeather:
    lines = _lines(path)
    if len(lines) < len(WEA_KEYS) + 1:
        raise DataError(f"a .wea file has {len(WEA_KEYS)} header lines (place, latitude, "
                        "longitude, time_zone, site_elevation, weather_data_file_units) and then "
                        f"one line per hour; this one has {len(lines)} lines", path)
    head = {}
    for i, key in enumerate(WEA_KEYS):
        words = lines[i].split(None, 1)
        if not words or words[0] != key:
            raise DataError(f"header line {i + 1} of a .wea file must be '{key} ...', "
                            f"found {lines[i].strip()!r}", path, i + 1)
        if len(words) < 2:
            raise DataError(f"'{key}' needs a value", path, i + 1)
        head[key] = words[1].strip()
    nums = {k: parse_number(head[k], k, path, i + 1)
            for i, k in enumerate(WEA_KEYS) if k != "place"}
    if not -90 <= nums["latitude"] <= 90:
        raise DataError(f"latitude {nums['latitude']:g} is outside -90..90", path, 2)
    if not -180 <= nums["longitude"] <= 180:
        raise DataError(f"longitude {nums['longitude']:g} is outside -180..180 (degrees west)",
                        path, 3)
    if nums["weather_data_file_units"] != 1:
        raise DataError(f"weather_data_file_units {head['weather_data_file_units']}: daylum reads "
                        "units 1 (direct normal and diffuse horizontal irradiance, W/m^2), "
                        "the kind epw2wea writes", path, 6)
    n0 = len(WEA_KEYS)
    rows, where = [], []
    for ln, raw in enumerate(lines[n0:], start=n0 + 1):
        f = raw.split()
        if not f:
            continue
        if len(f) != 5:
            raise DataError(f"data line has {len(f)} fields, a .wea line has 5 (month day hour "
                            "direct-normal diffuse-horizontal)", path, ln)
        rows.append([parse_number(x, what, path, ln) for x, what in
                     zip(f, ("month", "day", "hour", "direct normal", "diffuse horizontal"))])
        where.append(ln)
    if not rows:
        raise DataError("no hourly data after the header", path)
    a = np.array(rows)
    line = np.array(where, dtype=int)
    for col, name in ((3, "direct normal"), (4, "diffuse horizontal")):
        bad = np.flatnonzero((a[:, col] < 0) | (a[:, col] >= MISSING_IRRADIANCE))
        if bad.size:
            v = a[bad[0], col]
            what = "is missing (9999)" if v >= MISSING_IRRADIANCE else f"{v:g} is negative"
            raise DataError(f"{name} irradiance {what}", path, int(line[bad[0]]))
    for col, name in ((0, "month"), (1, "day")):
        bad = np.flatnonzero(a[:, col] != np.round(a[:, col]))
        if bad.size:
            raise DataError(f"{name} {a[bad[0], col]:g} is not a whole number", path,
                            int(line[bad[0]]))
    weather = AnnualWeather(
        path=path, place=head["place"], latitude=nums["latitude"], longitude=nums["longitude"],
        meridian=nums["time_zone"], elevation=nums["site_elevation"],
        month=a[:, 0].astype(int), day=a[:, 1].astype(int), hour=a[:, 2].copy(),
        dni=a[:, 3].copy(), dhi=a[:, 4].copy(), line=line, source="wea",
        year=np.zeros(len(a), dtype=int), dhi_illuminance=np.full(len(a), np.nan),
        dew_point=np.full(len(a), np.nan), albedo=np.full(len(a), np.nan))
    check_year(weather)
    return weather


def _lines(path: str) -> list[str]:
    try:
        return Path(path).read_text(encoding="latin-1").splitlines()
    except OSError as e:
        raise DataError(f"cannot read weather file: {e.strerror}", path) from None


# -- NREL TMY3 .csv -----------------------------------------------------------------------------

TMY3_COLUMNS = {"date": "Date (MM/DD/YYYY)", "time": "Time (HH:MM)", "dni": "DNI (W/m^2)",
                "dhi": "DHI (W/m^2)", "dhi_ill": "DH illum (lx)"}
TMY3_OPTIONAL = {"dew": "Dew-point (C)", "albedo": "Alb (unitless)"}


def _read_tmy3(path: str) -> AnnualWeather:
    lines = _lines(path)
    if len(lines) < 3:
        raise DataError("a TMY3 file has a site line, a line of column names and then one line "
                        f"per hour; this one has {len(lines)} lines", path)
    site = next(csv.reader([lines[0]]))
    if len(site) < 7:
        raise DataError(f"the TMY3 site line has {len(site)} fields, needs 7 (station, name, "
                        "state, time zone, latitude, longitude, elevation)", path, 1)
    tz, lat, lon, elev = (parse_number(site[i].strip(), what, path, 1) for i, what in
                          zip((3, 4, 5, 6), ("time zone", "latitude", "longitude", "elevation")))
    check_site(lat, lon, tz, path, 1)
    names = next(csv.reader([lines[1]]))
    col = {}
    for key, name in TMY3_COLUMNS.items():
        if name not in names:
            raise DataError(f"the TMY3 column names (line 2) have no {name!r}", path, 2)
        col[key] = names.index(name)
    opt = {k: names.index(v) for k, v in TMY3_OPTIONAL.items() if v in names}
    n = len(lines) - 2
    month, day, year = (np.zeros(n, dtype=int) for _ in range(3))
    hour, dni, dhi, ill = (np.zeros(n) for _ in range(4))
    extra = {k: np.full(n, np.nan) for k in TMY3_OPTIONAL}
    line = np.zeros(n, dtype=int)
    k = 0
    for ln, f in enumerate(csv.reader(lines[2:]), start=3):
        if not f:
            continue
        if len(f) != len(names):
            raise DataError(f"data line has {len(f)} fields, the column names (line 2) have "
                            f"{len(names)}", path, ln)
        try:
            mm, dd, yy = (int(x) for x in f[col["date"]].split("/"))
            hh, mi = (int(x) for x in f[col["time"]].split(":"))
        except ValueError:
            raise DataError(f"date and time must read MM/DD/YYYY,HH:MM, found "
                            f"{f[col['date']]!r},{f[col['time']]!r}", path, ln) from None
        if mi != 0 or not 1 <= hh <= 24:
            raise DataError(f"time {f[col['time']]} is not an hour ending 01:00 .. 24:00 "
                            "(daylum reads hourly data)", path, ln)
        v = [parse_number(f[col[c]], TMY3_COLUMNS[c], path, ln) for c in ("dni", "dhi", "dhi_ill")]
        for x, c in zip(v[:2], ("direct normal", "diffuse horizontal")):
            if x < 0:
                raise DataError(f"{c} irradiance is missing or negative ({x:g})", path, ln)
        month[k], day[k], year[k], hour[k] = mm, dd, yy, hh - 0.5
        dni[k], dhi[k], ill[k] = v[0], v[1], v[2] if v[2] >= 0 else np.nan
        for key, i in opt.items():  # unused by the sky: a missing or odd value is left NaN
            with contextlib.suppress(ValueError):
                extra[key][k] = float(f[i])
        if not extra["albedo"][k] > 0:  # TMY3 writes 0 with source '?' for "not measured"
            extra["albedo"][k] = np.nan
        line[k] = ln
        k += 1
    if k == 0:
        raise DataError("no hourly data after the column names", path)
    name = site[1].strip()
    state = site[2].strip()
    place = "_".join(x for x in (name, state) if x).replace(" ", "_")
    weather = AnnualWeather(
        path=path, place=place, latitude=lat, longitude=-lon, meridian=-15.0 * tz,
        elevation=elev, month=month[:k], day=day[:k], hour=hour[:k], dni=dni[:k], dhi=dhi[:k],
        line=line[:k], source="tmy3", year=year[:k], dhi_illuminance=ill[:k],
        dew_point=extra["dew"][:k], albedo=extra["albedo"][:k])
    check_year(weather)
    return weather


# -- the calendar -------------------------------------------------------------------------------

def check_year(w: AnnualWeather) -> None:
    """DataError unless the records are every hour of one year, in order, once each."""
    p = w.path
    bad = np.flatnonzero((w.month < 1) | (w.month > 12))
    if bad.size:
        raise DataError(f"month {w.month[bad[0]]} is outside 1..12", p, int(w.line[bad[0]]))
    leap = w.leap
    dim = np.array(DAYS_IN_MONTH)
    if leap:
        dim[1] = 29
    bad = np.flatnonzero((w.day < 1) | (w.day > dim[w.month - 1]))
    if bad.size:
        i = bad[0]
        raise DataError(f"day {w.day[i]} does not exist in month {w.month[i]}", p, int(w.line[i]))
    bad = np.flatnonzero((w.hour <= 0) | (w.hour > 24))
    if bad.size:
        raise DataError(f"hour {w.hour[bad[0]]:g} is outside 0..24", p, int(w.line[bad[0]]))
    first_day = np.concatenate(([0], np.cumsum(dim)[:-1]))
    slot = (first_day[w.month - 1] + w.day - 1) * 24 + np.ceil(w.hour).astype(int) - 1
    total = int(dim.sum()) * 24
    off = np.flatnonzero(slot != np.arange(len(slot)))
    if off.size:
        i = int(off[0])
        if i == 0:
            raise DataError(f"the data start at {w.stamp(0)}; daylum annual needs a whole year "
                            "of hourly data starting 1/1 00:00-01:00", p, int(w.line[0]))
        prev = f"{w.stamp(i - 1)} (line {w.line[i - 1]})"
        if slot[i] == slot[i - 1]:
            what = (f"repeats the hour {prev}: daylum reads hourly data, one line per hour")
        elif slot[i] < slot[i - 1]:
            what = f"{w.stamp(i)} comes after {prev}: the hours are out of order"
        elif (later := np.flatnonzero(slot[i + 1:] == slot[i - 1] + 1)).size:
            j = i + 1 + int(later[0])
            what = (f"{w.stamp(i)} comes before {w.stamp(j)} (line {w.line[j]}): the hours "
                    "are out of order")
        else:
            gap = int(slot[i] - slot[i - 1] - 1)
            what = (f"{gap} hour{'s' if gap > 1 else ''} missing between {prev} and "
                    f"{w.stamp(i)}")
        raise DataError(what, p, int(w.line[i]))
    if len(slot) != total:
        raise DataError(f"the data end at {w.stamp(len(slot) - 1)} after {len(slot)} hours; a "
                        f"{'leap ' if leap else ''}year has {total} hours, to 12/31 "
                        "23:00-24:00", p, int(w.line[-1]))


def format_wea(w: AnnualWeather) -> str:
    """The weather as a Radiance .wea file (epw2wea's layout: header, then
    ``month day hour dni dhi`` with the hour to 3 decimals and irradiance to whole W/m^2)."""
    out = [f"place {w.place.replace(' ', '_')}", f"latitude {w.latitude:g}",
           f"longitude {w.longitude:f}", f"time_zone {w.meridian:g}",
           f"site_elevation {w.elevation:.1f}", "weather_data_file_units 1"]
    out += [f"{m} {d} {h:.3f} {a:.0f} {b:.0f}"
            for m, d, h, a, b in zip(w.month, w.day, w.hour, w.dni, w.dhi)]
    return "\n".join(out) + "\n"
