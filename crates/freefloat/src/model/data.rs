//! The reusable workspace of the algorithms. Every buffer is sized once from the [`Robot`]; the
//! algorithms only overwrite them, so nothing is allocated per call.

use super::dh::Placement;
use super::robot::Robot;
use super::spatial::{Force, Inertia, Motion};
use crate::math::{DMatrix, DVector, Matrix3, Vector3};

/// Workspace and outputs of the algorithms for one [`Robot`]. Fields are valid after the
/// algorithm that documents them has run (e.g. `h` after [`crate::model::crba`]).
#[derive(Debug, Clone)]
pub struct Data {
    /// World (inertial-frame) placement of every body frame (after kinematics).
    pub body: Vec<Placement>,
    /// Centre of mass of every body, inertial frame, m.
    pub com: Vec<Vector3>,
    /// Inertia of every body about its centre of mass, inertial axes, kg m².
    pub inertia_c: Vec<Matrix3>,
    /// Spatial inertia of every body about the reference point `origin` (inertial axes).
    pub inertia_o: Vec<Inertia>,
    /// Motion subspace of every velocity coordinate (base first, then joints), at `origin`,
    /// inertial axes.
    pub s: Vec<Motion>,
    /// The reference point of every spatial quantity (`s`, `inertia_o`, `composite`, `vel`,
    /// `acc`, `force`): the base frame origin at the last kinematics, inertial frame, m. Computing
    /// about the base instead of the inertial origin keeps the dynamics independent of where the
    /// robot is (no `m c × c` terms of 1e16 cancelling at base positions of 1e8 m).
    pub origin: Vector3,
    /// `com` minus `origin`, computed along the chain from the base (not by subtraction), m.
    pub com_local: Vec<Vector3>,
    /// `ee.pos` minus `origin`, computed along the chain from the base, m.
    pub ee_local: Vector3,
    /// `com_system` minus `origin`, m.
    pub com_system_local: Vector3,
    /// End-effector frame in the inertial frame.
    pub ee: Placement,
    /// System centre of mass, inertial frame, m.
    pub com_system: Vector3,
    /// Composite inertia of the subtree of every body (CRBA).
    pub composite: Vec<Inertia>,
    /// Twist of every body (velocity pass / RNEA).
    pub vel: Vec<Motion>,
    /// Spatial acceleration of every body (RNEA).
    pub acc: Vec<Motion>,
    /// Net wrench transmitted by every body's joint (RNEA).
    pub force: Vec<Force>,
    /// Joint-space mass matrix H (nv × nv), base block first (CRBA).
    pub h: DMatrix,
    /// Generalized forces of the last RNEA call (nv).
    pub tau: DVector,
    /// Nonlinear effects C(q, v) v (nv).
    pub nle: DVector,
    /// End-effector Jacobian (6 × nv): rows `[v_ee; ω_ee]` in the inertial frame, v_ee of the EE point.
    pub jac: DMatrix,
    /// Time derivative of `jac` (6 × nv).
    pub jac_dot: DMatrix,
    /// Generalized Jacobian J* (task_dim × n_joints).
    pub jstar: DMatrix,
    /// Generalized inertia H* (n_joints × n_joints).
    pub hstar: DMatrix,
    /// `H_b⁻¹ H_bm` (nv_base × n_joints); the base reaction map is its negative.
    pub base_map: DMatrix,
    /// Cholesky factor workspace of H_b (nv_base × nv_base).
    pub hb_factor: DMatrix,
    /// Cholesky factor workspace of H (nv × nv).
    pub h_factor: DMatrix,
    /// Accelerations (nv) of the last forward or inverse dynamics call.
    pub a: DVector,
    /// Joint torques (n_joints) of the last inverse dynamics call.
    pub tau_joints: DVector,
    /// Scratch vector (nv).
    pub scratch: DVector,
}

impl Data {
    /// Allocates every buffer for `robot`.
    pub fn new(robot: &Robot) -> Data {
        let nb = robot.bodies.len();
        let nv = robot.nv();
        let nvb = robot.nv_base();
        let n = robot.n_joints();
        Data {
            body: vec![Placement::identity(); nb],
            com: vec![Vector3::zeros(); nb],
            inertia_c: vec![Matrix3::zeros(); nb],
            inertia_o: vec![Inertia::default(); nb],
            s: vec![Motion::zero(); nv],
            origin: Vector3::zeros(),
            com_local: vec![Vector3::zeros(); nb],
            ee_local: Vector3::zeros(),
            com_system_local: Vector3::zeros(),
            ee: Placement::identity(),
            com_system: Vector3::zeros(),
            composite: vec![Inertia::default(); nb],
            vel: vec![Motion::zero(); nb],
            acc: vec![Motion::zero(); nb],
            force: vec![Force::default(); nb],
            h: DMatrix::zeros(nv, nv),
            tau: DVector::zeros(nv),
            nle: DVector::zeros(nv),
            jac: DMatrix::zeros(6, nv),
            jac_dot: DMatrix::zeros(6, nv),
            jstar: DMatrix::zeros(robot.task_dim(), n),
            hstar: DMatrix::zeros(n, n),
            base_map: DMatrix::zeros(nvb, n),
            hb_factor: DMatrix::zeros(nvb, nvb),
            h_factor: DMatrix::zeros(nv, nv),
            a: DVector::zeros(nv),
            tau_joints: DVector::zeros(n),
            scratch: DVector::zeros(nv),
        }
    }
}

/// Rows of the 6-row end-effector Jacobian kept for the task of a robot: planar `[vx, vy, ωz]`.
pub(crate) fn task_rows(robot: &Robot) -> &'static [usize] {
    match robot.base_kind {
        super::robot::BaseKind::Planar => &[0, 1, 5],
        super::robot::BaseKind::Spatial => &[0, 1, 2, 3, 4, 5],
    }
}
