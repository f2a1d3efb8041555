//! The improved RRT*'s growth rules traced by hand on tiny worlds (Def. 1–2 of the paper), and
//! its lengths against the exact shortest path (visibility graph).

use freefloat::geometry::{Bounds, Obstacle, World};
use freefloat::math::Point2;
use freefloat::planning::{
    shortest_path, OptionValue, PlannerConfig, Problem, ShortestPathOptions, Status, Termination,
};

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

fn planner(options: &[(&str, OptionValue)]) -> PlannerConfig {
    let mut c = PlannerConfig::from_name("improved_rrt_star").expect("known");
    for (k, v) in options {
        c.set_option(k, v).expect("valid option");
    }
    c
}

/// The single-tree planner (two-tree phase and tightening off), whose growth the hand traces
/// follow.
fn single_tree(options: &[(&str, OptionValue)]) -> PlannerConfig {
    let mut c = planner(&[
        ("bidirectional", OptionValue::Bool(false)),
        ("tighten", OptionValue::Bool(false)),
    ]);
    for (k, v) in options {
        c.set_option(k, v).expect("valid option");
    }
    c
}

fn world(obstacles: Vec<Obstacle>) -> World {
    World::new(
        Bounds::new(p(0.0, 0.0), p(100.0, 100.0)).expect("bounds"),
        obstacles,
    )
    .expect("world")
}

#[test]
fn fast_growing_takes_three_steps_at_a_time_towards_the_goal() {
    // ε = 0: every sample is the goal. From (10, 50) to (70, 50) with step 2 the exploring
    // nodes are 2, 4, 6 m out and the farthest (6 m) is free each time: 60 / 6 = 10 edges.
    let problem = Problem::new(p(10.0, 50.0), p(70.0, 50.0), 0.0).expect("problem");
    let t = Termination::iterations(1000).until_first_solution();
    let s = single_tree(&[("epsilon", OptionValue::Number(0.0))])
        .solve(&problem, &world(vec![]), &t, 1)
        .expect("ok");
    assert_eq!(s.status, Status::Exact);
    assert_eq!(s.stats.path_states, 11);
    assert_eq!(s.stats.iterations, 10);
    for (k, q) in s.path.iter().enumerate() {
        assert!(
            (q.x - (10.0 + 6.0 * k as f64)).abs() < 1e-9 && q.y == 50.0,
            "{k}: {q:?}"
        );
    }
    // Without the fast-growing strategy: one 2 m step per iteration, 30 edges.
    let off = single_tree(&[
        ("epsilon", OptionValue::Number(0.0)),
        ("fast_growing", OptionValue::Bool(false)),
    ]);
    let s = off.solve(&problem, &world(vec![]), &t, 1).expect("ok");
    assert_eq!(s.stats.path_states, 31);
}

#[test]
fn detailed_mode_uses_the_small_step_next_to_an_obstacle() {
    // Wall x ∈ [20, 21], y ∈ [40, 60] across the start–goal line y = 50. Step 2, small step
    // 0.25 × 2 = 0.5. Iteration 1: 6 m to (16, 50), free. Iteration 2 from (16, 50): 3× = 22
    // and 2× = 20 touch the wall, 1× = 18 is free -> (18, 50), marked detailed. Iteration 3
    // from (18, 50) in detailed mode: exploring nodes 0.5, 1.0, 1.5 m out; the farthest, 19.5,
    // is free -> (19.5, 50).
    let w = world(vec![Obstacle::Rect {
        min: p(20.0, 40.0),
        max: p(21.0, 60.0),
    }]);
    let problem = Problem::new(p(10.0, 50.0), p(90.0, 50.0), 0.5).expect("problem");
    let s = single_tree(&[("epsilon", OptionValue::Number(0.0))])
        .solve(&problem, &w, &Termination::iterations(3), 1)
        .expect("ok");
    let pts = &s.tree.points;
    assert_eq!(pts.len(), 4, "{pts:?}");
    for (k, x) in [10.0, 16.0, 18.0, 19.5].into_iter().enumerate() {
        assert!(
            (pts[k].x - x).abs() < 1e-12 && pts[k].y == 50.0,
            "state {k}: {:?}, expected ({x}, 50)",
            pts[k]
        );
    }
    // The branch is then pruned at the wall; the steer function finds a way around and the run
    // succeeds with an exactly valid path.
    let s = single_tree(&[])
        .solve(
            &problem,
            &w,
            &Termination::iterations(100_000).until_first_solution(),
            1,
        )
        .expect("ok");
    assert_eq!(s.status, Status::Exact);
    assert!(s.path.windows(2).all(|q| w.is_segment_valid(&q[0], &q[1])));
}

