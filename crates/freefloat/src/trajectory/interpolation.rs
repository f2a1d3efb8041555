//! Smooth joint interpolation: a natural cubic spline per coordinate through knots `(x_j, y_j)`
//! (C², so joint accelerations — and the inverse-dynamics torques — are continuous), with exact
//! per-interval extremes and total variation (the derivative of a cubic is a quadratic whose roots
//! are found in closed form), used by the conservative collision check between samples.

use crate::error::{Error, Result};
use crate::math::Real;

/// A natural cubic spline of `dim` coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    x: Vec<Real>,
    /// Knot values, rows of `dim`.
    y: Vec<Real>,
    /// Second derivatives at the knots, rows of `dim`.
    m: Vec<Real>,
    dim: usize,
}

impl CubicSpline {
    /// Through knots `x` (strictly increasing, ≥ 2) and values `y` (rows of `dim`).
    pub fn new(x: &[Real], y: &[Real], dim: usize) -> Result<CubicSpline> {
        let n = x.len();
        if n < 2 || dim == 0 || y.len() != n * dim {
            return Err(Error::invalid(
                "spline knots",
                format!("{n} knots, {} values, dim {dim}", y.len()),
                "at least 2 knots and one row of values per knot",
            ));
        }
        if x.windows(2)
            .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return Err(Error::invalid(
                "spline knots",
                "not strictly increasing",
                "strictly increasing knots",
            ));
        }
        let mut m = vec![0.0; n * dim];
        if n > 2 {
            // Tridiagonal system for the interior second derivatives (Thomas algorithm).
            let k = n - 2;
            for d in 0..dim {
                let mut c_prime = vec![0.0; k];
                let mut d_prime = vec![0.0; k];
                for i in 0..k {
                    let (h0, h1) = (x[i + 1] - x[i], x[i + 2] - x[i + 1]);
                    let a = h0;
                    let b = 2.0 * (h0 + h1);
                    let c = h1;
                    let r = 6.0
                        * ((y[(i + 2) * dim + d] - y[(i + 1) * dim + d]) / h1
                            - (y[(i + 1) * dim + d] - y[i * dim + d]) / h0);
                    if i == 0 {
                        c_prime[i] = c / b;
                        d_prime[i] = r / b;
                    } else {
                        let den = b - a * c_prime[i - 1];
                        c_prime[i] = c / den;
                        d_prime[i] = (r - a * d_prime[i - 1]) / den;
                    }
                }
                for i in (0..k).rev() {
                    let next = if i + 1 < k { m[(i + 2) * dim + d] } else { 0.0 };
                    m[(i + 1) * dim + d] = d_prime[i] - c_prime[i] * next;
                }
            }
        }
        Ok(CubicSpline {
            x: x.to_vec(),
            y: y.to_vec(),
            m,
            dim,
        })
    }

    /// Domain `[x_0, x_last]`.
    pub fn domain(&self) -> (Real, Real) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// Number of coordinates.
    pub fn dim(&self) -> usize {
        self.dim
    }

    fn interval(&self, s: Real) -> usize {
        let n = self.x.len();
        match self.x.partition_point(|&v| v <= s) {
            0 => 0,
            i if i >= n => n - 2,
            i => i - 1,
        }
    }

    /// Cubic coefficients `[c0, c1, c2, c3]` of coordinate `d` on interval `i`, in `u = s − x_i`.
    fn coefficients(&self, i: usize, d: usize) -> [Real; 4] {
        let h = self.x[i + 1] - self.x[i];
        let (y0, y1) = (self.y[i * self.dim + d], self.y[(i + 1) * self.dim + d]);
        let (m0, m1) = (self.m[i * self.dim + d], self.m[(i + 1) * self.dim + d]);
        [
            y0,
            (y1 - y0) / h - h * (2.0 * m0 + m1) / 6.0,
            m0 / 2.0,
            (m1 - m0) / (6.0 * h),
        ]
    }

    /// Values, first and second derivatives at `s` (clamped to the domain).
    pub fn eval(&self, s: Real, value: &mut [Real], d1: &mut [Real], d2: &mut [Real]) {
        let (lo, hi) = self.domain();
        let s = s.clamp(lo, hi);
        let i = self.interval(s);
        let u = s - self.x[i];
        for d in 0..self.dim {
            let [c0, c1, c2, c3] = self.coefficients(i, d);
            value[d] = c0 + u * (c1 + u * (c2 + u * c3));
            d1[d] = c1 + u * (2.0 * c2 + 3.0 * u * c3);
            d2[d] = 2.0 * c2 + 6.0 * u * c3;
        }
    }

    /// Over `[a, b]` (inside the domain): per coordinate, the total variation `∫|y'|`, the
    /// minimum and the maximum, exactly (pieces split at knots and at the roots of `y'`).
    pub fn variation(&self, a: Real, b: Real) -> Vec<(Real, Real, Real)> {
        let mut out = vec![(0.0, Real::INFINITY, Real::NEG_INFINITY); self.dim];
        let (lo, hi) = self.domain();
        let (a, b) = (a.clamp(lo, hi), b.clamp(lo, hi));
        if b < a {
            return out;
        }
        let (ia, ib) = (self.interval(a), self.interval(b));
        for i in ia..=ib {
            let u0 = if i == ia { a - self.x[i] } else { 0.0 };
            let u1 = if i == ib {
                b - self.x[i]
            } else {
                self.x[i + 1] - self.x[i]
            };
            for (d, o) in out.iter_mut().enumerate() {
                let c = self.coefficients(i, d);
                let f = |u: Real| c[0] + u * (c[1] + u * (c[2] + u * c[3]));
                // Roots of y' = c1 + 2 c2 u + 3 c3 u² inside (u0, u1).
                let mut pts = vec![u0];
                let (qa, qb, qc) = (3.0 * c[3], 2.0 * c[2], c[1]);
                if qa.abs() > 1e-300 {
                    let disc = qb * qb - 4.0 * qa * qc;
                    if disc >= 0.0 {
                        let sq = disc.sqrt();
                        let mut r = [(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)];
                        r.sort_by(|x, y| x.total_cmp(y));
                        pts.extend(r.iter().filter(|&&r| r > u0 && r < u1));
                    }
                } else if qb.abs() > 1e-300 {
                    let r = -qc / qb;
                    if r > u0 && r < u1 {
                        pts.push(r);
                    }
                }
                pts.push(u1);
                for w in pts.windows(2) {
                    let (fa, fb) = (f(w[0]), f(w[1]));
                    o.0 += (fb - fa).abs();
                    o.1 = o.1.min(fa).min(fb);
                    o.2 = o.2.max(fa).max(fb);
                }
            }
        }
        out
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_with_zero_end_curvature_and_variation_is_exact() {
        // y = x on [0, 2] is reproduced exactly by the natural spline.
        let x = [0.0, 0.5, 1.0, 2.0];
        let y: Vec<Real> = x.to_vec();
        let s = CubicSpline::new(&x, &y, 1).unwrap();
        let (mut v, mut d1, mut d2) = ([0.0], [0.0], [0.0]);
        s.eval(1.5, &mut v, &mut d1, &mut d2);
        assert!((v[0] - 1.5).abs() < 1e-12 && (d1[0] - 1.0).abs() < 1e-12 && d2[0].abs() < 1e-12);
        // Knots 0, 1, 0: the natural spline peaks above 1 between the knots; total variation
        // on [0, 2] is 2 (max − 0) and the max is found exactly at the derivative root.
        let s = CubicSpline::new(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0], 1).unwrap();
        let var = s.variation(0.0, 2.0)[0];
        // By hand: M1 = 6 (−1 − 1) / (2 (1 + 1)) = −3, so on [0, 1] y = 1.5 u − 0.5 u³,
        // y' = 1.5 − 1.5 u² = 0 at u = 1: max 1 at the knot.
        assert!((var.2 - 1.0).abs() < 1e-12);
        assert!((var.0 - 2.0).abs() < 1e-12);
    }
}
