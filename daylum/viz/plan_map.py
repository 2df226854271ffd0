"""Falsecolour maps of sensor values over the scene, drawn by pyvista (off screen by default).

The sensor values become a coloured surface (the triangulated grid, colours interpolated
linearly between sensors), with contour lines and a legend. The scene is cut by a horizontal
plane ``cut`` metres above the grid so that the plan can be read: below the cut it is drawn
shaded (3-D view: walls translucent), the cut itself as thick section lines (windows blue).
"""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass

import numpy as np

from daylum.errors import UsageError
from daylum.results.gridvalues import GridValues
from daylum.viz.legend import _text, add_legend
from daylum.viz.palette import Scale, format_level
from daylum.viz.scene_mesh import SceneMesh
from daylum.viz.sensor_surface import triangulate

WALL_GREY = "#c8c8c8"
FLOOR_GREY = "#e6e6e6"
WINDOW_BLUE = "#5aa0e6"
LIGHT_YELLOW = "#fff2a0"


@dataclass(frozen=True)
class MapStyle:
    """How a map is drawn.

    view : "plan" (from above, parallel projection) or "3d" (perspective, from a corner).
    size : (width, height) of the picture in pixels.
    contours : values of the contour lines (unit of the values); () for none.
    cut : height of the section plane above the highest sensor, metres.
    azimuth, elevation : 3-D view direction, degrees (azimuth from -y towards +x).
    show_points : mark each sensor with a dot.
    label_contours : write the value beside each contour line.
    title : text at the top left ("" for none).
    annotate : plans of horizontal grids get dimension lines, a scale bar and a north arrow.
    """

    view: str = "plan"
    size: tuple[int, int] = (1200, 900)
    contours: tuple[float, ...] = ()
    cut: float = 0.7
    azimuth: float = -35.0
    elevation: float = 35.0
    show_points: bool = False
    label_contours: bool = True
    title: str = ""
    annotate: bool = True


