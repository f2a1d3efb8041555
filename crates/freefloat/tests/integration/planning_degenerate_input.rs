//! Inputs at the edge of floating point that used to panic inside the planners: bounds whose
//! extent overflows, and steps so small that a step from a state rounds back to that state.

use freefloat::geometry::{Bounds, Obstacle, World};
use freefloat::math::Point2;
use freefloat::planning::planners::{
    ImprovedRrtStar, ImprovedRrtStarOptions, LazyRrt, LazyRrtOptions, Rrt, RrtConnect,
    RrtConnectOptions, RrtOptions, RrtStar, RrtStarOptions,
};
use freefloat::planning::{
    OptionValue, Planner, PlannerConfig, Problem, RunContext, Termination, PLANNER_NAMES,
};
use freefloat::Error;

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

#[test]
fn bounds_with_an_infinite_extent_are_rejected() {
    // Both corners finite, but 1e308 − (−1e308) = 2e308 overflows f64 (max ≈ 1.797e308).
    let err = Bounds::new(p(-1e308, -1e308), p(1e308, 1e308)).expect_err("must fail");
    let msg = err.to_string();
    assert!(matches!(err, Error::InvalidParameter { .. }), "{msg}");
    assert!(
        msg.contains("`bounds`") && msg.contains("-1e308 to 1e308"),
        "{msg}"
    );
}

#[test]
fn the_largest_allowed_bounds_still_plan() {
    // Extent 1e150 (the maximum): squared distances ≤ 2e300 stay finite, so every planner
    // grows; start (0, 0) to goal (1e149, 1e149) is 1.414e149 m, 15 steps of 1e148.
    let world = World::new(
        Bounds::new(p(0.0, 0.0), p(1e150, 1e150)).expect("b"),
        vec![],
    )
    .expect("world");
    let problem = Problem::new(p(0.0, 0.0), p(1e149, 1e149), 1e148).expect("problem");
    for name in PLANNER_NAMES {
        let mut config = PlannerConfig::from_name(name).expect("known");
        config
            .set_option("step", &OptionValue::Number(1e148))
            .expect("step");
        let s = config
            .solve(&problem, &world, &Termination::iterations(200), 1)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(s.stats.graph_states > 10, "{name}: {:?}", s.stats);
    }
}

#[test]
fn a_step_that_rounds_away_is_rejected_naming_the_minimum() {
    // Bounds 100 × 100: diagonal 100√2 = 141.42 m, minimum step 1e-4 × that = 0.014142 m.
    let world = World::new(
        Bounds::new(p(0.0, 0.0), p(100.0, 100.0)).expect("b"),
        vec![],
    )
    .expect("world");
    let problem = Problem::new(p(5.0, 5.0), p(95.0, 95.0), 0.5).expect("problem");
    for name in PLANNER_NAMES {
        for step in [1e-300, 1.4e-2] {
            let mut config = PlannerConfig::from_name(name).expect("known");
            config
                .set_option("step", &OptionValue::Number(step))
                .expect("positive");
            let err = config
                .solve(&problem, &world, &Termination::iterations(100), 0)
                .expect_err("must fail");
            let msg = err.to_string();
            assert!(
                msg.contains("`step`")
                    && msg.contains(&format!("{step:?}"))
                    && msg.contains("≥ 0.01414213562373095"),
                "{name}: {msg}"
            );
        }
        // Just above the minimum is accepted (the improved RRT*'s detailed step is checked
        // below). RRT-Connect's connect step then needs ~10⁴ steps to cross the box; the time
        // limit is checked inside the connect loop too.
        if name == "improved_rrt_star" {
            continue;
        }
        let mut config = PlannerConfig::from_name(name).expect("known");
        config
            .set_option("step", &OptionValue::Number(1.5e-2))
            .expect("positive");
        let limits = Termination {
            time_limit_s: Some(0.3),
            ..Termination::iterations(10)
        };
        let started = std::time::Instant::now();
        let s = config
            .solve(&problem, &world, &limits, 0)
            .expect("accepted");
        assert!(s.stats.graph_states > 1, "{name}");
        assert!(
            started.elapsed().as_secs_f64() < 5.0,
            "{name} ignored the time limit"
        );
    }
    // The improved RRT*'s detailed step (factor × step) has the same minimum: 1.0 × 0.01 = 0.01
    // m < 0.014142 m.
    let mut config = PlannerConfig::from_name("improved_rrt_star").expect("known");
    config
        .set_option("step", &OptionValue::Number(1.0))
        .expect("ok");
    config
        .set_option("detail_step_factor", &OptionValue::Number(0.01))
        .expect("ok");
    let msg = config
        .solve(&problem, &world, &Termination::iterations(10), 0)
        .expect_err("must fail")
        .to_string();
    assert!(msg.contains("detail_step_factor × step"), "{msg}");
}

