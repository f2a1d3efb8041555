//! Seeded runs of every planner on hand-made worlds: success rates, exact collision-freedom of
//! every returned path (checked here segment by segment, independently of the planners),
//! same-seed identity, RRT* tree invariants, statuses and input errors.

use freefloat::geometry::{Bounds, Obstacle, World};
use freefloat::math::{Point2, Vector2};
use freefloat::planning::{
    OptionValue, PlannerConfig, Problem, Solution, Status, Termination, TreeSnapshot, PLANNER_NAMES,
};
use freefloat::Error;

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

/// A 100 m box with a wall at x ∈ [45, 55] and a 6 m gap at y ∈ [47, 53], a disc and a diamond.
fn gap_world() -> World {
    World::new(
        Bounds::new(p(0.0, 0.0), p(100.0, 100.0)).expect("bounds"),
        vec![
            Obstacle::Rect {
                min: p(45.0, 0.0),
                max: p(55.0, 47.0),
            },
            Obstacle::Rect {
                min: p(45.0, 53.0),
                max: p(55.0, 100.0),
            },
            Obstacle::Circle {
                center: p(25.0, 25.0),
                radius: 8.0,
            },
            Obstacle::RotatedRect {
                center: p(75.0, 70.0),
                half_extents: Vector2::new(8.0, 4.0),
                angle: 0.7,
            },
            Obstacle::Polygon {
                vertices: vec![p(70.0, 20.0), p(85.0, 25.0), p(80.0, 35.0)],
            },
        ],
    )
    .expect("world")
}

fn problem() -> Problem {
    Problem::new(p(5.0, 5.0), p(95.0, 95.0), 0.5).expect("problem")
}

/// The independent check: start, goal region, and every whole segment valid.
fn assert_path_valid(world: &World, problem: &Problem, s: &Solution) {
    let path = &s.path;
    assert_eq!(
        path.first(),
        Some(&problem.start),
        "{}: path must start at the start",
        s.planner
    );
    let end = path.last().expect("non-empty");
    assert!(
        (end - problem.goal).norm() <= problem.goal_tolerance,
        "{}: path ends {:?}, outside the goal region",
        s.planner,
        end
    );
    for (i, w) in path.windows(2).enumerate() {
        assert!(
            world.is_segment_valid(&w[0], &w[1]),
            "{}: segment {i} {:?}->{:?} collides",
            s.planner,
            w[0],
            w[1]
        );
    }
    for (i, w) in s.simplified_path.windows(2).enumerate() {
        assert!(
            world.is_segment_valid(&w[0], &w[1]),
            "{}: simplified segment {i} collides",
            s.planner
        );
    }
}

#[test]
fn every_planner_succeeds_99_of_100_and_paths_are_exactly_valid() {
    let world = gap_world();
    let problem = problem();
    let termination = Termination::iterations(200_000).until_first_solution();
    for name in PLANNER_NAMES {
        let planner = PlannerConfig::from_name(name).expect("known");
        let mut successes = 0;
        for seed in 0..100 {
            let s = planner
                .solve(&problem, &world, &termination, seed)
                .expect("valid input");
            if s.status == Status::Exact {
                successes += 1;
                assert_path_valid(&world, &problem, &s);
                let len = s.stats.solution_length.expect("length");
                // Straight-line distance is a lower bound on any path.
                assert!(len >= (problem.goal - problem.start).norm() - problem.goal_tolerance);
                assert!(s.stats.simplified_solution_length.expect("simplified") <= len + 1e-9);
            }
        }
        assert!(successes >= 99, "{name}: {successes}/100 exact solutions");
    }
}

#[test]
fn same_seed_same_path_different_seed_different_path() {
    let world = gap_world();
    let problem = problem();
    let termination = Termination::iterations(3_000);
    for name in PLANNER_NAMES {
        let planner = PlannerConfig::from_name(name).expect("known");
        let a = planner
            .solve(&problem, &world, &termination, 7)
            .expect("ok");
        let b = planner
            .solve(&problem, &world, &termination, 7)
            .expect("ok");
        let c = planner
            .solve(&problem, &world, &termination, 8)
            .expect("ok");
        assert!(
            !a.path.is_empty(),
            "{name} found nothing in 3000 iterations"
        );
        // Bit-identical, not approximately equal.
        let bits = |s: &Solution| {
            s.path
                .iter()
                .map(|q| (q.x.to_bits(), q.y.to_bits()))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b), "{name}: same seed, different path");
        assert_eq!(a.tree, b.tree, "{name}: same seed, different tree");
        assert_ne!(
            bits(&a),
            bits(&c),
            "{name}: seeds 7 and 8 gave the same path"
        );
    }
}

