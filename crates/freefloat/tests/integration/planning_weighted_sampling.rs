//! Weighted sampling (`StateValidityChecker::sample_weight`): the planners' sampler keeps a
//! uniform candidate with the checker's weight, at most 16 candidates per sample.
#![allow(clippy::unwrap_used)]

use freefloat::geometry::{Bounds, World};
use freefloat::math::{Point2, Real};
use freefloat::planning::{Problem, RunContext, StateValidityChecker, Termination};

/// An empty unit square whose left half has sampling weight `left` (the right half 1).
struct HalfWeighted {
    world: World,
    left: Real,
}

impl StateValidityChecker for HalfWeighted {
    fn bounds(&self) -> Bounds {
        *self.world.bounds()
    }
    fn is_valid(&self, p: &Point2) -> bool {
        self.world.is_point_valid(p)
    }
    fn is_motion_valid(&self, a: &Point2, b: &Point2) -> bool {
        self.world.is_segment_valid(a, b)
    }
    fn clearance(&self, p: &Point2) -> Real {
        self.world.clearance(p)
    }
    fn motion_clearance(&self, a: &Point2, b: &Point2) -> Real {
        self.world.segment_clearance(a, b)
    }
    fn invalid_reason(&self, _p: &Point2) -> Option<String> {
        None
    }
    fn free_area(&self) -> Real {
        1.0
    }
    fn sample_weight(&self, p: &Point2) -> Real {
        if p.x < 0.5 {
            self.left
        } else {
            1.0
        }
    }
}

fn left_fraction(left: Real, n: usize, seed: u64) -> Real {
    let world = World::new(
        Bounds::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)).unwrap(),
        vec![],
    )
    .unwrap();
    let checker = HalfWeighted { world, left };
    let problem = Problem::new(Point2::new(0.1, 0.1), Point2::new(0.9, 0.9), 0.01).unwrap();
    let mut ctx = RunContext::new(problem, &checker, Termination::default(), seed);
    (0..n).filter(|_| ctx.sample_uniform().x < 0.5).count() as Real / n as Real
}

#[test]
fn samples_follow_the_weights() {
    // Each candidate lands left with probability 1/2 and is then kept with probability w, so a
    // sample is left with probability Σ_k (1/2 w)((1 − w)/2)^k = w / (1 + w) (plus the fallback
    // after 16 rejections, ((1 − w)/2)^16, negligible here). w = 1/2: 1/3; w = 1: 1/2.
    let n = 40_000;
    // Binomial standard deviation at n = 40 000 is below 0.0025; allow 4 of them.
    for (w, expected) in [(0.5, 1.0 / 3.0), (0.2, 0.2 / 1.2), (1.0, 0.5)] {
        let f = left_fraction(w, n, 11);
        assert!(
            (f - expected).abs() < 0.01,
            "weight {w}: left fraction {f}, expected {expected}"
        );
    }
    // Weight 0: a left sample only when all 16 candidates fell left (2^-16).
    assert!(left_fraction(0.0, n, 12) < 0.001);
}

#[test]
fn weighted_sampling_is_deterministic_per_seed() {
    assert_eq!(left_fraction(0.3, 1000, 5), left_fraction(0.3, 1000, 5));
}
