//! The planar serial arm of a capture problem in closed form: forward kinematics of every body,
//! the base position that keeps the system centre of mass fixed, and the analytic inverse
//! kinematics of the two- and three-joint arms (for a given end-effector orientation and elbow
//! branch); arms of four joints or more use the numerical IK of [`super::numerical_ik`].
//!
//! Extracted once from a validated [`Robot`] (planar base, a serial chain of 2 to
//! [`MAX_JOINTS`] revolute joints about ±z carrying the end effector on the last link). Body k's absolute angle is
//! `α_k = θ0 + c_k + Σ_{i≤k} s_i q_i` (inertial frame, rad), joint k sits at `P_k`, and
//! `P_{k+1} = P_k + R(α_k) r_k` with `r_k` the vector to the next joint (or the end effector) in
//! body k's frame. The end-effector orientation `φ` is the inertial direction of `r_3`.
//!
//! With zero momentum the system centre of mass `c` never moves, so the base position is not a
//! free variable: `x0 = c − Σ_k (m_k / M)(com_k − x0)`, a function of θ0 and q only.

use super::joint_vec::{ArmVec, Joints, MAX_JOINTS};
use crate::error::{Error, Result};
use crate::math::{Point2, Real, Vector2};
use crate::model::{forward_kinematics, BaseKind, Data, JointKind, Robot, Shape};
use std::f64::consts::{PI, TAU};

/// A body's collision shape in its own body frame (2D section of the 3D shape).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LocalShape {
    /// Capsule: segment from `a` to `b` (body frame, m) swept by a disc of `radius` (m).
    Capsule {
        /// One end of the segment (m).
        a: Vector2,
        /// The other end (m).
        b: Vector2,
        /// Radius (m).
        radius: Real,
    },
    /// Rectangle of half extents `half` (m) centred at `center` (body frame, m), body-aligned.
    Box {
        /// Centre (m).
        center: Vector2,
        /// Half extents (m).
        half: Vector2,
    },
}

impl LocalShape {
    /// Largest distance (m) from the body origin to a point of the shape.
    pub fn reach(&self) -> Real {
        match self {
            LocalShape::Capsule { a, b, radius } => a.norm().max(b.norm()) + radius,
            LocalShape::Box { center, half } => center.norm() + half.norm(),
        }
    }
}

/// Placement of every body for one configuration (inertial frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmPose {
    /// Base centre of mass (m).
    pub base: Point2,
    /// Base attitude θ0 (rad).
    pub theta0: Real,
    /// Joint positions `P_1..P_n` (m).
    pub joints: ArmVec<Point2>,
    /// Absolute body angles `α_1..α_n` (rad).
    pub alpha: Joints,
    /// `(sin, cos)` of θ0 and of each `α_k` (base first): computed once per pose, for the
    /// collision shapes placed from it.
    pub rotation: ArmVec<(Real, Real)>,
    /// End-effector point (m).
    pub ee: Point2,
    /// End-effector orientation φ: inertial direction of the last link vector (rad).
    pub phi: Real,
}

/// The closed-form planar arm (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarArm {
    /// Joint sign `s_k` (+1 for axis +z, −1 for −z); its length is the number of joints.
    pub sign: Joints,
    /// Angle offsets `c_k` of the bodies at q = 0, θ0 = 0 (rad).
    pub offset: Joints,
    /// Joint 1 in the base frame (m).
    pub mount: Vector2,
    /// Vector from joint k to the next joint / the end effector, body k frame (m).
    pub r: ArmVec<Vector2>,
    /// `|r_k|` (m).
    pub len: Joints,
    /// Direction of `r_k` in body k's frame (rad).
    pub beta: Joints,
    /// Masses: base, then links (kg).
    pub mass: ArmVec<Real>,
    /// Centres of mass in the body frames (m).
    pub com: ArmVec<Vector2>,
    /// Total mass (kg).
    pub total_mass: Real,
    /// Joint position limits (rad).
    pub limits: ArmVec<[Real; 2]>,
    /// Collision shapes (base, links) in their body frames.
    pub shapes: ArmVec<Option<LocalShape>>,
    /// Body names (`base`, then the joint names).
    pub names: Vec<String>,
    /// Virtual manipulator (Vafa & Dubowsky): with the system centre of mass `c` fixed,
    /// `ee − c = R(θ0) virt[0] + Σ_k R(α_k) virt[k + 1]`, each vector constant in its body's
    /// frame (m). Built from the masses by [`PlanarArm::virtual_links`].
    pub virt: ArmVec<Vector2>,
}

