"""Camera rays split at glass whose two branches both end on lit diffuse walls in the same
bounce: both halves of the light arrive (they share one output row, so it must be added with
np.add.at; a fancy-index += kept only one of them).

Scene: the camera at the origin looks along +x through a glass pane (x = 1); behind the pane a
white plastic wall (x = 3, facing -x) lit by one sun, behind the camera a second wall (x = -3,
facing +x) lit by another, each sun 45 degrees above the horizon on its wall's side, above the
pane. Closed form of the pixel: L = T(1) rho/pi E1 + R(1) rho/pi E2, E = Ls omega cos 45, with
the pane's transmission and reflection at normal incidence.
"""

from __future__ import annotations

import numpy as np

import daylum
import daylum.drivers
from tests.support.closed_forms import glass_transmission

LS, HALF = 1e5, 0.25  # sun radiance W/sr/m2, half-angle (degrees)
RHO = 0.6
SCENE = f"""\
void light s1 0 0 3 {LS} {LS} {LS}
s1 source sun1 0 0 4 -1 0 1 {2 * HALF}
void light s2 0 0 3 {LS / 2} {LS / 2} {LS / 2}
s2 source sun2 0 0 4 1 0 1 {2 * HALF}
void plastic white 0 0 5 {RHO} {RHO} {RHO} 0 0
white polygon far 0 0 12  3 -5 -5  3 -5 5  3 5 5  3 5 -5
white polygon near 0 0 12  -3 -5 -5  -3 5 -5  -3 5 5  -3 -5 5
void glass pane_glass 0 0 3 0.9 0.9 0.9
pane_glass polygon pane 0 0 12  1 -0.5 -0.5  1 0.5 -0.5  1 0.5 0.5  1 -0.5 0.5
"""


def _reflectance(tn, n=1.52):
    """Radiance's thin-pane reflection at normal incidence (r (1 + (1 - 2 r) d^2) /
    (1 - r^2 d^2), both polarisations alike)."""
    r = ((1 - n) / (1 + n)) ** 2
    return r * (1 + (1 - 2 * r) * tn**2) / (1 - r**2 * tn**2)


def test_both_branches_of_a_split_ray_reach_the_picture(tmp_path):
    path = tmp_path / "split.rad"
    path.write_text(SCENE)
    scene = daylum.load(path)
    omega = 2 * np.pi * (1 - np.cos(np.radians(HALF)))
    e1, e2 = LS * omega * np.sqrt(0.5), LS / 2 * omega * np.sqrt(0.5)
    T, R = glass_transmission(0.9)(1.0), _reflectance(0.9)
    expected = T * RHO / np.pi * e1 + R * RHO / np.pi * e2
    org = np.zeros((64, 3))
    dirs = np.tile([1.0, 0, 0], (64, 1))
    res = daylum.drivers.radiance(scene, org, dirs, samples=4, workers=1, direct_only=True,
                                cache="off")
    got = res.rgb[:, 1]
    # both walls' light is there in every ray (either alone is 96 % or 4 % of it); what is
    # left is the noise of sampling the suns' discs (about 0.1 % a ray)
    assert np.all(np.abs(got / expected - 1) < 0.01), (got, expected)
    assert abs(got.mean() / expected - 1) < 1e-3, (got.mean(), expected)
