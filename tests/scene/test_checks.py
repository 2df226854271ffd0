"""Warnings, bounding boxes (closed forms and real getbbox) and --explain."""

from pathlib import Path

import numpy as np
import pytest

from daylum.scene import load, load_text
from daylum.scene.checks import explain, scene_bounds

MAT = "void plastic m 0 0 5 .5 .5 .5 0 0\n"


def _warnings(sc) -> str:
    return "\n".join(str(w) for w in sc.warnings)


def test_unused_modifier_warning_but_alias_and_mixture_use_counts():
    sc = load_text(MAT + "void plastic spare 0 0 5 .5 .5 .5 0 0\n"
                   "void plastic orig 0 0 5 .5 .5 .5 0 0\nvoid alias al orig\n"
                   "void plastic fg 0 0 5 1 1 1 0 0\nvoid mixfunc mx 4 fg m .5 . 0 0\n"
                   "al sphere a 0 0 4 0 0 0 1\nmx sphere b 0 0 4 0 0 0 1\n", "u.rad")
    w = _warnings(sc)
    assert "u.rad:2: plastic 'spare' is defined but never used" in w
    assert "'orig'" not in w and "'fg'" not in w and "'m'" not in w


def test_degenerate_and_nonplanar_polygons():
    sc = load_text(MAT + "m polygon flat 0 0 12 0 0 0 1 0 0 1 1 0 0 1 0\n"
                   "m polygon line 0 0 9 0 0 0 1 0 0 2 0 0\n"
                   "m polygon bent 0 0 12 0 0 0 1 0 0 1 1 0.1 0 1 0\n", "p.rad")
    w = _warnings(sc)
    assert "p.rad:3: polygon 'line' is degenerate" in w
    assert "p.rad:4: polygon 'bent' is not planar" in w
    assert "'flat'" not in w


def test_surface_without_material_and_void_surface():
    sc = load_text("void brightfunc pat 2 1 . 0 0\npat sphere s 0 0 4 0 0 0 1\n"
                   "void sphere v 0 0 4 0 0 0 1\n", "n.rad")
    w = _warnings(sc)
    assert "n.rad:2: sphere 's': its modifier chain (brightfunc 'pat' -> void) has no material" in w
    assert "n.rad:3: sphere 'v' has modifier void" in w


def test_file_instanced_once_warning(tmp_path: Path):
    (tmp_path / "c.rad").write_text(MAT + "m sphere s 0 0 4 0 0 0 1\n")
    (tmp_path / "r.rad").write_text("void instance x 1 c.rad 0 0\n")
    assert "instanced only once" in _warnings(load(tmp_path / "r.rad"))


def test_bounds_closed_forms():
    """sphere: centre +- r; cylinder along x: x0..x1 and +-r across; ring with normal z:
    centre +- r1 in x and y, flat in z; a rotated instance: its box corners rotated."""
    sc = load_text(MAT + "m sphere s 0 0 4 1 2 3 0.5\n"
                   "m cylinder c 0 0 7 -2 0 0 4 0 0 0.25\n"
                   "m ring r 0 0 8 0 0 5 0 0 1 0.1 2\n")
    lo, hi = scene_bounds(sc)
    assert np.allclose(lo, [-2, -2, -0.25]) and np.allclose(hi, [4, 2.5, 5])


def test_bounds_of_rotated_instance(tmp_path: Path):
    (tmp_path / "c.rad").write_text(MAT + "m polygon p 0 0 12 0 0 0 2 0 0 2 1 0 0 1 0\n")
    (tmp_path / "r.rad").write_text("void instance a 3 c.rad -rz 90 0 0\n"
                                    "void instance b 5 c.rad -t 10 0 0 0 0\n")
    lo, hi = scene_bounds(load(tmp_path / "r.rad"))
    assert np.allclose(lo, [-1, 0, 0]) and np.allclose(hi, [12, 2, 0])


@pytest.mark.radiance
def test_bounds_match_getbbox(tmp_path: Path, radiance):
    text = (MAT + "m sphere s 0 0 4 1 2 3 0.5\n"
            "m cone c 0 0 8 0 0 0 1 2 2 0.5 0.1\n"
            "m cup cu 0 0 8 3 0 0 3 0 -2 0.3 0.6\n"
            "m ring r 0 0 8 -1 -1 -1 0.3 0.4 0.5 0 0.7\n"
            "m tube t 0 0 7 5 5 5 6 7 5 0.2\n"
            "m polygon p 0 0 12 -3 0 0 -2 0 0 -2 1 4 -3 1 4\n")
    (tmp_path / "s.rad").write_text(text)
    out = radiance("getbbox", "-h", "s.rad", cwd=tmp_path).split()
    ref = np.array([float(v) for v in out])
    lo, hi = scene_bounds(load(tmp_path / "s.rad"))
    assert np.allclose(lo, ref[0::2], atol=1e-4) and np.allclose(hi, ref[1::2], atol=1e-4)


def test_explain_lists_unused_modifiers_files_and_glow_rules(tmp_path: Path):
    (tmp_path / "f.cal").write_text("v = 1;\n")
    (tmp_path / "s.rad").write_text(
        MAT + "void brightfunc unused 2 v f.cal 0 0\n"
        "void glow g0 0 0 4 1 1 1 0\nvoid glow gneg 0 0 4 1 1 1 -1\n"
        "g0 sphere a 0 0 4 0 0 0 1\ngneg sphere b 0 0 4 0 0 0 1\nm sphere c 0 0 4 0 0 0 1\n")
    text = "\n".join(explain(load(tmp_path / "s.rad")))
    assert "brightfunc 'unused' is left out" in text
    assert f"{tmp_path / 'f.cal'}: never compiled" in text
    assert "glow 'g0' has maxrad 0" in text and "glow 'gneg' has maxrad < 0" in text


