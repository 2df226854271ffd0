"""BSDF with Klems matrices against rtrace -ab 0 on the same XML file.

A Klems BSDF surface lit by the sun is seen from either side: the radiance is
L = f(patch(light), patch(view)) * E_sun * |cos(light)| with E_sun = 1000 * omega_sun. The
sun sits at a patch centre so its 0.5 degree disc lies inside one patch (rtrace evaluates the
BSDF at the disc centre only, daylum over the disc; a disc across a patch boundary mixes two
patches). With random matrices (every entry different) any wrong block, transposition or
azimuth convention is off by a large factor; the right one agrees to sampling noise.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.materials.klems_xml import N, patch_centres, write_klems
from tests.modifiers.helpers import daylum_radiance, rtrace, write

BSDF_FUNC = ("bf(ix,iy,iz,ox,oy,oz) = if(iz*oz, 0.05/PI + 0.15*exp(-0.8*((ix+ox)^2"
             "+(iy+oy-0.3)^2+(iy-oy)^2)), 0.03/PI + 0.2*exp(-0.8*((ix+ox-0.2)^2+(iy+oy)^2)));")
BLOCKS = ("Transmission Front", "Transmission Back", "Reflection Front", "Reflection Back")
UP = np.array([0.0, 1.0, 0.0])


def _frame(normal):
    z = np.asarray(normal, float)
    x = np.cross(UP, z)
    x /= np.linalg.norm(x)
    return x, np.cross(z, x), z


def _sun(normal, patch, side):
    """Sun block at the centre of Klems patch ``patch``, in front (+1) or behind (-1)."""
    x, y, z = _frame(normal)
    c = patch_centres()[patch]
    d = c[0] * x + c[1] * y + side * c[2] * z
    return (f"void light solar 0 0 3 1000 1000 1000\n"
            f"solar source sun 0 0 4 {d[0]:.12g} {d[1]:.12g} {d[2]:.12g} 0.5\n"), abs(c[2])


def _rays(normal, seed=1, n=16):
    rng = np.random.default_rng(seed)
    x, y, z = _frame(normal)
    rays = []
    for k in range(n):
        t = np.radians(rng.uniform(3, 80))
        ph = rng.uniform(0, 2 * np.pi)
        s = 1 if k < n // 2 else -1            # viewer in front or behind
        v = np.sin(t) * np.cos(ph) * x + np.sin(t) * np.sin(ph) * y + s * np.cos(t) * z
        P = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), 0])
        rays.append([*(P + 3 * v), *(-v)])
    return np.array(rays)


POLY = {+1: "m polygon p 0 0 12 -3 -3 0  3 -3 0  3 3 0  -3 3 0\n",
        -1: "m polygon p 0 0 12 -3 -3 0  -3 3 0  3 3 0  3 -3 0\n"}


@pytest.fixture(scope="module")
def random_klems(tmp_path_factory):
    folder = tmp_path_factory.mktemp("klems_random")
    rng = np.random.default_rng(7)
    write_klems(folder / "k.xml", {b: rng.uniform(0.02, 0.3, (N, N)) for b in BLOCKS})
    return folder


@pytest.mark.parametrize("facing, side, patch", [(+1, +1, 37), (+1, -1, 12), (-1, +1, 70),
                                                 (-1, -1, 101)])
def test_random_klems_matrix_vs_rtrace(random_klems, radiance, facing, side, patch):
    """Every block, both sides, light in front or behind: daylum = rtrace within 0.5 %."""
    sun, _ = _sun((0, 0, facing), patch, side)
    write(random_klems, {"s.rad": sun + "void BSDF m 6 0 k.xml 0 1 0 .\n0\n0\n" + POLY[facing]})
    rays = _rays((0, 0, facing), seed=patch)
    ref = rtrace(radiance, random_klems, "s.rad", rays, "-ss", "0", "-st", "1")[:, 1]
    got, err = daylum_radiance(random_klems, "s.rad", rays, samples=4)
    assert np.all(ref > 0)
    assert np.all(np.abs(got[:, 1] / ref - 1) < 0.005), got[:, 1] / ref


@pytest.fixture(scope="module")
def klems_file(tmp_path_factory, radiance):
    import os

    from tests.support.radiance_ref import radiance_dirs

    folder = tmp_path_factory.mktemp("klems")
    bindir = radiance_dirs()[0]
    old = os.environ.get("PATH", "")
    os.environ["PATH"] = f"{bindir}{os.pathsep}{old}"     # bsdf2klems runs wrapBSDF
    try:
        xml = radiance("bsdf2klems", "-n", "4", "+forward", "+backward", "-e", BSDF_FUNC,
                       "bf", cwd=folder)
    finally:
        os.environ["PATH"] = old
    assert "LBNL/Klems" in xml and "Transmission Front" in xml
    (folder / "k.xml").write_text(xml)
    return folder


@pytest.mark.parametrize("facing", [+1, -1])
def test_bsdf2klems_file_vs_rtrace(klems_file, radiance, facing):
    """A file made by Radiance's own bsdf2klems (smooth BSDF): within 0.5 % of rtrace."""
    sun, _ = _sun((0, 0, facing), 45, +1)
    write(klems_file, {"s.rad": sun + "void BSDF m 6 0 k.xml 0 1 0 .\n0\n0\n" + POLY[facing]})
    rays = _rays((0, 0, facing), n=8)
    ref = rtrace(radiance, klems_file, "s.rad", rays, "-ss", "0", "-st", "1")[:, 1]
    got = daylum_radiance(klems_file, "s.rad", rays, samples=4)[0][:, 1]
    assert np.all(ref > 0)
    assert np.all(np.abs(got / ref - 1) < 0.005), got / ref


