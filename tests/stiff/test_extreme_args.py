"""Extreme arguments: zero and huge radii, zero-angle sources, maxrad extremes, glass index 1.

rtrace refuses a zero-radius sphere source and a zero-angle source (fatal "illegal source
radius" / "zero size for source"). daylum refuses the zero-angle source too (SceneError at
its file:line) and gives a zero-radius sphere zero light (no area, nothing emitted, no NaN).
The other cases have closed forms.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from tests.support.closed_forms import LUX, polygon_factor

UP = [[0, 0, 0, 0, 0, 1]]
PANEL = [(-0.5, 0.5, 2.5), (0.5, 0.5, 2.5), (0.5, -0.5, 2.5), (-0.5, -0.5, 2.5)]


def _irr(text, S=UP, **kw):
    import daylum.drivers
    import daylum.scene
    kw.setdefault("target_error", 0)
    kw.setdefault("samples", 256)
    return daylum.drivers.irradiance(daylum.scene.load_text(text), np.asarray(S, float), **kw)


def test_zero_radius_sphere_emits_nothing():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no division-by-zero warnings either
        a = _irr("void light l 0 0 3 1000 1000 1000\nl sphere s 0 0 4 0 0 2 0\n")
    assert a.lux[0] == 0


@pytest.mark.parametrize("angle", ["0", "-1"])
def test_zero_angle_source_is_an_error(angle):
    from daylum.errors import SceneError

    with pytest.raises(SceneError) as e:
        _irr(f"void light sun 0 0 3 1e7 1e7 1e7\n\nsun source s 0 0 4 0 0 1 {angle}\n", workers=1)
    assert "<string>:3:" in str(e.value) and "angle" in str(e.value)


def test_huge_glow_bubble_is_a_uniform_sky():
    """A glow bubble of radius 1e6 m around the sensor: E = pi L (whole upper hemisphere)."""
    res = _irr("void glow g 0 0 4 10 10 10 0\ng bubble b 0 0 4 0 0 0 1e6\n")
    assert abs(res.lux[0] / (LUX * math.pi * 10) - 1) < 0.01


def test_tiny_and_huge_spheres_as_sources():
    """Sphere sources of radius 1e-6 m and 1e3 m (seen from 1e4 m) keep pi L (r/d)^2 cos."""
    for r, z, L in ((1e-6, 2.0, 1e12), (1e3, 1e4, 10.0)):
        res = _irr(f"void light l 0 0 3 {L} {L} {L}\nl sphere s 0 0 4 0 0 {z} {r}\n")
        exact = LUX * math.pi * L * (r / z) ** 2
        assert abs(res.lux[0] / exact - 1) < 0.005, (r, res.lux[0], exact)


@pytest.mark.parametrize("maxrad", [1e-30, 1e-3, 1e30])
def test_glow_maxrad_extremes(maxrad):
    """maxrad changes how a glow is sampled, never its light: E = L * contour integral."""
    res = _irr(f"void glow g 0 0 4 100 100 100 {maxrad}\n"
               "g polygon p 0 0 12 -.5 .5 2.5 .5 .5 2.5 .5 -.5 2.5 -.5 -.5 2.5\n",
               [[0, 0, 1.5, 0, 0, 1]], target_error=0.01)
    exact = LUX * 100 * polygon_factor((0, 0, 1.5), (0, 0, 1), PANEL)
    assert np.isfinite(res.lux[0])
    assert abs(res.lux[0] - exact) <= 4 * res.lux_stderr[0] + 0.01 * exact


def test_glass_of_index_one_has_no_reflection():
    """Glass with n = 1: no Fresnel reflection, the transmission is tn^(1/cos) along the
    path; under a uniform sky E = 2 pi L int_0^1 tn^(1/mu) mu dmu (quadrature), 0.9 here."""
    res = _irr("void glow sky 0 0 4 10 10 10 0\nsky source s 0 0 4 0 0 1 180\n"
               "void glass g 0 0 4 .9 .9 .9 1\n"
               "g polygon p 0 0 12 -50 -50 1 50 -50 1 50 50 1 -50 50 1\n", target_error=0.01)
    x, w = np.polynomial.legendre.leggauss(200)
    mu, w = (x + 1) / 2, w / 2
    # the pane covers the sky down to atan(1/50) from the horizon; beyond it the bare sky
    mu0 = 1 / math.hypot(1, 50)
    inner = np.sum(w * 0.9 ** (1 / (mu0 + (1 - mu0) * mu)) * (mu0 + (1 - mu0) * mu)) * (1 - mu0)
    exact = LUX * 2 * math.pi * 10 * (inner + mu0**2 / 2)
    assert abs(res.lux[0] / exact - 1) < 0.01, (res.lux[0], exact)


def test_scene_error_in_worker_processes_is_raised_not_hung():
    """A context that fails to build in the worker processes raises its SceneError (file:line)
    in the caller; it used to restart the pool initializer for ever."""
    from daylum.errors import SceneError

    with pytest.raises(SceneError) as e:
        _irr("void light sun 0 0 3 1e7 1e7 1e7\nsun source s 0 0 4 0 0 1 0\n", workers=2)
    assert "<string>:2:" in str(e.value)


def test_sensor_direction_length_does_not_matter():
    """As in rtrace, (0 0 7) faces the same way as (0 0 1); a zero or NaN direction is an
    error."""
    from daylum.errors import UsageError

    text = "void light l 0 0 3 1000 1000 1000\nl sphere s 0 0 4 0 0 2 0.05\n"
    res = _irr(text, [[0, 0, 0, 0, 0, 1], [0, 0, 0, 0, 0, 7], [0, 0, 0, 0.3, 0, 1.5]])
    np.testing.assert_allclose(res.lux[1], res.lux[0], rtol=1e-3)
    assert 0 < res.lux[2] < res.lux[0]
    for bad in ([0, 0, 0, 0, 0, 0], [0, 0, 0, float("nan"), 0, 1]):
        with pytest.raises(UsageError):
            _irr(text, [bad])
