//! Narrow passages: a wall of thickness `thickness` across the whole height, pierced by
//! `passages` corridors of width `gap`, one at a random height in each of `passages` equal
//! bands; start left of the wall, goal right of it.

use super::shapes::uniform;
use super::{FamilyParams, Layout, ParamSpec, WORLD_SIZE};
use crate::error::Result;
use crate::geometry::Obstacle;
use crate::math::Point2;
use rand_chacha::ChaCha8Rng;

pub(crate) const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        key: "gap",
        default: 1.5,
        min: 0.2,
        max: 10.0,
        count: false,
        doc: "corridor width (m)",
    },
    ParamSpec {
        key: "thickness",
        default: 10.0,
        min: 1.0,
        max: 30.0,
        count: false,
        doc: "wall thickness = corridor length (m)",
    },
    ParamSpec {
        key: "passages",
        default: 1.0,
        min: 1.0,
        max: 5.0,
        count: true,
        doc: "number of corridors",
    },
];

pub(crate) fn generate(p: &FamilyParams, rng: &mut ChaCha8Rng) -> Result<Layout> {
    let (gap, t, n) = (p.get("gap"), p.get("thickness"), p.count("passages"));
    let x = WORLD_SIZE / 2.0 + uniform(rng, -5.0, 5.0);
    let (x0, x1) = (x - t / 2.0, x + t / 2.0);
    // Corridor centres: one per band, at least a gap (and 2 m) from the band's ends, so
    // corridors never merge and none opens onto an edge.
    let band = WORLD_SIZE / n as f64;
    let margin = gap.max(2.0);
    let mut obstacles = Vec::with_capacity(n + 1);
    let mut below = 0.0;
    for i in 0..n {
        let lo = band * i as f64 + margin;
        let c = uniform(rng, lo, band * (i as f64 + 1.0) - margin);
        obstacles.push(Obstacle::Rect {
            min: Point2::new(x0, below),
            max: Point2::new(x1, c - gap / 2.0),
        });
        below = c + gap / 2.0;
    }
    obstacles.push(Obstacle::Rect {
        min: Point2::new(x0, below),
        max: Point2::new(x1, WORLD_SIZE),
    });
    // x0 ≥ 50 − 5 − 15 = 30 m and x1 ≤ 70 m, so both sides have 28 m of room.
    let start = Point2::new(
        uniform(rng, 2.0, x0 - 2.0),
        uniform(rng, 2.0, WORLD_SIZE - 2.0),
    );
    let goal = Point2::new(
        uniform(rng, x1 + 2.0, WORLD_SIZE - 2.0),
        uniform(rng, 2.0, WORLD_SIZE - 2.0),
    );
    Ok(Layout {
        obstacles,
        start,
        goal,
    })
}
