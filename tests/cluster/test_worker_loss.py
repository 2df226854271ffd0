"""A worker process killed in the middle of a run costs only its chunks: dask recomputes
them elsewhere and the numbers still equal a local run bit for bit."""

from __future__ import annotations

import os
import signal

import numpy as np

from tests.cluster.conftest import room_sensors, start_cluster


def test_killed_worker_loses_nothing(room, monkeypatch):
    import daylum.drivers
    import daylum.scene
    from daylum.cluster import dask_runner
    from daylum.drivers import passes as grid

    scene = daylum.scene.load(room)
    s = room_sensors(6)
    # many bounces: chunks long enough that the victim holds some when it dies
    kw = dict(samples=32, bounces=1000, seed=3, target_error=0)
    monkeypatch.setattr(grid, "CHUNK_LANES", 2 * 64)  # 2 sensors per chunk: 18 chunks
    ref = daylum.drivers.irradiance(scene, s, workers=1, **kw)
    cluster, client = start_cluster()
    try:
        before = client.run(os.getpid)
        victim = sorted(before.values())[-1]
        seen = []

        def progress(done, total):
            seen.append((done, total))
            if len(seen) == 1:  # the first chunk is in: kill a worker while others run
                os.kill(victim, signal.SIGKILL)

        got = daylum.drivers.irradiance(scene, s, progress=progress,
                                      runner=dask_runner(client, paths=[room]), **kw)
        after = client.run(os.getpid, on_error="ignore")  # a dead worker may still be listed
        redone = client.run_on_scheduler(_interrupted_chunks)
    finally:
        client.close()
        cluster.close()
    assert victim not in after.values()  # the process really died (the nanny replaced it)
    assert redone  # chunks were running (or held) on it when it died and were redone
    assert seen[-1][0] == seen[-1][1] == len(s) * 2 and len(seen) == 18
    for f in ("rgb", "rgb_stderr", "lux", "lux_stderr", "samples"):
        assert np.array_equal(getattr(ref, f), getattr(got, f)), f


def _interrupted_chunks(dask_scheduler=None):
    """Keys of chunk tasks (running, or done and not yet fetched) that the scheduler took back
    because their worker was lost (transition log: key, start, finish, _, stimulus, ...)."""
    return sorted({t[0] for t in dask_scheduler.transition_log
                   if str(t[0]).startswith("daylum-chunk") and t[1] in ("processing", "memory")
                   and t[2] == "released" and str(t[4]).startswith(("handle-worker-cleanup",
                                                                     "remove-worker"))})
