"""daylum annual against Radiance's annual methods on scenes/office with a real weather file.

Methods (every one computes all hours of the year):
  daylum             daylum annual's coefficients + exact sun (library call, --workers)
  rad-2ph-default    gendaymtx -m 1 + rfluxmtx -ab 2 -ad 5000 -lw 2e-5 + dctimestep
                     (honeybee-radiance's default annual settings)
  rad-2ph-high       gendaymtx -m 4 + rfluxmtx -ab 5 -ad 10000 -lw 1e-5 + dctimestep
  rad-2ph+sun        the default 2-phase, its direct sun replaced by a separate direct-sun
                     matrix (5-phase style): E = DC S - DCd Sd + Cds Ssun, DCd rfluxmtx -ab 1,
                     Sd gendaymtx -d -m 1, Cds rcontrib -ab 0 on 5185 MF:6 suns, Ssun
                     gendaymtx -5 0.533 -d -m 6

Reference: ``daylum grid`` under each reference hour's own gendaylit sky (the sky the weather
gives that hour), --ref-samples paths per sensor, no cache; sunny and overcast occupied hours
spread over the year. Error: RMS over sensors and hours of (method - reference), with the
reference's own variance taken out, relative to the mean reference illuminance; bias likewise.

    python benchmarks/annual_vs_radiance.py                # 96 sensors, 16 hours: minutes
    python benchmarks/annual_vs_radiance.py --scale 1000   # 1,000 sensors x 8,760 h: time, memory
    python benchmarks/annual_vs_radiance.py --bins --samples 256   # sky-bin discretisation

The weather file is read from the shared weather folder (never copied into the repository).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

WEATHER = next((p for p in (REPO.parent / "shared" / "weather",
                            REPO.parent.parent / "shared" / "weather") if p.is_dir()),
               REPO.parent / "shared" / "weather") / "ESP_Sevilla_IWEC.epw"
LUX_RGB = ("47.435", "119.93", "11.635")  # 179 x (0.265, 0.670, 0.065)


def office_without_sky(tmp: Path) -> Path:
    """scenes/office/office.rad from its first material on (its sky left out)."""
    text = (REPO / "scenes/office/office.rad").read_text()
    p = tmp / "office_nosky.rad"
    p.write_text(text[text.index("void plastic floor_mat"):])
    return p


def rad(tool, *args, input=None, cwd=None, binary=False):
    from tests.support.radiance_ref import radiance_dirs, radiance_env

    bindir, _ = radiance_dirs()
    proc = subprocess.run([str(bindir / tool), *map(str, args)], input=input,
                          capture_output=True, cwd=cwd, env=radiance_env(cwd))
    if proc.returncode != 0:
        raise RuntimeError(f"{tool} failed: {proc.stderr.decode(errors='replace')[:400]}")
    return proc.stdout if binary else proc.stdout.decode()


def read_ascii_matrix(text: str) -> np.ndarray:
    """Numbers after a Radiance header (up to its first blank line)."""
    body = text.split("\n\n", 1)[1] if text.startswith("#?") else text
    return np.array(body.split(), float)


def sky_receiver(tmp: Path, mf: int) -> Path:
    p = tmp / f"sky_r{mf}.rad"
    p.write_text("#@rfluxmtx h=u u=Y\nvoid glow ground_glow\n0\n0\n4 1 1 1 0\n\n"
                 "ground_glow source ground\n0\n0\n4 0 0 -1 180\n\n"
                 f"#@rfluxmtx h=r{mf} u=Y\nvoid glow sky_glow\n0\n0\n4 1 1 1 0\n\n"
                 "sky_glow source sky\n0\n0\n4 0 0 1 180\n")
    return p


def dc_matrix(tmp, scene, pts_text, n, mf, opts, name):
    out = tmp / f"{name}.mtx"
    rf = rad("rfluxmtx", "-I+", "-y", n, *opts, "-", sky_receiver(tmp, mf), scene,
             input=pts_text.encode(), cwd=tmp, binary=True)
    out.write_bytes(rf)
    return out


def lux_hours(tmp, dc, sky, n, nh) -> np.ndarray:
    """(hours, sensors) lux of dctimestep dc sky."""
    res = rad("dctimestep", dc, sky, cwd=tmp, binary=True)
    (tmp / "res.mtx").write_bytes(res)
    txt = rad("rmtxop", "-fa", "-c", *LUX_RGB, tmp / "res.mtx", cwd=tmp)
    return read_ascii_matrix(txt).reshape(n, nh).T


def radiance_methods(tmp, scene, sensors, nh, which):
    """{name: (illuminance (hours, n), seconds)} of the Radiance methods."""
    n = len(sensors)
    pts = "".join(" ".join(f"{v:g}" for v in s) + "\n" for s in sensors)
    wea = tmp / "site.wea"
    t = time.perf_counter()
    rad("epw2wea", WEATHER, wea, cwd=tmp)
    t_wea = time.perf_counter() - t
    out = {}

    def skymtx(mf, *extra):
        p = tmp / f"sky_m{mf}{''.join(extra).replace(' ', '')}.mtx"
        p.write_bytes(rad("gendaymtx", "-of", "-c", "1", "1", "1", "-g", "0.2", "0.2", "0.2", "-m",
                          mf, *extra, wea, cwd=tmp, binary=True))
        return p

    if "rad-2ph-default" in which or "rad-2ph+sun" in which:
        t = time.perf_counter()
        s1 = skymtx(1)
        dc = dc_matrix(tmp, scene, pts, n, 1, ["-ab", "2", "-ad", "5000", "-lw", "2e-5"], "dc1")
        E = lux_hours(tmp, dc, s1, n, nh)
        t_def = time.perf_counter() - t + t_wea
        out["rad-2ph-default"] = (E, t_def)
        print(f"rad-2ph-default: {t_def:.1f} s", flush=True)
        if "rad-2ph+sun" in which:
            t = time.perf_counter()
            sd = skymtx(1, "-d")
            dcd = dc_matrix(tmp, scene, pts, n, 1, ["-ab", "1", "-ad", "5000", "-lw", "2e-5"],
                            "dcd")
            Ed = lux_hours(tmp, dcd, sd, n, nh)
            ssun = skymtx(6, "-5", "0.533", "-d")
            cds = sun_coefficients(tmp, scene, pts, n)
            Es = lux_hours(tmp, cds, ssun, n, nh)
            out["rad-2ph+sun"] = (E - Ed + Es, t_def + time.perf_counter() - t)
            print(f"rad-2ph+sun: {out['rad-2ph+sun'][1]:.1f} s", flush=True)
    if "rad-2ph-high" in which:
        t = time.perf_counter()
        s4 = skymtx(4)
        dc = dc_matrix(tmp, scene, pts, n, 4, ["-ab", "5", "-ad", "10000", "-lw", "1e-5"],
                       "dc4")
        out["rad-2ph-high"] = (lux_hours(tmp, dc, s4, n, nh), time.perf_counter() - t + t_wea)
    return out


def sun_coefficients(tmp, scene, pts, n):
    """Direct-sun matrix (sensors x 5186, ground column 0 zero) of the MF:6 sun positions:
    rcontrib -ab 0 with one 0.533 deg light per Reinhart patch centre."""
    cnt = rad("cnt", "5185", cwd=tmp)
    (tmp / "sun.fmt").write_text("void light sol${Rbin}\n0\n0\n3 1e6 1e6 1e6\n"
                                 "sol${Rbin} source sun${Rbin}\n0\n0\n4 ${Dx} ${Dy} ${Dz} 0.533\n")
    src = rad("rcalc", "-e", "MF:6", "-f", "reinsrc.cal", "-e", "Rbin=$1+1", "-o", "sun.fmt",
              input=cnt.encode(), cwd=tmp, binary=True).decode()
    (tmp / "suns.rad").write_text(src)
    (tmp / "suns.mod").write_text("".join(f"sol{i}\n" for i in range(1, 5186)))
    oct_ = rad("oconv", "-f", scene, "suns.rad", cwd=tmp, binary=True)
    (tmp / "suns.oct").write_bytes(oct_)
    raw = rad("rcontrib", "-h", "-I+", "-y", n, "-ab", "0", "-dc", "1", "-dt", "0", "-dj", "0",
              "-st", "0", "-lw", "1e-5", "-faf", "-M", "suns.mod", "suns.oct",
              input=pts.encode(), cwd=tmp, binary=True)
    # rcontrib reports coefficients (contributions per unit radiance of each sun: -V-)
    v = np.frombuffer(raw, np.float32).reshape(n, 5185, 3).astype(np.float64)
    full = np.zeros((n, 5186, 3))
    full[:, 1:] = v
    p = tmp / "cds.mtx"
    hdr = (f"#?RADIANCE\nNROWS={n}\nNCOLS=5186\nNCOMP=3\nFORMAT=ascii\n\n")
    p.write_text(hdr + "\n".join(" ".join(f"{x:.6g}" for x in row.ravel()) for row in full)
                 + "\n")
    return p


def reference_hours(w, occupied, k=8):
    """k sunny and k overcast occupied hours spread over the year (indices)."""
    sunny = np.flatnonzero(occupied & (w.dni > 600))
    cloudy = np.flatnonzero(occupied & (w.dni < 10) & (w.dhi > 120))
    pick = lambda c: c[np.linspace(0, len(c) - 1, k).round().astype(int)]  # noqa: E731
    return pick(sunny), pick(cloudy)


def references(scene_text, sensors, w, hours, samples, workers):
    import daylum.drivers
    import daylum.scene
    from daylum.annual.sky import hour_sky_text

    E, S = [], []
    for h in hours:
        sc = daylum.scene.load_text(scene_text + hour_sky_text(w, int(h)),
                                    str(REPO / "scenes/office/office_ref.rad"))
        r = daylum.drivers.irradiance(sc, sensors, samples=samples, target_error=0,
                                    workers=workers, cache="off", seed=7)
        E.append(r.lux)
        S.append(r.lux_stderr)
    return np.array(E), np.array(S)


def errors(E, ref, ref_se):
    d = E - ref
    mse = max(np.mean(d**2) - np.mean(ref_se**2), 0.0)
    return 100 * np.sqrt(mse) / ref.mean(), 100 * d.mean() / ref.mean()


def main_compare(a):
    import daylum.scene
    from daylum.annual.schedule import occupancy_hours
    from daylum.annual.trace import annual_trace, prepare
    from daylum.annual.weather import read_weather
    from daylum.results.points import read_points

    w = read_weather(WEATHER)
    occ = occupancy_hours("8-18", w)
    sensors = read_points(REPO / "sensors/office.pts")[::a.every]
    nh, n = len(w.month), len(sensors)
    sunny, cloudy = reference_hours(w, occ, a.hours // 2)
    hours = np.concatenate([sunny, cloudy])
    print(f"office: {n} sensors, {nh} hours; reference hours: {len(sunny)} sunny, "
          f"{len(cloudy)} overcast; machine shared with other work (timings are wall clock)")
    with tempfile.TemporaryDirectory() as td:
        tmp = Path(td)
        scene_file = office_without_sky(tmp)
        t = time.perf_counter()
        key = f"{n}-{a.every}-{a.ref_samples}-{','.join(map(str, hours))}"
        cache = Path(a.ref_cache) if a.ref_cache else None
        if cache is not None and cache.is_file() and str(np.load(cache)["key"]) == key:
            z = np.load(cache)
            ref, ref_se = z["ref"], z["se"]
        else:
            ref, ref_se = references(scene_file.read_text(), sensors, w, hours,
                                     a.ref_samples, a.workers)
            if cache is not None:
                np.savez(cache, key=key, ref=ref, se=ref_se)
        print(f"references: {time.perf_counter() - t:.0f} s, mean relative stderr "
              f"{100 * np.mean(ref_se / np.maximum(ref, 1e-9)):.2f} %", flush=True)
        results = {}
        sc, _ = prepare(daylum.scene.load(REPO / "scenes/office/office.rad"),
                        ignore_scene_sky=True)
        for mf in a.sky_mf:
            for spp in a.samples:
                t = time.perf_counter()
                r = annual_trace(sc, sensors, w, sky_mf=mf, samples=spp, target_error=0,
                                 workers=a.workers)
                name = f"daylum {spp} MF:{mf}"
                results[name] = (r.illuminance, time.perf_counter() - t)
                print(f"{name}: {results[name][1]:.1f} s", flush=True)
        which = [m for m in ("rad-2ph-default", "rad-2ph+sun", "rad-2ph-high")
                 if m not in a.skip]
        results.update(radiance_methods(tmp, scene_file, sensors, nh, which))
    rows = []
    print(f"{'method':20s} {'time s':>8s} {'sunny rms%':>10s} {'bias%':>7s} "
          f"{'overcast rms%':>13s} {'bias%':>7s}")
    ns = len(sunny)
    for name, (E, sec) in results.items():
        Eh = E[hours]
        es = errors(Eh[:ns], ref[:ns], ref_se[:ns])
        eo = errors(Eh[ns:], ref[ns:], ref_se[ns:])
        rows.append(dict(method=name, seconds=sec, sunny_rms=es[0], sunny_bias=es[1],
                         overcast_rms=eo[0], overcast_bias=eo[1]))
        print(f"{name:20s} {sec:8.1f} {es[0]:10.2f} {es[1]:7.2f} {eo[0]:13.2f} {eo[1]:7.2f}")
    if a.json:
        Path(a.json).write_text(json.dumps(dict(rows=rows, sensors=n, hours=hours.tolist(),
                                                ref_samples=a.ref_samples), indent=1))


def main_scale(a):
    """Wall time and peak memory of daylum annual for a.scale sensors on the office floor."""
    import daylum.scene
    from daylum.annual.trace import annual_trace, prepare
    from daylum.annual.weather import read_weather

    w = read_weather(WEATHER)
    k = int(np.ceil(np.sqrt(a.scale / 1.5)))
    xs = (np.arange(k) + 0.5) * 4 / k
    ys = (np.arange(int(np.ceil(a.scale / k))) + 0.5) * 6 / np.ceil(a.scale / k)
    g = np.array([[x, y, 0.8, 0, 0, 1] for y in ys for x in xs])[:a.scale]
    sc, _ = prepare(daylum.scene.load(REPO / "scenes/office/office.rad"), ignore_scene_sky=True)
    t = time.perf_counter()
    r = annual_trace(sc, g, w, samples=a.samples[0], target_error=0, workers=a.workers)
    sec = time.perf_counter() - t
    me, ch = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    own, kids = me.ru_maxrss / 1024, ch.ru_maxrss / 1024
    cpu = me.ru_utime + me.ru_stime + ch.ru_utime + ch.ru_stime
    arrays = (r.illuminance.nbytes + r.stderr.nbytes + r.direct_sun.nbytes) / 1e6
    print(f"daylum annual: {len(g)} sensors x {len(w.month)} hours, {a.samples[0]} paths, "
          f"{a.workers} workers: {sec:.1f} s wall; peak RSS main {own:.0f} MB, largest worker "
          f"{kids:.0f} MB; hourly arrays {arrays:.0f} MB; CPU time {cpu:.0f} s (main and "
          f"workers: on {a.workers} idle cores at least {cpu / a.workers:.0f} s)")


def main_bins(a):
    """Discretisation error of the sky bins: the same paths (same seed) binned at MF 1, 2, 4
    against MF 8, over the occupied sun-up hours; beside the runs' own standard error."""
    import daylum.scene
    from daylum.annual.schedule import occupancy_hours
    from daylum.annual.trace import annual_trace, prepare
    from daylum.annual.weather import read_weather
    from daylum.results.points import read_points

    w = read_weather(WEATHER)
    occ = occupancy_hours("8-18", w)
    sensors = read_points(REPO / "sensors/office.pts")[::a.every]
    sc, _ = prepare(daylum.scene.load(REPO / "scenes/office/office.rad"), ignore_scene_sky=True)
    runs = {}
    for mf in (8, 4, 2, 1):
        t = time.perf_counter()
        r = annual_trace(sc, sensors, w, sky_mf=mf, samples=a.samples[0], target_error=0,
                         workers=a.workers)
        runs[mf] = r
        print(f"MF:{mf} ({r.settings['bins']} bins) {time.perf_counter() - t:.1f} s", flush=True)
    ref = runs[8].illuminance[occ]
    se = runs[8].stderr[occ]
    lit = ref > 0
    print(f"{len(sensors)} sensors, {int(occ.sum())} occupied hours, {a.samples[0]} paths: "
          f"an hour's stderr {100 * np.sqrt(np.mean(se[lit]**2)) / ref[lit].mean():.2f} % "
          "(rms, relative to the mean illuminance)")
    for mf in (4, 2, 1):
        d = (runs[mf].illuminance[occ] - ref)[lit]
        mean = ref[lit].mean()
        rms = 100 * np.sqrt(np.mean(d**2)) / mean
        within = 100 * np.mean(np.abs(d) <= se[lit])
        print(f"MF:{mf} against MF:8 (same paths): rms {rms:.3f} %, bias "
              f"{100 * d.mean() / mean:+.3f} %, within 1 stderr: {within:.1f} % of sensor-hours")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--every", type=int, default=1, help="take every k-th office sensor")
    p.add_argument("--hours", type=int, default=16, help="reference hours (half sunny)")
    p.add_argument("--ref-samples", type=int, default=4096)
    p.add_argument("--samples", type=int, nargs="+", default=[256, 1024],
                   help="daylum annual paths per sensor (several: one run each)")
    p.add_argument("--ref-cache", help="keep the references in this .npz (reused when the "
                                       "sensors, hours and samples are the same)")
    p.add_argument("--sky-mf", type=int, nargs="+", default=[4])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--skip", nargs="*", default=[], help="Radiance methods to leave out")
    p.add_argument("--scale", type=int, default=0, help="time N sensors x 8760 h instead")
    p.add_argument("--bins", action="store_true",
                   help="measure the sky bins' discretisation error instead")
    p.add_argument("--json", help="write the figures to this file")
    a = p.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", str(a.workers))
    if a.bins:
        main_bins(a)
    elif a.scale:
        main_scale(a)
    else:
        main_compare(a)


if __name__ == "__main__":
    main()
