//! The momentum method's passes ([`super::tracking`]): a first pass that solves every waypoint's
//! inverse kinematics at a guessed base attitude, then correction passes that re-solve each
//! waypoint at the attitude the integrated base motion gives, until every waypoint error is
//! within the tolerance.
//!
//! Three runs, each tried only where the one before fails ([`momentum_tracking`]):
//!
//! - **planned** (the method as first written): the first pass at the attitudes the caller
//!   guesses, and every pass re-searches a waypoint's orientation where the one it had is no
//!   longer reachable, clear and continuous.
//! - **held**: the correction passes again from the planned run's last complete pass, each
//!   waypoint first keeping its chart coordinate (its orientation, or its elbow angle where the
//!   chart had to change) before searching. A search picks from a grid (2.5° of orientation,
//!   0.02 rad of elbow angle) and can pick another grid point from pass to pass as the attitude
//!   moves by a milliradian; the fixed-point iteration then has no fixed point and oscillates at
//!   0.3–3 mm (generated 3-joint problems 0085, 0162, 0197 of seed 0). A held coordinate makes
//!   each waypoint's configuration a smooth function of the attitude, so the iteration contracts.
//! - **marched and held**: a first pass that marches along the waypoints with the attitude of
//!   each one predicted from the previous one (`θ_j = θ_{j−1} + Δθ(q_{j−1} → q_j)`, a straight
//!   joint motion, iterated twice), so that it solves near the attitudes the motion really
//!   produces instead of the guessed ones; then held corrections.
//!
//! All three keep every waypoint reachable, continuous with the previous one and clear of the
//! obstacles at the clearance the caller's solvers ask; the final exact check of the trajectory
//! is the same whichever produced it.
//!
//! A 2-joint arm's branch excursion ([`super::excursion_waypoints`]) is solved by its own
//! solver, which needs the attitudes of the whole pass (its chart motion is fixed from the
//! attitudes at its two ends), so every correction pass updates all attitudes before it solves;
//! the marching first pass, which knows an attitude only once it reaches it, is not run on a
//! path with an excursion. A 2-joint arm whose first pass fails at the guessed attitudes tries
//! the caller's retry guesses once (`Waypoints::retry`).

use super::joint_vec::Joints;
use super::kinematic::{full_q, KinematicLayer};
use super::tracking::Tracked;
use crate::error::Result;
use crate::math::{Point2, Real};
use crate::trajectory::interpolation::CubicSpline;
use crate::trajectory::simulation::reduced_kinematics;

/// The chart coordinate a waypoint's configuration was solved in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Chosen {
    /// End-effector orientation φ (rad) on the waypoint's elbow branch.
    Orientation(Real),
    /// Elbow angle γ (rad) and wrist side (±1) ([`super::elbow_chart`]).
    Elbow(Real, Real),
}

/// A waypoint's configuration: its orientation (rad), joints, and the chart coordinate that
/// produced it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Solved {
    pub phi: Real,
    pub q: Joints,
    pub chosen: Chosen,
}

/// `(j, φ_j, θ0, reference)` → the configuration of waypoint j searched from orientation φ_j at
/// attitude θ0, continuous with `reference` (the previous waypoint's joints).
pub(super) type SearchFn<'a> = dyn Fn(usize, Real, Real, &[Real]) -> Option<Solved> + 'a;

/// `(j, chosen, θ0, reference)` → the configuration of waypoint j with the chart coordinate
/// `chosen` held, clear and continuous with `reference`; `None` where it has none.
pub(super) type HoldFn<'a> = dyn Fn(usize, Chosen, Real, &[Real]) -> Option<Solved> + 'a;

/// `(j, θ0 of every waypoint, reference)` → the orientation, joints and end-effector point of
/// excursion waypoint j, continuous with `reference`; `None` where it has none.
pub(super) type ExcursionFn<'a> = dyn Fn(usize, &[Real], &Joints) -> Option<(Real, Joints, Point2)> + 'a;

