"""Counter-based random numbers: a value depends only on (seed, sensor, pass, sample, segment,
decision).

No generator state is carried between lanes, so the numbers a sensor gets do not depend on how
sensors are chunked or which worker runs them.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_G = np.uint64(0x9E3779B97F4A7C15)
_S30 = np.uint64(30)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_S11 = np.uint64(11)


def mix(x: np.ndarray) -> np.ndarray:
    """splitmix64 finaliser (uint64 -> uint64, bijective)."""
    x = (x ^ (x >> _S30)) * _M1
    x = (x ^ (x >> _S27)) * _M2
    return x ^ (x >> _S31)


def lane_keys(seed: int, sensor: np.ndarray, pass_: np.ndarray, sample: np.ndarray) -> np.ndarray:
    """Keys (n,) uint64 of paths identified by sensor index, pass and sample within the pass."""
    with np.errstate(over="ignore"):
        k = mix(np.full(np.shape(sensor), np.uint64(seed & 0xFFFFFFFFFFFFFFFF)) + _G)
        k = mix(k ^ (np.asarray(sensor, dtype=np.uint64) * _G))
        k = mix(k ^ (np.asarray(pass_, dtype=np.uint64) * _M1 + _G))
        k = mix(k ^ (np.asarray(sample, dtype=np.uint64) * _M2 + _G))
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


class Dim(IntEnum):
    """Every random decision of a path, by name: the one table of random dimensions.

    A number drawn for a decision is keyed by (lane key, segment, decision, index, component):
    ``index`` tells apart the members of an indexed decision (local source i, distant source
    j, mixture level l), ``component`` the numbers one decision needs (a direction takes two).
    ``code`` packs the three into one integer without overlap, so two decisions can never
    read the same numbers, however many light sources a scene has.
    """

    SENSOR_DIRECTION = 1    # first direction from a sensor (2 numbers, or R2 with qmc)
    SENSOR_DIFFUSER = 2     # the first direction towards a diffusing window or the cosine
    LOCAL_PICK = 3          # which local source next-event estimation samples (by power)
    LOCAL_SOURCE = 4        # per local source: a point on it (3 numbers)
    SUN = 5                 # per distant source: a direction in its cone (2)
    VIRTUAL_SUN = 6         # per virtual sun (mirror or prism image of a sun): 2
    VIRTUAL_LOCAL_PICK = 7  # which virtual local source, when there are many
    VIRTUAL_LOCAL = 8       # per virtual local source: a point on the source (3)
    SKY = 9                 # sky map or portal (0), a map direction (1-3), a portal point (4)
    GLASS = 10              # transmitted or reflected at glass
    DIELECTRIC = 11         # refracted or reflected at a dielectric face
    REDIRECT = 12           # which of a prism's two redirections
    SCATTER = 13            # a new direction from a normal material's lobes (3)
    ROULETTE = 14           # Russian roulette
    MIXTURE = 15            # per nesting level: foreground or background of a mixture
    MEDIUM = 16             # a point on the segment in a mist (0) and on its source (1-3)
    CACHE_PROBE = 17        # a cosine direction of an irradiance-cache probe (2)


#: bits of a decision code: component (8), index (32), decision (the rest)
_COMP_BITS, _INDEX_BITS = 8, 32


def code(dim: Dim, index: int = 0, comp: int = 0) -> int:
    """The integer of one random dimension; distinct for every (dim, index, comp)."""
    if not (0 <= comp < 1 << _COMP_BITS and 0 <= index < 1 << _INDEX_BITS):
        raise ValueError(f"random dimension {Dim(dim).name}[{index}].{comp} out of range")
    return (int(dim) << (_COMP_BITS + _INDEX_BITS)) | (index << _COMP_BITS) | comp


#: when a list, every draw appends (dim, index, comp, values): for tests of independence
TAP: list | None = None


def segment_keys(keys: np.ndarray, seg) -> np.ndarray:
    """Keys (n,) of the lanes' vertex at path segment ``seg`` (int or (n,)): every decision
    at that vertex draws from them (segment 0 is the sensor or camera itself)."""
    with np.errstate(over="ignore"):
        s = np.asarray(seg, dtype=np.uint64) * _M2 + _G
        return mix(keys ^ mix(s))


def _unit(x: np.ndarray) -> np.ndarray:
    return (x >> _S11).astype(np.float64) * (1.0 / 9007199254740992.0)


def uniform(keys: np.ndarray, dim: Dim, index: int = 0, comp: int = 0) -> np.ndarray:
    """Uniform numbers (n,) in [0, 1) of decision ``dim`` for vertex keys (``segment_keys``)."""
    c = np.uint64(code(dim, index, comp))
    with np.errstate(over="ignore"):
        x = _unit(mix(keys ^ (mix(np.array([c]))[0] + _G)))
    if TAP is not None:
        TAP.append((Dim(dim), index, comp, x))
    return x


_R2 = 1.32471795724474602596  # plastic number: R2 low-discrepancy sequence


def r2(seq: np.ndarray, skey: np.ndarray, dim: Dim, index: int = 0,
       comp: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Two low-discrepancy coordinates (n,) each: the R2 sequence at index seq, shifted.

    The shift (Cranley-Patterson rotation) comes from the per-sensor key and the decision,
    so each sensor's samples are well spread over [0, 1)^2 and still random between sensors.
    """
    s = np.asarray(seq, dtype=np.float64)
    a = uniform(skey, dim, index, comp)
    b = uniform(skey, dim, index, comp + 1)
    u1 = np.mod(a + s / _R2, 1.0)
    u2 = np.mod(b + s / (_R2 * _R2), 1.0)
    return u1, u2


def pair(keys, lanes, dim: Dim, index: int, qmc, comp: int = 0):
    """Components comp, comp + 1 of decision (dim, index) for the lanes: low-discrepancy when
    qmc is given."""
    if qmc is None:
        return uniform(keys[lanes], dim, index, comp), uniform(keys[lanes], dim, index, comp + 1)
    return r2(qmc[0][lanes], qmc[1][lanes], dim, index, comp)
