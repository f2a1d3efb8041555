//! Choosing one orientation per waypoint for the torque layer: the paper's greedy policy and an
//! exact dynamic programme over the same objective, on an orientation lattice.
//!
//! Waypoint `j = 0..K−1` takes an orientation `φ_0 + n_j h` with an integer lattice index `n_j`
//! from its feasible set (`nodes[j]`; waypoint 0 has exactly one, the start). The choice
//! sequence is *smooth by construction*: the orientation step per waypoint `r_j = n_j − n_{j−1}`
//! (the redundant part of the joint velocity) stays within `±R`, and changes by at most one
//! lattice step per waypoint (`|r_{j+1} − r_j| ≤ 1`, the redundant part of the acceleration);
//! the motion starts at rest (`r_0 = 0`). Without these bounds a per-waypoint choice can
//! zig-zag, which the finite differences of the stage costs do not see but the executed spline
//! does (measured: an objective of 0.67 executed as ∫‖τ‖² dt = 13 N² m² s).
//!
//! The joint velocity and acceleration at `j` are finite differences over
//! `(n_{j−1}, n_j, n_{j+1})`, i.e. over `(n_j, r_in = r_j, r_out = r_{j+1})`, so every quantity
//! at `j` is a table over that triple: `e_j` (weighted kinetic energy `w_E T_j Δt_j`) and `f_j`
//! (weighted effort `w_τ ‖τ_j‖² Δt_j`); a triple that leaves the feasible sets or breaks the
//! bounds is not allowed (+∞). The objective of a choice is `Σ_j stage_j`,
//! `stage_j = e_j + f_j`, a trapezoid estimate of `∫ (w_E T + w_τ ‖τ‖²) dt`.
//!
//! - **greedy** (eqs. 15–16, Fig. 10): from the start, for `j = 0..K−2`, with `n_0..n_j` fixed,
//!   choose the next step `r_{j+1} ∈ {r_j, r_j − 1, r_j + 1}` (ties in that order) minimizing
//!   `stage_j`, among the steps from which the last waypoint can still be reached (a backward
//!   feasibility pass: "from the feasible candidates"). `T_j` depends on the step chosen, and
//!   minimizing it is minimizing eq. 15's energy step `T_j − T_{j−1}` (`T_{j−1}` is fixed by
//!   then); `f_j` is eq. 16's torque.
//! - **dp**: the state is the triple `(n_j, r_j, r_{j+1})`:
//!   `V_j = e_j + f_j + min_{r_{j−1}} V_{j−1}(n_{j−1}, r_{j−1}, r_j)`, three predecessors per
//!   state, `O(K · |nodes| · (2R + 1) · 9)`; exact for the objective.

use crate::math::Real;

/// Acceleration slots per (node, incoming step): the outgoing step is `r_in − 1, r_in, r_in + 1`.
const ACC: usize = 3;

/// One instance (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Lattice {
    /// Largest orientation step per waypoint, in lattice steps (R).
    pub rate_max: i64,
    /// Feasible lattice indices per waypoint, sorted; waypoint 0 has exactly one.
    pub nodes: Vec<Vec<i64>>,
    energy: Vec<Vec<Real>>,
    effort: Vec<Vec<Real>>,
}

impl Lattice {
    /// An instance with every triple not allowed yet (fill with [`Lattice::set`]). `nodes` must
    /// be sorted, `nodes[0]` of length 1.
    pub fn new(rate_max: usize, nodes: Vec<Vec<i64>>) -> Lattice {
        let r = rate_max as i64;
        let width = (2 * r + 1) as usize;
        let size = |j: usize| nodes[j].len() * width * ACC;
        Lattice {
            rate_max: r,
            energy: (0..nodes.len())
                .map(|j| vec![Real::INFINITY; size(j)])
                .collect(),
            effort: (0..nodes.len())
                .map(|j| vec![Real::INFINITY; size(j)])
                .collect(),
            nodes,
        }
    }

