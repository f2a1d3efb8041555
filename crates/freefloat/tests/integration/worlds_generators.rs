//! The seeded world generators: every family gives valid, reachable problems of its kind, the
//! same problem for the same seed, and clear errors for bad parameters.

use freefloat::geometry::Obstacle;
use freefloat::planning::{shortest_path, OptionValue, ShortestPathOptions};
use freefloat::worlds::{generate, Family};
use freefloat::Error;

fn gen(family: Family, seed: u64) -> freefloat::worlds::GeneratedWorld {
    generate(family, seed, &[]).expect("default parameters generate")
}

#[test]
fn every_family_gives_valid_reachable_problems() {
    for family in Family::ALL {
        for seed in 0..8 {
            let g = gen(family, seed);
            let world = g.world().expect("a valid world");
            assert!(
                world.is_point_valid(&g.start),
                "{} seed {seed}: start",
                family.name()
            );
            assert!(
                world.is_point_valid(&g.goal),
                "{} seed {seed}: goal",
                family.name()
            );
            // 128 sides: the default of the benchmark's optimum.
            let sp = shortest_path(&world, g.start, g.goal, ShortestPathOptions::default())
                .expect("valid query")
                .unwrap_or_else(|| panic!("{} seed {seed}: goal unreachable", family.name()));
            let straight = (g.goal - g.start).norm();
            assert!(sp.length >= straight - 1e-9);
            match family {
                // Obstacles stand between start and goal: the straight line is blocked.
                Family::Slalom | Family::BugTrap | Family::NarrowPassage => {
                    assert!(
                        !world.is_segment_valid(&g.start, &g.goal),
                        "{} seed {seed}",
                        family.name()
                    );
                }
                Family::Clutter | Family::OpenField => {}
            }
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_problem_and_seeds_differ() {
    for family in Family::ALL {
        assert_eq!(gen(family, 5), gen(family, 5), "{}", family.name());
        assert_ne!(
            gen(family, 5).start,
            gen(family, 6).start,
            "{}",
            family.name()
        );
    }
}

#[test]
fn a_slalom_path_weaves_through_every_gap() {
    // With 4 walls the shortest path crosses the world from left to right and must go round
    // every wall's free end: at least start→gap→…→goal, longer than the straight line by a lot.
    for seed in 0..8 {
        let g = gen(Family::Slalom, seed);
        assert_eq!(g.obstacles.len(), 4);
        let world = g.world().expect("world");
        let sp = shortest_path(&world, g.start, g.goal, ShortestPathOptions::default())
            .expect("query")
            .expect("reachable");
        assert!(
            sp.length > 1.3 * (g.goal - g.start).norm(),
            "seed {seed}: {}",
            sp.length
        );
    }
}

#[test]
fn a_clutter_has_sixty_mixed_obstacles_of_every_kind() {
    for seed in 0..4 {
        let g = gen(Family::Clutter, seed);
        assert!(g.obstacles.len() >= 60);
        for kind in ["circle", "rect", "rotated_rect", "polygon"] {
            let n = g.obstacles.iter().filter(|o| o.kind() == kind).count();
            assert!(n >= 15, "seed {seed}: {n} {kind}s");
        }
    }
}

#[test]
fn a_bug_trap_has_its_mouth_away_from_the_goal() {
    // From the start, the straight line to the goal ends against the trap's back wall, which
    // is the first obstacle.
    for seed in 0..8 {
        let g = gen(Family::BugTrap, seed);
        let world = g.world().expect("world");
        assert_eq!(
            world.first_obstacle_hit(&g.start, &g.goal),
            Some(0),
            "seed {seed}"
        );
    }
}

#[test]
fn parameters_are_applied_and_bad_ones_are_clear_errors() {
    let walls = [("walls".to_string(), OptionValue::Number(7.0))];
    assert_eq!(
        generate(Family::Slalom, 0, &walls)
            .expect("7 walls")
            .obstacles
            .len(),
        7
    );
    let passages = [("passages".to_string(), OptionValue::Number(3.0))];
    let g = generate(Family::NarrowPassage, 0, &passages).expect("3 passages");
    assert_eq!(
        g.obstacles
            .iter()
            .filter(|o| matches!(o, Obstacle::Rect { .. }))
            .count(),
        4
    );

    let cases: [(Family, &str, OptionValue, &str); 5] = [
        (Family::Clutter, "count", OptionValue::Number(1e9), "≤ 400"),
        (
            Family::Clutter,
            "count",
            OptionValue::Number(2.5),
            "an integer",
        ),
        (Family::Slalom, "gap", OptionValue::Number(-1.0), "≥ 1"),
        (
            Family::Slalom,
            "wals",
            OptionValue::Number(3.0),
            "walls, gap, thickness",
        ),
        (
            Family::BugTrap,
            "mouth",
            OptionValue::Number(40.0),
            "below the trap's width",
        ),
    ];
    for (family, key, value, allowed) in cases {
        let err = generate(family, 0, &[(key.to_string(), value.clone())]).expect_err("must fail");
        let msg = err.to_string();
        assert!(matches!(err, Error::InvalidParameter { .. }), "{msg}");
        assert!(
            msg.contains(key) && msg.contains(allowed),
            "{key} = {value}: {msg}"
        );
    }
    let err = Family::from_name("maze").expect_err("unknown family");
    assert!(
        err.to_string()
            .contains("slalom, bug_trap, narrow_passage, clutter, open_field"),
        "{err}"
    );
}

#[test]
fn the_scenario_text_holds_every_obstacle_and_the_problem() {
    let g = gen(Family::Clutter, 2);
    let text = g.to_toml();
    assert_eq!(text.matches("[[obstacles]]").count(), g.obstacles.len());
    assert!(text.contains(&format!("start = [{:?}, {:?}]", g.start.x, g.start.y)));
    assert!(text.contains("name = \"clutter_s2\""));
}
