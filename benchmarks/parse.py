"""Benchmark: `daylum check` beside real `oconv` on the same 200,000-polygon scene (~50 MB).

Generates benchmarks/_work/quads_N.rad (once; reused if present), then runs the tools in the
same run, each in its own child process, and prints wall time, CPU time, peak memory (max
RSS) and the ratios daylum / oconv:

- `daylum check -q`: what the command does (load the scene, then build what a trace builds:
  geometry, materials, light sources);
- `daylum load`: `daylum.scene.load` alone (read, parse, bind, checks), the scene path every
  command pays before its own work.

`--stages` also prints, from one more child process, the CPU seconds and the peak memory
after each stage of `daylum check`.

    python benchmarks/parse.py [--polygons 200000] [--repeat 1] [--stages]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

WORK = Path(__file__).resolve().parent / "_work"
ROOT = WORK.parent.parent
sys.path.insert(0, str(ROOT))  # repository root: tests.support

_RUNNER = (
    "import resource, subprocess, sys, time\n"
    "t = time.perf_counter()\n"
    "p = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)\n"
    "dt = time.perf_counter() - t\n"
    "ru = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
    "sys.stderr.write(p.stderr.decode(errors='replace')[-2000:])\n"
    "print(p.returncode, dt, ru.ru_maxrss, ru.ru_utime + ru.ru_stime)\n"
)


_CHECK = ("import argparse, sys\n"
          "from daylum.commands import check\n"
          "p = argparse.ArgumentParser()\n"
          "check.add_arguments(p)\n"
          "sys.exit(check.run(p.parse_args(sys.argv[1:])))\n")


_LOAD = ("import sys\n"
         "from daylum.scene import load\n"
         "load(*sys.argv[1:])\n")

_STAGES = (
    "import resource, sys, time\n"
    "def mark(name, t):\n"
    "    mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024\n"
    "    print(f'{name:<34}{time.process_time() - t:>8.2f}{mb:>10.0f}')\n"
    "    return time.process_time()\n"
    "t = time.process_time()\n"
    "import numpy\n"
    "from daylum.scene import load\n"
    "t = mark('imports (numpy, daylum.scene)', t)\n"
    "scene = load(sys.argv[1])\n"
    "t = mark('load: read, parse, bind, checks', t)\n"
    "from daylum.geometry import build\n"
    "geom = build(scene)\n"
    "t = mark('geometry build (daylum.geometry)', t)\n"
    "from daylum.trace.integrator import Context\n"
    "ctx = Context(scene, geom)\n"
    "t = mark('materials and light sources', t)\n"
)


def make_scene(path: Path, n: int, seed: int = 1) -> None:
    """n random quads (planar squares of random size and orientation), written as xform
    writes numbers (%18.12g, one vertex a line): about 260 bytes a polygon."""
    rng = np.random.default_rng(seed)
    centre = rng.uniform(-50, 50, (n, 3))
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = np.cross(u, rng.normal(size=(n, 3)))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    s = rng.uniform(0.05, 0.5, (n, 1))
    quads = np.stack([centre - s * u - s * v, centre + s * u - s * v, centre + s * u + s * v,
                      centre - s * u + s * v], axis=1)
    with open(path, "w") as f:
        f.write("# benchmark scene: random planar quads\n")
        f.write("void plastic grey\n0\n0\n5 0.5 0.5 0.5 0 0\n\n")
        f.write("void plastic white\n0\n0\n5 0.8 0.8 0.8 0 0\n\n")
        mats = ("grey", "white")
        for i in range(n):
            q = quads[i].tolist()
            f.write(f"{mats[i % 2]} polygon quad.{i}\n0\n0\n12\n")
            for p in q:
                f.write(f"{p[0]:18.12g} {p[1]:18.12g} {p[2]:18.12g}\n")
            f.write("\n")


def _env() -> dict[str, str]:
    """The environment of the children: this checkout's daylum first on the path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, (str(ROOT), env.get("PYTHONPATH"))))
    return env


def run(cmd: list[str], cwd: Path) -> tuple[float, float, float]:
    """(wall seconds, peak MB, CPU seconds) of one command run in a fresh child process."""
    out = subprocess.run([sys.executable, "-c", _RUNNER, *cmd], cwd=cwd, capture_output=True,
                         text=True, check=True, env=_env())
    rc, dt, rss, cpu = out.stdout.split()
    if rc != "0":
        raise SystemExit(f"{cmd[0]} failed: {out.stderr}")
    return float(dt), int(rss) / 1024.0, float(cpu)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--polygons", type=int, default=200_000)
    ap.add_argument("--repeat", type=int, default=1, help="runs of each tool (best is kept)")
    ap.add_argument("--stages", action="store_true",
                    help="also the CPU time and peak memory after each stage of daylum check")
    args = ap.parse_args()
    from tests.support.radiance_ref import radiance_dirs

    WORK.mkdir(exist_ok=True)
    scene = WORK / f"quads_{args.polygons}.rad"
    if not scene.exists():
        t = time.perf_counter()
        make_scene(scene, args.polygons)
        print(f"generated {scene} in {time.perf_counter() - t:.1f} s")
    size = scene.stat().st_size / 1e6
    bindir, _ = radiance_dirs()
    # `daylum check -q FILE`, through the check command module (independent of the other
    # subcommands, whose modules the CLI imports for its help listing)
    cmds = {"daylum check": [sys.executable, "-c", _CHECK, "-q", scene.name],
            "daylum load": [sys.executable, "-c", _LOAD, scene.name],
            "oconv": [str(bindir / "oconv"), "-w", "-f", scene.name]}
    times: dict[str, list[float]] = {name: [] for name in cmds}
    mems: dict[str, list[float]] = {name: [] for name in cmds}
    cpus: dict[str, list[float]] = {name: [] for name in cmds}
    for _ in range(args.repeat):  # interleaved, so all see the same machine load
        for name, cmd in cmds.items():
            dt, mb, cpu = run(cmd, WORK)
            times[name].append(dt)
            mems[name].append(mb)
            cpus[name].append(cpu)
    print(f"scene: {args.polygons} polygons, {size:.1f} MB, {args.repeat} interleaved run(s)")
    print(f"{'tool':<14}{'best s':>10}{'median s':>10}{'CPU s':>10}{'peak MB':>10}")
    for name in times:
        t = sorted(times[name])
        c = sorted(cpus[name])
        print(f"{name:<14}{t[0]:>10.2f}{t[len(t) // 2]:>10.2f}{c[len(c) // 2]:>10.2f}"
              f"{max(mems[name]):>10.0f}")
    for name in ("daylum check", "daylum load"):
        pair = sorted(d / o for d, o in zip(times[name], times["oconv"]))
        mid = len(pair) // 2
        cpu_ratio = sorted(cpus[name])[mid] / sorted(cpus["oconv"])[mid]
        print(f"ratio {name}/oconv: time {pair[mid]:.2f}x (median of paired runs), "
              f"best-to-best {min(times[name]) / min(times['oconv']):.2f}x, "
              f"CPU {cpu_ratio:.2f}x (medians), "
              f"memory {max(mems[name]) / max(mems['oconv']):.2f}x")
    if args.stages:
        out = subprocess.run([sys.executable, "-c", _STAGES, scene.name], cwd=WORK,
                             capture_output=True, text=True, check=True, env=_env())
        print(f"\nstages of daylum check (one run){'CPU s':>11}{'peak MB':>10}")
        sys.stdout.write(out.stdout)

if __name__ == "__main__":
    main()
