//! The dynamic stages (corner rounding, energy layer, torque layer, and later ones) behind one
//! small interface: each proposes a plan from the current one; a proposal is kept only when it
//! lowers the executed objective by more than [`MIN_RELATIVE_GAIN`] (docs/decisions.md,
//! "Multi-layer optimization"): a layer optimizes its own model of the motion, which can
//! disagree with the joint spline the robot executes. With `optimization.keep_if_better =
//! false` (the paper's order, no gate) every trackable proposal replaces the current plan. Each
//! stage leaves a [`StageReport`] with the executed metrics before and after it and its own
//! model's objective, so a report can say why a stage was rejected and what share of a change it
//! made.

use super::candidate::{candidate, keep_better, Candidate, TimeFn, TrackFn};
use super::options::CaptureOptions;
use super::result::{CaptureSummary, Timings};
use crate::error::Result;
use crate::layers::{ArmChecker, KinematicLayer};
use crate::math::Real;
use std::time::Instant;

pub use super::candidate::MIN_RELATIVE_GAIN;
pub use super::result::{StageMetrics, StageReport};

impl StageMetrics {
    /// Every metric NaN (no plan).
    pub const NAN: StageMetrics = StageMetrics {
        objective: Real::NAN,
        peak_tau_nm: Real::NAN,
        torque_squared_integral_n2m2s: Real::NAN,
        peak_base_omega_rad_s: Real::NAN,
    };

    /// The metrics of `c`.
    pub(crate) fn of(c: &Candidate<'_>) -> StageMetrics {
        let traj = &c.timed.traj;
        let n = if traj.t.is_empty() { 0 } else { traj.tau.len() / traj.t.len() };
        let nv = if traj.t.is_empty() { 0 } else { traj.v.len() / traj.t.len() };
        StageMetrics {
            objective: c.objective,
            peak_tau_nm: traj.tau.iter().fold(0.0, |m: Real, x| m.max(x.abs())),
            torque_squared_integral_n2m2s: super::summary::trapezoid(&traj.t, |i| {
                traj.tau[i * n..(i + 1) * n].iter().map(|x| x * x).sum()
            }),
            peak_base_omega_rad_s: if nv > 2 { super::timed::peak(&traj.v, nv, 2) } else { Real::NAN },
        }
    }
}

/// Everything the dynamic stages need besides the plan.
pub(crate) struct StageInputs<'a, 'l> {
    pub checker: &'a ArmChecker<'l>,
    pub layer: &'l KinematicLayer,
    pub track: &'a TrackFn<'a>,
    pub options: &'a CaptureOptions,
    pub branch: Real,
    /// Distance every body keeps in the torque layer's candidates (m).
    pub threshold: Real,
    /// Distance every body keeps at the tracking's waypoints (m; −∞ without whole-arm checks).
    pub tracking_threshold: Real,
    pub approach_rad: Option<[Real; 2]>,
    pub seed: u64,
    /// A moving target's timing of a proposal (moving_stages.rs: the moving-end law with its
    /// exact checks); `None`: the rest-to-rest law of `capture/timed.rs`.
    pub time: Option<&'a TimeFn<'a, 'l>>,
}

/// `(threshold, tracking_threshold)` of [`StageInputs`]: the checker's body threshold and
/// `d_safe + δ` with whole-arm checking, −∞ (no clearance asked) without.
pub(crate) fn stage_thresholds(options: &CaptureOptions, checker: &ArmChecker<'_>) -> (Real, Real) {
    if options.whole_arm_checking {
        (checker.body_threshold(), options.clearance.d_safe_m + options.checker.delta_m)
    } else {
        (Real::NEG_INFINITY, Real::NEG_INFINITY)
    }
}

