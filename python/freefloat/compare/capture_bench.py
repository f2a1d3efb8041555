"""The capture benchmark (``freefloat bench capture``, issue 12): plan every generated problem
(:mod:`freefloat.capture.generator`) with every asked variant at default options, check every
result exactly, and summarize.

Per problem × variant one CSV row (:data:`COLUMNS`); the summary has the rate of ``exact`` with
its 95 % Wilson score interval, time percentiles per stage and the failures grouped by the stage
and reason that stopped them. The checks of an ``exact`` plan, independent of the status the
planner gave: the final end effector within the grasp tolerance, every trajectory sample at
least ``d_safe`` from every obstacle by the core's exact distances (``check_trajectory``), the
joint limits, and the open-loop replay of the written torques (the core's simulation, pure
feed-forward) within :data:`OPEN_LOOP_BOUND_M` of the grasp. Problems run one after the other so
that times are not disturbed by each other.
"""

from __future__ import annotations

import csv
import json
import math
import re
import time
from collections import Counter
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from freefloat.capture.planner import LAYERS, STOPPING_STAGE, CaptureResult, plan_capture
from freefloat.capture.generator import DEFAULT_ROBOT, GeneratedProblem, generate_capture_problems
from freefloat.compare.run import VARIANTS, parse_variants

#: Open-loop replay bound of every exact plan (m): the issue's 1 mm.
OPEN_LOOP_BOUND_M = 1e-3
#: Default variants of the benchmark.
DEFAULT_VARIANTS = ("unoptimized",)

COLUMNS = (["problem", "variant", "status", "checks_ok", "attempts", "iterations"] + [f"time_{k}_s" for k in (*LAYERS, "total")] + ["cpu_s"]
           + ["goal_error_m", "open_loop_goal_error_m", "min_clearance_m", "n_violations", "peak_tau_nm", "tau_squared_integral_n2m2s",
              "peak_base_omega_rad_s", "path_length_m", "duration_s", "stage", "reason", "message", "grasp_orientations_start_branch", "file"])


def wilson_interval(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """The 95 % Wilson score interval of a binomial proportion (``z`` the normal quantile)."""
    if n == 0:
        return (math.nan, math.nan)
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, centre - half), min(1.0, centre + half))


def _num(x: Any) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return math.nan
    return v


def stopping_stage(result: CaptureResult) -> tuple[str, str]:
    """(stage, reason) that stopped a plan that is not exact: the status's stage, and the
    bracketed prune reason of the message or its first clause."""
    stage = STOPPING_STAGE.get(result.status) or ""
    msg = result.message or ""
    m = re.search(r"\[([a-z_]+)\]", msg)
    # Numbers (iterations, seconds, attempts) differ between problems; the words group them.
    reason = m.group(1) if m else (re.sub(r"-?\d[\d.e-]*", "N", msg.split(":")[0].split(";")[0]).strip()[:80] if msg else result.status)
    return stage, reason


def check_exact(result: CaptureResult) -> tuple[bool, float, int]:
    """The independent checks of a plan (module documentation): (all passed, min signed
    clearance in m, number of violating samples)."""
    sc = result.scenario
    traj = result.trajectory
    if len(traj.t) == 0:
        return False, math.nan, 0
    check = sc.check_trajectory(traj.q)
    d_safe = sc.spec()["clearance"].get("d_safe_m", 0.05)
    tol = sc.spec()["grasp"].get("tolerance_m", 1e-3)
    violations = len({c["sample"] for c in check.collisions})
    # A moving target (issue 14): the grasp point where it is at the capture, the end-effector
    # velocity relative to it (the core's EE Jacobian) and the clearance to the target's
    # obstacles at each row's time (the core's moving check, in trajectory.min_clearance).
    goal = float(np.linalg.norm(traj.ee[-1] - result.capture_grasp_point))
    clearance = float(np.min(check.min_clearance))
    moving_ok = True
    if result.target is not None and sc.file.target is not None and sc.file.target.moving:
        clearance = min(clearance, float(np.min(traj.min_clearance)))
        tol_v = sc.file.target.velocity_tolerance_m_s or 1e-3
        moving_ok = (_num(result.summary.get("capture_relative_speed_m_s")) <= tol_v
                     and _num(result.summary.get("sim_capture_relative_speed_m_s")) <= tol_v)
    open_loop = _num(result.summary.get("sim_goal_error_m"))
    ok = (violations == 0 and check.joint_limits_ok and clearance >= d_safe and goal <= tol
          and open_loop <= OPEN_LOOP_BOUND_M and moving_ok)
    return ok, clearance, violations


