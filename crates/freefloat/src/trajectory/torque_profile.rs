//! The joint torques as executed and as written (docs/capture-outputs.md): between rows `2k` and
//! `2k + 2` of the output the torque is the quadratic through rows `2k`, `2k + 1`, `2k + 2`, and
//! the rows are placed ([`knot_sample_times`]) so that every pair spans a stretch where the
//! planned torque is smooth. The simulation integrates this profile (open loop), so anyone
//! replaying `trajectory.csv` with an accurate integrator of the same profile gets the same
//! motion; a pair's quadratic misses the smooth planned torque by O(Δ³) with alternating sign,
//! which leaves almost no net impulse (a linear interpolation's O(Δ²) bias, and any
//! interpolation across a kink of τ(t), integrate open loop into a drift).

use crate::math::Real;

/// Sample times over `[0, duration]` with every time of `knots` (in `(0, duration)`, any order)
/// a row that starts a pair: each segment between consecutive knots gets the fewest even number
/// (≥ 2) of uniform intervals of at most `dt`. The knots are where the torque is not smooth (the
/// joint spline's third derivative jumps where the end effector passes a waypoint; a trapezoidal
/// law's acceleration jumps), so each quadratic piece of the profile spans a smooth stretch.
/// Knots closer than 1e-9 of the duration to another knot or an end are merged into it.
pub fn knot_sample_times(knots: &[Real], duration: Real, dt: Real) -> Vec<Real> {
    if duration <= 0.0 {
        return vec![0.0];
    }
    let eps = 1e-9 * duration;
    let mut k: Vec<Real> = knots
        .iter()
        .copied()
        .filter(|&x| x > eps && x < duration - eps)
        .collect();
    k.sort_by(Real::total_cmp);
    k.dedup_by(|b, a| *b - *a <= eps);
    let mut bounds = vec![0.0];
    bounds.extend(k);
    bounds.push(duration);
    let mut out = vec![0.0];
    for w in bounds.windows(2) {
        let (a, b) = (w[0], w[1]);
        let mut m = (((b - a) / dt) - 1e-9).ceil().max(1.0) as usize;
        m += m % 2;
        for i in 1..=m {
            out.push(if i == m {
                b
            } else {
                a + (b - a) * i as Real / m as Real
            });
        }
    }
    out
}

/// The torque profile of rows `tau` (rows of `n`) at increasing times `t` (as
/// [`knot_sample_times`] places them).
pub struct TorqueProfile<'a> {
    t: &'a [Real],
    tau: &'a [Real],
    n: usize,
}

impl<'a> TorqueProfile<'a> {
    /// The profile of `t.len()` rows of `n` torques (`tau.len() == t.len() * n`).
    pub fn new(t: &'a [Real], tau: &'a [Real], n: usize) -> Self {
        debug_assert_eq!(tau.len(), t.len() * n);
        TorqueProfile { t, tau, n }
    }

    /// The pair of row intervals containing time `t` (its first row), clamped to the rows.
    pub fn pair(&self, t: Real) -> usize {
        let rows = self.t.len();
        if rows < 3 {
            return 0;
        }
        let i = self.t.partition_point(|&x| x <= t).clamp(1, rows - 1) - 1;
        (i - i % 2).min(rows - 3)
    }

    /// The torques at time `t` (clamped to the rows' span) into `out`.
    pub fn eval(&self, t: Real, out: &mut [Real]) {
        let (rows, n) = (self.t.len(), self.n);
        if rows == 1 {
            out.copy_from_slice(&self.tau[..n]);
            return;
        }
        let t = t.clamp(self.t[0], self.t[rows - 1]);
        if rows == 2 {
            let u = (t - self.t[0]) / (self.t[1] - self.t[0]);
            for k in 0..n {
                out[k] = self.tau[k] + u * (self.tau[n + k] - self.tau[k]);
            }
            return;
        }
        let j = self.pair(t);
        let (t0, t1, t2) = (self.t[j], self.t[j + 1], self.t[j + 2]);
        // Lagrange weights of the three rows.
        let w0 = (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2));
        let w1 = (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2));
        let w2 = (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1));
        for k in 0..n {
            out[k] = w0 * self.tau[j * n + k] + w1 * self.tau[(j + 1) * n + k] + w2 * self.tau[(j + 2) * n + k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knots_start_pairs() {
        let t = knot_sample_times(&[0.35, 0.1, 0.35 + 1e-12], 1.0, 0.1);
        // Segments [0, 0.1], [0.1, 0.35], [0.35, 1]: 2, 4 and 8 intervals.
        assert_eq!(t.len(), 1 + 2 + 4 + 8);
        assert_eq!(t[2], 0.1);
        assert_eq!(t[6], 0.35);
        assert_eq!(*t.last().unwrap(), 1.0);
        assert!(t.windows(2).all(|w| w[1] > w[0] && w[1] - w[0] <= 0.1 + 1e-12));
    }

    #[test]
    fn the_profile_passes_through_the_rows_and_is_exact_for_quadratics() {
        let t = knot_sample_times(&[0.3], 2.0, 0.25);
        let f = |x: Real| 3.0 - 2.0 * x + 0.7 * x * x;
        let tau: Vec<Real> = t.iter().map(|&x| f(x)).collect();
        let p = TorqueProfile::new(&t, &tau, 1);
        let mut out = [0.0];
        for &x in &t {
            p.eval(x, &mut out);
            assert!((out[0] - f(x)).abs() < 1e-12);
        }
        for i in 0..=200 {
            let x = 2.0 * i as Real / 200.0;
            p.eval(x, &mut out);
            assert!((out[0] - f(x)).abs() < 1e-12, "at {x}");
        }
    }
}
