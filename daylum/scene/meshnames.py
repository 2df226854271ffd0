"""What a void ``mesh`` binds to: the ``usemtl`` names of its .obj file and the modifiers of
those names (the scene's side of ``daylum.geometry``'s mesh build step, for the checks of a
scene that has not been built)."""

from __future__ import annotations

from pathlib import Path

from daylum.errors import SceneError
from daylum.rad.search import find_file
from daylum.textfile import read_text


def mesh_file(name: str, prim, scene) -> Path:
    """A file named by a primitive, found the way the scene loader finds it."""
    first = [] if prim.file.startswith("<") else [Path(prim.file).parent]
    first += [Path(f).parent for f in getattr(scene, "files", ())]
    found = find_file(name, first + [Path.cwd()])
    if found is None:
        raise SceneError(f"{prim.type} '{prim.id}' names mesh file {name}, which was not found",
                         prim.file, prim.line)
    return found


def usemtl_names(path: Path) -> list[str]:
    """The material names of an .obj file's faces, in the order their first ``usemtl``
    appears ("" for faces before any usemtl), each once."""
    names: list[str] = [""]
    faces: set[int] = set()
    cur = 0
    for raw in read_text(path).splitlines():
        parts = raw.split()
        if not parts:
            continue
        if parts[0] == "usemtl":
            name = parts[1] if len(parts) > 1 else ""
            if name not in names:
                names.append(name)
            cur = names.index(name)
        elif parts[0] == "f":
            faces.add(cur)
    return [names[i] for i in sorted(faces)]


def modifier_named(scene, name, prim):
    """The modifier a ``usemtl`` name of a void mesh binds to: the last definition before the
    mesh in its own file, else the last one in the scene."""
    same, other = None, None
    for m in scene.modifiers:
        if m.prim.id != name:
            continue
        if m.prim.file == prim.file:
            if m.prim.line < prim.line:
                same = m
        else:
            other = m
    return same if same is not None else other
