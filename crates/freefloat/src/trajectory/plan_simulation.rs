//! From the tracked joint path to a timed trajectory and its simulation.
//!
//! [`Reference`] composes the joint spline `q(s)` with the time law `s(t)`:
//! `q̇ = q'(s) ṡ`, `q̈ = q''(s) ṡ² + q'(s) s̈`; the base attitude is the cubic Hermite
//! interpolant of the integrated θ0(s) (values and `dθ0/ds` at the waypoints), the base position
//! follows from the fixed centre of mass, and the base velocity from the zero-momentum map
//! `v_b = −H_b⁻¹ H_bm q̇`. Torques come from free-floating inverse dynamics (the base acceleration
//! is the one a free base takes). [`simulate_plan`] integrates the full dynamics `H a + C v =
//! [0; τ]` from rest under the written torques (the rows of the sampled trajectory, interpolated
//! as [`super::torque_profile`] says: open loop, what a replay of trajectory.csv executes), plus
//! a joint PD on the reference only when `kp` or `kd` is set.

use super::interpolation::CubicSpline;
use super::simulation::{simulate_grid, Integrator};
use super::torque_profile::TorqueProfile;
use super::time_law::TimeLaw;
use super::time_warp::TimeWarp;
use crate::error::{Error, Result};
use crate::math::{Point2, Real};
use crate::model::{base_reaction_map, inverse_dynamics, Data, Robot};

/// Options of the simulation stage.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanSimulationOptions {
    /// RK4 step of the full-dynamics simulation (s).
    pub dt_s: Real,
    /// Output sample period of the trajectory and the simulation (s).
    pub sample_dt_s: Real,
    /// Joint PD stiffness on the reference (N m / rad), ≥ 0.
    pub kp: Real,
    /// Joint PD damping on the reference (N m s / rad), ≥ 0.
    pub kd: Real,
}

impl Default for PlanSimulationOptions {
    /// 10 ms RK4 step, output rows at most 10 ms apart, pure feed-forward (kp = kd = 0): the
    /// simulation is the open-loop replay of the written torques (issue 12; docs/decisions.md).
    fn default() -> Self {
        PlanSimulationOptions {
            dt_s: 0.01,
            sample_dt_s: 0.01,
            kp: 0.0,
            kd: 0.0,
        }
    }
}

impl PlanSimulationOptions {
    /// Checks the ranges; errors name `simulation.<field>`.
    pub fn validate(&self) -> Result<()> {
        if !(self.dt_s.is_finite() && self.dt_s > 0.0 && self.dt_s <= 1.0) {
            return Err(Error::invalid(
                "simulation.dt_s",
                self.dt_s,
                "a step in (0, 1] s",
            ));
        }
        if !(self.sample_dt_s.is_finite() && self.sample_dt_s >= self.dt_s) {
            return Err(Error::invalid(
                "simulation.sample_dt_s",
                self.sample_dt_s,
                format!("a finite period >= simulation.dt_s ({} s)", self.dt_s),
            ));
        }
        for (k, v) in [("simulation.kp", self.kp), ("simulation.kd", self.kd)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::invalid(k, v, "a finite gain >= 0"));
            }
        }
        Ok(())
    }
}

/// What a [`Reference`] needs of the arm it moves: the model, and where the base is for given
/// joints and attitude (the fixed system centre of mass places it). Implemented by the capture
/// layers' arm; this module knows nothing more of it.
pub trait ArmPlacement: Sync {
    /// The robot model.
    fn robot(&self) -> &Robot;
    /// The full configuration `[x0, y0, θ0, q]` and the end effector (m, inertial) for
    /// attitude θ0 (rad) and joints `q` (rad).
    fn placement(&self, theta0: Real, q: &[Real]) -> (Vec<Real>, Point2);
}

