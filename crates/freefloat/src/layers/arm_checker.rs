//! The whole-arm state-validity checker: the improved RRT* grows the end-effector path in the
//! inertial frame unchanged, and this checker decides which end-effector points and motions are
//! allowed for the whole arm.
//!
//! **Points.** `p` is valid iff it is in the sampling bounds, outside every keep-out zone, the end
//! effector is at least `d_safe` from every obstacle (clearance layer), the flexibility at `p` is
//! at least `min_flexibility`, and at least one feasible, non-singular configuration exists: joint
//! limits hold and every body is at least `d_safe + margin + δ` from every obstacle at the
//! predicted base attitude. The configuration used is the *canonical* one: the first feasible
//! non-singular candidate (at the predicted attitude) in the order orientation `φ_ref(p) + jΔ` (j = 0, 1, −1, 2, −2, ...;
//! Δ = 2π / orientation_samples), preferred elbow branch first, where `φ_ref` turns with the
//! direction from the shoulder to `p` and equals the start orientation at the start. A
//! deterministic, mostly continuous choice, so neighbouring nodes get neighbouring arm postures.
//!
//! **Motions.** The arm motion of an edge `a → b` is defined as: the end effector visits points
//! spaced at most `ee_step` along the straight segment, with the orientation interpolated
//! linearly from the canonical `φ_a` to `φ_b` and the (common) elbow branch kept; between those
//! IK configurations the joints move linearly (the base follows the fixed centre of mass). The
//! edge is valid iff both ends are valid, the segment stays in the bounds,
//! out of keep-out zones and `d_safe` from inertial obstacles (exact segment distance), every IK
//! configuration respects the joint limits with continuous joint angles, and every checked
//! configuration is at least `d_safe + margin + δ` from every obstacle, where the checked
//! configurations are dense enough that no point of any body moves more than δ between two
//! consecutive ones ([`PlanarArm::motion_gains`](super::PlanarArm::motion_gains): `Σ_i g_i |Δq_i| ≤ δ`). Since the distance to an
//! obstacle changes by at most the displacement of the body, every configuration of the motion
//! is then at least `d_safe + margin` away: the test is conservative and exact for the motion it
//! defines, not sampled. An edge whose ends are on different elbow branches (3 joints) moves the
//! elbow angle γ linearly through the stretch instead of the orientation
//! ([`super::elbow_chart`]; `switch_configurations`), checked the same way; with 2 joints it is
//! an excursion through the stretched arm at one of its ends plus the segment on the other
//! branch ([`super::branch_excursion`]; `excursion_edge`).
//!
//! **Base attitude.** Angular momentum conservation is not integrable, so the attitude at a node
//! depends on the path. Each node gets a predicted attitude: the start attitude plus the change
//! of a straight joint motion from the start configuration to the node's configuration
//! ([`KinematicLayer::attitude_change`], iterated to a fixed point with the node's IK), or the
//! start attitude itself when `predict_attitude` is off; edges interpolate it linearly and the
//! checker keeps the extra `margin` (m). The tracking layer computes the true base motion and
//! the pipeline checks the final trajectory exactly (docs/decisions.md).
//!
//! **Sampling.** The checker weights the planners' uniform samples by flexibility
//! ([`StateValidityChecker::sample_weight`]): a sample is kept with probability
//! `min(1, f / flexibility_saturation)`, `f` the flexibility at the start attitude.
//!
//! With `whole_arm = false` (the Fig. 23b ablation) only the end effector is checked against
//! obstacles; links and base are ignored while planning.

use super::clearance::ClearanceOptions;
use super::joint_vec::{ArmVec, Joints};
use super::kinematic::{Candidate, KinematicLayer};
use super::planar_arm::wrap;
use super::tree_energy::{energy_hook, TreeEnergyOptions};
use crate::geometry::{Bounds, Obstacle, World};
use crate::math::{Point2, Real};
use crate::model::Data;
use crate::planning::StateValidityChecker;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Why a point was rejected (Fig. 13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PruneReason {
    /// Inside a keep-out zone.
    KeepOut,
    /// Flexibility below `min_flexibility`.
    LowFlexibility,
    /// The end effector is closer than `d_safe` to an obstacle.
    Clearance,
    /// No inverse-kinematics solution inside the joint limits (or none collision-free).
    NoIk,
    /// Only singular configurations (manipulability below the threshold).
    Singular,
}

impl PruneReason {
    /// The name used in the bindings (`keep_out`, `low_flexibility`, ...).
    pub fn as_str(&self) -> &'static str {
        match self {
            PruneReason::KeepOut => "keep_out",
            PruneReason::LowFlexibility => "low_flexibility",
            PruneReason::Clearance => "clearance",
            PruneReason::NoIk => "no_ik",
            PruneReason::Singular => "singular",
        }
    }
}

/// Settings of an [`ArmChecker`] (set by the capture pipeline).
#[derive(Debug, Clone, PartialEq)]
pub struct ArmCheckerSettings {
    /// End-effector sampling region (m, inertial).
    pub bounds: Bounds,
    /// Keep-out zones of the end effector (inertial).
    pub keep_out: Vec<Obstacle>,
    /// Clearance layer options.
    pub clearance: ClearanceOptions,
    /// Base attitude at the start (rad).
    pub theta_pred: Real,
    /// Predict each node's attitude by a straight joint motion from the start (true), or use the
    /// start attitude everywhere (false, the naive prediction kept for comparison).
    pub predict_attitude: bool,
    /// Extra distance (m) for the base-attitude prediction error.
    pub margin_m: Real,
    /// Largest body displacement (m) between checked configurations of a motion.
    pub delta_m: Real,
    /// Largest end-effector step (m) between IK configurations of a motion.
    pub ee_step_m: Real,
    /// Check links and base (false = only the end effector, the Fig. 23b ablation).
    pub whole_arm: bool,
    /// The start point and its configuration (the start node uses the given joint angles).
    pub start: Point2,
    /// Start joint angles (rad).
    pub q_start: Joints,
    /// Start end-effector orientation (rad).
    pub phi_start: Real,
    /// Preferred elbow branch (that of the start).
    pub branch: Real,
    /// Grasp point (m), tolerance (m), allowed approach orientations `[min, max]` (rad).
    pub grasp: Point2,
    /// Grasp tolerance (m).
    pub grasp_tolerance_m: Real,
    /// Allowed end-effector orientations at the grasp (rad), `None` = any.
    pub approach_rad: Option<[Real; 2]>,
    /// The paper's energy layer as a tree-growth hook ([`super::tree_energy`]).
    pub tree_energy: TreeEnergyOptions,
    /// Edges may switch elbow branch (3-joint arms, [`super::elbow_chart`]). Off, every edge
    /// keeps one branch; the capture pipeline turns it on only for the trees grown after a tree
    /// without a path (docs/decisions.md, "A branch switch only after a tree without a path").
    pub branch_switch: bool,
}

