//! Per-call times of the model algorithms (docs/benchmarks.md, "Dynamics"):
//! `cargo bench -p freefloat --bench dynamics`. Robots: the paper's planar 3-link (nv = 6, the
//! model tests' spec, tests/common) and the spatial 7-joint arm of robots/spatial_7dof.toml
//! (nv = 13), written out here as a spec.

// criterion's macros generate undocumented items.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use freefloat::model::{
    self, batch::for_each_row, BaseSpec, Data, EeSpec, JointSpec, LinkSpec, Robot, RobotSpec,
};

#[path = "../tests/common/mod.rs"]
mod common;

use common::{diag, paper};

fn spatial_7dof() -> Robot {
    let h = std::f64::consts::FRAC_PI_2;
    let j = |name: &str,
             parent: &str,
             kind: &str,
             xyz: [f64; 3],
             rpy: [f64; 3],
             axis: [f64; 3],
             m: f64,
             com: [f64; 3],
             i: [[f64; 3]; 3]| JointSpec {
        name: name.into(),
        parent: parent.into(),
        kind: kind.into(),
        xyz_m: xyz,
        rpy_rad: rpy,
        axis,
        position_limits: [-3.0, 3.0],
        velocity_limit: 1.0,
        torque_limit: 50.0,
        link: LinkSpec {
            mass_kg: m,
            com_m: com,
            inertia_kg_m2: i,
            shape: None,
        },
    };
    let z = [0.0, 0.0, 1.0];
    let spec = RobotSpec {
        name: "spatial_7dof".into(),
        kind: "spatial".into(),
        base: BaseSpec {
            mass_kg: 400.0,
            inertia_kg_m2: [
                [54.6667, 1.5, -0.8],
                [1.5, 69.3333, 0.5],
                [-0.8, 0.5, 81.3333],
            ],
            shape: None,
        },
        joints: vec![
            j(
                "j1",
                "base",
                "revolute",
                [0.3, 0.2, 0.4],
                [0.0; 3],
                z,
                6.0,
                [0.0, 0.0, 0.15],
                diag(0.05, 0.05, 0.01),
            ),
            j(
                "j2",
                "j1",
                "revolute",
                [0.0, 0.0, 0.3],
                [h, 0.0, 0.0],
                z,
                5.0,
                [0.2, 0.0, 0.0],
                diag(0.008, 0.07, 0.07),
            ),
            j(
                "j3",
                "j2",
                "revolute",
                [0.4, 0.0, 0.0],
                [-h, 0.0, 0.0],
                z,
                4.0,
                [0.0, 0.01, 0.15],
                [
                    [0.04, 0.001, 0.0],
                    [0.001, 0.04, 0.002],
                    [0.0, 0.002, 0.006],
                ],
            ),
            j(
                "j4",
                "j3",
                "revolute",
                [0.0, 0.0, 0.3],
                [h, 0.0, 0.2],
                z,
                4.0,
                [0.17, 0.0, 0.0],
                diag(0.006, 0.045, 0.045),
            ),
            j(
                "j5",
                "j4",
                "revolute",
                [0.35, 0.0, 0.0],
                [-h, 0.0, 0.0],
                z,
                3.0,
                [0.0, 0.0, 0.12],
                diag(0.02, 0.02, 0.004),
            ),
            j(
                "j6",
                "j5",
                "revolute",
                [0.0, 0.0, 0.25],
                [h, 0.0, 0.0],
                [0.0, 0.6, 0.8],
                2.0,
                [0.07, 0.0, 0.0],
                diag(0.002, 0.006, 0.006),
            ),
            j(
                "j7",
                "j6",
                "revolute",
                [0.15, 0.0, 0.0],
                [0.0, 0.3, 0.0],
                [1.0, 0.0, 0.0],
                1.5,
                [0.05, 0.01, 0.0],
                [
                    [0.0015, 0.0002, 0.0],
                    [0.0002, 0.003, 0.0],
                    [0.0, 0.0, 0.003],
                ],
            ),
            j(
                "tool",
                "j7",
                "fixed",
                [0.1, 0.0, 0.0],
                [0.0, 0.0, 0.5],
                z,
                1.0,
                [0.03, 0.0, 0.0],
                diag(0.002, 0.003, 0.003),
            ),
        ],
        dh: None,
        ee: Some(EeSpec {
            parent: "tool".into(),
            xyz_m: [0.1, 0.0, 0.0],
            rpy_rad: [0.0; 3],
        }),
    };
    Robot::from_spec(&spec).expect("valid")
}

