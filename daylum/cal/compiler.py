"""Compile expression trees to closures over numpy arrays, folding constants once.

Every compiled node is ``fn(L, F) -> value`` with ``L`` the :class:`~daylum.cal.lanes.Lanes`
being evaluated and ``F`` the frame (tuple of lazy arguments) of the enclosing function; a
value is a float64 scalar or an (L.n,) float64 array. ``if`` and ``select`` split the lanes
and evaluate each branch only where it is taken (never both branches through ``np.where``).
"""

from __future__ import annotations

import numpy as np

from daylum.cal.builtins import Builtin
from daylum.cal.emit import binop, fold, fresh, is_fresh, negation
from daylum.cal.lanes import Arg, ConstArg, FuncRef, Lanes, NotConstant, Root
from daylum.cal.nodes import BinOp, Call, Definition, Neg, Num, Param, Var, walk
from daylum.cal.runtime import (
    builtin_objcall,
    choose,
    enter,
    memo,
    rarg,
    split,
    user_call,
    variable,
)
from daylum.errors import CalError

RAY = "ray"  # lookup() result for a ray variable


class Cell:
    """Compiled form of one definition: ``fn`` (late-bound, so recursion works), ``const``."""

    __slots__ = ("fn", "const", "ready")

    def __init__(self):
        self.fn = _in_progress
        self.const = None
        self.ready = False


def _in_progress(L, F):
    """Stands for a definition still being compiled (reached while folding constants)."""
    raise NotConstant("in progress")


def const_eval(fn, frame=()):
    """Value of ``fn`` if it depends on no ray variable or argument, else None."""
    root = Root(None, None, 1)
    try:
        with np.errstate(all="ignore"):
            v = fn(Lanes(root, 1), frame)
    except (NotConstant, CalError, RecursionError):
        return None
    if type(v) is np.ndarray:
        if v.size != 1:
            return None
        v = v.reshape(-1)[0]
    return np.float64(v)


