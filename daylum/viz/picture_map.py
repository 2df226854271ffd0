"""Falsecolour of a Radiance picture, like Radiance's ``falsecolor``: luminance with a legend.

Luminance per pixel: L = multiplier * (0.265 R + 0.670 G + 0.065 B) / exposure, cd/m^2 with the
default multiplier 179 lm/W (``falsecolor -m``); the picture's EXPOSURE is undone so that a
pfilt-ed picture gives the same numbers. The picture is drawn pixel for pixel (an integer zoom
for small pictures) with the legend on its right.
"""

from __future__ import annotations

import numpy as np

from daylum.core.units import RGB_Y_WEIGHTS, WHITE_EFFICACY
from daylum.viz.legend import add_legend
from daylum.viz.palette import Scale
from daylum.viz.plan_map import import_pyvista, lookup_table


def picture_luminance(rgb: np.ndarray, exposure: float = 1.0,
                      multiplier: float = WHITE_EFFICACY) -> np.ndarray:
    """Luminance (h, w) float of an (h, w, 3) Radiance picture, cd/m^2 (see module docstring)."""
    return multiplier * (np.asarray(rgb, dtype=float) @ RGB_Y_WEIGHTS) / exposure


def render_picture_map(lum: np.ndarray, scale: Scale, *, contours: tuple[float, ...] = (),
                       min_height: int = 300) -> np.ndarray:
    """Falsecolour picture (H, W, 3) uint8 of a luminance map (h, w), row 0 at the top."""

    pv = import_pyvista(False)
    h, w = lum.shape
    zoom = max(1, int(np.ceil(min_height / h)))
    ph, pw = h * zoom, w * zoom
    font = max(8, int(round(max(ph, 300) / 40)))
    legend_px = max(130, int(round(0.22 * pw)))
    total = pw + legend_px
    img = pv.ImageData(dimensions=(w + 1, h + 1, 1), spacing=(zoom, zoom, 1))
    # VTK's y runs upwards: the picture's top row becomes the highest cells.
    img.cell_data["value"] = np.ascontiguousarray(lum[::-1].ravel())
    plotter = pv.Plotter(off_screen=True, window_size=(total, ph), shape=(1, 2),
                         col_weights=[pw / total, legend_px / total], border=False)
    try:

        plotter.set_background("black")
        plotter.subplot(0, 0)
        plotter.add_mesh(img, scalars="value", cmap=lookup_table(pv, scale),
                         show_scalar_bar=False, lighting=False, preference="cell")
        if contours:
            pts = img.cell_data_to_point_data()
            lo, hi = float(lum.min()), float(lum.max())
            inside = [c for c in contours if lo < c < hi]
            if inside:
                lines = pts.contour(isosurfaces=inside, scalars="value")
                if lines.n_cells:
                    lines.points = lines.points + np.array([0.0, 0.0, 0.01])
                    plotter.add_mesh(lines, color="white", line_width=1)
        cam = plotter.camera
        cam.SetParallelProjection(True)
        cam.SetFocalPoint(pw / 2, ph / 2, 0.0)
        cam.SetPosition(pw / 2, ph / 2, 100.0)
        cam.SetViewUp(0.0, 1.0, 0.0)
        cam.SetParallelScale(ph / 2)
        cam.SetClippingRange(1.0, 200.0)
        plotter.renderer.camera_set = True
        plotter.subplot(0, 1)
        plotter.renderer.set_background("white")
        add_legend(pv, plotter, scale, font, (legend_px, ph))
        plotter.render()
        return np.asarray(plotter.screenshot(None, return_img=True))[:, :, :3].copy()
    finally:
        plotter.close()
