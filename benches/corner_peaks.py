"""Issue 13: where the peaks of the unoptimized plans are. For each generated problem planned
`unoptimized` (exact), the time of the peak |τ| (largest joint) and of the peak |ω0|, and how far
(s) each is from the moment the end effector passes a vertex (a corner) of its path. Prints the
fraction of plans whose peak lies within WINDOW of a corner and the share of the time within
WINDOW of a corner (what a peak placed at random would hit).

    .venv/bin/python benches/corner_peaks.py N [SEED] [WINDOW_S]
"""

from __future__ import annotations

import sys

import numpy as np

from freefloat.capture.planner import plan_capture
from freefloat.capture.generator import generate_capture_problems
from freefloat.compare.run import VARIANTS


def corner_times(result) -> np.ndarray:
    """Times the executed end effector is nearest to each interior vertex of the path."""
    ee, t = result.trajectory.ee, result.trajectory.t
    path = np.asarray(result.ee_path)
    return np.array([t[int(np.argmin(np.linalg.norm(ee - v, axis=1)))] for v in path[1:-1]])


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    window = float(sys.argv[3]) if len(sys.argv) > 3 else 0.5
    tau_hits = omega_hits = plans = 0
    covered = []
    for p in generate_capture_problems(n, seed, out_dir="out/bench/corner_peaks/problems"):
        r = plan_capture(p.scenario, **VARIANTS["unoptimized"].overrides)
        if r.status != "exact":
            continue
        tr = r.trajectory
        corners = corner_times(r)
        if corners.size == 0:
            continue
        plans += 1
        t_tau = tr.t[int(np.argmax(np.max(np.abs(tr.tau), axis=1)))]
        t_omega = tr.t[int(np.argmax(np.abs(tr.v[:, 2])))]
        d_tau = float(np.min(np.abs(corners - t_tau)))
        d_omega = float(np.min(np.abs(corners - t_omega)))
        tau_hits += d_tau <= window
        omega_hits += d_omega <= window
        near = np.min(np.abs(tr.t[:, None] - corners[None, :]), axis=1) <= window
        covered.append(float(np.mean(near)))
        print(f"{p.name}: {corners.size} corners, peak |tau| {d_tau:.2f} s from one, peak |w0| {d_omega:.2f} s", flush=True)
    print(f"plans with corners: {plans}; peak |tau| within {window} s of a corner: {tau_hits}; peak |w0|: {omega_hits}; "
          f"time within {window} s of a corner: median {100 * np.median(covered):.0f} %")


if __name__ == "__main__":
    main()
