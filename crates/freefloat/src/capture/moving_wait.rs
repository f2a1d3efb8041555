//! Waiting away from the start posture (issue 14): where a target's appendage sweeps through the
//! arm's start posture before the capture, no timing of a path planned with the target frozen at
//! the capture time `T` helps — measured on the generated problems, at the times of the sweep
//! every posture along such a path is hit (the path ends at the target, the start is in the
//! sweep). The arm must be elsewhere then: it first moves along a straight end-effector segment
//! to a *wait point* `W` whose configuration keeps clear of the target at every time up to `T`,
//! rests there, and the tree plans the rest of the path from `W` (with the target frozen at `T`,
//! as always). The time law is the moving-end law after a first rest-to-rest leg
//! ([`crate::trajectory::time_law::FirstLeg`]); the exact moving check decides as always.
//!
//! Candidate wait points lie around the shoulder at a few fractions of the reach and angles
//! around the start end effector's direction, nearest to the start end effector first (the
//! shortest first leg). A candidate is taken when a configuration there on the start's elbow
//! branch (the whole-arm checker's goal rule against the fixed obstacles, at the attitude
//! predicted from the start) keeps `d_safe + margin + δ` plus the target's motion between
//! checked times from every target obstacle over `[0, T]`, and the first leg tracks (the
//! free-floating tracking in the world the tree plans in, the target frozen at `T`) with every
//! waypoint as clear of the target over the leg's duration. The tree starts from the tracked
//! configuration at `W` (the one the whole path's tracking arrives with).

use super::context::Context;
use super::moving_check::closest_target_obstacle;
use super::options::CaptureOptions;
use super::target::Target;
use crate::error::Result;
use crate::layers::arm_checker::ArmCheckerSettings;
use crate::layers::kinematic::Candidate;
use crate::layers::tracking::track;
use crate::layers::{ArmChecker, ArmObstacles, ArmPose, KinematicLayer};
use crate::math::{Point2, Real, Vector2};
use crate::trajectory::time_law::{TimeLaw, TimeLawKind, TimeLawOptions, TimeLawTiming};

/// Fractions of the reach (from the shoulder) of the candidate wait points.
pub const WAIT_RADII: [Real; 4] = [0.3, 0.45, 0.6, 0.75];

/// Angles (rad) of the candidate wait points from the start end effector's direction seen from
/// the shoulder.
pub const WAIT_ANGLES_RAD: [Real; 9] = [0.0, 0.4, -0.4, 0.8, -0.8, 1.2, -1.2, 1.6, -1.6];

/// Spacing (s) of the times a wait configuration is checked at; between them the target's
/// points move at most `(|v| + |ω| R) · WAIT_CHECK_DT_S / 2` from the nearest checked time,
/// which the threshold adds.
pub const WAIT_CHECK_DT_S: Real = 0.25;

/// Shortest first leg (m): a wait point closer to the start end effector is the start posture.
pub const MIN_WAIT_LEG_M: Real = 0.05;

/// The wait point and the configuration the tree starts from there.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WaitPoint {
    /// End-effector point (m, inertial).
    pub ee: Point2,
    /// Its configuration (joint angles, orientation, predicted base attitude).
    pub config: Candidate,
}

