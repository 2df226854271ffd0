"""Stiff interreflection: closed spheres of reflectance 0.95 and 0.99 lit from the centre.

Closed form (integrating sphere, tests.support.closed_forms.furnace_lux): the wall radiance is
L_w = rho E_w / pi with E_w = pi L (r/R)^2 / (1 - rho (1 - (r/R)^2)), i.e. the geometric
series of pi Le/(1 - rho); at rho 0.99 the interreflected light is 99 % of the total and
paths average 100 bounces. Russian roulette must stay unbiased (no truncation) with a
bounded variance (survival never capped below rho^2), at the default bounce limit.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.support.closed_forms import furnace_lux

L, r, R = 1.0e4, 0.02, 1.0
SENSORS = np.array([[0.5, 0, 0, 1, 0, 0], [0, 0, -0.6, 0, 0, 1], [0, -0.9, 0, 0, -1, 0]], float)


def _scene(rho):
    return (f"void plastic wall 0 0 5 {rho} {rho} {rho} 0 0\n"
            f"wall sphere shell 0 0 4 0 0 0 {R}\n"
            f"void light src 0 0 3 {L} {L} {L}\nsrc sphere bulb 0 0 4 0 0 0 {r}\n")


@pytest.mark.parametrize("rho,samples", [(0.95, 2048), (0.99, 1024)])
def test_high_reflectance_furnace_is_unbiased_with_bounded_error(rho, samples):
    """Every sensor within 4 reported standard errors (+0.5 %) of the closed form; the
    reported error stays below 4 % (a heavy tail would show as a huge or unreliable error)."""
    import daylum.drivers
    import daylum.scene
    res = daylum.drivers.irradiance(daylum.scene.load_text(_scene(rho)), SENSORS,
                                  samples=samples, target_error=0)
    exact = np.array([furnace_lux(rho, L, r, R, s[:3], s[3:]) for s in SENSORS])
    assert np.all(np.isfinite(res.lux)) and np.all(res.lux > 0)
    assert np.all(res.lux_stderr < 0.04 * exact), res.lux_stderr / exact
    assert np.all(np.abs(res.lux - exact) <= 4 * res.lux_stderr + 0.005 * exact), \
        (res.lux / exact - 1, res.lux_stderr / exact)


def test_old_bounce_limit_would_truncate():
    """The 0.99 furnace cut at 100 bounces loses about 0.99^100 = 37 % of the wall light:
    evidence that the default limit must be far larger (it is 1000)."""
    import daylum.drivers
    import daylum.scene
    from daylum.trace.settings import Settings

    assert Settings().bounces >= 1000
    res = daylum.drivers.irradiance(daylum.scene.load_text(_scene(0.99)), SENSORS[:1],
                                  samples=256, target_error=0, bounces=100)
    exact = furnace_lux(0.99, L, r, R, SENSORS[0, :3], SENSORS[0, 3:])
    assert 0.55 < res.lux[0] / exact < 0.72
