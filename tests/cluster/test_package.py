"""The scene as resolved files keyed by content hash, and its rebuild elsewhere (no cluster)."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from daylum.errors import DaylumError
from tests.cluster.conftest import room_sensors


def test_package_lists_every_resolved_file(room):
    """Scene files, the !xform'd file, the instance file, the .cal file and daylum's own
    skybright.cal (named by !gensky output) all travel; the key is a content hash."""
    import daylum.scene
    from daylum.cluster.package import pack

    scene = daylum.scene.load(room)
    pkg = pack(scene, [room])
    names = {n.rsplit("/", 1)[-1] for n, _ in pkg.files}
    assert names == {"room.rad", "chair.rad", "table.rad", "stripes.cal", "skybright.cal"}
    assert pkg.counts == (len(scene.surfaces), len(scene.modifiers), len(scene.instances))
    same = pack(daylum.scene.load(room), [room])
    assert same.key == pkg.key
    (room.parent / "stripes.cal").write_text((room.parent / "stripes.cal").read_text() + "\n")
    changed = pack(daylum.scene.load(room), [room])
    assert changed.key != pkg.key


def test_rebuild_without_the_original_files(room, tmp_path):
    """The package alone rebuilds the scene after the original folder is gone, and the
    rebuilt scene gives the same numbers bit for bit."""
    import daylum.drivers
    import daylum.scene
    from daylum.cluster.package import pack, rebuild

    scene = daylum.scene.load(room)
    pkg = pack(scene, [room])
    s = room_sensors(3)
    a = daylum.drivers.irradiance(scene, s, samples=16, bounces=1, workers=1, seed=5,
                                target_error=0)
    shutil.rmtree(room.parent)
    other = rebuild(pkg, tmp_path / "elsewhere")
    assert all(str(p).startswith(str(tmp_path / "elsewhere")) for p in other.files)
    b = daylum.drivers.irradiance(other, s, samples=16, bounces=1, workers=1, seed=5,
                                target_error=0)
    assert np.array_equal(a.rgb, b.rgb)


def test_rebuild_refuses_files_outside_the_package(tmp_path):
    """A scene that names a file by absolute path would read the worker's own file system:
    the rebuild says so instead of silently using another file."""
    import daylum.scene
    from daylum.cluster.package import pack, rebuild

    cal = tmp_path / "abs.cal"
    cal.write_text("b = 1;\n")
    main = tmp_path / "s" / "main.rad"
    main.parent.mkdir()
    main.write_text(f"void brightfunc p 2 b {cal} 0 0\np plastic m 0 0 5 .5 .5 .5 0 0\n"
                    "m sphere ball 0 0 4 0 0 0 1\n")
    pkg = pack(daylum.scene.load(main), [main])
    with pytest.raises(DaylumError, match="outside the files sent"):
        rebuild(pkg, tmp_path / "w")


def test_other_versions_on_a_worker_are_refused(room, tmp_path):
    """Bit-identical numbers need the same numpy/embreex/daylum/Python on workers."""
    import daylum.scene
    from daylum.cluster.package import pack, rebuild

    pkg = pack(daylum.scene.load(room), [room])
    pkg.software["numpy"] = "0.0.1"
    with pytest.raises(DaylumError, match="numpy"):
        rebuild(pkg, tmp_path / "w")


def test_damaged_contents_are_detected(room, tmp_path):
    import zlib

    import daylum.scene
    from daylum.cluster.package import pack, rebuild

    pkg = pack(daylum.scene.load(room), [room])
    h = next(iter(pkg.blobs))
    pkg.blobs[h] = zlib.compress(b"void plastic x 0 0 5 1 1 1 0 0\n")
    with pytest.raises(DaylumError, match="damaged"):
        rebuild(pkg, tmp_path / "w")
