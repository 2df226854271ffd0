"""Area weights of sensors: Voronoi cells bounded by the grid's own spacing."""

from __future__ import annotations

import numpy as np
import pytest

from daylum.results.weights import area_weights


def _cells(xs, ys):
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    return np.c_[X.ravel(), Y.ravel()]


def test_regular_rectangular_grid_gives_equal_cells():
    """Sensors at the centres of 0.5 x 0.6 m cells: every weight is 0.30 m^2 exactly."""
    uv = _cells(np.arange(0.25, 6, 0.5), np.arange(0.3, 4.2, 0.6))
    w = area_weights(uv)
    assert np.allclose(w, 0.30, rtol=1e-9)
    assert w.sum() == pytest.approx(6.0 * 4.2)


def test_graded_grid_gets_voronoi_widths():
    """Columns at x = 0.5, 1.5, 2.5, 3.5 (1 m apart), then 4.25 .. 5.75 (0.5 m apart), rows
    0.5 m apart: cell widths are the midpoints' distances, 1, 1, 1, 0.875, 0.625, 0.5, 0.5,
    0.5 m (the edges half a local spacing beyond the outer columns), the total 6 m wide."""
    xs = np.array([0.5, 1.5, 2.5, 3.5, 4.25, 4.75, 5.25, 5.75])
    ys = np.arange(0.25, 3.0, 0.5)
    w = area_weights(_cells(xs, ys)).reshape(len(xs), len(ys))
    widths = w / 0.5
    assert np.allclose(widths, np.array([1, 1, 1, 0.875, 0.625, 0.5, 0.5, 0.5])[:, None])
    assert w.sum() == pytest.approx(6.0 * 3.0)


def test_weights_do_not_depend_on_order_or_offset():
    rng = np.random.default_rng(3)
    uv = rng.uniform(0, 4, (200, 2))
    w = area_weights(uv)
    perm = rng.permutation(200)
    assert np.allclose(area_weights(uv[perm] + 1e4), w[perm], rtol=1e-6)
    assert np.all(w > 0)
