//! Choosing one candidate per waypoint for the torque layer: the paper's greedy policy and an
//! exact dynamic programme over the same objective.
//!
//! Waypoints `j = 0..K−1` have candidate sets of sizes `n_j ≥ 1`. The joint velocity and
//! acceleration at `j` are finite differences over `(c_{j−1}, c_j, c_{j+1})`, so every quantity
//! at `j` is a table over that triple (a missing neighbour at the ends counts as one slot):
//! `e_j` (weighted kinetic energy `w_E T_j`) and `f_j` (weighted effort `w_τ ‖τ_j‖² Δt_j`). The
//! objective of a choice is `Σ_j stage_j` with
//! `stage_j = f_j + |e_j − e_{j−1}|` (the energy difference only for `j ≥ 1`).
//!
//! - **greedy** (eqs. 15–16, Fig. 10): `c_0` is the first candidate (the caller orders them by
//!   preference); then for `j = 0..K−2`, with `c_0..c_j` fixed, `c_{j+1}` minimizes `stage_j`
//!   (ties: the earlier candidate).
//! - **dp**: because `stage_j` couples four consecutive choices (`e_{j−1}` depends on `c_{j−2}`),
//!   the state is the triple `(c_{j−1}, c_j, c_{j+1})`:
//!   `V_j(a, b, c) = min_z V_{j−1}(z, a, b) + f_j(a, b, c) + |e_j(a, b, c) − e_{j−1}(z, a, b)|`,
//!   exact, `O(K n⁴)` for `n` candidates per waypoint.

use crate::math::Real;

/// The tables of one instance (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct StageTables {
    /// Candidates per waypoint (each ≥ 1).
    pub sizes: Vec<usize>,
    /// `e_j` per waypoint over the triple `(c_{j−1}, c_j, c_{j+1})`, index [`StageTables::index`].
    pub energy: Vec<Vec<Real>>,
    /// `f_j`, same layout.
    pub effort: Vec<Vec<Real>>,
}

impl StageTables {
    /// Zero tables for `sizes` (every size must be ≥ 1).
    pub fn zeros(sizes: Vec<usize>) -> StageTables {
        let mut t = StageTables {
            energy: Vec::with_capacity(sizes.len()),
            effort: Vec::with_capacity(sizes.len()),
            sizes,
        };
        for j in 0..t.sizes.len() {
            let (a, b, c) = t.dims(j);
            t.energy.push(vec![0.0; a * b * c]);
            t.effort.push(vec![0.0; a * b * c]);
        }
        t
    }

    /// Waypoints.
    pub fn len(&self) -> usize {
        self.sizes.len()
    }

    /// True without waypoints.
    pub fn is_empty(&self) -> bool {
        self.sizes.is_empty()
    }

    /// Slots of `(c_{j−1}, c_j, c_{j+1})` at waypoint j.
    pub fn dims(&self, j: usize) -> (usize, usize, usize) {
        let k = self.sizes.len();
        (
            if j > 0 { self.sizes[j - 1] } else { 1 },
            self.sizes[j],
            if j + 1 < k { self.sizes[j + 1] } else { 1 },
        )
    }

    /// Flat index of `(a, b, c)` in the tables of waypoint j.
    pub fn index(&self, j: usize, a: usize, b: usize, c: usize) -> usize {
        let (_, nb, nc) = self.dims(j);
        (a * nb + b) * nc + c
    }

    /// The triple index of waypoint j under a (possibly partial, at least up to j + 1) choice.
    fn at(&self, j: usize, choice: &[usize]) -> usize {
        let a = if j > 0 { choice[j - 1] } else { 0 };
        let c = if j + 1 < self.sizes.len() {
            choice[j + 1]
        } else {
            0
        };
        self.index(j, a, choice[j], c)
    }

    /// `stage_j` of a choice defined at least up to waypoint j + 1.
    pub fn stage(&self, j: usize, choice: &[usize]) -> Real {
        let i = self.at(j, choice);
        let mut s = self.effort[j][i];
        if j > 0 {
            s += (self.energy[j][i] - self.energy[j - 1][self.at(j - 1, choice)]).abs();
        }
        s
    }

    /// The objective `Σ_j stage_j` of a full choice.
    pub fn objective(&self, choice: &[usize]) -> Real {
        (0..self.sizes.len()).map(|j| self.stage(j, choice)).sum()
    }
}

/// The greedy choice (see the module documentation).
pub fn greedy(t: &StageTables) -> Vec<usize> {
    let k = t.len();
    let mut choice = vec![0; k];
    for j in 0..k.saturating_sub(1) {
        let mut best = (Real::INFINITY, 0);
        for c in 0..t.sizes[j + 1] {
            choice[j + 1] = c;
            let s = t.stage(j, &choice);
            if s < best.0 {
                best = (s, c);
            }
        }
        choice[j + 1] = best.1;
    }
    choice
}

