//! The planners, one algorithm per file, plus the pieces several of them share.

mod common;
mod connect_phase;
mod direction_library;
mod improved_rrt_star;
mod informed;
mod lazy_rrt;
mod rewire;
mod rrt;
mod rrt_connect;
mod rrt_star;
mod tighten;

pub use improved_rrt_star::{ImprovedRrtStar, ImprovedRrtStarOptions};
pub use lazy_rrt::{LazyRrt, LazyRrtOptions};
pub use rewire::Neighborhood;
pub use rrt::{Rrt, RrtOptions, TreeOptions};
pub use rrt_connect::{RrtConnect, RrtConnectOptions};
pub use rrt_star::{RrtStar, RrtStarOptions};
