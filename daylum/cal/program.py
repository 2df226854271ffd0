"""Contexts of function files and name scoping (the evaluators they give are in evaluator.py).

Each file is one context. A plain name used in a file means the file's own definition if it has
one so far, else the global one (rayinit.cal, library functions, ray variables) if that exists,
else a definition of the file still to come. A file that used the global meaning of a name may
not define that name afterwards (CalError says so); write `` `name `` for the local name or
`` name` `` for the global one to be explicit. ``name`ctx`` names a definition in context
``ctx`` (as rayinit.cal's helpers do).
"""

from __future__ import annotations

import itertools
import re
import sys
from pathlib import Path

from daylum.cal.builtins import BUILTINS, RAY_VARIABLES
from daylum.cal.compiler import RAY, Compiler
from daylum.cal.evaluator import BLOCK, Evaluator, FunctionEvaluator, lane_count
from daylum.cal.nodes import Definition, Var
from daylum.cal.parser import Parser
from daylum.errors import CalError
from daylum.textfile import read_text

# the evaluators keep their old import path (daylum.cal.program) for callers outside cal/
__all__ = ["BLOCK", "LIB_DIR", "Evaluator", "FunctionEvaluator", "Program", "global_program",
           "lane_count", "register_context"]

LIB_DIR = Path(__file__).resolve().parent.parent / "lib"
_ids = itertools.count(1)
_NAME = re.compile(r"[A-Za-z_`][A-Za-z0-9_.`]*\Z")

# one nested call of the language takes several Python frames; MAX_DEPTH calls need more than
# Python's default limit (the language's own depth guard stops runaway recursion first)
sys.setrecursionlimit(max(sys.getrecursionlimit(), 20000))


