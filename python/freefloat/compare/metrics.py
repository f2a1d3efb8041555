"""The metrics of ``freefloat compare`` (docs/compare.md): what each variant's motion costs
(joint rates, accelerations, torques, base disturbance, path, clearance, goal error, time per
layer), and the verdict of a candidate variant against a baseline.

The values are the core's own summary of each plan (``CaptureResult.summary``, the numbers of
``summary.json``; integrals and RMS values by the trapezoid rule on the output samples,
RMS x = sqrt(∫ x² dt / T)), laid out one row per joint; only the length of the sampled
end-effector trajectory, which the summary does not carry, is computed here.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

if TYPE_CHECKING:
    from freefloat.capture.planner import CaptureResult

Direction = Literal["lower", "higher"] | None

#: Optional summary keys of the core that are passed through as metrics when present
#: (objective values of the energy and torque layers; lower is better).
SUMMARY_OBJECTIVES = ("torque_objective", "greedy_objective")
#: Their row labels, each defined where it is shown (docs/capture-outputs.md, summary.json).
OBJECTIVE_LABELS = {
    "torque_objective": "torque-layer model objective Σ_j (w_E T_j + w_τ‖τ_j‖²) Δt_j at the waypoints, its first choice",
    "greedy_objective": "greedy-policy model objective: the same model, the greedy choice (policy dp only, for comparison)",
}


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
        Metric("executed_objective", "executed objective J = ∫(w_E T + w_τ‖τ‖²) dt", "–", "lower"),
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
    rows += [Metric(k, OBJECTIVE_LABELS.get(k, k.replace("_", " ")), "–", "lower") for k in objective_keys]
    # Layer times are informational: the optimizing layers cost time by design.
    rows += [Metric(f"time_{k}_s", f"time: {k}", "s", None) for k in timing_keys]
    return rows


#: Per-joint summary lists and the row names they fill: (symbol, unit suffix, peak key, RMS key).
_PER_JOINT = (
    ("dq", "rad_s", "peak_joint_rate_rad_s", "rms_joint_rate_rad_s"),
    ("ddq", "rad_s2", "peak_joint_acc_rad_s2", "rms_joint_acc_rad_s2"),
    ("tau", "nm", "peak_tau_nm", "rms_tau_nm"),
)

#: Summary scalars taken as they are: (metric key, summary key).
_SCALARS = (
    ("tau_sq_integral_n2m2s", "torque_squared_integral_n2m2s"),
    ("executed_objective", "executed_objective"),
    ("peak_base_omega_rad_s", "peak_base_omega_rad_s"),
    ("peak_base_speed_m_s", "peak_base_speed_m_s"),
    ("base_displacement_m", "base_displacement_m"),
    ("planned_path_length_m", "path_length_m"),
    ("min_clearance_m", "min_clearance_m"),
    ("goal_error_m", "goal_error_m"),
    ("sim_goal_error_m", "sim_goal_error_m"),
    ("duration_s", "duration_s"),
)


def variant_metrics(result: CaptureResult) -> dict[str, float]:
    """Every metric of one run. The motion metrics are NaN unless the status is ``exact`` (a
    failed plan has no motion to judge); the layer times are kept, they were measured."""
    out: dict[str, float] = {}
    if result.solved and len(result.trajectory.t):
        s = result.summary
        for sym, suffix, peak_key, rms_key in _PER_JOINT:
            for j, (peak, rms) in enumerate(zip(s[peak_key], s[rms_key]), start=1):
                out[f"peak_{sym}{j}_{suffix}"] = _number(peak)
                out[f"rms_{sym}{j}_{suffix}"] = _number(rms)
        out.update({key: _number(s.get(source)) for key, source in _SCALARS})
        out["base_attitude_change_rad"] = abs(_number(s.get("base_attitude_change_rad")))
        ee = result.trajectory.ee
        out["ee_path_length_m"] = float(np.sum(np.linalg.norm(np.diff(ee, axis=0), axis=1)))
        for key in SUMMARY_OBJECTIVES:
            if key in s:
                out[key] = _number(s[key])
    out.update({f"time_{k}_s": float(v) for k, v in result.timings_s.items()})
    return out


#: The dynamic stages in pipeline order: (stage report name, label).
STAGES = (
    ("corner_rounding", "corner rounding"),
    ("energy_layer", "energy layer"),
    ("torque_layer", "torque layer"),
    ("greedy_policy", "greedy policy (eqs. 15-16)"),
    ("greedy_timing", "greedy timing (eqs. 15-16, speed per waypoint)"),
)


def _rel(a: float, b: float) -> str:
    return f"{100.0 * (b - a) / abs(a):+.1f} %" if a != 0 and math.isfinite(a) and math.isfinite(b) else "n/a"


@dataclasses.dataclass(frozen=True)
class StageDecision:
    """What one dynamic stage of an optimizing variant did (the core's stage report)."""

    stage: str
    label: str
    objective_before: float
    """Executed objective of the plan the stage started from."""
    objective: float
    """Executed objective of the stage's plan (NaN: it produced none, e.g. nothing to move)."""
    kept: bool
    detail: str
    """Moves, rounds: what the stage changed, in words."""
    model_before: float = math.nan
    """The stage's own model's objective of the plan it started from (NaN: no model)."""
    model_after: float = math.nan
    """Its own model's objective of its (first) choice."""
    gated: bool = True
    """The keep-if-better gate applied (false: the paper's order, every plan kept)."""

    @property
    def verdict(self) -> str:
        if self.kept:
            if not self.gated and math.isfinite(self.objective) and self.objective > self.objective_before:
                return "kept (no gate; raised the objective)"
            return "kept"
        if not math.isfinite(self.objective):
            return "no candidate"
        return "not kept (raised the objective)" if self.objective > self.objective_before else "not kept (no gain)"

    @property
    def reason(self) -> str:
        """Why the stage's plan was (not) kept, from its numbers: its own model's objective
        against the executed one."""
        executed = f"executed objective {self.objective_before:.4g} → {self.objective:.4g} ({_rel(self.objective_before, self.objective)})"
        has_model = math.isfinite(self.model_before) and math.isfinite(self.model_after)
        model = (f"its own model {self.model_before:.4g} → {self.model_after:.4g} ({_rel(self.model_before, self.model_after)})"
                 if has_model else "")
        if not math.isfinite(self.objective):
            if has_model and self.model_after >= self.model_before:
                return f"no candidate: {model}, its choice was no better than no change on its own model"
            return f"no candidate ({self.detail})"
        if self.kept and self.objective <= self.objective_before:
            return executed + (f"; {model}" if model else "")
        if self.kept:
            return f"kept without a gate although it raised the {executed}" + (f"; {model}" if model else "")
        if not has_model and math.isfinite(self.model_after):
            return (f"{executed}; its own model scored its choice {self.model_after:.4g} but gives the plan it started "
                    f"from no finite objective ({self.model_before:.4g}), so it could not compare the two")
        if not has_model:
            return f"{executed}; the stage has no model of its own (it changes the path geometry only)"
        if self.model_after >= self.model_before:
            return f"{model}: its choice was already worse than no change on its own model (a myopic choice); {executed}"
        return (f"{model} predicted a gain, but the {executed}: its model and the executed spline disagree by "
                f"{100.0 * ((self.objective / self.objective_before) - (self.model_after / self.model_before)):.1f} points")


def stage_decisions(result: CaptureResult, gated: bool = True) -> list[StageDecision]:
    """The dynamic stages of one plan in order (the core's stage reports, ``result.stages``),
    empty for policy ``none`` or without a plan. With the gate each stage's plan is kept only
    when it lowers the executed objective (docs/decisions.md)."""
    if not result.solved:
        return []
    labels = dict(STAGES)
    return [StageDecision(r["name"], labels.get(r["name"], r["name"].replace("_", " ")), _number(r["objective_before"]),
                          _number(r["objective_after"]), bool(r["kept"]), str(r["detail"]),
                          _number(r.get("model_before")), _number(r.get("model_after")), gated) for r in result.stages]


def _number(x: Any) -> float:
    try:
        return float(x) if x is not None else math.nan
    except (TypeError, ValueError):
        return math.nan


#: The noise band of a verdict, percent: a change smaller than this (relative to the larger of the
#: two values) is "unchanged", neither improved nor worse (docs/decisions.md).
NOISE_BAND_PCT = 1.0


@dataclasses.dataclass(frozen=True)
class Change:
    """A candidate's value against the baseline's for one metric."""

    baseline: float
    candidate: float
    change_pct: float
    """100 (candidate − baseline) / |baseline|; NaN when the baseline is 0 or a value is missing."""
    improved: bool | None
    """True when better in the metric's direction by more than the noise band; False when not
    (worse, or unchanged: within the band); None when it cannot be judged (missing value or an
    informational metric)."""
    unchanged: bool = False
    """True when the change is within the noise band (then ``improved`` is False)."""

    @property
    def verdict(self) -> str:
        if self.improved is None:
            return "n/a"
        if self.unchanged:
            return "unchanged"
        return "improved" if self.improved else "NOT improved"

    @property
    def worse(self) -> bool:
        """Worse in the metric's direction by more than the noise band."""
        return self.improved is False and not self.unchanged


def change(metric: Metric, baseline: float, candidate: float, band_pct: float = NOISE_BAND_PCT) -> Change:
    """The verdict of ``candidate`` against ``baseline`` for ``metric``: a difference within
    ``band_pct`` % of the larger magnitude is unchanged (equal values are unchanged, not improved)."""
    pct = 100.0 * (candidate - baseline) / abs(baseline) if baseline != 0 and math.isfinite(baseline) else math.nan
    if metric.direction is None or not (math.isfinite(baseline) and math.isfinite(candidate)):
        return Change(baseline, candidate, pct, None)
    if abs(candidate - baseline) <= band_pct / 100.0 * max(abs(baseline), abs(candidate)):
        return Change(baseline, candidate, pct, False, unchanged=True)
    better = candidate < baseline if metric.direction == "lower" else candidate > baseline
    return Change(baseline, candidate, pct, bool(better))
