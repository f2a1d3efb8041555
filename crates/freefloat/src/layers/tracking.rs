//! Free-floating tracking: joint waypoints that put the end effector on the planned
//! inertial-frame waypoints given the base pose that the motion so far has produced.
//!
//! At zero momentum the base motion is geometric: `dθ0/ds = r(q) · dq/ds` depends on the joint
//! path, not on its timing, so tracking works on the arc length `s` of the end-effector path.
//! Waypoints `p_j` are spaced uniformly along the path; each gets an end-effector orientation
//! (interpolated between the canonical orientations of the path vertices) and the path's elbow
//! branch. The joint path is the natural cubic spline through the joint waypoints `q_j`
//! ([`CubicSpline`]).
//!
//! - **momentum** (the paper's method, no Jacobian inverse): start with the inverse kinematics at
//!   the start attitude; then repeat: integrate the zero-momentum base motion along the current
//!   joint spline (`reduced_kinematics`, RK4), measure the end-effector error at every waypoint
//!   with the base pose so obtained, and re-solve the analytic IK of every waypoint at that base
//!   pose; stop when every error is ≤ the tolerance. Where these passes fail, passes that hold
//!   each waypoint's chart coordinate and a marching first pass (`momentum_passes.rs`),
//!   then other orientation profiles along the same path (`PROFILE_BENDS`).
//! - **resolved_rate** (classical baseline): step along the waypoints with
//!   `Δq = J*⁺ e` — with the pose task (default) the whole generalized Jacobian and
//!   `e = (p_j − ee, φ_j − φ)`, the planned orientation repaired like the momentum method's where
//!   it has no clear configuration; with the position task its position rows and `e = p_j − ee`
//!   (minimum norm) — and `Δθ0 = ∫ r(q) · dq` along the step, iterating at each waypoint until
//!   the error is ≤ tolerance / 10; the
//!   errors reported are then measured, like for the momentum method, after integrating the base
//!   along the resulting joint spline.
//!
//! The base position always follows from the fixed system centre of mass.
//!
//! Arms of other lengths than 3 joints: with more joints the pose step is the minimum-norm one
//! `J*ᵀ (J* J*ᵀ)⁻¹ e` and the IK follows the self-motion from the previous waypoint; a 2-joint
//! arm's orientation is not free, so it tracks the position only (the resolved-rate pose task
//! becomes the position task, the momentum method keeps the orientation its IK gives).

use super::arm_checker::MAX_JOINT_STEP;
use super::excursion_waypoints::{at_parameter, ExcursionTracker};
use super::joint_vec::Joints;
use super::kinematic::{full_q, KinematicLayer};
use super::momentum_passes::{errors, integrate_base, momentum_tracking, Chosen, Solved, Solvers, Waypoints};
use super::planar_arm::wrap;
use crate::error::{Error, Result};
use crate::math::{Matrix3, Point2, Real, Vector3};
use crate::trajectory::interpolation::CubicSpline;

/// The tracking method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrackingMethod {
    /// Base integration + IK correction (no Jacobian inverse).
    Momentum,
    /// Resolved-rate with the pseudo-inverse of J* (baseline).
    ResolvedRate,
}

/// What the resolved-rate baseline tracks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ResolvedRateTask {
    /// The end-effector pose: position and the planned orientation, `Δq = J*⁺ [e_p; e_φ]` with
    /// the whole generalized Jacobian (the usual generalized-Jacobian resolved rate).
    Pose,
    /// The end-effector position only, `Δq = J_p*⁺ e_p` (minimum-norm joint motion, the
    /// orientation left free; it ignores the links' obstacles, docs/decisions.md).
    Position,
}

/// Options of the tracking layer.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackingOptions {
    /// Method.
    pub method: TrackingMethod,
    /// Largest end-effector error allowed at a waypoint (m).
    pub tolerance_m: Real,
    /// Spacing of the waypoints along the end-effector path (m).
    pub waypoint_spacing_m: Real,
    /// Largest number of correction passes (momentum) or steps per waypoint (resolved rate).
    pub max_iterations: usize,
    /// Radius (m) of the arcs that round the corners of the planned end-effector path before
    /// tracking (0 = keep the corners; [`round_corners`](crate::planning::round_corners));
    /// `None`: the pipeline's default, 0 without the dynamic layers and
    /// [`DYNAMIC_CORNER_RADIUS_M`](crate::capture::DYNAMIC_CORNER_RADIUS_M) with them.
    pub corner_radius_m: Option<Real>,
    /// The resolved-rate baseline's task (ignored by the momentum method).
    pub resolved_rate_task: ResolvedRateTask,
}

