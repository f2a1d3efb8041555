"""`freefloat campaign`: a small campaign on a Dask LocalCluster, interrupted with SIGINT (as
Ctrl-C does), then resumed: no finished run is lost, none is run twice, and the grid ends
complete. Iteration-limited runs are checked against the same run planned directly."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from freefloat.campaign.spec import load_campaign
from freefloat.cli import app
from freefloat.planning.planner import plan_scenario
from freefloat.planning.scenario import load_scenario

ROOT = Path(__file__).parent.parent
CLI = [sys.executable, "-m", "freefloat"]


def _spec(tmp_path: Path, body: str) -> Path:
    path = tmp_path / "campaign.toml"
    path.write_text(body)
    return path


def _rows(db: Path) -> list[tuple]:
    con = sqlite3.connect(db)
    try:
        return con.execute("SELECT key, session, finished_at, label, seed, status FROM runs").fetchall()
    finally:
        con.close()


SLOW = f"""
name = "resume-test"
seeds = {{ start = 0, count = 4 }}
[[worlds]]
scenario = "{ROOT / 'scenarios/paper_2d.toml'}"
[[worlds]]
scenario = "{ROOT / 'scenarios/narrow_passage.toml'}"
[[planners]]
name = "rrt_star"
[[planners]]
name = "improved_rrt_star"
[options]
time_limit_s = [0.3]
"""


def test_interrupted_campaign_resumes_without_losing_or_repeating_runs(tmp_path: Path) -> None:
    spec = _spec(tmp_path, SLOW)
    out = tmp_path / "out"
    db = out / "results.sqlite"
    _, runs = load_campaign(spec)
    assert len(runs) == 2 * 2 * 4
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen([*CLI, "campaign", str(spec), "--out", str(out), "--workers", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and proc.poll() is None:
            if db.exists() and len(_rows(db)) >= 3:
                break
            time.sleep(0.2)
        assert proc.poll() is None, f"the campaign ended before it could be interrupted: {proc.communicate()}"
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert "rerun the same command to resume" in err and "Traceback" not in err
    before = _rows(db)
    assert 3 <= len(before) < len(runs), "the interruption should leave a partial store"
    res = subprocess.run([*CLI, "campaign", str(spec), "--out", str(out), "--workers", "1"], capture_output=True, text=True, env=env, timeout=300)
    assert res.returncode == 0, res.stderr
    assert f"{len(runs)} runs ({len(before)} stored before, {len(runs) - len(before)} run now)" in res.stdout
    after = _rows(db)
    keys = [r[0] for r in after]
    assert len(keys) == len(set(keys)) == len(runs)
    assert set(keys) == {r.key for r in runs}
    # The runs stored before the interruption are untouched (same session and time).
    assert set(before) <= set(after)
    assert len({r[1] for r in after}) == 2
    # A third call finds everything stored and runs nothing.
    res = subprocess.run([*CLI, "campaign", str(spec), "--out", str(out)], capture_output=True, text=True, env=env, timeout=120)
    assert res.returncode == 0, res.stderr
    assert f"({len(runs)} stored before, 0 run now)" in res.stdout
    assert "paper_2d" in res.stdout and "narrow_passage" in res.stdout
    assert (out / "summary.csv").read_text().count("\n") == 1 + 2 * 2


def test_iteration_limited_campaign_runs_match_direct_plans(tmp_path: Path) -> None:
    spec = _spec(tmp_path, f"""
name = "determinism"
seeds = [3, 4]
[[worlds]]
scenario = "{ROOT / 'scenarios/cluttered.toml'}"
[[planners]]
name = "rrt_connect"
[[planners]]
name = "improved_rrt_star-no_goal_sampling"
label = "no-goal"
[options]
max_iterations = [400, 800]
time_limit_s = [60.0]
""")
    res = CliRunner().invoke(app, ["campaign", str(spec), "--out", str(tmp_path / "out"), "--workers", "2"])
    assert res.exit_code == 0, res.output
    con = sqlite3.connect(tmp_path / "out" / "results.sqlite")
    stored = con.execute("SELECT planner, label, options, seed, status, solution_length, iterations FROM runs").fetchall()
    con.close()
    assert len(stored) == 2 * 2 * 2
    sc = load_scenario(ROOT / "scenarios/cluttered.toml")
    for planner, label, options, seed, status, length, iterations in stored:
        opts = json.loads(options)
        direct = plan_scenario(sc, planner=planner, seed=seed, **opts)
        assert (status, length, iterations) == (direct.status, direct.stats["solution_length"], direct.stats["iterations"]), (label, opts, seed)


@pytest.mark.parametrize(
    ("body", "needle"),
    [
        ('name = "x"\nseeds = [0]\n[[worlds]]\nscenario = "missing.toml"\n[[planners]]\nname = "rrt"\n', "worlds[0].scenario"),
        (f'name = "x"\nseeds = [0]\n[[worlds]]\nscenario = "{ROOT / "scenarios/paper_2d.toml"}"\n[[planners]]\nname = "rrtx"\n', "planners[0].name"),
        (f'name = "x"\nseeds = [0]\n[[worlds]]\nscenario = "{ROOT / "scenarios/paper_2d.toml"}"\n[[planners]]\nname = "rrt"\n[options]\nwarp = [1]\n', "warp"),
        ('name = "x"\nseeds = [0]\n[[worlds]]\nname = "w"\n[[planners]]\nname = "rrt"\n', "give either `scenario`"),
        (f'name = "x"\nseeds = {{ count = 2000000 }}\n[[worlds]]\nscenario = "{ROOT / "scenarios/paper_2d.toml"}"\n[[planners]]\nname = "rrt"\n', "seeds"),
    ],
)
def test_bad_campaign_files_give_one_line_errors(tmp_path: Path, body: str, needle: str) -> None:
    res = CliRunner().invoke(app, ["campaign", str(_spec(tmp_path, body)), "--out", str(tmp_path / "out")])
    assert res.exit_code == 2, res.output
    assert needle in res.output and "Traceback" not in res.output


def test_generated_worlds_are_written_and_run(tmp_path: Path) -> None:
    from freefloat.planning import worlds
    spec = _spec(tmp_path, """
name = "generated"
seeds = [0, 1]
[[worlds]]
generator = "slalom"
seed = 1
[[planners]]
name = "rrt_connect"
[options]
max_iterations = [20000]
time_limit_s = [60.0]
""")
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["campaign", str(spec), "--out", str(out), "--workers", "1"])
    assert res.exit_code == 0, res.output
    files = list((out / "worlds").glob("*.toml"))
    assert len(files) == 1 and files[0].read_text() == worlds.generate_world("slalom", 1).toml
    con = sqlite3.connect(out / "results.sqlite")
    stored = con.execute("SELECT world, seed FROM runs ORDER BY seed").fetchall()
    con.close()
    assert stored == [("slalom_s1", 0), ("slalom_s1", 1)]
