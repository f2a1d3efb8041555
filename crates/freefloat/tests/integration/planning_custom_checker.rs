//! The planners only see the `StateValidityChecker` trait: a different checker (here a disc
//! robot of radius 1.5 m, which needs that much clearance everywhere along its motion) plugs in
//! unchanged, as the whole-arm checker of a later issue will.

use freefloat::geometry::{Bounds, Obstacle, World};
use freefloat::math::{Point2, Real};
use freefloat::planning::{
    PlannerConfig, Problem, StateValidityChecker, Status, Termination, PLANNER_NAMES,
};

struct DiscRobot {
    world: World,
    radius: Real,
}

impl StateValidityChecker for DiscRobot {
    fn bounds(&self) -> Bounds {
        *self.world.bounds()
    }
    fn is_valid(&self, p: &Point2) -> bool {
        self.world.bounds().contains(p) && self.world.clearance(p) > self.radius
    }
    fn is_motion_valid(&self, a: &Point2, b: &Point2) -> bool {
        // Exact: the swept disc is free iff the segment stays farther than r from obstacles.
        self.is_valid(a) && self.is_valid(b) && self.world.segment_clearance(a, b) > self.radius
    }
    fn clearance(&self, p: &Point2) -> Real {
        self.world.clearance(p) - self.radius
    }
    fn motion_clearance(&self, a: &Point2, b: &Point2) -> Real {
        self.world.segment_clearance(a, b) - self.radius
    }
    fn invalid_reason(&self, p: &Point2) -> Option<String> {
        (!self.is_valid(p)).then(|| {
            format!(
                "({}, {}) is closer than {} m to an obstacle or outside",
                p.x, p.y, self.radius
            )
        })
    }
    fn free_area(&self) -> Real {
        self.world.free_area_estimate()
    }
}

#[test]
fn planners_run_on_a_different_checker() {
    let p = Point2::new;
    // Two walls leave a 4 m gap at y ∈ (48, 52): passable for a disc of radius 1.5 (needs 3 m)
    // but with only 0.5 m to spare on each side.
    let world = World::new(
        Bounds::new(p(0.0, 0.0), p(100.0, 100.0)).expect("bounds"),
        vec![
            Obstacle::Rect {
                min: p(48.0, 0.0),
                max: p(52.0, 48.0),
            },
            Obstacle::Rect {
                min: p(48.0, 52.0),
                max: p(52.0, 100.0),
            },
        ],
    )
    .expect("world");
    let robot = DiscRobot { world, radius: 1.5 };
    let problem = Problem::new(p(10.0, 50.0), p(90.0, 50.0), 0.5).expect("problem");
    for name in PLANNER_NAMES {
        let planner = PlannerConfig::from_name(name).expect("known");
        let s = planner
            .solve(
                &problem,
                &robot,
                &Termination::iterations(500_000).until_first_solution(),
                2,
            )
            .expect("ok");
        assert_eq!(s.status, Status::Exact, "{name}");
        for w in s.path.windows(2) {
            assert!(
                robot.world.segment_clearance(&w[0], &w[1]) > 1.5,
                "{name}: segment {w:?} too close"
            );
        }
        assert!(
            s.stats.solution_clearance.expect("clearance") > 0.0,
            "{name}"
        );
    }
    // The start is valid for a point but not for the disc: a status naming the point.
    let near_wall = Problem::new(p(47.0, 20.0), p(90.0, 50.0), 0.5).expect("problem");
    let s = PlannerConfig::from_name("rrt")
        .expect("known")
        .solve(&near_wall, &robot, &Termination::iterations(10), 0)
        .expect("ok");
    assert_eq!(s.status, Status::InvalidStart);
    assert!(s.message.expect("message").contains("(47, 20)"));
}
