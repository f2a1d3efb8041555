"""Figures of the planner runs (matplotlib, imported lazily, Agg backend): the world with a path
and tree (paper Fig. 4), box plots of the benchmark (Fig. 5), and best cost over time."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from freefloat import figure_style as fs
from freefloat.figure_style import save, styled, title

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from freefloat.planning.planner import PlanResult, World


_plt = fs.pyplot

#: Planner names in words (figure titles and legends); the planner's own name otherwise.
PLANNER_LABELS = {
    "rrt": "RRT",
    "lazy_rrt": "Lazy RRT",
    "rrt_connect": "RRT-Connect",
    "rrt_star": "RRT*",
    "improved_rrt_star": "improved RRT*",
    "improved_rrt_star-no_goal_sampling": "improved RRT*, no goal sampling",
    "improved_rrt_star-no_fast_growing": "improved RRT*, no fast growing",
    "improved_rrt_star-no_steer_library": "improved RRT*, no steer library",
    "improved_rrt_star-paper": "improved RRT*, the paper's",
}


def planner_label(name: str) -> str:
    return PLANNER_LABELS.get(name, name.replace("_", " "))


def draw_world(ax: "Axes", world: "World") -> None:
    """Bounds and obstacles (grey)."""
    from matplotlib.patches import Circle as CirclePatch
    from matplotlib.patches import Polygon as PolygonPatch

    (x0, y0), (x1, y1) = world.bounds
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    style = {"facecolor": "0.6", "edgecolor": "0.3", "linewidth": 0.6, "zorder": 2}
    for o in world.obstacles:
        if o.kind == "circle":
            ax.add_patch(CirclePatch(o.center, o.radius, **style))
        elif o.kind == "rect":
            (a, b), (c, d) = o.min, o.max
            ax.add_patch(PolygonPatch([(a, b), (c, b), (c, d), (a, d)], closed=True, **style))
        elif o.kind == "rotated_rect":
            cx, cy = o.center
            hx, hy = o.half_extents
            c, s = np.cos(o.angle_rad), np.sin(o.angle_rad)
            corners = [(cx + c * u * hx - s * v * hy, cy + s * u * hx + c * v * hy) for u, v in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
            ax.add_patch(PolygonPatch(corners, closed=True, **style))
        else:
            ax.add_patch(PolygonPatch(o.vertices, closed=True, **style))


def draw_plan(ax: "Axes", world: "World", result: "PlanResult", start: Sequence[float], goal: Sequence[float], shortest: np.ndarray | None = None) -> None:
    """World, tree (thin), path (thick), optional exact shortest path (dashed)."""
    from matplotlib.collections import LineCollection

    draw_world(ax, world)
    edges = result.tree.edges()
    if len(edges):
        colors = np.where(result.tree.tree_ids[result.tree.parents >= 0] == 0, "tab:blue", "tab:green")
        ax.add_collection(LineCollection(edges, colors=colors, linewidths=0.3, alpha=0.6, zorder=1))
    if len(result.path):
        ax.plot(result.path[:, 0], result.path[:, 1], color="tab:red", linewidth=1.8, zorder=3, label=f"path {result.length:.2f} m")
    if shortest is not None:
        ax.plot(shortest[:, 0], shortest[:, 1], "k--", linewidth=0.9, zorder=3, label="exact shortest")
    ax.plot(*start, "o", color=fs.START, zorder=4, label="start")
    ax.plot(*goal, "*", color=fs.GOAL, markersize=10, zorder=4, label="goal")
    ax.set_title(f"{planner_label(result.planner)}: {result.status}, {result.stats['graph_states']} states")
    ax.legend(loc="lower right")


@styled
def plot_plan(path: str | Path, world: "World", result: "PlanResult", start: Sequence[float], goal: Sequence[float], shortest: np.ndarray | None = None) -> Path:
    """Saves one plan figure (in the formats of :func:`freefloat.figure_options`) and its
    caption; returns the first file."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(fs.COLUMN_WIDTH * 1.5, fs.COLUMN_WIDTH * 1.5))
    draw_plan(ax, world, result, start, goal, shortest)
    if not fs.current().titles:
        ax.set_title("")
    s = result.stats
    length = f", path {result.length:.3f} m" if result.length is not None else ""
    return save(fig, path, f"{planner_label(result.planner)} (seed {result.seed}): {result.status}{length}; the tree "
                           f"({s['graph_states']} states after {s['iterations']} iterations; blue from the start, green from the goal) "
                           "and the path (red) in the world (grey obstacles), with the exact shortest path (dashed).")


@styled
def plot_trees(path: str | Path, world: "World", results: dict[str, "PlanResult"], start: Sequence[float], goal: Sequence[float],
               shortest: np.ndarray | None, when: dict[str, str] | None = None) -> Path:
    """One panel per planner (like the paper's Fig. 4); ``when`` says at which point each tree
    was taken (e.g. "after 1000 iterations"), because it is not the benchmark's run."""
    plt = _plt()
    n = len(results)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    # One world in every panel: shared axes, so the inner panels may leave the labels to the outer.
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols, 3.5 * rows), squeeze=False, sharex=True, sharey=True)
    for ax, (name, res) in zip(axes.flat, results.items()):
        draw_plan(ax, world, res, start, goal, shortest)
        at = f" {when[name]}" if when and name in when else ""
        ax.set_title(f"{planner_label(name)}: {res.stats['graph_states']} states{at}", fontsize=8)
        ax.label_outer()
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    title(fig, "Trees and paths (seed 0)")
    whens = "; ".join(f"{planner_label(k)} {v}" for k, v in (when or {}).items())
    return save(fig, path, "Fig. 4 (as in the paper). The tree (blue from the start, green from the goal) and path (red) of each "
                           f"planner on seed 0, with the exact shortest path (dashed); x, y in m. The trees are not the benchmark's "
                           f"timed runs: {whens or 'each at the end of its run'}.")


