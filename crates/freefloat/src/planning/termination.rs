//! When a planner stops: any combination of a time limit, an iteration limit, the first
//! solution, and a cost threshold. The run stops as soon as one enabled condition holds.

use crate::error::{Error, Result};
use crate::math::Real;

/// A termination condition. At least one of `time_limit_s` and `max_iterations` must be set so
/// that every run ends. Only runs bounded by `max_iterations` alone are bit-reproducible (a
/// time limit depends on the machine's speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Termination {
    /// Wall-clock limit (s), > 0.
    pub time_limit_s: Option<Real>,
    /// Maximum number of planner iterations (samples drawn), > 0.
    pub max_iterations: Option<u64>,
    /// Stop as soon as a first exact solution exists.
    pub first_solution: bool,
    /// Stop as soon as the best exact solution costs at most this (m), > 0.
    pub cost_threshold: Option<Real>,
}

impl Default for Termination {
    /// 1 s or 1 000 000 iterations, whichever comes first; anytime planners keep improving.
    fn default() -> Self {
        Termination {
            time_limit_s: Some(1.0),
            max_iterations: Some(1_000_000),
            first_solution: false,
            cost_threshold: None,
        }
    }
}

impl Termination {
    /// An iteration limit only (reproducible).
    pub fn iterations(n: u64) -> Self {
        Termination {
            time_limit_s: None,
            max_iterations: Some(n),
            first_solution: false,
            cost_threshold: None,
        }
    }

    /// A time limit only (s).
    pub fn time(seconds: Real) -> Self {
        Termination {
            time_limit_s: Some(seconds),
            max_iterations: None,
            first_solution: false,
            cost_threshold: None,
        }
    }

    /// The same condition, also stopping at the first solution.
    pub fn until_first_solution(mut self) -> Self {
        self.first_solution = true;
        self
    }

    /// Checks every limit; the error names the field and the value.
    pub fn validate(&self) -> Result<()> {
        if let Some(t) = self.time_limit_s {
            if !(t.is_finite() && t > 0.0) {
                return Err(Error::invalid("time_limit_s", t, "a finite time > 0 s"));
            }
        }
        if self.max_iterations == Some(0) {
            return Err(Error::invalid(
                "max_iterations",
                0,
                "an iteration count > 0",
            ));
        }
        if let Some(c) = self.cost_threshold {
            if !(c.is_finite() && c > 0.0) {
                return Err(Error::invalid(
                    "cost_threshold",
                    c,
                    "a finite path length > 0 m",
                ));
            }
        }
        if self.time_limit_s.is_none() && self.max_iterations.is_none() {
            return Err(Error::invalid(
                "termination",
                "no time limit and no iteration limit",
                "at least one of time_limit_s and max_iterations, so that the run ends",
            ));
        }
        Ok(())
    }
}
