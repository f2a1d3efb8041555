//! The energy layer (paper §4.1, eqs. 13–14, Fig. 9): a local search that moves each interior
//! vertex of the planned end-effector path, and picks its end-effector orientation, so that the
//! kinetic energy the *executed* motion spends, `∫ T dt`, is low.
//!
//! **Objective: the energy tracking will execute.** Tracking interpolates the vertex
//! orientations linearly along each segment, so the path fixes the joint rate: on a segment the
//! end effector moves along `t̂` and turns at `φ' = Δφ / L`, and `J* q' = [t̂; φ']` has one
//! solution. The layer scores a path by the model of [`super::path_energy`],
//! `∫ T dt = ∫ ṡ(s) ½ q'ᵀ H* q' ds` (Simpson nodes every ≤ 5 cm, `ṡ` from the time law of the
//! path's length, base attitudes and joints held from the tracking the search starts from). A
//! move of vertex `i` changes the direction, length and turn rate of both its segments and the
//! path's length, so it is judged by the whole path's modelled `∫ T dt` (only the two segments
//! at `i` are recomputed). Measured on the three shipped capture scenarios, the model is within
//! 1 % of the executed `∫ T dt` (0.3 % on paper_capture, tested) wherever tracking follows the
//! asked orientations.
//!
//! *Why not `T_min`.* The first version scored a vertex by the minimum-energy rate
//! `T_min(q, t̂)` (the `H*`-weighted pseudo-inverse, [`super::energy::min_energy_rate`]), the
//! lower bound over all turn rates. No tracking executes it: the orientation profile fixes the
//! null-space rate. Measured with `w_τ = 0`, its plans *raised* the executed `∫ T dt`
//! (paper_capture 1.02 → 1.28 J s, capture_base_fixed 0.54 → 0.57, capture_cluttered
//! 0.67 → 0.83) and were never kept; with this model they lower it (0.82, 0.47, 0.54).
//!
//! **Where the search starts.** The vertices' orientations, base attitudes and joints are those
//! the tracking of the input path executed ([`VertexStates::from_tracking`]), not the asked ones:
//! where the asked orientation is infeasible tracking shifts it (on capture_cluttered by up to
//! 0.2 rad), and the model must start from the motion it is compared with.
//!
//! **Feasible means trackable as asked.** Every configuration the model evaluates (the vertex
//! and every Simpson node) must be inside the joint limits, non-singular and clear of obstacles
//! by the tracking's threshold, at the held attitude *and* at the start attitude: tracking's
//! first pass solves every waypoint at the start attitude and keeps any orientation shift it
//! needs there for the rest of the path. Without the second test, a 2.5° shift near the goal of
//! paper_capture cost more torque than the layer saved and its plan was rejected.
//!
//! **Search (per interior vertex, start and goal fixed, vertices in path order).** A point's
//! orientations are the window `φ_c + m h`, `|m| ≤ M`, around the vertex's starting orientation
//! `φ_c` (the torque layer's lattice in the pipeline: ±0.2 rad in 0.01 rad steps), searched by a
//! pattern search (strides 4, 2, 1) rather than exhaustively.
//! 0. The vertex takes the best orientation of the window at its own point.
//! 1. *Sample* `samples` points uniformly in the disc of radius `radius_m` around the vertex, at
//!    the vertex's orientation.
//! 2. *Replace* each by its offset along the negative gradient of the cost, eq. 14:
//!    `D = |k_i| / |k_max| · (−k̂_i) · S_i`, `S_i` = distance from the point to the disc edge along
//!    `−k̂_i` (forward difference, 1e-4 m, orientation held).
//! 3. *Pickup* the lowest-cost replaced point with probability `pickup_probability`, else a
//!    uniformly random one (ChaCha8 seeded from the scenario seed); it then takes its best
//!    orientation of the window. Searching the orientations of every sample instead gave plans
//!    of the same executed objective on the shipped scenarios (6 seeds each) at 3–4× the time.
//! 4. *Replace* the vertex by it if that lowers the cost and the point and both edges to its
//!    neighbours are valid for the whole-arm checker ([`ArmChecker`]).
//!
//! Iterations stop after `max_iterations`, or when an accepted move lowered the cost by less
//! than `tolerance` (relative); a rejected pickup only uses up an iteration.
//!
//! Not modelled: torques. With the default weights the executed objective is mostly
//! `∫ ‖τ‖² dt`, which the layer's moves change too (new corners, new turn-rate jumps); the
//! pipeline keeps its plan only when the executed objective falls (capture/optimize.rs).

