"""What `ff.plan` adds to a fast plan (docs/benchmarks.md, "Python call overhead"): on
`paper_2d`, the improved RRT* to its first solution (about 0.2–0.3 ms), seeds 0..N-1, each seed
timed three ways back to back: the planner's own clock (`stats["time"]`, growth only), the
native call `_core.plan` (the whole core run: growth, exact re-check, shortcut, clearance, and
the result dict without the tree), and `ff.plan` (the same plus the Python wrapper). Reported:
medians and IQRs over the seeds, of each and of the overhead ratio ff.plan / _core.plan.

    .venv/bin/python benches/plan_call_overhead.py [N]     (N defaults to 400)
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

import freefloat as ff
from freefloat import _core

ROOT = Path(__file__).resolve().parent.parent


def main(n: int) -> None:
    sc = ff.load_scenario(ROOT / "scenarios" / "paper_2d.toml")
    world = sc.world()
    start, goal, tol = sc.problem.start, sc.problem.goal, sc.problem.goal_tolerance
    kw = dict(time_limit_s=None, max_iterations=1_000_000, first_solution=True, goal_tolerance=tol)
    for seed in range(20):  # warm-up
        ff.plan(world, start, goal, seed=seed, **kw)
    core, wrapped, clock = [], [], []
    for seed in range(n):
        t0 = time.perf_counter()
        raw = _core.plan(world._native, start, goal, tol, "improved_rrt_star", seed, {}, None, 1_000_000, True, None)
        t1 = time.perf_counter()
        r = ff.plan(world, start, goal, seed=seed, **kw)
        t2 = time.perf_counter()
        assert r.status == "exact" and raw["stats"]["iterations"] == r.stats["iterations"]
        core.append((t1 - t0) * 1e3)
        wrapped.append((t2 - t1) * 1e3)
        clock.append(r.stats["time"] * 1e3)
    ratio = np.array(wrapped) / np.array(core)

    def q(v: list[float] | np.ndarray) -> str:
        q1, m, q3 = np.percentile(v, [25, 50, 75])
        return f"{m:.4f} [{q1:.4f}, {q3:.4f}]"

    print(f"{n} seeds, improved_rrt_star to the first solution on paper_2d; median [Q1, Q3]")
    print(f"planner clock stats['time'] ms: {q(clock)}")
    print(f"_core.plan wall ms:             {q(core)}")
    print(f"ff.plan wall ms:                {q(wrapped)}")
    print(f"ff.plan / _core.plan:           {q(ratio)}")
    # Fetching the tree afterwards (what a plot pays once).
    r = ff.plan(world, start, goal, seed=0, **kw)
    t0 = time.perf_counter()
    _ = r.tree
    print(f"first access to .tree ({len(r.tree.points)} states): {(time.perf_counter() - t0) * 1e3:.4f} ms")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 400)
