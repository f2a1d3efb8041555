"""Where the time of `freefloat plan scenarios/paper_capture.toml --out DIR` goes once the plan
exists (docs/benchmarks.md, "Figures and GIF"): each figure, the GIF and the Fig. 23b re-plan,
timed `REPEATS` times each; medians and interquartile ranges, with the machine's load.

    .venv/bin/python benches/figure_times.py [REPEATS]     (default 5)
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import freefloat as ff
from freefloat.capture import animation as capture_animation
from freefloat.capture import plots as cp
from freefloat.machine import describe, machine_info

ROOT = Path(__file__).resolve().parent.parent


def main(repeats: int) -> None:
    sc = ff.load_capture_scenario(ROOT / "scenarios" / "paper_capture.toml")
    result = ff.plan_capture(sc)
    out = Path(tempfile.mkdtemp(prefix="figure_times_"))
    maps = cp.default_maps(sc)
    steps = {
        "Fig. 11 tree expansion": lambda: cp.plot_tree_expansion(result, out / "fig11.png"),
        "Fig. 12 flexibility (with its maps)": lambda: cp.plot_flexibility(result, cp.default_maps(sc), out / "fig12.png"),
        "Fig. 13 pruned": lambda: cp.plot_pruned(result, out / "fig13.png"),
        "Fig. 14 manipulability": lambda: cp.plot_manipulability(result, maps, out / "fig14.png"),
        "Fig. 15 path": lambda: cp.plot_path(result, out / "fig15.png"),
        "Fig. 23a snapshots": lambda: cp.plot_snapshots(result, out / "fig23a.png"),
        "Fig. 23b re-plan (plan_capture, whole_arm_checking=False)": lambda: ff.plan_capture(sc, whole_arm_checking=False),
        "GIF (36 frames)": lambda: capture_animation.write_gif([("", result)], out / "capture.gif"),
    }
    print(f"machine: {describe(machine_info())}")
    print("| step | median (ms) | IQR (ms) |")
    print("|---|---|---|")
    total = 0.0
    for label, fn in steps.items():
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn()
            times.append((time.perf_counter() - t0) * 1e3)
        q1, med, q3 = np.percentile(times, [25, 50, 75])
        total += med
        print(f"| {label} | {med:.0f} | {q3 - q1:.0f} |")
    print(f"| sum of medians | {total:.0f} | |")
    print(f"machine after: {describe(machine_info())}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
