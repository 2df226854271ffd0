"""daylum.materials.prism: the redirections of prism1/prism2/direct1 evaluated per ray."""

from __future__ import annotations

import numpy as np

import daylum.scene
from daylum.materials.prism import PrismMaterial

CAL = """
{ coef: NaN for rays going up (Radiance: compute error, nothing redirected) }
c = 0.5 * sqrt(-Dz);
aim = DxA*DxA + DyA*DyA + DzA*DzA - .5;
dx = if(aim, DxA, Dx + 1);
dy = if(aim, DyA, Dy);
dz = if(aim, DzA, Dz);
"""


def _prism(tmp_path, text):
    (tmp_path / "p.cal").write_text(CAL)
    f = tmp_path / "s.rad"
    f.write_text(text + "pm polygon p\n0\n0\n9 0 0 0 1 0 0 0 1 0\n")
    scene = daylum.scene.load(f)
    return PrismMaterial(scene.surfaces[0].modifier)


def test_redirect_values_target_and_invalid_lanes(tmp_path):
    """coef = 0.5 sqrt(-Dz); the direction (Dx + 1, Dy, Dz) normalised for ordinary rays, the
    target direction (DxA..) for shadow rays; NaN coefficients redirect nothing."""
    pr = _prism(tmp_path, "void prism1 pm\n5 c dx dy dz p.cal\n0\n0\n")
    D = np.array([[0, 0, -1.0], [0.6, 0, -0.8], [0, 0, 1.0]])
    P = np.zeros((3, 3))
    N = np.tile([0, 0, 1.0], (3, 1))
    coef, d, ok = pr.redirect(0, P, D, N, np.ones(3))
    assert np.array_equal(ok, [True, True, False])
    assert np.allclose(coef, [0.5, 0.5 * np.sqrt(0.8), 0.0])
    e = np.array([1.6, 0, -0.8]) / np.linalg.norm([1.6, 0, -0.8])
    assert np.allclose(d[:2], [np.array([1, 0, -1]) / np.sqrt(2), e])
    tgt = np.tile([0, -0.6, 0.8], (3, 1))
    coef, d, ok = pr.redirect(0, P, D, N, np.ones(3), target=tgt)
    assert np.allclose(d[:2], tgt[:2]) and not ok[2]


def test_prism2_and_direct1_have_two_redirections(tmp_path):
    """direct1 takes prism2's nine arguments: two redirections, the second here coef 0.25."""
    for t in ("prism2", "direct1"):
        pr = _prism(tmp_path, f"void {t} pm\n9 c dx dy dz 0.25 Dx Dy Dz p.cal\n0\n0\n")
        assert pr.nredirect == 2
        coef, d, ok = pr.redirect(1, np.zeros((1, 3)), np.array([[0, 0.6, 0.8]]),
                                  np.array([[0, 0, 1.0]]), np.ones(1))
        assert ok[0] and coef[0] == 0.25 and np.allclose(d, [[0, 0.6, 0.8]])
