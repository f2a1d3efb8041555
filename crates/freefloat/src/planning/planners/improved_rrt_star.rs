//! The improved RRT* of Liu, Guo & Gill (2025, §3.1.1): RRT* with
//!
//! (a) probabilistic goal-biased sampling (Def. 1, eq. 7): with `p ~ U[0, 1]`, the sample is the
//!     goal when `p > ε` and a uniform state otherwise;
//! (b) the fast-growing strategy (Def. 2, eq. 8): three exploring nodes at 1×, 2× and 3× the step
//!     from the parent; the farthest feasible one becomes the new state. When one fails there is
//!     an obstacle near the parent and the planner switches to the detailed mode: the new state
//!     is marked, and growth from marked states uses the small step `detail_step_factor · step`
//!     (for its exploring nodes too), so branches creep along obstacles;
//! (c) the steer function with a live direction library (Def. 3, eqs. 9–11): when a branch is
//!     pruned (even the smallest step collides), its parent becomes the terminal state; the
//!     planner first tries the goal direction from it; if that fails it opens a library of `N`
//!     directions uniformly spaced in [0, 2π) and, in the following iterations, grows from the
//!     terminal state along a direction drawn uniformly from the library. After each failure it
//!     removes a Gaussian-shaped group around the failed direction: each remaining direction at
//!     angular distance Δ goes with probability `exp(−Δ² / 2σ²)` (the failed one always goes).
//!     The session ends at the first success or when the library is empty;
//! (d) RRT*'s choose-parent and rewire for every new state.
//!
//! Each of (a)–(c) can be switched off: without (a) sampling is RRT*'s (goal bias 0.05); without
//! (b) every extension is one plain step; without (c) a pruned branch is simply dropped.
//!
//! Beyond the paper (docs/decisions.md, measured in docs/benchmarks.md), each switchable:
//! (e) adaptive goal bias: the goal probability `1 − ε` halves (down to RRT*'s 0.05) after each
//!     goal-directed iteration that does not bring the tree closer to the goal, and returns to
//!     `1 − ε` as soon as any iteration does, so a goal behind a wall (slalom, bug trap) stops
//!     eating half the iterations while an open goal keeps its pull;
//! (f) informed sampling: once a solution of cost `c` exists, samples are drawn uniformly in
//!     the ellipse of states that can still shorten it (Informed RRT*; before, (a) had nothing
//!     left to aim at and sampling was uniform over the whole world);
//! (g) pruning: each time the best cost drops by 1 %, the subtrees wholly outside that
//!     ellipse are removed, so neighbour queries and rewiring work on useful states only;
//! (h) adaptive σ: within one steer session σ doubles after each failed direction (up to
//!     π/2), so a wide obstacle empties the library in a few iterations;
//! (i) a two-tree first phase (`bidirectional`, `connect_phase.rs`): RRT-Connect with (a) and
//!     (b) finds the first path; the RRT* tree then starts from that path (its states seed the
//!     tree) and refines it with (b)–(d) and (f)–(h);
//! (j) tightening (`tighten`, `tighten.rs`): each new best path is pulled taut within its
//!     homotopy class (densify, shortcut, slide vertices onto corners), cut where it enters the
//!     goal disc, and seeded into the tree, so the first solution is reported already
//!     tightened (on a budget, and only until it is provably within 1 % of the optimum; the
//!     rest of its passes follow in the RRT* phase) and rewiring works from the tight path;
//! (k) restarts (`restarts`): once the best path is tight, the two-tree phase runs again with
//!     its uniform samples drawn from the informed ellipse, for at most as many iterations as
//!     the first phase (≥ 200), whenever the RRT* phase has had 50 iterations more than all
//!     restarts together; its path, tightened, replaces the best when it is shorter (another
//!     homotopy class). Needs (i).

use super::common::{check_probability, check_step, check_step_named, growth_of, sample, Closest};
use super::connect_phase::{connect, ConnectSettings};
use super::direction_library::DirectionLibrary;
use super::informed::InformedSet;
use super::rewire::{check_rewire_factor, GoalNodes, Neighborhood, Rewirer, MAX_REWIRE_FACTOR};
use super::tighten::{densify, end_at_goal_disc, Taut};
use crate::error::{Error, Result};
use crate::geometry::Bounds;
use crate::math::{Point2, Real, Vector2};
use crate::planning::context::RunContext;
use crate::planning::options::{unknown, OptionValue};
use crate::planning::path::path_length;
use crate::planning::planner::{Growth, Planner};
use crate::planning::tree::Tree;
use std::f64::consts::PI;

