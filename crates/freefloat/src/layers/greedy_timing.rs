//! The paper's greedy policy of eqs. 15–16 on the velocity and acceleration at each waypoint
//! of the path (Fig. 10), with the path and the duration fixed: what the paper optimizes after
//! the energy layer — "the angular velocity and acceleration are optimized" waypoint by
//! waypoint, "repeated from the initial waypoint to the final one" until converged.
//!
//! **The freedom.** On a fixed joint path `q(s)` the joint velocity at a waypoint is
//! `q'(s) ṡ`, and the acceleration `q'(s) s̈ + q''(s) ṡ²`: choosing the path speed `ṡ` at each
//! waypoint chooses both (the acceleration between two waypoints follows from their
//! velocities, the paper's "via this acceleration and the velocity of the next waypoint"). The
//! speed is set through a time warp of the time law ([`crate::trajectory::time_warp`]): a
//! dilation `r_j` at each of the policy's waypoints (`r > 1` slower there, `r < 1` faster), the
//! duration kept. A straight path has as many waypoints to act on as a path with corners.
//!
//! **The model.** Along a fixed path the free-floating torques are exactly
//! `τ = A(s) s̈ + B(s) ṡ²` (`A` = inverse dynamics at rest with `q̈ = q'`, `B` = at the
//! zero-momentum velocity of `q'` with `q̈ = q''`; no gravity, no external wrench), the kinetic
//! energy (eq. 13) is `E(s) ṡ²` and the base rate `g(s) ṡ`. So a profile is scored without
//! any dynamics call: on a grid of the law's time, `ṡ = p / c`, `s̈ = q / c²` with
//! `p = ṡ_law / r`, `q = s̈_law / r² − ṡ_law r' / r³` and `c = T / ∫ r du`.
//!
//! **The choice** (the paper's wording and where the code reads it):
//! - the feasible velocities and accelerations (`q̇_feas`, `q̈_feas`): every joint within its
//!   velocity and torque limits at every grid point, the dilation positive and within
//!   [`DILATION_RANGE`];
//! - eq. 15 (energy) and eq. 16 (torque) are scored together with the base rate by their
//!   effect on the executed motion — peak |τ|, ∫‖τ‖² dt and peak |ω0| — as the soft maximum of
//!   their ratios to the unchanged profile's ([`score`], sharpness [`SOFTMAX_SHARPNESS`]): the
//!   peaks of velocity, acceleration and torque are what the paper's Figs. 19–21 compare before
//!   and after. (A per-waypoint energy minimum at a fixed duration would slow every early
//!   waypoint and rush the last ones: docs/decisions.md.)
//! - from the first waypoint to the last, each waypoint takes the dilation among
//!   `{r_j (1 + h), r_j / (1 + h)}` and the current one that scores lowest with the others
//!   fixed; a pass that changes nothing halves `h`; it stops below [`MIN_STEP`] or after
//!   [`MAX_PASSES`] passes (the paper's "until converged");
//! - its convergence rule: a result that does not lower all three ratios below 1 on the model
//!   is no change.

use crate::error::Result;
use crate::math::Real;
use crate::model::{inverse_dynamics, kinetic_energy, Data, Robot};
use crate::trajectory::plan_simulation::{zero_momentum_velocity, Reference};
use crate::trajectory::time_warp::TimeWarp;

/// Most waypoints of the policy (every m-th tracked waypoint, m the smallest that keeps at
/// most this many): the speed is a slow function of the arc length, and each waypoint is one
/// coordinate of a pass (the cost of a pass grows with the square of their number).
pub const MAX_WAYPOINTS: usize = 24;
/// Grid points of the model between two tracked waypoints.
pub const GRID_PER_WAYPOINT: usize = 4;
/// First multiplicative step h of the dilation (25 %).
pub const FIRST_STEP: Real = 0.25;
/// Smallest step (0.5 %): below it the profile has converged.
pub const MIN_STEP: Real = 0.005;
/// Most passes over the waypoints.
pub const MAX_PASSES: usize = 200;
/// Range of the dilation (a waypoint at most 4× slower or faster than the law).
pub const DILATION_RANGE: [Real; 2] = [0.25, 4.0];
/// Sharpness β of the soft maximum of the three ratios (β = 40: within 0.03 of the maximum
/// for three ratios).
pub const SOFTMAX_SHARPNESS: Real = 40.0;

/// The path model on a grid of the law's time (see the module documentation).
pub struct TimingModel {
    n: usize,
    duration: Real,
    knots: Vec<Real>,
    /// Grid: law time, quadrature weight, law speed and acceleration.
    u: Vec<Real>,
    w: Vec<Real>,
    sd: Vec<Real>,
    sdd: Vec<Real>,
    /// Per grid point: A and B (n each), E, g, q' (n).
    a: Vec<Real>,
    b: Vec<Real>,
    e: Vec<Real>,
    g: Vec<Real>,
    d1: Vec<Real>,
    vel_limit: Vec<Real>,
    tau_limit: Vec<Real>,
    weight_energy: Real,
    weight_torque: Real,
}

