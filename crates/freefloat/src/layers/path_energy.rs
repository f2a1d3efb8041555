//! The energy layer's model of the executed motion: the kinetic energy `∫ T dt` that tracking a
//! polyline end-effector path with given vertex orientations will spend.
//!
//! **What tracking executes.** On a segment `a → b` of length `L` the end effector moves along
//! the unit direction `t̂` and its orientation is interpolated linearly between the vertex
//! orientations, so the path fixes the turn rate `φ' = (φ_b − φ_a) / L` as well. With both, the
//! joint rate per unit path speed `q' = dq/ds` is unique: `J* q' = [t̂; φ']` ([`PathFrame`]).
//! The time law gives the path speed `ṡ(s)` and `T = ½ ṡ² q'ᵀ H* q'`, so
//! `∫ T dt = ∫ ṡ(s) e(s) ds` with `e = ½ q'ᵀ H* q'` the energy per unit speed squared. (The
//! minimum-energy rate `T_min` that the first energy layer used is the lower bound over all turn
//! rates, and tracking never executes it: the orientation profile decides the rate.)
//!
//! **Quadrature.** `e(s)` is evaluated at the configurations of composite Simpson nodes along
//! each segment (one panel per [`PANEL_M`] of length): the analytic IK at the node's point and
//! interpolated orientation, at a base attitude interpolated between the vertices' attitudes. The
//! attitudes come from the tracking of the path the search starts from and are held: moving one
//! vertex changes the base motion downstream only slightly, and the pipeline judges the result
//! on the executed motion anyway. `ṡ(s)` is the time law of the path's total length, so a
//! shorter path also lowers the energy (at a given peak speed it is traversed in less time).
//!
//! **Feasibility.** A node is a configuration inside the joint limits, clear of obstacles by the
//! threshold and non-singular; with [`PathModel::set_first_pass`] also at a second attitude
//! (the energy layer's reason: tracking's first pass at the start attitude).
//!
//! Not modelled: the joint spline's smoothing of the rate jump at a vertex, corner rounding,
//! the stretch of the duration for the joint-rate limits, and orientation shifts tracking makes
//! where the asked orientation is infeasible.

use super::energy::PathFrame;
use super::joint_vec::Joints;
use super::kinematic::{full_q, Candidate, KinematicLayer};
use super::planar_arm::unwrap_angles;
use super::tracking::Tracked;
use crate::error::Result;
use crate::math::{Point2, Real, Vector2};
use crate::model::Data;
use crate::trajectory::time_law::{TimeLaw, TimeLawOptions, TimeLawTiming};

/// Largest length (m) of a Simpson panel: along a segment the configuration changes smoothly, and
/// 0.1 m panels reproduce a 1 cm quadrature of `e(s)` within 0.3 % on the shipped capture
/// scenarios' paths. 0.2 m panels (0.6 %) halve the energy layer's time, but over 6 seeds of
/// the three scenarios and three weightings their plans ended above the plan without the energy
/// layer in 5 of 54 runs (one by 60 %) against 2 (by ≤ 2 %) with 0.1 m.
pub const PANEL_M: Real = 0.1;

/// One vertex of the path as the model sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelVertex {
    /// End-effector point (m, inertial).
    pub point: Point2,
    /// End-effector orientation (rad, inertial), unwrapped along the path.
    pub phi: Real,
    /// Base attitude there (rad), held while the vertex moves.
    pub theta0: Real,
    /// Joint angles there (rad): the IK takes the joint representatives nearest to them.
    pub joints: Joints,
}

/// A feasible configuration and its path frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Joint angles (rad).
    pub q: Joints,
    /// `J*` and `H*` there.
    pub frame: PathFrame,
}

/// One segment of the path: its length and the energy per unit speed squared at its Simpson
/// nodes `u = k / (2m)`, `k = 0..=2m` (J per (m/s)²).
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Length (m).
    pub length: Real,
    /// `e` at the nodes, first at `a`, last at `b`.
    pub energy: Vec<Real>,
}