/// How a first pass guesses each waypoint's attitude ([module documentation](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FirstPass {
    /// At the caller's guesses.
    Guessed,
    /// Marching: each attitude predicted from the previous waypoint's.
    Marched,
}

/// The waypoints the passes solve.
pub(super) struct Waypoints<'a> {
    /// Arc length of each waypoint (m), uniform.
    pub s: &'a [Real],
    /// End-effector targets (m, inertial).
    pub targets: &'a [Point2],
    /// Orientation asked at each waypoint (rad).
    pub phi: &'a [Real],
    /// True for a waypoint of a segment tracked in the elbow chart or of a branch excursion
    /// (its orientation is an output, not a shift to carry to the next waypoint).
    pub elbow: &'a [bool],
    /// True for a waypoint of a branch excursion (solved by [`Solvers::excursion`]).
    pub excursion: &'a [bool],
    /// Attitude guess of each waypoint for the first pass as planned (rad).
    pub theta_guess: &'a [Real],
    /// Attitudes and orientations to start the first pass again from once, when it finds no
    /// configuration for a waypoint at `theta_guess` (a 2-joint arm cannot repair an
    /// orientation where the start's attitude is wrong).
    pub retry: Option<(&'a [Real], &'a [Real])>,
}

/// The solvers and the stop rule of the passes.
pub(super) struct Solvers<'a> {
    pub search: &'a SearchFn<'a>,
    pub hold: &'a HoldFn<'a>,
    pub excursion: &'a ExcursionFn<'a>,
    /// Largest end-effector error allowed at a waypoint (m).
    pub tolerance_m: Real,
    /// Largest number of correction passes of one run.
    pub max_iterations: usize,
}

/// Every waypoint's configuration after a complete pass, and the attitudes it was solved at.
#[derive(Clone)]
struct PassState {
    phi: Vec<Real>,
    joints: Vec<Joints>,
    chosen: Vec<Chosen>,
    theta_used: Vec<Real>,
    /// The point each waypoint's error is measured against: its target, or inside an excursion
    /// the point the excursion's joint path puts the end effector at.
    goals: Vec<Point2>,
}

/// The momentum method's tracking from joints `q_start` and attitude `theta_start`: the passes
/// as planned; where they do not converge, the correction passes again from their last complete
/// pass holding every waypoint's chart coordinate; where that fails too, a marching first pass
/// and held corrections ([module documentation](self)). `None` where no run completes a pass;
/// else the first converged tracking, or the planned run's (the held runs' when it has none).
pub(super) fn momentum_tracking(
    layer: &KinematicLayer,
    w: &Waypoints<'_>,
    q_start: &[Real],
    theta_start: Real,
    solvers: &Solvers<'_>,
) -> Result<Option<Tracked>> {
    let converged = |t: &Option<Tracked>| t.as_ref().is_some_and(|t| t.converged);
    let first = first_pass(layer, w, (w.theta_guess, w.phi), q_start, FirstPass::Guessed, solvers)
        .or_else(|| {
            let retry = w.retry?;
            first_pass(layer, w, retry, q_start, FirstPass::Guessed, solvers)
        });
    let (planned, last) = match first {
        Some(st) => corrections(layer, w, theta_start, st, false, solvers)?,
        None => (None, None),
    };
    if converged(&planned) {
        return Ok(planned);
    }
    let mut fallback = planned;
    if let Some(st) = last {
        let (held, _) = corrections(layer, w, theta_start, st, true, solvers)?;
        if converged(&held) {
            return Ok(held);
        }
        fallback = fallback.or(held);
    }
    let marched = if w.excursion.contains(&true) {
        None
    } else {
        first_pass(layer, w, (w.theta_guess, w.phi), q_start, FirstPass::Marched, solvers)
    };
    if let Some(st) = marched {
        let (marched, _) = corrections(layer, w, theta_start, st, true, solvers)?;
        if converged(&marched) {
            return Ok(marched);
        }
        fallback = fallback.or(marched);
    }
    Ok(fallback)
}

