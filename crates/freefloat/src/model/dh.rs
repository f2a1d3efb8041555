//! Standard Denavit–Hartenberg rows to explicit joint placements.
//!
//! Row i describes `T_{i-1,i} = Rz(θ_i + q_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)`. The joint of row i
//! turns about z_{i-1}; the link it moves has its frame at the joint, rotated by θ_i + q_i (so
//! its x axis points along the link when α = d = 0, as docs/robot-format.md says), and the
//! *next* joint sits at `Tz(d_i) Tx(a_i) Rx(α_i)` in that link frame. The offset θ_i is folded
//! into the joint's own placement, so q_i = 0 reproduces the table's configuration.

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

/// `Tz(d) Tx(a) Rx(α)`: the distal part of a DH row, from the link frame to the next joint.
pub fn dh_distal(a: Real, alpha: Real, d: Real) -> Placement {
    Placement {
        rot: rot_x(alpha),
        pos: Vector3::new(a, 0.0, d),
    }
}

/// `Rz(θ)`: the fixed offset of a DH row, applied before the joint turns.
fn dh_offset(theta: Real) -> Placement {
    Placement {
        rot: rot_z(theta),
        pos: Vector3::zeros(),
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
        placement = placement.compose(&dh_offset(row.theta_rad));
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
        placement = dh_distal(row.a_m, row.alpha_rad, row.d_m);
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
        let p = dh_distal(0.5, 0.0, 0.0);
        assert!((p.pos - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
        assert!((p.rot - Matrix3::identity()).norm() < 1e-15);
    }

    /// θ offsets turn the link frame itself: rows (a = 0.5, θ = +π/2) and (a = 0.5, θ = −π/2)
    /// at q = 0 put joint 2 at (0, 0.5) and the end effector at (0.5, 0.5) (by hand: up, then
    /// right), with each link's x axis along the link.
    #[test]
    fn theta_offset_turns_the_link_frame() {
        use std::f64::consts::FRAC_PI_2;
        let row = |theta: Real| super::super::spec::DhRowSpec {
            name: None,
            a_m: 0.5,
            alpha_rad: 0.0,
            d_m: 0.0,
            theta_rad: theta,
            position_limits: [-Real::INFINITY, Real::INFINITY],
            velocity_limit: Real::INFINITY,
            torque_limit: Real::INFINITY,
            link: super::super::spec::LinkSpec {
                mass_kg: 1.0,
                com_m: [0.25, 0.0, 0.0],
                inertia_kg_m2: [[1e-3, 0.0, 0.0], [0.0, 1e-2, 0.0], [0.0, 0.0, 1e-2]],
                shape: None,
            },
        };
        let dh = DhSpec {
            mount_xyz_m: [0.0; 3],
            mount_rpy_rad: [0.0; 3],
            rows: vec![row(FRAC_PI_2), row(-FRAC_PI_2)],
        };
        let (joints, ee) = dh_to_joints(&dh);
        let ee = ee.expect("two rows give an end effector");
        let place = |xyz: [Real; 3], rpy: [Real; 3]| Placement::from_xyz_rpy(xyz, rpy);
        let link1 = place(joints[0].xyz_m, joints[0].rpy_rad);
        let link2 = link1.compose(&place(joints[1].xyz_m, joints[1].rpy_rad));
        let tip = link2.compose(&place(ee.xyz_m, ee.rpy_rad));
        assert!(
            (link1.rot * Vector3::x() - Vector3::y()).norm() < 1e-15,
            "link 1 points up"
        );
        assert!((link2.pos - Vector3::new(0.0, 0.5, 0.0)).norm() < 1e-15);
        assert!(
            (link2.rot * Vector3::x() - Vector3::x()).norm() < 1e-15,
            "link 2 points right"
        );
        assert!((tip.pos - Vector3::new(0.5, 0.5, 0.0)).norm() < 1e-15);
    }
}