#[test]
fn every_strategy_on_generated_worlds_gives_exact_checked_deterministic_paths() {
    // Every family, a few seeds, with the additions (e)–(g) on (the default): iteration-limited
    // runs repeat bit for bit, and every returned path passes the exact segment test again here.
    use freefloat::worlds::{generate, Family};
    for family in Family::ALL {
        for seed in 0..3 {
            let g = generate(family, seed, &[]).expect("generated");
            let w = g.world().expect("world");
            let problem = Problem::new(g.start, g.goal, g.goal_tolerance).expect("problem");
            let t = Termination::iterations(3000);
            let a = planner(&[]).solve(&problem, &w, &t, seed).expect("ok");
            let b = planner(&[]).solve(&problem, &w, &t, seed).expect("ok");
            assert_eq!(a.path, b.path, "{} seed {seed}", family.name());
            assert_eq!(a.stats.best_cost_trace.len(), b.stats.best_cost_trace.len());
            assert!(a.path.windows(2).all(|q| w.is_segment_valid(&q[0], &q[1])));
            if a.status == Status::Exact {
                let end = a.path.last().expect("a path");
                assert!((end - g.goal).norm() <= g.goal_tolerance);
            }
        }
    }
}

#[test]
fn informed_sampling_and_pruning_shorten_the_path_within_the_same_iterations() {
    // An open world with one disc between start and goal: with (f) and (g) the path after
    // 4000 iterations is no longer than without them, on every seed, and pruning keeps the
    // tree smaller (single tree, no tightening: (f) and (g) alone). The optimum wraps the disc: 2 tangents + arc, computed from geometry.
    let w = world(vec![Obstacle::Circle {
        center: p(50.0, 50.0),
        radius: 10.0,
    }]);
    let problem = Problem::new(p(10.0, 50.0), p(90.0, 50.0), 0.0).expect("problem");
    // Tangent length √(40² − 10²), arc 10·(π − 2·acos(10/40)).
    let optimum = 2.0 * (1500.0f64).sqrt() + 10.0 * (std::f64::consts::PI - 2.0 * (0.25f64).acos());
    let t = Termination::iterations(4000);
    let (mut on_total, mut off_total) = (0.0, 0.0);
    for seed in 0..6 {
        let on = single_tree(&[]).solve(&problem, &w, &t, seed).expect("ok");
        let off = single_tree(&[
            ("informed", OptionValue::Bool(false)),
            ("prune", OptionValue::Bool(false)),
        ])
        .solve(&problem, &w, &t, seed)
        .expect("ok");
        let (a, b) = (
            on.stats.solution_length.expect("solved"),
            off.stats.solution_length.expect("solved"),
        );
        assert!(a >= optimum - 1e-9 && b >= optimum - 1e-9);
        assert!(
            on.stats.graph_states < off.stats.graph_states,
            "seed {seed}"
        );
        on_total += a - optimum;
        off_total += b - optimum;
    }
    assert!(
        on_total < off_total,
        "excess with (f), (g): {on_total}, without: {off_total}"
    );
}

/// On every seed the first solution (two-tree phase, tightened) is within issue 16's 6 % of
/// the exact optimum of [`wall_and_disc`], never below it, and exactly valid.
#[test]
fn the_default_planner_starts_near_the_exact_optimum_on_a_wall_and_a_disc() {
    let (w, problem, optimum) = wall_and_disc();
    for seed in 0..4 {
        let r = planner(&[])
            .solve(&problem, &w, &Termination::iterations(1500), seed)
            .expect("ok");
        assert_eq!(r.status, Status::Exact);
        let first = r.stats.first_solution_length.expect("first") / optimum;
        let last = r.stats.solution_length.expect("solved") / optimum;
        // The 128-gon of the exact path lies 3e-4 outside the disc: a path may undercut it.
        assert!(last >= 1.0 - 4e-4, "seed {seed}: below the optimum, {last}");
        assert!(first <= 1.06, "seed {seed}: first {first}");
        assert!(r.path.windows(2).all(|q| w.is_segment_valid(&q[0], &q[1])));
        assert!(problem.in_goal(r.path.last().expect("path")));
    }
}