/// The first pass from the attitude and orientation guesses `(θ0, φ)`: every waypoint solved in
/// order, each continuous with the previous one.
fn first_pass(
    layer: &KinematicLayer,
    w: &Waypoints<'_>,
    (theta_guess, phi): (&[Real], &[Real]),
    q_start: &[Real],
    how: FirstPass,
    solvers: &Solvers<'_>,
) -> Option<PassState> {
    let k = w.s.len();
    let mut st = PassState {
        phi: phi.to_vec(),
        joints: vec![Joints::from_slice(q_start); k],
        chosen: vec![Chosen::Orientation(phi[0]); k],
        theta_used: theta_guess.to_vec(),
        goals: w.targets.to_vec(),
    };
    let mut data = layer.data();
    // An orientation shift forced at one waypoint is carried to the next (the search starts
    // there), so the shift persists instead of flipping back and forth between neighbouring
    // waypoints, which would make the joint path wiggle.
    let mut carry = 0.0;
    for j in 1..k {
        let reference = st.joints[j - 1];
        if w.excursion[j] {
            let (phi_j, q, goal) = (solvers.excursion)(j, &st.theta_used, &reference)?;
            (st.phi[j], st.joints[j], st.goals[j]) = (phi_j, q, goal);
            carry = 0.0;
            continue;
        }
        let asked = st.phi[j] + carry;
        let sol = match how {
            FirstPass::Guessed => (solvers.search)(j, asked, st.theta_used[j], &reference)?,
            FirstPass::Marched => {
                let (theta, sol) = march(
                    layer,
                    &mut data,
                    j,
                    asked,
                    st.theta_used[j - 1],
                    &reference,
                    solvers,
                )?;
                st.theta_used[j] = theta;
                sol
            }
        };
        carry = if w.elbow[j] { 0.0 } else { sol.phi - st.phi[j] };
        st.phi[j] = sol.phi;
        st.joints[j] = sol.q;
        st.chosen[j] = sol.chosen;
    }
    Some(st)
}

/// Correction passes from `st` (each waypoint searched again where it must, or its chart
/// coordinate held first when `hold`) until every waypoint error is within the tolerance or the
/// passes run out. Returns the tracking (`None` when a pass found no configuration for a
/// waypoint) and the last complete pass.
fn corrections(
    layer: &KinematicLayer,
    w: &Waypoints<'_>,
    theta_start: Real,
    mut st: PassState,
    hold: bool,
    solvers: &Solvers<'_>,
) -> Result<(Option<Tracked>, Option<PassState>)> {
    let k = w.s.len();
    let mut iterations = 0;
    // The attitude at which the IK is solved is moved towards the integrated attitude with an
    // under-relaxation factor that halves whenever the worst error grows (near folded postures
    // the plain fixed-point iteration can oscillate).
    let mut lambda: Real = 1.0;
    let mut previous = Real::INFINITY;
    loop {
        let (spline, theta, dtheta) = integrate_base(layer, w.s, &st.joints, theta_start)?;
        let err = errors(layer, &st.goals, &st.joints, &theta);
        let worst = err.iter().copied().fold(0.0, Real::max);
        if worst <= solvers.tolerance_m || iterations >= solvers.max_iterations {
            let last = st.clone();
            return Ok((
                Some(Tracked {
                    s: w.s.to_vec(),
                    targets: st.goals,
                    phi: st.phi,
                    joints: st.joints,
                    theta0: theta,
                    dtheta0_ds: dtheta,
                    ee_error: err,
                    spline,
                    iterations,
                    converged: worst <= solvers.tolerance_m,
                }),
                Some(last),
            ));
        }
        if worst > previous {
            lambda = (lambda * 0.5).max(1.0 / 16.0);
        }
        previous = worst;
        iterations += 1;
        let complete = st.clone();
        // Every attitude first: an excursion's chart motion needs those at its ends.
        for j in 1..k {
            st.theta_used[j] += lambda * (theta[j] - st.theta_used[j]);
        }
        for j in 1..k {
            if w.excursion[j] {
                let Some((phi_j, q, goal)) =
                    (solvers.excursion)(j, &st.theta_used, &st.joints[j - 1])
                else {
                    return Ok((None, Some(complete)));
                };
                (st.phi[j], st.joints[j], st.goals[j]) = (phi_j, q, goal);
                continue;
            }
            let (reference, phi_j, t) = (st.joints[j - 1], st.phi[j], st.theta_used[j]);
            let held = || (solvers.hold)(j, st.chosen[j], t, &reference);
            let sol = if hold { held() } else { None }
                .or_else(|| (solvers.search)(j, phi_j, t, &reference));
            let Some(sol) = sol else {
                return Ok((None, Some(complete)));
            };
            st.phi[j] = sol.phi;
            st.joints[j] = sol.q;
            st.chosen[j] = sol.chosen;
        }
    }
}

