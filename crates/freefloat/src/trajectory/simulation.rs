//! Simulation of the free-floating robot.
//!
//! - [`simulate`]: the full dynamics `H a + C v = [0; τ]` under joint torques, integrated with
//!   fixed-step RK4 ([`Integrator::Rk4`]) or with RK4 followed by a projection onto the invariants
//!   ([`Integrator::Rk4Projected`], energy-respecting: the system momentum is restored exactly and
//!   the kinetic energy is put back on the work balance `E = E0 + ∫ τ·q̇_m dt`; see Hairer, Lubich,
//!   Wanner, *Geometric Numerical Integration*, §IV.4 on projection methods).
//! - [`reduced_kinematics`]: the zero-momentum reduced kinematics — the base motion that follows
//!   from a prescribed joint motion, `v_b = −H_b⁻¹ H_bm q̇_m`, integrated with RK4.
//!
//! Both report the drift of momentum, energy and system centre of mass.

// Index loops over state components mirror the RK4 formulas; keep them.
#![allow(clippy::needless_range_loop)]

use crate::error::{Error, Result};
use crate::math::{Real, Vector3};
use crate::model::cholesky::solve_vector_in_place;
use crate::model::configuration::q_dot_unchecked as q_dot;
use crate::model::crba::crba_after_kinematics;
use crate::model::energy::kinetic_energy_after_velocities;
use crate::model::forward_dynamics::forward_dynamics_after_kinematics;
use crate::model::generalized_jacobian::base_map_after_crba;
use crate::model::kinematics::{forward_kinematics_unchecked, velocities_unchecked};
use crate::model::momentum::momentum_after_velocities;
use crate::model::{BaseKind, Data, Robot};

/// A joint torque law `τ(k, t, q, v)`: writes the joint torques (N m or N) into its last argument.
/// `k` is the index of the step being taken (its RK4 stages have t ∈ [k dt, (k + 1) dt]), so a
/// zero-order-hold controller can use `k` without guessing on which side of a step boundary t is.
pub type TorqueLaw<'a> = dyn FnMut(usize, Real, &[Real], &[Real], &mut [Real]) + 'a;

/// The integrator of [`simulate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Classical fixed-step 4th-order Runge–Kutta on (q, v); the base quaternion is renormalized
    /// after each step.
    #[default]
    Rk4,
    /// RK4, then a projection of v that restores the momentum exactly and the energy balance.
    Rk4Projected,
}

impl std::str::FromStr for Integrator {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "rk4" => Ok(Integrator::Rk4),
            "rk4_projected" => Ok(Integrator::Rk4Projected),
            other => Err(Error::invalid("integrator", other, "rk4, rk4_projected")),
        }
    }
}

/// Options of [`simulate`] and [`reduced_kinematics`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationOptions {
    /// Fixed time step, s.
    pub dt_s: Real,
    /// Duration, s (rounded to a whole number of steps).
    pub duration_s: Real,
    /// Integrator of the full dynamics.
    pub integrator: Integrator,
    /// Record every this many steps (the first and last states are always recorded).
    pub record_every: usize,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        SimulationOptions {
            dt_s: 1e-3,
            duration_s: 1.0,
            integrator: Integrator::Rk4,
            record_every: 1,
        }
    }
}

/// Largest deviation of each invariant over a run (all in SI units).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drift {
    /// max_t |P(t) − P(0)|, kg m/s.
    pub linear_momentum: Real,
    /// max_t |L_O(t) − L_O(0)| (about the inertial origin), kg m²/s.
    pub angular_momentum: Real,
    /// max_t |E(t) − E(0) − W(t)|, J (W = work of the joint torques).
    pub energy: Real,
    /// `energy / max(E(0), max_t E(t))` (0 when the system is at rest).
    pub energy_relative: Real,
    /// max_t |c(t) − c(0) − ċ(0) t|, m (the system CoM moves uniformly).
    pub com: Real,
}

