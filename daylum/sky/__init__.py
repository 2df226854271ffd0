"""Skies and sun: gensky/gendaylit equivalents, CIE standard skies, sun position, EPW weather.

Public entry points (see docs/sky.md):

* ``daylum.sky.generators.gensky / gendaylit``: scene text, as the Radiance tools print it.
* ``daylum.sky.sun.sun_position``: classic (gensky), Michalsky, NOAA algorithms.
* ``daylum.sky.cie.cie_sky_text``: the 15 CIE general standard skies (ISO 15469).
* ``daylum.sky.epw.read_epw``: EnergyPlus weather files.
* ``daylum.sky.sky_warnings(scene)``: what a daylight scene is missing (ground, sky glow).
* ``daylum.sky.daylight_factor_sky()``: CIE overcast sky text and its outside illuminance.
"""

from __future__ import annotations

from daylum.sky.checks import sky_warnings
from daylum.sky.daylight import daylight_factor_sky

__all__ = ["daylight_factor_sky", "sky_warnings"]
