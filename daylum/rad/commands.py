"""``!`` commands in scene files: built-in generators run in-process, others only on request.

``COMMANDS`` maps a command name to ``"module:function"``, imported only when the command is
used. A text generator has the signature ``fn(argv: list[str], cwd: Path) -> str`` where
``argv`` holds the arguments *without* the command name and the result is scene text; it
raises SceneError on bad arguments, NotBuiltIn on an option it lacks (with ``allow_exec``
the whole command then runs through the shell). A record generator (marked with the attribute
``daylum_records = True``) is called as ``fn(argv, cwd, allow_exec=..., stdin=records,
file=..., line=...)`` and returns a list of Primitive/Alias records (xform does this, so the
primitives it transforms keep the file:line they were written at).

Pipelines of built-ins (``genbox m b 1 1 1 | xform -rz 30``) run in-process too. Any other
command runs through the shell only with ``allow_exec`` (``--allow-exec``), in the folder of
the scene file, with a time limit (``DAYLUM_EXEC_TIMEOUT`` seconds, default 300).
"""

from __future__ import annotations

import importlib
import math
import os
import re
import shlex
import subprocess
from pathlib import Path

from daylum.errors import DaylumError, SceneError
from daylum.rad.parser import parse_into
from daylum.rad.primitive import Alias, Primitive

COMMANDS: dict[str, str] = {
    "xform": "daylum.rad.xform:xform",
    "genbox": "daylum.rad.genbox:genbox",
    "genprism": "daylum.rad.genprism:genprism",
    "gensky": "daylum.sky.generators:gensky",
    "gendaylit": "daylum.sky.generators:gendaylit",
}

class NotBuiltIn(SceneError):
    """A built-in generator was given an option it lacks; with allow_exec the real tool runs."""


MAX_DEPTH = 24
_SHELL_CHARS = re.compile(r"[$`*?{}\[\]<>;&()\n]")



def _exec_timeout() -> float:
    """Seconds a ``!`` command may run: $DAYLUM_EXEC_TIMEOUT (default 300)."""
    text = os.environ.get("DAYLUM_EXEC_TIMEOUT", "300")
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not (math.isfinite(v) and v > 0):
        raise SceneError(f"DAYLUM_EXEC_TIMEOUT={text[:20]!r}: give a positive number of seconds")
    return v

def _generator(name: str):
    target = COMMANDS[name]
    modname, _, funcname = target.partition(":")
    try:
        mod = importlib.import_module(modname)
    except ModuleNotFoundError as e:
        raise SceneError(f"the built-in command '{name}' is not available in this daylum "
                         f"({target} cannot be imported: {e})") from None
    fn = getattr(mod, funcname, None)
    if fn is None:
        raise SceneError(f"the built-in command '{name}' is not available in this daylum "
                         f"({target} does not exist)")
    return fn


def split_pipeline(command: str) -> list[list[str]] | None:
    """Split a command into built-in pipeline stages, or None if it needs a shell."""
    if _SHELL_CHARS.search(command):
        return None
    try:
        words = shlex.split(command)
    except ValueError:
        return None
    stages: list[list[str]] = [[]]
    for w in words:
        if w == "|":
            stages.append([])
        elif "|" in w:
            return None
        else:
            stages[-1].append(w)
    if any(not s for s in stages):
        return None
    if any(s[0] not in COMMANDS for s in stages):
        return None
    if any(s[0] != "xform" for s in stages[1:]):
        return None
    return stages


def _relocate(records: list, file: str, line: int) -> list:

    out = []
    for r in records:
        if isinstance(r, Alias):
            out.append(Alias(r.modifier, r.id, r.reference, file, line))
        else:
            out.append(Primitive(r.modifier, r.type, r.id, r.sargs, r.iargs, r.rargs, file, line))
    return out


def _parse_output(text: str, name: str, *, file: str, line: int, cwd: Path | None,
                  allow_exec: bool, depth: int) -> list:

    recs: list = []
    errs: list = []
    parse_into(text, f"<output of {name}>", recs, errs, cwd=cwd, allow_exec=allow_exec,
               depth=depth + 1)
    if errs:
        first = errs[0]
        raise SceneError(f"the output of '{name}' is not a valid scene description: "
                         f"{first.message} (output line {first.line})", file, line)
    return _relocate(recs, file, line)


def run_builtin(stages: list[list[str]], *, file: str, line: int, cwd: Path | None,
                allow_exec: bool, depth: int) -> list:
    """Run a pipeline of built-in generators; return the records it produces."""
    records: list | None = None
    here = cwd if cwd is not None else Path.cwd()
    for stage in stages:
        name, argv = stage[0], stage[1:]
        fn = _generator(name)
        if getattr(fn, "daylum_records", False):
            records = fn(argv, here, allow_exec=allow_exec, stdin=records, file=file, line=line,
                         depth=depth + 1)
        else:
            try:
                text = fn(argv, here)
            except DaylumError as e:
                if e.file is None:
                    e.file, e.line = file, line
                    e.message = f"!{name}: {e.message}"
                raise
            records = _parse_output(text, name, file=file, line=line, cwd=cwd,
                                    allow_exec=allow_exec, depth=depth)
    return records or []


def run_shell(command: str, *, file: str, line: int, cwd: Path | None, allow_exec: bool,
              depth: int) -> list:
    """Run an external command through the shell (only with allow_exec); parse its output."""
    name = command.split()[0] if command.split() else command
    if not allow_exec:
        raise SceneError(f"command '{name}' is not built into daylum (built in: "
                         f"{', '.join(sorted(COMMANDS))}); it runs only with --allow-exec: "
                         f"!{command}", file, line)
    timeout = _exec_timeout()
    try:
        proc = subprocess.run(command, shell=True, cwd=cwd, capture_output=True, encoding="utf-8",
                              errors="surrogateescape",
                              timeout=timeout, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        raise SceneError(f"command '{name}' did not finish within {timeout:g} s "
                         "(DAYLUM_EXEC_TIMEOUT)", file, line) from None
    except OSError as e:
        raise SceneError(f"command '{name}' could not be started: {e}", file, line) from None
    if proc.returncode != 0:
        err = proc.stderr.strip().splitlines()
        tail = " | ".join(err[-5:]) if err else "(no error output)"
        raise SceneError(f"command '{name}' failed with exit status {proc.returncode}: {tail}",
                         file, line)
    return _parse_output(proc.stdout, name, file=file, line=line, cwd=cwd,
                         allow_exec=allow_exec, depth=depth)


def expand_command(command: str, *, file: str, line: int, cwd: Path | None, allow_exec: bool,
                   out: list, errors: list, depth: int = 0) -> None:
    """Run one ``!`` command and append the records of its output to ``out``."""
    if not command:
        return
    if depth > MAX_DEPTH:
        raise SceneError(f"commands nested more than {MAX_DEPTH} deep (a file that includes "
                         "itself?)", file, line)
    stages = split_pipeline(command)
    if stages is not None:
        try:  # an option a built-in lacks (NotBuiltIn) runs the real tool if exec is allowed
            out.extend(run_builtin(stages, file=file, line=line, cwd=cwd,
                                   allow_exec=allow_exec, depth=depth))
            return
        except NotBuiltIn:
            if not allow_exec:
                raise
    out.extend(run_shell(command, file=file, line=line, cwd=cwd, allow_exec=allow_exec,
                         depth=depth))
