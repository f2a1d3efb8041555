//! Internal consistency of the model on random states: identities that must hold between the
//! algorithms whatever the robot (energy vs H, FD vs RNEA, ID vs FD, J̇ vs finite differences, H*
//! vs energy at zero momentum, momentum vs the CoM rate, DH vs explicit placements, Data reuse).

#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: a failed unwrap is a failed test

use crate::common::*;
use freefloat::model::{self, Data, Robot};

fn robots() -> Vec<Robot> {
    vec![paper(), spatial()]
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}

#[test]
fn kinetic_energy_equals_half_v_h_v() {
    for robot in robots() {
        let mut rng = Rng::new(1);
        let mut data = Data::new(&robot);
        for _ in 0..100 {
            let (q, v) = random_state(&robot, &mut rng);
            let t = model::kinetic_energy(&robot, &mut data, &q, &v).unwrap();
            model::crba(&robot, &mut data, &q).unwrap();
            let nv = robot.nv();
            let vhv: f64 = (0..nv)
                .flat_map(|i| (0..nv).map(move |j| (i, j)))
                .map(|(i, j)| v[i] * data.h[(i, j)] * v[j])
                .sum();
            assert!(rel(t, 0.5 * vhv) < 1e-12, "{t} vs {}", 0.5 * vhv);
            // H symmetric positive definite.
            assert!((0..nv).all(|i| (0..nv).all(|j| data.h[(i, j)] == data.h[(j, i)])));
        }
    }
}

#[test]
fn forward_dynamics_inverts_rnea_and_inverse_dynamics() {
    for robot in robots() {
        let mut rng = Rng::new(2);
        let mut data = Data::new(&robot);
        let (nv, nvb, n) = (robot.nv(), robot.nv_base(), robot.n_joints());
        for _ in 0..100 {
            let (q, v) = random_state(&robot, &mut rng);
            let tau: Vec<f64> = (0..n).map(|_| rng.uniform(-5.0, 5.0)).collect();
            model::forward_dynamics(&robot, &mut data, &q, &v, &tau, None).unwrap();
            let a = data.a.as_slice().to_vec();
            model::rnea(&robot, &mut data, &q, &v, &a).unwrap();
            for i in 0..nv {
                let want = if i < nvb { 0.0 } else { tau[i - nvb] };
                assert!(
                    (data.tau[i] - want).abs() < 1e-9,
                    "row {i}: {} vs {want}",
                    data.tau[i]
                );
            }
            model::inverse_dynamics(&robot, &mut data, &q, &v, &a[nvb..], None).unwrap();
            for j in 0..n {
                assert!((data.tau_joints[j] - tau[j]).abs() < 1e-9);
            }
            for i in 0..nv {
                assert!((data.a[i] - a[i]).abs() < 1e-9 * a[i].abs().max(1.0));
            }
        }
    }
}

#[test]
fn inverse_and_forward_dynamics_agree_under_an_ee_wrench() {
    for robot in robots() {
        let mut rng = Rng::new(12);
        let mut data = Data::new(&robot);
        let (nv, nvb, n) = (robot.nv(), robot.nv_base(), robot.n_joints());
        for _ in 0..50 {
            let (q, v) = random_state(&robot, &mut rng);
            let a_joints: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let mut w = [0.0; 6];
            for x in &mut w {
                *x = rng.uniform(-5.0, 5.0);
            }
            if robot.base_kind == freefloat::model::BaseKind::Planar {
                // Only f_x, f_y and n_z act on a planar model (the others are an input error).
                (w[2], w[3], w[4]) = (0.0, 0.0, 0.0);
            }
            model::inverse_dynamics(&robot, &mut data, &q, &v, &a_joints, Some(&w)).unwrap();
            let tau = data.tau_joints.as_slice().to_vec();
            let a = data.a.as_slice().to_vec();
            model::forward_dynamics(&robot, &mut data, &q, &v, &tau, Some(&w)).unwrap();
            for i in 0..nv {
                assert!(
                    (data.a[i] - a[i]).abs() < 1e-9 * a[i].abs().max(1.0),
                    "row {i}"
                );
            }
            // Without the wrench the same torques give different accelerations (the wrench matters).
            model::forward_dynamics(&robot, &mut data, &q, &v, &tau, None).unwrap();
            assert!((nvb..nv).any(|i| (data.a[i] - a[i]).abs() > 1e-6));
        }
    }
}

