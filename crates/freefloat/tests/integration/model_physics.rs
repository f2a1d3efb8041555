//! Physics of the free-floating robot: conservation laws, the zero-momentum generalized Jacobian
//! in a driven simulation, and a known answer for the base reaction computed independently here.

#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: a failed unwrap is a failed test

use crate::common::*;
use freefloat::model::{self, Data, Robot};
use freefloat::trajectory::simulation::{
    reduced_kinematics, simulate, Integrator, SimulationOptions,
};

fn no_torque(_k: usize, _t: f64, _q: &[f64], _v: &[f64], tau: &mut [f64]) {
    tau.fill(0.0);
}

/// Momentum and energy of (q, v) through the public API (validated against Pinocchio in pytest).
fn invariants(robot: &Robot, q: &[f64], v: &[f64]) -> ([f64; 3], [f64; 3], f64) {
    let mut data = Data::new(robot);
    let m = model::momentum(robot, &mut data, q, v).unwrap();
    let e = model::kinetic_energy(robot, &mut data, q, v).unwrap();
    (
        [m.linear.x, m.linear.y, m.linear.z],
        [m.angular_origin.x, m.angular_origin.y, m.angular_origin.z],
        e,
    )
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn free_motion(robot: &Robot, q0: &[f64], v0: &[f64], integrator: Integrator) {
    let options = SimulationOptions {
        dt_s: 1e-3,
        duration_s: 10.0,
        integrator,
        record_every: 100,
    };
    let r = simulate(robot, q0, v0, &mut no_torque, &options).unwrap();
    assert_eq!(r.t.len(), 101);
    assert!((r.t[100] - 10.0).abs() < 1e-9);
    let (p0, l0, e0) = invariants(robot, q0, v0);
    assert!(e0 > 1.0, "the test needs real motion, E0 = {e0}");
    let (nq, nv) = (robot.nq(), robot.nv());
    for s in 0..r.t.len() {
        let (p, l, e) = invariants(
            robot,
            &r.q[s * nq..(s + 1) * nq],
            &r.v[s * nv..(s + 1) * nv],
        );
        assert!(
            dist(&p, &p0) <= 1e-9,
            "linear momentum drift {} at t = {}",
            dist(&p, &p0),
            r.t[s]
        );
        assert!(
            dist(&l, &l0) <= 1e-9,
            "angular momentum drift {} at t = {}",
            dist(&l, &l0),
            r.t[s]
        );
        assert!(
            (e - e0).abs() <= 1e-8,
            "energy drift {} at t = {}",
            e - e0,
            r.t[s]
        );
    }
    eprintln!(
        "free motion ({integrator:?}, E0 = {e0:.4} J): {:?}",
        r.drift
    );
    // The run's own drift report (every step, not only the recorded ones) agrees.
    assert!(
        r.drift.linear_momentum <= 1e-9
            && r.drift.angular_momentum <= 1e-9
            && r.drift.energy <= 1e-8,
        "{:?}",
        r.drift
    );
    // The system CoM moves uniformly with the initial momentum.
    assert!(r.drift.com <= 1e-9, "{:?}", r.drift);
    // ...and the robot did move: joints travelled, the base rotated.
    let last = &r.q[100 * nq..];
    assert!((last[nq - 1] - q0[nq - 1]).abs() > 0.1);
}

#[test]
fn planar_free_motion_rk4_conserves_momentum_and_energy() {
    let robot = paper();
    let q0 = [0.3, -0.2, 0.4, 0.5, -0.8, 1.1];
    let v0 = [0.2, -0.1, 0.1, 0.8, -1.0, 1.0];
    free_motion(&robot, &q0, &v0, Integrator::Rk4);
}

#[test]
fn spatial_free_motion_rk4_conserves_momentum_and_energy() {
    let robot = spatial();
    let (q0, v0) = random_state(&robot, &mut Rng::new(7));
    free_motion(&robot, &q0, &v0, Integrator::Rk4);
}

#[test]
fn projected_integrator_holds_invariants_to_round_off() {
    let robot = paper();
    let q0 = [0.0, 0.0, 0.0, 0.5, -0.8, 1.1];
    let v0 = [0.05, -0.03, 0.02, 0.4, -0.6, 0.9];
    // A coarse step, where plain RK4 drifts visibly, to show what the projection buys.
    let opts = |integrator| SimulationOptions {
        dt_s: 0.05,
        duration_s: 20.0,
        integrator,
        record_every: 1,
    };
    let rk4 = simulate(&robot, &q0, &v0, &mut no_torque, &opts(Integrator::Rk4)).unwrap();
    let proj = simulate(
        &robot,
        &q0,
        &v0,
        &mut no_torque,
        &opts(Integrator::Rk4Projected),
    )
    .unwrap();
    eprintln!(
        "dt = 0.05 s, 20 s: rk4 {:?}\n  projected {:?}",
        rk4.drift, proj.drift
    );
    assert!(proj.drift.energy <= 1e-11, "{:?}", proj.drift);
    assert!(
        proj.drift.linear_momentum <= 1e-11 && proj.drift.angular_momentum <= 1e-11,
        "{:?}",
        proj.drift
    );
    assert!(
        rk4.drift.energy > 100.0 * proj.drift.energy.max(1e-14),
        "rk4 {:?} vs projected {:?}",
        rk4.drift,
        proj.drift
    );
}

#[test]
fn projected_integrator_follows_the_work_of_the_torques() {
    let robot = spatial();
    let (q0, v0) = random_state(&robot, &mut Rng::new(3));
    let mut law = |_k: usize, t: f64, _q: &[f64], _v: &[f64], tau: &mut [f64]| {
        for (j, x) in tau.iter_mut().enumerate() {
            *x = (1.0 + j as f64) * (t + j as f64).sin();
        }
    };
    let opts = SimulationOptions {
        dt_s: 1e-3,
        duration_s: 2.0,
        integrator: Integrator::Rk4Projected,
        record_every: 10,
    };
    let r = simulate(&robot, &q0, &v0, &mut law, &opts).unwrap();
    let last = r.energy.len() - 1;
    assert!(
        (r.energy[last] - r.energy[0]).abs() > 1e-3,
        "the torques must change the energy"
    );
    assert!((r.energy[last] - r.energy[0] - r.work[last]).abs() <= 1e-9);
    assert!(
        r.drift.linear_momentum <= 1e-9 && r.drift.angular_momentum <= 1e-9,
        "{:?}",
        r.drift
    );
}

/// Base at rest, joints driven by torques: the momentum stays zero, so the end-effector velocity
/// is J* q̇_m at every instant and the system centre of mass stays where it was.
fn driven_from_rest(robot: &Robot, q0: &[f64], amplitude: &[f64]) {
    let v0 = vec![0.0; robot.nv()];
    let mut law = |_k: usize, t: f64, _q: &[f64], _v: &[f64], tau: &mut [f64]| {
        for (j, x) in tau.iter_mut().enumerate() {
            *x = amplitude[j] * (1.3 * t + j as f64).cos();
        }
    };
    let opts = SimulationOptions {
        dt_s: 1e-3,
        duration_s: 3.0,
        integrator: Integrator::Rk4,
        record_every: 50,
    };
    let r = simulate(robot, q0, &v0, &mut law, &opts).unwrap();
    let (nq, nv, nvb, n) = (robot.nq(), robot.nv(), robot.nv_base(), robot.n_joints());
    let rows: Vec<usize> = if nvb == 3 {
        vec![0, 1, 5]
    } else {
        (0..6).collect()
    };
    let mut data = Data::new(robot);
    let com0 = [r.com[0], r.com[1], r.com[2]];
    let mut max_speed: f64 = 0.0;
    for s in 0..r.t.len() {
        let q = &r.q[s * nq..(s + 1) * nq];
        let v = &r.v[s * nv..(s + 1) * nv];
        model::ee_jacobian(robot, &mut data, q).unwrap();
        let jac = data.jac.clone();
        model::generalized_jacobian(robot, &mut data, q).unwrap();
        for (i, &row) in rows.iter().enumerate() {
            let ee_vel: f64 = (0..nv).map(|c| jac[(row, c)] * v[c]).sum();
            let star: f64 = (0..n).map(|j| data.jstar[(i, j)] * v[nvb + j]).sum();
            max_speed = max_speed.max(ee_vel.abs());
            assert!(
                (ee_vel - star).abs() <= 1e-10,
                "row {row} at t = {}: J v = {ee_vel}, J* q̇_m = {star}",
                r.t[s]
            );
        }
        let com = [r.com[3 * s], r.com[3 * s + 1], r.com[3 * s + 2]];
        assert!(
            dist(&com, &com0) <= 1e-10,
            "CoM moved by {} at t = {}",
            dist(&com, &com0),
            r.t[s]
        );
    }
    eprintln!("max EE speed {max_speed} m/s, drift {:?}", r.drift);
    assert!(
        max_speed > 0.05,
        "the joints must really move the end effector (max {max_speed} m/s)"
    );
}

#[test]
fn planar_driven_from_rest_ee_velocity_is_jstar_and_com_is_fixed() {
    driven_from_rest(
        &paper(),
        &[0.2, 0.1, 0.3, 0.4, 0.9, -0.6],
        &[0.5, -0.3, 0.1],
    );
}

#[test]
fn spatial_driven_from_rest_ee_velocity_is_jstar_and_com_is_fixed() {
    let robot = spatial();
    let (q0, _) = random_state(&robot, &mut Rng::new(11));
    // Torques (N m, N for the prismatic joint) sized to the links they drive.
    driven_from_rest(&robot, &q0, &[0.5, -0.4, 0.3, 0.2, -0.01]);
}

// ---- known answer: rotate joint 1 by +90° with the base free ----

/// Planar momentum of the paper robot written out by hand (closed form, no freefloat code):
/// returns (Px, Py, Lz about the inertial origin) for base (x, y, θ0), joints q and all rates.
fn planar_momentum(b: [f64; 3], bd: [f64; 3], q: [f64; 3], qd: [f64; 3]) -> [f64; 3] {
    let cross = |a: [f64; 2], c: [f64; 2]| a[0] * c[1] - a[1] * c[0];
    // ż × r for a planar vector r, scaled by rate w: w (−r_y, r_x).
    let rot = |w: f64, r: [f64; 2]| [-w * r[1], w * r[0]];
    let (x, y, th) = (b[0], b[1], b[2]);
    let mut p = [BASE_MASS * bd[0], BASE_MASS * bd[1]];
    let mut l = BASE_IZZ * bd[2] + BASE_MASS * cross([x, y], [bd[0], bd[1]]);
    // Joint 1 sits at the mount point, fixed on the base.
    let mount = [MOUNT_X * th.cos(), MOUNT_X * th.sin()];
    let mut pj = [x + mount[0], y + mount[1]];
    let md = rot(bd[2], mount);
    let mut pjd = [bd[0] + md[0], bd[1] + md[1]];
    let (mut phi, mut phid) = (th, bd[2]);
    for i in 0..3 {
        phi += q[i];
        phid += qd[i];
        let u = [phi.cos(), phi.sin()];
        let half = [0.5 * LINK_LENGTH * u[0], 0.5 * LINK_LENGTH * u[1]];
        let c = [pj[0] + half[0], pj[1] + half[1]];
        let hd = rot(phid, half);
        let cd = [pjd[0] + hd[0], pjd[1] + hd[1]];
        p[0] += LINK_MASS * cd[0];
        p[1] += LINK_MASS * cd[1];
        l += LINK_IZZ * phid + LINK_MASS * cross(c, cd);
        pj = [pj[0] + 2.0 * half[0], pj[1] + 2.0 * half[1]];
        pjd = [pjd[0] + 2.0 * hd[0], pjd[1] + 2.0 * hd[1]];
    }
    [p[0], p[1], l]
}

/// Base rates that make the hand-written momentum zero: solve the 3 × 3 linear system (momentum
/// is linear in the rates, so its columns are its values at unit base rates) by Cramer's rule.
fn base_rates(b: [f64; 3], q: [f64; 3], qd: [f64; 3]) -> [f64; 3] {
    let rhs = planar_momentum(b, [0.0; 3], q, qd);
    let col = |k: usize| {
        let mut e = [0.0; 3];
        e[k] = 1.0;
        planar_momentum(b, e, q, [0.0; 3])
    };
    let (c0, c1, c2) = (col(0), col(1), col(2));
    let det3 = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
        a[0] * (b[1] * c[2] - b[2] * c[1]) - b[0] * (a[1] * c[2] - a[2] * c[1])
            + c[0] * (a[1] * b[2] - a[2] * b[1])
    };
    let d = det3(c0, c1, c2);
    let r = [-rhs[0], -rhs[1], -rhs[2]];
    [
        det3(r, c1, c2) / d,
        det3(c0, r, c2) / d,
        det3(c0, c1, r) / d,
    ]
}

