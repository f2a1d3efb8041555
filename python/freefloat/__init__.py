"""freefloat: motion planning for free-floating space robots.

The heavy computation lives in the Rust core (``freefloat._core``); this package adds scenario
files, plotting, the command line and reports. Units are SI and every array names its frame.
"""

from __future__ import annotations

from freefloat._core import __version__
from freefloat.capture import (
    CaptureResult,
    CaptureScenario,
    EnergyMap,
    KinematicMaps,
    TrajectoryCheck,
    load_capture_scenario,
    plan_capture,
)
from freefloat.capture import GeneratedProblem, generate_capture_problems
from freefloat.capture.stages import CaptureProblem, StageOutput
from freefloat.compare import Comparison, compare
from freefloat.errors import (
    DimensionMismatchError,
    FreefloatError,
    InvalidInertiaError,
    InvalidInputError,
    InvalidMassError,
    InvalidParameterError,
    JointOutOfLimitsError,
    NonFiniteError,
    NotPositiveDefiniteError,
    OptionTypeError,
    PlannerBugError,
    ScenarioError,
    UnknownJointKindError,
    UnknownOptionError,
    UnknownParentError,
    UnknownPlannerError,
)
from freefloat.figure_style import FigureOptions
from freefloat.figure_style import options as figure_options
from freefloat.planning import (
    PLANNERS,
    PlanResult,
    ShortestPath,
    Tree,
    World,
    plan,
    plan_scenario,
    planner_defaults,
    shortest_path,
    shortest_to_goal_region,
)
from freefloat.robot import Drift, Kinematics, Momentum, ReducedKinematicsResult, Robot, SimulationResult
from freefloat.planning import Circle, Polygon, Rect, RotatedRect, Scenario, load_scenario
from freefloat.planning import FAMILIES, FamilyParam, GeneratedWorld, family_params, generate_world

__all__ = [
    "__version__",
    # errors
    "DimensionMismatchError",
    "FreefloatError",
    "InvalidInertiaError",
    "InvalidInputError",
    "InvalidMassError",
    "InvalidParameterError",
    "JointOutOfLimitsError",
    "NonFiniteError",
    "NotPositiveDefiniteError",
    "OptionTypeError",
    "PlannerBugError",
    "ScenarioError",
    "UnknownJointKindError",
    "UnknownOptionError",
    "UnknownParentError",
    "UnknownPlannerError",
    # robot model (issue 3)
    "Drift",
    "Kinematics",
    "Momentum",
    "ReducedKinematicsResult",
    "Robot",
    "SimulationResult",
    # capture planning (issue 4)
    "CaptureProblem",
    "CaptureResult",
    "CaptureScenario",
    "EnergyMap",
    "KinematicMaps",
    "TrajectoryCheck",
    "load_capture_scenario",
    "plan_capture",
    "StageOutput",
    # comparison of variants and the report (issue 5)
    "Comparison",
    "compare",
    "GeneratedProblem",
    "generate_capture_problems",
    # figures (issue 15)
    "FigureOptions",
    "figure_options",
    # planning (issue 2)
    "Circle",
    "PLANNERS",
    "PlanResult",
    "Polygon",
    "Rect",
    "RotatedRect",
    "Scenario",
    "ShortestPath",
    "Tree",
    "World",
    "load_scenario",
    "plan",
    "planner_defaults",
    "plan_scenario",
    "shortest_path",
    "shortest_to_goal_region",
    # generated worlds (issue 16)
    "FAMILIES",
    "FamilyParam",
    "GeneratedWorld",
    "family_params",
    "generate_world",
]