class Compiler:
    """Compiles the definitions of one context; ``program`` supplies lookup and ownership."""

    def __init__(self, program):
        self.program = program
        self.cells: dict[str, Cell] = {}
        self._repeated: frozenset = frozenset()

    def clear(self):
        self.cells.clear()

    # -- definitions
    def cell(self, key: str, defn: Definition) -> Cell:
        cell = self.cells.get(key)
        if cell is not None:
            return cell
        cell = self.cells[key] = Cell()
        saved, self._repeated = self._repeated, _repeated(defn.body)
        try:
            with np.errstate(all="ignore"):
                body, c = self.node(defn.body, defn.file)
        except BaseException:
            del self.cells[key]  # never leave a half-compiled definition behind
            raise
        finally:
            self._repeated = saved
        if defn.params is None:
            if c is None:
                c = const_eval(body)
            if c is not None:
                cell.const = c
                cell.fn = lambda L, F, c=c: c
            else:
                cell.fn = variable(key, defn, body)
        else:
            cell.fn = body
        cell.ready = True
        return cell

    # -- expressions
    def node(self, n, file: str):
        """(closure, constant value or None) for one expression node."""
        fn, c = self._node(n, file)
        if c is None and id(n) in self._repeated:
            fn = memo(fn)  # a sub-expression written twice in one body is evaluated once
        return fn, c

    def _node(self, n, file: str):
        if isinstance(n, Num):
            v = np.float64(n.value)
            return (lambda L, F: v), v
        if isinstance(n, BinOp):
            return self._binop(n, file)
        if isinstance(n, Neg):
            a, ca = self.node(n.operand, file)
            if ca is not None:
                v = -ca
                return (lambda L, F: v), v
            return negation(a), None
        if isinstance(n, Param):
            i = n.index
            return (lambda L, F: F[i].value(L)), None
        if isinstance(n, Var):
            return self._var(n, file)
        if isinstance(n, Call):
            return self._call(n, file)
        raise TypeError(n)

    def _binop(self, n: BinOp, file):
        a, ca = self.node(n.left, file)
        b, cb = self.node(n.right, file)
        if ca is not None and cb is not None:
            with np.errstate(all="ignore"):
                v = fold(n.op, ca, cb)
            return (lambda L, F: v), v
        return binop(n.op, a, ca, b, cb), None

    def _var(self, n: Var, file):
        prog = self.program
        ent, owner = prog.lookup(n.key)
        line = n.line
        if ent is RAY:
            name = n.key
            return (lambda L, F: L.ray(name, file, line)), None
        if isinstance(ent, Definition):
            if ent.params is not None:
                raise CalError(f"{n.name} is a function of {len(ent.params)} parameters, "
                               "used here as a variable", file, line)
            cell = owner.compiler.cell(ent.key, ent)
            if cell.ready:
                if cell.const is not None:
                    v = cell.const
                    return (lambda L, F: v), v
                return cell.fn, None
            return (lambda L, F: cell.fn(L, F)), None  # still being compiled: bind late
        if isinstance(ent, Builtin):
            raise CalError(f"{n.name} is a library function, used here as a variable",
                           file, line)
        raise CalError(f"undefined variable {n.name}", file, line)

    def _call(self, n: Call, file):
        line = n.line
        if n.param >= 0:
            return self._call_param(n, file)
        ent, owner = self.program.lookup(n.key)
        nargs = len(n.args)
        if isinstance(ent, Builtin):
            if nargs < ent.min_args or (ent.max_args is not None and nargs > ent.max_args):
                want = (f"{ent.min_args}" if ent.max_args == ent.min_args else
                        f"at least {ent.min_args}" if ent.max_args is None else
                        f"{ent.min_args} to {ent.max_args}")
                raise CalError(f"{n.name}() takes {want} arguments, given {nargs}", file, line)
            return self._call_builtin(ent, n, file)
        if isinstance(ent, Definition):
            if ent.params is None:
                raise CalError(f"{n.name} is a variable, called here as a function", file, line)
            if nargs < len(ent.params):
                raise CalError(f"{n.name}() takes {len(ent.params)} arguments "
                               f"({', '.join(ent.params)}), given {nargs}", file, line)
            args = n.args
            if nargs > len(ent.params):  # as Radiance: the extra arguments are never used
                args = args[:len(ent.params)]
                self.program.notes.append(
                    (file, line, f"{n.name}() takes {len(ent.params)} arguments "
                                 f"({', '.join(ent.params)}), given {nargs}: the extra ones "
                                 "are ignored, as in Radiance"))
            cell = owner.compiler.cell(ent.key, ent)
            makers, consts = self._arg_makers(args, file)
            fn = user_call(n.name, cell, makers, file, line)
            if consts and cell.ready:
                c = const_eval(fn)
                if c is not None:
                    return (lambda L, F: c), c
            return fn, None
        if ent is RAY:
            raise CalError(f"{n.name} is a ray variable, called here as a function", file, line)
        raise CalError(f"undefined function {n.name}()", file, line)

    def _call_builtin(self, ent: Builtin, n: Call, file):
        line = n.line
        parts = [self.node(a, file) for a in n.args]
        fns = [p[0] for p in parts]
        consts = [p[1] for p in parts]
        name = ent.name
        if name == "if":
            (c, a, b), (cc, ka, kb) = fns, consts
            if cc is not None:
                return parts[1] if cc > 0 else parts[2]

            def f_if(L, F):
                cv = c(L, F)
                if type(cv) is not np.ndarray:
                    return a(L, F) if cv > 0 else b(L, F)
                return split(L, cv, lambda S: a(S, F), lambda S: b(S, F), ka, kb)

            return f_if, None
        if name == "select":
            ic, choices = fns[0], fns[1:]
            if consts[0] is not None:
                k = int(consts[0] + 0.5) if np.isfinite(consts[0]) else -1
                if k == 0:
                    v = np.float64(len(choices))
                    return (lambda L, F: v), v
                if 1 <= k <= len(choices):
                    return parts[k]

            def f_sel(L, F):
                return choose(L, ic(L, F), [lambda S, f=f: f(S, F) for f in choices],
                              file, line)

            return f_sel, None
        if name == "arg":
            ic = fns[0]
            return (lambda L, F: rarg(L, ic(L, F), file, line)), None
        f = ent.fn
        if ent.const and all(c is not None for c in consts):
            with np.errstate(all="ignore"):
                v = np.float64(f(*consts))
            return (lambda L, F: v), v
        if len(fns) == 1:
            (a,) = fns
            if isinstance(f, np.ufunc) and is_fresh(a):
                def call1(L, F):
                    x = a(L, F)
                    return f(x, out=x) if type(x) is np.ndarray else f(x)
            else:
                def call1(L, F):
                    return f(a(L, F))
            # min/max of one argument return the argument itself: not a fresh array
            return (call1 if name in ("min", "max") else fresh(call1)), None
        if len(fns) == 2:
            a, b = fns
            return fresh(lambda L, F: f(a(L, F), b(L, F))), None
        if len(fns) == 3:
            a, b, c = fns
            return fresh(lambda L, F: f(a(L, F), b(L, F), c(L, F))), None
        return fresh(lambda L, F: f(*[g(L, F) for g in fns])), None

    def _call_param(self, n: Call, file):
        i, name, line = n.param, n.name, n.line
        makers, _ = self._arg_makers(n.args, file)

        def f(L, F):
            ref = F[i]
            if not isinstance(ref, FuncRef):
                raise CalError(f"parameter {name} is called as a function but was given a "
                               "value", file, line)
            lo, hi = ref.nargs
            if len(makers) < lo or (hi is not None and len(makers) > hi):
                raise CalError(f"{ref.name}() (passed as {name}) called with {len(makers)} "
                               "arguments", file, line)
            return ref.call_args(L, tuple([m(F) for m in makers]))

        return f, None

    def _arg_makers(self, args, file):
        """Per argument a maker ``F -> lazy argument``; and whether all are constant."""
        makers, all_const = [], True
        for a in args:
            if isinstance(a, Param):
                makers.append(lambda F, i=a.index: F[i])
                all_const = False
                continue
            if isinstance(a, Var):
                ref = self._funcref(a)
                if ref is not None:
                    makers.append(lambda F, r=ref: r)
                    all_const = False
                    continue
            fn, c = self.node(a, file)
            if c is not None:
                obj = ConstArg(c)
                makers.append(lambda F, o=obj: o)
            else:
                makers.append(lambda F, fn=fn: Arg(fn, F))
                all_const = False
        return makers, all_const

    def _funcref(self, v: Var) -> FuncRef | None:
        """A bare name naming a function, passed as an argument."""
        ent, owner = self.program.lookup(v.key)
        if isinstance(ent, Definition) and ent.params is not None:
            cell = owner.compiler.cell(ent.key, ent)
            np_ = len(ent.params)
            name = ent.name

            def call(L, args):
                if len(args) < np_:
                    raise CalError(f"{name}() takes {np_} arguments, given {len(args)}",
                                   ent.file, ent.line)
                args = args[:np_]  # extra ones ignored, as in Radiance
                return enter(L, name, cell.fn, args, ent.file, ent.line)

            return FuncRef(name, call, (np_, np_))
        if isinstance(ent, Builtin):
            return FuncRef(ent.name, builtin_objcall(ent, v.line), (ent.min_args, ent.max_args))
        return None


def _repeated(body) -> frozenset:
    """``id``s of the Call/BinOp sub-trees that occur more than once in ``body``.

    Equal ignoring lines. Each node gets a small integer for its structure, bottom-up, so
    the work is linear in the size of the tree (hashing the frozen nodes themselves hashes
    whole sub-trees again at every level: quadratic for a long generated sum).
    """
    nodes = list(walk(body))  # parents before children: read in reverse, children first
    sig: dict[int, int] = {}
    ids: dict[tuple, int] = {}
    where: dict[int, list] = {}
    for n in reversed(nodes):
        if isinstance(n, BinOp):
            key = ("b", n.op, sig[id(n.left)], sig[id(n.right)])
        elif isinstance(n, Neg):
            key = ("n", sig[id(n.operand)])
        elif isinstance(n, Call):
            key = ("c", n.key, n.name, n.param, tuple(sig[id(a)] for a in n.args))
        else:
            key = (type(n).__name__, n)  # leaves: cheap to hash
        s = sig[id(n)] = ids.setdefault(key, len(ids))
        if isinstance(n, (Call, BinOp)):
            where.setdefault(s, []).append(id(n))
    return frozenset(i for group in where.values() if len(group) > 1 for i in group)
