"""Results of the tracer: per-sensor irradiance and per-ray radiance with standard errors."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class GridResult:
    """Irradiance at sensors.

    rgb : (n, 3) W/m^2; rgb_stderr : (n, 3) standard error of rgb (batch means);
    lux : (n,); lux_stderr : (n,); samples : (n,) int paths traced per sensor;
    seconds : wall time; settings : dict of the settings used.
    """

    rgb: np.ndarray
    rgb_stderr: np.ndarray
    lux: np.ndarray
    lux_stderr: np.ndarray
    samples: np.ndarray
    seconds: float
    settings: dict


@dataclass(frozen=True)
class RadianceResult:
    """Radiance along rays.

    rgb : (n, 3) W/sr/m^2; rgb_stderr : (n, 3); samples : (n,) int; seconds; settings.
    """

    rgb: np.ndarray
    rgb_stderr: np.ndarray
    samples: np.ndarray
    seconds: float
    settings: dict
