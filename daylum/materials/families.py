"""The table of material families: type -> family -> everything daylum does with it.

Every material type of the registry (``daylum.scene.registry``, field ``family``) names the
module of its family; the module holds a :class:`Family` called ``FAMILY`` (or, for a module
with several, ``FAMILIES``). A family is one place for a kind of material: its parameters
and compile step, how the tracer treats a hit (``event``), its scattering (``lobes`` for the
normal materials, ``shade`` for specular ones), what shadow rays do there (``shadow_pass``,
``refracts``), whether the irradiance cache may serve its hits (``cacheable``) and what the
light table needs to know (``see_through``, ``diffuses_through``).

The tracer loops over the families present in a bounce; nothing outside a family's module
switches on its kind code.
"""

from __future__ import annotations

import importlib

import numpy as np

from daylum.errors import SceneError
from daylum.materials import kinds

#: how the tracer treats a hit: emit light (and stop), pass straight on, scatter by lobes
#: (next-event estimation, then a sampled direction), or shade itself (specular events)
EMIT, PASS, LOBES, SPECULAR, MIXTURE = "emit", "pass", "lobes", "specular", "mixture"


class Family:
    """One material family; the defaults are those of an opaque, non-emitting material."""

    name = ""
    kind = -1
    event = LOBES
    #: shadow rays are refracted here (``daylum.trace.shadow`` follows them)
    refracts = False

    def compile(self, builder, mod) -> dict:
        """Material-table row fields of one modifier of this family (its kind is added)."""
        raise NotImplementedError

    def lobes(self, mats, mm, i, H, D, n, col):
        """The BSDF (a ``Lobes``-like object with eval/sample) at hits i of materials mm (ray
        directions D, shading normals n facing the ray, pattern colours col)."""
        raise NotImplementedError

    def shade(self, b, i) -> None:
        """Shade the lanes i of the shading batch b (``daylum.trace.state.Shading``)."""
        raise NotImplementedError

    def shadow_pass(self, mats, m, D, N, P, t, colours) -> np.ndarray | None:
        """Straight-through transmission (k, 3) of shadow rays along D at hits of materials
        m (normals N, points P and distances t, None where not known); colours(rows, n) gives
        the pattern colours at those rows with the normals n. None:
        shadow rays stop here."""
        return None

    def cacheable(self, mats, m) -> np.ndarray:
        """(k,) bool: the irradiance cache may stand for the light leaving these hits."""
        return np.zeros(len(m), bool)

    def see_through(self, mats, m: int) -> bool:
        """Shadow rays pass this material unscattered (a window portal)."""
        return False

    def diffuses_through(self, mats, m: int) -> bool:
        """Light passes this material diffusely (a diffusing window, sampled from sensors)."""
        return False


class Passing(Family):
    """Rays and shadow rays go straight on (void, antimatter outside its volumes, mist)."""

    event = PASS

    def shadow_pass(self, mats, m, D, N, P, t, colours):
        return np.ones((len(m), 3))


class _Void(Passing):
    name, kind = "void", kinds.VOID


VOID = _Void()
_CACHE: dict[str, Family] = {}


def family_of(mod) -> Family:
    """The family of modifier ``mod`` (a material or a mixture of materials)."""
    spec = mod.spec
    path = spec.family
    if not path:
        p = mod.prim
        raise SceneError(f"'{p.id}' of type {p.type} is not a material daylum can trace",
                         p.file, p.line)
    if spec.name not in _CACHE:
        module = importlib.import_module(path)
        fams = getattr(module, "FAMILIES", None) or {spec.name: module.FAMILY}
        _CACHE[spec.name] = fams.get(spec.name) or next(iter(fams.values()))
    return _CACHE[spec.name]
