//! A candidate plan of the capture pipeline: a path with vertex orientations, its tracking, the
//! trajectory the time law makes of it and the executed objective `∫ (w_E T + w_τ ‖τ‖²) dt`
//! measured on that trajectory. The dynamic stages propose candidates; one is kept only when it
//! lowers the objective of the current plan.

use super::options::CaptureOptions;
use super::result::Timings;
use super::timed::{executed_objective, time_tracked, Timed};
use crate::error::Result;
use crate::layers::KinematicLayer;
use crate::math::{Point2, Real};
use crate::layers::tracking::Tracked;
use std::time::Instant;

/// One candidate plan: its path, vertex orientations, tracking, executed trajectory and
/// executed objective.
pub(crate) struct Candidate<'l> {
    pub path: Vec<Point2>,
    pub phis: Vec<Real>,
    pub tracked: Tracked,
    pub timed: Timed<'l>,
    pub objective: Real,
}

/// Tracks a path with vertex orientations; `None` when tracking finds no configuration.
pub(crate) type TrackFn<'a> = dyn Fn(&[Point2], &[Real]) -> Result<Option<Tracked>> + 'a;

/// Times a converged tracking another way than [`score`] (a moving target's moving-end law,
/// moving_stages.rs); `None` when no timing of it passes.
pub(crate) type TimeFn<'a, 'l> = dyn Fn(&Tracked) -> Result<Option<Timed<'l>>> + 'a;

/// Times, samples and scores a converged tracking (time counted in `timings.dynamics`).
pub(crate) fn score<'l>(
    layer: &'l KinematicLayer,
    path: Vec<Point2>,
    phis: Vec<Real>,
    tracked: Tracked,
    options: &CaptureOptions,
    timings: &mut Timings,
) -> Result<Candidate<'l>> {
    let t = Instant::now();
    let timed = time_tracked(layer, &tracked, options)?;
    let o = &options.optimization.torque;
    let objective =
        executed_objective(&layer.robot, &timed.traj, o.weight_energy, o.weight_torque)?;
    timings.dynamics += t.elapsed().as_secs_f64();
    Ok(Candidate {
        path,
        phis,
        tracked,
        timed,
        objective,
    })
}

/// Tracks and scores a candidate path; `None` when its tracking fails or does not converge.
pub(crate) fn candidate<'l>(
    layer: &'l KinematicLayer,
    track: &TrackFn<'_>,
    path: Vec<Point2>,
    phis: Vec<Real>,
    options: &CaptureOptions,
    timings: &mut Timings,
) -> Result<Option<Candidate<'l>>> {
    let t = Instant::now();
    let tracked = track(&path, &phis)?;
    timings.tracking += t.elapsed().as_secs_f64();
    match tracked {
        Some(tracked) if tracked.converged => {
            score(layer, path, phis, tracked, options, timings).map(Some)
        }
        _ => Ok(None),
    }
}

/// Relative decrease of the executed objective a stage must bring to be kept: re-tracking an
/// unchanged profile through the merged path moves J by ~1e-13 relative, which is not a change.
pub const MIN_RELATIVE_GAIN: Real = 1e-9;

/// Keeps `next` when it lowers the objective of `best` by more than [`MIN_RELATIVE_GAIN`];
/// returns (its objective or NaN, kept).
pub(crate) fn keep_better<'l>(best: &mut Candidate<'l>, next: Option<Candidate<'l>>) -> (Real, bool) {
    match next {
        Some(next) if next.objective < best.objective * (1.0 - MIN_RELATIVE_GAIN) => {
            let o = next.objective;
            *best = next;
            (o, true)
        }
        Some(next) => (next.objective, false),
        None => (Real::NAN, false),
    }
}