/// Tracks and scores a proposal of a dynamic stage: timed by `inp.time` when given (a moving
/// target), else as [`candidate`] does; `None` when its tracking or its timing fails.
pub(crate) fn candidate_of<'l>(
    inp: &StageInputs<'_, 'l>,
    path: Vec<crate::math::Point2>,
    phis: Vec<Real>,
    timings: &mut Timings,
) -> Result<Option<Candidate<'l>>> {
    let Some(time) = inp.time else {
        return candidate(inp.layer, inp.track, path, phis, inp.options, timings);
    };
    let t = Instant::now();
    let tracked = (inp.track)(&path, &phis)?;
    timings.tracking += t.elapsed().as_secs_f64();
    let Some(tracked) = tracked.filter(|t| t.converged) else {
        return Ok(None);
    };
    let t = Instant::now();
    let timed = time(&tracked)?;
    let o = &inp.options.optimization.torque;
    let out = match timed {
        Some(timed) => {
            let objective = super::timed::executed_objective(&inp.layer.robot, &timed.traj, o.weight_energy, o.weight_torque)?;
            Some(Candidate { path, phis, tracked, timed, objective })
        }
        None => None,
    };
    timings.dynamics += t.elapsed().as_secs_f64();
    Ok(out)
}

/// A dynamic stage: proposes a plan from the current one.
pub(crate) trait Refine<'l> {
    /// The stage's name in reports.
    fn name(&self) -> &'static str;
    /// A candidate from `current` (`None`: nothing to propose or nothing trackable);
    /// `earlier` are the reports of the stages before it.
    fn propose(
        &mut self,
        inp: &StageInputs<'_, 'l>,
        current: &Candidate<'l>,
        earlier: &[StageReport],
        summary: &mut CaptureSummary,
        timings: &mut Timings,
    ) -> Result<Option<Candidate<'l>>>;
    /// After a proposal was judged: propose again from the (possibly new) current plan?
    fn again(&mut self, _kept: bool) -> bool {
        false
    }
    /// What the stage did, for its report.
    fn detail(&self) -> String;
    /// Its own model's objective of the plan it started from and of its first proposal (NaN
    /// without a model).
    fn model(&self) -> (Real, Real) {
        (Real::NAN, Real::NAN)
    }
}

/// Runs `stage` on `best` (replaced by each kept proposal) and reports it.
pub(crate) fn run_stage<'l>(
    stage: &mut dyn Refine<'l>,
    inp: &StageInputs<'_, 'l>,
    best: &mut Candidate<'l>,
    reports: &mut Vec<StageReport>,
    summary: &mut CaptureSummary,
    timings: &mut Timings,
) -> Result<()> {
    let t = Instant::now();
    let before = best.objective;
    let metrics_before = StageMetrics::of(best);
    let mut metrics_proposed = StageMetrics::NAN;
    let gate = inp.options.optimization.keep_if_better;
    let (mut after, mut kept_any, mut first) = (Real::NAN, false, true);
    loop {
        let next = stage.propose(inp, best, reports, summary, timings)?;
        if first {
            metrics_proposed = next.as_ref().map_or(StageMetrics::NAN, StageMetrics::of);
        }
        let (objective, kept) = if gate {
            keep_better(best, next)
        } else {
            // The paper's order: no gate, a trackable proposal is the plan from now on.
            match next {
                Some(next) => {
                    let o = next.objective;
                    *best = next;
                    (o, true)
                }
                None => (Real::NAN, false),
            }
        };
        if first || kept {
            after = objective;
        }
        first = false;
        kept_any |= kept;
        if !stage.again(kept) {
            break;
        }
    }
    let (model_before, model_after) = stage.model();
    reports.push(StageReport {
        name: stage.name().into(),
        objective_before: before,
        objective_after: after,
        kept: kept_any,
        detail: stage.detail(),
        time_s: t.elapsed().as_secs_f64(),
        model_before,
        model_after,
        metrics_before,
        metrics_after: StageMetrics::of(best),
        metrics_proposed,
    });
    Ok(())
}
