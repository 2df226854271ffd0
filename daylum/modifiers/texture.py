"""texfunc and texdata: textures that perturb the surface normal.

``mod texfunc id  4+ xpert ypert zpert funcfile transform  0  n A1 ..``: the perturbation
vector is evaluated in the texture's coordinates and taken to world coordinates as Radiance
does (M v / S); it is added to the accumulated perturbation. The material then shades with the
normal ``normalize(N + pert)`` turned to the ray's side (``perturbed_normal``).
``mod texdata id  8+ xfunc yfunc zfunc xdfname ydfname zdfname vfname x1 .. transform``: the
three data files are interpolated at the same coordinates; each of xfunc, yfunc, zfunc takes
the three values (x datum, y datum, z datum).
"""

from __future__ import annotations

import numpy as np

from daylum.modifiers.base import (
    cal_program,
    data_program,
    fail,
    file_arg,
    rargs,
    to_local,
    transform,
    vector_to_world,
)
from daylum.modifiers.data import guarded, load_grid


class FuncTexture:
    """texfunc, compiled."""

    perturbs = True

    def __init__(self, mod):
        p = mod.prim
        self.mod = mod
        if len(p.sargs) < 4:
            raise fail(mod, "needs 4 or more string arguments")
        self.prog = cal_program(mod, file_arg(mod, 0))
        self.evals = [self.prog.evaluator(e) for e in p.sargs[:3]]
        self.xf = transform(mod, 4)
        self.rargs = rargs(mod)

    def apply(self, env: dict, acc: dict) -> None:
        loc = to_local(env, self.xf)
        n = len(env["Dx"])
        v = np.column_stack([np.broadcast_to(guarded(self.mod, ev, loc, self.rargs), (n,))
                             for ev in self.evals])
        acc["pert"] += vector_to_world(v, self.xf)


class DataTexture:
    """texdata, compiled."""

    perturbs = True

    def __init__(self, mod):
        p = mod.prim
        self.mod = mod
        if len(p.sargs) < 8:
            raise fail(mod, "needs 8 or more string arguments")
        self.grids = [load_grid(mod, file_arg(mod, k)) for k in range(3)]
        ndim = self.grids[0].ndim
        self.prog = data_program(mod, file_arg(mod, 3), 7, ndim, files=3)
        self.funcs = [self.prog.function(f) for f in p.sargs[:3]]
        self.coords = [self.prog.evaluator(x) for x in p.sargs[7:7 + ndim]]
        self.xf = transform(mod, 7 + ndim)
        self.rargs = rargs(mod)

    def apply(self, env: dict, acc: dict) -> None:
        loc = to_local(env, self.xf)
        x = [guarded(self.mod, ev, loc, self.rargs) for ev in self.coords]
        vals = [g(*x) for g in self.grids]         # each function takes all three data
        v = np.column_stack([guarded(self.mod, f, loc, self.rargs, *vals) for f in self.funcs])
        acc["pert"] += vector_to_world(v, self.xf)


def perturbed_normal(n: np.ndarray, pert: np.ndarray, D: np.ndarray) -> np.ndarray:
    """Shading normal (k, 3): normalize(n + pert), reflected about the ray if it ends up
    facing away from it (n is already turned towards the incoming ray D)."""
    pn = n + pert
    pn /= np.maximum(np.linalg.norm(pn, axis=1, keepdims=True), 1e-300)
    c = -np.einsum("ij,ij->i", pn, D)
    bad = c <= 0
    if np.any(bad):
        pn[bad] += 2.0 * c[bad, None] * D[bad]
        pn[bad] /= np.maximum(np.linalg.norm(pn[bad], axis=1, keepdims=True), 1e-300)
    return pn
