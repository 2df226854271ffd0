"""Polygon checks read the polygons in chunks: same warnings, same order, same bounds."""

import numpy as np
import pytest

from daylum.scene import checks, load_text
from daylum.scene.checks import scene_bounds

# degenerate polygons (every vertex the same point) of 4, 3, 4, 5 and 3 vertices
_SIZES = (4, 3, 4, 5, 3)


def _text() -> str:
    rows = ["void plastic m 0 0 5 .5 .5 .5 0 0"]
    for i, n in enumerate(_SIZES):
        rows.append(f"m polygon p{i} 0 0 {3 * n} " + " ".join([f"{i} {2 * i} -1"] * n))
    rows.append("m polygon ok 0 0 9 0 0 0 1 0 0 0 1 0")
    return "\n".join(rows) + "\n"


@pytest.mark.parametrize("chunk", [1, 2, 3, 1 << 15])
def test_warnings_by_vertex_count_of_first_appearance_then_surface(monkeypatch, chunk):
    monkeypatch.setattr(checks, "CHUNK", chunk)
    sc = load_text(_text(), "c.rad")
    got = [(w.line, str(w).split(": ", 1)[1]) for w in sc.warnings]
    # 4 vertices first (p0, p2), then 3 (p1, p4), then 5 (p3); line = surface number + 2
    assert got == [(k + 2, f"polygon 'p{k}' is degenerate (zero area): it will never be hit")
                   for k in (0, 2, 1, 4, 3)]
    lo, hi = scene_bounds(sc)
    assert np.array_equal(lo, [0, 0, -1]) and np.array_equal(hi, [4, 8, 0])


def _arrays(x):
    if isinstance(x, np.ndarray):
        yield x
    elif isinstance(x, dict):
        for v in x.values():
            yield from _arrays(v)
    elif isinstance(x, (tuple, list)):
        for v in x:
            yield from _arrays(v)


def test_vertex_arrays_are_not_kept_on_the_scene():
    sc = load_text(_text(), "c.rad")
    scene_bounds(sc)
    extra = {k: v for k, v in vars(sc).items() if k.startswith("_")}
    assert extra  # the bounds are kept
    assert [a.shape for a in _arrays(extra) if a.ndim > 1] == []
