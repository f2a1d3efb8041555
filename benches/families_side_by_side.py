"""freefloat's planners and OMPL's side by side on the generated world families
(docs/benchmarks.md, "Side by side on the world families, one run"): for each family and world
seeds 0..W-1 it runs

    freefloat generate FAMILY --seed W --out OUT/FAMILY_sW.toml
    freefloat bench planners OUT/FAMILY_sW.toml --planners P --peers ompl --runs R \\
        --time-limit T --max-iterations N --no-figures --out OUT/FAMILY_sW

(every planner interleaved seed by seed inside one process, time- and iteration-limited runs),
then pools the runs of each family: success, and median [Q1, Q3] over the exact runs of the
time to the first solution (the planner's own clock), the first path and the best path at
0.25 s over the exact optimum into the goal disc, and the states. `uptime` is printed before
and after.

    .venv/bin/python benches/families_side_by_side.py [--worlds W] [--runs R] [--time-limit T]
        [--max-iterations N] [--planners P] [--ablation] [--no-peers] [--out DIR]
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

import freefloat as ff

BIN = Path(sys.executable).parent / "freefloat"


def quartiles(values: list[float], digits: int = 4) -> str:
    if not values:
        return "–"
    q1, med, q3 = np.percentile(values, [25, 50, 75])
    return f"{med:.{digits}g} [{q1:.{digits}g}, {q3:.{digits}g}]"


def run(cmd: list[str]) -> None:
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stdout}\n{done.stderr}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--worlds", type=int, default=4)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--time-limit", type=float, default=0.25)
    ap.add_argument("--max-iterations", type=int, default=3000)
    ap.add_argument("--planners", default="rrt_connect,rrt_star,improved_rrt_star")
    ap.add_argument("--ablation", action="store_true")
    ap.add_argument("--no-peers", action="store_true")
    ap.add_argument("--families", default=",".join(ff.FAMILIES))
    ap.add_argument("--out", type=Path, default=Path("out/bench/families_side_by_side"))
    a = ap.parse_args()
    print("uptime before:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())
    a.out.mkdir(parents=True, exist_ok=True)
    pooled: dict[tuple[str, str, str], dict[str, list[float]]] = {}
    for family in a.families.split(","):
        for w in range(a.worlds):
            name = f"{family}_s{w}"
            scen = a.out / f"{name}.toml"
            run([str(BIN), "generate", family, "--seed", str(w), "--out", str(scen), "--force"])
            out = a.out / name
            cmd = [str(BIN), "bench", "planners", str(scen), "--planners", a.planners, "--runs", str(a.runs),
                   "--time-limit", str(a.time_limit), "--max-iterations", str(a.max_iterations), "--no-figures",
                   "--out", str(out), "--force"]
            if a.ablation:
                cmd.append("--ablation")
            if not a.no_peers:
                cmd += ["--peers", "ompl"]
            run(cmd)
            shortest = json.loads((out / "summary.json").read_text())["shortest_length"]
            with open(out / "runs.csv") as f:
                for r in csv.DictReader(f):
                    cell = pooled.setdefault((family, r["limit"], r["planner"]), {k: [] for k in ("ok", "t", "first", "at", "end", "states", "it")})
                    ok = r["status"] == "exact"
                    cell["ok"].append(float(ok))
                    if not ok:
                        continue
                    cell["t"].append(float(r["time_first_solution"]) * 1e3)
                    cell["first"].append(float(r["first_length_ratio"]))
                    cell["end"].append(float(r["length_ratio"]))
                    cell["states"].append(float(r["graph_states"]))
                    if r["iterations_first_solution"]:
                        cell["it"].append(float(r["iterations_first_solution"]))
                    if r["cost_at_0.25s"]:
                        cell["at"].append(float(r["cost_at_0.25s"]) / shortest)
            print(f"done {name}", file=sys.stderr, flush=True)
    print("uptime after:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())
    print()
    for limit in ("time", "iterations"):
        head = f"time limit {a.time_limit} s" if limit == "time" else f"{a.max_iterations} iterations"
        print(f"**{head}**, {a.worlds} worlds × {a.runs} seeds per family; median [Q1, Q3] over the exact runs")
        print()
        print("| family | planner | exact | first solution ms | iterations to first | first / optimum | at 0.25 s / optimum | final / optimum | graph states |")
        print("|---|---|---|---|---|---|---|---|---|")
        for (family, lim, planner), c in pooled.items():
            if lim != limit:
                continue
            print(f"| {family} | {planner} | {np.mean(c['ok']) * 100:.0f} % | {quartiles(c['t'], 3)} | {quartiles(c['it'], 3)} | {quartiles(c['first'])} | "
                  f"{quartiles(c['at']) if limit == 'time' else '–'} | {quartiles(c['end'])} | {quartiles(c['states'], 3)} |")
        print()


if __name__ == "__main__":
    main()
