"""The README's Planning examples run as written (so the docs cannot rot)."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def planning_blocks() -> list[str]:
    text = (ROOT / "README.md").read_text()
    start = text.index("\n## Planning")
    end = text.find("\n## ", start + 1)
    section = text[start : end if end >= 0 else len(text)]
    return re.findall(r"```python\n(.*?)```", section, flags=re.S)


def test_the_planning_section_has_python_examples() -> None:
    assert len(planning_blocks()) >= 1


@pytest.mark.parametrize("index", range(len(planning_blocks())))
def test_readme_planning_block_runs(index: int, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    code = planning_blocks()[index]
    exec(compile(code, f"README.md (Planning, python block {index})", "exec"), {"__name__": "__readme__"})
    assert os.getcwd() == str(ROOT)
