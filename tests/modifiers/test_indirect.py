"""Patterns, textures and mixtures on interreflected light (one bounce) against rtrace -ab 1.

Sensors face down 1 m above a floor lit by a sun; their irradiance is the floor's reflected
radiance integrated over the lower hemisphere, so every colour multiplier and every mixture
choice on the bounced rays shows. rtrace runs without ambient caching (-aa 0) and with many
ambient divisions; both estimates carry their noise (k standard errors + 3 %)."""

from __future__ import annotations

import numpy as np

from tests.modifiers.helpers import SUN, rtrace, write


def test_patterned_and_mixed_floor_lights_sensors_by_interreflection(tmp_path, radiance):
    import daylum.drivers
    import daylum.scene
    scene = SUN + """
void colorfunc tint 4 .5+.4*sin(Px) .7 .5+.4*cos(Py) .
0 0
tint plastic warm 0 0 5 .8 .6 .3 0 0
void texfunc wave 4 .3*sin(3*Px) 0 0 .
0 0
wave plastic cool 0 0 5 .2 .4 .8 0 0
void mixfunc mix 4 warm cool if(Px-2,1,0) .
0 0
mix polygon fl 0 0 12 -20 -20 0  20 -20 0  20 20 0  -20 20 0
"""
    write(tmp_path, {"s.rad": scene})
    xs = np.array([0.5, 1.5, 2.5, 3.5])
    sensors = np.column_stack([xs, np.zeros(4), np.ones(4), np.zeros((4, 2)), -np.ones(4)])
    ref = rtrace(radiance, tmp_path, "s.rad", sensors, "-ab", "1", "-aa", "0", "-ad", "4096",
                 "-lr", "2", irradiance=True)
    sc = daylum.scene.load(tmp_path / "s.rad")
    res = daylum.drivers.irradiance(sc, sensors, samples=512, bounces=1, seed=4, workers=1)
    tol = 4 * res.rgb_stderr + 0.03 * ref
    assert np.all(np.abs(res.rgb - ref) <= tol), (res.rgb, ref, res.rgb_stderr)
    assert np.ptp(ref[:, 2]) > 0.1 * ref[:, 2].mean()    # the mixture split shows
