"""The Python Robot API: construction from files, dicts and DH rows; shapes; bad input errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import freefloat
from freefloat import Robot

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
PAPER = ROBOTS / "paper_3link.toml"
SPATIAL = ROBOTS / "spatial_7dof.toml"


@pytest.fixture(scope="module")
def paper() -> Robot:
    return Robot.from_file(PAPER)


@pytest.fixture(scope="module")
def spatial() -> Robot:
    return Robot.from_file(SPATIAL)


def test_paper_robot_sizes_and_masses(paper: Robot) -> None:
    assert (paper.kind, paper.nq, paper.nv, paper.n_joints, paper.task_dim) == ("planar", 6, 6, 3, 3)
    assert paper.joint_names == ["j1", "j2", "j3"]
    assert paper.total_mass == pytest.approx(200.0 + 3 * 8.0, rel=1e-15)
    # Stretched along the base x axis: mount at 0.5 m, three 0.5 m links (Table 1).
    fk = paper.forward_kinematics([0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(fk.ee_position, [2.0, 0.0, 0.0], atol=1e-15)
    # Folded: q2 = q3 = π/2 turns links 2 and 3 up and back: EE at (0.5 + 0.5, 0.5, 0) - (0.5, 0, 0).
    fk = paper.forward_kinematics([0.0, 0.0, 0.0, 0.0, math.pi / 2, math.pi / 2])
    np.testing.assert_allclose(fk.ee_position, [0.5, 0.5, 0.0], atol=1e-15)
    # System CoM of the stretched robot: (200·0 + 8·(0.75 + 1.25 + 1.75)) / 224.
    fk = paper.forward_kinematics(np.zeros(6))
    assert fk.com[0] == pytest.approx(8 * (0.75 + 1.25 + 1.75) / 224, rel=1e-14)


def test_from_dh_matches_the_file(paper: Robot) -> None:
    spec = paper.spec
    rows = [r.model_dump(exclude_none=True) for r in spec.dh.rows]
    robot = Robot.from_dh(rows, base=spec.base.model_dump(exclude_none=True), mount_xyz_m=(0.5, 0.0, 0.0))
    q = np.array([0.3, -0.1, 0.7, 0.2, -0.9, 1.3])
    np.testing.assert_array_equal(robot.mass_matrix(q), paper.mass_matrix(q))
    np.testing.assert_array_equal(robot.generalized_jacobian(q), paper.generalized_jacobian(q))


def test_output_shapes(spatial: Robot) -> None:
    q = spatial.neutral_configuration()
    v = np.zeros(spatial.nv)
    assert spatial.mass_matrix(q).shape == (13, 13)
    assert spatial.generalized_jacobian(q).shape == (6, 7)
    assert spatial.base_reaction_map(q).shape == (6, 7)
    assert spatial.generalized_inertia(q).shape == (7, 7)
    assert spatial.ee_jacobian(q).shape == (6, 13)
    fk = spatial.forward_kinematics(q)
    assert fk.body_positions.shape == (9, 3) and fk.body_rotations.shape == (9, 3, 3)
    tau, a = spatial.inverse_dynamics(q, v, np.zeros(7))
    assert tau.shape == (7,) and a.shape == (13,)
    assert spatial.kinetic_energy(q, v) == 0.0
    qs = np.tile(q, (5, 1))
    assert spatial.generalized_jacobian_batch(qs).shape == (5, 6, 7)
    assert spatial.mass_matrix_batch(qs).shape == (5, 13, 13)


def test_bad_vectors_name_the_field_and_value(paper: Robot, spatial: Robot) -> None:
    with pytest.raises(freefloat.DimensionMismatchError, match=r"`q` has length 5, expected 6"):
        paper.mass_matrix(np.zeros(5))
    with pytest.raises(freefloat.NonFiniteError, match=r"`v` must be finite, got NaN at index 2"):
        paper.nonlinear_effects(np.zeros(6), [0, 0, math.nan, 0, 0, 0])
    with pytest.raises(freefloat.DimensionMismatchError, match="1-D"):
        paper.mass_matrix(np.zeros((2, 6)))
    with pytest.raises(freefloat.DimensionMismatchError, match=r"`qs columns` has length 5, expected 6"):
        paper.generalized_jacobian_batch(np.zeros((3, 5)))
    q = spatial.neutral_configuration()
    q[6] = 2.0
    with pytest.raises(freefloat.InvalidParameterError, match=r"q\[3\.\.7\].*norm 2"):
        spatial.mass_matrix(q)
    with pytest.raises(freefloat.JointOutOfLimitsError, match="j2"):
        paper.check_limits([0, 0, 0, 0, 4.0, 0])
    qs = np.zeros((4, 6))
    qs[2, 1] = math.inf
    with pytest.raises(freefloat.NonFiniteError, match=r"q\[row 2\]"):
        paper.generalized_jacobian_batch(qs)


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "robot.toml"
    path.write_text(text)
    return path


def _paper_text(**replace: str) -> str:
    text = PAPER.read_text()
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new, 1)
    return text


def test_bad_files_name_file_key_and_value(tmp_path: Path) -> None:
    path = _write(tmp_path, _paper_text(**{"mass_kg = 200.0": "mass_kg = -200.0"}))
    with pytest.raises(freefloat.InvalidMassError, match=r"robot\.toml: `base\.mass_kg` \(mass of `base`\) must be > 0 kg, got -200"):
        Robot.from_file(path)
    path = _write(tmp_path, _paper_text(**{"mass_kg = 200.0": "mas_kg = 200.0"}))
    with pytest.raises(freefloat.ScenarioError, match=r"`base\.mas_kg` = 200\.0: unknown key"):
        Robot.from_file(path)
    bad_inertia = "[[0.0048, 0.0, 0.0], [0.0, 0.16906666666666667, 0.0], [0.0, 0.0, 0.5]]"
    path = _write(tmp_path, _paper_text(**{"[[0.0048, 0.0, 0.0], [0.0, 0.16906666666666667, 0.0], [0.0, 0.0, 0.16906666666666667]]": bad_inertia}))
    with pytest.raises(freefloat.InvalidInertiaError, match=r"`dh\.rows\[0\]\.link\.inertia_kg_m2`.*triangle inequality"):
        Robot.from_file(path)


def test_bad_dicts_joint_kind_parent_and_planarity() -> None:
    spatial = Robot.from_file(SPATIAL).spec.model_dump(exclude_none=True)
    spatial["joints"][3]["kind"] = "ball"
    with pytest.raises(freefloat.ScenarioError, match=r"`joints\[3\]\.kind` = 'ball'"):
        Robot.from_dict(spatial)
    spatial = Robot.from_file(SPATIAL).spec.model_dump(exclude_none=True)
    spatial["joints"][3]["parent"] = "elbow"
    with pytest.raises(freefloat.UnknownParentError, match=r"`joints\[3\]\.parent` of `j4` names parent `elbow`"):
        Robot.from_dict(spatial)
    spatial["kind"] = "planar"
    spatial["joints"][3]["parent"] = "j3"
    with pytest.raises(freefloat.InvalidParameterError, match="planar robot"):
        Robot.from_dict(spatial)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=0, max_size=16))
def test_no_panic_reaches_python(values: list[float]) -> None:
    """Any vector (any length, NaN, inf, huge) gives a result or a FreefloatError, never a crash."""
    for robot in (_PAPER, _SPATIAL):
        for call in (
            lambda: robot.mass_matrix(values),
            lambda: robot.generalized_jacobian(values),
            lambda: robot.forward_dynamics(values, values, values[: robot.n_joints]),
            lambda: robot.inverse_dynamics(values, values, values[: robot.n_joints]),
        ):
            try:
                out = call()
            except freefloat.FreefloatError:
                continue
            assert out is not None


_PAPER = Robot.from_file(PAPER)
_SPATIAL = Robot.from_file(SPATIAL)


def test_spart_adapter_round_trip_and_meaning(spatial: Robot, paper: Robot) -> None:
    rng = np.random.default_rng(4)
    quat = rng.normal(size=4)
    q = np.concatenate([[0.1, 0.2, 0.3], quat / np.linalg.norm(quat), rng.uniform(-1, 1, 7)])
    v = rng.uniform(-1, 1, 13)
    u0, um = spatial.to_spart(q, v)
    np.testing.assert_array_equal(u0[3:], v[:3])  # ṙ0 stays inertial
    r0 = spatial.base_rotation(q)
    np.testing.assert_allclose(r0 @ u0[:3], v[3:6], atol=1e-15)  # ω0 in base axes
    np.testing.assert_allclose(spatial.from_spart(q, u0, um), v, atol=1e-15)
    # The base rotation is the attitude of the base body from forward kinematics.
    np.testing.assert_allclose(r0, spatial.forward_kinematics(q).body_rotations[0], atol=1e-15)
    qp = np.array([0.0, 0.0, 0.7, 0.1, 0.2, 0.3])
    vp = np.array([0.1, -0.2, 0.3, 0.4, 0.5, 0.6])
    u0, um = paper.to_spart(qp, vp)
    np.testing.assert_allclose(u0, [0.0, 0.0, 0.3, 0.1, -0.2, 0.0], atol=1e-16)
    np.testing.assert_allclose(paper.from_spart(qp, u0, um), vp, atol=1e-16)


@pytest.mark.parametrize(
    ("old", "new", "key_path"),
    [
        ("mass_kg = 200.0", "mass_kg = nan", r"base\.mass_kg"),
        ("mass_kg = 200.0", "mass_kg = inf", r"base\.mass_kg"),
        ("a_m = 0.5", "a_m = nan", r"dh\.rows\[0\]\.a_m"),
        ("[[0.0048, 0.0, 0.0]", "[[nan, 0.0, 0.0]", r"dh\.rows\[0\]\.link\.inertia_kg_m2\[0\]\[0\]"),
    ],
)
def test_non_finite_numbers_in_files_name_the_key(tmp_path: Path, old: str, new: str, key_path: str) -> None:
    path = _write(tmp_path, _paper_text(**{old: new}))
    with pytest.raises(freefloat.ScenarioError, match=rf"robot\.toml: `{key_path}` = (nan|inf): .*finite"):
        Robot.from_file(path)
