"""Issue 12: tracking where the momentum method's planned passes fail (docs/decisions.md,
"Tracking holds its charts, then bends the orientation profile"). Two generated problems of
seed 0 whose every attempt ended `tracking_failed` on main at session 6, each planned with
default options like `freefloat bench capture` does:

- 3-joint problem 85: every tree's path is the straight segment to the grasp; the planned passes
  oscillated at 1.2 mm because the waypoint after the start picks its elbow angle from a
  0.02 rad grid, and the grid point changed from pass to pass with the attitude. The passes that
  hold each waypoint's chart coordinate converge.
- 4-joint problem 20: at the attitude the motion produces near the grasp no orientation near
  the planned one keeps d_safe (0.047 m at best); a bent orientation profile along the same
  path moves the base another way and is clear.

Each plan must be exact and pass the result checks (goal within 1 mm, every sample at least
d_safe from every obstacle by the core's exact distances, joint limits, open-loop execution
within 1 mm)."""

from __future__ import annotations

import numpy as np
import pytest

import freefloat as ff
from freefloat.capture.generator import D_SAFE_M

from capture_helpers import ROOT


def failed_checks(sc: ff.CaptureScenario) -> str:
    """Plans `sc` with its own options (a generated problem: the default d_safe); '' when exact
    and every result check holds."""
    result = ff.plan_capture(sc)
    if result.status != "exact":
        return f"{result.status}: {result.message}"
    s = result.summary
    check = sc.check_trajectory(result.trajectory.q)
    grasp = np.array(sc.file.grasp.point_m)
    failed = [name for name, ok in (
        ("goal error", s["goal_error_m"] <= 1e-3),
        ("collisions", check.collisions == [] and check.joint_limits_ok),
        ("clearance", check.min_clearance.min() >= D_SAFE_M),
        ("final point", np.linalg.norm(result.trajectory.ee[-1] - grasp) <= 1e-3),
        ("open-loop goal error", s["sim_goal_error_m"] <= 1e-3)) if not ok]
    return ", ".join(failed)


@pytest.mark.parametrize(("robot", "index"), [("paper_3link", 85), ("planar_4link", 20)])
def test_a_generated_problem_tracking_used_to_fail_plans_exact(robot: str, index: int) -> None:
    (problem,) = ff.generate_capture_problems(1, seed=0, robot=ROOT / "robots" / f"{robot}.toml", first=index)
    assert problem.name == f"gen-{robot}-s0-{index:04d}"
    assert failed_checks(problem.scenario) == ""
