"""Benchmark: where the path tracer's time goes, and its ray rate against embreex alone.

For the office grid (scenes/office, sensors/office.pts), the electric room grid
(scenes/electric, sensors/electric.pts) and a picture of the office, traced in this process
with one worker, it prints paths/s, rays/s (every ray the tracer casts: primary, scattered
and shadow rays, counted at the Geometry's intersect/occluded calls and at the light sources'
own occlusion tests) and the share of wall time spent

  embree     inside embreex's ``EmbreeScene.run`` (float32 casts),
  geometry   the wrappers around it: clipping to the frame, float64 refinement, hit details,
  lights     light sampling (next-event estimation, shadow-ray transmission),
  shading    material shading (``integrator._scatter`` and the specular families'
             ``shade``), emission at hits, patterns,
  loop       the wavefront loop itself: sorting by family, masks, compaction, state copies,
  process    everything else of the run: scene load, context build, keys, reductions.

The shares come from timers wrapped around those functions (exclusive times, nested calls
subtracted); the wrappers cost a few microseconds per call, well under 2 % at these batch
sizes. Every Embree call's rays are recorded and replayed through embreex alone at the end of
the same run: "embreex" is its own rate on exactly those rays, and "ratio" the tracer's
rays/s divided by it (the goal is at least 0.5).

It also runs ``daylum grid`` end to end on 10 sensors (imports, scene build, worker fork:
the startup cost of small runs) and measures the grid's peak memory (max RSS of a child
process with one worker) on 100 and 10,000 office sensors.

    python benchmarks/throughput.py [--samples 512] [--quick] [--no-startup]

No extra dependency: timers, not a sampling profiler, make the shares.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CATS = ("embree", "geometry", "lights", "shading", "loop", "process")


class Profile:
    """Exclusive wall time per category of wrapped functions, and ray counts."""

    def __init__(self):
        self.excl = defaultdict(float)
        self.stack: list[list] = []
        self.rays = 0           # rays asked of the geometry (top-level calls)
        self.embree_rays = 0    # rays given to Embree (after clipping, with re-casts)
        self.record: list = []  # (scene, args, kwargs) of every Embree call
        self.recording = True

    def wrap(self, cat, fn, count=None):
        prof = self

        def timed(*a, **k):
            if count is not None and not any(f[1] == "geometry" for f in prof.stack):
                prof.rays += count(*a, **k)
            t = time.perf_counter()
            prof.stack.append([0.0, cat])
            try:
                return fn(*a, **k)
            finally:
                dt = time.perf_counter() - t
                child = prof.stack.pop()[0]
                prof.excl[cat] += dt - child
                if prof.stack:
                    prof.stack[-1][0] += dt

        timed.__wrapped__ = fn
        return timed


class _SceneProxy:
    """Stands in for an embreex scene: times and records every run()."""

    def __init__(self, scene, prof):
        self._s = scene
        self._p = prof
        self.run = prof.wrap("embree", self._run)

    def _run(self, o, d, **kw):
        self._p.embree_rays += len(o)
        if self._p.recording:
            self._p.record.append((self._s, o.copy(), d.copy(),
                                   {k: (v.copy() if isinstance(v, np.ndarray) else v)
                                    for k, v in kw.items()}))
        return self._s.run(o, d, **kw)


def instrument(prof: Profile) -> None:
    """Wrap the tracer's functions with the profile's timers (once per process)."""
    from daylum.geometry import geometry, triangles
    from daylum.geometry.hits import Hits
    from daylum.materials import dielectric, glass, mirror, prism
    from daylum.trace import emission, integrator, nee, shadow
    from daylum.trace.state import PathState

    init = triangles.TriangleSet.__init__

    def new_init(self, *a, **k):
        init(self, *a, **k)
        self._scene = _SceneProxy(self._scene, prof)

    triangles.TriangleSet.__init__ = new_init

    def nrays(self, org, *a, **k):
        return len(org)

    G = geometry.Geometry
    G.intersect = prof.wrap("geometry", G.intersect, count=nrays)
    G.occluded = prof.wrap("geometry", G.occluded, count=nrays)
    T = triangles.TriangleSet
    T.occluded = prof.wrap("geometry", T.occluded, count=nrays)  # light sources' own tests
    T.nearest = prof.wrap("geometry", T.nearest)
    Hits.take = prof.wrap("loop", Hits.take)
    integrator.nee = prof.wrap("lights", nee.nee)
    nee.transmit = prof.wrap("lights", shadow.transmit)
    nee.reach = prof.wrap("lights", shadow.reach)
    integrator._scatter = prof.wrap("shading", integrator._scatter)
    for fam in (dielectric.FAMILY, glass.FAMILY, mirror.FAMILY, prism.FAMILY):
        type(fam).shade = prof.wrap("shading", type(fam).shade)
    integrator.emitter_hits = prof.wrap("shading", emission.emitter_hits)
    integrator.distant_hits = prof.wrap("shading", emission.distant_hits)
    PathState.take = prof.wrap("loop", PathState.take)
    integrator._run = prof.wrap("loop", integrator._run)


def replay(record) -> tuple[int, float]:
    """Rays and seconds of every recorded Embree call, cast again through embreex alone."""
    n, t = 0, 0.0
    c0 = time.process_time()
    for scene, o, d, kw in record:
        t0 = time.perf_counter()
        scene.run(o, d, **kw)
        t += time.perf_counter() - t0
        n += len(o)
    return n, t, time.process_time() - c0


def measure(prof, label, fn, paths):
    """Run fn() under the profile; the row of figures for the table."""
    prof.excl.clear()
    prof.record.clear()
    prof.rays = prof.embree_rays = 0
    t0, c0 = time.perf_counter(), time.process_time()
    fn()
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    inside = sum(prof.excl.values())
    prof.excl["process"] += wall - inside
    n, te, tc = replay(prof.record)
    prof.record.clear()
    raw = n / te if te > 0 else float("nan")
    row = {"case": label, "wall": wall, "cpu": cpu, "paths": paths, "paths_s": paths / wall,
           "rays": prof.rays, "rays_s": prof.rays / wall, "embree_rays": prof.embree_rays,
           "embreex_s": raw, "ratio": prof.rays / wall / raw,
           "ratio_cpu": (prof.rays / cpu) / (n / tc) if tc > 0 else float("nan")}
    for c in CATS:
        row[c] = prof.excl[c] / wall
    return row


def grid_case(prof, name, samples):
    import daylum.scene
    from daylum.drivers.grid import irradiance

    rad = ROOT / "scenes" / name / f"{name}.rad"
    pts = np.loadtxt(ROOT / "sensors" / f"{name}.pts", ndmin=2)

    def run():
        sc = daylum.scene.load(rad)
        irradiance(sc, pts, samples=samples, target_error=0, workers=1, seed=7)

    return measure(prof, f"{name} grid ({len(pts)} sensors x {samples})", run,
                   len(pts) * samples)


def picture_case(prof, samples, width=96, height=72):
    import daylum.scene
    from daylum.drivers.image import render
    from daylum.trace.view import View, apply_options

    rad = ROOT / "scenes" / "office" / "office.rad"
    view, _ = apply_options(View(), "-vp 2 5.6 1.5 -vd 0 -1 -0.1 -vh 70 -vv 55".split())

    def run():
        sc = daylum.scene.load(rad)
        render(sc, view, width, height, samples=samples, workers=1, seed=7, target_error=0)

    return measure(prof, f"office picture ({width}x{height} x {samples})", run,
                   width * height * samples)


_RUNNER = (
    "import resource, subprocess, sys, time\n"
    "t = time.perf_counter()\n"
    "p = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)\n"
    "dt = time.perf_counter() - t\n"
    "ru = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
    "sys.stderr.write(p.stderr.decode(errors='replace')[-500:] if p.returncode else '')\n"
    "print(p.returncode, dt, ru.ru_maxrss)\n"
)


def child(argv) -> tuple[float, float]:
    """Wall seconds and peak MB (max RSS of the child and its workers) of a command."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-c", _RUNNER, *argv], capture_output=True,
                         text=True, env=env, cwd=ROOT, check=True)
    rc, dt, kb = out.stdout.split()
    if rc != "0":
        raise SystemExit(f"{' '.join(argv)} failed:\n{out.stderr}")
    return float(dt), float(kb) / 1024