    /// Waypoints.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True without waypoints.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The triples `(n, r_in, r_out)` the bounds allow at waypoint j (whether or not their
    /// neighbours are feasible): `r_in = 0` at the start, `r_out = r_in` at the last waypoint.
    pub fn triples(&self, j: usize) -> Vec<(i64, i64, i64)> {
        let r = self.rate_max;
        let last = j + 1 == self.len();
        let mut out = Vec::new();
        for &n in &self.nodes[j] {
            let ins = if j == 0 { 0..=0 } else { -r..=r };
            for r_in in ins {
                if j > 0 && !self.has(j - 1, n - r_in) {
                    continue;
                }
                let outs = if last {
                    r_in..=r_in
                } else {
                    (r_in - 1).max(-r)..=(r_in + 1).min(r)
                };
                for r_out in outs {
                    if last || self.has(j + 1, n + r_out) {
                        out.push((n, r_in, r_out));
                    }
                }
            }
        }
        out
    }

    fn has(&self, j: usize, n: i64) -> bool {
        self.nodes[j].binary_search(&n).is_ok()
    }

    fn slot(&self, j: usize, n: i64, r_in: i64, r_out: i64) -> Option<usize> {
        let pos = self.nodes[j].binary_search(&n).ok()?;
        let (r, acc) = (self.rate_max, r_out - r_in);
        if r_in.abs() > r || r_out.abs() > r || acc.abs() > 1 {
            return None;
        }
        let width = (2 * r + 1) as usize;
        Some((pos * width + (r_in + r) as usize) * ACC + (acc + 1) as usize)
    }

    /// Sets `e_j` and `f_j` of an allowed triple (one of [`Lattice::triples`]).
    pub fn set(&mut self, j: usize, (n, r_in, r_out): (i64, i64, i64), e: Real, f: Real) {
        if let Some(i) = self.slot(j, n, r_in, r_out) {
            self.energy[j][i] = e;
            self.effort[j][i] = f;
        }
    }

    /// `(e_j, f_j)` of a triple, `None` when not allowed.
    fn get(&self, j: usize, t: (i64, i64, i64)) -> Option<(Real, Real)> {
        let i = self.slot(j, t.0, t.1, t.2)?;
        let f = self.effort[j][i];
        f.is_finite().then(|| (self.energy[j][i], f))
    }

    /// The triple of waypoint j under a choice defined at least up to j + 1.
    fn triple(&self, j: usize, choice: &[i64]) -> (i64, i64, i64) {
        let n = choice[j];
        let r_in = if j > 0 { n - choice[j - 1] } else { 0 };
        let r_out = if j + 1 < self.len() {
            choice[j + 1] - n
        } else {
            r_in
        };
        (n, r_in, r_out)
    }

    /// `stage_j` of a choice defined at least up to waypoint j + 1 (+∞ when not allowed).
    pub fn stage(&self, j: usize, choice: &[i64]) -> Real {
        self.get(j, self.triple(j, choice))
            .map_or(Real::INFINITY, |(e, f)| e + f)
    }

    /// The objective `Σ_j stage_j` of a full choice (+∞ when some triple is not allowed).
    pub fn objective(&self, choice: &[i64]) -> Real {
        if choice.len() != self.len() || choice.first() != self.nodes[0].first() {
            return Real::INFINITY;
        }
        (0..self.len()).map(|j| self.stage(j, choice)).sum()
    }

    /// `alive[j]` per slot: the triple is allowed and the last waypoint can be reached from it.
    fn alive(&self) -> Vec<Vec<bool>> {
        let k = self.len();
        let mut alive: Vec<Vec<bool>> = self.effort.iter().map(|v| vec![false; v.len()]).collect();
        for j in (0..k).rev() {
            for t in self.triples(j) {
                let Some(i) = self.slot(j, t.0, t.1, t.2) else {
                    continue;
                };
                if !self.effort[j][i].is_finite() {
                    continue;
                }
                let reach = j + 1 == k || {
                    let (n1, r1) = (t.0 + t.2, t.2);
                    (r1 - 1..=r1 + 1).any(|r2| {
                        self.slot(j + 1, n1, r1, r2)
                            .is_some_and(|i1| alive[j + 1][i1])
                    })
                };
                alive[j][i] = reach;
            }
        }
        alive
    }

