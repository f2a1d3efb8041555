"""`freefloat bench dynamics` outside a source checkout: a clear error, not a traceback."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from freefloat.cli import app


def test_bench_dynamics_names_a_robots_folder_without_the_robot_files(tmp_path: Path) -> None:
    res = CliRunner().invoke(app, ["bench", "dynamics", "--robots", str(tmp_path), "--calls", "1", "--batch", "1"])
    assert res.exit_code == 2
    assert "--robots" in res.output and str(tmp_path) in res.output and "paper_3link.toml" in res.output
