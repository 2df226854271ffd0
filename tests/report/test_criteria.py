"""Criteria files: every shipped file loads; bad files give file:line or key errors."""

from __future__ import annotations

import json

import pytest

from daylum.errors import DataError, UsageError
from daylum.report.criteria import load_criteria, shipped


def test_shipped_criteria_load_with_their_targets():
    names = shipped()
    for n in ("en12464-1", "en17037", "en17037-df", "leed-v4.1-daylight", "breeam-hea01"):
        assert n in names
    c = load_criteria("en12464-1")
    w = c.targets["office-writing"]
    assert [(r.figure, r.op, r.value) for r in w.rules] == [("mean", ">=", 500), ("u0", ">=",
                                                                                 0.6)]
    assert "Offices" in w.ref
    assert load_criteria("en12464-1", {"maintenance_factor": 0.8}).targets[
        "office-writing"].rules[0].value == pytest.approx(625)
    e = load_criteria("en17037")
    assert [t.level for t in e.targets.values()] == [1, 2, 3]
    assert e.targets["medium"].rules[1].threshold == 300
    df = load_criteria("en17037-df", {"ev_d": 15000})
    assert df.targets["minimum"].rules[0].threshold == pytest.approx(2.0)
    leed = load_criteria("leed-v4.1-daylight")
    r = leed.targets["one-point"].rules[0]
    assert (r.low, r.high, r.value) == (300, 3000, 0.55)
    assert load_criteria("breeam-hea01").targets["office"].rules[0].quantity == \
        "daylight_factor"


def test_df_method_needs_the_site_illuminance():
    with pytest.raises(DataError, match="ev_d.*--param ev_d="):
        load_criteria("en17037-df")


def test_unknown_name_lists_the_shipped_files():
    with pytest.raises(UsageError, match="en12464-1"):
        load_criteria("no-such-standard")


GOOD = """schema = 1
name = "Our office standard"
[targets.desk]
title = "desks"
[[targets.desk.rules]]
figure = "share_above"
threshold = 400
op = ">="
value = 0.8
"""


def test_user_file_toml_and_json(tmp_path):
    f = tmp_path / "ours.toml"
    f.write_text(GOOD)
    c = load_criteria(str(f))
    rule = c.targets["desk"].rules[0]
    assert rule.text == "E >= 400 lx on >= 80 % of the area"
    j = tmp_path / "ours.json"
    j.write_text(json.dumps({"schema": 1, "name": "J", "targets": {"t": {"rules": [
        {"figure": "mean", "op": ">=", "value": 300}]}}}))
    assert load_criteria(str(j)).targets["t"].rules[0].value == 300


@pytest.mark.parametrize("edit, words, line", [
    (lambda s: s.replace('op = ">="', 'op = "=>"'), "targets.desk.rules[1].op: must be one of",
     None),
    (lambda s: s.replace("threshold = 400\n", ""), "needs 'threshold'", None),
    (lambda s: s.replace("value = 0.8", "value = 80"), "fraction 0..1", None),
    (lambda s: s.replace('figure = "share_above"', 'figure = "average"'),
     "figure: must be one of", None),
    (lambda s: s.replace('title = "desks"', 'titel = "desks"'), "unknown key 'titel'", None),
    (lambda s: s.replace("schema = 1", "schema = 2"), "schema: must be 1", None),
    (lambda s: s.replace("value = 0.8", "value = 0.8 0.9"), "TOML", 9),
    (lambda s: s.replace("threshold = 400", 'threshold = "=400 * mf"'),
     "'mf' is not a parameter", None),
])
def test_bad_user_files(tmp_path, edit, words, line):
    f = tmp_path / "bad.toml"
    f.write_text(edit(GOOD))
    with pytest.raises(DataError) as e:
        load_criteria(str(f))
    assert words in str(e.value)
    assert e.value.file == str(f)
    assert e.value.line == line


def test_bad_json_names_the_line(tmp_path):
    f = tmp_path / "bad.json"
    f.write_text('{"schema": 1,\n "name": "x",\n "targets": {,}}\n')
    with pytest.raises(DataError) as e:
        load_criteria(str(f))
    assert e.value.line == 3


def test_parse_params_and_report_does_not_import_commands():
    """--param NAME=NUMBER is read in daylum.report (the command layer sits above it: no
    module of daylum/report imports daylum.commands)."""
    import ast
    from pathlib import Path

    import daylum.report
    from daylum.report.criteria import parse_params

    assert parse_params(["E_T=300", " x =1e3"]) == {"E_T": 300.0, "x": 1000.0}
    for bad in ("E_T", "=3", "E_T=high"):
        with pytest.raises(UsageError, match="expected NAME=NUMBER"):
            parse_params([bad])
    for f in Path(daylum.report.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            assert not any(n.startswith("daylum.commands") for n in names), f
