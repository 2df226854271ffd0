"""In-process ``xform``: transform, rename and replicate scene primitives.

Usage as in Radiance: ``xform [-c|-e] [-I] [-n name] [-m mod] [-f argfile] [transform]
[-a N transform ...] [-i N transform] file ...``. Transformed primitives keep the file:line
they were written at. Array elements are named ``name.K`` (``aK`` without -n), one level per
``-a``, as Radiance does.
"""

from __future__ import annotations

import contextlib
import shlex
from pathlib import Path

import numpy as np

from daylum.errors import DaylumError, SceneError
from daylum.rad.parser import SceneErrors, parse_into, raise_errors, read_scene_text
from daylum.rad.primitive import Alias, Primitive
from daylum.rad.search import describe_search, find_file
from daylum.rad.transform import Transform
from daylum.textfile import read_text as _read_text

# Primitive types that are surfaces (take -n and -m); everything else is a modifier.
SURFACES = frozenset("source sphere bubble polygon cone cup cylinder tube ring instance "
                     "mesh".split())
_INVERTED = {"sphere": "bubble", "bubble": "sphere", "cone": "cup", "cup": "cone",
             "cylinder": "tube", "tube": "cylinder"}
# Types whose string arguments end in a transform that xform extends.
XFORM_SARGS = frozenset(
    "plastic2 trans2 metal2 ashik2 plasfunc metfunc transfunc BRTDfunc plasdata metdata "
    "transdata prism1 prism2 direct1 texfunc texdata colorfunc brightfunc colordata brightdata "
    "colorpict mixfunc mixdata mixpict BSDF aBSDF WGMDfunc specfunc specdata specpict "
    "instance mesh".split())
_TEXT = frozenset(("colortext", "brighttext", "mixtext"))
_XF_WORDS = {"-a": 1, "-t": 3, "-rx": 1, "-ry": 1, "-rz": 1, "-s": 1, "-i": 1, "-mx": 0,
             "-my": 0, "-mz": 0}


def _f(a: np.ndarray) -> tuple[float, ...]:
    return tuple(a.ravel().tolist())


def _points(t: Transform, r: tuple, start: int, count: int) -> np.ndarray:
    return t.apply_points(np.asarray(r[start:start + 3 * count], dtype=np.float64).reshape(-1, 3))


def _vec(t: Transform, r: tuple, start: int) -> np.ndarray:
    return t.apply_vectors(np.asarray(r[start:start + 3], dtype=np.float64))


def _xf_sargs(args: tuple[str, ...]) -> tuple[str, ...]:
    return args if args[:1] == ("-i",) else ("-i", "1") + args


