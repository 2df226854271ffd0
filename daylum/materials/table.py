"""The material table: every material reached from a surface, compiled into arrays.

Material id 0 is the invisible material (void surfaces, void alternates). Per-material arrays
are indexed by material id; ``surf_mat`` maps each geometry surface to its material id.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from daylum.errors import SceneError
from daylum.materials import dielectric, glass, kinds, mirror, ward
from daylum.modifiers.patterns import PatternChain, compile_between, compile_chain

FUNCMAT_TYPES = ("plasfunc", "metfunc", "transfunc", "plasdata", "metdata", "transdata",
                 "BRTDfunc", "ashik2", "BSDF", "aBSDF", "WGMDfunc")

PRISM_TYPES = ("prism1", "prism2", "direct1")
_WARD_TYPES = ("plastic", "metal", "trans", "plastic2", "metal2", "trans2")
_EMIT_TYPES = {"light": kinds.LIGHT, "spotlight": kinds.SPOT, "glow": kinds.GLOW,
               "illum": kinds.ILLUM}


@dataclass
class MaterialTable:
    """Per-material arrays (m rows); see module docstring."""

    kind: np.ndarray
    names: list
    mods: list
    color: np.ndarray          # ward/mirror colour, glass transmissivity, emitter colour
    spec: np.ndarray
    au: np.ndarray
    av: np.ndarray
    trans: np.ndarray
    tspec: np.ndarray
    metal: np.ndarray
    udir: np.ndarray
    index: np.ndarray          # glass index; dielectric inside index
    out_index: np.ndarray      # dielectric/interface front-side index
    out_color: np.ndarray
    maxrad: np.ndarray         # glow
    spot_cos: np.ndarray       # cos of half the cone angle
    spot_aim: np.ndarray       # unit emission axis
    spot_flen: np.ndarray      # focal distance (length of the direction vector)
    alt: np.ndarray            # illum/mirror alternate material id (0 void, -1 none)
    chains: list
    surf_mat: np.ndarray
    distant_surfaces: list = field(default_factory=list)  # scene Surfaces of type source
    distant_mat: list = field(default_factory=list)       # their material ids
    anti_sets: dict = field(default_factory=dict)   # antimatter id -> set of material ids
    anti_first: dict = field(default_factory=dict)  # antimatter id -> material id of mod1
    mixtures: dict = field(default_factory=dict)    # mixture id -> (coef, fore id, back id)
    funcmats: dict = field(default_factory=dict)    # function material id -> FuncMaterial
    prisms: dict = field(default_factory=dict)      # prism material id -> PrismMaterial
    mists: dict = field(default_factory=dict)       # mist material id -> materials.mist.Mist
    orients: dict = field(default_factory=dict)     # anisotropic id -> Orientation (per hit)
    surf_inst: np.ndarray | None = None   # per surface: index into inst_frames, -1 top level
    inst_frames: list = field(default_factory=list)  # (M, M^-1, scale) of instances

    @property
    def has_patterns(self) -> np.ndarray:
        return np.array([bool(c) for c in self.chains])


class _Builder:
    def __init__(self):
        self.rows: list[dict] = [{"kind": kinds.VOID, "name": "void", "mod": None}]
        self.ids: dict[int, int] = {}

    def add(self, mod) -> int:
        if mod is None:
            return 0
        key = id(mod)
        if key in self.ids:
            return self.ids[key]
        from daylum.scene.model import material_of

        mat = material_of(mod)
        if mat is not mod:  # patterns/textures before the material (or no material at all)
            mid = self._patterned(mod, mat)
            self.ids[key] = mid
            return mid
        mid = len(self.rows)
        self.ids[key] = mid
        row = {"name": mod.prim.id, "mod": mod}
        self.rows.append(row)
        row.update(self._compile(mod, mid))
        return mid

    def _patterned(self, head, mat) -> int:
        """A row for a surface whose modifier chain meets patterns or textures (``head``
        outward) before its material ``mat``: the material's row with those applied first,
        as rtrace applies a chain from the surface outward (a mixture's materials each get
        them). No material at all (a chain of patterns ending in void): as rtrace, rays and
        shadow rays go on through (the surface is invisible; a distant source, black)."""
        if mat is None:
            compile_between(head, None, head)  # unused, but as wrong as rtrace finds it
            return 0
        return self._prepend(self.add(mat), compile_between(head, mat, mat), head)

    def _prepend(self, base: int, pre: list, head) -> int:
        """Copy of row ``base`` with the compiled patterns ``pre`` in front of its chain."""
        key = ("pre", base, id(head))
        if key in self.ids:
            return self.ids[key]
        row = dict(self.rows[base])
        row["chain"] = PatternChain(pre + list(row.get("chain", PatternChain([])).patterns))
        mid = len(self.rows)
        self.rows.append(row)
        self.ids[key] = mid
        if "mixture" in row:
            coef, fore, back = row["mixture"]
            row["mixture"] = (coef, self._prepend(fore, pre, head) if fore else 0,
                              self._prepend(back, pre, head) if back else 0)
        return mid

    def _compile(self, mod, mid) -> dict:
        p = mod.prim
        t = p.type
        row: dict = {"chain": compile_chain(mod)}
        if t in _WARD_TYPES:
            row["kind"] = kinds.WARD
            row.update(ward.compile_params(mod))
        elif t == "mirror":
            row["kind"] = kinds.MIRROR
            row.update(mirror.compile_params(mod))
            refs = getattr(mod, "refs", ()) or ()
            has_alt = len(p.sargs) >= 1
            row["alt"] = (self.add(refs[0]) if refs and refs[0] is not None else 0) \
                if has_alt else -1
        elif t == "glass":
            row["kind"] = kinds.GLASS
            row.update(glass.compile_params(mod))
        elif t in ("dielectric", "interface"):
            row["kind"] = kinds.DIELECTRIC
            d = dielectric.compile_params(mod)
            row.update(color=d["in_color"], index=d["in_n"], out_color=d["out_color"],
                       out_index=d["out_n"])
        elif t == "mist":
            from daylum.materials.mist import compile_params as mist_params

            row["kind"] = kinds.MIST
            row["mist"] = mist_params(mod)
        elif t == "antimatter":
            row["kind"] = kinds.ANTIMATTER
            row["anti"] = list(getattr(mod, "refs", ()) or ())
        elif t in _EMIT_TYPES:
            row["kind"] = _EMIT_TYPES[t]
            row.update(_emitter_params(mod))
            if t == "illum":
                refs = getattr(mod, "refs", ()) or ()
                row["alt"] = self.add(refs[0]) if refs and refs[0] is not None else 0
        elif mod.spec.role == "mixture":
            from daylum.materials.resolve import mixture_row

            row.update(mixture_row(self, mod))
        elif t in PRISM_TYPES:
            from daylum.materials.prism import compile_params as prism_params

            row.update(prism_params(mod))
        elif t in FUNCMAT_TYPES:
            from daylum.materials.funcmat import compile_material

            row.update(compile_material(mod))
        elif t in kinds.FUNCTION_TYPES:
            raise SceneError(
                f"material type {t} ('{p.id}') is not supported yet: function- and data-driven "
                "materials arrive in a later issue", p.file, p.line)
        else:
            raise SceneError(f"'{p.id}' of type {t} is not a material daylum can trace",
                             p.file, p.line)
        return row

    def table(self, surf_mat: np.ndarray) -> MaterialTable:
        m = len(self.rows)
        z = np.zeros(m)

        def col(name, default, shape=()):
            out = np.zeros((m, *shape)) if shape else z.copy()
            for i, r in enumerate(self.rows):
                v = r.get(name, default)
                out[i] = v if v is not None else default
            return out

        tab = MaterialTable(
            kind=np.array([r["kind"] for r in self.rows], int),
            names=[r["name"] for r in self.rows],
            mods=[r["mod"] for r in self.rows],
            color=col("color", 0.0, (3,)), spec=col("spec", 0.0), au=col("au", 0.0),
            av=col("av", 0.0), trans=col("trans", 0.0), tspec=col("tspec", 0.0),
            metal=col("metal", False).astype(bool), udir=col("udir", 0.0, (3,)),
            index=col("index", 1.52), out_index=col("out_index", 1.0),
            out_color=col("out_color", 1.0, (3,)), maxrad=col("maxrad", 0.0),
            spot_cos=col("spot_cos", -1.0), spot_aim=col("spot_aim", 0.0, (3,)),
            spot_flen=col("spot_flen", 0.0), alt=col("alt", -1).astype(int),
            chains=[r.get("chain", PatternChain([])) for r in self.rows], surf_mat=surf_mat,
        )
        for i, r in enumerate(self.rows):
            if "mixture" in r:
                tab.mixtures[i] = r["mixture"]
            if "funcmat" in r:
                tab.funcmats[i] = r["funcmat"]
            if "prism" in r:
                tab.prisms[i] = r["prism"]
            if "mist" in r:
                tab.mists[i] = r["mist"]
            if r.get("orient") is not None:
                tab.orients[i] = r["orient"]
            if r["kind"] == kinds.ANTIMATTER:
                targets = r.get("anti", [])
                tab.anti_sets[i] = {self.ids.get(id(t)) for t in targets if t is not None}
                tab.anti_first[i] = self.ids.get(id(targets[0]), 0) if targets and \
                    targets[0] is not None else 0
        return tab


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


def compile_materials(geom, scene=None) -> MaterialTable:
    """Material table for the surfaces of a built geometry (``geom.surfaces``).

    With ``scene`` the distant ``source`` surfaces (not geometry) are compiled too (one with
    no material in its chain is black: left out).
    """
    from daylum.scene.model import material_of

    b = _Builder()
    surf_mat = np.array([b.add(gs.material) for gs in geom.surfaces], dtype=np.int64)
    distant = [s for s in getattr(scene, "surfaces", ()) if s.prim.type == "source"
               and material_of(s.modifier) is not None]
    distant_mat = [b.add(s.modifier) for s in distant]
    # antimatter targets must be compiled too (they are reached through the antimatter)
    for r in list(b.rows):
        for t in r.get("anti", []) or []:
            b.add(t)
    tab = b.table(surf_mat)
    from daylum.modifiers.frames import instance_frames  # patterns run in instance frames

    tab.surf_inst, tab.inst_frames = instance_frames(geom)
    tab.distant_surfaces = distant
    tab.distant_mat = distant_mat
    return tab
