//! The exact shortest path of a point among the world's obstacles: Dijkstra on the visibility
//! graph of the obstacle vertices.
//!
//! Polygons and rectangles are exact. A circle is replaced by the regular `circle_segments`-gon
//! circumscribed about it. The polygon contains the disc and lies inside the disc of radius
//! `r / cos(π/n)`, so the result is bracketed by the true shortest length and the shortest
//! length around the slightly bigger discs: for n = 128 the radii grow by 3.0e-4 relative, and
//! the length by less than that times the arc lengths wrapped around circles.
//!
//! The infimum over collision-free paths is attained only by paths grazing obstacle vertices,
//! which closed obstacles forbid. The graph is therefore built on every obstacle grown by a tiny
//! `δ = max(1e-9 × largest bounds extent, 10 × World::tolerance)`: the returned path keeps a clearance of at least δ (it
//! passes the exact closed test), and its length exceeds the infimum by O(δ) per bend. Growing
//! also closes zero-width gaps (obstacles touching each other or the bounds), which an
//! open-interior visibility test would wrongly let a path squeeze through. Every planner's path
//! is at least the infimum long; this is the limit they converge to.
//!
//! A valid start or goal may lie closer than δ to an obstacle, i.e. inside its grown polygon
//! (or, near a circle, inside the circumscribed polygon). Edges with the start or the goal as an
//! end are therefore tested with the world's exact closed segment test instead of against the
//! grown polygons, and a circle's polygon is first cut by the circle's tangent line facing the
//! start (goal) when that point lies inside it, so that the point is outside the (ungrown)
//! polygon and the path can leave it along the obstacle.

