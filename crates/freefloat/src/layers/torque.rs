//! The torque layer (paper eqs. 15–16, Fig. 10): per tracked waypoint, choose the end-effector
//! orientation (the arm's redundancy) so that the kinetic energy changes little from waypoint to
//! waypoint and the joint torques stay small.
//!
//! Waypoint `j` (uniform along the end-effector path, time `t_j` from the time law) takes an
//! orientation `φ_0 + n h` on a lattice of step `h` (`φ_0` the start orientation), `n` within
//! `±M` steps of the orientation `φ̄_j` the tracking reached with the energy layer's vertex
//! orientations. A lattice orientation is feasible when its configuration exists at the
//! waypoint's predicted base attitude (from the tracking), respects the joint limits, keeps every
//! body clear by the checker's threshold (the tracked orientation, offset 0, as tracking
//! accepted it), is non-singular, and does not jump (≤ 0.5 rad per
//! joint) from the tracked configuration; waypoint 0 has only the start configuration, the last
//! keeps the approach range. The sequence changes its orientation step by at most one lattice
//! step per waypoint and by at most `R` steps in all ([`super::torque_select`]: a smooth
//! profile, so that what the finite differences score is what the joint spline executes).
//!
//! For a choice, joint rates and accelerations are finite differences on the non-uniform time
//! grid (three points, second order for the rate), with rest (`q̇ = q̈ = 0`) at both ends.
//! At waypoint j: `T_j = ½ q̇_jᵀ H*(q_j) q̇_j` (the generalized inertia of each candidate, as in
//! [`super::energy::system_energy`]), `τ_j` = free-floating inverse
//! dynamics at `(q_j, q̇_j, q̈_j)` with the zero-momentum base velocity
//! ([`zero_momentum_velocity`]), and the stage cost `(w_E T_j + w_τ ‖τ_j‖²) Δt_j`
//! (`Δt_j` = half the time between the neighbours: the trapezoid weights of
//! `∫ (w_E T + w_τ ‖τ‖²) dt`). Minimizing `T_j` is eq. 15's smallest energy step
//! `T_j − T_{j−1}` (the previous energy is fixed when `j`'s step is chosen); a sum of signed
//! steps would telescope to zero for a rest-to-rest motion, so the objective integrates the
//! energy itself.
//! The greedy policy and the exact DP over the lattice are in [`super::torque_select`].

use super::joint_vec::Joints;
use super::kinematic::{full_q, KinematicLayer};
use super::torque_select::Lattice;
use crate::error::{Error, Result};
use crate::layers::arm_checker::MAX_JOINT_STEP;
use crate::math::{Point2, Real};
use crate::model::{inverse_dynamics, Data};
use crate::trajectory::plan_simulation::zero_momentum_velocity;
use std::collections::HashMap;

/// Options of the torque layer (spec section `optimization`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueOptions {
    /// Lattice step h of the candidate orientations (rad), > 0.
    pub orientation_step_rad: Real,
    /// Lattice steps M on each side of the tracked orientation (the window has 2M + 1), ≤ 50.
    pub orientation_steps: usize,
    /// Largest orientation change per waypoint R, in lattice steps, in [1, 20].
    pub orientation_rate_steps: usize,
    /// Weight w_E of the energy change (1/J), ≥ 0.
    pub weight_energy: Real,
    /// Weight w_τ of the torque effort (1/(N² m² s)), ≥ 0.
    pub weight_torque: Real,
}

