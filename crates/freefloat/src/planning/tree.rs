//! The search tree shared by the RRT family: states, parents, path costs, children, and a
//! kd-tree over the live states.
//!
//! Children are kept as intrusive doubly linked lists (first child, next and previous sibling)
//! so that re-parenting a node during RRT* rewiring is O(1) and never allocates; cost changes
//! are pushed to all descendants with a reusable stack.

use super::nearest::NearestNeighbors;
use super::stats::TreeSnapshot;
use crate::math::{Point2, Real};

/// Marks "no node" in the parent and sibling arrays.
pub const NO_PARENT: u32 = u32::MAX;

/// A rooted tree of planar states (m). Node 0 is the root. Costs are path lengths from the
/// root (m): `cost[child] = cost[parent] + |child - parent|` holds for every live node.
pub struct Tree {
    points: Vec<Point2>,
    parent: Vec<u32>,
    cost: Vec<Real>,
    first_child: Vec<u32>,
    next_sibling: Vec<u32>,
    prev_sibling: Vec<u32>,
    alive: Vec<bool>,
    /// Set once the edge from the parent has passed the exact motion test (Lazy RRT).
    edge_checked: Vec<bool>,
    live: usize,
    /// Nearest-neighbour index over the live states.
    pub nn: NearestNeighbors,
    stack: Vec<u32>,
}

impl Tree {
    /// A tree holding only `root`, with room for `capacity` nodes.
    pub fn new(root: Point2, capacity: usize) -> Self {
        let mut t = Tree {
            points: Vec::with_capacity(capacity),
            parent: Vec::with_capacity(capacity),
            cost: Vec::with_capacity(capacity),
            first_child: Vec::with_capacity(capacity),
            next_sibling: Vec::with_capacity(capacity),
            prev_sibling: Vec::with_capacity(capacity),
            alive: Vec::with_capacity(capacity),
            edge_checked: Vec::with_capacity(capacity),
            live: 0,
            nn: NearestNeighbors::new(),
            stack: Vec::with_capacity(64),
        };
        t.push(root, NO_PARENT, 0.0, true);
        t
    }

    fn push(&mut self, p: Point2, parent: u32, cost: Real, checked: bool) -> u32 {
        let id = self.points.len() as u32;
        self.points.push(p);
        self.parent.push(parent);
        self.cost.push(cost);
        self.first_child.push(NO_PARENT);
        self.next_sibling.push(NO_PARENT);
        self.prev_sibling.push(NO_PARENT);
        self.alive.push(true);
        self.edge_checked.push(checked);
        self.live += 1;
        if parent != NO_PARENT {
            self.link(id, parent);
        }
        self.nn.add(&p, id);
        id
    }

    /// Adds `p` as a child of `parent`; its cost is the parent's plus the edge length.
    pub fn add(&mut self, p: Point2, parent: u32) -> u32 {
        let cost = self.cost[parent as usize] + (p - self.points[parent as usize]).norm();
        self.push(p, parent, cost, true)
    }

    /// Adds `p` as a child of `parent` without having checked the edge (Lazy RRT).
    pub fn add_unchecked(&mut self, p: Point2, parent: u32) -> u32 {
        let cost = self.cost[parent as usize] + (p - self.points[parent as usize]).norm();
        self.push(p, parent, cost, false)
    }

    fn link(&mut self, child: u32, parent: u32) {
        let head = self.first_child[parent as usize];
        self.next_sibling[child as usize] = head;
        self.prev_sibling[child as usize] = NO_PARENT;
        if head != NO_PARENT {
            self.prev_sibling[head as usize] = child;
        }
        self.first_child[parent as usize] = child;
        self.parent[child as usize] = parent;
    }

    fn unlink(&mut self, child: u32) {
        let parent = self.parent[child as usize];
        let prev = self.prev_sibling[child as usize];
        let next = self.next_sibling[child as usize];
        if prev != NO_PARENT {
            self.next_sibling[prev as usize] = next;
        } else if parent != NO_PARENT {
            self.first_child[parent as usize] = next;
        }
        if next != NO_PARENT {
            self.prev_sibling[next as usize] = prev;
        }
        self.prev_sibling[child as usize] = NO_PARENT;
        self.next_sibling[child as usize] = NO_PARENT;
        self.parent[child as usize] = NO_PARENT;
    }

    /// Adds `p` as a child of `parent` over an edge of cost `edge` (m).
    pub fn add_with_cost(&mut self, p: Point2, parent: u32, edge: Real) -> u32 {
        let cost = self.cost[parent as usize] + edge;
        self.push(p, parent, cost, true)
    }