/// Grows each planner directly (bypassing the option check) with a step that rounds away from
/// every state: no duplicate states may be added and the run must end, without a panic.
#[test]
fn no_planner_adds_a_state_equal_to_its_parent() {
    let world = World::new(
        Bounds::new(p(0.0, 0.0), p(10.0, 10.0)).expect("b"),
        vec![Obstacle::Rect {
            min: p(4.0, 4.0),
            max: p(6.0, 6.0),
        }],
    )
    .expect("world");
    let problem = Problem::new(p(1.0, 1.0), p(9.0, 9.0), 0.5).expect("problem");
    let step = 1e-300;
    let planners: Vec<Box<dyn Planner>> = vec![
        Box::new(Rrt::new(RrtOptions {
            step,
            ..Default::default()
        })),
        Box::new(LazyRrt::new(LazyRrtOptions {
            step,
            ..Default::default()
        })),
        Box::new(RrtConnect::new(RrtConnectOptions { step })),
        Box::new(RrtStar::new(RrtStarOptions {
            step,
            ..Default::default()
        })),
        Box::new(ImprovedRrtStar::new(ImprovedRrtStarOptions {
            step,
            ..Default::default()
        })),
    ];
    for planner in planners {
        let mut ctx = RunContext::new(problem, &world, Termination::iterations(500), 3);
        let growth = planner.grow(&mut ctx);
        // Only the roots: one tree, or two for RRT-Connect.
        let roots = if planner.name() == "rrt_connect" {
            2
        } else {
            1
        };
        assert_eq!(growth.graph_states, roots, "{}", planner.name());
        assert_eq!(ctx.iterations, 500, "{}", planner.name());
    }
}

#[test]
fn directions_must_be_an_integer_at_least_4() {
    for bad in [1.5, 4.5, 3.0] {
        let mut config = PlannerConfig::from_name("improved_rrt_star").expect("known");
        let msg = config
            .set_option("directions", &OptionValue::Number(bad))
            .expect_err("must fail")
            .to_string();
        assert!(
            msg.contains("`directions`")
                && msg.contains(&bad.to_string())
                && msg.contains("an integer ≥ 4"),
            "{msg}"
        );
    }
    let mut config = PlannerConfig::from_name("improved_rrt_star").expect("known");
    assert!(config
        .set_option("directions", &OptionValue::Number(4.0))
        .is_ok());
}

#[test]
fn start_equal_to_goal_has_length_plus_zero() {
    // A one-point path has length +0.0, not the -0.0 of an empty float sum.
    assert!(freefloat::planning::path_length(&[p(1.0, 2.0)]).is_sign_positive());
    let world =
        World::new(Bounds::new(p(0.0, 0.0), p(10.0, 10.0)).expect("b"), vec![]).expect("world");
    let problem = Problem::new(p(3.0, 3.0), p(3.0, 3.0), 0.5).expect("problem");
    for name in PLANNER_NAMES {
        let s = PlannerConfig::from_name(name)
            .expect("known")
            .solve(&problem, &world, &Termination::iterations(10), 0)
            .expect("ok");
        let len = s.stats.solution_length.expect("exact");
        assert!(len == 0.0 && len.is_sign_positive(), "{name}: {len:?}");
    }
}

#[test]
fn k_nearest_never_asks_for_more_neighbours_than_states() {
    // Issue 11: RRT*'s k was handed to kiddo unclamped (rewire_factor 1e8 reserved ~25 GB).
    // The index now answers a huge k with every state, closest first.
    let mut nn = freefloat::planning::NearestNeighbors::new();
    for (i, x) in [3.0, 1.0, 2.0].into_iter().enumerate() {
        nn.add(&p(x, 0.0), i as u32);
    }
    let mut out = Vec::new();
    nn.k_nearest(&p(0.0, 0.0), usize::MAX, &mut out);
    assert_eq!(out, vec![1, 2, 0]);
    // And the largest allowed factor plans on a tree of a few hundred states.
    let world = World::new(
        Bounds::new(p(0.0, 0.0), p(100.0, 100.0)).expect("bounds"),
        vec![],
    )
    .expect("world");
    let problem = Problem::new(p(5.0, 5.0), p(95.0, 95.0), 0.5).expect("problem");
    for name in ["rrt_star", "improved_rrt_star"] {
        let mut c = PlannerConfig::from_name(name).expect("known");
        c.set_option("rewire_factor", &OptionValue::Number(100.0))
            .expect("100 is allowed");
        let s = c
            .solve(&problem, &world, &Termination::iterations(300), 1)
            .expect("runs");
        assert!(s.stats.graph_states <= 301);
        let err = c
            .set_option("rewire_factor", &OptionValue::Number(1e18))
            .expect_err("above the bound");
        assert!(err.to_string().contains("≤ 100"), "{err}");
    }
}
