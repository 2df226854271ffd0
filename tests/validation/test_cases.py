"""The validation cases (scenes/validation, CIE 171-style) through daylum at default settings.

Each case folder holds a scene, sensors and expected lux from a closed form or an exact
quadrature (stated per sensor in expected.tsv; one module per case in
benchmarks/validation_cases/, maths in tests/support/closed_forms.py, written by
benchmarks/make_validation_cases.py) and verified with real rtrace (see case.toml). A sensor
passes when |got - expected| <= max(rel_tol * |expected|, abs_tol_lux), as in the outside
acceptance check, or, missing it, is within 4 of its own standard errors of at most 2 % (the
default 1 % target error makes a 2 % tolerance two standard errors; ``--target-error 0.005``
makes it four).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import tomllib

ROOT = Path(__file__).resolve().parents[2] / "scenes" / "validation"
CASES = sorted(d for d in ROOT.iterdir() if (d / "case.toml").is_file())


def _load(d: Path):
    from daylum.results.points import parse_points

    lines = (d / "expected.tsv").read_text().splitlines()
    head = lines[0].split("\t")
    rows = [dict(zip(head, ln.split("\t"))) for ln in lines[1:] if ln.strip()]
    exp = np.array([float(r["expected_lux"]) for r in rows])
    tol = np.maximum(
        np.array([float(r["rel_tol"]) for r in rows]) * np.abs(exp),
        np.array([float(r["abs_tol_lux"]) for r in rows]),
    )
    sensors = parse_points((d / "grid.pts").read_text(), str(d / "grid.pts"))
    return sensors, exp, tol, [r["label"] for r in rows]


def test_cases_are_complete_and_verified_with_radiance():
    """Every case folder has its five files, and real rtrace passed it (case.toml record)."""
    assert len(CASES) >= 14
    for d in CASES:
        for f in ("scene.rad", "grid.pts", "expected.tsv", "case.toml", "README.md"):
            assert (d / f).is_file(), d / f
        meta = tomllib.loads((d / "case.toml").read_text())
        sensors, exp, _, _ = _load(d)
        assert len(sensors) == len(exp) == meta["n_sensors"]
        assert meta["verification"]["status"] == "PASS", d.name


PARAMS = [pytest.param(d, id=d.name) for d in CASES]


@pytest.mark.parametrize("case", PARAMS)
def test_case_at_default_settings(case):
    """daylum.drivers.irradiance with default settings is within each sensor's tolerance."""
    import daylum.drivers
    import daylum.scene
    sensors, exp, tol, labels = _load(case)
    res = daylum.drivers.irradiance(daylum.scene.load(case / "scene.rad"), sensors)
    assert np.all(np.isfinite(res.lux)) and np.all(res.lux >= 0)
    # at the default 1 % target error a 2 % tolerance is 2 standard errors: a sensor may
    # miss it by chance, but then not by 4 of its standard errors, nor with an error bar far
    # above the target
    bad = [
        f"{lab}: expected {e:.5g}, got {g:.5g} +- {se:.3g}"
        for lab, e, g, se, t in zip(labels, exp, res.lux, res.lux_stderr, tol)
        if abs(g - e) > t and (abs(g - e) > 4 * se or se > 0.02 * max(abs(e), 1.0))
    ]
    assert not bad, "; ".join(bad)
