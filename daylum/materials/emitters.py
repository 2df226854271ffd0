"""The light-source materials: light, spotlight, glow and illum.

Their hits are counted by ``daylum.trace.emission`` (with the MIS weights against next-event
estimation), their surfaces sampled by ``daylum.lights``. An illum is its alternate material
for every ray that is not a shadow ray from a non-glow source; shadow rays stop at every
other emitter.
"""

from __future__ import annotations

import numpy as np

from daylum.errors import SceneError
from daylum.materials import kinds
from daylum.materials.families import EMIT, Family

MAX_RADIANCE = 1e30  # W/sr/m2; a 1 mm bulb of 1e6 lm is about 1e11


def _emitter_params(mod) -> dict:
    p = mod.prim
    r = p.rargs
    need = {"light": 3, "illum": 3, "glow": 4, "spotlight": 7}[p.type]
    if len(r) != need:
        raise SceneError(f"{p.type} '{p.id}' needs {need} real arguments, got {len(r)}",
                         p.file, p.line)
    out = {"color": np.array(r[:3], float)}
    if not np.all(np.abs(out["color"]) <= MAX_RADIANCE):
        raise SceneError(f"{p.type} '{p.id}': radiance beyond {MAX_RADIANCE:g} W/sr/m2 (the "
                         "squares of the tracer's sums would overflow; Radiance's own float "
                         "colours end at 3.4e38)", p.file, p.line)
    if p.type == "glow":
        out["maxrad"] = float(r[3])
    if p.type == "spotlight":
        ang = float(r[3])
        if ang <= 0:
            raise SceneError(f"spotlight '{p.id}' has a zero cone angle", p.file, p.line)
        aim = np.array(r[4:7], float)
        flen = float(np.linalg.norm(aim))
        if flen == 0:
            raise SceneError(f"spotlight '{p.id}' has a zero direction vector", p.file, p.line)
        out.update(spot_cos=float(np.cos(np.radians(ang) / 2)), spot_aim=aim / flen,
                   spot_flen=flen)
    return out


class _Emitter(Family):
    event = EMIT

    def __init__(self, name: str, kind: int):
        self.name, self.kind = name, kind

    def compile(self, builder, mod) -> dict:
        return _emitter_params(mod)


class _Illum(_Emitter):
    def compile(self, builder, mod) -> dict:
        row = _emitter_params(mod)
        refs = getattr(mod, "refs", ()) or ()
        row["alt"] = builder.add(refs[0]) if refs and refs[0] is not None else 0
        return row


FAMILIES = {"light": _Emitter("light", kinds.LIGHT),
            "spotlight": _Emitter("spotlight", kinds.SPOT),
            "glow": _Emitter("glow", kinds.GLOW), "illum": _Illum("illum", kinds.ILLUM)}