/// The recorded run: row-major arrays, one row per recorded sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SimulationResult {
    /// Sample times, s.
    pub t: Vec<Real>,
    /// Configurations (rows of nq).
    pub q: Vec<Real>,
    /// Velocities (rows of nv).
    pub v: Vec<Real>,
    /// End-effector position, inertial frame (rows of 3), m.
    pub ee: Vec<Real>,
    /// System centre of mass, inertial frame (rows of 3), m.
    pub com: Vec<Real>,
    /// Linear momentum (rows of 3), kg m/s.
    pub linear_momentum: Vec<Real>,
    /// Angular momentum about the inertial origin (rows of 3), kg m²/s.
    pub angular_momentum: Vec<Real>,
    /// Kinetic energy, J.
    pub energy: Vec<Real>,
    /// Work done by the joint torques since t = 0, J.
    pub work: Vec<Real>,
    /// Largest drift of the invariants over the run (computed at every step, not only recorded ones).
    pub drift: Drift,
}

/// Tracks the invariants at every step and records samples.
struct Recorder {
    p0: Vector3,
    l0: Vector3,
    c0: Vector3,
    c_dot0: Vector3,
    e0: Real,
    e_max: Real,
    drift: Drift,
}

impl Recorder {
    fn new(robot: &Robot, data: &mut Data, q: &[Real], v: &[Real]) -> Recorder {
        forward_kinematics_unchecked(robot, data, q);
        velocities_unchecked(robot, data, v);
        let m = momentum_after_velocities(robot, data);
        let e0 = kinetic_energy_after_velocities(robot, data);
        Recorder {
            p0: m.linear,
            l0: m.angular_origin,
            c0: m.com,
            c_dot0: m.com_velocity,
            e0,
            e_max: e0,
            drift: Drift::default(),
        }
    }

    /// Updates the drift at time `t` (kinematics and velocities of `data` must be current).
    fn observe(
        &mut self,
        robot: &Robot,
        data: &Data,
        t: Real,
        work: Real,
        out: Option<&mut SimulationResult>,
    ) {
        let m = momentum_after_velocities(robot, data);
        let e = kinetic_energy_after_velocities(robot, data);
        self.e_max = self.e_max.max(e);
        let d = &mut self.drift;
        d.linear_momentum = d.linear_momentum.max((m.linear - self.p0).norm());
        d.angular_momentum = d.angular_momentum.max((m.angular_origin - self.l0).norm());
        d.energy = d.energy.max((e - self.e0 - work).abs());
        d.com = d.com.max((m.com - self.c0 - self.c_dot0 * t).norm());
        d.energy_relative = if self.e_max > 0.0 {
            d.energy / self.e_max
        } else {
            0.0
        };
        if let Some(r) = out {
            r.t.push(t);
            r.ee.extend_from_slice(data.ee.pos.as_slice());
            r.com.extend_from_slice(m.com.as_slice());
            r.linear_momentum.extend_from_slice(m.linear.as_slice());
            r.angular_momentum
                .extend_from_slice(m.angular_origin.as_slice());
            r.energy.push(e);
            r.work.push(work);
        }
    }
}

fn check_options(o: &SimulationOptions) -> Result<usize> {
    if !(o.dt_s.is_finite() && o.dt_s > 0.0) {
        return Err(Error::invalid("dt_s", o.dt_s, "> 0"));
    }
    if !(o.duration_s.is_finite() && o.duration_s >= 0.0) {
        return Err(Error::invalid("duration_s", o.duration_s, ">= 0"));
    }
    if o.record_every == 0 {
        return Err(Error::invalid("record_every", 0, ">= 1"));
    }
    let steps = (o.duration_s / o.dt_s).round();
    if steps > 1e9 {
        return Err(Error::invalid("duration_s / dt_s", steps, "<= 1e9 steps"));
    }
    Ok(steps as usize)
}

/// Buffers of one RK4 step, allocated once per run.
struct Rk4Work {
    qdot: [Vec<Real>; 4],
    acc: [Vec<Real>; 4],
    q_stage: Vec<Real>,
    v_stage: Vec<Real>,
    tau: Vec<Real>,
}

