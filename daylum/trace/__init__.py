"""The tracer: irradiance at sensor grids and radiance along camera rays.

    res = daylum.trace.irradiance(scene, sensors, **settings)    # GridResult
    res = daylum.trace.radiance(scene, org, dirs, **settings)    # RadianceResult

Settings (see ``daylum.trace.settings.Settings``): bounces, samples, target_error,
time_limit, seed, workers, direct_only. The same seed gives the same numbers for any number
of workers. Heavy modules are imported on first use.
"""

from __future__ import annotations


def irradiance(scene, sensors, progress=None, **settings):
    """Irradiance (W/m^2, lux) with standard errors at sensors (n, 6) x y z dx dy dz."""
    from daylum.drivers.grid import irradiance as _irr

    return _irr(scene, sensors, progress=progress, **settings)


def radiance(scene, org, dirs, **settings):
    """Radiance (n, 3) W/sr/m^2 with standard errors along rays org, dirs (n, 3)."""
    from daylum.drivers.grid import radiance as _rad

    return _rad(scene, org, dirs, **settings)


__all__ = ["irradiance", "radiance"]