    /// The greedy choice (see the module documentation), `None` when no feasible sequence
    /// exists.
    pub fn greedy(&self) -> Option<Vec<i64>> {
        let k = self.len();
        let alive = self.alive();
        let mut choice = vec![*self.nodes.first()?.first()?; k];
        let mut r_in = 0;
        for j in 0..k.saturating_sub(1) {
            let n = choice[j];
            let mut best: Option<(Real, i64)> = None;
            for r_out in [r_in, r_in - 1, r_in + 1] {
                let ok = self.slot(j, n, r_in, r_out).is_some_and(|i| alive[j][i]);
                if !ok {
                    continue;
                }
                choice[j + 1] = n + r_out;
                let s = self.stage(j, &choice);
                if best.is_none_or(|(b, _)| s < b) {
                    best = Some((s, r_out));
                }
            }
            let (_, r_out) = best?;
            choice[j + 1] = n + r_out;
            r_in = r_out;
        }
        let last = self.triple(k - 1, &choice);
        self.get(k - 1, last).map(|_| choice)
    }

    /// The unchanged profile: offset 0 at every waypoint (the input orientations).
    pub fn unchanged(&self) -> Vec<i64> {
        vec![0; self.len()]
    }

    /// `(Σ e_i, Σ f_i)` for waypoints `j..` when the sequence continues from waypoint `j` at
    /// index `n`, arrived at with step `r`, by braking (the step moves one lattice step towards 0
    /// per waypoint) and then holding the offset: the base policy of the paper greedy's
    /// lookahead. `(+∞, +∞)` when that continuation leaves the feasible sets.
    fn brake_and_hold(&self, j: usize, n: i64, r: i64) -> (Real, Real) {
        let k = self.len();
        let (mut n, mut r, mut e, mut f) = (n, r, 0.0, 0.0);
        for i in j..k {
            let r_out = if i + 1 == k { r } else { r - r.signum() };
            let Some((ei, fi)) = self.get(i, (n, r, r_out)) else {
                return (Real::INFINITY, Real::INFINITY);
            };
            e += ei;
            f += fi;
            n += r_out;
            r = r_out;
        }
        (e, f)
    }

    /// The paper's greedy policy as written (eqs. 15–16, Fig. 10), waypoint by waypoint from the
    /// start with the earlier choices fixed: among the next steps `r_{j+1} ∈ {r_j, r_j − 1,
    /// r_j + 1}` (the acceleration; ties in that order) from which the last waypoint can still be
    /// reached, eq. 15 first keeps the steps whose energy `e_j` (the energy step `T_j − T_{j−1}`,
    /// `T_{j−1}` being fixed) is within `energy_band` (relative) of the lowest, then eq. 16 takes
    /// the one of least torque `f_j`. With `lookahead`, each step is scored with the cost of
    /// continuing from it by braking to the unchanged offset rate and holding
    /// ([`Self::brake_and_hold`]) added to its `e_j` and `f_j` (the paper's "iterate until
    /// converged" read as a rollout: docs/decisions.md). Last, the paper's convergence rule: a
    /// pass whose sequence does not lower the objective below the unchanged profile's leaves the
    /// profile unchanged. Returns the choice and whether it is the unchanged profile because of
    /// that rule; `None` when no feasible sequence exists.
    pub fn paper_greedy(&self, energy_band: Real, lookahead: bool) -> Option<(Vec<i64>, bool)> {
        let choice = self.greedy_pass(energy_band, lookahead)?;
        let unchanged = self.unchanged();
        let base = self.objective(&unchanged);
        if base.is_finite() && !(self.objective(&choice) < base) {
            return Some((unchanged, true));
        }
        Some((choice, false))
    }

