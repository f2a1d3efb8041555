//! Whether the grasp point can be reached by a clear arm configuration, and at which base
//! attitudes (issue 12): used by the problem generator to keep only reachable goals and by the
//! pipeline to say why a grasp point was rejected (`no_ik` only when no orientation is clear at
//! any attitude).
//!
//! The base attitude at the grasp depends on the path (angular momentum is not integrable), so
//! three attitudes are asked about, per orientation of the kinematic grid and elbow branch:
//! the start attitude; the *predicted* attitude, the start attitude plus the change of a straight
//! joint motion from the start to that configuration (the whole-arm checker's prediction,
//! iterated to a fixed point); and any attitude of a grid of [`ATTITUDE_SCAN`] values over the
//! full turn (a free-floating arm can reorient its base by cyclic joint motions, so every
//! attitude is reachable in principle when nothing blocks the way).

use super::options::CaptureOptions;
use super::context::prepare;
use super::problem::CaptureProblem;
use crate::error::Result;
use crate::layers::{Candidate, KinematicLayer};
use crate::math::{Point2, Real};
use crate::model::Data;
use std::f64::consts::TAU;

/// Attitudes scanned (over 2π) for "clear at some attitude".
pub const ATTITUDE_SCAN: usize = 72;

/// Reachability of one end-effector point.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalReach {
    /// Grid orientations (`kinematic.orientation_samples`).
    pub orientation_samples: usize,
    /// Orientations with a feasible (limits, every body ≥ threshold, non-singular) configuration
    /// of some branch at the start attitude.
    pub at_start: usize,
    /// The same at each configuration's predicted attitude.
    pub at_predicted: usize,
    /// Orientations feasible at some scanned attitude.
    pub at_any: usize,
    /// `at_predicted` on the start's elbow branch only (the branch the planner keeps).
    pub at_predicted_start_branch: usize,
    /// The end effector's own distance to the nearest obstacle (m) at the start attitude.
    pub ee_clearance_m: Real,
    /// Inside the reach annulus around the fixed system centre of mass.
    pub in_annulus: bool,
    /// A feasible configuration at its predicted attitude, `[x0, y0, θ0, q1..qn]`, if any.
    pub example_predicted: Option<Vec<Real>>,
    /// A feasible configuration at some scanned attitude, if any.
    pub example_any: Option<Vec<Real>>,
}

fn feasible(layer: &KinematicLayer, data: &mut Data, c: &Candidate, threshold: Real) -> bool {
    layer.is_clear(&c.pose, threshold)
        && layer.candidate_manipulability(data, c) >= layer.options.manipulability_threshold
}

/// The configuration at `p`, orientation φ and `branch` at its predicted attitude (fixed point
/// of θ = θ_start + Δθ(straight joint motion from the start), at most 6 passes), or `None`.
pub(crate) fn at_predicted_attitude(
    layer: &KinematicLayer,
    data: &mut Data,
    p: &Point2,
    phi: Real,
    branch: Real,
    theta_start: Real,
    q_start: &[Real],
) -> Option<Candidate> {
    let mut theta = theta_start;
    let mut c = layer.configuration(p, phi, branch, theta, q_start)?;
    for _ in 0..6 {
        let next = theta_start + layer.attitude_change(data, q_start, &c.q);
        if (next - theta).abs() < 1e-5 {
            break;
        }
        theta = next;
        c = layer.configuration(p, phi, branch, theta, q_start)?;
    }
    Some(c)
}

/// Reachability of `point` with bodies required to keep `threshold_m` from every obstacle.
pub fn goal_reachability(
    problem: &CaptureProblem,
    options: &CaptureOptions,
    point: Point2,
    threshold_m: Real,
) -> Result<GoalReach> {
    crate::error::ensure_finite("point", &[point.x, point.y])?;
    if !(threshold_m.is_finite() && threshold_m >= 0.0) {
        return Err(crate::Error::invalid(
            "threshold_m",
            threshold_m,
            "a finite distance >= 0 m",
        ));
    }
    let prep = prepare(problem, options)?;
    let layer = &prep.layer;
    let (theta_s, q_s) = (prep.theta_start, prep.q_start);
    let n = layer.options.orientation_samples;
    let (r_min, r_max) = layer.arm.reach_annulus();
    let r = (point - layer.com).norm();
    let base = layer.arm.base_for(&layer.com, theta_s, &q_s);
    let mut out = GoalReach {
        orientation_samples: n,
        at_start: 0,
        at_predicted: 0,
        at_any: 0,
        at_predicted_start_branch: 0,
        ee_clearance_m: layer.obstacles.point_distance(&point, &base, theta_s),
        in_annulus: r >= r_min && r <= r_max,
        example_predicted: None,
        example_any: None,
    };
    let mut data = layer.data();
    let full = |c: &Candidate| crate::layers::kinematic::full_q(&c.pose, &c.q);
    let start_branch = layer.arm.branch_of(&q_s);
    for i in 0..n {
        let phi = layer.orientation(i);
        let (mut start, mut predicted, mut any) = (false, false, false);
        let mut on_start_branch = false;
        for br in [1.0, -1.0] {
            start |= layer
                .configuration_clear(&point, phi, br, theta_s, &q_s, Some(threshold_m))
                .is_some_and(|c| feasible(layer, &mut data, &c, threshold_m));
            if let Some(c) = at_predicted_attitude(layer, &mut data, &point, phi, br, theta_s, &q_s)
                .filter(|c| feasible(layer, &mut data, c, threshold_m))
            {
                predicted = true;
                on_start_branch |= br == start_branch;
                out.example_predicted.get_or_insert_with(|| full(&c));
            }
            for k in 0..ATTITUDE_SCAN {
                if any {
                    break;
                }
                let theta = theta_s + TAU * k as Real / ATTITUDE_SCAN as Real;
                if let Some(c) = layer
                    .configuration_clear(&point, phi, br, theta, &q_s, Some(threshold_m))
                    .filter(|c| feasible(layer, &mut data, c, threshold_m))
                {
                    any = true;
                    out.example_any.get_or_insert_with(|| full(&c));
                }
            }
        }
        out.at_start += start as usize;
        out.at_predicted += predicted as usize;
        out.at_predicted_start_branch += on_start_branch as usize;
        out.at_any += (any || predicted || start) as usize;
    }
    Ok(out)
}
