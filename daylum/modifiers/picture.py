"""colorpict (and the picture half of mixpict): patterns looked up in Radiance pictures.

``mod colorpict id  7+ rfunc gfunc bfunc pictfile funcfile u v transform  0  m A1 ..``: the
picture is a 2-D table over (v, u), the shorter side spanning 0..1 from the lower left corner
and the longer side 0..(aspect) (pixel aspect included); the first and last pixels of a row or
column sit at the two ends of its range and values between are interpolated bilinearly (as
rtrace does). rfunc, gfunc and bfunc take the three interpolated channels (r, g, b).
"""

from __future__ import annotations

import numpy as np

from daylum.cal.data import DataGrid
from daylum.errors import DataError
from daylum.modifiers.base import arity, cal_program, fail, file_arg, rargs, to_local, transform
from daylum.modifiers.data import guarded
from daylum.picture import read_picture

_GRIDS: dict[str, list] = {}


def picture_grids(mod, path) -> list:
    """Three DataGrids (r, g, b) over (v, u) for the picture at ``path`` (cached)."""

    key = str(path)
    if key in _GRIDS:
        return _GRIDS[key]
    try:
        pic = read_picture(path)
    except (DataError, OSError) as err:
        raise fail(mod, f"picture: {err}") from None
    rgb = np.asarray(pic.rgb, np.float64)[::-1]        # row 0 = bottom (v = 0)
    h, w = rgb.shape[:2]
    pa = pic.pixel_aspect or 1.0
    if pa * h < w:
        vs, us = 1.0, w / (pa * h)
    else:
        vs, us = h * pa / w, 1.0
    # one row or column: constant across it (interpolation needs two samples per axis)
    rgb = np.repeat(rgb, 2 if h == 1 else 1, axis=0)
    rgb = np.repeat(rgb, 2 if w == 1 else 1, axis=1)
    av = np.linspace(0.0, vs, max(h, 2))
    au = np.linspace(0.0, us, max(w, 2))
    grids = [DataGrid(axes=(av, au), even=(True, True), values=rgb[:, :, c].copy(),
                      file=key) for c in range(3)]
    _GRIDS[key] = grids
    return grids


class PictPattern:
    """colorpict, compiled: (n, 3) colour from the picture at (u, v)."""

    def __init__(self, mod, first: int = 0):
        p = mod.prim
        self.mod = mod
        if len(p.sargs) < first + 7:
            raise fail(mod, f"needs {first + 7} or more string arguments")
        k0 = 0
        self.grids = picture_grids(mod, file_arg(mod, k0))
        self.prog = cal_program(mod, file_arg(mod, k0 + 1))
        self.funcs = [self.prog.function(f) for f in p.sargs[first:first + 3]]
        self.uv = [self.prog.evaluator(x) for x in p.sargs[first + 5:first + 7]]
        self.xf = transform(mod, first + 7)
        self.rargs = rargs(mod)

    def channels(self, loc: dict) -> list:
        u, v = (guarded(self.mod, ev, loc, self.rargs) for ev in self.uv)
        return [g(v, u) for g in self.grids]

    def values(self, env: dict) -> np.ndarray:
        loc = to_local(env, self.xf)
        rgb = self.channels(loc)
        # as Radiance: a function of fewer than three arguments gets its own channel
        return np.column_stack([guarded(self.mod, f, loc, self.rargs,
                                        *(rgb if arity(f) >= 3 else [c]))
                                for f, c in zip(self.funcs, rgb)])

    def apply(self, env: dict, acc: dict) -> None:
        acc["col"] *= self.values(env)
