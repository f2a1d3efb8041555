"""Planning in 2D worlds: worlds from code or scenario files, the planners, the exact shortest
path, and the result object. Units: metres, seconds, radians; world frame.

>>> import freefloat as ff
>>> world = ff.World(bounds=((0, 0), (100, 100)), obstacles=[ff.Circle(center=(50, 50), radius=10)])
>>> result = ff.plan(world, (5, 5), (95, 95), planner="improved_rrt_star", seed=1, time_limit_s=0.1)
>>> result.status, result.length  # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from freefloat import _args, _core, _repr

if TYPE_CHECKING:  # types only: scenario.py builds Worlds, so planner.py must not import it
    from freefloat.planning.scenario import Obstacle, Scenario

#: The planner names, as accepted by :func:`plan` and ``freefloat plan --planner``.
PLANNERS: tuple[str, ...] = tuple(_core.planner_names())


def planner_defaults(planner: str) -> dict[str, Any]:
    """The default options of ``planner`` as ``{key: value}`` (SI units: ``step`` in m,
    ``sigma_rad`` in rad), read from the core; the keys are the ones :func:`plan` and a
    scenario's ``planner.options.<planner>`` table take. An unknown name raises
    ``InvalidParameterError`` listing the planners."""
    import json

    return dict(json.loads(_core.planner_option_defaults(_planner_name(planner))))


def _point(name: str, value: Sequence[float]) -> tuple[float, float]:
    """``value`` as a finite ``(x, y)`` pair of floats; the error names the argument."""
    # Fast path for the common (x, y) tuple or list of Python numbers: numpy's conversion cost
    # more than a fast plan's whole Python overhead budget (issue 16).
    if type(value) in (tuple, list) and len(value) == 2 and all(type(v) in (float, int) for v in value):
        try:
            x, y = float(value[0]), float(value[1])
        except OverflowError:  # an int beyond f64: the general path below says so
            pass
        else:
            if math.isfinite(x) and math.isfinite(y):
                return x, y
    from freefloat.errors import DimensionMismatchError, InvalidParameterError, NonFiniteError

    try:
        arr = _args.real_array(name, value)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"invalid value for `{name}`: {value!r}; allowed: a point (x, y) in m") from None
    if arr.shape != (2,):
        raise DimensionMismatchError(f"`{name}` has shape {arr.shape}, expected (2,): a point (x, y) in m")
    bad = np.flatnonzero(~np.isfinite(arr))
    if len(bad):
        raise NonFiniteError(f"`{name}` must be finite, got {arr[bad[0]]} at index {bad[0]}")
    return float(arr[0]), float(arr[1])


def _count(name: str, value: Any, minimum: int, maximum: int = 2**64 - 1) -> int:
    return _args.integer(name, value, minimum, maximum)


def _planner_name(value: Any) -> str:
    if not isinstance(value, str):
        from freefloat.errors import OptionTypeError

        raise OptionTypeError(f"invalid type for `planner`: {value!r}; allowed: one of {', '.join(PLANNERS)}")
    return value


def _bounds(value: Any) -> tuple[tuple[float, float], tuple[float, float]]:
    """``value`` as ``((min x, min y), (max x, max y))`` floats; errors name ``bounds``."""
    from freefloat.errors import DimensionMismatchError, InvalidParameterError

    allowed = "((min x, min y), (max x, max y)) in m"
    try:
        rows = [list(row) for row in value]
    except TypeError:
        raise InvalidParameterError(f"invalid value for `bounds`: {value!r}; allowed: {allowed}") from None
    if len(rows) != 2 or any(len(row) != 2 for row in rows):
        shape = [len(row) for row in rows]
        raise DimensionMismatchError(f"`bounds` has rows of lengths {shape}, expected 2 rows of 2: {allowed}")
    try:
        (x0, y0), (x1, y1) = [[_args.real(f"bounds[{i}][{j}]", x, finite=False) for j, x in enumerate(row)] for i, row in enumerate(rows)]
    except (TypeError, ValueError):
        raise InvalidParameterError(f"invalid value for `bounds`: {value!r}; allowed: numbers {allowed}") from None
    return (x0, y0), (x1, y1)


class World:
    """Closed bounds and closed obstacles (m). Touching an obstacle is a collision."""

    def __init__(self, bounds: tuple[Sequence[float], Sequence[float]], obstacles: Sequence[Obstacle] = ()) -> None:
        self.bounds = _bounds(bounds)
        self.obstacles = list(obstacles)
        self._native = _core.World(self.bounds[0], self.bounds[1], [o.model_dump() for o in self.obstacles])

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> World:
        """The world of a loaded scenario."""
        return scenario.world()

    def is_point_valid(self, point: Sequence[float]) -> bool:
        """True when the point is in the bounds and touches no obstacle."""
        return self._native.is_point_valid(*_point("point", point))

    def is_segment_valid(self, a: Sequence[float], b: Sequence[float]) -> bool:
        """True when the whole closed segment is in the bounds and touches no obstacle (exact)."""
        return self._native.is_segment_valid(_point("a", a), _point("b", b))

    def is_path_valid(self, path: np.ndarray) -> bool:
        """True when every segment of an (n, 2) path is valid (a single point: the point).
        A path needs at least one point: an empty one raises ``InvalidParameterError``."""
        from freefloat.errors import DimensionMismatchError, InvalidParameterError

        path = np.asarray(path, dtype=float)
        if len(path) == 0:
            raise InvalidParameterError("invalid value for `path`: an empty path; allowed: an (n, 2) array of points with n ≥ 1")
        if path.ndim != 2 or path.shape[1] != 2:
            raise DimensionMismatchError(f"`path` has shape {path.shape}, expected (n, 2)")
        if len(path) == 1:
            return self.is_point_valid(path[0])
        return all(self.is_segment_valid(path[i], path[i + 1]) for i in range(len(path) - 1))

    def clearance(self, point: Sequence[float]) -> float:
        """Signed distance to the nearest obstacle (m); negative inside, inf without obstacles."""
        return self._native.clearance(*_point("point", point))

    def __repr__(self) -> str:
        return f"World(bounds={self.bounds}, obstacles={len(self.obstacles)})"


@dataclasses.dataclass(frozen=True)
class Tree:
    """The planner's graph: ``points`` (n, 2) m, ``parents`` (n,) index or -1 for roots,
    ``tree_ids`` (0 = from the start, 1 = from the goal), ``costs`` (n,) m from the root."""

    points: np.ndarray
    parents: np.ndarray
    tree_ids: np.ndarray
    costs: np.ndarray

    def __repr__(self) -> str:
        return f"Tree({len(self.points)} states, {int(np.sum(self.parents >= 0))} edges)"

    def edges(self) -> np.ndarray:
        """Edges as an (m, 2, 2) array of segments, for plotting."""
        child = np.flatnonzero(self.parents >= 0)
        return np.stack([self.points[self.parents[child]], self.points[child]], axis=1)


@dataclasses.dataclass(frozen=True)
class PlanResult:
    """The result of :func:`plan`.

    ``status`` is one of ``exact``, ``approximate``, ``timeout``, ``invalid_start``,
    ``invalid_goal``; ``path`` is an (n, 2) array (m), empty unless exact or approximate;
    ``stats`` holds the run statistics (OMPL names, see docs/plan-json.md);
    ``best_cost_trace`` is an (m, 3) array of (time s, iteration, length m);
    ``tree`` (the planner's graph) is converted into arrays on first access only, so a call
    that does not look at it does not pay for it.
    """

    planner: str
    status: str
    message: str | None
    seed: int
    path: np.ndarray
    simplified_path: np.ndarray
    stats: dict[str, Any]
    best_cost_trace: np.ndarray
    options: dict[str, Any]
    #: A :class:`Tree`, or the native handle it is fetched from on first access.
    tree_source: Any = dataclasses.field(repr=False, compare=False, default=None)

    @functools.cached_property
    def tree(self) -> Tree:
        """The planner's final graph (fetched from the core on first access)."""
        src = self.tree_source
        if isinstance(src, Tree):
            return src
        if src is None:
            empty = np.zeros(0)
            return Tree(points=np.zeros((0, 2)), parents=empty.astype(np.int64), tree_ids=empty.astype(np.uint8), costs=empty)
        t = src.arrays()
        return Tree(points=t["points"], parents=t["parents"], tree_ids=t["tree_ids"], costs=t["costs"])

    @property
    def solved(self) -> bool:
        """True for an exact solution."""
        return self.status == "exact"

    def __repr__(self) -> str:
        length = f", length {self.length:.3f} m" if self.length is not None else ""
        return (f"PlanResult({self.planner!r}, seed={self.seed}, status={self.status!r}{length}, {len(self.path)} path states, "
                f"{self.tree!r}, {self.stats.get('iterations')} iterations)")

    @property
    def length(self) -> float | None:
        """Path length (m), None without a path."""
        return self.stats["solution_length"]

    def to_dict(self, include_tree: bool = False) -> dict[str, Any]:
        """A JSON-ready dict (the format of ``freefloat plan --json``, docs/plan-json.md)."""
        out: dict[str, Any] = {
            "status": self.status,
            "message": self.message,
            "planner": self.planner,
            "seed": self.seed,
            "options": dict(self.options),
            "path": self.path.tolist(),
            "length": self.length,
            "simplified_path": self.simplified_path.tolist(),
            "stats": dict(self.stats),
            "best_cost_trace": self.best_cost_trace.tolist(),
        }
        if include_tree:
            out["tree"] = {
                "points": self.tree.points.tolist(),
                "parents": self.tree.parents.tolist(),
                "tree_ids": self.tree.tree_ids.tolist(),
            }
        return out


def _native(world: Any) -> Any:
    """The core world of ``world``; anything but a :class:`World` is an error naming the
    argument (not an AttributeError from deep inside)."""
    if isinstance(world, World):
        return world._native
    raise _args._type_error("world", world, "a freefloat.World (a scenario's is `scenario.world()`)")


def plan(
    world: World,
    start: Sequence[float],
    goal: Sequence[float],
    planner: str = "improved_rrt_star",
    seed: int = 0,
    time_limit_s: float | None = 1.0,
    *,
    max_iterations: int | None = 1_000_000,
    first_solution: bool = False,
    cost_threshold: float | None = None,
    goal_tolerance: float = 0.5,
    **options: bool | int | float | str,
) -> PlanResult:
    """Plans a path from ``start`` to within ``goal_tolerance`` of ``goal`` (m).

    The run stops at the first of ``time_limit_s``, ``max_iterations``, the first solution (when
    ``first_solution``) and a path no longer than ``cost_threshold`` (m). Only iteration-limited
    runs are bit-reproducible. ``options`` are the planner's options (e.g. ``step=1.5``,
    ``fast_growing=False``); unknown keys raise :class:`freefloat.UnknownOptionError`.
    Outcomes are statuses; bad input raises a :class:`freefloat.InvalidInputError`.
    """
    seed = _count("seed", seed, 0)
    if max_iterations is not None:
        max_iterations = _count("max_iterations", max_iterations, 1)
    raw = _core.plan(
        _native(world),
        _point("start", start),
        _point("goal", goal),
        _args.real("goal_tolerance", goal_tolerance, finite=False),
        _planner_name(planner),
        seed,
        {k: _args.option(k, v) for k, v in options.items()},
        None if time_limit_s is None else _args.real("time_limit_s", time_limit_s, finite=False),
        max_iterations,
        _args.boolean("first_solution", first_solution),
        None if cost_threshold is None else _args.real("cost_threshold", cost_threshold, finite=False),
    )
    return PlanResult(
        planner=raw["planner"],
        status=raw["status"],
        message=raw["message"],
        seed=seed,
        path=raw["path"],
        simplified_path=raw["simplified_path"],
        stats=raw["stats"],
        best_cost_trace=raw["best_cost_trace"],
        options=dict(options),
        tree_source=raw["tree"],
    )


def plan_scenario(scenario: Scenario, planner: str | None = None, seed: int | None = None, **overrides: Any) -> PlanResult:
    """Plans a scenario with its planner defaults; keyword arguments override them."""
    d = scenario.planner
    name = planner or d.name
    kwargs: dict[str, Any] = {
        "time_limit_s": d.time_limit_s,
        "max_iterations": d.max_iterations,
        "first_solution": d.first_solution,
        "cost_threshold": d.cost_threshold,
    }
    kwargs.update(d.options.get(name, {}))
    kwargs.update(overrides)
    return plan(
        scenario.world(),
        scenario.problem.start,
        scenario.problem.goal,
        planner=name,
        seed=d.seed if seed is None else seed,
        goal_tolerance=scenario.problem.goal_tolerance,
        **kwargs,
    )


@dataclasses.dataclass(frozen=True)
class ShortestPath:
    """The exact shortest path: ``path`` (n, 2) m and ``length`` m (an infimum: the path
    grazes obstacle vertices)."""

    __repr__ = _repr.compact

    path: np.ndarray
    length: float


def shortest_path(world: World, start: Sequence[float], goal: Sequence[float], circle_segments: int = 128) -> ShortestPath | None:
    """The shortest collision-free path length for a point robot (visibility graph); circles
    are replaced by circumscribed ``circle_segments``-gons, which lie between each disc and the
    disc of radius r/cos(π/n) (3.0e-4 bigger for n = 128), so the length is bracketed by the
    true one and the one around those discs. None when the goal is unreachable."""
    segments = _count("circle_segments", circle_segments, 8, 1_000_000)
    out = _core.shortest_path(_native(world), _point("start", start), _point("goal", goal), segments)
    if out is None:
        return None
    return ShortestPath(path=out[0], length=out[1])


def shortest_to_goal_region(world: World, start: Sequence[float], goal: Sequence[float], goal_tolerance: float, circle_segments: int = 128) -> float | None:
    """Length (m) of the shortest path from ``start`` into the goal disc of radius
    ``goal_tolerance``: the shortest path to its centre minus the tolerance when the disc is
    free (cut the last straight segment; conversely a path into the disc extends to the centre
    by at most the tolerance). When the disc touches an obstacle this falls back to the length
    to the centre (an upper bound). None when the goal is unreachable."""
    sp = shortest_path(world, start, goal, circle_segments)
    if sp is None:
        return None
    return sp.length - goal_tolerance if world.clearance(goal) >= goal_tolerance else sp.length
