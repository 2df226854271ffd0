"""Benchmark: a multi-room floor on a local 2-worker dask cluster against the local pool.

    python benchmarks/cluster.py [--sensors 100000] [--rooms 10x10] [--samples 8]
                                 [--bounces 1] [--repeat 2] [--no-radiance]

The floor is --rooms offices of 4 x 5 x 3 m side by side (walls with door openings, a
skylight each under a glass roof, a uniform sky and ground, a brightfunc-patterned floor from
a .cal file in a sub-folder), sensors on
a regular grid at 0.8 m spread over the rooms. Printed, side by side: the local process pool
(daylum's default, 2 workers) and a dask LocalCluster (2 worker processes, 1 thread each, on
loopback) for the same seed, cold (first run: imports, the scene shipped and built on each
worker) and warm (the worker-side scene cache kept), interleaved with local runs since the
machine is shared, best of each with the ratio cluster / local; the scene shipping figures
(package size, pack time, rebuild time); the dask overhead per task (empty tasks); the check
that the numbers are identical; and real rtrace -n 2 -I at a comparable setting for context.
Files go to benchmarks/_work/cluster/.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
WORK = ROOT / "benchmarks" / "_work" / "cluster"
sys.path.insert(0, str(ROOT))

RW, RD, RH = 4.0, 5.0, 3.0  # room width (x), depth (y), height


def floor_scene(nx: int, ny: int) -> str:
    """Scene text of nx * ny rooms; the floor pattern comes from lib/tiles.cal."""
    out = ["void plastic wall 0 0 5 .55 .55 .55 0 0",
           "void plastic ceil 0 0 5 .8 .8 .8 0 0",
           "void brightfunc tiles 2 tile lib/tiles.cal 0 1 0.7",
           "tiles plastic floor_m 0 0 5 .35 .3 .25 0 0",
           "void glass skyglass 0 0 3 .88 .88 .88",
           "void glow sky_glow 0 0 4 3 3.3 3.8 0",
           "sky_glow source sky 0 0 4 0 0 1 180",
           "void glow ground_glow 0 0 4 1 1 1 0",
           "ground_glow source ground 0 0 4 0 0 -1 180",
           f"floor_m polygon floor 0 0 12 0 0 0  {nx * RW} 0 0  {nx * RW} {ny * RD} 0"
           f"  0 {ny * RD} 0",
           f"skyglass polygon roofglass 0 0 12 0 0 {RH + .3}  {nx * RW} 0 {RH + .3}"
           f"  {nx * RW} {ny * RD} {RH + .3}  0 {ny * RD} {RH + .3}"]
    t = 0.1  # wall thickness
    for i in range(nx + 1):  # walls along y, a 1 m door in each room's wall
        x = i * RW
        for j in range(ny):
            y0 = j * RD
            out.append(f"!genbox wall wy{i}_{j}a {t} 2 {RH} | xform -t {x - t / 2} {y0} 0")
            out.append(f"!genbox wall wy{i}_{j}b {t} 2 {RH} | xform -t {x - t / 2} {y0 + 3} 0")
            out.append(f"!genbox wall wy{i}_{j}c {t} 1 {RH - 2.1} | xform -t {x - t / 2} "
                       f"{y0 + 2} 2.1")
    for j in range(ny + 1):
        out.append(f"!genbox wall wx{j} {nx * RW} {t} {RH} | xform -t 0 {j * RD - t / 2} 0")
    for i in range(nx):  # each room's ceiling has a 1.2 x 1.6 m skylight opening
        for j in range(ny):
            x0, y0 = i * RW, j * RD
            xa, xb, ya, yb = x0 + 1.4, x0 + 2.6, y0 + 1.7, y0 + 3.3
            for k, (a, b, c, d) in enumerate(((x0, x0 + RW, y0, ya), (x0, x0 + RW, yb, y0 + RD),
                                              (x0, xa, ya, yb), (xb, x0 + RW, ya, yb))):
                out.append(f"ceil polygon c{i}_{j}_{k} 0 0 12  {a} {c} {RH}  {a} {d} {RH}"
                           f"  {b} {d} {RH}  {b} {c} {RH}")
    return "\n".join(out) + "\n"


TILES = "{ 0.6 m floor tiles with darker joints (A1) }\n" \
        "tile = if(frac(Px / 0.6) - 0.05, if(frac(Py / 0.6) - 0.05, 1, A1), A1);\n"


def sensors_on(nx: int, ny: int, n: int) -> np.ndarray:
    """About n sensors (n, 6) facing up at 0.8 m, a regular grid over every room."""
    per = max(1, round(n / (nx * ny)))
    k = max(1, int(np.sqrt(per * RW / RD)))
    m = max(1, -(-per // k))
    xs = (np.arange(k) + 0.5) / k * (RW - 0.4) + 0.2
    ys = (np.arange(m) + 0.5) / m * (RD - 0.4) + 0.2
    gx, gy = np.meshgrid(xs, ys)
    one = np.column_stack([gx.ravel(), gy.ravel()])[:per]
    pts = [one + (i * RW, j * RD) for j in range(ny) for i in range(nx)]
    xy = np.vstack(pts)[:n]
    s = np.zeros((len(xy), 6))
    s[:, :2] = xy
    s[:, 2] = 0.8
    s[:, 5] = 1.0
    return s


def noop(x):
    return x


def worker_cpu(client) -> float:
    """CPU seconds so far of the dask workers plus this process's reaped children (the pool)."""
    import resource

    from daylum.cluster import worker

    ch = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ch.ru_utime + ch.ru_stime + sum(v["cpu"] for v in client.run(worker.stats).values())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sensors", type=int, default=100_000)
    ap.add_argument("--rooms", default="10x10")
    ap.add_argument("--samples", type=int, default=8)
    ap.add_argument("--bounces", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=2, help="local / warm cluster run pairs")
    ap.add_argument("--no-radiance", action="store_true")
    args = ap.parse_args()
    nx, ny = (int(v) for v in args.rooms.split("x"))

    from distributed import Client, LocalCluster

    import daylum.drivers
    import daylum.scene
    from daylum.cluster import dask_runner, worker
    from daylum.cluster.package import pack, rebuild
    from daylum.drivers.runner import Worker

    (WORK / "lib").mkdir(parents=True, exist_ok=True)
    main_file = WORK / "floor.rad"
    main_file.write_text(floor_scene(nx, ny))
    (WORK / "lib" / "tiles.cal").write_text(TILES)
    s = sensors_on(nx, ny, args.sensors)
    kw = dict(samples=args.samples, bounces=args.bounces, seed=1, target_error=0)
    print(f"floor of {nx}x{ny} rooms, {len(s)} sensors, samples {args.samples}, "
          f"bounces {args.bounces}")

    t = time.perf_counter()
    scene = daylum.scene.load(main_file)
    t_load = time.perf_counter() - t
    t = time.perf_counter()
    pkg = pack(scene, [main_file])
    t_pack = time.perf_counter() - t
    t = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        sc2 = rebuild(pkg, Path(tmp))
        t_rebuild = time.perf_counter() - t
        t = time.perf_counter()
        Worker(sc2).context()
        t_ctx = time.perf_counter() - t
    print(f"scene: {len(scene.surfaces)} surfaces, {len(pkg.files)} files, "
          f"{pkg.raw_bytes / 1e3:.0f} kB -> {pkg.nbytes / 1e3:.0f} kB shipped; load "
          f"{t_load:.2f} s, pack {t_pack:.3f} s, rebuild on a worker {t_rebuild:.2f} s + "
          f"tracer context {t_ctx:.2f} s")

    t = time.perf_counter()
    cluster = LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                           dashboard_address=":0", silence_logs=50)
    client = Client(cluster, set_as_default=False)
    t_start = time.perf_counter() - t
    runs: dict[str, list[float]] = {"cold": [], "local": [], "warm": []}
    cpu: dict[str, list[float]] = {"cold": [], "local": [], "warm": []}
    results = []
    try:
        t = time.perf_counter()
        client.gather(client.map(noop, range(400), pure=False))
        t_task = (time.perf_counter() - t) / 400
        runner = dask_runner(client, paths=[main_file])
        # interleaved, since the machine is shared: cold cluster, then local / warm pairs
        for kind in ["cold"] + ["local", "warm"] * args.repeat:
            c0 = worker_cpu(client)
            t = time.perf_counter()
            if kind == "local":
                res = daylum.drivers.irradiance(scene, s, workers=2, **kw)
            else:
                res = daylum.drivers.irradiance(scene, s, runner=runner, **kw)
            runs[kind].append(time.perf_counter() - t)
            cpu[kind].append(worker_cpu(client) - c0)
            results.append(res)
        st = client.run(worker.stats)
    finally:
        client.close()
        cluster.close()
    from daylum.drivers.passes import CHUNK_LANES

    same = all(np.array_equal(getattr(results[0], f), getattr(r, f)) for r in results[1:]
               for f in ("rgb", "rgb_stderr", "lux_stderr", "samples"))
    chunks = sum(v["chunks"] for v in st.values()) // (1 + args.repeat)
    per = round(len(s) / max(chunks, 1))
    paths = int(results[0].samples.sum())
    print(f"numbers identical, local and cluster, every run: {same}; chunks per run {chunks} "
          f"(~{per} sensors, at most {CHUNK_LANES} paths each); builds per worker "
          f"{[v['built'].get(pkg.key, 0) for v in st.values()]}")
    print(f"dask overhead per empty task (loopback, 2 workers): {t_task * 1e3:.2f} ms; "
          f"cluster start {t_start:.1f} s (not counted below)")
    t_local = min(runs["local"])
    c_local = min(cpu["local"])
    print("wall: best of the runs (all runs listed); worker CPU: CPU seconds of the worker "
          "processes (pool children / dask workers), less sensitive to a shared machine")
    print(f"{'':28s}{'wall s':>8s}{'paths/s':>9s}{'ratio':>7s}{'worker CPU s':>14s}{'ratio':>7s}"
          "   all runs (wall)")
    for kind, label in (("local", "local pool, 2 workers"), ("cold", "dask 2 workers, cold"),
                        ("warm", "dask 2 workers, warm cache")):
        b, c = min(runs[kind]), min(cpu[kind])
        print(f"{label:28s}{b:8.2f}{paths / b:9.0f}{b / t_local:7.2f}{c:14.2f}"
              f"{c / c_local:7.2f}   " + " ".join(f"{v:.1f}" for v in runs[kind]))
    if not args.no_radiance:
        rt = rtrace_time(main_file, s, args)
        if rt is not None:
            print(f"{'rtrace -n 2 -I (context)':28s}{rt:8.2f}{'':9s}{rt / t_local:7.2f}")
    return 0