/// Options of [`ImprovedRrtStar`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ImprovedRrtStarOptions {
    /// Base step (m): exploring nodes sit at 1×, 2×, 3× this from the parent.
    pub step: Real,
    /// ε of eq. 7: probability of a uniform sample (the goal is sampled with probability 1 − ε).
    pub epsilon: Real,
    /// (a) probabilistic goal-biased sampling on/off.
    pub goal_sampling: bool,
    /// (b) fast-growing strategy (exploring nodes + detailed mode) on/off.
    pub fast_growing: bool,
    /// Small step of the detailed mode as a fraction of `step`, in (0, 1].
    pub detail_step_factor: Real,
    /// (c) steer function with the live direction library on/off.
    pub steer_library: bool,
    /// N, the number of directions in the library.
    pub directions: usize,
    /// σ of the Gaussian removal around a failed direction (rad).
    pub sigma_rad: Real,
    /// RRT*'s neighbourhood for choose-parent and rewire.
    pub neighborhood: Neighborhood,
    /// Factor (≥ 1) on the neighbourhood constants.
    pub rewire_factor: Real,
    /// (e) goal bias that backs off while goal-directed iterations make no progress.
    pub adaptive_goal_bias: bool,
    /// (f) informed sampling after the first solution.
    pub informed: bool,
    /// (g) pruning of the states that cannot improve the solution.
    pub prune: bool,
    /// (h) σ doubled after each failed direction of a steer session.
    pub adaptive_sigma: bool,
    /// (i) two-tree (connect) first phase whose path seeds the RRT* tree.
    pub bidirectional: bool,
    /// (j) tightening of each new best path before it is reported and seeded.
    pub tighten: bool,
    /// (k) restarts of the two-tree phase in the informed set after the first solution.
    pub restarts: bool,
}

impl Default for ImprovedRrtStarOptions {
    /// Step 2 m (exploring nodes 2, 4, 6 m), ε = 0.5, detailed step 0.25 × step, N = 72
    /// directions (5° apart), σ = 0.2 rad (≈ 11°), k-nearest with factor 1.1; all of (a)–(c)
    /// and (e)–(k) on.
    fn default() -> Self {
        ImprovedRrtStarOptions {
            step: 2.0,
            epsilon: 0.5,
            goal_sampling: true,
            fast_growing: true,
            detail_step_factor: 0.25,
            steer_library: true,
            directions: 72,
            sigma_rad: 0.2,
            neighborhood: Neighborhood::KNearest,
            rewire_factor: 1.1,
            adaptive_goal_bias: true,
            informed: true,
            prune: true,
            adaptive_sigma: true,
            bidirectional: true,
            tighten: true,
            restarts: true,
        }
    }
}

impl ImprovedRrtStarOptions {
    /// Option keys.
    pub const KEYS: &'static [&'static str] = &[
        "step",
        "epsilon",
        "goal_sampling",
        "fast_growing",
        "detail_step_factor",
        "steer_library",
        "directions",
        "sigma_rad",
        "neighborhood",
        "rewire_factor",
        "adaptive_goal_bias",
        "informed",
        "prune",
        "adaptive_sigma",
        "bidirectional",
        "tighten",
        "restarts",
    ];

    /// Sets one option by key.
    pub fn set(&mut self, key: &str, value: &OptionValue) -> Result<()> {
        match key {
            "step" => self.step = value.as_number(key, 0.0, Real::INFINITY, true)?,
            "epsilon" => self.epsilon = value.as_number(key, 0.0, 1.0, false)?,
            "goal_sampling" => self.goal_sampling = value.as_bool(key)?,
            "fast_growing" => self.fast_growing = value.as_bool(key)?,
            "detail_step_factor" => {
                self.detail_step_factor = value.as_number(key, 0.0, 1.0, true)?
            }
            "steer_library" => self.steer_library = value.as_bool(key)?,
            "directions" => self.directions = value.as_count(key, 4, 100_000)?,
            "sigma_rad" => self.sigma_rad = value.as_number(key, 0.0, PI, true)?,
            "neighborhood" => self.neighborhood = Neighborhood::parse(key, value)?,
            "rewire_factor" => {
                self.rewire_factor = value.as_number(key, 1.0, MAX_REWIRE_FACTOR, false)?
            }
            "adaptive_goal_bias" => self.adaptive_goal_bias = value.as_bool(key)?,
            "informed" => self.informed = value.as_bool(key)?,
            "prune" => self.prune = value.as_bool(key)?,
            "adaptive_sigma" => self.adaptive_sigma = value.as_bool(key)?,
            "bidirectional" => self.bidirectional = value.as_bool(key)?,
            "tighten" => self.tighten = value.as_bool(key)?,
            "restarts" => self.restarts = value.as_bool(key)?,
            _ => return Err(unknown("improved_rrt_star", key, Self::KEYS)),
        }
        Ok(())
    }

    /// The paper's planner: (a)–(d) as the defaults, (e)–(k) off.
    pub fn paper() -> Self {
        ImprovedRrtStarOptions {
            adaptive_goal_bias: false,
            informed: false,
            prune: false,
            adaptive_sigma: false,
            bidirectional: false,
            tighten: false,
            restarts: false,
            ..Default::default()
        }
    }
}