/// Absolute directions `[ψ1, ψ2]` (rad) of two links of lengths `l1`, `l2` (m) whose chain
/// spans `w` (m), with elbow angle `ψ2 − ψ1` of sign `branch`; `None` out of reach.
fn two_link_ik(w: &Vector2, l1: Real, l2: Real, branch: Real) -> Option<[Real; 2]> {
    let cg = (w.norm_squared() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if !(-1.0..=1.0).contains(&cg) {
        return None;
    }
    let gamma = branch.signum() * cg.acos();
    let psi1 = w.y.atan2(w.x) - (l2 * gamma.sin()).atan2(l1 + l2 * gamma.cos());
    Some([psi1, psi1 + gamma])
}

fn rot(a: Real, v: &Vector2) -> Vector2 {
    rot_sc(a.sin_cos(), v)
}

/// `v` turned by the angle of `(sin, cos)`.
fn rot_sc((s, c): (Real, Real), v: &Vector2) -> Vector2 {
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// `x` wrapped into (−π, π].
pub fn wrap(x: Real) -> Real {
    let y = (x + PI).rem_euclid(TAU) - PI;
    if y <= -PI {
        y + TAU
    } else {
        y
    }
}

/// The angles made continuous (rad): each differs from the previous one by at most π, shifted
/// by multiples of 2π from the input, so interpolating between neighbours never goes the long
/// way round.
pub fn unwrap_angles(angles: &[Real]) -> Vec<Real> {
    let mut out: Vec<Real> = Vec::with_capacity(angles.len());
    for &a in angles {
        let next = out.last().map_or(a, |&prev| prev + wrap(a - prev));
        out.push(next);
    }
    out
}

impl PlanarArm {
    /// Extracts the closed form from `robot`; the error says what the capture layers support.
    pub fn from_robot(robot: &Robot) -> Result<PlanarArm> {
        let unsupported = |why: String| {
            Error::invalid(
                "robot",
                why,
                format!(
                    "a planar robot with a serial chain of 2 to {MAX_JOINTS} revolute joints \
                     about ±z, the end effector on the last link"
                ),
            )
        };
        if robot.base_kind != BaseKind::Planar {
            return Err(unsupported("a spatial robot".into()));
        }
        let n = robot.bodies.len().saturating_sub(1);
        for k in 1..robot.bodies.len() {
            let b = &robot.bodies[k];
            if b.kind != JointKind::Revolute {
                return Err(unsupported(format!(
                    "joint `{}` is {}, not revolute",
                    b.name,
                    format!("{:?}", b.kind).to_lowercase()
                )));
            }
            if b.parent != k - 1 {
                return Err(unsupported(format!(
                    "joint `{}` branches off body {} (not a serial chain)",
                    b.name, b.parent
                )));
            }
        }
        if !(2..=MAX_JOINTS).contains(&n) || robot.n_joints() != n {
            return Err(unsupported(format!(
                "{} bodies and {} joint coordinates",
                robot.bodies.len(),
                robot.n_joints()
            )));
        }
        if robot.ee_body != n {
            return Err(unsupported(
                "the end effector is not on the last link".into(),
            ));
        }
        let mut data = Data::new(robot);
        forward_kinematics(robot, &mut data, &vec![0.0; robot.nq()])?;
        let angle = |k: usize| data.body[k].rot[(1, 0)].atan2(data.body[k].rot[(0, 0)]);
        let pos = |k: usize| Vector2::new(data.body[k].pos.x, data.body[k].pos.y);
        let mut arm = PlanarArm {
            sign: Joints::filled(n, 1.0),
            offset: Joints::zeros(n),
            mount: pos(1),
            r: ArmVec::filled(n, Vector2::zeros()),
            len: Joints::zeros(n),
            beta: Joints::zeros(n),
            mass: ArmVec::zeros(n + 1),
            com: ArmVec::filled(n + 1, Vector2::zeros()),
            total_mass: robot.total_mass,
            limits: ArmVec::zeros(n),
            shapes: ArmVec::zeros(n + 1),
            names: vec![String::new(); n + 1],
            virt: ArmVec::filled(n + 1, Vector2::zeros()),
        };
        for k in 0..=n {
            let b = &robot.bodies[k];
            arm.mass[k] = b.mass;
            arm.com[k] = Vector2::new(b.com.x, b.com.y);
            arm.names[k] = b.name.clone();
            arm.shapes[k] = b.shape.as_ref().map(|s| match s {
                Shape::Capsule {
                    radius,
                    length,
                    center,
                } => LocalShape::Capsule {
                    a: Vector2::new(center.x - length / 2.0, center.y),
                    b: Vector2::new(center.x + length / 2.0, center.y),
                    radius: *radius,
                },
                Shape::Box { size, center } => LocalShape::Box {
                    center: Vector2::new(center.x, center.y),
                    half: Vector2::new(size.x / 2.0, size.y / 2.0),
                },
            });
            if k == 0 {
                continue;
            }
            let j = k - 1;
            arm.sign[j] = if b.axis.z >= 0.0 { 1.0 } else { -1.0 };
            arm.offset[j] = angle(k);
            let next = if k < n {
                pos(k + 1)
            } else {
                Vector2::new(data.ee.pos.x, data.ee.pos.y)
            };
            arm.r[j] = rot(-arm.offset[j], &(next - pos(k)));
            arm.len[j] = arm.r[j].norm();
            arm.beta[j] = arm.r[j].y.atan2(arm.r[j].x);
            arm.limits[j] = b.position_limits;
            if arm.len[j] < 1e-9 {
                return Err(unsupported(format!("link `{}` has zero length", b.name)));
            }
        }
        arm.virt = arm.virtual_links();
        for k in 1..=n {
            if arm.virt[k].norm() < 1e-9 {
                return Err(unsupported(format!(
                    "link `{}` has a zero-length virtual link (its centre of mass balances the \
                     chain)",
                    robot.bodies[k].name
                )));
            }
        }
        Ok(arm)
    }

    /// Number of joints n (the arm has n + 1 bodies).
    pub fn n_joints(&self) -> usize {
        self.sign.len()
    }

    /// True when the closed-form IK of [`PlanarArm::ik`] exists (2 or 3 joints); other arms
    /// use [`super::numerical_ik`].
    pub fn has_analytic_ik(&self) -> bool {
        self.n_joints() <= 3
    }

    /// True when the end-effector orientation is a free variable of the IK (3 joints or more);
    /// a 2-joint arm's orientation follows from the point, the branch and θ0.
    pub fn orientation_is_free(&self) -> bool {
        self.n_joints() >= 3
    }

    /// The discrete IK branches: the two elbow branches (+1, −1) of the 2- and 3-joint arms; a
    /// single one (+1) for longer arms, whose self-motion the numerical IK samples instead.
    pub fn branches(&self) -> &'static [Real] {
        if self.has_analytic_ik() {
            &[1.0, -1.0]
        } else {
            &[1.0]
        }
    }

    /// The virtual link vectors (body frames, m). The end effector is
    /// `x0 + R(θ0) mount + Σ_k R(α_k) r_k` and the system centre of mass is
    /// `x0 + R(θ0)(m0 com0 + (M − m0) mount)/M + Σ_k R(α_k)(m_k com_k + (Σ_{b>k} m_b) r_k)/M`
    /// (bodies numbered base = 0, link k = k + 1); their difference has no `x0`:
    /// `virt[0] = m0 (mount − com0) / M`, `virt[k+1] = ((Σ_{b≤k+1} m_b) r_k − m_{k+1} com_{k+1}) / M`.
    pub fn virtual_links(&self) -> ArmVec<Vector2> {
        let m = self.total_mass;
        let n = self.n_joints();
        let mut out = ArmVec::filled(n + 1, Vector2::zeros());
        out[0] = self.mass[0] * (self.mount - self.com[0]) / m;
        let mut inboard = self.mass[0];
        for k in 0..n {
            inboard += self.mass[k + 1];
            out[k + 1] = (inboard * self.r[k] - self.mass[k + 1] * self.com[k + 1]) / m;
        }
        out
    }

    /// Absolute body angles for θ0 and joint angles q (rad).
    pub fn body_angles(&self, theta0: Real, q: &[Real]) -> Joints {
        let mut acc = theta0;
        let mut out = Joints::zeros(self.n_joints());
        for k in 0..self.n_joints() {
            acc += self.sign[k] * q[k];
            out[k] = acc + self.offset[k];
        }
        out
    }

    /// System centre of mass minus base position (m) for θ0 and q.
    pub fn com_offset(&self, theta0: Real, q: &[Real]) -> Vector2 {
        let alpha = self.body_angles(theta0, q);
        self.com_offset_of(&self.rotations(theta0, &alpha))
    }

    /// [`PlanarArm::com_offset`] from the `(sin, cos)` of θ0 and the body angles.
    fn com_offset_of(&self, rotation: &ArmVec<(Real, Real)>) -> Vector2 {
        let mut p = rot_sc(rotation[0], &self.mount);
        let mut sum = self.mass[0] * rot_sc(rotation[0], &self.com[0]);
        for k in 0..self.n_joints() {
            let sc = rotation[k + 1];
            sum += self.mass[k + 1] * (p + rot_sc(sc, &self.com[k + 1]));
            p += rot_sc(sc, &self.r[k]);
        }
        sum / self.total_mass
    }

    /// The base position (m) that puts the system centre of mass at `com` (m).
    pub fn base_for(&self, com: &Point2, theta0: Real, q: &[Real]) -> Point2 {
        com - self.com_offset(theta0, q)
    }

    /// Placement of every body with the base at `base` (m) and attitude θ0 (rad).
    pub fn pose(&self, base: Point2, theta0: Real, q: &[Real]) -> ArmPose {
        let alpha = self.body_angles(theta0, q);
        self.pose_from(base, theta0, alpha, self.rotations(theta0, &alpha))
    }

    /// `(sin, cos)` of θ0 and of each body angle.
    fn rotations(&self, theta0: Real, alpha: &Joints) -> ArmVec<(Real, Real)> {
        ArmVec::from_fn(self.n_joints() + 1, |k| {
            if k == 0 {
                theta0.sin_cos()
            } else {
                alpha[k - 1].sin_cos()
            }
        })
    }

    fn pose_from(
        &self,
        base: Point2,
        theta0: Real,
        alpha: Joints,
        rotation: ArmVec<(Real, Real)>,
    ) -> ArmPose {
        let n = self.n_joints();
        let mut joints = ArmVec::filled(n, Point2::origin());
        let mut p = base + rot_sc(rotation[0], &self.mount);
        for k in 0..n {
            joints[k] = p;
            p += rot_sc(rotation[k + 1], &self.r[k]);
        }
        ArmPose {
            base,
            theta0,
            joints,
            alpha,
            rotation,
            ee: p,
            phi: wrap(alpha[n - 1] + self.beta[n - 1]),
        }
    }

    /// Placement with the base where the centre of mass `com` puts it (the same numbers as
    /// `pose(base_for(com, θ0, q), θ0, q)`, one sin/cos per body instead of two).
    pub fn pose_com(&self, com: &Point2, theta0: Real, q: &[Real]) -> ArmPose {
        let alpha = self.body_angles(theta0, q);
        let rotation = self.rotations(theta0, &alpha);
        let base = com - self.com_offset_of(&rotation);
        self.pose_from(base, theta0, alpha, rotation)
    }

    /// Closed-form joint angles (rad, wrapped into (−π, π]) putting the end effector at `p` (m)
    /// on elbow branch `branch` (+1 or −1: sign of the relative angle of the first two virtual
    /// links, [`PlanarArm::branch_of`]), for base attitude θ0 (rad) and the system centre of
    /// mass at `com` (m); `None` when out of reach, or for an arm without a closed form
    /// ([`PlanarArm::has_analytic_ik`]).
    ///
    /// - 3 joints: the orientation φ (rad) is given; with φ and θ0 fixed the virtual manipulator
    ///   ([`PlanarArm::virt`]) leaves a two-link problem for the first two virtual links.
    /// - 2 joints: φ is not free (ignored here); the two virtual links solve the point alone.
    ///
    /// The base position follows from q.
    pub fn ik(
        &self,
        p: &Point2,
        phi: Real,
        branch: Real,
        theta0: Real,
        com: &Point2,
    ) -> Option<Joints> {
        let (v1, v2) = (&self.virt[1], &self.virt[2]);
        match self.n_joints() {
            3 => {
                let alpha_last = phi - self.beta[2];
                let w = (p - com) - rot(theta0, &self.virt[0]) - rot(alpha_last, &self.virt[3]);
                let psi = two_link_ik(&w, v1.norm(), v2.norm(), branch)?;
                let alpha = [
                    psi[0] - v1.y.atan2(v1.x),
                    psi[1] - v2.y.atan2(v2.x),
                    alpha_last,
                ];
                Some(self.joints_from_angles(theta0, &alpha))
            }
            2 => {
                let w = (p - com) - rot(theta0, &self.virt[0]);
                let psi = two_link_ik(&w, v1.norm(), v2.norm(), branch)?;
                let alpha = [psi[0] - v1.y.atan2(v1.x), psi[1] - v2.y.atan2(v2.x)];
                Some(self.joints_from_angles(theta0, &alpha))
            }
            _ => None,
        }
    }

    /// Joint angles (wrapped) of absolute body angles α (rad) at base attitude θ0:
    /// `α_k − c_k = θ0 + Σ_{i≤k} s_i q_i`, so `s_k q_k = (α_k − c_k) − (α_{k−1} − c_{k−1})`.
    pub fn joints_from_angles(&self, theta0: Real, alpha: &[Real]) -> Joints {
        let mut q = Joints::zeros(self.n_joints());
        let mut prev = theta0;
        for k in 0..self.n_joints() {
            let a = alpha[k] - self.offset[k];
            q[k] = wrap(self.sign[k] * (a - prev));
            prev = a;
        }
        q
    }

    /// The elbow branch (+1 / −1) of joint angles q: sign of the angle from virtual link 1 to
    /// virtual link 2 (the link vectors themselves when the link centres of mass lie on them,
    /// as on the paper robot); always +1 for an arm of more than 3 joints
    /// ([`PlanarArm::branches`]).
    pub fn branch_of(&self, q: &[Real]) -> Real {
        if !self.has_analytic_ik() {
            return 1.0;
        }
        let alpha = self.body_angles(0.0, q);
        let (v1, v2) = (&self.virt[1], &self.virt[2]);
        let g = wrap((alpha[1] + v2.y.atan2(v2.x)) - (alpha[0] + v1.y.atan2(v1.x)));
        if g >= 0.0 {
            1.0
        } else {
            -1.0
        }
    }

    /// The representative of each joint angle (shifted by multiples of 2π) inside the joint
    /// limits and closest to `reference`; `None` when some joint has none.
    pub fn within_limits(&self, q: &[Real], reference: &[Real]) -> Option<Joints> {
        let mut out = Joints::zeros(self.n_joints());
        for k in 0..self.n_joints() {
            let [lo, hi] = self.limits[k];
            let base = q[k] + TAU * ((reference[k] - q[k]) / TAU).round();
            let mut best: Option<Real> = None;
            for shift in [-2.0, -1.0, 0.0, 1.0, 2.0] {
                let c = base + shift * TAU;
                if c >= lo
                    && c <= hi
                    && best.is_none_or(|b| (c - reference[k]).abs() < (b - reference[k]).abs())
                {
                    best = Some(c);
                }
            }
            out[k] = best?;
        }
        Some(out)
    }

    /// Bounds for the conservative motion test: moving the joints by `dq` (rad) and the base
    /// attitude by `dθ0` (rad) along a straight line in (q, θ0), with the base position following
    /// the fixed centre of mass, no point of any body moves farther than
    /// `Σ_i gain[i] |dq_i| + gain[n] |dθ0|` (m). `gain[i]` sums the farthest reach from joint i
    /// to a point of a body it carries and the base displacement it causes (centre-of-mass
    /// shift); `gain[n]` the same for a base rotation about the base centre of mass.
    pub fn motion_gains(&self) -> ArmVec<Real> {
        let n = self.n_joints();
        let ext = |k: usize| -> Real {
            // Reach of body k from its own joint: its shape, the next joint, the end effector.
            let s = self.shapes[k].map_or(0.0, |s| s.reach());
            if k == 0 {
                s.max(self.mount.norm())
            } else {
                s.max(self.len[k - 1])
            }
        };
        let mut gains = ArmVec::zeros(n + 1);
        for i in 0..n {
            // Farthest point carried by joint i (bodies i+1..=n, i.e. links i..n-1).
            let mut reach: Real = 0.0;
            let mut chain = 0.0;
            let mut com_arm = 0.0;
            for k in i..n {
                reach = reach.max(chain + ext(k + 1));
                com_arm += self.mass[k + 1] * (chain + self.com[k + 1].norm());
                chain += self.len[k];
            }
            gains[i] = reach + com_arm / self.total_mass;
        }
        let mut reach = ext(0);
        let mut chain = self.mount.norm();
        let mut com_arm = self.mass[0] * self.com[0].norm();
        for k in 0..n {
            reach = reach.max(chain + ext(k + 1));
            com_arm += self.mass[k + 1] * (chain + self.com[k + 1].norm());
            chain += self.len[k];
        }
        gains[n] = reach + com_arm / self.total_mass;
        gains
    }

    /// Smallest and largest distance (m) from the system centre of mass to the end effector over
    /// all joint angles (limits ignored): the grasp test of the capture pipeline ("outside the
    /// reachable workspace"). With the centre of mass fixed, `ee − c` is the sum of the virtual
    /// links ([`PlanarArm::virt`]) whose directions the joints turn independently (θ0 = 0
    /// fixes only the first), so the distances are exactly those of a closed polygon:
    /// `[max(0, 2 max_k |v_k| − Σ |v_k|), Σ |v_k|]`.
    pub fn reach_annulus(&self) -> (Real, Real) {
        let lengths: Vec<Real> = self.virt.iter().map(|v| v.norm()).collect();
        let total: Real = lengths.iter().sum();
        let longest = lengths.iter().copied().fold(0.0, Real::max);
        ((2.0 * longest - total).max(0.0), total)
    }
}
