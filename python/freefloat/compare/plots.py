"""Figures of ``freefloat compare`` (matplotlib, Agg, imported lazily): joint velocities (paper
Fig. 19), accelerations (Fig. 20) and torques (Fig. 21) per joint, the base's angular and linear
velocity (Fig. 22), each with the baseline in blue and the optimized candidate in red (the other
variants grey/orange dashed), a bar chart of the main metrics per variant, and the optimized
variant's energy distribution (Fig. 16) and path after the dynamic layers (Fig. 17). SI units.
"""

from __future__ import annotations

import math
from pathlib import Path
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from freefloat.capture import plots as capture_plots
from freefloat import figure_style as fs
from freefloat.figure_style import save, styled, title

_plt = fs.pyplot

if TYPE_CHECKING:
    from freefloat.compare.run import Comparison, VariantRun

#: Figure files of the comparison, with the paper figure each reproduces.
FIGURES = {
    "scenario.png": "— (the report's first picture)",
    "fig19_joint_velocities.png": "Fig. 19",
    "fig20_joint_accelerations.png": "Fig. 20",
    "fig21_joint_torques.png": "Fig. 21",
    "fig22_base_velocity.png": "Fig. 22",
    "metrics_bars.png": "—",
    "attribution.png": "— (issue 13: each stage's share of the change)",
    "fig16_energy_map.png": "Fig. 16",
    "fig17_dynamic_path.png": "Fig. 17",
}


def _drawn(c: Comparison) -> list[VariantRun]:
    """Solved variants: the baseline and candidate first (solid), the others after them, thin
    and dashed, so that a curve close to the baseline's (resolved rate tracks the same path)
    shows on top of it instead of hiding under it."""
    order = [c.baseline, c.candidate] + [n for n in c.runs if n not in (c.baseline, c.candidate)]
    return [c.runs[n] for n in order if n in c.runs and c.runs[n].solved]


def _caption(c: Comparison, what: str, paper: str) -> str:
    """The caption, like the paper's figure; says which variant is missing instead of pretending."""
    base, cand = c.runs.get(c.baseline), c.runs.get(c.candidate)
    shown = [f"{r.variant.label} ({r.variant.color_name})"
             for r in (base, cand) if r is not None and r.solved]
    missing = [f"{n}: {c.runs[n].status if n in c.runs else 'not run'}" for n in (c.baseline, c.candidate)
               if n not in c.runs or not c.runs[n].solved]
    others = [f"{r.variant.label} ({r.variant.color_name})" for r in _drawn(c) if r.variant.name not in (c.baseline, c.candidate)]
    tail = f" [no curve for {', '.join(missing)}]" if missing else ""
    also = f"; also {', '.join(others)}" if others else ""
    return (f"{paper}. {what[0].upper() + what[1:]} before and after multi-layer optimization, {c.scenario.name} (seed {c.seed}): "
            f"{' vs '.join(shown) or 'no solved variant'}{also}{tail}.")


def _style(r: VariantRun, c: Comparison) -> dict[str, Any]:
    key = r.variant.name in (c.baseline, c.candidate)
    return {"color": r.variant.color, "linestyle": r.variant.linestyle if key else "--", "linewidth": 1.6 if key else 1.1,
            "alpha": 1.0 if key else 0.9, "label": r.variant.label, "zorder": 2 if key else 3}


@styled
def _per_joint(c: Comparison, path: Path, pick: str, name: str, unit: str, paper: str) -> Path:
    plt = _plt()
    n = c.scenario.robot.n_joints
    fig, axes = plt.subplots(n, 1, figsize=(fs.FULL_WIDTH, 1.8 * n + 0.6), sharex=True, squeeze=False)
    for r in _drawn(c):
        tr = r.result.trajectory
        y = {"v": tr.v[:, 3:], "a": tr.a[:, 3:], "tau": tr.tau}[pick]
        for j in range(n):
            axes[j, 0].plot(tr.t, y[:, j], **_style(r, c))
    for j in range(n):
        axes[j, 0].set_ylabel(f"joint {j + 1} {name}\n({unit})")
        axes[j, 0].grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    axes[0, 0].legend(loc="best")
    title(fig, f"Joint {name}")
    return save(fig, path, _caption(c, f"joint {name} ({unit}) per joint", paper))


def plot_joint_velocities(c: Comparison, path: Path) -> Path:
    """Fig. 19: joint rates q̇ (rad/s) over time, one panel per joint."""
    return _per_joint(c, path, "v", "angular velocity", "rad/s", "Fig. 19")


def plot_joint_accelerations(c: Comparison, path: Path) -> Path:
    """Fig. 20: joint accelerations q̈ (rad/s²) over time, one panel per joint."""
    return _per_joint(c, path, "a", "angular acceleration", "rad/s²", "Fig. 20")


def plot_joint_torques(c: Comparison, path: Path) -> Path:
    """Fig. 21: joint torques τ (N m) of the free-floating inverse dynamics, one panel per joint."""
    return _per_joint(c, path, "tau", "torque", "N m", "Fig. 21")