/// Evaluates (q̇, a) at (q, v) with torques from `torque`, and returns the torque power τ·q̇_m.
#[allow(clippy::too_many_arguments)]
fn dynamics_rhs(
    robot: &Robot,
    data: &mut Data,
    step: usize,
    t: Real,
    q: &[Real],
    v: &[Real],
    torque: &mut TorqueLaw<'_>,
    tau: &mut [Real],
    qdot: &mut [Real],
    acc: &mut [Real],
) -> Result<Real> {
    torque(step, t, q, v, tau);
    crate::error::ensure_finite("tau", tau)?;
    forward_kinematics_unchecked(robot, data, q);
    forward_dynamics_after_kinematics(robot, data, v, tau, None)?;
    acc.copy_from_slice(data.a.as_slice());
    q_dot(robot, q, v, qdot);
    let nvb = robot.nv_base();
    Ok(tau.iter().zip(&v[nvb..]).map(|(t, w)| t * w).sum())
}

/// Simulates the full free-floating dynamics from (q0, v0) for `options.duration_s` under the
/// joint torques `torque(k, t, q, v, τ_out)` (N m or N; evaluated at every RK4 stage).
pub fn simulate(
    robot: &Robot,
    q0: &[Real],
    v0: &[Real],
    torque: &mut TorqueLaw<'_>,
    options: &SimulationOptions,
) -> Result<SimulationResult> {
    let steps = check_options(options)?;
    let dt = options.dt_s;
    simulate_grid(
        robot,
        q0,
        v0,
        torque,
        steps,
        &|k| k as Real * dt,
        options.integrator,
        options.record_every,
    )
}

/// [`simulate`] on a given time grid: `steps` RK4 steps from `time(k)` to `time(k + 1)`
/// (`time(0) = 0`, increasing), recording every `record_every` steps and the last. The capture
/// pipeline steps on the rows of its trajectory (trajectory/torque_profile.rs).
#[allow(clippy::too_many_arguments)]
pub fn simulate_grid(
    robot: &Robot,
    q0: &[Real],
    v0: &[Real],
    torque: &mut TorqueLaw<'_>,
    steps: usize,
    time: &dyn Fn(usize) -> Real,
    integrator: Integrator,
    record_every: usize,
) -> Result<SimulationResult> {
    robot.check_q("q0", q0)?;
    robot.check_v("v0", v0)?;
    if record_every == 0 {
        return Err(Error::invalid("record_every", 0, ">= 1"));
    }
    let (nq, nv, n) = (robot.nq(), robot.nv(), robot.n_joints());
    let mut data = Data::new(robot);
    let mut w = Rk4Work {
        qdot: [vec![0.0; nq], vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]],
        acc: [vec![0.0; nv], vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]],
        q_stage: vec![0.0; nq],
        v_stage: vec![0.0; nv],
        tau: vec![0.0; n],
    };
    let mut q = q0.to_vec();
    let mut v = v0.to_vec();
    normalize_quaternion(robot, &mut q);
    let mut rec = Recorder::new(robot, &mut data, &q, &v);
    let (p_target, l_target) = (rec.p0, rec.l0);
    let mut result = SimulationResult::default();
    let mut work = 0.0;
    forward_kinematics_unchecked(robot, &mut data, &q);
    velocities_unchecked(robot, &mut data, &v);
    record_state(&mut result, &q, &v);
    rec.observe(robot, &data, 0.0, work, Some(&mut result));
    for step in 0..steps {
        let t = time(step);
        let dt = time(step + 1) - t;
        let mut power = [0.0; 4];
        for stage in 0..4 {
            let (h, t_stage) = match stage {
                0 => (0.0, t),
                1 | 2 => (0.5 * dt, t + 0.5 * dt),
                _ => (dt, t + dt),
            };
            for i in 0..nq {
                w.q_stage[i] = if stage == 0 {
                    q[i]
                } else {
                    q[i] + h * w.qdot[stage - 1][i]
                };
            }
            for i in 0..nv {
                w.v_stage[i] = if stage == 0 {
                    v[i]
                } else {
                    v[i] + h * w.acc[stage - 1][i]
                };
            }
            let rest = &mut w.qdot[stage..];
            let rest_a = &mut w.acc[stage..];
            power[stage] = dynamics_rhs(
                robot,
                &mut data,
                step,
                t_stage,
                &w.q_stage,
                &w.v_stage,
                torque,
                &mut w.tau,
                &mut rest[0],
                &mut rest_a[0],
            )?;
        }
        for i in 0..nq {
            q[i] +=
                dt / 6.0 * (w.qdot[0][i] + 2.0 * w.qdot[1][i] + 2.0 * w.qdot[2][i] + w.qdot[3][i]);
        }
        for i in 0..nv {
            v[i] += dt / 6.0 * (w.acc[0][i] + 2.0 * w.acc[1][i] + 2.0 * w.acc[2][i] + w.acc[3][i]);
        }
        work += dt / 6.0 * (power[0] + 2.0 * power[1] + 2.0 * power[2] + power[3]);
        normalize_quaternion(robot, &mut q);
        if integrator == Integrator::Rk4Projected {
            project(
                robot,
                &mut data,
                &q,
                &mut v,
                &p_target,
                &l_target,
                rec.e0 + work,
            )?;
        }
        forward_kinematics_unchecked(robot, &mut data, &q);
        velocities_unchecked(robot, &mut data, &v);
        let record = (step + 1) % record_every == 0 || step + 1 == steps;
        if record {
            record_state(&mut result, &q, &v);
        }
        rec.observe(
            robot,
            &data,
            t + dt,
            work,
            if record { Some(&mut result) } else { None },
        );
    }
    result.drift = rec.drift;
    Ok(result)
}

