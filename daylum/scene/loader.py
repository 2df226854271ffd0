"""Build a Scene from scene files: bind modifiers, copy aliases, resolve files and instances.

Resolution is done once here: a modifier name binds to its most recent definition before the
use (later definitions never relink), ``void`` ends a chain, mixture references bind to the
last definitions in the scene (as Radiance resolves them at run time) and are checked for
loops. Every problem found is collected; they are raised together as SceneErrors.
"""

from __future__ import annotations

import difflib
import gc
import os
from collections.abc import Iterable
from pathlib import Path

from daylum.errors import DaylumError, SceneError
from daylum.rad.parser import parse_into, read_scene_text
from daylum.rad.primitive import Alias, Primitive
from daylum.rad.search import describe_search, find_file
from daylum.rad.transform import Transform
from daylum.rad.xform import recording_reads
from daylum.scene.checks import scene_warnings
from daylum.scene.model import Instance, Modifier, Scene, SurfaceBuilder
from daylum.scene.references import find_loops, raise_all
from daylum.scene.registry import TYPES, TypeSpec

_KIND_WORDS = {"cal": "function file", "data": "data file", "picture": "picture",
               "font": "font file", "text": "text file", "scene": "scene file",
               "mesh": "mesh file", "bsdf": "BSDF file"}