/// Widest σ (rad) of the adaptive removal (h): a quarter turn.
const MAX_ADAPTIVE_SIGMA: Real = PI / 2.0;

/// Smallest goal probability of the adaptive goal bias: plain RRT*'s goal bias.
const MIN_GOAL_PROBABILITY: Real = 0.05;

/// Relative drop of the best cost that triggers a pruning pass (each pass is linear in the
/// tree size, so it runs once per 1 % gained, not at every improvement).
const PRUNE_GAIN: Real = 0.01;

/// Motion checks the tightening of the first path may make before the first solution is
/// reported, at least: on top of as many checks as the two-tree phase made (so the report comes
/// at most about twice as late as the raw path would have). The remaining passes run one per
/// iteration of the RRT* phase, each improvement reported.
const FIRST_TIGHTEN_CHECKS: u64 = 64;

/// The first path's tightening stops before its budget once the path is provably within this
/// fraction of the optimum: its length is at most `1 + PROVABLY_TIGHT` times the straight-line
/// distance from the start to the goal disc, a lower bound of every path's length. In open
/// and cluttered worlds, whose optimum is close to the straight line, the shortcut over the
/// raw path's vertices usually gets there and the passes (several checks per step of length)
/// are left to the RRT* phase.
const PROVABLY_TIGHT: Real = 0.01;

/// (k): a restart runs when the RRT* phase has had this many iterations more than all restarts
/// together (restarts get at most half of the iterations after the first solution).
const RESTART_EVERY: u64 = 50;
/// (k): iterations a restart may use at least.
const MIN_RESTART_ITERATIONS: u64 = 200;

/// The two-tree phase's settings from the options.
fn connect_settings(
    o: &ImprovedRrtStarOptions,
    max_iterations: u64,
    informed: Option<InformedSet>,
) -> ConnectSettings {
    ConnectSettings {
        step: o.step,
        fast_growing: o.fast_growing,
        goal_sampling: o.goal_sampling,
        adaptive_goal_bias: o.adaptive_goal_bias,
        epsilon: o.epsilon,
        max_iterations,
        informed,
    }
}

/// Relative margin by which the tree's best path must beat the best tightened path before it
/// is tightened in turn (j): a tightened path is locally shortest, so a tree path that beats it
/// by more than rounding has found a shorter way.
const TIGHTEN_GAIN: Real = 1e-3;

/// The improved RRT*.
#[derive(Debug, Clone)]
pub struct ImprovedRrtStar {
    options: ImprovedRrtStarOptions,
}

impl ImprovedRrtStar {
    /// The improved RRT* with `options`.
    pub fn new(options: ImprovedRrtStarOptions) -> Self {
        ImprovedRrtStar { options }
    }
}

/// An open steer session: the terminal state whose branch was pruned. Its directions are in
/// [`Grower::library`].
struct Session {
    node: u32,
    /// σ (rad) of the next removal: the option's σ, doubled after each failure with (h).
    sigma: Real,
}

struct Grower<'o> {
    o: &'o ImprovedRrtStarOptions,
    tree: Tree,
    /// Detailed-mode mark per node (an exploring node failed when it was created).
    detailed: Vec<bool>,
    rewirer: Rewirer,
    goals: GoalNodes,
    closest: Closest,
    session: Option<Session>,
    library: DirectionLibrary,
}

