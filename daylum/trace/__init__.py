"""The path tracer: a wavefront integrator over a scene's geometry, materials and lights.

    ctx = daylum.trace.integrator.Context(scene)
    est = trace_sensors(ctx, P, N, keys, settings)     # one irradiance estimate per lane
    est = trace_rays(ctx, org, dirs, keys, settings)   # one radiance estimate per lane

It imports nothing above itself: sensor grids, pictures, passes, process pools and the
irradiance cache's stages are the drivers' (``daylum.drivers``), whose ``irradiance`` and
``radiance`` are the public entry points.
"""
