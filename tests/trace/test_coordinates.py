"""The same room far from the origin (1e5 m) or in millimetres gives the same lux."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tests.trace.tracehelp import daylum_lux, write_scene

ROOT = Path(__file__).resolve().parents[2]


def test_far_and_millimetre_scenes_match(tmp_path):
    """Translation by 1e5 m and scaling by 1000 change no illuminance (same random streams,
    so the estimates agree to rounding, far tighter than their standard errors)."""
    room = ROOT / "scenes" / "electric" / "electric.rad"
    pts = np.loadtxt(ROOT / "sensors" / "electric.pts")[::24]
    far = write_scene(tmp_path, f"!xform -t 100000 100000 0 {room}\n", "far.rad")
    mm = write_scene(tmp_path, f"!xform -s 1000 {room}\n", "mm.rad")
    base, err = daylum_lux(room, pts, samples=64)
    p_far = pts.copy()
    p_far[:, :2] += 100000
    p_mm = pts.copy()
    p_mm[:, :3] *= 1000
    l_far, _ = daylum_lux(far, p_far, samples=64)
    l_mm, _ = daylum_lux(mm, p_mm, samples=64)
    assert np.all(base > 0)
    assert np.allclose(l_far, base, rtol=1e-3)
    assert np.allclose(l_mm, base, rtol=1e-3)


def test_far_and_millimetre_scenes_match_with_the_cache(tmp_path):
    """With the irradiance cache (record cells scale with the probe distances, records are
    found in float64 k-d trees) the daylit office far away or in millimetres agrees with
    itself within 3 combined standard errors (the record placement moves with rounding, so
    the numbers are not identical)."""
    room = ROOT / "scenes" / "office" / "office.rad"
    pts = np.loadtxt(ROOT / "sensors" / "office.pts")[::4]
    far = write_scene(tmp_path, f"!xform -t 100000 100000 0 {room}\n", "far.rad")
    mm = write_scene(tmp_path, f"!xform -s 1000 {room}\n", "mm.rad")
    kw = dict(samples=128, target_error=0, cache="on")
    base, err = daylum_lux(room, pts, **kw)
    p_far = pts.copy()
    p_far[:, :2] += 100000
    p_mm = pts.copy()
    p_mm[:, :3] *= 1000
    for path, p in ((far, p_far), (mm, p_mm)):
        lux, e = daylum_lux(path, p, **kw)
        assert np.all(np.abs(lux - base) <= 3 * np.hypot(e, err) + 1e-3 * base)
