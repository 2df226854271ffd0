"""Wavefront .obj reading for Radiance's ``mesh`` primitive (triangles per ``usemtl`` group).

Radiance's own mesh primitive names a compiled ``.rtm`` file made by obj2mesh; daylum reads the
``.obj`` source directly and refuses ``.rtm`` with a message saying so.
"""

from __future__ import annotations

from array import array
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from daylum.errors import SceneError
from daylum.geometry.triangulate import convex_fan, triangulate_polygon
from daylum.textfile import read_text


@dataclass(frozen=True)
class ObjGroup:
    """Faces of one ``usemtl`` material ("" before any usemtl).

    triangles : (m, 3, 3) float64 vertices; uv : (m, 3, 2) float64 texture coordinates or None;
    normals : (m, 3, 3) float64 unit vertex normals (``vn``) or None.
    """

    material: str
    triangles: np.ndarray
    uv: np.ndarray | None
    normals: np.ndarray | None = None


def read_obj(path: Path, *, file: str | None = None, line: int | None = None) -> list[ObjGroup]:
    """Read the faces of a Wavefront .obj file, grouped by material, polygons triangulated."""
    path = Path(path)
    rec = _parse(_obj_text(path, file, line), path)
    V = _numbers(rec.verts, 3, path, rec.vlines)
    T = _numbers(rec.tex, 2, path, None)
    Nv = _numbers(rec.nrm, 3, path, None)
    Nv /= np.maximum(np.linalg.norm(Nv, axis=1, keepdims=True), 1e-300)
    by_mat: dict[int, list[tuple]] = {}
    for count, face_rows in rec.faces.items():
        _triangulate_faces(count, face_rows, V, T, Nv, by_mat)
    return _groups(by_mat, rec.materials)


def _obj_text(path: Path, file: str | None, line: int | None) -> str:
    """The text of an .obj file (a compiled .rtm is refused with a message saying why)."""
    if path.suffix.lower() == ".rtm":
        raise SceneError(
            f"mesh file {path.name} is a compiled Radiance mesh (.rtm); daylum reads Wavefront "
            f"files: pass the .obj it was made from",
            file,
            line,
        )
    try:
        return read_text(path)
    except OSError as exc:
        raise SceneError(f"cannot read mesh file {path}: {exc.strerror}", file, line) from None


@dataclass
class _ObjRecords:
    """The records of an .obj file as read, before any number is converted.

    verts, tex, nrm : the text after ``v``, ``vt`` (two numbers) and ``vn``; vlines the line
    number of each ``v``. faces : by vertex count, (material number, vertex, texture and normal
    indices per corner; -1: none). materials : usemtl names by number ("" before any).
    """

    verts: list[str] = field(default_factory=list)
    vlines: array = field(default_factory=lambda: array("i"))
    tex: list[str] = field(default_factory=list)
    nrm: list[str] = field(default_factory=list)
    faces: dict[int, tuple[array, array, array, array]] = field(default_factory=dict)
    materials: list[str] = field(default_factory=lambda: [""])


def _parse(text: str, path: Path) -> _ObjRecords:
    """The v, vt, vn, usemtl and f records of an .obj text (other records are ignored)."""
    rec = _ObjRecords()
    verts, vlines, tex, nrm = rec.verts, rec.vlines, rec.tex, rec.nrm
    faces, materials = rec.faces, rec.materials
    mat = 0
    nv = nt = nn = 0
    for lineno, raw in enumerate(text.splitlines(), 1):
        head = raw[:2]
        if head == "v ":
            verts.append(raw[2:])
            vlines.append(lineno)
            nv += 1
            continue
        parts = raw.split()
        if not parts or parts[0].startswith("#"):
            continue
        key = parts[0]
        try:
            if key == "vt":
                tex.append(" ".join((parts[1:3] + ["0"])[:2]))
                nt += 1
            elif key == "vn":
                nrm.append(" ".join(parts[1:4]))
                nn += 1
            elif key == "usemtl":
                name = parts[1] if len(parts) > 1 else ""
                if name not in materials:
                    materials.append(name)
                mat = materials.index(name)
            elif key == "f":
                vi, ti, ni = _face_corners(parts[1:], nv, nt, nn)
                row = faces.setdefault(len(vi), (array("i"), array("q"), array("q"), array("q")))
                row[0].append(mat)
                row[1].extend(vi)
                row[2].extend(ti)
                row[3].extend(ni)
        except (ValueError, IndexError) as exc:
            raise SceneError(f"bad '{key}' line: {exc}", str(path), lineno) from None
    return rec


