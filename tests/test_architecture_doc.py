"""docs/architecture.md's table of where each type lives matches the code's tables (the
registry's family/impl, the geometry build steps, the light shapes)."""

from __future__ import annotations

import re
from pathlib import Path

from daylum.geometry.steps import STEPS
from daylum.lights.shapes import SHAPES
from daylum.scene.registry import TYPES

DOC = Path(__file__).resolve().parents[1] / "docs" / "architecture.md"


def _section(title: str) -> str:
    text = DOC.read_text()
    start = text.index(title)
    end = text.find("\n## ", start + len(title))
    return text[start:end if end >= 0 else None]


def _expected() -> set[tuple[str, str]]:
    out = set()
    for name, spec in TYPES.items():
        if spec.role == "instance":
            out.add((name, "daylum.geometry.build"))
        elif spec.role == "surface":
            step = STEPS[name]
            out.add((name, "daylum.lights.distant" if step is None
                     else f"daylum.geometry.steps.{step.__name__}"))
        elif spec.role == "material":
            out.add((name, spec.family))
        else:
            out.add((name, spec.impl.replace(":", ".")))
            if spec.family:
                out.add((name, spec.family))
    return out


def test_type_table_matches_the_registry():
    rows = re.findall(r"^\| `([\w.]+)` \| ([\w, ]+) \|", _section("## Where each Radiance type"),
                      re.M)
    documented = {(t.strip(), mod) for mod, types in rows for t in types.split(",")}
    assert documented == _expected(), (documented ^ _expected())


def test_every_light_shape_is_named():
    text = _section("## Where each Radiance type")
    for shape in SHAPES:
        assert re.search(rf"\b{shape}\b", text.split("Light-emitting shapes")[1]), shape
