//! Bug traps: a U of walls around the start with inward lips that narrow its mouth to `mouth`,
//! the mouth facing away from the goal, which lies behind the trap's back wall. The greedy
//! move towards the goal ends against the back wall; every path leaves through the mouth and
//! goes round. Orientation and position are random.

use super::shapes::{local_rect, rotate, uniform};
use super::{FamilyParams, Layout, ParamSpec, WORLD_SIZE};
use crate::error::{Error, Result};
use crate::math::{Point2, Vector2};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

pub(crate) const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        key: "width",
        default: 36.0,
        min: 6.0,
        max: 50.0,
        count: false,
        doc: "inner width of the trap (m)",
    },
    ParamSpec {
        key: "depth",
        default: 30.0,
        min: 6.0,
        max: 40.0,
        count: false,
        doc: "inner depth of the trap (m)",
    },
    ParamSpec {
        key: "mouth",
        default: 8.0,
        min: 1.0,
        max: 50.0,
        count: false,
        doc: "width of the opening between the lips (m), < width",
    },
    ParamSpec {
        key: "thickness",
        default: 2.0,
        min: 0.5,
        max: 5.0,
        count: false,
        doc: "wall thickness (m)",
    },
];

pub(crate) fn generate(p: &FamilyParams, rng: &mut ChaCha8Rng) -> Result<Layout> {
    let (w, d, m, t) = (
        p.get("width"),
        p.get("depth"),
        p.get("mouth"),
        p.get("thickness"),
    );
    if m >= w {
        return Err(Error::invalid(
            "bug_trap.mouth",
            m,
            format!("a width below the trap's width ({w} m)"),
        ));
    }
    // Local frame: the trap's inside is [-d/2, d/2] × [-w/2, w/2], the mouth at +u.
    let angle = uniform(rng, 0.0, TAU);
    let origin = Point2::new(WORLD_SIZE / 2.0, WORLD_SIZE / 2.0)
        + Vector2::new(uniform(rng, -3.0, 3.0), uniform(rng, -3.0, 3.0));
    let (hd, hw) = (d / 2.0, w / 2.0);
    let obstacles = vec![
        local_rect(origin, angle, (-hd - t, -hd), (-hw - t, hw + t)), // back
        local_rect(origin, angle, (-hd - t, hd + t), (hw, hw + t)),   // sides
        local_rect(origin, angle, (-hd - t, hd + t), (-hw - t, -hw)),
        local_rect(origin, angle, (hd, hd + t), (m / 2.0, hw + t)), // lips
        local_rect(origin, angle, (hd, hd + t), (-hw - t, -m / 2.0)),
    ];
    let at = |u: f64, v: f64| origin + rotate(Vector2::new(u, v), angle);
    // The start a quarter of the depth in front of the back wall, off-centre by up to a
    // quarter of the width; the goal 5–15 m behind the back wall. The parameter ranges keep
    // both at least 2 m inside the bounds: |goal − centre| ≤ 3√2 + √(40² + 12.5²) < 47 m.
    let start = at(-hd + d * 0.25, uniform(rng, -0.25, 0.25) * w);
    let goal = at(
        -hd - t - uniform(rng, 5.0, 15.0),
        uniform(rng, -0.25, 0.25) * w,
    );
    Ok(Layout {
        obstacles,
        start,
        goal,
    })
}
