"""Daylight factor support: the scene with the scene's own sky left out, through the tracer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from daylum.sky.daylight import daylight_factor_scene, daylight_factor_summary

SCENE = """!gensky 6 21 12 +s
skyfunc glow sky_glow
0
0
4 1 1 1 0

sky_glow source sky
0
0
4 0 0 1 180
"""


def test_scene_sky_is_replaced(tmp_path):
    f = tmp_path / "s.rad"
    f.write_text(SCENE)
    scene, df, notes = daylight_factor_scene([f])
    assert [s.prim.id for s in scene.surfaces] == ["daylum_df_sky", "daylum_df_ground"]
    assert [s.index for s in scene.surfaces] == [0, 1]
    assert len(notes) == 2 and "'sun'" in notes[0] and notes[1].startswith(f"{f}:7: ")


@pytest.mark.slow
def test_df_closed_forms_through_tracer(tmp_path):
    """Unobstructed sensors under the DF sky (ground reflectance 0.2): DF = 100 % facing up;
    facing sideways the Moon & Spencer sky gives Lz (pi/2 + 4/3)/3 over E_out = 7 pi Lz/9,
    i.e. 39.62 %, plus the ground's 0.2 * E_out / pi * pi/2 = 10 % of E_out: 49.62 %."""
    trace = pytest.importorskip("daylum.drivers")
    f = tmp_path / "s.rad"
    f.write_text(SCENE)
    scene, df, _ = daylight_factor_scene([f], ground_reflectance=0.2)
    res = trace.irradiance(scene, np.array([[0, 0, 0, 0, 0, 1.0], [0, 0, 0, 1.0, 0, 0]]),
                           samples=8192, seed=5, bounces=0)
    dfp = res.lux / df.outside_lux * 100
    err = res.lux_stderr / df.outside_lux * 100
    side = (math.pi / 2 + 4 / 3) / 3 / (7 * math.pi / 9) * 100 + 10.0
    assert abs(dfp[0] - 100.0) < 4 * err[0]
    assert abs(dfp[1] - side) < 4 * err[1]
    line = daylight_factor_summary(dfp, err, res.seconds, df.outside_lux)
    assert "daylight factor" in line and "2 sensors" in line