impl Grower<'_> {
    /// Grows from `from` along unit `u` for at most `max_len` (m): the farthest feasible
    /// exploring node, or the detailed small step, or `None` when the branch is pruned.
    /// Returns the new point and whether it is created in detailed mode.
    fn explore(
        &self,
        ctx: &mut RunContext<'_>,
        from: u32,
        u: Vector2,
        max_len: Real,
    ) -> Option<(Point2, bool)> {
        let p = self.tree.point(from);
        let small = self.o.step * self.o.detail_step_factor;
        if !self.o.fast_growing {
            let q = p + u * self.o.step.min(max_len);
            return ctx.is_motion_valid(&p, &q).then_some((q, false));
        }
        let base = if self.detailed[from as usize] {
            small
        } else {
            self.o.step
        };
        let mut last = Real::INFINITY;
        // Farthest first: a valid 3× motion contains the 1× and 2× ones (same ray), so one check
        // usually settles it.
        for i in (1..=3).rev() {
            let d = (i as Real * base).min(max_len);
            if d >= last {
                continue; // the target is closer than this exploring node: same point as before
            }
            last = d;
            let q = p + u * d;
            if ctx.is_motion_valid(&p, &q) {
                return Some((q, i < 3 && d < max_len));
            }
        }
        if base > small && small < last {
            let q = p + u * small.min(max_len);
            if ctx.is_motion_valid(&p, &q) {
                return Some((q, true));
            }
        }
        None
    }

    /// Seeds the tree with `path` (from the start, every segment valid): its points, densified
    /// to the step, become a chain of states from the root; a point that already is a state is
    /// reused (and re-parented onto the chain when that is cheaper). Each new edge is checked
    /// (a densified point is only within rounding of its segment); seeding stops at a failure.
    fn seed(&mut self, ctx: &mut RunContext<'_>, path: &[Point2]) {
        let goal = ctx.problem.goal;
        let mut prev = 0u32;
        for p in densify(path, self.o.step).into_iter().skip(1) {
            let from = self.tree.point(prev);
            let cost = self.tree.cost(prev) + (p - from).norm();
            let existing = self
                .tree
                .nn
                .nearest(&p)
                .filter(|&(_, d)| d == 0.0)
                .map(|(n, _)| n);
            if let Some(q) = existing {
                // A cheaper parent cannot be a descendant of q (its cost would exceed q's).
                if q != 0 && cost < self.tree.cost(q) - 1e-12 {
                    if !ctx.is_motion_valid(&from, &p) {
                        return;
                    }
                    self.tree.reparent(q, prev);
                }
                prev = q;
                continue;
            }
            if !ctx.is_motion_valid(&from, &p) {
                return;
            }
            let id = self.tree.add(p, prev);
            self.detailed.push(false);
            self.closest.offer(id, &p, &goal);
            if ctx.problem.in_goal(&p) {
                self.goals.push(id);
            }
            prev = id;
        }
    }

    /// Starts tightening `path` (j), aimed at the goal's centre: the path's last state is
    /// anywhere in the goal disc, and the path is cut where it enters the disc when published.
    fn taut(ctx: &mut RunContext<'_>, path: &[Point2]) -> Taut {
        let goal = ctx.problem.goal;
        let mut p = path.to_vec();
        if let Some(&last) = p.last() {
            if last != goal && ctx.is_motion_valid(&last, &goal) {
                p.push(goal);
            }
        }
        Taut::new(p)
    }

    /// Passes of `taut` until it is done or `budget` more motion checks have been made.
    fn tighten_for(&self, ctx: &mut RunContext<'_>, taut: &mut Taut, budget: u64) {
        let until = ctx.motion_checks() + budget;
        while !taut.done() && ctx.motion_checks() < until {
            taut.pass(ctx, self.o.step);
        }
    }

    /// The first path's tightening before its report (j): nothing when the path is provably
    /// tight already (see [`PROVABLY_TIGHT`]); else the shortcut over its vertices, one slide,
    /// then passes, each step only while the path is not provably tight, and the passes only
    /// until it is done or `budget` more motion checks have been made.
    fn tighten_first(&self, ctx: &mut RunContext<'_>, taut: &mut Taut, budget: u64) {
        let (start, goal, tol) = (
            ctx.problem.start,
            ctx.problem.goal,
            ctx.problem.goal_tolerance,
        );
        let lower = ((goal - start).norm() - tol).max(0.0);
        // A path that ends at the goal's centre is cut at least `tol` shorter when published
        // (the part inside the disc is at least as long as its radius).
        let cut = if taut.path().last() == Some(&goal) {
            tol
        } else {
            0.0
        };
        let tight = |t: &Taut| t.length() - cut <= (1.0 + PROVABLY_TIGHT) * lower;
        if tight(taut) {
            return;
        }
        taut.shortcut_vertices(ctx);
        if !tight(taut) {
            taut.slide_vertices(ctx);
        }
        // The budget is the passes' own: a path the cheap steps leave short of the bound gets
        // as many passes as before they existed.
        let until = ctx.motion_checks() + budget;
        while !taut.done() && !tight(taut) && ctx.motion_checks() < until {
            taut.pass(ctx, self.o.step);
        }
    }

    /// The path of `taut` cut at the goal disc, and its length (m).
    fn publish(ctx: &mut RunContext<'_>, taut: &Taut) -> (Vec<Point2>, Real) {
        let (goal, tol) = (ctx.problem.goal, ctx.problem.goal_tolerance);
        let p = end_at_goal_disc(ctx, taut.path(), &goal, tol);
        let len = path_length(&p);
        (p, len)
    }

    fn add(
        &mut self,
        ctx: &mut RunContext<'_>,
        q: Point2,
        parent: u32,
        detailed: bool,
    ) -> Option<u32> {
        // The checker's tree-growth hook (the paper's energy layer; identity by default).
        let q = ctx.refine_new_state(&self.tree.point(parent), q);
        let id = self.rewirer.insert(&mut self.tree, ctx, q, parent)?;
        self.rewirer.rewire(&mut self.tree, ctx, id);
        self.detailed.push(detailed);
        let goal = ctx.problem.goal;
        self.closest.offer(id, &q, &goal);
        if ctx.problem.in_goal(&q) {
            self.goals.push(id);
        }
        Some(id)
    }

    /// Opens a steer session at `node` after the directions in `failed` (rad) failed.
    fn open_session(&mut self, ctx: &mut RunContext<'_>, node: u32, failed: &[Real]) {
        self.library.reset();
        for &angle in failed {
            self.library
                .remove_around(angle, self.o.sigma_rad, None, || ctx.uniform());
        }
        if self.library.remaining() > 0 {
            self.session = Some(Session {
                node,
                sigma: self.o.sigma_rad,
            });
        }
    }

    /// One iteration of an open steer session: grow along a direction drawn from the library;
    /// on failure remove the Gaussian group around it and keep the session open.
    fn steer_step(&mut self, ctx: &mut RunContext<'_>, s: Session) {
        if !self.tree.is_alive(s.node) {
            return; // pruned (g): nothing better can grow from it
        }
        let Some(j) = self.library.draw(ctx.uniform()) else {
            return;
        };
        let theta = self.library.angle(j);
        let u = Vector2::new(theta.cos(), theta.sin());
        if let Some((q, detailed)) = self.explore(ctx, s.node, u, Real::INFINITY) {
            self.add(ctx, q, s.node, detailed);
            return; // session over
        }
        self.library
            .remove_around(theta, s.sigma, Some(j), || ctx.uniform());
        if self.library.remaining() > 0 {
            let sigma = if self.o.adaptive_sigma {
                // Every failure in a row says the obstacle spans more directions than σ
                // covers: widen the removal so the session ends in O(log N) iterations
                // instead of sweeping the blocked half-plane 11° at a time.
                (s.sigma * 2.0).min(MAX_ADAPTIVE_SIGMA)
            } else {
                s.sigma
            };
            self.session = Some(Session { sigma, ..s });
        }
    }
}