def rtrace_time(main_file: Path, s: np.ndarray, args) -> float | None:
    """Seconds of oconv + rtrace -n 2 -I -ab B -aa 0 -ad 2*samples on the sensors."""
    from tests.support.radiance_ref import radiance_dirs, radiance_env

    try:
        bindir = radiance_dirs()[0]
    except Exception as e:  # noqa: BLE001 - Radiance is optional here
        print(f"(no Radiance: {e})")
        return None
    env = radiance_env(main_file.parent)
    text = "".join(f"{r[0]:.6g} {r[1]:.6g} {r[2]:.6g} {r[3]:g} {r[4]:g} {r[5]:g}\n" for r in s)
    t = time.perf_counter()
    oct_path = main_file.with_suffix(".oct")
    with open(oct_path, "wb") as f:
        subprocess.run([str(bindir / "oconv"), main_file.name], cwd=main_file.parent, env=env,
                       stdout=f, check=True)
    subprocess.run([str(bindir / "rtrace"), "-n", "2", "-h", "-I", "-ab", str(args.bounces),
                    "-aa", "0", "-ad", str(2 * args.samples), "-as", "0", "-lw", "1e-3",
                    oct_path.name], cwd=main_file.parent, env=env, input=text.encode(),
                   stdout=subprocess.DEVNULL, check=True)
    return time.perf_counter() - t


if __name__ == "__main__":
    os.environ.setdefault("PYTHONWARNINGS", "ignore")
    sys.exit(main())
