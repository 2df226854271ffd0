"""Guided first directions at sensors: where a short pilot found light, sample more.

A sensor that sees the sky through a small opening, or a bright diffusing window, gets its
light from a small part of its hemisphere that cosine sampling rarely finds. Before the
passes of a chunk, a pilot of ``PILOT`` cosine-distributed one-bounce paths per sensor
(keyed by the sensor alone, so the same for any chunking or worker) fills a histogram over
the projected unit disk of the hemisphere (``NG`` x ``NG`` cells). The first direction is
then drawn from an equal mixture of cosine sampling and that histogram; the mixture pdf
enters the path
weight and the MIS weights of the sensor's light samples, so the estimate stays unbiased
whatever the pilot found.
"""

from __future__ import annotations

import numpy as np

from daylum.trace.rng import lane_keys, r2
from daylum.trace.sampling import frame, pick_rescaled

NG = 16                 # cells per side of the grid over the projected unit disk
NBINS = NG * NG
CELL = (2.0 / NG) ** 2  # cell area on the disk
PILOT = 256
PILOT_PASS = 2**31 - 1  # pass number reserved for the pilot's random streams
MIX = 0.5               # share of cosine sampling in the mixture
SPREAD = 2              # a pilot hit lights its cell and this many cells around it
WIDE = 0.25             # no guide when this share of pilot paths or more found light


def pilot_guides(ctx, sensors: np.ndarray, idx: np.ndarray, settings) -> np.ndarray | None:
    """Guide weights (len(idx), NBINS) summing to 1 per sensor (rows of zeros: no guide).

    Cells are a grid over the projected unit disk of the sensor's hemisphere (uniform on the
    disk is cosine sampling); each pilot path's light is spread over its cell's
    neighbourhood (``SPREAD``) so that few pilot hits still cover an opening.
    """
    from dataclasses import replace

    from daylum.trace.integrator import trace_sensors

    cache = ctx.__dict__.setdefault("_guides", {})
    keys_c = [(settings.seed, int(i), sensors[i, :6].tobytes()) for i in idx]
    if all(k in cache for k in keys_c):
        w = np.array([cache[k] for k in keys_c])
        return w if np.any(w.sum(axis=1) > 0) else None
    ns = len(idx)
    si = np.repeat(idx, PILOT)
    ji = np.tile(np.arange(PILOT), ns)
    keys = lane_keys(settings.seed, si, np.full(len(si), PILOT_PASS), ji)
    skey = lane_keys(settings.seed ^ 0x5EED, si, np.zeros_like(si), np.zeros_like(si))
    pilot = replace(settings, bounces=min(settings.bounces, 1), direct_only=False)
    est = trace_sensors(ctx, sensors[si, :3], sensors[si, 3:6], keys, pilot, qmc=(ji, skey),
                        sensor_nee=False)
    lum = np.maximum(est @ np.array([0.265, 0.670, 0.065]), 0.0)
    u1, u2 = r2(ji, skey, 0)
    r = np.sqrt(u1)
    x, y = r * np.cos(2 * np.pi * u2), r * np.sin(2 * np.pi * u2)
    ci, cj = _cell(x, y)
    hist = np.zeros((ns, NG + 2 * SPREAD, NG + 2 * SPREAD))
    row = np.repeat(np.arange(ns), PILOT)
    for di in range(2 * SPREAD + 1):
        for dj in range(2 * SPREAD + 1):
            np.add.at(hist, (row, ci + di, cj + dj), lum)
    hist = hist[:, SPREAD:-SPREAD, SPREAD:-SPREAD].reshape(ns, NBINS)
    # light from a large part of the hemisphere: cosine sampling is already good
    lit = (lum.reshape(ns, PILOT) > 0).mean(axis=1)
    hist[lit >= WIDE] = 0.0
    tot = hist.sum(axis=1, keepdims=True)
    w = np.divide(hist, tot, out=np.zeros_like(hist), where=tot > 0)
    if len(cache) > 200_000:
        cache.clear()
    cache.update(zip(keys_c, w))
    return w if np.any(tot > 0) else None


def _cell(x, y):
    i = np.clip(((x + 1) * NG / 2).astype(int), 0, NG - 1)
    j = np.clip(((y + 1) * NG / 2).astype(int), 0, NG - 1)
    return i, j


def sample_disk(w: np.ndarray, ua, ub, usel):
    """Points (x, y) on the projected disk from the cosine/guide mixture and their density
    p (n,) on the disk (1/pi for cosine sampling; 0 for points outside the disk)."""
    has = w.sum(axis=1) > 0
    guided = has & (usel >= MIX)
    r = np.sqrt(ua)
    x = r * np.cos(2 * np.pi * ub)
    y = r * np.sin(2 * np.pi * ub)
    k, a = pick_rescaled(np.cumsum(w, axis=1), ua)
    gi, gj = np.divmod(k, NG)
    x = np.where(guided, -1 + (gi + a) * 2 / NG, x)
    y = np.where(guided, -1 + (gj + ub) * 2 / NG, y)
    return x, y, density(w, x, y)


def density(w: np.ndarray, x, y) -> np.ndarray:
    """Mixture density (n,) on the projected disk at (x, y) for guide rows w (n, NBINS)."""
    has = w.sum(axis=1) > 0
    i, j = _cell(x, y)
    wb = np.take_along_axis(w, (i * NG + j)[:, None], 1)[:, 0]
    p = np.where(has, MIX / np.pi + (1 - MIX) * wb / CELL, 1 / np.pi)
    return np.where(x * x + y * y < 1.0, p, 0.0)


def disk_of(N: np.ndarray, wi: np.ndarray):
    """Projected-disk coordinates (x, y) of directions wi around normals N."""
    t, s = frame(N)
    return np.einsum("ij,ij->i", wi, t), np.einsum("ij,ij->i", wi, s)
