"""Scenario files: the shipped ones load; bad ones fail naming the file, key path and value."""

from __future__ import annotations

from pathlib import Path

import pytest

import freefloat as ff

ROOT = Path(__file__).parent.parent / "scenarios"

GOOD = """
name = "t"
[bounds]
min = [0.0, 0.0]
max = [10.0, 10.0]
[problem]
start = [1.0, 1.0]
goal = [9.0, 9.0]
[[obstacles]]
kind = "circle"
center = [5.0, 5.0]
radius = 1.0
"""


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "s.toml"
    p.write_text(text)
    return p


def test_shipped_scenarios() -> None:
    paper = ff.load_scenario(ROOT / "paper_2d.toml")
    assert paper.problem.start == (5.0, 5.0) and paper.problem.goal == (95.0, 95.0)
    assert paper.bounds.min == (0.0, 0.0) and paper.bounds.max == (100.0, 100.0)
    cluttered = ff.load_scenario(ROOT / "cluttered.toml")
    assert len(cluttered.obstacles) >= 40
    assert {o.kind for o in cluttered.obstacles} == {"circle", "rect", "rotated_rect", "polygon"}
    ff.load_scenario(ROOT / "narrow_passage.toml")


def test_good_file_and_defaults(tmp_path: Path) -> None:
    sc = ff.load_scenario(write(tmp_path, GOOD))
    assert sc.problem.goal_tolerance == 0.5 and sc.planner.name == "improved_rrt_star"


@pytest.mark.parametrize(
    ("old", "new", "key", "value"),
    [
        ("radius = 1.0", "radius = -1.0", "obstacles[0].radius", -1.0),
        ("radius = 1.0", "raduis = 1.0", "obstacles[0].raduis", 1.0),
        ('kind = "circle"', 'kind = "blob"', "obstacles[0]", {"kind": "blob", "center": [5.0, 5.0], "radius": 1.0}),
        ("start = [1.0, 1.0]", "start = [5.0, 5.0]", "problem.start", [5.0, 5.0]),
        ("goal = [9.0, 9.0]", "goal = [19.0, 9.0]", "problem.goal", [19.0, 9.0]),
        ("max = [10.0, 10.0]", "max = [10.0, nan]", "bounds.max[1]", float("nan")),
    ],
)
def test_bad_files_name_file_key_and_value(tmp_path: Path, old: str, new: str, key: str, value: object) -> None:
    path = write(tmp_path, GOOD.replace(old, new))
    with pytest.raises(ff.ScenarioError) as info:
        ff.load_scenario(path)
    err = info.value
    assert err.file == str(path)
    assert err.key_path == key
    if key == "obstacles[0]":
        assert "'blob'" in err.problem and "'kind'" in err.problem and "'circle'" in err.problem
    if isinstance(value, float) and value != value:
        assert err.value != err.value
    else:
        assert err.value == value


def test_unknown_planner_and_option_in_file(tmp_path: Path) -> None:
    with pytest.raises(ff.ScenarioError) as info:
        ff.load_scenario(write(tmp_path, GOOD + '[planner]\nname = "rrt_starr"\n'))
    assert info.value.key_path == "planner.name" and "improved_rrt_star" in info.value.problem
    with pytest.raises(ff.ScenarioError) as info:
        ff.load_scenario(write(tmp_path, GOOD + "[planner.options.rrt]\nstepsize = 1.0\n"))
    assert info.value.key_path == "planner.options.rrt.stepsize" and "goal_bias" in info.value.problem


def test_non_convex_polygon_is_named(tmp_path: Path) -> None:
    text = GOOD + '[[obstacles]]\nkind = "polygon"\nvertices = [[1.0, 5.0], [3.0, 5.0], [2.0, 5.5], [2.0, 8.0]]\n'
    with pytest.raises(ff.ScenarioError, match=r"obstacles\[1\]\.vertices"):
        ff.load_scenario(write(tmp_path, text))


@pytest.mark.parametrize(
    ("table", "key", "value", "says"),
    [
        ("improved_rrt_star", "step", "-1.0", "> 0"),
        ("improved_rrt_star", "directions", "1.5", "an integer ≥ 4"),
        ("rrt", "goal_bias", "1.5", "≤ 1"),
        ("rrt_star", "neighborhood", '"ball"', "k_nearest, radius"),
        ("rrt_connect", "step", "true", "a number"),
        # The bounds are 10 × 10 m: the minimum step is 1e-4 × 10√2 = 1.414e-3 m.
        ("lazy_rrt", "step", "1e-3", "0.001414213562373095"),
    ],
)
def test_bad_option_values_name_file_and_key_path(tmp_path: Path, table: str, key: str, value: str, says: str) -> None:
    path = write(tmp_path, GOOD + f"[planner.options.{table}]\n{key} = {value}\n")
    with pytest.raises(ff.ScenarioError) as info:
        ff.load_scenario(path)
    err = info.value
    assert err.file == str(path)
    assert err.key_path == f"planner.options.{table}.{key}"
    assert f"`{key}`" in err.problem and says in err.problem, err.problem
    assert str(path) in str(err)


def test_options_checked_together_against_the_world(tmp_path: Path) -> None:
    # Each value alone is fine, but the detailed step 1e-2 × 0.1 = 1e-3 m is below the minimum
    # 1e-4 × 10√2 = 1.414e-3 m of this 10 × 10 m world.
    path = write(tmp_path, GOOD + "[planner.options.improved_rrt_star]\nstep = 1e-2\ndetail_step_factor = 0.1\n")
    with pytest.raises(ff.ScenarioError) as info:
        ff.load_scenario(path)
    assert info.value.key_path == "planner.options.improved_rrt_star.detail_step_factor"
    assert "detail_step_factor × step" in info.value.problem
    # Good values still load.
    ok = write(tmp_path, GOOD + "[planner.options.improved_rrt_star]\nstep = 1.5\ndirections = 36\nfast_growing = false\n")
    assert ff.load_scenario(ok).planner.options["improved_rrt_star"]["step"] == 1.5