impl Default for TorqueOptions {
    /// h = 0.01 rad, M = 20 (±0.2 rad), R = 4 (0.04 rad per waypoint, 2 rad/m at 2 cm
    /// waypoints), w_E = 1 J⁻¹, w_τ = 1 (N² m² s)⁻¹.
    fn default() -> Self {
        TorqueOptions {
            orientation_step_rad: 0.01,
            orientation_steps: 20,
            orientation_rate_steps: 4,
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
        if self.orientation_steps > 50 {
            return Err(Error::invalid(
                "optimization.orientation_steps",
                self.orientation_steps,
                "an integer in [0, 50]",
            ));
        }
        if !(1..=20).contains(&self.orientation_rate_steps) {
            return Err(Error::invalid(
                "optimization.orientation_rate_steps",
                self.orientation_rate_steps,
                "an integer in [1, 20]",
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
    pub joints: &'a [Joints],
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
    /// Objective of the chosen sequence (NaN when no lattice sequence is feasible: the tracked
    /// orientations are kept).
    pub objective: Real,
    /// Objective the greedy policy reaches on the same lattice (NaN when it finds none).
    pub greedy_objective: Real,
    /// Candidates per waypoint.
    pub sizes: Vec<usize>,
    /// Objective of the unchanged profile (offset 0 everywhere) on the same lattice (+∞ when
    /// it is not feasible there).
    pub unchanged_objective: Real,
}

/// How [`torque_layer_with`] chooses on the lattice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Selection {
    /// The greedy policy of [`super::torque_select::Lattice::greedy`] (one scalar stage cost).
    Greedy,
    /// The exact DP.
    Dp,
    /// The paper's greedy as written ([`super::torque_select::Lattice::paper_greedy`]).
    Paper {
        /// Eq. 15's band (relative) before eq. 16 chooses.
        energy_band: Real,
        /// Score each step with its brake-and-hold continuation.
        lookahead: bool,
    },
}

struct Cand {
    phi: Real,
    q: Joints,
    q_full: Vec<Real>,
    /// `H*` (n × n, row-major).
    hstar: Vec<Real>,
}

/// The feasible lattice candidates of every waypoint, keyed by lattice index (sorted).
fn candidates(
    layer: &KinematicLayer,
    w: &TorqueWaypoints<'_>,
    options: &TorqueOptions,
    data: &mut Data,
) -> Result<Vec<Vec<(i64, Cand)>>> {
    let k = w.targets.len();
    let h = options.orientation_step_rad;
    let phi0 = w.phi[0];
    let mut out = Vec::with_capacity(k);
    let n = layer.n_joints();
    let make = |data: &mut Data, phi: Real, q: Joints, theta: Real| -> Result<Cand> {
        let pose = layer.arm.pose_com(&layer.com, theta, &q);
        let q_full = full_q(&pose, &q);
        crate::model::generalized_inertia(&layer.robot, data, &q_full)?;
        let hstar = (0..n * n).map(|i| data.hstar[(i / n, i % n)]).collect();
        Ok(Cand {
            phi,
            q,
            q_full,
            hstar,
        })
    };
    out.push(vec![(0, make(data, phi0, w.joints[0], w.theta0[0])?)]);
    let m = options.orientation_steps as i64;
    for j in 1..k {
        let mut set = Vec::new();
        for step in -m..=m {
            let phi = w.phi[j] + step as Real * h;
            if j + 1 == k {
                if let Some([lo, hi]) = w.approach_rad {
                    if lo + (phi - lo).rem_euclid(std::f64::consts::TAU) > hi {
                        continue;
                    }
                }
            }
            // Offset 0 is the tracked configuration itself, which tracking may have accepted
            // below the threshold (its fallback to d_safe): it is admitted as it is, so that the
            // lattice always holds the unchanged profile (its objective is the model's "before",
            // and the choice can never be forced off a waypoint it would rather keep).
            let threshold = (step != 0).then_some(w.threshold);
            let Some(c) = layer.configuration_clear(
                &w.targets[j],
                phi,
                w.branch,
                w.theta0[j],
                &w.joints[j],
                threshold,
            ) else {
                continue;
            };
            let continuous = (0..n).all(|i| (c.q[i] - w.joints[j][i]).abs() <= MAX_JOINT_STEP);
            if continuous
                && layer.candidate_manipulability(data, &c)
                    >= layer.options.manipulability_threshold
            {
                set.push((step, make(data, phi, c.q, w.theta0[j])?));
            }
        }
        out.push(set);
    }
    Ok(out)
}

/// Three-point rate and second difference at b between a (h1 before) and c (h2 after).
fn differences(qa: &[Real], qb: &[Real], qc: &[Real], h1: Real, h2: Real) -> (Joints, Joints) {
    let n = qb.len();
    let v = Joints::from_fn(n, |i| {
        -h2 / (h1 * (h1 + h2)) * qa[i]
            + (h2 - h1) / (h1 * h2) * qb[i]
            + h1 / (h2 * (h1 + h2)) * qc[i]
    });
    let a = Joints::from_fn(n, |i| {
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
    let selection = if exact { Selection::Dp } else { Selection::Greedy };
    torque_layer_with(layer, w, options, selection)
}

/// [`torque_layer`] with any [`Selection`].
pub fn torque_layer_with(
    layer: &KinematicLayer,
    w: &TorqueWaypoints<'_>,
    options: &TorqueOptions,
    selection: Selection,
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
    let n_joints = layer.n_joints();
    let mut data = Data::new(robot);
    let cands = candidates(layer, w, options, &mut data)?;
    let sizes: Vec<usize> = cands.iter().map(Vec::len).collect();
    let lookup: Vec<HashMap<i64, &Cand>> = cands
        .iter()
        .map(|set| set.iter().map(|(n, c)| (*n, c)).collect())
        .collect();
    let nodes: Vec<Vec<i64>> = cands
        .iter()
        .map(|set| set.iter().map(|(n, _)| *n).collect())
        .collect();
    let mut lattice = Lattice::new(options.orientation_rate_steps, nodes);
    for j in 0..k {
        let dt = 0.5 * (w.times[(j + 1).min(k - 1)] - w.times[j.saturating_sub(1)]);
        for t in lattice.triples(j) {
            let (n, r_in, r_out) = t;
            let cb = lookup[j][&n];
            let (qd, qdd) = if j == 0 || j + 1 == k {
                (Joints::zeros(n_joints), Joints::zeros(n_joints))
            } else {
                differences(
                    &lookup[j - 1][&(n - r_in)].q,
                    &cb.q,
                    &lookup[j + 1][&(n + r_out)].q,
                    w.times[j] - w.times[j - 1],
                    w.times[j + 1] - w.times[j],
                )
            };
            let mut energy = 0.0;
            for r in 0..n_joints {
                for s in 0..n_joints {
                    energy += qd[r] * cb.hstar[r * n_joints + s] * qd[s];
                }
            }
            let v = zero_momentum_velocity(robot, &mut data, &cb.q_full, &qd)?;
            inverse_dynamics(robot, &mut data, &cb.q_full, &v, &qdd, None)?;
            let tau2: Real = data.tau_joints.iter().map(|x| x * x).sum();
            lattice.set(
                j,
                t,
                options.weight_energy * 0.5 * energy * dt,
                options.weight_torque * tau2 * dt,
            );
        }
    }
    let g = lattice.greedy();
    let greedy_objective = g.as_ref().map_or(Real::NAN, |c| lattice.objective(c));
    let unchanged = lattice.objective(&lattice.unchanged());
    let choice = match selection {
        Selection::Dp => lattice.dp(),
        Selection::Greedy => g,
        Selection::Paper {
            energy_band,
            lookahead,
        } => lattice.paper_greedy(energy_band, lookahead).map(|c| c.0),
    };
    let Some(choice) = choice else {
        // No smooth lattice sequence is feasible: keep the tracked orientations.
        return Ok(TorqueLayerOutput {
            phis: w.phi.to_vec(),
            objective: Real::NAN,
            greedy_objective,
            sizes,
            unchanged_objective: unchanged,
        });
    };
    let objective = lattice.objective(&choice);
    Ok(TorqueLayerOutput {
        phis: choice
            .iter()
            .enumerate()
            .map(|(j, n)| lookup[j][n].phi)
            .collect(),
        objective,
        greedy_objective,
        sizes,
        unchanged_objective: unchanged,
    })
}
