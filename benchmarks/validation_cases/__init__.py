"""The CIE 171-style validation cases written into scenes/validation/, one module per case.

Each module ``caseNN_<name>.py`` builds the scene text of the folder ``NN_<name>`` and its
sensors with their expected lux (from tests.support.closed_forms, or from the independent
radiosity solution in benchmarks/radiosity.py for case 17) and returns them from ``make()``
as one dict (name, title, description, expected_source, tolerance, features, scene, sensors,
rtrace_opts, repeat, and optionally notes), which make_validation_cases.py writes out. The
modules import ``tests.support`` and ``radiosity``, so the repository root and benchmarks/
must be on sys.path (make_validation_cases.py sees to both).
"""

from __future__ import annotations

from . import (
    case03_disk_source,
    case04_sun_tilted,
    case06_cie_overcast,
    case07_roof_opening,
    case07b_roof_opening_overcast,
    case08_wall_opening,
    case09_furnace,
    case10_furnace_rho08,
    case11_glass_window,
    case12_trans_window,
    case13_mirror_sun,
    case14_spotlight,
    case15_glow_maxrad,
    case16_illum_window,
    case17_radiosity_room,
)

CASES = [
    case03_disk_source.make,
    case04_sun_tilted.make,
    case06_cie_overcast.make,
    case07_roof_opening.make,
    case07b_roof_opening_overcast.make,
    case08_wall_opening.make,
    case09_furnace.make,
    case10_furnace_rho08.make,
    case11_glass_window.make,
    case12_trans_window.make,
    case13_mirror_sun.make,
    case14_spotlight.make,
    case15_glow_maxrad.make,
    case16_illum_window.make,
    case17_radiosity_room.make,
]
