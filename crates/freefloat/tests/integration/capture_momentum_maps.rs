//! The kinematic layer's closed-form zero-momentum maps (layers/planar_momentum.rs) against the
//! rigid-body model: the base attitude rate against `base_reaction_map` (CRBA and the H_b
//! solve) and the generalized Jacobian and manipulability against `generalized_jacobian`, on
//! the shipped arms and on an arm with a −z joint, rotated joint frames and centres of mass off
//! the link axes.
#![allow(clippy::unwrap_used)]

use crate::capture_support;

use freefloat::layers::{ArmObstacles, KinematicLayer, KinematicOptions};
use freefloat::math::{Point2, Real};
use freefloat::model::{base_reaction_map, generalized_jacobian, Data, Robot, RobotSpec};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;

fn robot(v: serde_json::Value) -> Robot {
    let spec: RobotSpec = serde_json::from_value(v).unwrap();
    Robot::from_spec(&spec).unwrap()
}

/// Three links given as joints: joint 2 turns about −z, the frames are yawed, every centre of
/// mass is off its link's axis and the base's inertia is not the paper's.
fn irregular() -> Robot {
    let link = |m: Real, com: [Real; 3], izz: Real| {
        json!({"mass_kg": m, "com_m": com,
               "inertia_kg_m2": [[0.005, 0.0, 0.0], [0.0, izz - 0.001, 0.0], [0.0, 0.0, izz]]})
    };
    robot(json!({
        "name": "irregular",
        "kind": "planar",
        "base": {"mass_kg": 150.0, "inertia_kg_m2": [[20.0, 0.0, 0.0], [0.0, 21.0, 0.0], [0.0, 0.0, 17.5]]},
        "joints": [
            {"name": "a", "parent": "base", "kind": "revolute", "xyz_m": [0.4, 0.1, 0.0],
             "rpy_rad": [0.0, 0.0, 0.3], "axis": [0.0, 0.0, 1.0], "link": link(6.0, [0.2, 0.03, 0.0], 0.12)},
            {"name": "b", "parent": "a", "kind": "revolute", "xyz_m": [0.45, 0.0, 0.0],
             "rpy_rad": [0.0, 0.0, -0.5], "axis": [0.0, 0.0, -1.0], "link": link(9.0, [0.3, -0.04, 0.01], 0.2)},
            {"name": "c", "parent": "b", "kind": "revolute", "xyz_m": [0.55, 0.02, 0.0],
             "axis": [0.0, 0.0, 1.0], "link": link(3.0, [0.1, 0.0, 0.0], 0.03)}
        ],
        "ee": {"parent": "c", "xyz_m": [0.35, 0.05, 0.0]}
    }))
}

fn layer(robot: Robot) -> KinematicLayer {
    KinematicLayer::new(
        robot,
        ArmObstacles::new(vec![], vec![]).unwrap(),
        KinematicOptions::default(),
        Point2::new(0.3, -0.1),
    )
    .unwrap()
}

#[test]
fn closed_form_momentum_maps_equal_the_rigid_body_model() {
    let arms = vec![
        robot(capture_support::paper_robot()),
        robot(capture_support::planar_robot(2, 0.8)),
        robot(capture_support::planar_robot(4, 0.4)),
        robot(capture_support::planar_robot(7, 0.25)),
        irregular(),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for r in arms {
        let name = r.name.clone();
        let mut data = Data::new(&r);
        let layer = layer(r.clone());
        let n = layer.n_joints();
        for _ in 0..50 {
            let theta0: Real = rng.random_range(-4.0..4.0);
            let q: Vec<Real> = (0..n).map(|_| rng.random_range(-7.0..7.0)).collect();
            let mut full = vec![
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                theta0,
            ];
            full.extend_from_slice(&q);
            base_reaction_map(&r, &mut data, &full).unwrap();
            let rate = layer.attitude_rate(&mut data, &q);
            for k in 0..n {
                let want = -data.base_map[(2, k)];
                assert!(
                    (rate[k] - want).abs() < 1e-12,
                    "{name}: r[{k}] = {} vs {want}",
                    rate[k]
                );
            }
            generalized_jacobian(&r, &mut data, &full).unwrap();
            let want_j = data.jstar.clone();
            let rows = layer.twist_jacobian(&mut data, &full).unwrap();
            for (row, got) in rows.iter().enumerate() {
                for k in 0..n {
                    let want = want_j[(row, k)];
                    assert!(
                        (got[k] - want).abs() < 1e-12,
                        "{name}: J*[{row}, {k}] = {} vs {want}",
                        got[k]
                    );
                }
            }
            // sqrt(det(J Jᵀ)) of the model's two position rows, by hand.
            let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
            for k in 0..n {
                a += want_j[(0, k)] * want_j[(0, k)];
                b += want_j[(0, k)] * want_j[(1, k)];
                c += want_j[(1, k)] * want_j[(1, k)];
            }
            let want_m = (a * c - b * b).max(0.0).sqrt();
            let got_m = layer.manipulability(&mut data, &full).unwrap();
            assert!(
                (got_m - want_m).abs() < 1e-12,
                "{name}: manipulability {got_m} vs {want_m}"
            );
        }
    }
}

#[test]
fn a_full_configuration_of_the_wrong_length_is_an_error_naming_it() {
    let layer = layer(robot(capture_support::paper_robot()));
    let mut data = layer.data();
    let err = layer
        .manipulability(&mut data, &[0.0, 0.0, 0.0, 0.1])
        .unwrap_err()
        .to_string();
    assert!(err.contains("q") && err.contains("4 values"), "{err}");
}
