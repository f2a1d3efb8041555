"""Files of a capture run: ``trajectory.csv``, ``summary.json``, the figures and the GIF
(docs/capture-outputs.md)."""

from __future__ import annotations

import csv
from collections.abc import Callable
from concurrent.futures import Future
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from freefloat import figure_style
from freefloat.figure_style import FigureOptions
from freefloat.json_output import strict_json

if TYPE_CHECKING:
    from freefloat.capture.planner import CaptureResult

#: Figure files written by :func:`write_all` (``figures=True``), with the paper figure each
#: reproduces; with other formats (``FigureOptions.formats``) the suffix changes, and each figure
#: has its caption beside it (``fig11_tree_expansion.txt``).
FIGURES = {
    "fig11_tree_expansion.png": "Fig. 11",
    "fig12_flexibility.png": "Fig. 12",
    "fig13_pruned.png": "Fig. 13",
    "fig14_manipulability.png": "Fig. 14",
    "fig15_path.png": "Fig. 15",
    "fig16_energy_map.png": "Fig. 16 (policy greedy / dp only)",
    "fig17_dynamic_path.png": "Fig. 17 (policy greedy / dp only)",
    "fig23a_snapshots.png": "Fig. 23a",
    "fig23b_no_whole_arm.png": "Fig. 23b",
}
GIF = "capture.gif"
_FIGURE_STEMS = {Path(n).stem for n in FIGURES}


#: Columns ``trajectory.csv`` gains for a scenario with a ``[target]`` (issue 14).
TARGET_COLUMNS = ["target_x", "target_y", "target_theta", "grasp_x", "grasp_y", "grasp_vx", "grasp_vy"]


def csv_columns(n_joints: int, target: bool = False) -> list[str]:
    """The columns of ``trajectory.csv`` for an arm of ``n_joints`` joints (with the target's
    pose and the grasp point's position and velocity when the scenario has a ``[target]``)."""
    j = range(1, n_joints + 1)
    return (["t", "base_x", "base_y", "base_theta", "base_vx", "base_vy", "base_omega"]
            + [f"q{i}" for i in j] + [f"dq{i}" for i in j] + [f"ddq{i}" for i in j] + [f"tau{i}" for i in j]
            + ["ee_x", "ee_y", "min_clearance"] + (TARGET_COLUMNS if target else []))


def trajectory_table(result: CaptureResult) -> np.ndarray:
    """The rows of ``trajectory.csv`` (N, 7 + 4 n + 3 [+ 7 with a target]), SI."""
    tr = result.trajectory
    n = result.scenario.robot.n_joints
    extra = len(TARGET_COLUMNS) if result.target is not None else 0
    if len(tr.t) == 0:
        return np.zeros((0, 10 + 4 * n + extra))
    cols = [tr.t, tr.q[:, :3], tr.v[:, :3], tr.q[:, 3:], tr.v[:, 3:], tr.a[:, 3:], tr.tau, tr.ee[:, :2], tr.min_clearance]
    if result.target is not None:
        cols += [result.target.pose, result.target.grasp, result.target.grasp_velocity]
    return np.column_stack(cols)


def write_csv(result: CaptureResult, path: Path) -> Path:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(csv_columns(result.scenario.robot.n_joints, result.target is not None))
        # tolist(): Python floats, whose repr is the shortest text that reads back exactly.
        w.writerows(map(lambda row: map(repr, row), trajectory_table(result).tolist()))
    return path


def write_summary(result: CaptureResult, path: Path, files: list[str]) -> Path:
    data = result.summary_dict()
    data["files"] = files
    path.write_text(strict_json(data))
    return path


def write_all(result: CaptureResult, out: Path, *, figures: bool = True, gif: bool = True,
              progress: Callable[[str], None] | None = None, figure_options: FigureOptions | None = None,
              ablation: CaptureResult | Future[CaptureResult] | None = None) -> list[Path]:
    """Writes every output of a run into ``out``; figures need a trajectory (status ``exact``),
    the tree and pruned-node figures are written for any status that grew a tree. Figures are
    written with ``figure_options`` (default: the current :func:`freefloat.figure_options`).
    Writers only write: Fig. 23b is drawn when the caller planned the ablation (``ablation``, the
    same scenario and seed with ``whole_arm_checking=False``, :func:`freefloat.capture.plan_ablation`),
    or a future of it (planned in another thread while the figures before Fig. 23b are drawn)."""
    with figure_style.options(figure_options or figure_style.current()):
        return _write_all(result, out, figures=figures, gif=gif, progress=progress, ablation=ablation)


def _write_all(result: CaptureResult, out: Path, *, figures: bool, gif: bool, progress: Callable[[str], None] | None,
               ablation: CaptureResult | Future[CaptureResult] | None) -> list[Path]:
    from freefloat.capture import animation
    from freefloat.capture import plots as cp

    def step(label: str) -> None:
        if progress is not None:
            progress(label)

    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    step("trajectory.csv")
    written.append(write_csv(result, out / "trajectory.csv"))
    if figures and len(result.tree.nodes):
        step("Fig. 11 tree expansion")
        written.append(cp.plot_tree_expansion(result, out / "fig11_tree_expansion.png"))
        step("Fig. 12 flexibility map")
        maps = cp.default_maps(result.scenario)
        written.append(cp.plot_flexibility(result, maps, out / "fig12_flexibility.png"))
        step("Fig. 13 pruned nodes")
        written.append(cp.plot_pruned(result, out / "fig13_pruned.png"))
        step("Fig. 14 manipulability")
        written.append(cp.plot_manipulability(result, maps, out / "fig14_manipulability.png"))
    if figures and result.solved:
        step("Fig. 15 planned path")
        written.append(cp.plot_path(result, out / "fig15_path.png"))
        if cp.optimized(result):
            step("Fig. 16 energy distribution")
            written.append(cp.plot_energy_map(result, out / "fig16_energy_map.png"))
            step("Fig. 17 path after the dynamic layers")
            written.append(cp.plot_dynamic_path(result, out / "fig17_dynamic_path.png"))
        step("Fig. 23a arm snapshots")
        written.append(cp.plot_snapshots(result, out / "fig23a_snapshots.png"))
        if ablation is not None:
            step("Fig. 23b plan without whole-arm checking")
            planned = ablation.result() if isinstance(ablation, Future) else ablation
            written.append(cp.plot_ablation(planned, out / "fig23b_no_whole_arm.png"))
    if gif and result.solved:
        step("capture.gif")
        written.append(animation.write_gif([(result.scenario_name, result)], out / GIF))
    # Each figure's other formats and its caption (figure_style.save) are outputs too.
    written = [f for p in written for f in (figure_style.written_files(p) if p.stem in _FIGURE_STEMS and p.suffix != ".gif" else [p])]
    step("summary.json")
    written.append(write_summary(result, out / "summary.json", [p.name for p in written] + ["summary.json"]))
    return written
