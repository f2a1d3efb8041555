//! The kinematic layer (paper §4.1, Figs. 8, 12, 14): for an end-effector point, the set of
//! feasible arm configurations over a grid of end-effector orientations in [0, 2π) and both elbow
//! branches (analytic inverse kinematics of the redundant planar arm, [`PlanarArm::ik`]). A
//! configuration is feasible when it respects the joint limits and no link, nor the base, comes
//! closer than the required distance to an obstacle (exact distances, [`ArmObstacles`]).
//!
//! - flexibility = fraction of grid orientations with at least one feasible branch (Fig. 12);
//! - manipulability = `sqrt(det(J* J*ᵀ))` of the two position rows of the generalized Jacobian
//!   `J*` (m²), computed by [`generalized_jacobian()`]; below the threshold a configuration counts
//!   as singular and is not used (Fig. 14).
//!
//! The base attitude θ0 and the system centre of mass are inputs: the base position follows from
//! them (zero momentum, [`PlanarArm::base_for`]).

use super::arm_collision::ArmObstacles;
use super::planar_arm::{wrap, ArmPose, PlanarArm, N_JOINTS};
use crate::error::{Error, Result};
use crate::math::{Point2, Real};
use crate::model::{base_reaction_map, generalized_jacobian, Data, Robot};
use std::f64::consts::TAU;
use std::sync::Mutex;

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
}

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
    pub q: [Real; N_JOINTS],
    /// End-effector orientation (rad, inertial).
    pub phi: Real,
    /// Elbow branch (+1 / −1).
    pub branch: Real,
    /// Placement of every body.
    pub pose: ArmPose,
}

