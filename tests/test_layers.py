"""The package layers hold (import-linter's contract in pyproject.toml), and no module imports
another in a loop at module level."""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_layers_contract_is_kept():
    exe = shutil.which("lint-imports") or str(Path(sys.executable).parent / "lint-imports")
    if not Path(exe).exists():
        pytest.skip("import-linter is not installed (pip install -e '.[test]')")
    r = subprocess.run([exe, "--config", str(ROOT / "pyproject.toml")], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-2000:]


def _module_imports() -> dict[str, set[str]]:
    """daylum module -> the daylum modules it imports at module level."""
    mods = {}
    for p in (ROOT / "daylum").rglob("*.py"):
        name = ".".join(p.relative_to(ROOT).with_suffix("").parts)
        pkg = name if p.name == "__init__.py" else name.rsplit(".", 1)[0]
        name = name.removesuffix(".__init__")
        deps = set()
        for node in ast.parse(p.read_text()).body:
            if isinstance(node, ast.Import):
                deps |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    parts = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                    base = ".".join(parts + ([node.module] if node.module else []))
                deps.add(base)
                deps |= {f"{base}.{a.name}" for a in node.names}
        mods[name] = deps
    # a package's own __init__ runs before its modules: edges to an enclosing package are not
    # loops (a name imported from a submodule counts as that submodule)
    return {m: {d for d in deps if d in mods and d != m and not m.startswith(d + ".")}
            for m, deps in mods.items()}


def test_no_module_level_import_loops():
    graph = _module_imports()
    assert len(graph) > 100
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                pytest.fail("import loop: " + " -> ".join(stack[stack.index(d):] + [d]))
            if d not in state:
                visit(d)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m)
