"""Grids on a real dask cluster on loopback (2 worker processes) against local runs, bit for
bit: any chunking, --target-error passes, the worker-side scene cache, failing chunks."""

from __future__ import annotations

import re

import numpy as np
import pytest

from tests.cluster.conftest import room_sensors

FAST = dict(samples=32, bounces=1, seed=11, target_error=0)


def _local(scene, s, **kw):
    import daylum.drivers
    return daylum.drivers.irradiance(scene, s, workers=1, **kw)


def _cluster(client, scene, path, s, progress=None, **kw):
    import daylum.drivers
    from daylum.cluster import dask_runner

    return daylum.drivers.irradiance(scene, s, progress=progress,
                                   runner=dask_runner(client, paths=[path]), **kw)


def _same(a, b):
    for f in ("rgb", "rgb_stderr", "lux", "lux_stderr", "samples"):
        assert np.array_equal(getattr(a, f), getattr(b, f)), f


def test_same_bits_as_local_for_any_chunking(dask_client, room, monkeypatch):
    """The cluster gives the local numbers bit for bit, with few large chunks and with many
    small ones (random streams are keyed by sensor and pass, never by chunk or worker);
    progress comes chunk by chunk and ends at the total; each worker process builds the
    scene at most once however many chunks it runs."""
    import daylum.scene
    from daylum.cluster import worker
    from daylum.cluster.package import pack
    from daylum.drivers import passes as grid

    scene = daylum.scene.load(room)
    s = room_sensors(6)
    ref = _local(scene, s, **FAST)
    seen = []
    a = _cluster(dask_client, scene, room, s, progress=lambda d, t: seen.append((d, t)), **FAST)
    _same(ref, a)
    monkeypatch.setattr(grid, "CHUNK_LANES", 3 * 32)  # 3 sensors per chunk: 12 chunks
    b = _cluster(dask_client, scene, room, s, progress=lambda d, t: seen.append((d, t)), **FAST)
    _same(ref, b)
    assert len(seen) >= 12 and seen[-1][0] == seen[-1][1] == len(s) * 2
    key = pack(scene, [room]).key
    st = dask_client.run(worker.stats)
    assert sum(v["chunks"] for v in st.values()) >= 12 + 1
    assert sum(v["built"].get(key, 0) for v in st.values()) >= 1
    assert all(v["built"].get(key, 0) <= 1 for v in st.values())


def test_irradiance_cache_same_bits_on_the_cluster(dask_client, room):
    """With the irradiance cache (probes, record radii, records and the gathering sensors
    all run as cluster chunks) the numbers are the local ones bit for bit."""
    import daylum.scene

    scene = daylum.scene.load(room)
    s = room_sensors(4)
    kw = dict(FAST, bounces=3, cache="on")
    ref = _local(scene, s, **kw)
    got = _cluster(dask_client, scene, room, s, **kw)
    assert ref.settings["cache_records"] > 0
    assert got.settings["cache_records"] == ref.settings["cache_records"]
    _same(ref, got)


def test_target_error_across_the_cluster(dask_client, room):
    """--target-error: the driver continues passes for sensors still above it with the
    chunk sums from the workers, exactly as a local run."""
    import daylum.scene

    scene = daylum.scene.load(room)
    s = room_sensors(4)
    kw = dict(FAST, target_error=0.03)
    ref = _local(scene, s, **kw)
    got = _cluster(dask_client, scene, room, s, **kw)
    _same(ref, got)
    assert got.samples.max() > FAST["samples"]  # more passes happened
    assert len(np.unique(got.samples)) > 1  # only where needed


