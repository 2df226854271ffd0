"""The state of the live paths: one structure of arrays, a row per lane.

Every field is an array with one row per live path. The optional fields exist only where a
scene or a driver needs them (None elsewhere), so that a plain grid carries none of them.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from daylum.core import rows
from daylum.geometry.hits import offset_origins
from daylum.lights.virtual_prism import path_tag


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

    def record_bend(self, new: PathState, i: np.ndarray, refl: np.ndarray) -> None:
        """Record, for the lanes i refracted by a dielectric (those where ``refl`` is False),
        the direction that left their last scattering point (``d0``; ``p0`` marks that
        point), so the emitters reached count with light sampling's density of it."""
        if self.d0 is None:
            for T in (self, new):
                T.d0 = np.zeros_like(self.d)
                T.p0 = np.full_like(self.prev, np.nan)
        j = i[~refl]
        j = j[~np.all(self.p0[j] == self.prev[j], axis=1)]
        new.d0[j] = self.d[j]
        new.p0[j] = self.prev[j]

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


@dataclass(eq=False)
class Shading:
    """One bounce's shading batch: what every family's shading step reads and writes.

    S holds the lanes that hit a surface (H the hits, m their material ids); each family
    writes its lanes i of ``new`` (the state of the next segment, sharing S's arrays until a
    field is replaced), marks in ``keep`` those that go on, adds light to ``out`` (rows
    S.lane) and may append split-off lanes to ``spawn``.
    """

    ctx: object
    S: PathState
    H: object
    m: np.ndarray
    new: PathState
    keep: np.ndarray
    out: np.ndarray
    bounces: int
    spawn: list
    settings: object = None  # the run's Settings (``daylum.trace.settings``)
    cache: object = None     # the irradiance cache paths may end at (``daylum.trace.cache``)
    cache_log: list | None = None  # receives (lane, record, lux weight) of the cache's use

    def add(self, lanes: np.ndarray, values: np.ndarray) -> None:
        """Add light values (k, 3) to the output rows of the lanes (k,) of S."""
        if self.S.splits is not None:  # split camera rays share their output row
            np.add.at(self.out, self.S.lane[lanes], values)
        else:  # a lane appears once among the live paths: += is np.add.at, without its cost
            self.out[self.S.lane[lanes]] += values

    def go_on(self, i: np.ndarray, d: np.ndarray, beta: np.ndarray, normal=None) -> None:
        """The lanes i go on in directions d (k, 3) with throughputs beta (k, 3), leaving
        their hit points on the side of d (offset along ``normal``, default the hit's)."""
        H = self.H
        self.new.beta[i] = beta
        self.new.d[i] = d
        self.new.o[i] = offset_origins(H.P[i], H.N[i] if normal is None else normal,
                                       H.eps[i], d)
        self.keep[i] = rows.any_pos(beta)

    def virtual_tag(self, prev: np.ndarray, d: np.ndarray, key: np.ndarray) -> np.ndarray:
        """The ``vm`` tag of paths redirected (by a prism, surface/redirection/side ``key``)
        right after a diffuse event at prev towards d: the key, and the local source's
        virtual source d points into (``daylum.lights.virtual_prism``)."""
        if not getattr(self.ctx.lights, "virtual_local", None):
            return key
        return path_tag(self.ctx, prev, d, key)
