//! The waypoints of a tracked path, uniform in its path parameter `s`, where a segment may begin
//! with a branch excursion of the 2-joint arm ([`super::branch_excursion`]). `s` is the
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

/// The excursion that begins a segment: its length on the path parameter (m) and the fewest
/// waypoint intervals across it ([`Excursion::pieces`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExcursionPlan {
    /// Length on the path parameter (m).
    pub length: Real,
    /// Fewest waypoint intervals across it.
    pub pieces: usize,
}

/// The excursion at the start of each segment of `path` whose two vertices are on different
/// branches (2-joint arm; none for other arms), sized from the configurations of the
/// segment's start vertex on both branches at its planned attitude. `None` when such a vertex
/// has no configuration on both branches (the path cannot switch there).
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
            let qa = layer.configuration(&path[k], 0.0, va.branch, va.theta0, &zeros)?;
            let qb = layer.configuration(&path[k], 0.0, vb.branch, va.theta0, &zeros)?;
            let e = Excursion::between(&layer.arm, &qa.q, &qb.q)?;
            Some(Some(ExcursionPlan {
                length: e.length(&layer.arm),
                pieces: e.pieces(),
            }))
        })
        .collect()
}

/// Where a waypoint lies on the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Place {
    /// The segment (index of its start vertex).
    pub segment: usize,
    /// Fraction of the segment's straight part (0 inside its excursion).
    pub u: Real,
    /// Fraction of the segment's excursion, when the waypoint is inside it.
    pub excursion: Option<Real>,
}

/// Waypoints uniform in the path parameter.
#[derive(Debug, Clone)]
pub struct Layout {
    /// Path parameter of each waypoint (m), uniform from 0.
    pub s: Vec<Real>,
    /// End-effector point on the straight parts; inside an excursion, its start vertex (the
    /// point the excursion leaves from and returns to).
    pub targets: Vec<Point2>,
    /// Orientation interpolated (shortest way) between the vertex orientations; inside an
    /// excursion, its start vertex's.
    pub phi: Vec<Real>,
    /// Where each waypoint lies.
    pub place: Vec<Place>,
    /// Per segment, the interval of `s` its excursion spans.
    pub spans: Vec<Option<(Real, Real)>>,
}

/// Waypoints at most `spacing` (m) apart in the path parameter along `path`, the segments
/// beginning with the `excursions` given (one entry per segment).
pub fn layout(
    path: &[Point2],
    phis: &[Real],
    excursions: &[Option<ExcursionPlan>],
    spacing: Real,
) -> Layout {
    let seg: Vec<Real> = path.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let exc: Vec<Real> = (0..seg.len())
        .map(|k| excursions.get(k).copied().flatten().map_or(0.0, |e| e.length))
        .collect();
    let total: Real = seg.iter().sum::<Real>() + exc.iter().sum::<Real>();
    let count = ((total / spacing).ceil() as usize).max(1);
    let mut spans = Vec::with_capacity(seg.len());
    let mut start = 0.0;
    for k in 0..seg.len() {
        spans.push((exc[k] > 0.0).then_some((start, start + exc[k])));
        start += exc[k] + seg[k];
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
        while k + 1 < seg.len() && s > acc + exc[k] + seg[k] {
            acc += exc[k] + seg[k];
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
    ends: Vec<Option<Excursion>>,
}

impl<'a> ExcursionTracker<'a> {
    /// A tracker for the excursions of `path` with vertex charts `vertices`.
    pub fn new(layer: &'a KinematicLayer, path: &'a [Point2], vertices: &'a [VertexChart]) -> Self {
        ExcursionTracker {
            layer,
            path,
            vertices,
            ends: vec![None; path.len().saturating_sub(1)],
        }
    }

    /// Fixes the chart motion of segment `e`'s excursion for base attitudes `theta_a` and
    /// `theta_b` (rad) at its two ends, representatives nearest `reference`; `None` when its
    /// point has no configuration on one of the branches there.
    pub fn begin(&mut self, e: usize, theta_a: Real, theta_b: Real, reference: &[Real]) -> Option<()> {
        let (layer, p) = (self.layer, &self.path[e]);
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
