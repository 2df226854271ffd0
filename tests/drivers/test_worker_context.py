"""Pool workers inherit the tracing context the parent built before forking them.

Each worker used to build the Context (geometry, materials, lights) again after the fork;
now the parent builds it once and the forked workers use that one. Checked here: one build
in all for a grid and for a picture on two workers, and the same numbers as one worker.
"""

from __future__ import annotations

import multiprocessing as mp
from dataclasses import replace

import numpy as np
import pytest

import daylum.scene
from daylum.drivers.pool import forks
from daylum.trace import integrator
from tests.trace.tracehelp import write_scene

SCENE = """void light lamp 0 0 3 20 20 20
lamp polygon panel 0 0 12  -0.5 -0.5 2.9  0.5 -0.5 2.9  0.5 0.5 2.9  -0.5 0.5 2.9
void plastic grey 0 0 5 .5 .5 .5 0 0
grey polygon floor 0 0 12  -3 -3 0  3 -3 0  3 3 0  -3 3 0
grey polygon ceiling 0 0 12  -3 -3 3  -3 3 3  3 3 3  3 -3 3
"""

pytestmark = pytest.mark.skipif(not forks(), reason="workers are spawned, not forked")


@pytest.fixture
def builds(monkeypatch):
    """Number of Context builds in this process and in every worker forked from it."""
    count = mp.get_context("fork").Value("i", 0)
    init = integrator.Context.__init__

    def counted(self, *a, **k):
        with count.get_lock():
            count.value += 1
        init(self, *a, **k)

    monkeypatch.setattr(integrator.Context, "__init__", counted)
    return count


def test_grid_builds_the_context_once(tmp_path, builds):
    from daylum.drivers.grid import irradiance

    scene = daylum.scene.load(write_scene(tmp_path, SCENE))
    pts = np.column_stack([np.linspace(-2, 2, 6), np.zeros(6), np.full(6, 0.8),
                           np.zeros((6, 2)), np.ones(6)])
    two = irradiance(scene, pts, samples=64, target_error=0, workers=2, seed=3, cache="off")
    assert builds.value == 1
    one = irradiance(scene, pts, samples=64, target_error=0, workers=1, seed=3, cache="off")
    assert np.array_equal(one.rgb, two.rgb)


def test_picture_builds_the_context_once(tmp_path, builds):
    from daylum.drivers import image as camera
    from daylum.drivers.runner import LocalRunner
    from daylum.trace.settings import make_settings

    scene = daylum.scene.load(write_scene(tmp_path, SCENE))
    n = 2 * camera.CHUNK_RAYS + 5  # three chunks over two workers
    rng = np.random.default_rng(1)
    org = np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), np.full(n, 1.5)])
    dirs = rng.normal(size=(n, 3))
    dirs /= np.linalg.norm(dirs, axis=1)[:, None]
    settings = make_settings(samples=2, seed=5, target_error=0, bounces=1)
    job = camera.RayPaths(settings, 5)

    def chunks(workers):
        run = LocalRunner(scene, replace(settings, workers=workers))
        try:
            return camera._radiance_chunks(run, job, org, dirs, np.full(n, np.inf), False)
        finally:
            run.close()

    two = chunks(2)
    assert builds.value == 1
    one = chunks(1)
    for a, b in zip(one, two):
        assert np.array_equal(a, b)
