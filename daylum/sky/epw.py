"""EnergyPlus weather files (.epw): the site and the hourly solar data a sky needs.

Format (EnergyPlus Auxiliary Programs, "Weather Converter"): 8 header lines (LOCATION, DESIGN
CONDITIONS, TYPICAL/EXTREME PERIODS, GROUND TEMPERATURES, HOLIDAYS/DAYLIGHT SAVINGS,
COMMENTS 1, COMMENTS 2, DATA PERIODS), then one comma-separated line per hour with 35 fields.
The hour field N (1-24) is the hour *ending* at N:00 local standard time; values of radiation are
energy over that hour (Wh/m^2), used here as the mean irradiance (W/m^2) at its middle.
EnergyPlus longitudes are east-positive and the time zone is hours from GMT (east-positive);
``Site`` converts them to Radiance's west-positive longitude and standard meridian.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from daylum.errors import DataError
from daylum.sky.gendaylit import DEFAULT_DEW_POINT, GendaylitOptions
from daylum.sky.options import When

# 0-based field positions in a data line
F_YEAR, F_MONTH, F_DAY, F_HOUR, F_MINUTE = 0, 1, 2, 3, 4
F_DRY_BULB, F_DEW_POINT = 6, 7
F_GHI, F_DNI, F_DHI = 13, 14, 15
F_GH_ILL, F_DN_ILL, F_DH_ILL = 16, 17, 18
F_ALBEDO = 32
N_FIELDS = 35
MISSING = {F_GHI: 9999, F_DNI: 9999, F_DHI: 9999, F_GH_ILL: 999999, F_DN_ILL: 999999,
           F_DH_ILL: 999999, F_DEW_POINT: 99.9, F_ALBEDO: 999}


@dataclass(frozen=True)
class Site:
    """The LOCATION line, in EnergyPlus conventions, with Radiance conversions."""

    city: str
    region: str
    country: str
    source: str
    wmo: str
    latitude: float  # degrees north
    longitude: float  # degrees east (EnergyPlus)
    time_zone: float  # hours from GMT, east positive
    elevation: float  # m

    @property
    def radiance_longitude(self) -> float:
        """Degrees west, as gensky/gendaylit ``-o`` take it."""
        return -self.longitude

    @property
    def radiance_meridian(self) -> float:
        """Standard meridian in degrees west (``-m``)."""
        return -15.0 * self.time_zone


@dataclass(frozen=True)
class Hour:
    """One data line: date, time and the solar fields (None where the file says missing)."""

    line: int  # 1-based line number in the file
    year: int
    month: int
    day: int
    hour: int  # 1..24, hour ending
    minute: int
    dry_bulb: float | None
    dew_point: float | None
    global_horizontal: float | None  # W/m^2 (Wh/m^2 over the hour)
    direct_normal: float | None
    diffuse_horizontal: float | None
    global_illuminance: float | None  # lux
    direct_illuminance: float | None
    diffuse_illuminance: float | None
    albedo: float | None

    @property
    def mid_hour(self) -> float:
        """Standard time (hours) at the middle of the interval this line averages."""
        return self.hour - 0.5


@dataclass(frozen=True)
class Weather:
    """A whole .epw file: site, data lines, and the file's name."""

    path: str
    site: Site
    hours: tuple[Hour, ...]

    def hour(self, n: int) -> Hour:
        """The n-th data line (1-based: 1 is the first hour of the file)."""
        if not 1 <= n <= len(self.hours):
            raise DataError(f"hour {n} is out of range: the file has {len(self.hours)} hours "
                            f"(1 to {len(self.hours)})", self.path)
        return self.hours[n - 1]


def parse_number(text: str, what: str, path: str, line: int) -> float:
    """A finite number of a weather file's field, else DataError at path:line."""
    try:
        v = float(text)
    except ValueError:
        raise DataError(f"{what} is not a number: {text.strip()!r}", path, line) from None
    if not math.isfinite(v):
        raise DataError(f"{what} is not a finite number: {text.strip()!r}", path, line)
    return v


def check_site(lat: float, lon: float, tz: float, path: str, line: int) -> None:
    """DataError at path:line unless latitude, longitude (degrees) and time zone (hours) are
    on the globe."""
    if not -90 <= lat <= 90:
        raise DataError(f"latitude {lat:g} is outside -90..90", path, line)
    if not -180 <= lon <= 180:
        raise DataError(f"longitude {lon:g} is outside -180..180", path, line)
    if not -12 <= tz <= 14:
        raise DataError(f"time zone {tz:g} is outside -12..+14 hours", path, line)


def _site(fields: list[str], path: str) -> Site:
    if not fields or fields[0].strip().upper() != "LOCATION":
        raise DataError("the first line must be the LOCATION line of an EnergyPlus weather file "
                        "(LOCATION,city,state,country,source,WMO,latitude,longitude,"
                        "time zone,elevation)", path, 1)
    if len(fields) < 10:
        raise DataError(f"LOCATION line has {len(fields)} fields, needs 10", path, 1)
    lat = parse_number(fields[6], "latitude", path, 1)
    lon = parse_number(fields[7], "longitude", path, 1)
    tz = parse_number(fields[8], "time zone", path, 1)
    elev = parse_number(fields[9], "elevation", path, 1)
    check_site(lat, lon, tz, path, 1)
    return Site(*(f.strip() for f in fields[1:6]), lat, lon, tz, elev)


