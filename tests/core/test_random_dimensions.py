"""Every random decision has its own numbers: the table of dimensions (daylum.core.rng.Dim).

With integer dimension offsets per light (8 + 4 i for local source i, 200 for the sun, 300
for the sky), a scene with 49 or more luminaires made source 48 read the sun's numbers and
source 73 the sky's, so their estimates were correlated. Here a scene with 80 luminaires, a
sun and a sky is traced at a vertex with every source sampled, and the numbers drawn by every
pair of decisions are checked to be uncorrelated.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from daylum.core import rng
from daylum.core.rng import Dim, code

NLAMPS = 80


def _scene(tmp_path):
    lamps = "\n".join(
        f"lamp sphere bulb{i} 0 0 4 {i % 10 - 4.5:.1f} {i // 10 - 3.5:.1f} 2.5 0.05"
        for i in range(NLAMPS))
    text = f"""
void light lamp 0 0 3 50 50 50
{lamps}
void light solar 0 0 3 1e5 1e5 1e5
solar source sun 0 0 4 0.3 0.2 0.9 0.5
void brightfunc skyfunc 2 skybright skybright.cal 0 0
skyfunc glow skyglow 0 0 4 1 1 1 0
skyglow source sky 0 0 4 0 0 1 180
void plastic grey 0 0 5 .5 .5 .5 0 0
grey polygon floor 0 0 12 -6 -6 0 6 -6 0 6 6 0 -6 6 0
"""
    # a bright circumsolar region: the sky map is sampled (not the smooth-sky BSDF rule)
    (tmp_path / "skybright.cal").write_text(
        "skybright = 1 + 500 * exp(40 * (Dx * .31 + Dy * .21 + Dz * .93 - 1));\n")
    p = tmp_path / "lamps.rad"
    p.write_text(text)
    return p


def test_codes_are_distinct_over_the_table():
    codes = {code(d, i, c) for d in Dim for i in (0, 1, 47, 48, 72, 73, 2**32 - 1)
             for c in (0, 1, 2, 255)}
    assert len(codes) == len(Dim) * 7 * 4
    with pytest.raises(ValueError):
        code(Dim.SUN, 2**32)
    with pytest.raises(ValueError):
        code(Dim.SUN, 0, 256)


def test_eighty_luminaires_sun_and_sky_draw_independent_numbers(tmp_path, monkeypatch):
    import daylum
    from daylum.trace.integrator import Context
    from daylum.trace.nee import nee

    scene = daylum.load(_scene(tmp_path))
    ctx = Context(scene)
    assert ctx.lights.nlocal == NLAMPS and len(ctx.lights.suns) == 1
    m = 4000
    P = np.column_stack([np.linspace(-4, 4, m), np.zeros(m), np.full(m, 0.01)])
    N = np.tile([0.0, 0.0, 1.0], (m, 1))
    keys = rng.segment_keys(rng.lane_keys(7, np.arange(m), np.zeros(m, int), np.zeros(m, int)), 0)

    def evalf(wi, sel):
        c = np.maximum(np.einsum("ij,ij->i", wi, N[sel]), 0.0)
        return np.repeat(c[:, None], 3, axis=1) / np.pi, c / np.pi

    draws: list = []
    monkeypatch.setattr(rng, "TAP", draws)
    nee(ctx, P, N, ctx.geom.eps_at(P), keys, evalf, full=True)
    monkeypatch.setattr(rng, "TAP", None)
    streams = {}
    for dim, index, comp, x in draws:
        if len(x) == m:  # decisions drawn for every lane of the vertex
            streams.setdefault((dim, index, comp), x)
    names = {k[0] for k in streams}
    assert {Dim.LOCAL_SOURCE, Dim.SUN, Dim.SKY} <= names
    assert sum(1 for k in streams if k[0] == Dim.LOCAL_SOURCE) == 3 * NLAMPS
    X = np.array(list(streams.values()))
    X = (X - X.mean(axis=1, keepdims=True)) / X.std(axis=1, keepdims=True)
    corr = X @ X.T / m
    np.fill_diagonal(corr, 0.0)
    # independent streams: |r| ~ N(0, 1/sqrt(m)) = 0.016; identical streams give 1
    worst = np.unravel_index(np.argmax(np.abs(corr)), corr.shape)
    keys_ = list(streams)
    assert abs(corr[worst]) < 0.1, (keys_[worst[0]], keys_[worst[1]], corr[worst])
    # and no two decisions share their numbers outright
    for a, b in itertools.combinations(range(len(keys_)), 2):
        if corr[a, b] > 0.99:
            pytest.fail(f"{keys_[a]} and {keys_[b]} draw the same numbers")
