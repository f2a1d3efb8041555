//! The immutable robot model: a free-floating base and a tree of revolute, prismatic and fixed
//! joints. Built (and validated) once from a [`RobotSpec`]; shareable across threads. Every
//! buffer an algorithm needs lives in a [`crate::model::Data`] made from it.

use super::dh::{dh_to_joints, Placement};
use super::spec::{EeSpec, JointSpec, RobotSpec, ShapeSpec};
use crate::error::{ensure_finite, Error, Result};
use crate::math::{Matrix3, Real, Vector3};

/// Largest base position accepted in `q` (m): 1e12 m is 7 AU, far beyond any orbit about the
/// Earth; the dynamics are computed about the base, so the result does not depend on it.
pub const MAX_POSITION_M: Real = 1e12;
/// Largest angle (rad) or prismatic offset (m) accepted in `q`: at 1e6 the spacing of doubles is
/// 1.2e-10, so angles still carry ten digits after the decimal point.
pub const MAX_COORDINATE: Real = 1e6;
/// Largest rate, acceleration, torque or force accepted: squares (kinetic energy, C(q, v) v)
/// stay far from overflow for any mass the robot files allow.
pub const MAX_RATE: Real = 1e12;

/// How the base moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseKind {
    /// Base x, y (centre of mass, inertial frame) and attitude θ about the inertial z axis;
    /// `q = [x0, y0, θ0, q1..qn]`, `v = q̇`.
    Planar,
    /// 6-DOF base: `q = [x0, y0, z0, qx, qy, qz, qw, q1..qn]` (centre of mass position in the
    /// inertial frame, unit quaternion base→inertial, scalar last) and
    /// `v = [v0 (CoM velocity, inertial axes); ω0 (angular velocity, inertial axes); q̇1..q̇n]`.
    Spatial,
}

/// Joint kinds (a fixed joint welds its link to the parent and has no coordinate).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the joint axis; q in rad.
    Revolute,
    /// Translation along the joint axis; q in m.
    Prismatic,
    /// No relative motion.
    Fixed,
}

/// A collision shape in the frame of its body.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A box with full edge lengths along the body axes, m, centred at `center`.
    Box {
        /// Edge lengths, m.
        size: Vector3,
        /// Centre in the body frame, m.
        center: Vector3,
    },
    /// A capsule: segment along the body x axis of length `length` centred at `center`, radius `radius`.
    Capsule {
        /// Radius, m.
        radius: Real,
        /// Segment length, m.
        length: Real,
        /// Centre in the body frame, m.
        center: Vector3,
    },
}

/// One rigid body of the tree. Body 0 is the base; body k > 0 is the link moved by joint k.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// `base` or the joint name.
    pub name: String,
    /// Index of the parent body (`usize::MAX` for the base). Parents come before children.
    pub parent: usize,
    /// Kind of the joint connecting this body to its parent (the base has none: `Fixed`).
    pub kind: JointKind,
    /// Joint frame in the parent body frame at q = 0.
    pub placement: Placement,
    /// Unit joint axis in the joint (= body) frame.
    pub axis: Vector3,
    /// Index of this joint's coordinate among the joint coordinates (`None` for fixed/base).
    pub dof: Option<usize>,
    /// Mass, kg.
    pub mass: Real,
    /// Centre of mass in the body frame, m.
    pub com: Vector3,
    /// Inertia about the centre of mass, body axes, kg m².
    pub inertia: Matrix3,
    /// Collision shape in the body frame.
    pub shape: Option<Shape>,
    /// Position limits (rad or m) of the joint.
    pub position_limits: [Real; 2],
    /// Velocity limit, rad/s or m/s.
    pub velocity_limit: Real,
    /// Torque limit, N m or N.
    pub torque_limit: Real,
}

/// The immutable free-floating robot model.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Name from the description.
    pub name: String,
    /// Planar or spatial base.
    pub base_kind: BaseKind,
    /// All bodies, base first, parents before children.
    pub bodies: Vec<Body>,
    /// Body index of each joint coordinate (joint dof k moves body `dof_body[k]`).
    pub dof_body: Vec<usize>,
    /// For each body, the joint coordinates (dof indices) on its path to the base, base side first.
    pub support: Vec<Vec<usize>>,
    /// The body carrying the end effector.
    pub ee_body: usize,
    /// End-effector frame in its body frame.
    pub ee_placement: Placement,
    /// Total mass, kg.
    pub total_mass: Real,
}

