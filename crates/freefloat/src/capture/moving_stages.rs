//! The multi-layer stages on a moving target's plan (issue 14: "the multi-layer stages apply
//! unchanged"). The stages are the fixed-grasp pipeline's own (corner rounding, energy layer,
//! torque layer, greedy policy, greedy timing: `optimization.policy` and `optimization.stages`);
//! what changes is how a proposal is timed and judged. A proposal is timed by the moving-end law
//! that ends at the grasp point's velocity at the capture time `T` (the plan's own law: the same
//! `T`, first leg and end-speed rule, [`super::moving_plan`]), and it is a candidate only when
//! that trajectory keeps the joint rate limits and passes the exact checks against the fixed
//! obstacles and the target's obstacles where they are at each sample's time; the keep-if-better
//! gate then compares executed objectives `∫ (w_E T + w_τ ‖τ‖²) dt` (the rest phases add
//! nothing: at rest both terms are 0). The torque layer reads the waypoints' times from the
//! plan's law. The stages' own models keep their simplifications (the energy layer weights the
//! path by the rest-to-rest speed shape; the trees' and corner arcs' clearance is the target
//! frozen at `T`); the executed, exactly checked trajectory decides. Greedy timing does not
//! apply: its warp keeps the law's duration with both ends at rest, and a moving end would have
//! to keep `ṡ(T)` too (it reports "no proposal" with the reason).

use super::attempt::{corner_radius, refiners};
use super::candidate::{Candidate, TimeFn, TrackFn};
use super::options::{CaptureOptions, StageKind};
use super::refine::{run_stage, stage_thresholds, StageInputs};
use super::result::{CapturePlan, Timings};
use crate::error::Result;
use crate::layers::{ArmChecker, KinematicLayer};
use crate::math::Real;

/// Runs the dynamic stages of `options` on `first` (the plan as timed by the moving-end law) and
/// returns the best candidate; the stage reports go into `plan`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn refine_moving<'l>(
    options: &CaptureOptions,
    checker: &ArmChecker<'l>,
    layer: &'l KinematicLayer,
    branch: Real,
    approach: [Real; 2],
    track: &TrackFn<'_>,
    time: &TimeFn<'_, 'l>,
    first: Candidate<'l>,
    seed: u64,
    plan: &mut CapturePlan,
    timings: &mut Timings,
) -> Result<Candidate<'l>> {
    let mut best = first;
    // The moving-target plan tracks on one elbow branch (no switch).
    let mut stages = refiners(options, &best, false);
    if stages.is_empty() {
        return Ok(best);
    }
    if options.optimization.stage_kinds().contains(&StageKind::CornerRounding) {
        plan.summary.corner_radius_m = corner_radius(options);
    }
    let (threshold, tracking_threshold) = stage_thresholds(options, checker);
    let inputs = StageInputs {
        checker,
        layer,
        track,
        options,
        branch,
        threshold,
        tracking_threshold,
        approach_rad: Some(approach),
        seed,
        time: Some(time),
    };
    for stage in stages.iter_mut() {
        run_stage(stage.as_mut(), &inputs, &mut best, &mut plan.stages, &mut plan.summary, timings)?;
    }
    Ok(best)
}
