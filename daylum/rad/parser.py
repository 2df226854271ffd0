"""Parser of Radiance scene text into Primitive and Alias records with file:line.

Free layout: a primitive is ``modifier type identifier`` then three counted argument blocks
(strings, integers, reals) separated by any blank space. Lines whose first non-blank character
is ``#`` are comments; ``!`` starts a command (continued over lines ending in a backslash) whose
output is read in its place (see :mod:`daylum.rad.commands`).

Speed: the text between comment/command lines is split once; token positions, needed only for
the line numbers of primitive headers, are found with numpy over the encoded bytes.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np

from daylum.errors import DaylumError, MultipleErrors, SceneError
from daylum.rad.primitive import Alias, Primitive, finish
from daylum.rad.tokens import Incomplete, explain_failure, newlines, positions, scan
from daylum.textfile import decode

Record = Primitive | Alias


class SceneErrors(MultipleErrors, SceneError):
    """Several scene errors found in one pass (a SceneError and a MultipleErrors)."""


# As Radiance's word reader: a word that starts with " or ' runs to the matching quote
# (ies2rad and genglaze write 'void' brightdata 'lum_dist').
_QUOTED = re.compile(r'"([^"]*)"|\'([^\']*)\'|\S+')
PIECE = 1 << 20  # characters of primitive text tokenized at a time (bounds memory: ~10 MB)


def _parse_piece(piece: str, file: str, first_line: int, out: list, errors: list,
                 partial: bool) -> int | None:
    """Parse one piece; return the offset parsed up to, or None after an error."""
    quoted = '"' in piece or "'" in piece
    if quoted:  # Radiance allows "quoted string arguments" holding blanks
        found = [(m.start(), next((g for g in m.groups() if g is not None), m.group(0)))
                 for m in _QUOTED.finditer(piece)]
        toks = [t for _, t in found]
        qstarts = np.asarray([a for a, _ in found], dtype=np.int64)
    else:
        toks = piece.split()
    if not toks:
        return len(piece)
    built: list = []
    heads: list = []
    stop = scan(toks, 0, built, heads, "_" in piece or not piece.isascii())
    err = None if stop >= len(toks) else explain_failure(toks, stop)
    carry = partial and isinstance(err, Incomplete)
    if quoted:
        starts, nls = qstarts, newlines(piece)
    else:
        starts, nls = positions(piece, len(toks))
    del toks
    if heads:
        lines = (np.searchsorted(nls, starts[np.asarray(heads, dtype=np.int64)])
                 + first_line).tolist()
        finish(built, file, lines, out)
    if err is None:
        return len(piece)
    at = int(starts[stop])
    if carry:
        return at
    err.file = file
    err.line = int(np.searchsorted(nls, at)) + first_line
    errors.append(err)
    return None


def _parse_region(text: str, a: int, b: int, file: str, line: int, out: list,
                  errors: list) -> None:
    """Parse text[a:b] (no comment/command lines) in pieces of about PIECE characters."""
    size = PIECE
    while a < b:
        e = b if b - a <= size else text.find("\n", a + size, b)
        if e < 0:
            e = b
        last = e >= b
        piece = text[a:e] if (a, e) != (0, len(text)) else text
        done = _parse_piece(piece, file, line, out, errors, partial=not last)
        if done is None:
            return
        if done == 0 and not last:
            size *= 2  # one primitive longer than a piece
            continue
        line += piece.count("\n", 0, done)
        a += done
        size = PIECE


def _special_lines(text: str) -> list[int]:
    """Start offsets of lines whose first non-blank character is # or !."""
    found = []
    for ch in "#!":
        p = text.find(ch)
        while p >= 0:
            ls = text.rfind("\n", 0, p) + 1
            if ls == p or not text[ls:p].strip(" \t\r\f\v"):
                found.append(ls)
            nl = text.find("\n", p)  # later marks on this line decide nothing
            p = -1 if nl < 0 else text.find(ch, nl + 1)
    return sorted(set(found))


