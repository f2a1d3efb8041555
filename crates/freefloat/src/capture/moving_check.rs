//! The exact check of a trajectory against the target's moving obstacles (issue 14): each body is
//! checked against each obstacle *where the obstacle is at the time the body is there*.
//!
//! At every output sample `t_i` the obstacles are placed at `t_i` and the exact distance of every
//! body is taken (parry2d, as for fixed obstacles). Between two samples the check is
//! conservative: over `[t_a, t_b]` no point of any body moves farther than
//! `D_body = Σ_k g_k V_k + g_θ |Δθ0|` (the joints' exact total variation on the spline, as in
//! [`crate::layers::trajectory_check::check_between`]) and no point of obstacle `j` farther than
//! `D_obs = (|v| + |ω| R_j)(t_b − t_a)` (`R_j` its largest distance from the target's centre: a
//! point at radius `R` turned by `Δθ` moves a chord `≤ R |Δθ|`). The distance of two sets changes
//! by at most the sum of the two displacements, so a body at least `d_safe + D_body + D_obs` away
//! at `t_a` keeps `d_safe` over the interval; otherwise the interval is split (in time, so the
//! rest phase before a delayed start is covered too) until each piece's bound is at most
//! `delta`, and each piece is checked the same way.

use super::target::Target;
use crate::error::Result;
use crate::layers::planar_arm::ArmPose;
use crate::layers::trajectory_check::Collision;
use crate::layers::{ArmObstacles, KinematicLayer, PlanarArm};
use crate::math::{Point2, Real};
use crate::trajectory::plan_simulation::Reference;

/// Most pieces one sample interval is split into (bounded before the loop; the shipped
/// scenarios need a handful).
pub const MAX_PIECES: usize = 100_000;

/// Result of [`check_moving_samples`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MovingCheck {
    /// Smallest body distance to the target's obstacles at each sample (m; `+∞` without any).
    pub min_clearance: Vec<Real>,
    /// Samples where a body is closer than `d_safe` to a target obstacle.
    pub collisions: Vec<Collision>,
}

/// The name of target obstacle `j` as the file spells it.
fn name(obstacles: &ArmObstacles, arm: &PlanarArm, j: usize) -> String {
    obstacles
        .column_name(arm, j)
        .replacen("obstacles_inertial", "target.obstacles", 1)
}

/// Smallest distance of any body of `pose` to a target obstacle of `obstacles` (self columns
/// left out: they are the fixed check's), with the body and obstacle.
pub(crate) fn closest_target_obstacle(obstacles: &ArmObstacles, arm: &PlanarArm, pose: &ArmPose, d: &mut Vec<Real>) -> Option<(usize, usize, Real)> {
    obstacles.body_distances(arm, pose, d);
    let cols = obstacles.columns(arm);
    let mut best: Option<(usize, usize, Real)> = None;
    for (i, &v) in d.iter().enumerate() {
        let (body, j) = (i / cols, i % cols);
        if j < obstacles.len() && best.is_none_or(|b| v < b.2) {
            best = Some((body, j, v));
        }
    }
    best
}

/// Exact check of the configurations `q` (rows `[x0, y0, θ0, q]`) at times `t` (s) against the
/// target's obstacles placed at those times.
pub fn check_moving_samples(
    arm: &PlanarArm,
    target: &Target,
    t: &[Real],
    q: &[Real],
    d_safe: Real,
) -> Result<MovingCheck> {
    let nq = 3 + arm.n_joints();
    let mut out = MovingCheck::default();
    let mut d = Vec::new();
    for (i, row) in q.chunks_exact(nq).enumerate() {
        let obstacles = target.arm_obstacles_at(t[i])?;
        let pose = arm.pose(Point2::new(row[0], row[1]), row[2], &row[3..]);
        let mut per_body = vec![Real::INFINITY; arm.n_joints() + 1];
        obstacles.body_distances(arm, &pose, &mut d);
        let cols = obstacles.columns(arm);
        let mut arg = vec![0usize; per_body.len()];
        for (k, &v) in d.iter().enumerate() {
            let (body, j) = (k / cols, k % cols);
            if j < obstacles.len() && v < per_body[body] {
                per_body[body] = v;
                arg[body] = j;
            }
        }
        for (body, &m) in per_body.iter().enumerate() {
            if m < d_safe {
                out.collisions.push(Collision {
                    sample: i,
                    body: arm.names[body].clone(),
                    obstacle: name(&obstacles, arm, arg[body]),
                    distance_m: m,
                });
            }
        }
        out.min_clearance
            .push(per_body.iter().copied().fold(Real::INFINITY, Real::min));
    }
    Ok(out)
}

/// The conservative check between consecutive samples at times `t` of `reference` against the
/// target's moving obstacles (module documentation); the violations found, each at the sample
/// before it.
pub fn check_moving_between(
    layer: &KinematicLayer,
    reference: &Reference<'_>,
    target: &Target,
    t: &[Real],
    d_safe: Real,
    delta: Real,
) -> Result<Vec<Collision>> {
    let arm = &layer.arm;
    let n = arm.n_joints();
    let gains = arm.motion_gains();
    let r_max = target.obstacle_radii().into_iter().fold(0.0, Real::max);
    let mut collisions = Vec::new();
    if target.obstacles.is_empty() {
        return Ok(collisions);
    }
    let s_at = |time: Real| reference.path_at(time).0;
    let bound = |ta: Real, tb: Real| -> Real {
        let (sa, sb) = (s_at(ta), s_at(tb));
        let mut d = target.obstacle_motion_bound(r_max, tb - ta);
        if sb > sa {
            let var = reference.spline.variation(sa, sb);
            d += gains[n] * (reference.theta_at(sb) - reference.theta_at(sa)).abs();
            for k in 0..n {
                d += gains[k] * var[k].0;
            }
        }
        d
    };
    let mut d = Vec::new();
    let mut distance_at = |time: Real| -> Result<(usize, usize, Real, ArmObstacles)> {
        let s = s_at(time);
        let (q, _) = reference.config_at(s);
        let pose = arm.pose_com(&layer.com, reference.theta_at(s), &q);
        let obstacles = target.arm_obstacles_at(time)?;
        let (body, j, v) = closest_target_obstacle(&obstacles, arm, &pose, &mut d).unwrap_or((0, 0, Real::INFINITY));
        Ok((body, j, v, obstacles))
    };
    for (i, w) in t.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        let whole = bound(a, b);
        if distance_at(a)?.2 >= d_safe + whole {
            continue;
        }
        let pieces = ((whole / delta).ceil().max(1.0) as usize).min(MAX_PIECES);
        for p in 0..pieces {
            let (pa, pb) = (
                a + (b - a) * p as Real / pieces as Real,
                a + (b - a) * (p + 1) as Real / pieces as Real,
            );
            let (body, j, dist, obstacles) = distance_at(pa)?;
            if dist < d_safe + bound(pa, pb) {
                collisions.push(Collision {
                    sample: i,
                    body: arm.names[body].clone(),
                    obstacle: name(&obstacles, arm, j),
                    distance_m: dist,
                });
                break;
            }
        }
    }
    Ok(collisions)
}
