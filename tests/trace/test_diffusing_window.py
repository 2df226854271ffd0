"""Diffusing (trans) windows sampled from sensors: the roof-window case for several seeds.

Closed form (scenes/validation/12_trans_window): the window passes 0.56 L of a uniform sky as
diffuse light, so E = 0.56 L * (contour integral of the window seen from the sensor). Before
sensors sampled towards diffusing windows, seed 2 gave -40 % at one sensor with a small
reported error: the window was found by cosine samples only.
"""

from pathlib import Path

import numpy as np
import pytest

CASE = Path(__file__).resolve().parents[2] / "scenes" / "validation" / "12_trans_window"


@pytest.mark.parametrize("seed", [2, 3])
def test_trans_window_within_its_error_any_seed(seed):
    import daylum.drivers
    import daylum.scene
    from daylum.results.points import parse_points

    rows = [ln.split("\t") for ln in (CASE / "expected.tsv").read_text().splitlines()[1:]]
    expected = np.array([float(r[2]) for r in rows])
    sensors = parse_points((CASE / "grid.pts").read_text(), str(CASE / "grid.pts"))
    res = daylum.drivers.irradiance(daylum.scene.load(CASE / "scene.rad"), sensors, seed=seed)
    lit = expected > 0
    rel = np.abs(res.lux[lit] / expected[lit] - 1)
    err = res.lux_stderr[lit] / expected[lit]
    # the reported error is honest (4 sigma) and small: a window found by cosine samples only
    # gave -40 % with a small error
    assert np.all(rel < 4 * err), (rel, err)
    assert np.all(err < 0.015), err
    assert np.all(res.lux[~lit] == 0)
    # the reported error is an honest bound: true errors within 3 reported standard errors
    assert np.all(np.abs(res.lux[lit] - expected[lit]) < 3 * res.lux_stderr[lit] + 1e-3 *
                  expected[lit])


def test_diffusers_found_only_for_diffusing_trans():
    """Clear glass is a sky portal, not a diffuser; trans with tspec < 1 is a diffuser."""
    import daylum.scene
    from daylum.trace.integrator import Context

    base = ("void glow sky\n0\n0\n4 1 1 1 0\nsky source s\n0\n0\n4 0 0 1 180\n"
            "{mat}\nw polygon win\n0\n0\n12 0 0 1 1 0 1 1 1 1 0 1 1\n")
    glass = daylum.scene.load_text(base.format(mat="void glass w\n0\n0\n3 .9 .9 .9"))
    trans = daylum.scene.load_text(base.format(mat="void trans w\n0\n0\n7 .8 .8 .8 0 0 .7 .5"))
    assert Context(glass).lights.diffusers is None
    assert Context(trans).lights.diffusers is not None
