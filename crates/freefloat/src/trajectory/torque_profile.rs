//! The joint torques as executed and as written (docs/capture-outputs.md): the output rows are
//! uniformly spaced, `M` intervals with `M` even, and between rows `2k` and `2k + 2` the torque
//! is the quadratic through rows `2k`, `2k + 1`, `2k + 2`. An RK4 step of two row intervals sees
//! exactly the rows at its stages (start, midpoint twice, end), so the simulation of the profile
//! is the simulation with the inverse-dynamics torques at every RK4 stage, and anyone replaying
//! `trajectory.csv` with any accurate integrator of this profile gets the same motion.

use crate::math::Real;

/// Uniform sample times over `[0, duration]`: the fewest even number `M ≥ 2` of intervals with
/// `duration / M ≤ dt` (one row for a zero duration).
pub fn uniform_sample_times(duration: Real, dt: Real) -> Vec<Real> {
    if duration <= 0.0 {
        return vec![0.0];
    }
    // Bounded by the options' validation (dt ≥ 1e-? s and a finite duration); 1e-9 absorbs the
    // rounding of an exact multiple.
    let mut m = ((duration / dt) - 1e-9).ceil().max(1.0) as usize;
    m += m % 2;
    (0..=m)
        .map(|i| {
            if i == m {
                duration
            } else {
                duration * i as Real / m as Real
            }
        })
        .collect()
}

/// The torque profile of rows `tau` (rows of `n`) at times `t` (uniform, as
/// [`uniform_sample_times`]).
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
    fn rows_are_uniform_with_an_even_count_of_intervals() {
        let t = uniform_sample_times(1.0, 0.3);
        assert_eq!(t.len(), 5); // ceil(3.33) = 4 intervals
        assert!((t[1] - 0.25).abs() < 1e-15 && t[4] == 1.0);
        let t = uniform_sample_times(0.9, 0.3);
        assert_eq!(t.len(), 5); // 3 intervals, made even
        assert_eq!(uniform_sample_times(0.0, 0.1), vec![0.0]);
    }

    #[test]
    fn the_profile_passes_through_the_rows_and_is_exact_for_quadratics() {
        let t = uniform_sample_times(2.0, 0.25);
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