class _Loader:
    def __init__(self, allow_exec: bool, search_path: Iterable[os.PathLike | str] | None):
        self.allow_exec = allow_exec
        self.extra = [Path(p) for p in (search_path or ())]
        self.errors: list[DaylumError] = []
        self.scene_cache: dict[str, Scene] = {}
        self.loading: list[str] = []
        self.roots: list[Path] = []

    def err(self, msg: str, prim) -> None:
        self.errors.append(SceneError(msg, prim.file, prim.line))

    # -- files -------------------------------------------------------------------------------
    def _dirs_for(self, prim) -> list[Path]:
        f = prim.file
        first = [] if f.startswith("<") else [Path(f).parent]
        return first + self.extra + self.roots

    def resolve_file(self, name: str, kind: str, prim) -> Path | None:
        dirs = self._dirs_for(prim)
        found = find_file(name, dirs)
        if found is not None:
            return found.absolute()
        if found is None:
            word = _KIND_WORDS.get(kind, "file")
            self.err(f"{prim.type} '{prim.id}': cannot find {word} '{name}' named in "
                     f"{prim.file} (looked in {describe_search(dirs)})", prim)
        return found

    # -- one scene -------------------------------------------------------------------------
    def read_records(self, paths: list[Path]) -> tuple[list, list[Path]]:
        records: list = []
        files: list[Path] = []
        for p in paths:
            try:
                text = read_scene_text(p)
            except SceneError as e:
                self.errors.append(e)
                continue
            files.append(p)

            with recording_reads() as read:  # xform argument files, comment-only files
                parse_into(text, str(p), records, self.errors, cwd=p.parent,
                           allow_exec=self.allow_exec)
            files.extend(read)
        return records, files

    def build(self, records: list, files: list[Path]) -> Scene:
        defs: dict[str, Modifier] = {}
        surfaces: list = []
        nsurf = 0
        surface_names = _SurfaceNames(surfaces)
        modifiers: list[Modifier] = []
        instances: list[Instance] = []
        late: list[tuple[Modifier, tuple[str, ...]]] = []
        info = _INFO
        missing = _MISSING
        defs["void"] = None  # looked up like any name; never redefined (see _define)
        for rec in records:
            if rec.__class__ is Alias:
                m = self.alias(rec, defs, surface_names, len(modifiers), late)
                if m is not None:
                    _define(defs, rec.id, m)
                    modifiers.append(m)
                continue
            typ = rec.type
            row = info.get(typ)
            if row is None:
                self.unknown_type(rec)
                # a stand-in, so that its users do not add "undefined modifier" errors
                _define(defs, rec.id, Modifier(rec, None, TypeSpec(typ, "material"), (), (), -1))
                continue
            spec, smin, smax, rmin, rmax, step, exact, kind = row
            nr = len(rec.rargs)
            ns = len(rec.sargs)
            if (ns < smin or ns > smax or rec.iargs or nr < rmin or nr > rmax
                    or nr % step or (exact is not None and nr not in exact)) and \
                    not self.counts_ok(rec, spec):
                if kind != _SURFACE and kind != _INSTANCE:
                    # keep later uses from cascading into "undefined" errors
                    _define(defs, rec.id, Modifier(rec, None, spec, (), (), -1))
                continue
            mod = defs.get(rec.modifier, missing)
            if mod is missing:
                self.undefined(rec.modifier, rec, surface_names)
                continue
            if kind == _SURFACE:
                surfaces.append(SurfaceBuilder(rec, mod, nsurf))
                nsurf += 1
            elif kind == _SURFACE_FILES:
                surfaces.append(SurfaceBuilder(rec, mod, nsurf))
                nsurf += 1
                self.files_of(rec, spec)
                if spec.transform_at is not None:
                    try:
                        Transform.parse(rec.sargs[spec.transform_at:])
                    except SceneError as e:
                        self.err(f"{typ} '{rec.id}': {e.message}", rec)
            elif kind == _INSTANCE:
                inst = self.instance(rec, mod, len(instances))
                surface_names.add(rec.id)
                if inst is not None:
                    instances.append(inst)
            else:
                fl = self.files_of(rec, spec) if spec.file_args else ()
                m = Modifier(rec, mod, spec, fl, (), len(modifiers))
                self.bind_refs(m, spec, defs, late)
                _define(defs, rec.id, m)
                modifiers.append(m)
        del defs["void"]
        self.bind_late(late, defs)
        self.check_loops(modifiers)

        seen = set()
        allfiles = []
        for p in files + [Path(r.file) for r in _distinct_files(records)]:
            key = os.path.abspath(p)
            if key not in seen and not str(p).startswith("<"):
                seen.add(key)
                allfiles.append(p)
        for inst in instances:
            for p in inst.scene.files:
                key = os.path.abspath(p)
                if key not in seen:
                    seen.add(key)
                    allfiles.append(p)
        scene = Scene(tuple(surfaces), tuple(instances), tuple(modifiers), tuple(allfiles), ())
        object.__setattr__(scene, "warnings", tuple(scene_warnings(scene)))
        return scene

    # -- pieces ------------------------------------------------------------------------------
    def unknown_type(self, rec: Primitive) -> None:
        close = difflib.get_close_matches(rec.type, list(TYPES), n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        self.err(f"unknown primitive type '{rec.type}' for '{rec.id}'{hint}", rec)

    def counts_ok(self, rec: Primitive, spec: TypeSpec) -> bool:
        ok = True
        ns, nr = len(rec.sargs), len(rec.rargs)
        if not spec.sargs_ok(ns):
            self.err(f"{rec.type} '{rec.id}' needs {spec.describe_sargs()} string arguments "
                     f"({' '.join(spec.sarg_names) or 'none'}), got {ns}", rec)
            ok = False
        if rec.iargs:
            self.err(f"{rec.type} '{rec.id}' needs 0 integer arguments, got {len(rec.iargs)}",
                     rec)
            ok = False
        if not spec.rargs_ok(nr):
            self.err(f"{rec.type} '{rec.id}' needs {spec.describe_rargs()} real arguments, "
                     f"got {nr}", rec)
            ok = False
        return ok

    def undefined(self, name: str, rec, surface_names: set[str]) -> None:
        if name in surface_names:
            self.err(f"{rec.type} '{rec.id}': modifier '{name}' is a surface, not a material "
                     "or pattern", rec)
        else:
            self.err(f"{rec.type} '{rec.id}': undefined modifier '{name}' (not defined before "
                     "this line)", rec)

    def files_of(self, rec: Primitive, spec: TypeSpec) -> tuple[Path | None, ...]:
        out = []
        for i, kind in zip(spec.file_args, spec.file_kinds):
            if i >= len(rec.sargs) or rec.sargs[i] == ".":
                out.append(None)
                continue
            out.append(self.resolve_file(rec.sargs[i], kind, rec))
        return tuple(out)

    def bind_refs(self, m: Modifier, spec: TypeSpec, defs: dict, late: list) -> None:
        if spec.name == "mist":  # names light-source surfaces, not modifiers (as Radiance)
            return
        idx = spec.ref_indices(len(m.prim.sargs))
        if not idx:
            if spec.name in ("illum", "mirror"):
                object.__setattr__(m, "refs", (None,))  # no alternate material: void
            return
        names = tuple(m.prim.sargs[i] for i in idx)
        if spec.ref_scope == "last":
            late.append((m, names))
            return
        self._bind(m, names, defs, "defined before it")

    def bind_late(self, late: list, defs: dict) -> None:
        for m, names in late:
            self._bind(m, names, defs, "defined anywhere in the scene")

    def _bind(self, m: Modifier, names, defs: dict, where: str) -> None:
        """m.refs: the modifiers named (None for void); an error if one is not ``where``."""
        refs = []
        for n in names:
            if n == "void":
                refs.append(None)
                continue
            if n == "inherit" and m.prim.type == "WGMDfunc":  # the material's own modifier
                refs.append(m.modifier)
                continue
            r = defs.get(n)
            if r is None:
                self.err(f"{m.prim.type} '{m.prim.id}' names modifier '{n}', which is not "
                         f"{where}", m.prim)
            refs.append(r)
        object.__setattr__(m, "refs", tuple(refs))

    def alias(self, rec: Alias, defs: dict, surface_names: set, index: int, late: list
              ) -> Modifier | None:
        ref = defs.get(rec.reference)
        if ref is None:
            if rec.reference in surface_names:
                self.err(f"alias '{rec.id}': '{rec.reference}' is a surface, and surfaces "
                         "cannot be aliased", rec)
            else:
                self.err(f"alias '{rec.id}': reference '{rec.reference}' is not defined before "
                         "this line", rec)
            return None
        if rec.modifier == "inherit":
            mod, mname = ref.modifier, ref.prim.modifier
        elif rec.modifier == "void":
            mod, mname = None, "void"
        else:
            mod = defs.get(rec.modifier)
            mname = rec.modifier
            if mod is None:
                self.undefined(rec.modifier, _AliasView(rec), surface_names)
                return None
        p = ref.prim
        prim = Primitive(mname, p.type, rec.id, p.sargs, p.iargs, p.rargs, rec.file, rec.line)
        m = Modifier(prim, mod, ref.spec, ref.files, (), index)
        object.__setattr__(m, "_alias_of", ref)
        if ref.index < 0:
            return m
        self.bind_refs(m, ref.spec, defs, late)
        return m

    def instance(self, rec: Primitive, mod: Modifier | None, index: int) -> Instance | None:
        try:
            t = Transform.parse(rec.sargs[1:], file=rec.file, line=rec.line)
        except SceneError as e:
            self.err(f"instance '{rec.id}': {e.message}", rec)
            return None
        path = self.resolve_file(rec.sargs[0], "scene", rec)
        if path is None:
            return None
        sub = self.sub_scene(path, rec)
        if sub is None:
            return None
        return Instance(rec, mod, sub, t, index)

    def sub_scene(self, path: Path, rec: Primitive) -> Scene | None:
        key = os.path.realpath(path)
        if key in self.scene_cache:
            return self.scene_cache[key]
        if key in self.loading:
            self.err(f"instance '{rec.id}': '{path}' includes itself through instances", rec)
            return None
        if len(self.loading) >= 64:
            self.err(f"instance '{rec.id}': instances nested more than 64 deep", rec)
            return None
        try:
            text = read_scene_text(path, f"{rec.file}:{rec.line}")
        except SceneError as e:
            self.err(f"instance '{rec.id}': {e.message}", rec)
            return None
        self.loading.append(key)
        records: list = []
        parse_into(text, str(path), records, self.errors, cwd=path.parent,
                   allow_exec=self.allow_exec)
        scene = self.build(records, [path])
        self.loading.pop()
        self.scene_cache[key] = scene
        return scene

    def check_loops(self, modifiers: list[Modifier]) -> None:
        for m, msg in find_loops(modifiers):
            self.err(msg, m.prim)


class _SurfaceNames:
    """Membership test over surface names, computed only when an error message needs it."""

    def __init__(self, surfaces: list):
        self.surfaces = surfaces
        self.extra: set[str] = set()

    def add(self, name: str) -> None:
        self.extra.add(name)

    def __contains__(self, name: str) -> bool:
        return name in self.extra or any(s.prim.id == name for s in self.surfaces)


class _AliasView:
    def __init__(self, rec: Alias):
        self.type, self.id, self.file, self.line = "alias", rec.id, rec.file, rec.line


_BIG = 1 << 62
_SURFACE, _SURFACE_FILES, _INSTANCE, _MODIFIER = range(4)
_MISSING = object()


def _kind(spec: TypeSpec) -> int:
    if spec.role == "instance":
        return _INSTANCE
    if spec.role == "surface":
        return _SURFACE_FILES if spec.file_args else _SURFACE
    return _MODIFIER


# type -> (spec, min/max string args, min/max real args, step, exact counts, kind)
_INFO = {n: (s, s.nsargs[0], _BIG if s.nsargs[1] is None else s.nsargs[1], s.nrargs[0],
             _BIG if s.nrargs[1] is None else s.nrargs[1], s.rargs_step,
             None if s.rargs_exact is None else frozenset(s.rargs_exact), _kind(s))
         for n, s in TYPES.items()}


def _define(defs: dict, name: str, m: Modifier) -> None:
    """Record a definition; a modifier named "void" can never be used, as in Radiance."""
    if name != "void":
        defs[name] = m


def _distinct_files(records: list):
    seen = set()
    for r in records:
        if r.file not in seen:
            seen.add(r.file)
            yield r


def load(*paths: str | os.PathLike, allow_exec: bool = False,
         search_path: Iterable[str | os.PathLike] | None = None) -> Scene:
    """Parse and resolve scene files (read in order, as one scene) into a Scene.

    ``allow_exec`` lets ``!`` commands that are not built in run through the shell;
    ``search_path`` adds folders searched for named files after the naming file's folder.
    Raises SceneError (one problem) or SceneErrors (several; also a MultipleErrors), each
    with file:line.
    """
    if not paths:
        raise SceneError("no scene files given")
    ld = _Loader(allow_exec, search_path)
    plist = [Path(p) for p in paths]
    ld.roots = []
    for p in plist:
        if p.parent not in ld.roots:
            ld.roots.append(p.parent)
    for p in plist:
        if not p.is_file():
            ld.errors.append(SceneError(f"scene file '{p}' does not exist" if not p.exists()
                                        else f"'{p}' is not a file"))
    if ld.errors:
        raise_all(ld.errors)
    # Many small objects and no cycles: the cyclic garbage collector only costs time here.
    was_enabled = gc.isenabled()
    if was_enabled:
        gc.collect()  # so that no garbage made before the load is frozen below (cheap: the
        #               objects frozen by earlier loads are not scanned again)
    gc.disable()
    try:
        records, files = ld.read_records(plist)
        scene = ld.build(records, files)
    finally:
        if was_enabled:
            # The scene lives as long as the caller needs it: keep later collections from
            # scanning its millions of objects again and again.
            gc.freeze()
            gc.enable()
    if ld.errors:
        raise_all(ld.errors)
    return scene


def load_text(text: str, file: str = "<string>", *, cwd: str | os.PathLike | None = None,
              allow_exec: bool = False) -> Scene:
    """Resolve scene text (tests, generated scenes); files resolve from ``cwd``."""
    ld = _Loader(allow_exec, None)
    base = Path(cwd) if cwd is not None else Path.cwd()
    ld.roots = [base]
    records: list = []
    parse_into(text, file, records, ld.errors, cwd=base, allow_exec=allow_exec)
    scene = ld.build(records, [])
    if ld.errors:
        raise_all(ld.errors)
    return scene
