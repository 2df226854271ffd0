"""The fast inner loop of the scene parser: tokens to primitive records, and token positions.

Text without comment or command lines is split once (``str.split``); the loop reads the three
counted argument blocks of each primitive by index arithmetic, converting the real block with
``map(float, ...)``, and builds the records itself. Runs of primitives with the same argument
counts are read column by column instead (:func:`_runs`). On the first problem it stops, and
:func:`explain_failure` re-reads that one primitive carefully to say exactly what is wrong.
Character offsets of tokens (needed only for header line numbers) come from numpy over the
ASCII bytes.
"""

from __future__ import annotations

import math
import re
from itertools import repeat

import numpy as np

from daylum.errors import SceneError
from daylum.rad.primitive import AliasBuilder, PrimitiveBuilder
from daylum.textfile import plain_number, to_float

_TOKEN = re.compile(r"\S+")


class Incomplete(SceneError):
    """The input ends inside a primitive (a piece boundary, or a truncated file)."""


def positions(text: str, ntokens: int) -> tuple[np.ndarray, np.ndarray]:
    """Character offsets of every token (ntokens,) and of every newline, both int64."""
    if text.isascii():
        b = np.frombuffer(text.encode("ascii"), dtype=np.uint8)
        word = b > 32
        starts = np.flatnonzero(word[1:] > word[:-1]) + 1
        if b.size and word[0]:
            starts = np.concatenate((np.zeros(1, dtype=starts.dtype), starts))
        if len(starts) == ntokens:
            return starts, np.flatnonzero(b == 10)
    starts = np.fromiter((m.start() for m in _TOKEN.finditer(text)), dtype=np.int64)
    return starts, newlines(text)


def newlines(text: str) -> np.ndarray:
    """Character offsets of the newlines of ``text``: (m,) int64."""
    return np.fromiter((m.start() for m in re.finditer("\n", text)), dtype=np.int64)


#: the usual argument counts as written, read by one dict lookup instead of ``int``
_COUNTS = {str(c): c for c in range(1024)}


def scan(toks: list[str], i: int, out: list, heads: list, strict: bool = False) -> int:
    """Append a record per primitive or alias from token ``i``, and its token index to ``heads``.

    The records are :class:`~daylum.rad.primitive.PrimitiveBuilder` and
    :class:`~daylum.rad.primitive.AliasBuilder` objects without their line, which the caller
    sets (from ``heads``) with :func:`~daylum.rad.primitive.finish`. Returns the index of the
    first token not consumed: ``len(toks)`` when all went well. ``strict``: the text holds
    ``_`` or non-ASCII characters, so every count and number is checked to be plain
    (``daylum.textfile.plain_number``; Python's ``int('1_0')`` is 10).

    Runs of primitives with the same argument counts (a mesh's triangles, a room's quads) are
    read column by column (:func:`_runs`), without the per-primitive loop.
    """
    n = len(toks)
    append = out.append
    head = heads.append
    # modifier and type words repeat: one string each instead of one per primitive
    names: dict[str, str] = {}
    name = names.setdefault
    counts = _COUNTS
    count = counts.__getitem__
    size = retry = 0  # tokens of the previous primitive; first token of the next run attempt
    try:
        while i < n:
            typ = toks[i + 1]
            if typ == "alias":
                if i + 3 >= n:
                    return i
                append(AliasBuilder(name(toks[i], toks[i]), toks[i + 2], toks[i + 3]))
                head(i)
                i += 4
                continue
            t = toks[i + 3]
            j = i + 4 + (count(t) if t in counts else int(t))
            t = toks[j]
            ni = count(t) if t in counts else int(t)
            k = j + 1 + ni
            t = toks[k]
            nr = count(t) if t in counts else int(t)
            e = k + 1 + nr
            if e > n or j < i + 4 or ni < 0 or nr < 0:
                return i
            if e - i == size and not strict and i >= retry:
                got = _runs(toks, i, e - i, (j - i - 4, ni, nr), out, heads, name)
                if got:
                    i += got
                    continue
                retry = i + 16 * size  # not a run: no new attempt for 16 primitives
            size = e - i
            if strict and not all(map(plain_number, (toks[i + 3], toks[j], toks[k],
                                                      *toks[j + 1:k], *toks[k + 1:e]))):
                return i
            r = tuple(map(float, toks[k + 1:e]))
            s = sum(r)
            if s - s != 0 and not all(map(math.isfinite, r)):  # nan/inf: explained below
                return i
            append(PrimitiveBuilder(name(toks[i], toks[i]), name(typ, typ), toks[i + 2],
                                    tuple(toks[i + 4:j]) if j > i + 4 else (),
                                    tuple(map(int, toks[j + 1:k])) if ni else (), r))
            head(i)
            i = e
    except (ValueError, IndexError):
        pass
    return i


RUN_MIN, RUN_MAX = 16, 4096  # primitives read as one block, at least / at most


