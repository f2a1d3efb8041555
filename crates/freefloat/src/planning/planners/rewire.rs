//! RRT*'s neighbourhood, choose-parent and rewiring (Karaman & Frazzoli 2011), shared by RRT*
//! and the improved RRT*.
//!
//! Neighbourhood sizes follow the asymptotic-optimality constants for dimension d = 2, as OMPL
//! computes them: k-nearest uses `k = ⌈f · e (1 + 1/d) · ln(n + 1)⌉`; radius uses
//! `r = f · (2 (1 + 1/d) μ_free / ζ_d)^{1/d} · (ln n / n)^{1/d}` with ζ_2 = π and `f` the
//! rewire factor (> 1, default 1.1).

use crate::error::{Error, Result};
use crate::math::{Point2, Real};
use crate::planning::context::RunContext;
use crate::planning::options::OptionValue;
use crate::planning::tree::Tree;

/// How RRT* picks the states it considers as parents and rewires.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Neighborhood {
    /// The k nearest states, k from the γ formula.
    KNearest,
    /// The states within a radius from the γ formula.
    Radius,
}

impl Neighborhood {
    /// Spellings accepted in options.
    pub const CHOICES: &'static [&'static str] = &["k_nearest", "radius"];

    pub(crate) fn parse(key: &str, value: &OptionValue) -> Result<Self> {
        Ok(match value.as_choice(key, Self::CHOICES)? {
            "radius" => Neighborhood::Radius,
            _ => Neighborhood::KNearest,
        })
    }
}

/// Largest rewire factor accepted. At 100 the k-nearest neighbourhood of a 10⁵-state tree is
/// already ~4 700 states per iteration (and is clamped to the tree size); larger factors only
/// make every iteration scan the whole tree, and before the clamp existed 1e8 asked for a
/// 25 GB neighbour buffer and 1e18 overflowed the capacity.
pub const MAX_REWIRE_FACTOR: Real = 100.0;

pub(crate) fn check_rewire_factor(f: Real) -> Result<()> {
    if f.is_finite() && (1.0..=MAX_REWIRE_FACTOR).contains(&f) {
        Ok(())
    } else {
        Err(Error::invalid(
            "rewire_factor",
            f,
            format!("a factor ≥ 1 (the asymptotic-optimality bound) and ≤ {MAX_REWIRE_FACTOR}"),
        ))
    }
}

/// Reusable buffers and constants for choose-parent and rewire; nothing allocates per iteration
/// apart from kiddo's own result vector.
pub(crate) struct Rewirer {
    neighborhood: Neighborhood,
    k_rrt: Real,
    r_rrt: Real,
    neighbors: Vec<u32>,
    candidates: Vec<(Real, u32)>,
}

impl Rewirer {
    pub(crate) fn new(neighborhood: Neighborhood, rewire_factor: Real, free_area: Real) -> Self {
        let d = 2.0;
        Rewirer {
            neighborhood,
            k_rrt: rewire_factor * std::f64::consts::E * (1.0 + 1.0 / d),
            r_rrt: rewire_factor
                * (2.0 * (1.0 + 1.0 / d) * free_area / std::f64::consts::PI).sqrt(),
            neighbors: Vec::with_capacity(64),
            candidates: Vec::with_capacity(64),
        }
    }

    fn gather(&mut self, tree: &mut Tree, p: &Point2) {
        let n = tree.live() as Real;
        match self.neighborhood {
            Neighborhood::KNearest => {
                // Never more neighbours than states: k is a bound on the result, and kiddo
                // allocates k slots up front.
                let k = (self.k_rrt * (n + 1.0).ln()).ceil().min(n) as usize;
                tree.nn.k_nearest(p, k.max(1), &mut self.neighbors);
            }
            Neighborhood::Radius => {
                let r = if n > 1.0 {
                    self.r_rrt * (n.ln() / n).sqrt()
                } else {
                    self.r_rrt
                };
                tree.nn.within(p, r, tree.live(), &mut self.neighbors);
            }
        }
    }

    /// Adds `p` to the tree with the parent of least cost among its neighbours whose motion to
    /// `p` is valid. `near` is a state whose motion to `p` is already known to be valid, used
    /// when no neighbour is better. Returns the new node, or `None` when a state already sits
    /// at `p` (the improved RRT* can reach the same point twice along a library direction).
    pub(crate) fn insert(
        &mut self,
        tree: &mut Tree,
        ctx: &mut RunContext<'_>,
        p: Point2,
        near: u32,
    ) -> Option<u32> {
        self.gather(tree, &p);
        // Neighbours come closest first; a duplicate state would add nothing (and kiddo 5
        // cannot hold more than 32 identical points).
        if self
            .neighbors
            .first()
            .is_some_and(|&nb| tree.point(nb) == p)
            || tree.point(near) == p
        {
            self.neighbors.clear();
            return None;
        }
        self.candidates.clear();
        // Edge costs are the checker's (the length unless it weighs clearance, eq. 12).
        let near_cost = tree.cost(near) + ctx.edge_cost(&tree.point(near), &p);
        for &nb in &self.neighbors {
            let c = tree.cost(nb) + ctx.edge_cost(&tree.point(nb), &p);
            if c < near_cost {
                self.candidates.push((c, nb));
            }
        }
        // Cheapest first: the first valid candidate is the best parent, so most candidates are
        // never collision-checked. Ties broken by index for determinism.
        self.candidates
            .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut parent = near;
        for &(_, nb) in &self.candidates {
            let q = tree.point(nb);
            if ctx.is_motion_valid(&q, &p) {
                parent = nb;
                break;
            }
        }
        let edge = ctx.edge_cost(&tree.point(parent), &p);
        Some(tree.add_with_cost(p, parent, edge))
    }

    /// Re-parents every neighbour (gathered by the last [`insert`](Self::insert)) whose cost
    /// drops when reached through `node`, after an exact motion check; descendants' costs follow.
    pub(crate) fn rewire(&mut self, tree: &mut Tree, ctx: &mut RunContext<'_>, node: u32) {
        let p = tree.point(node);
        let parent = tree.parent(node);
        for i in 0..self.neighbors.len() {
            let nb = self.neighbors[i];
            if nb == parent {
                continue;
            }
            let q = tree.point(nb);
            let edge = ctx.edge_cost(&p, &q);
            let c = tree.cost(node) + edge;
            // The margin keeps floating-point ties from flipping parents back and forth.
            if c < tree.cost(nb) - 1e-12 && ctx.is_motion_valid(&p, &q) {
                tree.reparent_with_cost(nb, node, edge);
            }
        }
    }
}

/// The goal-region states of an RRT* tree, and the cheapest of them.
pub(crate) struct GoalNodes {
    nodes: Vec<u32>,
}

impl GoalNodes {
    pub(crate) fn new() -> Self {
        GoalNodes { nodes: Vec::new() }
    }

    pub(crate) fn push(&mut self, node: u32) {
        self.nodes.push(node);
    }

    /// The cheapest live goal state (costs change under rewiring, so this is recomputed;
    /// pruning may have removed some).
    pub(crate) fn best(&self, tree: &Tree) -> Option<u32> {
        self.nodes
            .iter()
            .copied()
            .filter(|&n| tree.is_alive(n))
            .min_by(|a, b| tree.cost(*a).total_cmp(&tree.cost(*b)).then(a.cmp(b)))
    }
}
