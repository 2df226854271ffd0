"""One signal policy for every process pool (daylum.drivers.pool): Ctrl-C ends a run with exit
130 and 'daylum: interrupted', workers gone, no worker traceback, the old output intact."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from daylum.drivers.pool import worker_count

from .conftest import ROOM, env


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def _children(pid: int) -> list[int]:
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(x) for x in f.read().split()]
    except OSError:
        return []


def _interrupt(cmd, cwd, workers=2):
    """Start ``cmd`` in its own process group, wait until its pool runs, send SIGINT to the
    whole group as a terminal's Ctrl-C does; (returncode, stderr, pgid)."""
    proc = subprocess.Popen([sys.executable, "-m", "daylum", *cmd], cwd=cwd, env=env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while (len(_children(proc.pid)) < workers and proc.poll() is None
               and time.monotonic() < deadline):
            time.sleep(0.1)  # the pool's workers exist: the trace is under way
        assert proc.poll() is None, proc.stderr.read()
        time.sleep(0.5)
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)  # a bound against the old hang
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    return proc.returncode, err.decode(), proc.pid


@pytest.mark.parametrize("kind", ["grid", "image"])
def test_ctrl_c_exits_130_and_keeps_the_old_output(tmp_path, kind):
    (tmp_path / "room.rad").write_text(ROOM)
    (tmp_path / "many.pts").write_text("".join(f"{x / 100:.2f} 0 0.8 0 0 1\n"
                                               for x in range(128)))
    out = tmp_path / ("out.lux" if kind == "grid" else "out.hdr")
    out.write_text("old\n")
    if kind == "grid":
        cmd = ["grid", "room.rad", "-p", "many.pts", "--samples", "1000000", "--target-error",
               "0", "-w", "2", "-o", out.name]
    else:
        cmd = ["image", "room.rad", "-vp", "0", "0", "2", "-vd", "0", "0", "-1", "-vu", "0",
               "1", "0", "-x", "400", "-y", "400", "--samples", "4096", "--workers", "2",
               "-o", out.name]
    code, err, pgid = _interrupt(cmd, tmp_path)
    assert code == 130, err
    assert err.strip() == "daylum: interrupted", err
    assert out.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".daylum-")] == []
    for _ in range(50):  # the terminated workers are reaped by the parent before it exits
        if not _group_alive(pgid):
            break
        time.sleep(0.1)
    assert not _group_alive(pgid)


def test_never_more_workers_than_tasks():
    assert worker_count(64, 2) == 2
    assert worker_count(0, 10 ** 6) == (os.cpu_count() or 1)
    assert worker_count(3, 0) == 1


def test_workers_64_on_two_sensors_starts_two(monkeypatch):
    import daylum
    import daylum.drivers.pool as pool

    started = []
    real = pool.start_pool
    monkeypatch.setattr(pool, "start_pool", lambda n, *a: started.append(n) or real(n, *a))
    scene = daylum.load_text(ROOM) if hasattr(daylum, "load_text") else None
    if scene is None:
        from daylum.scene import load_text

        scene = load_text(ROOM, "room.rad")
    from daylum.drivers import irradiance

    irradiance(scene, [[0, 0, 0.8, 0, 0, 1], [0.5, 0, 0.8, 0, 0, 1]], workers=64,
               samples=64, target_error=0)
    assert started == [2]
