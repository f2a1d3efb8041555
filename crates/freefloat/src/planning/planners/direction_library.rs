//! The live direction library of the improved RRT*'s steer function (Liu, Guo & Gill 2025,
//! Def. 3, eqs. 9–11): `N` directions uniformly spaced in [0, 2π) (eq. 9), from which a
//! Gaussian-shaped group around each failed direction is removed (eqs. 10–11).

use crate::math::Real;
use std::f64::consts::TAU;

/// Wrapped angular distance in [0, π] (rad).
pub(crate) fn angle_between(a: Real, b: Real) -> Real {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

/// A library of directions; the buffer is reused from one steer session to the next.
pub(crate) struct DirectionLibrary {
    alive: Vec<bool>,
    remaining: usize,
}

impl DirectionLibrary {
    pub(crate) fn new(n: usize) -> Self {
        DirectionLibrary {
            alive: vec![true; n],
            remaining: n,
        }
    }

    /// Eq. 9: all `N` directions available again.
    pub(crate) fn reset(&mut self) {
        self.alive.iter_mut().for_each(|a| *a = true);
        self.remaining = self.alive.len();
    }

    /// Directions left.
    pub(crate) fn remaining(&self) -> usize {
        self.remaining
    }

    /// Angle of direction `j` (rad, counter-clockwise from +x).
    pub(crate) fn angle(&self, j: usize) -> Real {
        TAU * j as Real / self.alive.len() as Real
    }

    /// The remaining direction of rank `⌊u · remaining⌋` for `u ∈ [0, 1)`: a uniform draw.
    pub(crate) fn draw(&self, u: Real) -> Option<usize> {
        if self.remaining == 0 {
            return None;
        }
        let rank = ((u * self.remaining as Real) as usize).min(self.remaining - 1);
        self.alive
            .iter()
            .enumerate()
            .filter(|(_, a)| **a)
            .map(|(j, _)| j)
            .nth(rank)
    }

    /// Eqs. 10–11: removes each remaining direction at angular distance Δ from `failed` with
    /// probability `exp(−Δ² / 2σ²)`, drawing one `uniform()` per remaining direction;
    /// direction `drawn` (the one that just failed) always goes.
    pub(crate) fn remove_around(
        &mut self,
        failed: Real,
        sigma: Real,
        drawn: Option<usize>,
        mut uniform: impl FnMut() -> Real,
    ) {
        let two_sigma2 = 2.0 * sigma * sigma;
        for j in 0..self.alive.len() {
            if !self.alive[j] {
                continue;
            }
            let delta = angle_between(self.angle(j), failed);
            if Some(j) == drawn || uniform() < (-delta * delta / two_sigma2).exp() {
                self.alive[j] = false;
                self.remaining -= 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn angles_wrap() {
        assert!((angle_between(0.1, TAU - 0.1) - 0.2).abs() < 1e-12);
        assert!((angle_between(0.0, std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn uniform_draw_covers_the_remaining_directions() {
        let lib = DirectionLibrary::new(8);
        assert_eq!(lib.draw(0.0), Some(0));
        assert_eq!(lib.draw(0.999_999), Some(7));
        assert_eq!(lib.angle(2), TAU / 4.0);
    }

    #[test]
    fn removal_frequency_is_gaussian_in_the_angle() {
        // N = 360 (1° apart), σ = 10°. Over many sessions, the fraction of sessions in which the
        // direction at Δ is removed must be exp(−Δ²/2σ²): 1 at 0, e^{-1/2} = 0.607 at σ,
        // e^{-2} = 0.135 at 2σ, e^{-8} ≈ 3e-4 at 4σ. Tolerance: 4 binomial standard deviations.
        let sigma = 10f64.to_radians();
        let mut lib = DirectionLibrary::new(360);
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let trials = 4000;
        let mut removed = [0usize; 4];
        let probes = [0usize, 10, 20, 40]; // directions at Δ = 0, σ, 2σ, 4σ from the failure at 0
        for _ in 0..trials {
            lib.reset();
            lib.remove_around(0.0, sigma, None, || rng.random::<f64>());
            for (k, &j) in probes.iter().enumerate() {
                if !lib.alive[j] {
                    removed[k] += 1;
                }
            }
        }
        for (k, expected) in [1.0, (-0.5f64).exp(), (-2.0f64).exp(), (-8.0f64).exp()]
            .into_iter()
            .enumerate()
        {
            let freq = removed[k] as f64 / trials as f64;
            let sd = (expected * (1.0 - expected) / trials as f64).sqrt();
            assert!(
                (freq - expected).abs() <= 4.0 * sd + 1e-12,
                "Δ = {}σ: {freq} vs {expected}",
                [0, 1, 2, 4][k]
            );
        }
    }

    #[test]
    fn the_drawn_direction_always_goes_and_the_library_empties() {
        let mut lib = DirectionLibrary::new(12);
        // A uniform() of 1.0 never removes by chance, so only `drawn` goes.
        lib.remove_around(lib.angle(6), 0.1, Some(3), || 1.0);
        assert_eq!(lib.remaining(), 11);
        assert!(!lib.alive[3] && lib.alive[6]);
        let mut steps = 0;
        while let Some(j) = lib.draw(0.5) {
            lib.remove_around(lib.angle(j), 0.1, Some(j), || 1.0);
            steps += 1;
        }
        assert_eq!(steps, 11);
    }
}