impl Default for TrackingOptions {
    /// Momentum method, 0.1 mm, waypoints every 2 cm, at most 50 passes, corner radius by policy.
    fn default() -> Self {
        TrackingOptions {
            method: TrackingMethod::Momentum,
            tolerance_m: 1e-4,
            waypoint_spacing_m: 0.02,
            max_iterations: 50,
            corner_radius_m: None,
            resolved_rate_task: ResolvedRateTask::Pose,
        }
    }
}

impl TrackingOptions {
    /// Checks the ranges; errors name `tracking.<field>`.
    pub fn validate(&self) -> Result<()> {
        if !(self.tolerance_m.is_finite() && self.tolerance_m > 0.0) {
            return Err(Error::invalid(
                "tracking.tolerance_m",
                self.tolerance_m,
                "a finite distance > 0 m",
            ));
        }
        if !(self.waypoint_spacing_m.is_finite()
            && self.waypoint_spacing_m >= 1e-4
            && self.waypoint_spacing_m <= 1.0)
        {
            return Err(Error::invalid(
                "tracking.waypoint_spacing_m",
                self.waypoint_spacing_m,
                "a spacing in [0.0001, 1] m",
            ));
        }
        if !(1..=10_000).contains(&self.max_iterations) {
            return Err(Error::invalid(
                "tracking.max_iterations",
                self.max_iterations,
                "an integer in [1, 10000]",
            ));
        }
        if let Some(r) = self
            .corner_radius_m
            .filter(|r| !(r.is_finite() && (0.0..=10.0).contains(r)))
        {
            return Err(Error::invalid(
                "tracking.corner_radius_m",
                r,
                "a radius in [0, 10] m (0 = keep the corners)",
            ));
        }
        Ok(())
    }
}

/// The tracked joint path.
#[derive(Debug, Clone)]
pub struct Tracked {
    /// Arc length of each waypoint (m), uniform.
    pub s: Vec<Real>,
    /// Planned end-effector waypoints (m, inertial).
    pub targets: Vec<Point2>,
    /// End-effector orientation asked at each waypoint (rad).
    pub phi: Vec<Real>,
    /// Joint angles at each waypoint (rad).
    pub joints: Vec<Joints>,
    /// Base attitude at each waypoint from the base integration (rad).
    pub theta0: Vec<Real>,
    /// `dθ0/ds` at each waypoint (rad/m).
    pub dtheta0_ds: Vec<Real>,
    /// End-effector error at each waypoint with the integrated base pose (m).
    pub ee_error: Vec<Real>,
    /// The joint spline in s.
    pub spline: CubicSpline,
    /// Correction passes made.
    pub iterations: usize,
    /// True when every waypoint error is within the tolerance.
    pub converged: bool,
}

impl Tracked {
    /// Full configuration `[x0, y0, θ0, q]` at waypoint j (base position from the centre of mass).
    pub fn q_full(&self, layer: &KinematicLayer, j: usize) -> Vec<Real> {
        let pose = layer
            .arm
            .pose_com(&layer.com, self.theta0[j], &self.joints[j]);
        full_q(&pose, &self.joints[j])
    }
}

/// Uniform waypoints along the polyline `path` (m) at most `spacing` (m) apart, with the
/// orientation interpolated linearly (shortest way) between the vertex orientations `phis`.
pub fn waypoints(
    path: &[Point2],
    phis: &[Real],
    spacing: Real,
) -> (Vec<Real>, Vec<Point2>, Vec<Real>) {
    let l = super::excursion_waypoints::layout(path, phis, &[], spacing);
    (l.s, l.targets, l.phi)
}

/// Largest joint change of one resolved-rate step (rad).
const MAX_NEWTON_STEP_RAD: Real = 0.2;

/// `Δq = J*⁺ [e_x, e_y, e_φ]`: the generalized Jacobian of the whole planar end-effector twist
/// (square for the 3-joint arm, so its pseudo-inverse is its inverse; with more joints the
/// minimum-norm step `J*ᵀ (J* J*ᵀ)⁻¹ e`); `None` where singular.
fn pose_step<R: AsRef<[Real]>>(rows: &[R; 3], e: [Real; 3]) -> Option<Joints> {
    let n = rows[0].as_ref().len();
    let at = |r: usize, c: usize| rows[r].as_ref()[c];
    let e = Vector3::new(e[0], e[1], e[2]);
    if n == 3 {
        let j = Matrix3::from_fn(at);
        let scale: Real = (0..3).map(|r| j.row(r).norm()).product();
        let det = j.determinant();
        // NaN (a non-finite Jacobian) counts as singular too.
        if det.is_nan() || det.abs() <= 1e-12 * scale {
            return None;
        }
        let dq = j.lu().solve(&e)?;
        return Some(Joints::from_slice(dq.as_slice()));
    }
    let jjt = Matrix3::from_fn(|a, b| (0..n).map(|c| at(a, c) * at(b, c)).sum());
    let scale: Real = (0..3).map(|r| jjt[(r, r)]).product();
    let det = jjt.determinant();
    if det.is_nan() || det.abs() <= 1e-24 * scale {
        return None;
    }
    let y = jjt.lu().solve(&e)?;
    Some(Joints::from_fn(n, |c| {
        (0..3).map(|r| at(r, c) * y[r]).sum()
    }))
}