def transform_primitive(p: Primitive, t: Transform, *, invert: bool = False,
                        prefix: str | None = None, newmod: str | None = None) -> Primitive:
    """One primitive transformed as xform does (bad argument counts are passed through)."""
    typ, r, s = p.type, p.rargs, p.sargs
    mod, ident = p.modifier, p.id
    if typ in SURFACES:
        if newmod is not None:
            mod = newmod
        if prefix:
            ident = f"{prefix}.{ident}"
    try:
        if typ == "polygon" and len(r) % 3 == 0:
            pts = _points(t, r, 0, len(r) // 3)
            if invert != t.mirrored:
                pts = pts[::-1]
            r = _f(pts)
        elif typ in ("sphere", "bubble") and len(r) == 4:
            r = _f(_points(t, r, 0, 1)) + (r[3] * t.scale,)
            typ = _INVERTED[typ] if invert else typ
        elif typ in ("cone", "cup") and len(r) == 8:
            r = _f(_points(t, r, 0, 2)) + (r[6] * t.scale, r[7] * t.scale)
            typ = _INVERTED[typ] if invert else typ
        elif typ in ("cylinder", "tube") and len(r) == 7:
            r = _f(_points(t, r, 0, 2)) + (r[6] * t.scale,)
            typ = _INVERTED[typ] if invert else typ
        elif typ == "ring" and len(r) == 8:
            d = _vec(t, r, 3)
            r = _f(_points(t, r, 0, 1)) + _f(-d if invert else d) + (r[6] * t.scale,
                                                                        r[7] * t.scale)
        elif typ == "source" and len(r) == 4:
            r = _f(_vec(t, r, 0)) + (r[3],)
        elif typ == "spotlight" and len(r) == 7:
            r = r[:4] + _f(_vec(t, r, 4))
        elif typ == "mist" and len(r) >= 3:  # extinction is per unit length
            r = tuple(x / t.scale for x in r[:3]) + r[3:]
        elif typ == "glow" and len(r) == 4:
            r = r[:3] + (r[3] * t.scale,)
        elif typ in _TEXT and len(r) >= 9:
            r = (_f(_points(t, r, 0, 1)) + _f(_vec(t, r, 3)) + _f(_vec(t, r, 6))) + r[9:]
    except (ValueError, TypeError):
        pass
    if typ in XFORM_SARGS and t.args:
        s = s + _xf_sargs(t.args)
    return Primitive(mod, typ, ident, s, p.iargs, r, p.file, p.line)


def _transform_all(recs: list, t: Transform, invert: bool, prefix: str | None,
                   newmod: str | None) -> list:
    out = []
    for rec in recs:
        if isinstance(rec, Alias):
            out.append(rec)
        else:
            out.append(transform_primitive(rec, t, invert=invert, prefix=prefix, newmod=newmod))
    return out


_READS: list | None = None  # files read by xform while a loader records them


def note_read(path) -> None:
    """Record a file xform read (argument files and files without primitives included), so
    that the scene's file list, and the cluster package made from it, holds it."""
    if _READS is not None:
        _READS.append(Path(path).absolute())


@contextlib.contextmanager
def recording_reads():
    """``with recording_reads() as files:`` the files xform reads inside the block."""
    global _READS
    outer, _READS = _READS, []
    try:
        yield _READS
    finally:
        got, _READS = _READS, outer
        if outer is not None:
            outer.extend(got)


# Copies one -a may make: each costs about half a millisecond, so -a 1e9 (ten bytes of scene
# text) would run for days; 100,000 copies take about a minute.
MAX_ARRAY = 100_000

_FILE_CACHE: dict | None = None  # parsed files during one top-level xform (arrays, -f)


def _load_file(name: str, cwd: Path, expand: bool, allow_exec: bool, file: str, line: int,
               depth: int) -> list:

    path = find_file(name, [cwd])
    if path is None:
        raise SceneError(f"xform: cannot find scene file '{name}' (searched "
                         f"{describe_search([cwd])})", file, line)
    note_read(path)
    key = (str(path.absolute()), expand, str(cwd))
    if _FILE_CACHE is not None and key in _FILE_CACHE:
        return _FILE_CACHE[key]
    text = read_scene_text(path, file)
    recs: list = []
    errs: list = []
    parse_into(text, str(path), recs, errs, cwd=path.parent if expand else cwd,
               allow_exec=allow_exec, depth=depth + 1)
    raise_errors(errs)
    if _FILE_CACHE is not None:
        _FILE_CACHE[key] = recs
    return recs


def _split_options(argv: list[str]):
    """Initial options (-c -e -I -n -m -f) then the transform+array arguments then files."""
    opts = {"expand": True, "invert": False, "name": None, "mod": None}
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "-c":
            opts["expand"] = False
        elif a == "-e":
            opts["expand"] = True
        elif a == "-I":
            opts["invert"] = True
        elif a in ("-n", "-m", "-f"):
            if i + 1 >= len(argv):
                raise SceneError(f"xform: option {a} needs a value")
            if a == "-f":
                return opts, i, ("-f", argv[i + 1])
            if a == "-n" and opts["name"]:  # a second -n nests, as in Radiance
                opts["name"] = f"{opts['name']}.{argv[i + 1]}"
            else:
                opts["name" if a == "-n" else "mod"] = argv[i + 1]
            i += 1
        else:
            break
        i += 1
    return opts, i, None


def _xform(argv: list[str], cwd: Path, allow_exec: bool, stdin: list | None, file: str,
           line: int, depth: int) -> list:
    opts, i, fopt = _split_options(argv)
    if fopt is not None:
        return _argfile(argv, i, fopt[1], cwd, allow_exec, stdin, file, line, depth)
    rest = argv[i:]
    # Transform and array arguments run up to the first word that is not one of them.
    j = 0
    arr_at = None
    while j < len(rest):
        w = rest[j]
        if w in _XF_WORDS:
            k = _XF_WORDS[w]
            if j + k >= len(rest) + (k == 0):
                raise SceneError(f"xform: transform option {w} needs {k} value"
                                 f"{'s' if k > 1 else ''}")
            if w == "-a" and arr_at is None:
                arr_at = j
            j += 1 + k
        elif w in ("-n", "-m", "-c", "-e", "-I", "-f"):
            raise SceneError(f"xform: option {w} must come before the transform options")
        elif w.startswith("-") and len(w) > 1 and not _isnum(w):
            raise SceneError(f"xform: unknown option '{w}'")
        else:
            break
    xf_args, files = rest[:j], rest[j:]
    if arr_at is not None:
        try:
            count = int(xf_args[arr_at + 1])
        except (ValueError, IndexError):
            raise SceneError("xform: -a needs a whole number of copies") from None
        if count < 0:
            raise SceneError(f"xform: -a needs a count of 0 or more, got {count}")
        if count > MAX_ARRAY:
            raise SceneError(f"xform: -a {count} is more than {MAX_ARRAY:,} copies (give the "
                             "geometry as an instance, or several arrays)")
        out: list = []
        for k in range(count):
            name = f"{opts['name']}.{k}" if opts["name"] else f"a{k}"
            sub = ["-n", name]
            if not opts["expand"]:
                sub.append("-c")
            if opts["invert"]:
                sub.append("-I")
            if opts["mod"] is not None:
                sub += ["-m", opts["mod"]]
            sub += xf_args[:arr_at] + ["-i", str(k)] + xf_args[arr_at + 2:] + files
            out.extend(_xform(sub, cwd, allow_exec, stdin, file, line, depth))
        return out
    t = Transform.parse(xf_args)
    if files:
        recs: list = []
        errs: list = []
        for name in files:
            try:
                recs.extend(_load_file(name, cwd, opts["expand"], allow_exec, file, line, depth))
            except DaylumError as e:
                errs.append(e)
        if errs:
            raise errs[0] if len(errs) == 1 else _errors(errs)
    elif stdin is not None:
        recs = stdin
    else:
        raise SceneError("xform without a file reads its standard input, which a scene file "
                         "cannot give it: name the file to transform")
    return _transform_all(recs, t, opts["invert"], opts["name"], opts["mod"])


def _errors(errs):

    return SceneErrors(errs)


def _isnum(w: str) -> bool:
    try:
        float(w)
    except ValueError:
        return False
    return True


def _argfile(argv, at, name, cwd, allow_exec, stdin, file, line, depth) -> list:
    """``-f file``: one logically separate xform per line, named NAME.K (or iK) as Radiance."""

    path = find_file(name, [cwd]) if name else None
    if path is None:
        raise SceneError(f"xform: cannot find the argument file '{name}' of -f")
    opts, _, _ = _split_options(argv[:at])
    head = (["-c"] if not opts["expand"] else []) + (["-I"] if opts["invert"] else [])
    if opts["mod"] is not None:
        head += ["-m", opts["mod"]]
    note_read(path)
    key = str(path.resolve())
    if key in _ARGFILES:
        raise SceneError(f"xform: the argument file '{name}' of -f includes itself")
    _ARGFILES.add(key)
    try:
        return _argfile_lines(path, head, opts, argv, at, cwd, allow_exec, stdin, file, line,
                              depth)
    finally:
        _ARGFILES.discard(key)


_ARGFILES: set[str] = set()  # argument files being read (a file naming itself is an error)


def _argfile_lines(path, head, opts, argv, at, cwd, allow_exec, stdin, file, line,
                   depth) -> list:
    out: list = []
    k = 0
    for raw in _read_text(path).splitlines():
        try:
            words = shlex.split(raw) if raw.strip() else []
        except ValueError:
            raise SceneError(f"xform: cannot split line {k + 1} of {path.name}: unbalanced "
                             "quote") from None
        if not words or words[0].startswith("#"):
            continue
        if words[0] in ("!xform", "xform"):
            words = words[1:]
        if opts["name"]:
            words = ["-n", f"{opts['name']}.{k}"] + words
        elif len(words) > 1 and words[0] == "-n":
            words = ["-n", f"{words[1]}.{k}"] + words[2:]
        else:
            words = ["-n", f"i{k}"] + words
        out.extend(_xform(head + words + argv[at + 2:], cwd, allow_exec, stdin, file, line,
                          depth))
        k += 1
    return out


def xform(argv: list[str], cwd: Path, *, allow_exec: bool = False, stdin: list | None = None,
          file: str | None = None, line: int | None = None, depth: int = 0) -> list:
    """Records of ``xform argv`` (arguments without the command name) run in ``cwd``."""
    global _FILE_CACHE
    outer = _FILE_CACHE is None
    if outer:
        _FILE_CACHE = {}
    try:
        return _xform(list(argv), Path(cwd), allow_exec, stdin, file or "<xform>", line or 0,
                      depth)
    except SceneError as e:
        if e.file is None:
            e.file, e.line = file, line
        raise
    finally:
        if outer:
            _FILE_CACHE = None


xform.daylum_records = True
