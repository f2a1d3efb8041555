//! Slaloms: `walls` walls across the world, attached alternately to the bottom and the top edge,
//! each leaving a gap of about `gap` at the other edge; start left of the first wall, goal right
//! of the last, so every path weaves through every gap.

use super::shapes::uniform;
use super::{FamilyParams, Layout, ParamSpec, WORLD_SIZE};
use crate::error::Result;
use crate::geometry::Obstacle;
use crate::math::Point2;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

pub(crate) const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        key: "walls",
        default: 4.0,
        min: 1.0,
        max: 12.0,
        count: true,
        doc: "number of walls",
    },
    ParamSpec {
        key: "gap",
        default: 12.0,
        min: 1.0,
        max: 50.0,
        count: false,
        doc: "mean gap at the open end of each wall (m)",
    },
    ParamSpec {
        key: "thickness",
        default: 3.0,
        min: 0.5,
        max: 4.0,
        count: false,
        doc: "wall thickness (m)",
    },
];

pub(crate) fn generate(p: &FamilyParams, rng: &mut ChaCha8Rng) -> Result<Layout> {
    let n = p.count("walls");
    let gap = p.get("gap");
    let t = p.get("thickness");
    let spacing = WORLD_SIZE / (n as f64 + 1.0);
    let mut bottom = rng.random::<bool>();
    let mut obstacles = Vec::with_capacity(n);
    let mut xs = Vec::with_capacity(n);
    for i in 0..n {
        // Jitter of ±15 % of the spacing keeps neighbouring walls more than half a spacing apart.
        let x = spacing * (i as f64 + 1.0) + spacing * uniform(rng, -0.15, 0.15);
        let g = gap * uniform(rng, 0.8, 1.2);
        let (y0, y1) = if bottom {
            (0.0, WORLD_SIZE - g)
        } else {
            (g, WORLD_SIZE)
        };
        obstacles.push(Obstacle::Rect {
            min: Point2::new(x - t / 2.0, y0),
            max: Point2::new(x + t / 2.0, y1),
        });
        xs.push(x);
        bottom = !bottom;
    }
    // Start and goal halfway between the outer walls and the edges (the spacing is at least
    // 100/13 m and the walls at most 4 m thick, so there is room), at a random height.
    let start = Point2::new(
        (xs[0] - t / 2.0) * uniform(rng, 0.3, 0.7),
        uniform(rng, 5.0, WORLD_SIZE - 5.0),
    );
    let right = xs[n - 1] + t / 2.0;
    let goal = Point2::new(
        right + (WORLD_SIZE - right) * uniform(rng, 0.3, 0.7),
        uniform(rng, 5.0, WORLD_SIZE - 5.0),
    );
    Ok(Layout {
        obstacles,
        start,
        goal,
    })
}
