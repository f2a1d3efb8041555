//! Nearest-neighbour queries on the tree's states: a kd-tree (kiddo), counted for the statistics.

use crate::math::{Point2, Real};
use kiddo::{KdTree, SquaredEuclidean};
use std::num::NonZeroUsize;

/// A dynamic kd-tree of planar states (m) keyed by node index.
pub struct NearestNeighbors {
    kd: KdTree<Real, 2>,
    len: usize,
    /// Queries answered so far.
    pub queries: u64,
}

impl Default for NearestNeighbors {
    fn default() -> Self {
        Self::new()
    }
}

impl NearestNeighbors {
    /// An empty index.
    pub fn new() -> Self {
        NearestNeighbors {
            kd: KdTree::new(),
            len: 0,
            queries: 0,
        }
    }

    /// Number of indexed states.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when nothing is indexed.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Adds state `id` at `p`. The planners never insert two states at the same point (kiddo 5
    /// cannot split a leaf holding more than 32 identical points).
    pub fn add(&mut self, p: &Point2, id: u32) {
        self.kd.add(&[p.x, p.y], id as u64);
        self.len += 1;
    }

    /// Removes state `id` at `p` (Lazy RRT's pruning).
    pub fn remove(&mut self, p: &Point2, id: u32) {
        let removed = self.kd.remove(&[p.x, p.y], id as u64);
        self.len -= removed.min(self.len);
    }

    /// The closest state and its distance (m); `None` when empty.
    pub fn nearest(&mut self, p: &Point2) -> Option<(u32, Real)> {
        if self.len == 0 {
            return None;
        }
        self.queries += 1;
        let nn = self.kd.nearest_one::<SquaredEuclidean>(&[p.x, p.y]);
        Some((nn.item as u32, nn.distance.sqrt()))
    }

    /// The `k` closest states into `out` (cleared first), closest first; all of them when `k`
    /// exceeds the number of states (kiddo reserves `k` slots, so `k` is clamped first).
    pub fn k_nearest(&mut self, p: &Point2, k: usize, out: &mut Vec<u32>) {
        out.clear();
        let k = k.min(self.len);
        if k == 0 {
            return;
        }
        self.queries += 1;
        // kiddo 5 returns its own Vec here: the one allocation of an RRT* iteration.
        out.extend(
            self.kd
                .nearest_n::<SquaredEuclidean>(&[p.x, p.y], k)
                .iter()
                .map(|n| n.item as u32),
        );
    }

    /// The states within `radius` (m) of `p` into `out` (cleared first), at most `max` of them,
    /// closest first.
    pub fn within(&mut self, p: &Point2, radius: Real, max: usize, out: &mut Vec<u32>) {
        out.clear();
        let Some(max) = NonZeroUsize::new(max) else {
            return;
        };
        if self.len == 0 {
            return;
        }
        self.queries += 1;
        out.extend(
            self.kd
                .nearest_n_within::<SquaredEuclidean>(&[p.x, p.y], radius * radius, max, true)
                .iter()
                .map(|n| n.item as u32),
        );
    }
}
