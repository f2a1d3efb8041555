//! The time law stage: the converged tracking timed on the end-effector arc length
//! (`time_law.kind`, [`crate::trajectory::time_law`]), sampled at `simulation.sample_dt_s` with
//! the free-floating inverse-dynamics torques, and scored by the executed objective
//! `∫ (w_E T + w_τ ‖τ‖²) dt` ([`crate::capture::timed`]). Its output is the first candidate
//! plan; the dynamic stages start from it.

use super::tracking::TrackedPath;
use crate::capture::candidate::{score, Candidate};
use crate::capture::context::Context;
use crate::capture::options::CaptureOptions;
use crate::capture::outcome::Outcome;
use crate::capture::result::Timings;
use crate::error::Result;

/// Times and scores the tracked path. A timing whose sample or step count exceeds the bounds of
/// [`crate::capture::timed`] is an input error (it names the timing key), not an outcome.
pub(crate) fn time<'c>(
    ctx: &'c Context,
    options: &CaptureOptions,
    tracked: TrackedPath,
    timings: &mut Timings,
) -> Result<Outcome<Candidate<'c>>> {
    let TrackedPath {
        path,
        phis,
        tracked,
    } = tracked;
    score(&ctx.prep.layer, path, phis, tracked, options, timings).map(Outcome::Done)
}
