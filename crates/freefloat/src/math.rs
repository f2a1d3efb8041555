//! Scalar and linear-algebra aliases. This is the only file that names nalgebra types directly;
//! everything else says `Real`, `Vector2`, `Isometry2`, ... so the numeric backend is one place.

/// The scalar type of every computation: SI units, double precision.
pub type Real = f64;

/// A 2D vector (metres, or metres per second, in the frame its doc comment names).
pub type Vector2 = nalgebra::Vector2<Real>;
/// A 3D vector.
pub type Vector3 = nalgebra::Vector3<Real>;
/// A 6D vector, e.g. a spatial twist or wrench.
pub type Vector6 = nalgebra::Vector6<Real>;
/// A 2D point.
pub type Point2 = nalgebra::Point2<Real>;
/// A 3D point.
pub type Point3 = nalgebra::Point3<Real>;
/// A rigid transform in the plane.
pub type Isometry2 = nalgebra::Isometry2<Real>;
/// A rigid transform in space.
pub type Isometry3 = nalgebra::Isometry3<Real>;
/// A 3x3 matrix (rotation, inertia tensor).
pub type Matrix3 = nalgebra::Matrix3<Real>;
/// A 6x6 matrix (spatial inertia, spatial transform).
pub type Matrix6 = nalgebra::Matrix6<Real>;
/// A unit quaternion (spatial base attitude).
pub type UnitQuaternion = nalgebra::UnitQuaternion<Real>;
/// A planar rotation.
pub type UnitComplex = nalgebra::UnitComplex<Real>;
/// A 3D translation.
pub type Translation3 = nalgebra::Translation3<Real>;
/// A dynamically sized column vector (generalized coordinates, velocities, torques).
pub type DVector = nalgebra::DVector<Real>;
/// A dynamically sized matrix (mass matrix, Jacobians).
pub type DMatrix = nalgebra::DMatrix<Real>;
