"""XML BSDF data daylum cannot trace (tensor trees, broken Klems files): one clear error."""

from __future__ import annotations

import pytest

KLEMS = """<?xml version="1.0"?>
<WindowElement xmlns="http://windows.lbl.gov"><Optical><Layer><WavelengthData>
<WavelengthDataBlock><WavelengthDataDirection>Transmission Front</WavelengthDataDirection>
<ColumnAngleBasis>LBNL/Klems Full</ColumnAngleBasis><RowAngleBasis>LBNL/Klems Full
</RowAngleBasis><ScatteringData>0.1 0.2</ScatteringData></WavelengthDataBlock>
</WavelengthData></Layer></Optical></WindowElement>
"""
TREE = KLEMS.replace("LBNL/Klems Full", "LBNL/TensorTree").replace("0.1 0.2", "{ 0.1 0.2 }")


@pytest.mark.parametrize("head, xml, form", [
    ("void BSDF win 6 0 w.xml 0 0 1 .", KLEMS, "no Klems 'Visible' scattering data found"),
    ("void BSDF win 6 0 w.xml 0 0 1 .", TREE, "holds tensor tree data"),
    ("void aBSDF win 5 w.xml 0 0 1 .", TREE, "holds tensor tree data")])
def test_bsdf_material_error(tmp_path, head, xml, form):
    import daylum.scene
    from daylum.errors import SceneError
    from daylum.trace.integrator import Context

    (tmp_path / "w.xml").write_text(xml)
    (tmp_path / "s.rad").write_text(
        head + "\n0\n0\n"
        "win polygon p 0 0 12 0 0 0 1 0 0 1 1 0 0 1 0\n")
    sc = daylum.scene.load(tmp_path / "s.rad")
    with pytest.raises(SceneError) as ei:
        Context(sc)
    msg = str(ei.value)
    assert "s.rad:1" in msg and "BSDF" in msg and form in msg, msg