fn assert_tree_invariants(name: &str, t: &TreeSnapshot) {
    let n = t.points.len();
    assert!(n > 100, "{name}: tree too small to be a test ({n})");
    let roots: Vec<usize> = (0..n).filter(|&i| t.parents[i].is_none()).collect();
    assert_eq!(roots, vec![0], "{name}: exactly one root, node 0");
    assert_eq!(t.costs[0], 0.0);
    for i in 1..n {
        let parent = t.parents[i].expect("non-root has a parent");
        let edge = (t.points[i] - t.points[parent]).norm();
        let expected = t.costs[parent] + edge;
        assert!(
            (t.costs[i] - expected).abs() <= 1e-9 * expected.max(1.0),
            "{name}: node {i} cost {} != parent cost + edge {}",
            t.costs[i],
            expected
        );
        // Reachable from the root without a cycle: the parent chain ends at 0 within n steps.
        let mut k = i;
        let mut steps = 0;
        while let Some(q) = t.parents[k] {
            k = q;
            steps += 1;
            assert!(steps <= n, "{name}: cycle through node {i}");
        }
        assert_eq!(k, 0, "{name}: node {i} not reachable from the root");
    }
}

#[test]
fn rrt_star_tree_invariants_hold_after_rewiring() {
    let world = gap_world();
    let problem = problem();
    for name in ["rrt_star", "improved_rrt_star"] {
        for neighborhood in ["k_nearest", "radius"] {
            let mut planner = PlannerConfig::from_name(name).expect("known");
            planner
                .set_option("neighborhood", &OptionValue::Text(neighborhood.into()))
                .expect("option");
            let s = planner
                .solve(&problem, &world, &Termination::iterations(5_000), 3)
                .expect("ok");
            assert_tree_invariants(name, &s.tree);
            // Rewiring happened: the best cost decreased at least once after the first solution.
            assert!(
                s.stats.best_cost_trace.len() >= 2,
                "{name}/{neighborhood}: no improvement recorded"
            );
            let costs: Vec<f64> = s.stats.best_cost_trace.iter().map(|e| e.2).collect();
            assert!(
                costs.windows(2).all(|w| w[1] < w[0]),
                "{name}: best cost must strictly decrease"
            );
            assert_path_valid(&world, &problem, &s);
            // The returned path's length is the goal node's stored cost.
            let goal_cost = s.stats.best_cost_trace.last().expect("trace").2;
            assert!((s.stats.solution_length.expect("len") - goal_cost).abs() < 1e-9);
        }
    }
}

#[test]
fn improved_rrt_star_each_strategy_can_be_switched_off() {
    let world = gap_world();
    let problem = problem();
    for key in ["goal_sampling", "fast_growing", "steer_library"] {
        let mut planner = PlannerConfig::from_name("improved_rrt_star").expect("known");
        planner
            .set_option(key, &OptionValue::Bool(false))
            .expect("option");
        let mut ok = 0;
        for seed in 0..20 {
            let s = planner
                .solve(
                    &problem,
                    &world,
                    &Termination::iterations(200_000).until_first_solution(),
                    seed,
                )
                .expect("ok");
            if s.status == Status::Exact {
                ok += 1;
                assert_path_valid(&world, &problem, &s);
            }
        }
        assert!(ok >= 19, "{key} off: {ok}/20");
    }
}

#[test]
fn invalid_start_and_goal_are_statuses_naming_where() {
    let world = gap_world();
    let t = Termination::iterations(100);
    let planner = PlannerConfig::from_name("rrt").expect("known");
    let inside = Problem::new(p(50.0, 20.0), p(95.0, 95.0), 0.5).expect("finite");
    let s = planner.solve(&inside, &world, &t, 0).expect("ok");
    assert_eq!(s.status, Status::InvalidStart);
    let msg = s.message.expect("message");
    assert!(
        msg.contains("start") && msg.contains("(50, 20)") && msg.contains("obstacle 1"),
        "{msg}"
    );
    let outside = Problem::new(p(5.0, 5.0), p(101.0, 95.0), 0.5).expect("finite");
    let s = planner.solve(&outside, &world, &t, 0).expect("ok");
    assert_eq!(s.status, Status::InvalidGoal);
    assert!(s.message.expect("message").contains("outside the bounds"));
    assert!(s.path.is_empty());
}

#[test]
fn bad_input_is_an_error_naming_field_and_value() {
    assert!(matches!(
        Problem::new(p(f64::NAN, 0.0), p(1.0, 1.0), 0.1),
        Err(Error::NonFinite { .. })
    ));
    assert!(Problem::new(p(0.0, 0.0), p(1.0, 1.0), -0.1)
        .expect_err("must fail")
        .to_string()
        .contains("goal_tolerance"));
    let err = PlannerConfig::from_name("rrt_star_plus")
        .expect_err("must fail")
        .to_string();
    assert!(
        err.contains("rrt_star_plus") && err.contains("improved_rrt_star"),
        "{err}"
    );
    let mut planner = PlannerConfig::from_name("rrt").expect("known");
    let err = planner
        .set_option("step", &OptionValue::Number(0.0))
        .expect_err("must fail")
        .to_string();
    assert!(
        err.contains("step") && err.contains('0') && err.contains("> 0"),
        "{err}"
    );
    let err = planner
        .set_option("stepsize", &OptionValue::Number(1.0))
        .expect_err("must fail")
        .to_string();
    assert!(
        err.contains("stepsize") && err.contains("goal_bias"),
        "{err}"
    );
    assert!(planner
        .set_option("goal_bias", &OptionValue::Number(1.5))
        .is_err());
    assert!(planner
        .set_option("step", &OptionValue::Text("big".into()))
        .is_err());
    let world = gap_world();
    for bad in [
        Termination::time(0.0),
        Termination::time(f64::NAN),
        Termination::iterations(0),
        Termination {
            time_limit_s: None,
            max_iterations: None,
            first_solution: true,
            cost_threshold: None,
        },
    ] {
        let err = planner
            .solve(&problem(), &world, &bad, 0)
            .expect_err("must fail");
        assert!(
            matches!(err, Error::InvalidParameter { .. }),
            "{bad:?}: {err}"
        );
    }
}

