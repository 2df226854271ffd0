"""Hours of possible sunlight at points on one day, with obstructions from the scene.

The day is sampled in solar time at the middle of steps of ``step`` minutes. At each sample
the sun (gensky's formulas: declination and solar time of the day) counts for a point when

- its altitude is above the minimum altitude (EN 17037 takes it from a table by site);
- it is in front of the point: the direction to it makes an acute angle with the point's
  facing direction (out of the window);
- a shadow ray from the point towards it is not blocked (glass and other see-through
  surfaces let it pass, as for the tracer's sun rays; see daylum/trace/shadow.py).

The hours are the number of such samples times the step; a sunlit stretch's start and end are
the first and last sample times -/+ half a step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from daylum.geometry import build
from daylum.materials.table import compile_materials
from daylum.sky.sun import (
    DEG,
    altitude_azimuth,
    classic_declination,
    classic_time_adjust,
    day_of_year,
)
from daylum.trace import antimatter
from daylum.trace.shadow import transmit

#: EN 17037 levels of exposure to sunlight: (name, hours at least).
LEVELS = (("high", 4.0), ("medium", 3.0), ("minimum", 1.5))


@dataclass(frozen=True)
class Site:
    """Latitude (degrees north), longitude and standard meridian (degrees west, Radiance's
    -o and -m)."""

    latitude: float
    longitude: float = 0.0
    meridian: float = 0.0


@dataclass(frozen=True)
class Exposure:
    """Sunlight at one point: ``hours`` of possible sunlight, ``level`` reached ("none",
    "minimum", "medium", "high") and ``periods`` ((start, end) local standard time, hours)."""

    hours: float
    level: str
    periods: tuple[tuple[float, float], ...]


def level_of(hours: float) -> str:
    """The EN 17037 level of a number of hours of sunlight (1e-9 h slack for rounding)."""
    for name, limit in LEVELS:
        if hours + 1e-9 >= limit:
            return name
    return "none"


def sun_samples(site: Site, month: int, day: int, step_minutes: float = 1.0):
    """(solar hours (k,), unit directions to the sun (k, 3) x east y north z up, altitudes (k,)
    degrees) at the middle of every step of the day."""
    k = int(round(24 * 60 / step_minutes))
    hours = (np.arange(k) + 0.5) * (24.0 / k)
    decl = classic_declination(day_of_year(month, day))
    alt = np.empty(k)
    azi = np.empty(k)
    for i, h in enumerate(hours):
        alt[i], azi[i] = altitude_azimuth(site.latitude, decl, float(h))
    dirs = np.stack(
        [-np.sin(azi) * np.cos(alt), -np.cos(azi) * np.cos(alt), np.sin(alt)], axis=1
    )
    return hours, dirs, alt / DEG


def exposure(
    scene,
    points: np.ndarray,
    site: Site,
    month: int,
    day: int,
    min_altitude: float,
    *,
    step_minutes: float = 1.0,
) -> list[Exposure]:
    """Exposure to sunlight of points (n, 6: x y z and the unit direction facing out of the
    window) on month/day; one Exposure per point."""

    hours, dirs, alt = sun_samples(site, month, day, step_minutes)
    up = alt > min_altitude
    hours, dirs = hours[up], dirs[up]
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 6)
    n, k = len(pts), len(hours)
    lit = np.zeros((n, k), dtype=bool)
    if n and k:
        front = pts[:, 3:] @ dirs.T > 0.0  # (n, k)
        pi, si = np.nonzero(front)
        if len(pi):
            geom = build(scene)
            mats = compile_materials(geom, scene)
            anti = antimatter.subtract_matrix(mats)
            org = pts[pi, :3]
            d = dirs[si]
            T = transmit(geom, mats, org, d, np.full(len(pi), np.inf), np.zeros(len(pi), bool),
                         anti_sub=anti)
            lit[pi, si] = np.any(T > 0.0, axis=1)
    step = 24.0 / int(round(24 * 60 / step_minutes))
    adjust = classic_time_adjust(day_of_year(month, day), site.longitude, site.meridian)
    out = []
    for row in lit:
        total = float(row.sum()) * step
        out.append(Exposure(total, level_of(total), _periods(hours[row], step, adjust)))
    return out


def _periods(times: np.ndarray, step: float, adjust: float) -> tuple[tuple[float, float], ...]:
    """Runs of consecutive sample times as (start, end) in standard time (solar - adjust)."""
    if len(times) == 0:
        return ()
    breaks = np.flatnonzero(np.diff(times) > 1.5 * step)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks, [len(times) - 1]])
    return tuple(
        (float(times[a] - step / 2 - adjust), float(times[b] + step / 2 - adjust))
        for a, b in zip(starts, ends)
    )


def clock(hours: float) -> str:
    """hh:mm of a time in hours (wrapped into 0..24)."""
    h = hours % 24.0
    m = int(math.floor(h * 60 + 0.5))
    return f"{m // 60:02d}:{m % 60:02d}"