impl Robot {
    /// Validates `spec` and builds the model. Errors name the field path as a file spells it.
    pub fn from_spec(spec: &RobotSpec) -> Result<Robot> {
        let base_kind = match spec.kind.as_str() {
            "planar" => BaseKind::Planar,
            "spatial" => BaseKind::Spatial,
            other => return Err(Error::invalid("kind", other, "planar, spatial")),
        };
        let (joints, default_ee): (Vec<JointSpec>, Option<EeSpec>) =
            match (&spec.dh, spec.joints.is_empty()) {
                (Some(_), false) => {
                    return Err(Error::invalid(
                        "dh",
                        "given together with `joints`",
                        "either `joints` or `dh`, not both",
                    ))
                }
                (Some(dh), true) => dh_to_joints(dh),
                (None, _) => (spec.joints.clone(), None),
            };
        // Field prefix of joint i: DH rows are reported as `dh.rows[i]`.
        let prefix = |i: usize| {
            if spec.dh.is_some() {
                format!("dh.rows[{i}]")
            } else {
                format!("joints[{i}]")
            }
        };

        let base = &spec.base;
        check_mass("base", "base.mass_kg", base.mass_kg)?;
        let base_inertia = check_inertia(
            "base",
            "base.inertia_kg_m2",
            &base.inertia_kg_m2,
            base.mass_kg,
        )?;
        let mut bodies = vec![Body {
            name: "base".to_string(),
            parent: usize::MAX,
            kind: JointKind::Fixed,
            placement: Placement::identity(),
            axis: Vector3::zeros(),
            dof: None,
            mass: base.mass_kg,
            com: Vector3::zeros(),
            inertia: base_inertia,
            shape: shape(base.shape.as_ref(), "base.shape")?,
            position_limits: [0.0, 0.0],
            velocity_limit: 0.0,
            torque_limit: 0.0,
        }];
        let mut dof_body = Vec::new();
        for (i, j) in joints.iter().enumerate() {
            let p = prefix(i);
            if j.name.is_empty() || j.name == "base" || bodies.iter().any(|b| b.name == j.name) {
                return Err(Error::invalid(
                    format!("{p}.name"),
                    &j.name,
                    "a unique, non-empty name other than `base`",
                ));
            }
            let parent = bodies
                .iter()
                .position(|b| b.name == j.parent)
                .ok_or_else(|| Error::UnknownParent {
                    joint: j.name.clone(),
                    field: format!("{p}.parent"),
                    parent: j.parent.clone(),
                })?;
            let kind = match j.kind.as_str() {
                "revolute" => JointKind::Revolute,
                "prismatic" => JointKind::Prismatic,
                "fixed" => JointKind::Fixed,
                other => {
                    return Err(Error::UnknownJointKind {
                        joint: j.name.clone(),
                        field: format!("{p}.kind"),
                        kind: other.to_string(),
                    })
                }
            };
            ensure_finite(&format!("{p}.xyz_m"), &j.xyz_m)?;
            ensure_finite(&format!("{p}.rpy_rad"), &j.rpy_rad)?;
            ensure_finite(&format!("{p}.axis"), &j.axis)?;
            let placement = Placement::from_xyz_rpy(j.xyz_m, j.rpy_rad);
            let axis = Vector3::new(j.axis[0], j.axis[1], j.axis[2]);
            let norm = axis.norm();
            if kind != JointKind::Fixed && norm < 1e-9 {
                return Err(Error::invalid(
                    format!("{p}.axis"),
                    format!("{:?}", j.axis),
                    "a non-zero vector",
                ));
            }
            let axis = if kind == JointKind::Fixed {
                Vector3::zeros()
            } else {
                axis / norm
            };
            let [lo, hi] = j.position_limits;
            if lo.is_nan() || hi.is_nan() || lo > hi {
                return Err(Error::invalid(
                    format!("{p}.position_limits"),
                    format!("[{lo}, {hi}]"),
                    "min <= max",
                ));
            }
            for (field, value) in [
                ("velocity_limit", j.velocity_limit),
                ("torque_limit", j.torque_limit),
            ] {
                if value.is_nan() || value <= 0.0 {
                    return Err(Error::invalid(
                        format!("{p}.{field}"),
                        value,
                        "> 0 (or omitted for no limit)",
                    ));
                }
            }
            let link = &j.link;
            check_mass(&j.name, &format!("{p}.link.mass_kg"), link.mass_kg)?;
            ensure_finite(&format!("{p}.link.com_m"), &link.com_m)?;
            let inertia = check_inertia(
                &j.name,
                &format!("{p}.link.inertia_kg_m2"),
                &link.inertia_kg_m2,
                link.mass_kg,
            )?;
            check_offset(&format!("{p}.xyz_m"), &j.xyz_m)?;
            check_offset(&format!("{p}.link.com_m"), &link.com_m)?;
            let dof = if kind == JointKind::Fixed {
                None
            } else {
                dof_body.push(bodies.len());
                Some(dof_body.len() - 1)
            };
            bodies.push(Body {
                name: j.name.clone(),
                parent,
                kind,
                placement,
                axis,
                dof,
                mass: link.mass_kg,
                com: Vector3::new(link.com_m[0], link.com_m[1], link.com_m[2]),
                inertia,
                shape: shape(link.shape.as_ref(), &format!("{p}.link.shape"))?,
                position_limits: j.position_limits,
                velocity_limit: j.velocity_limit,
                torque_limit: j.torque_limit,
            });
        }
        if base_kind == BaseKind::Planar {
            // Where a joint's placement comes from, as the file spells it.
            let placement_field = |i: usize| match (&spec.dh, i) {
                (Some(_), 0) => "dh.mount_xyz_m / dh.mount_rpy_rad".to_string(),
                (Some(_), i) => format!("dh.rows[{}] (alpha_rad, d_m)", i - 1),
                (None, i) => format!("joints[{i}].xyz_m / rpy_rad"),
            };
            check_planar(&bodies, &prefix, &placement_field)?;
        }

        let ee = match (&spec.ee, default_ee) {
            (Some(ee), _) => ee.clone(),
            (None, Some(ee)) => ee,
            (None, None) => {
                return Err(Error::invalid(
                    "ee",
                    "<missing>",
                    "an [ee] table naming the parent joint",
                ))
            }
        };
        let ee_body = bodies
            .iter()
            .position(|b| b.name == ee.parent)
            .ok_or_else(|| Error::UnknownParent {
                joint: "ee".to_string(),
                field: "ee.parent".to_string(),
                parent: ee.parent.clone(),
            })?;
        ensure_finite("ee.xyz_m", &ee.xyz_m)?;
        ensure_finite("ee.rpy_rad", &ee.rpy_rad)?;
        let ee_placement = Placement::from_xyz_rpy(ee.xyz_m, ee.rpy_rad);

        let mut support: Vec<Vec<usize>> = Vec::with_capacity(bodies.len());
        for (k, b) in bodies.iter().enumerate() {
            let mut s = if k == 0 {
                Vec::new()
            } else {
                support[b.parent].clone()
            };
            if let Some(d) = b.dof {
                s.push(d);
            }
            support.push(s);
        }
        check_offset("ee.xyz_m", &ee.xyz_m)?;
        let heaviest = bodies.iter().map(|b| b.mass).fold(0.0, Real::max);
        for (i, b) in bodies.iter().enumerate() {
            if b.mass * MAX_MASS_RATIO < heaviest {
                let field = if i == 0 {
                    "base.mass_kg".to_string()
                } else {
                    format!("{}.link.mass_kg", prefix(i - 1))
                };
                return Err(Error::invalid(
                    field,
                    b.mass,
                    format!(
                        "at least 1/{MAX_MASS_RATIO:e} of the heaviest body ({heaviest} kg): a larger spread leaves the mass matrix without a significant digit"
                    ),
                ));
            }
        }
        let total_mass = bodies.iter().map(|b| b.mass).sum();
        Ok(Robot {
            name: spec.name.clone(),
            base_kind,
            bodies,
            dof_body,
            support,
            ee_body,
            ee_placement,
            total_mass,
        })
    }