/// The reference motion (see the module documentation).
pub struct Reference<'l> {
    /// The arm (model and base placement).
    pub arm: &'l dyn ArmPlacement,
    /// Joint spline in s.
    pub spline: CubicSpline,
    /// Waypoint arc lengths (m).
    pub s: Vec<Real>,
    /// θ0 at the waypoints (rad).
    pub theta0: Vec<Real>,
    /// dθ0/ds at the waypoints (rad/m).
    pub dtheta0_ds: Vec<Real>,
    /// The time law.
    pub law: TimeLaw,
    /// A warp of the law's time (the greedy timing; `None`: the law as it is). It keeps the
    /// law's duration.
    pub warp: Option<TimeWarp>,
}

/// One reference state.
#[derive(Debug, Clone, PartialEq)]
pub struct RefState {
    /// `[x0, y0, θ0, q]`.
    pub q: Vec<Real>,
    /// `[ẋ0, ẏ0, θ̇0, q̇]`.
    pub v: Vec<Real>,
    /// Joint accelerations (rad/s²).
    pub a_joints: Vec<Real>,
    /// Arc length (m).
    pub s: Real,
    /// End effector (m, inertial).
    pub ee: Point2,
}

impl Reference<'_> {
    /// θ0 at arc length s (Hermite between waypoints).
    pub fn theta_at(&self, s: Real) -> Real {
        let n = self.s.len();
        let s = s.clamp(self.s[0], self.s[n - 1]);
        let i = self.s.partition_point(|&x| x <= s).clamp(1, n - 1) - 1;
        let h = self.s[i + 1] - self.s[i];
        let u = (s - self.s[i]) / h;
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * self.theta0[i]
            + (u3 - 2.0 * u2 + u) * h * self.dtheta0_ds[i]
            + (-2.0 * u3 + 3.0 * u2) * self.theta0[i + 1]
            + (u3 - u2) * h * self.dtheta0_ds[i + 1]
    }

    /// Number of joints.
    fn n_joints(&self) -> usize {
        self.arm.robot().n_joints()
    }

    /// Joints and full configuration at arc length s.
    pub fn config_at(&self, s: Real) -> (Vec<Real>, Vec<Real>) {
        let n = self.n_joints();
        let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.spline.eval(s, &mut q, &mut d1, &mut d2);
        let (full, _) = self.arm.placement(self.theta_at(s), &q);
        (q, full)
    }

    /// `(s, ṡ, s̈)` at time t (s): the time law, through the warp when there is one.
    pub fn path_at(&self, t: Real) -> (Real, Real, Real) {
        match &self.warp {
            None => self.law.eval(t),
            Some(w) => {
                let (u, du, ddu) = w.eval(t);
                let (s, sd, sdd) = self.law.eval(u);
                (s, sd * du, sdd * du * du + sd * ddu)
            }
        }
    }

    /// The time (s) at which the reference reaches arc length `s` (m).
    pub fn time_at(&self, s: Real) -> Real {
        let u = self.law.time_at(s);
        self.warp.as_ref().map_or(u, |w| w.time_of(u))
    }

    /// The state at time t (s); `data` is a workspace of the robot.
    pub fn state(&self, data: &mut Data, t: Real) -> Result<RefState> {
        let (s, sd, sdd) = self.path_at(t);
        let n = self.n_joints();
        let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.spline.eval(s, &mut q, &mut d1, &mut d2);
        let (qf, ee) = self.arm.placement(self.theta_at(s), &q);
        let qd: Vec<Real> = (0..n).map(|k| d1[k] * sd).collect();
        let v = zero_momentum_velocity(self.arm.robot(), data, &qf, &qd)?;
        Ok(RefState {
            q: qf,
            v,
            a_joints: (0..n).map(|k| d2[k] * sd * sd + d1[k] * sdd).collect(),
            s,
            ee,
        })
    }
}