def test_explain_does_not_list_a_sky_glow_with_maxrad_0():
    """A glow on a distant source (a gensky sky) is sampled as a sky map: not left out."""
    sc = load_text("void glow sky 0 0 4 1 1 1 0\nsky source s 0 0 4 0 0 1 180\n")
    assert explain(sc) == []


def test_sub_scene_modifier_warnings_hidden_when_every_instance_replaces_them(tmp_path: Path):
    from daylum.scene.summary import summary_lines

    (tmp_path / "c.rad").write_text("void plastic own 0 0 5 .5 .5 .5 0 0\n"
                                    "void sphere s 0 0 4 0 0 0 1\n")
    (tmp_path / "r.rad").write_text(MAT + "m instance a 1 c.rad 0 0\nm instance b 1 c.rad 0 0\n")
    text = "\n".join(summary_lines(load(tmp_path / "r.rad")))
    assert "warnings: none" in text
    (tmp_path / "r.rad").write_text(MAT + "m instance a 1 c.rad 0 0\nvoid instance b 1 c.rad 0 0\n")
    text = "\n".join(summary_lines(load(tmp_path / "r.rad")))
    assert "plastic 'own' is defined but never used" in text and "modifier void" in text


def test_explain_light_on_a_cone_is_daylum_only():
    sc = load_text("void light l 0 0 3 10 10 10\nl cone c 0 0 8 0 0 0 0 0 1 1 0.5\n"
                   "l sphere s 0 0 4 0 0 0 1\nl bubble b 0 0 4 0 0 0 5\n", "c.rad")
    text = "\n".join(explain(sc))
    assert "c.rad:2: cone 'c' (light) is sampled as a light source by daylum; real Radiance " \
        "refuses" in text
    assert "c.rad:4: bubble 'b' (light) is not sampled as a light source" in text
    assert "sphere 's'" not in text


PANEL_OBJ = ("v -0.5 -0.5 1\nv 0.5 -0.5 1\nv 0.5 0.5 1\nv -0.5 0.5 1\n"
             "v 2 -0.5 1\nv 3 -0.5 1\nv 3 0.5 1\n")
LAMP_MESH = "void light lamp 0 0 3 10 10 10\nvoid mesh panel 1 panel.obj 0 0\n"


def test_void_mesh_bound_by_usemtl_is_neither_invisible_nor_unused(tmp_path: Path):
    # Radiance's own mesh test scene: a void mesh whose faces carry their materials
    (tmp_path / "panel.obj").write_text(PANEL_OBJ + "usemtl lamp\nf 1 4 3 2\n")
    (tmp_path / "s.rad").write_text(LAMP_MESH)
    assert _warnings(load(tmp_path / "s.rad")) == ""


def test_void_mesh_with_an_unbound_group_still_warns(tmp_path: Path):
    (tmp_path / "panel.obj").write_text(PANEL_OBJ + "f 5 6 7\nusemtl lamp\nf 1 4 3 2\n")
    (tmp_path / "s.rad").write_text(LAMP_MESH)
    w = _warnings(load(tmp_path / "s.rad"))
    assert "s.rad:2: mesh 'panel' has modifier void: it is invisible" in w
    assert "never used" not in w


def test_void_mesh_floor_reflects_as_in_rtrace(tmp_path: Path, radiance):
    """The usemtl-bound material of a void mesh is traced: a 10 m grey floor (mesh) under a
    sphere lamp, a sensor 1 m up facing down; rtrace on the obj2mesh file of the same .obj."""
    import daylum.drivers
    (tmp_path / "floor.obj").write_text("v -5 -5 0\nv 5 -5 0\nv 5 5 0\nv -5 5 0\n"
                                        "usemtl grey\nf 1 2 3 4\n")
    lamp = "void light lamp 0 0 3 100 100 100\nlamp sphere bulb 0 0 4 0 0 2 0.1\n"
    grey = "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
    (tmp_path / "s.rad").write_text(lamp + grey + "void mesh floor 1 floor.obj 0 0\n")
    (tmp_path / "m.mat").write_text(grey)
    radiance("obj2mesh", "-a", "m.mat", "floor.obj", "floor.rtm", cwd=tmp_path)
    (tmp_path / "r.rad").write_text(lamp + grey + "void mesh floor 1 floor.rtm 0 0\n")
    (tmp_path / "r.oct").write_bytes(radiance("oconv", "r.rad", cwd=tmp_path, text=False))
    ref = radiance("rtrace", "-h", "-I", "-ab", "1", "-ad", "4096", "-as", "0", "-aa", "0",
                   "r.oct", input="0 0 1 0 0 -1\n" * 4, cwd=tmp_path).split()
    rgb = np.array([float(v) for v in ref]).reshape(4, 3)
    lux = 179 * rgb @ np.array([0.265, 0.67, 0.065])
    res = daylum.drivers.irradiance(load(tmp_path / "s.rad"),
                                  np.array([[0.0, 0, 1, 0, 0, -1]]), samples=1024)
    assert _warnings(load(tmp_path / "s.rad")) == ""
    assert lux.mean() > 10  # the floor is seen lit (zero if the mesh were void)
    err = np.hypot(4 * res.lux_stderr[0], 4 * lux.std(ddof=1) / 2)
    assert abs(res.lux[0] - lux.mean()) < err + 0.01 * lux.mean(), (res.lux[0], lux)
