#![allow(missing_docs)] // criterion_main! generates an undocumented main
//! Criterion benches of the planning core: the exact segment check, a nearest-neighbour query,
//! and full planner runs on the paper_2d layout (the obstacles of scenarios/paper_2d.toml,
//! written out here because the core crate does not read TOML).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use freefloat::geometry::{Bounds, Obstacle, World};
use freefloat::math::{Point2, Vector2};
use freefloat::planning::{NearestNeighbors, PlannerConfig, Problem, Termination};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

fn paper_world() -> World {
    World::new(
        Bounds::new(p(0.0, 0.0), p(100.0, 100.0)).expect("bounds"),
        vec![
            Obstacle::Circle {
                center: p(50.0, 50.0),
                radius: 14.0,
            },
            Obstacle::Rect {
                min: p(15.0, 55.0),
                max: p(35.0, 75.0),
            },
            Obstacle::Rect {
                min: p(62.0, 20.0),
                max: p(80.0, 38.0),
            },
            Obstacle::RotatedRect {
                center: p(72.0, 70.0),
                half_extents: Vector2::new(12.0, 3.0),
                angle: std::f64::consts::FRAC_PI_4,
            },
            Obstacle::Polygon {
                vertices: vec![p(18.0, 12.0), p(32.0, 16.0), p(26.0, 30.0), p(14.0, 24.0)],
            },
            Obstacle::Polygon {
                vertices: vec![p(80.0, 82.0), p(92.0, 80.0), p(88.0, 90.0)],
            },
            Obstacle::Circle {
                center: p(40.0, 85.0),
                radius: 6.0,
            },
            Obstacle::Circle {
                center: p(88.0, 50.0),
                radius: 7.0,
            },
        ],
    )
    .expect("world")
}

fn segment_check(c: &mut Criterion) {
    let world = paper_world();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    // Segments of the planners' typical length (2–6 m) at random places.
    let segs: Vec<(Point2, Point2)> = (0..1024)
        .map(|_| {
            let a = p(rng.random_range(0.0..100.0), rng.random_range(0.0..100.0));
            let t: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let l: f64 = rng.random_range(2.0..6.0);
            (
                a,
                p(
                    (a.x + l * t.cos()).clamp(0.0, 100.0),
                    (a.y + l * t.sin()).clamp(0.0, 100.0),
                ),
            )
        })
        .collect();
    let mut i = 0;
    c.bench_function("segment_check/paper_2d", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let (a, e) = &segs[i];
            black_box(world.is_segment_valid(a, e))
        })
    });
}

fn nearest_query(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut nn = NearestNeighbors::new();
    for id in 0..10_000u32 {
        nn.add(
            &p(rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)),
            id,
        );
    }
    let queries: Vec<Point2> = (0..1024)
        .map(|_| p(rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)))
        .collect();
    let mut i = 0;
    c.bench_function("nearest_query/10k_states", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            black_box(nn.nearest(&queries[i]))
        })
    });
}

fn planner_runs(c: &mut Criterion) {
    let world = paper_world();
    let problem = Problem::new(p(5.0, 5.0), p(95.0, 95.0), 0.5).expect("problem");
    let mut group = c.benchmark_group("planner_run/paper_2d");
    for name in ["improved_rrt_star", "rrt_star", "rrt_connect"] {
        let planner = PlannerConfig::from_name(name).expect("known");
        let first = Termination::iterations(1_000_000).until_first_solution();
        let mut seed = 0;
        group.bench_function(format!("{name}/first_solution"), |b| {
            b.iter(|| {
                seed += 1;
                black_box(planner.solve(&problem, &world, &first, seed).expect("ok"))
            })
        });
    }
    let planner = PlannerConfig::from_name("rrt_star").expect("known");
    let fixed = Termination::iterations(5_000);
    group.sample_size(20);
    group.bench_function("rrt_star/5000_iterations", |b| {
        b.iter(|| black_box(planner.solve(&problem, &world, &fixed, 1).expect("ok")))
    });
    group.finish();
}

criterion_group!(benches, segment_check, nearest_query, planner_runs);
criterion_main!(benches);