/// The full velocity `[ẋ0, ẏ0, θ̇0, q̇]` at `q_full` for joint rates `qd` at zero momentum: the
/// base twist `v_b = −H_b⁻¹ H_bm q̇` (the base terms every consumer of free-floating inverse
/// dynamics along a joint motion needs).
pub fn zero_momentum_velocity(
    robot: &Robot,
    data: &mut Data,
    q_full: &[Real],
    qd: &[Real],
) -> Result<Vec<Real>> {
    base_reaction_map(robot, data, q_full)?;
    let n = qd.len();
    let mut v = vec![0.0; 3 + n];
    for i in 0..3 {
        v[i] = -(0..n).map(|k| data.base_map[(i, k)] * qd[k]).sum::<Real>();
    }
    v[3..].copy_from_slice(qd);
    Ok(v)
}

/// The timed trajectory at the output sample rate (row-major).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Trajectory {
    /// Times (s).
    pub t: Vec<Real>,
    /// Arc length at each sample (m).
    pub s: Vec<Real>,
    /// Configurations (rows of nq).
    pub q: Vec<Real>,
    /// Velocities (rows of nv).
    pub v: Vec<Real>,
    /// Accelerations (rows of nv): base from free-floating inverse dynamics, then joints.
    pub a: Vec<Real>,
    /// Joint torques (rows of n_joints, N m).
    pub tau: Vec<Real>,
    /// End effector (rows of 2, m, inertial).
    pub ee: Vec<Real>,
}

/// Sample times `0, dt, 2 dt, …` and T itself.
pub fn sample_times(duration: Real, dt: Real) -> Vec<Real> {
    let n = (duration / dt).floor() as usize;
    let mut t: Vec<Real> = (0..=n).map(|i| i as Real * dt).collect();
    if duration - t[t.len() - 1] > 1e-9 * dt.max(1.0) {
        t.push(duration);
    }
    t
}

/// Most output rows of a trajectory (bounded before allocating: `duration / sample_dt_s`).
pub const MAX_ROWS: Real = 2.0e6;

/// The reference at the output sample rate, with torques from free-floating inverse dynamics.
pub fn sample_trajectory(reference: &Reference<'_>, sample_dt: Real) -> Result<Trajectory> {
    let robot = reference.arm.robot();
    let mut data = Data::new(robot);
    let mut out = Trajectory::default();
    let rows = reference.law.duration / sample_dt;
    if !(rows <= MAX_ROWS) {
        return Err(Error::invalid(
            "simulation.sample_dt_s",
            sample_dt,
            format!(
                "a period giving at most {MAX_ROWS} rows over the {:.3} s motion",
                reference.law.duration
            ),
        ));
    }
    let law = &reference.law;
    // Where τ(t) is not smooth: the waypoint passages (the natural spline's q''' jumps) and the
    // switching times of a trapezoidal law (s̈ jumps).
    let mut knots: Vec<Real> = reference.s[1..reference.s.len().saturating_sub(1)]
        .iter()
        .map(|&s| reference.time_at(s))
        .collect();
    if law.kind == super::time_law::TimeLawKind::Trapezoidal {
        let ta = super::time_law::TRAPEZOID_ACCEL_FRACTION * law.duration;
        let at = |u: Real| reference.warp.as_ref().map_or(u, |w| w.time_of(u));
        knots.extend([at(ta), at(law.duration - ta)]);
    }
    for t in super::torque_profile::knot_sample_times(&knots, law.duration, sample_dt) {
        let st = reference.state(&mut data, t)?;
        inverse_dynamics(robot, &mut data, &st.q, &st.v, &st.a_joints, None)?;
        out.t.push(t);
        out.s.push(st.s);
        out.q.extend_from_slice(&st.q);
        out.v.extend_from_slice(&st.v);
        out.a.extend_from_slice(data.a.as_slice());
        out.tau.extend_from_slice(data.tau_joints.as_slice());
        out.ee.extend_from_slice(&[st.ee.x, st.ee.y]);
    }
    Ok(out)
}