def row(problem: GeneratedProblem, variant: str, result: CaptureResult) -> dict[str, Any]:
    """One CSV row (see :data:`COLUMNS`)."""
    s = result.summary
    out: dict[str, Any] = {"problem": problem.name, "variant": variant, "status": result.status,
                           "attempts": s.get("attempts"), "iterations": s.get("iterations"),
                           "file": str(problem.path) if problem.path else "",
                           "grasp_orientations_start_branch": problem.reach.get("at_predicted_start_branch")}
    for k in (*LAYERS, "total"):
        out[f"time_{k}_s"] = result.timings_s.get(k)
    if result.solved:
        ok, clearance, violations = check_exact(result)
        tau = result.trajectory.tau
        out.update(checks_ok=ok, goal_error_m=s.get("goal_error_m"), open_loop_goal_error_m=s.get("sim_goal_error_m"),
                   min_clearance_m=clearance, n_violations=violations, peak_tau_nm=float(np.max(np.abs(tau))) if tau.size else None,
                   tau_squared_integral_n2m2s=s.get("torque_squared_integral_n2m2s"), peak_base_omega_rad_s=s.get("peak_base_omega_rad_s"),
                   path_length_m=s.get("path_length_m"), duration_s=s.get("duration_s"), stage="", reason="", message="")
    else:
        stage, reason = stopping_stage(result)
        out.update(checks_ok=False, stage=stage, reason=reason, message=result.message or "",
                   min_clearance_m=s.get("min_clearance_m"), n_violations=s.get("n_violations", len(result.collisions)))
    return out


