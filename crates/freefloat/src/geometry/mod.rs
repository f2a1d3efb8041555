//! 2D worlds (bounds and obstacles) and exact collision, distance and clearance queries (parry2d).
