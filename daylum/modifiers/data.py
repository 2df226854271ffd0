"""brightdata and colordata: patterns interpolated from N-dimensional data files.

``mod brightdata id  3+n+ func datafile funcfile x1 .. xn transform  0  m A1 ..``: the
coordinates x1..xn are expressions (in funcfile's context) of the ray variables; the datum
interpolated there is passed to ``func`` (a function of one argument, which may also use ray
variables and A1..), whose value multiplies the material or emitter colour. colordata does the
same per channel with rfunc/gfunc/bfunc and three data files; as in Radiance, a function of
three or more arguments gets the three interpolated data (red, green, blue: rayinit's
red(r, g, b)), one of fewer arguments its own channel's datum. ies2rad luminaires are
brightdata on ``flatcorr`` (daylum/lib/source.cal) over a (phi, theta) candela table.
"""

from __future__ import annotations

import numpy as np

from daylum.cal.data import load_data
from daylum.errors import CalError, DataError
from daylum.modifiers.base import arity, data_program, fail, file_arg, rargs, to_local, transform


def load_grid(mod, path):
    try:
        return load_data(path)
    except (DataError, OSError) as err:
        raise fail(mod, f"data file: {err}") from None


def guarded(mod, fn, *args):
    """Call an evaluator; a CalError (NaN, missing variable) names the modifier too."""

    try:
        return fn(*args)
    except CalError as err:
        raise fail(mod, f"evaluation failed: {err}") from None


class DataPattern:
    """brightdata (one channel) or colordata (three channels), compiled."""

    def __init__(self, mod):
        p = mod.prim
        ch = 1 if p.type == "brightdata" else 3
        self.mod = mod
        if len(p.sargs) < 2 * ch + 1:
            raise fail(mod, f"needs {2 * ch + 1} or more string arguments")
        self.grids = [load_grid(mod, file_arg(mod, k)) for k in range(ch)]
        ndim = self.grids[0].ndim
        if any(g.ndim != ndim for g in self.grids):
            raise fail(mod, "the data files have different numbers of dimensions")
        start = 2 * ch + 1
        self.prog = data_program(mod, file_arg(mod, ch), start, ndim)
        self.funcs = [self.prog.function(f) for f in p.sargs[:ch]]
        self.coords = [self.prog.evaluator(x) for x in p.sargs[start:start + ndim]]
        self.xf = transform(mod, start + ndim)
        self.rargs = rargs(mod)

    def values(self, env: dict) -> np.ndarray:
        """(n, 3) multiplier at the lanes of env (world ray variables)."""
        loc = to_local(env, self.xf)
        x = [guarded(self.mod, ev, loc, self.rargs) for ev in self.coords]
        vals = [g(*x) for g in self.grids]
        out = [guarded(self.mod, f, loc, self.rargs, *(vals if arity(f) >= 3 else [v]))
               for f, v in zip(self.funcs, vals)]
        if len(out) == 1:
            return np.repeat(out[0][:, None], 3, axis=1)
        return np.column_stack(out)

    def apply(self, env: dict, acc: dict) -> None:
        acc["col"] *= self.values(env)