/// The kinematic layer for one robot, obstacle set and system centre of mass.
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
    data: Mutex<Data>,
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
        let data = Mutex::new(Data::new(&robot));
        Ok(KinematicLayer {
            robot,
            arm,
            obstacles,
            options,
            com,
            data,
        })
    }

    /// Orientation `i` of the grid (rad): `2π i / orientation_samples`.
    pub fn orientation(&self, i: usize) -> Real {
        TAU * i as Real / self.options.orientation_samples as Real
    }

    /// The configuration for point `p`, orientation φ and branch at base attitude θ0, with each
    /// joint's representative closest to `reference` inside the limits; `None` when out of
    /// reach or outside the joint limits.
    pub fn configuration(
        &self,
        p: &Point2,
        phi: Real,
        branch: Real,
        theta0: Real,
        reference: &[Real; N_JOINTS],
    ) -> Option<Candidate> {
        let q = self.arm.ik(p, phi, branch, theta0, &self.com)?;
        let q = self.arm.within_limits(&q, reference)?;
        let pose = self.arm.pose_com(&self.com, theta0, &q);
        Some(Candidate {
            q,
            phi: wrap(phi),
            branch,
            pose,
        })
    }

    /// Manipulability `sqrt(det(J* J*ᵀ))` (m²) of the position rows of the generalized Jacobian
    /// at full configuration `q_full` (`[x0, y0, θ0, q1, q2, q3]`).
    pub fn manipulability(&self, q_full: &[Real]) -> Result<Real> {
        let mut data = self.data.lock().unwrap_or_else(|e| e.into_inner());
        generalized_jacobian(&self.robot, &mut data, q_full)?;
        let j = &data.jstar;
        let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
        for k in 0..N_JOINTS {
            a += j[(0, k)] * j[(0, k)];
            b += j[(0, k)] * j[(1, k)];
            c += j[(1, k)] * j[(1, k)];
        }
        Ok((a * c - b * b).max(0.0).sqrt())
    }

    /// The generalized Jacobian J* of the planar end-effector twist at `q_full`: rows ẋ, ẏ
    /// (m/rad) and the turn rate φ̇ (rad/rad) per joint rate, at zero momentum.
    pub fn twist_jacobian(&self, q_full: &[Real]) -> Result<[[Real; N_JOINTS]; 3]> {
        let mut data = self.data.lock().unwrap_or_else(|e| e.into_inner());
        generalized_jacobian(&self.robot, &mut data, q_full)?;
        let j = &data.jstar;
        Ok(std::array::from_fn(|r| std::array::from_fn(|k| j[(r, k)])))
    }

    /// The attitude row of the zero-momentum base reaction at joints q: `θ̇0 = r(q) · q̇`
    /// (independent of the base pose).
    pub fn attitude_rate(&self, q: &[Real; N_JOINTS]) -> [Real; N_JOINTS] {
        let mut data = self.data.lock().unwrap_or_else(|e| e.into_inner());
        let full = [0.0, 0.0, 0.0, q[0], q[1], q[2]];
        // A finite q of the right length: the model cannot reject it.
        if base_reaction_map(&self.robot, &mut data, &full).is_err() {
            return [0.0; N_JOINTS];
        }
        std::array::from_fn(|k| -data.base_map[(2, k)])
    }

    /// Base attitude change (rad) when the joints move in a straight line from `qa` to `qb` at
    /// zero momentum: `∫ r(q(u)) · (qb − qa) du`, composite Simpson rule with one panel per
    /// 0.2 rad of the largest joint motion.
    pub fn attitude_change(&self, qa: &[Real; N_JOINTS], qb: &[Real; N_JOINTS]) -> Real {
        let dq: [Real; N_JOINTS] = std::array::from_fn(|k| qb[k] - qa[k]);
        let span = dq.iter().fold(0.0, |m: Real, x| m.max(x.abs()));
        let panels = ((span / 0.2).ceil() as usize).max(1);
        let f = |u: Real| -> Real {
            let q = std::array::from_fn(|k| qa[k] + u * dq[k]);
            let r = self.attitude_rate(&q);
            (0..N_JOINTS).map(|k| r[k] * dq[k]).sum()
        };
        let h = 1.0 / panels as Real;
        (0..panels)
            .map(|i| {
                let u0 = i as Real * h;
                h / 6.0 * (f(u0) + 4.0 * f(u0 + h / 2.0) + f(u0 + h))
            })
            .sum()
    }

    /// Manipulability (m²) of a candidate.
    pub fn candidate_manipulability(&self, c: &Candidate) -> Real {
        let full = full_q(&c.pose, &c.q);
        // The candidate's q is finite and of the right length: the model cannot reject it.
        self.manipulability(&full).unwrap_or(0.0)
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
        reference: &[Real; N_JOINTS],
        stop_at: usize,
    ) -> Real {
        let n = self.options.orientation_samples;
        let mut count = 0;
        for i in 0..n {
            let phi = self.orientation(i);
            let ok = [1.0, -1.0].iter().any(|&br| {
                self.configuration(p, phi, br, theta0, reference)
                    .is_some_and(|c| threshold.is_none_or(|t| self.is_clear(&c.pose, t)))
            });
            if ok {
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
    pub fn orientation_table(
        &self,
        p: &Point2,
        theta0: Real,
        threshold: Real,
        reference: &[Real; N_JOINTS],
    ) -> (Vec<Real>, Real) {
        let n = self.options.orientation_samples;
        let mut out = vec![Real::NAN; n];
        let mut feasible = 0;
        for (i, slot) in out.iter_mut().enumerate() {
            let phi = self.orientation(i);
            for br in [1.0, -1.0] {
                if let Some(c) = self.configuration(p, phi, br, theta0, reference) {
                    if self.is_clear(&c.pose, threshold) {
                        let m = self.candidate_manipulability(&c);
                        if slot.is_nan() || m > *slot {
                            *slot = m;
                        }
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

/// `[x0, y0, θ0, q1..q3]` of a pose and its joint angles.
pub fn full_q(pose: &ArmPose, q: &[Real; N_JOINTS]) -> Vec<Real> {
    let mut v = vec![pose.base.x, pose.base.y, pose.theta0];
    v.extend_from_slice(q);
    v
}