/// The model for one kinematic layer, elbow branch and time law (owns its model workspace).
pub struct PathModel<'l> {
    layer: &'l KinematicLayer,
    branch: Real,
    /// Distance every body keeps from obstacles at a node (m).
    threshold: Real,
    law: TimeLawOptions,
    /// The law's speed as a function of the normalized arc length (see [`SpeedShape`]).
    shape: SpeedShape,
    /// Largest Simpson panel (m), [`PANEL_M`] unless set.
    panel: Real,
    /// The attitude of tracking's first pass (see [`PathModel::set_first_pass`]).
    first_pass: Option<Real>,
    data: Data,
}

impl<'l> PathModel<'l> {
    /// A model over `layer` on elbow `branch`, nodes keeping `threshold` (m), timed by `law`.
    pub fn new(
        layer: &'l KinematicLayer,
        branch: Real,
        threshold: Real,
        law: TimeLawOptions,
    ) -> Self {
        PathModel {
            layer,
            branch,
            threshold,
            law,
            shape: SpeedShape::new(&law),
            panel: PANEL_M,
            first_pass: None,
            data: Data::new(&layer.robot),
        }
    }

    /// From now on every node must be feasible also at base attitude `theta0` (`None`: not).
    pub fn set_first_pass(&mut self, theta0: Option<Real>) {
        self.first_pass = theta0;
    }

    /// The same model with Simpson panels of at most `panel` (m).
    pub fn with_panel(mut self, panel: Real) -> Self {
        self.panel = panel;
        self
    }

    /// The configuration at `p` with orientation `phi` and base attitude `theta0` (joints nearest
    /// `reference`): `None` when out of reach, outside the joint limits or closer than the
    /// threshold to an obstacle (at the first-pass attitude too, when set).
    pub fn configuration(
        &self,
        p: &Point2,
        phi: Real,
        theta0: Real,
        reference: &[Real],
    ) -> Option<Candidate> {
        let layer = self.layer;
        let threshold = Some(self.threshold);
        let c = layer.configuration_clear(p, phi, self.branch, theta0, reference, threshold)?;
        if let Some(t0) = self.first_pass {
            layer.configuration_clear(p, phi, self.branch, t0, reference, threshold)?;
        }
        Some(c)
    }

    /// The node of configuration `c`; `None` when singular (manipulability below the kinematic
    /// threshold, or `J*` not invertible).
    pub fn frame(&mut self, c: &Candidate) -> Option<Node> {
        let layer = self.layer;
        // The candidate's q is finite and of the right length: the model cannot reject it.
        let frame = PathFrame::at(&layer.robot, &mut self.data, &full_q(&c.pose, &c.q)).ok()??;
        (frame.manipulability >= layer.options.manipulability_threshold)
            .then_some(Node { q: c.q, frame })
    }

    /// [`PathModel::configuration`] and its [`PathModel::frame`].
    pub fn node(
        &mut self,
        p: &Point2,
        phi: Real,
        theta0: Real,
        reference: &[Real],
    ) -> Option<Node> {
        let c = self.configuration(p, phi, theta0, reference)?;
        self.frame(&c)
    }

    /// The node of a vertex at its own point and orientation.
    pub fn vertex_node(&mut self, v: &ModelVertex) -> Option<Node> {
        self.node(&v.point, v.phi, v.theta0, &v.joints)
    }

    /// Simpson nodes of the segment `a → b`: `2m + 1` for `m` panels of at most the panel length.
    fn node_count(&self, length: Real) -> usize {
        2 * (length / self.panel).ceil().max(1.0) as usize + 1
    }

    /// The configurations of the interior Simpson nodes of `a → b`, joints continued from `qa`
    /// (the configuration at `a`); `None` as soon as one is infeasible. Separate from the frames
    /// so that an infeasible candidate costs no dynamics.
    pub fn interior(
        &self,
        a: &ModelVertex,
        qa: &[Real],
        b: &ModelVertex,
    ) -> Option<Vec<Candidate>> {
        let d = b.point - a.point;
        let nodes = self.node_count(d.norm());
        let mut out = Vec::with_capacity(nodes - 2);
        let mut reference = Joints::from_slice(qa);
        for k in 1..nodes - 1 {
            let u = k as Real / (nodes - 1) as Real;
            let c = self.configuration(
                &(a.point + d * u),
                a.phi + u * (b.phi - a.phi),
                a.theta0 + u * (b.theta0 - a.theta0),
                &reference,
            )?;
            reference = c.q;
            out.push(c);
        }
        Some(out)
    }

