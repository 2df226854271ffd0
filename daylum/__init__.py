"""daylum: daylighting and illuminance analysis on Radiance scene files.

The Python entry points mirror the command line::

    import daylum
    scene = daylum.load("plan.rad")            # parse + resolve (daylum.scene)
    result = daylum.irradiance(scene, points)  # sensor grid (daylum.drivers)
"""

from daylum.core.version import __version__

__all__ = ["__version__", "irradiance", "load"]


def load(*paths, **options):
    """Parse and resolve scene files into a :class:`daylum.scene.Scene` (see daylum.scene.load)."""
    from daylum.scene import load as _load  # deferred: `import daylum` stays light

    return _load(*paths, **options)


def irradiance(scene, sensors, **settings):
    """Irradiance at sensor points (see daylum.drivers.irradiance)."""
    from daylum.drivers import irradiance as _irradiance  # deferred: as above

    return _irradiance(scene, sensors, **settings)