def office_points(n: int, path: Path) -> None:
    """n sensors on a regular grid over the office floor at desk height, facing up."""
    k = int(np.ceil(np.sqrt(n * 1.5)))
    x, y = np.meshgrid(np.linspace(0.1, 3.9, max(1, int(np.ceil(n / k)))),
                       np.linspace(0.1, 5.9, k))
    p = np.column_stack([x.ravel(), y.ravel()])[:n]
    rows = np.column_stack([p, np.full(len(p), 0.8), np.zeros((len(p), 2)), np.ones(len(p))])
    np.savetxt(path, rows, fmt="%.4f")


def startup(tmp: Path, quick: bool) -> list[str]:
    lines = []
    office = str(ROOT / "scenes" / "office" / "office.rad")
    cli = [sys.executable, "-m", "daylum", "grid", office, "--target-error", "0"]
    p10 = tmp / "p10.pts"
    office_points(10, p10)
    imp, _ = child([sys.executable, "-c", "import daylum.commands.grid as g, daylum.drivers.grid,"
                    " daylum.scene, daylum.geometry.build"])
    nop, _ = child([sys.executable, "-c", "pass"])
    vtk = subprocess.run([sys.executable, "-c",
                          "import sys, runpy; sys.argv = ['daylum', 'grid', '--help'];\n"
                          "import daylum.commands.grid, daylum.drivers.grid, daylum.scene,"
                          " daylum.geometry.build, daylum.trace.integrator\n"
                          "print(sorted(m for m in ('vtk', 'pyvista', 'vtkmodules', 'dask',"
                          " 'scipy', 'rich', 'numba') if m in sys.modules))"],
                         capture_output=True, text=True, env=dict(os.environ,
                                                                   PYTHONPATH=str(ROOT)))
    for w in (1, 2):
        dt, mb = child(cli + ["-p", str(p10), "--samples", "32", "--workers", str(w),
                              "-o", str(tmp / "o.txt")])
        lines.append(f"daylum grid, 10 sensors x 32 paths, {w} worker(s): {dt:.2f} s wall, "
                     f"{mb:.0f} MB peak")
    lines.append(f"  of which python start {nop:.2f} s, imports of the grid path "
                 f"{imp - nop:.2f} s; heavy modules imported on the grid path: "
                 f"{vtk.stdout.strip()}")
    for n in (100,) if quick else (100, 10000):
        pts = tmp / f"p{n}.pts"
        office_points(n, pts)
        dt, mb = child(cli + ["-p", str(pts), "--samples", "32", "--workers", "1",
                              "-o", str(tmp / "o.txt")])
        lines.append(f"grid peak memory, {n} office sensors x 32 paths, 1 worker: {mb:.0f} MB "
                     f"({dt:.1f} s)")
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--samples", type=int, default=512, help="paths per sensor (grids)")
    ap.add_argument("--quick", action="store_true", help="skip the 10,000-sensor run")
    ap.add_argument("--no-startup", action="store_true",
                    help="only the traced cases (no end-to-end runs, no memory)")
    args = ap.parse_args()
    sys.path.insert(0, str(ROOT))
    prof = Profile()
    instrument(prof)
    rows = [grid_case(prof, "office", args.samples), grid_case(prof, "electric", args.samples),
            picture_case(prof, 16)]
    head = (f"{'case':34} {'wall s':>6} {'CPU s':>6} {'paths/s':>7} {'Mrays':>5} "
            f"{'rays/s':>7} {'embreex':>8} {'ratio':>5} {'CPU':>5}  "
            + " ".join(f"{c:>8}" for c in CATS))
    print(head)
    for r in rows:
        print(f"{r['case']:34} {r['wall']:6.2f} {r['cpu']:6.2f} {r['paths_s']:7.0f} "
              f"{r['rays'] / 1e6:5.2f} {r['rays_s']:7.0f} {r['embreex_s']:8.0f} "
              f"{r['ratio']:5.3f} {r['ratio_cpu']:5.3f}  "
              + " ".join(f"{100 * r[c]:7.1f}%" for c in CATS))
    print("rays/s: every ray the tracer asked of the geometry, per wall second; embreex: "
          "embreex alone on the rays given to Embree in the same run (incl. float32 "
          "re-casts); ratio: rays/s over embreex's rate (wall), CPU: the same in CPU seconds")
    if args.no_startup:
        return 0
    with tempfile.TemporaryDirectory() as d:
        for line in startup(Path(d), args.quick):
            print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
