"""Helpers for tracer tests: daylum and real rtrace -I on the same scene text."""

from __future__ import annotations

from pathlib import Path

import numpy as np

LUM = np.array([0.265, 0.670, 0.065])


def write_scene(tmp_path: Path, text: str, name: str = "scene.rad") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def daylum_lux(path: Path, pts, **settings):
    """(lux (n,), lux_stderr (n,)) from daylum for sensors pts (n, 6)."""
    import daylum.drivers
    import daylum.scene
    settings.setdefault("workers", 1)
    res = daylum.drivers.irradiance(daylum.scene.load(path), np.asarray(pts, float), **settings)
    return res.lux, res.lux_stderr


def rtrace_lux(radiance, path: Path, pts, *opts: str) -> np.ndarray:
    """lux (n,) from real oconv + rtrace -I -h with options opts."""
    octree = path.with_suffix(".oct")
    octree.write_bytes(radiance("oconv", path.name, cwd=path.parent, text=False))
    text = "".join(" ".join(f"{v:.9g}" for v in row) + "\n" for row in np.asarray(pts, float))
    out = radiance("rtrace", "-I", "-h", *opts, octree.name, input=text, cwd=path.parent)
    rgb = np.loadtxt(out.splitlines(), ndmin=2)
    return 179.0 * rgb @ LUM
