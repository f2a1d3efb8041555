//! The waypoints of a tracked path, uniform in its path parameter `s`, where a segment may begin
//! or end with a branch excursion of the 2-joint arm ([`super::branch_excursion`]). `s` is the
//! end-effector arc length along the straight segments and [`Excursion::length`] across each
//! excursion, so the time law ([`crate::trajectory::time_law`]) times the excursion like a
//! stretch of path of that length and the joint path stays smooth in `s` through the stretch
//! (γ linear in `s`), where the end effector itself stops and turns back. A path without
//! excursions gets the end-effector arc length alone, as before.

use super::branch_excursion::{has_excursion, Excursion};
use super::kinematic::KinematicLayer;
use super::planar_arm::unwrap_angles;
use super::tracking::VertexChart;
use crate::math::{Point2, Real};

/// The excursion of a segment: its length on the path parameter (m), the fewest waypoint
/// intervals across it ([`Excursion::pieces`]) and where it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExcursionPlan {
    /// Length on the path parameter (m).
    pub length: Real,
    /// Fewest waypoint intervals across it.
    pub pieces: usize,
    /// At the segment's end vertex ([`VertexChart::switch_on_arrival`]), else at its start.
    pub at_end: bool,
}

/// The excursion of each segment of `path` whose two vertices are on different branches
/// (2-joint arm; none for other arms), sized from the configurations of its point on both
/// branches at the planned attitude of that vertex. `None` when such a point has no
/// configuration on both branches (the path cannot switch there).
pub fn plan(
    layer: &KinematicLayer,
    path: &[Point2],
    vertices: &[VertexChart],
) -> Option<Vec<Option<ExcursionPlan>>> {
    let segments = path.len().saturating_sub(1);
    if !has_excursion(&layer.arm) {
        return Some(vec![None; segments]);
    }
    let zeros = [0.0; 2];
    (0..segments)
        .map(|k| {
            let (va, vb) = (vertices[k], vertices[k + 1]);
            if va.branch == vb.branch {
                return Some(None);
            }
            let at_end = vb.switch_on_arrival;
            let (p, theta) = if at_end {
                (&path[k + 1], vb.theta0)
            } else {
                (&path[k], va.theta0)
            };
            let qa = layer.configuration(p, 0.0, va.branch, theta, &zeros)?;
            let qb = layer.configuration(p, 0.0, vb.branch, theta, &zeros)?;
            let e = Excursion::between(&layer.arm, &qa.q, &qb.q)?;
            Some(Some(ExcursionPlan {
                length: e.length(&layer.arm),
                pieces: e.pieces(),
                at_end,
            }))
        })
        .collect()
}

/// Where a waypoint lies on the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Place {
    /// The segment (index of its start vertex).
    pub segment: usize,
    /// Fraction of the segment's straight part (inside an excursion: 0 at the start, 1 at the
    /// end).
    pub u: Real,
    /// Fraction of the segment's excursion, when the waypoint is inside it.
    pub excursion: Option<Real>,
}

/// Waypoints uniform in the path parameter.
#[derive(Debug, Clone)]
pub struct Layout {
    /// Path parameter of each waypoint (m), uniform from 0.
    pub s: Vec<Real>,
    /// End-effector point on the straight parts; inside an excursion, its vertex (the point the
    /// excursion leaves from and returns to).
    pub targets: Vec<Point2>,
    /// Orientation interpolated (shortest way) between the vertex orientations; inside an
    /// excursion, its vertex's.
    pub phi: Vec<Real>,
    /// Where each waypoint lies.
    pub place: Vec<Place>,
    /// Per segment, the interval of `s` its excursion spans.
    pub spans: Vec<Option<(Real, Real)>>,
}