def _percentiles(values: Sequence[float]) -> dict[str, float | None]:
    v = np.asarray([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    if v.size == 0:
        return {"p5": None, "p25": None, "median": None, "p75": None, "p95": None, "max": None}
    q = np.percentile(v, [5, 25, 50, 75, 95])
    return {"p5": float(q[0]), "p25": float(q[1]), "median": float(q[2]), "p75": float(q[3]), "p95": float(q[4]), "max": float(v.max())}


def summarize(rows: list[dict[str, Any]], variants: Sequence[str]) -> dict[str, Any]:
    """Per variant: exact count and rate with its Wilson interval, exact plans passing every
    check, time percentiles per stage, open-loop error percentiles, failures by stage and reason."""
    out: dict[str, Any] = {}
    for v in variants:
        rs = [r for r in rows if r["variant"] == v]
        exact = [r for r in rs if r["status"] == "exact"]
        lo, hi = wilson_interval(len(exact), len(rs))
        failures = Counter(f"{r['status']} / {r['stage']} / {r['reason']}" for r in rs if r["status"] != "exact")
        out[v] = {
            "problems": len(rs),
            "exact": len(exact),
            "exact_rate": len(exact) / len(rs) if rs else math.nan,
            "exact_rate_wilson95": [lo, hi],
            "exact_passing_checks": sum(1 for r in exact if r["checks_ok"]),
            # The rate among the problems whose grasp has a clear configuration on the start's
            # elbow branch (the others need a branch switch), for the record.
            "problems_reachable_on_start_branch": len(same := [r for r in rs if (r["grasp_orientations_start_branch"] or 0) > 0]),
            "exact_on_start_branch_reachable": sum(1 for r in same if r["status"] == "exact"),
            "exact_failing_checks": [r["problem"] for r in exact if not r["checks_ok"]],
            "time_s": {k: _percentiles([_num(r[f"time_{k}_s"]) for r in rs]) for k in (*LAYERS, "total")},
            "cpu_s": _percentiles([_num(r.get("cpu_s")) for r in rs]),
            "open_loop_goal_error_m": _percentiles([_num(r["open_loop_goal_error_m"]) for r in exact]),
            "min_clearance_m": _percentiles([_num(r["min_clearance_m"]) for r in exact]),
            "attempts": dict(Counter(str(r["attempts"]) for r in rs)),
            "failures": dict(failures.most_common()),
            "failed_problems": {r["problem"]: f"{r['status']}: {r['message']}" for r in rs if r["status"] != "exact"},
        }
        if v != BASELINE and BASELINE in variants:
            out[v]["against_unoptimized"] = lowers_all(rows, v)
    return out


#: The variant the others are judged against, and the three metrics of issue 13.
BASELINE = "unoptimized"
JUDGED = ("peak_tau_nm", "tau_squared_integral_n2m2s", "peak_base_omega_rad_s")


def lowers_all(rows: list[dict[str, Any]], variant: str) -> dict[str, Any]:
    """On the problems where both ``variant`` and the baseline are exact and pass the checks:
    how often ``variant`` lowers each of :data:`JUDGED` and all three at once, and the misses."""
    base = {r["problem"]: r for r in rows if r["variant"] == BASELINE and r["status"] == "exact" and r["checks_ok"]}
    mine = {r["problem"]: r for r in rows if r["variant"] == variant}
    both = [p for p in base if p in mine and mine[p]["status"] == "exact" and mine[p]["checks_ok"]]
    lower = {k: [p for p in both if _num(mine[p][k]) < _num(base[p][k])] for k in JUDGED}
    all_three = [p for p in both if all(p in lower[k] for k in JUDGED)]
    return {
        "problems_both_exact": len(both),
        "baseline_exact_but_variant_not": sorted(p for p in base if p not in both),
        "lowers": {k: len(v) for k, v in lower.items()},
        "lowers_all_three": len(all_three),
        "lowers_all_three_rate": len(all_three) / len(both) if both else math.nan,
        "misses": {p: [k for k in JUDGED if p not in lower[k]] for p in both if p not in all_three},
        "change_pct_median": {k: _median([100 * (_num(mine[p][k]) - _num(base[p][k])) / _num(base[p][k]) for p in both
                                          if _num(base[p][k]) != 0]) for k in JUDGED},
    }


def _median(x: list[float]) -> float:
    v = [a for a in x if math.isfinite(a)]
    return float(np.median(v)) if v else math.nan


def run(n: int, seed: int, out_dir: Path, robot: str | Path = DEFAULT_ROBOT, variants: str | Sequence[str] = DEFAULT_VARIANTS,
        progress: Callable[[int, int, str], None] | None = None, time_limit_s: float | None = None,
        moving_max_spin_deg_s: float | None = None) -> dict[str, Any]:
    """Generates ``n`` problems into ``out_dir/problems``, plans each with each variant,
    writes ``out_dir/results.csv`` and ``out_dir/summary.json``; returns the summary.
    ``progress(done, total, label)`` is called before each plan. With ``moving_max_spin_deg_s``
    the problems have a moving target spinning up to that rate
    (:mod:`freefloat.capture.moving_generator`)."""
    names = parse_variants(variants)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if moving_max_spin_deg_s is not None:
        from freefloat.capture.moving_generator import generate_moving_capture_problems

        problems = generate_moving_capture_problems(n, seed, robot, out_dir / "problems", max_spin_rad_s=math.radians(moving_max_spin_deg_s))
    else:
        problems = generate_capture_problems(n, seed, robot, out_dir / "problems")
    rows: list[dict[str, Any]] = []
    total = len(problems) * len(names)
    with open(out_dir / "results.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        w.writeheader()
        for i, p in enumerate(problems):
            for j, v in enumerate(names):
                if progress:
                    progress(i * len(names) + j, total, f"{p.name} {v}")
                overrides = dict(VARIANTS[v].overrides)
                if time_limit_s is not None:
                    # Only when asked (a loaded machine): the planner's wall-clock limit per attempt.
                    overrides["planner"] = {**overrides.get("planner", {}), "time_limit_s": time_limit_s}
                # CPU seconds of the plan besides the core's wall-clock stage times: on a shared,
                # loaded machine the wall times measure the load, the CPU time the planner.
                cpu = time.process_time()
                result = plan_capture(p.scenario, **overrides)
                cpu = time.process_time() - cpu
                r = row(p, v, result)
                r["cpu_s"] = cpu
                rows.append(r)
                w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in COLUMNS})
                fh.flush()
    limit = f" --time-limit {time_limit_s}" if time_limit_s is not None else ""
    limit += f" --moving {moving_max_spin_deg_s}" if moving_max_spin_deg_s is not None else ""
    summary = {"command": f"freefloat bench capture --problems {n} --seed {seed} --robot {robot} --variants {','.join(names)}{limit}",
               "robot": str(robot), "seed": seed, "variants": list(names), "open_loop_bound_m": OPEN_LOOP_BOUND_M,
               "results": summarize(rows, names)}
    (out_dir / "summary.json").write_text(json.dumps(_finite(summary), indent=2) + "\n", encoding="utf-8")
    if progress:
        progress(total, total, "done")
    return summary


def _finite(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_finite(v) for v in x]
    return x
