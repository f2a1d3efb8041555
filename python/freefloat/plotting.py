"""Figures of the planner runs (matplotlib, imported lazily, Agg backend): the world with a path
and tree (paper Fig. 4), box plots of the benchmark (Fig. 5), and best cost over time."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from freefloat.planning import PlanResult, World


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def draw_world(ax: "Axes", world: "World") -> None:
    """Bounds and obstacles (grey)."""
    from matplotlib.patches import Circle as CirclePatch
    from matplotlib.patches import Polygon as PolygonPatch

    (x0, y0), (x1, y1) = world.bounds
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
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
    ax.plot(*start, "o", color="tab:orange", zorder=4)
    ax.plot(*goal, "*", color="tab:purple", markersize=10, zorder=4)
    ax.set_title(f"{result.planner}: {result.status}, {result.stats['graph_states']} states")
    ax.legend(loc="lower right", fontsize=7)


def plot_plan(path: str | Path, world: "World", result: "PlanResult", start: Sequence[float], goal: Sequence[float], shortest: np.ndarray | None = None) -> Path:
    """Saves one plan figure (PNG) and returns its path."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 6))
    draw_plan(ax, world, result, start, goal, shortest)
    fig.tight_layout()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def plot_trees(path: str | Path, world: "World", results: dict[str, "PlanResult"], start: Sequence[float], goal: Sequence[float], shortest: np.ndarray | None) -> Path:
    """One panel per planner (like the paper's Fig. 4)."""
    plt = _plt()
    n = len(results)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 5 * rows), squeeze=False)
    for ax, (name, res) in zip(axes.flat, results.items()):
        draw_plan(ax, world, res, start, goal, shortest)
        ax.set_title(f"{name}: {res.status}, {res.stats['graph_states']} states", fontsize=9)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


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
    fig, axes = plt.subplots(1, len(metrics), figsize=(4.2 * len(metrics), 4.5))
    for ax, (key, label, log) in zip(axes, metrics):
        data = [[float(r[key]) for r in rows if r["planner"] == p and r["status"] == "exact" and r.get(key) is not None] for p in planners]
        ax.boxplot(data, tick_labels=list(planners))
        ax.set_ylabel(label)
        ax.tick_params(axis="x", rotation=30, labelsize=8)
        # A log axis needs a positive value; with no exact run (a walled-off goal) the panel
        # stays linear and says so instead of failing.
        if log and any(v > 0 for d in data for v in d):
            ax.set_yscale("log")
        if not any(data):
            ax.text(0.5, 0.5, "no exact run", transform=ax.transAxes, ha="center", va="center")
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_best_cost(path: str | Path, traces: dict[str, list[np.ndarray]], shortest_length: float | None, horizon_s: float) -> Path:
    """Median (and interquartile band) of the best path length over time, per anytime planner."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    grid = np.geomspace(1e-4, horizon_s, 200)
    for name, runs in traces.items():
        values = np.full((len(runs), len(grid)), np.nan)
        for i, tr in enumerate(runs):
            if len(tr) == 0:
                continue
            idx = np.searchsorted(tr[:, 0], grid, side="right") - 1
            ok = idx >= 0
            values[i, ok] = tr[idx[ok], 2]
        with np.errstate(all="ignore"):
            solved = np.mean(~np.isnan(values), axis=0)
            med = np.array([np.nanmedian(c) if np.any(~np.isnan(c)) else np.nan for c in values.T])
            q1 = np.array([np.nanpercentile(c, 25) if np.any(~np.isnan(c)) else np.nan for c in values.T])
            q3 = np.array([np.nanpercentile(c, 75) if np.any(~np.isnan(c)) else np.nan for c in values.T])
        med[solved < 0.5] = np.nan
        line = ax.plot(grid, med, label=name)[0]
        ax.fill_between(grid, q1, q3, color=line.get_color(), alpha=0.2)
    if shortest_length is not None:
        ax.axhline(shortest_length, color="k", linestyle="--", linewidth=0.8, label="exact shortest")
        ax.axhline(1.02 * shortest_length, color="k", linestyle=":", linewidth=0.8, label="+2 %")
    ax.set_xscale("log")
    # Explicit limits: with no solved run (a walled-off goal) every line is NaN and the
    # automatic limits (0, 1) cannot be log-scaled.
    ax.set_xlim(grid[0], grid[-1])
    if not any(len(tr) for runs in traces.values() for tr in runs):
        ax.text(0.5, 0.5, "no exact run", transform=ax.transAxes, ha="center", va="center")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("best path length (m): median, IQR of solved runs")
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
