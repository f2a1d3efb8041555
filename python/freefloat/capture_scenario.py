"""Capture scenario files (docs/scenario-format.md, "Capture scenarios") as pydantic models.

A capture scenario names a robot (a robot file path relative to the scenario file, or an inline
``[robot]`` table), the start configuration (base at rest), the grasp point on the debris,
obstacles fixed in the inertial frame (``[[obstacles]]``: debris appendages, the target body) and
in the base frame (``[[base_obstacles]]``: the servicer's own solar arrays), end-effector keep-out
zones, and the options of each layer. Absent options take the defaults of the Rust core
(docs/capture-pipeline.md). Units are SI; every key with a unit carries it as a suffix.

:meth:`CaptureScenarioFile.to_spec` maps the file to the JSON object ``freefloat._core.plan_capture``
reads (the binding contract in docs/capture-pipeline.md).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

import pydantic

from freefloat._toml import Bool, Float, Int, Str, StrictModel
from freefloat.robot_file import RobotFile
from freefloat.scenario import Obstacle


def _finite(v: float) -> float:
    if not math.isfinite(v):
        raise ValueError("must be a finite number")
    return v


Finite = Annotated[Float, pydantic.AfterValidator(_finite)]
Positive = Annotated[Float, pydantic.Field(gt=0), pydantic.AfterValidator(_finite)]
NonNegative = Annotated[Float, pydantic.Field(ge=0), pydantic.AfterValidator(_finite)]
Point = tuple[Finite, Finite]


class StartFile(StrictModel):
    """Start configuration; the base starts at rest (zero momentum)."""

    base_xy_m: Point = (0.0, 0.0)
    base_theta_rad: Finite = 0.0
    joints_rad: list[Finite] = pydantic.Field(min_length=1)


class GraspFile(StrictModel):
    """The grasp point on the debris (inertial frame) and an optional range of approach
    orientations of the end effector (inertial frame, rad, ``[min, max]``)."""

    point_m: Point
    tolerance_m: Positive | None = None
    approach_rad: tuple[Finite, Finite] | None = None

    @pydantic.model_validator(mode="after")
    def _ordered(self) -> GraspFile:
        if self.approach_rad is not None and not self.approach_rad[0] <= self.approach_rad[1]:
            raise ValueError(f"approach_rad {list(self.approach_rad)} must be [min, max] with min <= max")
        return self


class BoundsFile(StrictModel):
    """The region the end-effector path is sampled in (inertial frame, m)."""

    min_m: Point
    max_m: Point

    @pydantic.model_validator(mode="after")
    def _ordered(self) -> BoundsFile:
        if not (self.min_m[0] < self.max_m[0] and self.min_m[1] < self.max_m[1]):
            raise ValueError(f"min_m {list(self.min_m)} must be below max_m {list(self.max_m)} on both axes")
        return self


class ClearanceFile(StrictModel):
    """Obstacle-clearance layer: F = k / exp(log_a(dis / d_safe)) (paper eq. 12)."""

    d_safe_m: Positive | None = None
    k: Positive | None = None
    a: Annotated[Float, pydantic.Field(gt=1), pydantic.AfterValidator(_finite)] | None = None


class KinematicFile(StrictModel):
    """Kinematic layer: orientation grid, flexibility pruning and singularity threshold."""

    orientation_samples: Annotated[Int, pydantic.Field(ge=4, le=100_000)] | None = None
    min_flexibility: Annotated[Float, pydantic.Field(ge=0, le=1)] | None = None
    manipulability_threshold: NonNegative | None = None
    flexibility_saturation: Annotated[Float, pydantic.Field(ge=0, le=1)] | None = None


class PlannerFile(StrictModel):
    """Tree-expanding layer: the planner (default the improved RRT*) and its limits."""

    name: Str | None = None
    seed: Annotated[Int, pydantic.Field(ge=0)] = 0
    max_iterations: Annotated[Int, pydantic.Field(gt=0)] | None = None
    time_limit_s: Positive | None = None
    #: Options of the chosen planner (docs/scenario-format.md, planner options), e.g. ``step = 0.1``;
    #: absent: the core's defaults for capture (docs/capture-pipeline.md).
    options: dict[str, Bool | Int | Float | Str] = {}


class TimeLawFile(StrictModel):
    """Time law along the end-effector arc length, at rest at both ends; give ``duration_s`` or
    ``max_ee_speed_m_s`` (not both)."""

    kind: Literal["min_jerk", "trapezoidal"] | None = None
    duration_s: Positive | None = None
    max_ee_speed_m_s: Positive | None = None

    @pydantic.model_validator(mode="after")
    def _one(self) -> TimeLawFile:
        if self.duration_s is not None and self.max_ee_speed_m_s is not None:
            raise ValueError("give duration_s or max_ee_speed_m_s, not both")
        return self


class TrackingFile(StrictModel):
    """Free-floating tracking of the inertial-frame waypoints."""

    method: Literal["momentum", "resolved_rate"] | None = None
    tolerance_m: Positive | None = None
    waypoint_spacing_m: Positive | None = None
    max_iterations: Annotated[Int, pydantic.Field(ge=1, le=10_000)] | None = None
    corner_radius_m: Annotated[Float, pydantic.Field(ge=0, le=10)] | None = None
    resolved_rate_task: Literal["pose", "position"] | None = None
    """Resolved rate only: track the EE pose (position and planned orientation, the whole J*) or
    the position only (minimum-norm joint motion)."""


class CheckerFile(StrictModel):
    """Whole-arm checker between tree nodes (docs/capture-pipeline.md): extra margin against the
    base-attitude prediction error, body displacement between checked configurations, IK step
    along an edge, and how many attempts (doubled margin, next seed) before ``in_collision``."""

    margin_m: NonNegative | None = None
    delta_m: Positive | None = None
    ee_step_m: Positive | None = None
    max_attempts: Annotated[Int, pydantic.Field(ge=1, le=100)] | None = None
    #: Base attitude predicted for a node while planning: after a straight joint motion from the
    #: start (``straight_line``) or the start attitude (``start``, for comparison).
    attitude_prediction: Literal["straight_line", "start"] | None = None


class SimulationFile(StrictModel):
    """Forward simulation of the full dynamics with the feed-forward torques (+ optional joint PD)."""

    dt_s: Positive | None = None
    sample_dt_s: Positive | None = None
    kp: NonNegative | None = None
    kd: NonNegative | None = None


class OptimizationFile(StrictModel):
    """The dynamic layers (docs/capture-pipeline.md, "Multi-layer optimization"): ``policy``
    ``none`` (default: first feasible configuration per node), ``greedy`` (energy layer + torque
    layer with the paper's greedy policy) or ``dp`` (the same layers, exact DP selection)."""

    policy: Literal["none", "greedy", "dp"] | None = None
    #: Energy layer: sampling disc radius (m), samples per iteration, pickup probability p,
    #: iterations per vertex, relative convergence tolerance.
    radius_m: Annotated[Float, pydantic.Field(gt=0, le=1), pydantic.AfterValidator(_finite)] | None = None
    samples: Annotated[Int, pydantic.Field(ge=1, le=1000)] | None = None
    pickup_probability: Annotated[Float, pydantic.Field(ge=0, le=1)] | None = None
    max_iterations: Annotated[Int, pydantic.Field(ge=1, le=10_000)] | None = None
    tolerance: Annotated[Float, pydantic.Field(gt=0, lt=1)] | None = None
    #: Torque layer: orientation lattice step h (rad), window M steps on each side, largest
    #: change R steps per waypoint, weights w_E (1/J) and w_τ (1/(N² m² s)).
    orientation_step_rad: Annotated[Float, pydantic.Field(gt=0, le=1), pydantic.AfterValidator(_finite)] | None = None
    orientation_steps: Annotated[Int, pydantic.Field(ge=0, le=50)] | None = None
    orientation_rate_steps: Annotated[Int, pydantic.Field(ge=1, le=20)] | None = None
    weight_energy: NonNegative | None = None
    weight_torque: NonNegative | None = None


class CaptureScenarioFile(StrictModel):
    """A capture scenario file."""

    name: Str
    description: Str = ""
    #: A robot file path (relative to the scenario file) or an inline robot table.
    robot: Str | RobotFile
    start: StartFile
    grasp: GraspFile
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

    def q0(self) -> list[float]:
        """``[x0, y0, θ0, q1..qn]`` of the start."""
        return [*self.start.base_xy_m, self.start.base_theta_rad, *self.start.joints_rad]

    def to_spec(self, robot_spec: dict[str, Any]) -> dict[str, Any]:
        """The JSON object of ``_core.plan_capture`` (absent options are left to the core's defaults)."""

        def section(model: StrictModel) -> dict[str, Any]:
            return model.model_dump(mode="json", exclude_none=True)

        spec: dict[str, Any] = {
            "robot": robot_spec,
            "q0": self.q0(),
            "grasp": {
                "point": list(self.grasp.point_m),
                **({"tolerance_m": self.grasp.tolerance_m} if self.grasp.tolerance_m is not None else {}),
                "approach_rad": None if self.grasp.approach_rad is None else list(self.grasp.approach_rad),
            },
            "obstacles_inertial": [o.model_dump(mode="json") for o in self.obstacles],
            "obstacles_base": [o.model_dump(mode="json") for o in self.base_obstacles],
            "keep_out": [o.model_dump(mode="json") for o in self.keep_out],
            "clearance": section(self.clearance),
            "kinematic": section(self.kinematic),
            # Empty options are left out: the core's default options (step 0.1 m) then apply.
            "planner": {k: v for k, v in section(self.planner).items() if k != "seed" and v != {}},
            "time_law": section(self.time_law),
            "tracking": section(self.tracking),
            "simulation": section(self.simulation),
            "checker": section(self.checker),
            "optimization": section(self.optimization),
            "whole_arm_checking": self.whole_arm_checking,
            "seed": self.planner.seed,
        }
        if self.bounds is not None:
            spec["bounds"] = {"min": list(self.bounds.min_m), "max": list(self.bounds.max_m)}
        return spec


def is_capture_document(data: dict[str, Any]) -> bool:
    """True when a parsed scenario document is a capture scenario (it has a robot)."""
    return "robot" in data
