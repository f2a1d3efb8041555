"""Figures of a capture run (matplotlib, Agg backend, imported lazily) and the GIF of the arm
and the drifting base: tree expansion (paper Fig. 11), flexibility map (Fig. 12), pruned nodes
(Fig. 13), manipulability map and box plots (Fig. 14), planned path (Fig. 15), arm snapshots
(Fig. 23a) and the plan without whole-arm checking (Fig. 23b). Everything is drawn in the
inertial frame, in metres; base-frame obstacles are drawn where the base carries them.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from freefloat.capture.planner import CaptureResult, CaptureScenario, KinematicMaps
    from freefloat.robot.model import Robot

from freefloat import figure_style as fs
from freefloat.figure_style import OBSTACLE, save, styled, title

BASE_OBSTACLE = {"facecolor": "tab:olive", "edgecolor": "0.25", "linewidth": 0.6, "alpha": 0.7, "zorder": 2}
KEEP_OUT = {"facecolor": "none", "edgecolor": "tab:red", "linewidth": 1.0, "linestyle": "--", "zorder": 2}


_plt = fs.pyplot
#: Size of the one-panel map figures (in): one and a half columns, square.
SQUARE = (fs.COLUMN_WIDTH * 1.5, fs.COLUMN_WIDTH * 1.5)


# ---- geometry of obstacles and robot bodies ----


def _pose(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Base CoM position and rotation (2×2) of a planar configuration."""
    c, s = np.cos(q[2]), np.sin(q[2])
    return np.array([q[0], q[1]]), np.array([[c, -s], [s, c]])