/// The exact minimum of the objective (see the module documentation).
pub fn dp(t: &StageTables) -> Vec<usize> {
    let k = t.len();
    if k == 0 {
        return Vec::new();
    }
    // value[j][index(j, a, b, c)], arg[j][...] = the best c_{j−2} (j ≥ 2).
    let mut value: Vec<Vec<Real>> = Vec::with_capacity(k);
    let mut arg: Vec<Vec<usize>> = Vec::with_capacity(k);
    value.push(t.effort[0].clone());
    arg.push(vec![0; t.effort[0].len()]);
    for j in 1..k {
        let (na, nb, nc) = t.dims(j);
        let nz = t.dims(j - 1).0;
        let mut v = vec![Real::INFINITY; na * nb * nc];
        let mut g = vec![0; na * nb * nc];
        for a in 0..na {
            for b in 0..nb {
                for c in 0..nc {
                    let i = t.index(j, a, b, c);
                    let (e, f) = (t.energy[j][i], t.effort[j][i]);
                    for z in 0..nz {
                        let ip = t.index(j - 1, z, a, b);
                        let x = value[j - 1][ip] + f + (e - t.energy[j - 1][ip]).abs();
                        if x < v[i] {
                            v[i] = x;
                            g[i] = z;
                        }
                    }
                }
            }
        }
        value.push(v);
        arg.push(g);
    }
    // Best final state (c_{K−2}, c_{K−1}, ·), then back along the stored arguments.
    let (na, nb, _) = t.dims(k - 1);
    let mut best = (Real::INFINITY, 0, 0);
    for a in 0..na {
        for b in 0..nb {
            let x = value[k - 1][t.index(k - 1, a, b, 0)];
            if x < best.0 {
                best = (x, a, b);
            }
        }
    }
    let mut choice = vec![0; k];
    choice[k - 1] = best.2;
    if k >= 2 {
        choice[k - 2] = best.1;
    }
    for j in (2..k).rev() {
        let c = if j + 1 < k { choice[j + 1] } else { 0 };
        choice[j - 2] = arg[j][t.index(j, choice[j - 1], choice[j], c)];
    }
    choice
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random(rng: &mut ChaCha8Rng, sizes: Vec<usize>) -> StageTables {
        let mut t = StageTables::zeros(sizes);
        for j in 0..t.len() {
            for x in t.energy[j].iter_mut() {
                *x = rng.random::<Real>() * 3.0;
            }
            for x in t.effort[j].iter_mut() {
                *x = rng.random::<Real>();
            }
        }
        t
    }

    /// Every choice, by enumeration (odometer over the candidate indices).
    fn brute_force(t: &StageTables) -> Real {
        let mut choice = vec![0; t.len()];
        let mut best = Real::INFINITY;
        loop {
            best = best.min(t.objective(&choice));
            let mut j = 0;
            loop {
                if j == choice.len() {
                    return best;
                }
                choice[j] += 1;
                if choice[j] < t.sizes[j] {
                    break;
                }
                choice[j] = 0;
                j += 1;
            }
        }
    }

    #[test]
    fn dp_equals_brute_force_on_small_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..200 {
            let k = rng.random_range(1..=6);
            let sizes: Vec<usize> = (0..k).map(|_| rng.random_range(1..=3)).collect();
            let t = random(&mut rng, sizes);
            let c = dp(&t);
            let exact = brute_force(&t);
            assert!(
                (t.objective(&c) - exact).abs() <= 1e-12 * exact.max(1.0),
                "{t:?}"
            );
        }
        // The instance of the brief: K = 5 waypoints, 3 candidates each.
        let t = random(&mut rng, vec![3; 5]);
        assert!((t.objective(&dp(&t)) - brute_force(&t)).abs() < 1e-12);
    }

    #[test]
    fn dp_is_never_worse_than_greedy() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let mut strictly = 0;
        for _ in 0..300 {
            let k = rng.random_range(2..=40);
            let sizes: Vec<usize> = (0..k).map(|_| rng.random_range(1..=9)).collect();
            let t = random(&mut rng, sizes);
            let (d, g) = (t.objective(&dp(&t)), t.objective(&greedy(&t)));
            assert!(d <= g + 1e-12, "dp {d} > greedy {g}");
            if d < g - 1e-9 {
                strictly += 1;
            }
        }
        // Greedy is myopic: on random instances it is usually beaten.
        assert!(strictly > 200, "{strictly}");
    }

    #[test]
    fn greedy_takes_the_first_of_ties_and_the_cheapest_next_candidate() {
        // Two waypoints: stage_0 = f_0(c_0, c_1) decides c_1; c_0 is the first candidate.
        let mut t = StageTables::zeros(vec![2, 3]);
        t.effort[0] = vec![5.0, 1.0, 3.0, 0.0, 0.0, 0.0];
        assert_eq!(greedy(&t), vec![0, 1]);
        assert_eq!(dp(&t), vec![1, 0]);
    }
}