def _runs(toks: list[str], i: int, size: int, counts: tuple[int, int, int], out: list,
          heads: list, name) -> int:
    """Read blocks of primitives of ``size`` tokens with the argument ``counts`` of the one at
    ``i``; return the tokens read (0: not even RUN_MIN such primitives, or one of them is not
    plain: the primitive loop reads them one by one and finds the exact problem)."""
    n = len(toks)
    start = i
    m = RUN_MIN
    while True:
        m = min(m, (n - i) // size)
        if m < RUN_MIN or not _block(toks, i, size, m, counts, out, name):
            if m > RUN_MIN:
                m //= 4
                continue
            break
        heads.extend(range(i, i + m * size, size))
        i += m * size
        m = min(2 * m, RUN_MAX)
    return i - start


def _block(toks: list[str], i: int, size: int, m: int, counts: tuple[int, int, int],
           out: list, name) -> bool:
    """Append the ``m`` primitives from token ``i`` if all have ``counts`` and read cleanly."""
    ns, ni, nr = counts
    stop = i + m * size
    j = i + 4 + ns
    k = j + 1 + ni
    for at in (i + 3, j, k):
        col = toks[at:stop:size]
        if col.count(col[0]) != m:
            return False
    types = toks[i + 1:stop:size]
    if "alias" in types:
        return False
    try:
        cols = [list(map(float, toks[a:stop:size])) for a in range(k + 1, k + 1 + nr)]
        icols = [list(map(int, toks[a:stop:size])) for a in range(j + 1, k)]
    except ValueError:
        return False
    for c in cols:
        s = sum(c)
        if s - s != 0 and not all(map(math.isfinite, c)):
            return False
    rargs = zip(*cols) if nr else repeat((), m)
    iargs = zip(*icols) if ni else repeat((), m)
    sargs = zip(*[toks[a:stop:size] for a in range(i + 4, j)]) if ns else repeat((), m)
    mods = toks[i:stop:size]
    out.extend(map(PrimitiveBuilder, map(name, mods, mods), map(name, types, types),
                   toks[i + 2:stop:size], sargs, iargs, rargs))
    return True


_WORD = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
QUOTE = 24  # characters of a word quoted in a message at most (never a file's whole text)


def _q(word: str) -> str:
    """``word`` shortened for a message."""
    return word if len(word) <= QUOTE else word[:QUOTE - 3] + "..."


def _count(tok: str, what: str, typ: str, ident: str) -> int:
    try:
        if not plain_number(tok):
            raise ValueError(tok)
        n = int(tok)
    except ValueError:
        raise SceneError(f"{typ} '{ident}': expected the number of {what}, "
                         f"got '{_q(tok)}'") from None
    if n < 0:
        raise SceneError(f"{typ} '{ident}': negative number of {what} ({n})")
    return n


def explain_failure(toks: list[str], i: int) -> SceneError:
    """The precise error of the primitive starting at token ``i`` (Incomplete at end of input)."""
    n = len(toks)
    if n - i >= 2 and not _WORD.fullmatch(toks[i + 1]):
        return SceneError("not scene text: a primitive starts 'modifier type identifier' and "
                          "the type here is not a word (is this a Radiance scene file?)")
    if n - i < 3:
        return Incomplete("incomplete primitive at end of input: expected 'modifier type "
                          "identifier' and its arguments")
    typ, ident = _q(toks[i + 1]), _q(toks[i + 2])
    if typ == "alias":
        return Incomplete(f"alias '{ident}' needs a reference after its identifier")
    i += 3
    try:
        if i >= n:
            return Incomplete(f"{typ} '{ident}': missing its string arguments")
        ns = _count(toks[i], "string arguments", typ, ident)
        i += 1 + ns
        if i >= n:
            return Incomplete(f"{typ} '{ident}': {ns} string arguments announced, input ends "
                              "before them and the integer and real arguments")
        ni = _count(toks[i], "integer arguments", typ, ident)
        block = toks[i + 1:i + 1 + ni]
        for t in block:
            try:
                int(t) if plain_number(t) else int("?")
            except ValueError:
                return SceneError(f"{typ} '{ident}': integer arguments must be whole numbers, "
                                  f"got '{_q(t)}'")
        i += 1 + ni
        if i >= n:
            return Incomplete(f"{typ} '{ident}': input ends before the number of real arguments")
        nr = _count(toks[i], "real arguments", typ, ident)
        block = toks[i + 1:i + 1 + nr]
        for t in block:
            try:
                v = to_float(t)
            except ValueError:
                return SceneError(f"{typ} '{ident}': real argument '{_q(t)}' is not a number")
            if not math.isfinite(v):
                return SceneError(f"{typ} '{ident}': real argument '{_q(t)}' is not a finite "
                                  "number")
        if len(block) < nr:
            return Incomplete(f"{typ} '{ident}': {nr} real arguments announced, only "
                              f"{len(block)} given before the end of input")
    except SceneError as e:
        return e
    return SceneError(f"{typ} '{ident}': cannot read this primitive")
