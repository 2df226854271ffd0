"""The runner protocol (daylum.drivers.runner): grids, their cache stages and pictures all go
through a runner's ``map(job, rows, tasks)``, and any runner that calls the jobs gives the
numbers of the local one, however it cuts the chunks."""

from __future__ import annotations

import numpy as np

import daylum.scene
from daylum.drivers.grid import irradiance
from daylum.drivers.image import render
from daylum.drivers.runner import Worker
from daylum.trace.view import View
from tests.trace.tracehelp import write_scene

SCENE = """void light lamp 0 0 3 20 20 20
lamp polygon panel 0 0 12  -0.5 -0.5 2.9  -0.5 0.5 2.9  0.5 0.5 2.9  0.5 -0.5 2.9
void plastic grey 0 0 5 .5 .5 .5 0 0
grey polygon floor 0 0 12  -3 -3 0  3 -3 0  3 3 0  -3 3 0
grey polygon ceiling 0 0 12  -3 -3 3  -3 3 3  3 3 3  3 -3 3
"""


class Recording:
    """A runner that calls every task's job in this process, in reverse order (results
    still yielded in task order), and records the jobs it was given."""

    made: list = []

    def __init__(self, scene, settings, ctx=None):
        self.worker = Worker(scene, ctx)
        self.nworkers = 3  # other chunks than one local worker cuts
        self.jobs = []
        self.closed = None
        Recording.made.append(self)

    def map(self, job, rows, tasks):
        self.jobs.append(type(job).__name__)
        out = [job(self.worker, rows[i], i, a) for i, a in reversed(tasks)]
        return iter(out[::-1])

    def close(self, ok=True):
        self.closed = ok


def test_grid_and_its_cache_stages_go_through_the_runner(tmp_path):
    scene = daylum.scene.load(write_scene(tmp_path, SCENE))
    pts = np.column_stack([np.linspace(-2, 2, 9), np.zeros(9), np.full(9, 0.8),
                           np.zeros((9, 2)), np.ones(9)])
    kw = dict(samples=32, target_error=0, seed=4, cache="on")
    Recording.made.clear()
    got = irradiance(scene, pts, runner=Recording, **kw)
    ref = irradiance(scene, pts, workers=1, **kw)
    (run,) = Recording.made
    assert run.jobs[0] == "Probe" and "Radius" in run.jobs
    assert run.jobs[-2:] == ["SensorPaths", "SensorPaths"]  # the records, then the sensors
    assert run.closed is True
    assert got.settings["cache_records"] > 0
    assert np.array_equal(got.rgb, ref.rgb) and np.array_equal(got.lux_stderr, ref.lux_stderr)


def test_picture_goes_through_the_runner(tmp_path):
    scene = daylum.scene.load(write_scene(tmp_path, SCENE))
    view = View(vp=(0, 0, 1.5), vd=(0, 0, -1), vu=(0, 1, 0), vh=90, vv=90)
    kw = dict(samples=8, seed=2, target_error=0.01, max_samples=32)
    Recording.made.clear()
    got = render(scene, view, 8, 6, runner=Recording, **kw)
    ref = render(scene, view, 8, 6, workers=1, **kw)
    (run,) = Recording.made
    assert run.jobs[0] == "ProbeRays"
    assert run.jobs.count("RayPaths") > 1  # the refinement rounds too
    assert got.samples.max() > got.samples.min()
    assert run.closed is True
    assert np.array_equal(got.rgb, ref.rgb) and np.array_equal(got.samples, ref.samples)
