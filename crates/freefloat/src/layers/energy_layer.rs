//! The energy layer (paper §4.1, eqs. 13–14, Fig. 9): a local search that moves each interior
//! vertex of the planned end-effector path, and picks its end-effector orientation, so that the
//! system kinetic energy needed to pass there is low.
//!
//! **Energy of a point.** At an end-effector point `p` with path direction `t̂` the energy is the
//! lowest minimum-energy cost [`min_energy_rate`] `T_min(q, t̂)` over the feasible configurations
//! `q` at `p`: orientations of the kinematic grid on the path's elbow branch, inside the joint
//! limits, every body clear by the checker's threshold, manipulability above the kinematic
//! threshold. `T_min` is evaluated *per unit speed* (J per (m/s)², i.e. kg): the time law's speed
//! at a vertex multiplies every candidate there by the same `ṡ²`, so the ranking does not depend
//! on it, and the value stays defined at the rest ends where `ṡ = 0`. The path direction of a
//! candidate is the bisector of the directions from the previous vertex and to the next one.
//!
//! **Search (per interior vertex, start and goal fixed, vertices in path order).**
//! 1. *Sample* `samples` points uniformly in the disc of radius `radius_m` around the vertex.
//! 2. *Replace* each by its offset along the negative energy gradient, eq. 14:
//!    `D = |k_i| / |k_max| · (−k̂_i) · S_i`, `S_i` = distance from the point to the disc edge along
//!    `−k̂_i`. The gradient is a central finite difference (1e-4 m) of `T_min` with the point's
//!    best orientation held fixed (the envelope theorem: the gradient of a minimum over
//!    orientations is the gradient of the minimizing one, away from ties).
//! 3. *Pickup* the lowest-energy replaced point with probability `pickup_probability`, else a
//!    uniformly random one (ChaCha8 seeded from the scenario seed).
//! 4. *Replace* the vertex by it if that lowers the vertex energy and the point and both edges to
//!    its neighbours are valid for the whole-arm checker ([`ArmChecker`]).
//!
//! Iterations stop after `max_iterations`, or when an accepted move lowered the energy by less than
//! `tolerance` (relative); a rejected pickup only uses up an iteration.

