"""The metrics of ``freefloat compare`` (docs/compare.md): what each variant's motion costs
(joint rates, accelerations, torques, base disturbance, path, clearance, goal error, time per
layer), computed from the arrays of a :class:`~freefloat.CaptureResult` with vectorized numpy,
and the verdict of a candidate variant against a baseline.

Integrals and RMS values use the trapezoid rule on the trajectory's own time stamps, so they do
not depend on the sample rate being uniform: RMS x = sqrt(∫ x² dt / T).
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

if TYPE_CHECKING:
    from freefloat.capture import CaptureResult

Direction = Literal["lower", "higher"] | None

#: Optional summary keys of the core that are passed through as metrics when present
#: (objective values of the energy and torque layers; lower is better).
SUMMARY_OBJECTIVES = ("torque_objective", "greedy_objective")


@dataclasses.dataclass(frozen=True)
class Metric:
    """One row of the metrics table."""

    key: str
    """Column/row key in metrics.csv and metrics.json (unit suffix as in summary.json)."""
    label: str
    unit: str
    direction: Direction
    """``lower`` / ``higher``: which way is better (gets a verdict); ``None``: informational."""


def metric_specs(n_joints: int, timing_keys: list[str], objective_keys: list[str]) -> list[Metric]:
    """The rows of the table, in order, for an arm of ``n_joints`` joints; ``timing_keys`` are
    the keys of ``timings_s`` seen in any variant, ``objective_keys`` the summary objectives seen."""
    rows: list[Metric] = []
    for sym, name, unit in (("dq", "|q̇|", "rad/s"), ("ddq", "|q̈|", "rad/s²"), ("tau", "|τ|", "N m")):
        suffix = {"dq": "rad_s", "ddq": "rad_s2", "tau": "nm"}[sym]
        for stat in ("peak", "rms"):
            for j in range(1, n_joints + 1):
                rows.append(Metric(f"{stat}_{sym}{j}_{suffix}", f"{stat} {name} joint {j}", unit, "lower"))
    rows += [
        Metric("tau_sq_integral_n2m2s", "∫‖τ‖² dt", "N² m² s", "lower"),
        Metric("peak_base_omega_rad_s", "peak base angular speed |ω0|", "rad/s", "lower"),
        Metric("peak_base_speed_m_s", "peak base linear speed ‖v0‖", "m/s", "lower"),
        Metric("base_attitude_change_rad", "base attitude change |θ0(T) − θ0(0)|", "rad", "lower"),
        Metric("base_displacement_m", "base displacement ‖x0(T) − x0(0)‖", "m", "lower"),
        Metric("ee_path_length_m", "end-effector path length (trajectory)", "m", "lower"),
        Metric("planned_path_length_m", "end-effector path length (planned)", "m", "lower"),
        Metric("min_clearance_m", "minimum clearance", "m", "higher"),
        Metric("goal_error_m", "goal error (trajectory)", "m", "lower"),
        Metric("sim_goal_error_m", "goal error (simulation)", "m", "lower"),
        Metric("duration_s", "duration", "s", None),
    ]
    rows += [Metric(k, k.replace("_", " "), "–", "lower") for k in objective_keys]
    # Layer times are informational: the optimizing layers cost time by design.
    rows += [Metric(f"time_{k}_s", f"time: {k}", "s", None) for k in timing_keys]
    return rows


def trapezoid(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    """∫ y dt over ``t`` (N,) for ``y`` (N,) or (N, k), trapezoid rule (numpy's own is named
    differently in numpy 1.x and 2.x)."""
    dt = np.diff(t)
    mid = 0.5 * (y[1:] + y[:-1])
    return np.tensordot(dt, mid, axes=(0, 0))


def _rms(x: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Time RMS of each column of ``x`` (N, k) over ``t`` (N,), trapezoid rule."""
    span = float(t[-1] - t[0])
    if span <= 0:
        return np.sqrt(np.mean(x * x, axis=0))
    return np.sqrt(trapezoid(x * x, t) / span)


