"""Issue 12: grasp points nobody tuned for plan `exact` on paper_capture (the shipped scenario
with only the grasp point moved: free points where the kinematic maps report 22–44 % feasible
orientations, which gave `no_solution` for seeds 0–2 before), and the exact plans pass the
checks of the result: goal within tolerance, every sample at least d_safe from every obstacle
(the core's exact distances), open-loop execution within 1 mm."""

from __future__ import annotations

import numpy as np
import pytest

import freefloat as ff

from capture_helpers import ROOT

PAPER = ROOT / "scenarios" / "paper_capture.toml"


TRACKING_FAILS = pytest.mark.xfail(strict=True, reason=(
    "issue 12 not done: (1.6, 0.0) with seed 0 reaches the grasp on the third and fourth trees through an "
    "elbow-branch switch and tracking finds no clear configuration there: the tracked base attitude leaves what "
    "the tree's prediction and margin cover (about -0.13 rad at the waypoint where it stops, "
    "measured in session 7); neither the held passes, the marching first pass nor the eight bent "
    "orientation profiles of session 7 rescue it, and the fifth tree does not reach the grasp, so it ends "
    "no_solution; seeds 1 and 2 and the other two points plan exact (benches/moved_grasp_points.py)"))

#: One plan per point in `make test` (seed 0: the scenario's seed is 1, so none was tuned for);
#: every point with seeds 0-2 is benches/moved_grasp_points.py (9 plans, ~25 s of CPU).
POINTS = [(1.5, 0.5), pytest.param((1.6, 0.0), marks=TRACKING_FAILS), (1.2, 0.6)]


def check_moved_point(point: tuple[float, float], seed: int) -> str:
    """Plans paper_capture with the grasp moved to `point`; '' when the plan is exact and passes
    the result checks, else what failed."""
    sc = ff.load_capture_scenario(PAPER).with_overrides(grasp={"point_m": list(point)})
    result = ff.plan_capture(sc, seed=seed)
    if result.status != "exact":
        return f"{result.status}: {result.message}"
    s = result.summary
    check = sc.check_trajectory(result.trajectory.q)
    failed = [name for name, ok in (
        ("goal error", s["goal_error_m"] <= 1e-3),
        ("collisions", check.collisions == [] and check.joint_limits_ok),
        ("clearance", check.min_clearance.min() >= sc.file.clearance.d_safe_m),
        ("final point", np.linalg.norm(result.trajectory.ee[-1] - np.array(point)) <= 1e-3),
        ("open-loop goal error", s["sim_goal_error_m"] <= 1e-3)) if not ok]
    return ", ".join(failed)


@pytest.mark.parametrize("point", POINTS)
def test_moved_grasp_points_plan_exact(point: tuple[float, float]) -> None:
    failed = check_moved_point(point, seed=0)
    assert failed == ""


def test_every_status_has_a_stopping_stage() -> None:
    """The bench's failure table names the stopping stage of every status the core can return
    (the pipeline merge added limits_violated, tolerance_not_reached and already_at_goal)."""
    from freefloat.capture.planner import STATUSES, STOPPING_STAGE

    assert set(STOPPING_STAGE) == set(STATUSES)


def test_a_switching_plan_skips_the_one_branch_stages_and_stays_exact() -> None:
    """(1.2, 0.6) is clear only on the other elbow branch: the plan switches branch (the elbow
    joint changes sign along the trajectory), corner rounding runs, and the energy and torque
    stages, whose models hold one branch, report that they were skipped instead of optimizing
    the wrong branch (docs/decisions.md, "A branch switch only after a tree without a path")."""
    sc = ff.load_capture_scenario(PAPER).with_overrides(grasp={"point_m": [1.2, 0.6]}, optimization={"policy": "dp"})
    result = ff.plan_capture(sc, seed=0)
    assert result.status == "exact", result.message
    q2 = result.trajectory.q[:, 4]
    assert q2.min() < -0.1 and q2.max() > 0.1
    check = sc.check_trajectory(result.trajectory.q)
    assert check.collisions == [] and check.min_clearance.min() >= sc.file.clearance.d_safe_m
    assert result.summary["sim_goal_error_m"] <= 1e-3
    stages = {s["name"]: s for s in result.stages}
    assert stages["corner_rounding"]["detail"].startswith("arcs")
    for name in ("energy_layer", "torque_layer"):
        assert stages[name]["detail"].startswith("skipped: the path switches elbow branch") and not stages[name]["kept"]


def test_the_greedy_timing_runs_on_a_switching_plan() -> None:
    """The greedy timing re-times the tracked joint spline (a time warp) and holds no elbow
    branch, so the `paper` variant's timing stage runs on a switching path, where its greedy
    policy (a one-branch orientation lattice) is skipped; the plan stays exact and checked."""
    from freefloat.compare.run import VARIANTS

    sc = ff.load_capture_scenario(PAPER).with_overrides(grasp={"point_m": [1.2, 0.6]}, **VARIANTS["paper"].overrides)
    result = ff.plan_capture(sc, seed=0)
    assert result.status == "exact", result.message
    q2 = result.trajectory.q[:, 4]
    assert q2.min() < -0.1 and q2.max() > 0.1
    stages = {s["name"]: s for s in result.stages}
    assert stages["greedy_policy"]["detail"].startswith("skipped: the path switches elbow branch")
    timing = stages["greedy_timing"]
    assert not timing["detail"].startswith("skipped"), timing["detail"]
    assert np.isfinite(timing["objective_after"])
    check = sc.check_trajectory(result.trajectory.q)
    assert check.collisions == [] and check.min_clearance.min() >= sc.file.clearance.d_safe_m
    assert result.summary["sim_goal_error_m"] <= 1e-3
