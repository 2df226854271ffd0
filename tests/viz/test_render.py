"""Falsecolour drawings, off screen: stored references plus checks of what the colours mean."""

from __future__ import annotations

import numpy as np

from daylum.results.gridvalues import GridValues
from daylum.viz.palette import Scale
from daylum.viz.picture_map import picture_luminance, render_picture_map
from daylum.viz.plan_map import MapStyle, render_map

from .scenes import room_grid, room_mesh, room_points

SIZE = (400, 300)


def _share_near(img: np.ndarray, rgb01: np.ndarray, tol: float = 8.0) -> float:
    """Share of pixels within tol (0..255 units, every channel) of a colour."""
    target = np.asarray(rgb01) * 255
    return float(np.mean(np.all(np.abs(img.astype(float) - target) <= tol, axis=-1)))


def test_plan_map_matches_reference(reference):
    img = render_map(room_grid(), Scale(top=2000, steps=8),
                     MapStyle(view="plan", size=SIZE, contours=(300, 500, 1000)), room_mesh())
    assert img.shape == (300, 400, 3)
    reference("plan_office", img)


def test_3d_map_log_bands_matches_reference(reference):
    img = render_map(room_grid(), Scale(top=3000, steps=6, decades=2, banded=True),
                     MapStyle(view="3d", size=SIZE, contours=(100, 300, 1000)), room_mesh())
    reference("view3d_office_log_bands", img)


def test_uniform_grid_is_drawn_in_the_colour_of_its_value():
    """A grid at 400 lux everywhere on a 0..1000 lx scale shows the colour of 0.4 widely."""
    pts = room_points()
    grid = GridValues(np.full(len(pts), 400.0), None, pts)
    scale = Scale(top=1000, steps=5)
    img = render_map(grid, scale, MapStyle(size=SIZE), None)
    main = img[:, : int(0.65 * SIZE[0])]
    assert _share_near(main, scale.colours(np.array([400.0]))[0]) > 0.4
    # the legend shows both ends of the palette
    legend = img[:, int(0.7 * SIZE[0]):]
    for end in (0.0, 1000.0):
        assert _share_near(legend, scale.colours(np.array([end]))[0], 12) * legend[..., 0].size \
            >= 20


def test_bands_split_a_ramp_into_steps():
    """A ramp 0..1000 lx across the room, 4 bands: exactly 4 band colours fill the grid."""
    pts = room_points()
    grid = GridValues(pts[:, 0] / 6.0 * 1000, None, pts)
    scale = Scale(top=1000, steps=4, banded=True)
    img = render_map(grid, scale, MapStyle(size=SIZE), None)
    main = img[:, : int(0.65 * SIZE[0])]
    shares = [_share_near(main, c / 255.0, 4) for c in scale.lut()]
    assert all(s > 0.05 for s in shares), shares


def test_picture_falsecolor_maps_each_pixel():
    """Left half 100 cd/m2, right half 800 cd/m2 (R = G = B = L / 179): exact colours."""
    h, w = 100, 160
    rgb = np.zeros((h, w, 3), np.float32)
    rgb[:, : w // 2] = 100 / 179
    rgb[:, w // 2 :] = 800 / 179
    lum = picture_luminance(rgb)
    assert np.allclose(lum[0, [0, -1]], [100, 800])
    scale = Scale(top=1000, steps=5, unit="cd/m2")
    img = render_picture_map(lum, scale)
    zoom = 3  # 100 rows are drawn at least 300 high
    assert img.shape[0] == h * zoom
    left = img[10 * zoom, 10 * zoom].astype(float)
    right = img[10 * zoom, (w - 10) * zoom].astype(float)
    assert np.all(np.abs(left - scale.colours(np.array([100.0]))[0] * 255) <= 4)
    assert np.all(np.abs(right - scale.colours(np.array([800.0]))[0] * 255) <= 4)


def test_picture_exposure_is_undone():
    rgb = np.full((4, 4, 3), 2.0)
    assert np.allclose(picture_luminance(rgb, exposure=2.0), 179.0)


def test_picture_falsecolor_matches_reference(reference):
    y, x = np.mgrid[0:100, 0:150]
    rgb = np.repeat(((x / 150.0) ** 2 * 10 + 0.05)[..., None], 3, axis=2)
    lum = picture_luminance(rgb)
    img = render_picture_map(lum, Scale(top=2000, steps=4, decades=2, unit="cd/m2"),
                             contours=(100, 1000))
    reference("picture_log", img)


def test_vertical_grid_is_seen_face_on():
    """A 4 x 3 m grid on a wall (sensors facing -y) at 200 lx fills the picture face on."""
    X, Z = np.meshgrid(np.arange(0.25, 4, 0.5), np.arange(0.25, 3, 0.5), indexing="ij")
    n = X.size
    pts = np.c_[X.ravel(), np.full(n, 5.99), Z.ravel(), np.zeros(n), -np.ones(n), np.zeros(n)]
    grid = GridValues(np.full(n, 200.0), None, pts)
    scale = Scale(top=400, steps=4)
    img = render_map(grid, scale, MapStyle(size=SIZE), room_mesh(L=4.0, W=6.0))
    main = img[:, : int(0.65 * SIZE[0])]
    assert _share_near(main, scale.colours(np.array([200.0]))[0]) > 0.4


def test_plan_has_dimensions_scale_bar_and_north_arrow():
    """Below and left of the room the annotated plan has dark strokes (dimension lines,
    scale bar), above it the north arrow; the same plan without annotations is blank there."""
    from daylum.viz.plan_map import nice_length

    assert [nice_length(x) for x in (0.9, 1.0, 1.9, 4.2, 7.0, 0.03)] == [0.5, 1, 1, 2, 5, 0.02]
    scale = Scale(top=2000, steps=8)
    on = render_map(room_grid(), scale, MapStyle(size=SIZE, contours=()), room_mesh())
    off = render_map(room_grid(), scale, MapStyle(size=SIZE, contours=(), annotate=False),
                     room_mesh())
    plan = slice(0, int(SIZE[0] * 0.69))  # the plan, not the legend (30 % of 400 px)

    def dark(img, rows):
        return int(np.sum(img[rows, plan].max(axis=-1) < 160))

    h = SIZE[1]
    bottom, top = slice(int(0.8 * h), h), slice(0, int(0.22 * h))
    assert dark(on, bottom) > 20 and dark(on, top) > 5
    assert dark(off, bottom) == 0 and dark(off, top) == 0