fn record_state(r: &mut SimulationResult, q: &[Real], v: &[Real]) {
    r.q.extend_from_slice(q);
    r.v.extend_from_slice(v);
}

fn normalize_quaternion(robot: &Robot, q: &mut [Real]) {
    if robot.base_kind == BaseKind::Spatial {
        let n = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
        for e in &mut q[3..7] {
            *e /= n;
        }
    }
}

/// Projects `v` (at `q`) onto the invariant manifold: first the base velocity is corrected so the
/// momentum (P, L_O) equals its initial value; then the joint rates are scaled (with the base
/// velocity re-solved to keep the momentum) so that the kinetic energy equals `energy_target`.
/// At fixed base momentum p_b, `T = ½ p_bᵀ H_b⁻¹ p_b + ½ q̇_mᵀ H* q̇_m`, so scaling q̇_m by s scales
/// only the second term, by s².
fn project(
    robot: &Robot,
    data: &mut Data,
    q: &[Real],
    v: &mut [Real],
    p_target: &Vector3,
    l_target: &Vector3,
    energy_target: Real,
) -> Result<()> {
    let nvb = robot.nv_base();
    let n = robot.n_joints();
    forward_kinematics_unchecked(robot, data, q);
    crba_after_kinematics(robot, data);
    base_map_after_crba(robot, data)?; // factors H_b into data.hb_factor
                                       // Generalized base momentum wanted: p_b = S_bᵀ h_target, h_target = [L; P] at data.origin.
                                       // The motion subspace is at the base reference point `data.origin`: move L_O there.
    let target = crate::model::spatial::Force {
        ang: *l_target - data.origin.cross(p_target),
        lin: *p_target,
    };
    let mut pb = [0.0; 6];
    for (i, item) in pb.iter_mut().enumerate().take(nvb) {
        *item = data.s[i].dot(&target);
    }
    // v_b = H_b⁻¹ (p_b − H_bm q̇_m) = H_b⁻¹ p_b − base_map q̇_m.
    data.scratch.fill(0.0);
    for i in 0..nvb {
        data.scratch[i] = pb[i];
    }
    solve_vector_in_place(&data.hb_factor, nvb, &mut data.scratch);
    let mut vb_momentum = [0.0; 6];
    vb_momentum[..nvb].copy_from_slice(&data.scratch.as_slice()[..nvb]);
    let set_base = |v: &mut [Real], data: &Data| {
        for i in 0..nvb {
            let mut s = vb_momentum[i];
            for j in 0..n {
                s -= data.base_map[(i, j)] * v[nvb + j];
            }
            v[i] = s;
        }
    };
    set_base(v, data);
    // Energy split: T_p = ½ p_bᵀ H_b⁻¹ p_b, T_int = T − T_p.
    let t_p: Real = 0.5 * (0..nvb).map(|i| pb[i] * vb_momentum[i]).sum::<Real>();
    velocities_unchecked(robot, data, v);
    let t_total = kinetic_energy_after_velocities(robot, data);
    let t_int = t_total - t_p;
    let wanted = energy_target - t_p;
    if t_int > 1e-300 && wanted > 0.0 {
        let s = (wanted / t_int).sqrt();
        for x in &mut v[nvb..] {
            *x *= s;
        }
        set_base(v, data);
    }
    Ok(())
}

