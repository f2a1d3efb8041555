"""freefloat's model against Pinocchio (the oracle), on 100 random states per robot.

Both models are built from one description (the robot file, parsed by pydantic); the Pinocchio
side is built by ``freefloat.robot.pinocchio_model`` without freefloat's core. Every expected number comes from
Pinocchio, converted to freefloat's coordinates by the explicit maps documented there and in
docs/conventions.md. Tolerance: 1e-9 relative (norm-wise, per quantity).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from freefloat import Robot
from freefloat._toml import load_model, validate
from freefloat.robot.file import RobotFile
from freefloat.robot.pinocchio_model import PinRobot, build

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
STATES = 100
RTOL = 1e-9

# A small spatial tree exercising prismatic joints, branching and an EE on one branch. Joints are
# listed depth-first: Pinocchio's CRBA assumes each subtree's velocities are contiguous.
TREE = {
    "name": "tree_prismatic",
    "kind": "spatial",
    "base": {"mass_kg": 150.0, "inertia_kg_m2": [[20.0, 0.3, 0.0], [0.3, 25.0, -0.2], [0.0, -0.2, 30.0]]},
    "joints": [
        {"name": "a1", "parent": "base", "kind": "revolute", "xyz_m": [0.4, 0.0, 0.3], "rpy_rad": [0.2, -0.1, 0.3],
         "axis": [0.0, 1.0, 0.0], "link": {"mass_kg": 3.0, "com_m": [0.1, 0.0, 0.05],
                                            "inertia_kg_m2": [[0.02, 0.0, 0.0], [0.0, 0.03, 0.0], [0.0, 0.0, 0.025]]}},
        {"name": "a2", "parent": "a1", "kind": "prismatic", "xyz_m": [0.3, 0.0, 0.0], "axis": [1.0, 0.2, 0.0],
         "link": {"mass_kg": 2.0, "com_m": [0.15, 0.0, 0.0],
                  "inertia_kg_m2": [[0.004, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]}},
        {"name": "a3", "parent": "a2", "kind": "revolute", "xyz_m": [0.3, 0.0, 0.0], "rpy_rad": [1.0, 0.0, 0.0],
         "axis": [0.3, 0.0, 1.0], "link": {"mass_kg": 1.0, "com_m": [0.05, 0.02, 0.0],
                                            "inertia_kg_m2": [[0.002, 0.0, 0.0], [0.0, 0.003, 0.0], [0.0, 0.0, 0.003]]}},
        {"name": "b1", "parent": "base", "kind": "revolute", "xyz_m": [-0.4, 0.2, 0.0], "axis": [0.0, 0.0, 1.0],
         "link": {"mass_kg": 4.0, "com_m": [-0.2, 0.0, 0.0],
                  "inertia_kg_m2": [[0.005, 0.0, 0.0], [0.0, 0.05, 0.0], [0.0, 0.0, 0.05]]}},
        {"name": "b2", "parent": "b1", "kind": "revolute", "xyz_m": [-0.4, 0.0, 0.0], "axis": [1.0, 0.0, 0.0],
         "link": {"mass_kg": 2.0, "com_m": [-0.1, 0.0, 0.0],
                  "inertia_kg_m2": [[0.003, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]}},
    ],
    "ee": {"parent": "a3", "xyz_m": [0.12, 0.0, 0.0], "rpy_rad": [0.0, 0.4, 0.0]},
}


def load(name: str) -> tuple[Robot, RobotFile]:
    if name == "tree_prismatic":
        return Robot.from_dict(TREE), validate(RobotFile, TREE, "tree")
    path = ROBOTS / f"{name}.toml"
    return Robot.from_file(path), load_model(RobotFile, path)


def random_state(robot: Robot, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    n = robot.n_joints
    if robot.kind == "planar":
        base_q = np.concatenate([rng.uniform(-2, 2, 2), rng.uniform(-np.pi, np.pi, 1)])
    else:
        quat = rng.normal(size=4)
        base_q = np.concatenate([rng.uniform(-2, 2, 3), quat / np.linalg.norm(quat)])
    q = np.concatenate([base_q, rng.uniform(-2.5, 2.5, n)])
    v = np.concatenate([rng.uniform(-0.5, 0.5, robot.nv_base), rng.uniform(-1.0, 1.0, n)])
    return q, v


def close(actual: np.ndarray, expected: np.ndarray, what: str) -> None:
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape} vs {expected.shape}"
    err = np.linalg.norm(actual - expected)
    scale = max(np.linalg.norm(expected), 1e-12)
    assert err <= RTOL * scale, f"{what}: relative error {err / scale:.3e}\n{actual}\nvs Pinocchio\n{expected}"


def pin_mass_matrix(p: PinRobot, q: np.ndarray) -> np.ndarray:
    h = pin.crba(p.model, p.data, q).copy()
    return np.triu(h) + np.triu(h, 1).T


@pytest.fixture(params=["paper_3link", "spatial_7dof", "tree_prismatic"])
def pair(request):
    robot, spec = load(request.param)
    p = build(spec)
    assert p.model.nv == robot.nv and p.model.nq == robot.nq
    return robot, p


def states(robot: Robot, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(STATES):
        yield (*random_state(robot, rng), rng)


def test_mass_matrix(pair) -> None:
    robot, p = pair
    for q, _, _ in states(robot, 1):
        t = p.T(q)
        close(robot.mass_matrix(q), t.T @ pin_mass_matrix(p, q) @ t, "H")


def test_nonlinear_effects(pair) -> None:
    robot, p = pair
    for q, v, _ in states(robot, 2):
        t = p.T(q)
        v_pin = t @ v
        nle = pin.nonLinearEffects(p.model, p.data, q, v_pin)
        expected = t.T @ (nle + pin_mass_matrix(p, q) @ p.Tdot_v(q, v))
        close(robot.nonlinear_effects(q, v), expected, "C(q, v) v")


def test_momentum_and_energy(pair) -> None:
    robot, p = pair
    for q, v, _ in states(robot, 3):
        v_pin = p.T(q) @ v
        pin.computeCentroidalMomentum(p.model, p.data, q, v_pin)
        hg = p.data.hg
        com = p.data.com[0].copy()
        m = robot.momentum(q, v)
        close(m.linear, hg.linear, "linear momentum")
        close(m.angular_com, hg.angular, "angular momentum about the CoM")
        close(m.angular_origin, hg.angular + np.cross(com, hg.linear), "angular momentum about O")
        close(m.com, com, "system CoM")
        close(robot.kinetic_energy(q, v), pin.computeKineticEnergy(p.model, p.data, q, v_pin), "kinetic energy")


def test_jacobians_and_generalized_jacobian(pair) -> None:
    robot, p = pair
    b = robot.nv_base
    rows = [0, 1, 5] if robot.kind == "planar" else list(range(6))
    for q, v, _ in states(robot, 4):
        t = p.T(q)
        pin.computeJointJacobians(p.model, p.data, q)
        pin.updateFramePlacements(p.model, p.data)
        j_pin = pin.getFrameJacobian(p.model, p.data, p.ee_frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        j = j_pin @ t
        close(robot.ee_jacobian(q), j, "[J_b J_m]")
        close(robot.forward_kinematics(q).ee_position, p.data.oMf[p.ee_frame].translation, "EE position")
        close(robot.forward_kinematics(q).ee_rotation, p.data.oMf[p.ee_frame].rotation, "EE rotation")
        fk = robot.forward_kinematics(q)
        for k, name in enumerate(fk.body_names[1:], start=1):
            if p.model.existJointName(name):  # moving joints (fixed ones have no Pinocchio joint)
                placement = p.data.oMi[p.model.getJointId(name)]
                close(fk.body_positions[k], placement.translation, f"origin of {name}")
                close(fk.body_rotations[k], placement.rotation, f"axes of {name}")
        h = t.T @ pin_mass_matrix(p, q) @ t
        x = np.linalg.solve(h[:b, :b], h[:b, b:])
        jstar = j[rows, b:] - j[rows, :b] @ x
        close(robot.generalized_jacobian(q), jstar, "J*")
        close(robot.base_reaction_map(q), -x, "base reaction map")
        close(robot.generalized_inertia(q), h[b:, b:] - h[:b, b:].T @ x, "H*")


def test_jacobian_time_derivative(pair) -> None:
    robot, p = pair
    for q, v, _ in states(robot, 5):
        t = p.T(q)
        v_pin = t @ v
        pin.computeJointJacobiansTimeVariation(p.model, p.data, q, v_pin)
        pin.updateFramePlacements(p.model, p.data)
        j_pin = pin.getFrameJacobian(p.model, p.data, p.ee_frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        dj_pin = pin.getFrameJacobianTimeVariation(p.model, p.data, p.ee_frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        # J = J_pin T  ⇒  J̇ = J̇_pin T + J_pin Ṫ,  Ṫ = blockdiag(−[ω_l]× Rᵀ, −[ω_l]× Rᵀ, 0).
        t_dot = np.zeros_like(t)
        if robot.kind == "spatial":
            rt = t[:3, :3]
            w_l = rt @ v[3:6]
            skew = np.array([[0, -w_l[2], w_l[1]], [w_l[2], 0, -w_l[0]], [-w_l[1], w_l[0], 0]])
            t_dot[:3, :3] = -skew @ rt
            t_dot[3:6, 3:6] = -skew @ rt
        close(robot.ee_jacobian_dot(q, v), dj_pin @ t + j_pin @ t_dot, "dJ/dt")


def test_forward_dynamics(pair) -> None:
    robot, p = pair
    for q, v, rng in states(robot, 6):
        tau = rng.uniform(-10, 10, robot.n_joints)
        t = p.T(q)
        tau_pin = np.concatenate([np.zeros(p.nvb), tau])
        a_pin = pin.aba(p.model, p.data, q, t @ v, tau_pin)
        expected = np.linalg.solve(t, a_pin - p.Tdot_v(q, v))
        close(robot.forward_dynamics(q, v, tau), expected, "forward dynamics")


def test_forward_dynamics_with_ee_wrench(pair) -> None:
    robot, p = pair
    for q, v, rng in states(robot, 7):
        tau = rng.uniform(-10, 10, robot.n_joints)
        w = rng.uniform(-5, 5, 6)  # [f; n] at the EE point, inertial axes
        if robot.kind == "planar":
            w[[2, 3, 4]] = 0.0
        t = p.T(q)
        # The wrench as Pinocchio external forces: a force on the EE frame's parent joint, expressed
        # in that joint's local frame about its origin.
        frame = p.model.frames[p.ee_frame]
        pin.forwardKinematics(p.model, p.data, q)
        pin.updateFramePlacements(p.model, p.data)
        o_m_j = p.data.oMi[frame.parentJoint]
        p_ee = p.data.oMf[p.ee_frame].translation
        f_world_at_o = pin.Force(w[:3], w[3:] + np.cross(p_ee, w[:3]))
        fext = [pin.Force.Zero() for _ in range(p.model.njoints)]
        fext[frame.parentJoint] = o_m_j.actInv(f_world_at_o)
        tau_pin = np.concatenate([np.zeros(p.nvb), tau])
        a_pin = pin.aba(p.model, p.data, q, t @ v, tau_pin, fext)
        expected = np.linalg.solve(t, a_pin - p.Tdot_v(q, v))
        close(robot.forward_dynamics(q, v, tau, ee_wrench=w), expected, "forward dynamics with EE wrench")


def test_inverse_dynamics(pair) -> None:
    robot, p = pair
    b = robot.nv_base
    for q, v, rng in states(robot, 8):
        a_joints = rng.uniform(-2, 2, robot.n_joints)
        t = p.T(q)
        v_pin = t @ v
        # Pinocchio's partition, in Pinocchio's coordinates: base wrench zero.
        h = pin_mass_matrix(p, q)
        nle = pin.nonLinearEffects(p.model, p.data, q, v_pin)
        # a_pin = T a + Ṫ v, and the joint block of T is identity: a_pin[b:] = a_joints.
        a_b_pin = np.linalg.solve(h[:b, :b], -(h[:b, b:] @ a_joints + nle[:b]))
        a_pin = np.concatenate([a_b_pin, a_joints])
        tau_expected = pin.rnea(p.model, p.data, q, v_pin, a_pin)
        assert np.linalg.norm(tau_expected[:b]) <= 1e-9 * max(1.0, np.linalg.norm(tau_expected))
        tau, a = robot.inverse_dynamics(q, v, a_joints)
        close(tau, tau_expected[b:], "joint torques")
        close(a, np.linalg.solve(t, a_pin - p.Tdot_v(q, v)), "accelerations")


def test_batches_match_single_calls() -> None:
    robot, _ = load("spatial_7dof")
    rng = np.random.default_rng(9)
    qs, vs = zip(*(random_state(robot, rng) for _ in range(40)))
    qs, vs = np.array(qs), np.array(vs)
    taus = rng.uniform(-5, 5, (40, robot.n_joints))
    np.testing.assert_array_equal(robot.mass_matrix_batch(qs)[7], robot.mass_matrix(qs[7]))
    np.testing.assert_array_equal(robot.generalized_jacobian_batch(qs)[13], robot.generalized_jacobian(qs[13]))
    np.testing.assert_array_equal(robot.nonlinear_effects_batch(qs, vs)[3], robot.nonlinear_effects(qs[3], vs[3]))
    np.testing.assert_array_equal(robot.forward_dynamics_batch(qs, vs, taus)[21], robot.forward_dynamics(qs[21], vs[21], taus[21]))
    np.testing.assert_array_equal(robot.kinetic_energy_batch(qs, vs)[5], robot.kinetic_energy(qs[5], vs[5]))
    taus_id, accs = robot.inverse_dynamics_batch(qs, vs, taus)
    tau1, a1 = robot.inverse_dynamics(qs[30], vs[30], taus[30])
    np.testing.assert_array_equal(taus_id[30], tau1)
    np.testing.assert_array_equal(accs[30], a1)
    np.testing.assert_array_equal(robot.ee_position_batch(qs)[2], robot.forward_kinematics(qs[2]).ee_position)
    fk = robot.forward_kinematics(qs[17])
    fkb = robot.forward_kinematics_batch(qs)
    assert fkb["body_names"] == fk.body_names
    for key in ("body_positions", "body_rotations", "ee_position", "ee_rotation", "com"):
        np.testing.assert_array_equal(fkb[key][17], getattr(fk, key))
    m = robot.momentum(qs[11], vs[11])
    np.testing.assert_array_equal(robot.momentum_batch(qs, vs)[11], np.concatenate([m.linear, m.angular_origin]))


# ---- random robots: structure, kinds, axes, placements and inertias drawn at random ----


def _random_inertia(rng: np.random.Generator, mass: float) -> list[list[float]]:
    """A physical inertia: a solid box of random size, rotated at random."""
    dx, dy, dz = rng.uniform(0.02, 0.6, 3)
    d = mass / 12 * np.array([dy**2 + dz**2, dx**2 + dz**2, dx**2 + dy**2])
    r = pin.rpy.rpyToMatrix(*rng.uniform(-np.pi, np.pi, 3))
    return (r @ np.diag(d) @ r.T).tolist()


def random_robot(rng: np.random.Generator, kind: str) -> dict:
    n = int(rng.integers(1, 7))
    parents = [-1] + [int(rng.integers(-1, i)) if rng.random() < 0.35 else i - 1 for i in range(1, n)]
    # Emit the joints depth-first (Pinocchio's CRBA needs contiguous subtrees).
    order: list[int] = []

    def visit(p: int) -> None:
        for c in range(n):
            if parents[c] == p:
                order.append(c)
                visit(c)

    visit(-1)
    joints = []
    for c in order:
        planar = kind == "planar"
        jkind = str(rng.choice(["revolute", "revolute", "prismatic", "fixed"]))
        if planar:
            xyz = [*rng.uniform(-0.5, 0.5, 2), 0.0]
            rpy = [0.0, 0.0, float(rng.uniform(-np.pi, np.pi))]
            a = rng.uniform(-np.pi, np.pi)
            axis = [0.0, 0.0, float(rng.choice([-1.0, 1.0]))] if jkind != "prismatic" else [np.cos(a), np.sin(a), 0.0]
        else:
            xyz = rng.uniform(-0.5, 0.5, 3).tolist()
            rpy = rng.uniform(-np.pi, np.pi, 3).tolist()
            axis = rng.normal(size=3).tolist()
        mass = float(rng.uniform(0.5, 10.0))
        joints.append({
            "name": f"j{c}", "parent": "base" if parents[c] < 0 else f"j{parents[c]}", "kind": jkind,
            "xyz_m": list(map(float, xyz)), "rpy_rad": list(map(float, rpy)), "axis": list(map(float, axis)),
            "link": {"mass_kg": mass, "com_m": rng.uniform(-0.3, 0.3, 3).tolist(), "inertia_kg_m2": _random_inertia(rng, mass)},
        })
    if all(j["kind"] == "fixed" for j in joints):
        joints[0]["kind"] = "revolute"
    base_mass = float(rng.uniform(50, 500))
    ee_parent = f"j{int(rng.integers(0, n))}"
    return {
        "name": "random", "kind": kind,
        "base": {"mass_kg": base_mass, "inertia_kg_m2": _random_inertia(rng, base_mass)},
        "joints": joints,
        "ee": {"parent": ee_parent, "xyz_m": rng.uniform(-0.2, 0.2, 3).tolist(),
               "rpy_rad": ([0.0, 0.0, 0.3] if kind == "planar" else rng.uniform(-1, 1, 3).tolist())},
    }


@pytest.mark.parametrize("kind", ["planar", "spatial"])
def test_random_robots_against_pinocchio(kind: str) -> None:
    rng = np.random.default_rng(123 if kind == "planar" else 456)
    for _ in range(25):
        spec = random_robot(rng, kind)
        robot = Robot.from_dict(spec)
        p = build(validate(RobotFile, spec, "random"))
        b = robot.nv_base
        rows = [0, 1, 5] if kind == "planar" else list(range(6))
        for _ in range(8):
            q, v = random_state(robot, rng)
            t = p.T(q)
            h = t.T @ pin_mass_matrix(p, q) @ t
            close(robot.mass_matrix(q), h, f"H of {spec}")
            nle = pin.nonLinearEffects(p.model, p.data, q, t @ v)
            close(robot.nonlinear_effects(q, v), t.T @ (nle + pin_mass_matrix(p, q) @ p.Tdot_v(q, v)), "C v")
            tau = rng.uniform(-3, 3, robot.n_joints)
            a_pin = pin.aba(p.model, p.data, q, t @ v, np.concatenate([np.zeros(b), tau]))
            close(robot.forward_dynamics(q, v, tau), np.linalg.solve(t, a_pin - p.Tdot_v(q, v)), "forward dynamics")
            pin.computeJointJacobians(p.model, p.data, q)
            pin.updateFramePlacements(p.model, p.data)
            j = pin.getFrameJacobian(p.model, p.data, p.ee_frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED) @ t
            jstar = j[rows, b:] - j[rows, :b] @ np.linalg.solve(h[:b, :b], h[:b, b:])
            close(robot.generalized_jacobian(q), jstar, "J*")
            close(robot.kinetic_energy(q, v), pin.computeKineticEnergy(p.model, p.data, q, t @ v), "energy")
