"""The free-floating robot model from Python: numpy in, numpy out.

A :class:`Robot` is built from a robot TOML file (:meth:`Robot.from_file`), a dict with the same
keys (:meth:`Robot.from_dict`) or DH rows (:meth:`Robot.from_dh`). All computation runs in the
Rust core; batch methods take ``(N, nq)`` arrays and loop in Rust (in parallel).

Conventions (docs/conventions.md). SI units; every vector is in the inertial frame unless noted.

- planar robot: ``q = [x0, y0, θ0, q1..qn]`` (base centre of mass and attitude, then joints),
  ``v = q̇``; end-effector task rows ``[vx, vy, ωz]``;
- spatial robot: ``q = [x0, y0, z0, qx, qy, qz, qw, q1..qn]`` (base CoM, unit quaternion
  base→inertial, scalar last), ``v = [v0; ω0; q̇1..q̇n]`` with the base CoM velocity ``v0`` and
  angular velocity ``ω0`` both in inertial axes; task rows ``[v; ω]``.

Accelerations ``a`` are ``v̇`` in the same order. Torques are N m (revolute) or N (prismatic).
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from freefloat import _core, _repr
from freefloat._toml import load_model, validate
from freefloat.errors import DimensionMismatchError, InvalidInputError
from freefloat.robot.file import RobotFile

Array = npt.NDArray[np.float64]


def _vec(name: str, x: npt.ArrayLike) -> Array:
    from freefloat._args import real_array

    a = np.ascontiguousarray(real_array(name, x))
    if a.ndim != 1:
        raise DimensionMismatchError(f"`{name}` must be a 1-D array, got shape {a.shape}")
    return a


def _real_arg(name: str, x: object) -> float:
    from freefloat._args import real

    return real(name, x, finite=False)


def _rows(name: str, x: npt.ArrayLike) -> Array:
    from freefloat._args import real_array

    a = np.ascontiguousarray(real_array(name, x))
    if a.ndim != 2:
        raise DimensionMismatchError(f"`{name}` must be a 2-D (N, ·) array, got shape {a.shape}")
    return a


def _to_dict(obj: Any) -> dict[str, Any]:
    """Fields as plain Python values (arrays to nested lists), for JSON."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(obj):
        x = getattr(obj, f.name)
        if dataclasses.is_dataclass(x):
            x = _to_dict(x)
        elif isinstance(x, np.ndarray):
            x = x.tolist()
        out[f.name] = x
    return out


@dataclasses.dataclass(frozen=True)
class Momentum:
    """System momentum, inertial frame."""

    __repr__ = _repr.compact

    linear: Array
    """Linear momentum P, kg m/s."""
    angular_origin: Array
    """Angular momentum about the inertial origin, kg m²/s."""
    angular_com: Array
    """Angular momentum about the system CoM, kg m²/s."""
    com: Array
    """System centre of mass, m."""
    com_velocity: Array
    """Velocity of the system centre of mass (P / M), m/s."""

    def to_dict(self) -> dict[str, Any]:
        return _to_dict(self)


@dataclasses.dataclass(frozen=True)
class Kinematics:
    """Placements in the inertial frame (m); bodies in model order, base first."""

    __repr__ = _repr.compact

    body_names: list[str]
    body_positions: Array
    """(nb, 3) body frame origins: the base CoM, then each joint frame origin."""
    body_rotations: Array
    """(nb, 3, 3) body axes in inertial axes."""
    link_coms: Array
    """(nb, 3) centre of mass of every body."""
    ee_position: Array
    """(3,) end-effector point."""
    ee_rotation: Array
    """(3, 3) end-effector axes in inertial axes."""
    com: Array
    """(3,) system centre of mass."""

    def to_dict(self) -> dict[str, Any]:
        return _to_dict(self)


@dataclasses.dataclass(frozen=True)
class Drift:
    """Largest deviation of each invariant over a run (checked at every step)."""

    __repr__ = _repr.compact

    linear_momentum: float
    """max |P(t) − P(0)|, kg m/s."""
    angular_momentum: float
    """max |L_O(t) − L_O(0)| about the inertial origin, kg m²/s."""
    energy: float
    """max |E(t) − E(0) − W(t)|, J (W: work of the joint torques; 0 for reduced kinematics)."""
    energy_relative: float
    """``energy`` divided by the largest kinetic energy of the run."""
    com: float
    """max |c(t) − c(0) − ċ(0) t|, m."""

    def to_dict(self) -> dict[str, Any]:
        return _to_dict(self)