@styled
def plot_boxes(path: str | Path, rows: list[dict[str, Any]], planners: Sequence[str]) -> Path:
    """Box plots per planner over the exact runs (like the paper's Fig. 5): time to the first
    solution, its length, the final length (after the time limit for the anytime planners), and
    the path and graph states."""
    plt = _plt()
    metrics = [
        ("time_first_solution", "time to first solution (s)", True),
        ("first_solution_length", "first solution length (m)", False),
        ("solution_length", "final path length (m)", False),
        ("path_states", "path states", False),
        ("graph_states", "graph states", True),
    ]
    fig, axes = plt.subplots(1, len(metrics), figsize=(2.6 * len(metrics), 3.6))
    for ax, (key, label, log) in zip(axes, metrics):
        data = [[float(r[key]) for r in rows if r["planner"] == p and r["status"] == "exact" and r.get(key) is not None] for p in planners]
        ax.boxplot(data, tick_labels=[planner_label(p) for p in planners])
        ax.set_ylabel(label)
        ax.tick_params(axis="x", rotation=45, labelsize=7)
        for t in ax.get_xticklabels():
            t.set_horizontalalignment("right")
        # A log axis needs a positive value; with no exact run (a walled-off goal) the panel
        # stays linear and says so instead of failing.
        if log and any(v > 0 for d in data for v in d):
            ax.set_yscale("log")
        if not any(data):
            ax.text(0.5, 0.5, "no exact run", transform=ax.transAxes, ha="center", va="center")
    title(fig, "Planner benchmark")
    return save(fig, path, "Fig. 5 (as in the paper). Box plots over the solved runs of each planner (median, interquartile box, "
                           "whiskers 1.5 IQR): time to the first solution, its length, the final length after the time limit, "
                           "and the path and graph states.")


def best_cost_quantiles(runs: list[np.ndarray], grid: np.ndarray) -> np.ndarray:
    """(3, len(grid)): the 25th, 50th and 75th percentile over ALL runs of the best path length
    reached by each time of ``grid``, a run without a solution yet counting as +inf (so a
    quantile is inf, not drawn, until that fraction of the runs has solved). Each run's best
    cost only falls, so every quantile only falls: a median over the runs solved so far would
    rise each time a run with a long first path joined it."""
    values = np.full((len(runs), len(grid)), np.inf)
    for i, tr in enumerate(runs):
        if len(tr) == 0:
            continue
        idx = np.searchsorted(tr[:, 0], grid, side="right") - 1
        ok = idx >= 0
        values[i, ok] = tr[idx[ok], 2]
    # "lower" picks an actual run's value (no interpolation between a finite value and inf).
    return np.percentile(values, [25, 50, 75], axis=0, method="lower")


@styled
def plot_best_cost(path: str | Path, traces: dict[str, list[np.ndarray]], shortest_length: float | None, horizon_s: float) -> Path:
    """Median (and interquartile band) over all runs of the best path length over time, per
    anytime planner (:func:`best_cost_quantiles`)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(fs.FULL_WIDTH, 3.8))
    grid = np.geomspace(1e-4, horizon_s, 200)
    lo, hi = np.inf, -np.inf
    for name, runs in traces.items():
        q1, med, q3 = best_cost_quantiles(runs, grid)
        finite = np.isfinite(med)
        show = lambda a: np.where(np.isfinite(a), a, np.nan)  # noqa: E731
        line = ax.plot(grid, show(med), label=f"{planner_label(name)} (median)")[0]
        ax.fill_between(grid, show(q1), show(q3), color=line.get_color(), alpha=0.2)
        if finite.any():
            lo, hi = min(lo, float(np.min(med[finite]))), max(hi, float(np.max(q3[np.isfinite(q3)], initial=med[finite].max())))
    if shortest_length is not None:
        ax.axhline(shortest_length, color="k", linestyle="--", linewidth=0.8, label="exact shortest into the goal region")
        ax.axhline(1.02 * shortest_length, color="k", linestyle=":", linewidth=0.8, label="+2 %")
        lo = min(lo, shortest_length)
        hi = max(hi, 1.02 * shortest_length)
    if np.isfinite(lo) and np.isfinite(hi) and hi > lo:
        pad = 0.08 * (hi - lo)
        ax.set_ylim(lo - pad, hi + pad)  # the shortest-path line inside the axes, not on its edge
    ax.set_xscale("log")
    # Explicit limits: with no solved run (a walled-off goal) every line is NaN and the
    # automatic limits (0, 1) cannot be log-scaled.
    ax.set_xlim(grid[0], grid[-1])
    if not any(len(tr) for runs in traces.values() for tr in runs):
        ax.text(0.5, 0.5, "no exact run", transform=ax.transAxes, ha="center", va="center")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("best path length (m)")
    ax.legend(loc="upper right")
    title(ax, "Best path length over time")
    n = max((len(r) for r in traces.values()), default=0)
    return save(fig, path, f"Best path length over time of the anytime planners: median and interquartile band over all {n} runs "
                           "(a run without a solution yet counts as infinitely long, so a curve starts once half of the runs "
                           "have solved), with the exact shortest path into the goal region and 2 % above it.")