def parse_into(text: str, file: str, out: list, errors: list, *, cwd: Path | None,
               allow_exec: bool, first_line: int = 1, depth: int = 0) -> None:
    """Parse ``text``, appending records to ``out`` and problems to ``errors``."""
    from daylum.rad.commands import expand_command  # deferred: it imports this module

    pos = 0
    line = first_line
    size = len(text)
    for start in _special_lines(text):
        if start < pos:  # inside a continued command already consumed
            continue
        if start > pos:
            _parse_region(text, pos, start, file, line, out, errors)
            line += text.count("\n", pos, start)
        mark = start
        while text[mark] in " \t\r\f\v":
            mark += 1
        kind = text[mark]
        end = text.find("\n", start)
        end = size if end < 0 else end
        if kind == "#":
            pos = end + 1
            line += 1
            continue
        # command, with backslash-newline continuation
        cmd_line = line
        parts = [text[mark + 1:end]]
        nl = 1
        while parts[-1].rstrip("\r").endswith("\\") and end < size:
            parts[-1] = parts[-1].rstrip("\r")[:-1]
            nxt = text.find("\n", end + 1)
            nxt = size if nxt < 0 else nxt
            parts.append(text[end + 1:nxt])
            end = nxt
            nl += 1
        pos = end + 1
        line += nl
        command = " ".join(p.strip() for p in parts).strip()
        try:
            expand_command(command, file=file, line=cmd_line, cwd=cwd, allow_exec=allow_exec,
                           out=out, errors=errors, depth=depth)
        except DaylumError as e:
            if e.file is None:
                e.file, e.line = file, cmd_line
            errors.append(e)
    if pos < size:
        _parse_region(text, pos, size, file, line, out, errors)


def raise_errors(errors: list) -> None:
    """Raise the collected errors: one as itself, several as MultipleErrors."""
    if len(errors) == 1:
        raise errors[0]
    if errors:
        flat = []
        for e in errors:
            flat.extend(e.errors if isinstance(e, MultipleErrors) else [e])
        raise SceneErrors(flat)


def parse_text(text: str, file: str = "<string>", *, cwd: str | os.PathLike | None = None,
               allow_exec: bool = False) -> list[Record]:
    """Parse scene text into records; ``!`` commands run with ``cwd`` as working folder."""
    out: list[Record] = []
    errors: list[DaylumError] = []
    parse_into(text, file, out, errors, cwd=Path(cwd) if cwd is not None else None,
               allow_exec=allow_exec)
    raise_errors(errors)
    return out


def read_scene_text(path: Path, named_by: str | None = None) -> str:
    """Read a scene file as text; clear errors for unreadable, binary and octree files."""
    try:
        data = path.read_bytes()
    except OSError as e:
        raise SceneError(f"cannot read scene file '{path}': {e.strerror}", named_by) from None
    if data.startswith(b"#?RADIANCE") or b"\0" in data[:4096]:
        end = data.find(b"\n\n") if data.startswith(b"#?RADIANCE") else -1
        head = data[:end if end >= 0 else 4096].decode("latin-1")
        fmt = next((ln.split("=", 1)[1].strip() for ln in head.splitlines()
                    if ln.startswith("FORMAT=")), "")
        if fmt == "Radiance_octree" or (end < 0 and data[:2] == b"\x14\x01"):
            made = [ln.strip() for ln in head.splitlines() if ln.strip().startswith("oconv")]
            hint = f" (it was made by '{made[0]}')" if made else ""
            raise SceneError(f"'{path}' is a Radiance octree{hint}; daylum reads scene "
                             "descriptions (.rad), not octrees: name the .rad files it was "
                             "made from instead", named_by)
        if fmt == "Radiance_mesh":
            raise SceneError(f"'{path}' is a compiled Radiance mesh (obj2mesh), not a scene "
                             "description", named_by)
        if fmt:
            raise SceneError(f"'{path}' is a Radiance {fmt} file (a picture or data), not a "
                             "scene description", named_by)
        raise SceneError(f"'{path}' is a binary file, not a scene description", named_by)
    return decode(data)


def parse_file(path: str | os.PathLike, *, allow_exec: bool = False) -> list[Record]:
    """Parse a scene file; commands run in the file's folder."""
    p = Path(path)
    text = read_scene_text(p)
    out: list[Record] = []
    errors: list[DaylumError] = []
    parse_into(text, str(path), out, errors, cwd=p.parent, allow_exec=allow_exec)
    raise_errors(errors)
    return out
