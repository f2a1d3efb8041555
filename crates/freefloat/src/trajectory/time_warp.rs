//! A time warp of a time law: the same path and the same duration, the speed redistributed
//! along it (the greedy timing of the paper's eqs. 15–16, [`crate::layers::greedy_timing`]).
//!
//! The law's own time `u ∈ [0, T]` runs at a rate set by the dilation `r(u) > 0`: execution time
//! `t(u) = T R(u) / R(T)`, `R(u) = ∫₀ᵘ r`, so `t(0) = 0` and `t(T) = T` whatever `r` is (the
//! duration is kept). `r` is the cubic Hermite interpolant of its values `r_j` at knots `u_j`
//! with centred-difference slopes (C¹, so the path acceleration, and the torque, stay
//! continuous). With `c = T / R(T)`: `du/dt = 1 / (c r)` and `d²u/dt² = −r' / (c² r³)`; the
//! path speed is the law's times `du/dt`. `r ≡ 1` is the law itself.

use crate::error::{Error, Result};
use crate::math::Real;

/// The warp (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct TimeWarp {
    /// Knots in law time (s), increasing, from 0 to the duration.
    u: Vec<Real>,
    /// Dilation at the knots (> 0).
    r: Vec<Real>,
    /// Slopes dr/du at the knots.
    dr: Vec<Real>,
    /// R at the knots.
    cum: Vec<Real>,
    /// c = T / R(T).
    c: Real,
}

impl TimeWarp {
    /// The warp with dilations `r` at knots `u` (`u[0] = 0`, increasing; every `r` finite and
    /// > 0, and the interpolant > 0 between the knots).
    pub fn new(u: &[Real], r: &[Real]) -> Result<TimeWarp> {
        let k = u.len();
        let bad = k < 2
            || r.len() != k
            || u[0] != 0.0
            || u.windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            || r.iter().any(|x| !(x.is_finite() && *x > 0.0));
        if bad {
            return Err(Error::invalid(
                "time warp",
                format!("{k} knots"),
                "at least 2 increasing knots from 0, each with a finite dilation > 0",
            ));
        }
        let dr = slopes(u, r);
        let mut cum = vec![0.0; k];
        for j in 1..k {
            cum[j] = cum[j - 1] + segment_integral(u, r, &dr, j - 1, 1.0);
        }
        let w = TimeWarp {
            c: u[k - 1] / cum[k - 1],
            u: u.to_vec(),
            r: r.to_vec(),
            dr,
            cum,
        };
        if w.min_dilation() <= 0.0 {
            return Err(Error::invalid(
                "time warp",
                "a dilation that reaches 0 between knots",
                "dilations whose interpolant stays > 0",
            ));
        }
        Ok(w)
    }

    /// The duration (s).
    pub fn duration(&self) -> Real {
        self.u[self.u.len() - 1]
    }

    /// Smallest dilation over the knots and 8 points inside each segment.
    pub fn min_dilation(&self) -> Real {
        let mut m = Real::INFINITY;
        for j in 0..self.u.len() - 1 {
            for i in 0..=8 {
                m = m.min(self.rate(j, i as Real / 8.0).0);
            }
        }
        m
    }

    /// `(r, dr/du)` in segment j at local coordinate `x ∈ [0, 1]`.
    fn rate(&self, j: usize, x: Real) -> (Real, Real) {
        let h = self.u[j + 1] - self.u[j];
        let (p0, p1, m0, m1) = (self.r[j], self.r[j + 1], self.dr[j] * h, self.dr[j + 1] * h);
        let (x2, x3) = (x * x, x * x * x);
        let v = (2.0 * x3 - 3.0 * x2 + 1.0) * p0
            + (x3 - 2.0 * x2 + x) * m0
            + (-2.0 * x3 + 3.0 * x2) * p1
            + (x3 - x2) * m1;
        let d = (6.0 * x2 - 6.0 * x) * p0
            + (3.0 * x2 - 4.0 * x + 1.0) * m0
            + (-6.0 * x2 + 6.0 * x) * p1
            + (3.0 * x2 - 2.0 * x) * m1;
        (v, d / h)
    }

    /// Segment of law time `u` (clamped).
    fn segment(&self, u: Real) -> usize {
        let k = self.u.len();
        self.u.partition_point(|&x| x <= u).clamp(1, k - 1) - 1
    }

    /// `c = T / R(T)`: execution time runs `c r(u)` per unit of law time.
    pub fn scale(&self) -> Real {
        self.c
    }

    /// `(r, dr/du)` at law time `u` (clamped).
    pub fn dilation(&self, u: Real) -> (Real, Real) {
        let u = u.clamp(0.0, self.duration());
        let j = self.segment(u);
        self.rate(j, (u - self.u[j]) / (self.u[j + 1] - self.u[j]))
    }