/// `Δq = J_pᵀ (J_p J_pᵀ)⁻¹ e` with the position rows `J_p` of J*: the minimum-norm joint step,
/// the orientation left free; `None` where singular.
fn min_norm_position_step<R: AsRef<[Real]>>(rows: &[R; 3], e: [Real; 2]) -> Option<Joints> {
    let rows: [&[Real]; 3] = std::array::from_fn(|r| rows[r].as_ref());
    let n = rows[0].len();
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for i in 0..n {
        a += rows[0][i] * rows[0][i];
        b += rows[0][i] * rows[1][i];
        c += rows[1][i] * rows[1][i];
    }
    let det = a * c - b * b;
    if det.abs() < 1e-14 {
        return None;
    }
    let y = [(c * e[0] - b * e[1]) / det, (a * e[1] - b * e[0]) / det];
    Some(Joints::from_fn(n, |i| {
        rows[0][i] * y[0] + rows[1][i] * y[1]
    }))
}

/// How a vertex of a tracked path fixes the arm's redundancy: its elbow branch and, for a
/// vertex at an end of a segment that switches branch, its elbow coordinates `(γ, side)`
/// ([`super::elbow_chart`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VertexChart {
    /// Elbow branch (±1).
    pub branch: Real,
    /// Elbow angle γ (rad) and wrist side (±1) of the vertex's planned configuration.
    pub elbow: Option<(Real, Real)>,
    /// Base attitude (rad) the vertex was planned at (the first guess of an elbow-chart
    /// waypoint's attitude, whose configuration has no orientation to repair at another one).
    pub theta0: Real,
    /// A 2-joint arm reaches this vertex on the previous vertex's branch and switches here
    /// ([`super::branch_excursion`]); otherwise a switch is at the start of the segment.
    pub switch_on_arrival: bool,
}

/// Charts for the vertices of `path` from those of a planned path (`planned`, `charts`): a
/// vertex of the planned path keeps its chart, any other (a refining stage moved or added it)
/// takes the chart of the nearest planned vertex.
pub fn charts_like(path: &[Point2], planned: &[Point2], charts: &[VertexChart]) -> Vec<VertexChart> {
    path.iter()
        .map(|p| {
            planned
                .iter()
                .zip(charts)
                .min_by(|(a, _), (b, _)| (*a - p).norm().total_cmp(&(*b - p).norm()))
                .map(|(_, c)| *c)
                .unwrap_or(VertexChart {
                    branch: 1.0,
                    elbow: None,
                    theta0: 0.0,
                    switch_on_arrival: false,
                })
        })
        .collect()
}

/// The distance (m) every body keeps at a tracking waypoint: `preferred_m` wherever a clear,
/// continuous configuration has it, else at least `least_m` (for the capture pipeline d_safe + δ
/// and d_safe: the tree kept d_safe + margin + δ at its predicted attitudes, the tracked attitude
/// can differ by more than the margin covers, and the final exact check holds every sample to
/// d_safe whatever tracking kept).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaypointClearance {
    /// Distance kept wherever a clear, continuous configuration has it (m).
    pub preferred_m: Real,
    /// Distance kept at every waypoint (m).
    pub least_m: Real,
}

/// The chart of one waypoint: the orientation (planned φ, repaired) on a branch, the elbow
/// angle interpolated along a segment that switches branch (3 joints), or the fraction of the
/// branch excursion at the start or end of a segment (2 joints).
#[derive(Debug, Clone, Copy)]
enum WaypointChart {
    Orientation,
    Elbow(Real, Real),
    Excursion(usize, Real),
}

/// Most waypoints of a tracked path (bounds the allocation of a branch switch's fine spacing).
const MAX_WAYPOINTS: usize = 20_000;

/// Finest waypoint spacing (m) a branch-switching segment may ask for.
const MIN_SWITCH_SPACING_M: Real = 1e-3;

