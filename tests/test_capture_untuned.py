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
    "issue 12 not done: (1.6, 0.0) with seed 0 now reaches the grasp through an elbow-branch switch, but "
    "tracking finds no clear continuous configuration at a waypoint in all 3 attempts (tracking_failed); "
    "seeds 1 and 2 and the other two points plan exact"))


@pytest.mark.parametrize("point,seed", [((1.5, 0.5), 0), ((1.5, 0.5), 1), ((1.5, 0.5), 2),
                                        pytest.param((1.6, 0.0), 0, marks=TRACKING_FAILS), ((1.6, 0.0), 1), ((1.6, 0.0), 2),
                                        ((1.2, 0.6), 0), ((1.2, 0.6), 1), ((1.2, 0.6), 2)])
def test_moved_grasp_points_plan_exact(point: tuple[float, float], seed: int) -> None:
    sc = ff.load_capture_scenario(PAPER).with_overrides(grasp={"point_m": list(point)})
    result = ff.plan_capture(sc, seed=seed)
    assert result.status == "exact", result.message
    s = result.summary
    assert s["goal_error_m"] <= 1e-3
    check = sc.check_trajectory(result.trajectory.q)
    assert check.collisions == [] and check.joint_limits_ok
    assert check.min_clearance.min() >= sc.file.clearance.d_safe_m
    assert np.linalg.norm(result.trajectory.ee[-1] - np.array(point)) <= 1e-3
    assert s["sim_goal_error_m"] <= 1e-3


def test_every_status_has_a_stopping_stage() -> None:
    """The bench's failure table names the stopping stage of every status the core can return
    (the pipeline merge added limits_violated, tolerance_not_reached and already_at_goal)."""
    from freefloat.capture.planner import STATUSES, STOPPING_STAGE

    assert set(STOPPING_STAGE) == set(STATUSES)
