"""Bad input to the Python planning API: each a clear error naming the argument."""

from __future__ import annotations

import math

import numpy as np
import pytest

import freefloat as ff
from freefloat.errors import DimensionMismatchError, InvalidParameterError, NonFiniteError


@pytest.fixture
def world() -> ff.World:
    return ff.World(bounds=((0, 0), (10, 10)), obstacles=[ff.Rect(min=(4, 4), max=(6, 6))])


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_queries_reject_non_finite_points(world: ff.World, bad: float) -> None:
    with pytest.raises(NonFiniteError, match="`point` must be finite"):
        world.clearance((bad, 1.0))
    with pytest.raises(NonFiniteError, match="`point`"):
        world.is_point_valid((1.0, bad))
    with pytest.raises(NonFiniteError, match="`a` must be finite"):
        world.is_segment_valid((bad, 1.0), (2.0, 2.0))
    with pytest.raises(NonFiniteError, match="`b` must be finite"):
        world.is_segment_valid((1.0, 1.0), (2.0, bad))
    # The native class checks too (it is reachable as freefloat._core.World).
    native = world._native
    with pytest.raises(NonFiniteError, match="`point`"):
        native.clearance(bad, 1.0)
    with pytest.raises(NonFiniteError, match="`a`"):
        native.is_segment_valid((bad, 1.0), (2.0, 2.0))
    with pytest.raises(NonFiniteError, match="`b`"):
        native.segment_clearance((1.0, 1.0), (bad, 2.0))


def test_finite_queries_unchanged(world: ff.World) -> None:
    # (1, 5) is 3 m left of the square's face x = 4.
    assert world.clearance((1.0, 5.0)) == 3.0
    assert world.is_segment_valid((1.0, 1.0), (3.0, 9.0)) is True
    assert world.is_segment_valid((1.0, 5.0), (9.0, 5.0)) is False


@pytest.mark.parametrize(
    ("bounds", "error"),
    [
        (((0,), (1, 1)), DimensionMismatchError),
        (((0, 0, 0), (1, 1)), DimensionMismatchError),
        (((0, 0),), DimensionMismatchError),
        (((0, 0), (1, 1), (2, 2)), DimensionMismatchError),
        ((("a", 0), (1, 1)), InvalidParameterError),
        (((None, 0), (1, 1)), InvalidParameterError),
        (5, InvalidParameterError),
    ],
)
def test_world_bounds_shape_and_type(bounds: object, error: type) -> None:
    with pytest.raises(error, match="`bounds`"):
        ff.World(bounds=bounds)  # type: ignore[arg-type]


def test_world_bounds_extent_must_be_finite() -> None:
    with pytest.raises(InvalidParameterError, match="`bounds`.*1e308"):
        ff.World(bounds=((-1e308, -1e308), (1e308, 1e308)))


def test_tiny_step_is_an_error_not_a_panic() -> None:
    # 10 × 10 m: minimum step 1e-4 × 10√2 = 1.414e-3 m.
    world = ff.World(bounds=((0, 0), (10, 10)))
    for planner in ff.PLANNERS:
        with pytest.raises(InvalidParameterError, match=r"`step`.*≥ 0\.001414213562373095"):
            ff.plan(world, (1, 1), (9, 9), planner=planner, step=1e-300, time_limit_s=0.1)


def test_is_path_valid_needs_a_point(world: ff.World) -> None:
    with pytest.raises(InvalidParameterError, match="`path`.*n ≥ 1"):
        world.is_path_valid(np.zeros((0, 2)))
    with pytest.raises(InvalidParameterError, match="`path`"):
        world.is_path_valid([])
    with pytest.raises(DimensionMismatchError, match="`path`"):
        world.is_path_valid(np.zeros((3, 3)))
    assert world.is_path_valid([(1.0, 1.0)]) is True
    assert world.is_path_valid([(5.0, 5.0)]) is False


def test_directions_message_says_integer() -> None:
    world = ff.World(bounds=((0, 0), (10, 10)))
    with pytest.raises(InvalidParameterError, match="`directions`: 1.5; allowed: an integer ≥ 4"):
        ff.plan(world, (1, 1), (9, 9), directions=1.5, time_limit_s=0.1)


def test_start_equal_to_goal_has_length_plus_zero() -> None:
    world = ff.World(bounds=((0, 0), (10, 10)))
    for planner in ff.PLANNERS:
        r = ff.plan(world, (3, 3), (3, 3), planner=planner, max_iterations=10)
        assert r.status == "exact"
        assert r.length == 0.0 and math.copysign(1.0, r.length) == 1.0, (planner, r.length)


def test_shortest_path_from_a_start_next_to_an_obstacle() -> None:
    # Start 1e-9 m right of the square [4, 6]² (outside the contact tolerance 1e-11 × 10 m,
    # inside the shortest path's growth δ = 1e-8 m); goal (3, 5): over a corner, 1 + 2 + √2 m.
    world = ff.World(bounds=((0, 0), (10, 10)), obstacles=[ff.Rect(min=(4, 4), max=(6, 6))])
    assert not world.is_point_valid((6 + 1e-10, 5))  # within the contact tolerance
    sp = ff.shortest_path(world, (6 + 1e-9, 5), (3, 5))
    assert sp is not None
    assert sp.length == pytest.approx(3 + math.sqrt(2), abs=1e-6)
    assert world.is_path_valid(sp.path)


def test_the_largest_rewire_factor_runs_and_larger_ones_are_clear_errors() -> None:
    # Issue 11: rewire_factor 1e8 asked kiddo for a k of ~4e8 · ln n slots (a 25 GB allocation,
    # SIGABRT) and 1e18 overflowed the capacity. k is now clamped to the tree size and the
    # factor bounded at 100: at 100 every state is a neighbour of every new state.
    world = ff.World(((0, 0), (100, 100)))
    for planner in ("rrt_star", "improved_rrt_star"):
        r = ff.plan(world, (5, 5), (95, 95), planner=planner, rewire_factor=100, max_iterations=300, time_limit_s=None)
        # 300 iterations of 2 m steps may fall short of the 127 m diagonal (RRT*): a status
        # with a checked path either way, and never more neighbours than states.
        assert r.status in ("exact", "approximate"), planner
        assert world.is_path_valid(r.path) and r.stats["graph_states"] <= 301
        for bad in (100.5, 1e8, 1e18):
            with pytest.raises(InvalidParameterError, match=r"`rewire_factor`.*≤ 100"):
                ff.plan(world, (5, 5), (95, 95), planner=planner, rewire_factor=bad, max_iterations=300, time_limit_s=None)
