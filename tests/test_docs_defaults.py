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
