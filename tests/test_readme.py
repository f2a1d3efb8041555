"""Every command and Python snippet of the README runs as written (so the docs cannot rot): the
``freefloat ...`` lines of its command blocks through the CLI and its Python blocks, both in a
temporary folder that links the checkout's shipped files (so nothing is written into the checkout)."""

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


@pytest.fixture
def checkout_copy(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A working folder that looks like the checkout (its shipped folders and files linked in)
    but is a temporary one: what a README line writes where it says (`out/...`, or a command's
    default output folder) lands here, never in the checkout."""
    for entry in ROOT.iterdir():
        if entry.name not in {".git", ".venv", "out", "target"}:
            (tmp_path / entry.name).symlink_to(entry, target_is_directory=entry.is_dir())
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("index", range(len(python_blocks())))
def test_readme_python_block_runs(index: int, checkout_copy: Path) -> None:
    code = python_blocks()[index]
    exec(compile(code, f"README.md (python block {index})", "exec"), {"__name__": "__readme__"})
    assert os.getcwd() == str(checkout_copy)


@pytest.mark.parametrize("command", commands())
def test_readme_command_runs(command: str, checkout_copy: Path) -> None:
    # A line may chain commands with `&&` and end with a `# comment`, as in a shell.
    words = shlex.split(command, comments=True)
    chain: list[list[str]] = [[]]
    for w in words:
        if w == "&&":
            chain.append([])
        else:
            chain[-1].append(w)
    for part in chain:
        assert part[:1] == ["freefloat"], f"{command}: every chained command is a freefloat command"
        res = CliRunner().invoke(app, ["--quiet", *part[1:]])
        if "--peers" in part and not _ompl_peer_built():
            # `make test` does not build the OMPL peer (`make ompl-peer`, as the README says
            # before this line; benchmarks never run in CI): without it the same line must give
            # the documented one-line error (exit 2) that names the build step.
            assert res.exit_code == 2 and "make ompl-peer" in res.output, f"{command}\n{res.output}"
            continue
        assert res.exit_code == 0, f"{command}\n{res.output}"


def _ompl_peer_built() -> bool:
    from freefloat.errors import PeerError
    from freefloat.planning.ompl_peer import find_binary

    try:
        find_binary()
    except PeerError:
        return False
    return True
