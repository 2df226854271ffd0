"""XML BSDF data forms, and the clear errors for what daylum does not trace.

BSDF and aBSDF with Klems matrices are traced (``daylum.materials.klems``, peak extraction
for aBSDF in ``klems_peak``); XML files with tensor-tree data are refused with one error
naming file:line and the data form the file holds. See docs/modifiers.md.
"""

from __future__ import annotations

from daylum.modifiers.base import fail, file_arg


def data_form(path) -> str:
    """'Klems matrices (<basis>)', 'tensor tree' or 'unknown' for a BSDF XML file."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as err:
        return f"unreadable ({err})"
    bases = set()
    tree = False
    for el in root.iter():
        tag = el.tag.rsplit("}", 1)[-1]
        if tag in ("ColumnAngleBasis", "RowAngleBasis") and el.text:
            bases.add(el.text.strip())
        if tag == "ScatteringData" and el.text and "{" in el.text:
            tree = True
        if tag == "AngleBasisName" and el.text and "TensorTree" in el.text:
            tree = True
    if tree:
        return "tensor tree"
    if bases:
        return "Klems matrices (" + ", ".join(sorted(bases)) + ")"
    return "unknown"


def refuse(mod):
    """Raise the SceneError for an XML BSDF material or WGMDfunc."""
    t = mod.prim.type
    if t == "WGMDfunc":
        raise fail(mod, "WGMDfunc is not supported yet")
    path = file_arg(mod, 0)
    raise fail(mod, f"{t} with this XML data is not supported yet (Klems matrices are); "
                    f"{path} holds {data_form(path)} data")
