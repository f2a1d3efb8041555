"""`freefloat bench planners --peers ompl`: the message when the peer is missing, the peer's world
file, the parsing of its output (a recorded sample of a real run), the Planner Arena outputs
(the OMPL benchmark log and the database of OMPL's ompl_benchmark_statistics.py) of a small
freefloat-only benchmark, and, where the peer is built (`make ompl-peer`; CI does not build it),
one live run of every OMPL planner beside freefloat's."""

from __future__ import annotations

import csv
import json
import math
import sqlite3
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from freefloat.planning import ompl_peer
from freefloat.planning.bench import run_benchmark
from freefloat.cli import app
from freefloat.errors import PeerError
from freefloat.planning.scenario import load_scenario

ROOT = Path(__file__).parent.parent
SAMPLE = Path(__file__).parent / "data" / "ompl_peer_rrtconnect_paper_2d.json"


def test_missing_peer_is_one_clear_line(tmp_path: Path) -> None:
    missing = tmp_path / "no_such_peer"
    res = CliRunner().invoke(app, ["bench", "planners", str(ROOT / "scenarios/paper_2d.toml"), "--peers", "ompl", "--ompl-peer", str(missing), "--runs", "1", "--out", str(tmp_path / "b")])
    assert res.exit_code == 2
    assert "the OMPL peer program is missing" in res.output and str(missing) in res.output and "make ompl-peer" in res.output
    assert "Traceback" not in res.output
    assert not (tmp_path / "b").exists(), "nothing is run or written without the peer"


def test_unknown_peer_and_bad_iteration_limit_are_named(tmp_path: Path) -> None:
    args = ["bench", "planners", str(ROOT / "scenarios/paper_2d.toml"), "--runs", "1", "--out", str(tmp_path)]
    res = CliRunner().invoke(app, [*args, "--peers", "ompl,moveit"])
    assert res.exit_code == 2 and "`--peers`: moveit" in res.output and "allowed: ompl" in res.output
    res = CliRunner().invoke(app, [*args, "--max-iterations", "0"])
    assert res.exit_code == 2 and "`--max-iterations`: 0" in res.output


def test_world_file_holds_the_scenarios_shapes_exactly() -> None:
    sc = load_scenario(ROOT / "scenarios/narrow_passage.toml")
    lines = ompl_peer.world_text(sc).splitlines()
    assert lines[0] == "bounds 0.0 0.0 100.0 100.0"
    assert lines[1] == "start 10.0 10.0" and lines[2] == "goal 90.0 10.0 0.5"
    kinds = [ln.split()[0] for ln in lines[3:]]
    assert kinds == [o.kind for o in sc.obstacles]
    rot = next(ln for ln in lines if ln.startswith("rotated_rect")).split()
    o = next(o for o in sc.obstacles if o.kind == "rotated_rect")
    # Numbers are written so that they read back to the same doubles.
    assert [float(x) for x in rot[1:]] == [*o.center, *o.half_extents, o.angle_rad]
    poly = next(ln for ln in lines if ln.startswith("polygon")).split()
    assert int(poly[1]) == 3 and len(poly) == 2 + 6


def test_recorded_peer_output_parses_and_its_path_is_valid() -> None:
    got = ompl_peer.parse_output(SAMPLE.read_text(), "RRTConnect", 0)
    assert got["status"] == "exact" and got["ompl_version"] == "1.5.2"
    path = got["path"]
    sc = load_scenario(ROOT / "scenarios/paper_2d.toml")
    assert np.allclose(path[0], sc.problem.start)
    assert math.dist(path[-1], sc.problem.goal) <= sc.problem.goal_tolerance
    assert sc.world().is_path_valid(path)
    # The length the peer reports is the length of the path it printed.
    assert got["solution_length"] == pytest.approx(float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))), rel=1e-12)
    stats = ompl_peer.row_stats(got)
    assert stats["time_first_solution"] == got["time"]  # RRTConnect stops at its first solution
    assert stats["path_states"] == len(path)


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (lambda d: d.pop("graph_states"), "`graph_states`"),
        (lambda d: d.update(status="solved"), "unknown status `solved`"),
        (lambda d: d.update(seed=7), "asked RRTConnect seed 0"),
        (lambda d: d.update(path=[]), "without a path"),
    ],
)
def test_malformed_peer_output_is_a_peer_error(edit, needle: str) -> None:  # type: ignore[no-untyped-def]
    data = json.loads(SAMPLE.read_text())
    edit(data)
    with pytest.raises(PeerError, match=needle):
        ompl_peer.parse_output(json.dumps(data), "RRTConnect", 0)
    with pytest.raises(PeerError, match="not JSON"):
        ompl_peer.parse_output("Warning: something\n{}", "RRTConnect", 0)


#: The tables and columns OMPL's ompl_benchmark_statistics.py (1.5.2) creates before adding the
#: property columns of the runs.
OMPL_BASE_COLUMNS = {
    "experiments": ["id", "name", "totaltime", "timelimit", "memorylimit", "runcount", "version", "hostname", "cpuinfo", "date", "seed", "setup"],
    "plannerConfigs": ["id", "name", "settings"],
    "enums": ["name", "value", "description"],
    "runs": ["id", "experimentid", "plannerid"],
    "progress": ["runid", "time"],
}


