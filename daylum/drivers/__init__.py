"""The drivers of the path tracer: sensor grids, pictures and the runs of the annual study.

    res = daylum.drivers.irradiance(scene, sensors, **settings)    # GridResult
    res = daylum.drivers.radiance(scene, org, dirs, **settings)    # RadianceResult

``grid`` (these two), ``passes`` (the pass scheduler of grids), ``cache`` (the stages that
build an irradiance cache), ``image`` (pictures), ``rays`` (camera rays of a view),
``runner`` (the runner protocol, the per-worker state, the local runner), ``pool`` (the
process-pool policy), ``coefficients`` (the annual study's jobs), ``result``. Settings:
``daylum.trace.settings.Settings``. The same seed gives the same numbers for any number of
workers. Heavy modules are imported on first use.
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