/// Waypoint j of the marching first pass: searched from orientation `asked` at the previous
/// waypoint's attitude `theta_prev`, then re-solved twice at `θ_prev + Δθ(reference → q_j)`
/// with its chart coordinate held (searched again where the held one has no configuration).
/// Returns the attitude and the configuration.
#[allow(clippy::too_many_arguments)]
fn march(
    layer: &KinematicLayer,
    data: &mut crate::model::Data,
    j: usize,
    asked: Real,
    theta_prev: Real,
    reference: &Joints,
    solvers: &Solvers<'_>,
) -> Option<(Real, Solved)> {
    let (search, hold) = (solvers.search, solvers.hold);
    let mut sol = search(j, asked, theta_prev, reference)?;
    let mut theta = theta_prev;
    for _ in 0..2 {
        theta = theta_prev + layer.attitude_change(data, reference, &sol.q);
        sol =
            hold(j, sol.chosen, theta, reference).or_else(|| search(j, asked, theta, reference))?;
    }
    Some((theta, sol))
}

/// Integrates the base attitude along the spline through `joints` at knots `s` (uniform),
/// returning the spline, θ0 and dθ0/ds at every knot.
pub(super) fn integrate_base(
    layer: &KinematicLayer,
    s: &[Real],
    joints: &[Joints],
    theta_start: Real,
) -> Result<(CubicSpline, Vec<Real>, Vec<Real>)> {
    let n = layer.n_joints();
    let flat: Vec<Real> = joints.iter().flat_map(|q| q.iter()).copied().collect();
    let spline = CubicSpline::new(s, &flat, n)?;
    let mut dq = vec![0.0; flat.len()];
    let (mut v, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for (j, &sj) in s.iter().enumerate() {
        spline.eval(sj, &mut v, &mut d1, &mut d2);
        dq[j * n..(j + 1) * n].copy_from_slice(&d1);
    }
    let start = layer.arm.pose_com(&layer.com, theta_start, &joints[0]);
    let q0 = full_q(&start, &joints[0]);
    let ds = s[1] - s[0];
    let r = reduced_kinematics(&layer.robot, &q0, &flat, &dq, ds)?;
    let nq = layer.robot.nq();
    let nv = layer.robot.nv();
    let theta: Vec<Real> = (0..s.len()).map(|j| r.q[j * nq + 2]).collect();
    let dtheta: Vec<Real> = (0..s.len()).map(|j| r.v[j * nv + 2]).collect();
    Ok((spline, theta, dtheta))
}

/// End-effector distance (m) from each target with the integrated base attitudes.
pub(super) fn errors(
    layer: &KinematicLayer,
    targets: &[Point2],
    joints: &[Joints],
    theta: &[Real],
) -> Vec<Real> {
    targets
        .iter()
        .zip(joints)
        .zip(theta)
        .map(|((p, q), th)| (layer.arm.pose_com(&layer.com, *th, q).ee - p).norm())
        .collect()
}
