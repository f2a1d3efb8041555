"""freefloat: motion planning for free-floating space robots.

The heavy computation lives in the Rust core (``freefloat._core``); this package adds scenario
files, plotting, the command line and reports. Units are SI and every array names its frame.
"""

from __future__ import annotations

from freefloat._core import __version__
from freefloat.errors import (
    DimensionMismatchError,
    FreefloatError,
    InvalidInputError,
    InvalidParameterError,
    NonFiniteError,
    OptionTypeError,
    PlannerBugError,
    ScenarioError,
    UnknownOptionError,
    UnknownPlannerError,
)
from freefloat.planning import (
    PLANNERS,
    PlanResult,
    ShortestPath,
    Tree,
    World,
    plan,
    plan_scenario,
    shortest_path,
    shortest_to_goal_region,
)
from freefloat.scenario import Circle, Polygon, Rect, RotatedRect, Scenario, load_scenario

__all__ = [
    "__version__",
    "DimensionMismatchError",
    "FreefloatError",
    "InvalidInputError",
    "InvalidParameterError",
    "NonFiniteError",
    "ScenarioError",
    # planning (issue 2)
    "Circle",
    "OptionTypeError",
    "PLANNERS",
    "PlanResult",
    "PlannerBugError",
    "Polygon",
    "Rect",
    "RotatedRect",
    "Scenario",
    "ShortestPath",
    "Tree",
    "UnknownOptionError",
    "UnknownPlannerError",
    "World",
    "load_scenario",
    "plan",
    "plan_scenario",
    "shortest_path",
    "shortest_to_goal_region",
]
