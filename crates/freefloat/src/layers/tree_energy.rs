//! The paper's energy layer as a hook of tree growth (§4.1, "Energy layer", Fig. 9, eq. 14):
//! around every new node of the tree,
//!
//! 1. **Sample**: `n` backup nodes uniformly in the disc of radius `ρ` around the new
//!    end-effector position (the new position itself is backup node 0, so a disc whose samples
//!    are all worse leaves it where it is);
//! 2. **Replace**: each backup node `i` moves down the energy gradient `k_i` by eq. 14,
//!    `D_offset = (|k_i| / |k_max|) S_i (−k_i / |k_i|)`, where `k_max` is the largest gradient of
//!    the region and `S_i` the distance from the node to the disc's edge along that direction
//!    (so every offset is at most `S_i` and every moved node stays in the disc);
//! 3. **Pickup**: with probability `p` the lowest-energy moved node, else a uniformly random one
//!    (to escape local minima);
//! 4. **Replace**: the picked node becomes the new node.
//!
//! The four steps repeat `iterations` times, each disc centred on the last pick, or until the
//! picked node's energy changes by less than `tolerance` (relative).
//!
//! Two readings where the printed text is ambiguous (docs/decisions.md, "The paper's
//! multi-layer optimization"): eq. 14 prints `k_i` without normalisation and moves *along* it,
//! which for an energy to be lowered is the ascent direction and whose length is not bounded by
//! `S`; the offset here is along `−k_i / |k_i|`, scaled by `|k_i| / |k_max| ≤ 1`. The paper's "edge
//! of this square" is the edge of the sampling region, here the disc.
//!
//! The energy field is a closure (`None` where the point has no configuration), so the
//! algorithm is tested on analytic fields; the whole-arm checker supplies the kinetic energy of
//! the motion from the parent into the point ([`crate::layers::ArmChecker`]).

use crate::error::{Error, Result};
use crate::math::{Point2, Real, Vector2};

/// Options of the energy hook (scenario section `optimization.tree_energy`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TreeEnergyOptions {
    /// Run the hook on every new node of the tree.
    pub enabled: bool,
    /// ρ, radius of the Sample disc (m).
    pub radius_m: Real,
    /// n, backup nodes sampled per disc (besides the new node itself).
    pub samples: usize,
    /// p, probability that Pickup takes the lowest-energy node.
    pub p: Real,
    /// Sample/Replace/Pickup/Replace rounds per new node at most.
    pub iterations: usize,
    /// Relative energy change below which the rounds stop.
    pub tolerance: Real,
    /// Step (m) of the central differences of the energy gradient `k_i`.
    pub gradient_step_m: Real,
}

impl Default for TreeEnergyOptions {
    /// Off; ρ = 0.03 m, n = 6, p = 0.9, 2 rounds, tolerance 1e-3, gradient step 1 mm.
    ///
    /// Why: ρ is below the tree's smallest step (the detailed step, 2.5 cm at the capture
    /// planner's 0.1 m step, is where a node sits next to an obstacle), so the hook shapes where
    /// a node sits without undoing the growth step; 6 samples × 5 energy evaluations (value and
    /// a central-difference gradient) keep the hook near the cost of the node's own kinematic
    /// check; p = 0.9 is greedy with an occasional random pick, as the paper motivates it; 2
    /// rounds because the second round moved the picked node by less than 1 mm on average on
    /// paper_capture (docs/benchmarks.md).
    fn default() -> Self {
        TreeEnergyOptions {
            enabled: false,
            radius_m: 0.03,
            samples: 6,
            p: 0.9,
            iterations: 2,
            tolerance: 1e-3,
            gradient_step_m: 1e-3,
        }
    }
}

/// Most backup nodes per disc (each costs five energy evaluations per round).
pub const MAX_SAMPLES: usize = 64;
/// Most rounds per new node.
pub const MAX_ITERATIONS: usize = 20;

