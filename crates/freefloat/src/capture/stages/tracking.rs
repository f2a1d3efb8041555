//! Free-floating tracking of the tree's path ([`crate::layers::tracking`], the method of
//! `tracking.method`): joint waypoints every `tracking.waypoint_spacing_m` with the base pose the
//! motion produces. Without the dynamic stages the path's corners are rounded first when
//! `tracking.corner_radius_m` asks for it (with them, rounding is a dynamic stage).

use super::corner_rounding::round_path_corners;
use super::tree_growth::Grown;
use crate::capture::candidate::TrackFn;
use crate::capture::context::Context;
use crate::capture::options::{CaptureOptions, OptimizationPolicy};
use crate::capture::outcome::{Outcome, Stop};
use crate::capture::result::{CapturePlan, CaptureStatus, Timings};
use crate::error::Result;
use crate::layers::tracking::{charts_like, track_vertices, Tracked, WaypointClearance};
use crate::layers::KinematicLayer;
use crate::math::{Point2, Real};
use std::time::Instant;

/// The tracking stage's output: the path it tracked (corners rounded when asked), its vertex
/// orientations and the converged tracking.
pub(crate) struct TrackedPath {
    pub path: Vec<Point2>,
    pub phis: Vec<Real>,
    pub tracked: Tracked,
}

/// The tracking every stage uses (bodies keep `d_safe + δ` at every waypoint with whole-arm
/// checking, at least `d_safe` where no configuration keeps `d_safe + δ`), each vertex in the
/// chart of the grown path's vertex nearest to it ([`charts_like`]: the grown path's own
/// vertices switch branch where the tree did).
pub(crate) fn tracker<'a>(
    ctx: &'a Context,
    options: &'a CaptureOptions,
    grown: &'a Grown<'_>,
) -> impl Fn(&[Point2], &[Real]) -> Result<Option<Tracked>> + 'a {
    move |path: &[Point2], phis: &[Real]| {
        track_vertices(
            &ctx.prep.layer,
            path,
            phis,
            &charts_like(path, &grown.path, &grown.charts),
            &ctx.prep.q_start,
            ctx.prep.theta_start,
            options.whole_arm_checking.then_some(WaypointClearance {
                preferred_m: options.clearance.d_safe_m + options.checker.delta_m,
                least_m: options.clearance.d_safe_m,
            }),
            ctx.problem.grasp.approach_rad,
            &options.tracking,
        )
    }
}

/// Tracks the grown path of attempt `attempt` (0-based) into `plan` (path, waypoints on failure).
pub(crate) fn track_path(
    ctx: &Context,
    options: &CaptureOptions,
    grown: &Grown<'_>,
    attempt: usize,
    plan: &mut CapturePlan,
    timings: &mut Timings,
) -> Result<Outcome<TrackedPath>> {
    let (path, phis) = (grown.path.clone(), grown.phis.clone());
    // Without the dynamic layers the corners are rounded only when asked for; with them,
    // rounding is one of the dynamic stages (stages/corner_rounding.rs).
    let (path, phis) = if options.optimization.policy != OptimizationPolicy::None {
        (path, phis)
    } else {
        let radius = options.tracking.corner_radius_m.unwrap_or(0.0);
        plan.summary.corner_radius_m = radius;
        round_path_corners(&grown.checker, path, phis, radius)
    };
    let track_fn: &TrackFn<'_> = &tracker(ctx, options, grown);
    let t_track = Instant::now();
    let tracked = if path.len() >= 2 {
        track_fn(&path, &phis)?
    } else {
        None
    };
    timings.tracking += t_track.elapsed().as_secs_f64();
    let Some(tracked) = tracked else {
        plan.ee_path = path.clone();
        if path.len() >= 2 {
            return Ok(Outcome::Stop(Stop::retry(
                CaptureStatus::TrackingFailed,
                format!(
                    "tracking: a waypoint has no inverse-kinematics solution inside the joint \
                     limits at the base pose the motion produces (attempt {})",
                    attempt + 1
                ),
            )));
        }
        let g = &ctx.problem.grasp;
        return Ok(Outcome::stop(
            CaptureStatus::AlreadyAtGoal,
            format!(
                "the end effector starts {:.3e} m from the grasp point, within grasp.tolerance_m \
                 = {} m: there is no motion to plan",
                (ctx.start_pose.ee - g.point).norm(),
                g.tolerance_m
            ),
        ));
    };
    if !tracked.converged {
        plan.ee_path = path.clone();
        record_waypoints(plan, &ctx.prep.layer, &tracked);
        // Another seed gives another path: retry while attempts are left.
        return Ok(Outcome::Stop(Stop::retry(
            CaptureStatus::TrackingFailed,
            format!(
                "tracking did not bring every waypoint within {} m (worst {:.3e} m after {} \
                 passes, attempt {})",
                options.tracking.tolerance_m,
                plan.summary.max_waypoint_error_m,
                tracked.iterations,
                attempt + 1
            ),
        )));
    }
    Ok(Outcome::Done(TrackedPath {
        path,
        phis,
        tracked,
    }))
}

/// The waypoints of `tracked` and what they say about the tracking, into `plan`.
pub(crate) fn record_waypoints(plan: &mut CapturePlan, layer: &KinematicLayer, tracked: &Tracked) {
    plan.waypoints_q.clear();
    for j in 0..tracked.s.len() {
        plan.waypoints_q.extend(tracked.q_full(layer, j));
    }
    plan.waypoints_ee_error = tracked.ee_error.clone();
    let s = &mut plan.summary;
    s.tracking_iterations = tracked.iterations;
    s.max_waypoint_error_m = tracked.ee_error.iter().copied().fold(0.0, Real::max);
    let mut data = layer.data();
    s.min_manipulability_m2 = (0..tracked.s.len())
        .map(|j| {
            layer
                .manipulability(&mut data, &tracked.q_full(layer, j))
                .unwrap_or(0.0)
        })
        .fold(Real::INFINITY, Real::min);
}