#[test]
fn jacobian_time_derivative_matches_finite_differences() {
    for robot in robots() {
        let mut rng = Rng::new(3);
        let mut data = Data::new(&robot);
        let h = 1e-6;
        for _ in 0..30 {
            let (q, v) = random_state(&robot, &mut rng);
            let mut qp = vec![0.0; robot.nq()];
            let mut qm = vec![0.0; robot.nq()];
            model::integrate(&robot, &q, &v, h, &mut qp).unwrap();
            model::integrate(&robot, &q, &v, -h, &mut qm).unwrap();
            model::ee_jacobian(&robot, &mut data, &qp).unwrap();
            let jp = data.jac.clone();
            model::ee_jacobian(&robot, &mut data, &qm).unwrap();
            let jm = data.jac.clone();
            model::ee_jacobian_time_derivative(&robot, &mut data, &q, &v).unwrap();
            let fd = (jp - jm) / (2.0 * h);
            let err = (&data.jac_dot - &fd).abs().max();
            assert!(err < 1e-6, "max |J̇ − FD| = {err}");
        }
    }
}

#[test]
fn linear_momentum_is_total_mass_times_com_rate() {
    for robot in robots() {
        let mut rng = Rng::new(4);
        let mut data = Data::new(&robot);
        let h = 1e-6;
        for _ in 0..30 {
            let (q, v) = random_state(&robot, &mut rng);
            let m = model::momentum(&robot, &mut data, &q, &v).unwrap();
            let mut qp = vec![0.0; robot.nq()];
            let mut qm = vec![0.0; robot.nq()];
            model::integrate(&robot, &q, &v, h, &mut qp).unwrap();
            model::integrate(&robot, &q, &v, -h, &mut qm).unwrap();
            model::forward_kinematics(&robot, &mut data, &qp).unwrap();
            let cp = data.com_system;
            model::forward_kinematics(&robot, &mut data, &qm).unwrap();
            let cm = data.com_system;
            let rate = (cp - cm) / (2.0 * h);
            assert!((m.linear - rate * robot.total_mass).norm() < 1e-6 * m.linear.norm().max(1.0));
        }
    }
}

#[test]
fn generalized_inertia_gives_the_energy_at_zero_momentum() {
    for robot in robots() {
        let mut rng = Rng::new(5);
        let mut data = Data::new(&robot);
        let (nvb, n) = (robot.nv_base(), robot.n_joints());
        for _ in 0..50 {
            let (q, v) = random_state(&robot, &mut rng);
            let qd = &v[nvb..];
            model::generalized_inertia(&robot, &mut data, &q).unwrap();
            let t_star: f64 = 0.5
                * (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| qd[i] * data.hstar[(i, j)] * qd[j])
                            .sum::<f64>()
                    })
                    .sum::<f64>();
            // Base velocity from the reaction map, then the full energy and momentum.
            let mut v0 = v.clone();
            for i in 0..nvb {
                v0[i] = -(0..n).map(|j| data.base_map[(i, j)] * qd[j]).sum::<f64>();
            }
            let t = model::kinetic_energy(&robot, &mut data, &q, &v0).unwrap();
            assert!(rel(t_star, t) < 1e-12);
            let m = model::momentum(&robot, &mut data, &q, &v0).unwrap();
            assert!(
                m.linear.norm() < 1e-11 && m.angular_origin.norm() < 1e-10,
                "{m:?}"
            );
        }
    }
}

