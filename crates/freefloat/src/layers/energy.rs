//! Kinetic energy of the free-floating system at zero momentum (paper eq. 13), the
//! minimum-energy joint rate for a required end-effector velocity (and [`EnergyField`], its
//! lowest value over the orientations at a point: the energy map of Fig. 16), and the joint rate
//! a path with an orientation profile imposes ([`PathFrame`]).
//!
//! With zero momentum the base twist follows the joints, and eq. 13's sum over the base and the
//! links is `T = ½ q̇ᵀ H*(q) q̇` with the generalized inertia `H*` ([`generalized_inertia`]).
//! The arm is redundant, so an end-effector point velocity `v` (m/s, inertial) is produced by a
//! whole line of joint rates `J* q̇ = v` (`J*` = position rows of the generalized Jacobian). The one
//! of least kinetic energy is the `H*`-weighted pseudo-inverse solution
//! `q̇ = H*⁻¹ J*ᵀ (J* H*⁻¹ J*ᵀ)⁻¹ v`, with energy `T_min = ½ vᵀ (J* H*⁻¹ J*ᵀ)⁻¹ v` (Lagrange
//! multipliers of `min ½ q̇ᵀ H* q̇` s.t. `J* q̇ = v`).
//!
//! Along a planned path the redundancy is not free: tracking also prescribes the end-effector
//! orientation φ(s), so with the turn rate the joint rate is unique. [`PathFrame`] solves the full
//! `J* q' = [t̂; dφ/ds]` (position rows and the angular row `∂φ/∂q = 1 + r(q)`, base reaction
//! included) for the joint rate per unit path speed `q' = dq/ds`; the executed energy is then
//! `T = ½ ṡ² q'ᵀ H* q'` (the energy layer's model, [`super::path_energy`]).

use super::kinematic::{full_q, Candidate, KinematicLayer};
use super::planar_arm::N_JOINTS;
use crate::error::{Error, Result};
use crate::math::{Matrix3, Point2, Real, Vector2, Vector3};
use crate::model::{generalized_inertia, generalized_jacobian_and_inertia, Data, Robot};

/// `T = ½ q̇ᵀ H*(q) q̇` (J) at full configuration `q_full` for joint rates `qd` (rad/s).
pub fn system_energy(robot: &Robot, data: &mut Data, q_full: &[Real], qd: &[Real]) -> Result<Real> {
    generalized_inertia(robot, data, q_full)?;
    let n = robot.n_joints();
    if qd.len() != n {
        return Err(Error::invalid(
            "qd",
            format!("{} values", qd.len()),
            format!("one rate per joint ({n})"),
        ));
    }
    let mut t = 0.0;
    for i in 0..n {
        for j in 0..n {
            t += qd[i] * data.hstar[(i, j)] * qd[j];
        }
    }
    Ok(0.5 * t)
}

/// The minimum-energy joint rate for an end-effector velocity, and what it costs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinEnergyRate {
    /// `T_min` (J).
    pub energy: Real,
    /// The joint rates producing the velocity with that energy (rad/s).
    pub rate: [Real; N_JOINTS],
    /// Manipulability `sqrt(det(J* J*ᵀ))` at the configuration (m²), computed on the way.
    pub manipulability: Real,
}

