//! The kinematic layer (paper §4.1, Figs. 8, 12, 14): for an end-effector point, the set of
//! feasible arm configurations over a grid of end-effector orientations in [0, 2π) and both elbow
//! branches (analytic inverse kinematics of the 3-joint arm, [`PlanarArm::ik`]; for arms of 4
//! joints or more the numerical IK of [`super::numerical_ik`] from the reference configuration
//! and from fixed seeds that sample the self-motion). A configuration is feasible when it
//! respects the joint limits and no link, nor the base, comes closer than the required distance
//! to an obstacle (exact distances, [`ArmObstacles`]).
//!
//! - flexibility = fraction of grid orientations with at least one feasible branch (Fig. 12);
//! - manipulability = `sqrt(det(J* J*ᵀ))` of the two position rows of the generalized Jacobian
//!   `J*` (m²); below the threshold a configuration counts as singular and is not used (Fig. 14).
//!
//! `J*` and the base attitude rate come from the closed-form planar momentum maps of
//! [`PlanarMomentum`] (equal to the model's `generalized_jacobian` and `base_reaction_map` to
//! rounding, a fraction of their cost: they run for every IK configuration the layer tests).
//!
//! The base attitude θ0 and the system centre of mass are inputs: the base position follows from
//! them (zero momentum, [`PlanarArm::base_for`]).
//!
//! A 2-joint arm has no redundancy: its end-effector orientation follows from the point, the
//! elbow branch and θ0, so every grid orientation has the same configurations and the
//! flexibility is 1 (some branch feasible) or 0 (docs/decisions.md).
//!
//! The layer is immutable and `Sync` (the model); the functions that evaluate the dynamics model
//! take the caller's scratch [`Data`] (Model/Data as in [`crate::model`]).

use super::arm_collision::ArmObstacles;
use super::joint_vec::Joints;
use super::numerical_ik::{self, SELF_MOTION_SEEDS};
use super::planar_arm::{wrap, ArmPose, PlanarArm};
use super::planar_momentum::PlanarMomentum;
use crate::error::{Error, Result};
use crate::math::{Point2, Real};
use crate::model::{Data, Robot};
use crate::trajectory::plan_simulation::ArmPlacement;
use std::f64::consts::TAU;

/// Options of the kinematic layer.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KinematicOptions {
    /// Number of end-effector orientations in the grid over [0, 2π) (≥ 4).
    pub orientation_samples: usize,
    /// Nodes whose flexibility is below this fraction (in [0, 1]) are pruned.
    pub min_flexibility: Real,
    /// Configurations with manipulability below this (m²) are singular and avoided (≥ 0).
    pub manipulability_threshold: Real,
    /// Flexibility-weighted sampling (in [0, 1]; 0 = uniform): a sample whose flexibility `f`
    /// is below this fraction is kept with probability `f / flexibility_saturation`, at or above
    /// it always.
    pub flexibility_saturation: Real,
    /// Manipulability as a preference (rad, ≥ 0; 0 = off): a node takes, among the feasible
    /// grid orientations within this angle of its reference orientation, the one of largest
    /// manipulability, instead of the feasible one nearest to the reference.
    pub manipulability_window_rad: Real,
}

/// The manipulability preference (`manipulability_window_rad`) acts at a node only when the
/// feasible orientation nearest to the reference has a manipulability below this multiple of
/// `manipulability_threshold` (near a singularity): picked node by node everywhere, the
/// orientation turned between neighbouring nodes by up to twice the window and the torque rose
/// up to 40-fold on generated problems (docs/decisions.md, "The paper's multi-layer
/// optimization"); 5 × 0.01 m² is a link folded within about 10° of stretched.
pub const PREFERENCE_NEAR_SINGULAR: Real = 5.0;

impl Default for KinematicOptions {
    /// 36 orientations (10° apart), minimum flexibility 0.05, manipulability threshold 0.01 m²
    /// (the paper robot reaches about 0.56 m² at its best; 0.01 m² is a link folded within
    /// about 2° of stretched), sampling weighted by flexibility up to 0.25 (docs/decisions.md).
    fn default() -> Self {
        KinematicOptions {
            orientation_samples: 36,
            min_flexibility: 0.05,
            manipulability_threshold: 0.01,
            flexibility_saturation: 0.25,
            manipulability_window_rad: 0.0,
        }
    }
}