/// The whole-arm checker (see the module documentation).
pub struct ArmChecker<'l> {
    layer: &'l KinematicLayer,
    s: ArmCheckerSettings,
    keep_out: World,
    ee_world: World,
    gains: ArmVec<Real>,
    shoulder: Point2,
    cache: Mutex<HashMap<(u64, u64), Result<Candidate, PruneReason>>>,
    pruned: Mutex<Vec<(Point2, PruneReason)>>,
    /// Every feasible configuration at the grasp point (computed on first use, see
    /// [`ArmChecker::goal_configurations`]).
    goal_configs: Mutex<Option<Vec<Candidate>>>,
    /// The grasp configuration each edge `a → grasp` was accepted with, by `a`.
    goal_choice: Mutex<HashMap<(u64, u64), Candidate>>,
    /// Points whose configuration an accepted edge has fixed (their `cache` entry is it).
    fixed: Mutex<std::collections::HashSet<(u64, u64)>>,
    /// Nanoseconds spent in the clearance layer (end-effector distances, whole-arm motion tests).
    clearance_ns: AtomicU64,
    /// Nanoseconds spent in the kinematic layer (IK, flexibility, manipulability).
    kinematic_ns: AtomicU64,
}

/// A copy with the same caches, fixed configurations and goal choices: a capture run branched
/// from a grown tree (the capture pipeline's `TreeCache`) continues exactly as the run that grew
/// it would.
impl Clone for ArmChecker<'_> {
    fn clone(&self) -> Self {
        fn copy<T: Clone>(m: &Mutex<T>) -> Mutex<T> {
            Mutex::new(m.lock().unwrap_or_else(|e| e.into_inner()).clone())
        }
        ArmChecker {
            layer: self.layer,
            s: self.s.clone(),
            keep_out: self.keep_out.clone(),
            ee_world: self.ee_world.clone(),
            gains: self.gains,
            shoulder: self.shoulder,
            cache: copy(&self.cache),
            pruned: copy(&self.pruned),
            goal_configs: copy(&self.goal_configs),
            goal_choice: copy(&self.goal_choice),
            fixed: copy(&self.fixed),
            clearance_ns: AtomicU64::new(self.clearance_ns.load(Ordering::Relaxed)),
            kinematic_ns: AtomicU64::new(self.kinematic_ns.load(Ordering::Relaxed)),
        }
    }
}

fn add_ns(counter: &AtomicU64, since: Instant) {
    counter.fetch_add(since.elapsed().as_nanos() as u64, Ordering::Relaxed);
}

const MAX_PRUNED: usize = 50_000;

/// Grid orientation steps either side of an edge's start orientation tried at its end when the
/// end's canonical configuration does not connect ([`ArmChecker`]'s `connect`).
pub const ALTERNATIVE_STEPS: usize = 2;

/// Largest joint change (rad) between consecutive IK configurations of an edge motion.
pub const MAX_JOINT_STEP: Real = 0.5;

/// Continuity of an edge: a joint that would have to jump more than [`MAX_JOINT_STEP`] between
/// consecutive configurations `a`, `b` (a 2π representative switch at a joint limit, or a
/// near-singular flip) makes the edge invalid.
fn jumps(a: &Joints, b: &Joints, n: usize) -> bool {
    (0..n).any(|k| (a[k] - b[k]).abs() > MAX_JOINT_STEP)
}

/// Largest change of the elbow angle γ (rad) between consecutive IK configurations of an edge
/// that switches elbow branch ([`super::elbow_chart`]).
pub const MAX_ELBOW_STEP: Real = 0.1;

/// Largest change of the end-effector orientation (rad) between consecutive IK configurations
/// of an edge on one branch.
pub const MAX_ORIENTATION_STEP: Real = 0.1;

impl<'l> ArmChecker<'l> {
    /// A checker over `layer` with `settings`; keep-out zones and inertial obstacles are
    /// compiled once (they were validated by the pipeline).
    pub fn new(layer: &'l KinematicLayer, settings: ArmCheckerSettings) -> crate::Result<Self> {
        let keep_out = World::new(settings.bounds, settings.keep_out.clone())?;
        let inertial: Vec<Obstacle> = layer
            .obstacles
            .obstacles()
            .iter()
            .filter(|(f, _)| *f == super::arm_collision::ObstacleFrame::Inertial)
            .map(|(_, o)| o.clone())
            .collect();
        let ee_world = World::new(settings.bounds, inertial)?;
        let start_pose = layer
            .arm
            .pose_com(&layer.com, settings.theta_pred, &settings.q_start);
        Ok(ArmChecker {
            gains: layer.arm.motion_gains(),
            shoulder: start_pose.joints[0],
            layer,
            s: settings,
            keep_out,
            ee_world,
            cache: Mutex::new(HashMap::new()),
            pruned: Mutex::new(Vec::new()),
            goal_configs: Mutex::new(None),
            goal_choice: Mutex::new(HashMap::new()),
            fixed: Mutex::new(std::collections::HashSet::new()),
            clearance_ns: AtomicU64::new(0),
            kinematic_ns: AtomicU64::new(0),
        })
    }

