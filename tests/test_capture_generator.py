"""The capture problem generator and ``freefloat bench capture`` (issue 12): seeded problems that
are ordinary scenario files, reachable grasp points, unreachable ones reported with their
reason, and the benchmark's CSV and summary."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import freefloat as ff
from freefloat.compare.capture_bench import wilson_interval
from freefloat.capture.generator import D_SAFE_M, DELTA_M, MARGIN_M
from freefloat.cli import app

from capture_helpers import ROOT

ROBOT = ROOT / "robots" / "paper_3link.toml"


@pytest.fixture(scope="module")
def problems(tmp_path_factory: pytest.TempPathFactory) -> list[ff.GeneratedProblem]:
    return ff.generate_capture_problems(6, seed=3, out_dir=tmp_path_factory.mktemp("gen"))


def test_same_seed_same_problems_and_a_prefix_of_a_longer_run(problems: list[ff.GeneratedProblem]) -> None:
    again = ff.generate_capture_problems(6, seed=3)
    assert [p.document for p in again] == [p.document | {"robot": a.document["robot"]} for p, a in zip(problems, again)]
    assert ff.generate_capture_problems(2, seed=3)[1].document["grasp"] == problems[1].document["grasp"]
    # Problem i alone is problem i of a run (its own generator state).
    (alone,) = ff.generate_capture_problems(1, seed=3, first=4)
    assert alone.name == problems[4].name and alone.document == problems[4].document | {"robot": alone.document["robot"]}
    other = ff.generate_capture_problems(2, seed=4)
    assert other[0].document["grasp"] != problems[0].document["grasp"]


def test_problems_are_scenario_files_with_clear_starts_and_reachable_grasps(problems: list[ff.GeneratedProblem]) -> None:
    kinds = set()
    for p in problems:
        assert p.path is not None and p.path.is_file()
        sc = ff.load_capture_scenario(p.path)  # an ordinary scenario file, robot by relative path
        n_obst = len(sc.file.obstacles) + len(sc.file.base_obstacles)
        assert 1 <= n_obst <= 6
        kinds |= {o.kind for o in (*sc.file.obstacles, *sc.file.base_obstacles)}
        # The start keeps d_safe (exact distances of the core, every body and the arm itself).
        check = sc.check_trajectory(sc.q0[None, :])
        assert check.collisions == [] and check.min_clearance[0] >= D_SAFE_M
        # Reachable by the generator's definition: a grid orientation clear at the checker's
        # clearance at its predicted attitude; the example configuration puts the EE on the grasp.
        reach = ff._core.goal_reachability(sc.spec_json(), tuple(sc.grasp_point), D_SAFE_M + MARGIN_M + DELTA_M)
        assert reach["at_predicted"] >= 1 and reach["in_annulus"]
        q = np.array(reach["example_predicted"])
        assert np.linalg.norm(sc.robot.forward_kinematics(q).ee_position[:2] - sc.grasp_point) < 1e-9
        assert sc.check_trajectory(q[None, :]).min_clearance[0] >= D_SAFE_M + MARGIN_M + DELTA_M - 1e-12
    assert len(kinds) >= 2


def test_bad_generator_input_names_the_field() -> None:
    for kwargs, field in (({"n": 0}, "`n`"), ({"n": 10**6}, "`n`"), ({"n": 1, "seed": -1}, "`seed`"),
                          ({"n": 1, "robot": "nowhere.toml"}, "`robot`"), ({"n": 1, "robot": ROOT / "robots" / "spatial_7dof.toml"}, "`robot`"),
                          ({"n": 1, "first": -1}, "`first`"), ({"n": 1, "first": 2.5}, "`first`")):
        with pytest.raises(ff.InvalidParameterError) as err:
            ff.generate_capture_problems(**kwargs)
        assert field in str(err.value)


def test_a_generated_unreachable_goal_says_why() -> None:
    (p,) = ff.generate_capture_problems(1, seed=0, reachable=False)
    assert p.reach["at_any"] == 0 and p.reach["ee_clearance_m"] >= D_SAFE_M
    result = ff.plan_capture(p.scenario)
    assert result.status == "no_solution"
    assert "no_ik" in result.message and "at any base attitude" in result.message
    assert result.summary_dict()["stopping_stage"] == "tree"


def test_signed_clearance_is_minus_the_penetration_depth(tmp_path: Path) -> None:
    # Arm straight along +x from the shoulder (0.5, 0): link 2 spans x in [1.0, 1.5] with radius
    # 0.03 m; a disc of radius 0.05 m centred on its axis penetrates it by 0.03 + 0.05 m.
    p = tmp_path / "s.toml"
    p.write_text(f'robot = "{ROBOT}"\nname = "t"\n[start]\njoints_rad = [0.0, 0.0, 0.0]\n[grasp]\npoint_m = [1.5, 0.5]\n'
                 '[[obstacles]]\nkind = "circle"\ncenter = [1.2, 0.0]\nradius = 0.05\n')
    sc = ff.load_capture_scenario(p)
    check = sc.check_trajectory(np.zeros((1, 6)))
    assert check.min_clearance[0] == pytest.approx(-0.08, abs=1e-9)
    assert check.n_violations == 1


def test_wilson_interval_matches_the_textbook_values() -> None:
    # Wilson (1927) score interval, z = 1.96: 0/10 -> [0, 0.2775], 10/10 -> [0.7225, 1], 5/10 -> [0.2366, 0.7634].
    for (k, n), (lo, hi) in (((0, 10), (0.0, 0.2775)), ((10, 10), (0.7225, 1.0)), ((5, 10), (0.2366, 0.7634))):
        a, b = wilson_interval(k, n)
        assert a == pytest.approx(lo, abs=1e-4) and b == pytest.approx(hi, abs=1e-4)
    assert all(math.isnan(x) for x in wilson_interval(0, 0))


def test_bench_capture_writes_rows_and_a_summary(tmp_path: Path) -> None:
    out = tmp_path / "bench"
    res = CliRunner().invoke(app, ["bench", "capture", "--problems", "2", "--seed", "0", "--out", str(out)])
    assert res.exit_code == 0, res.output
    with open(out / "results.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["problem"] for r in rows] == [f"gen-paper_3link-s0-{i:04d}" for i in range(2)]
    for r in rows:
        assert r["variant"] == "unoptimized" and r["status"] in ff.capture.STATUSES
        if r["status"] == "exact":
            assert r["checks_ok"] == "True" and float(r["open_loop_goal_error_m"]) <= 1e-3
        assert (out / "problems" / f"{r['problem']}.toml").is_file()
    summary = json.loads((out / "summary.json").read_text())
    s = summary["results"]["unoptimized"]
    assert s["problems"] == 2 and s["exact"] == sum(r["status"] == "exact" for r in rows)
    lo, hi = s["exact_rate_wilson95"]
    assert 0.0 <= lo <= s["exact_rate"] <= hi <= 1.0
    assert "median" in s["time_s"]["total"] and "unoptimized:" in res.output
    bad = CliRunner().invoke(app, ["bench", "capture", "--problems", "0", "--out", str(out)])
    assert bad.exit_code == 2 and "`n`" in bad.output