@dataclasses.dataclass(frozen=True)
class SimulationResult:
    """A simulated run; one row per recorded sample."""

    __repr__ = _repr.compact

    t: Array
    """(N,) s."""
    q: Array
    """(N, nq)."""
    v: Array
    """(N, nv)."""
    ee: Array
    """(N, 3) end-effector position, inertial, m."""
    com: Array
    """(N, 3) system CoM, inertial, m."""
    linear_momentum: Array
    """(N, 3) kg m/s."""
    angular_momentum: Array
    """(N, 3) about the inertial origin, kg m²/s."""
    energy: Array
    """(N,) kinetic energy, J."""
    work: Array
    """(N,) work of the joint torques since t = 0, J."""
    drift: Drift

    def to_dict(self) -> dict[str, Any]:
        return _to_dict(self)


@dataclasses.dataclass(frozen=True)
class ReducedKinematicsResult:
    """Base motion for a prescribed joint motion at zero momentum; one row per sample."""

    __repr__ = _repr.compact

    t: Array
    q: Array
    v: Array
    ee: Array
    """(N, 3) end-effector position, inertial, m."""
    drift: Drift

    def to_dict(self) -> dict[str, Any]:
        return _to_dict(self)


class Robot:
    """A free-floating robot (immutable model + its workspace). Not thread-safe per instance:
    use the batch methods (parallel in Rust) or one instance per thread."""

    def __init__(self, spec: RobotFile, source: str = "<dict>") -> None:
        self.spec = spec
        self.source = source
        try:
            self._core = _core.Robot.from_json(json.dumps(spec.to_core_dict()))
        except InvalidInputError as err:
            # Name the file (or dict) the error comes from; the message already names the key path.
            raise type(err)(f"{source}: {err}") from None

    # ---- construction ----

    @classmethod
    def from_file(cls, path: str | Path) -> Robot:
        """Loads a robot TOML file (docs/robot-format.md)."""
        return cls(load_model(RobotFile, path), str(path))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], name: str = "<dict>") -> Robot:
        """Builds a robot from a dict with the keys of a robot file."""
        return cls(validate(RobotFile, dict(data), name), name)

    @classmethod
    def from_dh(
        cls,
        rows: Sequence[Mapping[str, Any]],
        base: Mapping[str, Any],
        kind: str = "planar",
        mount_xyz_m: Sequence[float] = (0.0, 0.0, 0.0),
        mount_rpy_rad: Sequence[float] = (0.0, 0.0, 0.0),
        name: str = "dh_robot",
    ) -> Robot:
        """Builds a serial robot from standard DH rows (``a_m``, ``alpha_rad``, ``d_m``,
        ``theta_rad`` and a ``link`` table each; see docs/robot-format.md) on a base."""
        data = {
            "name": name,
            "kind": kind,
            "base": dict(base),
            "dh": {"mount_xyz_m": list(mount_xyz_m), "mount_rpy_rad": list(mount_rpy_rad), "rows": [dict(r) for r in rows]},
        }
        return cls.from_dict(data, name)

    # ---- sizes and description ----

    @property
    def name(self) -> str:
        return str(self._core.name)

    @property
    def kind(self) -> str:
        """``planar`` or ``spatial``."""
        return str(self._core.kind)

    @property
    def nq(self) -> int:
        """Length of q (3 + n planar, 7 + n spatial)."""
        return int(self._core.nq)

    @property
    def nv(self) -> int:
        """Length of v (3 + n planar, 6 + n spatial)."""
        return int(self._core.nv)

    @property
    def nv_base(self) -> int:
        return int(self._core.nv_base)

    @property
    def nq_base(self) -> int:
        return int(self._core.nq_base)

    @property
    def n_joints(self) -> int:
        """Number of moving joints (revolute + prismatic)."""
        return int(self._core.n_joints)

    @property
    def capture_arm_problem(self) -> str | None:
        """Why capture planning cannot use this robot (it needs a planar serial arm of 2–7
        revolute joints with the end effector on the last link), or None when it can."""
        problem = self._core.capture_arm_problem
        return None if problem is None else str(problem)

    @property
    def task_dim(self) -> int:
        """Rows of the end-effector Jacobians: 3 planar ``[vx, vy, ωz]``, 6 spatial ``[v; ω]``."""
        return int(self._core.task_dim)

    @property
    def joint_names(self) -> list[str]:
        return list(self._core.joint_names)

    @property
    def total_mass(self) -> float:
        """kg."""
        return float(self._core.total_mass)

    def bodies(self) -> list[dict[str, Any]]:
        """One dict per body (base first): name, parent, kind, mass_kg, com_m, inertia_kg_m2, axis,
        limits and ``shape`` (None, or a dict with kind box/capsule and sizes, in the body frame)."""
        return list(self._core.bodies())

    def neutral_configuration(self) -> Array:
        """q with the base at the origin, identity attitude, joints at 0."""
        q = np.zeros(self.nq)
        if self.kind == "spatial":
            q[6] = 1.0
        return q

    def check_limits(self, q: npt.ArrayLike) -> None:
        """Raises :class:`freefloat.JointOutOfLimitsError` if a joint of q is outside its limits."""
        self._core.check_limits(_vec("q", q))

    # ---- single-state algorithms ----

    def mass_matrix(self, q: npt.ArrayLike) -> Array:
        """Joint-space inertia matrix H(q), (nv, nv), kg / kg m / kg m²; blocks ``H[:b, :b] = H_b``,
        ``H[:b, b:] = H_bm``, ``H[b:, b:] = H_m`` with ``b = nv_base`` (composite rigid body)."""
        return self._core.mass_matrix(_vec("q", q))

    def nonlinear_effects(self, q: npt.ArrayLike, v: npt.ArrayLike) -> Array:
        """C(q, v) v, (nv,): Coriolis and centrifugal generalized forces (no gravity in orbit)."""
        return self._core.nonlinear_effects(_vec("q", q), _vec("v", v))

    def rnea(self, q: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike) -> Array:
        """H(q) a + C(q, v) v, (nv,) (recursive Newton–Euler; base rows are the base wrench needed)."""
        return self._core.rnea(_vec("q", q), _vec("v", v), _vec("a", a))

    def momentum(self, q: npt.ArrayLike, v: npt.ArrayLike) -> Momentum:
        """System momentum in the inertial frame (linear; angular about the origin and the CoM)."""
        return Momentum(**self._core.momentum(_vec("q", q), _vec("v", v)))

    def kinetic_energy(self, q: npt.ArrayLike, v: npt.ArrayLike) -> float:
        """Kinetic energy (paper eq. 13), J, summed body by body."""
        return float(self._core.kinetic_energy(_vec("q", q), _vec("v", v)))

    def ee_jacobian(self, q: npt.ArrayLike) -> Array:
        """``[J_b J_m]`` (6, nv): rows ``[v_e; ω_e]`` of the end-effector point, inertial frame (eq. 4)."""
        return self._core.ee_jacobian(_vec("q", q))

    def ee_jacobian_dot(self, q: npt.ArrayLike, v: npt.ArrayLike) -> Array:
        """Time derivative of :meth:`ee_jacobian` along v, (6, nv)."""
        return self._core.ee_jacobian_dot(_vec("q", q), _vec("v", v))

    def generalized_jacobian(self, q: npt.ArrayLike) -> Array:
        """J* = J_m − J_b H_b⁻¹ H_bm, (task_dim, n_joints): EE velocity (inertial frame; planar rows
        ``[vx, vy, ωz]``, spatial ``[v; ω]``) per joint rate at zero system momentum."""
        return self._core.generalized_jacobian(_vec("q", q))

    def generalized_inertia(self, q: npt.ArrayLike) -> Array:
        """H* = H_m − H_bmᵀ H_b⁻¹ H_bm, (n_joints, n_joints): T = ½ q̇_mᵀ H* q̇_m at zero momentum."""
        return self._core.generalized_inertia(_vec("q", q))

    def base_reaction_map(self, q: npt.ArrayLike) -> Array:
        """−H_b⁻¹ H_bm, (nv_base, n_joints): base velocity (v order) per joint rate at zero momentum."""
        return self._core.base_reaction_map(_vec("q", q))

    def forward_kinematics(self, q: npt.ArrayLike) -> Kinematics:
        """Placements of every body, the end effector and the system CoM in the inertial frame."""
        return Kinematics(**self._core.forward_kinematics(_vec("q", q)))

    def forward_dynamics(
        self, q: npt.ArrayLike, v: npt.ArrayLike, tau: npt.ArrayLike, ee_wrench: npt.ArrayLike | None = None
    ) -> Array:
        """Accelerations a = v̇ (nv,) for joint torques ``tau`` (n_joints,), no base wrench, and an
        optional end-effector wrench ``[f; n]`` (N, N m, inertial frame, applied at the EE point).
        For a planar robot only ``f_x, f_y, n_z`` act; non-zero ``f_z, n_x, n_y`` are an error."""
        w = None if ee_wrench is None else _vec("ee_wrench", ee_wrench)
        return self._core.forward_dynamics(_vec("q", q), _vec("v", v), _vec("tau", tau), w)

    def inverse_dynamics(
        self, q: npt.ArrayLike, v: npt.ArrayLike, a_joints: npt.ArrayLike, ee_wrench: npt.ArrayLike | None = None
    ) -> tuple[Array, Array]:
        """Free-floating inverse dynamics: for joint accelerations ``a_joints`` (n_joints,), returns
        ``(tau, a)``: the joint torques (n_joints,) and the full acceleration (nv,) whose base part
        is what the free base does (no base wrench)."""
        w = None if ee_wrench is None else _vec("ee_wrench", ee_wrench)
        tau, a = self._core.inverse_dynamics(_vec("q", q), _vec("v", v), _vec("a_joints", a_joints), w)
        return tau, a

    # ---- batches: (N, ·) arrays looped in Rust ----

    def mass_matrix_batch(self, qs: npt.ArrayLike) -> Array:
        """H for each row of ``qs`` (N, nq) → (N, nv, nv)."""
        return self._core.mass_matrix_batch(_rows("qs", qs))

    def nonlinear_effects_batch(self, qs: npt.ArrayLike, vs: npt.ArrayLike) -> Array:
        """C v for each row → (N, nv)."""
        return self._core.nonlinear_effects_batch(_rows("qs", qs), _rows("vs", vs))

    def kinetic_energy_batch(self, qs: npt.ArrayLike, vs: npt.ArrayLike) -> Array:
        """Kinetic energy (J) for each row → (N,)."""
        return self._core.kinetic_energy_batch(_rows("qs", qs), _rows("vs", vs))

    def momentum_batch(self, qs: npt.ArrayLike, vs: npt.ArrayLike) -> Array:
        """``[linear; angular about the inertial origin]`` for each row → (N, 6)."""
        return self._core.momentum_batch(_rows("qs", qs), _rows("vs", vs))

    def generalized_jacobian_batch(self, qs: npt.ArrayLike) -> Array:
        """J* for each row of ``qs`` → (N, task_dim, n_joints)."""
        return self._core.generalized_jacobian_batch(_rows("qs", qs))

    def ee_position_batch(self, qs: npt.ArrayLike) -> Array:
        """End-effector position (inertial frame, m) for each row → (N, 3)."""
        return self._core.ee_position_batch(_rows("qs", qs))

    def forward_kinematics_batch(self, qs: npt.ArrayLike) -> dict[str, Any]:
        """Placements for each row of ``qs`` (N, nq), inertial frame, m: ``body_positions``
        (N, nb, 3), ``body_rotations`` (N, nb, 3, 3), ``ee_position`` (N, 3), ``ee_rotation``
        (N, 3, 3), ``com`` (N, 3), and ``body_names`` — e.g. for collision checks of many states."""
        return dict(self._core.forward_kinematics_batch(_rows("qs", qs)))

    def forward_dynamics_batch(self, qs: npt.ArrayLike, vs: npt.ArrayLike, taus: npt.ArrayLike) -> Array:
        """Forward dynamics for each row → (N, nv)."""
        return self._core.forward_dynamics_batch(_rows("qs", qs), _rows("vs", vs), _rows("taus", taus))

    def inverse_dynamics_batch(self, qs: npt.ArrayLike, vs: npt.ArrayLike, a_joints: npt.ArrayLike) -> tuple[Array, Array]:
        """Inverse dynamics for each row → (taus (N, n_joints), accelerations (N, nv))."""
        taus, accs = self._core.inverse_dynamics_batch(_rows("qs", qs), _rows("vs", vs), _rows("a_joints", a_joints))
        return taus, accs

    # ---- simulation ----

    def simulate(
        self,
        q0: npt.ArrayLike,
        v0: npt.ArrayLike | None = None,
        tau: npt.ArrayLike | None = None,
        *,
        dt_s: float = 1e-3,
        duration_s: float = 1.0,
        integrator: str = "rk4",
        record_every: int = 1,
    ) -> SimulationResult:
        """Integrates the full free-floating dynamics from (q0, v0) (v0 = 0 by default).

        ``tau`` is the joint torque: None (zero), shape (n_joints,) constant, or (steps, n_joints)
        with row i held over step i (the last row afterwards). ``integrator`` is ``rk4`` or
        ``rk4_projected`` (RK4 + projection onto momentum and the energy balance). Returns a
        :class:`SimulationResult` (arrays per recorded sample and the :class:`Drift` report).
        The simulator integrates the physics only: joint position, velocity and torque limits are
        not enforced (check them with :meth:`check_limits` or the planner's layers)."""
        q0a = _vec("q0", q0)
        v0a = np.zeros(self.nv) if v0 is None else _vec("v0", v0)
        t = np.zeros((1, self.n_joints)) if tau is None else _rows("tau", np.atleast_2d(np.asarray(tau)) if np.ndim(tau) == 1 else tau)
        if t.ndim == 1:
            t = t.reshape(1, -1)
        from freefloat import _args

        dt = _args.real("dt_s", dt_s, finite=False)
        duration = _args.real("duration_s", duration_s, finite=False)
        every = _args.integer("record_every", record_every, 1, 2**32)
        if not isinstance(integrator, str):
            raise _args.OptionTypeError(f"invalid type for `integrator`: {integrator!r}; allowed: rk4, rk4_projected")
        r = dict(self._core.simulate(q0a, v0a, _rows("tau", t), dt, duration, integrator, every))
        r["drift"] = Drift(**r["drift"])
        return SimulationResult(**r)

    def reduced_kinematics(
        self, q0: npt.ArrayLike, joint_q: npt.ArrayLike, joint_v: npt.ArrayLike, dt_s: float
    ) -> ReducedKinematicsResult:
        """Zero-momentum base motion for a prescribed joint motion: ``joint_q``, ``joint_v`` (N, n)
        sampled every ``dt_s`` from t = 0; the base starts at the base part of q0."""
        r = dict(self._core.reduced_kinematics(_vec("q0", q0), _rows("joint_q", joint_q), _rows("joint_v", joint_v), _real_arg("dt_s", dt_s)))
        r["drift"] = Drift(**r["drift"])
        return ReducedKinematicsResult(**r)

    # ---- adapters ----

    def base_rotation(self, q: npt.ArrayLike) -> Array:
        """R0 (3, 3): base axes in inertial axes (planar: a rotation about z by θ0)."""
        q = _vec("q", q)
        if q.shape[0] != self.nq:
            raise DimensionMismatchError(f"`q` has length {q.shape[0]}, expected {self.nq}")
        if self.kind == "planar":
            c, s = np.cos(q[2]), np.sin(q[2])
            return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        x, y, z, w = q[3:7] / np.linalg.norm(q[3:7])
        return np.array([
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ])

    def to_spart(self, q: npt.ArrayLike, v: npt.ArrayLike) -> tuple[Array, Array]:
        """SPART's base and joint velocities ``(u0, um)`` for freefloat's v at q.

        SPART orders the base velocity ``u0 = [ω0; ṙ0]`` with ω0 projected in the base (body-fixed)
        frame and ṙ0 in the inertial frame; freefloat's ``v = [v0; ω0]`` has both in inertial axes.
        So ``u0 = [R0ᵀ ω0; v0]`` (the base frame origin is the base CoM in both). Planar robots are
        embedded in space: ``ω0 = [0, 0, θ̇0]``, ``v0 = [ẋ0, ẏ0, 0]``."""
        v = _vec("v", v)
        if v.shape[0] != self.nv:
            raise DimensionMismatchError(f"`v` has length {v.shape[0]}, expected {self.nv}")
        r0 = self.base_rotation(q)
        if self.kind == "planar":
            w0, v0 = np.array([0.0, 0.0, v[2]]), np.array([v[0], v[1], 0.0])
        else:
            v0, w0 = v[:3], v[3:6]
        return np.concatenate([r0.T @ w0, v0]), v[self.nv_base:].copy()

    def from_spart(self, q: npt.ArrayLike, u0: npt.ArrayLike, um: npt.ArrayLike) -> Array:
        """freefloat's v from SPART's ``(u0, um)`` at q (inverse of :meth:`to_spart`; for a planar
        robot the out-of-plane components of u0 are dropped)."""
        u0, um = _vec("u0", u0), _vec("um", um)
        if u0.shape[0] != 6 or um.shape[0] != self.n_joints:
            raise DimensionMismatchError(f"`u0`, `um` have lengths {u0.shape[0]}, {um.shape[0]}; expected 6, {self.n_joints}")
        w0 = self.base_rotation(q) @ u0[:3]
        base = np.array([u0[3], u0[4], w0[2]]) if self.kind == "planar" else np.concatenate([u0[3:], w0])
        return np.concatenate([base, um])

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, kind={self.kind!r}, n_joints={self.n_joints}, total_mass={self.total_mass:.6g} kg)"
