//! Time laws, free-floating tracking, simulation of the full dynamics, and trajectory metrics.

pub mod simulation;
