//! Standard Denavit–Hartenberg rows to explicit joint placements.
//!
//! Row i describes `T_{i-1,i} = Rz(θ_i + q_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)`. The joint of row i
//! turns about z_{i-1}; the link it moves has its frame at the joint, rotated by θ_i + q_i, so
//! the *next* joint sits at `Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)` in that link frame. Because the
//! offset θ_i is folded into the next placement, q_i = 0 reproduces the table's configuration.

use super::spec::{DhSpec, EeSpec, JointSpec};
use crate::math::{Matrix3, Real, Vector3};

/// A rigid placement: rotation (child axes in parent axes) and translation (parent frame), m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Rotation matrix from the child frame to the parent frame.
    pub rot: Matrix3,
    /// Origin of the child frame in the parent frame, m.
    pub pos: Vector3,
}

impl Placement {
    /// The identity placement.
    pub fn identity() -> Self {
        Placement {
            rot: Matrix3::identity(),
            pos: Vector3::zeros(),
        }
    }

    /// From a translation and roll-pitch-yaw angles, `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub fn from_xyz_rpy(xyz: [Real; 3], rpy: [Real; 3]) -> Self {
        let rot = rot_z(rpy[2]) * rot_y(rpy[1]) * rot_x(rpy[0]);
        Placement {
            rot,
            pos: Vector3::new(xyz[0], xyz[1], xyz[2]),
        }
    }

    /// `self ∘ other`: the placement of other's child frame in self's parent frame.
    pub fn compose(&self, other: &Placement) -> Placement {
        Placement {
            rot: self.rot * other.rot,
            pos: self.pos + self.rot * other.pos,
        }
    }

    /// Roll-pitch-yaw angles of the rotation (inverse of [`Placement::from_xyz_rpy`]).
    pub fn rpy(&self) -> [Real; 3] {
        let r = &self.rot;
        let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
        if r[(2, 0)].abs() < 1.0 - 1e-12 {
            [
                r[(2, 1)].atan2(r[(2, 2)]),
                pitch,
                r[(1, 0)].atan2(r[(0, 0)]),
            ]
        } else {
            // Gimbal lock: put the whole rotation about the vertical into yaw.
            [0.0, pitch, (-r[(0, 1)]).atan2(r[(1, 1)])]
        }
    }
}

/// Rotation about x by `a` rad.
pub fn rot_x(a: Real) -> Matrix3 {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Rotation about y by `a` rad.
pub fn rot_y(a: Real) -> Matrix3 {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Rotation about z by `a` rad.
pub fn rot_z(a: Real) -> Matrix3 {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `Rz(θ) Tz(d) Tx(a) Rx(α)`: the distal part of a DH row (everything but the joint rotation).
pub fn dh_distal(a: Real, alpha: Real, d: Real, theta: Real) -> Placement {
    let rz = rot_z(theta);
    Placement {
        rot: rz * rot_x(alpha),
        pos: rz * Vector3::new(a, 0.0, d),
    }
}

/// Converts DH rows into a serial chain of explicit revolute joints and the default end effector
/// (the distal frame of the last row). Errors are reported later, by the validation of the joints.
pub fn dh_to_joints(dh: &DhSpec) -> (Vec<JointSpec>, Option<EeSpec>) {
    let mut joints = Vec::with_capacity(dh.rows.len());
    let mut placement = Placement::from_xyz_rpy(dh.mount_xyz_m, dh.mount_rpy_rad);
    let mut parent = "base".to_string();
    for (i, row) in dh.rows.iter().enumerate() {
        let name = row.name.clone().unwrap_or_else(|| format!("j{}", i + 1));
        joints.push(JointSpec {
            name: name.clone(),
            parent: parent.clone(),
            kind: "revolute".to_string(),
            xyz_m: [placement.pos.x, placement.pos.y, placement.pos.z],
            rpy_rad: placement.rpy(),
            axis: [0.0, 0.0, 1.0],
            position_limits: row.position_limits,
            velocity_limit: row.velocity_limit,
            torque_limit: row.torque_limit,
            link: row.link.clone(),
        });
        placement = dh_distal(row.a_m, row.alpha_rad, row.d_m, row.theta_rad);
        parent = name;
    }
    let ee = if joints.is_empty() {
        None
    } else {
        Some(EeSpec {
            parent,
            xyz_m: [placement.pos.x, placement.pos.y, placement.pos.z],
            rpy_rad: placement.rpy(),
        })
    };
    (joints, ee)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_round_trip() {
        for rpy in [[0.1, -0.4, 2.0], [0.0, 0.0, 0.0], [-2.5, 1.2, -0.3]] {
            let p = Placement::from_xyz_rpy([0.0; 3], rpy);
            let back = Placement::from_xyz_rpy([0.0; 3], p.rpy());
            assert!((p.rot - back.rot).norm() < 1e-12);
        }
    }

    #[test]
    fn planar_dh_row_is_a_translation_along_x() {
        let p = dh_distal(0.5, 0.0, 0.0, 0.0);
        assert!((p.pos - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
        assert!((p.rot - Matrix3::identity()).norm() < 1e-15);
    }
}