    /// One pass of [`Self::paper_greedy`] without its convergence rule.
    fn greedy_pass(&self, energy_band: Real, lookahead: bool) -> Option<Vec<i64>> {
        let k = self.len();
        let alive = self.alive();
        let mut choice = vec![*self.nodes.first()?.first()?; k];
        let mut r_in = 0;
        for j in 0..k.saturating_sub(1) {
            let n = choice[j];
            let mut scored: Vec<(i64, Real, Real)> = Vec::with_capacity(3);
            for r_out in [r_in, r_in - 1, r_in + 1] {
                let ok = self.slot(j, n, r_in, r_out).is_some_and(|i| alive[j][i]);
                if !ok {
                    continue;
                }
                choice[j + 1] = n + r_out;
                let Some((e, f)) = self.get(j, self.triple(j, &choice)) else {
                    continue;
                };
                scored.push((r_out, e, f));
            }
            if lookahead {
                let with: Vec<(i64, Real, Real)> = scored
                    .iter()
                    .map(|&(r, e, f)| {
                        let (ce, cf) = self.brake_and_hold(j + 1, n + r, r);
                        (r, e + ce, f + cf)
                    })
                    .collect();
                // Only when some continuation is feasible; else the plain step costs decide.
                if with.iter().any(|c| c.1.is_finite()) {
                    scored = with.into_iter().filter(|c| c.1.is_finite()).collect();
                }
            }
            let e_min = scored.iter().map(|c| c.1).fold(Real::INFINITY, Real::min);
            let limit = e_min + energy_band * e_min.abs();
            let (r_out, _, _) = scored
                .iter()
                .filter(|c| c.1 <= limit)
                .copied()
                .reduce(|a, b| if b.2 < a.2 { b } else { a })?;
            choice[j + 1] = n + r_out;
            r_in = r_out;
        }
        let last = self.triple(k - 1, &choice);
        self.get(k - 1, last)?;
        Some(choice)
    }

