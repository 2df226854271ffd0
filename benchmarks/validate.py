#!/usr/bin/env python3
"""Validation suite: daylum and real rtrace against closed-form answers, side by side.

For every case folder (scenes/validation/*, plus the shared sample cases if present) this
runs daylum with its default settings (in-process, ``daylum.drivers.irradiance``) and real
``oconv`` + ``rtrace -I`` with the case's verified settings from case.toml (replicated
``repeat`` times, the spread of the replicas giving rtrace's standard error), and writes one
row per sensor: expected lux, daylum lux, relative error, daylum's reported standard error,
rtrace lux, its relative error and standard error; per case the wall times.

    python benchmarks/validate.py                      # all cases, table to stdout
    python benchmarks/validate.py --markdown docs/validation.md
    python benchmarks/validate.py --cases 07,08 --no-radiance
    python benchmarks/validate.py --samples 4096       # daylum at other settings
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # repository root: tests.support
# shared/ lies beside the checkout (as in CI)
CASE_DIRS = [ROOT / "scenes" / "validation", ROOT.parent / "shared" / "validation" / "cases"]
W = np.array([0.265, 0.670, 0.065])


def load_toml(path: Path) -> dict:
    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib  # type: ignore[no-redef]
    with open(path, "rb") as f:
        return tomllib.load(f)


class Case:
    """One case folder: sensors (n, 6), expected rows, rtrace settings."""

    def __init__(self, d: Path):
        from daylum.results.points import parse_points

        self.dir = d
        self.name = d.name
        self.meta = load_toml(d / "case.toml")
        lines = (d / "expected.tsv").read_text().splitlines()
        head = lines[0].split("\t")
        self.rows = [dict(zip(head, ln.split("\t"))) for ln in lines[1:] if ln.strip()]
        self.expected = np.array([float(r["expected_lux"]) for r in self.rows])
        self.rel = np.array([float(r["rel_tol"]) for r in self.rows])
        self.abs = np.array([float(r["abs_tol_lux"]) for r in self.rows])
        self.sensors = parse_points((d / "grid.pts").read_text(), str(d / "grid.pts"))
        rad = self.meta.get("radiance", {})
        self.rtrace_opts = rad.get("rtrace_opts", "-ab 1 -aa 0 -ad 4096")
        self.repeat = int(rad.get("repeat", 1))

    def passes(self, got) -> np.ndarray:
        allowed = np.maximum(self.rel * np.abs(self.expected), self.abs)
        return np.isfinite(got) & (np.abs(got - self.expected) <= allowed)


def find_cases(selectors) -> list[Case]:
    out, seen = [], set()
    for root in CASE_DIRS:
        if not root.is_dir():
            continue
        for d in sorted(root.iterdir()):
            if not (d / "case.toml").is_file() or d.name in seen:
                continue
            if selectors and not any(d.name == s or d.name.startswith(s) for s in selectors):
                continue
            seen.add(d.name)
            out.append(Case(d))
    return sorted(out, key=lambda c: c.name)


def run_daylum(case: Case, **settings):
    """daylum with the given settings (default: its defaults); (lux, stderr, seconds)."""
    import daylum.drivers
    import daylum.scene
    t0 = time.perf_counter()
    scene = daylum.scene.load(case.dir / "scene.rad")
    res = daylum.drivers.irradiance(scene, case.sensors, **settings)
    return res.lux, res.lux_stderr, time.perf_counter() - t0


def run_rtrace(case: Case, opts: str | None = None, repeat: int | None = None):
    """Real oconv + rtrace -I -h; (lux, stderr over replicas, seconds)."""
    from tests.support.radiance_ref import run_radiance

    opts = case.rtrace_opts if opts is None else opts
    rep = case.repeat if repeat is None else repeat
    with tempfile.TemporaryDirectory(prefix="dlval_") as tmp:
        oct_ = Path(tmp) / "scene.oct"
        t0 = time.perf_counter()
        oct_.write_bytes(run_radiance("oconv", "scene.rad", cwd=case.dir, text=False))
        pts = "".join((" ".join(f"{v:.10g}" for v in s) + "\n") * rep for s in case.sensors)
        out = run_radiance("rtrace", "-h", "-I", "-ov", *shlex.split(opts), str(oct_),
                           input=pts, cwd=case.dir)
        sec = time.perf_counter() - t0
    rgb = np.array([[float(x) for x in ln.split()[:3]] for ln in out.splitlines() if ln.strip()])
    lux = 179.0 * (rgb @ W)
    lux = lux.reshape(len(case.sensors), rep)
    mean = lux.mean(axis=1)
    se = lux.std(axis=1, ddof=1) / math.sqrt(rep) if rep > 1 else np.full(len(mean), np.nan)
    return mean, se, sec


def _rel(got, exp):
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(exp != 0, (got - exp) / np.where(exp != 0, exp, 1), np.nan)


def _pct(x):
    return "-" if not np.isfinite(x) else f"{100 * x:+.2f}%"


def evaluate(cases, settings, radiance=True, log=sys.stderr):
    results = []
    for c in cases:
        dl, dse, dsec = run_daylum(c, **settings)
        r = dict(case=c, dl=dl, dse=dse, dsec=dsec, dpass=c.passes(dl))
        if radiance:
            try:
                rl, rse, rsec = run_rtrace(c)
                r.update(rl=rl, rse=rse, rsec=rsec, rpass=c.passes(rl))
            except (RuntimeError, ImportError) as e:
                r.update(rerr=str(e)[:200])
        results.append(r)
        ok = "PASS" if r["dpass"].all() else "FAIL"
        rok = ("PASS" if r["rpass"].all() else "FAIL") if "rpass" in r else "-"
        log.write(f"  {c.name:30s} daylum {ok} {dsec:6.2f}s   rtrace {rok}\n")
    return results


def markdown(results, settings, radiance=True) -> str:
    out = []
    out.append("| case | sensor | expected lux | daylum | rel. error | daylum std. err. |"
               + (" rtrace | rel. error | rtrace std. err. |" if radiance else ""))
    out.append("|---|---|---:|---:|---:|---:|" + ("---:|---:|---:|" if radiance else ""))
    summary = []
    for r in results:
        c = r["case"]
        drel = _rel(r["dl"], c.expected)
        rrel = _rel(r["rl"], c.expected) if "rl" in r else None
        for i, row in enumerate(c.rows):
            mark = "" if r["dpass"][i] else " **fail**"
            line = (f"| {c.name} | {row['label']} | {c.expected[i]:.5g} | {r['dl'][i]:.5g} | "
                    f"{_pct(drel[i])}{mark} | {r['dse'][i] / max(abs(r['dl'][i]), 1e-30):.2%} |")
            if radiance:
                if rrel is not None:
                    rmark = "" if r["rpass"][i] else " **fail**"
                    rse = r["rse"][i] / max(abs(r["rl"][i]), 1e-30)
                    line += (f" {r['rl'][i]:.5g} | {_pct(rrel[i])}{rmark} | "
                             f"{f'{100 * rse:.2f}%' if np.isfinite(rse) else '-'} |")
                else:
                    line += " - | - | - |"
            out.append(line)
        fin = np.isfinite(drel)
        summary.append((c.name, len(c.rows), int(r["dpass"].sum()),
                        float(np.max(np.abs(drel[fin]))) if fin.any() else 0.0, r["dsec"],
                        int(r["rpass"].sum()) if "rpass" in r else None,
                        float(np.nanmax(np.abs(rrel))) if rrel is not None and fin.any() else None,
                        r.get("rsec"), c.rtrace_opts + (f" (x{c.repeat})" if c.repeat > 1 else "")))
    head = ["| case | sensors | daylum pass | daylum max abs. rel. err. | daylum s |"
            + (" rtrace pass | rtrace max abs. rel. err. | rtrace s | rtrace settings |"
               if radiance else ""),
            "|---|---:|---:|---:|---:|" + ("---:|---:|---:|---|" if radiance else "")]
    for name, n, dp, dmax, ds, rp, rmax, rs, opts in summary:
        line = f"| {name} | {n} | {dp}/{n} | {100 * dmax:.2f}% | {ds:.2f} |"
        if radiance:
            if rp is None:
                line += " - | - | - | - |"
            else:
                line += f" {rp}/{n} | {100 * rmax:.2f}% | {rs:.2f} | `{opts}` |"
        head.append(line)
    return "\n".join(head) + "\n\nPer sensor:\n\n" + "\n".join(out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", default="", help="comma-separated case names or prefixes")
    ap.add_argument("--no-radiance", action="store_true", help="daylum only")
    ap.add_argument("--samples", type=int, default=None)
    ap.add_argument("--bounces", type=int, default=None)
    ap.add_argument("--target-error", type=float, default=None)
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--markdown", type=Path, help="write the tables to this file")
    args = ap.parse_args(argv)
    sel = [s for s in args.cases.split(",") if s]
    settings = {k: v for k, v in dict(samples=args.samples, bounces=args.bounces,
                                      target_error=args.target_error, seed=args.seed,
                                      workers=args.workers).items() if v is not None}
    cases = find_cases(sel)
    res = evaluate(cases, settings, radiance=not args.no_radiance)
    md = markdown(res, settings, radiance=not args.no_radiance)
    print(md)
    if args.markdown:
        from daylum.fileio import atomic_write

        atomic_write(args.markdown, md)
    nfail = sum(not r["dpass"].all() for r in res)
    print(f"daylum: {len(res) - nfail}/{len(res)} cases pass "
          f"(settings: {settings or 'defaults'})", file=sys.stderr)
    return 1 if nfail else 0


if __name__ == "__main__":
    raise SystemExit(main())
