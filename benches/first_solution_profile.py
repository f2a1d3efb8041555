"""Where the improved RRT*'s time to the first solution goes (docs/benchmarks.md, "Where the
time to the first solution goes"): per family, world seeds 0..W-1, the planner run to its first
solution with the defaults and with tightening off (then the first solution is the two-tree
phase's raw path), interleaved world by world. Reported medians: time (the planner's clock),
iterations, motion checks and nearest-neighbour queries, and the checks and time that
tightening adds.

    .venv/bin/python benches/first_solution_profile.py [W]      (W defaults to 10)
"""

from __future__ import annotations

import sys

import numpy as np

import freefloat as ff


def main(worlds: int) -> None:
    print("| family | variant | first solution ms | iterations | motion checks | nearest queries | first / optimum |")
    print("|---|---|---|---|---|---|---|")
    for family in ff.FAMILIES:
        cells: dict[str, dict[str, list[float]]] = {}
        for w in range(worlds):
            g = ff.generate_world(family, seed=w)
            sc, world = g.scenario, g.world()
            opt = ff.shortest_to_goal_region(world, sc.problem.start, sc.problem.goal, sc.problem.goal_tolerance)
            for label, options in (("default", {}), ("tighten off", {"tighten": False})):
                r = ff.plan_scenario(sc, planner="improved_rrt_star", seed=w, time_limit_s=None, max_iterations=200_000, first_solution=True, **options)
                if r.status != "exact":
                    continue
                s = r.stats
                c = cells.setdefault(label, {k: [] for k in ("t", "it", "mc", "nn", "ratio")})
                c["t"].append(s["time"] * 1e3)
                c["it"].append(s["iterations"])
                c["mc"].append(s["motion_validity_checks"])
                c["nn"].append(s["nearest_neighbor_queries"])
                c["ratio"].append(s["solution_length"] / opt)
        for label, c in cells.items():
            med = {k: float(np.median(v)) for k, v in c.items()}
            print(f"| {family} | {label} | {med['t']:.3g} | {med['it']:.0f} | {med['mc']:.0f} | {med['nn']:.0f} | {med['ratio']:.4f} |")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 10)
