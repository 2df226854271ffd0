"""Tracer settings with defaults chosen for accuracy (about 1 % on an ordinary room)."""

from __future__ import annotations

import os
from dataclasses import dataclass, fields, replace

from daylum.errors import UsageError


@dataclass(frozen=True)
class Settings:
    """Settings of an irradiance or radiance computation.

    bounces : diffuse/glossy interreflections after the first hit (Radiance's -ab); specular
        (mirror, glass) events do not count. The default 1000 with Russian roulette (from
        ``rr_depth``) is in effect unlimited: no truncation bias in high-reflectance rooms
        (7 bounces lost 21 % of a 0.8-reflectance furnace, 100 lost 37 % at 0.99); ordinary
        rooms end their paths by roulette long before, at no measurable cost.
    samples : paths per sensor (or pixel ray) before the target-error test.
    target_error : relative standard error of lux to reach per sensor (0: none). The default
        1 % gives sensors that see sky or sources only through small openings (reached by
        scattered rays alone, 5-15 % error at 1024 paths) up to ``max_samples`` paths.
    max_samples : cap on paths per sensor when sampling towards ``target_error``.
    time_limit : seconds after which no further passes start (0: none).
    seed : random seed; the same seed gives the same numbers for any ``workers``.
    workers : processes (0: every core).
    direct_only : only light arriving directly from sources and sky (no interreflection).
    batch : paths per sensor per pass; the passes are the batches of the error estimate.
    rr_depth : bounces before Russian roulette starts.
    cache : "auto", "on" or "off": the indirect-irradiance cache of sensor grids
        and pictures (``daylum.trace.cache``; auto: on for pictures and for grids of
        ``daylum.drivers.cache.AUTO_SENSORS`` sensors or more, see its ``use_cache``).
    cache_accuracy : the cache's Radiance-style accuracy (like -aa): a record serves points
        within this fraction of its mean distance to the surfaces around it.
    """

    bounces: int = 1000
    samples: int = 1024
    target_error: float = 0.01
    max_samples: int = 16384
    time_limit: float = 0.0
    seed: int = 1
    workers: int = 0
    direct_only: bool = False
    batch: int = 32
    rr_depth: int = 3
    cache: str = "auto"
    cache_accuracy: float = 0.2

    def checked(self) -> Settings:
        """These settings after validation; raises UsageError for impossible values."""
        if self.bounces < 0:
            raise UsageError("--bounces must be 0 or more")
        if self.samples < 1:
            raise UsageError("--samples must be at least 1")
        if not 0 <= self.target_error < 1:
            raise UsageError("--target-error is a fraction between 0 and 1 (e.g. 0.01 for 1 %)")
        if self.time_limit < 0:
            raise UsageError("--time-limit must be 0 (none) or positive seconds")
        if self.workers < 0:
            raise UsageError("--workers must be 0 (every core) or more")
        if self.cache not in ("auto", "on", "off"):
            raise UsageError("--cache is one of auto, on, off")
        if not 0 < self.cache_accuracy <= 1:
            raise UsageError("--cache-accuracy is a fraction between 0 and 1 (e.g. 0.2)")
        batch = max(1, min(self.batch, self.samples))
        return replace(self, batch=batch, max_samples=max(self.max_samples, self.samples))

    @property
    def nworkers(self) -> int:
        """Worker processes to use (every core for 0)."""
        return self.workers or (os.cpu_count() or 1)

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}


def make_settings(**kw) -> Settings:
    """Settings from keyword arguments (unknown names raise UsageError)."""
    names = set(Settings.__dataclass_fields__)
    bad = set(kw) - names
    if bad:
        raise UsageError(f"unknown tracer setting(s): {', '.join(sorted(bad))}")
    return Settings(**{k: v for k, v in kw.items() if v is not None}).checked()