    /// Points rejected so far, with the reason (at most 50 000, first come).
    pub fn pruned(&self) -> Vec<(Point2, PruneReason)> {
        self.pruned
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// Seconds spent in the clearance and kinematic layers so far.
    pub fn layer_times(&self) -> (Real, Real) {
        (
            self.clearance_ns.load(Ordering::Relaxed) as Real * 1e-9,
            self.kinematic_ns.load(Ordering::Relaxed) as Real * 1e-9,
        )
    }

    /// The settings.
    pub fn settings(&self) -> &ArmCheckerSettings {
        &self.s
    }

    /// Kinetic energy per unit end-effector speed squared (kg) of the motion from `a` (its node
    /// configuration `ca`) into `x`: `½ q'ᵀ H* q'` for the joint rate that moves the end
    /// effector along `a → x` while turning from `ca`'s orientation to `x`'s (eq. 13 at zero
    /// momentum). `x`'s configuration keeps `a`'s offset from the reference orientation, its
    /// branch and its base attitude (the energy field around one new node, Fig. 9: one IK per
    /// evaluation instead of the canonical search, which made the hook cost 10× the tree;
    /// clearance is the planner's motion check of the node picked). `None` where `x` has no
    /// configuration inside the joint limits or `J*` is singular.
    fn edge_energy(&self, data: &mut Data, a: &Point2, ca: &Candidate, x: &Point2) -> Option<Real> {
        let d = x - a;
        let length = d.norm();
        if length <= 0.0 {
            return None;
        }
        let phi = ca.phi + self.reference_orientation(x) - self.reference_orientation(a);
        let cx = self
            .layer
            .configuration(x, phi, ca.branch, ca.pose.theta0, &ca.q)?;
        let q = super::kinematic::full_q(&cx.pose, &cx.q);
        let frame = super::energy::PathFrame::at(&self.layer.robot, data, &q).ok()??;
        Some(frame.energy(&(d / length), wrap(cx.phi - ca.phi) / length))
    }

    /// The kinematic layer the checker works on.
    pub fn layer(&self) -> &'l KinematicLayer {
        self.layer
    }

    /// The distance every body must keep from obstacles at a checked configuration (m):
    /// `d_safe + margin + δ`.
    pub fn body_threshold(&self) -> Real {
        self.s.clearance.d_safe_m + self.s.margin_m + self.s.delta_m
    }

    /// True when the configuration keeps every body [`Self::body_threshold`] from obstacles
    /// (always, with `whole_arm = false`).
    fn config_clear(&self, c: &Candidate) -> bool {
        !self.s.whole_arm || self.layer.is_clear(&c.pose, self.body_threshold())
    }

    fn in_goal(&self, p: &Point2) -> bool {
        (p - self.s.grasp).norm() <= self.s.grasp_tolerance_m
    }

    fn approach_ok(&self, p: &Point2, phi: Real) -> bool {
        match self.s.approach_rad {
            Some([lo, hi]) if self.in_goal(p) => {
                let x = lo + (phi - lo).rem_euclid(std::f64::consts::TAU);
                x <= hi
            }
            _ => true,
        }
    }

    fn reference_orientation(&self, p: &Point2) -> Real {
        let a = p - self.shoulder;
        let b = self.s.start - self.shoulder;
        self.s.phi_start + a.y.atan2(a.x) - b.y.atan2(b.x)
    }

    /// The sampling weight at `p` (see [`KinematicOptions::flexibility_saturation`]): the
    /// flexibility at the start attitude over the saturation, at most 1. Points the cheap tests
    /// reject (bounds, keep-out, end-effector clearance) get weight 1, so they reach the
    /// validity test and are recorded as pruned with their reason.
    ///
    /// [`KinematicOptions::flexibility_saturation`]: super::KinematicOptions::flexibility_saturation
    fn flexibility_weight(&self, p: &Point2) -> Real {
        let s = &self.s;
        let layer = self.layer;
        let saturation = layer.options.flexibility_saturation;
        if saturation <= 0.0
            || !s.bounds.contains(p)
            || self.keep_out.obstacle_containing(p).is_some()
            || !s.clearance.is_clear(self.ee_world.clearance(p))
        {
            return 1.0;
        }
        let t0 = Instant::now();
        let n = layer.options.orientation_samples;
        let stop_at = ((saturation * n as Real).ceil() as usize).max(1);
        let threshold = s.whole_arm.then(|| self.body_threshold());
        let f = layer.flexibility(p, s.theta_pred, threshold, &s.q_start, stop_at);
        add_ns(&self.kinematic_ns, t0);
        (f / saturation).min(1.0)
    }

    /// The canonical configuration at `p`, or why there is none.
    fn evaluate(&self, p: &Point2) -> Result<Candidate, PruneReason> {
        let s = &self.s;
        let layer = self.layer;
        if !s.bounds.contains(p) || self.keep_out.obstacle_containing(p).is_some() {
            return Err(PruneReason::KeepOut);
        }
        let t0 = Instant::now();
        let ee_clear = layer.obstacles.point_distance(
            p,
            &layer.arm.base_for(&layer.com, s.theta_pred, &s.q_start),
            s.theta_pred,
        );
        add_ns(&self.clearance_ns, t0);
        if !s.clearance.is_clear(ee_clear) {
            return Err(PruneReason::Clearance);
        }
        let t1 = Instant::now();
        let r = self.evaluate_configurations(p);
        add_ns(&self.kinematic_ns, t1);
        r
    }

