"""Function-, data-, picture- and text-driven modifiers compiled for the tracer.

``compile_modifier(mod)`` gives an object with ``apply(env, acc)`` (see
:mod:`daylum.modifiers.base`); ``compile_list(mod)`` compiles ``mod`` and its modifiers
outward (the order Radiance applies them); ``apply_list`` runs such a list. Mixtures of
materials are resolved per lane before shading by :mod:`daylum.materials.resolve`.
"""

from __future__ import annotations

from daylum.errors import SceneError

#: pattern and texture types handled here (brightfunc/colorfunc live in materials.patterns)
TYPES = ("brightdata", "colordata", "colorpict", "brighttext", "colortext", "texfunc",
         "texdata", "mixfunc", "mixdata", "mixpict", "mixtext", "spectrum", "specfile",
         "specfunc", "specdata", "specpict")


def compile_modifier(mod):
    """One pattern/texture/mixture-of-patterns primitive, compiled (``apply(env, acc)``)."""
    t = mod.prim.type
    if t in ("brightdata", "colordata"):
        from daylum.modifiers.data import DataPattern

        return DataPattern(mod)
    if t == "colorpict":
        from daylum.modifiers.picture import PictPattern

        return PictPattern(mod)
    if t in ("brighttext", "colortext"):
        from daylum.modifiers.text import TextPattern

        return TextPattern(mod)
    if t == "texfunc":
        from daylum.modifiers.texture import FuncTexture

        return FuncTexture(mod)
    if t == "texdata":
        from daylum.modifiers.texture import DataTexture

        return DataTexture(mod)
    if t in ("mixfunc", "mixdata", "mixpict", "mixtext"):
        from daylum.modifiers.mixture import PatternMix

        refs = tuple(getattr(mod, "refs", ()) or ()) + (None, None)
        return PatternMix(mod, compile_list(refs[0]), compile_list(refs[1]))
    if t in ("spectrum", "specfile", "specfunc", "specdata", "specpict"):
        from daylum.modifiers.spectral import compile_spectral

        return compile_spectral(mod)
    if t in ("brightfunc", "colorfunc"):
        from daylum.modifiers.patterns import _FuncPattern

        return _Wrapped(_FuncPattern(mod))
    p = mod.prim
    raise SceneError(f"'{p.id}' of type {t} cannot modify a material", p.file, p.line)


class _Wrapped:
    """brightfunc/colorfunc (the tracer's own) in the apply(env, acc) form."""

    def __init__(self, pat):
        self.pat = pat

    def apply(self, env, acc):
        acc["col"] *= self.pat(env)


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