fn state(robot: &Robot) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q: Vec<f64> = if robot.nq_base() == 3 {
        vec![0.3, -0.2, 0.4]
    } else {
        vec![0.3, -0.2, 0.4, 0.1, -0.2, 0.3, 0.927]
    };
    if robot.nq_base() == 7 {
        let n = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        for x in &mut q[3..7] {
            *x /= n;
        }
    }
    q.extend((0..robot.n_joints()).map(|i| 0.3 + 0.2 * i as f64));
    let v: Vec<f64> = (0..robot.nv())
        .map(|i| 0.1 * ((i % 5) as f64 - 2.0))
        .collect();
    let tau: Vec<f64> = (0..robot.n_joints())
        .map(|i| 1.0 - 0.3 * i as f64)
        .collect();
    (q, v, tau)
}

fn per_call(c: &mut Criterion) {
    for (name, robot) in [("paper_3link", paper()), ("spatial_7dof", spatial_7dof())] {
        let (q, v, tau) = state(&robot);
        let mut data = Data::new(&robot);
        let mut g = c.benchmark_group(name);
        g.bench_function("crba H", |b| {
            b.iter(|| model::crba(&robot, &mut data, black_box(&q)))
        });
        g.bench_function("rnea C v", |b| {
            b.iter(|| model::nonlinear_effects(&robot, &mut data, black_box(&q), black_box(&v)))
        });
        g.bench_function("generalized_jacobian J* (kinematics + H + solve)", |b| {
            b.iter(|| model::generalized_jacobian(&robot, &mut data, black_box(&q)))
        });
        g.bench_function("forward_dynamics", |b| {
            b.iter(|| {
                model::forward_dynamics(
                    &robot,
                    &mut data,
                    black_box(&q),
                    black_box(&v),
                    black_box(&tau),
                    None,
                )
            })
        });
        g.bench_function("inverse_dynamics", |b| {
            b.iter(|| {
                model::inverse_dynamics(
                    &robot,
                    &mut data,
                    black_box(&q),
                    black_box(&v),
                    black_box(&tau),
                    None,
                )
            })
        });
        g.bench_function("kinetic_energy", |b| {
            b.iter(|| model::kinetic_energy(&robot, &mut data, black_box(&q), black_box(&v)))
        });
        g.finish();
    }
}

fn batch(c: &mut Criterion) {
    let robot = paper();
    let rows = 100_000;
    let nq = robot.nq();
    let qs: Vec<f64> = (0..rows)
        .flat_map(|r| {
            let t = r as f64 * 1e-3;
            [t.sin(), t.cos(), t, 0.5 * t.sin(), t.cos() - 0.5, 0.3 * t]
        })
        .collect();
    let mut g = c.benchmark_group("paper_3link batch");
    g.sample_size(10);
    g.bench_function("J* x 100000 (rayon)", |b| {
        b.iter_batched(
            || vec![0.0; rows * 9],
            |mut out| {
                for_each_row(&robot, rows, &mut out, 9, |data, r, o| {
                    model::generalized_jacobian(&robot, data, &qs[r * nq..(r + 1) * nq])?;
                    for i in 0..3 {
                        for j in 0..3 {
                            o[i * 3 + j] = data.jstar[(i, j)];
                        }
                    }
                    Ok(())
                })
                .expect("valid rows");
                out
            },
            BatchSize::LargeInput,
        )
    });
    g.finish();
}

criterion_group!(benches, per_call, batch);
criterion_main!(benches);
