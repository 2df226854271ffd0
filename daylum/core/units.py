"""Photometric units: RGB irradiance/radiance to illuminance/luminance.

Radiance's RGB primaries (CIE x,y): R (0.640, 0.330), G (0.290, 0.600), B (0.150, 0.060),
white (1/3, 1/3). The luminance weights are the Y row of the RGB->XYZ matrix; Radiance rounds
them to 0.265, 0.670, 0.065, and daylum uses the rounded values so that lux figures agree with
Radiance tools to the last digit. ``tests/test_units.py`` checks the derivation.
"""

from __future__ import annotations

import numpy as np

#: Luminous efficacy of Radiance's white light, lm/W (the factor in lux = 179 * Y).
WHITE_EFFICACY = 179.0
#: Y weights of Radiance RGB (rounded as Radiance rounds them).
RGB_Y_WEIGHTS = np.array([0.265, 0.670, 0.065])
RADIANCE_PRIMARIES = np.array([[0.640, 0.330], [0.290, 0.600], [0.150, 0.060]])
RADIANCE_WHITE = np.array([1.0 / 3.0, 1.0 / 3.0])


def luminance_weights_from_primaries() -> np.ndarray:
    """Y row of the normalised primary matrix of Radiance RGB, computed with colour-science."""
    from colour.models import normalised_primary_matrix

    return np.asarray(normalised_primary_matrix(RADIANCE_PRIMARIES, RADIANCE_WHITE))[1]


def rgb_to_lux(rgb: np.ndarray) -> np.ndarray:
    """Illuminance (lux) from RGB irradiance (..., 3) W/m^2; also luminance cd/m^2 from radiance."""
    return WHITE_EFFICACY * (np.asarray(rgb, dtype=float) @ RGB_Y_WEIGHTS)
