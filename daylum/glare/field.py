"""The field of view of a fisheye picture: per-pixel direction, solid angle and luminance.

A glare evaluation needs, for every pixel, the direction it looks in and the solid angle it
covers. Both follow from the picture's VIEW (Radiance's viewray): the direction through the
pixel centre, and the solid angle of the spherical quadrilateral whose corners are the
directions through the pixel's four corners. Pixels with a corner outside the fisheye circle,
and (for -vta) pixels behind the view plane, are left out, as evalglare leaves them out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from daylum.core.units import rgb_to_lux
from daylum.drivers.rays import view_rays
from daylum.errors import DataError
from daylum.picture import read_picture
from daylum.trace.view import TYPES, View, parse_view_line

#: View types a glare evaluation accepts (fisheyes covering the half space in front).
FISHEYE_TYPES = ("a", "h")


@dataclass(frozen=True)
class Field:
    """Pixels of a fisheye picture as seen from its view point.

    luminance : (h, w) float64 cd/m^2 (0 outside the view).
    dirs : (h, w, 3) float64 unit directions through the pixel centres.
    omega : (h, w) float64 solid angle of each pixel, sr (0 outside the view).
    valid : (h, w) bool, the pixels that take part in the evaluation.
    view : the View; ``vdir`` and ``vup`` are unit, ``vup`` made orthogonal to ``vdir``.
    """

    luminance: np.ndarray
    dirs: np.ndarray
    omega: np.ndarray
    valid: np.ndarray
    view: View
    vdir: np.ndarray
    vup: np.ndarray

    @property
    def height(self) -> int:
        return self.luminance.shape[0]

    @property
    def width(self) -> int:
        return self.luminance.shape[1]

    def direction_at(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Unit directions (n, 3) at image positions given in pixels: x from the left edge,
        y from the top edge (pixel centres at 0.5, 1.5, ...)."""
        x = np.asarray(x, dtype=np.float64) / self.width
        y = 1.0 - np.asarray(y, dtype=np.float64) / self.height
        return view_rays(self.view.frame(), x, y).dirs


def fisheye_view(view_text: str, file: str) -> View:
    """The View of a picture's VIEW= options; DataError unless it is a fisheye (-vta/-vth)."""
    if not view_text.strip():
        raise DataError(
            "the picture has no VIEW= line in its header; a glare evaluation needs the view "
            "(render it with 'daylum image -vta' or rpict -vta, or give the view with -vf)",
            file,
        )
    return require_fisheye(parse_view_line(view_text), file)


def require_fisheye(view: View, file: str) -> View:
    """The view itself if it is a fisheye (-vta/-vth); DataError naming ``file`` otherwise."""
    if view.type not in FISHEYE_TYPES:
        raise DataError(
            f"the view is -vt{view.type} ({TYPES.get(view.type, 'unknown')}); a glare "
            "evaluation needs a fisheye: -vta (angular) or -vth (hemispherical)",
            file,
        )
    view.frame()
    return view


def _solid_angle_triangles(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Solid angles (...,) of spherical triangles with unit corner vectors (..., 3)
    (Van Oosterom and Strackee, 1983)."""
    num = np.abs(np.einsum("...i,...i->...", a, np.cross(b, c)))
    den = 1.0 + (a * b).sum(-1) + (b * c).sum(-1) + (c * a).sum(-1)
    return 2.0 * np.arctan2(num, den)


def pixel_geometry(view: View, width: int, height: int):
    """Directions (h, w, 3), solid angles (h, w) sr and validity (h, w) bool of a view's pixels."""
    frame = view.frame()
    ys, xs = np.mgrid[0 : height + 1, 0 : width + 1]
    corner = view_rays(frame, (xs / width).ravel(), (1.0 - ys / height).ravel())
    cdir = corner.dirs.reshape(height + 1, width + 1, 3)
    cok = corner.valid.reshape(height + 1, width + 1)
    row, col = np.mgrid[0:height, 0:width]
    centre = view_rays(frame, ((col + 0.5) / width).ravel(), (1.0 - (row + 0.5) / height).ravel())
    dirs = centre.dirs.reshape(height, width, 3)
    a, b = cdir[:-1, :-1], cdir[:-1, 1:]
    c, d = cdir[1:, 1:], cdir[1:, :-1]
    omega = _solid_angle_triangles(a, b, c) + _solid_angle_triangles(a, c, d)
    ok = cok[:-1, :-1] & cok[:-1, 1:] & cok[1:, 1:] & cok[1:, :-1]
    ok &= centre.valid.reshape(height, width)
    vdir = np.asarray(frame.vdir, dtype=np.float64)
    ok &= dirs @ vdir >= 0.0
    ok &= omega > 0.0
    return dirs, np.where(ok, omega, 0.0), ok


def field_of(view: View, rgb: np.ndarray) -> Field:
    """The Field of (h, w, 3) radiance values W/sr/m^2 (top row first) seen with ``view``."""
    height, width = rgb.shape[:2]
    dirs, omega, valid = pixel_geometry(view, width, height)
    lum = np.where(valid, rgb_to_lux(np.asarray(rgb, dtype=np.float64)), 0.0)
    frame = view.frame()
    vdir = np.asarray(frame.vdir, dtype=np.float64)
    vup = np.asarray(frame.vvec, dtype=np.float64)
    vup = vup / np.linalg.norm(vup)
    return Field(lum, dirs, omega, valid, view, vdir, vup)


def read_field(path, view: View | None = None) -> Field:
    """The Field of a Radiance picture file (its VIEW=, unless ``view`` is given)."""
    import os


    pic = read_picture(path)
    file = os.fspath(path)
    view = fisheye_view(pic.view, file) if view is None else require_fisheye(view, file)
    if abs(pic.pixel_aspect - 1.0) > 0.01:
        raise DataError(f"pixel aspect {pic.pixel_aspect:g} is not 1 (square pixels needed)", file)
    return field_of(view, pic.original())
