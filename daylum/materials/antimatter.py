"""Radiance's antimatter: a material that subtracts the volumes of the modifiers it names.

Rays pass an antimatter surface (``daylum.trace.antimatter`` follows which volume a ray is
in, and the surfaces of the named modifiers inside it are passed too).
"""

from __future__ import annotations

from daylum.materials import kinds
from daylum.materials.families import Passing


class _Antimatter(Passing):
    name, kind = "antimatter", kinds.ANTIMATTER

    def compile(self, builder, mod) -> dict:
        return {"anti": list(getattr(mod, "refs", ()) or ())}


FAMILY = _Antimatter()
