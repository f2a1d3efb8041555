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
//!
//! Arms of other lengths than 3 joints: with more joints the full task still leaves a
//! redundancy, and [`PathFrame`] takes its least-energy rate `q' = H*⁻¹ J*ᵀ (J* H*⁻¹ J*ᵀ)⁻¹ w`
//! (`w = [t̂; dφ/ds]`); a 2-joint arm cannot prescribe its turn rate, so its rate solves the
//! position rows alone, `q' = J*_p⁻¹ t̂`.

use super::joint_vec::{Joints, MAX_JOINTS};
use super::kinematic::{full_q, Candidate, KinematicLayer};
use crate::error::{Error, Result};
use crate::math::{DMatrix, Matrix3, Point2, Real, Vector2, Vector3};
use crate::model::{generalized_inertia, generalized_jacobian_and_inertia, Data, Robot};
use nalgebra::SMatrix;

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
    pub rate: Joints,
    /// Manipulability `sqrt(det(J* J*ᵀ))` at the configuration (m²), computed on the way.
    pub manipulability: Real,
}

/// [`MinEnergyRate`] at `q_full` (`[x0, y0, θ0, q1..qn]`) for the end-effector velocity `v`
/// (m/s, inertial). `Ok(None)` at a singular configuration (`J* H*⁻¹ J*ᵀ` not invertible).
pub fn min_energy_rate(
    robot: &Robot,
    data: &mut Data,
    q_full: &[Real],
    v: &Vector2,
) -> Result<Option<MinEnergyRate>> {
    check_planar_arm(robot)?;
    generalized_jacobian_and_inertia(robot, data, q_full)?;
    if robot.n_joints() != 3 {
        return Ok(min_energy_rate_general(data, robot.n_joints(), v));
    }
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
        rate: Joints::from_slice(rate_v.as_slice()),
        manipulability,
    }))
}

/// The capture arms these functions serve: planar, 2 to [`MAX_JOINTS`] joints.
fn check_planar_arm(robot: &Robot) -> Result<()> {
    if !(2..=MAX_JOINTS).contains(&robot.n_joints()) || robot.task_dim() != 3 {
        return Err(Error::invalid(
            "robot",
            format!(
                "{} joints, task dimension {}",
                robot.n_joints(),
                robot.task_dim()
            ),
            format!("a planar arm with 2 to {MAX_JOINTS} joints"),
        ));
    }
    Ok(())
}

/// [`min_energy_rate`] for an arm of `n` ≠ 3 joints (the same formula with dynamic sizes; the
/// 3-joint arm keeps its fixed-size arithmetic), `J*` and `H*` already in `data`.
fn min_energy_rate_general(data: &Data, n: usize, v: &Vector2) -> Option<MinEnergyRate> {
    let jp = DMatrix::from_fn(2, n, |r, c| data.jstar[(r, c)]);
    let (p0, p1) = (jp.row(0), jp.row(1));
    let manipulability = (p0.norm_squared() * p1.norm_squared() - p0.dot(&p1).powi(2))
        .max(0.0)
        .sqrt();
    let h = DMatrix::from_fn(n, n, |r, c| data.hstar[(r, c)]);
    let chol = h.cholesky()?;
    let a = chol.solve(&jp.transpose());
    let g = &jp * &a;
    let det = g[(0, 0)] * g[(1, 1)] - g[(0, 1)] * g[(1, 0)];
    let scale = g[(0, 0)] * g[(1, 1)];
    if det.is_nan() || det <= 1e-12 * scale.max(Real::MIN_POSITIVE) {
        return None;
    }
    let y = [
        (g[(1, 1)] * v.x - g[(0, 1)] * v.y) / det,
        (g[(0, 0)] * v.y - g[(1, 0)] * v.x) / det,
    ];
    let rate = a.column(0) * y[0] + a.column(1) * y[1];
    Some(MinEnergyRate {
        energy: 0.5 * (v.x * y[0] + v.y * y[1]),
        rate: Joints::from_slice(rate.as_slice()),
        manipulability,
    })
}

