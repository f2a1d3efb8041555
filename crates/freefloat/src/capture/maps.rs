//! Kinematic maps at the start base pose (Figs. 12 and 14), the energy map (Fig. 16: the lowest
//! minimum-energy cost at a point) and the exact whole-arm check of given configurations
//! (trajectory replay, Fig. 23b).

use super::options::CaptureOptions;
use super::context::prepare;
use super::problem::CaptureProblem;
use crate::error::{Error, Result};
use crate::layers::energy::EnergyField;
use crate::layers::trajectory_check::{check_configurations, Collision};
use crate::math::{Point2, Real, Vector2};

/// Flexibility and manipulability over a grid of end-effector points.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicMaps {
    /// Flexibility, rows of `xs.len()` (one row per y), in [0, 1].
    pub flexibility: Vec<Real>,
    /// Manipulability (m²), `[y][x][orientation]` flattened; NaN where infeasible.
    pub manipulability: Vec<Real>,
    /// The grid orientations (rad).
    pub orientations_rad: Vec<Real>,
}

/// Maps at the start base attitude, bodies required to keep `clearance.d_safe_m`.
pub fn kinematic_maps(
    problem: &CaptureProblem,
    options: &CaptureOptions,
    xs: &[Real],
    ys: &[Real],
) -> Result<KinematicMaps> {
    crate::error::ensure_finite("xs", xs)?;
    crate::error::ensure_finite("ys", ys)?;
    let prep = prepare(problem, options)?;
    let layer = &prep.layer;
    let n = layer.options.orientation_samples;
    let mut out = KinematicMaps {
        flexibility: Vec::with_capacity(xs.len() * ys.len()),
        manipulability: Vec::with_capacity(xs.len() * ys.len() * n),
        orientations_rad: (0..n).map(|i| layer.orientation(i)).collect(),
    };
    let threshold = options.clearance.d_safe_m;
    let mut data = layer.data();
    for &y in ys {
        for &x in xs {
            let (m, f) = layer.orientation_table(
                &mut data,
                &Point2::new(x, y),
                prep.theta_start,
                threshold,
                &prep.q_start,
            );
            out.flexibility.push(f);
            out.manipulability.extend(m);
        }
    }
    Ok(out)
}

/// The energy map over a grid of end-effector points (Fig. 16).
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyMap {
    /// Lowest `T_min` per unit speed (J per (m/s)²) over the feasible configurations, rows of
    /// `xs.len()` (one row per y); NaN where no configuration is feasible.
    pub energy: Vec<Real>,
    /// The orientation attaining it (rad, inertial), NaN where infeasible.
    pub orientation_rad: Vec<Real>,
}

/// At the start base attitude (base position from the fixed centre of mass), for an end-effector
/// velocity direction `direction_rad` (inertial): the lowest minimum-energy cost over the
/// orientation grid and both elbow branches of the configurations inside the joint limits, with
/// every body `clearance.d_safe_m` from every obstacle and non-singular (as the kinematic maps).
pub fn energy_map(
    problem: &CaptureProblem,
    options: &CaptureOptions,
    xs: &[Real],
    ys: &[Real],
    direction_rad: Real,
) -> Result<EnergyMap> {
    crate::error::ensure_finite("xs", xs)?;
    crate::error::ensure_finite("ys", ys)?;
    if !direction_rad.is_finite() {
        return Err(Error::invalid(
            "direction_rad",
            direction_rad,
            "a finite angle (rad)",
        ));
    }
    let prep = prepare(problem, options)?;
    let mut field = EnergyField::new(&prep.layer, options.clearance.d_safe_m);
    let dir = Vector2::new(direction_rad.cos(), direction_rad.sin());
    let mut out = EnergyMap {
        energy: Vec::with_capacity(xs.len() * ys.len()),
        orientation_rad: Vec::with_capacity(xs.len() * ys.len()),
    };
    for &y in ys {
        for &x in xs {
            let best = field.best(
                &Point2::new(x, y),
                &dir,
                prep.theta_start,
                &prep.q_start,
                prep.layer.arm.branches(),
            );
            out.energy.push(best.map_or(Real::NAN, |b| b.energy));
            out.orientation_rad
                .push(best.map_or(Real::NAN, |b| b.candidate.phi));
        }
    }
    Ok(out)
}

/// Result of [`check_trajectory`].
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryCheck {
    /// Smallest body–obstacle distance per configuration (m).
    pub min_clearance: Vec<Real>,
    /// Per configuration and body, rows of `body_names.len()` (m).
    pub body_clearance: Vec<Real>,
    /// Body names (`base`, joint names).
    pub body_names: Vec<String>,
    /// Configurations closer than `clearance.d_safe_m`.
    pub collisions: Vec<Collision>,
    /// Every configuration inside the joint limits.
    pub joint_limits_ok: bool,
}

/// Exact whole-arm check of configurations `q` (rows of nq, base pose as given).
pub fn check_trajectory(
    problem: &CaptureProblem,
    options: &CaptureOptions,
    q: &[Real],
) -> Result<TrajectoryCheck> {
    let prep = prepare(problem, options)?;
    let nq = prep.layer.robot.nq();
    if q.len() % nq != 0 {
        return Err(crate::Error::invalid(
            "q",
            format!("{} values", q.len()),
            format!("rows of nq = {nq}"),
        ));
    }
    for (i, row) in q.chunks_exact(nq).enumerate() {
        prep.layer.robot.check_q(&format!("q[{i}]"), row)?;
    }
    let c = check_configurations(
        &prep.layer.arm,
        &prep.layer.obstacles,
        q,
        options.clearance.d_safe_m,
    );
    Ok(TrajectoryCheck {
        min_clearance: c.min_clearance,
        body_clearance: c.body_clearance,
        body_names: prep.layer.arm.names.to_vec(),
        collisions: c.collisions,
        joint_limits_ok: c.joint_limits_ok,
    })
}
