"""Runs the capture reproductions of the reliability issue (docs/reliability.md) one by one, each
in its own process with a time limit, and prints what each gives: a status (never a wrong
`exact`), an error class with its message, or a hang/abort. Usage (from the checkout root):

    .venv/bin/python benches/reproduce_reliability.py [--timeout 120]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

CASES: list[tuple[str, str]] = [
    ("rewire_factor 1e8", "ff.plan(ff.World(((0,0),(100,100))),(5,5),(95,95),planner='rrt_star',rewire_factor=1e8,max_iterations=300,time_limit_s=None).status"),
    ("rewire_factor 1e18", "ff.plan(ff.World(((0,0),(100,100))),(5,5),(95,95),planner='rrt_star',rewire_factor=1e18,max_iterations=300,time_limit_s=None).status"),
    ("duration 1e9 s", "cap(time_law={'duration_s':1e9})"),
    ("max EE speed 1e-12", "cap(time_law={'max_ee_speed_m_s':1e-12})"),
    ("ee_step 1e-12", "cap(checker={'ee_step_m':1e-12})"),
    ("duration 1e-9 s", "cap(time_law={'duration_s':1e-9})"),
    ("sample_dt 1e300", "cap(simulation={'sample_dt_s':1e300})"),
    ("max EE speed 1e12", "cap(time_law={'max_ee_speed_m_s':1e12})"),
    ("grasp tolerance 1e-12", "cap(grasp={'tolerance_m':1e-12})"),
    ("tracking tolerance 1 m, cluttered", "cap(tracking={'tolerance_m':1.0}, path='scenarios/capture_cluttered.toml')"),
    ("duration 0.1 s", "cap(time_law={'duration_s':0.1})"),
    ("duration 0.05 s", "cap(time_law={'duration_s':0.05})"),
    ("simulation kp 1e12", "cap(simulation={'kp':1e12})"),
    ("checker delta 1e-12", "cap(checker={'delta_m':1e-12})"),
    ("simulation dt 1e-7", "cap(simulation={'dt_s':1e-7,'sample_dt_s':1e-7})"),
]

PRELUDE = """
import json, sys, freefloat as ff
def cap(path='scenarios/paper_capture.toml', **kw):
    r = ff.plan_capture(path, **kw)
    return f"{r.status}: {(r.message or '')[:160]}"
try:
    print(json.dumps({"result": str(%s)}))
except ff.FreefloatError as e:
    print(json.dumps({"error": type(e).__name__, "message": str(e)[:200]}))
"""


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--timeout", type=float, default=120.0)
    args = ap.parse_args()
    for label, expr in CASES:
        t0 = time.perf_counter()
        try:
            p = subprocess.run([sys.executable, "-c", PRELUDE % expr], capture_output=True, text=True, timeout=args.timeout)
            wall = time.perf_counter() - t0
            if p.returncode != 0:
                out = f"EXIT {p.returncode}: {p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ''}"
            else:
                d = json.loads(p.stdout.strip().splitlines()[-1])
                out = d.get("result") or f"{d['error']}: {d['message']}"
        except subprocess.TimeoutExpired:
            wall, out = args.timeout, "HANG (timeout)"
        print(f"| {label} | {out.replace('|', '/')} | {wall:.1f} s |", flush=True)


if __name__ == "__main__":
    main()
