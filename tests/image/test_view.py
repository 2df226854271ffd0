"""Views and primary rays against real Radiance's vwrays (same view, same resolution)."""

from __future__ import annotations

import numpy as np
import pytest

from daylum.drivers.rays import primary_rays
from daylum.errors import UsageError
from daylum.trace.view import (
    View,
    parse_view_line,
    read_view_file,
    resolution,
    view_from_args,
)

BASE = ["-vp", "1", "-2", "1.5", "-vd", "0.3", "1", "-0.2", "-vu", "0", "0", "1"]
VIEWS = [
    ["-vtv", "-vh", "60", "-vv", "40"],
    ["-vtv", "-vh", "50", "-vv", "50", "-vs", "0.3", "-vl", "-0.2", "-vo", "0.5"],
    ["-vtv", "-vh", "70", "-vv", "45", "-vo", "0.5", "-va", "12"],
    ["-vtl", "-vh", "4", "-vv", "3", "-vo", "1", "-vs", "0.1"],
    ["-vta", "-vh", "180", "-vv", "180"],
    ["-vta", "-vh", "300", "-vv", "200", "-vl", "0.1"],
    ["-vth", "-vh", "180", "-vv", "180"],
    ["-vth", "-vh", "150", "-vv", "120", "-vo", "0.2"],
    ["-vtc", "-vh", "360", "-vv", "90"],
    ["-vtc", "-vh", "200", "-vv", "60", "-vs", "0.2", "-va", "5"],
    ["-vts", "-vh", "200", "-vv", "200"],
    ["-vts", "-vh", "120", "-vv", "90", "-vl", "0.25"],
]


def _vwrays(radiance, opts, x, y, pa):
    size = radiance("vwrays", "-d", "-x", str(x), "-y", str(y), "-pa", str(pa), *opts).split()
    w, h = int(size[1]), int(size[3])
    out = radiance("vwrays", "-fa", "-x", str(x), "-y", str(y), "-pa", str(pa), *opts)
    rays = np.array(out.split(), dtype=float).reshape(-1, 6)
    assert rays.shape[0] == w * h
    return w, h, rays


@pytest.mark.radiance
@pytest.mark.parametrize("opts", VIEWS, ids=[" ".join(v) for v in VIEWS])
def test_directions_match_vwrays(radiance, opts):
    """Same pixel positions and projection as Radiance's viewray: directions within 1e-5,
    origins within 1e-5, invalid pixels (zero direction in vwrays) marked invalid, and the
    aft-plane distance equal to vwrays' direction length when -va is set."""
    opts = BASE + opts
    view = view_from_args(_pairs(opts))
    for x, y, pa in ((23, 17, 1.0), (16, 16, 0.0)):
        w, h, ref = _vwrays(radiance, opts, x, y, pa)
        assert resolution(view, x, y, pa)[:2] == (w, h)
        rays = primary_rays(view, w, h)
        ref_len = np.linalg.norm(ref[:, 3:], axis=1)
        ref_valid = ref_len > 0
        assert np.array_equal(rays.valid, ref_valid)
        ok = ref_valid
        assert np.allclose(rays.dirs[ok], ref[ok, 3:] / ref_len[ok, None], atol=1e-5)
        assert np.allclose(rays.org[ok], ref[ok, :3], atol=1e-5)
        if "-va" in opts:
            assert np.allclose(rays.tmax[ok], ref_len[ok], rtol=1e-5)
        else:
            assert np.all(np.isinf(rays.tmax))


def _pairs(opts):
    """Group a Radiance-style option list into (option, values) pairs."""
    out, i = [], 0
    while i < len(opts):
        j = i + 1
        while j < len(opts) and not opts[j].startswith("-v"):
            j += 1
        out.append((opts[i], opts[i + 1 : j]))
        i = j
    return out


@pytest.mark.radiance
@pytest.mark.parametrize(
    "opts,x,y,pa",
    [
        (["-vtv", "-vh", "60", "-vv", "40"], 512, 512, 1.0),
        (["-vtv", "-vh", "40", "-vv", "60"], 512, 512, 1.0),
        (["-vtv", "-vh", "60", "-vv", "40"], 512, 512, 1.5),
        (["-vtc", "-vh", "360", "-vv", "90"], 1000, 1000, 1.0),
        (["-vta", "-vh", "180", "-vv", "180"], 300, 200, 1.0),
        (["-vtl", "-vh", "3", "-vv", "7"], 400, 400, 0.8),
    ],
)
def test_resolution_as_rpict(radiance, opts, x, y, pa):
    """-x/-y are maxima; -pa reduces one of them (the same rule in rpict and vwrays)."""
    size = radiance("vwrays", "-d", "-x", str(x), "-y", str(y), "-pa", str(pa), *opts).split()
    view = view_from_args(_pairs(opts))
    assert resolution(view, x, y, pa)[:2] == (int(size[1]), int(size[3]))


def test_view_file_and_lines(tmp_path):
    """-vf reads rvu-style lines and picture headers; later options override."""
    f = tmp_path / "a.vf"
    f.write_text("rview -vtv -vp 1 2 3 -vd 0 1 0 -vu 0 0 1 -vh 60 -vv 45 -vo 0 -va 0\n")
    v = read_view_file(f)
    assert v.vp == (1, 2, 3) and v.vh == 60
    pic = tmp_path / "p.hdr"
    pic.write_bytes(b"#?RADIANCE\nrpict -vth -vp 0 0 9 -x 10\nVIEW= -vh 170\n\n-Y 1 +X 1\n\0\0\0\0")
    v = read_view_file(pic)
    assert (v.type, v.vp, v.vh) == ("h", (0, 0, 9), 170)
    v = view_from_args([("-vf", [str(f)]), ("-vh", ["30"]), ("-vtl", [])])
    assert (v.type, v.vp, v.vh) == ("l", (1, 2, 3), 30)
    assert parse_view_line("VIEW= -vta -vd 1 0 0 -vh 180").vd == (1, 0, 0)
    assert View(type="h", vp=(0, 0, 1)).options() == "-vth -vp 0 0 1"


def test_bad_views(tmp_path):
    with pytest.raises(UsageError, match="horizontal view size"):
        view_from_args([("-vtv", []), ("-vh", ["180"])])
    with pytest.raises(UsageError, match="parallel"):
        view_from_args([("-vd", ["0", "0", "1"])])
    with pytest.raises(UsageError, match="unknown view type"):
        view_from_args([("-vtq", [])])
    with pytest.raises(UsageError, match="clipping"):
        view_from_args([("-vo", ["2"]), ("-va", ["1"])])
    with pytest.raises(UsageError, match="numbers"):
        view_from_args([("-vp", ["1", "x", "3"])])
    (tmp_path / "empty.vf").write_text("nothing here\n")
    with pytest.raises(UsageError, match="no view found"):
        read_view_file(tmp_path / "empty.vf")
