"""Evaluators of compiled function-file expressions: lanes, blocks and the finiteness check.

An :class:`Evaluator` runs a compiled variable or expression over n lanes (cut into blocks of
``BLOCK`` lanes), a :class:`FunctionEvaluator` a compiled function of parameters; both give
(n,) float64 and, unless told to keep them, turn a NaN or infinity into a located CalError.
``daylum.cal.program.Program.evaluator`` and ``.function`` make them.
"""

from __future__ import annotations

import numpy as np

from daylum.cal.compiler import RAY
from daylum.cal.lanes import Lanes, Root, ValueArg
from daylum.cal.nodes import Call, Definition, Var, unparse, walk
from daylum.cal.scalar import trace_nan
from daylum.errors import CalError


def lane_count(env, n: int | None) -> int:
    """Lanes of an evaluation: ``n`` if given, else the length of the (n,) arrays in env, else 1."""
    if n is not None:
        return int(n)
    for v in env.values():
        if isinstance(v, np.ndarray) and v.ndim == 1:
            return v.shape[0]
    return 1


#: Lanes evaluated together; larger batches are cut into blocks of this size so that the
#: temporaries of an expression stay in the CPU cache (2-5x faster than whole-array numpy).
BLOCK = 16384


def _blocks(n: int):
    for s in range(0, n, BLOCK):
        yield s, min(s + BLOCK, n)


def _slice_env(env, s, e, n):
    return {k: (v[s:e] if isinstance(v, np.ndarray) and v.shape == (n,) else v)
            for k, v in env.items()}


def ray_variables_of(program, node) -> frozenset[str]:
    """Ray variables an expression can read, through every definition it can reach."""
    found: set[str] = set()
    seen: set[str] = set()
    stack = [(program, node)]
    while stack:
        prog, n = stack.pop()
        for sub in walk(n):
            if not isinstance(sub, (Var, Call)) or (isinstance(sub, Call) and sub.param >= 0):
                continue
            ent, owner = prog.lookup(sub.key)
            if ent is RAY:
                found.add(sub.key)
            elif isinstance(ent, Definition) and ent.key not in seen:
                seen.add(ent.key)
                stack.append((owner, ent.body))
    return frozenset(found)


class Evaluator:
    """A compiled variable or expression; call ``ev(env, rargs=(), n=None)``.

    ``ray_variables``: the ray variables it can read (so a caller need not compute others).
    """

    __slots__ = ("program", "node", "fn", "text", "nan", "_rays")

    @property
    def ray_variables(self) -> frozenset[str]:
        if self._rays is None:
            self._rays = ray_variables_of(self.program, self.node)
        return self._rays

    def __init__(self, program, node, fn, text, nan):
        if nan not in ("raise", "keep"):
            raise ValueError("nan must be 'raise' or 'keep'")
        self.program, self.node, self.fn, self.text, self.nan = program, node, fn, text, nan
        self._rays = None

    def _run(self, env, rargs, n):
        root = Root(env, rargs, n)
        try:
            v = self.fn(Lanes(root, n), ())
        except RecursionError:
            raise CalError(f"{self.text}: recursion too deep", self.program.file) from None
        return _finish(v, n, env)

    def __call__(self, env=None, rargs=(), n: int | None = None) -> np.ndarray:
        env = {} if env is None else env
        n = lane_count(env, n)
        rargs = tuple(float(a) for a in rargs)
        with np.errstate(all="ignore"):
            if n <= BLOCK:
                out = self._run(env, rargs, n)
            else:
                out = np.empty(n)
                for s, e in _blocks(n):
                    out[s:e] = self._run(_slice_env(env, s, e, n), rargs, e - s)
        if self.nan == "raise" and not np.isfinite(out).all():
            raise nan_error(self.program, self.node, env, rargs, out, self.text)
        return out