    /// Number of joint coordinates (revolute and prismatic joints).
    pub fn n_joints(&self) -> usize {
        self.dof_body.len()
    }

    /// Number of base position coordinates: 3 (planar) or 7 (spatial, quaternion).
    pub fn nq_base(&self) -> usize {
        match self.base_kind {
            BaseKind::Planar => 3,
            BaseKind::Spatial => 7,
        }
    }

    /// Number of base velocity coordinates: 3 (planar) or 6 (spatial).
    pub fn nv_base(&self) -> usize {
        match self.base_kind {
            BaseKind::Planar => 3,
            BaseKind::Spatial => 6,
        }
    }

    /// Length of `q`.
    pub fn nq(&self) -> usize {
        self.nq_base() + self.n_joints()
    }

    /// Length of `v`.
    pub fn nv(&self) -> usize {
        self.nv_base() + self.n_joints()
    }

    /// Number of rows of end-effector Jacobians: 3 planar (`[vx, vy, ωz]`), 6 spatial (`[v; ω]`).
    pub fn task_dim(&self) -> usize {
        match self.base_kind {
            BaseKind::Planar => 3,
            BaseKind::Spatial => 6,
        }
    }

    /// The body index moved by joint coordinate `k`.
    pub fn joint_body(&self, k: usize) -> &Body {
        &self.bodies[self.dof_body[k]]
    }