/// Waypoints at most `spacing` (m) apart in the path parameter along `path`, the segments
/// with the `excursions` given (one entry per segment, or none).
pub fn layout(
    path: &[Point2],
    phis: &[Real],
    excursions: &[Option<ExcursionPlan>],
    spacing: Real,
) -> Layout {
    let seg: Vec<Real> = path.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    // Each segment: an excursion at its start (`exc`), its straight part, one at its end (`post`).
    let length = |k: usize, at_end: bool| {
        excursions
            .get(k)
            .copied()
            .flatten()
            .filter(|e| e.at_end == at_end)
            .map_or(0.0, |e| e.length)
    };
    let exc: Vec<Real> = (0..seg.len()).map(|k| length(k, false)).collect();
    let post: Vec<Real> = (0..seg.len()).map(|k| length(k, true)).collect();
    let total: Real =
        seg.iter().sum::<Real>() + exc.iter().sum::<Real>() + post.iter().sum::<Real>();
    let count = ((total / spacing).ceil() as usize).max(1);
    let mut spans = Vec::with_capacity(seg.len());
    let mut start = 0.0;
    for k in 0..seg.len() {
        let before = start + exc[k] + seg[k];
        spans.push(if exc[k] > 0.0 {
            Some((start, start + exc[k]))
        } else if post[k] > 0.0 {
            Some((before, before + post[k]))
        } else {
            None
        });
        start = before + post[k];
    }
    let unwrapped = unwrap_angles(phis);
    let mut out = Layout {
        s: Vec::with_capacity(count + 1),
        targets: Vec::with_capacity(count + 1),
        phi: Vec::with_capacity(count + 1),
        place: Vec::with_capacity(count + 1),
        spans,
    };
    let (mut k, mut acc) = (0, 0.0);
    for j in 0..=count {
        let s = total * j as Real / count as Real;
        while k + 1 < seg.len() && s > acc + exc[k] + seg[k] + post[k] {
            acc += exc[k] + seg[k] + post[k];
            k += 1;
        }
        out.s.push(s);
        let x = s - acc;
        if !seg.is_empty() && exc[k] > 0.0 && x < exc[k] && j != count {
            out.targets.push(path[k]);
            out.phi.push(unwrapped[k]);
            out.place.push(Place {
                segment: k,
                u: 0.0,
                excursion: Some(x / exc[k]),
            });
            continue;
        }
        // On the straight part after the excursion (exactly `x` without one).
        let y = x - exc.get(k).map_or(0.0, |e| e.min(x));
        if !seg.is_empty() && post[k] > 0.0 && y > seg[k] && j != count {
            out.targets.push(path[k + 1]);
            out.phi.push(unwrapped[k + 1]);
            out.place.push(Place {
                segment: k,
                u: 1.0,
                excursion: Some((y - seg[k]) / post[k]),
            });
            continue;
        }
        let u = if seg.is_empty() || seg[k] == 0.0 {
            0.0
        } else {
            (y / seg[k]).clamp(0.0, 1.0)
        };
        let (a, b) = if path.len() > 1 {
            (path[k], path[k + 1])
        } else {
            (path[0], path[0])
        };
        out.targets.push(if j == count {
            path[path.len() - 1]
        } else {
            a + (b - a) * u
        });
        let (fa, fb) = if phis.len() > 1 {
            (unwrapped[k], unwrapped[k + 1])
        } else {
            (unwrapped[0], unwrapped[0])
        };
        out.phi.push(if j == count {
            unwrapped[unwrapped.len() - 1]
        } else {
            fa + (fb - fa) * u
        });
        out.place.push(Place {
            segment: k,
            u,
            excursion: None,
        });
    }
    out
}

/// The value at path parameter `s` of a quantity known at the waypoints `values` of uniform
/// parameters `knots` (linear between two).
pub fn at_parameter(knots: &[Real], values: &[Real], s: Real) -> Real {
    let last = knots.len() - 1;
    if last == 0 || s <= knots[0] {
        return values[0];
    }
    let h = knots[1] - knots[0];
    let i = (((s - knots[0]) / h).floor() as usize).min(last - 1);
    let u = ((s - knots[i]) / h).clamp(0.0, 1.0);
    values[i] + u * (values[i + 1] - values[i])
}

/// The configurations tracking gives the waypoints inside excursions: the chart motion
/// ([`Excursion`]) between the configurations of the excursion's point on its two branches at
/// the attitudes the base has at the excursion's two ends (so the end effector leaves from and
/// returns to the point at the tracked attitudes; inside, it goes where the joint path takes it).
pub struct ExcursionTracker<'a> {
    layer: &'a KinematicLayer,
    path: &'a [Point2],
    vertices: &'a [VertexChart],
    plans: &'a [Option<ExcursionPlan>],
    ends: Vec<Option<Excursion>>,
}

impl<'a> ExcursionTracker<'a> {
    /// A tracker for the excursions `plans` of `path` with vertex charts `vertices`.
    pub fn new(
        layer: &'a KinematicLayer,
        path: &'a [Point2],
        vertices: &'a [VertexChart],
        plans: &'a [Option<ExcursionPlan>],
    ) -> Self {
        ExcursionTracker {
            layer,
            path,
            vertices,
            plans,
            ends: vec![None; path.len().saturating_sub(1)],
        }
    }

    /// Fixes the chart motion of segment `e`'s excursion for base attitudes `theta_a` and
    /// `theta_b` (rad) at its two ends, representatives nearest `reference`; `None` when its
    /// point has no configuration on one of the branches there.
    pub fn begin(
        &mut self,
        e: usize,
        theta_a: Real,
        theta_b: Real,
        reference: &[Real],
    ) -> Option<()> {
        let at_end = self.plans[e]?.at_end;
        let (layer, p) = (self.layer, &self.path[e + usize::from(at_end)]);
        let (va, vb) = (self.vertices[e], self.vertices[e + 1]);
        let ca = layer.configuration(p, 0.0, va.branch, theta_a, reference)?;
        let cb = layer.configuration(p, 0.0, vb.branch, theta_b, &ca.q)?;
        self.ends[e] = Some(Excursion::between(&layer.arm, &ca.q, &cb.q)?);
        Some(())
    }

    /// Waypoint at fraction `v` of segment `e`'s excursion ([`ExcursionTracker::begin`] first)
    /// at attitude θ0 (rad): its orientation, joints (representatives nearest `reference`, each
    /// joint within `max_step` rad of it) and end-effector point; bodies at least `least_m` (m)
    /// from every obstacle when given. `None` when it leaves the limits, jumps or is not clear.
    pub fn waypoint(
        &self,
        e: usize,
        v: Real,
        theta0: Real,
        reference: &[Real],
        max_step: Real,
        least_m: Option<Real>,
    ) -> Option<(Real, super::joint_vec::Joints, Point2)> {
        let arm = &self.layer.arm;
        let q = arm.within_limits(&self.ends[e]?.at(arm, v), reference)?;
        if (0..arm.n_joints()).any(|i| (q[i] - reference[i]).abs() > max_step) {
            return None;
        }
        let pose = arm.pose_com(&self.layer.com, theta0, &q);
        if least_m.is_some_and(|t| !self.layer.is_clear(&pose, t)) {
            return None;
        }
        Some((pose.phi, q, pose.ee))
    }
}
