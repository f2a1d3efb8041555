//! The improved RRT*'s two-tree first phase (option `bidirectional`): RRT-Connect (Kuffner &
//! LaValle 2000) with the paper's strategies where they help a connect search —
//!
//! - (a) goal-biased sampling: with probability `1 − ε` the target of the tree being extended is
//!   the other tree's root (the goal for the start tree, the start for the goal tree), which in
//!   open worlds connects in the first iteration; with (e) that probability halves after each
//!   such target that brings the trees no closer (floor 0.05) and is restored when one does;
//! - (b) fast growing: an extension takes the farthest feasible of the exploring nodes at 3×,
//!   2× and 1× the step (capped at the target), so open stretches need a third of the states.
//!
//! The phase ends at the first connection; the path (start to the goal point) is handed to the
//! RRT* phase. (c) the steer library acts in the RRT* phase only: a trapped connect extension
//! simply hands the turn to the other tree.

use super::common::Closest;
use super::informed::InformedSet;
use crate::math::{Point2, Real};
use crate::planning::context::RunContext;
use crate::planning::tree::Tree;

/// Smallest goal probability of (e), as in the single-tree phase.
const MIN_GOAL_PROBABILITY: Real = 0.05;

/// Settings of the phase, from the improved RRT*'s options.
pub(crate) struct ConnectSettings {
    pub(crate) step: Real,
    pub(crate) fast_growing: bool,
    pub(crate) goal_sampling: bool,
    pub(crate) adaptive_goal_bias: bool,
    pub(crate) epsilon: Real,
    /// Iterations the phase may use at most (a restart's budget; `u64::MAX` for the first).
    pub(crate) max_iterations: u64,
    /// Uniform samples come from this informed set instead of the whole bounds (restarts).
    pub(crate) informed: Option<InformedSet>,
}

/// What the phase leaves: the path if the trees met, and the trees (for the approximate answer
/// and the statistics when they did not).
pub(crate) struct ConnectOutcome {
    pub(crate) path: Option<Vec<Point2>>,
    pub(crate) trees: [Tree; 2],
    pub(crate) closest: Closest,
}

enum Extend {
    Trapped,
    Advanced(u32),
    Reached(u32),
}

/// One extension of `tree` towards `target`: the farthest valid exploring node.
fn extend(
    tree: &mut Tree,
    ctx: &mut RunContext<'_>,
    target: &Point2,
    s: &ConnectSettings,
) -> Extend {
    let Some((near, d)) = tree.nn.nearest(target) else {
        return Extend::Trapped;
    };
    if d == 0.0 {
        return Extend::Reached(near);
    }
    let from = tree.point(near);
    let u = (target - from) / d;
    let nodes: &[Real] = if s.fast_growing {
        &[3.0, 2.0, 1.0]
    } else {
        &[1.0]
    };
    let mut last = Real::INFINITY;
    for &m in nodes {
        let len = m * s.step;
        if len.min(d) >= last {
            continue; // capped at the target: the same point as the node before
        }
        last = len.min(d);
        let q = if len >= d { *target } else { from + u * len };
        // No progress (the step rounded away): trapped, or the connect loop would never end.
        if q == from {
            return Extend::Trapped;
        }
        if ctx.is_motion_valid(&from, &q) {
            let id = tree.add(q, near);
            return if q == *target {
                Extend::Reached(id)
            } else {
                Extend::Advanced(id)
            };
        }
    }
    Extend::Trapped
}

/// Runs the phase until the trees connect or `ctx` says stop.
pub(crate) fn connect(ctx: &mut RunContext<'_>, s: &ConnectSettings) -> ConnectOutcome {
    let (start, goal) = (ctx.problem.start, ctx.problem.goal);
    let mut trees = [Tree::new(start, 1024), Tree::new(goal, 1024)];
    let mut closest = Closest::new((start - goal).norm());
    // (e): the other root is the target when `uniform() > threshold`.
    let mut threshold = s.epsilon;
    // Closest approach of the two trees so far (m): the progress measure of (e).
    let mut gap = (start - goal).norm();
    let mut a = 0usize;
    let mut path = None;
    let mut used = 0u64;
    while used < s.max_iterations && ctx.next_iteration() {
        used += 1;
        let b = 1 - a;
        let goal_directed = s.goal_sampling && ctx.uniform() > threshold;
        let target = if goal_directed {
            trees[b].point(0)
        } else if let Some(set) = &s.informed {
            set.sample(ctx)
        } else {
            ctx.sample_uniform()
        };
        let new_a = match extend(&mut trees[a], ctx, &target, s) {
            Extend::Trapped => {
                if goal_directed && s.adaptive_goal_bias {
                    threshold = back_off(threshold, s.epsilon);
                }
                a = b;
                continue;
            }
            Extend::Advanced(id) | Extend::Reached(id) => id,
        };
        if a == 0 {
            closest.offer(new_a, &trees[0].point(new_a), &goal);
        }
        let p = trees[a].point(new_a);
        let mut met = None;
        let mut end_b = None;
        while !ctx.out_of_time() {
            match extend(&mut trees[b], ctx, &p, s) {
                Extend::Trapped => break,
                Extend::Advanced(id) => {
                    end_b = Some(id);
                    if b == 0 {
                        closest.offer(id, &trees[0].point(id), &goal);
                    }
                }
                Extend::Reached(id) => {
                    met = Some(id);
                    break;
                }
            }
        }
        if let Some(id_b) = met {
            let (on_start, on_goal) = if a == 0 { (new_a, id_b) } else { (id_b, new_a) };
            let mut p = trees[0].path_to(on_start);
            let mut back = trees[1].path_to(on_goal);
            back.reverse();
            // Both halves end at the meeting state: keep it once.
            p.extend(back.into_iter().skip(1));
            path = Some(p);
            break;
        }
        if s.adaptive_goal_bias {
            // How close tree b got to the new state of tree a.
            let reach = match end_b {
                Some(id) => (trees[b].point(id) - p).norm(),
                None => trees[b].nn.nearest(&p).map_or(Real::INFINITY, |(_, d)| d),
            };
            if reach < gap {
                gap = reach;
                threshold = s.epsilon;
            } else if goal_directed {
                threshold = back_off(threshold, s.epsilon);
            }
        }
        a = b;
    }
    ConnectOutcome {
        path,
        trees,
        closest,
    }
}

/// Halves the goal probability `1 − threshold`, down to [`MIN_GOAL_PROBABILITY`], never above
/// the option's `1 − ε`.
fn back_off(threshold: Real, epsilon: Real) -> Real {
    (1.0 - (1.0 - threshold) / 2.0)
        .min(1.0 - MIN_GOAL_PROBABILITY)
        .max(epsilon)
}
