//! The obstacle-clearance layer (paper eq. 12): the repulsive force
//! `F = k / exp(log_a(dis / d_safe))` on the end effector and on every link, and the rejection of
//! anything closer than `d_safe`.
//!
//! `exp(log_a x) = x^(1 / ln a)`, so `F = k (dis / d_safe)^(−1 / ln a)`: `F = k` at
//! `dis = d_safe`, decreasing with distance for `a > 1` (for `a = e`, `F = k d_safe / dis`).

use crate::error::{Error, Result};
use crate::math::Real;

/// Options of the clearance layer.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClearanceOptions {
    /// Minimum distance (m) between every body (base, links, end effector) and every obstacle.
    pub d_safe_m: Real,
    /// Gain `k` of eq. 12 (N): the force at `dis = d_safe`.
    pub k: Real,
    /// Logarithm base `a` of eq. 12, > 1 (larger `a` = slower decay with distance).
    pub a: Real,
    /// Weight `w` (≥ 0) of eq. 12 in the tree's edge cost, `∫ (1 + w F(dis) / k) ds` along the
    /// end-effector path (m): 0 = path length only (the hard `d_safe` rejection alone); `w = 1`
    /// makes a metre at `d_safe` cost two metres of free-space detour.
    pub repulsion_weight: Real,
}

impl Default for ClearanceOptions {
    /// `d_safe = 0.05 m`, `k = 1 N`, `a = e` (so `F = k d_safe / dis`).
    fn default() -> Self {
        ClearanceOptions {
            d_safe_m: 0.05,
            k: 1.0,
            a: std::f64::consts::E,
            repulsion_weight: 0.0,
        }
    }
}

impl ClearanceOptions {
    /// Checks the ranges; errors name `clearance.<field>`.
    pub fn validate(&self) -> Result<()> {
        if !(self.d_safe_m.is_finite() && self.d_safe_m > 0.0) {
            return Err(Error::invalid(
                "clearance.d_safe_m",
                self.d_safe_m,
                "a finite distance > 0 m",
            ));
        }
        if !(self.k.is_finite() && self.k > 0.0) {
            return Err(Error::invalid("clearance.k", self.k, "a finite gain > 0"));
        }
        if !(self.repulsion_weight.is_finite() && self.repulsion_weight >= 0.0) {
            return Err(Error::invalid(
                "clearance.repulsion_weight",
                self.repulsion_weight,
                "a finite weight >= 0 (0 = path length only)",
            ));
        }
        if !(self.a.is_finite() && self.a > 1.0) {
            return Err(Error::invalid(
                "clearance.a",
                self.a,
                "a finite logarithm base > 1 (the force must decrease with distance)",
            ));
        }
        Ok(())
    }

    /// Repulsive force of eq. 12 (N) at distance `dis` (m); `+∞` at or below zero distance.
    pub fn repulsion(&self, dis: Real) -> Real {
        if dis <= 0.0 {
            return Real::INFINITY;
        }
        self.k / (dis / self.d_safe_m).log(self.a).exp()
    }

    /// True when `dis` (m) respects the safety distance (closed: `dis = d_safe` is allowed).
    pub fn is_clear(&self, dis: Real) -> bool {
        dis >= self.d_safe_m
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn eq12_by_hand() {
        let o = ClearanceOptions {
            d_safe_m: 0.1,
            k: 2.0,
            a: 2.0,
            repulsion_weight: 0.0,
        };
        // dis = d_safe: log_a(1) = 0, F = k.
        assert!((o.repulsion(0.1) - 2.0).abs() < 1e-12);
        // dis = 2 d_safe: log_2(2) = 1, F = k / e.
        assert!((o.repulsion(0.2) - 2.0 / std::f64::consts::E).abs() < 1e-12);
        // dis = d_safe / 4: log_2(1/4) = -2, F = k e².
        assert!((o.repulsion(0.025) - 2.0 * (2.0f64).exp()).abs() < 1e-9);
        // a = e: F = k d_safe / dis.
        let e = ClearanceOptions {
            a: std::f64::consts::E,
            ..o
        };
        assert!((e.repulsion(0.5) - 2.0 * 0.1 / 0.5).abs() < 1e-12);
        assert!(o.is_clear(0.1) && !o.is_clear(0.0999));
        assert!(o.repulsion(0.0).is_infinite());
    }

    #[test]
    fn bad_values_name_the_key() {
        let o = ClearanceOptions {
            a: 1.0,
            ..Default::default()
        };
        assert!(o
            .validate()
            .unwrap_err()
            .to_string()
            .contains("clearance.a"));
        let o = ClearanceOptions {
            d_safe_m: -1.0,
            ..Default::default()
        };
        assert!(o
            .validate()
            .unwrap_err()
            .to_string()
            .contains("clearance.d_safe_m"));
    }
}
