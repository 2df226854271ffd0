"""A scene as its resolved files, keyed by content hash, and its rebuild on another machine.

The driver packs every file the loaded scene resolved (scene files, files read by ``!xform``,
instance sub-scenes, function/data/picture/font files, mesh .obj files) with the folders the
driver searched, so a worker with no shared file system can rebuild the same Scene. On the
worker the files are written under a private folder (``<root>/f/<absolute driver path>``) and
loaded from there with the driver's search order; the rebuild is then checked: it must
resolve exactly the shipped files and give the same numbers of surfaces, modifiers and
instances, else a DaylumError says what differs.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import platform
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import daylum.scene
from daylum.core.version import __version__
from daylum.errors import DaylumError
from daylum.rad.search import LIB_DIR
from daylum.scene.meshnames import mesh_file


@dataclass(frozen=True, eq=False)
class ScenePackage:
    """A scene's files and the way to load them again.

    key : sha256 (hex) of the manifest below (same files and contents, same software ->
        same key).
    top : absolute driver paths of the scene files given to ``daylum.scene.load``, in order.
    files : (absolute driver path, sha256 of its contents) for every resolved file, sorted.
    search : absolute driver folders searched after the naming file's folder, in order
        (load's search_path, the top files' folders, DAYLUM_PATH, RAYPATH, daylum/lib).
    allow_exec : the scene was loaded with ``allow_exec`` (external ``!`` commands re-run).
    counts : (surfaces, modifiers, instances) of the driver's scene, to check the rebuild.
    software : versions that must match on workers for bit-identical numbers.
    raw_bytes : total size of the files, uncompressed.
    blobs : sha256 -> zlib-compressed contents (one entry per distinct content).
    links : (driver path of a symlink, real driver path it resolves to) for every symlink on
        the way to a shipped file or searched folder, so the worker's folder resolves names
        exactly as the driver's OS did (``link/../c/x.rad`` goes where ``link`` points).

    ``top`` and ``search`` are absolute but not normalised (``..`` is resolved by the OS after
    the symlinks, never lexically); ``files`` are real paths (no symlink, no ``..``).
    """

    key: str
    top: tuple[str, ...]
    files: tuple[tuple[str, str], ...]
    search: tuple[str, ...]
    allow_exec: bool
    counts: tuple[int, int, int]
    software: dict
    raw_bytes: int
    blobs: dict = field(repr=False)
    links: tuple[tuple[str, str], ...] = ()

    @property
    def nbytes(self) -> int:
        """Compressed size of the contents (what travels to each worker)."""
        return sum(len(b) for b in self.blobs.values())


@functools.lru_cache(maxsize=1)
def source_hash() -> str:
    """sha256 (first 16 hex) of the daylum sources and library files that compute numbers
    (all but the driver-side commands, outputs, falsecolour and reports), as installed."""
    root = Path(__file__).resolve().parents[1]  # the installed daylum package
    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(root)
        if p.suffix in (".py", ".cal", ".dat", ".fnt") and "__pycache__" not in rel.parts \
                and rel.parts[0] not in _DRIVER_ONLY:
            h.update(str(rel).encode() + b"\0" + p.read_bytes())
    return h.hexdigest()[:16]


_DRIVER_ONLY = ("commands", "results", "viz", "report", "cli.py")


def software() -> dict:
    """What decides the numbers: Python, numpy, embreex, daylum version and its sources."""
    import numpy


    try:
        import embreex

        emb = getattr(embreex, "__version__", "?")
    except ImportError:  # pragma: no cover - embreex is a dependency
        emb = None
    return {"python": platform.python_version(), "numpy": numpy.__version__,
            "embreex": emb, "daylum": __version__, "daylum sources": source_hash(),
            "machine": platform.machine()}


def resolved_files(scene) -> list[str]:
    """Absolute paths of every file the scene (and its instance sub-scenes) resolves."""
    out: dict[str, None] = {}
    seen: set[int] = set()

    def add(p) -> None:
        if p is not None and not str(p).startswith("<"):
            out.setdefault(absolute(p), None)

    def walk(sc) -> None:
        if id(sc) in seen:
            return
        seen.add(id(sc))
        for p in sc.files:
            add(p)
        for m in sc.modifiers:
            for p in m.files:
                add(p)
        for s in sc.surfaces:
            if s.prim.type == "mesh" and s.prim.sargs:
                add(_mesh_file(s.prim, sc))
        for inst in sc.instances:
            walk(inst.scene)

    walk(scene)
    return list(out)


def absolute(p) -> str:
    """``p`` made absolute without normalising it: ``a/link/../b`` keeps its ``..``, which the
    OS resolves after following ``link`` (os.path.abspath would drop ``link/..``)."""
    p = os.fspath(p)
    return p if os.path.isabs(p) else os.path.join(os.getcwd(), p)


def symlinks_on(path: str) -> list[tuple[str, str]]:
    """(symlink, its real target) met while the OS resolves ``path`` (absolute), in order."""
    out = []
    cur = os.sep
    for comp in path.split(os.sep):
        if comp in ("", "."):
            continue
        if comp == "..":
            cur = os.path.dirname(cur)
            continue
        nxt = os.path.join(cur, comp)
        if os.path.islink(nxt):
            target = os.path.realpath(nxt)
            out.append((nxt, target))
            out.extend(symlinks_on(os.readlink(nxt) if os.path.isabs(os.readlink(nxt))
                                   else os.path.join(cur, os.readlink(nxt))))
            cur = target
        else:
            cur = nxt
    return out


def _mesh_file(prim, scene):
    """The mesh file a primitive names, found as daylum.geometry finds it (None if missing)."""
    try:
        return mesh_file(prim.sargs[0], prim, scene)
    except DaylumError:
        return None


def _search_dirs(top: list[str], search_path) -> list[str]:

    dirs = [absolute(p) for p in (search_path or ())]
    dirs += [os.path.dirname(p) for p in top]
    for var in ("DAYLUM_PATH", "RAYPATH"):
        dirs += [absolute(d) for d in os.environ.get(var, "").split(os.pathsep) if d]
    dirs.append(absolute(LIB_DIR))
    return list(dict.fromkeys(dirs))


def _counts(scene) -> tuple[int, int, int]:
    return (len(scene.surfaces), len(scene.modifiers), len(scene.instances))


def pack(scene, paths, *, allow_exec: bool = False, search_path=None) -> ScenePackage:
    """The ScenePackage of ``scene``, loaded from ``paths`` with these load options."""
    top = [absolute(p) for p in paths]
    names = list(dict.fromkeys(top + resolved_files(scene)))
    files, blobs, raw, links = {}, {}, 0, {}
    for name in names:
        try:
            data = Path(name).read_bytes()  # the file the OS opens for this name
        except OSError as e:
            raise DaylumError(f"cannot read scene file to send to the cluster: {e.strerror}",
                              name) from None
        h = hashlib.sha256(data).hexdigest()
        files[os.path.realpath(name)] = h
        links.update(symlinks_on(name))
        raw += len(data)
        if h not in blobs:
            blobs[h] = zlib.compress(data, 6)
    search = _search_dirs(top, search_path)
    for d in search:
        links.update(symlinks_on(d))
    files = sorted(files.items())
    links = sorted(links.items())
    soft = software()
    manifest = json.dumps({"top": top, "files": files, "search": search, "software": soft,
                           "allow_exec": bool(allow_exec), "links": links}, sort_keys=True)
    key = hashlib.sha256(manifest.encode()).hexdigest()
    return ScenePackage(key, tuple(top), tuple(files), tuple(search), bool(allow_exec),
                        _counts(scene), soft, raw, blobs, tuple(links))


def mirror(root: Path, name: str) -> Path:
    """Where the driver file ``name`` (absolute) lives under a worker's folder ``root``.

    Only a Windows drive is dropped; every other character (``:`` included) is kept, so two
    driver names never share a worker file.
    """
    rel = os.path.splitdrive(name)[1].lstrip("/\\")
    return root / "f" / rel


def unmirror(root: Path, path: str) -> str | None:
    """The real driver path of a worker path under ``root`` (None if it is outside)."""
    base = os.path.realpath(root / "f") + os.sep
    p = os.path.realpath(path)
    if not p.startswith(base):
        return None
    return "/" + p[len(base):]


def _confined(root: Path, name: str) -> Path:
    """mirror(root, name) for a real driver path; DaylumError for a name that could leave
    the worker's folder (``..``, or not absolute): the package is data from the network."""
    if not os.path.isabs(name) or os.path.normpath(name) != name or "\0" in name:
        raise DaylumError("the scene package names a file outside its folder", name[:80])
    return mirror(root, name)


