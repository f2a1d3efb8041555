#![allow(missing_docs)] // criterion_main! generates an undocumented main
//! Capture planning on `paper_capture` (docs/capture-pipeline.md): end to end, the ablation
//! without whole-arm checking, and the kinematic layer's node evaluation. Before the criterion
//! groups, the per-layer wall times of `plan_capture` (its own `timings`) are printed as the mean
//! of 10 runs, which is what docs/benchmarks.md reports.

#![allow(clippy::unwrap_used)]

#[path = "../tests/capture_support/mod.rs"]
mod capture_support;

use criterion::{criterion_group, criterion_main, Criterion};
use freefloat::capture::{plan_capture, read_capture};
use freefloat::layers::{ArmObstacles, KinematicLayer, KinematicOptions};
use freefloat::math::Point2;
use std::hint::black_box;

fn per_layer_report() {
    let (problem, options) = read_capture(&capture_support::paper_capture().to_string()).unwrap();
    let runs = 10;
    let mut sum = [0.0f64; 8];
    for _ in 0..runs {
        let plan = plan_capture(&problem, &options).unwrap();
        let t = plan.timings;
        for (s, v) in sum.iter_mut().zip([
            t.tree,
            t.clearance,
            t.kinematic,
            t.tracking,
            t.time_law,
            t.dynamics,
            t.simulation,
            t.total,
        ]) {
            *s += v;
        }
    }
    let names = [
        "tree",
        "clearance",
        "kinematic",
        "tracking",
        "time_law",
        "dynamics",
        "simulation",
        "total",
    ];
    println!(
        "paper_capture per-layer mean wall time over {runs} runs (seed {}):",
        options.seed
    );
    for (n, s) in names.iter().zip(sum) {
        println!("  {n:<10} {:8.2} ms", 1e3 * s / runs as f64);
    }
}

fn capture(c: &mut Criterion) {
    per_layer_report();
    let (problem, options) = read_capture(&capture_support::paper_capture().to_string()).unwrap();
    let mut g = c.benchmark_group("plan_capture");
    g.sample_size(10);
    g.bench_function("paper_capture", |b| {
        b.iter(|| black_box(plan_capture(&problem, &options).unwrap()))
    });
    let mut ee_only = options.clone();
    ee_only.whole_arm_checking = false;
    g.bench_function("paper_capture_ee_only", |b| {
        b.iter(|| black_box(plan_capture(&problem, &ee_only).unwrap()))
    });
    g.finish();

    let layer = KinematicLayer::new(
        problem.robot.clone(),
        ArmObstacles::new(problem.obstacles_inertial.clone(), vec![]).unwrap(),
        KinematicOptions::default(),
        Point2::new(0.0, 0.0),
    )
    .unwrap();
    let q = capture_support::Q_START;
    c.bench_function("kinematic/flexibility_36_orientations", |b| {
        b.iter(|| {
            black_box(layer.flexibility(&Point2::new(1.2, 0.1), 0.0, Some(0.07), &q, usize::MAX))
        })
    });
}

criterion_group!(benches, capture);
criterion_main!(benches);
