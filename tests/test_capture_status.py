"""Issue 11, "status means what it says": the reproductions of the capture part, each a clear
error or a correct non-``exact`` status (never a wrong ``exact``, a traceback or an IndexError)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import freefloat as ff

ROOT = Path(__file__).parent.parent
PAPER = ROOT / "scenarios" / "paper_capture.toml"


def _limits(res: ff.CaptureResult) -> tuple[np.ndarray, np.ndarray]:
    robot = res.scenario.robot
    rate = np.array([j["velocity_limit"] for j in robot.spec.to_core_dict()["dh"]["rows"]])
    tau = np.array([j["torque_limit"] for j in robot.spec.to_core_dict()["dh"]["rows"]])
    return rate, tau


def test_a_trajectory_that_breaks_the_rate_limits_is_not_exact() -> None:
    # Issue 11: duration_s = 0.1 was `exact` at 116 rad/s against 1 rad/s.
    res = ff.plan_capture(PAPER, time_law={"duration_s": 0.1})
    assert res.status == "limits_violated", res.message
    rate, _ = _limits(res)
    # The numbers in the message are the summary's peaks, above the robot file's limits.
    assert max(np.array(res.summary["peak_joint_rate_rad_s"]) / rate) > 1.0
    assert "rad/s" in res.message and "limit" in res.message


def test_a_duration_shorter_than_one_sample_is_not_exact() -> None:
    # Issue 11: duration_s = 1e-9 was `exact` with one sample, the arm still at the start. Since
    # issue 12 the output rows always end at the duration (the knot-aligned rows of the torque
    # profile), so the rows reach the grasp, but only by moving the joints ~1 rad in 1e-9 s:
    # rates of ~1e9 rad/s against the robot file's 1 rad/s, i.e. limits_violated, never exact.
    res = ff.plan_capture(PAPER, time_law={"duration_s": 1e-9})
    assert res.status == "limits_violated", res.message
    rate, _ = _limits(res)
    assert max(np.array(res.summary["peak_joint_rate_rad_s"]) / rate) > 1e6
    assert "rad/s" in res.message and "limit" in res.message and "time_law.duration_s" in res.message


def test_a_short_duration_or_a_stiff_feedback_is_a_status_not_an_exception() -> None:
    # Issue 12: duration_s = 0.05 and simulation.kp = 1e12 raised NotPositiveDefiniteError from
    # inside the capture. 0.05 s over the ~1.6 m path is ~30 m/s of end-effector speed: the rates
    # break the 1 rad/s limits. kp = 1e12 N m/rad makes the feedback's rate ~1e6 /s, which RK4 at
    # dt_s = 5 ms cannot integrate (stability needs rate * dt < 2.8).
    res = ff.plan_capture(PAPER, time_law={"duration_s": 0.05})
    assert res.status == "limits_violated", res.message
    assert "time_law.duration_s" in res.message
    res = ff.plan_capture(PAPER, simulation={"kp": 1e12})
    assert res.status == "tolerance_not_reached", res.message
    assert "simulation.kp" in res.message and "simulation.dt_s" in res.message


def test_every_exact_plan_holds_the_tolerance_and_the_limits() -> None:
    res = ff.plan_capture(PAPER)
    assert res.status == "exact", res.message
    s = res.summary
    tol = res.scenario.file.grasp.tolerance_m or 1e-3
    rate, tau = _limits(res)
    assert s["goal_error_m"] <= tol and s["sim_goal_error_m"] <= tol
    assert np.all(np.array(s["peak_joint_rate_rad_s"]) <= rate * (1 + 1e-9))
    assert np.all(np.array(s["peak_tau_nm"]) <= tau * (1 + 1e-9))


@pytest.mark.parametrize("tolerance", [1e-12, 0.0, -1.0, 2.0])
def test_grasp_tolerance_is_validated(tolerance: float) -> None:
    # 1e-12 m is below the tracking's own tolerance (1e-4 m): it could never be met.
    with pytest.raises(ff.ScenarioError) as err:
        ff.plan_capture(PAPER, grasp={"tolerance_m": tolerance})
    assert err.value.key_path == "grasp.tolerance_m" and "tracking.tolerance_m" in str(err.value)


def test_a_tracking_tolerance_above_the_grasp_tolerance_is_an_error() -> None:
    # Issue 11: tracking.tolerance_m = 1.0 on capture_cluttered was `exact` 0.286 m away.
    with pytest.raises(ff.ScenarioError) as err:
        ff.plan_capture(ROOT / "scenarios" / "capture_cluttered.toml", tracking={"tolerance_m": 1.0})
    assert err.value.key_path == "grasp.tolerance_m"
    # The file leaves grasp.tolerance_m out: the message shows the value in force (the
    # documented default, 1 mm), not None, and names the tracking tolerance that is too large.
    assert err.value.value == pytest.approx(1e-3)
    assert "tracking.tolerance_m = 1 m" in str(err.value)


def test_a_start_at_the_grasp_point_is_already_at_goal() -> None:
    first = ff.plan_capture(PAPER)
    ee0 = first.trajectory.ee[0]
    res = ff.plan_capture(PAPER, grasp={"point_m": (float(ee0[0]), float(ee0[1]))})
    assert res.status == "already_at_goal", res.message
    assert len(res.trajectory.t) == 0 and res.trajectory.q.shape == (0, res.scenario.robot.nq)
    assert "within grasp.tolerance_m" in res.message
    # The summary and the JSON view work without a trajectory (was an IndexError).
    assert res.summary_dict()["n_samples"] == 0 and res.to_dict()["status"] == "already_at_goal"


def test_the_overall_time_limit_is_validated() -> None:
    with pytest.raises(ff.ScenarioError) as err:
        ff.plan_capture(PAPER, time_limit_s=-1.0)
    assert err.value.key_path == "time_limit_s"


@pytest.mark.parametrize(("override", "key", "allowed"), [
    ({"time_law": {"duration_s": 1e9}}, "time_law.duration_s", "at most 1e6 trajectory samples"),
    ({"time_law": {"max_ee_speed_m_s": 1e-12}}, "time_law.max_ee_speed_m_s", "at most 1e6 trajectory samples"),
    # The motion is of a usual length (~30 s): the message names the step the user lowered.
    ({"simulation": {"dt_s": 1e-7, "sample_dt_s": 1e-7}}, "invalid value for `simulation.sample_dt_s`: 1e-7", "the limit is 1e6"),
])
def test_sample_and_step_counts_are_bounded_before_any_work(override: dict, key: str, allowed: str) -> None:
    # Issue 11: these aborted the process (TB-sized arrays) or ran for minutes.
    with pytest.raises(ff.InvalidInputError) as err:
        ff.plan_capture(PAPER, **override)
    text = str(err.value)
    assert key in text and allowed in text and str(PAPER) in text, text


@pytest.mark.parametrize("key", ["ee_step_m", "delta_m"])
def test_checker_steps_are_bounded_by_the_checks_they_make(key: str) -> None:
    with pytest.raises(ff.ScenarioError) as err:
        ff.plan_capture(PAPER, checker={key: 1e-12})
    assert err.value.key_path == f"checker.{key}" and "the limit is 1e5" in str(err.value)


def test_compare_at_the_goal_judges_nothing_as_improved() -> None:
    # Issue 11: every variant was `exact` with 0 samples and "every metric improved".
    sc = ff.load_capture_scenario(PAPER)
    ee0 = ff.plan_capture(sc).trajectory.ee[0]  # the start end-effector point (exact plan)
    at_goal = sc.with_overrides(grasp={"point_m": (float(ee0[0]), float(ee0[1]))})
    c = ff.compare(at_goal, variants=["unoptimized", "multi-layer"])
    assert {r.status for r in c.runs.values()} == {"already_at_goal"}
    assert "already_at_goal" in (c.comparable() or "") and c.changes() == {} and c.not_improved() == []