use super::arm_checker::ArmChecker;
use super::energy::min_energy_rate;
use super::kinematic::{full_q, Candidate, KinematicLayer};
use crate::error::{Error, Result};
use crate::math::{Point2, Real, Vector2};
use crate::model::Data;
use crate::planning::StateValidityChecker;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Options of the energy layer (spec section `optimization`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyOptions {
    /// Radius of the sampling disc around a vertex (m), > 0.
    pub radius_m: Real,
    /// Candidate points per iteration (≥ 1).
    pub samples: usize,
    /// Probability of picking the lowest-energy candidate (else a random one), in [0, 1].
    pub pickup_probability: Real,
    /// Iterations per vertex (≥ 1).
    pub max_iterations: usize,
    /// Relative energy decrease below which a vertex counts as converged, > 0.
    pub tolerance: Real,
    /// Orientations tried at a point: `φ_c + m h`, `|m| ≤ orientation_steps`, with `φ_c` the
    /// canonical orientation of the vertex and `h = orientation_step_rad` (the torque layer's
    /// window; docs/decisions.md says why not the whole grid).
    pub orientation_step_rad: Real,
    /// See `orientation_step_rad`.
    pub orientation_steps: usize,
}

impl Default for EnergyOptions {
    /// 5 cm disc (half the planner's 0.1 m step: a vertex moves locally, its edges stay short),
    /// 8 samples, p = 0.8, 10 iterations, 1e-3 relative tolerance.
    fn default() -> Self {
        EnergyOptions {
            radius_m: 0.05,
            samples: 8,
            pickup_probability: 0.8,
            max_iterations: 10,
            tolerance: 1e-3,
            orientation_step_rad: 0.05,
            orientation_steps: 4,
        }
    }
}

impl EnergyOptions {
    /// Checks the ranges; errors name `optimization.<field>`.
    pub fn validate(&self) -> Result<()> {
        if !(self.radius_m.is_finite() && self.radius_m > 0.0 && self.radius_m <= 1.0) {
            return Err(Error::invalid(
                "optimization.radius_m",
                self.radius_m,
                "a radius in (0, 1] m",
            ));
        }
        if !(1..=1000).contains(&self.samples) {
            return Err(Error::invalid(
                "optimization.samples",
                self.samples,
                "an integer in [1, 1000]",
            ));
        }
        if !(0.0..=1.0).contains(&self.pickup_probability) {
            return Err(Error::invalid(
                "optimization.pickup_probability",
                self.pickup_probability,
                "a probability in [0, 1]",
            ));
        }
        if !(1..=10_000).contains(&self.max_iterations) {
            return Err(Error::invalid(
                "optimization.max_iterations",
                self.max_iterations,
                "an integer in [1, 10000]",
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(Error::invalid(
                "optimization.tolerance",
                self.tolerance,
                "a relative tolerance in (0, 1)",
            ));
        }
        Ok(())
    }
}

/// The lowest-energy feasible configuration at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyChoice {
    /// `T_min` per unit speed (J per (m/s)²).
    pub energy: Real,
    /// The configuration attaining it.
    pub candidate: Candidate,
}

/// Energies of configurations of one kinematic layer (owns its model workspace).
pub struct EnergyField<'l> {
    layer: &'l KinematicLayer,
    /// Distance every body must keep from obstacles (m).
    threshold: Real,
    data: Data,
}

impl<'l> EnergyField<'l> {
    /// A field over `layer` with bodies required to keep `threshold` (m).
    pub fn new(layer: &'l KinematicLayer, threshold: Real) -> Self {
        EnergyField {
            layer,
            threshold,
            data: Data::new(&layer.robot),
        }
    }

    /// `T_min(q, dir)` of a configuration (no feasibility test); `None` when singular.
    fn energy_of(&mut self, c: &Candidate, dir: &Vector2) -> Option<(Real, Real)> {
        let q = full_q(&c.pose, &c.q);
        // The candidate's q is finite and of the right length: the model cannot reject it.
        let r = min_energy_rate(&self.layer.robot, &mut self.data, &q, dir).ok()??;
        Some((r.energy, r.manipulability))
    }

    /// The feasible configuration of least `T_min` per unit speed along `dir` at `p` (base
    /// attitude θ0, joint representatives nearest `reference`) over the orientation grid and
    /// `branches`; `None` when no configuration is feasible.
    pub fn best(
        &mut self,
        p: &Point2,
        dir: &Vector2,
        theta0: Real,
        reference: &[Real; 3],
        branches: &[Real],
    ) -> Option<EnergyChoice> {
        let layer = self.layer;
        let grid: Vec<Real> = (0..layer.options.orientation_samples)
            .map(|i| layer.orientation(i))
            .collect();
        self.best_over(p, dir, theta0, reference, branches, &grid)
    }

    /// As [`EnergyField::best`], over the given orientations (rad) instead of the grid.
    pub fn best_over(
        &mut self,
        p: &Point2,
        dir: &Vector2,
        theta0: Real,
        reference: &[Real; 3],
        branches: &[Real],
        orientations: &[Real],
    ) -> Option<EnergyChoice> {
        let layer = self.layer;
        let mut best: Option<EnergyChoice> = None;
        for &phi in orientations {
            for &br in branches {
                let Some(c) = layer.configuration(p, phi, br, theta0, reference) else {
                    continue;
                };
                if !layer.is_clear(&c.pose, self.threshold) {
                    continue;
                }
                let Some((e, m)) = self.energy_of(&c, dir) else {
                    continue;
                };
                if m < layer.options.manipulability_threshold {
                    continue;
                }
                if best.is_none_or(|b| e < b.energy) {
                    best = Some(EnergyChoice {
                        energy: e,
                        candidate: c,
                    });
                }
            }
        }
        best
    }

    /// Central-difference gradient (J s²/m³) of `T_min` w.r.t. the end-effector point with the
    /// orientation and branch of `c` held; zero when a shifted configuration does not exist.
    fn gradient(&mut self, p: &Point2, c: &Candidate, dir: &Vector2, theta0: Real) -> Vector2 {
        const H: Real = 1e-4;
        let mut g = [0.0; 2];
        for (axis, slot) in g.iter_mut().enumerate() {
            let mut e = [0.0; 2];
            for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
                let mut shifted = *p;
                shifted[axis] += sign * H;
                let Some(cs) = self
                    .layer
                    .configuration(&shifted, c.phi, c.branch, theta0, &c.q)
                else {
                    return Vector2::zeros();
                };
                let Some((ek, _)) = self.energy_of(&cs, dir) else {
                    return Vector2::zeros();
                };
                e[k] = ek;
            }
            *slot = (e[0] - e[1]) / (2.0 * H);
        }
        Vector2::new(g[0], g[1])
    }
}

/// Path direction at `p` between `prev` and `next`: the bisector of the unit directions.
fn direction(prev: &Point2, p: &Point2, next: &Point2) -> Vector2 {
    let unit = |v: Vector2| {
        let n = v.norm();
        if n > 1e-12 {
            v / n
        } else {
            Vector2::zeros()
        }
    };
    let t = unit(p - prev) + unit(next - p);
    if t.norm() > 1e-9 {
        unit(t)
    } else {
        let d = unit(next - prev);
        if d.norm() > 0.0 {
            d
        } else {
            Vector2::x()
        }
    }
}

/// Distance from `c` along unit `d` to the circle of radius `r` around `centre` (c inside).
fn to_edge(c: &Point2, d: &Vector2, centre: &Point2, r: Real) -> Real {
    let w = c - centre;
    let b = w.dot(d);
    let disc = b * b - (w.norm_squared() - r * r);
    (-b + disc.max(0.0).sqrt()).max(0.0)
}

