"""Sky-basis mode of the path tracer: daylight coefficients, one per sky bin, per sensor.

The scene is traced under a sky of radiance 1 in every direction (a full-sphere glow).
With ``ctx.sky_basis`` set to an :class:`Accumulator`, every contribution of that sky, by a
path that escapes (``daylum.trace.emission.distant_hits``) or by a next-event sample
(``daylum.trace.nee``), is added to the bin of its direction, weighted by luminance, instead
of to the path's RGB sum. One set of paths per sensor so gives the coefficient C_b of every
bin b: the sensor's irradiance under any white sky is sum_b C_b L_b, with L_b the sky's mean
radiance over the bin (W/sr/m^2), and 179 times that is lux.

Two coefficient sets are kept: *direct* (light that reaches the sensor straight from the sky,
at most through see-through surfaces: the sensor's own next-event samples and its first ray)
and *indirect* (everything after a reflection or a scattering). The annual driver adds the
sun's direct light exactly, by one shadow ray per hour (:func:`sun_transmittance`), and only
its indirect light through the coefficients, so nothing is counted twice.

The indirect contributions are also added to a coarse bin set (``Stage.sun_bins``), by
their own direction: the sun's interreflected light is spread over its coarse bin.

Bins (:class:`SkyBins`): Reinhart's subdivision of the Tregenza sky above the horizon (MF:m,
144 m^2 + 1 patches) and the same layout, at its own (coarser) MF, mirrored below it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import daylum.scene
from daylum.core.rng import sensor_streams
from daylum.core.sampling import frame
from daylum.core.units import RGB_Y_WEIGHTS as LUM
from daylum.errors import UsageError
from daylum.geometry.hits import offset_origins
from daylum.trace.integrator import Context, trace_sensors
from daylum.trace.shadow import transmit

#: patches per Tregenza row (12 deg bands from the horizon up), then the zenith cap
TREGENZA = (30, 30, 24, 24, 18, 12, 6)
#: a full sphere of radiance 1 (W/sr/m^2 in every channel): the basis sky
BASIS_ID = "daylum_basis_sky"
BASIS_SKY = ("void glow daylum_basis_glow\n0\n0\n4 1 1 1 0\n\n"
             f"daylum_basis_glow source {BASIS_ID}\n0\n0\n4 0 0 1 360\n")


def emitting(surface) -> bool:
    """A surface whose modifier chain holds a light-emitting material."""
    m = surface.modifier
    return m is not None and any(x.type in ("glow", "light", "illum", "spotlight")
                                 for x in m.chain())


def scene_sky(scene) -> list:
    """The scene's own distant sources that emit (its sky, ground glow and sun)."""
    return [s for s in scene.surfaces if s.prim.type == "source" and emitting(s)
            and s.prim.id != BASIS_ID]


def with_basis_sky(scene):
    """The scene without its own sky and sun (``scene_sky``), with the basis sky."""
    from dataclasses import replace

    own = {id(s) for s in scene_sky(scene)}
    if any(s.prim.id == BASIS_ID for s in scene.surfaces) and not own:
        return scene
    basis = daylum.scene.load_text(BASIS_SKY, "<daylum annual basis sky>")
    keep = tuple(s for s in scene.surfaces if id(s) not in own and s.prim.id != BASIS_ID)
    return replace(scene, surfaces=keep + basis.surfaces,
                   modifiers=scene.modifiers + basis.modifiers)


def basis_context(ctx):
    """The tracer context of ctx's scene under the basis sky: ctx itself when its scene
    has it, else one built once and kept on ctx (a cluster worker builds the scene from its
    files, as they are)."""
    if getattr(ctx, "_basis_ready", False):
        return ctx
    b = getattr(ctx, "_basis_ctx", None)
    if b is None:
        if any(s.prim.id == BASIS_ID for s in ctx.scene.surfaces) and not scene_sky(ctx.scene):
            ctx._basis_ready = True
            return ctx

        b = Context(with_basis_sky(ctx.scene))
        b._basis_ready = True
        ctx._basis_ctx = b
    return b


