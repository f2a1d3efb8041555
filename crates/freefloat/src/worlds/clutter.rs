//! Clutters and open fields: `count` obstacles of the four kinds in turn (circles, rectangles,
//! rotated rectangles, convex polygons), of random sizes up to `max_size`, at uniform random
//! places (overlaps allowed), none within `clearance` of the start or the goal. In a clutter
//! start and goal sit near the left and right edges, so paths cross the whole field; in an open
//! field they are anywhere at least 60 m apart. Layouts whose goal cannot be reached are drawn
//! again (the next draws of the same generator, so still a function of the seed).

use super::shapes::{mixed_obstacle, uniform};
use super::{FamilyParams, Layout, ParamSpec, WORLD_SIZE};
use crate::error::{Error, Result};
use crate::geometry::{Bounds, Obstacle, World};
use crate::math::Point2;
use crate::planning::{shortest_path, ShortestPathOptions};
use rand_chacha::ChaCha8Rng;

pub(crate) const CLUTTER_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        key: "count",
        default: 64.0,
        min: 1.0,
        max: 400.0,
        count: true,
        doc: "number of obstacles",
    },
    ParamSpec {
        key: "max_size",
        default: 9.0,
        min: 1.0,
        max: 20.0,
        count: false,
        doc: "largest obstacle diameter (m)",
    },
    ParamSpec {
        key: "clearance",
        default: 1.0,
        min: 0.0,
        max: 10.0,
        count: false,
        doc: "free distance around start and goal (m)",
    },
];

pub(crate) const OPEN_FIELD_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        key: "count",
        default: 6.0,
        min: 0.0,
        max: 40.0,
        count: true,
        doc: "number of obstacles",
    },
    ParamSpec {
        key: "max_size",
        default: 12.0,
        min: 1.0,
        max: 20.0,
        count: false,
        doc: "largest obstacle diameter (m)",
    },
    ParamSpec {
        key: "clearance",
        default: 2.0,
        min: 0.0,
        max: 10.0,
        count: false,
        doc: "free distance around start and goal (m)",
    },
];

/// Layouts drawn at most before giving up (a blocked goal is rare at the default densities).
const MAX_ATTEMPTS: usize = 50;

/// Sides of the polygons circumscribing circles in the reachability test: the polygons
/// contain the discs, so a goal reachable around them is reachable around the discs.
const REACH_SEGMENTS: usize = 16;

pub(crate) fn generate_clutter(p: &FamilyParams, rng: &mut ChaCha8Rng) -> Result<Layout> {
    generate_scattered("clutter", p, rng, |rng| {
        let start = Point2::new(uniform(rng, 2.0, 8.0), uniform(rng, 5.0, WORLD_SIZE - 5.0));
        let goal = Point2::new(
            uniform(rng, WORLD_SIZE - 8.0, WORLD_SIZE - 2.0),
            uniform(rng, 5.0, WORLD_SIZE - 5.0),
        );
        (start, goal)
    })
}

pub(crate) fn generate_open_field(p: &FamilyParams, rng: &mut ChaCha8Rng) -> Result<Layout> {
    generate_scattered("open_field", p, rng, |rng| loop {
        let mut point = || {
            Point2::new(
                uniform(rng, 2.0, WORLD_SIZE - 2.0),
                uniform(rng, 2.0, WORLD_SIZE - 2.0),
            )
        };
        let (start, goal) = (point(), point());
        if (goal - start).norm() >= 60.0 {
            return (start, goal);
        }
    })
}

fn generate_scattered(
    family: &str,
    p: &FamilyParams,
    rng: &mut ChaCha8Rng,
    mut ends: impl FnMut(&mut ChaCha8Rng) -> (Point2, Point2),
) -> Result<Layout> {
    let (count, max_size, clear) = (p.count("count"), p.get("max_size"), p.get("clearance"));
    let bounds = Bounds::new(Point2::origin(), Point2::new(WORLD_SIZE, WORLD_SIZE))?;
    for _ in 0..MAX_ATTEMPTS {
        let (start, goal) = ends(rng);
        let mut obstacles: Vec<Obstacle> = Vec::with_capacity(count);
        // Rejection of obstacles too close to start or goal; bounded so that a huge clearance
        // cannot loop for ever (the layout then has fewer obstacles and is drawn again).
        let mut tries = 0;
        while obstacles.len() < count && tries < 100 * count {
            tries += 1;
            let center = Point2::new(uniform(rng, 0.0, WORLD_SIZE), uniform(rng, 0.0, WORLD_SIZE));
            let size = uniform(rng, 0.3 * max_size, max_size);
            let (o, reach) = mixed_obstacle(rng, obstacles.len(), center, size);
            if (center - start).norm() > reach + clear && (center - goal).norm() > reach + clear {
                obstacles.push(o);
            }
        }
        if obstacles.len() < count {
            continue;
        }
        let world = World::new(bounds, obstacles)?;
        let options = ShortestPathOptions {
            circle_segments: REACH_SEGMENTS,
        };
        if shortest_path(&world, start, goal, options)?.is_some() {
            return Ok(Layout {
                obstacles: world.obstacles().to_vec(),
                start,
                goal,
            });
        }
    }
    Err(Error::invalid(
        format!("{family}.count"),
        count,
        format!("a density at which a reachable layout exists (none in {MAX_ATTEMPTS} draws with max_size {max_size} m)"),
    ))
}
