//! The exact whole-arm check of a trajectory and its summary numbers.
//!
//! [`check_configurations`]: exact distance of every body to every obstacle at given
//! configurations (base pose as given), joint limits. [`check_between`]: the conservative check
//! between consecutive samples of a [`Reference`]: over the arc-length interval `[s_i, s_{i+1}]`
//! the joints move by at most their exact total variation on the spline `V_k`
//! ([`CubicSpline::variation`](crate::trajectory::interpolation::CubicSpline::variation)) and the attitude by `|Δθ0|` (θ0 is monotone between samples this
//! close), so no point of any body moves farther than `D = Σ_k g_k V_k + g_θ |Δθ0|`
//! ([`PlanarArm::motion_gains`]) from where it is at
//! `s_i`. If every body keeps `d_safe + D` at `s_i` the whole interval keeps `d_safe`; otherwise
//! the interval is split until the pieces' `D` is at most `delta` and each piece is checked the
//! same way.

use super::arm_collision::ArmObstacles;
use super::kinematic::KinematicLayer;
use super::planar_arm::PlanarArm;
use crate::math::{Point2, Real};
use crate::trajectory::plan_simulation::Reference;

/// One violation of the safety distance.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Collision {
    /// Output sample index (for a violation between samples: the sample before it).
    pub sample: usize,
    /// Body name (`base` or a joint name).
    pub body: String,
    /// Obstacle name (`obstacles_inertial[1] (circle ...)`), or `self:base` / `self:j1` for a
    /// self-collision.
    pub obstacle: String,
    /// Signed distance (m) found: negative = penetration depth.
    pub distance_m: Real,
}

/// The number of violations of a trajectory, the one count every report uses (message,
/// `summary.n_violations`, `check_trajectory`, Fig. 23b): the output samples with at least one
/// entry in `collisions`, a violation between two samples counting for the sample before it.
pub fn violation_count(collisions: &[Collision]) -> usize {
    let mut samples: Vec<usize> = collisions.iter().map(|c| c.sample).collect();
    samples.sort_unstable();
    samples.dedup();
    samples.len()
}

/// Result of [`check_configurations`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConfigurationCheck {
    /// Smallest body–obstacle distance at each configuration (m).
    pub min_clearance: Vec<Real>,
    /// Per configuration, per body (base, links) the smallest distance (m), rows of n_bodies.
    pub body_clearance: Vec<Real>,
    /// Samples (index, body, obstacle) closer than `d_safe`, one per body and sample.
    pub collisions: Vec<Collision>,
    /// True when every configuration respects the joint limits.
    pub joint_limits_ok: bool,
}

/// Exact check of configurations `q` (rows of `[x0, y0, θ0, q1..qn]`) against `d_safe` (m).
pub fn check_configurations(
    arm: &PlanarArm,
    obstacles: &ArmObstacles,
    q: &[Real],
    d_safe: Real,
) -> ConfigurationCheck {
    let n = arm.n_joints();
    let nq = 3 + n;
    let nb = n + 1;
    let no = obstacles.columns(arm);
    let mut out = ConfigurationCheck {
        joint_limits_ok: true,
        ..Default::default()
    };
    let mut d = Vec::new();
    for (i, row) in q.chunks_exact(nq).enumerate() {
        let joints = &row[3..];
        for k in 0..n {
            let [lo, hi] = arm.limits[k];
            if joints[k] < lo || joints[k] > hi {
                out.joint_limits_ok = false;
            }
        }
        let pose = arm.pose(Point2::new(row[0], row[1]), row[2], joints);
        obstacles.body_distances(arm, &pose, &mut d);
        let mut overall = Real::INFINITY;
        for b in 0..nb {
            let slice = &d[b * no..(b + 1) * no];
            let (j, m) = slice
                .iter()
                .enumerate()
                .min_by(|x, y| x.1.total_cmp(y.1))
                .map_or((0, Real::INFINITY), |(j, v)| (j, *v));
            out.body_clearance.push(m);
            overall = overall.min(m);
            if m < d_safe {
                out.collisions.push(Collision {
                    sample: i,
                    body: arm.names[b].clone(),
                    obstacle: obstacles.column_name(arm, j),
                    distance_m: m,
                });
            }
        }
        out.min_clearance.push(overall);
    }
    out
}

/// The conservative check between the samples at arc lengths `s` (non-decreasing) of
/// `reference` (a motion of `layer`'s arm); returns the violations found between samples (see
/// the module documentation).
pub fn check_between(
    layer: &KinematicLayer,
    reference: &Reference<'_>,
    obstacles: &ArmObstacles,
    s: &[Real],
    d_safe: Real,
    delta: Real,
) -> (Vec<Collision>, bool) {
    let arm = &layer.arm;
    let n = arm.n_joints();
    let gains = arm.motion_gains();
    let mut collisions = Vec::new();
    let mut limits_ok = true;
    let bound = |a: Real, b: Real| -> (Real, bool) {
        let var = reference.spline.variation(a, b);
        let mut d = gains[n] * (reference.theta_at(b) - reference.theta_at(a)).abs();
        let mut ok = true;
        for k in 0..n {
            d += gains[k] * var[k].0;
            let [lo, hi] = arm.limits[k];
            if var[k].1 < lo || var[k].2 > hi {
                ok = false;
            }
        }
        (d, ok)
    };
    let clear_with = |sv: Real, need: Real| -> Option<(usize, usize, Real)> {
        let (q, _) = reference.config_at(sv);
        let pose = arm.pose_com(&layer.com, reference.theta_at(sv), &q);
        if obstacles.all_clear(arm, &pose, need) {
            return None;
        }
        obstacles
            .closest(arm, &pose)
            .map(|c| (c.body, c.obstacle, c.distance))
    };
    for (i, w) in s.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        let (d, ok) = bound(a, b);
        limits_ok &= ok;
        if clear_with(a, d_safe + d).is_none() {
            continue;
        }
        let pieces = (d / delta).ceil().max(1.0) as usize;
        for p in 0..pieces {
            let (pa, pb) = (
                a + (b - a) * p as Real / pieces as Real,
                a + (b - a) * (p + 1) as Real / pieces as Real,
            );
            let (dp, _) = bound(pa, pb);
            if let Some((body, obstacle, distance)) = clear_with(pa, d_safe + dp) {
                collisions.push(Collision {
                    sample: i,
                    body: arm.names[body].clone(),
                    obstacle: obstacles.column_name(arm, obstacle),
                    distance_m: distance,
                });
                break;
            }
        }
    }
    (collisions, limits_ok)
}
