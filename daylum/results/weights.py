"""Area represented by each sensor of a grid: Voronoi cells bounded by the grid's own spacing.

Method (docs/report.md, "Area weights"): the sensors are put in the plane of the grid
(``plane_frame``). Each sensor stands for its Voronoi cell (the points
of the plane nearer to it than to any other sensor), cut to a rectangle centred on the
sensor of half-widths ``a`` and ``b`` along the grid axes u and v, where ``2a`` is the largest
u-distance from the sensor to a Delaunay neighbour lying more along u than along v (``2b``
likewise along v). Consequences:

- on a regular grid (sensors at the centres of sx x sy cells, the way EN 12464-1 and
  EN 17037 lay them out) every sensor gets exactly sx * sy, and the total is the area of
  the cells;
- on an irregular grid, interior sensors get their Voronoi cells, and sensors on the edge
  reach half their local spacing beyond themselves, as on a regular grid.
"""

from __future__ import annotations

import numpy as np

from daylum.errors import DataError


def _clip(poly: np.ndarray, axis: int, bound: float, keep_below: bool) -> np.ndarray:
    """Sutherland-Hodgman: the part of a convex polygon (k, 2) on one side of x[axis] = bound."""
    if len(poly) == 0:
        return poly
    s = poly[:, axis] - bound
    inside = s <= 0 if keep_below else s >= 0
    out = []
    k = len(poly)
    for i in range(k):
        j = (i + 1) % k
        if inside[i]:
            out.append(poly[i])
        if inside[i] != inside[j]:
            t = s[i] / (s[i] - s[j])
            out.append(poly[i] + t * (poly[j] - poly[i]))
    return np.array(out) if out else np.zeros((0, 2))


def _area(poly: np.ndarray) -> float:
    if len(poly) < 3:
        return 0.0
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def half_widths(uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(a (n,), b (n,)): half-widths of each sensor's bounding rectangle (module docstring)."""
    from scipy.spatial import Delaunay

    n = len(uv)
    tri = Delaunay(uv)
    indptr, nbrs = tri.vertex_neighbor_vertices
    a = np.zeros(n)
    b = np.zeros(n)
    for i in range(n):
        d = np.abs(uv[nbrs[indptr[i]:indptr[i + 1]]] - uv[i])
        du, dv = d[:, 0], d[:, 1]
        along_u = du >= dv
        a[i] = 0.5 * du[along_u].max() if along_u.any() else 0.5 * dv.max()
        b[i] = 0.5 * dv[~along_u].max() if (~along_u).any() else 0.5 * du.max()
    return a, b


def area_weights(uv: np.ndarray) -> np.ndarray:
    """(n,) float area represented by each sensor, m^2, of (n, 2) in-plane positions (metres)."""
    from scipy.spatial import Voronoi

    uv = np.asarray(uv, dtype=float)
    uv = uv - uv.mean(axis=0)  # qhull works in the precision of the coordinates
    n = len(uv)
    a, b = half_widths(uv)
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    centre = 0.5 * (lo + hi)
    radius = 10.0 * max(float(np.max(hi - lo)), 1e-6)
    ang = np.linspace(0.0, 2.0 * np.pi, 48, endpoint=False)
    # Far ghost points make every real sensor's Voronoi cell bounded.
    ghosts = centre + radius * np.c_[np.cos(ang), np.sin(ang)]
    vor = Voronoi(np.vstack([uv, ghosts]))
    w = np.zeros(n)
    for i in range(n):
        region = vor.regions[vor.point_region[i]]
        poly = vor.vertices[region]
        order = np.argsort(np.arctan2(poly[:, 1] - uv[i, 1], poly[:, 0] - uv[i, 0]))
        poly = poly[order]
        poly = _clip(poly, 0, uv[i, 0] + a[i], True)
        poly = _clip(poly, 0, uv[i, 0] - a[i], False)
        poly = _clip(poly, 1, uv[i, 1] + b[i], True)
        poly = _clip(poly, 1, uv[i, 1] - b[i], False)
        w[i] = _area(poly)
    return w


def line_weights(t: np.ndarray) -> np.ndarray:
    """(n,) float length represented by each of n sensors on a line at positions t (n,), m:
    half the distance to each neighbour, and half the end spacing beyond the end sensors
    (the 1-D version of the rule above; a corridor's centre line of sensors)."""
    t = np.asarray(t, dtype=float)
    order = np.argsort(t)
    ts = t[order]
    gaps = np.diff(ts)
    if len(ts) < 2 or not np.all(gaps > 0):
        return np.ones(len(t))
    left = np.concatenate([[gaps[0]], gaps]) / 2
    right = np.concatenate([gaps, [gaps[-1]]]) / 2
    w = np.empty(len(t))
    w[order] = left + right
    return w


def plane_frame(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(centroid (3,), normal (3,), axes (2, 3)) of the least-squares plane of (n, 3) points."""
    c = points.mean(axis=0)
    _, s, vt = np.linalg.svd(points - c, full_matrices=False)
    if len(s) < 2 or s[1] <= 1e-9 * max(s[0], 1e-300):
        raise DataError("sensor points lie on a line; cannot draw a surface through them")
    normal = vt[2] if len(vt) > 2 else np.cross(vt[0], vt[1])
    # Prefer +z up; for a vertical grid, keep the right-handed frame.
    if normal[2] < -1e-9 or (abs(normal[2]) <= 1e-9 and normal @ np.array([1.0, 1.0, 0.0]) < 0):
        normal = -normal
    if abs(normal[2]) > 0.9:
        # Horizontal grid: use world x and y so that plans keep their orientation.
        u = np.array([1.0, 0.0, 0.0]) - normal[0] * normal
        u /= np.linalg.norm(u)
    else:
        u = vt[0]
    v = np.cross(normal, u)
    return c, normal / np.linalg.norm(normal), np.stack([u, v])


def sensor_weights(points: np.ndarray) -> np.ndarray:
    """(n,) what each sensor of a grid stands for: its Voronoi cell's area in the grid's
    plane, m^2, or its share of the line, m, for sensors on a line (1 each for fewer than
    2 sensors)."""
    pts = np.asarray(points, float)[:, :3]
    if len(pts) < 2:
        return np.ones(len(pts))
    p = pts - pts.mean(axis=0)
    _, sv, vt = np.linalg.svd(p, full_matrices=False)
    if len(sv) < 2 or sv[1] <= 1e-9 * max(sv[0], 1e-300) or len(p) < 3:
        return line_weights(p @ vt[0])
    c, _, axes = plane_frame(pts)
    return area_weights((pts - c) @ axes.T)
