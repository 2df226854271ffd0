import numpy as np

from daylum.core.units import RGB_Y_WEIGHTS, luminance_weights_from_primaries, rgb_to_lux


def test_lux_weights_match_radiance_primaries():
    """The rounded weights 0.265/0.670/0.065 are the Y row of Radiance's RGB->XYZ to 3 decimals."""
    derived = luminance_weights_from_primaries()
    np.testing.assert_allclose(derived, RGB_Y_WEIGHTS, atol=6e-4)
    assert abs(derived.sum() - 1.0) < 1e-9


def test_rgb_to_lux_white():
    """Equal-energy white irradiance of 1 W/m^2 per channel is 179 lux."""
    assert rgb_to_lux(np.array([1.0, 1.0, 1.0])) == 179.0