def write_files(pkg: ScenePackage, root: Path) -> None:
    """Write the package's files under ``root`` (checked against their hashes), and the
    symlinks that make the driver's names resolve there as they did on the driver."""
    base = os.path.realpath(root / "f")
    for link, target in pkg.links:
        where, to = _confined(root, link), _confined(root, target)
        where.parent.mkdir(parents=True, exist_ok=True)
        if not where.is_symlink():
            if where.exists():
                raise DaylumError("the scene package has a file and a symlink of one name",
                                  link)
            os.symlink(to, where)
    for name, h in pkg.files:
        data = zlib.decompress(pkg.blobs[h])
        if hashlib.sha256(data).hexdigest() != h:
            raise DaylumError("scene file arrived damaged (content hash differs)", name)
        dest = _confined(root, name)
        dest.parent.mkdir(parents=True, exist_ok=True)
        if not os.path.realpath(dest.parent).startswith(base):
            raise DaylumError("the scene package names a file outside its folder", name)
        tmp = dest.with_name(dest.name + f".{os.getpid()}.part")
        tmp.write_bytes(data)
        os.replace(tmp, dest)


def check_software(pkg: ScenePackage) -> None:
    """DaylumError if this machine's versions differ from the driver's."""
    mine = software()
    diff = [f"{k} {mine.get(k)} (driver {v})" for k, v in pkg.software.items()
            if mine.get(k) != v]
    if diff:
        raise DaylumError("this worker runs " + ", ".join(diff) + "; the numbers would not "
                          "match a local run bit for bit: install the same versions")


def rebuild(pkg: ScenePackage, root: Path):
    """Write the files under ``root`` and load the Scene from there; checks the rebuild."""
    check_software(pkg)
    write_files(pkg, root)
    top = [mirror(root, p) for p in pkg.top]
    search = [mirror(root, d) for d in pkg.search]
    scene = daylum.scene.load(*top, allow_exec=pkg.allow_exec, search_path=search)
    got = set()
    for p in resolved_files(scene):
        back = unmirror(root, p)
        if back is None:
            raise DaylumError("on the worker the scene named a file outside the files sent "
                              "from this machine (an absolute path in a scene file?)", p)
        got.add(back)
    want = {n for n, _ in pkg.files}
    if got != want:
        missing = sorted(want - got)
        extra = sorted(got - want)
        raise DaylumError("the scene rebuilt on the worker resolved other files than here: "
                          f"missing {missing[:3]}, extra {extra[:3]}")
    if _counts(scene) != pkg.counts:
        raise DaylumError(f"the scene rebuilt on the worker has (surfaces, modifiers, "
                          f"instances) {_counts(scene)}, here {pkg.counts}")
    return scene
