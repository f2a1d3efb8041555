"""The planners side by side on generated world families (docs/benchmarks.md, "Planners on
world families"): for each family and world seeds 0..W-1, every planner runs once per world
(interleaved: world by world, planner by planner, so machine load hits them alike) with a
0.25 s limit on its own clock. Reported per family: median and IQR of the time to the first
solution, of the first path's length over the exact optimum into the goal region
(`shortest_to_goal_region`, visibility graph), and of the best length at 0.25 s over the
optimum; success rate. Every exact path is re-checked with the exact segment test.

    .venv/bin/python benches/planner_families.py [W] [--ablation] [--limit S]   (W: 10, S: 0.25)
"""

from __future__ import annotations

import statistics
import sys
from typing import Any

import numpy as np

import freefloat as ff
from freefloat.planning.bench import cost_at

PLANNERS: dict[str, tuple[str, dict[str, Any]]] = {
    "improved_rrt_star": ("improved_rrt_star", {}),
    "paper improved_rrt_star": ("improved_rrt_star", {"adaptive_goal_bias": False, "informed": False, "prune": False, "adaptive_sigma": False}),
    "rrt_star": ("rrt_star", {}),
    "rrt_connect": ("rrt_connect", {}),
}

#: Each strategy of the improved RRT* switched off in turn (the rest at the defaults).
ABLATION: dict[str, tuple[str, dict[str, Any]]] = {
    f"improved −{key}": ("improved_rrt_star", {key: False})
    for key in ("goal_sampling", "fast_growing", "steer_library", "adaptive_goal_bias", "informed", "prune", "adaptive_sigma")
}

#: Time limit per run (s); `--limit S` overrides it. The length "at 0.25 s" is read from the
#: best-cost trace.
LIMIT_S = 0.25


def quartiles(values: list[float]) -> str:
    if not values:
        return "–"
    q1, med, q3 = np.percentile(values, [25, 50, 75])
    return f"{med:.4g} [{q1:.4g}, {q3:.4g}]"


def main(worlds: int, ablation: bool, limit_s: float) -> None:
    planners = dict(PLANNERS, **(ABLATION if ablation else {}))
    rows: dict[tuple[str, str], dict[str, list[float]]] = {}
    for family in ff.FAMILIES:
        for w in range(worlds):
            g = ff.generate_world(family, seed=w)
            world = g.world()
            sc = g.scenario
            optimum = ff.shortest_to_goal_region(world, sc.problem.start, sc.problem.goal, sc.problem.goal_tolerance)
            assert optimum is not None, g.name
            for label, (name, options) in planners.items():
                r = ff.plan_scenario(sc, planner=name, seed=w, time_limit_s=limit_s, max_iterations=None, **options)
                cell = rows.setdefault((family, label), {"t": [], "it": [], "first": [], "at": [], "end": [], "ok": []})
                cell["ok"].append(float(r.status == "exact"))
                if r.status != "exact":
                    continue
                if not world.is_path_valid(r.path):
                    raise AssertionError(f"{label} on {g.name}: path fails the exact check")
                s = r.stats
                cell["t"].append(s["time_first_solution"] * 1e3)
                cell["it"].append(float(s["iterations_first_solution"]))
                cell["end"].append(s["solution_length"] / optimum)
                cell["first"].append(s["first_solution_length"] / optimum)
                best = cost_at(r.best_cost_trace, 0.25) if limit_s >= 0.25 else None
                if best is not None:
                    cell["at"].append(best / optimum)
    print(f"{worlds} worlds per family, 1 run per world and planner, limit {limit_s} s; median [Q1, Q3] over solved runs")
    print()
    print(f"| family | planner | solved | first solution ms | iterations to first | first length / optimum | length at 0.25 s / optimum | length at {limit_s} s / optimum |")
    print("|---|---|---|---|---|---|---|---|")
    for (family, label), c in rows.items():
        solved = f"{statistics.mean(c['ok']) * 100:.0f} %"
        print(f"| {family} | {label} | {solved} | {quartiles(c['t'])} | {quartiles(c['it'])} | {quartiles(c['first'])} | {quartiles(c['at'])} | {quartiles(c['end'])} |")


if __name__ == "__main__":
    argv = sys.argv[1:]
    limit = float(argv[argv.index("--limit") + 1]) if "--limit" in argv else LIMIT_S
    args = [a for i, a in enumerate(argv) if not a.startswith("--") and (i == 0 or argv[i - 1] != "--limit")]
    main(int(args[0]) if args else 10, "--ablation" in argv, limit)
