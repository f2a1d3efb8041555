//! 2D worlds (bounds and obstacles) and exact collision, distance and clearance queries (parry2d).
//!
//! Everything here is in the world frame of the planning problem (metres; the paper's §3.2 world
//! is unitless and we read its units as metres). Obstacles are closed sets: a point on an
//! obstacle's boundary is in collision. The bounds are a closed box: a point on the boundary is
//! inside.

mod bounds;
mod convert;
mod obstacle;
mod outline;
mod polygon;
mod rounded_distance;
mod world;

pub use bounds::Bounds;
pub use obstacle::Obstacle;
pub use polygon::{segment_enters_interior, ConvexPolygon2};
pub use rounded_distance::RoundedConvex;
pub use world::World;

// The capture layers place obstacles in the base frame and query distances to link shapes.
pub(crate) use convert::pose as parry_pose;
pub(crate) use obstacle::{compile, Compiled};