class _Layout:
    """Reinhart MF:m rows of one hemisphere: altitude bands and their patch counts."""

    def __init__(self, mf: int):
        self.mf = mf
        self.alpha = 90.0 / (7 * mf + 0.5)  # degrees per row; the cap is half a row
        self.counts = np.array([c * mf for c in TREGENZA for _ in range(mf)] + [1])
        self.start = np.concatenate([[0], np.cumsum(self.counts)[:-1]])
        self.n = int(self.counts.sum())
        lo = np.radians(np.arange(len(self.counts)) * self.alpha)
        hi = np.radians(np.minimum((np.arange(len(self.counts)) + 1) * self.alpha, 90.0))
        hi[-1] = np.pi / 2
        self.lo, self.hi = lo, hi
        self.omega = np.repeat(2 * np.pi * (np.sin(hi) - np.sin(lo)) / self.counts, self.counts)

    def index(self, z, az):
        """Patch (k,) of directions with |Dz| = z and azimuth az in [0, 2 pi)."""
        alt = np.degrees(np.arcsin(np.clip(z, 0.0, 1.0)))
        row = np.minimum((alt / self.alpha).astype(int), len(self.counts) - 1)
        cnt = self.counts[row]
        j = np.minimum((az * cnt / (2 * np.pi)).astype(int), cnt - 1)
        return self.start[row] + j

    def subsamples(self, k: int):
        """k x k directions per patch, equal in solid angle: (n*k*k, 3) with Dz >= 0, in
        patch order."""
        out = []
        f = (np.arange(k) + 0.5) / k
        for r, c in enumerate(self.counts):
            s0, s1 = np.sin(self.lo[r]), np.sin(self.hi[r])
            z = s0 + (s1 - s0) * f
            j = np.arange(c)
            az = 2 * np.pi * (j[:, None] + f[None, :]) / c  # (c, k)
            zz = np.broadcast_to(z[None, :, None], (c, k, k))
            aa = np.broadcast_to(az[:, None, :], (c, k, k))
            s = np.sqrt(1 - zz**2)
            out.append(np.stack([s * np.sin(aa), s * np.cos(aa), zz], axis=-1).reshape(-1, 3))
        return np.concatenate(out)


@dataclass(frozen=True)
class SkyBins:
    """Bins of the sphere: Reinhart MF:``mf`` above the horizon, MF:``ground_mf`` below.

    Azimuth is measured from north (+Y) towards east (+X). Bins 0..nsky-1 are the sky,
    nsky..n-1 the ground (mirrored). ``omega`` (n,) their solid angles.
    """

    mf: int = 4
    ground_mf: int = 1

    def __post_init__(self):
        if self.mf < 1 or self.ground_mf < 1:

            raise UsageError("sky subdivisions (MF) must be 1 or more")
        object.__setattr__(self, "_up", _Layout(self.mf))
        object.__setattr__(self, "_down", _Layout(self.ground_mf))

    @property
    def nsky(self) -> int:
        return self._up.n

    @property
    def n(self) -> int:
        return self._up.n + self._down.n

    @property
    def omega(self) -> np.ndarray:
        return np.concatenate([self._up.omega, self._down.omega])

    def index(self, D: np.ndarray) -> np.ndarray:
        """Bin (k,) of unit directions D (k, 3)."""
        D = np.asarray(D, float).reshape(-1, 3)
        az = np.mod(np.arctan2(D[:, 0], D[:, 1]), 2 * np.pi)
        up = D[:, 2] >= 0
        out = np.empty(len(D), np.int64)
        out[up] = self._up.index(D[up, 2], az[up])
        out[~up] = self._up.n + self._down.index(-D[~up, 2], az[~up])
        return out

    def subsamples(self, k: int = 3) -> np.ndarray:
        """k x k directions per bin (n*k*k, 3), in bin order, equal in solid angle within a
        bin: the mean of a sky over a bin's directions is its mean radiance there."""
        down = self._down.subsamples(k)
        down[:, 2] *= -1
        return np.concatenate([self._up.subsamples(k), down])

    def parents(self, mf: int) -> np.ndarray:
        """For each bin (n,), the MF:``mf`` sky bin (or this layout's ground bin) holding its
        centre: the map used to pool coefficients over coarser bins."""
        coarse = SkyBins(mf, self.ground_mf)
        return coarse.index(self.subsamples(1))


