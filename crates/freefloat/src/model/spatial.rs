//! Spatial (6D) vectors in Plücker coordinates, all expressed in the inertial frame and taken at
//! the inertial origin O. Working at one fixed point keeps every algorithm a plain sum: composite
//! inertias add, velocities add along the tree, and no frame transforms are needed between bodies.

use crate::math::{Matrix3, Real, Vector3};

/// A twist: angular velocity `ang` (rad/s) and the velocity `lin` (m/s) of the body-fixed point
/// that coincides with the inertial origin. Also used for motion subspaces and accelerations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Angular part, inertial axes.
    pub ang: Vector3,
    /// Linear part at the inertial origin, inertial axes.
    pub lin: Vector3,
}

/// A wrench or momentum: moment `ang` about the inertial origin and force `lin`, inertial axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    /// Moment about the inertial origin (N m, or kg m²/s for momentum).
    pub ang: Vector3,
    /// Force (N, or kg m/s for momentum).
    pub lin: Vector3,
}

/// A rigid-body spatial inertia about the inertial origin: mass, first moment `h = m c`, and the
/// rotational inertia about the origin `i_o = I_c + m (|c|² 1 − c cᵀ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass, kg.
    pub mass: Real,
    /// First moment of mass about the origin, kg m.
    pub h: Vector3,
    /// Rotational inertia about the origin, inertial axes, kg m².
    pub i_o: Matrix3,
}

impl Default for Inertia {
    fn default() -> Self {
        Inertia {
            mass: 0.0,
            h: Vector3::zeros(),
            i_o: Matrix3::zeros(),
        }
    }
}

impl Motion {
    /// The zero twist.
    pub fn zero() -> Self {
        Motion::default()
    }

    /// `self * s`.
    pub fn scale(&self, s: Real) -> Motion {
        Motion {
            ang: self.ang * s,
            lin: self.lin * s,
        }
    }

    /// `self + o`.
    pub fn add(&self, o: &Motion) -> Motion {
        Motion {
            ang: self.ang + o.ang,
            lin: self.lin + o.lin,
        }
    }

    /// Motion cross product `self ×ₘ m` (the rate of change of `m` carried by a body moving with `self`).
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.ang.cross(&m.ang),
            lin: self.ang.cross(&m.lin) + self.lin.cross(&m.ang),
        }
    }

    /// Force cross product `self ×f f`.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
            lin: self.ang.cross(&f.lin),
        }
    }

    /// Power pairing `selfᵀ f`.
    pub fn dot(&self, f: &Force) -> Real {
        self.ang.dot(&f.ang) + self.lin.dot(&f.lin)
    }

    /// Velocity of the body-fixed point `p` (inertial frame, m) for this twist.
    pub fn point_velocity(&self, p: &Vector3) -> Vector3 {
        self.lin + self.ang.cross(p)
    }
}

impl Force {
    /// `self + o`.
    pub fn add(&self, o: &Force) -> Force {
        Force {
            ang: self.ang + o.ang,
            lin: self.lin + o.lin,
        }
    }
}

impl Inertia {
    /// From mass, centre of mass `c` (inertial frame) and inertia about `c` in inertial axes.
    pub fn from_com(mass: Real, c: &Vector3, i_c: &Matrix3) -> Inertia {
        let i_o = i_c + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * mass;
        Inertia {
            mass,
            h: c * mass,
            i_o,
        }
    }

    /// `self * v`: the momentum of a body with this inertia moving with twist `v`.
    pub fn mul(&self, v: &Motion) -> Force {
        Force {
            ang: self.i_o * v.ang + self.h.cross(&v.lin),
            lin: v.lin * self.mass + v.ang.cross(&self.h),
        }
    }

    /// Adds `o` in place (composite rigid body: inertias about a common point add).
    pub fn add_assign(&mut self, o: &Inertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.i_o += o.i_o;
    }

    /// Centre of mass, inertial frame, m.
    pub fn com(&self) -> Vector3 {
        self.h / self.mass
    }
}
