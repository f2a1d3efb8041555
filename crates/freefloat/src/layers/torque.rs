//! The torque layer (paper eqs. 15–16, Fig. 10): per tracked waypoint, choose the end-effector
//! orientation (the arm's redundancy) so that the kinetic energy changes little from waypoint to
//! waypoint and the joint torques stay small.
//!
//! Waypoint `j` (uniform along the end-effector path, time `t_j` from the time law) gets the
//! candidate orientations `φ̄_j + m h`, `m = 0, −1, 1, …, ±M` (in that order of preference), where
//! `φ̄_j` is the orientation the energy layer led the tracking to. A candidate is kept when its
//! configuration exists at the waypoint's predicted base attitude (from the tracking), respects
//! the joint limits, keeps every body clear by the checker's threshold, is non-singular, and does
//! not jump (≤ 0.5 rad per joint) from the tracked configuration; waypoint 0 has only the start
//! configuration; the last keeps the approach range; a waypoint without any keeps the tracked
//! configuration.
//!
//! For a choice, joint rates and accelerations are finite differences on the non-uniform time
//! grid (three points, second order for the rate), with rest (`q̇ = q̈ = 0`) at both ends.
//! At waypoint j: `T_j = ½ q̇_jᵀ H*(q_j) q̇_j` (the generalized inertia of each candidate, as in
//! [`super::energy::system_energy`]), `τ_j` = free-floating inverse
//! dynamics at `(q_j, q̇_j, q̈_j)` with the zero-momentum base velocity
//! ([`zero_momentum_velocity`]), and the stage cost `w_E |T_j − T_{j−1}| + w_τ ‖τ_j‖² Δt_j`
//! (`Δt_j` = half the time between the neighbours: the trapezoid weights of `∫ ‖τ‖² dt`).
//! The greedy policy and the exact DP over the candidate sets are in [`super::torque_select`].

use super::kinematic::{full_q, KinematicLayer};
use super::planar_arm::N_JOINTS;
use super::torque_select::{dp, greedy, StageTables};
use crate::error::{Error, Result};
use crate::layers::arm_checker::MAX_JOINT_STEP;
use crate::math::{Point2, Real};
use crate::model::{inverse_dynamics, Data};
use crate::trajectory::plan_simulation::zero_momentum_velocity;

/// Options of the torque layer (spec section `optimization`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueOptions {
    /// Spacing h of the candidate orientations (rad), > 0.
    pub orientation_step_rad: Real,
    /// Candidates on each side M (the set has 2M + 1), ≤ 20.
    pub orientation_steps: usize,
    /// Weight w_E of the energy change (1/J), ≥ 0.
    pub weight_energy: Real,
    /// Weight w_τ of the torque effort (1/(N² m² s)), ≥ 0.
    pub weight_torque: Real,
}

impl Default for TorqueOptions {
    /// h = 0.05 rad, M = 4 (±0.2 rad), w_E = 1 J⁻¹, w_τ = 1 (N² m² s)⁻¹.
    fn default() -> Self {
        TorqueOptions {
            orientation_step_rad: 0.05,
            orientation_steps: 4,
            weight_energy: 1.0,
            weight_torque: 1.0,
        }
    }
}

impl TorqueOptions {
    /// Checks the ranges; errors name `optimization.<field>`.
    pub fn validate(&self) -> Result<()> {
        let h = self.orientation_step_rad;
        if !(h.is_finite() && h > 0.0 && h <= 1.0) {
            return Err(Error::invalid(
                "optimization.orientation_step_rad",
                h,
                "a step in (0, 1] rad",
            ));
        }
        if self.orientation_steps > 20 {
            return Err(Error::invalid(
                "optimization.orientation_steps",
                self.orientation_steps,
                "an integer in [0, 20]",
            ));
        }
        for (k, v) in [
            ("optimization.weight_energy", self.weight_energy),
            ("optimization.weight_torque", self.weight_torque),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::invalid(k, v, "a finite weight >= 0"));
            }
        }
        Ok(())
    }
}

/// The tracked waypoints the torque layer chooses over.
#[derive(Debug, Clone, Copy)]
pub struct TorqueWaypoints<'a> {
    /// End-effector waypoints (m, inertial).
    pub targets: &'a [Point2],
    /// Their times (s), increasing.
    pub times: &'a [Real],
    /// Predicted base attitude at each (rad).
    pub theta0: &'a [Real],
    /// Orientation of the tracked configuration at each (rad): the centre of the candidates.
    pub phi: &'a [Real],
    /// The tracked joint angles (rad); the first is the start configuration.
    pub joints: &'a [[Real; N_JOINTS]],
    /// Elbow branch of the path.
    pub branch: Real,
    /// Distance every body must keep from obstacles (m).
    pub threshold: Real,
    /// Allowed orientations at the last waypoint (rad), `None` = any.
    pub approach_rad: Option<[Real; 2]>,
}

/// Result of [`torque_layer`].
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueLayerOutput {
    /// The chosen orientation per waypoint (rad, continuous with the tracked ones).
    pub phis: Vec<Real>,
    /// Objective of the chosen sequence.
    pub objective: Real,
    /// Objective the greedy policy reaches on the same candidate sets.
    pub greedy_objective: Real,
    /// Candidates per waypoint.
    pub sizes: Vec<usize>,
}

struct Cand {
    phi: Real,
    q: [Real; N_JOINTS],
    q_full: Vec<Real>,
    hstar: [[Real; N_JOINTS]; N_JOINTS],
}

