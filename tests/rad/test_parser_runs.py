"""Parser: runs of primitives with the same argument counts, read column by column.

The records and error messages must be exactly those of the primitive-by-primitive loop; the
expected records are built here from the values written.
"""

import pytest

from daylum.errors import SceneError
from daylum.rad import Primitive, parse_text, tokens


def _scene(n_tri: int = 40, n_quad: int = 30):
    """Text and expected records: materials, a run of triangles, a run of quads (two
    alternating modifiers), brightfuncs with strings and integers, blank lines between."""
    lines = ["# header", "void plastic a 0 0 5 .5 .5 .5 0 0", "void plastic b",
             "0", "0", "5 .8 .8 .8 0 0"]
    recs = [Primitive("void", "plastic", "a", (), (), (.5, .5, .5, 0.0, 0.0), "r.rad", 2),
            Primitive("void", "plastic", "b", (), (), (.8, .8, .8, 0.0, 0.0), "r.rad", 3)]
    for i in range(n_tri):
        v = tuple(float(i + c) / 8 for c in range(9))
        lines += [f"a polygon t{i}", "0", "0", "9 " + " ".join(repr(x) for x in v[:3]),
                  " ".join(repr(x) for x in v[3:]), ""]
        recs.append(Primitive("a", "polygon", f"t{i}", (), (), v, "r.rad", len(lines) - 5))
    for i in range(n_quad):
        v = tuple(float(f"{-1e-3 * (i * 12 + c):.6e}") for c in range(12))
        m = "ab"[i % 2]
        lines += [f"{m} polygon q{i} 0 0 12 " + " ".join(f"{x:.6e}" for x in v)]
        recs.append(Primitive(m, "polygon", f"q{i}", (), (), v, "r.rad", len(lines)))
    for i in range(20):
        lines += [f"void brightfunc f{i} 2 fn{i} f.cal 1 {i} 1 {i}.25"]
        recs.append(Primitive("void", "brightfunc", f"f{i}", (f"fn{i}", "f.cal"), (i,),
                              (i + 0.25,), "r.rad", len(lines)))
    return "\n".join(lines) + "\n", recs


def _one_by_one(monkeypatch):
    monkeypatch.setattr(tokens, "RUN_MIN", 10**9)


def test_runs_give_the_records_written():
    text, expected = _scene()
    recs = parse_text(text, "r.rad")
    assert recs == expected
    assert all(type(r) is Primitive for r in recs)
    assert all(isinstance(x, float) for r in recs for x in r.rargs)


def test_runs_give_the_records_of_the_primitive_loop(monkeypatch):
    text, _ = _scene(300, 200)
    fast = parse_text(text, "r.rad")
    _one_by_one(monkeypatch)
    assert parse_text(text, "r.rad") == fast


def test_runs_across_piece_boundaries(monkeypatch):
    from daylum.rad import parser

    text, expected = _scene(200, 100)
    monkeypatch.setattr(parser, "PIECE", 1500)
    assert parse_text(text, "r.rad") == expected


def test_modifier_and_type_words_are_shared():
    text, _ = _scene()
    recs = parse_text(text, "r.rad")
    polys = [r for r in recs if r.type == "polygon"]
    assert len({id(r.type) for r in polys}) == 1
    assert len({id(r.modifier) for r in polys}) == 2


@pytest.mark.parametrize("bad, message", [
    ("x1", "polygon 'q{k}': real argument 'x1' is not a number"),
    ("nan", "polygon 'q{k}': real argument 'nan' is not a finite number"),
    ("1e999", "polygon 'q{k}': real argument '1e999' is not a finite number"),
    ("-inf", "polygon 'q{k}': real argument '-inf' is not a finite number"),
])
def test_a_bad_number_inside_a_run_is_reported_at_its_primitive(monkeypatch, bad, message):
    text, expected = _scene()
    k = 23  # a quad in the middle of the quads' run
    rec = next(r for r in expected if r.id == f"q{k}")
    rows = text.split("\n")
    rows[rec.line - 1] = rows[rec.line - 1].replace(f"{rec.rargs[5]:.6e}", bad)
    broken = "\n".join(rows)
    with pytest.raises(SceneError) as e:
        parse_text(broken, "r.rad")
    assert str(e.value) == f"r.rad:{rec.line}: " + message.format(k=k)
    _one_by_one(monkeypatch)
    with pytest.raises(SceneError) as e2:
        parse_text(broken, "r.rad")
    assert str(e2.value) == str(e.value)


def test_a_bad_integer_inside_a_run_is_reported_at_its_primitive():
    text, expected = _scene()
    rec = next(r for r in expected if r.id == "f17")
    broken = text.replace("f17 2 fn17 f.cal 1 17 ", "f17 2 fn17 f.cal 1 1.5 ")
    with pytest.raises(SceneError) as e:
        parse_text(broken, "r.rad")
    assert str(e.value) == (f"r.rad:{rec.line}: brightfunc 'f17': integer arguments must be "
                            "whole numbers, got '1.5'")


def test_a_count_that_breaks_a_run_is_reported_at_its_primitive():
    text, expected = _scene()
    rec = next(r for r in expected if r.id == "q11")
    broken = text.replace("q11 0 0 12 ", "q11 0 0 -12 ")
    with pytest.raises(SceneError) as e:
        parse_text(broken, "r.rad")
    assert str(e.value) == (f"r.rad:{rec.line}: polygon 'q11': negative number of real "
                            "arguments (-12)")


def test_aliases_between_runs_keep_their_place():
    rows = [f"void plastic m{i} 0 0 3 1 2 3" for i in range(60)]
    rows[20] = "m1 alias m20 m1"
    rows[41] = "inherit alias m41 m2 m2 alias m41b m41"
    recs = parse_text("\n".join(rows) + "\n", "r.rad")
    assert [(r.type, r.id, r.line) for r in recs[19:23]] == [
        ("plastic", "m19", 20), ("alias", "m20", 21), ("plastic", "m21", 22),
        ("plastic", "m22", 23)]
    assert [(r.type, r.id, r.line) for r in recs[40:44]] == [
        ("plastic", "m40", 41), ("alias", "m41", 42), ("alias", "m41b", 42),
        ("plastic", "m42", 43)]
    assert recs[20].reference == "m1" and recs[42].modifier == "m2"
    assert all(r.rargs == (1.0, 2.0, 3.0) for r in recs if r.type == "plastic")
