//! Time laws, free-floating tracking, simulation of the full dynamics, and trajectory metrics.

pub mod interpolation;
pub mod metrics;
pub mod plan_simulation;
pub mod simulation;
pub mod time_law;
pub mod tracking;