impl KinematicOptions {
    /// Checks the ranges; errors name `kinematic.<field>`.
    pub fn validate(&self) -> Result<()> {
        if !(4..=100_000).contains(&self.orientation_samples) {
            return Err(Error::invalid(
                "kinematic.orientation_samples",
                self.orientation_samples,
                "an integer in [4, 100000]",
            ));
        }
        if !(self.min_flexibility.is_finite() && (0.0..=1.0).contains(&self.min_flexibility)) {
            return Err(Error::invalid(
                "kinematic.min_flexibility",
                self.min_flexibility,
                "a fraction in [0, 1]",
            ));
        }
        if !(self.flexibility_saturation.is_finite()
            && (0.0..=1.0).contains(&self.flexibility_saturation))
        {
            return Err(Error::invalid(
                "kinematic.flexibility_saturation",
                self.flexibility_saturation,
                "a fraction in [0, 1] (0 = uniform sampling)",
            ));
        }
        if !(self.manipulability_window_rad.is_finite()
            && (0.0..=std::f64::consts::PI).contains(&self.manipulability_window_rad))
        {
            return Err(Error::invalid(
                "kinematic.manipulability_window_rad",
                self.manipulability_window_rad,
                "an angle in [0, pi] rad (0 = off)",
            ));
        }
        if !(self.manipulability_threshold.is_finite() && self.manipulability_threshold >= 0.0) {
            return Err(Error::invalid(
                "kinematic.manipulability_threshold",
                self.manipulability_threshold,
                "a finite value >= 0 m^2",
            ));
        }
        Ok(())
    }
}

/// One arm configuration for an end-effector point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Joint angles (rad), inside the limits.
    pub q: Joints,
    /// End-effector orientation (rad, inertial): the one asked for (the pose's own for a 2-joint
    /// arm, whose orientation is not free).
    pub phi: Real,
    /// Elbow branch (+1 / −1; +1 for arms of more than 3 joints).
    pub branch: Real,
    /// Placement of every body.
    pub pose: ArmPose,
}

/// The kinematic layer for one robot, obstacle set and system centre of mass.
#[derive(Debug)]
pub struct KinematicLayer {
    /// The robot model (for the generalized Jacobian).
    pub robot: Robot,
    /// Its closed form.
    pub arm: PlanarArm,
    /// The obstacles.
    pub obstacles: ArmObstacles,
    /// Options.
    pub options: KinematicOptions,
    /// System centre of mass (m, inertial), fixed by zero momentum.
    pub com: Point2,
    /// Fixed seeds of the numerical IK that sample the self-motion (empty with a closed form).
    seeds: Vec<Joints>,
    /// The zero-momentum maps in closed form.
    momentum: PlanarMomentum,
}

impl KinematicLayer {
    /// Builds the layer (options validated).
    pub fn new(
        robot: Robot,
        obstacles: ArmObstacles,
        options: KinematicOptions,
        com: Point2,
    ) -> Result<KinematicLayer> {
        options.validate()?;
        let arm = PlanarArm::from_robot(&robot)?;
        let seeds = if arm.has_analytic_ik() {
            Vec::new()
        } else {
            numerical_ik::self_motion_seeds(&arm, SELF_MOTION_SEEDS)
        };
        let momentum = PlanarMomentum::new(&robot, &arm);
        Ok(KinematicLayer {
            momentum,
            robot,
            arm,
            obstacles,
            options,
            com,
            seeds,
        })
    }

    /// Number of joints of the arm.
    pub fn n_joints(&self) -> usize {
        self.arm.n_joints()
    }

    /// A scratch workspace for the functions that evaluate the model.
    pub fn data(&self) -> Data {
        Data::new(&self.robot)
    }

    /// Orientation `i` of the grid (rad): `2π i / orientation_samples`.
    pub fn orientation(&self, i: usize) -> Real {
        TAU * i as Real / self.options.orientation_samples as Real
    }

    /// The candidate of joints `q` (any representatives) for orientation φ and branch, with each
    /// joint's representative closest to `reference` inside the limits.
    fn candidate(
        &self,
        q: &[Real],
        phi: Real,
        branch: Real,
        theta0: Real,
        reference: &[Real],
    ) -> Option<Candidate> {
        let q = self.arm.within_limits(q, reference)?;
        let pose = self.arm.pose_com(&self.com, theta0, &q);
        let phi = if self.arm.orientation_is_free() {
            wrap(phi)
        } else {
            pose.phi
        };
        Some(Candidate {
            q,
            phi,
            branch,
            pose,
        })
    }