def motion_metrics(t: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray, tau: np.ndarray, ee: np.ndarray,
                   clearance: np.ndarray, grasp: np.ndarray) -> dict[str, float]:
    """Metrics of one sampled planar motion: ``t`` (N,) s; ``q`` (N, 3 + n) = [x0, y0, θ0, q…];
    ``v``, ``a`` (N, 3 + n) their rates; ``tau`` (N, n) N m; ``ee`` (N, 2) and ``grasp`` (2,)
    inertial m; ``clearance`` (N,) m."""
    n = tau.shape[1]
    out: dict[str, float] = {}
    for sym, suffix, x in (("dq", "rad_s", v[:, 3:]), ("ddq", "rad_s2", a[:, 3:]), ("tau", "nm", tau)):
        peak, rms = np.max(np.abs(x), axis=0), _rms(x, t)
        for j in range(n):
            out[f"peak_{sym}{j + 1}_{suffix}"] = float(peak[j])
            out[f"rms_{sym}{j + 1}_{suffix}"] = float(rms[j])
    out["tau_sq_integral_n2m2s"] = float(trapezoid(np.sum(tau * tau, axis=1), t))
    out["peak_base_omega_rad_s"] = float(np.max(np.abs(v[:, 2])))
    out["peak_base_speed_m_s"] = float(np.max(np.linalg.norm(v[:, :2], axis=1)))
    out["base_attitude_change_rad"] = float(abs(q[-1, 2] - q[0, 2]))
    out["base_displacement_m"] = float(np.linalg.norm(q[-1, :2] - q[0, :2]))
    out["ee_path_length_m"] = float(np.sum(np.linalg.norm(np.diff(ee, axis=0), axis=1)))
    out["min_clearance_m"] = float(np.min(clearance))
    out["goal_error_m"] = float(np.linalg.norm(ee[-1] - grasp))
    out["duration_s"] = float(t[-1] - t[0])
    return out


def variant_metrics(result: CaptureResult) -> dict[str, float]:
    """Every metric of one run. The motion metrics are NaN unless the status is ``exact`` (a
    failed plan has no motion to judge); the layer times are kept, they were measured."""
    out: dict[str, float] = {}
    if result.solved and len(result.trajectory.t):
        tr = result.trajectory
        out.update(motion_metrics(tr.t, tr.q, tr.v, tr.a, tr.tau, tr.ee, tr.min_clearance, result.scenario.grasp_point))
        sim = result.simulation.ee
        out["sim_goal_error_m"] = float(np.linalg.norm(sim[-1] - result.scenario.grasp_point)) if len(sim) else math.nan
        out["planned_path_length_m"] = _number(result.summary.get("path_length_m"))
        for key in SUMMARY_OBJECTIVES:
            if key in result.summary:
                out[key] = _number(result.summary[key])
    out.update({f"time_{k}_s": float(v) for k, v in result.timings_s.items()})
    return out


def _number(x: Any) -> float:
    try:
        return float(x) if x is not None else math.nan
    except (TypeError, ValueError):
        return math.nan


@dataclasses.dataclass(frozen=True)
class Change:
    """A candidate's value against the baseline's for one metric."""

    baseline: float
    candidate: float
    change_pct: float
    """100 (candidate − baseline) / |baseline|; NaN when the baseline is 0 or a value is missing."""
    improved: bool | None
    """True when strictly better in the metric's direction; None when it cannot be judged
    (missing value or an informational metric)."""

    @property
    def verdict(self) -> str:
        if self.improved is None:
            return "n/a"
        return "improved" if self.improved else "NOT improved"


def change(metric: Metric, baseline: float, candidate: float) -> Change:
    """The verdict of ``candidate`` against ``baseline`` for ``metric`` (equal is not improved)."""
    pct = 100.0 * (candidate - baseline) / abs(baseline) if baseline != 0 and math.isfinite(baseline) else math.nan
    if metric.direction is None or not (math.isfinite(baseline) and math.isfinite(candidate)):
        return Change(baseline, candidate, pct, None)
    better = candidate < baseline if metric.direction == "lower" else candidate > baseline
    return Change(baseline, candidate, pct, bool(better))
