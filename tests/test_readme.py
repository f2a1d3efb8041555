"""Every command and Python snippet of the README runs as written (so the docs cannot rot): the
``freefloat ...`` lines of its command blocks through the CLI (output folders moved under a
temporary directory), and its Python blocks in the repository root."""

from __future__ import annotations

import os
import shlex
from pathlib import Path

import pytest
from typer.testing import CliRunner

from freefloat.cli import app

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def blocks(language: str) -> list[str]:
    """The fenced blocks of the README opened with ```<language> (``""``: a bare fence)."""
    out, current = [], None
    for line in README.splitlines():
        if current is None and line.startswith("```"):
            current = [] if line[3:].strip() == language else None
            if current is None:
                current = ["<other>"]
        elif current is not None and line.startswith("```"):
            if current[:1] != ["<other>"]:
                out.append("\n".join(current) + "\n")
            current = None
        elif current is not None:
            current.append(line)
    return out


def python_blocks() -> list[str]:
    return blocks("python")


def commands() -> list[str]:
    return [line.strip() for b in blocks("") for line in b.splitlines() if line.strip().startswith("freefloat ")]


def test_the_readme_has_commands_and_snippets() -> None:
    assert len(python_blocks()) >= 4 and len(commands()) >= 8


@pytest.mark.parametrize("index", range(len(python_blocks())))
def test_readme_python_block_runs(index: int, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    code = python_blocks()[index]
    exec(compile(code, f"README.md (python block {index})", "exec"), {"__name__": "__readme__"})
    assert os.getcwd() == str(ROOT)


@pytest.mark.parametrize("command", commands())
def test_readme_command_runs(command: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    args = [str(tmp_path / a) if a.startswith("out/") else a for a in shlex.split(command)[1:]]
    res = CliRunner().invoke(app, ["--quiet", *args])
    assert res.exit_code == 0, f"{command}\n{res.output}"