    /// The energy samples of the segment `a → b` with end nodes `na`, `nb` and interior
    /// configurations `interior` ([`PathModel::interior`]); `None` when one is singular. A
    /// zero-length segment has no energy.
    pub fn segment_from(
        &mut self,
        a: &ModelVertex,
        na: &Node,
        b: &ModelVertex,
        nb: &Node,
        interior: &[Candidate],
    ) -> Option<Segment> {
        let d = b.point - a.point;
        let length = d.norm();
        if length <= 1e-12 {
            return Some(Segment {
                length: 0.0,
                energy: vec![0.0; 3],
            });
        }
        let dir: Vector2 = d / length;
        let rate = (b.phi - a.phi) / length;
        let mut energy = Vec::with_capacity(interior.len() + 2);
        energy.push(na.frame.energy(&dir, rate));
        for c in interior {
            energy.push(self.frame(c)?.frame.energy(&dir, rate));
        }
        energy.push(nb.frame.energy(&dir, rate));
        Some(Segment { length, energy })
    }

    /// The energy samples of the segment `a → b` whose end nodes are `na`, `nb`; `None` when an
    /// interior node is infeasible.
    pub fn segment(
        &mut self,
        a: &ModelVertex,
        na: &Node,
        b: &ModelVertex,
        nb: &Node,
    ) -> Option<Segment> {
        let interior = self.interior(a, &na.q, b)?;
        self.segment_from(a, na, b, nb, &interior)
    }

    /// `∫ ṡ e ds` (J s) over `segments` in path order, with `ṡ(s)` from the time law of their
    /// total length.
    pub fn cost<'s>(&self, segments: impl Iterator<Item = &'s Segment> + Clone) -> Real {
        let total: Real = segments.clone().map(|g| g.length).sum();
        let Ok(law) = TimeLaw::new(total, &self.law) else {
            return Real::NAN;
        };
        if law.duration <= 0.0 {
            return 0.0;
        }
        let scale = total / law.duration;
        let speed = |s: Real| scale * self.shape.at(s / total);
        let mut start = 0.0;
        let mut sum = 0.0;
        for g in segments {
            let m = g.energy.len() - 1;
            let h = g.length / m as Real;
            for (k, e) in g.energy.iter().enumerate() {
                let w = if k == 0 || k == m {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                sum += h / 3.0 * w * speed(start + k as Real * h) * e;
            }
            start += g.length;
        }
        sum
    }

    /// The vertices' nodes and segments, `None` when a node is infeasible.
    pub fn segments(&mut self, vertices: &[ModelVertex]) -> Option<(Vec<Node>, Vec<Segment>)> {
        let nodes: Vec<Node> = vertices
            .iter()
            .map(|v| self.vertex_node(v))
            .collect::<Option<_>>()?;
        let segments = (1..vertices.len())
            .map(|i| self.segment(&vertices[i - 1], &nodes[i - 1], &vertices[i], &nodes[i]))
            .collect::<Option<_>>()?;
        Some((nodes, segments))
    }

    /// The modelled `∫ T dt` (J s) of a whole path, `None` when a node is infeasible.
    pub fn path_energy(&mut self, vertices: &[ModelVertex]) -> Option<Real> {
        let (_, segments) = self.segments(vertices)?;
        Some(self.cost(segments.iter()))
    }
}

/// The speed of a time law as a function of where on the path it is: `ṡ(s) = (L / T) g(s / L)`,
/// with `g` the speed of the same law on a unit path in unit time (min-jerk and trapezoidal laws
/// keep their shape when scaled). `g` is tabulated once, so the model does not invert `s(t)` at
/// every Simpson node of every candidate.
#[derive(Debug, Clone)]
struct SpeedShape {
    /// `g` at `x = k / (len − 1)`.
    table: Vec<Real>,
}

