//! The final exact check of the best candidate: every body against every obstacle at every
//! output sample and conservatively between samples (the spline's exact joint variation bounds
//! the body motion), the joint limits, the end's distance to the grasp point and the peak joint
//! rates and torques against the robot file's limits. It fills the plan's trajectory, summary and
//! collisions; a violation is a stop (`in_collision` retries with a doubled margin).

use crate::capture::candidate::Candidate;
use crate::capture::context::Context;
use crate::capture::options::CaptureOptions;
use crate::capture::outcome::{Outcome, Stop};
use crate::capture::result::{CapturePlan, CaptureStatus, Timings};
use crate::layers::trajectory_check::{check_between, check_configurations, violation_count};
use crate::math::Real;
use crate::model::Robot;
use std::time::Instant;

/// Checks `best` (attempt `attempt`, 0-based) and records it in `plan`.
pub(crate) fn final_check(
    ctx: &Context,
    options: &CaptureOptions,
    best: &Candidate<'_>,
    attempt: usize,
    plan: &mut CapturePlan,
    timings: &mut Timings,
) -> Outcome<()> {
    let layer = &ctx.prep.layer;
    let (arm, robot) = (&layer.arm, &layer.robot);
    let problem = &ctx.problem;
    let g = &problem.grasp;
    let d_safe = options.clearance.d_safe_m;
    plan.ee_path = best.path.clone();
    plan.summary.path_length_m = crate::planning::path_length(&plan.ee_path);
    plan.summary.executed_objective = best.objective;
    super::tracking::record_waypoints(plan, layer, &best.tracked);
    let (reference, traj, note) = (&best.timed.reference, &best.timed.traj, &best.timed.note);
    let t_law = Instant::now();
    let check = check_configurations(arm, &layer.obstacles, &traj.q, d_safe);
    let (between, between_limits) = check_between(
        layer,
        reference,
        &layer.obstacles,
        &traj.s,
        d_safe,
        options.checker.delta_m,
    );
    timings.time_law += t_law.elapsed().as_secs_f64();
    let s = &mut plan.summary;
    crate::capture::summary::trajectory_summary(
        s,
        traj,
        robot,
        &problem.q0,
        g.point,
        &check.min_clearance,
        &options.clearance,
    );
    s.duration_s = reference.law.duration;
    plan.trajectory_min_clearance = check.min_clearance.clone();
    let mut collisions = check.collisions;
    collisions.extend(between);
    let limits_ok = check.joint_limits_ok && between_limits;
    plan.collisions = collisions;
    plan.trajectory = traj.clone();

    if plan.collisions.is_empty() && limits_ok {
        // Clear and inside the position limits: it must also end within the tolerance and hold
        // the rate and torque limits.
        return match verdict(plan, robot, g.tolerance_m) {
            Some((status, why)) => {
                Outcome::stop(status, format!("{why} (attempt {}){note}", attempt + 1))
            }
            None => Outcome::Done(()),
        };
    }
    let first = plan.collisions.first();
    let message = format!(
        "the final trajectory violates {}: {} violating sample(s){}, first: `{}` at {:.4} m from \
         {} (sample {}){note}",
        if limits_ok {
            "clearance.d_safe_m"
        } else {
            "the joint limits or clearance.d_safe_m"
        },
        violation_count(&plan.collisions),
        if options.whole_arm_checking {
            format!(" after {} attempt(s)", attempt + 1)
        } else {
            " (whole_arm_checking = false: only the end effector was checked while planning)"
                .into()
        },
        first.map_or("-", |c| c.body.as_str()),
        first.map_or(0.0, |c| c.distance_m),
        first.map_or("-", |c| c.obstacle.as_str()),
        first.map_or(0, |c| c.sample),
    );
    // With whole-arm checking a wider margin may clear it; without, every attempt plans the
    // same end-effector-only way.
    Outcome::Stop(Stop {
        status: CaptureStatus::InCollision,
        message,
        retry: options.whole_arm_checking,
    })
}

/// Why a clear trajectory inside the position limits is still not `exact` (`None`: it is, up to
/// the simulation): it ends outside the tolerance or breaks a rate or torque limit.
pub(crate) fn verdict(plan: &CapturePlan, robot: &Robot, tolerance: Real) -> Option<(CaptureStatus, String)> {
    let s = &plan.summary;
    if !(s.goal_error_m <= tolerance) {
        return Some((
            CaptureStatus::ToleranceNotReached,
            format!(
                "the trajectory ends {:.3e} m from the grasp point; grasp.tolerance_m = {} m",
                s.goal_error_m, tolerance
            ),
        ));
    }
    let over = |peaks: &[Real], limit: &dyn Fn(usize) -> Real, unit: &str| -> Vec<String> {
        peaks
            .iter()
            .enumerate()
            .filter(|(k, p)| **p > limit(*k) * (1.0 + 1e-9))
            .map(|(k, p)| format!("joint {} {:.4} {unit} (limit {})", k + 1, p, limit(k)))
            .collect()
    };
    let mut broken = over(
        &s.peak_joint_rate_rad_s,
        &|k| robot.joint_body(k).velocity_limit,
        "rad/s",
    );
    broken.extend(over(
        &s.peak_tau_nm,
        &|k| robot.joint_body(k).torque_limit,
        "N m",
    ));
    if !broken.is_empty() {
        return Some((
            CaptureStatus::LimitsViolated,
            format!("the trajectory breaks the limits: {}", broken.join(", ")),
        ));
    }
    None
}