def read_epw(path: str | Path) -> Weather:
    """Read an .epw file; DataError with file:line for anything malformed."""
    p = str(path)
    try:
        text = Path(path).read_text(encoding="latin-1")
    except OSError as e:
        raise DataError(f"cannot read weather file: {e.strerror}", p) from None
    lines = text.splitlines()
    if len(lines) < 9:
        raise DataError(f"an .epw file has 8 header lines and then hourly data; this one has "
                        f"{len(lines)} lines", p)
    site = _site(lines[0].split(","), p)
    expected = ("LOCATION", "DESIGN CONDITIONS", "TYPICAL/EXTREME PERIODS", "GROUND TEMPERATURES",
                "HOLIDAYS/DAYLIGHT SAVINGS", "COMMENTS 1", "COMMENTS 2", "DATA PERIODS")
    for i, key in enumerate(expected):
        if not lines[i].upper().startswith(key):
            raise DataError(f"header line {i + 1} should start with {key}", p, i + 1)
    hours = []
    for ln, raw in enumerate(lines[8:], start=9):
        if not raw.strip():
            continue
        f = raw.split(",")
        if len(f) < N_FIELDS - 1:  # the last field is optional in some files
            raise DataError(f"data line has {len(f)} fields, an .epw line has {N_FIELDS}", p, ln)
        year, month, day, hour, minute = (int(parse_number(f[i], name, p, ln)) for i, name in
                                          enumerate(("year", "month", "day", "hour", "minute")))
        if not 1 <= month <= 12:
            raise DataError(f"month {month} is outside 1..12", p, ln)
        if not 1 <= day <= 31:
            raise DataError(f"day {day} is outside 1..31", p, ln)
        if not 1 <= hour <= 24:
            raise DataError(f"hour {hour} is outside 1..24 (.epw hours end at N:00)", p, ln)

        def val(i, name, f=f, ln=ln):
            v = parse_number(f[i], name, p, ln)
            return None if i in MISSING and v >= MISSING[i] else v

        rec = Hour(
            ln, year, month, day, hour, minute,
            val(F_DRY_BULB, "dry bulb temperature"), val(F_DEW_POINT, "dew point temperature"),
            val(F_GHI, "global horizontal radiation"), val(F_DNI, "direct normal radiation"),
            val(F_DHI, "diffuse horizontal radiation"),
            val(F_GH_ILL, "global horizontal illuminance"),
            val(F_DN_ILL, "direct normal illuminance"),
            val(F_DH_ILL, "diffuse horizontal illuminance"),
            val(F_ALBEDO, "albedo") if len(f) > F_ALBEDO else None,
        )
        for v, name in ((rec.direct_normal, "direct normal"),
                        (rec.diffuse_horizontal, "diffuse horizontal")):
            if v is not None and v < 0:
                raise DataError(f"{name} radiation {v:g} is negative", p, ln)
        hours.append(rec)
    if not hours:
        raise DataError("no hourly data after the 8 header lines", p)
    return Weather(p, site, tuple(hours))


def epw_sky_options(weather: Weather, n: int, *, algorithm: str = "noaa", output: int = 0,
                    ground_reflectance: float | None = None, dosun: bool = True):
    """gendaylit options for the n-th hour of a weather file (``-W`` direct normal and diffuse
    horizontal irradiance at mid-hour, the file's dew point and albedo)."""
    h = weather.hour(n)
    if h.direct_normal is None or h.diffuse_horizontal is None:
        raise DataError("direct normal or diffuse horizontal radiation is missing (9999) in "
                        "this hour", weather.path, h.line)
    rho = ground_reflectance
    if rho is None:
        rho = h.albedo if h.albedo is not None and 0 <= h.albedo <= 1 else 0.2
    dew = h.dew_point if h.dew_point is not None and -40 <= h.dew_point <= 40 else \
        DEFAULT_DEW_POINT
    s = weather.site
    argv = [str(h.month), str(h.day), f"{h.mid_hour:g}", "-W", f"{h.direct_normal:g}",
            f"{h.diffuse_horizontal:g}", "-a", f"{s.latitude:g}", "-o",
            f"{s.radiance_longitude:g}", "-m", f"{s.radiance_meridian:g}", "-g", f"{rho:g}",
            "-O", str(output)]
    return GendaylitOptions(
        argv=argv, when=When(month=h.month, day=h.day, hour=h.mid_hour), kind="W",
        values=(h.direct_normal, h.diffuse_horizontal), output=output, dosun=dosun,
        ground_reflectance=rho, latitude=s.latitude, longitude=s.radiance_longitude,
        meridian=s.radiance_meridian, year=h.year if algorithm != "classic" else None,
        dew_point=dew, algorithm=algorithm,
    )
