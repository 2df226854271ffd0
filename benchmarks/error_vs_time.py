#!/usr/bin/env python3
"""RMS relative error over sensors against wall time: daylum and rtrace in one run.

Analytic set: validation cases whose answer is a closed form (scenes/validation) and that need
sampling (sky through openings and glass, interreflection in a furnace, glow beyond maxrad):
the error is the true error against the closed form. Office: the daylit office example
(96 sensors, overcast sky through a glazed window) against a long daylum run (cached under
benchmarks/_work/evt/, its own noise subtracted in quadrature; checked against rtrace at the
highest setting, mean ratio printed). rtrace's office runs are cached there too (the
slowest takes about 9 minutes; delete the files to run and time them again).

daylum runs at a ladder of fixed sample counts (target_error 0) and at its defaults
(target_error 0.01); rtrace at a ladder of -ad (and -ab for the office) with -aa 0 for the
analytic set (each case keeps its own -ab from case.toml). Reported per run: total wall time,
RMS relative error, and for daylum the share of sensors whose true error lies within 2
reported standard errors. The time ratio at equal error interpolates rtrace's log time
against log error at each daylum point.

    python benchmarks/error_vs_time.py                 # both sets, tables to stdout
    python benchmarks/error_vs_time.py --markdown docs/error_vs_time.md
    python benchmarks/error_vs_time.py --quick         # analytic set only, short ladders
"""

from __future__ import annotations

import argparse
import math
import re
import shlex
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT))  # repository root: tests.support
from validate import Case  # noqa: E402

WORK = ROOT / "benchmarks" / "_work" / "evt"
W = np.array([0.265, 0.670, 0.065])
ANALYTIC = ["06_cie_overcast", "07_roof_opening", "08_wall_opening", "09_furnace",
            "11_glass_window", "15_glow_maxrad", "16_illum_window"]
DAYLUM_LADDER = [256, 1024, 4096, 16384]
RTRACE_AD = [256, 1024, 4096, 16384]
#: the next step (-ab 6 -ad 4096 -aa .05 -ar 1024) ran for over 20 minutes on this machine
OFFICE_RTRACE = ["-ab 3 -ad 512 -as 128 -aa .2 -ar 64", "-ab 5 -ad 1024 -as 256 -aa .1 -ar 256",
                 "-ab 5 -ad 2048 -as 512 -aa .05 -ar 512"]


def daylum_run(scene_paths, sensors, **settings):
    """(lux, lux_stderr, wall seconds incl. loading) of one daylum run in this process."""
    import daylum.drivers
    import daylum.scene
    t0 = time.perf_counter()
    scene = daylum.scene.load(*scene_paths)
    r = daylum.drivers.irradiance(scene, sensors, **settings)
    return r.lux, r.lux_stderr, time.perf_counter() - t0


def rtrace_run(scene_paths, sensors, opts, cwd):
    """(lux, wall seconds incl. oconv) of oconv + rtrace -I -h with the options opts."""
    from tests.support.radiance_ref import run_radiance

    with tempfile.TemporaryDirectory(prefix="evt_") as tmp:
        oct_ = Path(tmp) / "s.oct"
        t0 = time.perf_counter()
        oct_.write_bytes(run_radiance("oconv", *map(str, scene_paths), cwd=cwd, text=False))
        pts = "".join(" ".join(f"{v:.10g}" for v in s) + "\n" for s in sensors)
        out = run_radiance("rtrace", "-h", "-I", "-ov", *shlex.split(opts), str(oct_),
                           input=pts, cwd=cwd)
        sec = time.perf_counter() - t0
    rgb = np.array([[float(x) for x in ln.split()[:3]] for ln in out.splitlines() if ln.strip()])
    return 179.0 * (rgb @ W), sec


def _with_ad(opts, ad):
    opts = re.sub(r"-ad\s+\S+", f"-ad {ad}", opts)
    return opts if "-ad" in opts else opts + f" -ad {ad}"


def rms(rel):
    return float(np.sqrt(np.mean(np.square(rel))))


def analytic_set(ladder, ads, log):
    cases = []
    for name in ANALYTIC:
        d = ROOT / "scenes" / "validation" / name
        if d.is_dir():
            cases.append(Case(d))
    rows = []
    exp = np.concatenate([c.expected for c in cases])
    keep = exp > 0
    runs = [("daylum", f"{n} paths", dict(samples=n, target_error=0)) for n in ladder]
    runs.append(("daylum", "defaults (target 1 %)", {}))
    for kind, label, st in runs:
        lux, se, sec = [], [], 0.0
        for c in cases:
            a, b, s = daylum_run([c.dir / "scene.rad"], c.sensors, **st)
            lux.append(a)
            se.append(b)
            sec += s
        lux, se = np.concatenate(lux), np.concatenate(se)
        err = (lux - exp)[keep]
        rel = err / exp[keep]
        cover = float(np.mean(np.abs(err) <= 2 * se[keep]))
        rows.append(dict(tool=kind, label=label, seconds=sec, rms=rms(rel),
                         max=float(np.max(np.abs(rel))), cover=cover))
        log.write(f"  analytic daylum {label}: {sec:.1f} s, RMS {100 * rms(rel):.2f} %\n")
    for ad in ads:
        lux, sec = [], 0.0
        for c in cases:
            opts = _with_ad(c.rtrace_opts, ad)
            a, s = rtrace_run(["scene.rad"], c.sensors, opts, c.dir)
            lux.append(a)
            sec += s
        rel = (np.concatenate(lux) - exp)[keep] / exp[keep]
        rows.append(dict(tool="rtrace", label=f"case -ab, -aa 0 -ad {ad}", seconds=sec,
                         rms=rms(rel), max=float(np.max(np.abs(rel))), cover=None))
        log.write(f"  analytic rtrace -ad {ad}: {sec:.1f} s, RMS {100 * rms(rel):.2f} %\n")
    return rows, int(keep.sum()), [c.name for c in cases]


