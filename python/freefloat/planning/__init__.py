"""2D path planning: worlds and scenarios, the planners of the Rust core, generated world
families, figures, and the planner benchmark with its peers (OMPL) and Planner Arena output.

Mirrors ``crates/freefloat/src/planning`` and ``src/worlds``. Public names are re-exported here;
the modules are ``planner`` (World, plan, shortest paths), ``scenario`` (2D scenario files),
``worlds`` (seeded world families), ``plots``, ``bench``, ``ompl_peer`` and ``planner_arena``.
"""

from __future__ import annotations

from freefloat.planning.planner import (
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
from freefloat.planning.scenario import Circle, Polygon, Rect, RotatedRect, Scenario, load_scenario, obstacle_dict, scenario_from_dict
from freefloat.planning.worlds import FAMILIES, FamilyParam, GeneratedWorld, family_params, generate_world

__all__ = [
    "PLANNERS",
    "PlanResult",
    "ShortestPath",
    "Tree",
    "World",
    "obstacle_dict",
    "plan",
    "planner_defaults",
    "plan_scenario",
    "shortest_path",
    "shortest_to_goal_region",
    "Circle",
    "Polygon",
    "Rect",
    "RotatedRect",
    "Scenario",
    "load_scenario",
    "scenario_from_dict",
    "FAMILIES",
    "FamilyParam",
    "GeneratedWorld",
    "family_params",
    "generate_world",
]