/// What the energy of a path motion needs from one configuration, for any path direction and
/// turn rate: `J*` (3 × 3: end-effector point velocity and turn rate per joint rate, zero
/// momentum) inverted, and `H*` (for other arms the rate map of the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathFrame {
    /// Joint rate per (end-effector velocity, turn rate).
    jinv: RateMap,
    /// `J*⁻ᵀ H* J*⁻¹`: twice the energy as a quadratic form in (velocity, turn rate).
    metric: Matrix3,
    /// Manipulability `sqrt(det(J*_p J*_pᵀ))` of the position rows (m²), computed on the way.
    pub manipulability: Real,
}

/// The joint rate per (end-effector velocity, turn rate) of a [`PathFrame`].
#[derive(Debug, Clone, Copy, PartialEq)]
enum RateMap {
    /// `J*⁻¹` of the 3-joint arm.
    Square(Matrix3),
    /// The rate map of an arm of `n` ≠ 3 joints (rows beyond `n` are zero).
    General(usize, SMatrix<Real, MAX_JOINTS, 3>),
}

impl PathFrame {
    /// The frame at `q_full` (`[x0, y0, θ0, q1..qn]`); `Ok(None)` where `J*` is singular
    /// (the end effector cannot move and turn independently; for a 2-joint arm, move).
    pub fn at(robot: &Robot, data: &mut Data, q_full: &[Real]) -> Result<Option<PathFrame>> {
        check_planar_arm(robot)?;
        generalized_jacobian_and_inertia(robot, data, q_full)?;
        if robot.n_joints() != 3 {
            return Ok(Self::general(data, robot.n_joints()));
        }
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
            jinv: RateMap::Square(jinv),
            metric: jinv.transpose() * h * jinv,
            manipulability,
        }))
    }

    /// The frame of an arm of `n` ≠ 3 joints, `J*` and `H*` already in `data`.
    fn general(data: &Data, n: usize) -> Option<PathFrame> {
        let rows = if n == 2 { 2 } else { 3 };
        let j = DMatrix::from_fn(rows, n, |r, c| data.jstar[(r, c)]);
        let h = DMatrix::from_fn(n, n, |r, c| data.hstar[(r, c)]);
        let (p0, p1) = (j.row(0), j.row(1));
        let manipulability = (p0.norm_squared() * p1.norm_squared() - p0.dot(&p1).powi(2))
            .max(0.0)
            .sqrt();
        // Least-energy right inverse H⁻¹ Jᵀ (J H⁻¹ Jᵀ)⁻¹ (for the square 2-joint position rows
        // it is J⁻¹ itself); singular on the same scale-free test as the 3-joint arm's.
        let a = h.clone().cholesky()?.solve(&j.transpose());
        let g = &j * &a;
        let scale: Real = (0..rows).map(|r| g[(r, r)]).product();
        let det = g.determinant();
        if det.is_nan() || det.abs() <= 1e-18 * scale.abs() {
            return None;
        }
        let map = &a * g.try_inverse()?;
        let mut full = SMatrix::<Real, MAX_JOINTS, 3>::zeros();
        for r in 0..n {
            for c in 0..rows {
                full[(r, c)] = map[(r, c)];
            }
        }
        let used = full.rows(0, n).into_owned();
        let metric = used.transpose() * &h * &used;
        Some(PathFrame {
            jinv: RateMap::General(n, full),
            metric: Matrix3::from_fn(|r, c| metric[(r, c)]),
            manipulability,
        })
    }

    /// The joint rate per unit path speed `q' = dq/ds` (rad/m) that moves the end effector along
    /// unit `dir` while it turns at `dphi_ds` (rad/m; ignored by a 2-joint arm).
    pub fn joint_rate(&self, dir: &Vector2, dphi_ds: Real) -> Joints {
        let w = Vector3::new(dir.x, dir.y, dphi_ds);
        match &self.jinv {
            RateMap::Square(jinv) => Joints::from_slice((jinv * w).as_slice()),
            RateMap::General(n, map) => {
                let q = map * w;
                Joints::from_slice(&q.as_slice()[..*n])
            }
        }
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
        reference: &[Real],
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
        reference: &[Real],
        branches: &[Real],
        orientations: &[Real],
    ) -> Option<EnergyChoice> {
        let layer = self.layer;
        let mut best: Option<EnergyChoice> = None;
        for &phi in orientations {
            for &br in branches {
                let Some(c) =
                    layer.configuration_clear(p, phi, br, theta0, reference, Some(self.threshold))
                else {
                    continue;
                };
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
