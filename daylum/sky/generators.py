"""``!gensky`` and ``!gendaylit`` in scene files, run in-process (daylum.rad.commands registry).

Each has the generator signature ``fn(argv, cwd) -> str``: ``argv`` without the command name,
the result is the same scene text the Radiance tool prints. Bad arguments raise SceneError;
the tools' warnings (sun too close to the zenith, night-time error sky) go to stderr.
"""

from __future__ import annotations

from pathlib import Path

from daylum.errors import SceneError, UsageError
from daylum.sky.gendaylit import gendaylit_text
from daylum.sky.gensky import gensky_text


def gensky(argv: list[str], cwd: Path | None = None) -> str:
    """Scene text of ``gensky ARGV`` (CIE clear, overcast, uniform, intermediate skies)."""
    try:
        return gensky_text(list(argv))
    except UsageError as e:
        raise SceneError(e.message) from None


def gendaylit(argv: list[str], cwd: Path | None = None) -> str:
    """Scene text of ``gendaylit ARGV`` (Perez all-weather sky)."""
    try:
        return gendaylit_text(list(argv))
    except UsageError as e:
        raise SceneError(e.message) from None
