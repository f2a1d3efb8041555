"""The planner benchmark (`freefloat bench planners`): seeded runs of every planner on one
scenario, one CSV row per run, a summary (median, interquartile range, success rate), and the
figures (box plots like Fig. 5, trees like Fig. 4, best cost over time).

Runs are sequential so that wall times are not disturbed by each other; seeds are 0..runs-1.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from freefloat.json_output import strict_json
from freefloat.planning import PLANNERS, PlanResult, plan_scenario, shortest_path, shortest_to_goal_region
from freefloat.scenario import Scenario

#: Ablation variants of the improved RRT*: each of the paper's strategies (a)–(c) switched off,
#: so the benchmark shows what each contributes (`freefloat bench planners --ablation`).
VARIANTS: dict[str, tuple[str, dict[str, bool]]] = {
    "improved_rrt_star-no_goal_sampling": ("improved_rrt_star", {"goal_sampling": False}),
    "improved_rrt_star-no_fast_growing": ("improved_rrt_star", {"fast_growing": False}),
    "improved_rrt_star-no_steer_library": ("improved_rrt_star", {"steer_library": False}),
}

#: Planners that keep improving until the time limit.
ANYTIME = ("rrt_star", "improved_rrt_star")


def resolve(label: str) -> tuple[str, dict[str, bool]]:
    """A benchmark label -> (planner name, options). Labels are planner names or VARIANTS keys."""
    if label in VARIANTS:
        return VARIANTS[label]
    if label in PLANNERS:
        return label, {}
    from freefloat.errors import UnknownPlannerError

    raise UnknownPlannerError(f"unknown planner `{label}`; known: {', '.join(list(PLANNERS) + list(VARIANTS))}")


#: CSV columns, in order.
COLUMNS = [
    "planner", "seed", "status", "time", "time_first_solution", "first_solution_length", "iterations",
    "iterations_first_solution", "graph_states", "graph_motions", "path_states", "solution_length",
    "simplified_solution_length", "solution_clearance", "state_validity_checks", "motion_validity_checks",
    "nearest_neighbor_queries", "length_ratio", "first_length_ratio", "cost_at_0.25s", "cost_at_1s",
]

#: The metrics the summary reports.
SUMMARY_METRICS = ["time", "time_first_solution", "solution_length", "length_ratio", "first_length_ratio", "path_states", "graph_states", "cost_at_0.25s", "cost_at_1s"]


def cost_at(trace: np.ndarray, t: float) -> float | None:
    """Best path length (m) reached by time ``t`` (s) in a best-cost trace, None if unsolved."""
    if len(trace) == 0:
        return None
    idx = int(np.searchsorted(trace[:, 0], t, side="right")) - 1
    return float(trace[idx, 2]) if idx >= 0 else None


def run_row(result: PlanResult, shortest: float | None, label: str | None = None, time_limit_s: float | None = None) -> dict[str, Any]:
    """One CSV row (``label`` names ablation variants; default: the planner's name). The
    ``cost_at_<t>`` columns stay empty when the run's ``time_limit_s`` is below ``t``: the run
    never reached that time, so its final cost is not a cost at ``t``."""
    s = result.stats
    row = {k: s.get(k) for k in COLUMNS if k in s}
    row["planner"] = label or result.planner
    row["seed"] = result.seed
    row["status"] = result.status
    row["length_ratio"] = (s["solution_length"] / shortest) if (shortest and result.status == "exact") else None
    fl = s["first_solution_length"]
    row["first_length_ratio"] = fl / shortest if (shortest and fl is not None) else None
    for key, t in (("cost_at_0.25s", 0.25), ("cost_at_1s", 1.0)):
        reached = time_limit_s is None or time_limit_s >= t
        row[key] = cost_at(result.best_cost_trace, t) if reached else None
    return row


def summarize(rows: list[dict[str, Any]], planners: Sequence[str]) -> dict[str, dict[str, Any]]:
    """Per planner: success rate and median / Q1 / Q3 of each metric over successful runs."""
    out: dict[str, dict[str, Any]] = {}
    for p in planners:
        mine = [r for r in rows if r["planner"] == p]
        ok = [r for r in mine if r["status"] == "exact"]
        entry: dict[str, Any] = {"runs": len(mine), "success_rate": len(ok) / len(mine) if mine else 0.0}
        for m in SUMMARY_METRICS:
            vals = np.array([float(r[m]) for r in ok if r.get(m) is not None], dtype=float)
            if len(vals):
                q1, med, q3 = np.percentile(vals, [25, 50, 75])
                entry[m] = {"median": float(med), "q1": float(q1), "q3": float(q3), "iqr": float(q3 - q1), "n": int(len(vals))}
            else:
                entry[m] = None
        out[p] = entry
    return out


def run_benchmark(
    scenario: Scenario,
    runs: int,
    planners: Sequence[str] = PLANNERS,
    time_limit_s: float = 1.0,
    out_dir: str | Path = "out/bench",
    progress: Callable[[str, int], None] | None = None,
    figures: bool = True,
) -> dict[str, Any]:
    """Runs ``runs`` seeds of every planner with a time limit (anytime planners use all of it;
    the others stop at their first solution). Writes ``runs.csv``, ``summary.json`` and the
    figures into ``out_dir`` and returns the summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    world = scenario.world()
    start, goal = scenario.problem.start, scenario.problem.goal
    sp = shortest_path(world, start, goal)
    # Paths may end anywhere in the goal disc: compare with the shortest path into the disc.
    shortest = shortest_to_goal_region(world, start, goal, scenario.problem.goal_tolerance)
    rows: list[dict[str, Any]] = []
    examples: dict[str, PlanResult] = {}
    traces: dict[str, list[np.ndarray]] = {}
    specs = {p: resolve(p) for p in planners}
    for p in planners:
        name, options = specs[p]
        for seed in range(runs):
            res = plan_scenario(scenario, planner=name, seed=seed, time_limit_s=time_limit_s, max_iterations=None, first_solution=False, cost_threshold=None, **options)
            if res.status == "exact" and not world.is_path_valid(res.path):
                from freefloat.errors import PlannerBugError

                raise PlannerBugError(f"{p} seed {seed}: returned path fails the exact check; a freefloat bug, please report")
            rows.append(run_row(res, shortest, p, time_limit_s))
            traces.setdefault(p, []).append(res.best_cost_trace)
            if progress:
                progress(p, seed)
    with open(out / "runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r[k]) for k in COLUMNS})
    summary = {
        "scenario": scenario.name,
        "runs": runs,
        "time_limit_s": time_limit_s,
        "shortest_length": shortest,
        "shortest_length_to_goal_point": sp.length if sp else None,
        "planners": summarize(rows, planners),
    }
    (out / "summary.json").write_text(strict_json(summary))
    if figures:
        from freefloat import plotting

        plotting.plot_boxes(out / "boxplots.png", rows, planners)
        # Trees as in the paper's Fig. 4, seed 0: the anytime planners after 1000 iterations (a
        # 1 s RRT* tree has ~10^5 states and paints the whole world), the others at their first
        # solution.
        for p in planners:
            name, options = specs[p]
            anytime_planner = name in ANYTIME
            examples[p] = plan_scenario(
                scenario,
                planner=name,
                seed=0,
                time_limit_s=None,
                max_iterations=1000 if anytime_planner else 1_000_000,
                first_solution=not anytime_planner,
                cost_threshold=None,
                **options,
            )
        plotting.plot_trees(out / "trees.png", world, examples, start, goal, sp.path if sp else None)
        anytime = {p: traces[p] for p in planners if specs[p][0] in ANYTIME}
        if anytime:
            plotting.plot_best_cost(out / "best_cost.png", anytime, shortest, time_limit_s)
    return summary