    /// Execution time of law time `u` (s).
    pub fn time_of(&self, u: Real) -> Real {
        let u = u.clamp(0.0, self.duration());
        let j = self.segment(u);
        let x = (u - self.u[j]) / (self.u[j + 1] - self.u[j]);
        self.c * (self.cum[j] + segment_integral(&self.u, &self.r, &self.dr, j, x))
    }

    /// `(u, du/dt, d²u/dt²)` at execution time `t` (s), clamped to `[0, T]`: bisection on the
    /// increasing `t(u)` to 1e-13 of the duration.
    pub fn eval(&self, t: Real) -> (Real, Real, Real) {
        let tt = self.duration();
        let t = t.clamp(0.0, tt);
        let target = t / self.c;
        let j = self
            .cum
            .partition_point(|&x| x <= target)
            .clamp(1, self.u.len() - 1)
            - 1;
        let (mut lo, mut hi) = (0.0, 1.0);
        while hi - lo > 1e-13 {
            let mid = 0.5 * (lo + hi);
            if self.cum[j] + segment_integral(&self.u, &self.r, &self.dr, j, mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let x = 0.5 * (lo + hi);
        let u = self.u[j] + x * (self.u[j + 1] - self.u[j]);
        let (r, dr) = self.rate(j, x);
        (u, 1.0 / (self.c * r), -dr / (self.c * self.c * r * r * r))
    }
}

/// Centred-difference slopes of `r` over `u` (one-sided at the ends).
fn slopes(u: &[Real], r: &[Real]) -> Vec<Real> {
    let k = u.len();
    (0..k)
        .map(|j| {
            let (a, b) = (j.saturating_sub(1), (j + 1).min(k - 1));
            (r[b] - r[a]) / (u[b] - u[a])
        })
        .collect()
}

/// `∫` of the Hermite interpolant over segment j from its start to local coordinate `x`.
fn segment_integral(u: &[Real], r: &[Real], dr: &[Real], j: usize, x: Real) -> Real {
    let h = u[j + 1] - u[j];
    let (p0, p1, m0, m1) = (r[j], r[j + 1], dr[j] * h, dr[j + 1] * h);
    let (x2, x3, x4) = (x * x, x * x * x, x * x * x * x);
    // Antiderivatives of the Hermite basis functions.
    let h00 = 0.5 * x4 - x3 + x;
    let h10 = 0.25 * x4 - 2.0 / 3.0 * x3 + 0.5 * x2;
    let h01 = -0.5 * x4 + x3;
    let h11 = 0.25 * x4 - x3 / 3.0;
    h * (h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn unit_dilation_is_the_identity() {
        let w = TimeWarp::new(&[0.0, 1.0, 2.5, 4.0], &[1.0; 4]).unwrap();
        for t in [0.0, 0.3, 1.7, 3.99, 4.0] {
            let (u, du, ddu) = w.eval(t);
            assert!((u - t).abs() < 1e-11 && (du - 1.0).abs() < 1e-12 && ddu.abs() < 1e-12);
        }
    }

    #[test]
    fn the_warp_keeps_the_duration_and_its_derivatives_match_differences() {
        let u = [0.0, 0.7, 1.5, 2.2, 3.0];
        let w = TimeWarp::new(&u, &[0.6, 1.3, 0.9, 1.6, 0.8]).unwrap();
        assert!((w.time_of(3.0) - 3.0).abs() < 1e-12, "t(T) = T");
        assert!(w.eval(0.0).0.abs() < 1e-12);
        assert!((w.eval(3.0).0 - 3.0).abs() < 1e-11);
        // u(t(u)) = u, and du/dt, d²u/dt² against central differences of u(t).
        let h = 1e-4;
        for &t in &[0.2, 0.9, 1.6, 2.5] {
            let (uu, du, ddu) = w.eval(t);
            assert!((w.time_of(uu) - t).abs() < 1e-11);
            let (a, b) = (w.eval(t - h).0, w.eval(t + h).0);
            assert!((du - (b - a) / (2.0 * h)).abs() < 1e-6, "{du}");
            assert!((ddu - (b - 2.0 * uu + a) / (h * h)).abs() < 1e-3, "{ddu}");
        }
    }

    #[test]
    fn bad_knots_are_an_error() {
        assert!(TimeWarp::new(&[0.0], &[1.0]).is_err());
        assert!(TimeWarp::new(&[0.0, 1.0], &[1.0, 0.0]).is_err());
        assert!(TimeWarp::new(&[0.0, 1.0, 1.0], &[1.0; 3]).is_err());
        // Alternating dilations whose interpolant would dip through 0.
        assert!(TimeWarp::new(&[0.0, 1.0, 1.01, 2.0], &[0.05, 3.0, 0.05, 0.05]).is_err());
    }
}
