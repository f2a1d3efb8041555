//! Everything a planner needs during one run besides its own data: the problem, the counted
//! validity checker, the seeded random number generator, the clock and the termination test,
//! and the record of the best solution cost over time.

use super::problem::Problem;
use super::termination::Termination;
use super::validity::StateValidityChecker;
use crate::geometry::Bounds;
use crate::math::{Point2, Real};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Candidates drawn per sample at most by the weighted rejection sampling.
pub const MAX_SAMPLE_TRIES: usize = 16;

/// Per-run state shared by all planners. All randomness comes from `rng`, seeded by the run's
/// seed, so an iteration-limited run is bit-reproducible.
pub struct RunContext<'a> {
    /// The query.
    pub problem: Problem,
    /// Sampling box (m).
    pub bounds: Bounds,
    /// The run's only source of randomness.
    pub rng: ChaCha8Rng,
    checker: &'a dyn StateValidityChecker,
    termination: Termination,
    started: Instant,
    /// Iterations started so far.
    pub iterations: u64,
    motion_checks: u64,
    best_cost: Real,
    first: Option<(Real, u64, Real)>,
    trace: Vec<(Real, u64, Real)>,
}

impl<'a> RunContext<'a> {
    /// Starts the clock.
    pub fn new(
        problem: Problem,
        checker: &'a dyn StateValidityChecker,
        termination: Termination,
        seed: u64,
    ) -> Self {
        RunContext {
            problem,
            bounds: checker.bounds(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            checker,
            termination,
            started: Instant::now(),
            iterations: 0,
            motion_checks: 0,
            best_cost: Real::INFINITY,
            first: None,
            trace: Vec::new(),
        }
    }

    /// Seconds since the run started.
    pub fn elapsed(&self) -> Real {
        self.started.elapsed().as_secs_f64()
    }

    /// Starts the next iteration, or returns `false` when the termination condition holds.
    pub fn next_iteration(&mut self) -> bool {
        let t = &self.termination;
        if t.max_iterations.is_some_and(|n| self.iterations >= n) {
            return false;
        }
        if self.best_cost.is_finite()
            && (t.first_solution || t.cost_threshold.is_some_and(|c| self.best_cost <= c))
        {
            return false;
        }
        if t.time_limit_s.is_some_and(|s| self.elapsed() >= s) {
            return false;
        }
        self.iterations += 1;
        true
    }

    /// True when the time limit has passed (for loops inside one iteration, such as
    /// RRT-Connect's connect step, which may take many steps when the step is small).
    pub fn out_of_time(&self) -> bool {
        self.termination
            .time_limit_s
            .is_some_and(|s| self.elapsed() >= s)
    }

    /// The exact motion test, counted.
    #[inline]
    pub fn is_motion_valid(&mut self, a: &Point2, b: &Point2) -> bool {
        self.motion_checks += 1;
        self.checker.is_motion_valid(a, b)
    }

    /// The checker's cost of the motion `a → b` (m; its length unless the checker weighs it).
    #[inline]
    pub fn edge_cost(&self, a: &Point2, b: &Point2) -> Real {
        self.checker.edge_cost(a, b)
    }

    /// The checker's tree-growth hook on a new state `p` grown from `parent`: the state it
    /// proposes when the motion from `parent` to it is valid and `p` is not in the goal region
    /// (a state that reached the goal stays), else `p`.
    pub fn refine_new_state(&mut self, parent: &Point2, p: Point2) -> Point2 {
        if self.problem.in_goal(&p) {
            return p;
        }
        let rng = &mut self.rng;
        let q = self
            .checker
            .refine_new_state(parent, p, &mut || rng.random::<Real>());
        if q != p && self.is_motion_valid(parent, &q) {
            q
        } else {
            p
        }
    }

    /// The checker's free-space measure (m²).
    pub fn free_area(&self) -> Real {
        self.checker.free_area()
    }

    /// A sample in the bounds (m), uniform up to the checker's
    /// `StateValidityChecker::sample_weight`: a candidate of weight `w < 1` is
    /// kept with probability `w`. After `MAX_SAMPLE_TRIES` (16) rejections the last candidate is
    /// returned, so a region of weight 0 everywhere slows nothing down and never hangs. With
    /// weight 1 no extra random number is drawn (uniform planners are unchanged).
    pub fn sample_uniform(&mut self) -> Point2 {
        let b = self.bounds;
        let mut p = Point2::origin();
        for _ in 0..MAX_SAMPLE_TRIES {
            p = Point2::new(
                self.rng.random_range(b.min.x..=b.max.x),
                self.rng.random_range(b.min.y..=b.max.y),
            );
            let w = self.checker.sample_weight(&p);
            if w >= 1.0 || self.rng.random::<Real>() < w {
                break;
            }
        }
        p
    }

    /// The rejection test of [`sample_uniform`](Self::sample_uniform) for a candidate drawn
    /// elsewhere (e.g. in an informed set): kept with probability of the checker's sample
    /// weight; no random number is drawn at weight 1.
    pub fn keep_sample(&mut self, p: &Point2) -> bool {
        let w = self.checker.sample_weight(p);
        w >= 1.0 || self.rng.random::<Real>() < w
    }

    /// A uniform number in [0, 1).
    pub fn uniform(&mut self) -> Real {
        self.rng.random::<Real>()
    }

    /// Records the cost (m) of the best exact solution when it improved.
    pub fn report_solution(&mut self, cost: Real) {
        if cost < self.best_cost {
            let t = self.elapsed();
            if self.first.is_none() {
                self.first = Some((t, self.iterations, cost));
            }
            self.best_cost = cost;
            self.trace.push((t, self.iterations, cost));
        }
    }

    /// Cost (m) of the best exact solution so far (∞ when none).
    pub fn best_cost(&self) -> Real {
        self.best_cost
    }

    /// `(time s, iteration, length m)` of the first exact solution.
    pub fn first_solution(&self) -> Option<(Real, u64, Real)> {
        self.first
    }

    /// Motion checks made so far. (No planner tests single states: start and goal are
    /// checked before the run, and every new state is the end of a checked motion.)
    pub fn motion_checks(&self) -> u64 {
        self.motion_checks
    }

    /// The best-cost record, moved out at the end of the run.
    pub fn take_trace(&mut self) -> Vec<(Real, u64, Real)> {
        std::mem::take(&mut self.trace)
    }
}
