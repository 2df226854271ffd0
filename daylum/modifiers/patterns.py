"""Patterns that modify the colour of the material (or emitter) they modify.

A pattern chain (the modifiers of a material, outward) is compiled once; evaluating it on n
hit lanes gives an (n, 3) colour multiplier. brightfunc and colorfunc are evaluated with
``daylum.cal`` on the ray variables in the pattern's own coordinates (its xform arguments);
every other pattern, texture and mixture type is compiled by the implementation its registry
entry names (``daylum.modifiers.compile_modifier``).
"""

from __future__ import annotations

import numpy as np

from daylum.cal import load as cal_load
from daylum.errors import SceneError
from daylum.modifiers import compile_modifier
from daylum.modifiers.base import ray_env, to_local
from daylum.rad.transform import Transform


class FuncPattern:
    """One brightfunc or colorfunc primitive, compiled."""

    def __init__(self, mod):
        p = mod.prim
        nexpr = 1 if p.type == "brightfunc" else 3
        if len(p.sargs) < nexpr + 1:
            raise SceneError(f"{p.type} '{p.id}' needs {nexpr + 1} or more string arguments",
                             p.file, p.line)
        files = getattr(mod, "files", ()) or ()
        fname = files[0] if files and files[0] is not None else p.sargs[nexpr]
        self.prog = cal_load(str(fname))
        self.evals = [self.prog.evaluator(e) for e in p.sargs[:nexpr]]
        targs = p.sargs[nexpr + 1:]
        self.xf = Transform.parse(list(targs)) if targs else None
        self.rargs = tuple(float(x) for x in p.rargs)

    def __call__(self, env: dict) -> np.ndarray:
        n = len(env["Dx"])
        if self.xf is not None:
            env = to_local(env, self.xf)
        vals = [np.broadcast_to(np.asarray(ev(env, self.rargs), float), (n,)) for ev in self.evals]
        if len(vals) == 1:
            return np.repeat(vals[0][:, None], 3, axis=1)
        return np.column_stack(vals)

    def apply(self, env: dict, acc: dict) -> None:
        acc["col"] *= self(env)


class PatternChain:
    """The patterns modifying one material, applied as a product of colour multipliers."""

    def __init__(self, patterns: list):
        self.patterns = patterns

    def __bool__(self) -> bool:
        return bool(self.patterns)

    def evaluate(self, P, D, N, T) -> np.ndarray:
        """Colour multiplier (n, 3) at hit points P, ray directions D, normals N, distances T."""
        return self.evaluate_full(P, D, N, T)[0]

    def evaluate_full(self, P, D, N, T):
        """(colour multiplier (n, 3), normal perturbation (n, 3) world) at the hits.

        Modifiers apply in chain order (the material's modifier first, then outward); the
        textures' perturbation is added up (see daylum.modifiers)."""

        n = len(D)
        env = ray_env(P, D, N, T)
        acc = {"col": np.ones((n, 3)), "pert": np.zeros((n, 3))}
        for pat in self.patterns:
            pat.apply(env, acc)
        return acc["col"], acc["pert"]

    @property
    def has_texture(self) -> bool:
        """True if some modifier of the chain may perturb the normal."""
        return any(getattr(p, "perturbs", False) for p in self.patterns)


def compile_chain(mod) -> PatternChain:
    """Pattern chain of the modifiers of material ``mod`` (``mod.modifier`` outward)."""
    return PatternChain(compile_between(getattr(mod, "modifier", None), None, mod))


def compile_between(head, stop, mod) -> list:
    """Compiled patterns/textures from ``head`` outward, up to ``stop`` (excluded; None: to
    the end of the chain), for the material ``mod`` (named in errors)."""
    pats = []
    m = head
    seen = 0
    while m is not None and m is not stop and seen < 64:
        pats.append(compile_modifier(m))
        m = m.modifier
        seen += 1
    return pats
