"""Shared helpers: one scene traced by daylum and by real Radiance (rtrace) on the same files."""

from __future__ import annotations

from pathlib import Path

import numpy as np

LUM = np.array([0.265, 0.670, 0.065]) * 179.0


def write(folder: Path, files: dict) -> None:
    for name, text in files.items():
        (folder / name).write_text(text)


def rtrace(radiance, folder: Path, scene: str, rays: np.ndarray, *opts: str,
           irradiance=False) -> np.ndarray:
    """rtrace RGB (n, 3) for rays (n, 6) on ``folder/scene`` (oconv'd there)."""
    oct_ = radiance("oconv", scene, cwd=folder, text=False)
    (folder / "scene.oct").write_bytes(oct_)
    inp = "\n".join(" ".join(f"{v:.9g}" for v in r) for r in rays) + "\n"
    args = ["-h", "-ab", "0", "-dj", "0", "-ds", "0.02", "-dt", "0", "-dc", "1", "-lw", "1e-9",
            *opts]
    if irradiance:
        args.insert(0, "-I")
    out = radiance("rtrace", *args, "scene.oct", input=inp, cwd=folder)
    return np.array([[float(x) for x in ln.split()[:3]] for ln in out.splitlines() if ln.strip()])


def daylum_radiance(folder: Path, scene: str, rays: np.ndarray, samples=16, **kw):
    """daylum radiance (rgb (n, 3), stderr (n, 3)) for rays (n, 6), direct light only."""
    import daylum.drivers
    import daylum.scene
    sc = daylum.scene.load(folder / scene)
    res = daylum.drivers.radiance(sc, rays[:, :3], rays[:, 3:], samples=samples,
                                direct_only=True, seed=3, workers=1, **kw)
    return res.rgb, res.rgb_stderr


def down_rays(points) -> np.ndarray:
    """Rays (n, 6) looking straight down at (x, y) points from z = 5."""
    pts = np.asarray(points, float)
    return np.column_stack([pts[:, 0], pts[:, 1], np.full(len(pts), 5.0),
                            np.zeros(len(pts)), np.zeros(len(pts)), -np.ones(len(pts))])


SUN = """
void light solar 0 0 3 1000 1000 1000
solar source sun 0 0 4 0.3 0.2 1 0.5
"""
"""A sun (light on a source) high in the sky: deterministic direct light for both tracers."""


def close(a, b, stderr, rel=0.01, k=4.0):
    """|a - b| within k standard errors plus rel relative (element-wise), as bool array."""
    a, b, stderr = map(np.asarray, (a, b, stderr))
    return np.abs(a - b) <= k * stderr + rel * np.abs(b) + 1e-9
