"""`freefloat plan` and `freefloat bench planners` end to end."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

import freefloat as ff
import freefloat.planning.bench  # noqa: F401  imported before any monkeypatch of freefloat.planning.planner
from freefloat.cli import app
from freefloat.errors import PlannerBugError

PAPER = str(Path(__file__).parent.parent / "scenarios" / "paper_2d.toml")
runner = CliRunner()


def test_plan_writes_json_and_png(tmp_path: Path) -> None:
    out_json, out_png = tmp_path / "r.json", tmp_path / "r.png"
    res = runner.invoke(app, ["plan", PAPER, "--planner", "rrt_connect", "--seed", "4", "--time-limit", "0.5", "--json", str(out_json), "--plot", str(out_png)])
    assert res.exit_code == 0, res.output
    assert "rrt_connect seed 4: exact" in res.output
    data = json.loads(out_json.read_text())
    assert data["status"] == "exact" and data["planner"] == "rrt_connect" and data["seed"] == 4
    assert data["path"][0] == [5.0, 5.0] and len(data["path"][-1]) == 2
    assert data["length"] > 127.2  # the straight line (5,5)-(95,95) is 127.28 m
    # The JSON path itself: every segment passes the exact test, the end is in the goal region.
    sc = ff.load_scenario(PAPER)
    world = sc.world()
    path = data["path"]
    assert len(path) >= 2
    assert all(world.is_segment_valid(a, b) for a, b in zip(path, path[1:]))
    gx, gy = sc.problem.goal
    assert math.hypot(path[-1][0] - gx, path[-1][1] - gy) <= sc.problem.goal_tolerance
    assert {"time", "iterations", "graph_states", "path_states", "solution_length"} <= set(data["stats"])
    assert out_png.stat().st_size > 10_000


def test_plan_out_dir(tmp_path: Path) -> None:
    res = runner.invoke(app, ["plan", PAPER, "--max-iterations", "3000", "--out", str(tmp_path / "d")])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "d" / "plan.json").exists() and (tmp_path / "d" / "plan.png").exists()


def test_plan_bad_input(tmp_path: Path) -> None:
    res = runner.invoke(app, ["plan", PAPER, "--planner", "prm"])
    assert res.exit_code == 2 and "unknown planner `prm`" in res.output and "improved_rrt_star" in res.output
    res = runner.invoke(app, ["plan", PAPER, "--time-limit", "-1"])
    assert res.exit_code == 2 and "time_limit_s" in res.output
    res = runner.invoke(app, ["plan", str(tmp_path / "missing.toml")])
    assert res.exit_code == 2 and "cannot be read" in res.output


def test_plan_and_bench_report_a_planner_bug_in_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def bug(*args: object, **kwargs: object) -> None:
        raise PlannerBugError("internal error in planner `rrt`: boom; please report this")

    monkeypatch.setattr("freefloat.planning.planner.plan_scenario", bug)
    res = runner.invoke(app, ["plan", PAPER])
    assert res.exit_code == 3, res.output  # an internal error, not bad input (docs/errors.md)
    assert res.output.strip() == "error: internal error in planner `rrt`: boom; please report this"
    assert not isinstance(res.exception, PlannerBugError)
    monkeypatch.setattr("freefloat.planning.bench.run_benchmark", bug)
    res = runner.invoke(app, ["bench", "planners", PAPER, "--runs", "1", "--out", str(tmp_path / "b")])
    assert res.exit_code == 3, res.output
    assert "error: internal error in planner `rrt`: boom" in res.output
    assert "Traceback" not in res.output and not isinstance(res.exception, PlannerBugError)


def test_bench_planners_small(tmp_path: Path) -> None:
    out = tmp_path / "bench"
    res = runner.invoke(app, ["bench", "planners", PAPER, "--runs", "2", "--planners", "rrt,improved_rrt_star", "--time-limit", "0.05", "--out", str(out)])
    assert res.exit_code == 0, res.output
    with open(out / "runs.csv") as f:
        rows = list(csv.DictReader(f))
    # Interleaved: for each seed every planner in turn (so a change of load touches all alike).
    assert [(r["planner"], r["seed"], r["limit"]) for r in rows] == [("rrt", "0", "time"), ("improved_rrt_star", "0", "time"), ("rrt", "1", "time"), ("improved_rrt_star", "1", "time")]
    # Runs of 0.05 s never reach 0.25 s or 1 s: those columns stay empty.
    assert all(r["cost_at_0.25s"] == "" and r["cost_at_1s"] == "" for r in rows)
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["planners"]) == {"rrt", "improved_rrt_star"}
    for name in ("boxplots.png", "trees.png", "best_cost.png"):
        assert (out / name).stat().st_size > 5_000
    res = runner.invoke(app, ["bench", "planners", PAPER, "--planners", "foo"])
    assert res.exit_code == 2 and "foo" in res.output


def test_bench_ablation_variants(tmp_path: Path) -> None:
    out = tmp_path / "abl"
    res = runner.invoke(app, ["bench", "planners", PAPER, "--runs", "1", "--planners", "rrt_connect", "--ablation", "--time-limit", "0.02", "--out", str(out)])
    assert res.exit_code == 0, res.output
    with open(out / "runs.csv") as f:
        labels = [r["planner"] for r in csv.DictReader(f)]
    assert labels == ["rrt_connect", "improved_rrt_star-no_goal_sampling", "improved_rrt_star-no_fast_growing", "improved_rrt_star-no_steer_library"]


def test_bench_planners_on_a_walled_off_goal_reports_without_a_traceback(tmp_path: Path) -> None:
    # The goal sits inside a closed ring of four walls: no planner can reach it, every run is
    # approximate or a timeout, and the box plots have no exact run to put on a log axis.
    scenario = tmp_path / "walled.toml"
    scenario.write_text(
        'name = "walled"\n[bounds]\nmin = [0.0, 0.0]\nmax = [100.0, 100.0]\n'
        "[problem]\nstart = [5.0, 5.0]\ngoal = [80.0, 80.0]\n"
        '[[obstacles]]\nkind = "rect"\nmin = [70.0, 70.0]\nmax = [90.0, 72.0]\n'
        '[[obstacles]]\nkind = "rect"\nmin = [70.0, 88.0]\nmax = [90.0, 90.0]\n'
        '[[obstacles]]\nkind = "rect"\nmin = [70.0, 70.0]\nmax = [72.0, 90.0]\n'
        '[[obstacles]]\nkind = "rect"\nmin = [88.0, 70.0]\nmax = [90.0, 90.0]\n'
    )
    res = runner.invoke(app, ["bench", "planners", str(scenario), "--runs", "2", "--time-limit", "0.02", "--planners", "rrt,improved_rrt_star", "--out", str(tmp_path / "b")])
    assert res.exit_code == 0, res.output
    assert res.exception is None or isinstance(res.exception, SystemExit)
    assert "unreachable" in res.output
    assert (tmp_path / "b" / "boxplots.png").exists()
