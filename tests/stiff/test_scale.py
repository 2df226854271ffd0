"""The same room far from the origin (1e5 m, 1e7 m) and modelled in millimetres.

Irradiance from area sources depends on solid angles only, so moving or scaling the whole
scene must not change any figure. Direct light is also checked against the closed form
(Lambert's contour integral of the panel, E = L * factor).
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.stiff.room import PANEL, room
from tests.support.closed_forms import LUX, polygon_factor


def _run(offset, scale, **kw):
    import daylum.drivers
    import daylum.scene
    text, S = room(offset, scale)
    r = daylum.drivers.irradiance(daylum.scene.load_text(text), S, samples=256, target_error=0,
                                workers=1, **kw)
    return S, r


@pytest.fixture(scope="module")
def base():
    return {do: _run((0, 0, 0), 1.0, direct_only=do)[1] for do in (True, False)}


def test_direct_light_matches_the_contour_integral(base):
    """Direct illuminance on the desk = 200 * contour integral of the panel (lux = 179 E)."""
    _, S = room()
    r = base[True]
    exact = np.array([LUX * 200 * polygon_factor(s[:3], s[3:], PANEL) for s in S])
    assert np.all(np.abs(r.lux - exact) <= 4 * r.lux_stderr + 0.005 * exact)


@pytest.mark.parametrize("offset,scale", [((1e5, 1e5, 1e5), 1.0), ((1e7, -1e7, 1e7), 1.0),
                                          ((0, 0, 0), 1000.0), ((3e6, 2e6, 0), 1000.0)],
                         ids=["1e5m", "1e7m", "millimetres", "mm_at_3e6"])
@pytest.mark.parametrize("direct", [True, False], ids=["direct", "with_interreflection"])
def test_translated_and_scaled_room_gives_the_same_figures(base, offset, scale, direct):
    """Same seed, same sampling: every sensor agrees with the room at the origin in metres
    to 1e-4 (no NaN, no negative value, no energy gain or loss)."""
    _, r = _run(offset, scale, direct_only=direct)
    ref = base[direct]
    assert np.all(np.isfinite(r.lux)) and np.all(r.lux >= 0)
    np.testing.assert_allclose(r.lux, ref.lux, rtol=1e-4)
