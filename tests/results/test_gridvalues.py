"""Reading sensor points and grid results in every accepted form."""

from __future__ import annotations

import json

import numpy as np
import pytest

from daylum.errors import DataError
from daylum.results.gridvalues import load_grid, read_points, read_values


def test_one_value_per_line_with_points(tmp_path):
    (tmp_path / "g.pts").write_text("0 0 0.8 0 0 1\n1 0 0.8 0 0 1\n# comment\n0 1 0.8 0 0 1\n")
    (tmp_path / "v.txt").write_text("100\n200.5\n300\n")
    g = load_grid(tmp_path / "v.txt", tmp_path / "g.pts")
    assert g.values.tolist() == [100, 200.5, 300]
    assert g.stderr is None and g.quantity == "illuminance" and g.unit == "lx"
    assert g.points.shape == (3, 6) and g.points[2, 1] == 1


def test_two_columns_are_value_and_stderr(tmp_path):
    (tmp_path / "v.txt").write_text("100 2\n200 4\n")
    g = read_values(tmp_path / "v.txt")
    assert g.stderr.tolist() == [2, 4]


def test_rgb_columns_become_lux(tmp_path):
    """rtrace -I -h output: lux = 179 (0.265 R + 0.670 G + 0.065 B)."""
    (tmp_path / "v.txt").write_text("1 1 1\n2 0 0\n")
    g = read_values(tmp_path / "v.txt")
    assert np.allclose(g.values, [179.0, 179 * 0.265 * 2])


def test_tsv_with_metadata_and_radiance_header(tmp_path):
    text = ("#?RADIANCE\nSOFTWARE= daylum 0.1\n\n# scene: office.rad\n"
            "# sky: CIE overcast 10000 lx\n"
            "# settings: bounces=5 seed=1\nx\ty\tz\tdx\tdy\tdz\tlux\tlux_stderr\tR\tG\tB\n"
            "0 0 0.8 0 0 1 500 5 2.8 2.8 2.8\n1 0 0.8 0 0 1 400 4 2.2 2.2 2.2\n")
    (tmp_path / "r.tsv").write_text(text)
    g = read_values(tmp_path / "r.tsv")
    assert g.values.tolist() == [500, 400] and g.stderr.tolist() == [5, 4]
    assert g.points[1, 0] == 1
    assert g.meta["scene"] == "office.rad" and g.meta["sky"] == "CIE overcast 10000 lx"
    assert g.meta["software"] == "daylum 0.1"
    assert g.meta["settings"] == "bounces=5 seed=1"


def test_daylight_factor_column_and_sidecar(tmp_path):
    (tmp_path / "df.tsv").write_text("x y z dx dy dz df df_stderr\n0 0 0.8 0 0 1 2.5 0.1\n"
                                     "1 0 0.8 0 0 1 1.5 0.05\n1 1 0.8 0 0 1 1.0 0.05\n")
    (tmp_path / "df.tsv.json").write_text(json.dumps({"grid": "office", "outside_lux": 10000}))
    g = read_values(tmp_path / "df.tsv")
    assert g.quantity == "daylight_factor" and g.unit == "%"
    assert g.values.tolist() == [2.5, 1.5, 1.0] and g.stderr.tolist() == [0.1, 0.05, 0.05]
    assert g.meta["grid"] == "office" and g.meta["outside_lux"] == "10000"


@pytest.mark.parametrize("text, line, words", [
    ("100\n2x0\n", 2, "expected a number"),
    ("100 1\n200\n", 2, "expected 2 columns"),
    ("x y z dx dy dz lux\n0 0 0 0 0 1\n", 2, "expected 7 columns"),
    ("100 -1\n", 1, "negative"),
    ("1 2 3 4 5\n", None, "5 columns and no header"),
    ("nan\n", 1, "not finite"),
])
def test_bad_results_name_file_and_line(tmp_path, text, line, words):
    f = tmp_path / "bad.txt"
    f.write_text(text)
    with pytest.raises(DataError) as e:
        read_values(f)
    assert words in str(e.value)
    assert e.value.file == str(f) and e.value.line == line


def test_points_and_values_must_agree(tmp_path):
    (tmp_path / "g.pts").write_text("0 0 0 0 0 1\n1 0 0 0 0 1\n")
    (tmp_path / "v.txt").write_text("1\n2\n3\n")
    with pytest.raises(DataError, match="3 values but 2 sensor points"):
        load_grid(tmp_path / "v.txt", tmp_path / "g.pts")


def test_bad_points_file(tmp_path):
    (tmp_path / "g.pts").write_text("0 0 0 0 0 1\n1 0 0\n")
    with pytest.raises(DataError) as e:
        read_points(tmp_path / "g.pts")
    assert e.value.line == 2 and "6 numbers" in str(e.value)