def office_set(ladder, log, ref_samples=32768):
    from daylum.results.points import parse_points

    scene = [ROOT / "scenes" / "office" / "office.rad"]
    sensors = parse_points((ROOT / "sensors" / "office.pts").read_text())
    WORK.mkdir(parents=True, exist_ok=True)
    cache = WORK / f"office_ref_{ref_samples}.npz"
    if cache.exists():
        z = np.load(cache)
        ref, ref_se = z["lux"], z["se"]
    else:
        log.write(f"  office reference: daylum {ref_samples} paths (cached in {cache})\n")
        ref, ref_se, _ = daylum_run(scene, sensors, samples=ref_samples, target_error=0,
                                    seed=99)
        np.savez(cache, lux=ref, se=ref_se)
    rows = []
    for n in ladder:
        lux, se, sec = daylum_run(scene, sensors, samples=n, target_error=0)
        rel = (lux - ref) / ref
        # subtract the reference's own noise in quadrature
        r = math.sqrt(max(rms(rel) ** 2 - rms(ref_se / ref) ** 2, 0.0))
        cover = float(np.mean(np.abs(lux - ref) <= 2 * np.hypot(se, ref_se)))
        rows.append(dict(tool="daylum", label=f"{n} paths", seconds=sec, rms=r,
                         max=float(np.max(np.abs(rel))), cover=cover))
        log.write(f"  office daylum {n}: {sec:.1f} s, RMS {100 * r:.2f} %\n")
    last = None
    for opts in OFFICE_RTRACE:
        rc = WORK / ("office_rtrace_" + re.sub(r"[^0-9a-z.]+", "_", opts) + ".npz")
        if rc.exists():  # reuse the last run of these options (see the module docstring)
            z = np.load(rc)
            lux, sec = z["lux"], float(z["seconds"])
        else:
            lux, sec = rtrace_run(scene, sensors, opts, ROOT)
            np.savez(rc, lux=lux, seconds=sec)
        rel = (lux - ref) / ref
        r = math.sqrt(max(rms(rel) ** 2 - rms(ref_se / ref) ** 2, 0.0))
        rows.append(dict(tool="rtrace", label=opts, seconds=sec, rms=r,
                         max=float(np.max(np.abs(rel))), cover=None))
        log.write(f"  office rtrace {opts}: {sec:.1f} s, RMS {100 * r:.2f} %\n")
        last = lux
    note = (f"reference: daylum {ref_samples} paths (seed 99), RMS reported error "
            f"{100 * rms(ref_se / ref):.2f} %; mean ratio reference / rtrace "
            f"`{OFFICE_RTRACE[-1]}` = {float(np.mean(ref / last)):.4f}")
    return rows, len(sensors), note


def ratio_at_equal_error(rows):
    """rtrace time / daylum time at daylum's error (log-log interpolation of rtrace)."""
    rt = sorted([(r["rms"], r["seconds"]) for r in rows if r["tool"] == "rtrace"])
    out = {}
    if len(rt) < 2:
        return out
    le = np.log([e for e, _ in rt])
    lt = np.log([t for _, t in rt])
    order = np.argsort(le)
    for r in rows:
        if r["tool"] != "daylum" or r["rms"] <= 0:
            continue
        x = math.log(r["rms"])
        if x < le.min() or x > le.max():
            out[r["label"]] = None  # outside rtrace's range: no extrapolation
            continue
        out[r["label"]] = math.exp(np.interp(x, le[order], lt[order])) / r["seconds"]
    return out


def table(rows, title, n):
    ratios = ratio_at_equal_error(rows)
    lines = [f"### {title} ({n} sensors)", "",
             "| tool | settings | wall s | RMS rel. error | max abs. rel. error | within 2 "
             "std. err. | rtrace time / daylum time at equal error |",
             "|---|---|---:|---:|---:|---:|---:|"]
    for r in rows:
        cov = "-" if r["cover"] is None else f"{100 * r['cover']:.0f} %"
        rat = "-"
        if r["tool"] == "daylum":
            v = ratios.get(r["label"])
            rat = "outside rtrace's range" if v is None else f"{v:.2f}"
        lines.append(f"| {r['tool']} | `{r['label']}` | {r['seconds']:.2f} | "
                     f"{100 * r['rms']:.2f} % | {100 * r['max']:.2f} % | {cov} | {rat} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="analytic set only, short ladders")
    ap.add_argument("--no-office", action="store_true")
    ap.add_argument("--markdown", type=Path)
    args = ap.parse_args(argv)
    ladder = DAYLUM_LADDER[:3] if args.quick else DAYLUM_LADDER
    ads = RTRACE_AD[:3] if args.quick else RTRACE_AD
    log = sys.stderr
    rows, n, names = analytic_set(ladder, ads, log)
    md = [table(rows, "Analytic set: " + ", ".join(names), n)]
    if not (args.quick or args.no_office):
        orows, on, note = office_set(ladder[:3], log)
        md.append(table(orows, "Daylit office (scenes/office)", on) + "\n" + note + "\n")
    text = "\n".join(md)
    print(text)
    if args.markdown:
        from daylum.fileio import atomic_write

        atomic_write(args.markdown, text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
