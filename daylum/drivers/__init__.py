"""The drivers of the path tracer: sensor grids, pictures and the runs of the annual study.

    res = daylum.drivers.irradiance(scene, sensors, **settings)    # GridResult
    res = daylum.drivers.radiance(scene, org, dirs, **settings)    # RadianceResult

``grid`` (these two), ``passes`` (the pass scheduler of grids), ``cache`` (the stages that
build an irradiance cache), ``image`` (pictures), ``rays`` (camera rays of a view),
``runner`` (the runner protocol, the per-worker state, the local runner), ``pool`` (the
process-pool policy), ``coefficients`` (the annual study's jobs), ``result``. Settings:
``daylum.trace.settings.Settings``. The same seed gives the same numbers for any number of
workers.
"""

from __future__ import annotations

from daylum.drivers.grid import irradiance, radiance

__all__ = ["irradiance", "radiance"]