    fn evaluate_configurations(&self, p: &Point2) -> Result<Candidate, PruneReason> {
        let s = &self.s;
        let layer = self.layer;
        if *p == s.start {
            let pose = layer.arm.pose_com(&layer.com, s.theta_pred, &s.q_start);
            return Ok(Candidate {
                q: s.q_start,
                phi: s.phi_start,
                branch: s.branch,
                pose,
            });
        }
        let n = layer.options.orientation_samples;
        let need = (layer.options.min_flexibility * n as Real).ceil() as usize;
        let threshold = s.whole_arm.then(|| self.body_threshold());
        // The grasp point is where the motion must end, not a node the tree may avoid: the
        // flexibility pruning (a preference for roomy regions) does not apply to it.
        if need > 0
            && !self.in_goal(p)
            && layer.flexibility(p, s.theta_pred, threshold, &s.q_start, need) * (n as Real)
                < need as Real - 0.5
        {
            return Err(PruneReason::LowFlexibility);
        }
        // Predicted attitude at p: the start attitude plus the attitude change of a straight
        // joint motion from the start to the configuration found (fixed point, a few passes).
        if self.in_goal(p) {
            // The grasp point: the canonical search, else any feasible grasp configuration
            // (each at its own predicted attitude, start branch first).
            let canonical = self.canonical(p);
            if canonical.is_ok() {
                return canonical;
            }
            let mut all = self.goal_configurations(p);
            all.sort_by_key(|c| c.branch != s.branch);
            return all.first().copied().ok_or(canonical.unwrap_err());
        }
        self.canonical(p)
    }

    /// The canonical configuration at `p` at its predicted attitude (module documentation).
    fn canonical(&self, p: &Point2) -> Result<Candidate, PruneReason> {
        if !self.layer.arm.orientation_is_free() {
            return self.canonical_two_joint(p);
        }
        let s = &self.s;
        let layer = self.layer;
        let mut data = layer.data();
        let mut theta = s.theta_pred;
        let mut cand = self.search(&mut data, p, theta)?;
        for _ in 0..if s.predict_attitude { 4 } else { 0 } {
            let next = s.theta_pred + layer.attitude_change(&mut data, &s.q_start, &cand.q);
            if (next - theta).abs() < 1e-4 {
                break;
            }
            theta = next;
            cand = self.search(&mut data, p, theta)?;
        }
        Ok(cand)
    }

    /// The canonical configuration of a 2-joint arm at `p`: the preferred branch, else the other,
    /// each at its own predicted attitude. One fixed point over both branches (the rule for
    /// free orientations) flips between them where a branch is clear at the other's attitude but
    /// not at its own, and ended at an attitude neither configuration predicts (0.3 rad off on
    /// generated problems, which tracking then found in collision).
    fn canonical_two_joint(&self, p: &Point2) -> Result<Candidate, PruneReason> {
        let s = &self.s;
        let layer = self.layer;
        let mut data = layer.data();
        let mut saw_config = false;
        for br in [s.branch, -s.branch] {
            let c = self.at_predicted(&mut data, p, br);
            let Some(c) = c.filter(|c| self.config_clear(c) && self.approach_ok(p, c.phi)) else {
                continue;
            };
            saw_config = true;
            if layer.candidate_manipulability(&mut data, &c) >= layer.options.manipulability_threshold
            {
                return Ok(c);
            }
        }
        Err(if saw_config {
            PruneReason::Singular
        } else {
            PruneReason::NoIk
        })
    }

    /// The configuration at `p` on `branch` (2 joints: the orientation follows) at its predicted
    /// attitude (the start's without `predict_attitude`).
    fn at_predicted(&self, data: &mut Data, p: &Point2, branch: Real) -> Option<Candidate> {
        let s = &self.s;
        if !s.predict_attitude {
            return self.layer.configuration(p, 0.0, branch, s.theta_pred, &s.q_start);
        }
        crate::capture::reachability_at_predicted(
            self.layer,
            data,
            p,
            0.0,
            branch,
            s.theta_pred,
            &s.q_start,
        )
    }

    /// The canonical configuration at `p` for base attitude θ0.
    fn search(&self, data: &mut Data, p: &Point2, theta0: Real) -> Result<Candidate, PruneReason> {
        let s = &self.s;
        let layer = self.layer;
        let n = layer.options.orientation_samples;
        let phi_ref = self.reference_orientation(p);
        let threshold = s.whole_arm.then(|| self.body_threshold());
        let step = std::f64::consts::TAU / n as Real;
        let mut saw_config = false;
        // Manipulability as a preference: the best feasible orientation within the window of
        // the reference (the grid is searched nearest first, so the window is a prefix).
        let window = layer.options.manipulability_window_rad;
        let mut preferred: Option<(Real, Candidate)> = None;
        for j in 0..n {
            let offset = if j % 2 == 1 {
                (j / 2 + 1) as Real
            } else {
                -((j / 2) as Real)
            };
            let phi = wrap(phi_ref + offset * step);
            if window > 0.0 && (offset * step).abs() > window + 1e-12 {
                if let Some((_, c)) = preferred {
                    return Ok(c);
                }
            }
            if !self.approach_ok(p, phi) {
                continue;
            }
            for br in [s.branch, -s.branch] {
                let Some(c) = layer.configuration_clear(p, phi, br, theta0, &s.q_start, threshold)
                else {
                    continue;
                };
                saw_config = true;
                let m = layer.candidate_manipulability(data, &c);
                if m >= layer.options.manipulability_threshold {
                    if window <= 0.0 || (offset * step).abs() > window + 1e-12 {
                        return Ok(c);
                    }
                    // The preference acts near a singularity only: the nearest feasible
                    // orientation (the first found) stays when it is comfortably regular, so
                    // the orientation does not change node by node where nothing is gained.
                    let comfortable = super::kinematic::PREFERENCE_NEAR_SINGULAR
                        * layer.options.manipulability_threshold;
                    if preferred.is_none() && m >= comfortable {
                        return Ok(c);
                    }
                    if preferred.is_none_or(|(best, _)| m > best) {
                        preferred = Some((m, c));
                    }
                }
            }
        }
        if let Some((_, c)) = preferred {
            return Ok(c);
        }
        Err(if saw_config {
            PruneReason::Singular
        } else {
            PruneReason::NoIk
        })
    }