/// Result of [`reduced_kinematics`]: row-major arrays, one row per sample (every step).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReducedResult {
    /// Sample times, s.
    pub t: Vec<Real>,
    /// Configurations (rows of nq): the base part integrated, the joint part as prescribed.
    pub q: Vec<Real>,
    /// Velocities (rows of nv): the base part from the momentum map, the joints as prescribed.
    pub v: Vec<Real>,
    /// End-effector position, inertial frame (rows of 3), m.
    pub ee: Vec<Real>,
    /// Drift of momentum and CoM (energy is not conserved under a prescribed motion; `energy` = 0).
    pub drift: Drift,
}

/// Integrates the zero-momentum reduced kinematics: the joints follow the samples `joint_q`,
/// `joint_v` (rows of n_joints, at times 0, dt, 2 dt, …; cubic Hermite in between, which RK4's half
/// steps need), the base follows `v_b = −H_b⁻¹ H_bm q̇_m` from the base part of `q0`. The joint part
/// of `q0` is ignored (the first sample is used).
pub fn reduced_kinematics(
    robot: &Robot,
    q0: &[Real],
    joint_q: &[Real],
    joint_v: &[Real],
    dt: Real,
) -> Result<ReducedResult> {
    robot.check_q("q0", q0)?;
    let n = robot.n_joints();
    let (nq, nv, nqb, nvb) = (robot.nq(), robot.nv(), robot.nq_base(), robot.nv_base());
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::invalid("dt_s", dt, "> 0"));
    }
    if n == 0 || joint_q.is_empty() || joint_q.len() % n != 0 {
        return Err(Error::invalid(
            "joint_q",
            format!("{} values", joint_q.len()),
            format!("a non-empty whole number of rows of {n} joints"),
        ));
    }
    crate::error::ensure_len("joint_v", joint_q.len(), joint_v.len())?;
    crate::error::ensure_finite("joint_q", joint_q)?;
    crate::error::ensure_finite("joint_v", joint_v)?;
    let samples = joint_q.len() / n;
    let mut data = Data::new(robot);
    let mut q = q0.to_vec();
    normalize_quaternion(robot, &mut q);
    q[nqb..].copy_from_slice(&joint_q[..n]);
    let mut v = vec![0.0; nv];
    let mut result = ReducedResult::default();
    let mut stage_q = vec![0.0; nq];
    let mut stage_v = vec![0.0; nv];
    let mut k = [vec![0.0; nq], vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]];
    let mut jq = vec![0.0; n];
    let mut jv = vec![0.0; n];
    // Base velocity from the momentum map at (q with joints jq), joint rates jv; writes q̇ into out.
    let rhs = |q: &[Real],
               jv: &[Real],
               v: &mut [Real],
               out: &mut [Real],
               data: &mut Data|
     -> Result<()> {
        forward_kinematics_unchecked(robot, data, q);
        crba_after_kinematics(robot, data);
        base_map_after_crba(robot, data)?;
        for i in 0..nvb {
            v[i] = -(0..n).map(|j| data.base_map[(i, j)] * jv[j]).sum::<Real>();
        }
        v[nvb..].copy_from_slice(jv);
        q_dot(robot, q, v, out);
        Ok(())
    };
    let mut rec: Option<Recorder> = None;
    for s in 0..samples {
        // Record sample s.
        q[nqb..].copy_from_slice(&joint_q[s * n..(s + 1) * n]);
        rhs(
            &q,
            &joint_v[s * n..(s + 1) * n],
            &mut v,
            &mut k[0],
            &mut data,
        )?;
        forward_kinematics_unchecked(robot, &mut data, &q);
        velocities_unchecked(robot, &mut data, &v);
        let t = s as Real * dt;
        if rec.is_none() {
            rec = Some(Recorder::new(robot, &mut data, &q, &v));
        }
        if let Some(r) = rec.as_mut() {
            r.observe(robot, &data, t, 0.0, None);
        }
        result.t.push(t);
        result.q.extend_from_slice(&q);
        result.v.extend_from_slice(&v);
        result.ee.extend_from_slice(data.ee.pos.as_slice());
        if s + 1 == samples {
            break;
        }
        // RK4 on the base coordinates; joints from the Hermite interpolant of samples s, s+1.
        let (qa, qb) = (
            &joint_q[s * n..(s + 1) * n],
            &joint_q[(s + 1) * n..(s + 2) * n],
        );
        let (va, vb) = (
            &joint_v[s * n..(s + 1) * n],
            &joint_v[(s + 1) * n..(s + 2) * n],
        );
        for stage in 1..4 {
            let (h, u) = if stage < 3 {
                (0.5 * dt, 0.5)
            } else {
                (dt, 1.0)
            };
            hermite(qa, qb, va, vb, dt, u, &mut jq, &mut jv);
            for i in 0..nqb {
                stage_q[i] = q[i] + h * k[stage - 1][i];
            }
            stage_q[nqb..].copy_from_slice(&jq);
            let (_, rest) = k.split_at_mut(stage);
            rhs(&stage_q, &jv, &mut stage_v, &mut rest[0], &mut data)?;
        }
        for i in 0..nqb {
            q[i] += dt / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        }
        normalize_quaternion(robot, &mut q);
    }
    if let Some(r) = rec {
        result.drift = r.drift;
        result.drift.energy = 0.0;
        result.drift.energy_relative = 0.0;
    }
    Ok(result)
}

/// Cubic Hermite interpolation at fraction `u` of a step of length `dt`: position and rate.
#[allow(clippy::too_many_arguments)]
fn hermite(
    qa: &[Real],
    qb: &[Real],
    va: &[Real],
    vb: &[Real],
    dt: Real,
    u: Real,
    q: &mut [Real],
    v: &mut [Real],
) {
    let (u2, u3) = (u * u, u * u * u);
    let (h00, h10, h01, h11) = (
        2.0 * u3 - 3.0 * u2 + 1.0,
        u3 - 2.0 * u2 + u,
        -2.0 * u3 + 3.0 * u2,
        u3 - u2,
    );
    let (d00, d10, d01, d11) = (
        6.0 * u2 - 6.0 * u,
        3.0 * u2 - 4.0 * u + 1.0,
        -6.0 * u2 + 6.0 * u,
        3.0 * u2 - 2.0 * u,
    );
    for j in 0..q.len() {
        q[j] = h00 * qa[j] + h10 * dt * va[j] + h01 * qb[j] + h11 * dt * vb[j];
        v[j] = (d00 * qa[j] + d01 * qb[j]) / dt + d10 * va[j] + d11 * vb[j];
    }
}
