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
//!
//! A moving grasp point (issue 14) needs the end effector to arrive *moving*: the minimum-jerk
//! law then takes an end speed `v_e = ṡ(T)` (still `s̈ = 0` at both ends) and may start after a
//! rest phase (`start`, s): over `u = (t − start) / D`, `D = T − start`,
//! `s = L P(u) + v_e D Q(u)` with `P = 10u³ − 15u⁴ + 6u⁵` and `Q = −4u³ + 7u⁴ − 3u⁵` (the quintic
//! with `Q(0) = Q'(0) = Q''(0) = Q(1) = Q''(1) = 0`, `Q'(1) = 1`). It is monotone iff
//! `λ = v_e D / L ≤ 2.5` ([`MAX_END_SPEED_RATIO`]).
//!
//! A capture that must leave its start posture before a target's appendage sweeps it (issue 14,
//! `capture/moving_wait.rs`) first runs a rest-to-rest minimum-jerk leg of `ℓ₁` m over
//! `[0, D₁]` ([`FirstLeg`]), rests at `s = ℓ₁` until `start`, then runs the moving-end law above
//! over the remaining `L − ℓ₁`.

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

/// Largest `v_e D / L` of a monotone minimum-jerk law with end speed `v_e` (see the module
/// documentation: `ṡ ∝ u² (30 (1 − u)² + λ (−12 + 28u − 15u²))`, non-negative on [0, 1] iff
/// `λ ≤ 2.5`).
pub const MAX_END_SPEED_RATIO: Real = 2.5;

/// A time law for a path of length `L`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeLaw {
    /// Profile.
    pub kind: TimeLawKind,
    /// Path length L (m).
    pub length: Real,
    /// Duration T (s): the time the law ends at (the capture time for a moving target).
    pub duration: Real,
    /// Path speed at the end `ṡ(T)` (m/s); 0 = at rest (every law but a moving target's).
    pub end_speed: Real,
    /// Rest until this time (s), then move over `[start, T]`; 0 for every law but a moving
    /// target's.
    pub start: Real,
    /// A rest-to-rest leg from `t = 0` before the rest (a capture that waits away from its
    /// start posture); `None` for every other law.
    pub first_leg: Option<FirstLeg>,
}

/// The first leg of a moving-end law with a wait: rest-to-rest minimum jerk over `[0, duration]`
/// to `s = length`, at rest there until the law's `start`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstLeg {
    /// Arc length of the leg (m), `0 < length < L`.
    pub length: Real,
    /// Its duration (s), `0 < duration ≤ start`.
    pub duration: Real,
}

