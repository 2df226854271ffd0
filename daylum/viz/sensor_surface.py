"""The sensor grid as a triangulated surface: Delaunay in the plane of the grid.

The sensors are projected onto their best-fit plane (least squares through the centroid),
triangulated there (Delaunay, scipy), and triangles spanning holes or concave notches are
dropped: a triangle stays only if its longest edge is at most ``max_edge`` (1.6) times the
median edge length of the whole triangulation (on a square grid the diagonals are 1.41 times
it, on a 1 x 1.5 rectangular grid 1.2 times; a notch or gap of two spacings is not bridged).
Values are interpolated linearly inside each triangle (what the drawing and the area
weights in daylum.report both use).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from daylum.errors import DataError
from daylum.results.weights import plane_frame


@dataclass(frozen=True)
class SensorSurface:
    """A triangulated sensor grid.

    points : (n, 3) float sensor positions, metres.
    uv : (n, 2) float positions in the grid plane (origin at the centroid), metres.
    faces : (k, 3) int triangles (indices into points), counter-clockwise seen along -normal.
    normal : (3,) float unit normal of the best-fit plane (pointing to +z where possible).
    axes : (2, 3) float in-plane unit axes u, v.
    spacing : typical sensor spacing, metres.
    """

    points: np.ndarray
    uv: np.ndarray
    faces: np.ndarray
    normal: np.ndarray
    axes: np.ndarray
    spacing: float

    def triangle_areas(self) -> np.ndarray:
        """(k,) float area of each triangle, m^2 (in the grid plane)."""
        a, b, c = (self.uv[self.faces[:, i]] for i in range(3))
        return 0.5 * np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                            - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def nearest_spacing(uv: np.ndarray) -> np.ndarray:
    """(n,) float distance from each 2-D point to its nearest other point."""
    from scipy.spatial import cKDTree

    d, _ = cKDTree(uv).query(uv, k=2)
    return d[:, 1]


def triangulate(points: np.ndarray, *, max_edge: float = 1.6) -> SensorSurface:
    """Triangulate (n, 3) or (n, 6) sensor points (see the module docstring)."""
    from scipy.spatial import Delaunay, QhullError

    p = np.asarray(points, dtype=float)[:, :3]
    if len(p) < 3:
        raise DataError(f"need at least 3 sensors to draw a surface, got {len(p)}")
    c, normal, axes = plane_frame(p)
    uv = (p - c) @ axes.T
    spacing_each = nearest_spacing(uv)
    if np.any(spacing_each <= 0):
        i = int(np.argmin(spacing_each))
        raise DataError(f"two sensors at the same position (sensor {i + 1}: "
                        f"{p[i, 0]:g} {p[i, 1]:g} {p[i, 2]:g})")
    spacing = float(np.median(spacing_each))
    try:
        tri = Delaunay(uv)
    except QhullError as err:
        raise DataError(f"cannot triangulate the sensors: {str(err).splitlines()[0]}") from None
    faces = tri.simplices.astype(np.int64)
    a, b, cc = (uv[faces[:, i]] for i in range(3))
    edges = np.stack([np.linalg.norm(a - b, axis=1), np.linalg.norm(b - cc, axis=1),
                      np.linalg.norm(cc - a, axis=1)])
    longest = edges.max(axis=0)
    typical = float(np.median(edges))
    area = 0.5 * ((b[:, 0] - a[:, 0]) * (cc[:, 1] - a[:, 1])
                  - (b[:, 1] - a[:, 1]) * (cc[:, 0] - a[:, 0]))
    keep = (longest <= max_edge * typical) & (np.abs(area) > 1e-6 * spacing**2)
    faces = faces[keep]
    flip = area[keep] < 0
    faces[flip] = faces[flip][:, [0, 2, 1]]
    if len(faces) == 0:
        raise DataError("no triangles left between the sensors (are they too scattered?)")
    return SensorSurface(p, uv, faces, normal, axes, spacing)