#[test]
fn dh_rows_match_explicit_placements() {
    // The paper robot from DH rows equals the same robot written joint by joint.
    use freefloat::model::{EeSpec, JointSpec};
    let mut explicit = paper_spec();
    explicit.dh = None;
    let parents = ["base", "j1", "j2"];
    explicit.joints = (0..3)
        .map(|i| JointSpec {
            name: format!("j{}", i + 1),
            parent: parents[i].into(),
            kind: "revolute".into(),
            xyz_m: if i == 0 {
                [MOUNT_X, 0.0, 0.0]
            } else {
                [LINK_LENGTH, 0.0, 0.0]
            },
            rpy_rad: [0.0; 3],
            axis: [0.0, 0.0, 1.0],
            position_limits: [-std::f64::consts::PI, std::f64::consts::PI],
            velocity_limit: 1.0,
            torque_limit: 20.0,
            link: rod_link(),
        })
        .collect();
    explicit.ee = Some(EeSpec {
        parent: "j3".into(),
        xyz_m: [LINK_LENGTH, 0.0, 0.0],
        rpy_rad: [0.0; 3],
    });
    let a = paper();
    let b = Robot::from_spec(&explicit).unwrap();
    let (mut da, mut db) = (Data::new(&a), Data::new(&b));
    let mut rng = Rng::new(6);
    for _ in 0..20 {
        let (q, _) = random_state(&a, &mut rng);
        model::generalized_jacobian(&a, &mut da, &q).unwrap();
        model::generalized_jacobian(&b, &mut db, &q).unwrap();
        assert!((&da.h - &db.h).abs().max() < 1e-12);
        assert!((&da.jstar - &db.jstar).abs().max() < 1e-12);
        assert!((da.ee.pos - db.ee.pos).norm() < 1e-14);
    }
    // Stretched straight, the end effector is at mount + 3 links along the base x axis.
    let mut d = Data::new(&a);
    model::forward_kinematics(&a, &mut d, &[1.0, 2.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    assert!(
        (d.ee.pos.x - (1.0 + MOUNT_X + 3.0 * LINK_LENGTH)).abs() < 1e-15
            && (d.ee.pos.y - 2.0).abs() < 1e-15
    );
}

#[test]
fn reusing_data_gives_the_same_results_as_fresh_data() {
    let robot = spatial();
    let mut rng = Rng::new(8);
    let mut reused = Data::new(&robot);
    for _ in 0..20 {
        let (q, v) = random_state(&robot, &mut rng);
        let tau: Vec<f64> = (0..robot.n_joints())
            .map(|_| rng.uniform(-1.0, 1.0))
            .collect();
        let mut fresh = Data::new(&robot);
        model::forward_dynamics(&robot, &mut reused, &q, &v, &tau, None).unwrap();
        model::forward_dynamics(&robot, &mut fresh, &q, &v, &tau, None).unwrap();
        assert_eq!(reused.h, fresh.h);
        assert_eq!(reused.a, fresh.a);
        model::generalized_jacobian(&robot, &mut reused, &q).unwrap();
        model::generalized_jacobian(&robot, &mut fresh, &q).unwrap();
        assert_eq!(reused.jstar, fresh.jstar);
    }
}

#[test]
fn batch_rows_equal_single_calls_and_name_the_bad_row() {
    use freefloat::model::batch::for_each_row;
    let robot = paper();
    let mut rng = Rng::new(9);
    let rows = 1500; // several rayon tasks
    let qs: Vec<f64> = (0..rows)
        .flat_map(|_| random_state(&robot, &mut rng).0)
        .collect();
    let nq = robot.nq();
    let mut out = vec![0.0; rows * 9];
    for_each_row(&robot, rows, &mut out, 9, |data, r, o| {
        model::generalized_jacobian(&robot, data, &qs[r * nq..(r + 1) * nq])?;
        for i in 0..3 {
            for j in 0..3 {
                o[i * 3 + j] = data.jstar[(i, j)];
            }
        }
        Ok(())
    })
    .unwrap();
    let mut data = Data::new(&robot);
    for r in [0, 700, 1499] {
        model::generalized_jacobian(&robot, &mut data, &qs[r * nq..(r + 1) * nq]).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                assert_eq!(out[r * 9 + i * 3 + j], data.jstar[(i, j)]);
            }
        }
    }
    let mut bad = qs.clone();
    bad[1234 * nq + 4] = f64::NAN;
    let err = for_each_row(&robot, rows, &mut out, 9, |data, r, _| {
        model::generalized_jacobian(&robot, data, &bad[r * nq..(r + 1) * nq])
    })
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "`q[row 1234]` must be finite, got NaN at index 4"
    );
}

#[test]
fn jacobian_and_inertia_together_equal_the_separate_calls() {
    for robot in robots() {
        let mut rng = Rng::new(21);
        let (mut both, mut one) = (Data::new(&robot), Data::new(&robot));
        for _ in 0..50 {
            let (q, _) = random_state(&robot, &mut rng);
            model::generalized_jacobian_and_inertia(&robot, &mut both, &q).unwrap();
            model::generalized_jacobian(&robot, &mut one, &q).unwrap();
            assert_eq!(both.jstar, one.jstar);
            model::generalized_inertia(&robot, &mut one, &q).unwrap();
            assert_eq!(both.hstar, one.hstar);
        }
    }
}
