"""The multi-layer optimization (issue 5): energy and torque layers as ``optimization.policy``
``greedy`` / ``dp`` of the capture pipeline, on the three shipped capture scenarios.

Each plan is written to ``trajectory.csv`` and the CSV's torques are replayed open loop (no
feedback) through the forward simulation of the full dynamics; the replay must reproduce the
planned joint motion (1e-3 rad), keep every body d_safe from every obstacle at every sample
(exact distances), respect the joint limits, end within 1 mm of the grasp point, and move the
base. The system kinetic energy T = ½ q̇ᵀ H* q̇ along the plan is checked against Pinocchio's.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import freefloat as ff
from freefloat._toml import load_model
from freefloat.compare.run import VARIANTS
from freefloat.errors import ScenarioError
from freefloat.robot.pinocchio_model import build
from freefloat.robot.file import RobotFile

from capture_helpers import BASE, read_csv, replay, write_scenario

ROOT = Path(__file__).parent.parent
SCENARIOS = ("paper_capture", "capture_base_fixed", "capture_cluttered")
POLICIES = ("greedy", "dp")

@pytest.fixture(scope="module")
def plans(tmp_path_factory: pytest.TempPathFactory) -> dict[tuple[str, str], tuple[ff.CaptureResult, np.ndarray]]:
    out = {}
    for name in SCENARIOS:
        sc = ff.load_capture_scenario(ROOT / "scenarios" / f"{name}.toml")
        for policy in POLICIES:
            res = ff.plan_capture(sc, optimization={"policy": policy})
            d = tmp_path_factory.mktemp(f"{name}-{policy}")
            res.write(d, figures=False, gif=False)
            out[(name, policy)] = (res, read_csv(d / "trajectory.csv")[1])
    return out


def _assert_capture_checks(res: ff.CaptureResult, data: np.ndarray) -> None:
    """Issue 4's checks on the open-loop replay of trajectory.csv (rows ``data``): the torques
    reproduce the planned joint motion (1e-3 rad), every body keeps d_safe from every obstacle at
    every replayed sample (exact distances), the joint limits hold, the end effector ends within
    1 mm of the grasp point, and the base moved and turned."""
    assert res.status == "exact", res.message
    sc = res.scenario
    sim, _ = replay(sc, data)
    planned = np.column_stack([data[:, 1:4], data[:, 7:10]])
    n = min(len(sim.q), len(planned))
    assert n >= len(planned) - 1
    # Independent dynamics check: the torques alone reproduce the planned joint motion.
    drift = float(np.max(np.abs(sim.q[:n, 3:] - planned[:n, 3:])))
    assert drift < 1e-3, drift
    d_safe = sc.file.clearance.d_safe_m
    check = sc.check_trajectory(sim.q)
    assert check.collisions == [] and check.min_clearance.min() >= d_safe
    lim = np.array([b["position_limits"] for b in sc.robot.bodies() if b["kind"] == "revolute"])
    assert np.all(sim.q[:, 3:] >= lim[:, 0]) and np.all(sim.q[:, 3:] <= lim[:, 1]) and check.joint_limits_ok
    ee_final = sc.robot.forward_kinematics(sim.q[-1]).ee_position[:2]
    assert np.linalg.norm(ee_final - sc.grasp_point) <= 1e-3
    assert np.linalg.norm(sim.q[-1, :2] - sim.q[0, :2]) > 1e-3 and abs(sim.q[-1, 2] - sim.q[0, 2]) > 1e-3


@pytest.mark.parametrize("policy", POLICIES)
@pytest.mark.parametrize("name", SCENARIOS)
def test_optimized_plan_passes_the_capture_checks_in_open_loop_replay(plans, name: str, policy: str) -> None:
    res, data = plans[(name, policy)]
    _assert_capture_checks(res, data)


@pytest.mark.parametrize("variant", ["unoptimized", "resolved-rate"])
@pytest.mark.parametrize("name", SCENARIOS)
def test_baseline_plan_passes_the_capture_checks_in_open_loop_replay(name: str, variant: str, tmp_path: Path) -> None:
    """Every variant passes the checks. The baselines keep the tree's corners, which put kinks
    into τ(t); between 5 ms samples linear interpolation misses an impulse ≈ Δτ̇ dt²/8 that open
    loop turns into a rate error (unoptimized paper_capture: 1.9e-3 rad at 5 ms, 5.0e-4 at 2.5 ms,
    1.3e-4 at 1.25 ms — the dt² of sampling, not of the plan). So these replays use 2.5 ms
    samples (and 2.5 ms simulation steps, which sample_dt_s may not undercut)."""
    sc = ff.load_capture_scenario(ROOT / "scenarios" / f"{name}.toml")
    overrides = VARIANTS[variant].overrides  # exactly what `freefloat compare` plans
    res = ff.plan_capture(sc, **overrides, simulation={"dt_s": 0.0025, "sample_dt_s": 0.0025})
    res.write(tmp_path, figures=False, gif=False)
    _assert_capture_checks(res, read_csv(tmp_path / "trajectory.csv")[1])


@pytest.mark.parametrize("name", SCENARIOS)
def test_dp_reaches_at_most_the_greedy_objective_on_the_same_candidates(plans, name: str) -> None:
    greedy, _ = plans[(name, "greedy")]
    dp, _ = plans[(name, "dp")]
    g, d = greedy.summary, dp.summary
    assert math.isnan(g["greedy_objective"]) and math.isfinite(g["torque_objective"])
    assert d["torque_objective"] <= d["greedy_objective"]
    # Same seed, same energy layer and tracking: the same candidate sets, so the greedy run
    # reaches exactly the greedy objective the dp run reports.
    assert d["greedy_objective"] == pytest.approx(g["torque_objective"], rel=1e-12)


@pytest.fixture(scope="module")
def unoptimized() -> dict[str, ff.CaptureResult]:
    return {
        name: ff.plan_capture(ff.load_capture_scenario(ROOT / "scenarios" / f"{name}.toml"), optimization={"policy": "none"})
        for name in SCENARIOS
    }


@pytest.mark.parametrize("policy", POLICIES)
@pytest.mark.parametrize("name", SCENARIOS)
def test_each_stage_is_kept_only_when_it_lowers_the_executed_objective(plans, unoptimized, name: str, policy: str) -> None:
    res = plans[(name, policy)][0]
    s, stages = res.summary, res.stages
    assert [r["name"] for r in stages] == ["corner_rounding", "energy_layer", "torque_layer"]
    # The stages start from the unoptimized plan itself (a separate run with policy none).
    start = stages[0]["objective_before"]
    assert start == pytest.approx(unoptimized[name].summary["executed_objective"], rel=1e-12)
    best = start
    for r in stages:
        o, kept = r["objective_after"], r["kept"]
        assert r["objective_before"] == best and r["time_s"] >= 0.0
        # (the torque layer reports its last kept round, or its first round when none was kept)
        # (kept only for a relative gain above MIN_RELATIVE_GAIN = 1e-9, capture/candidate.rs)
        assert kept == (math.isfinite(o) and o < best * (1 - 1e-9)), (r, best)
        if kept:
            best = o
    assert s["executed_objective"] == pytest.approx(best, rel=1e-12)
    assert s["executed_objective"] <= start
    torque = stages[2]
    assert torque["kept"] == (not torque["detail"].startswith("0 "))


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_energy_layer_lowers_the_executed_kinetic_energy_integral(name: str) -> None:
    """With w_tau = 0 the executed objective is ∫T dt alone, the energy layer's own objective: its
    plan must lower it (its model is the executed motion's, crates/.../path_energy.rs)."""
    sc = ff.load_capture_scenario(ROOT / "scenarios" / f"{name}.toml")
    res = ff.plan_capture(sc, optimization={"policy": "greedy", "weight_torque": 0.0})
    energy = {r["name"]: r for r in res.stages}["energy_layer"]
    assert energy["kept"], res.stages
    assert energy["objective_after"] < res.stages[0]["objective_before"]
    assert res.summary["executed_objective"] <= energy["objective_after"]


def test_the_energy_layer_plan_is_kept_with_the_default_weights(plans) -> None:
    kept = [key for key, (res, _) in plans.items() if any(r["name"] == "energy_layer" and r["kept"] for r in res.stages)]
    assert kept, "the energy layer's plan never lowered the executed objective"


def test_executed_objective_is_the_integral_of_pinocchio_energy_and_torque(plans) -> None:
    res, _ = plans[("capture_cluttered", "dp")]
    p = build(load_model(RobotFile, ROOT / "robots" / "paper_3link.toml"))
    tr = res.trajectory
    energy = np.array([pin.computeKineticEnergy(p.model, p.data, q, p.T(q) @ v) for q, v in zip(tr.q, tr.v)])
    integrand = energy + np.sum(tr.tau**2, axis=1)  # default weights w_E = w_tau = 1
    assert res.summary["executed_objective"] == pytest.approx(np.trapezoid(integrand, tr.t), rel=1e-9)


def test_summary_metrics_agree_with_the_trajectory(plans) -> None:
    res, _ = plans[("paper_capture", "dp")]
    s, tr = res.summary, res.trajectory
    tau2 = np.sum(tr.tau**2, axis=1)
    assert s["torque_squared_integral_n2m2s"] == pytest.approx(np.trapezoid(tau2, tr.t), rel=1e-9)
    T = tr.t[-1] - tr.t[0]
    assert s["rms_tau_nm"] == pytest.approx(np.sqrt(np.trapezoid(tr.tau**2, tr.t, axis=0) / T), rel=1e-9)
    assert s["peak_joint_acc_rad_s2"] == pytest.approx(np.abs(tr.a[:, 3:]).max(axis=0), rel=1e-12)
    assert s["rms_joint_rate_rad_s"] == pytest.approx(np.sqrt(np.trapezoid(tr.v[:, 3:] ** 2, tr.t, axis=0) / T), rel=1e-9)
    assert set(ff.capture.LAYERS) <= set(res.timings_s) and res.timings_s["energy"] > 0 and res.timings_s["torque"] > 0
    assert len(res.ee_path_kinematic) >= 2 and res.ee_path_kinematic[0] == pytest.approx(res.ee_path[0])
    assert "torque_objective" in res.summary_dict()


def test_kinetic_energy_along_the_plan_matches_pinocchio(plans) -> None:
    res, _ = plans[("capture_cluttered", "greedy")]
    robot = res.scenario.robot
    p = build(load_model(RobotFile, ROOT / "robots" / "paper_3link.toml"))
    tr = res.trajectory
    for i in np.linspace(1, len(tr.t) - 2, 6).astype(int):
        q, v = tr.q[i], tr.v[i]
        hstar = robot.generalized_inertia(q)
        t_layer = 0.5 * v[3:] @ hstar @ v[3:]  # the energy layers' T = ½ q̇ᵀ H* q̇
        t_pin = pin.computeKineticEnergy(p.model, p.data, q, p.T(q) @ v)
        assert t_pin > 0 and t_layer == pytest.approx(t_pin, rel=1e-9, abs=1e-15)


def test_policy_none_is_the_default_plan() -> None:
    sc = ff.load_capture_scenario(ROOT / "scenarios" / "capture_cluttered.toml")
    a, b = ff.plan_capture(sc), ff.plan_capture(sc, optimization={"policy": "none"})
    assert np.array_equal(a.trajectory.q, b.trajectory.q) and np.array_equal(a.trajectory.tau, b.trajectory.tau)
    assert math.isnan(b.summary["torque_objective"]) and b.summary["energy_layer_moves"] == 0
    assert np.array_equal(b.ee_path_kinematic, b.ee_path)


def test_energy_map_is_finite_where_the_arm_reaches_and_nan_where_it_cannot() -> None:
    sc = ff.load_capture_scenario(ROOT / "scenarios" / "paper_capture.toml")
    m = sc.energy_map(np.array([1.5, 1.6, 5.0]), np.array([-0.6, 0.0]), 0.5)
    assert m.energy.shape == (2, 3) and m.orientation_rad.shape == (2, 3)
    assert np.all(np.isnan(m.energy[:, 2]))  # 5 m away: out of reach
    assert np.all(np.isfinite(m.energy[:, :2])) and np.all(m.energy[:, :2] > 0)
    with pytest.raises(ff.InvalidInputError):
        sc.energy_map([1.0], [0.0], "east")


def test_optimization_section_in_a_scenario_file(tmp_path: Path) -> None:
    ok = write_scenario(tmp_path, BASE + '[optimization]\npolicy = "dp"\nradius_m = 0.03\n')
    sc = ff.load_capture_scenario(ok)
    assert sc.spec()["optimization"] == {"policy": "dp", "radius_m": 0.03}
    for body, key in [('policy = "fast"', "optimization.policy"), ("samples = 0", "optimization.samples"),
                      ("weight_torque = -1.0", "optimization.weight_torque"), ("radius = 0.1", "optimization.radius")]:
        bad = write_scenario(tmp_path, BASE + f"[optimization]\n{body}\n")
        with pytest.raises(ScenarioError) as err:
            ff.load_capture_scenario(bad)
        assert str(bad) in str(err.value) and key in str(err.value), str(err.value)
    with pytest.raises(ScenarioError, match="optimization.policy"):
        ff.plan_capture(sc, optimization={"policy": "fastest"})


def test_resolved_rate_baseline_reaches_its_waypoints_but_a_link_cuts_the_clearance() -> None:
    """The position-only baseline (J_p*⁺ steps) tracks the same end-effector path within 0.1 mm,
    but its minimum-norm joint motion does not know the links' obstacles: on paper_capture the
    exact check finds a link closer than d_safe, and the status says so (not a later no_solution).
    The default pose task (the whole J*, the planned orientations) plans it exactly."""
    sc = ff.load_capture_scenario(ROOT / "scenarios" / "paper_capture.toml")
    res = ff.plan_capture(sc, tracking={"method": "resolved_rate", "resolved_rate_task": "position"})
    assert res.status == "in_collision", res.message
    assert res.summary["max_waypoint_error_m"] <= 1e-4
    # Independently of the status: the exact distances of the returned trajectory.
    check = sc.check_trajectory(res.trajectory.q)
    assert check.min_clearance.min() < sc.file.clearance.d_safe_m and check.collisions
    pose = ff.plan_capture(sc, tracking={"method": "resolved_rate"})
    assert pose.status == "exact", pose.message
    assert pose.summary["max_waypoint_error_m"] <= 1e-4
    assert sc.check_trajectory(pose.trajectory.q).min_clearance.min() >= sc.file.clearance.d_safe_m

def test_a_torque_layer_that_can_only_return_its_input_is_not_kept() -> None:
    # With a zero-width window the torque layer's only choice is the tracked profile itself;
    # re-tracking it moves J by float noise (~1e-13 relative), which must not count as a kept
    # stage (it did before the 1e-9 relative-gain rule).
    sc = ff.load_capture_scenario(ROOT / "scenarios" / "paper_capture.toml")
    stages = ff.plan_capture(sc, optimization={"policy": "dp", "orientation_steps": 0}).stages
    torque = {r["name"]: r for r in stages}["torque_layer"]
    assert not torque["kept"] and torque["detail"] == "0 round(s) kept"


def test_figures_16_and_17_are_written_for_optimized_plans_only(tmp_path: Path) -> None:
    sc = ff.load_capture_scenario(ROOT / "scenarios" / "capture_base_fixed.toml")
    dp = ff.plan_capture(sc, optimization={"policy": "dp"})
    written = {p.name for p in dp.write(tmp_path / "dp", gif=False)}
    assert {"fig16_energy_map.png", "fig17_dynamic_path.png"} <= written
    none = ff.plan_capture(sc, optimization={"policy": "none"})
    written = {p.name for p in none.write(tmp_path / "none", gif=False)}
    assert "fig15_path.png" in written and not written & {"fig16_energy_map.png", "fig17_dynamic_path.png"}