class Accumulator:
    """Luminance-weighted coefficients per (group, set, bin) of one traced chunk.

    group (lanes,) maps a path lane to its row of ``acc`` (a sensor's pass); set 0 is direct,
    1 indirect (see module doc). Next-event samples are held (``hold``) until the integrator
    knows their paths' lanes and throughputs (``flush``).
    """

    def __init__(self, bins: SkyBins, group: np.ndarray, ngroups: int,
                 sun_bins: SkyBins | None = None):
        self.bins = bins
        self.sun_bins = sun_bins
        self.width = bins.n + (sun_bins.n if sun_bins is not None else 0)
        self.group = np.asarray(group, np.int64)
        self.size = ngroups * 2 * self.width
        self.acc = np.zeros(self.size)
        self.pending: list = []

    def add(self, lanes, D, rgb, direct) -> None:
        """Add contributions rgb (k, 3) (throughput x radiance / pdf) of lanes along D; the
        indirect ones also to the coarse bins of ``sun_bins`` (after the fine bins)."""
        if len(lanes) == 0:
            return
        v = np.asarray(rgb) @ LUM
        ind = ~np.asarray(direct, bool)
        row = (self.group[lanes] * 2 + ind) * self.width
        idx = row + self.bins.index(D)
        if self.sun_bins is not None and np.any(ind):
            idx = np.concatenate([idx, row[ind] + self.bins.n + self.sun_bins.index(D[ind])])
            v = np.concatenate([v, v[ind]])
        self.acc += np.bincount(idx, weights=v, minlength=self.size)

    def hold(self, rows, D, rgb) -> None:
        """Keep next-event contributions of rows (of the current next-event call)."""
        if len(rows):
            self.pending.append((np.asarray(rows), np.asarray(D), np.asarray(rgb)))

    def flush(self, lanes, beta, direct: bool) -> None:
        """Add the held contributions: rows map to path lanes (m,) with throughputs (m, 3)."""
        for rows, D, rgb in self.pending:
            self.add(lanes[rows], D, beta[rows] * rgb, np.full(len(rows), direct))
        self.pending.clear()

    def result(self, shape) -> np.ndarray:
        return self.acc.reshape(*shape, 2, self.width)


@dataclass(frozen=True)
class Stage:
    """What a coefficient task computes (the annual study's job,
    ``daylum.drivers.coefficients``, carries it to :func:`basis_chunk`)."""

    bins: SkyBins
    #: coarse bins where the indirect coefficients are pooled as well (for the sun)
    sun_bins: object = None
    #: (h, 3) sun directions: the task is the sun rays of its sensors (sun_transmittance)
    sun: object = None


def basis_chunk(ctx, sensors, idx, passes, settings, stage) -> np.ndarray:
    """Coefficient sums (len(idx), len(passes), 2, bins.n [+ sun_bins.n]) float32 of sensors
    idx for the given pass numbers (each pass ``settings.batch`` paths; random streams as the
    grid's); with ``stage.sun``, the sensors' direct-sun factors (h, len(idx)) instead."""

    ctx = basis_context(ctx)
    if stage.sun is not None:
        return sun_transmittance(ctx, sensors[idx], stage.sun)
    bins = stage.bins
    b = settings.batch
    ns, npass = len(idx), len(passes)
    si, keys, qmc = sensor_streams(settings.seed, idx, passes, b)
    group = np.arange(len(si)) // b
    ctx.sky_basis = Accumulator(bins, group, ns * npass, stage.sun_bins)
    try:
        trace_sensors(ctx, sensors[si, :3], sensors[si, 3:6], keys, settings, qmc=qmc)
        return ctx.sky_basis.result((ns, npass)).astype(np.float32)
    finally:
        ctx.sky_basis = None


