//! Forward kinematics: world placements of every body, link centres of mass and inertias in
//! inertial axes, the motion subspace of every velocity coordinate, the end effector and the
//! system centre of mass. Every other algorithm starts from this pass.

use super::data::Data;
use super::dh::{rot_z, Placement};
use super::robot::{BaseKind, JointKind, Robot};
use super::spatial::{Inertia, Motion};
use crate::error::Result;
use crate::math::{Matrix3, Real, Vector3};

/// Rotation matrix (base → inertial) of the unit quaternion `[qx, qy, qz, qw]` (normalized here).
pub fn quaternion_to_matrix(qx: Real, qy: Real, qz: Real, qw: Real) -> Matrix3 {
    let n = (qx * qx + qy * qy + qz * qz + qw * qw).sqrt();
    let (x, y, z, w) = (qx / n, qy / n, qz / n, qw / n);
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - z * w),
        2.0 * (x * z + y * w),
        2.0 * (x * y + z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - x * w),
        2.0 * (x * z - y * w),
        2.0 * (y * z + x * w),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// Rotation by `angle` rad about the unit `axis` (Rodrigues).
pub fn axis_angle(axis: &Vector3, angle: Real) -> Matrix3 {
    let (s, c) = angle.sin_cos();
    let k = axis;
    // Joints about ±z (every planar joint, most DH joints) skip the general formula.
    if k.x == 0.0 && k.y == 0.0 {
        let s = s * k.z;
        return Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    }
    let skew = Matrix3::new(0.0, -k.z, k.y, k.z, 0.0, -k.x, -k.y, k.x, 0.0);
    Matrix3::identity() * c + skew * s + (k * k.transpose()) * (1.0 - c)
}

/// Checked forward kinematics at `q` (length `nq`, finite, unit quaternion for spatial robots).
pub fn forward_kinematics(robot: &Robot, data: &mut Data, q: &[Real]) -> Result<()> {
    robot.check_data(data)?;
    robot.check_q("q", q)?;
    forward_kinematics_unchecked(robot, data, q);
    Ok(())
}

/// Forward kinematics for a `q` already checked by [`Robot::check_q`].
pub(crate) fn forward_kinematics_unchecked(robot: &Robot, data: &mut Data, q: &[Real]) {
    let nqb = robot.nq_base();
    let nvb = robot.nv_base();
    // The chain is computed in an inertial frame whose origin is at the base (`data.origin`);
    // world positions are that plus `origin`, added once at the end (see `Data::origin`).
    let (rot0, origin) = match robot.base_kind {
        BaseKind::Planar => (rot_z(q[2]), Vector3::new(q[0], q[1], 0.0)),
        BaseKind::Spatial => (
            quaternion_to_matrix(q[3], q[4], q[5], q[6]),
            Vector3::new(q[0], q[1], q[2]),
        ),
    };
    data.origin = origin;
    data.body[0] = Placement {
        rot: rot0,
        pos: Vector3::zeros(),
    };
    for k in 1..robot.bodies.len() {
        let b = &robot.bodies[k];
        let parent = data.body[b.parent];
        let joint = parent.compose(&b.placement);
        let axis_w = joint.rot * b.axis;
        data.body[k] = match (b.kind, b.dof) {
            (JointKind::Revolute, Some(d)) => {
                let angle = q[nqb + d];
                data.s[nvb + d] = Motion {
                    ang: axis_w,
                    lin: joint.pos.cross(&axis_w),
                };
                Placement {
                    rot: joint.rot * axis_angle(&b.axis, angle),
                    pos: joint.pos,
                }
            }
            (JointKind::Prismatic, Some(d)) => {
                data.s[nvb + d] = Motion {
                    ang: Vector3::zeros(),
                    lin: axis_w,
                };
                Placement {
                    rot: joint.rot,
                    pos: joint.pos + axis_w * q[nqb + d],
                }
            }
            _ => joint,
        };
    }
    let mut total = Inertia::default();
    for (k, b) in robot.bodies.iter().enumerate() {
        let pl = &data.body[k];
        let c = pl.pos + pl.rot * b.com;
        let i_c = pl.rot * b.inertia * pl.rot.transpose();
        data.com_local[k] = c;
        data.com[k] = c + origin;
        data.inertia_c[k] = i_c;
        data.inertia_o[k] = Inertia::from_com(b.mass, &c, &i_c);
        total.add_assign(&data.inertia_o[k]);
    }
    data.com_system_local = total.com();
    data.com_system = data.com_system_local + origin;
    // Base coordinates: translations of the base centre of mass along the inertial axes, then
    // rotations about inertial axes through the base centre of mass c0 (the reference point).
    let c0 = data.body[0].pos;
    let e = [Vector3::x(), Vector3::y(), Vector3::z()];
    match robot.base_kind {
        BaseKind::Planar => {
            data.s[0] = Motion {
                ang: Vector3::zeros(),
                lin: e[0],
            };
            data.s[1] = Motion {
                ang: Vector3::zeros(),
                lin: e[1],
            };
            data.s[2] = Motion {
                ang: e[2],
                lin: c0.cross(&e[2]),
            };
        }
        BaseKind::Spatial => {
            for i in 0..3 {
                data.s[i] = Motion {
                    ang: Vector3::zeros(),
                    lin: e[i],
                };
                data.s[3 + i] = Motion {
                    ang: e[i],
                    lin: c0.cross(&e[i]),
                };
            }
        }
    }
    data.ee = data.body[robot.ee_body].compose(&robot.ee_placement);
    data.ee_local = data.ee.pos;
    data.ee.pos += origin;
    for body in &mut data.body {
        body.pos += origin;
    }
}

/// Base twist (at `data.origin`, inertial axes) of the base velocity `v[..nv_base]`, and the rate of change of
/// the base motion subspace applied to it, `Ṡ_b v_b = [0; ċ0 × ω0]` (the rotation axes move with
/// the base centre of mass). Needs kinematics.
pub(crate) fn base_twist(robot: &Robot, data: &Data, v: &[Real]) -> (Motion, Motion) {
    let nvb = robot.nv_base();
    let mut twist = Motion::zero();
    for i in 0..nvb {
        twist = twist.add(&data.s[i].scale(v[i]));
    }
    let (c0_dot, w0) = match robot.base_kind {
        BaseKind::Planar => (Vector3::new(v[0], v[1], 0.0), Vector3::new(0.0, 0.0, v[2])),
        BaseKind::Spatial => (
            Vector3::new(v[0], v[1], v[2]),
            Vector3::new(v[3], v[4], v[5]),
        ),
    };
    (
        twist,
        Motion {
            ang: Vector3::zeros(),
            lin: c0_dot.cross(&w0),
        },
    )
}

/// Twist of every body at velocity `v` into `data.vel` (needs kinematics).
pub(crate) fn velocities_unchecked(robot: &Robot, data: &mut Data, v: &[Real]) {
    let nvb = robot.nv_base();
    data.vel[0] = base_twist(robot, data, v).0;
    for k in 1..robot.bodies.len() {
        let b = &robot.bodies[k];
        let mut vk = data.vel[b.parent];
        if let Some(d) = b.dof {
            vk = vk.add(&data.s[nvb + d].scale(v[nvb + d]));
        }
        data.vel[k] = vk;
    }
}