/// The executed metrics of a profile on the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimingMetrics {
    /// Peak |τ| over joints and grid (N m).
    pub peak_tau: Real,
    /// ∫‖τ‖² dt (N² m² s).
    pub tau_squared: Real,
    /// Peak |ω0| (rad/s).
    pub peak_omega: Real,
    /// ∫ (w_E T + w_τ ‖τ‖²) dt.
    pub objective: Real,
}

/// The policy's result.
#[derive(Debug, Clone, PartialEq)]
pub struct TimingChoice {
    /// The warp (`None`: no change, by the convergence rule or because nothing is feasible).
    pub warp: Option<TimeWarp>,
    /// The model's metrics of the unchanged profile.
    pub before: TimingMetrics,
    /// The model's metrics of the choice (the unchanged profile's when it is no change).
    pub after: TimingMetrics,
    /// The score (soft maximum of the ratios) of the choice; the unchanged profile's is about 1.
    pub score: Real,
    /// Passes run.
    pub passes: usize,
}

impl TimingModel {
    /// The model of `reference` (its law, not warped), with the policy's waypoints at the law
    /// times of every m-th waypoint of `reference.s`.
    pub fn new(
        reference: &Reference<'_>,
        weight_energy: Real,
        weight_torque: Real,
    ) -> Result<TimingModel> {
        let robot: &Robot = reference.arm.robot();
        let n = robot.n_joints();
        let law = &reference.law;
        let k = reference.s.len();
        let m = k.div_ceil(MAX_WAYPOINTS).max(1);
        let times = |step: usize| {
            let mut t: Vec<Real> = (0..k)
                .step_by(step)
                .map(|j| law.time_at(reference.s[j]))
                .collect();
            t.push(law.duration);
            t[0] = 0.0;
            t.dedup_by(|b, a| *b - *a <= 1e-9 * law.duration);
            t
        };
        let (knots, passages) = (times(m), times(1));
        let mut model = TimingModel {
            n,
            duration: law.duration,
            u: Vec::new(),
            w: Vec::new(),
            sd: Vec::new(),
            sdd: Vec::new(),
            a: Vec::new(),
            b: Vec::new(),
            e: Vec::new(),
            g: Vec::new(),
            d1: Vec::new(),
            vel_limit: (0..n).map(|i| robot.joint_body(i).velocity_limit).collect(),
            tau_limit: (0..n).map(|i| robot.joint_body(i).torque_limit).collect(),
            weight_energy,
            weight_torque,
            knots,
        };
        let mut data = Data::new(robot);
        let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let zero = vec![0.0; robot.nv()];
        let mut h_prev = 0.0;
        // The grid resolves every waypoint passage (the joint spline's q'' changes from one
        // waypoint to the next, and with it the torque).
        for j in 0..passages.len() - 1 {
            let (u0, u1) = (passages[j], passages[j + 1]);
            let h = (u1 - u0) / GRID_PER_WAYPOINT as Real;
            let last = j + 2 == passages.len();
            for i in 0..GRID_PER_WAYPOINT + usize::from(last) {
                let u = u0 + i as Real * h;
                // Trapezoid weights: a knot takes half of each segment beside it.
                let w = match (i, last && i == GRID_PER_WAYPOINT) {
                    (0, _) => 0.5 * (h_prev + h),
                    (_, true) => 0.5 * h,
                    _ => h,
                };
                let (s, sd, sdd) = law.eval(u);
                reference.spline.eval(s, &mut q, &mut d1, &mut d2);
                let (qf, _) = reference.arm.placement(reference.theta_at(s), &q);
                inverse_dynamics(robot, &mut data, &qf, &zero, &d1, None)?;
                model.a.extend_from_slice(data.tau_joints.as_slice());
                let v1 = zero_momentum_velocity(robot, &mut data, &qf, &d1)?;
                inverse_dynamics(robot, &mut data, &qf, &v1, &d2, None)?;
                model.b.extend_from_slice(data.tau_joints.as_slice());
                model.e.push(kinetic_energy(robot, &mut data, &qf, &v1)?);
                model.g.push(v1[2]);
                model.d1.extend_from_slice(&d1);
                model.u.push(u);
                model.w.push(w);
                model.sd.push(sd);
                model.sdd.push(sdd);
            }
            h_prev = h;
        }
        Ok(model)
    }