@pytest.mark.parametrize("side", [+1, -1])
def test_single_transmission_block_by_reciprocity(tmp_path, radiance, side):
    """A file with "Transmission Front" only: light from behind uses it with light and view
    swapped (reciprocity), as rtrace does; within 0.5 %."""
    rng = np.random.default_rng(3)
    write_klems(tmp_path / "k.xml", {"Transmission Front": rng.uniform(0.02, 0.3, (N, N))})
    sun, _ = _sun((0, 0, 1), 37, side)
    write(tmp_path, {"s.rad": sun + "void BSDF m 6 0 k.xml 0 1 0 .\n0\n0\n" + POLY[+1]})
    rays = _rays((0, 0, 1), seed=4)
    rays = rays[(rays[:, 5] > 0) == (side > 0)]          # viewers on the far side
    ref = rtrace(radiance, tmp_path, "s.rad", rays, "-ss", "0", "-st", "1")[:, 1]
    got = daylum_radiance(tmp_path, "s.rad", rays, samples=4)[0][:, 1]
    assert len(ref) >= 6 and np.all(ref > 0)
    assert np.all(np.abs(got / ref - 1) < 0.005), got / ref


@pytest.mark.parametrize("basis", ["-h", "-q"])
def test_half_and_quarter_bases_vs_rtrace(tmp_path, radiance, basis):
    """bsdf2klems files on the Klems Half and Quarter bases (the basis is read from the
    file): within 0.5 % of rtrace; the sun at theta 26, phi 0 is inside a patch of all three
    bases."""
    import os

    from tests.support.radiance_ref import radiance_dirs

    old = os.environ.get("PATH", "")
    os.environ["PATH"] = f"{radiance_dirs()[0]}{os.pathsep}{old}"
    try:
        xml = radiance("bsdf2klems", basis, "-n", "4", "+forward", "+backward", "-e",
                       BSDF_FUNC, "bf", cwd=tmp_path)
    finally:
        os.environ["PATH"] = old
    assert ("Klems Half" if basis == "-h" else "Klems Quarter") in xml
    (tmp_path / "k.xml").write_text(xml)
    t = np.radians(26.0)
    sun = (f"void light solar 0 0 3 1000 1000 1000\n"
           f"solar source sun 0 0 4 {np.sin(t):.12g} 0 {np.cos(t):.12g} 0.5\n")
    write(tmp_path, {"s.rad": sun + "void BSDF m 6 0 k.xml 0 1 0 .\n0\n0\n" + POLY[+1]})
    rays = _rays((0, 0, 1), seed=9, n=10)
    ref = rtrace(radiance, tmp_path, "s.rad", rays, "-ss", "0", "-st", "1")[:, 1]
    got = daylum_radiance(tmp_path, "s.rad", rays, samples=4)[0][:, 1]
    assert np.all(ref > 0)
    assert np.all(np.abs(got / ref - 1) < 0.005), got / ref


@pytest.mark.parametrize("side", [+1, -1])
def test_pattern_colours_transmission_and_lambertian_reflection(random_klems, radiance, side):
    """A colorfunc (0.9 0.5 0.2) on a Klems BSDF: rtrace multiplies the transmission by it
    and, of the reflection, only the Lambertian level (the block's least value); per
    channel within 0.5 %."""
    sun, _ = _sun((0, 0, 1), 37, side)
    write(random_klems, {"p.rad": sun + "void colorfunc pat 4 0.9 0.5 0.2 . 0 0\n"
                         "pat BSDF m 6 0 k.xml 0 1 0 .\n0\n0\n" + POLY[+1]})
    rays = _rays((0, 0, 1), seed=11, n=8)
    ref = rtrace(radiance, random_klems, "p.rad", rays, "-ss", "0", "-st", "1")
    got = daylum_radiance(random_klems, "p.rad", rays, samples=4)[0]
    assert np.all(ref > 0)
    assert np.all(np.abs(got / ref - 1) < 0.005), got / ref
    tr = (rays[:, 5] > 0) == (side > 0)                 # transmission rays
    assert np.allclose(ref[tr] / ref[tr, 1:2], [1.8, 1.0, 0.4], rtol=1e-3)