    /// The canonical configuration at `p` or why there is none (cached); records rejections.
    pub fn node(&self, p: &Point2) -> Result<Candidate, PruneReason> {
        let key = (p.x.to_bits(), p.y.to_bits());
        if let Some(r) = self
            .cache
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(&key)
        {
            return *r;
        }
        let r = self.evaluate(p);
        if let Err(reason) = r {
            let mut pr = self.pruned.lock().unwrap_or_else(|e| e.into_inner());
            if pr.len() < MAX_PRUNED {
                pr.push((*p, reason));
            }
        }
        self.cache
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(key, r);
        r
    }

    /// The IK configurations of the edge motion `a → b` (see the module documentation), or
    /// `None` when one of them does not exist or leaves the joint limits. The first and last are
    /// the canonical configurations of `a` and `b`.
    pub fn edge_configurations(
        &self,
        ca: &Candidate,
        cb: &Candidate,
        a: &Point2,
        b: &Point2,
    ) -> Option<Vec<Candidate>> {
        if ca.branch != cb.branch {
            if !self.s.branch_switch {
                return None;
            }
            if super::branch_excursion::has_excursion(&self.layer.arm) {
                // The first of its two forms that is clear (its clearance test counts in the
                // kinematic layer's time).
                return self.excursion_edge(ca, cb, a, b).map(|(_, confs)| confs);
            }
            return self.switch_configurations(ca, cb, a, b);
        }
        let len = (b - a).norm();
        let dphi = wrap(cb.phi - ca.phi);
        // Steps of at most `ee_step` along the segment and MAX_ORIENTATION_STEP of orientation:
        // a short edge that turns the end effector far (the goal connection from a node a few
        // mm from the grasp to a grasp orientation 40° away) is a continuous self-motion, which
        // one step of IK would call a jump.
        let steps = ((len / self.s.ee_step_m).ceil() as usize)
            .max((dphi.abs() / MAX_ORIENTATION_STEP).ceil() as usize)
            .max(1);
        let (ta, tb) = (ca.pose.theta0, cb.pose.theta0);
        let mut out = Vec::with_capacity(steps + 1);
        out.push(*ca);
        let mut prev = ca.q;
        let n = self.layer.n_joints();
        // A redundant arm's numerical IK returns the solution nearest its seed: seeding each
        // step part of the way from the previous configuration to b's canonical one steers the
        // self-motion there (a closed-form IK ignores the seed but for the joint
        // representatives, which must stay those of the previous configuration).
        let steer = !self.layer.arm.has_analytic_ik();
        for i in 1..steps {
            let u = i as Real / steps as Real;
            let p = a + (b - a) * u;
            let reference = if steer {
                let w = 1.0 / (steps - i + 1) as Real;
                Joints::from_fn(n, |k| prev[k] + w * (cb.q[k] - prev[k]))
            } else {
                prev
            };
            let c = self.layer.configuration(
                &p,
                ca.phi + u * dphi,
                ca.branch,
                ta + u * (tb - ta),
                &reference,
            )?;
            if jumps(&c.q, &prev, n) {
                return None;
            }
            prev = c.q;
            out.push(c);
        }
        self.end_edge(out, &prev, cb)
    }

    /// The edge `out` (ending at `prev`) closed at `b`'s candidate `cb`, which must be `b`'s
    /// canonical configuration itself (same joint representatives) and one step away.
    fn end_edge(&self, mut out: Vec<Candidate>, prev: &Joints, cb: &Candidate) -> Option<Vec<Candidate>> {
        let last = self.layer.arm.within_limits(&cb.q, prev)?;
        if last != cb.q || jumps(&cb.q, prev, self.layer.n_joints()) {
            return None;
        }
        out.push(*cb);
        Some(out)
    }

    /// The IK configurations of an edge motion `a → b` whose ends are on different elbow
    /// branches: the end effector visits points at most `ee_step` apart on the straight segment
    /// and the elbow angle γ moves linearly from `a`'s to `b`'s through the stretch (γ = 0) in
    /// steps of at most [`MAX_ELBOW_STEP`], the wrist side kept ([`super::elbow_chart`]); `None`
    /// when the sides differ, a configuration does not exist, leaves the limits or jumps, or the
    /// arm has no elbow chart.
    fn switch_configurations(
        &self,
        ca: &Candidate,
        cb: &Candidate,
        a: &Point2,
        b: &Point2,
    ) -> Option<Vec<Candidate>> {
        let arm = &self.layer.arm;
        let (ga, side) = super::elbow_chart::elbow_of(arm, &ca.q)?;
        let (gb, side_b) = super::elbow_chart::elbow_of(arm, &cb.q)?;
        if side != side_b {
            return None;
        }
        let len = (b - a).norm();
        let steps = ((len / self.s.ee_step_m).ceil() as usize)
            .max(((gb - ga).abs() / MAX_ELBOW_STEP).ceil() as usize)
            .max(1);
        let (ta, tb) = (ca.pose.theta0, cb.pose.theta0);
        let n = self.layer.n_joints();
        let mut out = Vec::with_capacity(steps + 1);
        out.push(*ca);
        let mut prev = ca.q;
        for i in 1..steps {
            let u = i as Real / steps as Real;
            let p = a + (b - a) * u;
            let c = self.layer.configuration_elbow(
                &p,
                ga + u * (gb - ga),
                side,
                ta + u * (tb - ta),
                &prev,
            )?;
            if jumps(&c.q, &prev, n) {
                return None;
            }
            prev = c.q;
            out.push(c);
        }
        self.end_edge(out, &prev, cb)
    }

