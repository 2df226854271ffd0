"""Patterns on glass colour its transmission, for every ray and for shadow rays, and not its
reflection: as rtrace does (a brightfunc of 0.2 in a stripe gives exactly 0.2 of the light
through that stripe, and the same reflection everywhere)."""

from __future__ import annotations

import numpy as np
import pytest

from tests.trace.tracehelp import daylum_lux, rtrace_lux, write_scene

PANE = """void brightfunc stripes 2 st stripe.cal 0 0
stripes glass g 0 0 3 .9 .9 .9
g polygon pane 0 0 12 -1 -1 1  1 -1 1  1 1 1  -1 1 1
"""
SUN = "void light s 0 0 3 1e4 1e4 1e4\ns source sun 0 0 4 0 0 1 2\n"


@pytest.mark.radiance
def test_sun_through_patterned_glass_matches_rtrace(tmp_path, radiance):
    """Shadow rays: sensors under the dim (x < 0) and the clear stripe, direct light only:
    the dim one gets 0.2 of the other (rtrace -ab 0 to 0.05 %); daylum ignored the pattern
    for shadow rays before."""
    (tmp_path / "stripe.cal").write_text("st = if(Px, 1, 0.2);\n")
    p = write_scene(tmp_path, SUN + PANE)
    pts = np.array([[-0.5, 0, 0, 0, 0, 1], [0.5, 0, 0, 0, 0, 1]])
    lux, _ = daylum_lux(p, pts, samples=64, direct_only=True)
    ref = rtrace_lux(radiance, p, pts, "-ab", "0")
    assert np.allclose(lux, ref, rtol=5e-4)
    assert lux[0] == pytest.approx(0.2 * lux[1], rel=1e-4)


@pytest.mark.radiance
@pytest.mark.parametrize("source,dim_factor", [
    ("void glow sk 0 0 4 10 10 10 0\nsk source skyd 0 0 4 0 0 1 180\n", 0.2),  # through
    ("void glow gg 0 0 4 10 10 10 0\ngg source gnd 0 0 4 0 0 -1 180\n", 1.0),  # reflected
])
def test_camera_rays_through_and_off_patterned_glass(tmp_path, radiance, source, dim_factor):
    """Camera rays looking up at the pane (sky above: transmission; ground below: reflection
    of it off the pane) agree with rtrace -ab 0 within 3 standard errors + 0.5 %, and the
    dim stripe passes 0.2 of the transmitted light but all of the reflected light."""
    import daylum.drivers
    import daylum.scene
    (tmp_path / "stripe.cal").write_text("st = if(Px, 1, 0.2);\n")
    p = write_scene(tmp_path, source + PANE)
    org = np.array([[-0.5, 0, 0], [0.5, 0, 0]])
    d = np.array([[0, 0.3, 1.0], [0, 0.3, 1.0]])
    d /= np.linalg.norm(d, axis=1)[:, None]
    (tmp_path / "s.oct").write_bytes(radiance("oconv", p.name, cwd=tmp_path, text=False))
    rays = "".join(" ".join(f"{v:.9g}" for v in np.r_[o, w]) + "\n" for o, w in zip(org, d))
    ref = np.loadtxt(radiance("rtrace", "-h", "-ov", "-ab", "0", "s.oct", input=rays,
                              cwd=tmp_path).splitlines(), ndmin=2)[:, 0]
    res = daylum.drivers.radiance(daylum.scene.load(p), org, d, samples=8192, workers=1,
                                direct_only=True)
    got, err = res.rgb[:, 0], res.rgb_stderr[:, 0]
    assert np.all(np.abs(got - ref) <= 3 * err + 0.005 * ref), (got, ref, err)
    assert ref[0] == pytest.approx(dim_factor * ref[1], rel=1e-4)
