"""The light table of a scene: local sources, distant sources, sky map, portals."""

from __future__ import annotations

import numpy as np

from daylum.core.units import RGB_Y_WEIGHTS as LUM
from daylum.lights.distant import DistantSet, Portals, SkyMap
from daylum.lights.local import SAMPLEABLE, LocalSource
from daylum.lights.virtual import find_virtual_locals, find_virtual_suns
from daylum.materials import kinds

#: with more local sources than this, one is chosen by power alone (not by distance)
SPATIAL_MAX = 64


class LightTable:
    """Everything the tracer needs to sample light directly.

    local : list of LocalSource (one per emitting surface, instanced copies included);
    light_of_surf (nsurf,) int index into ``local`` (-1: not a directly sampled source);
    src_maxrad (k,) glow radius and src_aim (k, 3) spotlight axis of each source (world);
    sel_p (k,) selection probabilities by power for one-of-many sampling;
    distant : DistantSet; sky : SkyMap or None; portals : Portals or None.
    """

    def __init__(self, mats, local, nsurf, distant, sky, portals, virtual=(), diffusers=None):
        self.mats = mats
        #: Portals over diffusing glazing (trans with diffuse transmission), or None: a sensor
        #: mixes its first direction towards them with cosine sampling (daylum.trace.integrator)
        self.diffusers = diffusers
        self.local = local
        self.light_of_surf = np.full(nsurf, -1, int)
        for i, s in enumerate(local):
            self.light_of_surf[s.surf] = i
        power = np.array([_power(s, mats) for s in local])
        self.sel_p = power / power.sum() if len(local) and power.sum() > 0 else \
            np.full(len(local), 1.0 / max(1, len(local)))
        self.sel_cdf = np.cumsum(self.sel_p)
        self._power = power
        self._centre = np.array([_centre(s) for s in local]).reshape(-1, 3)
        self._near2 = np.array([s.area for s in local])
        #: per source, in world coordinates (instanced copies as xform writes them)
        self.src_maxrad = np.array([s.maxrad for s in local], float)
        self.src_aim = np.array([s.aim for s in local], float).reshape(-1, 3)
        self.distant = distant
        self.virtual = list(virtual)
        self.virtual_of_surf: dict[int, list[int]] = {}
        for i, v in enumerate(self.virtual):
            self.virtual_of_surf.setdefault(v.surf, []).append(i)
        self.suns = distant.light_idx if distant is not None else np.zeros(0, int)
        self.portals = portals
        # the sky map only pays where the sky has bright spots (a circumsolar region); a smooth
        # sky is sampled well by the BSDF alone, and through windows by the portals
        use_map = sky is not None and sky.peaky
        if portals is not None:
            self.q_portal = 0.5 if use_map else 1.0
        else:
            self.q_portal = 0.0
        self.sky = sky if (use_map or portals is not None) else None

    @property
    def nlocal(self) -> int:
        return len(self.local)

    def select_probs(self, x: np.ndarray) -> np.ndarray:
        """Probabilities (n, k) of choosing each local source from points x (n, 3).

        Proportional to power / distance^2 (distance clamped at the source's size), so near
        sources are preferred; with many sources, by power alone.
        """
        k = self.nlocal
        if k > SPATIAL_MAX:
            return np.broadcast_to(self.sel_p, (len(x), k))
        dx = x[:, None, :] - self._centre[None, :, :]
        d2 = dx[..., 0] ** 2 + dx[..., 1] ** 2 + dx[..., 2] ** 2  # sum(axis=2), its bits
        w = self._power[None, :] / np.maximum(d2, self._near2[None, :])
        return w / w.sum(axis=1, keepdims=True)

    def sky_pdf(self, x: np.ndarray, D: np.ndarray, n: np.ndarray | None = None) -> np.ndarray:
        """Solid-angle pdf (n,) of the sky strategy (map and portals mixed) for D from x;
        with normals n, of the portals' projected sampling that points with a normal use
        (``Portals.sample_mixed``: sensors and first camera hits)."""
        p = (1 - self.q_portal) * self.sky.pdf(D) if self.q_portal < 1 else np.zeros(len(D))
        if self.portals is not None:
            p = p + self.q_portal * (self.portals.pdf(x, D) if n is None else
                                     self.portals.pdf_mixed(x, n, D))
        return p


