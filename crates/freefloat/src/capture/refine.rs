//! The dynamic stages (corner rounding, energy layer, torque layer, and later ones) behind one
//! small interface: each proposes a plan from the current one; a proposal is kept only when it
//! lowers the executed objective by more than [`MIN_RELATIVE_GAIN`] (docs/decisions.md,
//! "Multi-layer optimization"): a layer optimizes its own model of the motion, which can
//! disagree with the joint spline the robot executes. Each stage leaves a [`StageReport`].

use super::candidate::{keep_better, Candidate, TrackFn};
use super::options::CaptureOptions;
use super::result::{CaptureSummary, Timings};
use crate::error::Result;
use crate::layers::{ArmChecker, KinematicLayer};
use crate::math::Real;
use std::time::Instant;

pub use super::candidate::MIN_RELATIVE_GAIN;
pub use super::result::StageReport;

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
    let (mut after, mut kept_any, mut first) = (Real::NAN, false, true);
    loop {
        let next = stage.propose(inp, best, reports, summary, timings)?;
        let (objective, kept) = keep_better(best, next);
        if first || kept {
            after = objective;
        }
        first = false;
        kept_any |= kept;
        if !stage.again(kept) {
            break;
        }
    }
    reports.push(StageReport {
        name: stage.name().into(),
        objective_before: before,
        objective_after: after,
        kept: kept_any,
        detail: stage.detail(),
        time_s: t.elapsed().as_secs_f64(),
    });
    Ok(())
}
