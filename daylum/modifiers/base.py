"""Shared pieces of the function-, data-, picture- and text-driven modifiers.

Every compiled modifier has ``apply(env, acc)``: ``env`` holds the ray variables of n lanes
in world coordinates (``Dx .. Rdot, T, S, Ts``), ``acc`` the accumulators ``col`` (n, 3)
colour multiplier and ``pert`` (n, 3) normal perturbation (world coordinates), updated in
place. A modifier evaluates its expressions in its own coordinates (the xform arguments after
its function file); ``to_local`` makes that environment.
"""

from __future__ import annotations

import numpy as np

from daylum.cal import load
from daylum.errors import CalError, SceneError
from daylum.rad.transform import Transform


def fail(mod, message: str) -> SceneError:
    """SceneError at the primitive of ``mod`` (message names type and id)."""
    p = mod.prim
    return SceneError(f"{p.type} '{p.id}': {message}", p.file, p.line)


def file_arg(mod, k: int):
    """Resolved path (str) of the k-th file argument of ``mod`` (``spec.file_args`` order)."""
    files = getattr(mod, "files", ()) or ()
    p = mod.prim
    if k < len(files) and files[k] is not None:
        return str(files[k])
    idx = mod.spec.file_args[k]
    return p.sargs[idx] if idx < len(p.sargs) else "."


def cal_program(mod, path):
    """The compiled function file ``path`` ("." = global library) for ``mod``."""

    try:
        return load(str(path), relative_to=mod.prim.file if mod.prim.file[:1] != "<" else None)
    except CalError as err:
        raise fail(mod, str(err)) from None


def transform(mod, start: int):
    """Transform of the xform words ``sargs[start:]`` (None when there are none)."""

    words = list(mod.prim.sargs[start:])
    if not words:
        return None
    try:
        return Transform.parse(words)
    except Exception as err:  # noqa: BLE001 - bad xform words
        raise fail(mod, f"bad transform {' '.join(words)}: {err}") from None


def data_program(mod, path, start: int, ndim: int, functions: bool = False, files: int = 1):
    """The function file ``path`` of a data-driven modifier, after checking that
    ``sargs[start:]`` hold a coordinate for each of the data's ``ndim`` dimensions (an error
    naming the modifier if not; ``functions``: the coordinates are functions, ``files``: how
    many data files the message speaks of)."""
    p = mod.prim
    if len(p.sargs) < start + ndim:
        data = "data files have" if files > 1 else "data file has"
        kind = "functions" if functions else "expressions"
        raise fail(mod, f"the {data} {ndim} dimensions but "
                        f"{len(p.sargs) - start} coordinate {kind} are given")
    return cal_program(mod, path)


def arity(fn) -> int:
    """How many arguments a compiled function (``Program.function``) names (a library
    function of any number: a large number)."""
    if fn.cell is not None:
        return len(fn.ent.params)
    return fn.ent.max_args if fn.ent.max_args is not None else 1 << 30


def rargs(mod) -> tuple[float, ...]:
    return tuple(float(x) for x in mod.prim.rargs)


def to_local(env: dict, xf) -> dict:
    """Ray variables in a modifier's coordinates (world = M @ local, uniform scale S)."""
    if xf is None:
        return env
    inv = xf.inverse
    s = xf.scale
    out = dict(env)
    P = np.column_stack([env["Px"], env["Py"], env["Pz"]]) @ inv[:3, :3].T + inv[:3, 3]
    D = np.column_stack([env["Dx"], env["Dy"], env["Dz"]]) @ inv[:3, :3].T * s
    N = np.column_stack([env["Nx"], env["Ny"], env["Nz"]]) @ inv[:3, :3].T * s
    for i, a in enumerate("xyz"):
        out["P" + a] = P[:, i]
        out["D" + a] = D[:, i]
        out["N" + a] = N[:, i]
    if "NxP" in env:
        NP = np.column_stack([env["NxP"], env["NyP"], env["NzP"]]) @ inv[:3, :3].T * s
        for i, a in enumerate("xyz"):
            out[f"N{a}P"] = NP[:, i]
    out["S"] = env.get("S", 1.0) * s
    out["Ts"] = env["T"] / out["S"]
    return out


def vector_to_world(v: np.ndarray, xf) -> np.ndarray:
    """A displacement (n, 3) in a modifier's coordinates -> world (as Radiance: M v / S)."""
    if xf is None:
        return v
    return v @ xf.matrix[:3, :3].T / xf.scale


def lanes(env: dict) -> int:
    return len(env["Dx"])


def full(v, n: int) -> np.ndarray:
    """Broadcast a scalar or (n,) value to a fresh float64 (n,) array."""
    return np.broadcast_to(np.asarray(v, np.float64), (n,)).copy()


def ray_env(P, D, N, T) -> dict:
    """The ray variables of n hit lanes (P, D, N (n, 3); T (n,) or scalar) in world frame."""
    n = len(D)
    Rdot = -np.einsum("ij,ij->i", D, N)
    env = {
        "Dx": D[:, 0], "Dy": D[:, 1], "Dz": D[:, 2],
        "Px": P[:, 0], "Py": P[:, 1], "Pz": P[:, 2],
        "Nx": N[:, 0], "Ny": N[:, 1], "Nz": N[:, 2],
        "Rdot": Rdot, "T": np.broadcast_to(np.asarray(T, float), (n,)).astype(float),
        "S": 1.0,
        "NxP": N[:, 0], "NyP": N[:, 1], "NzP": N[:, 2], "RdotP": Rdot,
        "CrP": np.ones(n), "CgP": np.ones(n), "CbP": np.ones(n),
    }
    env["Ts"] = env["T"]
    return env