impl Planner for ImprovedRrtStar {
    fn name(&self) -> &'static str {
        "improved_rrt_star"
    }

    fn validate(&self, bounds: &Bounds) -> Result<()> {
        let o = &self.options;
        check_step(o.step, bounds)?;
        check_probability("epsilon", o.epsilon)?;
        if !(o.detail_step_factor > 0.0 && o.detail_step_factor <= 1.0) {
            return Err(Error::invalid(
                "detail_step_factor",
                o.detail_step_factor,
                "a fraction in (0, 1]",
            ));
        }
        // The detailed mode's small step must make progress too.
        check_step_named(
            "detail_step_factor × step",
            o.step * o.detail_step_factor,
            bounds,
        )?;
        if o.directions < 4 {
            return Err(Error::invalid("directions", o.directions, "an integer ≥ 4"));
        }
        if !(o.sigma_rad.is_finite() && o.sigma_rad > 0.0) {
            return Err(Error::invalid("sigma_rad", o.sigma_rad, "an angle > 0 rad"));
        }
        check_rewire_factor(o.rewire_factor)
    }

    fn grow(&self, ctx: &mut RunContext<'_>) -> Growth {
        let o = &self.options;
        let start = ctx.problem.start;
        let goal = ctx.problem.goal;
        let mut g = Grower {
            o,
            tree: Tree::new(start, 4096),
            detailed: vec![false],
            rewirer: Rewirer::new(o.neighborhood, o.rewire_factor, ctx.free_area()),
            goals: GoalNodes::new(),
            closest: Closest::new((start - goal).norm()),
            session: None,
            library: DirectionLibrary::new(o.directions),
        };
        // (f), (g): the informed set of the best solution, and when it was last pruned.
        let tol = ctx.problem.goal_tolerance;
        let mut informed: Option<InformedSet> = None;
        let mut pruned_at = Real::INFINITY;
        let (mut order, mut keep) = (Vec::new(), Vec::new());
        // (j): the best tightened path and its length (m), and the tree cost last tightened.
        let mut best_path: Option<(Vec<Point2>, Real)> = None;
        let mut tightened_at = Real::INFINITY;
        // (j): the path being tightened, one pass per iteration until it is done.
        let mut taut: Option<Taut> = None;
        // Nearest-neighbour queries of the connect phase's trees.
        let mut connect_queries = 0;
        // (k): iterations of the first two-tree phase (a restart's budget), and the iterations
        // all restarts used so far.
        let mut first_connect_iterations = 0;
        let mut restart_iterations = 0;
        if ctx.problem.in_goal(&start) {
            g.goals.push(0);
            ctx.report_solution(0.0);
        } else if o.bidirectional {
            let out = connect(ctx, &connect_settings(o, u64::MAX, None));
            first_connect_iterations = ctx.iterations;
            connect_queries = out.trees.iter().map(|t| t.nn.queries).sum::<u64>();
            let Some(raw) = out.path else {
                let approximate = Some(out.trees[0].path_to(out.closest.node));
                return growth_of(&[&out.trees[0], &out.trees[1]], None, approximate);
            };
            let (path, cost) = if o.tighten {
                let mut t = Grower::taut(ctx, &raw);
                let budget = ctx.motion_checks() + FIRST_TIGHTEN_CHECKS;
                g.tighten_first(ctx, &mut t, budget);
                let published = Grower::publish(ctx, &t);
                taut = Some(t);
                published
            } else {
                let cost = path_length(&raw);
                (raw, cost)
            };
            ctx.report_solution(cost);
            g.seed(ctx, &path);
            best_path = Some((path, cost));
            if o.informed || o.prune {
                informed = Some(InformedSet::new(start, goal, tol, cost));
            }
        }
        // (e): a goal sample when `uniform() > threshold`; the paper's threshold is ε.
        let mut threshold = o.epsilon;
        while ctx.next_iteration() {
            let closest_before = g.closest.distance;
            let mut goal_directed = false;
            if let Some(s) = g.session.take() {
                g.steer_step(ctx, s);
            } else {
                let solved = ctx.best_cost().is_finite();
                let target = if let Some(set) = informed.filter(|_| o.informed) {
                    set.sample(ctx)
                } else if !o.goal_sampling {
                    sample(ctx, 0.05)
                } else if solved {
                    ctx.sample_uniform()
                } else if ctx.uniform() > threshold {
                    goal_directed = true;
                    goal
                } else {
                    ctx.sample_uniform()
                };
                let Some((near, d)) = g.tree.nn.nearest(&target) else {
                    break;
                };
                if d == 0.0 {
                    continue;
                }
                let p = g.tree.point(near);
                let u = (target - p) / d;
                if let Some((q, detailed)) = g.explore(ctx, near, u, d) {
                    g.add(ctx, q, near, detailed);
                } else if o.steer_library {
                    // The branch is pruned; `near` is the terminal state. First trying: the goal
                    // direction (unless that is the direction that just failed).
                    let to_goal = goal - p;
                    let dg = to_goal.norm();
                    let mut failed = [u.y.atan2(u.x), 0.0];
                    let mut n_failed = 1;
                    if dg > 0.0 && target != goal {
                        let ug = to_goal / dg;
                        if let Some((q, detailed)) = g.explore(ctx, near, ug, dg) {
                            g.add(ctx, q, near, detailed);
                            n_failed = 0;
                        } else {
                            failed[1] = ug.y.atan2(ug.x);
                            n_failed = 2;
                        }
                    }
                    if n_failed > 0 {
                        g.open_session(ctx, near, &failed[..n_failed]);
                    }
                }
            }
            if o.adaptive_goal_bias {
                if g.closest.distance < closest_before {
                    threshold = o.epsilon; // progress: the goal's full pull again
                } else if goal_directed {
                    // No progress towards the goal: halve its probability 1 − threshold.
                    threshold = (1.0 - (1.0 - threshold) / 2.0).min(1.0 - MIN_GOAL_PROBABILITY);
                    threshold = threshold.max(o.epsilon);
                }
            }
            let tree_best = g.goals.best(&g.tree);
            if let Some(best) = tree_best {
                let cost = g.tree.cost(best);
                let known = best_path.as_ref().map_or(Real::INFINITY, |b| b.1);
                if o.tighten && cost < known.min(tightened_at) * (1.0 - TIGHTEN_GAIN) {
                    tightened_at = cost;
                    taut = Some(Grower::taut(ctx, &g.tree.path_to(best)));
                }
            }
            // (k): a restart of the two-tree phase in the informed set, every RESTART_EVERY
            // iterations once the current path is tight: another homotopy class, tightened, may
            // be shorter.
            let rrt_star_iterations =
                ctx.iterations - first_connect_iterations - restart_iterations;
            if o.restarts
                && taut.is_none()
                && first_connect_iterations > 0
                && rrt_star_iterations >= restart_iterations + RESTART_EVERY
            {
                let budget = first_connect_iterations.max(MIN_RESTART_ITERATIONS);
                let before = ctx.iterations;
                let out = connect(ctx, &connect_settings(o, budget, informed));
                connect_queries += out.trees.iter().map(|t| t.nn.queries).sum::<u64>();
                restart_iterations += ctx.iterations - before;
                if let Some(raw) = out.path {
                    let mut t = Grower::taut(ctx, &raw);
                    g.tighten_for(ctx, &mut t, u64::MAX / 2);
                    let (p, c) = Grower::publish(ctx, &t);
                    if best_path.as_ref().is_none_or(|b| c < b.1) {
                        g.seed(ctx, &p);
                        best_path = Some((p, c));
                    }
                }
            }
            // (j): one tightening pass per iteration; the converged path seeds the tree.
            if let Some(t) = taut.as_mut() {
                if t.pass(ctx, o.step) {
                    let (p, c) = Grower::publish(ctx, t);
                    if best_path.as_ref().is_none_or(|b| c < b.1) {
                        best_path = Some((p, c));
                    }
                }
                if t.done() {
                    taut = None;
                    if let Some((p, _)) = &best_path {
                        g.seed(ctx, p);
                    }
                }
            }
            let known = best_path.as_ref().map_or(Real::INFINITY, |b| b.1);
            let tree_cost = g
                .goals
                .best(&g.tree)
                .map_or(Real::INFINITY, |b| g.tree.cost(b));
            let cost = tree_cost.min(known);
            if cost.is_finite() {
                ctx.report_solution(cost);
                if o.informed || o.prune {
                    informed = Some(InformedSet::new(start, goal, tol, cost));
                }
                if o.prune && cost < pruned_at * (1.0 - PRUNE_GAIN) {
                    if let Some(set) = informed {
                        set.prune(&mut g.tree, &mut order, &mut keep);
                    }
                    pruned_at = cost;
                }
            }
        }
        let tree = &g.tree;
        let best = g.goals.best(tree);
        let exact = match (best_path, best) {
            // The tree's chain through the same path may come out shorter by rounding: the
            // tightened path (fewer vertices) wins such ties.
            (Some((p, c)), b) if b.is_none_or(|b| c <= tree.cost(b) * (1.0 + 1e-9)) => Some(p),
            (_, b) => b.map(|b| tree.path_to(b)),
        };
        let approximate = exact.is_none().then(|| tree.path_to(g.closest.node));
        let mut growth = growth_of(&[tree], exact, approximate);
        growth.nn_queries += connect_queries;
        growth
    }
}