/// Convergence on [`wall_and_disc`], in two parts, because a bound on the global optimum after
/// a fixed number of iterations is a bet on luck, not a property of the planner. RRT* is
/// asymptotically optimal (Karaman & Frazzoli 2011): the probability that the best path is
/// still in a worse homotopy class after n iterations tends to 0 but is positive for every
/// finite n. Measured (session 6): of seeds 0–199, five (0, 70, 71, 81, 151) start in the class
/// below the wall (1.031 × the optimum, locally tight); the RRT* phase reaches the optimal
/// class over the wall at iterations 1217, 2091, 2434, 2524 and 2585 (the tree must fill the
/// informed ellipse up to the 5 m gap above the wall). The old bound, every seed within 0.5 %
/// after 1500 iterations, failed on seed 0 for that reason.
///
/// (1) After 1500 iterations every seed is within 0.5 % of the shortest path of the homotopy
/// class it ends in (which side of the wall, which side of the disc), the oracle being the
/// exact shortest path with the other sides closed off: tightening and rewiring must have
/// converged inside the class, whatever the class.
/// (2) After 4000 iterations (1.5 × the latest measured escape) every seed is within 0.5 % of
/// the global optimum: the planner must leave a worse class at the measured rate.
#[test]
fn the_default_planner_converges_in_its_class_and_then_to_the_exact_optimum() {
    let (w, problem, optimum) = wall_and_disc();
    let mut worse_class = 0;
    for seed in 0..4 {
        let r = planner(&[])
            .solve(&problem, &w, &Termination::iterations(1500), seed)
            .expect("ok");
        let last = r.stats.solution_length.expect("solved");
        let over_wall = y_where_x(&r.path, 32.0) > 75.0;
        let over_disc = y_where_x(&r.path, 62.0) > 45.0;
        let class = class_optimum(&w, &problem, over_wall, over_disc);
        let wall = ["under the wall", "over the wall"][usize::from(over_wall)];
        let disc = ["under the disc", "over the disc"][usize::from(over_disc)];
        assert!(
            last <= class * 1.005 && last >= class * (1.0 - 4e-4),
            "seed {seed}: {last} m after 1500 iterations, its class ({wall}, {disc}) {class} m"
        );
        worse_class += usize::from(class > optimum * 1.005);
        let r = planner(&[])
            .solve(&problem, &w, &Termination::iterations(4000), seed)
            .expect("ok");
        let last = r.stats.solution_length.expect("solved") / optimum;
        assert!(
            (1.0 - 4e-4..1.005).contains(&last),
            "seed {seed}: after 4000 iterations {last}"
        );
        assert!(r.path.windows(2).all(|q| w.is_segment_valid(&q[0], &q[1])));
    }
    // Seed 0 is one of the measured worse-class starts: (1) and (2) both test something.
    assert_eq!(
        worse_class, 1,
        "seeds ending 1500 iterations in a worse class"
    );
}

/// A wall x ∈ [30, 34], y ∈ [10, 75] and a disc r 8 at (62, 45) between (10, 40) and
/// (90, 50), goal disc 0.5 m; and its optimum into the goal disc: the visibility-graph shortest
/// path to the goal minus 0.5 m (the disc is free).
fn wall_and_disc() -> (World, Problem, f64) {
    let w = world(wall_and_disc_obstacles());
    let problem = Problem::new(p(10.0, 40.0), p(90.0, 50.0), 0.5).expect("problem");
    let optimum = shortest_to_goal_disc(&w, &problem);
    (w, problem, optimum)
}

fn wall_and_disc_obstacles() -> Vec<Obstacle> {
    vec![
        Obstacle::Rect {
            min: p(30.0, 10.0),
            max: p(34.0, 75.0),
        },
        Obstacle::Circle {
            center: p(62.0, 45.0),
            radius: 8.0,
        },
    ]
}

fn shortest_to_goal_disc(w: &World, problem: &Problem) -> f64 {
    shortest_path(
        w,
        problem.start,
        problem.goal,
        ShortestPathOptions::default(),
    )
    .expect("query")
    .expect("reachable")
    .length
        - problem.goal_tolerance
}

/// The shortest path into the goal disc that passes the wall and the disc on the given sides:
/// the other sides are closed by walls from the obstacle to the bounds.
fn class_optimum(w: &World, problem: &Problem, over_wall: bool, over_disc: bool) -> f64 {
    let mut obstacles = wall_and_disc_obstacles();
    // A block over x ∈ x.0..x.1, y ∈ y.0..y.1: the side of an obstacle the path does not take.
    let mut close = |x: (f64, f64), y: (f64, f64)| {
        obstacles.push(Obstacle::Rect {
            min: p(x.0, y.0),
            max: p(x.1, y.1),
        })
    };
    // Closing the way not taken: under the wall, or over it; under the disc, or over it.
    close(
        (30.0, 34.0),
        [(75.0, 100.0), (0.0, 10.0)][usize::from(over_wall)],
    );
    close(
        (61.5, 62.5),
        [(52.0, 100.0), (0.0, 38.0)][usize::from(over_disc)],
    );
    let closed = World::new(*w.bounds(), obstacles).expect("world");
    shortest_to_goal_disc(&closed, problem)
}

/// The path's y (m) where it first crosses the vertical line at `x`.
fn y_where_x(path: &[Point2], x: f64) -> f64 {
    path.windows(2)
        .find(|s| (s[0].x - x) * (s[1].x - x) <= 0.0 && s[0].x != s[1].x)
        .map(|s| s[0].y + (s[1].y - s[0].y) * (x - s[0].x) / (s[1].x - s[0].x))
        .expect("the path crosses the line")
}
