"""Capture planning end to end, on every shipped capture scenario.

The plan is written by the CLI, read back from ``trajectory.csv`` and replayed through the
forward simulation of the full free-floating dynamics (``Robot.simulate``, Rust) with the CSV's
torques; the replayed motion is then checked with exact distances (``check_trajectory``), the
joint limits of the robot file, the grasp point of the scenario file and momentum conservation.
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import freefloat as ff
from freefloat.cli import app

from capture_helpers import BASE, Columns, Replay, read_csv, replay
from capture_helpers import write_scenario as _write

ROOT = Path(__file__).parent.parent
SCENARIOS = sorted(p.name for p in (ROOT / "scenarios").glob("*capture*.toml"))
runner = CliRunner()

# Written out by hand from the issue (not from the code under test), for a 3-joint arm.
COLUMNS = (["t", "base_x", "base_y", "base_theta", "base_vx", "base_vy", "base_omega", "q1", "q2", "q3", "dq1", "dq2", "dq3",
            "ddq1", "ddq2", "ddq3", "tau1", "tau2", "tau3", "ee_x", "ee_y", "min_clearance"])


def test_three_capture_scenarios_are_shipped() -> None:
    assert {"paper_capture.toml", "capture_base_fixed.toml", "capture_cluttered.toml"} <= set(SCENARIOS)
    # and one for each shipped arm of another length (issue 10)
    assert {f"capture_planar_{n}link.toml" for n in (2, 4, 7)} <= set(SCENARIOS)
    assert Columns(3).names() == COLUMNS


def _columns(name: str) -> Columns:
    """The CSV layout of the scenario's arm (its joint count from the robot file)."""
    return Columns(ff.load_capture_scenario(ROOT / "scenarios" / name).robot.n_joints)