def _face_corners(corners: list[str], nv: int, nt: int, nn: int):
    """0-based vertex, texture and normal indices of a face's ``v/vt/vn`` corners, given the
    counts defined so far (negative indices count back; a face with a missing or undefined
    texture or normal index has none: all -1)."""
    if len(corners) < 3:
        raise ValueError("face with fewer than 3 vertices")
    vi, ti, ni = [], [], []
    for item in corners:
        fields = item.split("/")
        k = int(fields[0])
        vi.append(k - 1 if k > 0 else nv + k)
        k = int(fields[1]) if len(fields) > 1 and fields[1] else 0
        ti.append(k - 1 if k > 0 else (nt + k if k < 0 else -1))
        k = int(fields[2]) if len(fields) > 2 and fields[2] else 0
        ni.append(k - 1 if k > 0 else (nn + k if k < 0 else -1))
    if min(vi) < 0 or max(vi) >= nv:
        raise ValueError("face refers to a vertex not yet defined")
    if min(ti) < 0 or max(ti) >= nt:
        ti = [-1] * len(vi)
    if min(ni) < 0 or max(ni) >= nn:
        ni = [-1] * len(vi)
    return vi, ti, ni


def _triangulate_faces(count: int, face_rows, V, T, Nv, by_mat: dict) -> None:
    """Triangles of the faces with ``count`` corners, added to ``by_mat`` by material number
    as (triangles (m, 3, 3), uv (m, 3, 2) or None, normals (m, 3, 3) or None)."""
    mats, vi, ti, ni = face_rows
    vi = np.frombuffer(vi, dtype=np.int64).reshape(-1, count)
    mats = np.frombuffer(mats, dtype=np.int32)
    v = V[vi]
    # per-corner attributes; faces without them get nan (their group then has none)
    attrs = [
        _corner_attr(np.frombuffer(ti, dtype=np.int64).reshape(-1, count), T),
        _corner_attr(np.frombuffer(ni, dtype=np.int64).reshape(-1, count), Nv),
    ]
    if count == 3:
        cr = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        ok = np.einsum("ij,ij->i", cr, cr) > 0
        del cr
        fan = np.array([[0, 1, 2]])
    else:
        ok, _, _, fan = convex_fan(v)
    tri = [v[ok][:, fan].reshape(-1, 3, 3)]
    att = [[None if a is None else a[ok][:, fan].reshape(-1, 3, a.shape[-1])] for a in attrs]
    tmat = [np.repeat(mats[ok], count - 2)]
    for k in np.flatnonzero(~ok):
        res = triangulate_polygon(v[k])
        if len(res.triangles):
            tri.append(res.triangles)
            tmat.append(np.full(len(res.triangles), mats[k]))
            for a, lst in zip(attrs, att):
                if a is not None:
                    lst.append(_uv_of(res.triangles, v[k], a[k]))
    del v
    tri_all, mat_all = np.concatenate(tri), np.concatenate(tmat)
    att_all = [None if lst[0] is None else np.concatenate(lst) for lst in att]
    for m in np.unique(mat_all):
        sel = mat_all == m
        part = (tri_all[sel],) + tuple(None if a is None else a[sel] for a in att_all)
        by_mat.setdefault(int(m), []).append(part)


def _groups(by_mat: dict, materials: list[str]) -> list[ObjGroup]:
    """One ObjGroup per material number, in number order (uv and normals only when every
    triangle of the group has them)."""
    groups = []
    for m in sorted(by_mat):
        parts = by_mat[m]
        tris = np.concatenate([p[0] for p in parts])
        extra = []
        for j in (1, 2):
            has = all(p[j] is not None and not np.isnan(p[j]).any() for p in parts)
            extra.append(np.concatenate([p[j] for p in parts]) if has else None)
        groups.append(ObjGroup(materials[m], tris, extra[0], extra[1]))
    return groups


def _corner_attr(idx: np.ndarray, table: np.ndarray) -> np.ndarray | None:
    """Attribute rows (k, c, w) of corner indices (k, c) into table (n, w); nan where -1."""
    if not len(table) or not np.any(idx >= 0):
        return None
    return np.where((idx >= 0)[..., None], table[np.maximum(idx, 0)], np.nan)


def _numbers(lines: list[str], width: int, path: Path, where) -> np.ndarray:
    """(len(lines), width) float64 from lines of numbers (extra columns ignored)."""
    if not lines:
        return np.zeros((0, width))
    try:
        flat = np.array(" ".join(lines).split(), dtype=np.float64)
        if len(flat) == width * len(lines):
            return flat.reshape(-1, width)
    except ValueError:
        pass
    out = np.zeros((len(lines), width))
    for i, line in enumerate(lines):
        try:
            vals = [float(x) for x in line.split()[:width]]
        except ValueError:
            vals = []
        if len(vals) < width:
            raise SceneError(
                f"needs {width} numbers, got '{line.strip()}'",
                str(path),
                where[i] if where is not None else None,
            )
        out[i] = vals
    return out


def _uv_of(tris: np.ndarray, poly: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Corner attributes (m, 3, w) of triangles, matched to the polygon's vertices (c, w)."""
    d = np.linalg.norm(tris[:, :, None, :] - poly[None, None, :, :], axis=-1)
    return uv[np.argmin(d, axis=-1)]