def test_planner_arena_database_and_log(tmp_path: Path) -> None:
    sc = load_scenario(ROOT / "scenarios/paper_2d.toml")
    planners = ["rrt", "rrt_connect", "rrt_star"]
    runs = 3
    run_benchmark(sc, runs, planners, time_limit_s=0.05, out_dir=tmp_path, figures=False, max_iterations=400)
    con = sqlite3.connect(tmp_path / "benchmark.db")
    try:
        names = {r[0]: r[1] for r in con.execute("SELECT name, type FROM sqlite_master WHERE name NOT LIKE 'sqlite_%'")}
        assert {k: names[k] for k in OMPL_BASE_COLUMNS} == dict.fromkeys(OMPL_BASE_COLUMNS, "table")
        assert names["bestPlannerConfigsPerExperiment"] == names["bestPlannerConfigs"] == "view"
        for table, base in OMPL_BASE_COLUMNS.items():
            cols = [r[1] for r in con.execute(f"PRAGMA table_info({table})")]
            assert cols[: len(base)] == base, table
        run_cols = [r[1] for r in con.execute("PRAGMA table_info(runs)")]
        for col in ("time", "solved", "status", "graph_states", "solution_length", "iterations", "seed", "time_first_solution"):
            assert col in run_cols
        assert [r[1] for r in con.execute("PRAGMA table_info(progress)")] == ["runid", "time", "best_cost", "iterations"]
        # Two experiments (time-limited, iteration-limited), three planner configurations.
        assert con.execute("SELECT COUNT(*) FROM experiments").fetchone()[0] == 2
        assert sorted(r[0] for r in con.execute("SELECT name FROM plannerConfigs")) == sorted(planners)
        assert con.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 2 * runs * len(planners)
        assert con.execute("SELECT COUNT(*) FROM enums WHERE name = 'status'").fetchone()[0] == 9
        assert con.execute("SELECT description FROM enums WHERE value = 6").fetchone()[0] == "Exact solution"
        # The database agrees with runs.csv, run by run.
        with open(tmp_path / "runs.csv") as f:
            rows = list(csv.DictReader(f))
        db_rows = con.execute(
            "SELECT p.name, r.seed, r.status, r.solved, r.time, r.solution_length, e.max_iterations FROM runs r "
            "JOIN plannerConfigs p ON p.id = r.plannerid JOIN experiments e ON e.id = r.experimentid"
        ).fetchall()
        status_value = {"exact": 6, "approximate": 5, "timeout": 4}
        expected = sorted(
            (r["planner"], int(r["seed"]), status_value[r["status"]], int(r["status"] == "exact"), float(r["time"]),
             float(r["solution_length"]) if r["solution_length"] else None, 400 if r["limit"] == "iterations" else None)
            for r in rows
        )
        assert sorted(db_rows) == expected
        # Progress: only the anytime planner; per run the best cost never rises and ends at the
        # run's final length.
        progress_planners = {r[0] for r in con.execute("SELECT DISTINCT p.name FROM progress g JOIN runs r ON r.id = g.runid JOIN plannerConfigs p ON p.id = r.plannerid")}
        assert progress_planners == {"rrt_star"}
        for run_id, final in con.execute("SELECT r.id, r.solution_length FROM runs r JOIN plannerConfigs p ON p.id = r.plannerid WHERE p.name = 'rrt_star' AND r.solved = 1"):
            costs = [c for (c,) in con.execute("SELECT best_cost FROM progress WHERE runid = ? ORDER BY time", (run_id,))]
            assert costs and all(b <= a for a, b in zip(costs, costs[1:])) and costs[-1] == pytest.approx(final, rel=1e-12)
        per_exp = con.execute("SELECT COUNT(*) FROM bestPlannerConfigsPerExperiment").fetchone()[0]
        assert per_exp == 2 * len(planners)
    finally:
        con.close()
    log = (tmp_path / "ompl_benchmark_time.log").read_text().splitlines()
    assert log[0].startswith("freefloat version ") and log[1] == "Experiment paper_2d_0.05_s"
    assert "3 planners" in log and "0.05 seconds per run" in log and f"{runs} runs per planner" in log
    assert log.count(".") == len(planners)  # each planner's block ends with a lone "."
    assert (tmp_path / "ompl_benchmark_iterations.log").exists()



PEER = ROOT / ompl_peer.DEFAULT_BINARY


@pytest.mark.skipif(not PEER.exists(), reason="the OMPL peer is not built here (`make ompl-peer` installs Debian's libompl-dev); make test does not build it")
def test_live_peer_runs_every_ompl_planner_beside_freefloats(tmp_path: Path) -> None:
    # One seed, time- and iteration-limited, on paper_2d: every OMPL planner runs in the peer,
    # each returned path passed freefloat's exact check (the bench raises otherwise), none is
    # shorter than the exact optimum, and the Planner Arena database lists every planner.
    out = tmp_path / "b"
    res = CliRunner().invoke(app, ["bench", "planners", str(ROOT / "scenarios/paper_2d.toml"), "--planners", "rrt_connect", "--peers", "ompl",
                                   "--ompl-peer", str(PEER), "--runs", "1", "--time-limit", "0.05", "--max-iterations", "300", "--no-figures", "--out", str(out)])
    assert res.exit_code == 0, res.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ompl_version"].count(".") == 2
    with open(out / "runs.csv") as f:
        rows = list(csv.DictReader(f))
    labels = ["rrt_connect", *ompl_peer.labels()]
    assert sorted((r["planner"], r["limit"]) for r in rows) == sorted((p, lim) for p in labels for lim in ("time", "iterations"))
    exact = [r for r in rows if r["status"] == "exact"]
    assert {r["planner"] for r in exact} >= {"rrt_connect", "ompl_RRTConnect"}
    assert all(float(r["solution_length"]) >= summary["shortest_length"] * (1 - 1e-3) for r in exact)
    assert all(int(r["iterations"]) <= 300 for r in rows if r["limit"] == "iterations")
    con = sqlite3.connect(out / "benchmark.db")
    try:
        assert sorted(r[0] for r in con.execute("SELECT name FROM plannerConfigs")) == sorted(labels)
        assert con.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 2 * len(labels)
    finally:
        con.close()