#: shadow rays traced together
RAYS = 1 << 18
#: sun's half angle (degrees, as gendaylit's disc) and the disc directions of a penumbra
SUN_HALF_ANGLE = 0.2665
RIM = 8  # directions on the disc's rim tested with the centre
DISC = 64  # directions over the disc where the rim and centre disagree


def _disc_offsets(k: int, rim: bool):
    """(k, 2) offsets in units of the disc's radius: k points on the rim at 0.95, or k
    stratified points equal in area over the disc (a Fibonacci spiral)."""
    if rim:
        a = 2 * np.pi * np.arange(k) / k
        return 0.95 * np.column_stack([np.cos(a), np.sin(a)])
    i = np.arange(k) + 0.5
    r = np.sqrt(i / k)
    a = i * np.pi * (3 - np.sqrt(5))
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def _towards(ctx, P, N, eps, D):
    """Luminance transmittance x cos (m,) of shadow rays from P along D (m, 3)."""

    cos = np.einsum("ij,ij->i", D, N)
    out = np.zeros(len(P))
    ok = np.flatnonzero(cos > 0)
    for a in range(0, len(ok), RAYS):
        j = ok[a:a + RAYS]
        org = offset_origins(P[j], N[j], eps[j], D[j])
        T = transmit(ctx.geom, ctx.mats, org, D[j], np.full(len(j), np.inf),
                     np.zeros(len(j), bool), None, getattr(ctx, "anti_sub", None))
        out[j] = (T @ LUM) * cos[j]
    return out


def sun_transmittance(ctx, sensors, dirs) -> np.ndarray:
    """Direct-sun factor (h, n) float32 of sensors (n, 6) for sun directions dirs (h, 3):
    the mean over the sun's disc (0.533 deg, uniform radiance) of cos(incidence) times the
    luminance-weighted transmittance along the way (0 behind the sensor or blocked). Times
    the sun's direct-normal illuminance it is the sensor's illuminance from the disc.

    One shadow ray to the centre and RIM to the rim decide; where they disagree (the sensor
    is in a penumbra) DISC rays spread over the disc give the lit share.
    """
    P, N = sensors[:, :3], sensors[:, 3:6]
    n, h = len(P), len(dirs)
    out = np.zeros((h, n), np.float32)
    if n == 0 or h == 0:
        return out

    dirs = np.asarray(dirs, float)
    tu, tv = frame(dirs)
    rad = np.tan(np.radians(SUN_HALF_ANGLE))
    eps = ctx.geom.eps_at(P)
    hh, ss = np.nonzero(dirs @ N.T > -rad)  # the disc can reach the front of the sensor
    if len(hh) == 0:
        return out

    def rays(offsets, hi, si):
        """Values (len(hi), len(offsets)) of the rays through the disc offsets."""
        vals = np.zeros((len(hi), len(offsets)))
        for k, (x, y) in enumerate(offsets):
            D = dirs[hi] + rad * (x * tu[hi] + y * tv[hi])
            D /= np.linalg.norm(D, axis=1, keepdims=True)
            vals[:, k] = _towards(ctx, P[si], N[si], eps[si], D)
        return vals

    first = rays(np.vstack([[0.0, 0.0], _disc_offsets(RIM, True)]), hh, ss)
    lit = first > 0
    mixed = lit.any(axis=1) & ~lit.all(axis=1)
    out[hh, ss] = first[:, 0]
    m = np.flatnonzero(mixed)
    if len(m):
        out[hh[m], ss[m]] = rays(_disc_offsets(DISC, False), hh[m], ss[m]).mean(axis=1)
    return out