    /// The configuration for point `p`, orientation φ and branch at base attitude θ0, with each
    /// joint's representative closest to `reference` inside the limits; `None` when out of
    /// reach or outside the joint limits. With more than 3 joints: the numerical IK's solution
    /// reached from `reference` (the self-motion followed continuously).
    pub fn configuration(
        &self,
        p: &Point2,
        phi: Real,
        branch: Real,
        theta0: Real,
        reference: &[Real],
    ) -> Option<Candidate> {
        let q = if self.arm.has_analytic_ik() {
            self.arm.ik(p, phi, branch, theta0, &self.com)?
        } else {
            if branch != 1.0 {
                return None;
            }
            numerical_ik::solve(&self.arm, p, phi, theta0, &self.com, reference)?
        };
        self.candidate(&q, phi, branch, theta0, reference)
    }

    /// The configuration for point `p` in the elbow chart ([`super::elbow_chart`]): elbow angle
    /// γ (rad) and wrist side (±1) at base attitude θ0, representatives closest to `reference`
    /// inside the limits; its orientation is the one the configuration has, its branch the sign
    /// of γ. `None` when out of reach, outside the limits, or for arms without the chart.
    pub fn configuration_elbow(
        &self,
        p: &Point2,
        gamma: Real,
        side: Real,
        theta0: Real,
        reference: &[Real],
    ) -> Option<Candidate> {
        let q = super::elbow_chart::ik_elbow(&self.arm, p, gamma, side, theta0, &self.com)?;
        let q = self.arm.within_limits(&q, reference)?;
        let pose = self.arm.pose_com(&self.com, theta0, &q);
        Some(Candidate {
            q,
            phi: pose.phi,
            branch: self.arm.branch_of(&q),
            pose,
        })
    }

    /// Like [`KinematicLayer::configuration`], and every body at least `threshold` (m) from
    /// every obstacle when given. With more than 3 joints the self-motion is sampled: the
    /// solution from `reference` first, then those from the fixed seeds, the first clear one.
    pub fn configuration_clear(
        &self,
        p: &Point2,
        phi: Real,
        branch: Real,
        theta0: Real,
        reference: &[Real],
        threshold: Option<Real>,
    ) -> Option<Candidate> {
        let clear = |c: &Candidate| threshold.is_none_or(|t| self.is_clear(&c.pose, t));
        if self.arm.has_analytic_ik() {
            return self
                .configuration(p, phi, branch, theta0, reference)
                .filter(clear);
        }
        if let Some(c) = self
            .configuration(p, phi, branch, theta0, reference)
            .filter(clear)
        {
            return Some(c);
        }
        if branch != 1.0 {
            return None;
        }
        self.seeds.iter().find_map(|seed| {
            let q = numerical_ik::solve(&self.arm, p, phi, theta0, &self.com, seed)?;
            self.candidate(&q, phi, branch, theta0, reference)
                .filter(clear)
        })
    }

