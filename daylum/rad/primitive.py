"""Records of the scene language: a primitive and an alias, each with the file:line it came from."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Primitive:
    """One ``modifier type identifier`` primitive with its three argument blocks."""

    modifier: str                 # name of the modifier, or "void"
    type: str                     # e.g. "plastic", "polygon"
    id: str
    sargs: tuple[str, ...]
    iargs: tuple[int, ...]        # always () in practice, kept for fidelity
    rargs: tuple[float, ...]
    file: str                     # file the primitive was read from (or the file of the ! command)
    line: int                     # 1-based line of the "modifier type id" header

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}"


@dataclass(frozen=True, slots=True)
class Alias:
    """``modifier alias identifier reference``: type and arguments copied from ``reference``."""

    modifier: str                 # may be "inherit"
    id: str
    reference: str
    file: str
    line: int

    type = "alias"

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}"


class PrimitiveBuilder:
    """A Primitive under construction for the parser: every field but the line, mutable.

    :func:`finish` sets the line and turns it into a genuine, frozen :class:`Primitive` (same
    slots, class swapped). This skips the frozen dataclass ``__init__`` (eight
    ``object.__setattr__`` calls), which dominated the time of building records for large
    scenes, and lets the parser find the lines of all headers in one numpy pass afterwards.
    """

    __slots__ = Primitive.__slots__
    record = Primitive

    def __init__(self, modifier, type, id, sargs, iargs, rargs):  # noqa: A002
        self.modifier = modifier
        self.type = type
        self.id = id
        self.sargs = sargs
        self.iargs = iargs
        self.rargs = rargs


class AliasBuilder:
    """An Alias under construction (see :class:`PrimitiveBuilder`)."""

    __slots__ = Alias.__slots__
    record = Alias

    def __init__(self, modifier, id, reference):  # noqa: A002
        self.modifier = modifier
        self.id = id
        self.reference = reference


def finish(built: list, file: str, lines: list[int], out: list) -> None:
    """Give each builder of ``built`` its file and line and append it to ``out`` as the frozen
    record it stands for (``lines[i]`` is the line of ``built[i]``)."""
    append = out.append
    for rec, line in zip(built, lines):
        rec.file = file
        rec.line = line
        rec.__class__ = rec.record
        append(rec)