def obstacle_outline(o: Any, base_q: np.ndarray | None = None) -> tuple[str, Any]:
    """``("circle", (center, r))`` or ``("polygon", vertices (k, 2))`` in the inertial frame;
    ``base_q`` places a base-frame obstacle with the base pose of that configuration."""
    if o.kind == "circle":
        center, radius = np.asarray(o.center, dtype=float), float(o.radius)
        verts = None
    elif o.kind == "rect":
        (a, b), (c, d) = o.min, o.max
        verts = np.array([(a, b), (c, b), (c, d), (a, d)], dtype=float)
    elif o.kind == "rotated_rect":
        cx, cy = o.center
        hx, hy = o.half_extents
        c, s = np.cos(o.angle_rad), np.sin(o.angle_rad)
        verts = np.array([(cx + c * u * hx - s * v * hy, cy + s * u * hx + c * v * hy) for u, v in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    else:
        verts = np.asarray(o.vertices, dtype=float)
    if base_q is not None:
        p, r = _pose(base_q)
        if verts is None:
            center = p + r @ center
        else:
            verts = verts @ r.T + p
    return ("circle", (center, radius)) if verts is None else ("polygon", verts)


def draw_obstacles(ax: Axes, scenario: CaptureScenario, base_q: np.ndarray, *, label: bool = True, keep_out: bool = True,
                   base: bool = True) -> None:
    """Inertial obstacles (grey, numbered), base-frame obstacles at ``base_q`` (olive) and keep-out zones (red dashed)."""
    from matplotlib.patches import Circle, Polygon

    def add(o: Any, style: dict[str, Any], q: np.ndarray | None, text: str | None) -> None:
        kind, geo = obstacle_outline(o, q)
        if kind == "circle":
            patch = Circle(geo[0], geo[1], **style)
            centre = geo[0]
        else:
            patch = Polygon(geo, closed=True, **style)
            centre = geo.mean(axis=0)
        ax.add_patch(patch)
        if text and label:
            ax.text(centre[0], centre[1], text, ha="center", va="center", fontsize=8, color="white", zorder=6, fontweight="bold")

    f = scenario.file
    for i, o in enumerate(f.obstacles):
        add(o, OBSTACLE, None, str(i + 1))
    for o in f.base_obstacles if base else []:
        add(o, BASE_OBSTACLE, base_q, None)
    if keep_out:
        for o in f.keep_out:
            add(o, KEEP_OUT, None, None)


def body_outlines(robot: Robot, qs: np.ndarray) -> list[list[tuple[str, Any]]]:
    """For each configuration, the collision shapes of every body in the inertial frame:
    ``("capsule", (p0, p1, radius))`` or ``("box", corners (4, 2))``."""
    kin = robot.forward_kinematics_batch(np.atleast_2d(qs))
    pos, rot = kin["body_positions"], kin["body_rotations"]
    shapes = [b.get("shape") for b in robot.bodies()]
    out: list[list[tuple[str, Any]]] = []
    for k in range(pos.shape[0]):
        items: list[tuple[str, Any]] = []
        for b, shape in enumerate(shapes):
            if shape is None:
                continue
            p, r = pos[k, b, :2], rot[k, b, :2, :2]
            centre = p + r @ np.asarray(shape.get("xyz_m", (0.0, 0.0, 0.0)), dtype=float)[:2]
            if shape["kind"] == "capsule":
                half = 0.5 * float(shape["length_m"]) * r[:, 0]
                items.append(("capsule", (centre - half, centre + half, float(shape["radius_m"]))))
            else:
                hx, hy = 0.5 * float(shape["size_m"][0]), 0.5 * float(shape["size_m"][1])
                corners = np.array([(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]) @ r.T + centre
                items.append(("box", corners))
        out.append(items)
    return out


def draw_robot(ax: Axes, outlines: list[tuple[str, Any]], *, color: str = "tab:blue", alpha: float = 1.0,
               highlight: set[int] | None = None, zorder: int = 4, fill: bool = True) -> list[Any]:
    """One configuration: base box outline and links as thick lines (capsule radius to scale is
    too thin to see; the line is drawn at 3 px). Bodies whose index is in ``highlight`` are red."""
    from matplotlib.patches import Polygon

    artists = []
    for i, (kind, geo) in enumerate(outlines):
        c = "tab:red" if highlight and i in highlight else color
        if kind == "box":
            artists.append(ax.add_patch(Polygon(geo, closed=True, facecolor="none" if fill is False else c, alpha=(0.3 if fill else 1.0) * alpha,
                                                edgecolor=c, linewidth=1.0, zorder=zorder)))
        else:
            p0, p1, _ = geo
            (line,) = ax.plot([p0[0], p1[0]], [p0[1], p1[1]], color=c, alpha=alpha, linewidth=3, solid_capstyle="round", zorder=zorder)
            artists.append(line)
    return artists


def _frame(ax: Axes, result: CaptureResult, extra: Sequence[np.ndarray] = (), *, paths_only: bool = False) -> None:
    """Equal axes covering the sampling bounds, the robot at start and the extra points
    (``paths_only``: only the extra points and the grasp point, for a close-up of the paths)."""
    sc = result.scenario
    pts = [sc.grasp_point[None, :]] if paths_only else [sc.grasp_point[None, :], sc.q0[None, :2]]
    f = sc.file
    if paths_only:
        pass
    elif f.bounds is not None:
        pts.append(np.array([f.bounds.min_m, f.bounds.max_m]))
    for o in [] if paths_only else f.obstacles:
        kind, geo = obstacle_outline(o)
        pts.append(geo[0][None, :] + np.array([[-geo[1], -geo[1]], [geo[1], geo[1]]]) if kind == "circle" else geo)
    for outline in [] if paths_only else body_outlines(sc.robot, sc.q0):
        for kind, geo in outline:
            pts.append(np.array([geo[0], geo[1]]) if kind == "capsule" else geo)
    pts.extend(np.asarray(e, dtype=float).reshape(-1, 2) for e in extra if len(e))
    allp = np.vstack(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    pad = (0.25 if paths_only else 0.08) * float(max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, inertial)")
    ax.set_ylabel("y (m, inertial)")


def legend_below(ax: Axes) -> None:
    """The legend under the axes, outside the map (on the map it covers nodes and paths)."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        # A figure legend "outside": constrained layout reserves a band for it under the axes
        # (an axes legend out there made it shrink the equal-aspect map instead).
        ax.figure.legend(handles, labels, loc="outside lower center", ncol=min(3, len(labels)), frameon=False)


def _start_goal(ax: Axes, result: CaptureResult) -> None:
    sc = result.scenario
    ee0 = sc.robot.ee_position_batch(sc.q0[None, :])[0, :2]
    ax.plot(*ee0, "o", color="tab:orange", zorder=7, label="EE start")
    ax.plot(*sc.grasp_point, "*", color="tab:purple", markersize=12, zorder=7, label="grasp point")


# ---- Fig. 11: tree expansion ----


def snapshot_edges(tree: Any, up_to_iteration: int) -> np.ndarray:
    """(m, 2, 2) segments of the tree as it stood at ``up_to_iteration``, every one reaching the
    root. The core reports each node's final parent only, and rewiring may later have given a
    node a parent added after the snapshot; such a node is joined to its nearest ancestor (in the
    final tree) that already existed, so no branch floats unconnected (docs/decisions.md)."""
    present = tree.iteration <= up_to_iteration
    parents = tree.parents
    segments = []
    for child in np.flatnonzero(present & (parents >= 0)):
        p = int(parents[child])
        while p >= 0 and not present[p]:
            p = int(parents[p])
        if p >= 0:
            segments.append((tree.nodes[p], tree.nodes[child]))
    return np.asarray(segments, dtype=float).reshape(-1, 2, 2)


@styled
def plot_tree_expansion(result: CaptureResult, path: Path) -> Path:
    """Four panels of the end-effector tree at increasing stages of its growth (Fig. 11 a–d):
    nodes in the order they were added (``tree.iteration``), 10 %, 25 %, 50 %, 100 %."""
    from matplotlib.collections import LineCollection

    plt = _plt()
    tree = result.tree
    last = int(tree.iteration.max()) if len(tree.iteration) else 0
    marks = [max(1, int(round(last * f))) for f in (0.1, 0.25, 0.5, 1.0)]
    fig, axes = plt.subplots(2, 2, figsize=(fs.FULL_WIDTH, fs.FULL_WIDTH), sharex=True, sharey=True)
    for ax, it, tag in zip(axes.flat, marks, "abcd"):
        draw_obstacles(ax, result.scenario, result.scenario.q0)
        ax.add_collection(LineCollection(snapshot_edges(tree, it), colors=fs.TREE, linewidths=0.4, alpha=0.7, zorder=3))
        if tag == "d" and len(result.ee_path):
            ax.plot(result.ee_path[:, 0], result.ee_path[:, 1], color=fs.PATH, linewidth=2, zorder=5, label="EE path")
        _start_goal(ax, result)
        _frame(ax, result, [tree.nodes])
        ax.set_title(f"({tag}) first {int((tree.iteration <= it).sum())} of {len(tree.nodes)} nodes")
        ax.label_outer()
    # Panels as high as the equal-aspect frame needs (no blank band between the rows).
    (x0, x1), (y0, y1) = axes[0, 0].get_xlim(), axes[0, 0].get_ylim()
    fig.set_size_inches(fs.FULL_WIDTH, fs.FULL_WIDTH * (y1 - y0) / (x1 - x0) + 1.0)
    handles, labels = axes[1, 1].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), frameon=False)
    title(fig, "Tree expansion (end effector)")
    return save(fig, path, f"Fig. 11. {result.scenario_name}: growth of the improved RRT* tree of the end effector "
                           f"(inertial frame, m) after the first {', '.join(str(int((tree.iteration <= m).sum())) for m in marks)} "
                           "nodes (in the order they were added); each node is joined to its nearest ancestor that existed "
                           "then; (d) with the planned end-effector path.")


# ---- Figs. 12 and 14: kinematic maps ----


def default_maps(scenario: CaptureScenario, n: int = 60) -> KinematicMaps:
    """Kinematic maps on an n × n grid over the sampling bounds (or the arm's reach)."""
    f = scenario.file
    if f.bounds is not None:
        lo, hi = np.array(f.bounds.min_m), np.array(f.bounds.max_m)
    else:
        mount = body_outlines(scenario.robot, scenario.q0)[0]
        centre = scenario.q0[:2]
        reach = 0.5 + sum(float(np.linalg.norm(g[1] - g[0])) for k, g in mount if k == "capsule") + 0.6
        lo, hi = centre - reach, centre + reach
    return scenario.kinematic_maps(np.linspace(lo[0], hi[0], n), np.linspace(lo[1], hi[1], n))


def _extent(maps: KinematicMaps) -> list[float]:
    dx = (maps.xs[-1] - maps.xs[0]) / max(1, len(maps.xs) - 1) / 2
    dy = (maps.ys[-1] - maps.ys[0]) / max(1, len(maps.ys) - 1) / 2
    return [maps.xs[0] - dx, maps.xs[-1] + dx, maps.ys[0] - dy, maps.ys[-1] + dy]


@styled
def plot_flexibility(result: CaptureResult, maps: KinematicMaps, path: Path) -> Path:
    """Fraction of feasible end-effector orientations at each point (Fig. 12), base at start."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(fs.COLUMN_WIDTH * 1.5, fs.COLUMN_WIDTH * 1.3))
    im = ax.imshow(maps.flexibility, origin="lower", extent=_extent(maps), cmap="inferno", vmin=0, vmax=1, zorder=1, interpolation="nearest")
    fig.colorbar(im, ax=ax, label="flexibility (fraction of feasible orientations, –)")
    draw_obstacles(ax, result.scenario, result.scenario.q0)
    draw_robot(ax, body_outlines(result.scenario.robot, result.scenario.q0)[0], color="tab:cyan")
    _start_goal(ax, result)
    ax.set_xlim(*_extent(maps)[:2])
    ax.set_ylim(*_extent(maps)[2:])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, inertial)")
    ax.set_ylabel("y (m, inertial)")
    title(ax, "Flexibility")
    legend_below(ax)
    return save(fig, path, f"Fig. 12. {result.scenario_name}: flexibility, the fraction of {len(maps.orientations_rad)} end-effector "
                           "orientations with a feasible configuration at each point (base at its start pose; inertial frame, m); "
                           "arm at its start configuration, obstacles numbered as in the scenario file.")


@styled
def plot_manipulability(result: CaptureResult, maps: KinematicMaps, path: Path, n_points: int = 10) -> Path:
    """Left: best manipulability over orientations (NaN → blank). Right: its distribution over
    the orientations at points along the end-effector path (box plots, Fig. 14); values under
    the singularity threshold are circled."""
    plt = _plt()
    sc = result.scenario
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(fs.FULL_WIDTH * 1.3, fs.FULL_WIDTH * 0.55), gridspec_kw={"width_ratios": [1, 1.2]})
    with np.errstate(invalid="ignore"):
        best = np.where(np.all(np.isnan(maps.manipulability), axis=2), np.nan, np.nanmax(np.where(np.isnan(maps.manipulability), -np.inf, maps.manipulability), axis=2))
    im = ax.imshow(best, origin="lower", extent=_extent(maps), cmap="viridis", zorder=1, interpolation="nearest")
    fig.colorbar(im, ax=ax, label="best manipulability (m²)")
    draw_obstacles(ax, sc, sc.q0)
    path_pts = result.ee_path if len(result.ee_path) else np.vstack([sc.robot.ee_position_batch(sc.q0[None, :])[0, :2], sc.grasp_point])
    ax.plot(path_pts[:, 0], path_pts[:, 1], color="tab:red", linewidth=1.5, zorder=5)
    pts = _along(path_pts, n_points)
    ax.plot(pts[:, 0], pts[:, 1], "o", color="white", markeredgecolor="k", zorder=6)
    for i, p in enumerate(pts):
        ax.annotate(str(i + 1), p, textcoords="offset points", xytext=(4, 4), fontsize=7, color="white", zorder=7)
    ax.set_xlim(*_extent(maps)[:2])
    ax.set_ylim(*_extent(maps)[2:])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, inertial)")
    ax.set_ylabel("y (m, inertial)")
    title(ax, "(a) manipulability map")
    along = sc.kinematic_maps(pts[:, 0], pts[:, 1])
    data = [along.manipulability[i, i][np.isfinite(along.manipulability[i, i])] for i in range(len(pts))]
    positions = [i + 1 for i, d in enumerate(data) if len(d)]
    if positions:
        bx.boxplot([d for d in data if len(d)], positions=positions, whis=(0, 100))
    from freefloat.capture.defaults import capture_defaults

    threshold = sc.spec().get("kinematic", {}).get("manipulability_threshold", capture_defaults()["kinematic"]["manipulability_threshold"])
    if threshold is not None:
        bx.axhline(threshold, color="tab:blue", linestyle=":", label=f"singularity threshold {threshold:g} m²")
        for i, d in enumerate(data):
            low = d[d < threshold]
            bx.plot(np.full(len(low), i + 1), low, "o", markerfacecolor="none", markeredgecolor="tab:blue")
        bx.legend()
    bx.set_xticks(range(1, len(pts) + 1))
    bx.set_xlabel("point along the path (index from the start)")
    bx.set_ylabel("manipulability (m²)")
    title(bx, "(b) over the feasible orientations")
    return save(fig, path, f"Fig. 14. {sc.name}: (a) the best manipulability sqrt(det(J* J*ᵀ)) (m²) over end-effector "
                           f"orientations at each point (blank: no feasible orientation), with the end-effector path and "
                           f"{len(pts)} points along it; (b) at each point, the distribution of the manipulability over the "
                           "feasible orientations 0–360° (whiskers min and max, box the interquartile range); values under "
                           "the singularity threshold circled.")


def _along(path: np.ndarray, n: int) -> np.ndarray:
    """``n`` points evenly spaced in arc length along a polyline."""
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] == 0:
        return np.repeat(path[:1], n, axis=0)
    t = np.linspace(0, s[-1], n)
    return np.column_stack([np.interp(t, s, path[:, 0]), np.interp(t, s, path[:, 1])])


# ---- Fig. 13: pruned nodes ----


#: The kinematic layer's prune reasons (the core's names) in words, for legends.
PRUNE_REASONS = {
    "keep_out": "in a keep-out zone",
    "low_flexibility": "low flexibility",
    "clearance": "too close to an obstacle",
    "no_ik": "no feasible configuration",
    "singular": "near a singularity",
}


@styled
def plot_pruned(result: CaptureResult, path: Path) -> Path:
    """Tree nodes kept (blue) and pruned by the kinematic layer, coloured by reason (Fig. 13)."""
    from matplotlib.collections import LineCollection

    plt = _plt()
    fig, ax = plt.subplots(figsize=SQUARE)
    draw_obstacles(ax, result.scenario, result.scenario.q0)
    ax.add_collection(LineCollection(result.tree.edges(), colors="tab:blue", linewidths=0.3, alpha=0.5, zorder=3))
    ax.plot(result.tree.nodes[:, 0], result.tree.nodes[:, 1], ".", color="tab:blue", markersize=2, zorder=3, label=f"kept ({len(result.tree.nodes)})")
    colors = {"keep_out": "tab:red", "low_flexibility": "magenta", "clearance": "tab:orange", "no_ik": "0.3", "singular": "tab:cyan"}
    reasons = np.array(result.pruned.reason)
    for reason in sorted(set(result.pruned.reason)):
        pts = result.pruned.points[reasons == reason]
        ax.plot(pts[:, 0], pts[:, 1], "x", color=colors.get(reason, "tab:orange"), markersize=4, zorder=5, label=f"pruned: {PRUNE_REASONS.get(reason, reason.replace('_', ' '))} ({len(pts)})")
    _start_goal(ax, result)
    _frame(ax, result, [result.tree.nodes, result.pruned.points])
    legend_below(ax)
    title(ax, "Nodes pruned by the kinematic layer")
    return save(fig, path, f"Fig. 13. {result.scenario_name}: end-effector tree nodes kept (blue) and pruned by the kinematic "
                           "layer, marked by the reason (inertial frame, m).")


# ---- Fig. 15: planned path ----


@styled
def plot_path(result: CaptureResult, path: Path) -> Path:
    """The planned end-effector path, the timed trajectory and the simulated one (Fig. 15)."""
    from matplotlib.collections import LineCollection

    plt = _plt()
    fig, ax = plt.subplots(figsize=SQUARE)
    draw_obstacles(ax, result.scenario, result.scenario.q0)
    ax.add_collection(LineCollection(result.tree.edges(), colors="0.7", linewidths=0.3, zorder=3))
    ax.plot(result.ee_path[:, 0], result.ee_path[:, 1], "o-", color="tab:green", markersize=3, linewidth=1.2, zorder=5, label="planned EE path (tree-expanding layer)")
    ax.plot(result.trajectory.ee[:, 0], result.trajectory.ee[:, 1], color="tab:red", linewidth=1.0, zorder=6, label="timed trajectory")
    if len(result.simulation.ee):
        ax.plot(result.simulation.ee[:, 0], result.simulation.ee[:, 1], "--", color="k", linewidth=0.8, zorder=6, label="forward simulation")
    _start_goal(ax, result)
    _frame(ax, result, [result.ee_path])
    s = result.summary
    legend_below(ax)
    title(ax, "Planned path")
    return save(fig, path, f"Fig. 15. {result.scenario_name}: the planned end-effector path (green), the timed trajectory "
                           f"(red) and its forward simulation (black dashed) over the tree (grey); inertial frame, m; goal "
                           f"error {s.get('goal_error_m', float('nan')) * 1e3:.3f} mm.")


# ---- Figs. 16–17: the dynamic layers ----


def optimized(result: CaptureResult) -> bool:
    """True when the dynamic layers ran on this plan (policy greedy or dp)."""
    return bool(result.stages)


@styled
def plot_energy_map(result: CaptureResult, path: Path, n: int = 60) -> Path:
    """The energy distribution (Fig. 16): at each point the lowest kinetic energy per unit
    end-effector speed, ``T_min`` (J per (m/s)²), over the feasible configurations at the start
    base pose, for a velocity along the straight line from start to grasp; blank where no
    configuration is feasible. The paths before and after the dynamic layers on top."""
    plt = _plt()
    sc = result.scenario
    grid = default_maps(sc, n=2)  # the same extent as the kinematic maps
    xs = np.linspace(grid.xs[0], grid.xs[-1], n)
    ys = np.linspace(grid.ys[0], grid.ys[-1], n)
    start, goal = result.ee_path_kinematic[0], sc.grasp_point
    direction = float(np.arctan2(goal[1] - start[1], goal[0] - start[0]))
    emap = sc.energy_map(xs, ys, direction)
    extent = [xs[0], xs[-1], ys[0], ys[-1]]
    fig, ax = plt.subplots(figsize=(fs.COLUMN_WIDTH * 1.5, fs.COLUMN_WIDTH * 1.3))
    finite = emap.energy[np.isfinite(emap.energy)]
    # Near the edge of the reach T_min grows without bound; the 95th percentile keeps the
    # scale on the workspace (higher values saturate).
    vmax = float(np.percentile(finite, 95)) if finite.size else None
    im = ax.imshow(emap.energy, origin="lower", extent=extent, cmap="magma_r", vmax=vmax, zorder=1, interpolation="nearest")
    fig.colorbar(im, ax=ax, label="T_min per unit EE speed (J/(m/s)²)", extend="max")
    draw_obstacles(ax, sc, sc.q0)
    ax.plot(result.ee_path_kinematic[:, 0], result.ee_path_kinematic[:, 1], "o--", color=fs.BEFORE, markersize=3, linewidth=1.0, zorder=5, label="before the dynamic layers")
    ax.plot(result.trajectory.ee[:, 0], result.trajectory.ee[:, 1], color=fs.AFTER, linewidth=1.2, zorder=6, label="after (executed)")
    _start_goal(ax, result)
    ax.set_xlim(*extent[:2])
    ax.set_ylim(*extent[2:])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, inertial)")
    ax.set_ylabel("y (m, inertial)")
    legend_below(ax)
    title(ax, "Energy distribution")
    return save(fig, path, f"Fig. 16. {result.scenario_name}: energy distribution, the lowest kinetic energy per unit "
                           f"end-effector speed T_min (J/(m/s)², colour saturated at the 95th percentile) over the feasible "
                           f"configurations at the start base pose, for an end-effector velocity at {np.degrees(direction):.0f}° "
                           "(start to grasp point); the path before the dynamic layers (blue) and the executed one after them "
                           "(red); inertial frame, m.")


@styled
def plot_dynamic_path(result: CaptureResult, path: Path) -> Path:
    """The end-effector path of the tree and kinematic layers and the one after the dynamic
    layers (Fig. 17), with the executed trajectory, framed on the paths (the rest of the
    workspace is Fig. 15); the stage decisions go to the caption."""
    plt = _plt()
    sc = result.scenario
    fig, ax = plt.subplots(figsize=SQUARE)
    draw_obstacles(ax, sc, sc.q0)
    before, after = result.ee_path_kinematic, result.ee_path
    ax.plot(before[:, 0], before[:, 1], "o--", color=fs.BEFORE, markersize=4, linewidth=1.0, zorder=5, label="tree + kinematic layers")
    ax.plot(after[:, 0], after[:, 1], color="tab:orange", linewidth=2.0, alpha=0.7, zorder=5, label="after the dynamic layers (planned)")
    ax.plot(result.trajectory.ee[:, 0], result.trajectory.ee[:, 1], color=fs.AFTER, linewidth=0.8, zorder=6, label="executed trajectory")
    _start_goal(ax, result)
    _frame(ax, result, [before, after, result.trajectory.ee], paths_only=True)
    s = result.summary
    kept = [r["name"].removesuffix("_layer").replace("corner_rounding", "corners") for r in result.stages if r["kept"]]
    before = result.stages[0]["objective_before"] if result.stages else float("nan")
    legend_below(ax)
    title(ax, "Path after the dynamic layers")
    return save(fig, path, f"Fig. 17. {result.scenario_name}: the end-effector path of the tree and kinematic layers (blue), "
                           f"after the dynamic layers (orange, planned) and executed (red); inertial frame, m. Stages kept: "
                           f"{', '.join(kept) or 'none'}; executed objective J = ∫(w_E T + w_τ‖τ‖²) dt "
                           f"{before:.4g} → {s['executed_objective']:.4g}.")


# ---- Figs. 23a/b: snapshots ----


def _snapshot_indices(n: int, k: int = 8) -> np.ndarray:
    return np.unique(np.linspace(0, n - 1, k).round().astype(int))


def _draw_snapshots(ax: Axes, result: CaptureResult, collisions_by_sample: dict[int, set[int]] | None = None) -> None:
    sc = result.scenario
    q = result.trajectory.q
    idx = _snapshot_indices(len(q))
    outlines = body_outlines(sc.robot, q[idx])
    draw_obstacles(ax, sc, q[-1])
    for j, (i, outline) in enumerate(zip(idx, outlines)):
        alpha = 0.25 + 0.75 * j / max(1, len(idx) - 1)
        hl = collisions_by_sample.get(int(i)) if collisions_by_sample else None
        draw_robot(ax, outline, color="tab:blue", alpha=alpha, highlight=hl, fill=False)
    ax.plot(q[:, 0], q[:, 1], color="tab:brown", linewidth=1.5, zorder=6, label="base CoM (drift)")
    ax.plot(result.trajectory.ee[:, 0], result.trajectory.ee[:, 1], color="tab:green", linewidth=1.2, zorder=6, label="end effector")
    _start_goal(ax, result)
    _frame(ax, result, [result.trajectory.ee])


@styled
def plot_snapshots(result: CaptureResult, path: Path) -> Path:
    """Arm snapshots (light → dark in time) with the drifting base (Fig. 23a)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=SQUARE)
    _draw_snapshots(ax, result)
    s = result.summary
    legend_below(ax)
    title(ax, "Whole-arm checking")
    return save(fig, path, f"Fig. 23a. {result.scenario_name}: the arm at {len(_snapshot_indices(len(result.trajectory.q)))} "
                           "instants (light to dark in time) planned with whole-arm checking, the drifting base CoM (brown) and "
                           f"the end effector (green); inertial frame, m. The base moved "
                           f"{s.get('base_displacement_m', float('nan')) * 1e3:.1f} mm and turned "
                           f"{np.degrees(s.get('base_attitude_change_rad', float('nan'))):.2f}°.")


@styled
def plot_ablation(result: CaptureResult, path: Path) -> Path:
    """The plan made with only the end effector checked (Fig. 23b): the links that cut through
    obstacles at a snapshot are red, and every colliding sample's link is marked."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=SQUARE)
    if len(result.trajectory.q) == 0:
        ax.text(0.5, 0.5, f"no trajectory: {result.status}\n{result.message}", ha="center", va="center", transform=ax.transAxes, wrap=True)
        ax.set_axis_off()
        return save(fig, path, f"Fig. 23b. {result.scenario_name}: planning with only the end effector checked gave no "
                               f"trajectory ({result.status}: {result.message}).")
    names = [b["name"] for b in result.scenario.robot.bodies() if b.get("shape") is not None]
    by_sample: dict[int, set[int]] = {}
    for c in result.collisions:
        if c["body"] in names:
            by_sample.setdefault(int(c["sample"]), set()).add(names.index(c["body"]))
    # Show a colliding sample among the snapshots when there is one.
    idx = set(_snapshot_indices(len(result.trajectory.q)).tolist())
    _draw_snapshots(ax, result, by_sample)
    if by_sample:
        worst = min(result.collisions, key=lambda c: c["distance_m"])
        i = int(worst["sample"])
        if i not in idx:
            draw_robot(ax, body_outlines(result.scenario.robot, result.trajectory.q[i])[0], color="tab:blue", highlight=by_sample.get(i), zorder=5)
        bodies = sorted({c["body"] for c in result.collisions})
        obstacles = sorted({str(c["obstacle"]) for c in result.collisions})
        obstacles = sorted({o.split(" (")[0] for o in obstacles})
        from freefloat.capture.violations import violation_count

        n_viol = violation_count(result.collisions)
        depth = (f"deepest penetration {-worst['distance_m'] * 1e3:.0f} mm" if worst["distance_m"] < 0
                 else f"closest {worst['distance_m'] * 1e3:.0f} mm")
        what = (f"{n_viol} of {len(result.trajectory.q)} samples bring a link closer than d_safe to an obstacle "
                f"({', '.join(bodies)} into {', '.join(obstacles)}; {depth}); the offending links are red")
    else:
        what = "no link comes closer than d_safe to an obstacle"
    legend_below(ax)
    title(ax, "End effector checked only")
    return save(fig, path, f"Fig. 23b. {result.scenario_name}: the plan made with only the end effector collision-checked, "
                           f"arm snapshots as in Fig. 23a: {what}; inertial frame, m.")
