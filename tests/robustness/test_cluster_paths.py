"""Cluster packages resolve names as the OS does (daylum.cluster.package): symlinked folders,
argument files, comment-only files, names with ':', and a writer confined to its folder.
No dask cluster is needed: the package is rebuilt in another folder, as a worker does."""

from __future__ import annotations

import os
import shutil
from dataclasses import replace

import numpy as np
import pytest

from daylum.errors import DaylumError

LAMP = "void light bright 0 0 3 100 100 100\nbright sphere bulb 0 0 4 0 0 2.5 0.1\n"
BRIGHT = "void plastic white 0 0 5 .7 .7 .7 0 0\n" \
         "white polygon floor 0 0 12 -2 -2 0  2 -2 0  2 2 0  -2 2 0\n"
DARK = BRIGHT.replace(".7 .7 .7", ".05 .05 .05")
SENSORS = np.array([[0, 0, 2, 0, 0, -1], [1, 0, 2, 0, 0, -1]], float)


def _same_numbers(scene, other):
    import daylum.drivers
    kw = dict(samples=32, bounces=1, workers=1, seed=3, target_error=0)
    a = daylum.drivers.irradiance(scene, SENSORS, **kw)
    b = daylum.drivers.irradiance(other, SENSORS, **kw)
    return np.array_equal(a.rgb, b.rgb)


def _pack_and_rebuild(paths, tmp_path, remove=()):
    import daylum.scene
    from daylum.cluster.package import pack, rebuild

    scene = daylum.scene.load(*paths)
    pkg = pack(scene, paths)
    for d in remove:
        shutil.rmtree(d)
    return scene, pkg, rebuild(pkg, tmp_path / "worker")


def test_symlinked_folder_and_dotdot(tmp_path):
    """site/link -> real/a; link/s.rad names ../c/floor.rad: the OS reads real/c/floor.rad
    (bright), a lexical normalisation would read site/c/floor.rad (dark)."""
    real, site = tmp_path / "real", tmp_path / "site"
    (real / "a").mkdir(parents=True)
    (real / "c").mkdir()
    (site / "c").mkdir(parents=True)
    (real / "c" / "floor.rad").write_text(BRIGHT)
    (site / "c" / "floor.rad").write_text(DARK)
    (site / "link").symlink_to(real / "a")
    (real / "a" / "s.rad").write_text(LAMP + "!xform ../c/floor.rad\n")
    scene, pkg, other = _pack_and_rebuild([str(site / "link" / "s.rad")], tmp_path)
    assert _same_numbers(scene, other)
    assert any(n.endswith("real/c/floor.rad") for n, _ in pkg.files)
    assert not any(n.endswith("site/c/floor.rad") for n, _ in pkg.files)


def test_argument_files_comment_files_and_colons(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    (src / "a:b.rad").write_text(BRIGHT)
    (src / "a_b.rad").write_text(DARK)  # the name ':' was turned into
    (src / "notes.rad").write_text("# only a comment\n")
    (src / "args.txt").write_text("-t 0 0 0\n")
    (src / "s.rad").write_text(LAMP + "!xform -f args.txt a:b.rad\n!xform notes.rad\n")
    scene, pkg, other = _pack_and_rebuild([str(src / "s.rad")], tmp_path, remove=[src])
    names = {os.path.basename(n) for n, _ in pkg.files}
    assert {"args.txt", "notes.rad", "a:b.rad"} <= names and "a_b.rad" not in names
    assert _same_numbers(scene, other)


@pytest.mark.parametrize("bad", ["/../../escape.txt", "relative.txt", "/a/../../x"])
def test_worker_writer_stays_in_its_folder(tmp_path, bad):
    import daylum.scene
    from daylum.cluster.package import pack, write_files

    (tmp_path / "s.rad").write_text(BRIGHT)
    pkg = pack(daylum.scene.load(tmp_path / "s.rad"), [str(tmp_path / "s.rad")])
    h = pkg.files[0][1]
    with pytest.raises(DaylumError, match="outside its folder"):
        write_files(replace(pkg, files=((bad, h),)), tmp_path / "w")
    with pytest.raises(DaylumError, match="outside its folder"):
        write_files(replace(pkg, files=(), links=(("/x/l", bad),)), tmp_path / "w2")
    assert not (tmp_path.parent / "escape.txt").exists()