class FunctionEvaluator:
    """A compiled function of parameters; call ``f(env, rargs, *arrays)``."""

    __slots__ = ("program", "name", "cell", "ent", "nan")

    def __init__(self, program, name, cell, ent, nan="raise"):
        if nan not in ("raise", "keep"):
            raise ValueError("nan must be 'raise' or 'keep'")
        self.program, self.name, self.cell, self.ent, self.nan = program, name, cell, ent, nan

    def _run(self, env, rargs, n, vals):
        root = Root(env, rargs, n)
        L = Lanes(root, n)
        try:
            if self.cell is None:
                v = self.ent.fn(*vals)
            else:
                v = self.cell.fn(L, tuple(ValueArg(L, x) for x in vals))
        except RecursionError:
            raise CalError(f"{self.name}: recursion too deep", self.program.file) from None
        return _finish(v, n, env)

    def __call__(self, env=None, rargs=(), *args) -> np.ndarray:
        env = {} if env is None else env
        arrays = [a for a in args if isinstance(a, np.ndarray) and a.ndim == 1]
        n = lane_count(env, None if any(isinstance(v, np.ndarray) for v in env.values())
                       else (arrays[0].shape[0] if arrays else 1))
        rargs = tuple(float(a) for a in rargs)
        vals = [np.asarray(a, dtype=np.float64) for a in args]
        vals = [v[()] if v.ndim == 0 else v for v in vals]
        for v in vals:
            if np.ndim(v) and v.shape != (n,):
                raise CalError(f"{self.name}(): argument of shape {v.shape}, expected ({n},)",
                               self.program.file)
        # as Radiance's funvalue: arguments beyond those a function names are never used
        want = len(self.ent.params) if self.cell is not None else self.ent.max_args
        if want is not None and len(vals) > want:
            vals = vals[:want]
        if self.cell is not None and len(vals) < len(self.ent.params):
            raise CalError(f"{self.name}() takes {len(self.ent.params)} arguments, "
                           f"given {len(vals)}", self.ent.file, self.ent.line)
        with np.errstate(all="ignore"):
            if n <= BLOCK:
                out = self._run(env, rargs, n, vals)
            else:
                out = np.empty(n)
                for s, e in _blocks(n):
                    out[s:e] = self._run(_slice_env(env, s, e, n), rargs, e - s,
                                         [v[s:e] if np.ndim(v) else v for v in vals])
        if self.nan == "raise" and not np.isfinite(out).all():
            bad = int(np.flatnonzero(~np.isfinite(out))[0])
            raise CalError(f"{self.name}() gave {_word(out[bad])} on lane {bad} (arguments "
                           f"{', '.join(f'{np.broadcast_to(x, (n,))[bad]:.6g}' for x in vals)})",
                           self.ent.file if self.cell else self.program.file,
                           self.ent.line if self.cell else None)
        return out


def _finish(v, n, env) -> np.ndarray:
    if type(v) is np.ndarray:
        if v.shape != (n,):
            v = np.broadcast_to(v, (n,))
        if any(v is e for e in env.values()) or not v.flags.writeable:
            v = v.copy()
        return v.astype(np.float64, copy=False)
    return np.full(n, v, dtype=np.float64)


def _word(v: float) -> str:
    return "NaN" if np.isnan(v) else "an infinite value"


def nan_error(program, node, env, rargs, out, text) -> CalError:
    """CalError naming where the first lane that is not finite got its NaN or infinity.

    Function values enter the tracer only through these evaluators, so this is the one
    finiteness check of function values (``1/0``, ``log(0)``): a located error, where
    Radiance warns and goes on with 0 (a silent wrong number in a daylight figure).
    """
    bad_lanes = ~np.isfinite(out)
    lane = int(np.flatnonzero(bad_lanes)[0])
    senv = {k: (float(np.asarray(v).reshape(-1)[lane]) if np.ndim(v) else float(v))
            for k, v in env.items()}
    origin = trace_nan(program, node, senv, rargs)
    count = int(bad_lanes.sum())
    word = _word(out[lane])
    inputs = ", ".join(f"{k}={v:.6g}" for k, v in sorted(senv.items()))
    if origin is None:
        return CalError(f"{text} is {word} on {count} lanes (first: lane {lane}, {inputs})",
                        program.file)
    node_, file, line = origin
    return CalError(f"{word} from {unparse(node_)} in {text} on {count} lanes (first: lane "
                    f"{lane}, {inputs})", file, line)
