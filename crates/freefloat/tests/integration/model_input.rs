//! Bad input gives a clear error naming the field and the value, never a panic.

#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: a failed unwrap is a failed test

use crate::common::*;
use freefloat::model::{self, Data, Robot, RobotSpec};
use freefloat::trajectory::simulation::{simulate, SimulationOptions};
use freefloat::Error;

fn build_err(spec: &RobotSpec) -> Error {
    Robot::from_spec(spec).unwrap_err()
}

#[test]
fn non_positive_or_non_finite_mass() {
    let mut spec = paper_spec();
    spec.base.mass_kg = 0.0;
    assert_eq!(
        build_err(&spec).to_string(),
        "`base.mass_kg` (mass of `base`) must be > 0 kg, got 0"
    );
    let mut spec = paper_spec();
    spec.dh.as_mut().unwrap().rows[1].link.mass_kg = -2.0;
    let err = build_err(&spec);
    assert!(matches!(err, Error::InvalidMass { value, .. } if value == -2.0));
    assert_eq!(
        err.to_string(),
        "`dh.rows[1].link.mass_kg` (mass of `j2`) must be > 0 kg, got -2"
    );
    let mut spec = spatial_spec();
    spec.joints[2].link.mass_kg = f64::NAN;
    assert!(build_err(&spec)
        .to_string()
        .starts_with("`joints[2].link.mass_kg` (mass of `j3`)"));
}

#[test]
fn inertia_not_spd_asymmetric_or_violating_the_triangle_inequality() {
    let mut spec = spatial_spec();
    spec.joints[0].link.inertia_kg_m2 = diag(0.05, -0.05, 0.01);
    let err = build_err(&spec);
    assert!(
        matches!(&err, Error::InvalidInertia { field, .. } if field == "joints[0].link.inertia_kg_m2"),
        "{err}"
    );
    assert!(err.to_string().contains("not positive definite"), "{err}");

    let mut spec = spatial_spec();
    spec.base.inertia_kg_m2[0][1] = 5.0; // [1][0] stays 1.0
    let err = build_err(&spec);
    assert!(
        err.to_string().contains("`base.inertia_kg_m2`")
            && err.to_string().contains("not symmetric"),
        "{err}"
    );

    let mut spec = spatial_spec();
    spec.joints[1].link.inertia_kg_m2 = diag(0.01, 0.01, 0.05); // 0.01 + 0.01 < 0.05
    let err = build_err(&spec);
    assert!(err.to_string().contains("triangle inequality"), "{err}");
    assert!(
        err.to_string()
            .contains("[[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.05]]"),
        "{err}"
    );

    // A slender rod sits exactly on the triangle boundary (Ixx ≈ 0 excluded): accepted.
    let mut spec = spatial_spec();
    spec.joints[1].link.inertia_kg_m2 = diag(1e-6, 0.05, 0.05);
    assert!(Robot::from_spec(&spec).is_ok());
}

#[test]
fn unknown_joint_kind_and_unknown_parent() {
    let mut spec = spatial_spec();
    spec.joints[1].kind = "spherical".into();
    assert_eq!(
        build_err(&spec).to_string(),
        "`joints[1].kind` of joint `j2` is `spherical`; allowed: revolute, prismatic, fixed"
    );
    let mut spec = spatial_spec();
    spec.joints[2].parent = "j9".into();
    assert_eq!(
        build_err(&spec).to_string(),
        "`joints[2].parent` of `j3` names parent `j9`, which is not `base` nor a joint defined before it"
    );
    // A parent defined later is refused too (parents first keeps every recursion one pass).
    let mut spec = spatial_spec();
    spec.joints[1].parent = "j4".into();
    assert!(matches!(build_err(&spec), Error::UnknownParent { .. }));
    let mut spec = spatial_spec();
    spec.ee.as_mut().unwrap().parent = "gripper".into();
    assert!(build_err(&spec)
        .to_string()
        .starts_with("`ee.parent` of `ee` names parent `gripper`"));
}

#[test]
fn planar_robot_must_stay_in_the_plane_and_kind_is_checked() {
    let mut spec = paper_spec();
    spec.dh.as_mut().unwrap().rows[0].alpha_rad = 0.5;
    let err = build_err(&spec);
    // Row 0's twist tilts joint 2 out of the plane: the error names row 0's fields.
    assert!(
        err.to_string()
            .starts_with("invalid value for `dh.rows[0] (alpha_rad, d_m)`"),
        "{err}"
    );
    let mut spec = spatial_spec();
    spec.kind = "planar".into();
    let err = build_err(&spec);
    assert!(
        err.to_string()
            .starts_with("invalid value for `joints[0].xyz_m / rpy_rad`: xyz [0.5, 0.1, 0.3]"),
        "{err}"
    );
    let mut spec = paper_spec();
    spec.kind = "planer".into();
    assert_eq!(
        build_err(&spec).to_string(),
        "invalid value for `kind`: planer; allowed: planar, spatial"
    );
}

