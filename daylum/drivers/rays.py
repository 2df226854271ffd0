"""Primary rays of a view: one origin and direction per pixel (or per jittered sample).

Image coordinates follow Radiance: x in [0, 1] left to right, y in [0, 1] bottom to top;
pixels are returned row by row from the top row, left to right (the picture's order).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from daylum.trace.view import View, ViewFrame


@dataclass(frozen=True)
class Rays:
    """Primary rays.

    org : (n, 3) float64 origins (on the fore clipping plane when -vo is set).
    dirs : (n, 3) float64 unit directions; zero where ``valid`` is False.
    tmax : (n,) float64 distance to the aft clipping plane along the ray (inf: none).
    valid : (n,) bool, False for image positions outside the view (fisheye corners).
    """

    org: np.ndarray
    dirs: np.ndarray
    tmax: np.ndarray
    valid: np.ndarray


def pixel_positions(
    width: int, height: int, jitter: tuple[np.ndarray, np.ndarray] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Image positions (x, y), each (height*width,) float64, of pixel centres (top row first).

    jitter : optional (dx, dy) offsets in pixels, each (height*width,) in [-0.5, 0.5).
    """
    row, col = np.divmod(np.arange(height * width), width)
    px = col + 0.5
    py = (height - 1 - row) + 0.5
    if jitter is not None:
        px = px + jitter[0]
        py = py + jitter[1]
    return px / width, py / height


def view_rays(view: View | ViewFrame, x: np.ndarray, y: np.ndarray) -> Rays:
    """Rays through image positions x, y ((n,) float64 in [0, 1]) of a view (Radiance viewray)."""
    f = view if isinstance(view, ViewFrame) else view.frame()
    v = f.view
    x = np.asarray(x, dtype=np.float64) + v.vs - 0.5
    y = np.asarray(y, dtype=np.float64) + v.vl - 0.5
    vdir, hvec, vvec = (np.asarray(a, dtype=np.float64) for a in (f.vdir, f.hvec, f.vvec))
    vp = np.asarray(v.vp, dtype=np.float64)
    n = x.size
    valid = np.ones(n, dtype=bool)
    aft = v.va > 1e-6
    span = v.va - v.vo
    t = v.type
    if t == "l":
        org = vp + v.vo * vdir + x[:, None] * hvec + y[:, None] * vvec
        dirs = np.broadcast_to(vdir, (n, 3)).copy()
        tmax = np.full(n, span if aft else np.inf)
        return Rays(org, dirs, tmax, valid)
    if t == "v":
        d = vdir + x[:, None] * hvec + y[:, None] * vvec
    elif t == "c":
        a = x * np.radians(v.vh)
        d = np.cos(a)[:, None] * vdir + np.sin(a)[:, None] * hvec + y[:, None] * vvec
    elif t == "h":
        z2 = 1.0 - x * x * f.hn2 - y * y * f.vn2
        valid = z2 >= 0.0
        z = np.sqrt(np.maximum(z2, 0.0))
        d = z[:, None] * vdir + x[:, None] * hvec + y[:, None] * vvec
    elif t == "a":
        x = x * (v.vh / 180.0)
        y = y * (v.vv / 180.0)
        r2 = x * x + y * y
        valid = r2 <= 1.0
        r = np.sqrt(np.minimum(r2, 1.0))
        z = np.cos(np.pi * r)
        s = np.where(
            r <= 1e-6, np.pi, np.sqrt(np.maximum(1.0 - z * z, 0.0)) / np.maximum(r, 1e-300)
        )
        d = z[:, None] * vdir + (x * s)[:, None] * hvec + (y * s)[:, None] * vvec
    else:  # planisphere
        x = x * np.sqrt(f.hn2)
        y = y * np.sqrt(f.vn2)
        r2 = x * x + y * y
        z = (1.0 - r2) / (1.0 + r2)
        d = z[:, None] * vdir + (x * (1 + z))[:, None] * hvec + (y * (1 + z))[:, None] * vvec
    org = vp + v.vo * d
    length = np.linalg.norm(d, axis=1)
    if t in "vc":
        tmax = span * length if aft else np.full(n, np.inf)
    else:
        tmax = np.full(n, span if aft else np.inf)
    dirs = np.where(valid[:, None], d / np.where(length > 0, length, 1.0)[:, None], 0.0)
    org = np.where(valid[:, None], org, vp)
    return Rays(org, dirs, tmax, valid)


def primary_rays(
    view: View,
    width: int,
    height: int,
    jitter: tuple[np.ndarray, np.ndarray] | None = None,
) -> Rays:
    """Rays for every pixel of a ``width`` x ``height`` image, top row first (n = w*h)."""
    x, y = pixel_positions(width, height, jitter)
    return view_rays(view.frame(), x, y)
