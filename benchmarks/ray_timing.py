"""Shared timing of one scene's direct-light ray cost, daylum against rtrace -ab 0.

Used by benchmarks/patterns.py and benchmarks/wgmd_specpict.py: best of three runs over the
same rays (n, 6: origin and direction), the scene file ``work / f"{name}.rad"`` with blanks
in ``name`` written as underscores.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # repository root: tests.support
from tests.support.radiance_ref import run_radiance  # noqa: E402


def time_daylum(work: Path, name: str, r: np.ndarray) -> float:
    import daylum.drivers
    import daylum.scene
    from daylum.trace.integrator import Context

    sc = daylum.scene.load(work / f"{name.replace(' ', '_')}.rad")
    ctx = Context(sc)
    daylum.drivers.radiance(sc, r[:1000, :3], r[:1000, 3:], ctx=ctx, samples=1,
                          direct_only=True)
    best = np.inf
    for _ in range(3):
        t = time.perf_counter()
        daylum.drivers.radiance(sc, r[:, :3], r[:, 3:], ctx=ctx, samples=1, direct_only=True)
        best = min(best, time.perf_counter() - t)
    return best


def time_rtrace(work: Path, name: str, r: np.ndarray) -> float:
    f = name.replace(" ", "_")
    (work / f"{f}.oct").write_bytes(run_radiance("oconv", f"{f}.rad", cwd=work, text=False))
    data = r.astype(np.float64).tobytes()
    best = np.inf
    for _ in range(3):
        t = time.perf_counter()
        run_radiance("rtrace", "-h", "-fdd", "-ab", "0", "-dj", "0", f"{f}.oct",
                     input=data, cwd=work, text=False)
        best = min(best, time.perf_counter() - t)
    return best