@styled
def plot_base_velocity(c: Comparison, path: Path) -> Path:
    """Fig. 22: the disturbance to the base: angular rate ω0 (rad/s) and the linear velocity
    components v0x, v0y (m/s) of the base CoM, inertial frame."""
    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(fs.FULL_WIDTH, 6.0), sharex=True)
    for r in _drawn(c):
        tr = r.result.trajectory
        for ax, col in zip(axes, (2, 0, 1)):
            ax.plot(tr.t, tr.v[:, col], **_style(r, c))
    for ax, label in zip(axes, ("base angular velocity ω0\n(rad/s)", "base linear velocity v0x\n(m/s, inertial)",
                                "base linear velocity v0y\n(m/s, inertial)")):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time (s)")
    axes[0].legend(loc="best")
    title(fig, "Disturbance to the base")
    return save(fig, path, _caption(c, "disturbance to the base: angular velocity ω0 (rad/s) and linear velocity v0x, v0y "
                                       "(m/s) of the base CoM, inertial frame", "Fig. 22"))


@styled
def plot_scenario(c: Comparison, path: Path) -> Path:
    """The scenario with the paths before and after: obstacles, the arm at its start, the
    executed end-effector path of every solved variant in its colour, start and grasp point."""
    plt = _plt()
    sc = c.scenario
    fig, ax = plt.subplots(figsize=(fs.COLUMN_WIDTH * 1.6, fs.COLUMN_WIDTH * 1.6))
    solved = next((r.result for r in c.runs.values() if r.result is not None and r.solved), None)
    # A moving target at its pose at the capture of the first solved variant (issue 14).
    capture_plots.draw_obstacles(ax, sc, sc.q0, target_pose=None if solved is None else capture_plots.capture_pose(solved))
    capture_plots.draw_robot(ax, capture_plots.body_outlines(sc.robot, sc.q0)[0], color="0.35")
    drawn = _drawn(c)
    for r in drawn:
        ee = r.result.trajectory.ee
        ax.plot(ee[:, 0], ee[:, 1], **{**_style(r, c), "linewidth": 2.0 if r.variant.name in (c.baseline, c.candidate) else 1.3})
    any_result = next((r.result for r in c.runs.values() if r.result is not None), None)
    if any_result is not None:
        capture_plots._start_goal(ax, any_result)
        capture_plots._frame(ax, any_result, [r.result.trajectory.ee for r in drawn])
    capture_plots.legend_below(ax)
    title(ax, sc.name)
    names = ", ".join(f"{r.variant.label} ({r.variant.color_name})" for r in drawn) or "no solved variant"
    return save(fig, path, f"{sc.name}: the arm at its start (grey), the obstacles (numbered as in the scenario file) and the "
                           f"executed end-effector path of each variant: {names}; inertial frame, m.")


#: The metrics of the bar chart: (label, unit, function of the metrics dict).
BARS = (
    ("peak |τ| (max over joints)", "N m", lambda m, n: max((m.get(f"peak_tau{j}_nm", math.nan) for j in range(1, n + 1)), default=math.nan)),
    ("∫‖τ‖² dt", "N² m² s", lambda m, n: m.get("tau_sq_integral_n2m2s", math.nan)),
    ("peak |q̇| (max over joints)", "rad/s", lambda m, n: max((m.get(f"peak_dq{j}_rad_s", math.nan) for j in range(1, n + 1)), default=math.nan)),
    ("peak base |ω0|", "rad/s", lambda m, n: m.get("peak_base_omega_rad_s", math.nan)),
    ("peak base ‖v0‖", "m/s", lambda m, n: m.get("peak_base_speed_m_s", math.nan)),
    ("base attitude change", "rad", lambda m, n: m.get("base_attitude_change_rad", math.nan)),
    ("EE path length", "m", lambda m, n: m.get("ee_path_length_m", math.nan)),
    ("min clearance (higher is better)", "m", lambda m, n: m.get("min_clearance_m", math.nan)),
)


@styled
def plot_metric_bars(c: Comparison, path: Path) -> Path:
    """The main metrics per variant as bars (variants without a value are marked n/a)."""
    plt = _plt()
    n = c.scenario.robot.n_joints
    runs = list(c.runs.values())
    fig, axes = plt.subplots(2, 4, figsize=(fs.FULL_WIDTH * 1.6, 5.6))
    x = np.arange(len(runs))
    for ax, (label, unit, get) in zip(axes.flat, BARS):
        vals = np.array([get(r.metrics, n) for r in runs], dtype=float)
        ok = np.isfinite(vals)
        ax.bar(x[ok], vals[ok], color=[r.variant.color for r, k in zip(runs, ok) if k])
        for i in np.flatnonzero(~ok):
            ax.text(x[i], 0, "n/a", ha="center", va="bottom", fontsize=8, color="0.3")
        ax.set_xticks(x, [r.variant.name for r in runs], rotation=25, fontsize=8)
        ax.set_title(label, fontsize=9)
        ax.set_ylabel(unit)
        ax.grid(axis="y", alpha=0.3)
    title(fig, "Main metrics per variant")
    failed = ", ".join(f"{r.variant.name} {r.status}" for r in runs if not r.solved) or "none"
    return save(fig, path, f"The main metrics of each variant, {c.scenario.name} (seed {c.seed}); n/a (no solved plan): {failed}.")


