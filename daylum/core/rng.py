"""Counter-based random numbers: a value depends only on (seed, sensor, pass, sample, dim).

No generator state is carried between lanes, so the numbers a sensor gets do not depend on how
sensors are chunked or which worker runs them.
"""

from __future__ import annotations

import numpy as np

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_G = np.uint64(0x9E3779B97F4A7C15)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_S11 = np.uint64(11)


def _mix(x: np.ndarray) -> np.ndarray:
    """splitmix64 finaliser (uint64 -> uint64, bijective)."""
    x = (x ^ (x >> _S30)) * _M1
    x = (x ^ (x >> _S27)) * _M2
    return x ^ (x >> _S31)


def lane_keys(seed: int, sensor: np.ndarray, pass_: np.ndarray, sample: np.ndarray) -> np.ndarray:
    """Keys (n,) uint64 of paths identified by sensor index, pass and sample within the pass."""
    with np.errstate(over="ignore"):
        k = _mix(np.full(np.shape(sensor), np.uint64(seed & 0xFFFFFFFFFFFFFFFF)) + _G)
        k = _mix(k ^ (np.asarray(sensor, dtype=np.uint64) * _G))
        k = _mix(k ^ (np.asarray(pass_, dtype=np.uint64) * _M1 + _G))
        k = _mix(k ^ (np.asarray(sample, dtype=np.uint64) * _M2 + _G))
    return k


def sensor_streams(seed: int, idx, passes, batch: int):
    """The lanes of sensors ``idx`` for pass numbers ``passes``, ``batch`` paths a pass, in
    sensor-major order: (si (n,) sensor of each lane, keys (n,) random streams, (seq, skey)
    the sample number within its sensor and the sensor's key, for ``r2``)."""
    ns, npass = len(idx), len(passes)
    si = np.repeat(idx, npass * batch)
    pi = np.tile(np.repeat(passes, batch), ns)
    ji = np.tile(np.arange(batch), ns * npass)
    keys = lane_keys(seed, si, pi, ji)
    skey = lane_keys(seed, si, np.zeros_like(si), np.zeros_like(si))
    return si, keys, (pi * batch + ji, skey)


def uniform(keys: np.ndarray, dim: int) -> np.ndarray:
    """Uniform numbers (n,) in [0, 1) for lane keys and a dimension number (bounce*64 + k)."""
    with np.errstate(over="ignore"):
        x = _mix(keys ^ (np.uint64(dim + 1) * _G))
    return (x >> _S11).astype(np.float64) * (1.0 / 9007199254740992.0)


def uniform2(keys: np.ndarray, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """Two independent uniform arrays for dimensions ``dim`` and ``dim + 1``."""
    return uniform(keys, dim), uniform(keys, dim + 1)


_R2 = 1.32471795724474602596  # plastic number: R2 low-discrepancy sequence


def r2(seq: np.ndarray, skey: np.ndarray, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """Two low-discrepancy coordinates (n,) each: the R2 sequence at index seq, shifted.

    The shift (Cranley-Patterson rotation) comes from the per-sensor key and the dimension,
    so each sensor's samples are well spread over [0, 1)^2 and still random between sensors.
    """
    s = np.asarray(seq, dtype=np.float64)
    a = uniform(skey, dim * 2 + 7001)
    b = uniform(skey, dim * 2 + 7002)
    u1 = np.mod(a + s / _R2, 1.0)
    u2 = np.mod(b + s / (_R2 * _R2), 1.0)
    return u1, u2
