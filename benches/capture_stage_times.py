"""Capture time per stage and `freefloat compare` before/after growing the tree once (issue 10;
docs/benchmarks.md, "Capture as stages"). Prints markdown tables with the load.

    .venv/bin/python benches/capture_stage_times.py stages RUNS SCENARIO [SCENARIO ...]
    .venv/bin/python benches/capture_stage_times.py compare RUNS SCENARIO

``stages``: runs each scenario stage by stage (``ff.CaptureProblem``: grow, track, time, each
dynamic stage of the policy, finish) RUNS times and prints the wall time of each call (median,
IQR). ``compare``: plans every compare variant on the scenario's seed RUNS times both ways:
one ``ff.plan_capture`` per variant (what ``compare`` did before) and ``plan_variants`` (one tree
per attempt, what it does now), checks that both give the same plans and prints the wall times.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

import freefloat as ff
from freefloat.capture.stages import plan_variants
from freefloat.compare import VARIANTS

ROOT = Path(__file__).resolve().parent.parent


def _row(label: str, vals: list[float]) -> str:
    q1, med, q3 = np.percentile(vals, [25, 50, 75])
    return f"| {label} | {med:.1f} | {q1:.1f}–{q3:.1f} |"


def stages(runs: int, names: list[str], policy: str) -> None:
    for name in names:
        times: dict[str, list[float]] = {}
        statuses = set()
        loads = []
        for _ in range(runs):
            p = ff.CaptureProblem(ROOT / "scenarios" / f"{name}.toml", optimization={"policy": policy})
            calls = [("grow", p.grow), ("track", p.track), ("time", p.time)]
            calls += [(s, lambda s=s: p.refine(s)) for s in p.dynamic_stages]
            calls += [("finish (final check, simulation, retries)", p.finish)]
            for label, call in calls:
                t0 = time.perf_counter()
                out = call()
                times.setdefault(label, []).append(1e3 * (time.perf_counter() - t0))
            statuses.add(out.status)
            loads.append(os.getloadavg()[0])
        print(f"\n{name}, policy {policy}: {runs} runs, status {sorted(statuses)}, "
              f"load average {min(loads):.1f}–{max(loads):.1f}")
        print("| stage | median (ms) | IQR (ms) |\n|---|---|---|")
        for label, vals in times.items():
            print(_row(label, vals))
        print(_row("**total**", list(np.sum(list(times.values()), axis=0))))


def compare(runs: int, name: str) -> None:
    path = ROOT / "scenarios" / f"{name}.toml"
    before, after, loads = [], [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        separate = [ff.plan_capture(path, **v.overrides) for v in VARIANTS.values()]
        before.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        shared = [r for r, _ in plan_variants(path, [v.overrides for v in VARIANTS.values()])]
        after.append(time.perf_counter() - t0)
        loads.append(os.getloadavg()[0])
        for a, b in zip(separate, shared):
            assert a.status == b.status and a.summary["executed_objective"] == b.summary["executed_objective"], (a, b)
    print(f"\n{name}: the {len(VARIANTS)} compare variants, {runs} runs each way, same plans both ways, "
          f"load average {min(loads):.1f}–{max(loads):.1f}")
    print("| planning | median (s) | IQR (s) |\n|---|---|---|")
    for label, vals in (("one plan_capture per variant (before)", before), ("one tree per attempt (after)", after)):
        q1, med, q3 = np.percentile(vals, [25, 50, 75])
        print(f"| {label} | {med:.2f} | {q1:.2f}–{q3:.2f} |")


if __name__ == "__main__":
    kind, n = sys.argv[1], int(sys.argv[2])
    if kind == "stages":
        for policy in ("none", "greedy"):
            stages(n, sys.argv[3:], policy)
    else:
        compare(n, sys.argv[3])
