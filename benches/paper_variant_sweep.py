"""Issue 13: the `paper` variant's layers one at a time and its parameters, on generated capture
problems (never one file): for each setting, on how many problems (both exact and passing the
capture checks) it lowers peak |τ|, ∫‖τ‖² dt and peak |ω0| against `unoptimized`.

    .venv/bin/python benches/paper_variant_sweep.py N [SEED] [SETTING ...]

SETTING names a key of SETTINGS (default: all). Prints one line per setting and writes
out/bench/paper_sweep/SEED_N.json. Not part of `make test` (a benchmark).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from freefloat.capture.planner import plan_capture
from freefloat.compare.capture_bench import JUDGED, lowers_all, row
from freefloat.capture.generator import generate_capture_problems
from freefloat.compare.run import VARIANTS, _paper_overrides

#: Name → plan_capture overrides.
SETTINGS = {
    "unoptimized": VARIANTS["unoptimized"].overrides,
    "paper": VARIANTS["paper"].overrides,
    "paper-hook": VARIANTS["paper-hook"].overrides,
    "paper-hook-eq12": VARIANTS["paper-hook-eq12"].overrides,
    "paper-tree": VARIANTS["paper-tree"].overrides,
    "hook+greedy": _paper_overrides(repulsion=False, manipulability=False),
    "hook+manip+greedy": _paper_overrides(repulsion=False),
    "paper-no-lookahead": {**VARIANTS["paper"].overrides,
                           "optimization": {**VARIANTS["paper"].overrides["optimization"], "greedy_lookahead": False}},
    # The greedy timing alone on the unoptimized tree; `paper` without its J gate, without the
    # timing stage, and with the first eq. 12 weight (0.5).
    "timing-only": {"optimization": {"policy": "greedy", "stages": ["greedy_timing"], "keep_if_better": True}},
    "paper-no-gate": {**VARIANTS["paper"].overrides,
                      "optimization": {**VARIANTS["paper"].overrides["optimization"], "keep_if_better": False}},
    "paper-no-timing": {**VARIANTS["paper"].overrides,
                        "optimization": {**VARIANTS["paper"].overrides["optimization"], "stages": ["greedy_policy"]}},
    "paper-eq12-0.5": {**VARIANTS["paper"].overrides, "clearance": {"repulsion_weight": 0.5}},
    "rounding-only": VARIANTS["rounding-only"].overrides,
    "multi-layer": VARIANTS["multi-layer"].overrides,
}


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    names = sys.argv[3:] or list(SETTINGS)
    if "unoptimized" not in names:
        names = ["unoptimized", *names]
    out = Path("out/bench/paper_sweep")
    problems = generate_capture_problems(n, seed, out_dir=out / f"problems_{seed}_{n}")
    rows = []
    for name in names:
        t0 = time.process_time()
        for p in problems:
            rows.append(row(p, name, plan_capture(p.scenario, **SETTINGS[name])))
        cpu = time.process_time() - t0
        if name == "unoptimized":
            exact = sum(r["status"] == "exact" and r["checks_ok"] for r in rows if r["variant"] == name)
            print(f"{name}: exact and checked {exact}/{n}, cpu {cpu:.1f} s", flush=True)
            continue
        s = lowers_all(rows, name)
        print(f"{name}: lowers all three on {s['lowers_all_three']}/{s['problems_both_exact']} "
              f"({100 * s['lowers_all_three_rate']:.0f} %), each {s['lowers']}, median change % "
              f"{ {k: round(v, 1) for k, v in s['change_pct_median'].items()} }, "
              f"not exact where unoptimized is: {len(s['baseline_exact_but_variant_not'])}, cpu {cpu:.1f} s", flush=True)
    (out / f"{seed}_{n}.json").write_text(json.dumps({"rows": rows, "judged": JUDGED}, indent=1, default=str))


if __name__ == "__main__":
    main()