def test_failing_chunk_names_its_sensors(dask_client, tmp_path):
    """A chunk whose function file gives NaN fails with a ChunkError that names the sensors
    of that chunk (those of the second room only) and the .cal file:line."""
    import daylum.scene
    from daylum.cluster import ChunkError
    from daylum.drivers import passes as grid

    path = _two_rooms(tmp_path)
    scene = daylum.scene.load(path)
    s = _two_room_sensors()
    grid_chunk = grid.CHUNK_LANES
    try:
        grid.CHUNK_LANES = 4 * 64  # 2 passes of 32 paths: 4 sensors per chunk
        with pytest.raises(ChunkError) as ei:
            _cluster(dask_client, scene, path, s, samples=32, bounces=1)
    finally:
        grid.CHUNK_LANES = grid_chunk
    err = ei.value
    assert err.file == str(path.parent / "bad.cal") and err.line == 2
    # a chunk of the second room (sensors 9-12 or 13-16, 1-based), named in the message
    assert list(err.sensors) in ([8, 9, 10, 11], [12, 13, 14, 15])
    first = err.sensors[0] + 1
    assert f"sensors {first}-{first + 3} of 16" in str(err)


def _two_rooms(tmp_path):
    (tmp_path / "bad.cal").write_text("{ NaN on purpose }\nbad = sqrt(Px - 100);\n")
    path = tmp_path / "two.rad"
    path.write_text("""void light lamp 0 0 3 50 50 50
lamp sphere bulbA 0 0 4 2 2 2.5 0.1
lamp sphere bulbB 0 0 4 12 2 2.5 0.1
void plastic white 0 0 5 .6 .6 .6 0 0
void brightfunc badpat 2 bad bad.cal 0 0
badpat plastic badwhite 0 0 5 .6 .6 .6 0 0
!genbox white roomA 4 4 3 -i
!genbox badwhite roomB 4 4 3 -i | xform -t 10 0 0
""")
    return path


def _two_room_sensors():
    """8 sensors in room A (x 0..4), then 8 in room B (x 10..14)."""
    x = np.tile(np.linspace(0.5, 3.5, 4), 2)
    y = np.repeat([1.0, 3.0], 4)
    a = np.column_stack([x, y, np.full(8, 0.8), np.zeros((8, 2)), np.ones(8)])
    b = a.copy()
    b[:, 0] += 10
    return np.vstack([a, b])


def test_no_shared_files_needed(dask_client, room, tmp_path):
    """Packed on the driver, the scene's folder deleted before any chunk runs: the workers
    rebuild it from the package alone and the numbers are the local ones."""
    import shutil

    import daylum.drivers
    import daylum.scene
    from daylum.cluster import dask_runner
    from daylum.cluster.package import pack

    moved = tmp_path / "moved"
    shutil.copytree(room.parent, moved)
    path = moved / room.name
    scene = daylum.scene.load(path)
    s = room_sensors(3)
    ref = _local(scene, s, **FAST)
    pkg = pack(scene, [path])
    shutil.rmtree(moved)
    got = daylum.drivers.irradiance(scene, s, runner=dask_runner(dask_client, package=pkg),
                                  **FAST)
    _same(ref, got)


def test_unexpected_worker_error_is_retried_then_reported(dask_client, room):
    """An error that is not daylum's own (here a package missing a file's contents: KeyError
    on the worker) is retried by dask, then reported with the chunk's sensors, the exception
    and where it happened."""
    import daylum.drivers
    import daylum.scene
    from daylum.cluster import ChunkError, dask_runner
    from daylum.cluster.package import pack

    scene = daylum.scene.load(room)
    pkg = pack(scene, [room])
    pkg.blobs.pop(next(iter(pkg.blobs)))
    object.__setattr__(pkg, "key", "broken" + pkg.key[6:])
    with pytest.raises(ChunkError) as ei:
        daylum.drivers.irradiance(scene, room_sensors(2), runner=dask_runner(
            dask_client, package=pkg, retries=1), **FAST)
    msg = str(ei.value)
    assert re.match(r"sensors? \d+(-\d+)? of 4 \(first at ", msg)
    assert "after 1 retries: KeyError" in msg
    assert "package.py:" in msg and ei.value.cause == "KeyError"