/// [`MinEnergyRate`] at `q_full` (`[x0, y0, θ0, q1, q2, q3]`) for the end-effector velocity `v`
/// (m/s, inertial). `Ok(None)` at a singular configuration (`J* H*⁻¹ J*ᵀ` not invertible).
pub fn min_energy_rate(
    robot: &Robot,
    data: &mut Data,
    q_full: &[Real],
    v: &Vector2,
) -> Result<Option<MinEnergyRate>> {
    if robot.n_joints() != N_JOINTS {
        return Err(Error::invalid(
            "robot",
            format!("{} joints", robot.n_joints()),
            "a planar arm with 3 joints",
        ));
    }
    generalized_jacobian_and_inertia(robot, data, q_full)?;
    let j: [Vector3; 2] = [
        Vector3::new(data.jstar[(0, 0)], data.jstar[(0, 1)], data.jstar[(0, 2)]),
        Vector3::new(data.jstar[(1, 0)], data.jstar[(1, 1)], data.jstar[(1, 2)]),
    ];
    let manipulability = (j[0].norm_squared() * j[1].norm_squared() - j[0].dot(&j[1]).powi(2))
        .max(0.0)
        .sqrt();
    let h = Matrix3::from_fn(|r, c| data.hstar[(r, c)]);
    let Some(chol) = h.cholesky() else {
        return Ok(None);
    };
    // A = H*⁻¹ J*ᵀ (3 × 2, by columns), G = J* A (2 × 2, symmetric positive semi-definite).
    let a = [chol.solve(&j[0]), chol.solve(&j[1])];
    let g = [
        [j[0].dot(&a[0]), j[0].dot(&a[1])],
        [j[1].dot(&a[0]), j[1].dot(&a[1])],
    ];
    let det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
    let scale = g[0][0] * g[1][1];
    if det.is_nan() || det <= 1e-12 * scale.max(Real::MIN_POSITIVE) {
        return Ok(None);
    }
    // y = G⁻¹ v; q̇ = A y; T = ½ vᵀ y.
    let y = [
        (g[1][1] * v.x - g[0][1] * v.y) / det,
        (g[0][0] * v.y - g[1][0] * v.x) / det,
    ];
    let rate_v = a[0] * y[0] + a[1] * y[1];
    Ok(Some(MinEnergyRate {
        energy: 0.5 * (v.x * y[0] + v.y * y[1]),
        rate: [rate_v.x, rate_v.y, rate_v.z],
        manipulability,
    }))
}

/// What the energy of a path motion needs from one configuration, for any path direction and
/// turn rate: `J*` (3 × 3: end-effector point velocity and turn rate per joint rate, zero
/// momentum) inverted, and `H*`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathFrame {
    /// `J*⁻¹`: joint rate per (end-effector velocity, turn rate).
    jinv: Matrix3,
    /// `J*⁻ᵀ H* J*⁻¹`: twice the energy as a quadratic form in (velocity, turn rate).
    metric: Matrix3,
    /// Manipulability `sqrt(det(J*_p J*_pᵀ))` of the position rows (m²), computed on the way.
    pub manipulability: Real,
}

impl PathFrame {
    /// The frame at `q_full` (`[x0, y0, θ0, q1, q2, q3]`); `Ok(None)` where `J*` is singular
    /// (the end effector cannot move and turn independently).
    pub fn at(robot: &Robot, data: &mut Data, q_full: &[Real]) -> Result<Option<PathFrame>> {
        if robot.n_joints() != N_JOINTS || robot.task_dim() != 3 {
            return Err(Error::invalid(
                "robot",
                format!("{} joints", robot.n_joints()),
                "a planar arm with 3 joints",
            ));
        }
        generalized_jacobian_and_inertia(robot, data, q_full)?;
        let j = Matrix3::from_fn(|r, c| data.jstar[(r, c)]);
        let h = Matrix3::from_fn(|r, c| data.hstar[(r, c)]);
        let (p0, p1) = (j.row(0), j.row(1));
        let manipulability = (p0.norm_squared() * p1.norm_squared() - p0.dot(&p1).powi(2))
            .max(0.0)
            .sqrt();
        // Singular when the determinant is tiny against the product of the row norms (scale-free:
        // the position rows are in m/rad, the turn row in rad/rad).
        let rows: Real = (0..3).map(|r| j.row(r).norm()).product();
        let det = j.determinant();
        if det.is_nan() || det.abs() <= 1e-9 * rows {
            return Ok(None);
        }
        let Some(jinv) = j.try_inverse() else {
            return Ok(None);
        };
        Ok(Some(PathFrame {
            jinv,
            metric: jinv.transpose() * h * jinv,
            manipulability,
        }))
    }

