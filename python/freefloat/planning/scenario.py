"""Scenario files: a 2D world (bounds + obstacles), a planning problem and planner defaults.

The format is documented in ``docs/scenario-format.md``. Files are validated with pydantic; any
problem is a :class:`freefloat.ScenarioError` naming the file, the key path and the value.
Units are SI: metres and radians, in the world frame.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, Union

import pydantic

from freefloat._toml import Bool, Finite, Float, Int, Str, StrictModel, load_model, validate
from freefloat.errors import ScenarioError

if TYPE_CHECKING:  # types only: the planner module does not import this one at run time
    from freefloat.planning.planner import World

Point = tuple[Finite, Finite]
Positive = Annotated[Finite, pydantic.Field(gt=0)]


class Circle(StrictModel):
    """A disc: ``center`` (m) and ``radius`` (m, > 0)."""

    kind: Literal["circle"] = "circle"
    center: Point
    radius: Positive


class Rect(StrictModel):
    """An axis-aligned rectangle from ``min`` to ``max`` (m)."""

    kind: Literal["rect"] = "rect"
    min: Point
    max: Point

    @pydantic.model_validator(mode="after")
    def _ordered(self) -> Rect:
        if not (self.min[0] < self.max[0] and self.min[1] < self.max[1]):
            raise ValueError(f"min {self.min} must be below max {self.max} on both axes")
        return self


class RotatedRect(StrictModel):
    """A rectangle of ``half_extents`` (m) about ``center`` (m), turned by ``angle_rad``."""

    kind: Literal["rotated_rect"] = "rotated_rect"
    center: Point
    half_extents: tuple[Positive, Positive]
    angle_rad: Finite = 0.0


class Polygon(StrictModel):
    """A strictly convex polygon; ``vertices`` (m) in either orientation."""

    kind: Literal["polygon"] = "polygon"
    vertices: list[Point] = pydantic.Field(min_length=3)


Obstacle = Annotated[Union[Circle, Rect, RotatedRect, Polygon], pydantic.Field(discriminator="kind")]


class BoundsModel(StrictModel):
    """The closed box the robot stays in (m)."""

    min: Point
    max: Point


class ProblemModel(StrictModel):
    """Start and goal points (m) and the goal region's radius (m)."""

    start: Point
    goal: Point
    goal_tolerance: Annotated[Float, pydantic.Field(ge=0)] = 0.5


class PlannerDefaults(StrictModel):
    """Planner defaults of a scenario; CLI flags and Python keywords override them."""

    name: Str = "improved_rrt_star"
    seed: Annotated[Int, pydantic.Field(ge=0)] = 0
    time_limit_s: Positive | None = 1.0
    max_iterations: Annotated[Int, pydantic.Field(gt=0)] | None = 1_000_000
    first_solution: Bool = False
    cost_threshold: Positive | None = None
    #: Per-planner options, e.g. ``[planner.options.rrt_star] step = 1.5``.
    options: dict[str, dict[str, Bool | Int | Float | Str]] = {}


class Scenario(StrictModel):
    """A scenario file."""

    name: Str
    description: Str = ""
    bounds: BoundsModel
    problem: ProblemModel
    planner: PlannerDefaults = PlannerDefaults()
    obstacles: list[Obstacle] = []

    def world(self) -> World:
        """The scenario's world."""
        from freefloat.planning.planner import World

        return World(bounds=(self.bounds.min, self.bounds.max), obstacles=list(self.obstacles))


def obstacle_dict(o: Obstacle) -> dict[str, Any]:
    """The dict the native module takes for one obstacle."""
    return o.model_dump()


def load_scenario(path: str | Path) -> Scenario:
    """Reads and validates a scenario file; errors name the file, key path and value."""
    scenario = load_model(Scenario, path)
    _check_native(scenario, str(path))
    return scenario


def scenario_from_dict(data: dict[str, Any], source: str = "<dict>") -> Scenario:
    """Validates an already parsed scenario (``source`` names it in errors)."""
    scenario = validate(Scenario, data, source)
    _check_native(scenario, source)
    return scenario


def _check_native(scenario: Scenario, file: str) -> None:
    """Builds the native world once so that shape errors (non-convex polygon, ...) and invalid
    start/goal points are reported against the file."""
    from freefloat import _core
    from freefloat.errors import InvalidInputError

    try:
        world = _core.World(scenario.bounds.min, scenario.bounds.max, [obstacle_dict(o) for o in scenario.obstacles])
    except InvalidInputError as err:
        text = str(err)
        key = text.split("`")[1] if "`" in text else "obstacles"
        raise ScenarioError(file, key, _lookup(scenario, key), text) from None
    for name in ("start", "goal"):
        point = getattr(scenario.problem, name)
        reason = world.invalid_reason(*point)
        if reason is not None:
            raise ScenarioError(file, f"problem.{name}", list(point), reason)
    names = _core.planner_names()
    if scenario.planner.name not in names:
        raise ScenarioError(file, "planner.name", scenario.planner.name, f"unknown planner; known planners: {', '.join(names)}")
    for planner, opts in scenario.planner.options.items():
        if planner not in names:
            raise ScenarioError(file, f"planner.options.{planner}", opts, f"unknown planner; known planners: {', '.join(names)}")
        keys = _core.planner_option_keys(planner)
        for key, value in opts.items():
            if key not in keys:
                raise ScenarioError(file, f"planner.options.{planner}.{key}", value, f"unknown option; options of {planner}: {', '.join(keys)}")
            # The value through the core's own option setter (range, type, integer, ...).
            try:
                _core.check_planner_options(planner, {key: value}, scenario.bounds.min, scenario.bounds.max)
            except InvalidInputError as err:
                raise ScenarioError(file, f"planner.options.{planner}.{key}", value, str(err)) from None
        # Then the options together, for this world (e.g. the step's minimum, 1e-9 × the bounds
        # diagonal, and the improved RRT*'s detailed step, factor × step).
        try:
            _core.check_planner_options(planner, dict(opts), scenario.bounds.min, scenario.bounds.max)
        except InvalidInputError as err:
            text = str(err)
            named = text.split("`")[1].split(" ")[0] if "`" in text else ""
            key = f"planner.options.{planner}.{named}" if named in opts else f"planner.options.{planner}"
            raise ScenarioError(file, key, opts.get(named, opts), text) from None
    if scenario.planner.time_limit_s is None and scenario.planner.max_iterations is None:
        raise ScenarioError(file, "planner", "no limits", "set time_limit_s or max_iterations so that runs end")


def _lookup(scenario: Scenario, key: str) -> Any:
    """The value at a native error's key path (``obstacles[3].vertices``), for the message."""
    data: Any = scenario.model_dump()
    for part in key.replace("]", "").replace("[", ".").split("."):
        if not part:
            continue
        try:
            data = data[int(part)] if part.isdigit() else data[part]
        except (KeyError, IndexError, TypeError, ValueError):
            return "<see message>"
    return data