@styled
def plot_attribution(c: Comparison, path: Path) -> Path | None:
    """Each optimizing variant's change per metric as stacked bars, one segment per part (the
    tree side, each dynamic stage, and the ablation ladders' rungs), in % of the baseline's
    value; a black mark is the total. None (nothing written) without an optimizing variant."""
    from freefloat.compare import attribution as ca

    bars = [(n, a) for n, a in ca.attributions(c).items()] + [(f"ladder→{n}", a) for n, a in ca.ladders(c).items()]
    if not bars:
        return None
    plt = _plt()
    names = list(dict.fromkeys(p.name for _, a in bars for p in a.parts))
    labels = {p.name: p.label for _, a in bars for p in a.parts}
    cmap = plt.get_cmap("tab20")
    colours = {n: cmap(i % 20) for i, n in enumerate(names)}
    fig, axes = plt.subplots(1, len(ca.METRICS), figsize=(fs.FULL_WIDTH * 1.8, 5.4), squeeze=False)
    x = np.arange(len(bars))
    for ax, (key, _, label, _) in zip(axes[0], ca.METRICS):
        for i, (_, a) in enumerate(bars):
            base = a.baseline[key]
            if not (math.isfinite(base) and base != 0):
                ax.text(x[i], 0, "n/a", ha="center", fontsize=7)
                continue
            up = down = 0.0
            for p in a.parts:
                v = 100.0 * p.deltas[key] / abs(base)
                if not math.isfinite(v) or v == 0:
                    continue
                bottom = up if v > 0 else down
                ax.bar(x[i], v, bottom=bottom, color=colours[p.name], edgecolor="white", linewidth=0.5,
                       hatch="" if p.kept else "//")
                if v > 0:
                    up += v
                else:
                    down += v
            ax.plot(x[i], 100.0 * a.total(key) / abs(base), marker="D", color="black", markersize=4, zorder=5)
        ax.axhline(0, color="0.3", linewidth=0.8)
        ax.set_xticks(x, [n for n, _ in bars], rotation=30, fontsize=7, ha="right")
        ax.set_title(label, fontsize=9)
        ax.set_ylabel(f"change, % of {c.baseline}")
        ax.grid(axis="y", alpha=0.3)
    handles = [plt.Rectangle((0, 0), 1, 1, color=colours[n]) for n in names]
    # "outside": the figure's layout engine makes room for it below the rotated variant names.
    fig.legend(handles, [labels[n] for n in names], loc="outside lower center", ncol=min(len(names), 4), fontsize=7, frameon=False)
    title(fig, "Which stage produced how much of each change")
    return save(fig, path, f"Each optimizing variant's change against {c.baseline} per metric, {c.scenario.name} (seed {c.seed}), "
                           "stacked by the part that made it (tree side = tree, its hooks and tracking; then each dynamic stage; "
                           "hatched: a stage whose plan was not kept, so zero; ladders: one segment per rung); black mark: the total.")


#: File name → function, in the order they are written.
def _optimized_run(c: Comparison) -> VariantRun | None:
    """The candidate if the dynamic layers ran on its solved plan, else the first variant where
    they did (None when no variant ran them)."""
    runs = [c.runs[c.candidate]] if c.candidate in c.runs else []
    runs += [r for n, r in c.runs.items() if n != c.candidate]
    return next((r for r in runs if r.solved and r.result is not None and capture_plots.optimized(r.result)), None)


def _of_optimized_run(plot: Callable[[Any, Path], Path]) -> Callable[[Comparison, Path], Path | None]:
    """A comparison figure drawn by ``plot`` (a capture figure, Figs. 16–17) from the plan of
    :func:`_optimized_run`; ``None`` (nothing written) when no variant ran the dynamic layers."""

    def draw(c: Comparison, path: Path) -> Path | None:
        run = _optimized_run(c)
        return None if run is None else plot(run.result, path)

    return draw


PLOTS = {
    "scenario.png": plot_scenario,
    "fig19_joint_velocities.png": plot_joint_velocities,
    "fig20_joint_accelerations.png": plot_joint_accelerations,
    "fig21_joint_torques.png": plot_joint_torques,
    "fig22_base_velocity.png": plot_base_velocity,
    "metrics_bars.png": plot_metric_bars,
    "attribution.png": plot_attribution,
    "fig16_energy_map.png": _of_optimized_run(capture_plots.plot_energy_map),
    "fig17_dynamic_path.png": _of_optimized_run(capture_plots.plot_dynamic_path),
}


def animated(c: Comparison) -> list[VariantRun]:
    """The variants the animation shows, side by side: the baseline (before) and the candidate
    (after), as far as they have a trajectory."""
    runs = [c.runs.get(n) for n in dict.fromkeys((c.baseline, c.candidate))]
    return [r for r in runs if r is not None and r.solved]