class Program:
    """The definitions of one context (a file, or the global library) and their compiled form.

    ``evaluator(name_or_expression)`` and ``function(name)`` give callables evaluated on lanes.
    """

    def __init__(self, file: str | None = None, *, is_global: bool = False):
        self.file = file
        self.is_global = is_global
        self.ctx = "" if is_global else f"#{next(_ids)}"
        self.defs: dict[str, Definition] = {}
        self.bound_global: dict[str, int] = {}  # plain name -> line of first global use
        self.declared: set[str] = set()  # local keys defined so far (while parsing)
        self.notes: list[tuple] = []  # (file, line, note): what Radiance allows and daylum notes
        self.compiler = Compiler(self)
        self._evaluators: dict[tuple[str, str], Evaluator] = {}

    # -- scope (used by the parser)
    def _local(self, name: str) -> str:
        return name if self.is_global else f"{name}`{self.ctx}"

    def _explicit(self, name: str) -> str | None:
        """The key of a name whose scope is written out (`x local, x` global, x`ctx) or of
        any name in the global context; None for a plain name in a file context."""
        if name.startswith("`"):
            return self._local(name[1:])
        if name.endswith("`"):
            return name[:-1]
        if "`" in name or self.is_global:
            return name
        return None

    def ref(self, name: str, line: int) -> str:
        key = self._explicit(name)
        if key is not None:
            return key
        key = self._local(name)
        if key in self.declared:
            return key
        if _global_has(name):
            if line > 0:  # evaluator() look-ups (line 0) fix no scope for later definitions
                self.bound_global.setdefault(name, line)
            return name
        return key

    def define(self, name: str, line: int, is_function: bool, file: str | None = None) -> str:
        key = self._explicit(name)
        if key is not None:
            return key
        if name in self.bound_global:
            # as in Radiance, the lines above keep the global meaning; the lines below see
            # this file's own definition. Kept as a note (``Program.notes``)
            self.notes.append(
                (file or self.file, line,
                 f"{name} is defined here, but line {self.bound_global[name]} of this file "
                 f"already used the global {name} (which it keeps, as in Radiance); write "
                 f"`{name} where the local one is meant"))
        key = self._local(name)
        self.declared.add(key)
        return key

    # -- definitions
    def add_text(self, text: str, file: str | None = None, line: int = 1) -> list[Definition]:
        """Parse definitions (``a = ..; f(x) : ..;``) into this context; return them."""
        defs = Parser(text, file or self.file or "<string>", self, line).statements()
        for d in defs:
            self.add(d)
        return defs

    def add(self, d: Definition) -> None:
        """Add (or replace: the last definition wins) one definition."""
        if d.key in BUILTINS or d.key in RAY_VARIABLES:
            raise CalError(f"{d.name} is a library name and cannot be redefined globally",
                           d.file, d.line)
        self._evaluators.clear()
        if d.key.endswith(f"`{self.ctx}") or self.is_global:
            self.defs[d.key] = d
            self.compiler.clear()
        else:
            g = global_program()
            g.defs[d.key] = d
            g.compiler.clear()
            g._evaluators.clear()
            self.compiler.clear()

    def lookup(self, key: str):
        """(entry, owning program) for a qualified key; entry None if undefined."""
        d = self.defs.get(key)
        if d is not None:
            return d, self
        g = global_program()
        if not self.is_global and key.endswith(f"`{self.ctx}"):
            key = key[: -len(self.ctx) - 1]  # never defined here: fall back to a global one
        d = g.defs.get(key)
        if d is not None:
            return d, g
        name, mark, ctx = key.partition("`")
        if mark and ctx in _BY_CONTEXT:  # name`file: a definition of a loaded file
            other = _BY_CONTEXT[ctx]
            d = other.defs.get(other._local(name))
            if d is not None:
                return d, other
        if key in BUILTINS:
            return BUILTINS[key], g
        if key in RAY_VARIABLES:
            return RAY, g
        return None, g

    # -- evaluation
    def parse_expression(self, text: str, file: str | None = None, line: int = 1):
        """Expression tree of ``text`` in this context."""
        return Parser(text, file or self.file or "<expression>", self, line).expression()

    def evaluator(self, name_or_expression: str, *, nan: str = "raise") -> Evaluator:
        """Callable ``ev(env, rargs=(), n=None) -> (n,) float64`` for a variable or expression.

        ``nan``: "raise" (CalError naming the sub-expression a NaN came from) or "keep".
        """
        text = name_or_expression.strip()
        cached = self._evaluators.get((text, nan))
        if cached is not None:
            return cached
        anon = self.is_global or not self.file
        file = "<expression>" if anon else self.file
        if _NAME.match(text):
            node = Var(self.ref(text, 0), text, 0)
        else:
            file = f"<expression {text!r}>" if anon else f"{file} (expression {text!r})"
            node = Parser(text, file, _NoRecord(self), 0).expression()
        fn, _ = self.compiler.node(node, file)
        ev = self._evaluators[(text, nan)] = Evaluator(self, node, fn, text, nan)
        return ev

    def function(self, name: str, *, nan: str = "raise") -> FunctionEvaluator:
        """Callable ``f(env, rargs, *arrays) -> (n,) float64`` for a function of parameters.

        ``nan``: "raise" (CalError naming the first NaN lane and its arguments) or "keep".
        """
        ent, owner = self.lookup(self.ref(name, 0))
        if isinstance(ent, Definition) and ent.params is not None:
            return FunctionEvaluator(self, name, owner.compiler.cell(ent.key, ent), ent, nan)
        if ent is not None and hasattr(ent, "min_args") and ent.fn is not None:
            return FunctionEvaluator(self, name, None, ent, nan)
        raise CalError(f"{name} is not a function defined in this file or the library",
                       self.file)

    def names(self) -> list[str]:
        """Names defined in this context (plain, without context marks)."""
        return [d.name for d in self.defs.values()]


class _NoRecord:
    """A program's scope for expressions given after the file (scene arguments): names resolve
    the same way, but nothing is recorded as fixing the scope of later definitions."""

    def __init__(self, program: Program):
        self.program = program

    def ref(self, name: str, line: int) -> str:
        return self.program.ref(name, 0)

    def define(self, name: str, line: int, is_function: bool, file: str | None = None) -> str:
        raise CalError("a definition where an expression was expected",
                       file or self.program.file, line)


def _global_has(name: str) -> bool:
    return name in BUILTINS or name in RAY_VARIABLES or name in global_program().defs


_GLOBAL: Program | None = None
#: Loaded files by Radiance's context name (the file name as given, without ".cal"), so that
#: ``name`skybright`` names skybright.cal's ``name`` as in Radiance.
_BY_CONTEXT: dict[str, Program] = {}


def register_context(name: str, program: Program) -> None:
    """Make ``program``'s definitions reachable as ``name`ctx`` (ctx = ``name``)."""
    _BY_CONTEXT[name] = program


def global_program() -> Program:
    """The global context: library functions, ray variables and daylum/lib/rayinit.cal."""
    global _GLOBAL
    if _GLOBAL is None:
        g = Program(str(LIB_DIR / "rayinit.cal"), is_global=True)
        _GLOBAL = g
        path = LIB_DIR / "rayinit.cal"
        g.add_text(read_text(path), str(path))
    return _GLOBAL
