//! The time law stage: the converged tracking timed on the end-effector arc length
//! (`time_law.kind`, [`crate::trajectory::time_law`]), sampled at `simulation.sample_dt_s` with
//! the free-floating inverse-dynamics torques, and scored by the executed objective
//! `∫ (w_E T + w_τ ‖τ‖²) dt` ([`crate::capture::timed`]). Its output is the first candidate
//! plan; the dynamic stages start from it.

use super::tracking::{record_waypoints, TrackedPath};
use crate::capture::candidate::{score, Candidate};
use crate::capture::context::Context;
use crate::capture::options::CaptureOptions;
use crate::capture::outcome::Outcome;
use crate::capture::result::{CapturePlan, CaptureStatus, Timings};
use crate::capture::timed::duration_rates_over_limits;
use crate::error::Result;

/// Times and scores the tracked path. A timing whose sample or step count exceeds the bounds of
/// [`crate::capture::timed`] is an input error (it names the timing key), not an outcome. A
/// given duration that makes the joint rates exceed their limits stops the capture
/// (`limits_violated`, the rates recorded into `plan`) before the inverse dynamics
/// ([`crate::capture::timed::duration_rates_over_limits`]).
pub(crate) fn time<'c>(
    ctx: &'c Context,
    options: &CaptureOptions,
    tracked: TrackedPath,
    attempt: usize,
    plan: &mut CapturePlan,
    timings: &mut Timings,
) -> Result<Outcome<Candidate<'c>>> {
    let TrackedPath {
        path,
        phis,
        tracked,
    } = tracked;
    let layer = &ctx.prep.layer;
    if let Some((peaks, duration)) = duration_rates_over_limits(layer, &tracked, options)? {
        let robot = &layer.robot;
        let limit = |k: usize| robot.joint_body(k).velocity_limit;
        let over: Vec<String> = peaks
            .iter()
            .enumerate()
            .filter(|(k, p)| !(**p <= limit(*k) * (1.0 + 1e-9)))
            .map(|(k, p)| format!("joint {} {:.4e} rad/s (limit {})", k + 1, p, limit(k)))
            .collect();
        plan.summary.path_length_m = crate::planning::path_length(&path);
        plan.ee_path = path;
        record_waypoints(plan, layer, &tracked);
        plan.summary.peak_joint_rate_rad_s = peaks;
        plan.summary.duration_s = duration;
        plan.summary.joint_rate_limits_ok = false;
        return Ok(Outcome::stop(
            CaptureStatus::LimitsViolated,
            format!(
                "the trajectory breaks the limits: {} with time_law.duration_s = {duration:.3e} \
                 s (a given duration is not stretched; the dynamics were not evaluated; attempt \
                 {})",
                over.join(", "),
                attempt + 1
            ),
        ));
    }
    score(layer, path, phis, tracked, options, timings).map(Outcome::Done)
}
