//! Random shapes and points for the world generators.

use crate::geometry::Obstacle;
use crate::math::{Point2, Real, Vector2};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

/// A uniform number in `[lo, hi)` (`lo` when the range is empty).
pub(crate) fn uniform(rng: &mut ChaCha8Rng, lo: Real, hi: Real) -> Real {
    if hi > lo {
        rng.random_range(lo..hi)
    } else {
        lo
    }
}

/// The rectangle `[u0, u1] × [v0, v1]` of a frame turned by `angle` (rad) about `origin`, as an
/// obstacle in the world frame.
pub(crate) fn local_rect(
    origin: Point2,
    angle: Real,
    u: (Real, Real),
    v: (Real, Real),
) -> Obstacle {
    let c = Vector2::new((u.0 + u.1) / 2.0, (v.0 + v.1) / 2.0);
    Obstacle::RotatedRect {
        center: origin + rotate(c, angle),
        half_extents: Vector2::new((u.1 - u.0) / 2.0, (v.1 - v.0) / 2.0),
        angle,
    }
}

/// `v` turned by `angle` (rad, counter-clockwise).
pub(crate) fn rotate(v: Vector2, angle: Real) -> Vector2 {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// One obstacle of kind `kind` (0 circle, 1 rect, 2 rotated rect, 3 polygon) centred at
/// `center`, about `size` (m) across at most, and the radius (m) of a disc about `center` that
/// contains it.
pub(crate) fn mixed_obstacle(
    rng: &mut ChaCha8Rng,
    kind: usize,
    center: Point2,
    size: Real,
) -> (Obstacle, Real) {
    let half = size / 2.0;
    match kind % 4 {
        0 => (
            Obstacle::Circle {
                center,
                radius: half,
            },
            half,
        ),
        1 => {
            let (hx, hy) = (half * uniform(rng, 0.4, 1.0), half * uniform(rng, 0.4, 1.0));
            let o = Obstacle::Rect {
                min: center - Vector2::new(hx, hy),
                max: center + Vector2::new(hx, hy),
            };
            (o, hx.hypot(hy))
        }
        2 => {
            let (hx, hy) = (half, half * uniform(rng, 0.15, 0.6));
            let o = Obstacle::RotatedRect {
                center,
                half_extents: Vector2::new(hx, hy),
                angle: uniform(rng, 0.0, TAU),
            };
            (o, hx.hypot(hy))
        }
        _ => {
            // Vertices on an ellipse are strictly convex; angles jittered around an even spread
            // (at most ±30 % of the spacing, so no gap reaches π and no two vertices meet).
            let n = rng.random_range(3..=7usize);
            let (a, b) = (half, half * uniform(rng, 0.5, 1.0));
            let turn = uniform(rng, 0.0, TAU);
            let spacing = TAU / n as Real;
            let vertices = (0..n)
                .map(|j| {
                    let t = j as Real * spacing + spacing * uniform(rng, -0.3, 0.3);
                    center + rotate(Vector2::new(a * t.cos(), b * t.sin()), turn)
                })
                .collect();
            (Obstacle::Polygon { vertices }, half)
        }
    }
}
