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
    # A line may chain commands with `&&` and end with a `# comment`, as in a shell. Every
    # output (`out/...`, and any other `--out` path, also where a later command reads it) goes
    # under the temporary folder, never into the checkout.
    words = shlex.split(command, comments=True)
    outs = {words[i + 1] for i, w in enumerate(words[:-1]) if w == "--out"}
    words = [str(tmp_path / w) if w.startswith("out/") or w in outs else w for w in words]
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