@pytest.fixture(scope="module")
def planned(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Each shipped scenario planned once by the CLI; figures only for paper_capture (own test)."""
    out: dict[str, Path] = {}
    for name in SCENARIOS:
        d = tmp_path_factory.mktemp(name.removesuffix(".toml"))
        args = ["plan", str(ROOT / "scenarios" / name), "--out", str(d)]
        if name != "paper_capture.toml":
            args += ["--no-figures", "--no-gif"]
        res = runner.invoke(app, args)
        assert res.exit_code == 0, res.output
        assert "exact" in res.output and "wrote" in res.output and str(d) in res.output
        out[name] = d
    return out


def _read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    return read_csv(path)


def _limits(robot: ff.Robot) -> np.ndarray:
    return np.array([b["position_limits"] for b in robot.bodies() if b["kind"] in ("revolute", "prismatic")])


@pytest.mark.parametrize("name", SCENARIOS)
def test_csv_columns_are_exactly_the_specified_ones(planned: dict[str, Path], name: str) -> None:
    header, data = _read_csv(planned[name] / "trajectory.csv")
    c = _columns(name)
    assert header == c.names()
    assert data.shape[1] == c.width and data.shape[0] > 10
    t = data[:, 0]
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    # Starts and ends at rest (base and joints): the time law of the issue.
    assert np.allclose(data[0, c.base_v], 0, atol=1e-9) and np.allclose(data[0, c.dq], 0, atol=1e-9)
    assert np.allclose(data[-1, c.dq], 0, atol=1e-6) and np.allclose(data[-1, c.base_v], 0, atol=1e-6)


def _min_capsule_disc_clearance(sc: ff.CaptureScenario, qs: np.ndarray) -> float:
    """Smallest distance (m) between a link capsule (segment between joint origins / the EE,
    radius from the robot file) and a disc obstacle of the scenario, over all configurations."""
    kin = sc.robot.forward_kinematics_batch(qs)
    pts = np.concatenate([kin["body_positions"][:, 1:, :2], kin["ee_position"][:, None, :2]], axis=1)
    a, b = pts[:, :-1], pts[:, 1:]  # (N, n, 2) link segments
    radii = np.array([body["shape"]["radius_m"] for body in sc.robot.bodies()[1:]])
    best = np.inf
    for o in sc.file.obstacles:
        if o.kind != "circle":
            continue
        c = np.asarray(o.center)
        ab = b - a
        t = np.clip(np.sum((c - a) * ab, axis=2) / np.sum(ab * ab, axis=2), 0.0, 1.0)
        d = np.linalg.norm(a + t[..., None] * ab - c, axis=2) - radii - o.radius
        best = min(best, float(d.min()))
    return best


def _replay(name: str, data: np.ndarray) -> tuple[ff.CaptureScenario, Replay, float]:
    """Forward simulation of the full dynamics from the CSV's first state under the CSV's
    torques (:func:`capture_helpers.replay`)."""
    sc = ff.load_capture_scenario(ROOT / "scenarios" / name)
    sim, dt = replay(sc, data)
    return sc, sim, dt


@pytest.mark.parametrize("name", SCENARIOS)
def test_replayed_csv_is_collision_free_and_reaches_the_grasp_point(planned: dict[str, Path], name: str) -> None:
    _, data = _read_csv(planned[name] / "trajectory.csv")
    sc, sim, _ = _replay(name, data)
    c = Columns(sc.robot.n_joints)
    d_safe = sc.file.clearance.d_safe_m  # every shipped scenario states it
    assert d_safe is not None and d_safe > 0
    # The replay follows the planned motion sample by sample (it is a prediction, not a copy).
    planned_q = np.column_stack([data[:, c.base_q], data[:, c.q]])
    n = min(len(sim.q), len(planned_q))
    assert n >= len(planned_q) - 1
    ee_replay = sc.robot.ee_position_batch(sim.q[:n])[:, :2]
    assert np.max(np.linalg.norm(ee_replay - data[:n, c.ee], axis=1)) < 2e-3
    assert np.max(np.abs(sim.q[:n, 2] - planned_q[:n, 2])) < 1e-3  # base attitude, rad
    # Every body (base and links) at least d_safe from every obstacle at every sample (exact distances).
    check = sc.check_trajectory(sim.q)
    assert check.collisions == []
    assert check.min_clearance.min() >= d_safe, f"closest approach {check.min_clearance.min()} m < d_safe {d_safe} m"
    # Independently of the core's distances: every link capsule against every disc obstacle.
    assert _min_capsule_disc_clearance(sc, sim.q) >= d_safe
    # Joint limits of the robot file.
    lim = _limits(sc.robot)
    joints = sim.q[:, 3:]
    assert np.all(joints >= lim[:, 0]) and np.all(joints <= lim[:, 1]) and check.joint_limits_ok
    # Rate and torque limits of the robot file, on the replayed rates and the CSV's torques.
    joints_info = [b for b in sc.robot.bodies() if b["kind"] == "revolute"]
    assert np.all(np.abs(sim.v[:, 3:]) <= [b["velocity_limit"] for b in joints_info])
    assert np.all(np.abs(data[:, c.tau]) <= [b["torque_limit"] for b in joints_info])
    # The final end effector within 1 mm of the grasp point, inertial frame (issue 12: every plan's
    # open-loop replay), and the core's open-loop simulation is this replay: its goal error
    # agrees with ours to 10 µm (our RK4 at half the core's step, Pinocchio's dynamics).
    ee_final = sc.robot.forward_kinematics(sim.q[-1]).ee_position[:2]
    replay_error = float(np.linalg.norm(ee_final - sc.grasp_point))
    assert replay_error <= 1e-3
    summary = json.loads((planned[name] / "summary.json").read_text())
    assert abs(summary["sim_goal_error_m"] - replay_error) <= 1e-5, (summary["sim_goal_error_m"], replay_error)
    # The base was free: it moved and turned, and the system CoM stayed where it was (zero momentum).
    dx = np.linalg.norm(sim.q[-1, :2] - sim.q[0, :2])
    dtheta = abs(sim.q[-1, 2] - sim.q[0, 2])
    arm_mass = sc.robot.total_mass - sc.robot.bodies()[0]["mass_kg"]
    com0, com1 = (sc.robot.forward_kinematics(q).com[:2] for q in (sim.q[0], sim.q[-1]))
    assert np.linalg.norm(com1 - com0) < 1e-6
    # The arm's CoM moves by tens of centimetres, so the base must move by ~ (m_arm / M) of that.
    ee_shift = np.linalg.norm(ee_final - sc.robot.forward_kinematics(sim.q[0]).ee_position[:2])
    assert dx > 0.1 * arm_mass / sc.robot.total_mass * ee_shift, (dx, ee_shift)
    assert dtheta > 1e-3
    # Had the base been held at its start pose, the same joint angles would miss the grasp point.
    held = np.concatenate([sim.q[0, :3], sim.q[-1, 3:]])
    assert np.linalg.norm(sc.robot.forward_kinematics(held).ee_position[:2] - sc.grasp_point) > 5e-3


def _centreline_depth(robot: ff.Robot, qs: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    """For each configuration, how deep (m) the links' centre lines reach into a disc: radius
    minus the distance from its centre to the nearest link segment (joint origins to the EE)."""
    depth = np.empty(len(qs))
    for k, q in enumerate(qs):
        kin = robot.forward_kinematics(q)
        pts = np.vstack([kin.body_positions[1:, :2], kin.ee_position[None, :2]])
        best = np.inf
        for a, b in zip(pts[:-1], pts[1:]):
            t = np.clip(np.dot(centre - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
            best = min(best, float(np.linalg.norm(centre - (a + t * (b - a)))))
        depth[k] = radius - best
    return depth


def _one_violation_count(sc: ff.CaptureScenario, res: ff.CaptureResult, tmp_path: Path) -> None:
    """Issue 15: the plan's violation count is one number in the message, result.summary,
    summary.json and the Fig. 23b caption; check_trajectory, which sees only the rows, finds a
    subset of the plan's violations (docs/capture-outputs.md, "Violations")."""
    from freefloat.capture import plots as cp

    n = res.summary["n_violations"]
    assert n > 0 and res.summary_dict()["n_violations"] == n
    assert f"{n} violating sample(s)" in res.message
    cp.plot_ablation(res, tmp_path / "fig23b.png")
    assert f": {n} of {len(res.trajectory.t)} samples" in (tmp_path / "fig23b.txt").read_text()
    check = sc.check_trajectory(res.trajectory.q)
    at_rows = {(c["sample"], c["body"], c["obstacle"]) for c in check.collisions}
    assert at_rows <= {(c["sample"], c["body"], c["obstacle"]) for c in res.collisions}
    assert 0 < check.n_violations <= n


def test_plan_without_whole_arm_checking_collides_on_paper_capture(tmp_path: Path) -> None:
    sc = ff.load_capture_scenario(ROOT / "scenarios" / "paper_capture.toml")
    res = ff.plan_capture(sc, whole_arm_checking=False)
    assert len(res.trajectory.q) > 0, res.message
    assert res.status == "in_collision"  # never reported as exact
    check = sc.check_trajectory(res.trajectory.q)
    assert check.min_clearance.min() <= 0.0 and check.collisions
    assert {c["body"] for c in check.collisions} - {"base"}  # links, not the base
    # Independently of the core's distances: a link's centre line passes through obstacle 1
    # (a disc), i.e. the link cuts through it, as in Fig. 23b.
    disc = sc.file.obstacles[0]
    depth = _centreline_depth(sc.robot, res.trajectory.q, np.array(disc.center), disc.radius)
    assert depth.max() > 0.0, depth.max()
    # The end effector itself was kept clear (only it was checked).
    ee = res.trajectory.ee
    assert np.min(np.linalg.norm(ee - np.array(disc.center), axis=1)) > disc.radius
    _one_violation_count(sc, res, tmp_path)
    cli = runner.invoke(app, ["plan", str(ROOT / "scenarios" / "paper_capture.toml"), "--no-whole-arm-checking"])
    assert cli.exit_code == 1 and "in_collision" in cli.output
    # ... while the plan with whole-arm checking stays clear of every obstacle.
    ok = ff.plan_capture(sc)
    assert ok.status == "exact" and sc.check_trajectory(ok.trajectory.q).collisions == []
    assert _centreline_depth(sc.robot, ok.trajectory.q, np.array(disc.center), disc.radius).max() < -sc.file.clearance.d_safe_m


def test_cli_json_output(tmp_path: Path) -> None:
    out = tmp_path / "r.json"
    res = runner.invoke(app, ["plan", str(ROOT / "scenarios" / "capture_cluttered.toml"), "--json", str(out)])
    assert res.exit_code == 0, res.output
    data = json.loads(out.read_text())
    assert data["status"] == "exact" and len(data["trajectory"]["q"][0]) == 6
    assert data["summary"]["goal_error_m"] <= 1e-3


def test_same_seed_same_plan() -> None:
    a = ff.plan_capture(ROOT / "scenarios" / "paper_capture.toml", seed=None)
    b = ff.plan_capture(ROOT / "scenarios" / "paper_capture.toml", seed=None)
    assert a.status == b.status
    np.testing.assert_array_equal(a.trajectory.q, b.trajectory.q)
    np.testing.assert_array_equal(a.tree.nodes, b.tree.nodes)


def test_summary_json(planned: dict[str, Path]) -> None:
    s = json.loads((planned["paper_capture.toml"] / "summary.json").read_text())
    assert s["status"] == "exact"
    for k in ("tree", "clearance", "kinematic", "tracking", "time_law", "dynamics", "simulation", "total"):
        assert s["timings_s"][k] >= 0
    for k in ("goal_error_m", "min_clearance_m", "peak_joint_rate_rad_s", "peak_tau_nm", "peak_base_omega_rad_s",
              "peak_base_speed_m_s", "base_attitude_change_rad", "base_displacement_m"):
        assert k in s
    assert s["goal_error_m"] <= 1e-3
    _, data = _read_csv(planned["paper_capture.toml"] / "trajectory.csv")
    # The summary agrees with the CSV it describes.
    assert s["min_clearance_m"] == pytest.approx(data[:, -1].min(), abs=1e-9)
    assert np.max(np.abs(s["peak_tau_nm"])) == pytest.approx(np.abs(data[:, 16:19]).max(), rel=1e-6)


def test_figures_and_gif_are_real_images(planned: dict[str, Path]) -> None:
    from PIL import Image

    d = planned["paper_capture.toml"]
    for name in ("fig11_tree_expansion.png", "fig12_flexibility.png", "fig13_pruned.png", "fig14_manipulability.png",
                 "fig15_path.png", "fig23a_snapshots.png", "fig23b_no_whole_arm.png"):
        with Image.open(d / name) as im:
            assert im.width >= 500 and im.height >= 500, name
            colours = im.convert("RGB").getcolors(maxcolors=1_000_000)
            assert colours is not None and len(colours) > 50, name  # not a blank canvas
    with Image.open(d / "capture.gif") as gif:
        assert gif.n_frames >= 20 and gif.width >= 300
        first = np.asarray(gif.convert("RGB"))
        gif.seek(gif.n_frames - 1)
        last = np.asarray(gif.convert("RGB"))
        assert np.mean(first != last) > 0.001  # the arm moves between the first and last frame



def test_figures_drawn_in_parallel_are_the_bytes_drawn_in_series(planned: dict[str, Path], tmp_path: Path) -> None:
    """`freefloat plan --out` draws in forked workers (one per core); the same plan written in
    this process, one file after the other, gives the same files (summary.json aside: it
    holds the plan's wall times)."""
    import filecmp

    from freefloat.capture.planner import plan_ablation

    parallel = planned["paper_capture.toml"]
    res = ff.plan_capture(ROOT / "scenarios" / "paper_capture.toml")
    serial = tmp_path / "serial"
    res.write(serial, ablation=plan_ablation(res), workers=1)
    names = sorted(p.name for p in parallel.iterdir())
    assert names == sorted(p.name for p in serial.iterdir()) and "fig23b_no_whole_arm.png" in names
    differ = [n for n in names if n != "summary.json" and not filecmp.cmp(parallel / n, serial / n, shallow=False)]
    assert differ == []
    files = json.loads((parallel / "summary.json").read_text())["files"]
    assert files == json.loads((serial / "summary.json").read_text())["files"]


# ---- bad input that reaches the planner ----




def test_grasp_outside_the_workspace_is_a_quick_status(tmp_path: Path) -> None:
    import time

    # Joint 1 sits 0.5 m from the base CoM and the links sum to 1.5 m: 3 m away is out of reach
    # whatever the base does (it can only drift by a fraction of the arm's motion).
    p = _write(tmp_path, BASE.replace("[1.55, 0.9]", "[3.5, 0.0]"))
    t0 = time.perf_counter()
    res = ff.plan_capture(p)
    assert res.status == "unreachable_goal" and res.message
    assert time.perf_counter() - t0 < 0.5
    cli = runner.invoke(app, ["plan", str(p)])
    assert cli.exit_code == 1 and "unreachable_goal" in cli.output


def test_start_in_collision_names_link_and_obstacle(tmp_path: Path) -> None:
    robot = ff.Robot.from_file(ROOT / "robots" / "paper_3link.toml")
    q0 = np.array([0.0, 0.0, 0.0, -1.4, 0.6, 0.6])
    kin = robot.forward_kinematics(q0)
    # A disc on the middle of link 2 (between the origins of joints 2 and 3).
    names = kin.body_names
    mid = 0.5 * (kin.body_positions[2, :2] + kin.body_positions[3, :2])
    p = _write(tmp_path, BASE + f"[[obstacles]]\nkind = \"circle\"\ncenter = [{mid[0]}, {mid[1]}]\nradius = 0.05\n")
    res = ff.plan_capture(p)
    assert res.status == "invalid_start"
    # Obstacles are numbered from 1 in messages, as in the figures and the paper.
    assert names[2] in res.message and "obstacle 1 (circle" in res.message and "obstacles[0]" not in res.message


@pytest.mark.parametrize("name", SCENARIOS)
def test_links_stay_out_of_their_own_base(planned: dict[str, Path], name: str) -> None:
    """Link 1 is mounted on the middle of the base's +x face (every shipped capture robot: a 1 m
    cube base, mount (0.5, 0), DH rows along x, capsules of radius 3 cm, read from the robot
    file): its midpoint, in the base frame at (0.5 + l1/2 cos q1, l1/2 sin q1), must not lie
    inside the base cube by more than the capsule radius. Stronger, by the planar forward
    kinematics in the base frame (P1 = (0.5, 0), P_{k+1} = P_k + l_k (cos α_k, sin α_k),
    α_k = q1 + .. + qk): links 2..n (101 points per segment) keep more than the radius from the
    box |x|, |y| <= 0.5, and link 1's far end P2 is in front of the +x face by more than the
    radius (then the whole link, mounted on the face, is)."""
    sc_file = tomllib.loads((ROOT / "scenarios" / name).read_text())
    robot_file = tomllib.loads(((ROOT / "scenarios") / sc_file["robot"]).read_text())
    rows = robot_file["dh"]["rows"]
    assert robot_file["dh"]["mount_xyz_m"] == [0.5, 0.0, 0.0] and robot_file["base"]["shape"]["size_m"][:2] == [1.0, 1.0]
    lengths = [r["a_m"] for r in rows]
    radius = max(r["link"]["shape"]["radius_m"] for r in rows)
    c = Columns(len(rows))
    _, data = _read_csv(planned[name] / "trajectory.csv")
    q1 = data[:, c.q.start]
    mid = np.column_stack([0.5 + lengths[0] / 2 * np.cos(q1), lengths[0] / 2 * np.sin(q1)])
    inside = (mid[:, 0] < 0.5 - radius) & (np.abs(mid[:, 1]) < 0.5 - radius)
    alpha = np.cumsum(data[:, c.q], axis=1)
    joints = [np.column_stack([np.full(len(q1), 0.5), np.zeros(len(q1))])]
    for k in range(len(rows)):
        joints.append(joints[-1] + lengths[k] * np.column_stack([np.cos(alpha[:, k]), np.sin(alpha[:, k])]))
    assert (joints[1][:, 0] > 0.5 + radius).all(), f"link 1's end comes within {radius} m of the +x face: {joints[1][:, 0].min()}"
    u = np.linspace(0.0, 1.0, 101)[None, :, None]
    for k in range(1, len(rows)):
        pts = joints[k][:, None, :] + u * (joints[k + 1] - joints[k])[:, None, :]
        gap = np.maximum(np.abs(pts) - 0.5, 0.0)
        dist = np.hypot(gap[..., 0], gap[..., 1]).min(axis=1)
        assert (dist > radius).all(), f"link {k + 1} comes within its radius of the base: {dist.min()} m"
    assert not inside.any(), f"{int(inside.sum())} of {len(q1)} samples put link 1 inside the base"