/// Tracks the end-effector `path` (vertices, m, inertial; the first is the start end-effector
/// position) from the start joints `q_start` and attitude `theta_start`, with vertex
/// orientations `phis` (rad) and elbow `branch`; bodies keep `clear_threshold` (m) when given,
/// and the last waypoint's orientation stays in `final_orientations` (rad) when given. `Err` only for bad input; an unreachable
/// waypoint or a non-converged correction is reported by `converged = false`.
#[allow(clippy::too_many_arguments)]
pub fn track(
    layer: &KinematicLayer,
    path: &[Point2],
    phis: &[Real],
    branch: Real,
    q_start: &[Real],
    theta_start: Real,
    clear_threshold: Option<Real>,
    final_orientations: Option<[Real; 2]>,
    options: &TrackingOptions,
) -> Result<Option<Tracked>> {
    let charts = vec![
        VertexChart {
            branch,
            elbow: None,
            theta0: theta_start,
            switch_on_arrival: false,
        };
        path.len()
    ];
    track_vertices(
        layer,
        path,
        phis,
        &charts,
        q_start,
        theta_start,
        clear_threshold.map(|t| WaypointClearance {
            preferred_m: t,
            least_m: t,
        }),
        final_orientations,
        options,
    )
}

/// [`track`] with a chart per vertex: a segment whose two vertices are on different branches
/// (both with elbow coordinates) is tracked in the elbow chart, γ linear in arc length along
/// it, so the path switches branch there; the waypoints are then spaced finely enough that γ
/// moves at most [`super::arm_checker::MAX_ELBOW_STEP`] between two of them (at least
/// 1 mm apart). Other segments keep the orientation chart on their branch. Bodies keep
/// `clearance` at every waypoint when given (the preferred distance where a configuration has
/// it, [`WaypointClearance`]). Where the momentum method does not converge on the planned
/// orientation profile, the profiles of `PROFILE_BENDS` are tried in order (the first that
/// converges is the tracking; none: the planned profile's result).
#[allow(clippy::too_many_arguments)]
pub fn track_vertices(
    layer: &KinematicLayer,
    path: &[Point2],
    phis: &[Real],
    vertices: &[VertexChart],
    q_start: &[Real],
    theta_start: Real,
    clearance: Option<WaypointClearance>,
    final_orientations: Option<[Real; 2]>,
    options: &TrackingOptions,
) -> Result<Option<Tracked>> {
    let track = |bend: [Real; 2]| {
        track_bent(
            layer,
            path,
            phis,
            vertices,
            q_start,
            theta_start,
            clearance,
            final_orientations,
            options,
            bend,
        )
    };
    let planned = track([0.0, 0.0])?;
    if planned.as_ref().is_some_and(|t| t.converged)
        || options.method != TrackingMethod::Momentum
        || !layer.arm.orientation_is_free()
    {
        return Ok(planned);
    }
    for bend in PROFILE_BENDS {
        let bent = track(bend)?;
        if bent.as_ref().is_some_and(|t| t.converged) {
            return Ok(bent);
        }
    }
    Ok(planned)
}

/// Orientation profiles the momentum method tries, in order, where the planned one cannot be
/// tracked: `[a, b]` adds `a sin(π u) + b u` (rad) to the orientation asked at the waypoint at
/// arc-length fraction `u` (a bump keeps both end orientations, a ramp turns the last one).
/// Why: the base attitude a motion produces depends on the whole joint path (angular momentum
/// is not integrable), so the tracked attitude near the grasp can differ from the tree's
/// prediction by more than the checker's margin, and no orientation near the planned one is
/// clear there (generated 4-joint problems 0011 and 0020 of seed 0: 0.047 m of the 0.05 m
/// d_safe at best, at 0.15 rad of attitude). Another orientation profile along the same
/// end-effector path moves the joints another way and the base with them; the path, its
/// clearance checks and the final exact check are unchanged.
const PROFILE_BENDS: [[Real; 2]; 8] = [
    [0.3, 0.0],
    [-0.3, 0.0],
    [0.0, 0.3],
    [0.0, -0.3],
    [0.6, 0.0],
    [-0.6, 0.0],
    [1.0, 0.0],
    [-1.0, 0.0],
];

