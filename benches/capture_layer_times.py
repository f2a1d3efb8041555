"""Capture time per layer (docs/benchmarks.md, "Capture planning, arms of any length"): plans
each scenario RUNS times with its own seed and prints, per layer of the core's
``CaptureResult.timings_s``, the median and the interquartile range (ms), with the load.

    .venv/bin/python benches/capture_layer_times.py RUNS SCENARIO [SCENARIO ...]
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np

import freefloat as ff

ROOT = Path(__file__).resolve().parent.parent


def main(runs: int, names: list[str]) -> None:
    for name in names:
        times: dict[str, list[float]] = {}
        statuses = set()
        for _ in range(runs):
            res = ff.plan_capture(ROOT / "scenarios" / f"{name}.toml")
            statuses.add(res.status)
            for layer, t in res.timings_s.items():
                times.setdefault(layer, []).append(1e3 * t)
        print(f"\n{name}: {runs} runs, status {sorted(statuses)}, load average {os.getloadavg()[0]:.1f}")
        print("| layer | median (ms) | IQR (ms) |")
        print("|---|---|---|")
        for layer, vals in times.items():
            q1, med, q3 = np.percentile(vals, [25, 50, 75])
            print(f"| {layer} | {med:.1f} | {q1:.1f}–{q3:.1f} |")


if __name__ == "__main__":
    main(int(sys.argv[1]), sys.argv[2:])
