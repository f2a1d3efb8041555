"""The defaults the docs state are the core's (``freefloat.capture.capture_defaults``, read from
the Rust option structs): the options tables of docs/capture-pipeline.md and
docs/scenario-format.md are parsed and every default they give is compared with the code's, so a
changed default fails here until the docs follow."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import pytest

from freefloat.capture.defaults import capture_defaults

ROOT = Path(__file__).resolve().parent.parent
NUMBER = r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:e[-+]?\d+)?"


def _keys(cell: str, section: str | None) -> list[str]:
    """``"`a.b`, `.c`"`` → ``["a.b", "a.c"]``; keys relative to a ``[section]`` table get its name."""
    out: list[str] = []
    if " / " in cell:  # alternatives (`time_law.duration_s` / `time_law.max_ee_speed_m_s`): one default for either
        return []
    for k in re.findall(r"`([^`]+)`", cell):
        if k.startswith("."):
            k = out[0].rsplit(".", 1)[0] + k if out else k[1:]
        elif section and "." not in k:
            k = f"{section}.{k}"
        out.append(k)
    return out


def _values(text: str) -> list[Any]:
    """The default values in a cell, in order: numbers, `words` / "words", true/false, e."""
    out: list[Any] = []
    for m in re.finditer(rf'`([^`]+)`|"([^"]+)"|\b(true|false|e)\b|({NUMBER})', text):
        word, quoted, literal, num = m.groups()
        if num is not None:
            out.append(float(num))
        elif literal in ("true", "false"):
            out.append(literal == "true")
        elif word == "null":
            out.append(None)
        elif literal == "e":
            out.append(math.e)
        else:
            out.append((word or quoted).strip('"'))
    return out


#: The headings (any level) whose tables give capture defaults, per doc.
SECTIONS = {"capture-pipeline.md": "options (file keys", "scenario-format.md": "capture"}


def documented_defaults(doc: str) -> list[tuple[str, str, Any]]:
    """(key, row text, documented default) for every default of ``doc``'s options tables that
    names one value per key; rows whose default is prose (a policy-dependent value, "square
    around the CoM") are left out."""
    rows: list[tuple[str, str, Any]] = []
    section = None
    header: list[str] = []
    wanted = False
    for line in (ROOT / "docs" / doc).read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            m = re.search(r"`\[(\w+)\]`", line)
            section = m.group(1) if m else None
            header = []
            wanted = SECTIONS[doc] in line.lower()
            continue
        if not wanted:
            continue
        if not line.startswith("|") or set(line) <= set("|- "):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[0] == "key":
            header = [c.lower() for c in cells]
            continue
        keys = _keys(cells[0], section)
        if not keys or not header:
            continue
        if "default" in header:
            text = cells[header.index("default")]
        else:  # "m > 0, default 0.05" / "integer > 0 (default 300), s > 0 (default 5)" / "`momentum` (default)"
            found = re.findall(r"defaults? ([^;()|]+?)(?:\)|;|$| \(|, (?=[a-z]))", cells[1])
            found += [f"`{w}`" for w in re.findall(r"`([^`]+)` \(default\)", cells[1])]
            text = " ".join(found) if found else ""
            text = text.replace(" and ", " ")
        values = _values(text)
        if len(values) == len(keys):
            rows += [(k, line, v) for k, v in zip(keys, values)]
    return rows


def code_default(key: str) -> Any:
    node: Any = capture_defaults()
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            raise KeyError(key)
        node = node[part]
    return node


@pytest.mark.parametrize("doc", ["capture-pipeline.md", "scenario-format.md"])
def test_documented_defaults_are_the_codes(doc: str) -> None:
    rows = documented_defaults(doc)
    checked, wrong = [], []
    for key, line, documented in rows:
        try:
            actual = code_default(key)
        except KeyError:
            continue  # a 2D-scenario key, or a capture key without a plain default (planner.options)
        checked.append(key)
        same = (math.isclose(float(actual), documented, rel_tol=1e-9) if isinstance(documented, float) and isinstance(actual, (int, float))
                else actual == documented)
        if not same:
            wrong.append(f"{key}: the docs say {documented!r}, the code uses {actual!r}\n    {line}")
    assert not wrong, f"docs/{doc} disagrees with the core's defaults:\n" + "\n".join(wrong)
    # The parser must keep reading the tables (else this test would pass on nothing).
    assert len(checked) >= 25, (len(checked), checked)
    for key in ("planner.max_iterations", "simulation.kp", "simulation.kd", "optimization.weight_energy", "clearance.d_safe_m"):
        assert key in checked, f"{key} is not read from docs/{doc}'s tables"


# ---- the 2D planning docs, the robot format and the world families (issue 15, item 5) ----


def table_rows(doc: str, heading: str) -> list[dict[str, str]]:
    """The rows of the first table under the heading containing ``heading``, as
    ``{column name (lower case): cell}``; continuation rows (empty first cell) keep the
    previous row's first cells."""
    rows: list[dict[str, str]] = []
    header: list[str] = []
    inside = False
    previous: list[str] = []
    for line in (ROOT / "docs" / doc).read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            if inside and rows:
                break
            inside = heading in line
            continue
        if not inside or not line.startswith("|") or set(line) <= set("|- "):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if not header:
            header = [c.lower() for c in cells]
            continue
        cells = [c or (previous[i] if i < len(previous) and not any(cells[:i]) else "") for i, c in enumerate(cells)]
        previous = cells
        rows.append(dict(zip(header, cells)))
    assert rows, f"no table under a heading with {heading!r} in docs/{doc}"
    return rows


def _one_value(cell: str) -> Any:
    """The single default a cell states: "2.0 m" → 2.0, "1 000 000" → 1e6, `"k_nearest"`,
    true/false, "none" → None, `[0, 0, 1]` → (0, 0, 1)."""
    text = cell.strip()
    if text.lower() == "none":
        return None
    m = re.fullmatch(r"`\[([^\]]*)\]`", text)
    if m:
        return tuple(float(v) for v in m.group(1).split(","))
    values = _values(re.sub(r"(?<=\d) (?=\d{3}\b)", "", text))
    assert len(values) == 1, f"not one default in {cell!r}: {values}"
    return values[0]


def _same(documented: Any, actual: Any) -> bool:
    if isinstance(documented, float) and isinstance(actual, (int, float)) and not isinstance(actual, bool):
        return math.isclose(float(actual), documented, rel_tol=1e-9)
    if isinstance(documented, tuple):
        return tuple(float(v) for v in actual) == documented
    return actual == documented


def test_planner_option_defaults_are_the_cores() -> None:
    from freefloat import PLANNERS, planner_defaults

    checked, wrong = set(), []
    for row in table_rows("scenario-format.md", "Planner options"):
        planners = list(PLANNERS) if row["planner"] == "all tree planners" else re.findall(r"`(\w+)`", row["planner"])
        assert planners and set(planners) <= set(PLANNERS), row
        documented = _one_value(row["default"])
        for name in planners:
            defaults = planner_defaults(name)
            assert row["option"].strip("`") in defaults, f"{name} has no option {row['option']}"
            actual = defaults[row["option"].strip("`")]
            checked.add((name, row["option"]))
            if not _same(documented, actual):
                wrong.append(f"{name}.{row['option']}: the docs say {documented!r}, the core uses {actual!r}")
    assert not wrong, "docs/scenario-format.md's planner options disagree with the core:\n" + "\n".join(wrong)
    # every option of every planner is documented
    every = {(name, f"`{key}`") for name in PLANNERS for key in planner_defaults(name)}
    assert every <= checked, f"undocumented planner options: {sorted(every - checked)}"


def test_2d_scenario_key_defaults_are_the_loaders() -> None:
    from freefloat.planning.scenario import PlannerDefaults, ProblemModel

    models = {"problem": ProblemModel, "planner": PlannerDefaults}
    checked = []
    for row in table_rows("scenario-format.md", "## Keys"):
        m = re.search(r"default ([^|;]+?)(?:;|$| \(|, (?=[a-z]))", row["type"])
        key = row["key"].strip("`")
        if not m or "." not in key or " " in key:
            continue
        section, field = key.split(".", 1)
        actual = models[section].model_fields[field].default
        documented = _one_value(m.group(1).replace(" s", ""))
        assert _same(documented, actual), f"{key}: the docs say {documented!r}, the loader uses {actual!r}"
        checked.append(key)
    assert {"problem.goal_tolerance", "planner.name", "planner.seed", "planner.time_limit_s",
            "planner.max_iterations", "planner.first_solution"} <= set(checked), checked


def test_robot_joint_defaults_are_the_loaders() -> None:
    from freefloat.robot.file import JointFile

    rows = [r for r in table_rows("robot-format.md", "`[[joints]]`") if r["default"]]
    assert len(rows) >= 5, rows
    for row in rows:
        key = row["key"].strip("`")
        actual = JointFile.model_fields[key].default
        assert _same(_one_value(row["default"]), actual), f"joints.{key}: the docs say {row['default']}, the loader uses {actual!r}"


def test_world_family_parameters_are_the_cores() -> None:
    from freefloat import FAMILIES, family_params

    documented: dict[tuple[str, str], dict[str, str]] = {}
    family = ""
    for row in table_rows("world-families.md", "Families and parameters"):
        family = row["family"].strip("`") or family
        documented[(family, re.match(r"`(\w+)`", row["parameter"]).group(1))] = row
    wrong, seen = [], set()
    for name in FAMILIES:
        for p in family_params(name):
            row = documented.get((name, p.key))
            assert row is not None, f"{name}.{p.key} is not in docs/world-families.md"
            seen.add((name, p.key))
            lo, hi = (float(v) for v in re.fullmatch(rf"({NUMBER})\s*[–-]\s*({NUMBER})", row["range"]).groups())
            if not (_same(_one_value(row["default"]), p.default) and lo == p.min and hi == p.max):
                wrong.append(f"{name}.{p.key}: docs {row['default']} in {row['range']}, core {p.default} in [{p.min}, {p.max}]")
    assert not wrong, "docs/world-families.md disagrees with the core:\n" + "\n".join(wrong)
    assert set(documented) == seen, f"documented parameters the core does not have: {sorted(set(documented) - seen)}"


def test_compare_option_defaults_are_the_codes() -> None:
    from freefloat.compare.run import ALL, BASELINE, CANDIDATE

    text = " ".join((ROOT / "docs" / "compare.md").read_text(encoding="utf-8").split())
    baseline = re.search(r"`--baseline NAME` \(default `([\w-]+)`\)", text)
    candidate = re.search(r"`--candidate NAME` \(default `([\w-]+)`", text)
    variants = re.search(r"`--variants a,b` \(default all (\w+)\)", text)
    assert baseline and candidate and variants, "docs/compare.md no longer states the option defaults"
    assert (baseline.group(1), candidate.group(1)) == (BASELINE, CANDIDATE)
    assert {"two": 2, "three": 3, "four": 4, "five": 5}[variants.group(1)] == len(ALL)
