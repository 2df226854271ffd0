"""mixfunc, mixdata, mixpict, mixtext: blend two modifiers by a coefficient.

The coefficient of the foreground (the background gets 1 - coef) is computed per lane, clipped
to 0..1. A mixture of patterns/textures blends their colour multipliers and perturbations (as
Radiance); a mixture of materials is resolved before shading by choosing the foreground with
probability coef on each lane (an unbiased estimate of Radiance's blend), so no material calls
another (``daylum.materials.resolve``). Foreground and background are the last definitions of
their names (``Modifier.refs``, loops reported by the scene loader).
"""

from __future__ import annotations

import numpy as np

from daylum.modifiers import apply_list, compile_list
from daylum.modifiers.base import (
    cal_program,
    data_program,
    fail,
    file_arg,
    rargs,
    to_local,
    transform,
)
from daylum.modifiers.data import guarded, load_grid
from daylum.modifiers.picture import picture_grids
from daylum.modifiers.text import TextLayout


class MixCoefficient:
    """The foreground coefficient (n,) of one mixture primitive, from the world ray env."""

    def __init__(self, mod):
        p = mod.prim
        self.mod = mod
        self.rargs = rargs(mod)
        t = p.type
        self.kind = t
        if t == "mixfunc":
            if len(p.sargs) < 4:
                raise fail(mod, "needs 4 or more string arguments")
            self.prog = cal_program(mod, file_arg(mod, 0))
            self.ev = self.prog.evaluator(p.sargs[2])
            self.xf = transform(mod, 4)
        elif t == "mixdata":
            if len(p.sargs) < 6:
                raise fail(mod, "needs 6 or more string arguments")
            self.grid = load_grid(mod, file_arg(mod, 0))
            nd = self.grid.ndim
            self.prog = data_program(mod, file_arg(mod, 1), 5, nd)
            self.func = self.prog.function(p.sargs[2])
            self.coords = [self.prog.evaluator(x) for x in p.sargs[5:5 + nd]]
            self.xf = transform(mod, 5 + nd)
        elif t == "mixpict":
            if len(p.sargs) < 7:
                raise fail(mod, "needs 7 or more string arguments")
            self.grids = picture_grids(mod, file_arg(mod, 0))
            self.prog = cal_program(mod, file_arg(mod, 1))
            self.func = self.prog.function(p.sargs[2])
            self.uv = [self.prog.evaluator(x) for x in p.sargs[5:7]]
            self.xf = transform(mod, 7)
        elif t == "mixtext":
            self.text = TextLayout(mod, first=2, nfix=9)
            self.xf = None
        else:
            raise fail(mod, "is not a mixture")

    def __call__(self, env: dict) -> np.ndarray:
        n = len(env["Dx"])
        if self.kind == "mixtext":
            return self.text.inside(env).astype(float)
        loc = to_local(env, self.xf)
        m = self.mod
        if self.kind == "mixfunc":
            c = guarded(m, self.ev, loc, self.rargs)
        elif self.kind == "mixdata":
            x = [guarded(m, ev, loc, self.rargs) for ev in self.coords]
            c = guarded(m, self.func, loc, self.rargs, self.grid(*x))
        else:
            u, v = (guarded(m, ev, loc, self.rargs) for ev in self.uv)
            rgb = [g(v, u) for g in self.grids]
            c = guarded(m, self.func, loc, self.rargs, *rgb)
        return np.clip(np.broadcast_to(c, (n,)), 0.0, 1.0)


class PatternMix:
    """A mixture of two pattern/texture chains (either may be void: no change)."""

    def __init__(self, mod, fore: list, back: list):
        self.coef = MixCoefficient(mod)
        self.fore = fore
        self.back = back
        self.perturbs = any(getattr(x, "perturbs", False) for x in fore + back)

    def apply(self, env: dict, acc: dict) -> None:
        n = len(env["Dx"])
        c = self.coef(env)[:, None]
        res = []
        for part in (self.fore, self.back):
            a = {"col": np.ones((n, 3)), "pert": np.zeros((n, 3))}
            apply_list(part, env, a)
            res.append(a)
        acc["col"] *= c * res[0]["col"] + (1 - c) * res[1]["col"]
        acc["pert"] += c * res[0]["pert"] + (1 - c) * res[1]["pert"]


def compile_pattern_mix(mod) -> PatternMix:
    """A mixture of patterns or textures: its foreground and background chains compiled."""
    refs = tuple(getattr(mod, "refs", ()) or ()) + (None, None)
    return PatternMix(mod, compile_list(refs[0]), compile_list(refs[1]))