impl TreeEnergyOptions {
    /// Checks the ranges; errors name `optimization.tree_energy.<field>`.
    pub fn validate(&self) -> Result<()> {
        let key = |f: &str| format!("optimization.tree_energy.{f}");
        if !(self.radius_m.is_finite() && self.radius_m > 0.0) {
            return Err(Error::invalid(key("radius_m"), self.radius_m, "a finite radius > 0 m"));
        }
        if self.samples == 0 || self.samples > MAX_SAMPLES {
            return Err(Error::invalid(
                key("samples"),
                self.samples,
                format!("an integer in [1, {MAX_SAMPLES}]"),
            ));
        }
        if !(0.0..=1.0).contains(&self.p) {
            return Err(Error::invalid(key("p"), self.p, "a probability in [0, 1]"));
        }
        if self.iterations == 0 || self.iterations > MAX_ITERATIONS {
            return Err(Error::invalid(
                key("iterations"),
                self.iterations,
                format!("an integer in [1, {MAX_ITERATIONS}]"),
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance >= 0.0) {
            return Err(Error::invalid(key("tolerance"), self.tolerance, "a finite number >= 0"));
        }
        if !(self.gradient_step_m.is_finite()
            && self.gradient_step_m > 0.0
            && self.gradient_step_m < self.radius_m)
        {
            return Err(Error::invalid(
                key("gradient_step_m"),
                self.gradient_step_m,
                "a finite step > 0 m and below radius_m",
            ));
        }
        Ok(())
    }
}

/// One backup node after Replace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BackupNode {
    /// Where it was sampled (m).
    pub sampled: Point2,
    /// The energy gradient `k_i` there.
    pub gradient: Vector2,
    /// Where eq. 14 moved it (m).
    pub moved: Point2,
    /// Energy at `moved` (+∞ where the point has no configuration).
    pub energy: Real,
}

/// Distance from `x` (inside the disc `centre`, `radius`) to the disc's edge along unit `u`.
pub fn distance_to_edge(x: &Point2, u: &Vector2, centre: &Point2, radius: Real) -> Real {
    let d = x - centre;
    let b = u.dot(&d);
    let c = d.norm_squared() - radius * radius;
    (-b + (b * b - c).max(0.0).sqrt()).max(0.0)
}

/// Central-difference gradient of `energy` at `x` (`None` when a difference point has no
/// configuration).
fn gradient(
    energy: &mut dyn FnMut(&Point2) -> Option<Real>,
    x: &Point2,
    h: Real,
) -> Option<Vector2> {
    let ex = Vector2::new(h, 0.0);
    let ey = Vector2::new(0.0, h);
    let gx = (energy(&(x + ex))? - energy(&(x - ex))?) / (2.0 * h);
    let gy = (energy(&(x + ey))? - energy(&(x - ey))?) / (2.0 * h);
    Some(Vector2::new(gx, gy))
}

/// Sample and Replace (steps 1–2) around `centre`: the backup nodes, node 0 the centre itself.
pub fn sample_and_replace(
    centre: &Point2,
    energy: &mut dyn FnMut(&Point2) -> Option<Real>,
    options: &TreeEnergyOptions,
    uniform: &mut dyn FnMut() -> Real,
) -> Vec<BackupNode> {
    let rho = options.radius_m;
    let mut sampled = vec![*centre];
    for _ in 0..options.samples {
        // Uniform in the disc: radius ρ√u, angle 2πv.
        let (u, v) = (uniform(), uniform());
        let (r, a) = (rho * u.sqrt(), std::f64::consts::TAU * v);
        sampled.push(centre + Vector2::new(r * a.cos(), r * a.sin()));
    }
    let grads: Vec<Option<Vector2>> = sampled
        .iter()
        .map(|x| gradient(energy, x, options.gradient_step_m))
        .collect();
    let k_max = grads
        .iter()
        .flatten()
        .map(|g| g.norm())
        .fold(0.0, Real::max);
    sampled
        .iter()
        .zip(&grads)
        .map(|(x, g)| {
            let g = g.unwrap_or_else(Vector2::zeros);
            let k = g.norm();
            let moved = if k > 0.0 && k_max > 0.0 {
                let u = -g / k;
                let s = distance_to_edge(x, &u, centre, rho);
                x + u * (k / k_max * s)
            } else {
                *x
            };
            BackupNode {
                sampled: *x,
                gradient: g,
                moved,
                energy: energy(&moved).unwrap_or(Real::INFINITY),
            }
        })
        .collect()
}

/// Pickup (step 3): with probability `p` the lowest-energy node, else a uniformly random one
/// among those with a configuration; `None` when none has one.
pub fn pickup(nodes: &[BackupNode], p: Real, uniform: &mut dyn FnMut() -> Real) -> Option<usize> {
    let finite: Vec<usize> = (0..nodes.len())
        .filter(|&i| nodes[i].energy.is_finite())
        .collect();
    if finite.is_empty() {
        return None;
    }
    // One draw decides greedy or random; the random pick draws a second number.
    if uniform() < p {
        finite
            .iter()
            .copied()
            .min_by(|&a, &b| nodes[a].energy.total_cmp(&nodes[b].energy))
    } else {
        let k = ((uniform() * finite.len() as Real) as usize).min(finite.len() - 1);
        Some(finite[k])
    }
}

/// The whole hook on a new node at `x`: the rounds of Sample/Replace/Pickup/Replace; returns the
/// replaced node and its energy (`x` and its energy when no backup node has a configuration).
pub fn energy_hook(
    x: Point2,
    energy: &mut dyn FnMut(&Point2) -> Option<Real>,
    options: &TreeEnergyOptions,
    uniform: &mut dyn FnMut() -> Real,
) -> (Point2, Real) {
    let mut current = x;
    let mut e_current = energy(&x).unwrap_or(Real::INFINITY);
    for _ in 0..options.iterations {
        let nodes = sample_and_replace(&current, energy, options, uniform);
        let Some(i) = pickup(&nodes, options.p, uniform) else {
            break;
        };
        let (next, e_next) = (nodes[i].moved, nodes[i].energy);
        let change = (e_next - e_current).abs() / e_current.abs().max(Real::MIN_POSITIVE);
        current = next;
        e_current = e_next;
        if change < options.tolerance {
            break;
        }
    }
    (current, e_current)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A bowl `E = |x − m|² + 1` with its minimum at `m` (an analytic field, gradient 2(x − m)).
    fn bowl(m: Point2) -> impl FnMut(&Point2) -> Option<Real> {
        move |x: &Point2| Some((x - m).norm_squared() + 1.0)
    }

    fn options() -> TreeEnergyOptions {
        TreeEnergyOptions {
            enabled: true,
            ..TreeEnergyOptions::default()
        }
    }

    #[test]
    fn replace_moves_every_node_down_the_gradient_by_at_most_s() {
        let m = Point2::new(1.0, 0.5);
        // The minimum is 0.036 m from the centre, outside the 0.03 m disc: no move can pass it.
        let centre = Point2::new(0.98, 0.47);
        let mut e = bowl(m);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let o = TreeEnergyOptions {
            samples: 32,
            ..options()
        };
        let nodes = sample_and_replace(&centre, &mut e, &o, &mut || rng.random::<Real>());
        let k_max = nodes.iter().map(|n| n.gradient.norm()).fold(0.0, Real::max);
        for n in &nodes {
            // The analytic gradient, not the code's: 2(x − m).
            let g = 2.0 * (n.sampled - m);
            assert!((n.gradient - g).norm() < 1e-6, "{:?} vs {g:?}", n.gradient);
            let d = n.moved - n.sampled;
            let u = -g / g.norm();
            let s = distance_to_edge(&n.sampled, &u, &centre, o.radius_m);
            // Along −k_i, of length |k_i|/|k_max| · S_i ≤ S_i, inside the disc.
            assert!((d.norm() - g.norm() / k_max * s).abs() < 1e-9);
            assert!(d.norm() <= s + 1e-12);
            assert!(d.norm() == 0.0 || d.normalize().dot(&u) > 1.0 - 1e-9);
            assert!((n.moved - centre).norm() <= o.radius_m + 1e-12);
            let (e0, e1) = (e(&n.sampled).unwrap(), e(&n.moved).unwrap());
            assert!(e1 <= e0 + 1e-12, "energy rose {e0} -> {e1}");
        }
    }

    #[test]
    fn pickup_with_p_one_takes_the_lowest_energy_node() {
        let mut e = bowl(Point2::new(-0.3, 0.2));
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let o = TreeEnergyOptions { p: 1.0, ..options() };
        for k in 0..20 {
            let centre = Point2::new(0.01 * k as Real, -0.02 * k as Real);
            let nodes = sample_and_replace(&centre, &mut e, &o, &mut || rng.random::<Real>());
            let i = pickup(&nodes, 1.0, &mut || rng.random::<Real>()).unwrap();
            let lowest = nodes.iter().map(|n| n.energy).fold(Real::INFINITY, Real::min);
            assert_eq!(nodes[i].energy, lowest);
        }
    }

    #[test]
    fn pickup_with_p_zero_is_spread_over_the_nodes() {
        let mut e = bowl(Point2::new(0.0, 0.0));
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let o = options();
        let nodes = sample_and_replace(&Point2::new(0.2, 0.1), &mut e, &o, &mut || rng.random::<Real>());
        let mut seen = vec![0usize; nodes.len()];
        for _ in 0..700 {
            seen[pickup(&nodes, 0.0, &mut || rng.random::<Real>()).unwrap()] += 1;
        }
        // 7 nodes, 700 picks: each expected 100 times; every one picked at least 50 times.
        assert!(seen.iter().all(|&c| c >= 50), "{seen:?}");
    }

    #[test]
    fn the_hook_lowers_the_energy_and_skips_points_without_configuration() {
        let m = Point2::new(0.5, 0.5);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        // One round: the minimum is outside its disc, so no move overshoots it (eq. 14 is a
        // step to the disc's edge, not a line search: a disc around the minimum can overshoot).
        let o = TreeEnergyOptions { p: 1.0, iterations: 1, ..options() };
        let x = Point2::new(0.45, 0.52);
        // No configuration left of x = 0.44: the hook never returns such a point.
        let mut field = |p: &Point2| (p.x >= 0.44).then(|| (p - m).norm_squared() + 1.0);
        let (y, ey) = energy_hook(x, &mut field, &o, &mut || rng.random::<Real>());
        assert!(y.x >= 0.44);
        assert!(ey <= (x - m).norm_squared() + 1.0);
        assert!((y - m).norm() < (x - m).norm());
    }
}
