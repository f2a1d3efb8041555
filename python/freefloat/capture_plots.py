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

    from freefloat.capture import CaptureResult, CaptureScenario, KinematicMaps
    from freefloat.robot import Robot

OBSTACLE = {"facecolor": "0.55", "edgecolor": "0.25", "linewidth": 0.6, "zorder": 2}
BASE_OBSTACLE = {"facecolor": "tab:olive", "edgecolor": "0.25", "linewidth": 0.6, "alpha": 0.7, "zorder": 2}
#: The core's default of ``kinematic.manipulability_threshold`` (m², docs/capture-pipeline.md),
#: drawn when a scenario leaves it out (the core does not report the value it used).
CORE_MANIPULABILITY_THRESHOLD = 0.01
KEEP_OUT = {"facecolor": "none", "edgecolor": "tab:red", "linewidth": 1.0, "linestyle": "--", "zorder": 2}


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: Path, dpi: int = 120) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    _plt().close(fig)
    return path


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


def _frame(ax: Axes, result: CaptureResult, extra: Sequence[np.ndarray] = ()) -> None:
    """Equal axes covering the sampling bounds, the robot at start and the extra points."""
    sc = result.scenario
    pts = [sc.grasp_point[None, :], sc.q0[None, :2]]
    f = sc.file
    if f.bounds is not None:
        pts.append(np.array([f.bounds.min_m, f.bounds.max_m]))
    for o in f.obstacles:
        kind, geo = obstacle_outline(o)
        pts.append(geo[0][None, :] + np.array([[-geo[1], -geo[1]], [geo[1], geo[1]]]) if kind == "circle" else geo)
    for outline in body_outlines(sc.robot, sc.q0):
        for kind, geo in outline:
            pts.append(np.array([geo[0], geo[1]]) if kind == "capsule" else geo)
    pts.extend(np.asarray(e, dtype=float).reshape(-1, 2) for e in extra if len(e))
    allp = np.vstack(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    pad = 0.08 * float(max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, inertial)")
    ax.set_ylabel("y (m, inertial)")


def _start_goal(ax: Axes, result: CaptureResult) -> None:
    sc = result.scenario
    ee0 = sc.robot.ee_position_batch(sc.q0[None, :])[0, :2]
    ax.plot(*ee0, "o", color="tab:orange", zorder=7, label="EE start")
    ax.plot(*sc.grasp_point, "*", color="tab:purple", markersize=12, zorder=7, label="grasp point")


# ---- Fig. 11: tree expansion ----


def plot_tree_expansion(result: CaptureResult, path: Path) -> Path:
    """Four panels of the end-effector tree at increasing stages of its growth (Fig. 11 a–d):
    nodes in the order they were added (``tree.iteration``), 10 %, 25 %, 50 %, 100 %."""
    from matplotlib.collections import LineCollection

    plt = _plt()
    tree = result.tree
    last = int(tree.iteration.max()) if len(tree.iteration) else 0
    marks = [max(1, int(round(last * f))) for f in (0.1, 0.25, 0.5, 1.0)]
    fig, axes = plt.subplots(2, 2, figsize=(10, 10))
    for ax, it, tag in zip(axes.flat, marks, "abcd"):
        draw_obstacles(ax, result.scenario, result.scenario.q0)
        edges = tree.edges(it)
        ax.add_collection(LineCollection(edges, colors="tab:blue", linewidths=0.4, alpha=0.7, zorder=3))
        if tag == "d" and len(result.ee_path):
            ax.plot(result.ee_path[:, 0], result.ee_path[:, 1], color="tab:green", linewidth=2, zorder=5, label="EE path")
        _start_goal(ax, result)
        _frame(ax, result, [tree.nodes])
        ax.set_title(f"({tag}) growth up to node {it}: {int((tree.iteration <= it).sum())} nodes")
    axes.flat[-1].legend(loc="lower right", fontsize=7)
    fig.suptitle(f"{result.scenario_name}: tree expansion of the improved RRT* (end effector, inertial frame)")
    fig.tight_layout()
    return _save(fig, path)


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


def plot_flexibility(result: CaptureResult, maps: KinematicMaps, path: Path) -> Path:
    """Fraction of feasible end-effector orientations at each point (Fig. 12), base at start."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 6))
    im = ax.imshow(maps.flexibility, origin="lower", extent=_extent(maps), cmap="inferno", vmin=0, vmax=1, zorder=1, interpolation="nearest")
    fig.colorbar(im, ax=ax, label="flexibility (fraction of feasible orientations)")
    draw_obstacles(ax, result.scenario, result.scenario.q0)
    draw_robot(ax, body_outlines(result.scenario.robot, result.scenario.q0)[0], color="tab:cyan")
    _start_goal(ax, result)
    ax.set_xlim(*_extent(maps)[:2])
    ax.set_ylim(*_extent(maps)[2:])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, inertial)")
    ax.set_ylabel("y (m, inertial)")
    ax.set_title(f"{result.scenario_name}: flexibility ({len(maps.orientations_rad)} orientations)")
    fig.tight_layout()
    return _save(fig, path)


def plot_manipulability(result: CaptureResult, maps: KinematicMaps, path: Path, n_points: int = 10) -> Path:
    """Left: best manipulability over orientations (NaN → blank). Right: its distribution over
    the orientations at points along the end-effector path (box plots, Fig. 14); values under
    the singularity threshold are circled."""
    plt = _plt()
    sc = result.scenario
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 5.5), gridspec_kw={"width_ratios": [1, 1.2]})
    with np.errstate(invalid="ignore"):
        best = np.where(np.all(np.isnan(maps.manipulability), axis=2), np.nan, np.nanmax(np.where(np.isnan(maps.manipulability), -np.inf, maps.manipulability), axis=2))
    im = ax.imshow(best, origin="lower", extent=_extent(maps), cmap="viridis", zorder=1, interpolation="nearest")
    fig.colorbar(im, ax=ax, label="max manipulability over orientations")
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
    ax.set_title("manipulability sqrt(det(J* J*ᵀ))")
    along = sc.kinematic_maps(pts[:, 0], pts[:, 1])
    data = [along.manipulability[i, i][np.isfinite(along.manipulability[i, i])] for i in range(len(pts))]
    positions = [i + 1 for i, d in enumerate(data) if len(d)]
    if positions:
        bx.boxplot([d for d in data if len(d)], positions=positions, whis=(0, 100))
    threshold = sc.spec().get("kinematic", {}).get("manipulability_threshold", CORE_MANIPULABILITY_THRESHOLD)
    if threshold is not None:
        bx.axhline(threshold, color="tab:blue", linestyle=":", label=f"singularity threshold {threshold:g} m²")
        for i, d in enumerate(data):
            low = d[d < threshold]
            bx.plot(np.full(len(low), i + 1), low, "o", markerfacecolor="none", markeredgecolor="tab:blue")
        bx.legend(fontsize=7)
    bx.set_xticks(range(1, len(pts) + 1))
    bx.set_xlabel("point along the path")
    bx.set_ylabel("manipulability (m²) over feasible orientations 0–360°")
    bx.set_title("distribution over orientations (min, IQR, max)")
    fig.tight_layout()
    return _save(fig, path)


def _along(path: np.ndarray, n: int) -> np.ndarray:
    """``n`` points evenly spaced in arc length along a polyline."""
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] == 0:
        return np.repeat(path[:1], n, axis=0)
    t = np.linspace(0, s[-1], n)
    return np.column_stack([np.interp(t, s, path[:, 0]), np.interp(t, s, path[:, 1])])


# ---- Fig. 13: pruned nodes ----


def plot_pruned(result: CaptureResult, path: Path) -> Path:
    """Tree nodes kept (blue) and pruned by the kinematic layer, coloured by reason (Fig. 13)."""
    from matplotlib.collections import LineCollection

    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 7))
    draw_obstacles(ax, result.scenario, result.scenario.q0)
    ax.add_collection(LineCollection(result.tree.edges(), colors="tab:blue", linewidths=0.3, alpha=0.5, zorder=3))
    ax.plot(result.tree.nodes[:, 0], result.tree.nodes[:, 1], ".", color="tab:blue", markersize=2, zorder=3, label=f"kept ({len(result.tree.nodes)})")
    colors = {"keep_out": "tab:red", "low_flexibility": "magenta", "clearance": "tab:orange", "no_ik": "0.3", "singular": "tab:cyan"}
    reasons = np.array(result.pruned.reason)
    for reason in sorted(set(result.pruned.reason)):
        pts = result.pruned.points[reasons == reason]
        ax.plot(pts[:, 0], pts[:, 1], "x", color=colors.get(reason, "tab:orange"), markersize=4, zorder=5, label=f"{reason} ({len(pts)})")
    _start_goal(ax, result)
    _frame(ax, result, [result.tree.nodes, result.pruned.points])
    ax.legend(loc="lower right", fontsize=7)
    ax.set_title(f"{result.scenario_name}: nodes pruned by the kinematic layer")
    fig.tight_layout()
    return _save(fig, path)


# ---- Fig. 15: planned path ----


def plot_path(result: CaptureResult, path: Path) -> Path:
    """The planned end-effector path, the timed trajectory and the simulated one (Fig. 15)."""
    from matplotlib.collections import LineCollection

    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 7))
    draw_obstacles(ax, result.scenario, result.scenario.q0)
    ax.add_collection(LineCollection(result.tree.edges(), colors="0.7", linewidths=0.3, zorder=3))
    ax.plot(result.ee_path[:, 0], result.ee_path[:, 1], "o-", color="tab:green", markersize=3, linewidth=1.2, zorder=5, label="planned EE path (tree-expanding layer)")
    ax.plot(result.trajectory.ee[:, 0], result.trajectory.ee[:, 1], color="tab:red", linewidth=1.0, zorder=6, label="timed trajectory")
    if len(result.simulation.ee):
        ax.plot(result.simulation.ee[:, 0], result.simulation.ee[:, 1], "--", color="k", linewidth=0.8, zorder=6, label="forward simulation")
    _start_goal(ax, result)
    _frame(ax, result, [result.ee_path])
    s = result.summary
    ax.set_title(f"{result.scenario_name}: planned path, goal error {s.get('goal_error_m', float('nan')) * 1e3:.3f} mm")
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


# ---- Figs. 16–17: the dynamic layers ----


def optimized(result: CaptureResult) -> bool:
    """True when the dynamic layers ran on this plan (policy greedy or dp)."""
    return bool(np.isfinite(result.summary.get("objective_before_layers", np.nan)))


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
    fig, ax = plt.subplots(figsize=(7, 6))
    finite = emap.energy[np.isfinite(emap.energy)]
    # Near the edge of the reach T_min grows without bound; the 95th percentile keeps the
    # scale on the workspace (higher values saturate).
    vmax = float(np.percentile(finite, 95)) if finite.size else None
    im = ax.imshow(emap.energy, origin="lower", extent=extent, cmap="magma_r", vmax=vmax, zorder=1, interpolation="nearest")
    fig.colorbar(im, ax=ax, label="T_min per unit EE speed (J per (m/s)², saturated at the 95th percentile)", extend="max")
    draw_obstacles(ax, sc, sc.q0)
    ax.plot(result.ee_path_kinematic[:, 0], result.ee_path_kinematic[:, 1], "o--", color="tab:blue", markersize=3, linewidth=1.0, zorder=5, label="before the dynamic layers")
    ax.plot(result.trajectory.ee[:, 0], result.trajectory.ee[:, 1], color="tab:red", linewidth=1.2, zorder=6, label="after (executed)")
    _start_goal(ax, result)
    ax.set_xlim(*extent[:2])
    ax.set_ylim(*extent[2:])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, inertial)")
    ax.set_ylabel("y (m, inertial)")
    ax.set_title(f"{result.scenario_name}: energy distribution, EE velocity at {np.degrees(direction):.0f}°")
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def plot_dynamic_path(result: CaptureResult, path: Path) -> Path:
    """The end-effector path of the tree and kinematic layers and the one after the dynamic
    layers (Fig. 17), with the executed trajectory and the stage decisions in the title."""
    plt = _plt()
    sc = result.scenario
    fig, ax = plt.subplots(figsize=(7, 7))
    draw_obstacles(ax, sc, sc.q0)
    before, after = result.ee_path_kinematic, result.ee_path
    ax.plot(before[:, 0], before[:, 1], "o--", color="tab:blue", markersize=4, linewidth=1.0, zorder=5, label="tree + kinematic layers")
    ax.plot(after[:, 0], after[:, 1], color="tab:orange", linewidth=2.0, alpha=0.7, zorder=5, label="after the dynamic layers (planned)")
    ax.plot(result.trajectory.ee[:, 0], result.trajectory.ee[:, 1], color="tab:red", linewidth=0.8, zorder=6, label="executed trajectory")
    _start_goal(ax, result)
    _frame(ax, result, [before, after])
    s = result.summary
    kept = [name for key, name in (("corner_rounding_kept", "corners"), ("energy_layer_kept", "energy"), ("torque_layer_kept", "torque")) if s.get(key)]
    ax.set_title(f"{result.scenario_name}: dynamic layers (kept: {', '.join(kept) or 'none'}); "
                 f"J {s['objective_before_layers']:.3g} → {s['executed_objective']:.3g}", fontsize=10)
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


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


def plot_snapshots(result: CaptureResult, path: Path) -> Path:
    """Arm snapshots (light → dark in time) with the drifting base (Fig. 23a)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 7))
    _draw_snapshots(ax, result)
    s = result.summary
    ax.set_title(f"{result.scenario_name}: whole-arm checking; base moved {s.get('base_displacement_m', float('nan')) * 1e3:.1f} mm, "
                 f"turned {np.degrees(s.get('base_attitude_change_rad', float('nan'))):.2f}°", fontsize=9)
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def plot_ablation(result: CaptureResult, path: Path) -> Path:
    """The plan made with only the end effector checked (Fig. 23b): the links that cut through
    obstacles at a snapshot are red, and every colliding sample's link is marked."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 7))
    if len(result.trajectory.q) == 0:
        ax.text(0.5, 0.5, f"no trajectory: {result.status}\n{result.message}", ha="center", va="center", transform=ax.transAxes, wrap=True)
        return _save(fig, path)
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
        from freefloat.capture import violation_count

        n_viol = violation_count(result.collisions)
        depth = (f"deepest penetration {-worst['distance_m'] * 1e3:.0f} mm" if worst["distance_m"] < 0
                 else f"closest {worst['distance_m'] * 1e3:.0f} mm")
        title = (f"without whole-arm checking: {n_viol} violating samples of {len(result.trajectory.q)} (closer than d_safe)\n"
                 f"({', '.join(bodies)} into {', '.join(obstacles)}; {depth})")
    else:
        title = "without whole-arm checking: no collision"
    ax.set_title(f"{result.scenario_name}: {title}", fontsize=9)
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


# ---- GIF ----


def write_gif(result: CaptureResult, path: Path, frames: int = 36, fps: int = 10) -> Path:
    """Animated GIF of the arm and the drifting base, base-frame obstacles moving with the base
    (frames rendered by matplotlib, assembled by pillow)."""
    from matplotlib.patches import Circle, Polygon
    from PIL import Image

    plt = _plt()
    sc = result.scenario
    q, ee, t = result.trajectory.q, result.trajectory.ee, result.trajectory.t
    idx = np.unique(np.linspace(0, len(q) - 1, frames).round().astype(int))
    outlines = body_outlines(sc.robot, q[idx])
    fig, ax = plt.subplots(figsize=(5, 5))
    _frame(ax, result, [ee])
    draw_obstacles(ax, sc, q[0], base=False)
    _start_goal(ax, result)
    moving = []
    for o in sc.file.base_obstacles:
        kind, geo = obstacle_outline(o, q[0])
        patch = Circle(geo[0], geo[1], **BASE_OBSTACLE) if kind == "circle" else Polygon(geo, closed=True, **BASE_OBSTACLE)
        moving.append((o, ax.add_patch(patch)))
    body_artists = draw_robot(ax, outlines[0])
    (base_trace,) = ax.plot([], [], color="tab:brown", linewidth=1.2, zorder=6)
    (ee_trace,) = ax.plot([], [], color="tab:green", linewidth=1.0, zorder=6)
    title = ax.set_title(f"{result.scenario_name}  t = 0.00 s", fontsize=9)
    fig.tight_layout()
    images = []
    for k, i in enumerate(idx):
        for o, patch in moving:
            kind, geo = obstacle_outline(o, q[i])
            if kind == "circle":
                patch.set_center(geo[0])
            else:
                patch.set_xy(geo)
        for artist, (kind, geo) in zip(body_artists, outlines[k]):
            if kind == "box":
                artist.set_xy(geo)
            else:
                artist.set_data([geo[0][0], geo[1][0]], [geo[0][1], geo[1][1]])
        base_trace.set_data(q[: i + 1, 0], q[: i + 1, 1])
        ee_trace.set_data(ee[: i + 1, 0], ee[: i + 1, 1])
        title.set_text(f"{result.scenario_name}  t = {t[i]:.2f} s")
        fig.canvas.draw()
        images.append(Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3]).quantize(colors=128))
    plt.close(fig)
    path.parent.mkdir(parents=True, exist_ok=True)
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    return path