impl SpeedShape {
    /// Table intervals: `g` is smooth except at the rest ends (`g ~ x^(2/3)` for min jerk), where
    /// linear interpolation over 1/1024 of the path changes the energy of a node by far less
    /// than the model's other approximations.
    const INTERVALS: usize = 1024;

    fn new(law: &TimeLawOptions) -> SpeedShape {
        let unit = TimeLawOptions {
            timing: TimeLawTiming::Duration(1.0),
            ..*law
        };
        let table = match TimeLaw::new(1.0, &unit) {
            Ok(l) => (0..=Self::INTERVALS)
                .map(|k| l.eval(l.time_at(k as Real / Self::INTERVALS as Real)).1)
                .collect(),
            Err(_) => vec![0.0; Self::INTERVALS + 1],
        };
        SpeedShape { table }
    }

    /// `g(x)`, `x` clamped to [0, 1].
    fn at(&self, x: Real) -> Real {
        let f = x.clamp(0.0, 1.0) * Self::INTERVALS as Real;
        let k = (f.floor() as usize).min(Self::INTERVALS - 1);
        let u = f - k as Real;
        self.table[k] + u * (self.table[k + 1] - self.table[k])
    }
}

/// What tracking executed at each vertex of a path: the model's starting point.
#[derive(Debug, Clone, PartialEq)]
pub struct VertexStates {
    /// End-effector orientation (rad): the tracked one, which differs from the asked one where
    /// tracking had to shift it.
    pub phis: Vec<Real>,
    /// Base attitude (rad): held by the model while the vertex moves.
    pub theta0: Vec<Real>,
    /// Joint angles (rad): the IK's representatives are taken nearest to them.
    pub joints: Vec<Joints>,
}

impl VertexStates {
    /// The states of `tracked` at the vertices of the `path` it tracked: linear between the
    /// waypoints around each vertex's arc length (tracking spaces the waypoints uniformly over
    /// the path's length).
    pub fn from_tracking(path: &[Point2], tracked: &Tracked) -> VertexStates {
        let s = &tracked.s;
        let mut out = VertexStates {
            phis: Vec::with_capacity(path.len()),
            theta0: Vec::with_capacity(path.len()),
            joints: Vec::with_capacity(path.len()),
        };
        let mut sv = 0.0;
        for (i, p) in path.iter().enumerate() {
            if i > 0 {
                sv += (p - path[i - 1]).norm();
            }
            let j = s.partition_point(|&x| x <= sv).clamp(1, s.len() - 1);
            let u = ((sv - s[j - 1]) / (s[j] - s[j - 1])).clamp(0.0, 1.0);
            let lerp = |a: Real, b: Real| a + u * (b - a);
            out.phis.push(lerp(tracked.phi[j - 1], tracked.phi[j]));
            out.theta0
                .push(lerp(tracked.theta0[j - 1], tracked.theta0[j]));
            let (qa, qb) = (tracked.joints[j - 1], tracked.joints[j]);
            out.joints
                .push(Joints::from_fn(qa.len(), |k| lerp(qa[k], qb[k])));
        }
        out
    }
}

/// The model's vertices of `path` with the executed `states` (orientations unwrapped the way
/// tracking interpolates them: the shortest way between consecutive vertices).
pub fn model_vertices(path: &[Point2], states: &VertexStates) -> Result<Vec<ModelVertex>> {
    let n = path.len();
    let (phis, theta0, joints) = (&states.phis, &states.theta0, &states.joints);
    if phis.len() != n || theta0.len() != n || joints.len() != n {
        return Err(crate::error::Error::invalid(
            "energy layer vertices",
            format!(
                "{} orientations, {} attitudes, {} joint vectors",
                phis.len(),
                theta0.len(),
                joints.len()
            ),
            format!("one per path vertex ({n})"),
        ));
    }
    let phis = unwrap_angles(phis);
    Ok((0..n)
        .map(|i| ModelVertex {
            point: path[i],
            phi: phis[i],
            theta0: theta0[i],
            joints: joints[i],
        })
        .collect())
}