    /// Makes `new_parent` the parent of `node` and updates the cost of `node` and of all its
    /// descendants by the same difference. The caller guarantees `new_parent` is not a
    /// descendant of `node` (in RRT* rewiring it cannot be: its cost is lower).
    pub fn reparent(&mut self, node: u32, new_parent: u32) {
        let edge = (self.points[node as usize] - self.points[new_parent as usize]).norm();
        self.reparent_with_cost(node, new_parent, edge);
    }

    /// [`reparent`](Self::reparent) over an edge of cost `edge` (m).
    pub fn reparent_with_cost(&mut self, node: u32, new_parent: u32, edge: Real) {
        self.unlink(node);
        self.link(node, new_parent);
        let new_cost = self.cost[new_parent as usize] + edge;
        let delta = new_cost - self.cost[node as usize];
        self.cost[node as usize] = new_cost;
        self.edge_checked[node as usize] = true;
        // Push the change down the subtree.
        self.stack.clear();
        let mut c = self.first_child[node as usize];
        while c != NO_PARENT {
            self.stack.push(c);
            c = self.next_sibling[c as usize];
        }
        while let Some(n) = self.stack.pop() {
            self.cost[n as usize] += delta;
            let mut c = self.first_child[n as usize];
            while c != NO_PARENT {
                self.stack.push(c);
                c = self.next_sibling[c as usize];
            }
        }
    }

    /// Removes `node` and its whole subtree (Lazy RRT, after an edge failed its check).
    pub fn remove_subtree(&mut self, node: u32) {
        self.unlink(node);
        self.stack.clear();
        self.stack.push(node);
        while let Some(n) = self.stack.pop() {
            let mut c = self.first_child[n as usize];
            while c != NO_PARENT {
                self.stack.push(c);
                c = self.next_sibling[c as usize];
            }
            self.first_child[n as usize] = NO_PARENT;
            self.alive[n as usize] = false;
            self.live -= 1;
            let p = self.points[n as usize];
            self.nn.remove(&p, n);
        }
    }

    /// Number of node slots (live and removed).
    pub fn slots(&self) -> usize {
        self.points.len()
    }
    /// Number of live nodes.
    pub fn live(&self) -> usize {
        self.live
    }
    /// State of `node` (m).
    #[inline]
    pub fn point(&self, node: u32) -> Point2 {
        self.points[node as usize]
    }
    /// Parent of `node`, [`NO_PARENT`] for the root (and removed nodes).
    #[inline]
    pub fn parent(&self, node: u32) -> u32 {
        self.parent[node as usize]
    }
    /// Path length from the root (m).
    #[inline]
    pub fn cost(&self, node: u32) -> Real {
        self.cost[node as usize]
    }
    /// False once removed.
    #[inline]
    pub fn is_alive(&self, node: u32) -> bool {
        self.alive[node as usize]
    }
    /// True once the edge from the parent has passed the exact motion test.
    #[inline]
    pub fn is_edge_checked(&self, node: u32) -> bool {
        self.edge_checked[node as usize]
    }
    /// Records that the edge into `node` passed the exact motion test.
    pub fn mark_edge_checked(&mut self, node: u32) {
        self.edge_checked[node as usize] = true;
    }
    /// Iterates over the children of `node`.
    pub fn children(&self, node: u32) -> impl Iterator<Item = u32> + '_ {
        let mut c = self.first_child[node as usize];
        std::iter::from_fn(move || {
            if c == NO_PARENT {
                None
            } else {
                let out = c;
                c = self.next_sibling[c as usize];
                Some(out)
            }
        })
    }

    /// Root-to-`node` node indices, appended to `out` (cleared first).
    pub fn branch(&self, node: u32, out: &mut Vec<u32>) {
        out.clear();
        let mut n = node;
        let mut guard = 0usize;
        while n != NO_PARENT && guard <= self.points.len() {
            out.push(n);
            n = self.parent[n as usize];
            guard += 1;
        }
        out.reverse();
    }

    /// Root-to-`node` states (m).
    pub fn path_to(&self, node: u32) -> Vec<Point2> {
        let mut ids = Vec::new();
        self.branch(node, &mut ids);
        ids.iter().map(|&i| self.points[i as usize]).collect()
    }

    /// Appends the live nodes to a snapshot, tagging them with `tree_id`.
    pub fn append_snapshot(&self, snap: &mut TreeSnapshot, tree_id: u8) {
        let offset = snap.points.len();
        let mut index = vec![usize::MAX; self.points.len()];
        let mut k = offset;
        for (i, alive) in self.alive.iter().enumerate() {
            if *alive {
                index[i] = k;
                k += 1;
            }
        }
        for (i, alive) in self.alive.iter().enumerate() {
            if *alive {
                snap.points.push(self.points[i]);
                let p = self.parent[i];
                snap.parents.push(if p == NO_PARENT {
                    None
                } else {
                    Some(index[p as usize])
                });
                snap.tree_ids.push(tree_id);
                snap.costs.push(self.cost[i]);
            }
        }
    }
}