    /// Names of the joint coordinates, in `q` order.
    pub fn joint_names(&self) -> Vec<String> {
        self.dof_body
            .iter()
            .map(|&b| self.bodies[b].name.clone())
            .collect()
    }

    /// Checks `q` (length, finiteness, unit quaternion within 1e-6) and returns an error naming
    /// `field` otherwise. Joint limits are not checked here (see [`Robot::check_limits`]).
    pub fn check_q(&self, field: &str, q: &[Real]) -> Result<()> {
        crate::error::ensure_len(field, self.nq(), q.len())?;
        ensure_finite(field, q)?;
        // Finite but huge values give meaningless results (an angle of 1e16 rad has no digit
        // left after the decimal point; products overflow): bounds in docs/decisions.md.
        let n_pos = if self.base_kind == BaseKind::Spatial {
            3
        } else {
            2
        };
        crate::error::ensure_magnitude(field, &q[..n_pos], MAX_POSITION_M, "base position, m")?;
        for (i, &x) in q.iter().enumerate().skip(n_pos) {
            if self.base_kind == BaseKind::Spatial && (3..7).contains(&i) {
                continue; // quaternion, checked below
            }
            if x.abs() > MAX_COORDINATE {
                return Err(Error::invalid(
                    format!("{field}[{i}]"),
                    x,
                    format!("an angle (rad) or joint offset (m) of magnitude at most {MAX_COORDINATE:e}"),
                ));
            }
        }
        if self.base_kind == BaseKind::Spatial {
            let n = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
            if (n - 1.0).abs() > 1e-6 {
                return Err(Error::invalid(
                    format!("{field}[3..7]"),
                    format!("[{}, {}, {}, {}] (norm {n})", q[3], q[4], q[5], q[6]),
                    "a unit quaternion [qx, qy, qz, qw] (norm within 1e-6 of 1)",
                ));
            }
        }
        Ok(())
    }

    /// Checks a velocity-sized vector (`v`, `a`, `tau` ...): length `nv` and finite.
    pub fn check_v(&self, field: &str, v: &[Real]) -> Result<()> {
        crate::error::ensure_len(field, self.nv(), v.len())?;
        ensure_finite(field, v)?;
        crate::error::ensure_magnitude(field, v, MAX_RATE, "rates, accelerations and forces")
    }

    /// Checks a joint-sized vector (`a_joints`, `tau`): length `n_joints` and finite.
    pub fn check_joint_vector(&self, field: &str, x: &[Real]) -> Result<()> {
        crate::error::ensure_len(field, self.n_joints(), x.len())?;
        ensure_finite(field, x)?;
        crate::error::ensure_magnitude(field, x, MAX_RATE, "rates, accelerations and forces")
    }

