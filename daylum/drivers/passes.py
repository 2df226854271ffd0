"""The pass scheduler of sensor grids: passes of paths per row, batch means, target error.

A pass gives every active row (sensor or cache record) ``batch`` paths; its mean is one
batch. The estimate is the mean over batches, its standard error the spread of the batch
means / sqrt(batches). Passes continue for rows above ``target_error`` until ``max_samples``
or ``time_limit``. Work is split into chunks of rows run as tasks of a runner
(``daylum.drivers.runner``); random streams are keyed by (seed, row, pass, sample), so
results do not depend on chunking or on the number of workers.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from daylum.core.rng import sensor_streams
from daylum.core.units import rgb_to_lux
from daylum.trace.cache import IrradianceCache
from daylum.trace.integrator import trace_sensors
from daylum.trace.settings import Settings

CHUNK_LANES = 1 << 15  # paths traced together in one wavefront (2^16: +80 MB a process, no faster)
PROGRESS_STEPS = 12  # chunks per round at least, when a progress bar is shown


@dataclass(frozen=True)
class SensorPaths:
    """The job of a grid pass: batch sums (len(idx), len(passes), 3) of rows idx (x y z dx dy
    dz) for the task's pass numbers.

    cache : an IrradianceCache where paths end at their first plain diffuse hit (the gather
        stage); the result is then (sums, (row, record, lux weight) arrays).
    rest_only : the records' stage of a cache: E_rest (no light sampled at the row itself,
        the sampled sources left to next-event estimation at the hits that use the record).
    """

    settings: Settings
    cache: IrradianceCache | None = None
    rest_only: bool = False

    def __call__(self, worker, rows, idx, passes):

        st = self.settings
        b = st.batch
        ns, npass = len(idx), len(passes)
        si, keys, qmc = sensor_streams(st.seed, idx, passes, b)
        at = np.repeat(np.arange(ns), npass * b)  # rows[at] is row si
        log = [] if self.cache is not None else None
        est = trace_sensors(worker.context(), rows[at, :3], rows[at, 3:6], keys, st,
                            qmc=qmc, sensor_nee=not self.rest_only, rest_only=self.rest_only,
                            cache=self.cache, log=log)
        sums = est.reshape(ns, npass, b, 3).sum(axis=2)
        if log is None:
            return sums
        return sums, _usage(log, idx, npass * b, len(self.cache))


def _usage(log, idx, lanes_per_sensor, nrec):
    """The sensors' summed weights on each record: (sensor, record, weight) arrays."""
    lane, rec, g = joined(log)
    pos, rec, tot = sum_pairs(lane // lanes_per_sensor, rec, g, nrec)
    return np.asarray(idx)[pos], rec, tot


def joined(triples):
    """(a, b, c) arrays: the concatenation of a list of (a, b, c) array triples."""
    if not triples:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    return tuple(np.concatenate([t[k] for t in triples]) for k in range(3))


def sum_pairs(a, b, w, nb):
    """Weights w summed over equal (a, b) pairs (b < nb): (a, b, sum) for each pair."""
    key = np.asarray(a, np.int64) * nb + b
    u, inv = np.unique(key, return_inverse=True)
    return u // nb, u % nb, np.bincount(inv.reshape(-1), weights=w)


def chunks(active, npass, settings, nworkers, min_chunks=1):
    """Rows ``active`` cut into chunks of about CHUNK_LANES paths (npass passes of
    settings.batch each), at least two chunks a worker and ``min_chunks`` in all."""
    lanes_per_sensor = npass * settings.batch
    per = max(1, CHUNK_LANES // lanes_per_sensor)
    if nworkers > 1:
        per = max(1, min(per, -(-len(active) // (2 * nworkers))))
    per = max(1, min(per, -(-len(active) // min_chunks)))
    return [active[a:a + per] for a in range(0, len(active), per)]


class Acc:
    """Batch-mean sums of a set of rows: mean (n, 3), var_mean (n, 3) its variance, lux (n,)
    and var_lux_mean (n,), nb (n,) batches; with a cache, the record noise is included."""

    def __init__(self, n):
        self.sums = np.zeros((n, 3))
        self.sq = np.zeros((n, 3))
        self.sq_lux = np.zeros(n)
        self.nb = np.zeros(n, int)
        self.use = []
        self.timed_out = False  # the time limit ended the sampling

    def add(self, idx, r, batch):
        if isinstance(r, tuple):
            r, use = r
            self.use.append(use)
        m = r / batch  # batch means
        self.sums[idx] += m.sum(axis=1)
        self.sq[idx] += (m**2).sum(axis=1)
        self.sq_lux[idx] += (rgb_to_lux(m) ** 2).sum(axis=1)
        self.nb[idx] += m.shape[1]

    def lux_and_var(self, rows):
        """Mean lux (k,) of rows and the variance of that mean (k,), from the batches."""
        nb = self.nb[rows]
        lux = rgb_to_lux(self.sums[rows] / nb[:, None])
        return lux, np.maximum(self.sq_lux[rows] / nb - lux**2, 0) / np.maximum(nb - 1, 1)

    def finish(self, batch, cache=None):
        nb = self.nb
        self.mean = self.sums / nb[:, None]
        self.var_mean = np.maximum(self.sq / nb[:, None] - self.mean**2, 0.0) / \
            np.maximum(nb - 1, 1)[:, None]
        self.lux, self.var_lux_mean = self.lux_and_var(slice(None))
        self.var_cache_lux = np.zeros(len(nb))
        if cache is not None and self.use:
            s, rec, G = sum_pairs(*joined(self.use), len(cache))
            c = G / (nb[s] * batch)  # the sensor mean's weight on the record
            n = len(nb)
            self.var_cache_lux = np.bincount(s, weights=c**2 * cache.var_lux[rec], minlength=n)
            self.var_lux_mean = self.var_lux_mean + self.var_cache_lux
            for ch in range(3):
                self.var_mean[:, ch] += np.bincount(s, weights=c**2 * cache.var[rec, ch],
                                                    minlength=n)
        return self


def passes(runner, rows, job: SensorPaths, progress=None, t0=None) -> Acc:
    """Passes of ``job`` over rows (n, 6) until each reaches its target error (module doc)."""
    settings = job.settings
    t0 = time.perf_counter() if t0 is None else t0
    n = len(rows)
    acc = Acc(n)
    first = max(2, -(-settings.samples // settings.batch))
    cap = max(first, settings.max_samples // settings.batch)
    active = np.arange(n)
    npass = first
    done_pass = 0
    total_work = n * first
    work = 0
    while len(active):
        numbers = np.arange(done_pass, done_pass + npass)
        # a progress bar gets at least PROGRESS_STEPS chunks per round to move through
        # (the numbers do not depend on the chunks)
        tasks = [(c, numbers) for c in chunks(active, npass, settings, runner.nworkers,
                                              PROGRESS_STEPS if progress else 1)]
        for (idx, _), r in zip(tasks, runner.map(job, rows, tasks)):
            acc.add(idx, r, settings.batch)
            work += len(idx) * npass
            if progress is not None:
                progress(work, max(total_work, work))
        done_pass += npass
        if settings.target_error <= 0:
            break
        if settings.time_limit and time.perf_counter() - t0 > settings.time_limit:
            acc.timed_out = True
            break
        mean_lux, var = acc.lux_and_var(active)
        need = (np.sqrt(var) > settings.target_error * np.abs(mean_lux)) & (acc.nb[active] < cap)
        active = active[need]
        npass = min(done_pass, cap - done_pass)
        if npass <= 0:
            break
        total_work = work + len(active) * npass
    return acc.finish(settings.batch, job.cache)