/// Joint 1 from 0 to +π/2 in time `duration` along a smooth profile (zero rate at both ends);
/// joints 2 and 3 held at fixed angles.
fn profile(t: f64, duration: f64) -> (f64, f64) {
    use std::f64::consts::{FRAC_PI_2, PI};
    let s = t / duration;
    (
        FRAC_PI_2 * (s - (2.0 * PI * s).sin() / (2.0 * PI)),
        FRAC_PI_2 * (1.0 - (2.0 * PI * s).cos()) / duration,
    )
}

const Q2: f64 = 0.4;
const Q3: f64 = -0.7;

/// The independent quadrature: RK4 on the base coordinates with the hand-written momentum map.
fn independent_base_motion(duration: f64, steps: usize) -> [f64; 3] {
    let h = duration / steps as f64;
    let mut b = [0.0; 3];
    let f = |b: [f64; 3], t: f64| {
        let (q1, q1d) = profile(t, duration);
        base_rates(b, [q1, Q2, Q3], [q1d, 0.0, 0.0])
    };
    for k in 0..steps {
        let t = k as f64 * h;
        let k1 = f(b, t);
        let k2 = f(
            [
                b[0] + 0.5 * h * k1[0],
                b[1] + 0.5 * h * k1[1],
                b[2] + 0.5 * h * k1[2],
            ],
            t + 0.5 * h,
        );
        let k3 = f(
            [
                b[0] + 0.5 * h * k2[0],
                b[1] + 0.5 * h * k2[1],
                b[2] + 0.5 * h * k2[2],
            ],
            t + 0.5 * h,
        );
        let k4 = f(
            [b[0] + h * k3[0], b[1] + h * k3[1], b[2] + h * k3[2]],
            t + h,
        );
        for i in 0..3 {
            b[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    b
}

fn freefloat_base_motion(robot: &Robot, duration: f64, samples: usize) -> (Vec<f64>, f64) {
    let dt = duration / (samples - 1) as f64;
    let mut jq = Vec::new();
    let mut jv = Vec::new();
    for s in 0..samples {
        let (q1, q1d) = profile(s as f64 * dt, duration);
        jq.extend([q1, Q2, Q3]);
        jv.extend([q1d, 0.0, 0.0]);
    }
    let r = reduced_kinematics(robot, &[0.0, 0.0, 0.0, 0.0, Q2, Q3], &jq, &jv, dt).unwrap();
    let last = (samples - 1) * robot.nq();
    (r.q[last..last + robot.nq()].to_vec(), r.drift.com)
}

#[test]
fn base_reaction_to_joint_one_quarter_turn_matches_independent_momentum_integral() {
    use std::f64::consts::FRAC_PI_2;
    let robot = paper();
    let expected = independent_base_motion(10.0, 20_000);
    let (q_end, com_drift) = freefloat_base_motion(&robot, 10.0, 2_001);
    assert!((q_end[3] - FRAC_PI_2).abs() < 1e-12, "joint 1 ends at +90°");
    // The base turns the other way, by a fraction of the joint's quarter turn set by the inertias.
    assert!(
        expected[2] < -0.01 && expected[2] > -FRAC_PI_2,
        "independent base rotation {}",
        expected[2]
    );
    for i in 0..3 {
        assert!(
            (q_end[i] - expected[i]).abs() < 1e-9,
            "base coordinate {i}: freefloat {} vs independent {}",
            q_end[i],
            expected[i]
        );
    }
    eprintln!(
        "base after joint 1 +90°: freefloat {:?}, independent {expected:?}",
        &q_end[..3]
    );
    assert!(com_drift < 1e-10, "CoM drift {com_drift}");
}

#[test]
fn base_reaction_depends_on_the_path_not_on_the_timing() {
    let robot = paper();
    let (fast, _) = freefloat_base_motion(&robot, 2.0, 801);
    let (slow, _) = freefloat_base_motion(&robot, 30.0, 2_001);
    for i in 0..3 {
        assert!(
            (fast[i] - slow[i]).abs() < 1e-9,
            "coordinate {i}: {} vs {}",
            fast[i],
            slow[i]
        );
    }
}
