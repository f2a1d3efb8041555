"""Planner runs through the Python API on every shipped scenario, with every returned path
checked by the exact segment test and against the exact shortest path (an oracle lower bound)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import freefloat as ff

# The 2D planning scenarios; capture scenarios (they name a robot) are tested in test_capture.py.
SCENARIOS = sorted(p for p in (Path(__file__).parent.parent / "scenarios").glob("*.toml") if not ff.capture.is_capture_scenario(p))


def test_three_scenarios_are_shipped() -> None:
    assert {p.stem for p in SCENARIOS} >= {"paper_2d", "narrow_passage", "cluttered"}


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_every_planner_succeeds_99_of_100_with_exactly_valid_paths(path: Path) -> None:
    sc = ff.load_scenario(path)
    world = sc.world()
    start, goal, tol = np.array(sc.problem.start), np.array(sc.problem.goal), sc.problem.goal_tolerance
    shortest = ff.shortest_path(world, start, goal)
    assert shortest is not None
    # No path into the goal disc can be shorter than the shortest path to its centre minus tol.
    lower_bound = shortest.length - tol
    for planner in ff.PLANNERS:
        exact = 0
        for seed in range(100):
            # The scenario's default limits, made reproducible: the iteration limit only, and
            # stopping at the first solution (success = a solution within the limits).
            r = ff.plan_scenario(sc, planner=planner, seed=seed, time_limit_s=None, first_solution=True)
            if r.status != "exact":
                continue
            exact += 1
            assert np.array_equal(r.path[0], start), f"{planner} seed {seed}: wrong start"
            assert np.linalg.norm(r.path[-1] - goal) <= tol, f"{planner} seed {seed}: misses the goal"
            assert world.is_path_valid(r.path), f"{planner} seed {seed}: path collides"
            assert world.is_path_valid(r.simplified_path), f"{planner} seed {seed}: simplified path collides"
            assert r.length >= lower_bound - 1e-9, f"{planner} seed {seed}: {r.length} beats the exact shortest"
            assert r.stats["simplified_solution_length"] <= r.length + 1e-9
        assert exact >= 99, f"{path.stem}/{planner}: {exact}/100"


def test_same_seed_same_path() -> None:
    sc = ff.load_scenario(SCENARIOS[0])
    for planner in ff.PLANNERS:
        runs = [ff.plan_scenario(sc, planner=planner, seed=s, time_limit_s=None, max_iterations=2000) for s in (11, 11, 12)]
        assert runs[0].path.size > 0
        assert np.array_equal(runs[0].path, runs[1].path), planner
        assert np.array_equal(runs[0].tree.points, runs[1].tree.points), planner
        assert not np.array_equal(runs[0].path, runs[2].path), planner


def world() -> ff.World:
    return ff.World(bounds=((0, 0), (10, 10)), obstacles=[ff.Rect(min=(4, 4), max=(6, 6))])


def test_invalid_start_and_goal_are_statuses_that_say_where() -> None:
    r = ff.plan(world(), (5, 5), (9, 9), planner="rrt", seed=0)
    assert r.status == "invalid_start" and "(5, 5)" in r.message and "obstacle 1" in r.message
    assert r.path.shape == (0, 2)
    r = ff.plan(world(), (1, 1), (11, 9), planner="rrt", seed=0)
    assert r.status == "invalid_goal" and "outside the bounds" in r.message


def test_bad_input_raises_clear_errors() -> None:
    with pytest.raises(ff.NonFiniteError, match="start"):
        ff.plan(world(), (math.nan, 1), (9, 9))
    with pytest.raises(ff.UnknownPlannerError, match="improved_rrt_star"):
        ff.plan(world(), (1, 1), (9, 9), planner="prm")
    with pytest.raises(ff.UnknownOptionError, match="goal_bias"):
        ff.plan(world(), (1, 1), (9, 9), planner="rrt", stepsize=1.0)
    with pytest.raises(ff.InvalidParameterError, match="step"):
        ff.plan(world(), (1, 1), (9, 9), planner="rrt", step=-1.0)
    with pytest.raises(ff.OptionTypeError, match="fast_growing"):
        ff.plan(world(), (1, 1), (9, 9), planner="improved_rrt_star", fast_growing="yes")
    with pytest.raises(ff.InvalidParameterError, match="time_limit_s"):
        ff.plan(world(), (1, 1), (9, 9), time_limit_s=0.0)
    with pytest.raises(ff.InvalidParameterError, match="seed"):
        ff.plan(world(), (1, 1), (9, 9), seed=-3)
    with pytest.raises(ff.InvalidParameterError, match="radius"):
        ff.World(bounds=((0, 0), (1, 1)), obstacles=[ff.Circle.model_construct(center=(0.5, 0.5), radius=-1.0)])
    with pytest.raises(ff.DimensionMismatchError, match="start"):
        ff.plan(world(), (1, 1, 1), (9, 9))
    with pytest.raises(ff.InvalidParameterError, match="max_iterations"):
        ff.plan(world(), (1, 1), (9, 9), max_iterations=-5)
    with pytest.raises(ff.InvalidParameterError, match="goal_tolerance"):
        ff.plan(world(), (1, 1), (9, 9), goal_tolerance=-1.0)
    with pytest.raises(ff.InvalidParameterError, match="termination"):
        ff.plan(world(), (1, 1), (9, 9), time_limit_s=None, max_iterations=None)
    # Something else than a World (e.g. a scenario's `world` method, not called) is named.
    sc = ff.load_scenario(Path(__file__).parent.parent / "scenarios/paper_2d.toml")
    with pytest.raises(ff.OptionTypeError, match=r"`world`.*scenario\.world\(\)"):
        ff.plan(sc.world, (1, 1), (9, 9))
    with pytest.raises(ff.OptionTypeError, match="`world`"):
        ff.shortest_to_goal_region("paper_2d", (1, 1), (9, 9), 0.5)
    # Errors caused by bad input are ValueErrors too.
    with pytest.raises(ValueError):
        ff.plan(world(), (1, 1), (9, 9), planner="prm")


def test_empty_world_and_result_object() -> None:
    empty = ff.World(bounds=((0, 0), (10, 10)))
    r = ff.plan(empty, (1, 1), (9, 9), planner="rrt_star", seed=3, time_limit_s=None, max_iterations=3000)
    assert r.status == "exact" and r.solved
    # The shortcut of a path in an empty world is the straight line of length 8√2.
    assert r.simplified_path.shape == (2, 2)
    assert r.stats["simplified_solution_length"] == pytest.approx(8 * math.sqrt(2), abs=0.5 + 1e-9)
    assert r.tree.points.shape[1] == 2 and r.tree.parents[0] == -1
    d = r.to_dict(include_tree=True)
    text = json.dumps(d)  # JSON-ready
    for key in ("status", "planner", "seed", "path", "length", "stats"):
        assert key in d
    assert json.loads(text)["stats"]["seed"] == 3


def test_shortest_path_hand_solved() -> None:
    # Square [4, 6]² between (0, 0) and (10, 10): bend at a corner, 2·√(4² + 6²).
    sp = ff.shortest_path(ff.World(bounds=((-1, -1), (11, 11)), obstacles=[ff.Rect(min=(4, 4), max=(6, 6))]), (0, 0), (10, 10))
    assert sp is not None and sp.length == pytest.approx(2 * math.sqrt(52), abs=1e-6)
    # Unit disc between (-2, 0) and (2, 0): two tangents √3 and an arc of π/3.
    sp = ff.shortest_path(ff.World(bounds=((-3, -3), (3, 3)), obstacles=[ff.Circle(center=(0, 0), radius=1)]), (-2, 0), (2, 0), circle_segments=512)
    assert sp is not None and sp.length == pytest.approx(2 * math.sqrt(3) + math.pi / 3, rel=1e-4)


def test_improved_rrt_star_switches() -> None:
    sc = ff.load_scenario(SCENARIOS[0])
    for off in ("goal_sampling", "fast_growing", "steer_library"):
        r = ff.plan_scenario(sc, seed=1, time_limit_s=None, first_solution=True, **{off: False})
        assert r.status == "exact" and r.options == {off: False}


def test_shortest_to_goal_region() -> None:
    empty = ff.World(bounds=((-1, -1), (10, 10)))
    # 3-4-5 triangle, minus the 0.5 m tolerance of the goal disc.
    assert ff.shortest_to_goal_region(empty, (0, 0), (3, 4), 0.5) == pytest.approx(4.5, abs=1e-9)


def test_plan_fetches_the_tree_on_request_and_counts_every_check() -> None:
    # Issue 16, item 5. In an empty world every RRT-Connect extension is one nearest-state query
    # and one motion check that succeeds and adds one state, so both counters equal the states
    # beyond the two roots; the tree is not converted until it is asked for.
    empty = ff.World(bounds=((0, 0), (100, 100)))
    for seed in range(3):
        r = ff.plan(empty, (10, 50), (70, 50), planner="rrt_connect", seed=seed, time_limit_s=None, max_iterations=100)
        assert r.solved
        assert "tree" not in r.__dict__ and not isinstance(r.tree_source, ff.Tree), "the tree is fetched lazily"
        grown = r.stats["graph_states"] - 2
        assert grown >= 30  # 60 m between the roots, 2 m steps
        assert r.stats["motion_validity_checks"] == grown == r.stats["nearest_neighbor_queries"]
        assert r.tree.points.shape == (r.stats["graph_states"], 2)
        assert int(np.sum(r.tree.parents < 0)) == 2 and r.tree is r.tree  # two roots; converted once
    # Every counter of the improved RRT* is counted (none is always zero).
    r = ff.plan(empty, (10, 50), (70, 50), planner="improved_rrt_star", seed=0, time_limit_s=None, max_iterations=200)
    assert r.stats["motion_validity_checks"] > r.stats["graph_motions"] > 0
    assert r.stats["nearest_neighbor_queries"] >= r.stats["iterations"] == 200
