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
              ablation: CaptureResult | Future[CaptureResult] | Callable[[], CaptureResult] | None = None,
              workers: int = 1) -> list[Path]:
    """Writes every output of a run into ``out``; figures need a trajectory (status ``exact``),
    the tree and pruned-node figures are written for any status that grew a tree. Figures are
    written with ``figure_options`` (default: the current :func:`freefloat.figure_options`).
    Writers only write: Fig. 23b is drawn when the caller planned the ablation (``ablation``, the
    same scenario and seed with ``whole_arm_checking=False``, :func:`freefloat.capture.plan_ablation`),
    or a future of it (planned in another thread while the figures before Fig. 23b are drawn),
    or a function that plans it (called where Fig. 23b is drawn).

    ``workers > 1`` draws the figures, the GIF and the CSV in that many forked processes at once
    (:mod:`freefloat._parallel`; the same files as in series). A future ``ablation`` is then
    awaited before the processes start (a forked child cannot wait for its parent's thread):
    pass the function instead, as ``freefloat plan`` does."""
    opts = figure_options or figure_style.current()
    if workers > 1 and isinstance(ablation, Future):
        ablation = ablation.result()
    with figure_style.options(opts):
        return _write_all(result, out, figures=figures, gif=gif, progress=progress, ablation=ablation, workers=workers)


#: Rough CPU seconds of each output on paper_capture (docs/benchmarks.md, "Session 7: speed"):
#: the parallel writer starts the costliest first.
_COST = {"csv": 0.15, "fig11": 0.55, "fig12": 0.35, "fig13": 0.3, "fig14": 0.65, "fig15": 0.2, "fig16": 0.4,
         "fig17": 0.35, "fig23a": 0.2, "fig23b": 0.5, "gif": 0.4}


def _write_all(result: CaptureResult, out: Path, *, figures: bool, gif: bool, progress: Callable[[str], None] | None,
               ablation: CaptureResult | Future[CaptureResult] | Callable[[], CaptureResult] | None,
               workers: int) -> list[Path]:
    from freefloat import _parallel
    from freefloat.capture import animation
    from freefloat.capture import plots as cp

    out.mkdir(parents=True, exist_ok=True)
    # (label, cost key, job): each job writes one output and returns its path.
    jobs: list[tuple[str, str, Callable[[], Path]]] = [("trajectory.csv", "csv", lambda: write_csv(result, out / "trajectory.csv"))]
    if figures and len(result.tree.nodes):
        # The maps of Figs. 12 and 14, computed once before the jobs share them.
        maps = cp.default_maps(result.scenario)
        jobs += [
            ("Fig. 11 tree expansion", "fig11", lambda: cp.plot_tree_expansion(result, out / "fig11_tree_expansion.png")),
            ("Fig. 12 flexibility map", "fig12", lambda: cp.plot_flexibility(result, maps, out / "fig12_flexibility.png")),
            ("Fig. 13 pruned nodes", "fig13", lambda: cp.plot_pruned(result, out / "fig13_pruned.png")),
            ("Fig. 14 manipulability", "fig14", lambda: cp.plot_manipulability(result, maps, out / "fig14_manipulability.png")),
        ]
    if figures and result.solved:
        jobs.append(("Fig. 15 planned path", "fig15", lambda: cp.plot_path(result, out / "fig15_path.png")))
        if cp.optimized(result):
            jobs += [
                ("Fig. 16 energy distribution", "fig16", lambda: cp.plot_energy_map(result, out / "fig16_energy_map.png")),
                ("Fig. 17 path after the dynamic layers", "fig17", lambda: cp.plot_dynamic_path(result, out / "fig17_dynamic_path.png")),
            ]
        jobs.append(("Fig. 23a arm snapshots", "fig23a", lambda: cp.plot_snapshots(result, out / "fig23a_snapshots.png")))
        if ablation is not None:
            def fig23b() -> Path:
                planned = ablation.result() if isinstance(ablation, Future) else ablation() if callable(ablation) else ablation
                return cp.plot_ablation(planned, out / "fig23b_no_whole_arm.png")

            jobs.append(("Fig. 23b plan without whole-arm checking", "fig23b", fig23b))
    if gif and result.solved:
        jobs.append(("capture.gif", "gif", lambda: animation.write_gif([(result.scenario_name, result)], out / GIF)))
    if workers > 1 and len(jobs) > 1:
        figure_style.pyplot()  # imported once here, inherited by every worker
    labels = [label for label, _, _ in jobs]
    if progress is not None:
        progress(labels[0])
    written: list[Path] = []
    # A worker draws under the figure options of this call, as a job run here does.
    opts = figure_style.current()

    def styled(job: Callable[[], Path]) -> Callable[[], Path]:
        def run() -> Path:
            with figure_style.options(opts):
                return job()
        return run

    results = _parallel.run_ordered([styled(job) for _, _, job in jobs], workers, costs=[_COST[key] for _, key, _ in jobs])
    for i, path in enumerate(results):
        written.append(path)
        if progress is not None and i + 1 < len(labels):
            progress(labels[i + 1])
    # Each figure's other formats and its caption (figure_style.save) are outputs too.
    written = [f for p in written for f in (figure_style.written_files(p) if p.stem in _FIGURE_STEMS and p.suffix != ".gif" else [p])]
    if progress is not None:
        progress("summary.json")
    written.append(write_summary(result, out / "summary.json", [p.name for p in written] + ["summary.json"]))
    return written