    /// The motion of a 2-joint edge `a → b` whose ends are on different branches: the excursion
    /// at `a` ([`super::branch_excursion`]) to `a`'s configuration on `b`'s branch, then the
    /// straight segment on that branch; else the segment on `a`'s branch, then the excursion at
    /// `b` (a switch needs both configurations of its point clear, which only one end may have).
    /// The first whose configurations exist and keep every body clear, with whether its
    /// excursion is at `b`, or `None`.
    fn excursion_edge(
        &self,
        ca: &Candidate,
        cb: &Candidate,
        a: &Point2,
        b: &Point2,
    ) -> Option<(bool, Vec<Candidate>)> {
        let mut data = self.layer.data();
        let excursion = |from: &Candidate, to: &Candidate| {
            super::branch_excursion::configurations(self.layer, from, to, MAX_JOINT_STEP)
        };
        [false, true].into_iter().find_map(|at_b| {
            let confs = if at_b {
                let turned = self.at_predicted(&mut data, b, ca.branch)?;
                let mut out = self.edge_configurations(ca, &turned, a, b)?;
                out.extend(excursion(&turned, cb)?.into_iter().skip(1));
                out
            } else {
                let turned = self.at_predicted(&mut data, a, cb.branch)?;
                let mut out = excursion(ca, &turned)?;
                out.extend(self.edge_configurations(&turned, cb, a, b)?.into_iter().skip(1));
                out
            };
            self.edge_clear(&confs).then_some((at_b, confs))
        })
    }

    /// For consecutive path vertices `a → b` of a 2-joint arm on different branches: true when
    /// the edge switches at `b` ([`ArmChecker::excursion_edge`]).
    fn switches_at_end(&self, a: &Point2, b: &Point2, cb: &Candidate) -> bool {
        let Ok(ca) = self.node(a) else {
            return false;
        };
        ca.branch != cb.branch
            && super::branch_excursion::has_excursion(&self.layer.arm)
            && self.excursion_edge(&ca, cb, a, b).is_some_and(|(at_b, _)| at_b)
    }

    /// True when the joint-linear motion between two configurations keeps every body
    /// `d_safe + margin` away (checked configurations at most δ apart, each with `+ δ`).
    fn joint_segment_clear(&self, a: &Candidate, b: &Candidate) -> bool {
        let (qa, qb) = (&a.q, &b.q);
        let (ta, tb) = (a.pose.theta0, b.pose.theta0);
        let n = qa.len();
        let d: Real = (0..n)
            .map(|i| self.gains[i] * (qb[i] - qa[i]).abs())
            .sum::<Real>()
            + self.gains[n] * (tb - ta).abs();
        let pieces = (d / self.s.delta_m).ceil().max(1.0) as usize;
        let t = self.body_threshold();
        // The first configuration was checked by the caller; check the rest.
        for k in 1..=pieces {
            let u = k as Real / pieces as Real;
            let q = Joints::from_fn(n, |i| qa[i] + u * (qb[i] - qa[i]));
            let pose = self
                .layer
                .arm
                .pose_com(&self.layer.com, ta + u * (tb - ta), &q);
            if !self.layer.is_clear(&pose, t) {
                return false;
            }
        }
        true
    }

    fn motion_ok(&self, a: &Point2, b: &Point2) -> bool {
        let (Ok(ca), Ok(cb)) = (self.node(a), self.node(b)) else {
            return false;
        };
        let t0 = Instant::now();
        let ee_ok = self.keep_out.first_obstacle_hit(a, b).is_none()
            && self.ee_world.segment_clearance(a, b) >= self.s.clearance.d_safe_m;
        add_ns(&self.clearance_ns, t0);
        if !ee_ok {
            return false;
        }
        if !self.in_goal(b) {
            return self.connect(a, &ca, b, cb);
        }
        // A canonical grasp configuration on the other branch is tried after the same-branch
        // alternatives (the tree switches branch only where it must).
        let switch_last = cb.branch != ca.branch && self.s.branch_switch && *a != *b;
        if !switch_last && self.edge_ok(&ca, &cb, a, b) {
            if *a != *b {
                self.record_goal_choice(a, cb);
            }
            return true;
        }
        if *a == *b {
            return false;
        }
        // Goal-region connection: the edge may end in any feasible configuration at the grasp
        // point, nearest orientation to `a`'s first (the canonical one was tried above unless
        // it switches branch). With `branch_switch`, configurations on the other elbow branch
        // connect through a branch switch (`switch_configurations`) after every same-branch one.
        let mut alternatives = self.goal_configurations(b);
        let switch = self.s.branch_switch;
        alternatives
            .retain(|c| (switch || c.branch == ca.branch) && (c.q != cb.q || c.phi != cb.phi));
        if switch_last {
            alternatives.push(cb);
        }
        alternatives.sort_by(|x, y| {
            (x.branch != ca.branch)
                .cmp(&(y.branch != ca.branch))
                .then(wrap(x.phi - ca.phi).abs().total_cmp(&wrap(y.phi - ca.phi).abs()))
        });
        for c in alternatives {
            if self.edge_ok(&ca, &c, a, b) {
                self.record_goal_choice(a, c);
                return true;
            }
        }
        false
    }

    /// An edge `a → b` to a point that is not the grasp: with `b`'s canonical configuration,
    /// else (when `b`'s configuration is not fixed yet) with the orientation at `b` nearest to
    /// `a`'s among [`ALTERNATIVE_STEPS`] grid steps either side, same branch, at its predicted
    /// attitude. An accepted edge fixes the configurations of both ends (later edges use them),
    /// so the tree's postures follow its edges instead of one rule per point.
    fn connect(&self, a: &Point2, ca: &Candidate, b: &Point2, cb: Candidate) -> bool {
        let kb = (b.x.to_bits(), b.y.to_bits());
        let b_fixed = *b == self.s.start
            || self
                .fixed
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .contains(&kb);
        // An end whose canonical configuration is on the other branch is first tried on `a`'s
        // branch (the alternatives), then through a branch switch: the tree switches only where
        // it must, not wherever the canonical order happens to change branch.
        let switch_last = cb.branch != ca.branch && self.s.branch_switch && !b_fixed && *a != *b;
        if !switch_last && self.edge_ok(ca, &cb, a, b) {
            self.fix(a, *ca);
            self.fix(b, cb);
            return true;
        }
        if b_fixed || *a == *b {
            return false;
        }
        let t0 = Instant::now();
        let alternatives = self.alternatives(b, ca, &cb);
        add_ns(&self.kinematic_ns, t0);
        for c in alternatives.into_iter().chain(switch_last.then_some(cb)) {
            if self.edge_ok(ca, &c, a, b) {
                self.fix(a, *ca);
                self.fix(b, c);
                return true;
            }
        }
        false
    }