def _centre(src: LocalSource) -> np.ndarray:
    sh = src.shape
    if src.kind in ("polygon", "mesh"):
        return np.average(src.sampler.tris.mean(axis=1), axis=0,
                          weights=np.asarray(sh.tri_areas))
    if sh.p0 is not None:  # cone, cup, cylinder, tube
        return 0.5 * (np.asarray(sh.p0, float) + np.asarray(sh.p1, float))
    return np.asarray(sh.centre, float)


def _power(src: LocalSource, mats) -> float:
    m = src.mat
    p = max(float(mats.color[m] @ LUM), 0.0) * src.area * np.pi
    if mats.kind[m] == kinds.SPOT:
        c = mats.spot_cos[m]
        p *= max(1e-3, 1 - max(c, 0) ** 2)
    return max(p, 1e-12)


def build_lights(scene, geom, mats) -> LightTable:
    """Light table for a scene, its built geometry and its material table."""
    local = []
    for gs, m in zip(geom.surfaces, mats.surf_mat):
        k = mats.kind[m]
        is_src = k in (kinds.LIGHT, kinds.SPOT, kinds.ILLUM) or (
            k == kinds.GLOW and mats.maxrad[m] > 0)
        # a bubble surrounds every point that sees it, so the BSDF's own directions are the
        # ideal strategy (light samples measured +0.8 % error at 256 paths in an emitting
        # bubble): only a spotlight bubble, whose focal rule needs a shadow ray, is sampled
        if gs.kind == "bubble" and k != kinds.SPOT:
            continue
        if is_src and gs.kind in SAMPLEABLE and float(gs.area) > 0:
            local.append(LocalSource(gs, int(m), mats))
    distant = None
    sky = None
    portals = None
    if mats.distant_surfaces:
        distant = DistantSet(mats.distant_surfaces, mats.distant_mat, mats)
        if len(distant.glow_idx) and np.any(distant.maxrad[distant.glow_idx] >= 0):
            sky = SkyMap(distant)
            if not sky.ok:
                sky = None
        if sky is not None:
            tris = []
            for gs, m in zip(geom.surfaces, mats.surf_mat):
                if gs.kind == "polygon" and _see_through(mats, m):
                    tris.append(np.asarray(gs.triangles, float))
            if tris:
                portals = Portals(np.concatenate(tris))

    virtual = find_virtual_suns(geom, mats, distant)
    diffusers = None
    if distant is not None or local:
        tris = [np.asarray(gs.triangles, float) for gs, m in zip(geom.surfaces, mats.surf_mat)
                if gs.kind == "polygon" and _diffusing(mats, m)]
        if tris:
            diffusers = Portals(np.concatenate(tris))
    table = LightTable(mats, local, len(geom.surfaces), distant, sky, portals, virtual,
                       diffusers)

    #: local sources seen in planar mirrors (daylum.trace.virtual_local)
    table.virtual_local = find_virtual_locals(geom, mats, local)
    return table


def _diffusing(mats, m) -> bool:
    """A material that passes light on diffusely (a diffusing window: trans, or a BSDF that
    scatters light through itself), for the first directions from sensors."""
    return mats.family(mats.kind[m]).diffuses_through(mats, m)


def _see_through(mats, m) -> bool:
    """Shadow rays pass the material unscattered (glass, dielectrics, smooth trans): a
    window the sky's portals are made of."""
    return mats.family(mats.kind[m]).see_through(mats, m)
