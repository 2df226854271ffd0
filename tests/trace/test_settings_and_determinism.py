"""Same seed, same numbers for any number of workers; target error; settings checks."""

from __future__ import annotations

import numpy as np
import pytest

from daylum.errors import UsageError
from tests.trace.tracehelp import write_scene

ROOM = """
void light lamp
0
0
3 50 50 50
lamp sphere bulb
0
0
4 2 2 2.5 0.1
void plastic white
0
0
5 .6 .6 .6 0 0
!genbox white room 4 4 3 -i
"""


def _sensors(n):
    x, y = np.meshgrid(np.linspace(0.3, 3.7, n), np.linspace(0.3, 3.7, n))
    return np.column_stack([x.ravel(), y.ravel(), np.full(n * n, 0.8), np.zeros((n * n, 2)),
                            np.ones(n * n)])


def test_same_seed_same_numbers_for_any_workers(tmp_path):
    """Random streams keyed by (seed, sensor index, pass): 1 and 2 workers (different
    chunking) give identical results; another seed gives other numbers."""
    import daylum.drivers
    import daylum.scene
    scene = daylum.scene.load(write_scene(tmp_path, ROOM))
    s = _sensors(5)
    a = daylum.drivers.irradiance(scene, s, samples=64, workers=1, seed=7)
    b = daylum.drivers.irradiance(scene, s, samples=64, workers=2, seed=7)
    assert np.array_equal(a.rgb, b.rgb)
    d = daylum.drivers.irradiance(scene, s, samples=64, workers=1, seed=8)
    assert not np.array_equal(a.rgb, d.rgb)
    # the standard errors are honest: seeds differ by a few standard errors at most
    z = np.abs(a.lux - d.lux) / np.hypot(a.lux_stderr, d.lux_stderr)
    assert np.median(z) < 2.0


def test_target_error_is_reached(tmp_path):
    """--target-error samples each sensor until its relative standard error is below it."""
    import daylum.drivers
    import daylum.scene
    scene = daylum.scene.load(write_scene(tmp_path, ROOM))
    s = _sensors(3)
    r = daylum.drivers.irradiance(scene, s, samples=64, target_error=0.01, workers=1)
    assert np.all(r.lux_stderr <= 0.01 * r.lux + 1e-9)
    assert r.samples.max() > 64


def test_bad_settings_are_usage_errors():
    from daylum.trace.settings import make_settings

    with pytest.raises(UsageError):
        make_settings(samples=0)
    with pytest.raises(UsageError):
        make_settings(bounces=-1)
    with pytest.raises(UsageError):
        make_settings(colour=3)