    /// The exact minimum of the objective (see the module documentation), `None` when no
    /// feasible sequence exists.
    pub fn dp(&self) -> Option<Vec<i64>> {
        let k = self.len();
        if k == 0 {
            return None;
        }
        // value[j][slot] and the best r_{j−1} for j ≥ 1.
        let mut value: Vec<Vec<Real>> = self
            .effort
            .iter()
            .map(|v| vec![Real::INFINITY; v.len()])
            .collect();
        let mut arg: Vec<Vec<i64>> = self.effort.iter().map(|v| vec![0; v.len()]).collect();
        for t in self.triples(0) {
            if let (Some(i), Some((e, f))) = (self.slot(0, t.0, t.1, t.2), self.get(0, t)) {
                value[0][i] = e + f;
            }
        }
        for j in 1..k {
            for t in self.triples(j) {
                let (Some(i), Some((e, f))) = (self.slot(j, t.0, t.1, t.2), self.get(j, t)) else {
                    continue;
                };
                let (n_prev, r) = (t.0 - t.1, t.1);
                for r_prev in r - 1..=r + 1 {
                    let Some(ip) = self.slot(j - 1, n_prev, r_prev, r) else {
                        continue;
                    };
                    let x = value[j - 1][ip] + e + f;
                    if x < value[j][i] {
                        value[j][i] = x;
                        arg[j][i] = r_prev;
                    }
                }
            }
        }
        // Best final triple, then back along the stored steps.
        let mut best: Option<(Real, (i64, i64, i64))> = None;
        for t in self.triples(k - 1) {
            if let Some(i) = self.slot(k - 1, t.0, t.1, t.2) {
                let x = value[k - 1][i];
                if x.is_finite() && best.is_none_or(|(b, _)| x < b) {
                    best = Some((x, t));
                }
            }
        }
        let (_, mut t) = best?;
        let mut choice = vec![0; k];
        for j in (0..k).rev() {
            choice[j] = t.0;
            if j == 0 {
                break;
            }
            let i = self.slot(j, t.0, t.1, t.2)?;
            t = (t.0 - t.1, arg[j][i], t.1);
        }
        Some(choice)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Random feasible sets (a window of lattice indices with holes) and random costs.
    fn random(rng: &mut ChaCha8Rng, k: usize, rate_max: usize) -> Lattice {
        let mut nodes = vec![vec![0]];
        for _ in 1..k {
            let lo = rng.random_range(-4..=0);
            let set: Vec<i64> = (lo..lo + 6)
                .filter(|_| rng.random::<Real>() < 0.7)
                .collect();
            nodes.push(if set.is_empty() { vec![lo] } else { set });
        }
        let mut l = Lattice::new(rate_max, nodes);
        for j in 0..k {
            for t in l.triples(j) {
                let (e, f) = (rng.random::<Real>() * 3.0, rng.random::<Real>());
                l.set(j, t, e, f);
            }
        }
        l
    }

    /// Like [`random`], with offset 0 feasible at every waypoint (the unchanged profile).
    fn random_with_unchanged(rng: &mut ChaCha8Rng, k: usize, rate_max: usize) -> Lattice {
        let mut nodes = vec![vec![0]];
        for _ in 1..k {
            let lo = rng.random_range(-4..=0);
            let mut set: Vec<i64> = (lo..lo + 6)
                .filter(|&n| n == 0 || rng.random::<Real>() < 0.7)
                .collect();
            set.sort_unstable();
            nodes.push(set);
        }
        let mut l = Lattice::new(rate_max, nodes);
        for j in 0..k {
            for t in l.triples(j) {
                let (e, f) = (rng.random::<Real>() * 3.0, rng.random::<Real>());
                l.set(j, t, e, f);
            }
        }
        l
    }

    #[test]
    fn paper_greedy_never_raises_its_objective_over_the_unchanged_profile() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let (mut moved, mut fell_back) = (0, 0);
        for case in 0..300 {
            let k = 3 + case % 9;
            let l = random_with_unchanged(&mut rng, k, 1 + case % 3);
            let base = l.objective(&l.unchanged());
            assert!(base.is_finite(), "offset 0 everywhere is feasible by construction");
            for (band, lookahead) in [(0.0, false), (0.05, false), (0.05, true), (1e9, true)] {
                let (choice, back) = l.paper_greedy(band, lookahead).unwrap();
                let obj = l.objective(&choice);
                assert!(obj <= base, "case {case}: {obj} > unchanged {base}");
                // The DP is the lower bound of every choice.
                let dp = l.objective(&l.dp().unwrap());
                assert!(dp <= obj + 1e-12);
                if back {
                    fell_back += 1;
                    assert_eq!(choice, l.unchanged());
                } else {
                    moved += 1;
                }
            }
        }
        // Random costs: the policy moves in some cases and falls back in others (both paths run).
        assert!(moved > 0 && fell_back > 0, "moved {moved}, fell back {fell_back}");
    }

    #[test]
    fn lookahead_brakes_instead_of_accelerating_into_later_costs() {
        // Waypoint 1's step +1 is cheap now, but every later waypoint off offset 0 costs 10:
        // the myopic policy takes it, the lookahead (brake and hold) does not.
        let k = 6;
        let nodes: Vec<Vec<i64>> = (0..k).map(|j| if j == 0 { vec![0] } else { (-3..=3).collect() }).collect();
        let mut l = Lattice::new(2, nodes);
        for j in 0..k {
            for t in l.triples(j) {
                let (n, _, r_out) = t;
                let discount = if j == 0 && r_out == 1 { 0.9 } else { 0.0 };
                l.set(j, t, 0.0, if n == 0 { 1.0 } else { 10.0 } - discount);
            }
        }
        let myopic = l.greedy_pass(1e9, false).unwrap();
        assert_eq!(myopic[1], 1, "the myopic pass takes the cheap first step");
        // 0.1 now, then 10 at each of the 5 later waypoints; the unchanged profile costs 6.
        assert!((l.objective(&myopic) - 50.1).abs() < 1e-9);
        let ahead = l.greedy_pass(1e9, true).unwrap();
        assert_eq!(ahead, l.unchanged());
        assert!((l.objective(&ahead) - 6.0).abs() < 1e-9);
        // The convergence rule turns the myopic pass into no change.
        assert_eq!(l.paper_greedy(1e9, false).unwrap(), (l.unchanged(), true));
    }