    /// Fixes the configuration of `p` (not the start or the grasp, which have their own rule).
    fn fix(&self, p: &Point2, c: Candidate) {
        if *p == self.s.start || self.in_goal(p) {
            return;
        }
        let key = (p.x.to_bits(), p.y.to_bits());
        let mut fixed = self.fixed.lock().unwrap_or_else(|e| e.into_inner());
        if fixed.insert(key) {
            self.cache
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .insert(key, Ok(c));
        }
    }

    /// Feasible, non-singular configurations at `b` on `ca`'s branch with the grid orientations
    /// nearest to `ca`'s (at most [`ALTERNATIVE_STEPS`] steps away, nearest first), other than
    /// `cb`; each at its predicted attitude (one fixed-point pass from `cb`'s).
    fn alternatives(&self, b: &Point2, ca: &Candidate, cb: &Candidate) -> Vec<Candidate> {
        let s = &self.s;
        let layer = self.layer;
        let mut data = layer.data();
        if !layer.arm.orientation_is_free() {
            // A 2-joint arm's one alternative is `b` on `a`'s branch (every orientation of the
            // grid is the same configuration), at its predicted attitude to the fixed point: one
            // pass from the other branch's attitude can be 0.3 rad off, which tracking then
            // finds in collision.
            return (ca.branch != cb.branch)
                .then(|| self.at_predicted(&mut data, b, ca.branch))
                .flatten()
                .filter(|c| {
                    self.config_clear(c)
                        && layer.candidate_manipulability(&mut data, c)
                            >= layer.options.manipulability_threshold
                })
                .into_iter()
                .collect();
        }
        let n = layer.options.orientation_samples;
        let step = std::f64::consts::TAU / n as Real;
        let base = (ca.phi / step).round();
        let mut out = Vec::new();
        for j in 0..=2 * ALTERNATIVE_STEPS {
            let offset = if j % 2 == 1 {
                (j / 2 + 1) as Real
            } else {
                -((j / 2) as Real)
            };
            let phi = wrap((base + offset) * step);
            if (wrap(phi - cb.phi)).abs() < 1e-9 && ca.branch == cb.branch {
                continue;
            }
            let Some(c0) = layer.configuration(b, phi, ca.branch, cb.pose.theta0, &ca.q) else {
                continue;
            };
            let theta = if s.predict_attitude {
                s.theta_pred + layer.attitude_change(&mut data, &s.q_start, &c0.q)
            } else {
                s.theta_pred
            };
            let Some(c) = layer.configuration(b, phi, ca.branch, theta, &ca.q) else {
                continue;
            };
            if self.config_clear(&c)
                && layer.candidate_manipulability(&mut data, &c)
                    >= layer.options.manipulability_threshold
            {
                out.push(c);
            }
        }
        out
    }

    fn edge_ok(&self, ca: &Candidate, cb: &Candidate, a: &Point2, b: &Point2) -> bool {
        let t1 = Instant::now();
        let confs = self.edge_configurations(ca, cb, a, b);
        add_ns(&self.kinematic_ns, t1);
        let Some(confs) = confs else {
            return false;
        };
        let t2 = Instant::now();
        let ok = self.edge_clear(&confs);
        add_ns(&self.clearance_ns, t2);
        ok
    }

    fn record_goal_choice(&self, a: &Point2, c: Candidate) {
        self.goal_choice
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert((a.x.to_bits(), a.y.to_bits()), c);
    }

    /// Every feasible, non-singular configuration at the grasp point `g` (grid orientations ×
    /// both branches, each at its own predicted attitude, approach range respected), computed
    /// once.
    pub fn goal_configurations(&self, g: &Point2) -> Vec<Candidate> {
        let mut slot = self.goal_configs.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(v) = slot.as_ref() {
            return v.clone();
        }
        let s = &self.s;
        let layer = self.layer;
        let t0 = Instant::now();
        let mut data = layer.data();
        let mut out = Vec::new();
        for i in 0..layer.options.orientation_samples {
            let phi = layer.orientation(i);
            if !self.approach_ok(g, phi) {
                continue;
            }
            for br in [s.branch, -s.branch] {
                let c = if s.predict_attitude {
                    crate::capture::reachability_at_predicted(
                        layer,
                        &mut data,
                        g,
                        phi,
                        br,
                        s.theta_pred,
                        &s.q_start,
                    )
                } else {
                    layer.configuration(g, phi, br, s.theta_pred, &s.q_start)
                };
                if let Some(c) = c.filter(|c| {
                    self.config_clear(c)
                        && layer.candidate_manipulability(&mut data, c)
                            >= layer.options.manipulability_threshold
                }) {
                    out.push(c);
                }
            }
        }
        if !layer.arm.orientation_is_free() {
            // A 2-joint arm has the same configurations at every grid orientation: one of each
            // (the goal connection tried each failing switch to the grasp 36 times).
            let mut seen: Vec<Joints> = Vec::new();
            out.retain(|c| {
                let first = !seen.contains(&c.q);
                seen.push(c.q);
                first
            });
        }
        add_ns(&self.kinematic_ns, t0);
        *slot = Some(out.clone());
        out
    }