/// Result of [`energy_layer`].
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyLayerOutput {
    /// The path with moved interior vertices (m, inertial).
    pub path: Vec<Point2>,
    /// End-effector orientation per vertex (rad): the lowest-energy one at interior vertices
    /// (the canonical one where no configuration qualifies), canonical at the start and the goal.
    pub phis: Vec<Real>,
    /// Energy per unit speed of each interior vertex before the search (J s²/m²; NaN at the
    /// ends and where no configuration qualifies).
    pub energy_before: Vec<Real>,
    /// The same after the search (computed when the vertex was processed: previous vertex moved,
    /// next one not yet).
    pub energy_after: Vec<Real>,
    /// Accepted moves over all vertices.
    pub moves: usize,
}

/// Runs the energy layer on `path` (vertices, first = start, last = goal; `phis` = their canonical
/// orientations) with the whole-arm `checker` of the tree; deterministic for a `seed`.
pub fn energy_layer(
    checker: &ArmChecker<'_>,
    path: &[Point2],
    phis: &[Real],
    options: &EnergyOptions,
    seed: u64,
) -> Result<EnergyLayerOutput> {
    options.validate()?;
    if phis.len() != path.len() {
        return Err(Error::invalid(
            "energy layer orientations",
            phis.len(),
            format!("one per path vertex ({})", path.len()),
        ));
    }
    let layer = checker.layer();
    let branch = checker.settings().branch;
    let mut field = EnergyField::new(layer, checker.body_threshold());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = path.len();
    let mut out = EnergyLayerOutput {
        path: path.to_vec(),
        phis: phis.to_vec(),
        energy_before: vec![Real::NAN; n],
        energy_after: vec![Real::NAN; n],
        moves: 0,
    };
    let r = options.radius_m;
    for i in 1..n.saturating_sub(1) {
        let (prev, next) = (out.path[i - 1], out.path[i + 1]);
        let mut vertex = out.path[i];
        let Ok(node) = checker.node(&vertex) else {
            continue;
        };
        // The predicted base attitude and joint representatives of the vertex's canonical
        // configuration serve every candidate of its (small) disc.
        let (theta0, reference) = (node.pose.theta0, node.q);
        let window: Vec<Real> = (-(options.orientation_steps as i64)
            ..=options.orientation_steps as i64)
            .map(|m| node.phi + m as Real * options.orientation_step_rad)
            .collect();
        let best = |f: &mut EnergyField<'_>, p: &Point2, dir: &Vector2| {
            f.best_over(p, dir, theta0, &reference, &[branch], &window)
        };
        let Some(start) = best(&mut field, &vertex, &direction(&prev, &vertex, &next)) else {
            continue;
        };
        out.energy_before[i] = start.energy;
        let mut current = start;
        for _ in 0..options.max_iterations {
            // Sample.
            let mut cands: Vec<(Point2, EnergyChoice, Vector2)> = Vec::new();
            for _ in 0..options.samples {
                let rad = r * rng.random::<Real>().sqrt();
                let ang = std::f64::consts::TAU * rng.random::<Real>();
                let c = vertex + Vector2::new(rad * ang.cos(), rad * ang.sin());
                let dir = direction(&prev, &c, &next);
                if let Some(ch) = best(&mut field, &c, &dir) {
                    let g = field.gradient(&c, &ch.candidate, &dir, theta0);
                    cands.push((c, ch, g));
                }
            }
            // Replace (eq. 14): offset along the negative gradient, scaled by |k_i| / |k_max|.
            let k_max = cands.iter().map(|(_, _, g)| g.norm()).fold(0.0, Real::max);
            let mut moved: Vec<(Point2, EnergyChoice)> = Vec::with_capacity(cands.len());
            for (c, ch, g) in cands {
                let gn = g.norm();
                let mut pick = (c, ch);
                if k_max > 0.0 && gn > 0.0 {
                    let d = -g / gn;
                    let target = c + d * (gn / k_max * to_edge(&c, &d, &vertex, r));
                    let dir = direction(&prev, &target, &next);
                    if let Some(tch) = best(&mut field, &target, &dir) {
                        pick = (target, tch);
                    }
                }
                moved.push(pick);
            }
            if moved.is_empty() {
                continue;
            }
            // Pickup: the lowest with probability p, else a random one (one draw either way, so
            // the random stream does not depend on the energies).
            let u = rng.random::<Real>();
            let k = rng.random_range(0..moved.len());
            let (p_new, ch_new) = if u < options.pickup_probability {
                *moved
                    .iter()
                    .min_by(|a, b| a.1.energy.total_cmp(&b.1.energy))
                    .unwrap_or(&moved[0])
            } else {
                moved[k]
            };
            // Replace the vertex when it lowers the energy and the checker accepts the point and
            // both edges.
            if ch_new.energy < current.energy
                && checker.is_valid(&p_new)
                && checker.is_motion_valid(&prev, &p_new)
                && checker.is_motion_valid(&p_new, &next)
            {
                let gain = (current.energy - ch_new.energy) / current.energy.abs().max(1e-300);
                current = ch_new;
                vertex = p_new;
                out.moves += 1;
                if gain < options.tolerance {
                    break;
                }
            }
        }
        out.path[i] = vertex;
        out.phis[i] = current.candidate.phi;
        out.energy_after[i] = current.energy;
    }
    Ok(out)
}
