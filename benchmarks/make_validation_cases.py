#!/usr/bin/env python3
"""Write the CIE 171-style validation cases under scenes/validation/ from their closed forms.

Each case folder gets scene.rad, grid.pts, expected.tsv (id label expected_lux rel_tol
abs_tol_lux basis), case.toml and README.md in the format of the acceptance harness
(shared/validation/run_validation.py beside the repository). Each case is one module of
benchmarks/validation_cases/ (its scene text and expected values); the expected values come
from the closed forms and exact quadratures of tests/support/closed_forms.py (shared with the
tests) or from the radiosity solution of benchmarks/radiosity.py, stated per sensor in the
``basis`` column, never from a run of daylum or Radiance. This script writes the files. An
existing ``[verification]`` block (written by ``run_validation.py --radiance --record``) and
the Radiance line of README.md are kept when the case is rewritten.

    python benchmarks/make_validation_cases.py            # writes scenes/validation/*
    python benchmarks/make_validation_cases.py --check    # only checks the quadratures
"""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # repository root: tests.support.closed_forms
from validation_cases import CASES  # noqa: E402

OUT = ROOT / "scenes" / "validation"


def _toml_str(s):
    return '"""\n' + s.strip() + '\n"""'


def write_case(c, root=OUT):
    d = root / c["name"]
    d.mkdir(parents=True, exist_ok=True)
    scene = (
        f"# daylum validation case {c['name']}: {c['title']}\n"
        "# self-contained: no '!' commands (written by benchmarks/make_validation_cases.py)\n\n"
        + c["scene"]
    )
    (d / "scene.rad").write_text(scene)
    (d / "grid.pts").write_text(
        "".join("%.10g %.10g %.10g %.10g %.10g %.10g\n" % (*s["p"], *s["n"]) for s in c["sensors"])
    )
    rows = ["id\tlabel\texpected_lux\trel_tol\tabs_tol_lux\tbasis"]
    for i, s in enumerate(c["sensors"], 1):
        rows.append(
            "%d\t%s\t%.6g\t%g\t%g\t%s" % (i, s["label"], s["lux"], s["rel"], s["abs"], s["basis"])
        )
    (d / "expected.tsv").write_text("\n".join(rows) + "\n")
    old = (d / "case.toml").read_text() if (d / "case.toml").exists() else ""
    ver = re.split(r"\n\[verification\]\n", old)
    toml = [
        f'name = "{c["name"]}"',
        f'title = "{c["title"]}"',
        "description = " + _toml_str(c["description"]),
        "expected_source = " + _toml_str(c["expected_source"]),
        f'tolerance = "{c["tolerance"]}"',
        "features = [%s]" % ", ".join('"%s"' % f for f in c["features"]),
        f"n_sensors = {len(c['sensors'])}",
        "",
        "[radiance]",
        "# verified high-quality settings used by run_validation.py --radiance",
        f'rtrace_opts = "{c["rtrace_opts"]}"',
        f"repeat = {c['repeat']}",
    ]
    if c.get("notes"):
        toml.append("notes = " + _toml_str(c["notes"]))
    text = "\n".join(toml) + "\n"
    if len(ver) > 1:
        text += "\n[verification]\n" + ver[1]
    (d / "case.toml").write_text(text)
    oldme = (d / "README.md").read_text() if (d / "README.md").exists() else ""
    m = re.search(r"\n\*\*Radiance verification:\*\*.*", oldme, re.S)
    me = (
        f"# {c['name']}: {c['title']}\n\n{c['description'].strip()}\n\n"
        f"**Expected values:** {c['expected_source'].strip()}\n\n**Tolerance:** {c['tolerance']}\n"
    )
    if c.get("notes"):
        me += f"\n**Radiance notes:** {c['notes'].strip()}\n"
    if m:
        me += m.group(0)
    (d / "README.md").write_text(me)
    return d


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="compute only, write nothing")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    for make in CASES:
        c = make()
        if not args.check:
            write_case(c, args.out)
        print(
            "%-28s %2d sensors  %s"
            % (c["name"], len(c["sensors"]), " ".join("%.5g" % s["lux"] for s in c["sensors"]))
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
