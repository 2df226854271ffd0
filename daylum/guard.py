"""How a daylum command ends: one exit policy for every command of the CLI.

* a :class:`daylum.errors.DaylumError` prints its one line (``file:line: what``, or
  ``daylum COMMAND: what`` when no file is at fault), exit 2;
* Ctrl-C (SIGINT) prints ``daylum: interrupted``, exit 130 (pools stop their workers at
  once, see ``daylum.drivers.pool``; outputs are atomic, so the old output stays intact);
* a closed pipe (``daylum grid ... | head -1``) ends quietly with 141, the status a
  program killed by SIGPIPE has in the shell;
* an operating-system error (full disk, missing file, no permission) prints
  ``name: what``, exit 2;
* input nested beyond what the parsers accept or too large for memory is exit 2 with a
  message, never a traceback;
* numpy's floating-point RuntimeWarnings are not shown: values that matter are checked
  for finiteness where they enter the tracer (``daylum.finite``).
"""

from __future__ import annotations

import errno
import os
import sys
import warnings

from daylum.fileio import describe_oserror
from daylum.textfile import ENCODING, ERRORS


def _quiet_stdout() -> None:
    """Point standard output at the null device so the exit-time flush cannot fail again."""
    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, sys.stdout.fileno())
        os.close(fd)
    except (OSError, ValueError, AttributeError):
        pass


def _text_streams() -> None:
    """Standard input, output and error follow the text rule of daylum.textfile (exact
    bytes: a latin-1 name in a message is the byte of the file)."""

    for stream in (sys.stdin, sys.stdout, sys.stderr):
        try:
            stream.reconfigure(encoding=ENCODING, errors=ERRORS)
        except (AttributeError, ValueError, OSError):
            pass


def _flush_stdout() -> None:
    if sys.stdout is not None:
        sys.stdout.flush()


def _located(err, command: str | None) -> str:
    """The error's text; one that names no file is prefixed with the command it stopped."""
    text = str(err)
    if getattr(err, "file", None) is None and not hasattr(err, "errors") and command \
            and not text.startswith("daylum"):
        return f"daylum {command}: {text}"
    return text


def guarded(run, error_type, command: str | None = None) -> int:
    """Run ``run()`` (a command) and turn how it ends into an exit status (see the module).

    ``command``: its name, the location of errors that name no file (``daylum grid: ...``).
    """
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    _text_streams()
    try:
        import numpy as np

        np.seterr(all="ignore")
    except ImportError:
        pass
    try:
        status = int(run() or 0)
        _flush_stdout()
        return status
    except error_type as err:
        _flush_quietly()
        print(_located(err, command), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("daylum: interrupted", file=sys.stderr)
        _quiet_stdout()
        return 130
    except BrokenPipeError:
        _quiet_stdout()
        return 141
    except OSError as err:
        if err.errno == errno.EPIPE:
            _quiet_stdout()
            return 141

        name = err.filename if err.filename is not None else None
        if name is None and err.errno == errno.ENOSPC:
            name = "standard output"
        print(f"daylum: {describe_oserror(err, name)}", file=sys.stderr)
        _quiet_stdout()
        return 2
    except UnicodeError as err:  # text that is not in the one text rule: a bug, said briefly
        print(f"daylum {command or ''}: cannot convert text ({err.reason})".replace("  ", " "),
              file=sys.stderr)
        return 2
    except RecursionError:
        print("daylum: input nested too deeply to read", file=sys.stderr)
        return 2
    except MemoryError:
        print("daylum: not enough memory for this input", file=sys.stderr)
        return 2


def _flush_quietly() -> None:
    try:
        _flush_stdout()
    except BrokenPipeError:
        _quiet_stdout()
    except OSError:
        _quiet_stdout()
