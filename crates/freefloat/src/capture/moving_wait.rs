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
//! shortest first leg); the first whose configuration on the start's elbow branch (the
//! whole-arm checker's goal rule against the fixed obstacles, at the attitude predicted from the
//! start) keeps `d_safe + margin + δ` plus the target's motion between checked times from every
//! target obstacle over `[0, T]` is taken.

use super::context::Context;
use super::moving_check::closest_target_obstacle;
use super::target::Target;
use crate::error::Result;
use crate::layers::arm_checker::ArmCheckerSettings;
use crate::layers::kinematic::Candidate;
use crate::layers::ArmChecker;
use crate::math::{Point2, Real, Vector2};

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
/// (module documentation), `None` when none does. `settings` is the whole-arm checker's for the
/// fixed obstacles (its grasp and approach are replaced per candidate).
pub(crate) fn wait_point(ctx: &Context, target: &Target, settings: &ArmCheckerSettings, until: Real) -> Result<Option<WaitPoint>> {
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
    for p in points {
        let s = ArmCheckerSettings { grasp: p, approach_rad: None, ..settings.clone() };
        let checker = ArmChecker::new(layer, s)?;
        let found = checker.goal_configurations(&p).into_iter().find(|c| {
            c.branch == ctx.branch
                && placed.iter().all(|o| closest_target_obstacle(o, &layer.arm, &c.pose, &mut d).is_none_or(|(_, _, v)| v >= threshold))
        });
        if let Some(config) = found {
            return Ok(Some(WaitPoint { ee: p, config }));
        }
    }
    Ok(None)
}
