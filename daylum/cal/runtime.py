"""Operations on lane sets used by compiled expressions: splitting lanes for ``if`` and
``select``, primitive arguments, calls with a recursion guard, variables memoised per lane set.
"""

from __future__ import annotations

import numpy as np

from daylum.cal.builtins import Builtin
from daylum.cal.lanes import MAX_DEPTH, MISSING, Lanes, NotConstant
from daylum.cal.nodes import Definition
from daylum.errors import CalError


def depth_error(name, file, line):
    return CalError(f"{name}: recursion deeper than {MAX_DEPTH} calls (a recursive definition "
                    "that never reaches its end condition?)", file, line)


def split(L: Lanes, cond, fa, fb, ca=None, cb=None):
    """Evaluate ``fa`` on the lanes where ``cond`` > 0 and ``fb`` on the others; a branch
    known to be the constant ``ca``/``cb`` is filled in without making its lane set."""
    m = cond > 0
    if cb is not None:
        return _fill(L, np.flatnonzero(m), fa, cb)
    if ca is not None:
        return _fill(L, np.flatnonzero(~m), fb, ca)
    ia = np.flatnonzero(m)
    if len(ia) == L.n:
        return fa(L)
    if len(ia) == 0:
        return fb(L)
    ib = np.flatnonzero(~m)
    out = np.empty(L.n)
    out[ia] = fa(L.sub(ia))
    out[ib] = fb(L.sub(ib))
    return out


def _fill(L: Lanes, idx, f, const):
    """f on the lanes idx, the constant elsewhere (without a lane set when idx is all or
    none of them)."""
    if len(idx) == 0:
        return const
    if len(idx) == L.n:
        return f(L)
    out = np.full(L.n, const)
    out[idx] = f(L.sub(idx))
    return out


def choose(L: Lanes, index, choices, file, line):
    """``select``: lanes grouped by rounded index; choices[k-1](lanes) for index k."""
    count = len(choices)
    if type(index) is not np.ndarray:
        if np.isnan(index):
            return np.float64(np.nan)
        k = int(index + 0.5) if np.isfinite(index) else -1
        if k == 0:
            return np.float64(count)
        if 1 <= k <= count:
            return choices[k - 1](L)
        raise CalError(f"select index {index:g} is out of range 0..{count}", file, line)
    nan = np.isnan(index)
    ks = np.trunc(np.where(nan, 0.0, index) + 0.5)
    ks = np.where(np.isfinite(ks), ks, -1).astype(np.int64)
    ks[nan] = -2  # NaN index gives a NaN value (reported by the evaluator), not an error
    bad = (ks < -1) ^ ((ks < 0) | (ks > count))
    if bad.any():
        raise CalError(f"select index {index[bad][0]:g} is out of range 0..{count}", file, line)
    lo, hi = ks.min(), ks.max()
    if lo == hi and lo >= 0:
        return np.float64(count) if lo == 0 else choices[lo - 1](L)
    out = np.empty(L.n)
    for k in np.unique(ks):
        idx = np.flatnonzero(ks == k)
        out[idx] = np.nan if k == -2 else count if k == 0 else choices[k - 1](L.sub(idx))
    return out


def rarg(L: Lanes, index, file, line):
    """``arg(i)``: the primitive's i-th real argument; below 1, their number (as Radiance)."""
    rargs = L.root.rargs
    if rargs is None:
        raise NotConstant("arg")
    count = len(rargs)
    if type(index) is not np.ndarray:
        if np.isnan(index):
            return np.float64(np.nan)
        k = int(index + 0.5) if abs(index) < 2**62 else (0 if index < 0 else count + 1)
        if k <= count:
            return np.float64(count if k < 1 else rargs[k - 1])
        raise CalError(f"arg({index:g}): the primitive has {count} real arguments", file, line)
    nan = np.isnan(index)
    ks = np.trunc(np.clip(np.where(nan, 0.0, index), -1.0, count + 1.0) + 0.5).astype(np.int64)
    if ks.max() > count:
        raise CalError(f"arg({index[ks > count][0]:g}): the primitive has {count} real "
                       "arguments", file, line)
    ks[ks < 0] = 0  # as Radiance: an index below 1 gives the number of arguments
    out = np.array([count, *rargs], dtype=np.float64)[ks]
    out[nan] = np.nan
    return out


def memo(fn):
    """Evaluate ``fn`` once per (lanes, frame); the frame is kept with the value so its id
    cannot be reused while the entry exists."""
    tag = object()

    def memo(L, F):
        key = (tag, id(F))
        hit = L.cache.get(key)
        if hit is not None and hit[0] is F:
            return hit[1]
        v = fn(L, F)
        L.cache[key] = (F, v)
        return v

    return memo


def enter(L, name, fn, frame, file, line):
    R = L.root
    R.depth += 1
    if R.depth > MAX_DEPTH:
        R.depth = 0
        raise depth_error(name, file, line)
    try:
        return fn(L, frame)
    finally:
        R.depth -= 1


def user_call(name, cell, makers, file, line):
    def call(L, F):
        R = L.root
        R.depth += 1
        if R.depth > MAX_DEPTH:
            R.depth = 0
            raise depth_error(name, file, line)
        try:
            return cell.fn(L, tuple([m(F) for m in makers]))
        finally:
            R.depth -= 1

    return call


def variable(key, defn: Definition, body):
    name, file, line = defn.name, defn.file, defn.line

    def var(L, F):
        v = L.cache.get(key, MISSING)
        if v is MISSING:
            v = L.existing(key)
            if v is MISSING:
                R = L.root
                R.depth += 1
                if R.depth > MAX_DEPTH:
                    R.depth = 0
                    raise depth_error(name, file, line)
                try:
                    v = body(L, ())
                finally:
                    R.depth -= 1
                L.cache[key] = v
        return v

    return var


def builtin_objcall(ent: Builtin, line):
    """A library function called through a parameter: arguments are lazy objects."""
    if ent.name == "if":
        def f(L, args):
            c, a, b = args
            cv = c.value(L)
            if type(cv) is not np.ndarray:
                return a.value(L) if cv > 0 else b.value(L)
            return split(L, cv, a.value, b.value)
    elif ent.name == "select":
        def f(L, args):
            return choose(L, args[0].value(L), [a.value for a in args[1:]], "<select>", line)
    elif ent.name == "arg":
        def f(L, args):
            return rarg(L, args[0].value(L), "<arg>", line)
    else:
        fn = ent.fn

        def f(L, args):
            return fn(*[a.value(L) for a in args])
    return f
