"""Capture scenario files (docs/scenario-format.md, "Capture scenarios") as pydantic models.

A capture scenario names a robot (a robot file path relative to the scenario file, or an inline
``[robot]`` table), the start configuration (base at rest), the grasp point on the debris,
obstacles fixed in the inertial frame (``[[obstacles]]``: debris appendages, the target body) and
in the base frame (``[[base_obstacles]]``: the servicer's own solar arrays), end-effector keep-out
zones, and the options of each layer. Absent options take the defaults of the Rust core
(docs/capture-pipeline.md). Units are SI; every key with a unit carries it as a suffix.

:meth:`CaptureScenarioFile.document` is the file as the core reads it (the binding contract in
docs/capture-pipeline.md): the same keys, the robot as a spec object. These models check syntax
(keys, types, finite numbers); every range check is the core's ``validate()``, run when the
scenario is loaded, so a value is judged in one place however it arrives.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

import pydantic

from freefloat._toml import Bool, Float, Int, Str, StrictModel
from freefloat.robot.file import RobotFile
from freefloat.planning.scenario import Obstacle


def _finite(v: float) -> float:
    if not math.isfinite(v):
        raise ValueError("must be a finite number")
    return v


Finite = Annotated[Float, pydantic.AfterValidator(_finite)]
Point = tuple[Finite, Finite]


class StartFile(StrictModel):
    """Start configuration; the base starts at rest (zero momentum)."""

    base_xy_m: Point = (0.0, 0.0)
    base_theta_rad: Finite = 0.0
    joints_rad: list[Finite]


class GraspFile(StrictModel):
    """The grasp point on the debris (inertial frame) and an optional range of approach
    orientations of the end effector (inertial frame, rad, ``[min, max]``)."""

    #: Required without a ``[target]`` (which carries the grasp point), absent with one.
    point_m: Point | None = None
    tolerance_m: Finite | None = None
    approach_rad: tuple[Finite, Finite] | None = None


class TargetFile(StrictModel):
    """The target body (issue 14): pose of its centre at t = 0 and constant velocity and spin
    (inertial), the grasp point, the grasp direction and the obstacles fixed to it (body frame).
    Spin 0 and velocity 0 is a static target: the fixed-grasp capture."""

    center_m: Point
    angle_rad: Finite = 0.0
    velocity_m_s: Point = (0.0, 0.0)
    spin_rad_s: Finite = 0.0
    grasp_point_m: Point
    grasp_direction_rad: Finite
    approach_tolerance_rad: Finite | None = None
    capture_window_s: tuple[Finite, Finite] | None = None
    capture_step_s: Finite | None = None
    approach_length_m: Finite | None = None
    velocity_tolerance_m_s: Finite | None = None
    obstacles: list[Obstacle] = []

    @property
    def moving(self) -> bool:
        return self.spin_rad_s != 0.0 or tuple(self.velocity_m_s) != (0.0, 0.0)

    def pose_at(self, t: Any) -> Any:
        """``(N, 3)`` rows ``[x, y, θ]`` of the centre and attitude at times ``t`` (s)."""
        import numpy as np

        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.column_stack([self.center_m[0] + self.velocity_m_s[0] * t, self.center_m[1] + self.velocity_m_s[1] * t,
                                self.angle_rad + self.spin_rad_s * t])

    def grasp_at(self, t: Any) -> Any:
        """``(N, 2)`` grasp point (inertial) at times ``t`` (s)."""
        import numpy as np

        p = self.pose_at(t)
        c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
        gx, gy = self.grasp_point_m
        return np.column_stack([p[:, 0] + c * gx - s * gy, p[:, 1] + s * gx + c * gy])


class BoundsFile(StrictModel):
    """The region the end-effector path is sampled in (inertial frame, m)."""

    min_m: Point
    max_m: Point


class ClearanceFile(StrictModel):
    """Obstacle-clearance layer: F = k / exp(log_a(dis / d_safe)) (paper eq. 12)."""

    d_safe_m: Finite | None = None
    k: Finite | None = None
    a: Finite | None = None
    #: Weight w of eq. 12 in the tree's edge cost ∫ (1 + w F / k) ds (0: path length only).
    repulsion_weight: Finite | None = None


class KinematicFile(StrictModel):
    """Kinematic layer: orientation grid, flexibility pruning and singularity threshold."""

    orientation_samples: Int | None = None
    min_flexibility: Finite | None = None
    manipulability_threshold: Finite | None = None
    flexibility_saturation: Finite | None = None
    #: Manipulability as a preference: the best feasible orientation within this angle (rad) of
    #: the reference (0: the feasible one nearest to it).
    manipulability_window_rad: Finite | None = None


class PlannerFile(StrictModel):
    """Tree-expanding layer: the planner (default the improved RRT*) and its limits."""

    name: Str | None = None
    seed: Int = 0
    max_iterations: Int | None = None
    time_limit_s: Finite | None = None
    #: Options of the chosen planner (docs/scenario-format.md, planner options), e.g. ``step = 0.1``;
    #: absent: the core's defaults for capture (docs/capture-pipeline.md).
    options: dict[str, Bool | Int | Float | Str] = {}


class TimeLawFile(StrictModel):
    """Time law along the end-effector arc length, at rest at both ends; give ``duration_s`` or
    ``max_ee_speed_m_s`` (not both)."""

    kind: Literal["min_jerk", "trapezoidal"] | None = None
    duration_s: Finite | None = None
    max_ee_speed_m_s: Finite | None = None


class TrackingFile(StrictModel):
    """Free-floating tracking of the inertial-frame waypoints."""

    method: Literal["momentum", "resolved_rate"] | None = None
    tolerance_m: Finite | None = None
    waypoint_spacing_m: Finite | None = None
    max_iterations: Int | None = None
    corner_radius_m: Finite | None = None
    resolved_rate_task: Literal["pose", "position"] | None = None
    """Resolved rate only: track the EE pose (position and planned orientation, the whole J*) or
    the position only (minimum-norm joint motion)."""


class CheckerFile(StrictModel):
    """Whole-arm checker between tree nodes (docs/capture-pipeline.md): extra margin against the
    base-attitude prediction error, body displacement between checked configurations, IK step
    along an edge, and how many attempts (doubled margin, next seed) before ``in_collision``."""

    margin_m: Finite | None = None
    delta_m: Finite | None = None
    ee_step_m: Finite | None = None
    max_attempts: Int | None = None
    #: Base attitude predicted for a node while planning: after a straight joint motion from the
    #: start (``straight_line``) or the start attitude (``start``, for comparison).
    attitude_prediction: Literal["straight_line", "start"] | None = None


class SimulationFile(StrictModel):
    """Forward simulation of the full dynamics under the written torques, open loop by default
    (``kp`` = ``kd`` = 0, the core's defaults); a joint PD on the reference only when set."""

    dt_s: Finite | None = None
    sample_dt_s: Finite | None = None
    kp: Finite | None = None
    kd: Finite | None = None


class TreeEnergyFile(StrictModel):
    """The paper's energy layer as a hook of tree growth (§4.1, Fig. 9): Sample ``samples``
    backup nodes in the disc of ``radius_m`` around each new node, Replace each by eq. 14's
    offset down the energy gradient, Pickup the lowest-energy one with probability ``p`` (else a
    random one), Replace the new node; ``iterations`` rounds at most."""

    enabled: Bool | None = None
    radius_m: Finite | None = None
    samples: Int | None = None
    p: Finite | None = None
    iterations: Int | None = None
    tolerance: Finite | None = None
    gradient_step_m: Finite | None = None


StageName = Literal["corner_rounding", "energy_layer", "torque_layer", "greedy_policy", "greedy_timing"]


class OptimizationFile(StrictModel):
    """The dynamic layers (docs/capture-pipeline.md, "Multi-layer optimization"): ``policy``
    ``none`` (default: first feasible configuration per node), ``greedy`` (energy layer + torque
    layer with the paper's greedy policy) or ``dp`` (the same layers, exact DP selection)."""

    policy: Literal["none", "greedy", "dp"] | None = None
    #: Energy layer: sampling disc radius (m), samples per iteration, pickup probability p,
    #: iterations per vertex, relative convergence tolerance.
    radius_m: Finite | None = None
    samples: Int | None = None
    pickup_probability: Finite | None = None
    max_iterations: Int | None = None
    tolerance: Finite | None = None
    #: Torque layer: orientation lattice step h (rad), window M steps on each side, largest
    #: change R steps per waypoint, weights w_E (1/J) and w_τ (1/(N² m² s)).
    orientation_step_rad: Finite | None = None
    orientation_steps: Int | None = None
    orientation_rate_steps: Int | None = None
    weight_energy: Finite | None = None
    weight_torque: Finite | None = None
    #: The dynamic stages that run (in pipeline order); absent: corner_rounding, energy_layer,
    #: torque_layer. ``greedy_policy`` is the paper's eqs. 15–16 as written.
    stages: list[StageName] | None = None
    #: Keep a stage's plan only when it lowers the executed objective (false: the paper's order).
    keep_if_better: Bool | None = None
    tree_energy: TreeEnergyFile | None = None
    #: The greedy policy stage: eq. 15's relative band before eq. 16 chooses, and its lookahead.
    greedy_energy_band: Finite | None = None
    greedy_lookahead: Bool | None = None


class CaptureScenarioFile(StrictModel):
    """A capture scenario file."""

    name: Str
    description: Str = ""
    #: A robot file path (relative to the scenario file) or an inline robot table.
    robot: Str | RobotFile
    start: StartFile
    grasp: GraspFile = GraspFile()
    #: The moving target carrying the grasp point (issue 14); absent: the grasp point is fixed.
    target: TargetFile | None = None
    bounds: BoundsFile | None = None
    obstacles: list[Obstacle] = []
    base_obstacles: list[Obstacle] = []
    keep_out: list[Obstacle] = []
    clearance: ClearanceFile = ClearanceFile()
    kinematic: KinematicFile = KinematicFile()
    planner: PlannerFile = PlannerFile()
    time_law: TimeLawFile = TimeLawFile()
    tracking: TrackingFile = TrackingFile()
    simulation: SimulationFile = SimulationFile()
    checker: CheckerFile = CheckerFile()
    optimization: OptimizationFile = OptimizationFile()
    #: false: only the end effector is checked against obstacles (the Fig. 23b ablation).
    whole_arm_checking: Bool = True
    #: Wall-time limit of the whole capture (s); absent: none (each stage has its own bounds).
    time_limit_s: Finite | None = None

    def q0(self) -> list[float]:
        """``[x0, y0, θ0, q1..qn]`` of the start."""
        return [*self.start.base_xy_m, self.start.base_theta_rad, *self.start.joints_rad]

    def document(self, robot_spec: dict[str, Any]) -> dict[str, Any]:
        """The file as the core reads it (``_core.CaptureProblem``): the same keys and sections,
        absent options left out (the core's defaults apply), the robot as a spec object."""
        doc = self.model_dump(mode="json", exclude_none=True)
        doc["robot"] = robot_spec
        return doc


def is_capture_document(data: dict[str, Any]) -> bool:
    """True when a parsed scenario document is a capture scenario (it has a robot)."""
    return "robot" in data
