"""How robust the multi-layer gains are across planner seeds (docs/benchmarks.md, "Multi-layer
optimization"): for each shipped capture scenario and seeds 0..N-1, plan without optimization,
with the greedy and with the DP policy, and count in how many runs each policy lowers peak |τ|
(largest joint), ∫‖τ‖² dt and peak |ω0| against the unoptimized plan of the same seed.

    .venv/bin/python benches/compare_seeds.py [N]     (run by `make bench`; N defaults to 6)
"""

from __future__ import annotations

import collections
import sys
from pathlib import Path

import freefloat as ff

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ("paper_capture", "capture_base_fixed", "capture_cluttered")


def metrics(res: ff.CaptureResult) -> tuple[float, float, float]:
    s = res.summary
    return max(s["peak_tau_nm"]), s["torque_squared_integral_n2m2s"], s["peak_base_omega_rad_s"]


def main(n_seeds: int) -> None:
    counts: collections.Counter[tuple[str, str]] = collections.Counter()
    print("| scenario | seed | unoptimized τ / ∫τ² / ω0 | greedy | dp |")
    print("|---|---|---|---|---|")
    for name in SCENARIOS:
        sc = ff.load_capture_scenario(ROOT / "scenarios" / f"{name}.toml")
        for seed in range(n_seeds):
            runs = {p: ff.plan_capture(sc, optimization={"policy": p}, planner={"seed": seed}) for p in ("none", "greedy", "dp")}
            if runs["none"].status != "exact":
                print(f"| {name} | {seed} | {runs['none'].status} | – | – |")
                continue
            base = metrics(runs["none"])
            cells = []
            for policy in ("greedy", "dp"):
                r = runs[policy]
                if r.status != "exact":
                    counts[(policy, r.status)] += 1
                    cells.append(r.status)
                    continue
                m = metrics(r)
                lower = sum(a < b for a, b in zip(m, base))
                counts[(policy, f"{lower}/3 lower")] += 1
                cells.append(f"{m[0]:.2f} / {m[1]:.2f} / {m[2]:.4f} ({lower}/3 lower)")
            print(f"| {name} | {seed} | {base[0]:.2f} / {base[1]:.2f} / {base[2]:.4f} | {cells[0]} | {cells[1]} |")
    print()
    for policy in ("greedy", "dp"):
        print(policy + ": " + ", ".join(f"{k[1]}: {v}" for k, v in sorted(counts.items()) if k[0] == policy))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 6)