    /// The policy's waypoints (law times, s).
    pub fn knots(&self) -> &[Real] {
        &self.knots
    }

    /// Metrics of the dilations `r` at the knots; `None` when not feasible.
    pub fn metrics(&self, r: &[Real]) -> Option<TimingMetrics> {
        if r.iter()
            .any(|x| !(DILATION_RANGE[0]..=DILATION_RANGE[1]).contains(x))
        {
            return None;
        }
        let warp = TimeWarp::new(&self.knots, r).ok()?;
        let c = warp.scale();
        let n = self.n;
        let (mut peak_tau, mut tau2, mut peak_omega, mut obj) =
            (0.0 as Real, 0.0, 0.0 as Real, 0.0);
        for i in 0..self.u.len() {
            let (ri, dri) = warp.dilation(self.u[i]);
            let p = self.sd[i] / ri;
            let qq = self.sdd[i] / (ri * ri) - self.sd[i] * dri / (ri * ri * ri);
            let (sd, sdd) = (p / c, qq / (c * c));
            let mut t2 = 0.0;
            for k in 0..n {
                let tau = self.a[i * n + k] * sdd + self.b[i * n + k] * sd * sd;
                if tau.abs() > self.tau_limit[k]
                    || (self.d1[i * n + k] * sd).abs() > self.vel_limit[k]
                {
                    return None;
                }
                peak_tau = peak_tau.max(tau.abs());
                t2 += tau * tau;
            }
            let dt = c * ri * self.w[i];
            tau2 += t2 * dt;
            obj += (self.weight_energy * self.e[i] * sd * sd + self.weight_torque * t2) * dt;
            peak_omega = peak_omega.max((self.g[i] * sd).abs());
        }
        Some(TimingMetrics {
            peak_tau,
            tau_squared: tau2,
            peak_omega,
            objective: obj,
        })
    }

    /// The greedy policy (module documentation).
    pub fn choose(&self) -> TimingChoice {
        let k = self.knots.len();
        let mut r = vec![1.0; k];
        let Some(base) = self.metrics(&r) else {
            let nan = TimingMetrics {
                peak_tau: Real::NAN,
                tau_squared: Real::NAN,
                peak_omega: Real::NAN,
                objective: Real::NAN,
            };
            return TimingChoice {
                warp: None,
                before: nan,
                after: nan,
                score: Real::NAN,
                passes: 0,
            };
        };
        let score_of = |m: &TimingMetrics| score(m, &base);
        let mut best = score_of(&base);
        let (mut h, mut passes) = (FIRST_STEP, 0);
        while h >= MIN_STEP && passes < MAX_PASSES {
            passes += 1;
            let mut changed = false;
            for j in 0..k {
                let keep = r[j];
                let mut pick = (best, keep);
                for cand in [keep * (1.0 + h), keep / (1.0 + h)] {
                    r[j] = cand;
                    if let Some(m) = self.metrics(&r) {
                        let s = score_of(&m);
                        if s < pick.0 - 1e-12 {
                            pick = (s, cand);
                        }
                    }
                }
                r[j] = pick.1;
                if pick.1 != keep {
                    best = pick.0;
                    changed = true;
                }
            }
            if !changed {
                h *= 0.5;
            }
        }
        let after = self.metrics(&r).unwrap_or(base);
        let lowers_all = after.peak_tau < base.peak_tau
            && after.tau_squared < base.tau_squared
            && after.peak_omega < base.peak_omega;
        TimingChoice {
            warp: if lowers_all {
                TimeWarp::new(&self.knots, &r).ok()
            } else {
                None
            },
            before: base,
            after: if lowers_all { after } else { base },
            score: if lowers_all { best } else { 1.0 },
            passes,
        }
    }

    /// Duration of the law (s).
    pub fn duration(&self) -> Real {
        self.duration
    }
}

/// The soft maximum `(1/β) ln Σ exp(β ρ_k)` of the three ratios `ρ` to `base` (peak |τ|,
/// ∫‖τ‖² dt, peak |ω0|), shifted so that equal metrics score 1.
pub fn score(m: &TimingMetrics, base: &TimingMetrics) -> Real {
    let ratio = |a: Real, b: Real| if b > 0.0 { a / b } else { 1.0 };
    let rho = [
        ratio(m.peak_tau, base.peak_tau),
        ratio(m.tau_squared, base.tau_squared),
        ratio(m.peak_omega, base.peak_omega),
    ];
    let beta = SOFTMAX_SHARPNESS;
    let top = rho.iter().copied().fold(Real::NEG_INFINITY, Real::max);
    let lse = top
        + rho
            .iter()
            .map(|x| (beta * (x - top)).exp())
            .sum::<Real>()
            .ln()
            / beta;
    lse - (3.0 as Real).ln() / beta
}
