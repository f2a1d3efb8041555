//! The free-floating robot model (`Robot`, immutable) and its workspace (`Data`), with kinematics,
//! Jacobians and dynamics (paper §2).
//!
//! Conventions (docs/conventions.md): every vector is in the inertial frame unless its doc says
//! otherwise; planar `q = [x0, y0, θ0, q1..qn]`, `v = q̇`; spatial
//! `q = [x0, y0, z0, qx, qy, qz, qw, q1..qn]`, `v = [v0; ω0; q̇1..q̇n]` with the base centre-of-mass
//! velocity v0 and angular velocity ω0 both in inertial axes.
//!
//! Every algorithm is a free function `algorithm(&robot, &mut data, inputs...)` that checks its
//! inputs, runs what it needs (kinematics first) and leaves its outputs in `data`.

// Matrix code reads best with explicit index loops (rows/columns of H, J); keep them.
#![allow(clippy::needless_range_loop)]

pub mod batch;
pub mod cholesky;
pub mod configuration;
pub mod crba;
pub mod data;
pub mod dh;
pub mod energy;
pub mod forward_dynamics;
pub mod generalized_jacobian;
pub mod inverse_dynamics;
pub mod jacobians;
pub mod kinematics;
pub mod momentum;
pub mod rnea;
pub mod robot;
pub mod spatial;
pub mod spec;

pub use configuration::{integrate, q_dot};
pub use crba::crba;
pub use data::Data;
pub use dh::Placement;
pub use energy::kinetic_energy;
pub use forward_dynamics::forward_dynamics;
pub use generalized_jacobian::{
    base_reaction_map, generalized_inertia, generalized_jacobian, generalized_jacobian_and_inertia,
};
pub use inverse_dynamics::inverse_dynamics;
pub use jacobians::{ee_jacobian, ee_jacobian_time_derivative};
pub use kinematics::forward_kinematics;
pub use momentum::{momentum, Momentum};
pub use rnea::{nonlinear_effects, rnea};
pub use robot::{BaseKind, Body, JointKind, Robot, Shape};
pub use spec::{BaseSpec, DhRowSpec, DhSpec, EeSpec, JointSpec, LinkSpec, RobotSpec, ShapeSpec};
