//! Time laws on the arc length of the end-effector path: `s(t)` from 0 to `L` (m) over
//! `[0, T]` (s), starting and ending at rest (`ṡ(0) = ṡ(T) = 0`).
//!
//! - minimum jerk: `s = L (10τ³ − 15τ⁴ + 6τ⁵)`, `τ = t / T`; also `s̈ = 0` at both ends; peak
//!   speed `1.875 L / T` at `τ = ½`;
//! - trapezoidal: constant acceleration over the first and last `f T` (`f` = 0.25), cruise in
//!   between at `v = L / ((1 − f) T)`.
//!
//! The duration is given, or follows from a maximum end-effector speed: `T = 1.875 L / v_max`
//! (minimum jerk), `T = L / ((1 − f) v_max)` (trapezoidal).

use crate::error::{Error, Result};
use crate::math::Real;

/// Fraction of the duration spent accelerating (and decelerating) in the trapezoidal law.
pub const TRAPEZOID_ACCEL_FRACTION: Real = 0.25;

/// The shape of the time law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeLawKind {
    /// Quintic minimum-jerk profile.
    MinJerk,
    /// Trapezoidal speed profile.
    Trapezoidal,
}

/// How long the motion takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeLawTiming {
    /// The duration (s), > 0.
    Duration(Real),
    /// The peak end-effector path speed (m/s), > 0.
    MaxEeSpeed(Real),
}

/// Options of the time law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeLawOptions {
    /// Profile.
    pub kind: TimeLawKind,
    /// Duration or peak speed.
    pub timing: TimeLawTiming,
}

impl Default for TimeLawOptions {
    /// Minimum jerk with a peak end-effector speed of 0.1 m/s.
    fn default() -> Self {
        TimeLawOptions {
            kind: TimeLawKind::MinJerk,
            timing: TimeLawTiming::MaxEeSpeed(0.1),
        }
    }
}

impl TimeLawOptions {
    /// Checks the ranges; errors name `time_law.<field>`.
    pub fn validate(&self) -> Result<()> {
        match self.timing {
            TimeLawTiming::Duration(t) if !(t.is_finite() && t > 0.0) => Err(Error::invalid(
                "time_law.duration_s",
                t,
                "a finite duration > 0 s",
            )),
            TimeLawTiming::MaxEeSpeed(v) if !(v.is_finite() && v > 0.0) => Err(Error::invalid(
                "time_law.max_ee_speed_m_s",
                v,
                "a finite speed > 0 m/s",
            )),
            _ => Ok(()),
        }
    }
}

/// A time law for a path of length `L`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeLaw {
    /// Profile.
    pub kind: TimeLawKind,
    /// Path length L (m).
    pub length: Real,
    /// Duration T (s).
    pub duration: Real,
}

impl TimeLaw {
    /// The law for a path of `length` (m, ≥ 0) with `options`. A zero-length path takes no time.
    pub fn new(length: Real, options: &TimeLawOptions) -> Result<TimeLaw> {
        options.validate()?;
        if !(length.is_finite() && length >= 0.0) {
            return Err(Error::invalid(
                "path length",
                length,
                "a finite length >= 0 m",
            ));
        }
        let duration = if length == 0.0 {
            0.0
        } else {
            match (options.timing, options.kind) {
                (TimeLawTiming::Duration(t), _) => t,
                (TimeLawTiming::MaxEeSpeed(v), TimeLawKind::MinJerk) => 1.875 * length / v,
                (TimeLawTiming::MaxEeSpeed(v), TimeLawKind::Trapezoidal) => {
                    length / ((1.0 - TRAPEZOID_ACCEL_FRACTION) * v)
                }
            }
        };
        Ok(TimeLaw {
            kind: options.kind,
            length,
            duration,
        })
    }

    /// The same law stretched to `duration` (s).
    pub fn with_duration(&self, duration: Real) -> TimeLaw {
        TimeLaw { duration, ..*self }
    }

    /// The time (s) at which the law reaches arc length `s` (m), clamped to `[0, L]`: bisection
    /// on the non-decreasing `s(t)` to 1e-12 of the duration.
    pub fn time_at(&self, s: Real) -> Real {
        if self.duration <= 0.0 || s <= 0.0 {
            return 0.0;
        }
        if s >= self.length {
            return self.duration;
        }
        let (mut lo, mut hi) = (0.0, self.duration);
        while hi - lo > 1e-12 * self.duration {
            let mid = 0.5 * (lo + hi);
            if self.eval(mid).0 < s {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// `(s, ṡ, s̈)` at time `t` (s), clamped to `[0, T]` (at rest before and after).
    pub fn eval(&self, t: Real) -> (Real, Real, Real) {
        let (l, tt) = (self.length, self.duration);
        if tt <= 0.0 || t >= tt {
            return (l, 0.0, 0.0);
        }
        if t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        match self.kind {
            TimeLawKind::MinJerk => {
                let u = t / tt;
                let (u2, u3) = (u * u, u * u * u);
                (
                    l * (10.0 * u3 - 15.0 * u3 * u + 6.0 * u3 * u2),
                    l / tt * (30.0 * u2 - 60.0 * u3 + 30.0 * u2 * u2),
                    l / (tt * tt) * (60.0 * u - 180.0 * u2 + 120.0 * u3),
                )
            }
            TimeLawKind::Trapezoidal => {
                let ta = TRAPEZOID_ACCEL_FRACTION * tt;
                let v = l / (tt - ta);
                let a = v / ta;
                if t < ta {
                    (0.5 * a * t * t, a * t, a)
                } else if t <= tt - ta {
                    (0.5 * a * ta * ta + v * (t - ta), v, 0.0)
                } else {
                    let r = tt - t;
                    (l - 0.5 * a * r * r, a * r, -a)
                }
            }
        }
    }
}