#[test]
fn empty_world_and_start_in_goal() {
    let world = World::new(
        Bounds::new(p(0.0, 0.0), p(10.0, 10.0)).expect("bounds"),
        vec![],
    )
    .expect("world");
    let problem = Problem::new(p(1.0, 1.0), p(9.0, 9.0), 0.1).expect("problem");
    for name in PLANNER_NAMES {
        let s = PlannerConfig::from_name(name)
            .expect("known")
            .solve(
                &problem,
                &world,
                &Termination::iterations(10_000).until_first_solution(),
                1,
            )
            .expect("ok");
        assert_eq!(s.status, Status::Exact, "{name}");
        assert_path_valid(&world, &problem, &s);
        // With nothing in the way the shortcut path is the straight line.
        assert_eq!(s.simplified_path.len(), 2, "{name}");
    }
    let same = Problem::new(p(1.0, 1.0), p(1.05, 1.0), 0.1).expect("problem");
    let s = PlannerConfig::from_name("rrt_star")
        .expect("known")
        .solve(&same, &world, &Termination::iterations(10), 1)
        .expect("ok");
    assert_eq!(s.status, Status::Exact);
}

#[test]
fn unreachable_goal_gives_approximate_or_timeout_not_a_wrong_path() {
    // The goal is walled in by four rectangles.
    let world = World::new(
        Bounds::new(p(0.0, 0.0), p(20.0, 20.0)).expect("bounds"),
        vec![
            Obstacle::Rect {
                min: p(14.0, 14.0),
                max: p(20.0, 15.0),
            },
            Obstacle::Rect {
                min: p(14.0, 14.0),
                max: p(15.0, 20.0),
            },
        ],
    )
    .expect("world");
    let problem = Problem::new(p(1.0, 1.0), p(18.0, 18.0), 0.5).expect("problem");
    for name in PLANNER_NAMES {
        let s = PlannerConfig::from_name(name)
            .expect("known")
            .solve(&problem, &world, &Termination::iterations(2_000), 5)
            .expect("ok");
        assert!(
            matches!(s.status, Status::Approximate | Status::Timeout),
            "{name}: {:?}",
            s.status
        );
        for w in s.path.windows(2) {
            assert!(
                world.is_segment_valid(&w[0], &w[1]),
                "{name}: approximate path collides"
            );
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, ..Default::default() })]
    // Random worlds (a disc and a rotated bar anywhere) and seeds: the RRT* invariants hold after
    // rewiring and whatever path comes back passes the exact segment test.
    #[test]
    fn rrt_star_invariants_on_random_worlds(
        cx in 20.0..80.0f64, cy in 20.0..80.0f64, r in 1.0..15.0f64,
        bx in 20.0..80.0f64, by in 20.0..80.0f64, angle in 0.0..std::f64::consts::PI, seed in 0u64..1000,
        improved in proptest::bool::ANY,
    ) {
        let world = World::new(
            Bounds::new(p(0.0, 0.0), p(100.0, 100.0)).expect("bounds"),
            vec![
                Obstacle::Circle { center: p(cx, cy), radius: r },
                Obstacle::RotatedRect { center: p(bx, by), half_extents: Vector2::new(10.0, 2.0), angle },
            ],
        ).expect("world");
        let problem = problem();
        let name = if improved { "improved_rrt_star" } else { "rrt_star" };
        let s = PlannerConfig::from_name(name).expect("known").solve(&problem, &world, &Termination::iterations(1_500), seed).expect("ok");
        assert_tree_invariants(name, &s.tree);
        for w in s.path.windows(2) {
            proptest::prop_assert!(world.is_segment_valid(&w[0], &w[1]));
        }
    }
}

#[test]
fn rrt_and_lazy_rrt_share_options_but_keep_their_names() {
    for name in ["rrt", "lazy_rrt"] {
        let mut config = PlannerConfig::from_name(name).expect("known");
        assert_eq!(config.option_keys(), &["step", "goal_bias"]);
        config
            .set_option("step", &OptionValue::Number(1.5))
            .expect("step");
        config
            .set_option("goal_bias", &OptionValue::Number(0.2))
            .expect("goal_bias");
        let err = config
            .set_option("range", &OptionValue::Number(1.0))
            .expect_err("unknown")
            .to_string();
        assert_eq!(
            err,
            format!("planner `{name}` has no option `range`; its options: step, goal_bias")
        );
    }
}
