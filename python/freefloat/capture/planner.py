"""Capture planning from Python: bring the end effector of the free-floating arm to the grasp
point on the debris (paper §4; pipeline in docs/capture-pipeline.md, outputs in
docs/capture-outputs.md).

>>> import freefloat as ff
>>> result = ff.plan_capture("scenarios/paper_capture.toml")  # doctest: +SKIP
>>> result.status, result.summary["goal_error_m"]  # doctest: +SKIP
>>> result.write("out/capture")  # trajectory.csv, summary.json, figures, GIF  # doctest: +SKIP

All computation (tree, layers, tracking, time law, dynamics, simulation) runs in the Rust core;
this module validates the scenario, calls it and wraps the result in named numpy fields.
Frames: inertial unless a name says ``base``; q = ``[x0, y0, θ0, q1..qn]`` (docs/conventions.md).
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
import tomllib
from collections.abc import Callable, Mapping
from concurrent.futures import Future
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from freefloat import _args, _core, _repr
from freefloat._toml import load_model, validate
from freefloat.capture.scenario import CaptureScenarioFile
from freefloat.capture.violations import violation_count
from freefloat.errors import DimensionMismatchError, InvalidInputError, ScenarioError
from freefloat.robot.model import Robot

Array = npt.NDArray[np.float64]

#: Statuses of :func:`plan_capture`; only ``exact`` carries a trajectory that reaches the grasp point.
STATUSES = ("exact", "unreachable_goal", "invalid_start", "no_solution", "timeout", "tracking_failed", "in_collision",
            "limits_violated", "tolerance_not_reached", "already_at_goal")

#: The pipeline stage that stopped a plan of each status (``None``: it was not stopped).
STOPPING_STAGE = {"exact": None, "unreachable_goal": "checks", "invalid_start": "checks", "no_solution": "tree", "timeout": "tree",
                  "tracking_failed": "tracking", "in_collision": "final_check", "limits_violated": "final_check",
                  "tolerance_not_reached": "final_check", "already_at_goal": None}

#: The layers timed in ``CaptureResult.timings_s`` (s), in pipeline order, then ``total``.
LAYERS = ("tree", "clearance", "kinematic", "energy", "torque", "tracking", "time_law", "dynamics", "simulation")

#: Values of ``optimization.policy`` (docs/capture-pipeline.md, "Multi-layer optimization").
POLICIES = ("none", "greedy", "dp")


class CaptureScenario:
    """A validated capture scenario with its robot built (use :func:`load_capture_scenario`)."""

    def __init__(self, file: CaptureScenarioFile, source: str, base_dir: Path) -> None:
        self.file = file
        self.source = source
        self.base_dir = base_dir
        if isinstance(file.robot, str):
            robot_path = (base_dir / file.robot).resolve()
            if not robot_path.is_file():
                raise ScenarioError(source, "robot", file.robot, f"no robot file at {robot_path}")
            self.robot = Robot.from_file(robot_path)
        else:
            self.robot = Robot(file.robot, f"{source}: robot")
        self._check_start()

    # ---- construction helpers ----

    def _check_start(self) -> None:
        n = self.robot.n_joints
        joints = self.file.start.joints_rad
        if len(joints) != n:
            raise ScenarioError(self.source, "start.joints_rad", list(joints), f"{self.robot.name} has {n} joints, so give {n} angles (rad)")
        if self.robot.kind != "planar":
            raise ScenarioError(self.source, "robot", self.robot.name, "capture planning needs a planar robot")
        problem = self.robot.capture_arm_problem
        if problem is not None:
            raise ScenarioError(self.source, "robot", self.robot.name, f"capture planning cannot use this arm: {problem}")
        try:
            self.robot.check_limits(self.q0)
        except InvalidInputError as err:
            raise ScenarioError(self.source, "start.joints_rad", list(joints), str(err)) from None
        planner = self.file.planner
        names = _core.planner_names()
        name = planner.name or "improved_rrt_star"
        if name not in names:
            raise ScenarioError(self.source, "planner.name", name, f"unknown planner; known planners: {', '.join(names)}")
        keys = _core.planner_option_keys(name)
        for key, value in planner.options.items():
            if key not in keys:
                raise ScenarioError(self.source, f"planner.options.{key}", value, f"unknown option of {name}; its options: {', '.join(keys)}")
        self._validate_in_core()

    def with_overrides(self, **overrides: Any) -> CaptureScenario:
        """A copy with sections replaced: ``planner={"max_iterations": 500}`` merges into
        ``[planner]``; a scalar key (``whole_arm_checking=False``) replaces it. Validated like the file."""
        if not overrides:
            return self
        data = self.file.model_dump(mode="python", exclude_unset=True)
        for key, value in overrides.items():
            if isinstance(value, Mapping) and isinstance(data.get(key), Mapping):
                data[key] = {**data[key], **value}
            else:
                data[key] = value
        if not isinstance(self.file.robot, str):
            data["robot"] = self.file.robot.model_dump(mode="python", exclude_unset=True)
        return CaptureScenario(validate(CaptureScenarioFile, data, f"{self.source} (with overrides)"), self.source, self.base_dir)

    # ---- accessors ----

    @property
    def name(self) -> str:
        return self.file.name

    @property
    def q0(self) -> Array:
        """Start configuration ``[x0, y0, θ0, q1..qn]`` (m, rad)."""
        return np.array(self.file.q0(), dtype=float)

    @property
    def grasp_point(self) -> Array:
        """Grasp point, inertial frame (m); with a ``[target]``, where it is at t = 0."""
        if self.file.target is not None:
            return np.asarray(self.file.target.grasp_at(0.0)[0], dtype=float)
        return np.array(self.file.grasp.point_m, dtype=float)

    def spec(self, *, seed: int | None = None, whole_arm_checking: bool | None = None) -> dict[str, Any]:
        """The capture file as the core reads it (same keys, robot as a spec object;
        docs/capture-pipeline.md, "Binding contract")."""
        spec = self.file.document(self.robot.spec.to_core_dict())
        if seed is not None:
            spec.setdefault("planner", {})["seed"] = _seed(seed)
        if whole_arm_checking is not None:
            spec["whole_arm_checking"] = _args.boolean("whole_arm_checking", whole_arm_checking)
        return spec

    def spec_json(self, **kwargs: Any) -> str:
        return json.dumps(self.spec(**kwargs))

    def _validate_in_core(self) -> None:
        """Runs the core's ``validate()`` (every range check lives there) and reports a bad value
        as a :class:`ScenarioError` naming this file and the key path."""
        try:
            _core.validate_capture(self.spec_json())
        except InvalidInputError as err:
            field = getattr(err, "field", None)
            if field is None:
                raise type(err)(f"{self.source}: {file_names(str(err))}") from None
            key = _file_key(field)
            raise ScenarioError(self.source, key, _value_at(self.file, key, getattr(err, "value", None)),
                                f"allowed: {file_names(getattr(err, 'allowed', ''))}") from None

    # ---- analysis ----

    def kinematic_maps(self, xs: npt.ArrayLike, ys: npt.ArrayLike) -> KinematicMaps:
        """Flexibility (Fig. 12) and manipulability per orientation (Fig. 14) on the grid
        ``xs`` × ``ys`` (inertial frame, m), with the base at its start pose."""
        xa, ya = _axis("xs", xs), _axis("ys", ys)
        raw = _core.kinematic_maps(self.spec_json(), xa, ya)
        return KinematicMaps(xs=xa, ys=ya, flexibility=np.asarray(raw["flexibility"]), manipulability=np.asarray(raw["manipulability"]),
                             orientations_rad=np.asarray(raw["orientations_rad"]))

    def energy_map(self, xs: npt.ArrayLike, ys: npt.ArrayLike, direction_rad: float) -> EnergyMap:
        """The energy field of Fig. 16 on the grid ``xs`` × ``ys`` (inertial, m), base at its
        start pose: the lowest minimum-energy cost ``T_min`` per unit end-effector speed along
        ``direction_rad`` (inertial, rad) over the feasible configurations (J per (m/s)²), NaN
        where none is feasible, and the end-effector orientation attaining it."""
        xa, ya = _axis("xs", xs), _axis("ys", ys)
        if isinstance(direction_rad, bool) or not isinstance(direction_rad, (int, float, np.integer, np.floating)):
            from freefloat.errors import InvalidParameterError

            raise InvalidParameterError(f"invalid value for `direction_rad`: {direction_rad!r}; allowed: a finite angle (rad)")
        raw = _core.energy_map(self.spec_json(), xa, ya, _args.real("direction_rad", direction_rad, finite=False))
        return EnergyMap(xs=xa, ys=ya, direction_rad=float(direction_rad), energy=np.asarray(raw["energy"]),
                         orientation_rad=np.asarray(raw["orientation_rad"]))

    def check_trajectory(self, q: npt.ArrayLike) -> TrajectoryCheck:
        """Exact distances of every body (base and links) to every obstacle for each row of
        ``q`` (N, nq), obstacles placed in the inertial frame (base-frame ones moved with the base)."""
        qa = np.ascontiguousarray(np.asarray(q, dtype=np.float64))
        if qa.ndim != 2 or qa.shape[1] != self.robot.nq:
            raise DimensionMismatchError(f"`q` has shape {qa.shape}, expected (N, {self.robot.nq})")
        if not np.all(np.isfinite(qa)):
            from freefloat.errors import NonFiniteError

            raise NonFiniteError("`q` contains NaN or infinite values")
        raw = _core.check_trajectory(self.spec_json(), qa)
        return TrajectoryCheck(
            min_clearance=np.asarray(raw["min_clearance"]),
            body_clearance=np.asarray(raw["body_clearance"]),
            body_names=list(raw["body_names"]),
            collisions=[{**c, "obstacle": file_names(c.get("obstacle"))} for c in raw["collisions"]],
            joint_limits_ok=bool(raw["joint_limits_ok"]),
        )

    def __repr__(self) -> str:
        f = self.file
        return (f"CaptureScenario({f.name!r}, robot={self.robot.name!r}, {len(f.obstacles)} inertial + "
                f"{len(f.base_obstacles)} base-frame obstacles, {len(f.keep_out)} keep-out zones)")


def load_capture_scenario(path: str | Path) -> CaptureScenario:
    """Reads and validates a capture scenario file; errors name the file, key path and value."""
    path = Path(path)
    return CaptureScenario(load_model(CaptureScenarioFile, path), str(path), path.parent)


def is_capture_scenario(path: str | Path) -> bool:
    """True when the TOML file at ``path`` is a capture scenario (it names a robot); False for a
    2D planning scenario or a file that cannot be parsed (the 2D loader then reports it)."""
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError):
        return False
    return "robot" in data


def _file_key(field: str) -> str:
    """A core key path as the file spells it (``q0`` is ``start.joints_rad``)."""
    return "start.joints_rad" if field.startswith("q0") else file_names(field)


def _value_at(file: CaptureScenarioFile, key: str, fallback: Any) -> Any:
    """The value at ``key`` (``a.b[2].c``) in the file as given, else the core's rendering."""
    node: Any = file.model_dump(mode="python")
    for part in key.replace("]", "").replace("[", ".").split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            return fallback
    # A key the file leaves out is None in the model: the value in force is the core's (its
    # rendering, a number where it is one).
    if node is not None:
        return node
    try:
        return float(fallback)
    except (TypeError, ValueError):
        return fallback