/// [`track_vertices`] with the orientation profile bent by `bend` ([`PROFILE_BENDS`]).
#[allow(clippy::too_many_arguments)]
fn track_bent(
    layer: &KinematicLayer,
    path: &[Point2],
    phis: &[Real],
    vertices: &[VertexChart],
    q_start: &[Real],
    theta_start: Real,
    clearance: Option<WaypointClearance>,
    final_orientations: Option<[Real; 2]>,
    options: &TrackingOptions,
    bend: [Real; 2],
) -> Result<Option<Tracked>> {
    options.validate()?;
    if path.len() < 2 || phis.len() != path.len() || vertices.len() != path.len() {
        return Err(Error::invalid(
            "tracking path",
            format!(
                "{} vertices, {} orientations, {} charts",
                path.len(),
                phis.len(),
                vertices.len()
            ),
            "at least 2 vertices, one orientation and one chart per vertex",
        ));
    }
    let seg: Vec<Real> = path.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let switch: Vec<Option<((Real, Real), (Real, Real))>> = vertices
        .windows(2)
        .map(|w| match (w[0].elbow, w[1].elbow) {
            (Some(ea), Some(eb)) if w[0].branch != w[1].branch && ea.1 == eb.1 => Some((ea, eb)),
            _ => None,
        })
        .collect();
    let mut spacing = options.waypoint_spacing_m;
    for (k, sw) in switch.iter().enumerate() {
        if let Some(((ga, _), (gb, _))) = sw {
            let pieces = ((gb - ga).abs() / super::arm_checker::MAX_ELBOW_STEP).ceil();
            if pieces > 0.0 {
                spacing = spacing.min((seg[k] / pieces).max(MIN_SWITCH_SPACING_M));
            }
        }
    }
    // A 2-joint arm switches branch by an excursion at the start or the end of the segment
    // ([`super::branch_excursion`]); its waypoints are spaced so that ψ and γ move at most
    // MAX_ELBOW_STEP between two.
    let Some(excursions) = super::excursion_waypoints::plan(layer, path, vertices) else {
        return Ok(None);
    };
    for e in excursions.iter().flatten() {
        spacing = spacing.min((e.length / e.pieces as Real).max(MIN_SWITCH_SPACING_M));
    }
    let total: Real =
        seg.iter().sum::<Real>() + excursions.iter().flatten().map(|e| e.length).sum::<Real>();
    if total / spacing > MAX_WAYPOINTS as Real {
        return Ok(None);
    }
    let layout = super::excursion_waypoints::layout(path, phis, &excursions, spacing);
    let (s, targets, mut phi) = (layout.s.clone(), layout.targets.clone(), layout.phi.clone());
    let k = s.len();
    if bend != [0.0, 0.0] {
        let total = s[k - 1];
        for j in 1..k {
            let u = s[j] / total;
            phi[j] += bend[0] * (std::f64::consts::PI * u).sin() + bend[1] * u;
        }
    }
    // Each waypoint's chart and branch: the segment it lies on (the last waypoint is the last
    // vertex, in its orientation chart; after an excursion, the segment's end vertex's branch,
    // before one its start vertex's).
    let mut charts = Vec::with_capacity(k);
    let mut branches = Vec::with_capacity(k);
    // First guess of the attitude at each waypoint: the start's (the orientation chart repairs
    // the orientation where it is wrong); on a path that switches branch the planned one,
    // interpolated between the vertices (an elbow-chart or excursion configuration has no
    // orientation to repair, and neighbouring waypoints must be guessed at the same attitudes
    // to be continuous).
    let switching =
        switch.iter().any(Option::is_some) || excursions.iter().any(Option::is_some);
    let mut planned = vec![theta_start; k];
    for (j, place) in layout.place.iter().enumerate() {
        let (seg_k, u) = (place.segment, place.u);
        match (place.excursion, switch[seg_k]) {
            (Some(v), _) => {
                charts.push(WaypointChart::Excursion(seg_k, v));
                branches.push(vertices[seg_k + 1].branch);
            }
            (None, Some(((ga, side), (gb, _)))) if j + 1 < k => {
                let g = ga + u * (gb - ga);
                charts.push(WaypointChart::Elbow(g, side));
                branches.push(if g >= 0.0 { 1.0 } else { -1.0 });
            }
            _ => {
                charts.push(WaypointChart::Orientation);
                let v = if j + 1 == k {
                    vertices[vertices.len() - 1]
                } else if excursions[seg_k].is_some_and(|e| !e.at_end) {
                    vertices[seg_k + 1]
                } else {
                    vertices[seg_k]
                };
                branches.push(v.branch);
            }
        }
        if j > 0 {
            let (ta, tb) = (vertices[seg_k].theta0, vertices[seg_k + 1].theta0);
            planned[j] = ta + u * (tb - ta);
        }
    }
    let theta_guess = if switching {
        planned.clone()
    } else {
        vec![theta_start; k]
    };
    let n = layer.n_joints();
    // A 2-joint arm's orientation is not free: every offset gives the same configuration.
    let offsets = if layer.arm.orientation_is_free() {
        72
    } else {
        0
    };
    let continuous =
        |q: &Joints, reference: &[Real]| (0..n).all(|i| (q[i] - reference[i]).abs() <= MAX_JOINT_STEP);
    // The last waypoint keeps the allowed approach orientations.
    let approach_ok = |j: usize, phi_c: Real| {
        j + 1 < k
            || final_orientations.is_none_or(|[lo, hi]| {
                lo + (phi_c - lo).rem_euclid(std::f64::consts::TAU) <= hi
            })
    };
    // The configuration of waypoint j at elbow coordinates (γ, side), if reachable, clear and
    // continuous.
    let elbow_at = |j: usize,
                    gamma: Real,
                    side: Real,
                    theta: Real,
                    reference: &[Real],
                    clear_threshold: Option<Real>|
     -> Option<Solved> {
        let c = layer.configuration_elbow(&targets[j], gamma, side, theta, reference)?;
        let clear = clear_threshold.is_none_or(|t| layer.is_clear(&c.pose, t));
        (clear && continuous(&c.q, reference) && approach_ok(j, c.phi)).then_some(Solved {
            phi: c.phi,
            q: c.q,
            chosen: Chosen::Elbow(gamma, side),
        })
    };
    // The configuration of waypoint j at attitude θ0: the planned orientation if it is reachable
    // (and clear), else the nearest orientation that is, searched in 2.5° steps up to ±90°
    // (the orientation is the arm's redundancy; the planned one assumed a predicted attitude).
    let solve_with = |j: usize,
                      phi_j: Real,
                      theta: Real,
                      reference: &[Real],
                      clear_threshold: Option<Real>|
     -> Option<Solved> {
            let branch = branches[j];
            // The elbow chart around γ (0.02 rad steps up to ±0.4 rad), same wrist side: the
            // first configuration that is reachable, clear and continuous.
            let elbow_near = |gamma: Real, side: Real| -> Option<Solved> {
                (0..=40).find_map(|m| {
                    let off = if m % 2 == 1 { (m / 2 + 1) as Real } else { -((m / 2) as Real) };
                    elbow_at(j, gamma + 0.02 * off, side, theta, reference, clear_threshold)
                })
            };
            // Last resort where the chart of the waypoint has nothing: the arm's shape kept from
            // the previous waypoint (its elbow coordinates), so the joint path stays continuous.
            let from_reference = || {
                let (g, side) = super::elbow_chart::elbow_of(&layer.arm, reference)?;
                elbow_near(g, side)
            };
            if let WaypointChart::Elbow(gamma, side) = charts[j] {
                // The planned γ, else the nearest that is reachable and clear at this attitude
                // (the switch moves a little along the segment).
                return elbow_near(gamma, side).or_else(from_reference);
            }
            let step = 2.5_f64.to_radians();
            for m in 0..=offsets {
                let off = if m % 2 == 1 {
                    (m / 2 + 1) as Real
                } else {
                    -((m / 2) as Real)
                } * step;
                if let Some(c) = layer.configuration_clear(
                    &targets[j],
                    phi_j + off,
                    branch,
                    theta,
                    reference,
                    clear_threshold,
                ) {
                    let phi_c = if offsets == 0 { c.phi } else { phi_j + off };
                    // The last waypoint keeps the allowed approach orientations.
                    if continuous(&c.q, reference) && approach_ok(j, phi_c) {
                        return Some(Solved {
                            phi: phi_c,
                            q: c.q,
                            chosen: Chosen::Orientation(phi_c),
                        });
                    }
                }
            }
            from_reference()
        };
    // The preferred distance first; the least one only where no configuration keeps that.
    let solve = |j: usize, phi_j: Real, theta: Real, reference: &[Real]| {
        solve_with(j, phi_j, theta, reference, clearance.map(|c| c.preferred_m)).or_else(|| {
            clearance
                .filter(|c| c.least_m < c.preferred_m)
                .and_then(|c| solve_with(j, phi_j, theta, reference, Some(c.least_m)))
        })
    };
    // A chart coordinate held at the preferred clearance (momentum_passes.rs): the waypoint's
    // configuration then moves smoothly with the attitude. Not at the least one: waypoints held
    // at d_safe leave the motion between them hugging d_safe, and the final check rejects it.
    let hold = |j: usize, chosen: Chosen, theta: Real, reference: &[Real]| -> Option<Solved> {
        let least = clearance.map(|c| c.preferred_m);
        match chosen {
            Chosen::Elbow(g, side) => elbow_at(j, g, side, theta, reference, least),
            Chosen::Orientation(f) => {
                let c = layer.configuration_clear(&targets[j], f, branches[j], theta, reference, least)?;
                let phi_c = if offsets == 0 { c.phi } else { f };
                (continuous(&c.q, reference) && approach_ok(j, phi_c)).then_some(Solved {
                    phi: phi_c,
                    q: c.q,
                    chosen: Chosen::Orientation(phi_c),
                })
            }
        }
    };
    // A waypoint inside the excursion of segment e (at fraction v, the attitudes `thetas` at the
    // waypoints): the excursion's chart motion is fixed at its first waypoint of each pass, from
    // the attitudes at its two ends; bodies keep at least the least distance (it has no
    // alternative configuration to prefer).
    let least = clearance.map(|c| c.least_m);
    let excursion_waypoint = |ex: &mut ExcursionTracker<'_>,
                              j: usize,
                              e: usize,
                              v: Real,
                              thetas: &[Real],
                              reference: &Joints|
     -> Option<(Real, Joints, Point2)> {
        if j == 1 || !matches!(charts[j - 1], WaypointChart::Excursion(p, _) if p == e) {
            let (a, b) = layout.spans[e]?;
            ex.begin(e, at_parameter(&s, thetas, a), at_parameter(&s, thetas, b), reference)?;
        }
        ex.waypoint(e, v, thetas[j], reference, MAX_JOINT_STEP, least)
    };
    let mut excursion = ExcursionTracker::new(layer, path, vertices, &excursions);
    // The end-effector point each waypoint's error is measured against: the target on the
    // straight parts, where the excursion's joint path puts it inside an excursion.
    let mut goals = targets.clone();
    let mut joints = vec![Joints::from_slice(q_start); k];
    match options.method {
        TrackingMethod::Momentum => {
            // The passes as planned first; where they fail, held and marched
            // (momentum_passes.rs): a path they track is tracked as it always was.
            let elbow: Vec<bool> = charts
                .iter()
                .map(|c| matches!(c, WaypointChart::Elbow(..) | WaypointChart::Excursion(..)))
                .collect();
            let on_excursion: Vec<bool> =
                charts.iter().map(|c| matches!(c, WaypointChart::Excursion(..))).collect();
            let tracker = std::cell::RefCell::new(&mut excursion);
            let solve_excursion = |j: usize, thetas: &[Real], reference: &Joints| {
                let WaypointChart::Excursion(e, v) = charts[j] else {
                    return None;
                };
                excursion_waypoint(&mut tracker.borrow_mut(), j, e, v, thetas, reference)
            };
            // A 2-joint arm cannot repair an orientation where the start's attitude is wrong:
            // when the start's attitudes leave a waypoint without a clear, continuous
            // configuration, its first pass starts again from the planned ones (a grasp planned
            // 1 rad of base turn away).
            let retry = (!switching && !layer.arm.orientation_is_free())
                .then_some((&planned[..], &layout.phi[..]));
            let w = Waypoints {
                s: &s,
                targets: &targets,
                phi: &phi,
                elbow: &elbow,
                excursion: &on_excursion,
                theta_guess: &theta_guess,
                retry,
            };
            let solvers = Solvers {
                search: &solve,
                hold: &hold,
                excursion: &solve_excursion,
                tolerance_m: options.tolerance_m,
                max_iterations: options.max_iterations,
            };
            momentum_tracking(layer, &w, q_start, theta_start, &solvers)
        }
        TrackingMethod::ResolvedRate => {
            let mut theta = theta_start;
            let mut q = Joints::from_slice(q_start);
            let mut steps = 0;
            let mut data = layer.data();
            let pose_task = options.resolved_rate_task == ResolvedRateTask::Pose
                && layer.arm.orientation_is_free();
            // The orientation error counts as the lever of the last link (m), so that one
            // tolerance serves both rows of the stop test.
            let lever = layer.arm.len[n - 1];
            let mut carry = 0.0;
            for j in 1..k {
                if let WaypointChart::Excursion(e, v) = charts[j] {
                    // The excursion's joint path, its end at the attitude reached when it
                    // begins (the waypoints after it correct the end effector's drift).
                    let first =
                        j == 1 || !matches!(charts[j - 1], WaypointChart::Excursion(p, _) if p == e);
                    if first && excursion.begin(e, theta, theta, &q).is_none() {
                        return Ok(None);
                    }
                    let Some((f, q_next, _)) =
                        excursion.waypoint(e, v, theta, &q, MAX_JOINT_STEP, None)
                    else {
                        return Ok(None);
                    };
                    theta += layer.attitude_change(&mut data, &q, &q_next);
                    q = q_next;
                    phi[j] = f;
                    goals[j] = layer.arm.pose_com(&layer.com, theta, &q).ee;
                    joints[j] = q;
                    continue;
                }
                if pose_task {
                    // The same orientation repair as the momentum method's, at the attitude
                    // reached so far: where the planned orientation has no clear configuration,
                    // the nearest one that has is the target (carried to the next waypoint).
                    let Some(Solved { phi: f, .. }) = solve(j, phi[j] + carry, theta, &q) else {
                        return Ok(None);
                    };
                    carry = match charts[j] {
                        WaypointChart::Orientation => f - phi[j],
                        WaypointChart::Elbow(..) | WaypointChart::Excursion(..) => 0.0,
                    };
                    phi[j] = f;
                }
                for _ in 0..options.max_iterations {
                    let pose = layer.arm.pose_com(&layer.com, theta, &q);
                    let e = targets[j] - pose.ee;
                    let e_phi = wrap(phi[j] - pose.phi);
                    let err = if pose_task {
                        e.norm().max(e_phi.abs() * lever)
                    } else {
                        e.norm()
                    };
                    if err <= options.tolerance_m / 10.0 {
                        break;
                    }
                    steps += 1;
                    let rows = layer.twist_jacobian(&mut data, &full_q(&pose, &q))?;
                    let dq = if pose_task {
                        pose_step(&rows, [e.x, e.y, e_phi])
                    } else {
                        min_norm_position_step(&rows, [e.x, e.y])
                    };
                    let Some(mut dq) = dq.filter(|d| d.iter().all(|x| x.is_finite())) else {
                        return Ok(None);
                    };
                    // Near a singularity the Newton step grows without bound; a step of at
                    // most MAX_NEWTON_STEP_RAD per joint keeps it a step along the path (and
                    // the attitude quadrature bounded), the loop takes more of them.
                    let largest = dq.iter().fold(0.0, |m: Real, x| m.max(x.abs()));
                    if largest > MAX_NEWTON_STEP_RAD {
                        dq = dq.map(|x| x * MAX_NEWTON_STEP_RAD / largest);
                    }
                    // The attitude follows the step by Simpson's rule along it
                    // (`attitude_change`): the Euler step r(q) · Δq left 0.3–1 mm at the
                    // waypoints once the base was integrated along the joint spline, the
                    // trapezoid rule up to 0.13 mm with the pose task's larger steps.
                    let q_next = Joints::from_fn(n, |i| q[i] + dq[i]);
                    theta += layer.attitude_change(&mut data, &q, &q_next);
                    q = q_next;
                }
                let Some(qq) = layer.arm.within_limits(&q, &q) else {
                    return Ok(None);
                };
                joints[j] = qq;
            }
            let (spline, theta0, dtheta) = integrate_base(layer, &s, &joints, theta_start)?;
            let err = errors(layer, &goals, &joints, &theta0);
            let worst = err.iter().copied().fold(0.0, Real::max);
            Ok(Some(Tracked {
                s,
                targets: goals,
                phi,
                joints,
                theta0,
                dtheta0_ds: dtheta,
                ee_error: err,
                spline,
                iterations: steps,
                converged: worst <= options.tolerance_m,
            }))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolved_rate_steps_solve_their_task() {
        // A generic (non-symmetric) Jacobian of a 3-joint planar arm's twist.
        let rows = [[-0.9, -0.5, -0.2], [1.1, 0.6, 0.1], [1.2, 1.1, 1.05]];
        let e = [0.01, -0.02, 0.03];
        let dq = pose_step(&rows, e).expect("a regular Jacobian has a pose step");
        for r in 0..3 {
            let got: Real = (0..3).map(|c| rows[r][c] * dq[c]).sum();
            assert!((got - e[r]).abs() < 1e-14, "row {r}: {got} vs {}", e[r]);
        }
        // Position only: the position rows are met, and the step is the shortest that meets
        // them (orthogonal to the null space of the position rows).
        let dq = min_norm_position_step(&rows, [e[0], e[1]]).expect("independent position rows");
        for r in 0..2 {
            let got: Real = (0..3).map(|c| rows[r][c] * dq[c]).sum();
            assert!((got - e[r]).abs() < 1e-14);
        }
        let (a, b) = (Vector3::from(rows[0]), Vector3::from(rows[1]));
        let null = a.cross(&b);
        assert!(Vector3::from_row_slice(&dq).dot(&null).abs() < 1e-14 * null.norm());
        // A singular twist Jacobian (two equal rows) has no pose step.
        assert!(pose_step(&[rows[0], rows[0], rows[2]], e).is_none());
    }
}