def has_display() -> bool:
    """True where an interactive window can be opened."""
    if sys.platform in ("win32", "darwin"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def import_pyvista(interactive: bool = False):
    """pyvista, set up for off-screen drawing (EGL/OSMesa) unless a window is wanted."""
    if not interactive and not os.environ.get("DISPLAY"):
        # Avoids VTK first trying an X server that is not there (and warning about it).
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    try:
        import pyvista as pv
    except ImportError:

        raise UsageError("falsecolour pictures are drawn with pyvista (VTK), which is not "
                         "installed: pip install 'daylum[viz]' (or leave the pictures out: "
                         "daylum report --no-pictures)") from None

    pv.OFF_SCREEN = not interactive
    return pv


def _polydata(pv, vertices: np.ndarray, faces: np.ndarray):
    f = np.hstack([np.full((len(faces), 1), 3, dtype=np.int64), faces]).ravel()
    return pv.PolyData(np.asarray(vertices, dtype=float), f)


def lookup_table(pv, scale: Scale):
    """A pyvista LookupTable for ``scale`` (range, log, palette, bands)."""
    lut = pv.LookupTable()
    rows = scale.lut()
    lut.values = np.c_[rows, np.full(len(rows), 255, dtype=np.uint8)]
    lut.scalar_range = (scale.bottom if scale.log else 0.0, scale.top)
    if scale.log:
        lut.log_scale = True
    return lut


def _surface(data):
    return data.extract_surface(algorithm="dataset_surface")


def _draw_scene(pv, plotter, mesh: SceneMesh, cut_z: float | None, view: str) -> None:
    for kind in ("opaque", "window", "light"):
        if not np.any(mesh.kind == kind):
            continue
        poly = _polydata(pv, *mesh.select(kind))
        if cut_z is None:
            below, section = poly, pv.PolyData()
        else:
            below = poly.clip(normal="z", origin=(0.0, 0.0, cut_z), invert=True)
            section = poly.slice(normal="z", origin=(0.0, 0.0, cut_z))
        if below.n_cells:
            below = _surface(below).compute_normals(cell_normals=True, point_normals=False)
            if kind == "opaque":
                nz = np.abs(below.cell_data["Normals"][:, 2])
                flat = _surface(below.extract_cells(np.flatnonzero(nz >= 0.5)))
                walls = _surface(below.extract_cells(np.flatnonzero(nz < 0.5)))
                if flat.n_cells:
                    plotter.add_mesh(flat, color=FLOOR_GREY, lighting=True)
                if walls.n_cells:
                    plotter.add_mesh(walls, color=WALL_GREY,
                                     opacity=1.0 if view == "plan" else 0.3)
            elif kind == "window":
                plotter.add_mesh(below, color=WINDOW_BLUE, opacity=0.45)
            else:
                plotter.add_mesh(below, color=LIGHT_YELLOW)
        if section.n_cells:
            plotter.add_mesh(section, color=WINDOW_BLUE if kind == "window" else "#202020",
                             line_width=4 if kind == "window" else 3)


def _contours(pv, plotter, surf_poly, levels, values, font: int, label: bool) -> int:
    lo, hi = float(np.min(values)), float(np.max(values))
    inside = [v for v in levels if lo < v < hi]
    if not inside:
        return 0
    lines = surf_poly.contour(isosurfaces=inside, scalars="value")
    if not lines.n_cells:
        return 0
    lines.points = lines.points + np.array([0.0, 0.0, 1e-3])
    plotter.add_mesh(lines, color="black", line_width=1.5, show_scalar_bar=False)
    if label:
        pts, texts = [], []
        for v in inside:
            sel = np.flatnonzero(np.isclose(lines.point_data["value"], v, rtol=1e-6,
                                            atol=1e-9))
            if sel.size:
                pts.append(lines.points[sel[len(sel) // 2]])
                texts.append(format_level(v))
        if pts:
            plotter.add_point_labels(np.array(pts), texts, font_size=font, text_color="black",
                                     shape_color="white", shape_opacity=0.7,
                                     show_points=False, always_visible=True, margin=1)
    return len(inside)


def nice_length(x: float) -> float:
    """The largest 1, 2 or 5 times a power of ten that is <= x (> 0): a scale bar length."""
    e = 10.0 ** math.floor(math.log10(x))
    return max(m * e for m in (1, 2, 5) if m * e <= x * (1 + 1e-9))


def _plan_annotations(pv, plotter, b, pad: float, font: int) -> None:
    """Dimension lines along the bottom and left of the plan (the extent of the scene and
    grid, in metres), a scale bar and a north arrow (+y is north, Radiance's convention)."""

    (x0, x1), (y0, y1), (_, ztop) = b[0], b[1], b[2]
    z = ztop + 0.05
    ren = plotter.renderer
    segs = []

    def seg(a, c):
        segs.append(((a[0], a[1], z), (c[0], c[1], z)))

    t = 0.08 * pad
    yd, xd = y0 - 0.35 * pad, x0 - 0.35 * pad
    seg((x0, yd), (x1, yd))
    seg((x0, yd - t), (x0, yd + t))
    seg((x1, yd - t), (x1, yd + t))
    seg((xd, y0), (xd, y1))
    seg((xd - t, y0), (xd + t, y0))
    seg((xd - t, y1), (xd + t, y1))
    _text(ren, f"{x1 - x0:.2f} m", 0.5 * (x0 + x1), yd - 0.12 * pad, font, halign="center",
          valign="top")
    _text(ren, f"{y1 - y0:.2f} m", xd - 0.12 * pad, 0.5 * (y0 + y1), font, halign="right")
    length = nice_length(0.3 * (x1 - x0))  # scale bar at the bottom right
    yb = y0 - 0.8 * pad
    seg((x1 - length, yb), (x1, yb))
    for k in range(int(round(length / nice_length(length / 2))) + 1):
        xk = x1 - length + k * nice_length(length / 2)
        seg((xk, yb), (xk, yb + t))
    _text(ren, "0", x1 - length, yb - 0.1 * pad, font, halign="center", valign="top")
    _text(ren, f"{length:g} m", x1, yb - 0.1 * pad, font, halign="center", valign="top")
    xa, ya = x1 - 0.25 * pad, y1 + 0.15 * pad  # north arrow above the top right corner
    seg((xa, ya), (xa, ya + 0.55 * pad))
    seg((xa - 0.12 * pad, ya + 0.38 * pad), (xa, ya + 0.55 * pad))
    seg((xa + 0.12 * pad, ya + 0.38 * pad), (xa, ya + 0.55 * pad))
    _text(ren, "N", xa + 0.15 * pad, ya + 0.3 * pad, font, bold=True)
    pts = np.array([p for s_ in segs for p in s_], dtype=float)
    lines = np.array([[2, 2 * i, 2 * i + 1] for i in range(len(segs))]).ravel()
    plotter.add_mesh(pv.PolyData(pts, lines=lines), color="black", line_width=1.5)


def _frame_plan(plotter, bounds, aspect: float) -> None:
    xmin, xmax, ymin, ymax = bounds
    cx, cy = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax)
    w, h = max(xmax - xmin, 1e-3), max(ymax - ymin, 1e-3)
    cam = plotter.camera
    cam.SetParallelProjection(True)
    cam.SetFocalPoint(cx, cy, 0.0)
    cam.SetPosition(cx, cy, 1000.0)
    cam.SetViewUp(0.0, 1.0, 0.0)
    cam.SetClippingRange(1.0, 3000.0)
    cam.SetParallelScale(1.06 * max(h / 2.0, w / (2.0 * aspect)))
    plotter.renderer.camera_set = True


def _frame_facing(plotter, surf, directions: np.ndarray, aspect: float) -> None:
    """Face-on parallel view of a grid that is not horizontal (an elevation): from the side
    the sensors face, everything nearer than 5 cm in front of the grid clipped away."""
    n = surf.normal.copy()
    if np.mean(directions @ n) < 0:
        n = -n
    c = surf.points.mean(axis=0)
    up = np.array([0.0, 0.0, 1.0]) - n[2] * n
    up = up / np.linalg.norm(up) if np.linalg.norm(up) > 1e-6 else surf.axes[1]
    right = np.cross(up, n)
    rel = surf.points - c
    u, v = rel @ right, rel @ up
    w, h = max(np.ptp(u), 1e-3), max(np.ptp(v), 1e-3)
    centre = c + right * 0.5 * (u.max() + u.min()) + up * 0.5 * (v.max() + v.min())
    dist = 100.0
    cam = plotter.camera
    cam.SetParallelProjection(True)
    cam.SetFocalPoint(*centre)
    cam.SetPosition(*(centre + n * dist))
    cam.SetViewUp(*up)
    cam.SetClippingRange(dist - 0.05, dist + 1000.0)
    cam.SetParallelScale(1.15 * max(h / 2.0, w / (2.0 * aspect)))
    plotter.renderer.camera_set = True


def render_map(grid: GridValues, scale: Scale, style: MapStyle = MapStyle(),
               mesh: SceneMesh | None = None, *, interactive: bool = False) -> np.ndarray:
    """Draw the map; return the picture (h, w, 3) uint8 (after the window closes if interactive).

    grid : values with points (n, 6). scale : colours and legend. mesh : scene or None.
    """
    if grid.points is None:
        raise UsageError("the values have no sensor positions: give --points GRID.pts")
    if style.view not in ("plan", "3d"):
        raise UsageError(f"view must be 'plan' or '3d', got {style.view!r}")
    if interactive and not has_display():
        raise UsageError("--interactive needs a display (DISPLAY is not set); "
                         "write a picture with -o instead")
    pv = import_pyvista(interactive)
    surf = triangulate(grid.points)
    values = np.asarray(grid.values, dtype=float)
    poly = _polydata(pv, surf.points, surf.faces)
    poly.point_data["value"] = values
    w, h = style.size
    font = max(8, int(round(h / 40)))
    legend_w = min(0.3, max(0.16, 130.0 / w))
    plotter = pv.Plotter(off_screen=not interactive, window_size=(w, h), shape=(1, 2),
                         col_weights=[1.0 - legend_w, legend_w], border=False)
    try:
        plotter.set_background("white")
        plotter.subplot(0, 0)
        horizontal = abs(surf.normal[2]) > 0.9
        # A vertical or inclined grid is seen face on (an elevation), the scene uncut.
        cut_z = float(surf.points[:, 2].max()) + style.cut if horizontal else None
        if mesh is not None and len(mesh.faces):
            _draw_scene(pv, plotter, mesh, cut_z, style.view)
        lut = lookup_table(pv, scale)
        plotter.add_mesh(poly, scalars="value", cmap=lut, show_scalar_bar=False,
                                 interpolate_before_map=True, lighting=False)
        if style.contours:
            _contours(pv, plotter, poly, style.contours, values, max(7, font - 2),
                      style.label_contours)
        if style.show_points:
            plotter.add_points(surf.points + np.array([0, 0, 2e-3]), color="black",
                               point_size=max(2, h // 150), render_points_as_spheres=False)
        if style.title:
            plotter.add_text(style.title, position="upper_left", font_size=max(6, font // 2),
                             color="black")
        if style.view == "plan" and not horizontal:
            _frame_facing(plotter, surf, grid.points[:, 3:6], (1 - legend_w) * w / h)
        elif style.view == "plan":
            b = np.array(poly.bounds).reshape(3, 2)
            if mesh is not None and len(mesh.vertices):
                lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
                b[:2, 0], b[:2, 1] = np.minimum(b[:2, 0], lo[:2]), np.maximum(b[:2, 1], hi[:2])
            pad = 0.14 * max(b[0, 1] - b[0, 0], b[1, 1] - b[1, 0], 1e-3)
            if style.annotate:
                _plan_annotations(pv, plotter, b, pad, max(7, font - 2))
            _frame_plan(plotter, (b[0, 0] - pad, b[0, 1], b[1, 0] - pad, b[1, 1] + pad),
                        (1 - legend_w) * w / h)
        else:
            plotter.view_xz()
            plotter.camera.azimuth = style.azimuth
            plotter.camera.elevation = style.elevation
            plotter.reset_camera()
            plotter.camera.zoom(1.0)
        plotter.subplot(0, 1)
        add_legend(pv, plotter, scale, font, (int(round(legend_w * w)), h))
        if interactive:
            # The picture returned is the view as the window was left when closed.
            img = plotter.show(return_img=True, auto_close=False)
            return np.asarray(img)[:, :, :3].copy()
        plotter.render()
        return np.asarray(plotter.screenshot(None, return_img=True))[:, :, :3].copy()
    finally:
        plotter.close()
