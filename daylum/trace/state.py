"""The state of the live paths: one structure of arrays, a row per lane.

Every field is an array with one row per live path. The optional fields exist only where a
scene or a driver needs them (None elsewhere), so that a plain grid carries none of them.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np


@dataclass(eq=False)
class PathState:
    lane: np.ndarray     # (n,) output row (sensor sample or pixel sample) of the path
    o: np.ndarray        # (n, 3) ray origins
    d: np.ndarray        # (n, 3) unit ray directions
    beta: np.ndarray     # (n, 3) throughput
    pdf: np.ndarray      # (n,) solid-angle density of the last diffuse/glossy sampling (MIS)
    delta: np.ndarray    # (n,) bool: the last event was specular
    prev: np.ndarray     # (n, 3) the last scattering point
    full: np.ndarray     # (n,) bool: every local source was sampled at prev
    depth: np.ndarray    # (n,) diffuse/glossy events so far
    seg: np.ndarray      # (n,) segments traced (the random streams' vertex number)
    key: np.ndarray      # (n,) uint64 random stream of the path (``daylum.core.rng``)
    primary: np.ndarray  # (n,) bool: a camera ray that has not scattered yet
    beta0: np.ndarray    # (n,) starting throughput (for Russian roulette)
    vm: np.ndarray       # (n,) virtual-source bookkeeping: -1 after a diffuse/glossy event,
    #                      -2 after other specular events, a surface key after one mirror or
    #                      prism (``daylum.lights.virtual``)
    anti: np.ndarray     # (n,) the antimatter volume the ray travels in (-1: none)
    vkey: np.ndarray | None = None    # (n,) keys of this segment's vertex (set per bounce)
    splits: np.ndarray | None = None  # (n,) camera rays: times split in two at glass
    gather: np.ndarray | None = None  # (n,) bool: may still end at the irradiance cache
    d0: np.ndarray | None = None      # (n, 3) direction that left prev, if refracted since
    p0: np.ndarray | None = None      # (n, 3) the prev that d0 belongs to (nan: none)
    med: np.ndarray | None = None     # (n,) the mist the ray travels in (-1: none)
    msrc: np.ndarray | None = None    # (n,) bit mask of source-only mists around the ray

    def __len__(self) -> int:
        return len(self.lane)

    def take(self, idx) -> PathState:
        """The lanes idx (a bool mask or indices), every present field copied."""
        return PathState(**{f.name: None if (v := getattr(self, f.name)) is None else v[idx]
                            for f in _FIELDS})

    def shallow(self) -> PathState:
        """A new state sharing this one's arrays (fields may then be replaced one by one)."""
        return PathState(**{f.name: getattr(self, f.name) for f in _FIELDS})

    @staticmethod
    def concat(states: list[PathState]) -> PathState:
        """The lanes of several states in order; a field some of them lack gets its
        neutral value there (0, or nan for ``p0``)."""
        out = {}
        for f in _FIELDS:
            vals = [getattr(s, f.name) for s in states]
            if all(v is None for v in vals):
                out[f.name] = None
                continue
            like = next(v for v in vals if v is not None)
            fill = np.nan if f.name == "p0" else 0
            out[f.name] = np.concatenate(
                [v if v is not None else np.full((len(s),) + like.shape[1:], fill, like.dtype)
                 for v, s in zip(vals, states)])
        return PathState(**out)


_FIELDS = fields(PathState)


def sensor_paths(P, N, d, w0, pd_cos, keys, offset) -> PathState:
    """Paths leaving sensor points P (normals N) in directions d with weights w0 (n,) and
    solid-angle densities pd_cos (n,); origins offset by ``offset`` (n, 3)."""
    n = len(P)
    return PathState(
        lane=np.arange(n), o=offset, d=d, beta=np.repeat(w0[:, None], 3, axis=1),
        pdf=pd_cos, delta=np.zeros(n, bool), prev=P.copy(), full=np.ones(n, bool),
        depth=np.ones(n, int), seg=np.ones(n, int), key=keys, primary=np.zeros(n, bool),
        beta0=np.full(n, np.pi), vm=np.full(n, -1), anti=np.full(n, -1))


def camera_paths(org, dirs, keys) -> PathState:
    """Camera rays from org in unit directions dirs, not yet scattered."""
    n = len(org)
    org = np.asarray(org, float)
    return PathState(
        lane=np.arange(n), o=org.copy(), d=np.asarray(dirs, float).copy(),
        beta=np.ones((n, 3)), pdf=np.zeros(n), delta=np.ones(n, bool), prev=org.copy(),
        full=np.ones(n, bool), depth=np.zeros(n, int), seg=np.ones(n, int), key=keys,
        primary=np.ones(n, bool), beta0=np.ones(n), vm=np.full(n, -2),
        anti=np.full(n, -1), splits=np.zeros(n, int))
