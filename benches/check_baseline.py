"""Checks that this build plans the shipped capture scenarios as a stored baseline does: for every
(scenario, seed, compare variant) the same status, and executed objective, goal error and
simulated goal error equal to 1e-9 relative (issue 10: refactors must not change plans).

Usage: .venv/bin/python benches/check_baseline.py BASELINE.json [OUT.json]
BASELINE.json: rows as written by the baseline script (scenario, seed_arg, variant, status,
executed_objective, goal_error_m, sim_goal_error_m, n_samples). Exit 1 when any row differs.
"""

from __future__ import annotations

import json
import math
import sys
import time

import freefloat as ff
from freefloat.compare.run import VARIANTS

KEYS = ("executed_objective", "goal_error_m", "sim_goal_error_m")


def same(a: object, b: object, rel: float = 1e-9) -> bool:
    if a is None or b is None:
        return a is b
    x, y = float(a), float(b)  # type: ignore[arg-type]
    if math.isnan(x) or math.isnan(y):
        return math.isnan(x) and math.isnan(y)
    return abs(x - y) <= rel * max(abs(x), abs(y), 1e-300)


def main() -> int:
    base = json.load(open(sys.argv[1]))
    rows, bad = [], 0
    t0 = time.perf_counter()
    for b in base:
        r = ff.plan_capture(f"scenarios/{b['scenario']}.toml", seed=b["seed_arg"], **VARIANTS[b["variant"]].overrides)
        s = r.summary
        row = {"scenario": b["scenario"], "seed_arg": b["seed_arg"], "variant": b["variant"], "status": r.status,
               **{k: s.get(k) for k in KEYS}, "n_samples": int(len(r.trajectory.t))}
        rows.append(row)
        diff = [k for k in KEYS if not same(row[k], b[k])]
        if row["status"] != b["status"]:
            diff.insert(0, "status")
        if row["n_samples"] != b["n_samples"]:
            diff.append("n_samples")
        bad += bool(diff)
        print(f"{'DIFF ' + ','.join(diff) if diff else 'same'}: {b['scenario']} seed={b['seed_arg']} {b['variant']}: "
              f"{row['status']} J={row['executed_objective']} (baseline {b['status']} J={b['executed_objective']})", flush=True)
    if len(sys.argv) > 2:
        json.dump(rows, open(sys.argv[2], "w"), indent=1)
    print(f"{len(base) - bad}/{len(base)} plans as the baseline ({time.perf_counter() - t0:.0f} s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