#[test]
fn wrong_lengths_non_finite_values_and_bad_quaternions() {
    let robot = paper();
    let mut data = Data::new(&robot);
    let err = model::crba(&robot, &mut data, &[0.0; 5]).unwrap_err();
    assert_eq!(err.to_string(), "`q` has length 5, expected 6");
    let err = model::forward_dynamics(
        &robot,
        &mut data,
        &[0.0; 6],
        &[0.0; 6],
        &[0.0, f64::INFINITY, 0.0],
        None,
    )
    .unwrap_err();
    assert_eq!(err.to_string(), "`tau` must be finite, got inf at index 1");
    let err = model::inverse_dynamics(&robot, &mut data, &[0.0; 6], &[0.0; 6], &[0.0; 4], None)
        .unwrap_err();
    assert_eq!(err.to_string(), "`a_joints` has length 4, expected 3");
    let spatial = spatial();
    let mut ds = Data::new(&spatial);
    let mut q = vec![0.0; spatial.nq()];
    q[6] = 0.5; // quaternion norm 0.5
    let err = model::generalized_jacobian(&spatial, &mut ds, &q).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("invalid value for `q[3..7]`: [0, 0, 0, 0.5] (norm 0.5)"),
        "{err}"
    );
}

#[test]
fn a_data_of_another_robot_is_an_error_not_a_panic() {
    let (paper, spatial) = (paper(), spatial());
    let mut data = Data::new(&spatial);
    let err = model::crba(&paper, &mut data, &[0.0; 6]).unwrap_err();
    assert!(
        err.to_string().starts_with("invalid value for `data`"),
        "{err}"
    );
    let mut out = vec![0.0; 3];
    assert!(model::integrate(&paper, &[0.0; 6], &[0.0; 6], 0.1, &mut out).is_err());
    assert!(paper.check_limits(&[0.0; 2]).is_err());
}

#[test]
fn joint_limits_and_simulation_options() {
    let robot = paper();
    let err = robot
        .check_limits(&[0.0, 0.0, 0.0, 0.0, 3.5, 0.0])
        .unwrap_err();
    assert!(
        matches!(err, Error::JointOutOfLimits { ref joint, value, .. } if joint == "j2" && value == 3.5)
    );
    let mut no = |_k: usize, _t: f64, _q: &[f64], _v: &[f64], tau: &mut [f64]| tau.fill(0.0);
    let opts = SimulationOptions {
        dt_s: 0.0,
        ..SimulationOptions::default()
    };
    let err = simulate(&robot, &[0.0; 6], &[0.0; 6], &mut no, &opts).unwrap_err();
    assert_eq!(err.to_string(), "invalid value for `dt_s`: 0; allowed: > 0");
    let mut nan_law =
        |_k: usize, _t: f64, _q: &[f64], _v: &[f64], tau: &mut [f64]| tau.fill(f64::NAN);
    let err = simulate(
        &robot,
        &[0.0; 6],
        &[0.0; 6],
        &mut nan_law,
        &SimulationOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(err, Error::NonFinite { .. }));
}

/// Out-of-plane wrench components cannot act on a planar model: an error, not a silent drop.
#[test]
fn planar_ee_wrench_must_stay_in_the_plane() {
    let robot = paper();
    let mut data = Data::new(&robot);
    let (q, v) = (vec![0.0, 0.0, 0.0, 0.4, -0.6, 0.8], vec![0.0; 6]);
    let out_of_plane = [0.0, 0.0, 100.0, 5.0, 5.0, 0.0];
    let err = model::forward_dynamics(&robot, &mut data, &q, &v, &[0.0; 3], Some(&out_of_plane))
        .unwrap_err();
    assert!(
        err.to_string().contains("ee_wrench[2] (f_z)") && err.to_string().contains("100"),
        "{err}"
    );
    let err = model::inverse_dynamics(&robot, &mut data, &q, &v, &[0.0; 3], Some(&out_of_plane))
        .unwrap_err();
    assert!(err.to_string().contains("ee_wrench[2]"), "{err}");
    // An in-plane force pushes the arm: f_x on the end effector gives a non-zero acceleration.
    let in_plane = [5.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    model::forward_dynamics(&robot, &mut data, &q, &v, &[0.0; 3], Some(&in_plane)).unwrap();
    assert!(data.a.norm() > 0.0);
}