    /// The joint rate per unit path speed `q' = dq/ds` (rad/m) that moves the end effector along
    /// unit `dir` while it turns at `dphi_ds` (rad/m).
    pub fn joint_rate(&self, dir: &Vector2, dphi_ds: Real) -> [Real; N_JOINTS] {
        let q = self.jinv * Vector3::new(dir.x, dir.y, dphi_ds);
        [q.x, q.y, q.z]
    }

    /// `½ q'ᵀ H* q'` for that rate: the kinetic energy per unit path speed squared
    /// (J per (m/s)², i.e. kg).
    pub fn energy(&self, dir: &Vector2, dphi_ds: Real) -> Real {
        let w = Vector3::new(dir.x, dir.y, dphi_ds);
        0.5 * w.dot(&(self.metric * w))
    }
}

/// The lowest-energy feasible configuration at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyChoice {
    /// `T_min` per unit speed (J per (m/s)²).
    pub energy: Real,
    /// The configuration attaining it.
    pub candidate: Candidate,
}

/// Energies of configurations of one kinematic layer (owns its model workspace).
pub struct EnergyField<'l> {
    layer: &'l KinematicLayer,
    /// Distance every body must keep from obstacles (m).
    threshold: Real,
    data: Data,
}

impl<'l> EnergyField<'l> {
    /// A field over `layer` with bodies required to keep `threshold` (m).
    pub fn new(layer: &'l KinematicLayer, threshold: Real) -> Self {
        EnergyField {
            layer,
            threshold,
            data: Data::new(&layer.robot),
        }
    }

    /// `T_min(q, dir)` of a configuration (no feasibility test); `None` when singular.
    fn energy_of(&mut self, c: &Candidate, dir: &Vector2) -> Option<(Real, Real)> {
        let q = full_q(&c.pose, &c.q);
        // The candidate's q is finite and of the right length: the model cannot reject it.
        let r = min_energy_rate(&self.layer.robot, &mut self.data, &q, dir).ok()??;
        Some((r.energy, r.manipulability))
    }

    /// The feasible configuration of least `T_min` per unit speed along `dir` at `p` (base
    /// attitude θ0, joint representatives nearest `reference`) over the orientation grid and
    /// `branches`; `None` when no configuration is feasible.
    pub fn best(
        &mut self,
        p: &Point2,
        dir: &Vector2,
        theta0: Real,
        reference: &[Real; 3],
        branches: &[Real],
    ) -> Option<EnergyChoice> {
        let layer = self.layer;
        let grid: Vec<Real> = (0..layer.options.orientation_samples)
            .map(|i| layer.orientation(i))
            .collect();
        self.best_over(p, dir, theta0, reference, branches, &grid)
    }

    /// As [`EnergyField::best`], over the given orientations (rad) instead of the grid.
    pub fn best_over(
        &mut self,
        p: &Point2,
        dir: &Vector2,
        theta0: Real,
        reference: &[Real; 3],
        branches: &[Real],
        orientations: &[Real],
    ) -> Option<EnergyChoice> {
        let layer = self.layer;
        let mut best: Option<EnergyChoice> = None;
        for &phi in orientations {
            for &br in branches {
                let Some(c) = layer.configuration(p, phi, br, theta0, reference) else {
                    continue;
                };
                if !layer.is_clear(&c.pose, self.threshold) {
                    continue;
                }
                let Some((e, m)) = self.energy_of(&c, dir) else {
                    continue;
                };
                if m < layer.options.manipulability_threshold {
                    continue;
                }
                if best.is_none_or(|b| e < b.energy) {
                    best = Some(EnergyChoice {
                        energy: e,
                        candidate: c,
                    });
                }
            }
        }
        best
    }
}
