//! Robots shared by the model tests, built as specs in code (the same numbers as
//! robots/paper_3link.toml; a small spatial arm with a prismatic joint and a branch).
#![allow(dead_code)]

use freefloat::model::{
    BaseSpec, DhRowSpec, DhSpec, EeSpec, JointSpec, LinkSpec, Robot, RobotSpec,
};

pub const BASE_MASS: f64 = 200.0;
pub const BASE_IZZ: f64 = 200.0 * 2.0 / 12.0;
pub const LINK_MASS: f64 = 8.0;
pub const LINK_IZZ: f64 = 8.0 * (0.25 + 0.0036) / 12.0;
pub const LINK_IXX: f64 = 8.0 * 0.0072 / 12.0;
pub const MOUNT_X: f64 = 0.5;
pub const LINK_LENGTH: f64 = 0.5;

pub fn diag(a: f64, b: f64, c: f64) -> [[f64; 3]; 3] {
    [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]]
}

pub fn rod_link() -> LinkSpec {
    LinkSpec {
        mass_kg: LINK_MASS,
        com_m: [LINK_LENGTH / 2.0, 0.0, 0.0],
        inertia_kg_m2: diag(LINK_IXX, LINK_IZZ, LINK_IZZ),
        shape: None,
    }
}

pub fn dh_row() -> DhRowSpec {
    DhRowSpec {
        name: None,
        a_m: LINK_LENGTH,
        alpha_rad: 0.0,
        d_m: 0.0,
        theta_rad: 0.0,
        position_limits: [-std::f64::consts::PI, std::f64::consts::PI],
        velocity_limit: 1.0,
        torque_limit: 20.0,
        link: rod_link(),
    }
}

pub fn paper_spec() -> RobotSpec {
    RobotSpec {
        name: "paper_3link".into(),
        kind: "planar".into(),
        base: BaseSpec {
            mass_kg: BASE_MASS,
            inertia_kg_m2: diag(BASE_IZZ, BASE_IZZ, BASE_IZZ),
            shape: None,
        },
        joints: vec![],
        dh: Some(DhSpec {
            mount_xyz_m: [MOUNT_X, 0.0, 0.0],
            mount_rpy_rad: [0.0; 3],
            rows: vec![dh_row(), dh_row(), dh_row()],
        }),
        ee: None,
    }
}

pub fn paper() -> Robot {
    Robot::from_spec(&paper_spec()).expect("paper robot is valid")
}

fn joint(
    name: &str,
    parent: &str,
    kind: &str,
    xyz: [f64; 3],
    rpy: [f64; 3],
    axis: [f64; 3],
    link: LinkSpec,
) -> JointSpec {
    JointSpec {
        name: name.into(),
        parent: parent.into(),
        kind: kind.into(),
        xyz_m: xyz,
        rpy_rad: rpy,
        axis,
        position_limits: [-3.0, 3.0],
        velocity_limit: 1.0,
        torque_limit: 20.0,
        link,
    }
}

fn link(m: f64, com: [f64; 3], i: [[f64; 3]; 3]) -> LinkSpec {
    LinkSpec {
        mass_kg: m,
        com_m: com,
        inertia_kg_m2: i,
        shape: None,
    }
}

/// A spatial robot: a 4-joint arm (revolute, prismatic, twisted frames) plus a 1-joint side branch.
pub fn spatial_spec() -> RobotSpec {
    RobotSpec {
        name: "spatial_test".into(),
        kind: "spatial".into(),
        base: BaseSpec {
            mass_kg: 300.0,
            inertia_kg_m2: [[40.0, 1.0, -0.5], [1.0, 50.0, 0.3], [-0.5, 0.3, 60.0]],
            shape: None,
        },
        joints: vec![
            joint(
                "j1",
                "base",
                "revolute",
                [0.5, 0.1, 0.3],
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                link(6.0, [0.0, 0.0, 0.15], diag(0.05, 0.05, 0.01)),
            ),
            joint(
                "j2",
                "j1",
                "revolute",
                [0.0, 0.0, 0.3],
                [std::f64::consts::FRAC_PI_2, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                link(5.0, [0.2, 0.0, 0.0], diag(0.008, 0.07, 0.07)),
            ),
            joint(
                "j3",
                "j2",
                "prismatic",
                [0.4, 0.0, 0.0],
                [0.0, 0.2, 0.0],
                [1.0, 0.0, 0.0],
                link(3.0, [0.1, 0.0, 0.0], diag(0.003, 0.02, 0.02)),
            ),
            joint(
                "side",
                "base",
                "revolute",
                [-0.5, 0.0, 0.2],
                [0.0, 0.3, 0.0],
                [0.0, 1.0, 0.0],
                link(4.0, [-0.2, 0.0, 0.0], diag(0.004, 0.05, 0.05)),
            ),
            joint(
                "j4",
                "j3",
                "revolute",
                [0.2, 0.0, 0.0],
                [0.0, 0.0, 0.4],
                [0.0, 0.6, 0.8],
                link(
                    2.0,
                    [0.05, 0.01, 0.0],
                    [
                        [0.002, 0.0001, 0.0],
                        [0.0001, 0.003, 0.0],
                        [0.0, 0.0, 0.003],
                    ],
                ),
            ),
        ],
        dh: None,
        ee: Some(EeSpec {
            parent: "j4".into(),
            xyz_m: [0.1, 0.0, 0.0],
            rpy_rad: [0.0; 3],
        }),
    }
}

pub fn spatial() -> Robot {
    Robot::from_spec(&spatial_spec()).expect("spatial robot is valid")
}

/// A small deterministic generator (xorshift) so the tests need no RNG crate plumbing.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// A random state (q, v) of `robot`.
pub fn random_state(robot: &Robot, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let mut q: Vec<f64> = Vec::new();
    if robot.nq_base() == 3 {
        q.extend([
            rng.uniform(-2.0, 2.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-3.0, 3.0),
        ]);
    } else {
        q.extend([
            rng.uniform(-2.0, 2.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-2.0, 2.0),
        ]);
        let quat: Vec<f64> = (0..4).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
        q.extend(quat.iter().map(|x| x / n));
    }
    q.extend((0..robot.n_joints()).map(|_| rng.uniform(-2.5, 2.5)));
    let mut v: Vec<f64> = (0..robot.nv_base())
        .map(|_| rng.uniform(-0.5, 0.5))
        .collect();
    v.extend((0..robot.n_joints()).map(|_| rng.uniform(-1.0, 1.0)));
    (q, v)
}