/// The simulated run.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct PlanSimulation {
    /// Times (s).
    pub t: Vec<Real>,
    /// Configurations (rows of nq).
    pub q: Vec<Real>,
    /// Velocities (rows of nv).
    pub v: Vec<Real>,
    /// End effector (rows of 2, m, inertial).
    pub ee: Vec<Real>,
    /// Distance of the simulated end effector from the reference at the same time (m).
    pub ee_error: Vec<Real>,
    /// Largest |L(t) − L(0)| about the inertial origin (kg m²/s).
    pub angular_momentum_drift: Real,
    /// Largest |P(t) − P(0)| (kg m/s).
    pub linear_momentum_drift: Real,
}

/// Simulates the full dynamics from rest at the start of `reference` under the torques of
/// `traj` (its rows from [`sample_trajectory`], interpolated by [`TorqueProfile`]), plus the
/// joint PD on the reference when `options.kp` or `options.kd` is positive. RK4 steps of at most
/// `dt_s` inside each row interval; the state is recorded at every row.
pub fn simulate_plan(
    reference: &Reference<'_>,
    traj: &Trajectory,
    options: &PlanSimulationOptions,
) -> Result<PlanSimulation> {
    options.validate()?;
    let robot = reference.arm.robot();
    let (nq, nv) = (robot.nq(), robot.nv());
    let mut data = Data::new(robot);
    let start = reference.state(&mut data, 0.0)?;
    let mut failure: Option<Error> = None;
    let (kp, kd) = (options.kp, options.kd);
    let feedback = kp > 0.0 || kd > 0.0;
    let profile = TorqueProfile::new(&traj.t, &traj.tau, robot.n_joints());
    let mut law = |_k: usize, t: Real, q: &[Real], v: &[Real], tau: &mut [Real]| {
        profile.eval(t, tau);
        if !feedback {
            return;
        }
        match reference.state(&mut data, t) {
            Ok(st) => {
                for j in 0..tau.len() {
                    tau[j] += kp * (st.q[3 + j] - q[3 + j]) + kd * (st.v[3 + j] - v[3 + j]);
                }
            }
            Err(e) => {
                failure.get_or_insert(e);
            }
        }
    };
    // RK4 steps of at most dt_s inside each row interval (`sub` per interval): every step stays
    // inside one quadratic piece of the profile and the run ends at the duration exactly.
    let rows = &traj.t;
    let intervals = rows.len().saturating_sub(1);
    let widest = rows.windows(2).map(|w| w[1] - w[0]).fold(0.0, Real::max);
    let sub = ((widest / options.dt_s - 1e-9).ceil().max(1.0)) as usize;
    let time = |k: usize| -> Real {
        let (i, j) = (k / sub, k % sub);
        if i >= intervals {
            return rows[intervals];
        }
        rows[i] + (rows[i + 1] - rows[i]) * j as Real / sub as Real
    };
    let sim = simulate_grid(
        robot,
        &start.q,
        &vec![0.0; nv],
        &mut law,
        intervals * sub,
        &time,
        Integrator::Rk4,
        sub,
    )?;
    if let Some(e) = failure {
        return Err(e);
    }
    let mut out = PlanSimulation {
        angular_momentum_drift: sim.drift.angular_momentum,
        linear_momentum_drift: sim.drift.linear_momentum,
        ..Default::default()
    };
    let mut data = Data::new(robot);
    for (i, &t) in sim.t.iter().enumerate() {
        let ee = Point2::new(sim.ee[3 * i], sim.ee[3 * i + 1]);
        let r = reference.state(&mut data, t)?;
        out.t.push(t);
        out.q.extend_from_slice(&sim.q[i * nq..(i + 1) * nq]);
        out.v.extend_from_slice(&sim.v[i * nv..(i + 1) * nv]);
        out.ee.extend_from_slice(&[ee.x, ee.y]);
        out.ee_error.push((ee - r.ee).norm());
    }
    Ok(out)
}
