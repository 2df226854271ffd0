"""Compliance criteria files (TOML or JSON): reading, validating, finding them by name.

The schema is documented in docs/report.md ("Writing a criteria file"); the shipped files
are under reports/criteria/. A criteria file names a standard and holds targets (task areas,
levels or point thresholds); each target is a list of rules ``figure op value``.
"""

from __future__ import annotations

import ast
import json
import operator
import os
import re
from dataclasses import dataclass
from pathlib import Path

from daylum.errors import DataError, UsageError

FIGURE_NAMES = ("min", "mean", "max", "median", "u0", "min_max", "share_above", "share_below",
                "share_in_range")
OPS = {">=": operator.ge, "<=": operator.le, ">": operator.gt, "<": operator.lt}
QUANTITIES = ("illuminance", "daylight_factor")
_TOP_KEYS = {"schema", "name", "title", "source", "quantity", "evaluate", "note", "params",
             "targets", "annual"}
_TARGET_KEYS = {"title", "ref", "level", "note", "rules"}
_RULE_KEYS = {"figure", "op", "value", "threshold", "low", "high", "quantity", "text", "ref"}


@dataclass(frozen=True)
class Rule:
    """One requirement: ``figure [threshold|low..high] op value`` in ``quantity`` units.

    value, threshold, low, high : numbers (expressions of the file's params are evaluated).
    text : the rule as the standard words it (quoted in the verdict).
    """

    figure: str
    op: str
    value: float
    quantity: str
    text: str
    threshold: float | None = None
    low: float | None = None
    high: float | None = None
    ref: str = ""


@dataclass(frozen=True)
class Target:
    id: str
    title: str
    ref: str
    rules: tuple[Rule, ...]
    level: int | None = None
    note: str = ""


@dataclass(frozen=True)
class Criteria:
    name: str
    title: str
    source: str
    evaluate: str            # "one": the user picks a target; "all": every target is judged
    targets: dict[str, Target]
    params: dict[str, float]
    note: str
    file: str
    #: the share of the year the standard asks a level to hold for (e.g. "at least half of
    #: the daylight hours"); non-empty: a verdict on one sky is not the standard's verdict
    annual: str = ""


def criteria_dir() -> Path:
    """reports/criteria of this checkout (or $DAYLUM_REPORTS/criteria)."""
    root = os.environ.get("DAYLUM_REPORTS")
    base = Path(root) if root else Path(__file__).resolve().parents[2] / "reports"
    return base / "criteria"


def shipped() -> list[str]:
    """Names of the shipped criteria files (stems)."""
    d = criteria_dir()
    return sorted(p.stem for p in d.glob("*.toml")) + sorted(p.stem for p in d.glob("*.json"))


def find_criteria(name: str) -> Path:
    """A criteria file from a path or a shipped name (case-insensitive, '.toml' optional)."""
    p = Path(name)
    if p.suffix in (".toml", ".json") and p.is_file():
        return p
    d = criteria_dir()
    for cand in (d / f"{name}.toml", d / f"{name}.json", d / f"{name.lower()}.toml"):
        if cand.is_file():
            return cand
    raise UsageError(f"no criteria file {name!r}; shipped: {', '.join(shipped()) or 'none'} "
                     "(or give the path of your own .toml/.json file)")


def parse_params(items: list[str]) -> dict[str, float]:
    """``--param NAME=NUMBER`` options as a dict; UsageError on a malformed one."""
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            if not sep or not name.strip():
                raise ValueError
            out[name.strip()] = float(value)
        except ValueError:
            raise UsageError(f"--param {item!r}: expected NAME=NUMBER") from None
    return out


def _number(v, where: str, file: str, params: dict[str, float]) -> float:
    if isinstance(v, bool):
        raise DataError(f"{where}: expected a number, got {v!r}", file)
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, str) and v.startswith("="):
        return _evaluate(v[1:], where, file, params)
    raise DataError(f"{where}: expected a number or '=expression', got {v!r}", file)