fn candidates(
    layer: &KinematicLayer,
    w: &TorqueWaypoints<'_>,
    options: &TorqueOptions,
    data: &mut Data,
) -> Result<Vec<Vec<Cand>>> {
    let k = w.targets.len();
    let mut out = Vec::with_capacity(k);
    let make = |data: &mut Data, phi: Real, q: [Real; N_JOINTS], theta: Real| -> Result<Cand> {
        let pose = layer.arm.pose_com(&layer.com, theta, &q);
        let q_full = full_q(&pose, &q);
        crate::model::generalized_inertia(&layer.robot, data, &q_full)?;
        let hstar = std::array::from_fn(|r| std::array::from_fn(|c| data.hstar[(r, c)]));
        Ok(Cand {
            phi,
            q,
            q_full,
            hstar,
        })
    };
    for j in 0..k {
        let mut set = Vec::new();
        if j > 0 {
            for i in 0..=2 * options.orientation_steps {
                let m = if i % 2 == 1 {
                    -(i.div_ceil(2) as Real)
                } else {
                    (i / 2) as Real
                };
                let phi = w.phi[j] + m * options.orientation_step_rad;
                if j + 1 == k {
                    if let Some([lo, hi]) = w.approach_rad {
                        if lo + (phi - lo).rem_euclid(std::f64::consts::TAU) > hi {
                            continue;
                        }
                    }
                }
                let Some(c) =
                    layer.configuration(&w.targets[j], phi, w.branch, w.theta0[j], &w.joints[j])
                else {
                    continue;
                };
                let continuous =
                    (0..N_JOINTS).all(|i| (c.q[i] - w.joints[j][i]).abs() <= MAX_JOINT_STEP);
                if continuous
                    && layer.is_clear(&c.pose, w.threshold)
                    && layer.candidate_manipulability(&c) >= layer.options.manipulability_threshold
                {
                    set.push(make(data, phi, c.q, w.theta0[j])?);
                }
            }
        }
        if set.is_empty() {
            set.push(make(data, w.phi[j], w.joints[j], w.theta0[j])?);
        }
        out.push(set);
    }
    Ok(out)
}

/// Three-point rate and second difference at b between a (h1 before) and c (h2 after).
fn differences(
    qa: &[Real; N_JOINTS],
    qb: &[Real; N_JOINTS],
    qc: &[Real; N_JOINTS],
    h1: Real,
    h2: Real,
) -> ([Real; N_JOINTS], [Real; N_JOINTS]) {
    let v = std::array::from_fn(|i| {
        -h2 / (h1 * (h1 + h2)) * qa[i]
            + (h2 - h1) / (h1 * h2) * qb[i]
            + h1 / (h2 * (h1 + h2)) * qc[i]
    });
    let a = std::array::from_fn(|i| {
        2.0 * (qa[i] / (h1 * (h1 + h2)) - qb[i] / (h1 * h2) + qc[i] / (h2 * (h1 + h2)))
    });
    (v, a)
}

/// Builds the candidate sets and the stage tables, then chooses with the greedy policy, or with
/// the DP when `exact` (the greedy objective is reported either way).
pub fn torque_layer(
    layer: &KinematicLayer,
    w: &TorqueWaypoints<'_>,
    options: &TorqueOptions,
    exact: bool,
) -> Result<TorqueLayerOutput> {
    options.validate()?;
    let k = w.targets.len();
    if k < 2
        || [w.times.len(), w.theta0.len(), w.phi.len(), w.joints.len()]
            .iter()
            .any(|&n| n != k)
        || w.times.windows(2).any(|t| t[1].is_nan() || t[1] <= t[0])
    {
        return Err(Error::invalid(
            "torque layer waypoints",
            format!("{k} waypoints"),
            "at least 2, with one time (increasing), attitude, orientation and configuration each",
        ));
    }
    let robot = &layer.robot;
    let mut data = Data::new(robot);
    let cands = candidates(layer, w, options, &mut data)?;
    let sizes: Vec<usize> = cands.iter().map(Vec::len).collect();
    let mut tables = StageTables::zeros(sizes.clone());
    for j in 0..k {
        let (na, nb, nc) = tables.dims(j);
        let dt = 0.5 * (w.times[(j + 1).min(k - 1)] - w.times[j.saturating_sub(1)]);
        for a in 0..na {
            for b in 0..nb {
                for c in 0..nc {
                    let cb = &cands[j][b];
                    let (qd, qdd) = if j == 0 || j + 1 == k {
                        ([0.0; N_JOINTS], [0.0; N_JOINTS])
                    } else {
                        differences(
                            &cands[j - 1][a].q,
                            &cb.q,
                            &cands[j + 1][c].q,
                            w.times[j] - w.times[j - 1],
                            w.times[j + 1] - w.times[j],
                        )
                    };
                    let mut t = 0.0;
                    for r in 0..N_JOINTS {
                        for s in 0..N_JOINTS {
                            t += qd[r] * cb.hstar[r][s] * qd[s];
                        }
                    }
                    let v = zero_momentum_velocity(robot, &mut data, &cb.q_full, &qd)?;
                    inverse_dynamics(robot, &mut data, &cb.q_full, &v, &qdd, None)?;
                    let tau2: Real = data.tau_joints.iter().map(|x| x * x).sum();
                    let i = tables.index(j, a, b, c);
                    tables.energy[j][i] = options.weight_energy * 0.5 * t;
                    tables.effort[j][i] = options.weight_torque * tau2 * dt;
                }
            }
        }
    }
    let g = greedy(&tables);
    let greedy_objective = tables.objective(&g);
    let (choice, objective) = if exact {
        let d = dp(&tables);
        let o = tables.objective(&d);
        (d, o)
    } else {
        (g, greedy_objective)
    };
    Ok(TorqueLayerOutput {
        phis: choice
            .iter()
            .enumerate()
            .map(|(j, &c)| cands[j][c].phi)
            .collect(),
        objective,
        greedy_objective,
        sizes,
    })
}
