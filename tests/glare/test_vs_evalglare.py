"""daylum glare against real evalglare on fisheyes of scenes/office, with and without sun.

Pictures: rpict and daylum renderings (100 x 100 pixels, -vta 180) of the office under its
CIE overcast sky, and under a clear 21 December noon sky at 52 N whose sun is seen through
the window, plus a view across the room with sun patches. evalglare (pyradiance's build)
and daylum evaluate the same pictures: DGP within 0.01, UGR within 0.5, every evalglare
source of more than a few pixels has a daylum source in the same direction (within two
pixels), and the other way round. The small remaining differences come from evalglare's
rounded DGP constants (0.092, 0.159 for 0.0918, 0.16) and from its evaluation of the
position index at the pixel the source centre falls in (daylum: at the centre itself).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from daylum.glare import evaluate, read_field

pytestmark = pytest.mark.radiance

ROOT = Path(__file__).resolve().parents[2]
OFFICE = ROOT / "scenes" / "office" / "office.rad"
SUN = "!gensky 12 21 12 +s -a 52 -o 0 -m 0"
FISH = ["-vta", "-vh", "180", "-vv", "180"]
VIEWS = {
    "window": [*FISH, "-vp", "2", "1.2", "1.2", "-vd", "0", "-1", "0"],
    "across": [*FISH, "-vp", "0.3", "2", "1.2", "-vd", "1", "0.3", "0"],
}
SIZE = 100


@pytest.fixture(scope="module")
def pictures(tmp_path_factory, radiance):
    d = tmp_path_factory.mktemp("office_glare")
    text = OFFICE.read_text()
    (d / "overcast.rad").write_text(text)
    (d / "sun.rad").write_text(text.replace("!gensky 3 21 12 -c -B 55.866", SUN))
    out = {}
    for sky in ("overcast", "sun"):
        (d / f"{sky}.oct").write_bytes(radiance("oconv", f"{sky}.rad", cwd=d, text=False))
        for name, view in VIEWS.items():
            if sky == "overcast" and name == "across":
                continue
            pic = d / f"rpict_{sky}_{name}.hdr"
            pic.write_bytes(radiance("rpict", *view, "-x", str(SIZE), "-y", str(SIZE), "-ab", "1",
                                     "-aa", "0.2", "-ad", "256", "-ps", "1", f"{sky}.oct",
                                     cwd=d, text=False))
            out[("rpict", sky, name)] = pic
    import daylum
    from daylum.drivers.image import render
    from daylum.picture import write_picture
    from daylum.trace.view import view_from_args

    for sky in ("overcast", "sun"):
        scene = daylum.load(d / f"{sky}.rad")
        view = view_from_args(_pairs(VIEWS["window"]))
        img = render(scene, view, SIZE, SIZE, samples=4, aa=1, workers=1, seed=3, cache="off",
                     bounces=1)
        pic = d / f"daylum_{sky}_window.hdr"
        write_picture(pic, img.rgb, view=" ".join(VIEWS["window"]))
        out[("daylum", sky, "window")] = pic
    return out


def _pairs(opts):
    pairs, i = [], 0
    while i < len(opts):
        j = i + 1
        while j < len(opts) and not opts[j].startswith("-v"):
            j += 1
        pairs.append((opts[i], opts[i + 1 : j]))
        i = j
    return pairs


def evalglare(radiance, pic: Path):
    """(numbers of the summary line by name, sources as (n, omega, L, direction))."""
    text = radiance("evalglare", "-d", "-C", "l+", pic.name, cwd=pic.parent)
    lines = [ln for ln in text.splitlines() if ln.strip()]
    n = int(lines[0].split()[0])
    sources = []
    for ln in lines[1 : 1 + n]:
        v = [float(t) for t in ln.split()]
        sources.append((int(v[1]), v[5], v[4], np.array(v[13:16])))
    names, values = lines[1 + n].split(":")
    summary = dict(zip(names.split(","), (float(t) for t in values.split())))
    return summary, sources


CASES = [
    ("rpict", "overcast", "window"),
    ("rpict", "sun", "window"),
    ("rpict", "sun", "across"),
    ("daylum", "overcast", "window"),
    ("daylum", "sun", "window"),
]


@pytest.mark.parametrize("case", CASES, ids=["-".join(c) for c in CASES])
def test_indices_and_sources_match_evalglare(pictures, radiance, case):
    pic = pictures[case]
    ref, ref_sources = evalglare(radiance, pic)
    field = read_field(pic)
    res = evaluate(field)
    assert res.ev == pytest.approx(ref["E_v"], rel=1e-3)
    assert res.ev_direct == pytest.approx(ref["E_v_dir"], rel=0.01, abs=1.0)
    assert res.dgp == pytest.approx(ref["dgp"], abs=0.01)
    assert res.ugr == pytest.approx(ref["ugr"], abs=0.5)
    assert res.dgi == pytest.approx(ref["dgi"], abs=0.5)
    assert res.cgi == pytest.approx(ref["cgi"], abs=0.5)
    assert res.vcp == pytest.approx(ref["vcp"], abs=3.0)
    pixel = math.radians(180.0 / SIZE)
    ours = [np.array(s.source.direction) for s in res.sources]
    theirs = [s[3] for s in ref_sources]
    assert len(ours) == len(theirs)
    for mine, other in ((ours, theirs), (theirs, ours)):
        for d in mine:
            angles = [math.acos(min(1.0, float(d @ o))) for o in other]
            assert min(angles) < 2.5 * pixel
