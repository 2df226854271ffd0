"""Function-, data-, picture- and text-driven modifiers compiled for the tracer.

``compile_modifier(mod)`` gives an object with ``apply(env, acc)`` (see
:mod:`daylum.modifiers.base`); ``compile_list(mod)`` compiles ``mod`` and its modifiers
outward (the order Radiance applies them); ``apply_list`` runs such a list. Mixtures of
materials are resolved per lane before shading by :mod:`daylum.materials.resolve`.
"""

from __future__ import annotations

import importlib

from daylum.errors import SceneError


def compile_modifier(mod):
    """One pattern, texture or mixture-of-patterns primitive, compiled (``apply(env, acc)``)
    by the implementation its registry entry names (``TypeSpec.impl``)."""
    impl = mod.spec.impl
    if not impl:
        p = mod.prim
        raise SceneError(f"'{p.id}' of type {p.type} cannot modify a material", p.file, p.line)
    if impl not in _IMPL:
        module, name = impl.split(":")
        _IMPL[impl] = getattr(importlib.import_module(module), name)
    return _IMPL[impl](mod)


_IMPL: dict = {}


def compile_list(mod, limit: int = 256) -> list:
    """``mod`` and its modifiers outward, compiled (empty for void)."""
    out = []
    seen = set()
    while mod is not None:
        if id(mod) in seen or len(out) >= limit:
            p = mod.prim
            raise SceneError(f"modifier loop at '{p.id}'", p.file, p.line)
        seen.add(id(mod))
        out.append(compile_modifier(mod))
        mod = mod.modifier
    return out


def apply_list(items: list, env: dict, acc: dict) -> None:
    """Apply compiled modifiers in order (colour multipliers and normal perturbations)."""
    for it in items:
        it.apply(env, acc)
