"""Grid figures and their errors."""

from __future__ import annotations

import numpy as np
import pytest

from daylum.report.stats import GridStats, grid_stats
from daylum.results.gridvalues import GridValues


def _stats(values, stderr=None, weights=None, replicas=2000):
    v = np.asarray(values, float)
    w = np.ones(len(v)) if weights is None else np.asarray(weights, float)
    se = None if stderr is None else np.asarray(stderr, float)
    return GridStats(v, se, w, "lx", replicas=replicas, seed=1)


def test_figures_of_a_known_grid():
    """Values 100, 200, 300, 400 with areas 1, 1, 1, 2 m^2: mean (100+200+300+800)/5 = 280."""
    s = _stats([100, 200, 300, 400], weights=[1, 1, 1, 2])
    assert s.figure("mean").value == pytest.approx(280)
    assert s.figure("min").value == 100 and s.figure("max").value == 400
    assert s.figure("u0").value == pytest.approx(100 / 280)
    assert s.figure("min_max").value == pytest.approx(0.25)
    assert s.figure("median").value == 300  # area at or below 300 is 3 of 5 m^2 >= half
    assert s.figure("share_above", 300).value == pytest.approx(3 / 5)
    assert s.figure("share_below", 300).value == pytest.approx(2 / 5)
    assert s.figure("share_in_range", low=150, high=350).value == pytest.approx(2 / 5)
    assert s.figure("mean").stderr is None


def test_mean_error_is_propagated_exactly():
    """SE(mean) = sqrt(sum w^2 s^2) / sum w: weights 1, 3 and errors 4, 2 give sqrt(52)/4."""
    s = _stats([10, 20], [4, 2], [1, 3])
    f = s.figure("mean")
    assert f.stderr == pytest.approx(np.sqrt(16 + 36) / 4)
    assert "first-order" in f.method


def test_bootstrap_errors_agree_with_closed_forms():
    """One sensor far below the rest: SE(min) = its own error; SE(U0) by first order =
    U0 * sqrt((s_min/E_min)^2 + (SE_mean/mean)^2) (the mean's error is small here)."""
    n = 50
    v = np.full(n, 500.0)
    v[0] = 100.0
    se = np.full(n, 5.0)
    s = _stats(v, se)
    assert s.figure("min").stderr == pytest.approx(5.0, rel=0.06)
    mean = v.mean()
    se_mean = np.sqrt(np.sum(se**2)) / n
    u0 = 100 / mean
    expect = u0 * np.hypot(5 / 100, se_mean / mean)
    assert s.figure("u0").stderr == pytest.approx(expect, rel=0.08)
    assert "bootstrap" in s.figure("u0").method


def test_share_error_of_a_sensor_on_the_threshold():
    """One of 4 equal sensors sits exactly on the threshold with error 10: it is above in
    half of the replicas, so the share's SE is 0.25 * 0.5 = 0.125."""
    s = _stats([300, 600, 600, 600], [10, 0.0, 0.0, 0.0])
    f = s.figure("share_above", 300)
    assert f.value == pytest.approx(1.0)
    assert f.stderr == pytest.approx(0.125, rel=0.06)


def test_grid_stats_uses_sensor_areas():
    """An irregular grid: 3 columns 1 m apart and 2 columns 0.5 m apart; the mean is
    area-weighted, so the dense part does not count double."""
    xs = np.array([0.5, 1.5, 2.5, 3.25, 3.75])
    ys = np.array([0.25, 0.75])
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    n = X.size
    pts = np.c_[X.ravel(), Y.ravel(), np.zeros(n), np.zeros(n), np.zeros(n), np.ones(n)]
    vals = np.where(X.ravel() > 3, 1000.0, 100.0)
    st = grid_stats(GridValues(vals, None, pts))
    # column widths: 1, 1, then to the midpoint 2.875, then 2.875..3.5 and 3.5..4.0; rows
    # 0.5 m high, two rows, so each column's area is its width times 1 m
    a_low = 1 + 1 + (2.875 - 2.0)
    a_high = (3.5 - 2.875) + 0.5
    assert st.area == pytest.approx(4.0 * 1.0)
    assert st.figure("mean").value == pytest.approx((100 * a_low + 1000 * a_high) /
                                                    (a_low + a_high))