use super::arm_checker::ArmChecker;
use super::path_energy::{model_vertices, ModelVertex, Node, PathModel, Segment, VertexStates};
use super::planar_arm::wrap;
use crate::error::{Error, Result};
use crate::math::{Point2, Real, Vector2};
use crate::planning::StateValidityChecker;
use crate::trajectory::time_law::TimeLawOptions;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Options of the energy layer (spec section `optimization`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyOptions {
    /// Radius of the sampling disc around a vertex (m), > 0.
    pub radius_m: Real,
    /// Candidate points per iteration (≥ 1).
    pub samples: usize,
    /// Probability of picking the lowest-cost candidate (else a random one), in [0, 1].
    pub pickup_probability: Real,
    /// Iterations per vertex (≥ 1).
    pub max_iterations: usize,
    /// Relative cost decrease below which a vertex counts as converged, > 0.
    pub tolerance: Real,
    /// Orientations tried at a point: `φ_c + m h`, `|m| ≤ orientation_steps`, with `φ_c` the
    /// vertex's starting orientation and `h = orientation_step_rad` (the torque layer's window;
    /// docs/decisions.md says why not the whole grid).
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

/// The path the energy layer starts from, with what its tracking executed at each vertex.
#[derive(Debug, Clone, Copy)]
pub struct EnergyInput<'a> {
    /// Vertices (m, inertial), first = start, last = goal.
    pub path: &'a [Point2],
    /// What tracking executed there.
    pub states: &'a VertexStates,
    /// Distance every body keeps from obstacles at the model's configurations (m): the
    /// tracking's, so that tracking follows the chosen orientations.
    pub threshold: Real,
    /// The time law the path will be timed with.
    pub time_law: TimeLawOptions,
}

/// Result of [`energy_layer`].
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyLayerOutput {
    /// The path with moved interior vertices (m, inertial).
    pub path: Vec<Point2>,
    /// End-effector orientation per vertex (rad): the chosen one at interior vertices, the
    /// input's at the start and the goal.
    pub phis: Vec<Real>,
    /// Modelled `∫ T dt` of the whole path (J s) before vertex i's search (NaN at the ends, and
    /// everywhere when the model cannot evaluate the input path).
    pub energy_before: Vec<Real>,
    /// The same after vertex i's search (= `energy_before[i + 1]`).
    pub energy_after: Vec<Real>,
    /// Accepted changes (a new point, or a new orientation at the same point) over all vertices.
    pub moves: usize,
}

/// A candidate for one vertex: the vertex, its configuration, both its segments and the
/// modelled `∫ T dt` of the path with it.
#[derive(Debug, Clone)]
struct Trial {
    vertex: ModelVertex,
    node: Node,
    incoming: Segment,
    outgoing: Segment,
    cost: Real,
}

/// The path as the search holds it: vertices, their configurations and segments.
struct Search<'m, 'l> {
    model: &'m mut PathModel<'l>,
    vertices: Vec<ModelVertex>,
    nodes: Vec<Node>,
    segments: Vec<Segment>,
}

impl Search<'_, '_> {
    /// The modelled `∫ T dt` of the current path.
    fn cost(&self) -> Real {
        self.model.cost(self.segments.iter())
    }

    /// Vertex `i` (interior) at `p` with orientation `phi`, the other vertices as they are;
    /// `None` when a configuration of its segments is infeasible.
    fn trial(&mut self, i: usize, p: &Point2, phi: Real) -> Option<Trial> {
        let vertex = ModelVertex {
            point: *p,
            phi,
            ..self.vertices[i]
        };
        let (prev, next) = (self.vertices[i - 1], self.vertices[i + 1]);
        // Every configuration first, the dynamics only for a feasible candidate.
        let c =
            self.model
                .configuration(&vertex.point, vertex.phi, vertex.theta0, &vertex.joints)?;
        let inner_in = self.model.interior(&prev, &self.nodes[i - 1].q, &vertex)?;
        let inner_out = self.model.interior(&vertex, &c.q, &next)?;
        let node = self.model.frame(&c)?;
        let incoming =
            self.model
                .segment_from(&prev, &self.nodes[i - 1], &vertex, &node, &inner_in)?;
        let outgoing =
            self.model
                .segment_from(&vertex, &node, &next, &self.nodes[i + 1], &inner_out)?;
        let before = &self.segments[..i - 1];
        let after = &self.segments[i + 1..];
        let cost = self
            .model
            .cost(before.iter().chain([&incoming, &outgoing]).chain(after));
        Some(Trial {
            vertex,
            node,
            incoming,
            outgoing,
            cost,
        })
    }

    /// The lowest-cost trial of vertex `i` at `p` over the orientation lattice `window`: a
    /// pattern search from the lattice orientation nearest `hint`, in strides of [`STRIDE`], then
    /// half, ..., 1 lattice steps (the cost is smooth in the orientation: about 7–10 trials
    /// instead of all 2M + 1). When the start is infeasible the nearest feasible orientation at
    /// the first stride is the start; a point with none is given up.
    fn best(&mut self, i: usize, p: &Point2, window: &Window, hint: Real) -> Option<Trial> {
        let start = window.nearest(hint) as isize;
        let (mut m, mut t) = (0..=2 * window.len() as isize / STRIDE)
            .map(|k| start + STRIDE * if k % 2 == 1 { k / 2 + 1 } else { -(k / 2) })
            .filter(|&m| window.contains(m))
            .find_map(|m| self.trial(i, p, window.at(m)).map(|t| (m, t)))?;
        let mut stride = STRIDE;
        loop {
            let better = [stride, -stride].into_iter().find_map(|d| {
                let next = m + d;
                if !window.contains(next) {
                    return None;
                }
                self.trial(i, p, window.at(next))
                    .filter(|c| c.cost < t.cost)
                    .map(|c| (next, c))
            });
            match better {
                Some((next, c)) => (m, t) = (next, c),
                None if stride == 1 => return Some(t),
                None => stride /= 2,
            }
        }
    }

    /// Forward-difference gradient (J s/m, step 1e-4 m) of the cost w.r.t. the point of `t` with
    /// its orientation held; zero when a shifted configuration is infeasible.
    fn gradient(&mut self, i: usize, t: &Trial) -> Vector2 {
        const H: Real = 1e-4;
        let mut g = [0.0; 2];
        for (axis, slot) in g.iter_mut().enumerate() {
            let mut shifted = t.vertex.point;
            shifted[axis] += H;
            let Some(ts) = self.trial(i, &shifted, t.vertex.phi) else {
                return Vector2::zeros();
            };
            *slot = (ts.cost - t.cost) / H;
        }
        Vector2::new(g[0], g[1])
    }

    /// Makes `t` vertex `i`.
    fn accept(&mut self, i: usize, t: Trial) {
        self.vertices[i] = t.vertex;
        self.nodes[i] = t.node;
        self.segments[i - 1] = t.incoming;
        self.segments[i] = t.outgoing;
    }
}

/// The first stride (lattice steps) of the orientation search.
const STRIDE: isize = 4;

/// The orientations a vertex may take: `φ_c + m h`, `m = −M..=M` (index `m + M`).
struct Window {
    centre: Real,
    step: Real,
    steps: usize,
}

impl Window {
    fn len(&self) -> usize {
        2 * self.steps + 1
    }

    fn contains(&self, k: isize) -> bool {
        (0..self.len() as isize).contains(&k)
    }

    /// The orientation of index `k` (in the window).
    fn at(&self, k: isize) -> Real {
        self.centre + (k - self.steps as isize) as Real * self.step
    }

    /// The index of the lattice orientation nearest `phi` (clamped to the window).
    fn nearest(&self, phi: Real) -> usize {
        let m = ((phi - self.centre) / self.step).round() + self.steps as Real;
        m.clamp(0.0, (2 * self.steps) as Real) as usize
    }
}

/// Distance from `c` along unit `d` to the circle of radius `r` around `centre` (c inside).
fn to_edge(c: &Point2, d: &Vector2, centre: &Point2, r: Real) -> Real {
    let w = c - centre;
    let b = w.dot(d);
    let disc = b * b - (w.norm_squared() - r * r);
    (-b + disc.max(0.0).sqrt()).max(0.0)
}

/// A point drawn uniformly in the disc of radius `r` around `centre`.
fn sample_disc(rng: &mut ChaCha8Rng, centre: &Point2, r: Real) -> Point2 {
    let rad = r * rng.random::<Real>().sqrt();
    let ang = std::f64::consts::TAU * rng.random::<Real>();
    centre + Vector2::new(rad * ang.cos(), rad * ang.sin())
}

/// Steps 1–2: `samples` points of the disc of radius `r` around vertex `i`, each at the vertex's
/// orientation and then moved along its negative cost gradient (eq. 14), `|k_j| / |k_max|` of
/// the way to the edge of the disc (kept where it was when the moved point is infeasible).
fn sample_and_replace(
    search: &mut Search<'_, '_>,
    rng: &mut ChaCha8Rng,
    i: usize,
    samples: usize,
    r: Real,
) -> Vec<Trial> {
    let centre = search.vertices[i].point;
    let phi = search.vertices[i].phi;
    let mut sampled: Vec<(Trial, Vector2)> = Vec::with_capacity(samples);
    for _ in 0..samples {
        let c = sample_disc(rng, &centre, r);
        if let Some(t) = search.trial(i, &c, phi) {
            let g = search.gradient(i, &t);
            sampled.push((t, g));
        }
    }
    let k_max = sampled.iter().map(|(_, g)| g.norm()).fold(0.0, Real::max);
    sampled
        .into_iter()
        .map(|(t, g)| {
            let gn = g.norm();
            if k_max > 0.0 && gn > 0.0 {
                let d = -g / gn;
                let c = t.vertex.point;
                let target = c + d * (gn / k_max * to_edge(&c, &d, &centre, r));
                if let Some(moved) = search.trial(i, &target, phi) {
                    return moved;
                }
            }
            t
        })
        .collect()
}

/// Step 3: the lowest-cost trial with probability `p`, else a uniformly random one (both draws
/// are taken either way, so the random stream does not depend on the costs).
fn pickup(rng: &mut ChaCha8Rng, trials: Vec<Trial>, p: Real) -> Option<Trial> {
    if trials.is_empty() {
        return None;
    }
    let u = rng.random::<Real>();
    let k = rng.random_range(0..trials.len());
    let index = if u < p {
        (0..trials.len())
            .min_by(|&a, &b| trials[a].cost.total_cmp(&trials[b].cost))
            .unwrap_or(0)
    } else {
        k
    };
    trials.into_iter().nth(index)
}

/// Runs the energy layer on `input` with the whole-arm `checker` of the tree; deterministic
/// for a `seed`.
pub fn energy_layer(
    checker: &ArmChecker<'_>,
    input: &EnergyInput<'_>,
    options: &EnergyOptions,
    seed: u64,
) -> Result<EnergyLayerOutput> {
    options.validate()?;
    let path = input.path;
    let vertices = model_vertices(path, input.states)?;
    let n = path.len();
    let mut out = EnergyLayerOutput {
        path: path.to_vec(),
        phis: input.states.phis.clone(),
        energy_before: vec![Real::NAN; n],
        energy_after: vec![Real::NAN; n],
        moves: 0,
    };
    let mut model = PathModel::new(
        checker.layer(),
        checker.settings().branch,
        input.threshold,
        input.time_law,
    );
    // The model needs every configuration of the input path; without them there is nothing to
    // compare a move with. The input is what tracking executed, so it is evaluated as it is.
    let Some((nodes, segments)) = model.segments(&vertices) else {
        return Ok(out);
    };
    // Tracking's first pass solves every waypoint at the start attitude and keeps, for the rest
    // of the path, any orientation shift it needs there (layers::tracking): an orientation
    // that is not feasible at the start attitude is not executed as asked. Measured on
    // paper_capture, such a shift near the goal (one 2.5° step) cost more torque than the layer
    // saved.
    model.set_first_pass(Some(checker.settings().theta_pred));
    let mut search = Search {
        model: &mut model,
        vertices,
        nodes,
        segments,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for i in 1..n.saturating_sub(1) {
        let window = Window {
            centre: search.vertices[i].phi,
            step: options.orientation_step_rad,
            steps: options.orientation_steps,
        };
        out.energy_before[i] = search.cost();
        let (moves, cost) = search_vertex(&mut search, checker, &mut rng, i, &window, options);
        out.moves += moves;
        out.path[i] = search.vertices[i].point;
        out.phis[i] = wrap(search.vertices[i].phi);
        out.energy_after[i] = cost;
    }
    Ok(out)
}

/// The local search of interior vertex `i` (steps 0–4 of the module documentation); returns
/// the accepted changes and the cost after them.
fn search_vertex(
    search: &mut Search<'_, '_>,
    checker: &ArmChecker<'_>,
    rng: &mut ChaCha8Rng,
    i: usize,
    window: &Window,
    options: &EnergyOptions,
) -> (usize, Real) {
    let (prev, next) = (search.vertices[i - 1].point, search.vertices[i + 1].point);
    let mut cost = search.cost();
    let mut moves = 0;
    // Step 0: the best orientation at the vertex's own point.
    let (p, phi) = (search.vertices[i].point, search.vertices[i].phi);
    if let Some(t) = search.best(i, &p, window, phi).filter(|t| t.cost < cost) {
        cost = t.cost;
        search.accept(i, t);
        moves += 1;
    }
    for _ in 0..options.max_iterations {
        let moved = sample_and_replace(search, rng, i, options.samples, options.radius_m);
        let Some(pick) = pickup(rng, moved, options.pickup_probability) else {
            continue;
        };
        // The picked point with its best orientation (the samples were screened at the
        // vertex's orientation: a full orientation search for each would cost 3× as much).
        let p_new = pick.vertex.point;
        let pick = search
            .best(i, &p_new, window, pick.vertex.phi)
            .filter(|t| t.cost < pick.cost)
            .unwrap_or(pick);
        // Step 4: replace the vertex when it lowers the cost and the checker accepts the point
        // and both edges.
        if pick.cost < cost
            && checker.is_valid(&p_new)
            && checker.is_motion_valid(&prev, &p_new)
            && checker.is_motion_valid(&p_new, &next)
        {
            let gain = (cost - pick.cost) / cost.abs().max(1e-300);
            cost = pick.cost;
            search.accept(i, pick);
            moves += 1;
            if gain < options.tolerance {
                break;
            }
        }
    }
    (moves, cost)
}
