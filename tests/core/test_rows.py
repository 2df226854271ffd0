"""daylum.core.rows gives exactly numpy's axis=1 reductions (the tracer relies on equal bits)."""

import numpy as np
import pytest

from daylum.core import rows


def _cases():
    rng = np.random.default_rng(5)
    for n in (0, 1, 7, 1000):
        v = rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-150, 150, size=(n, 3))
        if n > 20:
            v[::7, 1] = np.nan
            v[::11] = 0.0
            v[::13, 2] = np.inf
            v[::17, 0] = -0.0
            v[::19] = rng.normal(size=3)  # ordinary magnitudes too
        yield v
        yield v[::2]  # strided rows
        yield np.asfortranarray(v)


@pytest.mark.parametrize("v", list(_cases()))
def test_rows_equal_numpy_reductions(v):
    assert np.array_equal(rows.norm(v), np.linalg.norm(v, axis=1), equal_nan=True)
    assert np.array_equal(rows.max3(v), np.max(v, axis=1, initial=-np.inf), equal_nan=True)
    assert np.array_equal(rows.min3(v), np.min(v, axis=1, initial=np.inf), equal_nan=True)
    assert np.array_equal(rows.any_pos(v), np.any(v > 0, axis=1))


@pytest.mark.parametrize("shape_a, shape_b", [((50, 3), (50, 3)), ((50, 3), (3,)),
                                                ((4, 1, 3), (1, 6, 3)), ((0, 3), (0, 3))])
def test_cross_equals_numpy(shape_a, shape_b):
    rng = np.random.default_rng(len(shape_a) + shape_b[0])
    a = rng.normal(size=shape_a) * 10.0 ** rng.integers(-100, 100, size=shape_a)
    b = rng.normal(size=shape_b)
    assert np.array_equal(rows.cross(a, b), np.cross(a, b))
