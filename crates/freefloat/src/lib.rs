//! freefloat: motion planning for free-floating space robots.
//!
//! The specification is Liu, Guo, Gill, "Motion planning of free-floating space robots through
//! multi-layer optimization using the RRT* algorithm", Acta Astronautica 228 (2025).
//!
//! Modules follow the pipeline of the paper (Fig. 6):
//! - [`geometry`]: 2D worlds, exact collision and distance queries;
//! - [`planning`]: the planner interface, RRT-family planners and the paper's improved RRT*;
//! - [`model`]: the free-floating robot model (kinematics, Jacobians, dynamics);
//! - [`layers`]: the multi-layer optimizer of the capture arm (clearance, kinematic, tracking,
//!   energy, torque) and the exact whole-arm check of a trajectory;
//! - [`trajectory`]: time law, splines, the reference motion and simulation (no capture);
//! - [`worlds`]: seeded generators of 2D planning problems (slaloms, bug traps, ...).
//!
//! Units are SI (metres, radians, seconds, kilograms) and every vector names its frame.

pub mod capture;
pub mod error;
pub mod geometry;
pub mod layers;
pub mod math;
pub mod model;
pub mod planning;
pub mod trajectory;
pub mod worlds;

pub use error::{Error, Result};
