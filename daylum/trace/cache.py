"""The indirect-irradiance cache of grids and pictures (Radiance's ambient cache, one level).

A dense grid of sensors looks at the same few surfaces over and over: tracing a whole path
for every look repeats the same interreflection many thousand times. With the cache a
sensor's path ends at its first purely diffuse hit x, where the light leaving x is

    L(x) = rho(x) / pi * (E_direct(x) + E_rest(x))

E_direct by next-event estimation at x with full weight (every light source, sun, sky and
portal once, no MIS share left to scattered rays) and E_rest, the irradiance at x from
everything else (interreflected light, and light no source sampling covers), interpolated
from records. A record is a point on a diffuse surface whose E_rest was traced with full
paths whose first segment does not count the sampled sources (pdf 0 in the MIS state): the
two parts add up to the whole irradiance with nothing counted twice.

Records (placed and traced by the drivers' cache stages, ``daylum.drivers.cache``) each have
a point, a facing normal and the harmonic mean distance R of the surfaces around it, and
serve points x with Radiance's error measure ``|x - x_i| / R_i + sqrt(1 - n.n_i) < a`` (a =
``cache_accuracy``) that lie in their plane: :class:`IrradianceCache` is that lookup, used
by the integrator at a hit. A hit that no record serves goes on as an ordinary path, so a
missing record costs time, never accuracy. The noise of the records is carried into each
sensor's standard error (the sensor's weight on every record it used, times that record's
variance); the interpolation itself is the approximation, as in Radiance.
"""

from __future__ import annotations

import numpy as np

#: nearest records looked at per query
K = 8


def cacheable(mats, m: np.ndarray) -> np.ndarray:
    """(n,) bool: materials m are plain Lambertian reflectors (no specular, no transmission)
    that reflect something (a black surface needs no records): their family says so."""
    out = np.zeros(len(m), bool)
    k = mats.kind[m]
    for kind, fam in mats.families.items():
        j = np.flatnonzero(k == kind)
        if len(j):
            out[j] = fam.cacheable(mats, m[j])
    return out


class IrradianceCache:
    """Records: points P (r, 3), facing normals N (r, 3), radius R (r,), E_rest (r, 3) W/m^2,
    its variance of the mean var (r, 3) and the variance of its lux var_lux (r,); without
    E (records placed, not yet traced) the values are zero."""

    def __init__(self, P, N, R, E=None, var=None, var_lux=None, accuracy=0.2):
        self.P = np.asarray(P, float)
        self.N = np.asarray(N, float)
        self.R = np.asarray(R, float)
        r = len(self.P)
        self.E = np.zeros((r, 3)) if E is None else np.asarray(E, float)
        self.var = np.zeros((r, 3)) if var is None else np.asarray(var, float)
        self.var_lux = np.zeros(r) if var_lux is None else np.asarray(var_lux, float)
        self.a = float(accuracy)
        self._tree = None

    def __len__(self) -> int:
        return len(self.P)

    def __getstate__(self):
        d = dict(self.__dict__)
        d["_tree"] = None  # rebuilt where it is used
        return d

    def _kd(self):
        if self._tree is None:
            from scipy.spatial import cKDTree

            self._tree = cKDTree(self.P)
        return self._tree

    def weights(self, x: np.ndarray, n: np.ndarray):
        """Records serving points x with facing normals n (q, 3): (rec (q, K) indices, w (q, K)
        normalized weights, 0 where unused; ok (q,) served by at least one record)."""
        q = len(x)
        if len(self) == 0 or q == 0:
            return np.zeros((q, K), int), np.zeros((q, K)), np.zeros(q, bool)
        k = min(K, len(self))
        rmax = self.a * np.max(self.R[np.isfinite(self.R)], initial=0.0)
        dist, rec = self._kd().query(x, k=k, distance_upper_bound=max(rmax, 1e-12))
        dist = dist.reshape(q, k)
        rec = rec.reshape(q, k)
        found = rec < len(self)
        r = np.where(found, rec, 0)
        Ri = self.R[r]
        ndot = np.einsum("qkj,qj->qk", self.N[r], n)
        dist = np.where(found, dist, 0.0)  # inf where no record was found
        err = dist / Ri + np.sqrt(np.maximum(0.0, 1.0 - ndot))
        # the record must lie in the point's plane (not on a nearby parallel surface)
        off = np.abs(np.einsum("qkj,qkj->qk", x[:, None, :] - self.P[r], self.N[r]))
        use = found & (ndot > 0) & (err < self.a) & (off <= 0.05 * self.a * Ri + 1e-9)
        w = np.where(use, (1.0 - err / self.a) ** 2, 0.0)
        tot = w.sum(axis=1)
        ok = tot > 0
        w = w / np.where(ok, tot, 1.0)[:, None]
        return r, w, ok

    def value(self, rec, w) -> np.ndarray:
        """Interpolated E_rest (q, 3) from weights()."""
        return np.einsum("qk,qkc->qc", w, self.E[rec])