    /// Every sequence of lattice indices with the start fixed, by enumeration.
    fn brute_force(l: &Lattice) -> Real {
        let k = l.len();
        let mut choice: Vec<i64> = l.nodes.iter().map(|s| s[0]).collect();
        let mut pos = vec![0usize; k];
        let mut best = Real::INFINITY;
        loop {
            best = best.min(l.objective(&choice));
            let mut j = 1;
            loop {
                if j >= k {
                    return best;
                }
                pos[j] += 1;
                if pos[j] < l.nodes[j].len() {
                    choice[j] = l.nodes[j][pos[j]];
                    break;
                }
                pos[j] = 0;
                choice[j] = l.nodes[j][0];
                j += 1;
            }
        }
    }

    #[test]
    fn dp_equals_brute_force_on_small_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut solved = 0;
        for _ in 0..300 {
            let k = rng.random_range(1..=6);
            let rate_max = rng.random_range(1..=3);
            let l = random(&mut rng, k, rate_max);
            let exact = brute_force(&l);
            match l.dp() {
                Some(c) => {
                    solved += 1;
                    assert!(
                        (l.objective(&c) - exact).abs() <= 1e-12 * exact.max(1.0),
                        "{l:?}"
                    );
                }
                None => assert!(exact.is_infinite(), "dp found nothing, enumeration {exact}"),
            }
        }
        assert!(solved > 100, "{solved}");
    }

    #[test]
    fn dp_is_never_worse_than_greedy_and_both_respect_the_bounds() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let (mut strictly, mut both) = (0, 0);
        for _ in 0..300 {
            let k = rng.random_range(2..=40);
            let l = random(&mut rng, k, 3);
            let (Some(d), g) = (l.dp(), l.greedy()) else {
                // Greedy never finds a sequence when none exists.
                assert!(l.greedy().is_none());
                continue;
            };
            // With the feasibility pass the greedy policy always completes when DP does.
            let g = g.unwrap();
            both += 1;
            for c in [&d, &g] {
                assert_eq!(c[0], 0);
                for j in 1..k {
                    let r = c[j] - c[j - 1];
                    let r_prev = if j >= 2 { c[j - 1] - c[j - 2] } else { 0 };
                    assert!(r.abs() <= 3 && (r - r_prev).abs() <= 1);
                }
            }
            let (od, og) = (l.objective(&d), l.objective(&g));
            assert!(od <= og + 1e-12, "dp {od} > greedy {og}");
            if od < og - 1e-9 {
                strictly += 1;
            }
        }
        // Greedy is myopic: on random instances it is usually beaten.
        assert!(both > 100 && strictly > both / 2, "{strictly} of {both}");
    }

    #[test]
    fn greedy_keeps_the_step_on_ties_and_takes_the_cheapest_next_step() {
        // Three waypoints, start 0; waypoint 1 can be −1, 0 or 1, waypoint 2 the same.
        let mut l = Lattice::new(1, vec![vec![0], vec![-1, 0, 1], vec![-1, 0, 1]]);
        for j in 0..3 {
            for t in l.triples(j) {
                l.set(j, t, 0.0, 1.0);
            }
        }
        // All equal: keep the rest step (0, 0, 0).
        assert_eq!(l.greedy().unwrap(), vec![0, 0, 0]);
        // Make stepping up at waypoint 0 cheaper: greedy takes it, then keeps the step if it can.
        l.set(0, (0, 0, 1), 0.0, 0.5);
        assert_eq!(l.greedy().unwrap()[1], 1);
    }
}