    /// The orientation of each vertex of a path of the tree (rad): the canonical one, except at
    /// a final grasp vertex, which takes the configuration its incoming edge was accepted with.
    pub fn path_orientations(&self, path: &[Point2], fallback: Real) -> Vec<Real> {
        let choice = self.goal_choice.lock().unwrap_or_else(|e| e.into_inner());
        path.iter()
            .enumerate()
            .map(|(i, p)| {
                if i > 0 && i + 1 == path.len() && self.in_goal(p) {
                    let prev = path[i - 1];
                    if let Some(c) = choice.get(&(prev.x.to_bits(), prev.y.to_bits())) {
                        return c.phi;
                    }
                }
                self.node(p).map(|c| c.phi).unwrap_or(fallback)
            })
            .collect()
    }

    /// The chart of each vertex of a path of the tree ([`super::tracking::VertexChart`]): the
    /// branch and elbow coordinates of the configuration it was planned with (a final grasp
    /// vertex: the one its incoming edge was accepted with), so that tracking follows a branch
    /// switch where the tree made one.
    pub fn path_charts(&self, path: &[Point2]) -> Vec<super::tracking::VertexChart> {
        let choice = self.goal_choice.lock().unwrap_or_else(|e| e.into_inner()).clone();
        path.iter()
            .enumerate()
            .map(|(i, p)| {
                let c = (i > 0 && i + 1 == path.len() && self.in_goal(p))
                    .then(|| choice.get(&(path[i - 1].x.to_bits(), path[i - 1].y.to_bits())))
                    .flatten()
                    .copied()
                    .or_else(|| self.node(p).ok());
                super::tracking::VertexChart {
                    branch: c.map_or(self.s.branch, |c| c.branch),
                    elbow: c.and_then(|c| super::elbow_chart::elbow_of(&self.layer.arm, &c.q)),
                    theta0: c.map_or(self.s.theta_pred, |c| c.pose.theta0),
                    switch_on_arrival: i > 0
                        && c.is_some_and(|c| self.switches_at_end(&path[i - 1], p, &c)),
                }
            })
            .collect()
    }

    fn edge_clear(&self, confs: &[Candidate]) -> bool {
        if !self.s.whole_arm {
            // End effector only: base-frame obstacles against the visited points.
            let base_frame = self.layer.obstacles.len() > self.ee_world.obstacles().len();
            if base_frame {
                let t = self.s.clearance.d_safe_m + self.s.ee_step_m;
                return confs.iter().all(|c| {
                    self.layer
                        .obstacles
                        .point_distance(&c.pose.ee, &c.pose.base, c.pose.theta0)
                        >= t
                });
            }
            return true;
        }
        confs
            .windows(2)
            .all(|w| self.joint_segment_clear(&w[0], &w[1]))
    }
}

impl StateValidityChecker for ArmChecker<'_> {
    fn bounds(&self) -> Bounds {
        self.s.bounds
    }
    fn is_valid(&self, p: &Point2) -> bool {
        self.node(p).is_ok()
    }
    fn is_motion_valid(&self, a: &Point2, b: &Point2) -> bool {
        self.motion_ok(a, b)
    }
    fn clearance(&self, p: &Point2) -> Real {
        self.ee_world.clearance(p)
    }
    fn motion_clearance(&self, a: &Point2, b: &Point2) -> Real {
        self.ee_world.segment_clearance(a, b)
    }
    fn invalid_reason(&self, p: &Point2) -> Option<String> {
        self.node(p).err().map(|r| {
            let why = match r {
                PruneReason::KeepOut => "is outside the bounds or inside a keep-out zone",
                PruneReason::LowFlexibility => "has a flexibility below kinematic.min_flexibility",
                PruneReason::Clearance => "is closer than clearance.d_safe_m to an obstacle",
                PruneReason::NoIk => {
                    "has no configuration inside the joint limits with every body clear of the obstacles"
                }
                PruneReason::Singular => {
                    "has only singular configurations (manipulability below kinematic.manipulability_threshold)"
                }
            };
            format!("({}, {}) {why} [{}]", p.x, p.y, r.as_str())
        })
    }
    fn free_area(&self) -> Real {
        self.ee_world.free_area_estimate()
    }
    fn sample_weight(&self, p: &Point2) -> Real {
        self.flexibility_weight(p)
    }
    /// `∫ (1 + w F(dis) / k) ds` over the motion (Simpson on its ends and middle), `dis` the
    /// end effector's distance to the nearest obstacle at the start attitude, `F` eq. 12.
    fn edge_cost(&self, a: &Point2, b: &Point2) -> Real {
        let length = (b - a).norm();
        let c = &self.s.clearance;
        if c.repulsion_weight <= 0.0 {
            return length;
        }
        let t0 = Instant::now();
        let base = self
            .layer
            .arm
            .base_for(&self.layer.com, self.s.theta_pred, &self.s.q_start);
        let f = |p: Point2| {
            let dis = self.layer.obstacles.point_distance(&p, &base, self.s.theta_pred);
            // Inside d_safe the state is rejected anyway; cap the force there (F(d_safe) = k).
            c.repulsion(dis.max(c.d_safe_m)) / c.k
        };
        let mid = Point2::from((a.coords + b.coords) * 0.5);
        let mean = (f(*a) + 4.0 * f(mid) + f(*b)) / 6.0;
        add_ns(&self.clearance_ns, t0);
        length * (1.0 + c.repulsion_weight * mean)
    }
    fn has_edge_cost(&self) -> bool {
        self.s.clearance.repulsion_weight > 0.0
    }
    fn refine_new_state(
        &self,
        parent: &Point2,
        p: Point2,
        uniform: &mut dyn FnMut() -> Real,
    ) -> Point2 {
        let o = &self.s.tree_energy;
        if !o.enabled {
            return p;
        }
        let Ok(ca) = self.node(parent) else {
            return p;
        };
        let t0 = Instant::now();
        let mut data = self.layer.data();
        let mut energy = |x: &Point2| self.edge_energy(&mut data, parent, &ca, x);
        let (q, _) = energy_hook(p, &mut energy, o, uniform);
        add_ns(&self.kinematic_ns, t0);
        q
    }
}