/// The first candidate wait point whose configuration stays clear of the target over `[0, until]`
/// and whose first leg tracks clear (module documentation), `None` when none does. `settings` is
/// the whole-arm checker's for the fixed obstacles (its grasp and approach are replaced per
/// candidate); `frozen` the world with the target at the capture time; `v_max` the time law's
/// peak end-effector speed (m/s), which sets the first leg's duration; the first `skip` wait
/// points that pass are passed over (their trees missed).
#[allow(clippy::too_many_arguments)]
pub(crate) fn wait_point(
    ctx: &Context,
    target: &Target,
    settings: &ArmCheckerSettings,
    frozen: &KinematicLayer,
    options: &CaptureOptions,
    until: Real,
    v_max: Real,
    mut skip: usize,
) -> Result<Option<WaitPoint>> {
    let layer = &ctx.prep.layer;
    let start = &ctx.start_pose;
    let shoulder = start.joints[0];
    let (r_min, r_max) = layer.arm.reach_annulus();
    let dir = start.ee - shoulder;
    let a0 = dir.y.atan2(dir.x);
    let mut points: Vec<Point2> = Vec::new();
    for &f in &WAIT_RADII {
        let r = (f * r_max).max(r_min * 1.05);
        for &da in &WAIT_ANGLES_RAD {
            let a = a0 + da;
            let p = shoulder + Vector2::new(a.cos(), a.sin()) * r;
            if (p - start.ee).norm() >= MIN_WAIT_LEG_M {
                points.push(p);
            }
        }
    }
    points.sort_by(|a, b| (a - start.ee).norm().total_cmp(&(b - start.ee).norm()));
    // The target's obstacles at the checked times, compiled once.
    let n_times = (until / WAIT_CHECK_DT_S).ceil().max(0.0) as usize + 1;
    let placed: Vec<_> = (0..n_times)
        .map(|i| target.arm_obstacles_at((i as Real * WAIT_CHECK_DT_S).min(until)))
        .collect::<Result<_>>()?;
    let reach = target.obstacle_radii().into_iter().fold(0.0, Real::max);
    let threshold = settings.clearance.d_safe_m + settings.margin_m + settings.delta_m
        + target.obstacle_motion_bound(reach, 0.5 * WAIT_CHECK_DT_S);
    let mut d = Vec::new();
    let mut clear_over = |pose: &ArmPose, placed: &[ArmObstacles]| {
        placed.iter().all(|o| closest_target_obstacle(o, &layer.arm, pose, &mut d).is_none_or(|(_, _, v)| v >= threshold))
    };
    let d_safe = options.clearance.d_safe_m;
    for p in points {
        let s = ArmCheckerSettings { grasp: p, approach_rad: None, ..settings.clone() };
        let checker = ArmChecker::new(layer, s)?;
        for c in checker.goal_configurations(&p) {
            if c.branch != ctx.branch || !clear_over(&c.pose, &placed) {
                continue;
            }
            let whole_arm = options.whole_arm_checking.then_some(d_safe + options.checker.delta_m);
            let leg = [start.ee, p];
            let tracked = track(frozen, &leg, &[start.phi, c.phi], ctx.branch, &ctx.prep.q_start, ctx.prep.theta_start, whole_arm, None, &options.tracking)?;
            let Some(tracked) = tracked.filter(|t| t.converged) else { continue };
            // Each waypoint of the leg against the target over the times the arm is between its
            // neighbours (the leg's rest-to-rest law at v_max from t = 0).
            let law = TimeLaw::new(*tracked.s.last().unwrap_or(&0.0), &TimeLawOptions { kind: TimeLawKind::MinJerk, timing: TimeLawTiming::MaxEeSpeed(v_max) })?;
            let m = tracked.joints.len();
            let index = |t: Real| ((t / WAIT_CHECK_DT_S).floor().max(0.0) as usize).min(placed.len() - 1);
            let poses: Vec<ArmPose> = (0..m).map(|j| layer.arm.pose_com(&layer.com, tracked.theta0[j], &tracked.joints[j])).collect();
            let leg_clear = (0..m).all(|j| {
                let (a, b) = (law.time_at(tracked.s[j.saturating_sub(1)]), law.time_at(tracked.s[(j + 1).min(m - 1)]));
                clear_over(&poses[j], &placed[index(a)..=index(b + WAIT_CHECK_DT_S)])
            });
            let Some(end) = poses.last().copied() else { continue };
            if !leg_clear || !clear_over(&end, &placed) {
                continue;
            }
            if skip > 0 {
                skip -= 1;
                // One configuration per wait point: the next is another point.
                break;
            }
            let j = tracked.joints.len() - 1;
            let config = Candidate { q: tracked.joints[j], phi: c.phi, branch: c.branch, pose: end };
            return Ok(Some(WaitPoint { ee: p, config }));
        }
    }
    Ok(None)
}