def _evaluate(expr: str, where: str, file: str, params: dict[str, float]) -> float:
    """Arithmetic (+ - * / ** and parentheses) over numbers and the file's params."""
    ops = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}

    def ev(node):
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return float(node.value)
        if isinstance(node, ast.Name):
            if node.id not in params:
                raise DataError(f"{where}: '{node.id}' is not a parameter of this file "
                                f"(params: {', '.join(params) or 'none'}; set it with "
                                f"--param {node.id}=VALUE)", file)
            return float(params[node.id])
        if isinstance(node, ast.BinOp) and type(node.op) in ops:
            return ops[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            return -ev(node.operand)
        raise DataError(f"{where}: only numbers, parameters and + - * / are allowed in "
                        f"{expr!r}", file)

    try:
        return ev(ast.parse(expr.strip(), mode="eval"))
    except SyntaxError:
        raise DataError(f"{where}: cannot read the expression {expr!r}", file) from None
    except ZeroDivisionError:
        raise DataError(f"{where}: division by zero in {expr!r}", file) from None


def _unknown(d: dict, allowed: set[str], where: str, file: str) -> None:
    extra = sorted(set(d) - allowed)
    if extra:
        raise DataError(f"{where}: unknown key {extra[0]!r} (allowed: "
                        f"{', '.join(sorted(allowed))})", file)


def _parse_file(path: Path) -> dict:
    text = path.read_text()
    if path.suffix == ".json":
        try:
            return json.loads(text)
        except json.JSONDecodeError as err:
            raise DataError(err.msg, str(path), err.lineno) from None
    import tomllib

    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        m = re.search(r"\(at line (\d+), column \d+\)", str(err))
        msg = re.sub(r"\s*\(at line \d+, column \d+\)", "", str(err))
        raise DataError(f"TOML: {msg}", str(path), int(m.group(1)) if m else None) from None


def criteria_table(name: str, top_keys) -> tuple[str, dict]:
    """(file, table) of a criteria file (path or shipped name): a TOML table of the known
    top-level keys ``top_keys`` and schema 1, else DataError naming the file."""
    path = find_criteria(name)
    file = str(path)
    data = _parse_file(path)
    if not isinstance(data, dict):
        raise DataError("a criteria file is a table of keys", file)
    _unknown(data, top_keys, "top level", file)
    if data.get("schema") != 1:
        raise DataError("schema: must be 1 (the version of the criteria format)", file)
    return file, data


def read_targets(data: dict, file: str, target_keys, rule) -> dict[str, Target]:
    """The ``[targets.NAME]`` tables of a criteria table: each with known keys
    ``target_keys``, at least one rule (parsed by ``rule(table, where)`` -> Rule) and an
    optional whole-number level; DataError naming the key otherwise."""
    targets = {}
    if not isinstance(data.get("targets"), dict) or not data["targets"]:
        raise DataError("targets: needs at least one [targets.NAME] table", file)
    for tid, t in data["targets"].items():
        where = f"targets.{tid}"
        if not isinstance(t, dict):
            raise DataError(f"{where}: must be a table", file)
        _unknown(t, target_keys, where, file)
        rules = t.get("rules")
        if not isinstance(rules, list) or not rules:
            raise DataError(f"{where}.rules: needs at least one [[{where}.rules]]", file)
        parsed = tuple(rule(r, f"{where}.rules[{i + 1}]") for i, r in enumerate(rules))
        level = t.get("level")
        if level is not None and not isinstance(level, int):
            raise DataError(f"{where}.level: must be a whole number", file)
        targets[tid] = Target(tid, str(t.get("title", tid)), str(t.get("ref", "")), parsed,
                              level, str(t.get("note", "")))
    return targets


def load_criteria(name: str, params: dict[str, float] | None = None) -> Criteria:
    """Read and validate a criteria file (path or shipped name); ``params`` override its own."""
    file, data = criteria_table(name, _TOP_KEYS)
    for key in ("name", "targets"):
        if key not in data:
            raise DataError(f"missing key {key!r}", file)
    p = dict(data.get("params", {}))
    for k, v in p.items():
        p[k] = _number(v, f"params.{k}", file, {})
    p.update(params or {})
    quantity = data.get("quantity", "illuminance")
    if quantity not in QUANTITIES:
        raise DataError(f"quantity: must be one of {', '.join(QUANTITIES)}, got {quantity!r}",
                        file)
    evaluate = data.get("evaluate", "one")
    if evaluate not in ("one", "all"):
        raise DataError(f"evaluate: must be 'one' or 'all', got {evaluate!r}", file)
    targets = read_targets(data, file, _TARGET_KEYS,
                           lambda r, where: _rule(r, where, file, p, quantity))
    return Criteria(str(data["name"]), str(data.get("title", "")), str(data.get("source", "")),
                    evaluate, targets, p, str(data.get("note", "")), file,
                    str(data.get("annual", "")))


def _rule(r: dict, where: str, file: str, params: dict[str, float], quantity: str) -> Rule:
    if not isinstance(r, dict):
        raise DataError(f"{where}: must be a table", file)
    _unknown(r, _RULE_KEYS, where, file)
    fig = r.get("figure")
    if fig not in FIGURE_NAMES:
        raise DataError(f"{where}.figure: must be one of {', '.join(FIGURE_NAMES)}, got {fig!r}",
                        file)
    op = r.get("op")
    if op not in OPS:
        raise DataError(f"{where}.op: must be one of {', '.join(OPS)}, got {op!r}", file)
    if "value" not in r:
        raise DataError(f"{where}: missing key 'value'", file)
    q = r.get("quantity", quantity)
    if q not in QUANTITIES:
        raise DataError(f"{where}.quantity: must be one of {', '.join(QUANTITIES)}", file)
    kw = {}
    if fig in ("share_above", "share_below"):
        if "threshold" not in r:
            raise DataError(f"{where}: figure {fig} needs 'threshold'", file)
        kw["threshold"] = _number(r["threshold"], f"{where}.threshold", file, params)
    if fig == "share_in_range":
        for k in ("low", "high"):
            if k not in r:
                raise DataError(f"{where}: figure share_in_range needs 'low' and 'high'", file)
            kw[k] = _number(r[k], f"{where}.{k}", file, params)
        if kw["low"] > kw["high"]:
            raise DataError(f"{where}: low must not exceed high", file)
    value = _number(r["value"], f"{where}.value", file, params)
    if fig.startswith("share") and not 0 <= value <= 1:
        raise DataError(f"{where}.value: a share of area is a fraction 0..1, got {value:g}",
                        file)
    text = str(r.get("text") or _default_text(fig, op, value, q, kw))
    return Rule(fig, op, value, q, text, ref=str(r.get("ref", "")), **kw)


def _default_text(fig: str, op: str, value: float, q: str, kw: dict) -> str:
    unit = "%" if q == "daylight_factor" else "lx"
    sym = "D" if q == "daylight_factor" else "E"
    if fig == "share_above":
        return f"{sym} >= {kw['threshold']:g} {unit} on {op} {100 * value:g} % of the area"
    if fig == "share_below":
        return f"{sym} < {kw['threshold']:g} {unit} on {op} {100 * value:g} % of the area"
    if fig == "share_in_range":
        return (f"{kw['low']:g} {unit} <= {sym} <= {kw['high']:g} {unit} on {op} "
                f"{100 * value:g} % of the area")
    names = {"min": f"{sym}min", "mean": f"{sym}avg", "max": f"{sym}max",
             "median": f"{sym}median", "u0": "U0", "min_max": f"{sym}min/{sym}max"}
    return f"{names[fig]} {op} {value:g}" + ("" if fig in ("u0", "min_max") else f" {unit}")