    /// Checks an optional end-effector wrench `[f; n]` (N, N m, inertial): finite, and for a planar
    /// robot inside the plane (f_z = n_x = n_y = 0), since those components cannot act on a
    /// planar model and dropping them silently would give a wrong answer.
    pub fn check_ee_wrench(&self, w: Option<&[Real; 6]>) -> Result<()> {
        let Some(w) = w else { return Ok(()) };
        ensure_finite("ee_wrench", w)?;
        crate::error::ensure_magnitude("ee_wrench", w, MAX_RATE, "forces N and moments N m")?;
        if self.base_kind == BaseKind::Planar {
            for (index, name) in [(2, "f_z"), (3, "n_x"), (4, "n_y")] {
                if w[index] != 0.0 {
                    return Err(Error::invalid(
                        format!("ee_wrench[{index}] ({name})"),
                        w[index],
                        "0 for a planar robot (only f_x, f_y and n_z act in the plane)",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The input checks shared by forward and inverse dynamics: `data` made for this robot,
    /// `q` and `v`, the joint vector (torques or accelerations, named `field`) and the optional
    /// EE wrench.
    pub fn check_dynamics_inputs(
        &self,
        data: &super::Data,
        q: &[Real],
        v: &[Real],
        (field, joints): (&str, &[Real]),
        ee_wrench: Option<&[Real; 6]>,
    ) -> Result<()> {
        self.check_data(data)?;
        self.check_q("q", q)?;
        self.check_v("v", v)?;
        self.check_joint_vector(field, joints)?;
        self.check_ee_wrench(ee_wrench)
    }

    /// Checks that `data` was made for this robot (same sizes), so a mixed-up workspace is an
    /// error instead of an out-of-bounds panic.
    pub fn check_data(&self, data: &super::Data) -> Result<()> {
        if data.body.len() == self.bodies.len()
            && data.h.nrows() == self.nv()
            && data.jstar.ncols() == self.n_joints()
        {
            Ok(())
        } else {
            Err(Error::invalid(
                "data",
                format!(
                    "a Data for {} bodies and nv = {}",
                    data.body.len(),
                    data.h.nrows()
                ),
                format!(
                    "Data::new(&robot) of this robot ({} bodies, nv = {})",
                    self.bodies.len(),
                    self.nv()
                ),
            ))
        }
    }

    /// Checks joint positions of `q` (length checked too) against the position limits.
    pub fn check_limits(&self, q: &[Real]) -> Result<()> {
        self.check_q("q", q)?;
        let nqb = self.nq_base();
        for (k, &b) in self.dof_body.iter().enumerate() {
            let body = &self.bodies[b];
            let value = q[nqb + k];
            let [min, max] = body.position_limits;
            if value < min || value > max {
                return Err(Error::JointOutOfLimits {
                    joint: body.name.clone(),
                    value,
                    min,
                    max,
                });
            }
        }
        Ok(())
    }
}

/// Smallest and largest body mass accepted (kg); why in docs/decisions.md ("Physical bounds of
/// robot files").
pub const MASS_RANGE_KG: [Real; 2] = [1e-6, 1e9];
/// Largest ratio of the heaviest to the lightest body: beyond it H loses every digit.
pub const MAX_MASS_RATIO: Real = 1e9;
/// Largest offset (joint placement, centre of mass, end effector, shape centre), m.
pub const MAX_OFFSET_M: Real = 1e4;
/// Allowed radius of gyration `sqrt(I / m)` of every principal moment, m.
pub const GYRATION_RANGE_M: [Real; 2] = [1e-6, 1e4];

fn check_mass(link: &str, field: &str, m: Real) -> Result<()> {
    if m.is_finite() && m > 0.0 && !(MASS_RANGE_KG[0]..=MASS_RANGE_KG[1]).contains(&m) {
        return Err(Error::invalid(
            field,
            m,
            format!(
                "a mass (of `{link}`) from {:e} to {:e} kg",
                MASS_RANGE_KG[0], MASS_RANGE_KG[1]
            ),
        ));
    }
    if m.is_finite() && m > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidMass {
            link: link.to_string(),
            field: field.to_string(),
            value: m,
        })
    }
}

/// Symmetric (to 1e-9 relative), positive definite, principal moments obeying the triangle
/// inequality (to 1e-9 relative: a slender rod or a flat plate sits exactly on the boundary).
fn check_inertia(link: &str, field: &str, rows: &[[Real; 3]; 3], mass: Real) -> Result<Matrix3> {
    let flat: Vec<Real> = rows.iter().flatten().copied().collect();
    let fail = |reason: String| Error::InvalidInertia {
        link: link.to_string(),
        field: field.to_string(),
        reason,
        value: format!("{rows:?}"),
    };
    if let Some(i) = flat.iter().position(|v| !v.is_finite()) {
        return Err(fail(format!("entry {i} is not finite")));
    }
    let m = Matrix3::new(
        rows[0][0], rows[0][1], rows[0][2], rows[1][0], rows[1][1], rows[1][2], rows[2][0],
        rows[2][1], rows[2][2],
    );
    let scale = m.abs().max().max(Real::MIN_POSITIVE);
    if (m - m.transpose()).abs().max() > 1e-9 * scale {
        return Err(fail("not symmetric".to_string()));
    }
    let sym = (m + m.transpose()) * 0.5;
    let eig = sym.symmetric_eigenvalues();
    let mut p = [eig[0], eig[1], eig[2]];
    p.sort_by(|a, b| a.total_cmp(b));
    if p[0] <= 1e-12 * scale {
        return Err(fail(format!(
            "not positive definite (principal moments {p:?})"
        )));
    }
    let (lo, hi) = (
        mass * GYRATION_RANGE_M[0].powi(2),
        mass * GYRATION_RANGE_M[1].powi(2),
    );
    if p[0] < lo || p[2] > hi {
        return Err(fail(format!(
            "principal moments {p:?} give radii of gyration sqrt(I/m) outside {:e} to {:e} m for a mass of {mass} kg (allowed moments {lo:e} to {hi:e} kg m^2)",
            GYRATION_RANGE_M[0], GYRATION_RANGE_M[1]
        )));
    }
    if p[0] + p[1] < p[2] * (1.0 - 1e-9) {
        return Err(fail(format!(
            "principal moments {p:?} violate the triangle inequality ({} + {} < {})",
            p[0], p[1], p[2]
        )));
    }
    Ok(sym)
}

/// Finite offsets of at most [`MAX_OFFSET_M`] per coordinate.
fn check_offset(field: &str, xyz: &[Real; 3]) -> Result<()> {
    ensure_finite(field, xyz)?;
    crate::error::ensure_magnitude(field, xyz, MAX_OFFSET_M, "an offset in m")
}

fn shape(spec: Option<&ShapeSpec>, field: &str) -> Result<Option<Shape>> {
    let Some(s) = spec else { return Ok(None) };
    check_offset(&format!("{field}.xyz_m"), &s.xyz_m)?;
    let center = Vector3::new(s.xyz_m[0], s.xyz_m[1], s.xyz_m[2]);
    let positive = |name: &str, v: Option<Real>| -> Result<Real> {
        match v {
            Some(x) if x.is_finite() && x > 0.0 => Ok(x),
            Some(x) => Err(Error::invalid(format!("{field}.{name}"), x, "> 0")),
            None => Err(Error::invalid(
                format!("{field}.{name}"),
                "<missing>",
                "> 0",
            )),
        }
    };
    match s.kind.as_str() {
        "box" => {
            let size = s.size_m.ok_or_else(|| {
                Error::invalid(format!("{field}.size_m"), "<missing>", "[x, y, z] > 0")
            })?;
            for (i, x) in size.iter().enumerate() {
                if !(x.is_finite() && *x > 0.0) {
                    return Err(Error::invalid(format!("{field}.size_m[{i}]"), x, "> 0"));
                }
            }
            Ok(Some(Shape::Box {
                size: Vector3::new(size[0], size[1], size[2]),
                center,
            }))
        }
        "capsule" => Ok(Some(Shape::Capsule {
            radius: positive("radius_m", s.radius_m)?,
            length: positive("length_m", s.length_m)?,
            center,
        })),
        other => Err(Error::invalid(
            format!("{field}.kind"),
            other,
            "box, capsule",
        )),
    }
}

/// A planar robot must keep every joint motion in the inertial x–y plane: placements rotate only
/// about z and have no z offset, revolute axes are ±z, prismatic axes lie in the plane.
fn check_planar(
    bodies: &[Body],
    prefix: &dyn Fn(usize) -> String,
    placement_field: &dyn Fn(usize) -> String,
) -> Result<()> {
    for (k, b) in bodies.iter().enumerate().skip(1) {
        let p = prefix(k - 1);
        let r = &b.placement.rot;
        if (r[(2, 2)] - 1.0).abs() > 1e-12 || b.placement.pos.z.abs() > 1e-12 {
            return Err(Error::invalid(
                placement_field(k - 1),
                format!(
                    "xyz {:?}, rotation {:?}",
                    b.placement.pos.as_slice(),
                    r.as_slice()
                ),
                "a planar robot: joint frames rotated about z only, with z offset 0",
            ));
        }
        let ok = match b.kind {
            JointKind::Revolute => b.axis.x.abs() < 1e-12 && b.axis.y.abs() < 1e-12,
            JointKind::Prismatic => b.axis.z.abs() < 1e-12,
            JointKind::Fixed => true,
        };
        if !ok {
            return Err(Error::invalid(
                format!("{p}.axis"),
                format!("{:?}", b.axis.as_slice()),
                "a planar robot: revolute axes [0, 0, ±1], prismatic axes in the x–y plane",
            ));
        }
    }
    Ok(())
}