/// `(s, ṡ, s̈)` of the rest-to-rest minimum-jerk law of `l` m over `d` s at `t ∈ [0, d]`.
fn min_jerk(l: Real, d: Real, t: Real) -> (Real, Real, Real) {
    let u = t / d;
    let (u2, u3) = (u * u, u * u * u);
    (
        l * (10.0 * u3 - 15.0 * u3 * u + 6.0 * u3 * u2),
        l / d * (30.0 * u2 - 60.0 * u3 + 30.0 * u2 * u2),
        l / (d * d) * (60.0 * u - 180.0 * u2 + 120.0 * u3),
    )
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
            end_speed: 0.0,
            start: 0.0,
            first_leg: None,
        })
    }

    /// A minimum-jerk law over `[start, end]` (s) ending at path speed `end_speed` (m/s) with
    /// `s̈ = 0` (a matched-velocity capture); `Err` unless `0 ≤ start < end`, `end_speed ≥ 0` and
    /// the law is monotone (`end_speed (end − start) ≤ 2.5 length`).
    pub fn moving_end(length: Real, start: Real, end: Real, end_speed: Real) -> Result<TimeLaw> {
        let d = end - start;
        if !(length > 0.0 && length.is_finite() && start >= 0.0 && d > 0.0 && end.is_finite()) {
            return Err(Error::invalid(
                "moving-end time law",
                format!("length {length} m over [{start}, {end}] s"),
                "a finite length > 0 m and 0 <= start < end (s)",
            ));
        }
        if !(end_speed >= 0.0 && end_speed * d <= MAX_END_SPEED_RATIO * length * (1.0 + 1e-12)) {
            return Err(Error::invalid(
                "moving-end time law",
                format!("end speed {end_speed} m/s over {d} s for {length} m"),
                "an end speed >= 0 with end speed × duration <= 2.5 × length (monotone s(t))",
            ));
        }
        Ok(TimeLaw {
            kind: TimeLawKind::MinJerk,
            length,
            duration: end,
            end_speed,
            start,
            first_leg: None,
        })
    }

    /// [`Self::moving_end`] over `[start, end]` for the last `length − leg.length` m, after
    /// `leg` (rest-to-rest from t = 0) and a rest; `Err` unless `0 < leg.length < length` and
    /// `0 < leg.duration ≤ start`, and as [`Self::moving_end`] for the rest.
    pub fn moving_end_after_leg(length: Real, leg: FirstLeg, start: Real, end: Real, end_speed: Real) -> Result<TimeLaw> {
        if !(leg.length > 0.0 && leg.length < length && leg.duration > 0.0 && leg.duration <= start) {
            return Err(Error::invalid(
                "moving-end time law",
                format!("a first leg of {} m over {} s before a rest until {start} s, of {length} m", leg.length, leg.duration),
                "0 < first leg < length (m) and 0 < its duration <= the rest's end (s)",
            ));
        }
        let rest = TimeLaw::moving_end(length - leg.length, start, end, end_speed)?;
        Ok(TimeLaw { length, first_leg: Some(leg), ..rest })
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

    /// `(s, ṡ, s̈)` at time `t` (s), clamped to `[0, T]` (at rest before and after; a law with
    /// an end speed keeps `ṡ(T)` from `T` on).
    pub fn eval(&self, t: Real) -> (Real, Real, Real) {
        let (l, tt) = (self.length, self.duration);
        if tt <= 0.0 || t >= tt {
            return (l, self.end_speed, 0.0);
        }
        // After a first leg the moving-end law covers what is left of the path.
        let (s0, l) = match self.first_leg {
            Some(_) if t <= 0.0 => return (0.0, 0.0, 0.0),
            Some(leg) if t < leg.duration => return min_jerk(leg.length, leg.duration, t),
            Some(leg) => (leg.length, l - leg.length),
            None => (0.0, l),
        };
        if t <= self.start {
            return (s0, 0.0, 0.0);
        }
        if self.end_speed != 0.0 || self.start != 0.0 {
            // Minimum jerk with an end speed (module documentation).
            let d = tt - self.start;
            let u = (t - self.start) / d;
            let (u2, u3) = (u * u, u * u * u);
            let ve = self.end_speed;
            let p = (10.0 * u3 - 15.0 * u3 * u + 6.0 * u3 * u2, 30.0 * u2 - 60.0 * u3 + 30.0 * u2 * u2, 60.0 * u - 180.0 * u2 + 120.0 * u3);
            let q = (-4.0 * u3 + 7.0 * u3 * u - 3.0 * u3 * u2, -12.0 * u2 + 28.0 * u3 - 15.0 * u2 * u2, -24.0 * u + 84.0 * u2 - 60.0 * u3);
            return (
                s0 + l * p.0 + ve * d * q.0,
                l / d * p.1 + ve * q.1,
                l / (d * d) * p.2 + ve / d * q.2,
            );
        }
        match self.kind {
            TimeLawKind::MinJerk => min_jerk(l, tt, t),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_first_leg_rests_then_ends_at_the_end_speed_continuously() {
        // 0.3 m over [0, 6] s, rest until 20 s, then 0.7 m more ending at 0.02 m/s at 35 s.
        let leg = FirstLeg { length: 0.3, duration: 6.0 };
        let law = TimeLaw::moving_end_after_leg(1.0, leg, 20.0, 35.0, 0.02).unwrap();
        let at = |t: Real| law.eval(t);
        assert_eq!(at(0.0), (0.0, 0.0, 0.0));
        for t in [6.0, 12.0, 20.0] {
            let (s, v, a) = at(t);
            assert!((s - 0.3).abs() < 1e-12 && v.abs() < 1e-12 && a.abs() < 1e-12, "{t}: {s} {v} {a}");
        }
        let (s, v, a) = at(35.0 - 1e-12);
        assert!((s - 1.0).abs() < 1e-9 && (v - 0.02).abs() < 1e-9 && a.abs() < 1e-6, "{s} {v} {a}");
        // ṡ and s̈ are the derivatives of s (central differences), and s never decreases.
        let h = 1e-6;
        let mut last = 0.0;
        for i in 1..350 {
            let t = i as Real * 0.1;
            let (s, v, a) = at(t);
            assert!(s >= last - 1e-12, "monotone at {t}");
            last = s;
            let dv = (at(t + h).0 - at(t - h).0) / (2.0 * h);
            let da = (at(t + h).1 - at(t - h).1) / (2.0 * h);
            assert!((dv - v).abs() < 1e-6 && (da - a).abs() < 1e-5, "{t}: {dv} vs {v}, {da} vs {a}");
        }
        assert!(TimeLaw::moving_end_after_leg(1.0, FirstLeg { length: 0.3, duration: 21.0 }, 20.0, 35.0, 0.02).is_err());
        assert!(TimeLaw::moving_end_after_leg(1.0, FirstLeg { length: 1.0, duration: 6.0 }, 20.0, 35.0, 0.02).is_err());
    }
}