use crate::error::{Error, Result};
use crate::geometry::{segment_enters_interior, ConvexPolygon2, Obstacle, World};
use crate::math::{Point2, Real};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Options of [`shortest_path`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShortestPathOptions {
    /// Sides of the polygon that replaces each circle (≥ 8).
    pub circle_segments: usize,
}

impl Default for ShortestPathOptions {
    /// 128 sides per circle (relative excess ≤ 2.0e-4 on arcs).
    fn default() -> Self {
        ShortestPathOptions {
            circle_segments: 128,
        }
    }
}

/// A shortest path: vertices from the start to the goal (m) and its length (m).
#[derive(Debug, Clone, PartialEq)]
pub struct ShortestPath {
    /// Vertices (m).
    pub path: Vec<Point2>,
    /// Length (m).
    pub length: Real,
}

#[derive(PartialEq)]
struct Entry(Real, usize);
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on distance, ties by index for determinism.
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// A graph node: a point and, for obstacle vertices, its two neighbours on the polygon.
struct Node {
    p: Point2,
    around: Option<(Point2, Point2)>,
}

/// True when the line `u v` does not cut into the polygon at its vertex `v` (both polygon
/// neighbours of `v` on the same side or on the line): only such edges can be part of a
/// shortest path bending at `v`.
fn tangent_at(u: &Point2, v: &Node) -> bool {
    match v.around {
        None => true,
        Some((a, c)) => {
            let d = v.p - u;
            let s1 = d.perp(&(a - v.p));
            let s2 = d.perp(&(c - v.p));
            s1 * s2 >= -1e-12 * d.norm_squared()
        }
    }
}

/// The shortest path from `start` to `goal` in `world`, `Ok(None)` when the goal is not
/// reachable. Start and goal must be valid points (the error says why not).
pub fn shortest_path(
    world: &World,
    start: Point2,
    goal: Point2,
    options: ShortestPathOptions,
) -> Result<Option<ShortestPath>> {
    crate::error::ensure_finite("start", &[start.x, start.y])?;
    crate::error::ensure_finite("goal", &[goal.x, goal.y])?;
    if options.circle_segments < 8 {
        return Err(Error::invalid(
            "circle_segments",
            options.circle_segments,
            "at least 8 sides per circle",
        ));
    }
    for (name, p) in [("start", start), ("goal", goal)] {
        if let Some(reason) = crate::planning::StateValidityChecker::invalid_reason(world, &p) {
            return Err(Error::invalid(
                name,
                format!("({}, {})", p.x, p.y),
                format!("a valid point, but {reason}"),
            ));
        }
    }
    let b = world.bounds();
    let (w, h) = b.extents();
    // Ten contact tolerances: the grown polygons contain the obstacles grown by the tolerance
    // (which is what the validity checks test), with room to spare for rounding.
    let delta = (1e-9 * w.max(h)).max(10.0 * world.tolerance());
    // Tolerance of the visibility test: far below δ, above rounding of coordinates ~1e2.
    let eps = 1e-4 * delta;
    // Shortest paths bend only at obstacle vertices (reflex corners of the free space); where an
    // obstacle meets the bounds the free space has a convex corner, so no clipping is needed.
    // Vertices outside the bounds are simply not graph nodes.
    let polys: Vec<ConvexPolygon2> = world
        .obstacles()
        .iter()
        .filter_map(|o| {
            let mut poly = o.to_polygon(options.circle_segments)?;
            if let Obstacle::Circle { center, radius } = o {
                // Cut by the tangent line facing an end point inside the circumscribed polygon:
                // the disc stays inside, the point goes outside.
                for q in [start, goal] {
                    if poly.contains(&q) {
                        let n = (q - center).normalize();
                        poly = poly.clip(n, n.dot(&center.coords) + radius)?;
                    }
                }
            }
            poly.grown(delta)
        })
        .collect();
    let boxes: Vec<(Point2, Point2)> = polys
        .iter()
        .map(|p| {
            let v = p.vertices();
            let lo = v
                .iter()
                .fold(Point2::new(Real::INFINITY, Real::INFINITY), |a, q| {
                    Point2::new(a.x.min(q.x), a.y.min(q.y))
                });
            let hi = v.iter().fold(
                Point2::new(Real::NEG_INFINITY, Real::NEG_INFINITY),
                |a, q| Point2::new(a.x.max(q.x), a.y.max(q.y)),
            );
            (lo, hi)
        })
        .collect();

    let mut nodes = vec![
        Node {
            p: start,
            around: None,
        },
        Node {
            p: goal,
            around: None,
        },
    ];
    for (i, poly) in polys.iter().enumerate() {
        let v = poly.vertices();
        let n = v.len();
        for k in 0..n {
            let p = v[k];
            if !b.contains(&p) {
                continue;
            }
            // A vertex strictly inside another obstacle is unreachable.
            if polys
                .iter()
                .enumerate()
                .any(|(j, q)| j != i && q.strictly_contains(&p, eps))
            {
                continue;
            }
            nodes.push(Node {
                p,
                around: Some((v[(k + n - 1) % n], v[(k + 1) % n])),
            });
        }
    }

    let visible = |a: &Point2, c: &Point2| -> bool {
        let (lo_x, hi_x) = (a.x.min(c.x), a.x.max(c.x));
        let (lo_y, hi_y) = (a.y.min(c.y), a.y.max(c.y));
        polys.iter().zip(&boxes).all(|(poly, (lo, hi))| {
            hi_x < lo.x
                || lo_x > hi.x
                || hi_y < lo.y
                || lo_y > hi.y
                || !segment_enters_interior(poly, a, c, eps)
        })
    };

    // Dijkstra with edges evaluated lazily when their tail is settled.
    let n = nodes.len();
    let mut dist = vec![Real::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut done = vec![false; n];
    let mut heap = BinaryHeap::new();
    dist[0] = 0.0;
    heap.push(Entry(0.0, 0));
    while let Some(Entry(d, u)) = heap.pop() {
        if done[u] {
            continue;
        }
        done[u] = true;
        if u == 1 {
            break;
        }
        for v in 0..n {
            if done[v] {
                continue;
            }
            let (pu, pv) = (nodes[u].p, nodes[v].p);
            let len = (pv - pu).norm();
            let nd = d + len;
            // Nodes 0 and 1 (start, goal) may lie within δ of an obstacle, inside its grown
            // polygon: their edges get the exact closed test instead, and no tangency filter
            // (from inside a grown polygon no line to its own vertex is tangent there; the
            // filter only prunes edges, so dropping it for these few keeps the result exact).
            let end_edge = u < 2 || v < 2;
            let taut = end_edge || (tangent_at(&pu, &nodes[v]) && tangent_at(&pv, &nodes[u]));
            if nd >= dist[v]
                || !taut
                || !(if end_edge {
                    world.is_segment_valid(&pu, &pv)
                } else {
                    visible(&pu, &pv)
                })
            {
                continue;
            }
            dist[v] = nd;
            prev[v] = u;
            heap.push(Entry(nd, v));
        }
    }
    if !dist[1].is_finite() {
        return Ok(None);
    }
    let mut path = vec![nodes[1].p];
    let mut k = 1;
    while prev[k] != usize::MAX {
        k = prev[k];
        path.push(nodes[k].p);
    }
    path.reverse();
    Ok(Some(ShortestPath {
        path,
        length: dist[1],
    }))
}