def _seed(value: Any) -> int:
    from freefloat.errors import InvalidParameterError

    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= int(value) < 2**64:
        raise InvalidParameterError(f"invalid value for `seed`: {value!r}; allowed: an integer from 0 to 2^64 - 1")
    return int(value)


def _axis(name: str, x: npt.ArrayLike) -> Array:
    a = np.ascontiguousarray(np.asarray(x, dtype=np.float64))
    if a.ndim != 1 or len(a) == 0:
        raise DimensionMismatchError(f"`{name}` must be a non-empty 1-D array of coordinates (m), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        from freefloat.errors import NonFiniteError

        raise NonFiniteError(f"`{name}` contains NaN or infinite values")
    return a


# ---- result types ----


def _plain(x: Any) -> Any:
    if isinstance(x, np.ndarray):
        return x.tolist()
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return {f.name: _plain(getattr(x, f.name)) for f in dataclasses.fields(x)}
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


@dataclasses.dataclass(frozen=True)
class KinematicMaps:
    """Kinematic-layer maps on a grid, base at its start pose."""

    __repr__ = _repr.compact

    xs: Array
    """(nx,) inertial x, m."""
    ys: Array
    """(ny,) inertial y, m."""
    flexibility: Array
    """(ny, nx) fraction of the orientation grid with a feasible arm configuration."""
    manipulability: Array
    """(ny, nx, n_orient) sqrt(det(J* J*ᵀ)) of the best feasible configuration; NaN where infeasible."""
    orientations_rad: Array
    """(n_orient,) end-effector orientations, inertial frame, rad."""


@dataclasses.dataclass(frozen=True)
class EnergyMap:
    """The energy layer's field on a grid (Fig. 16), base at its start pose."""

    __repr__ = _repr.compact

    xs: Array
    """(nx,) inertial x, m."""
    ys: Array
    """(ny,) inertial y, m."""
    direction_rad: float
    """End-effector velocity direction, inertial, rad."""
    energy: Array
    """(ny, nx) lowest T_min per unit speed, J per (m/s)² (= kg); NaN where infeasible."""
    orientation_rad: Array
    """(ny, nx) end-effector orientation of that configuration, rad; NaN where infeasible."""


@dataclasses.dataclass(frozen=True)
class TrajectoryCheck:
    """Exact-distance check of a joint trajectory (:meth:`CaptureScenario.check_trajectory`)."""

    __repr__ = _repr.compact

    min_clearance: Array
    """(N,) smallest distance of any body to any obstacle, m (negative: penetration)."""
    body_clearance: Array
    """(N, n_bodies) distance of each body to its nearest obstacle, m."""
    body_names: list[str]
    collisions: list[dict[str, Any]]
    """``{"sample", "body", "obstacle", "distance_m"}`` for each body closer than d_safe, once per
    sample (``distance_m`` signed: negative = penetration depth)."""
    joint_limits_ok: bool

    @property
    def n_violations(self) -> int:
        """The number of violations (:func:`violation_count`) among the rows given: samples
        closer than d_safe. Only the rows are known here, not the motion between them, so for a
        plan's own ``trajectory.q`` this is the plan's ``summary["n_violations"]`` less the
        samples whose only violation the final check found between them and the next sample."""
        return violation_count(self.collisions)


@dataclasses.dataclass(frozen=True)
class CaptureTree:
    """The end-effector tree of the tree-expanding layer (inertial frame)."""

    __repr__ = _repr.compact

    nodes: Array
    """(n, 2) m."""
    parents: npt.NDArray[np.int64]
    """(n,) parent index, -1 for the root."""
    iteration: npt.NDArray[np.int64]
    """(n,) iteration at which each node was added (for Fig. 11)."""

    def edges(self, up_to_iteration: int | None = None) -> Array:
        """(m, 2, 2) parent→child segments, optionally only of nodes added up to an iteration."""
        keep = self.parents >= 0
        if up_to_iteration is not None:
            keep &= self.iteration <= up_to_iteration
        child = np.flatnonzero(keep)
        if len(child) == 0:
            return np.zeros((0, 2, 2))
        return np.stack([self.nodes[self.parents[child]], self.nodes[child]], axis=1)


@dataclasses.dataclass(frozen=True)
class Pruned:
    """Nodes removed by the kinematic layer (Fig. 13)."""

    __repr__ = _repr.compact

    points: Array
    """(m, 2) inertial, m."""
    reason: list[str]
    """Why each was removed (e.g. ``keep_out``, ``low_flexibility``)."""


@dataclasses.dataclass(frozen=True)
class Waypoints:
    """Joint waypoints of the free-floating tracking, one per inertial EE waypoint."""

    __repr__ = _repr.compact

    q: Array
    """(k, nq) configuration including the base pose the motion so far has produced."""
    ee_error_m: Array
    """(k,) distance of the end effector from its inertial waypoint, m."""


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """The timed plan at the output sample rate (SI; v and a include the base)."""

    __repr__ = _repr.compact

    t: Array
    """(N,) s."""
    q: Array
    """(N, nq)."""
    v: Array
    """(N, nv) = q̇."""
    a: Array
    """(N, nv) = q̈."""
    tau: Array
    """(N, n) joint torques of the free-floating inverse dynamics, N m."""
    ee: Array
    """(N, 2) end effector, inertial, m."""
    min_clearance: Array
    """(N,) smallest body-obstacle distance, m."""


@dataclasses.dataclass(frozen=True)
class SimulationTrace:
    """The forward simulation of the full dynamics under the planned torques."""

    __repr__ = _repr.compact

    t: Array
    q: Array
    v: Array
    ee: Array
    """(N, 2) inertial, m."""
    ee_error_m: Array
    """(N,) distance from the planned end-effector position, m."""
    momentum_drift: float
    """Largest |L_O(t) − L_O(0)| over the run, angular momentum about the inertial origin, kg m²/s
    (as reported by the core; meaningless when ``t`` is empty, i.e. the simulation did not run)."""
    linear_momentum_drift: float
    """Largest |P(t) − P(0)| over the run, kg m/s (same caveat)."""
    min_clearance: Array


@dataclasses.dataclass(frozen=True)
class TargetTrace:
    """The target at each trajectory row (scenarios with a ``[target]``)."""

    __repr__ = _repr.compact

    pose: Array
    """(N, 3) centre x, y (m, inertial) and attitude θ (rad)."""
    grasp: Array
    """(N, 2) grasp point, inertial, m."""
    grasp_velocity: Array
    """(N, 2) grasp point velocity, inertial, m/s."""


@dataclasses.dataclass(frozen=True)
class CaptureResult:
    """The result of :func:`plan_capture`. ``status`` is one of :data:`STATUSES`; arrays are
    empty when the pipeline stopped before producing them."""

    status: str
    message: str | None
    scenario_name: str
    seed: int
    whole_arm_checking: bool
    timings_s: dict[str, float]
    tree: CaptureTree
    pruned: Pruned
    ee_path: Array
    """(m, 2) planned EE path vertices, inertial, m (after the energy layer when it ran)."""
    ee_path_kinematic: Array
    """(m', 2) the path of the tree and kinematic layers before the energy layer (Fig. 17)."""
    waypoints: Waypoints
    trajectory: Trajectory
    simulation: SimulationTrace
    collisions: list[dict[str, Any]]
    summary: dict[str, Any]
    stages: list[dict[str, Any]]
    """The dynamic stages' reports in order (``name``, ``objective_before``, ``objective_after``,
    ``kept``, ``detail``, ``time_s``); empty for policy ``none``."""
    scenario: CaptureScenario = dataclasses.field(repr=False, compare=False)
    target: TargetTrace | None = None
    """The target at each trajectory row; ``None`` without a ``[target]``."""

    @property
    def capture_grasp_point(self) -> Array:
        """Where the grasp point is at the end of the trajectory (the capture), inertial, m; the
        fixed grasp point without a moving target or without a trajectory."""
        if self.target is not None and len(self.target.grasp):
            return self.target.grasp[-1]
        return self.scenario.grasp_point

    @property
    def solved(self) -> bool:
        return self.status == "exact"

    def __repr__(self) -> str:
        s = self.summary
        extra = ""
        if self.solved:
            extra = (f", goal error {s['goal_error_m'] * 1e3:.3f} mm, min clearance {s['min_clearance_m']:.3f} m, "
                     f"{len(self.trajectory.t)} samples, base moved {s['base_displacement_m'] * 1e3:.1f} mm")
        return f"CaptureResult({self.scenario_name!r}, seed={self.seed}, status={self.status!r}{extra})"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict of every field but the scenario (NaN/inf → None)."""
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self) if f.name != "scenario"}

    def summary_dict(self) -> dict[str, Any]:
        """The content of ``summary.json`` (keys in docs/capture-outputs.md)."""
        out: dict[str, Any] = {
            "scenario": self.scenario_name,
            "status": self.status,
            "message": self.message,
            "seed": self.seed,
            "whole_arm_checking": self.whole_arm_checking,
            "timings_s": dict(self.timings_s),
        }
        out.update(self.summary)
        out["stages"] = [dict(r) for r in self.stages]
        out["n_samples"] = int(len(self.trajectory.t))
        out["n_collisions"] = len(self.collisions)
        out["n_violations"] = violation_count(self.collisions)
        out["stopping_stage"] = STOPPING_STAGE.get(self.status)
        nodes = self.tree.nodes
        out["closest_approach_m"] = (float(np.min(np.linalg.norm(nodes - self.capture_grasp_point, axis=1)))
                                     if len(nodes) else None)
        out["pruned_by_reason"] = {r: self.pruned.reason.count(r) for r in sorted(set(self.pruned.reason))}
        return _plain(out)

    def write(self, out_dir: str | Path, figures: bool = True, gif: bool = True,
              progress: Callable[[str], None] | None = None, figure_options: Any = None,
              ablation: CaptureResult | Future[CaptureResult] | Callable[[], CaptureResult] | None = None, *,
              force: bool = False, workers: int = 1) -> list[Path]:
        """Writes ``trajectory.csv``, ``summary.json`` and (optionally) the figures and the GIF
        into ``out_dir``; returns the paths written. ``progress(label)`` is called before each file;
        ``figure_options`` (a :class:`freefloat.FigureOptions`) sets formats, dpi and titles.
        Fig. 23b is written only with ``ablation``, which the caller plans
        (:func:`plan_ablation`; or its future, planned in another thread meanwhile; or a
        function planning it where the figure is drawn): writers only write. ``workers > 1``
        draws the figures in that many forked processes at once (the same files;
        :func:`freefloat.capture.output.write_all`).
        The files are written into a temporary folder and moved into place when complete; a
        previous plan output in ``out_dir`` is replaced whole, any other non-empty folder needs
        ``force=True`` (:mod:`freefloat._outputs`, docs/errors.md)."""
        from freefloat import _outputs
        from freefloat.capture import output as capture_output

        final = Path(out_dir)
        with _outputs.staged_dir(final, "plan", force) as tmp:
            written = capture_output.write_all(self, tmp, figures=figures, gif=gif, progress=progress,
                                               figure_options=figure_options, ablation=ablation, workers=workers)
        return [final / p.relative_to(tmp) for p in written]


def _arr(x: Any, shape_tail: tuple[int, ...] = ()) -> Array:
    a = np.asarray(x if x is not None else [], dtype=np.float64)
    if a.size == 0 and shape_tail:
        return np.zeros((0, *shape_tail))
    return a


def _largest(x: Any) -> float:
    """The largest absolute value of a drift report (a number or per-sample values); NaN if none."""
    a = np.abs(np.asarray(x if x is not None else [], dtype=np.float64))
    return float(a.max()) if a.size else float("nan")


def file_names(text: Any) -> Any:
    """The core's obstacle names in the words of the scenario file. An obstacle named with its
    description (``obstacles_inertial[0] (circle at …)``, in collisions and statuses) becomes
    ``obstacle 1 (circle at …)`` — numbered from 1 as in the paper and in every figure; base-frame
    ones ``base obstacle 1 (…)``. A field of one (``obstacles_inertial[1].radius``, in input
    errors) becomes the scenario file's key path ``obstacles[1].radius`` (docs/decisions.md)."""
    if not isinstance(text, str):
        return text
    text = re.sub(r"obstacles_inertial\[(\d+)\] \(", lambda m: f"obstacle {int(m[1]) + 1} (", text)
    text = re.sub(r"obstacles_base\[(\d+)\] \(", lambda m: f"base obstacle {int(m[1]) + 1} (", text)
    return text.replace("obstacles_inertial[", "obstacles[").replace("obstacles_base[", "base_obstacles[")


def _rows(flat: Any, width: int) -> Array:
    """A flat row-major list from the core as an (n, width) array."""
    a = np.asarray(flat if flat is not None else [], dtype=np.float64)
    return a.reshape(-1, width) if a.size else np.zeros((0, width))


def _result(raw: dict[str, Any], scenario: CaptureScenario, seed: int, whole_arm: bool) -> CaptureResult:
    """The core's serialized ``CapturePlan`` (crates/freefloat/src/capture/result.rs) as named arrays."""
    nq, nv, n = scenario.robot.nq, scenario.robot.nv, scenario.robot.n_joints
    tr = raw.get("tree") or {}
    pruned = raw.get("pruned") or []
    tj = raw.get("trajectory") or {}
    sm = raw.get("simulation") or {}
    collisions = [{**c, "obstacle": file_names(c.get("obstacle"))} for c in raw.get("collisions") or []]
    return CaptureResult(
        status=str(raw["status"]),
        message=file_names(raw.get("message")),
        scenario_name=scenario.name,
        seed=seed,
        whole_arm_checking=whole_arm,
        timings_s={k: float(v) for k, v in (raw.get("timings") or {}).items()},
        tree=CaptureTree(nodes=_arr(tr.get("nodes"), (2,)), parents=np.asarray(tr.get("parents", []), dtype=np.int64),
                         iteration=np.asarray(tr.get("iteration", []), dtype=np.int64)),
        pruned=Pruned(points=_arr([p for p, _ in pruned], (2,)), reason=[str(r) for _, r in pruned]),
        ee_path=_arr(raw.get("ee_path"), (2,)),
        ee_path_kinematic=_arr(raw.get("ee_path_kinematic"), (2,)),
        waypoints=Waypoints(q=_rows(raw.get("waypoints_q"), nq), ee_error_m=_arr(raw.get("waypoints_ee_error"))),
        trajectory=Trajectory(t=_arr(tj.get("t")), q=_rows(tj.get("q"), nq), v=_rows(tj.get("v"), nv), a=_rows(tj.get("a"), nv),
                              tau=_rows(tj.get("tau"), n), ee=_rows(tj.get("ee"), 2),
                              min_clearance=_arr(raw.get("trajectory_min_clearance"))),
        simulation=SimulationTrace(t=_arr(sm.get("t")), q=_rows(sm.get("q"), nq), v=_rows(sm.get("v"), nv), ee=_rows(sm.get("ee"), 2),
                                   ee_error_m=_arr(sm.get("ee_error")), momentum_drift=_largest(sm.get("angular_momentum_drift")),
                                   linear_momentum_drift=_largest(sm.get("linear_momentum_drift")),
                                   min_clearance=_arr(raw.get("simulation_min_clearance"))),
        collisions=collisions,
        # The one violation count (docs/capture-outputs.md), also in `result.summary`.
        summary={**(raw.get("summary") or {}), "n_violations": violation_count(collisions)},
        stages=[dict(r) for r in raw.get("stages") or []],
        scenario=scenario,
        target=None if raw.get("target") is None else TargetTrace(
            pose=_rows(raw["target"].get("pose"), 3), grasp=_rows(raw["target"].get("grasp"), 2),
            grasp_velocity=_rows(raw["target"].get("grasp_velocity"), 2)),
    )


def plan_capture(scenario_or_path: CaptureScenario | str | Path, *, seed: int | None = None,
                 whole_arm_checking: bool | None = None, **overrides: Any) -> CaptureResult:
    """Plans a capture: tree-expanding, obstacle-clearance and kinematic layers, free-floating
    tracking, time law, inverse dynamics and the forward simulation (docs/capture-pipeline.md).

    ``seed`` and ``whole_arm_checking`` override the scenario's (``False``: only the end
    effector is checked, the Fig. 23b ablation); other keywords override scenario sections
    (:meth:`CaptureScenario.with_overrides`), e.g. ``planner={"max_iterations": 2000}`` or
    ``optimization={"policy": "greedy"}`` (the energy and torque layers, :data:`POLICIES`).
    Planner outcomes are the ``status``; bad input raises a :class:`freefloat.InvalidInputError`.
    """
    sc = scenario_or_path if isinstance(scenario_or_path, CaptureScenario) else load_capture_scenario(scenario_or_path)
    sc = sc.with_overrides(**overrides)
    spec = sc.spec(seed=seed, whole_arm_checking=whole_arm_checking)
    try:
        raw = _core.plan_capture(json.dumps(spec))
    except InvalidInputError as err:
        # The core names the JSON key path; add the file it came from.
        raise type(err)(f"{sc.source}: {file_names(str(err))}") from None
    return _result(dict(raw), sc, int(spec["planner"]["seed"]), bool(spec["whole_arm_checking"]))


def plan_ablation(result: CaptureResult) -> CaptureResult:
    """The Fig. 23b ablation of ``result``: its scenario and seed planned with only the end
    effector checked (``whole_arm_checking=False``)."""
    return plan_capture(result.scenario, seed=result.seed, whole_arm_checking=False)
