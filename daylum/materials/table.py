"""The material table: every material reached from a surface, compiled into arrays.

Material id 0 is the invisible material (void surfaces, void alternates). Per-material arrays
are indexed by material id; ``surf_mat`` maps each geometry surface to its material id.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from daylum.materials import kinds
from daylum.materials.families import VOID, Family, family_of
from daylum.modifiers.frames import instance_frames  # patterns run in instance frames
from daylum.modifiers.patterns import PatternChain, compile_between, compile_chain
from daylum.scene.model import material_of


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
    families: dict = field(default_factory=dict)    # kind code -> materials.families.Family
    patterned: np.ndarray | None = None   # per material: has a pattern chain

    def family(self, kind: int) -> Family:
        return self.families[int(kind)]


class _Builder:
    def __init__(self):
        self.rows: list[dict] = [{"kind": kinds.VOID, "name": "void", "mod": None}]
        self.ids: dict[int, int] = {}
        self.families: dict[int, Family] = {kinds.VOID: VOID}

    def add(self, mod) -> int:
        if mod is None:
            return 0
        key = id(mod)
        if key in self.ids:
            return self.ids[key]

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
        fam = family_of(mod)
        self.families[fam.kind] = fam
        row: dict = {"chain": compile_chain(mod)}
        row.update(fam.compile(self, mod))
        row["kind"] = fam.kind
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
            families=dict(sorted(self.families.items())),
        )
        tab.patterned = np.array([bool(c) for c in tab.chains], dtype=bool)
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


def compile_materials(geom, scene=None) -> MaterialTable:
    """Material table for the surfaces of a built geometry (``geom.surfaces``).

    With ``scene`` the distant ``source`` surfaces (not geometry) are compiled too (one with
    no material in its chain is black: left out).
    """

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

    tab.surf_inst, tab.inst_frames = instance_frames(geom)
    tab.distant_surfaces = distant
    tab.distant_mat = distant_mat
    return tab