    /// `[θ0, q]` of a full configuration `[x0, y0, θ0, q1..qn]`, its length checked.
    fn split_full<'q>(&self, q_full: &'q [Real]) -> Result<(Real, &'q [Real])> {
        let n = self.n_joints();
        if q_full.len() != 3 + n {
            return Err(Error::invalid(
                "q",
                format!("{} values", q_full.len()),
                format!("[x0, y0, theta0] and {n} joint angles"),
            ));
        }
        Ok((q_full[2], &q_full[3..]))
    }

    /// Manipulability `sqrt(det(J* J*ᵀ))` (m²) of the position rows of the generalized Jacobian
    /// at full configuration `q_full` (`[x0, y0, θ0, q1..qn]`). `_data` is not needed by the
    /// closed form ([`PlanarMomentum`]); the callers' scratch stays in the signature.
    pub fn manipulability(&self, _data: &mut Data, q_full: &[Real]) -> Result<Real> {
        let (_, q) = self.split_full(q_full)?;
        Ok(self.momentum.manipulability(&self.arm, q))
    }

    /// The generalized Jacobian J* of the planar end-effector twist at `q_full`: rows ẋ, ẏ
    /// (m/rad) and the turn rate φ̇ (rad/rad) per joint rate, at zero momentum.
    pub fn twist_jacobian(&self, _data: &mut Data, q_full: &[Real]) -> Result<[Joints; 3]> {
        let (theta0, q) = self.split_full(q_full)?;
        Ok(self.momentum.twist_jacobian(&self.arm, theta0, q))
    }

    /// The attitude row of the zero-momentum base reaction at joints q: `θ̇0 = r(q) · q̇`
    /// (independent of the base pose).
    pub fn attitude_rate(&self, _data: &mut Data, q: &[Real]) -> Joints {
        self.momentum.attitude_rate(&self.arm, q)
    }

    /// Base attitude change (rad) when the joints move in a straight line from `qa` to `qb` at
    /// zero momentum: `∫ r(q(u)) · (qb − qa) du`, composite Simpson rule with one panel per
    /// 0.2 rad of the largest joint motion.
    pub fn attitude_change(&self, data: &mut Data, qa: &[Real], qb: &[Real]) -> Real {
        let n = self.n_joints();
        let dq = Joints::from_fn(n, |k| qb[k] - qa[k]);
        let span = dq.iter().fold(0.0, |m: Real, x| m.max(x.abs()));
        let panels = ((span / 0.2).ceil() as usize).max(1);
        let mut f = |u: Real| -> Real {
            let q = Joints::from_fn(n, |k| qa[k] + u * dq[k]);
            let r = self.attitude_rate(data, &q);
            (0..n).map(|k| r[k] * dq[k]).sum()
        };
        let h = 1.0 / panels as Real;
        // A panel's right end is the next panel's left end: reused where the two abscissae
        // `i h + h` and `(i + 1) h` are the same number (the sum is bit for bit the plain one).
        let mut right: Option<(Real, Real)> = None;
        (0..panels)
            .map(|i| {
                let u0 = i as Real * h;
                let left = match right {
                    Some((u, value)) if u == u0 => value,
                    _ => f(u0),
                };
                let mid = f(u0 + h / 2.0);
                let end = f(u0 + h);
                right = Some((u0 + h, end));
                h / 6.0 * (left + 4.0 * mid + end)
            })
            .sum()
    }

    /// Manipulability (m²) of a candidate.
    pub fn candidate_manipulability(&self, _data: &mut Data, c: &Candidate) -> Real {
        self.momentum.manipulability(&self.arm, &c.q)
    }

    /// True when every body is at least `threshold` (m) from every obstacle.
    pub fn is_clear(&self, pose: &ArmPose, threshold: Real) -> bool {
        self.obstacles.all_clear(&self.arm, pose, threshold)
    }

    /// Flexibility at `p` (fraction of grid orientations with a feasible branch), with the
    /// bodies required to keep `threshold` (m) from obstacles (`None`: links not checked, only
    /// reach and limits). Stops counting once `stop_at` orientations are feasible.
    pub fn flexibility(
        &self,
        p: &Point2,
        theta0: Real,
        threshold: Option<Real>,
        reference: &[Real],
        stop_at: usize,
    ) -> Real {
        let feasible = |phi: Real| {
            self.arm.branches().iter().any(|&br| {
                self.configuration_clear(p, phi, br, theta0, reference, threshold)
                    .is_some()
            })
        };
        if !self.arm.orientation_is_free() {
            // Every orientation of the grid has the same configurations.
            return if feasible(0.0) { 1.0 } else { 0.0 };
        }
        let n = self.options.orientation_samples;
        let mut count = 0;
        for i in 0..n {
            if feasible(self.orientation(i)) {
                count += 1;
                if count >= stop_at {
                    break;
                }
            }
        }
        count as Real / n as Real
    }

    /// For the maps of Figs. 12 and 14: per grid orientation, the largest manipulability (m²)
    /// over the feasible branches (`NaN` when no branch is feasible), and the flexibility.
    /// With more than 3 joints, per branch the first clear sample of the self-motion counts.
    pub fn orientation_table(
        &self,
        data: &mut Data,
        p: &Point2,
        theta0: Real,
        threshold: Real,
        reference: &[Real],
    ) -> (Vec<Real>, Real) {
        let n = self.options.orientation_samples;
        let mut out = vec![Real::NAN; n];
        let mut feasible = 0;
        for (i, slot) in out.iter_mut().enumerate() {
            let phi = self.orientation(i);
            for &br in self.arm.branches() {
                if let Some(c) =
                    self.configuration_clear(p, phi, br, theta0, reference, Some(threshold))
                {
                    let m = self.candidate_manipulability(data, &c);
                    if slot.is_nan() || m > *slot {
                        *slot = m;
                    }
                }
            }
            if !slot.is_nan() {
                feasible += 1;
            }
        }
        (out, feasible as Real / n as Real)
    }
}

impl ArmPlacement for KinematicLayer {
    fn robot(&self) -> &Robot {
        &self.robot
    }

    fn placement(&self, theta0: Real, q: &[Real]) -> (Vec<Real>, Point2) {
        let pose = self.arm.pose_com(&self.com, theta0, q);
        (full_q(&pose, q), pose.ee)
    }
}

/// `[x0, y0, θ0, q1..qn]` of a pose and its joint angles.
pub fn full_q(pose: &ArmPose, q: &[Real]) -> Vec<Real> {
    let mut v = vec![pose.base.x, pose.base.y, pose.theta0];
    v.extend_from_slice(q);
    v
}
