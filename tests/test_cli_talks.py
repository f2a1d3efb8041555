"""The CLI talks: no stray metavar on flags, the choices in --help, progress on every long run
(a bar on a terminal, periodic one-line updates through a pipe), --quiet / --verbose, the
figure options, and short reprs of the result objects."""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

import freefloat as ff
from freefloat import _progress
from freefloat.cli import app
from freefloat.compare.run import ALL

ROOT = Path(__file__).resolve().parent.parent
PAPER_2D = str(ROOT / "scenarios" / "paper_2d.toml")
runner = CliRunner()


def _help(*args: str) -> str:
    res = runner.invoke(app, [*args, "--help"], env={"COLUMNS": "200", "TERM": "dumb"})
    assert res.exit_code == 0, res.output
    return res.output


@pytest.mark.parametrize("command", [(), ("plan",), ("compare",), ("bench", "planners"), ("bench", "dynamics"), ("bench", "capture"),
                                     ("simulate",), ("robot", "info"), ("generate",), ("campaign",)])
def test_no_stray_metavar_on_flags(command: tuple[str, ...]) -> None:
    text = _help(*command)
    assert "<bool>" not in text, text


def test_choices_are_listed_in_help() -> None:
    plan = _help("plan")
    for name in ff.PLANNERS:
        assert name in plan, name
    assert "png, svg, pdf" in plan and "--dpi" in plan and "--no-titles" in plan
    compare = _help("compare")
    for name in ALL:
        assert name in compare, name
    bench = _help("bench", "planners")
    assert all(name in bench for name in ff.PLANNERS)
    root = _help()
    assert "--quiet" in root and "--verbose" in root


def test_quiet_and_verbose_exclude_each_other() -> None:
    res = runner.invoke(app, ["--quiet", "--verbose", "plan", PAPER_2D])
    assert res.exit_code == 2 and "--quiet" in res.output and "--verbose" in res.output


def test_piped_progress_prints_periodic_lines() -> None:
    """Off a terminal a run prints one line per interval and a closing line (fast interval here)."""
    stream = io.StringIO()
    with _progress.Progress("bench x", total=6, stream=stream, interval_s=0.05, terminal=False) as bar:
        for k in range(6):
            time.sleep(0.03)
            bar.advance(f"seed {k}")
    lines = stream.getvalue().splitlines()
    assert len(lines) >= 3, lines
    assert re.fullmatch(r"bench x: \d/6 \(\d+ %\), \d+\.\d s elapsed, seed \d", lines[0]), lines[0]
    assert re.fullmatch(r"bench x: done 6/6 in \d+\.\d s", lines[-1]), lines[-1]


def test_a_long_single_call_still_reports_off_a_terminal() -> None:
    stream = io.StringIO()
    with _progress.Progress("planning p", stream=stream, interval_s=0.05, terminal=False) as bar:
        bar.step("tree")
        time.sleep(0.25)  # one blocking call, no steps
    lines = stream.getvalue().splitlines()
    assert any(line.startswith("planning p: ") and "elapsed, tree" in line for line in lines[:-1]), lines
    assert lines[-1].startswith("planning p: done in ")


def test_quiet_prints_no_progress() -> None:
    stream = io.StringIO()
    _progress.set_verbosity(_progress.QUIET)
    try:
        with _progress.Progress("x", total=2, stream=stream, interval_s=0.0, terminal=False) as bar:
            bar.advance("a")
            bar.advance("b")
    finally:
        _progress.set_verbosity(_progress.NORMAL)
    assert stream.getvalue() == ""


def test_bench_planners_through_a_pipe_prints_updates(tmp_path: Path) -> None:
    """The real command, stdout and stderr pipes (not a terminal): progress lines on stderr
    while it runs (every 5 s and at the end), the table on stdout."""
    exe = Path(sys.executable).with_name("freefloat")
    cmd = [str(exe), "bench", "planners", PAPER_2D, "--runs", "3", "--planners", "rrt,rrt_connect", "--time-limit", "0.05",
           "--out", str(tmp_path / "b")]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env={**os.environ, "COLUMNS": "160"})
    assert done.returncode == 0, done.stderr
    progress = [line for line in done.stderr.splitlines() if line.startswith("bench paper_2d")]
    assert progress and progress[-1].startswith("bench paper_2d: done 6/6 in "), done.stderr
    assert "\x1b[" not in done.stderr  # no terminal escape codes in a log
    assert "rrt_connect" in done.stdout


def test_verbose_prints_every_step(tmp_path: Path) -> None:
    res = runner.invoke(app, ["--verbose", "bench", "planners", PAPER_2D, "--runs", "2", "--planners", "rrt", "--time-limit", "0.05",
                              "--out", str(tmp_path / "b")])
    assert res.exit_code == 0, res.output
    assert "bench paper_2d: rrt seed 0 1/2" in res.output and "bench paper_2d: rrt seed 1 2/2" in res.output
    # After the runs the figures take their time too, and say so (the bar no longer sits at 100 %).
    assert re.search(r"bench paper_2d: drawing the figures \(box plots, trees, best cost\) \(\d+\.\d\d s\)", res.output), res.output
    # A capture plan reports its one long step and each file it writes, with their times.
    res = runner.invoke(app, ["--verbose", "plan", str(ROOT / "scenarios" / "capture_base_fixed.toml"), "--no-gif",
                              "--no-figures", "--out", str(tmp_path / "p")])
    assert res.exit_code == 0, res.output
    assert re.search(r"planning capture_base_fixed: tree, layers, tracking, time law, dynamics, simulation \(\d+\.\d\d s\)", res.output)
    assert re.search(r"writing: trajectory\.csv \(\d+\.\d\d s\)", res.output), res.output


def test_figure_options_on_the_cli(tmp_path: Path) -> None:
    res = runner.invoke(app, ["plan", PAPER_2D, "--planner", "rrt_connect", "--seed", "4", "--out", str(tmp_path / "p"),
                              "--format", "svg,pdf", "--dpi", "80", "--no-titles"])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "p" / "plan.svg").is_file() and (tmp_path / "p" / "plan.pdf").is_file() and (tmp_path / "p" / "plan.txt").is_file()
    bad = runner.invoke(app, ["plan", PAPER_2D, "--format", "jpg"])
    assert bad.exit_code == 2 and "`--format`: jpg" in bad.output and "png, svg, pdf" in bad.output
    bad = runner.invoke(app, ["plan", PAPER_2D, "--dpi", "5"])
    assert bad.exit_code == 2 and "`--dpi`: 5" in bad.output


def test_result_reprs_are_one_short_line() -> None:
    sc = ff.load_scenario(PAPER_2D)
    res = ff.plan_scenario(sc, planner="rrt_star", seed=0, time_limit_s=None, max_iterations=2000)
    text = repr(res)
    assert "\n" not in text and len(text) < 200, text
    assert text.startswith("PlanResult('rrt_star', seed=0, status=") and "Tree(" in text
    cap = ff.plan_capture(ROOT / "scenarios" / "paper_capture.toml", planner={"max_iterations": 50})
    for obj in (cap, cap.tree, cap.trajectory, cap.waypoints, cap.simulation, cap.pruned):
        r = repr(obj)
        assert "\n" not in r and len(r) < 300, r
    assert "array(" in repr(cap.trajectory) and "t=array(" in repr(cap.trajectory)
