//! Proportional prioritized experience replay (Schaul et al. 2016, Alg. 1)
//! over a [`SumTree`].
//!
//! - priority `p_i = (min(|delta_i|, clip) + epsilon)^alpha`, stored in the tree,
//!   so that `P(i) = p_i / sum_k p_k` (Eq. 6 of the paper, Eq. 1 of Schaul);
//! - new transitions enter at the largest priority seen so far (so each is
//!   replayed at least once soon), starting at 1;
//! - a batch of `k` is drawn stratified: the total is cut into `k` equal
//!   segments and one value drawn uniformly in each;
//! - importance weights `w_i = (N P(i))^-beta / max_j w_j`, where the maximum
//!   is over the filled slots only, i.e. taken at the smallest stored
//!   priority: `w_i = (p_i / p_min)^-beta` (the `N` and the total cancel).

use super::storage::{Batch, Transition, TransitionStore};
use super::sum_tree::SumTree;
use crate::rl::RlError;
use rand::Rng;

/// Prioritized replay: transitions plus their priorities.
#[derive(Debug, Clone, PartialEq)]
pub struct PrioritizedReplay {
    pub(crate) store: TransitionStore,
    pub(crate) tree: SumTree,
    alpha: f64,
    epsilon: f64,
    clip: Option<f64>,
    /// Largest priority (already raised to alpha) assigned so far.
    pub(crate) max_priority: f64,
}

impl PrioritizedReplay {
    /// An empty buffer; parameters as in [`super::ReplayConfig`].
    pub fn new(
        capacity: usize,
        dim: usize,
        alpha: f64,
        epsilon: f64,
        clip: Option<f64>,
    ) -> Result<Self, RlError> {
        Ok(Self {
            store: TransitionStore::new(capacity, dim)?,
            tree: SumTree::new(capacity)?,
            alpha,
            epsilon,
            clip,
            max_priority: 1.0,
        })
    }

    /// Number of stored transitions.
    pub fn len(&self) -> usize {
        self.store.len()
    }

    /// `true` when empty.
    pub fn is_empty(&self) -> bool {
        self.store.is_empty()
    }

    /// The priority `(min(|delta|, clip) + epsilon)^alpha` of a TD error.
    pub fn priority(&self, td_error: f64) -> f64 {
        let e = td_error.abs();
        let e = match self.clip {
            Some(c) => e.min(c),
            None => e,
        };
        (e + self.epsilon).powf(self.alpha)
    }

    /// Stores a transition at the current maximum priority.
    pub fn push(&mut self, t: &Transition<'_>) -> Result<(), RlError> {
        let slot = self.store.push(t)?;
        self.tree.set(slot, self.max_priority)
    }

    /// Draws `batch.size()` transitions (stratified) with their importance
    /// weights at exponent `beta`. Does nothing on an empty buffer.
    pub fn sample(&self, beta: f64, rng: &mut impl Rng, batch: &mut Batch) {
        let k = batch.size();
        let total = self.tree.total();
        if self.store.is_empty() || total <= 0.0 {
            return;
        }
        let p_min = self.tree.min();
        let segment = total / k as f64;
        for row in 0..k {
            let u = segment * (row as f64 + rng.gen::<f64>());
            // find() never fails on a positive total.
            let slot = self.tree.find(u).unwrap_or(0);
            self.store.gather(slot, row, batch);
            let p = self.tree.get(slot);
            batch.weights[row] = (p / p_min).powf(-beta) as f32;
        }
    }

    /// Sets the priorities of the sampled slots from their new TD errors.
    pub fn update(&mut self, indices: &[usize], td_errors: &[f32]) -> Result<(), RlError> {
        for (&slot, &d) in indices.iter().zip(td_errors) {
            if !d.is_finite() {
                return Err(RlError::config("TD error", d, "is not finite"));
            }
            let p = self.priority(d as f64);
            self.max_priority = self.max_priority.max(p);
            self.tree.set(slot, p)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn filled(n: usize, capacity: usize) -> PrioritizedReplay {
        let mut r = PrioritizedReplay::new(capacity, 1, 0.6, 1e-6, None).unwrap();
        for k in 0..n {
            r.push(&Transition::one_step(&[k as f32], 0, k as f32, &[0.0], false)).unwrap();
        }
        r
    }

    #[test]
    fn importance_weights_hand_computed() {
        // Three transitions with TD errors 1, 3, 0 and alpha = 0.5, epsilon = 1
        // (round numbers): p = sqrt(2), 2, 1. P = p / (3 + sqrt 2).
        // w_i = (N P_i)^-beta / max_j (N P_j)^-beta = (p_i / p_min)^-beta;
        // beta = 1: w = 1/sqrt(2), 1/2, 1.
        let mut r = PrioritizedReplay::new(8, 1, 0.5, 1.0, None).unwrap();
        for k in 0..3 {
            r.push(&Transition::one_step(&[k as f32], 0, 0.0, &[0.0], false)).unwrap();
        }
        r.update(&[0, 1, 2], &[1.0, -3.0, 0.0]).unwrap();
        assert!((r.tree.total() - (3.0 + 2f64.sqrt())).abs() < 1e-12);
        // Unfilled slots (capacity 8, 3 filled) do not count in the minimum.
        assert_eq!(r.tree.min(), 1.0);
        let mut b = Batch::new(3, 1);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        // With 3 strata over a total of 4.414: stratum 0 is [0, 1.471) inside
        // slot 0's interval [0, 1.414) or slot 1's; draw many times and check
        // every (slot, weight) pair against the formula.
        for _ in 0..200 {
            r.sample(1.0, &mut rng, &mut b);
            for row in 0..3 {
                let expect = [1.0 / 2f64.sqrt(), 0.5, 1.0][b.indices[row]];
                assert!((b.weights[row] as f64 - expect).abs() < 1e-6);
            }
        }
        // beta = 0.5: w = 2^-0.25, 2^-0.5, 1.
        r.sample(0.5, &mut rng, &mut b);
        for row in 0..3 {
            let expect = [2f64.powf(-0.25), 2f64.powf(-0.5), 1.0][b.indices[row]];
            assert!((b.weights[row] as f64 - expect).abs() < 1e-6);
        }
    }

    #[test]
    fn new_transitions_at_max_priority() {
        let mut r = filled(4, 10);
        assert_eq!(r.tree.get(0), 1.0);
        r.update(&[1], &[10.0]).unwrap();
        let p = (10.0f64 + 1e-6).powf(0.6);
        assert!((r.max_priority - p).abs() < 1e-12);
        r.push(&Transition::one_step(&[9.0], 1, 0.0, &[0.0], true)).unwrap();
        assert_eq!(r.tree.get(4), r.max_priority);
        // Lower errors later do not lower the maximum.
        r.update(&[1], &[0.1]).unwrap();
        r.push(&Transition::one_step(&[9.0], 1, 0.0, &[0.0], true)).unwrap();
        assert_eq!(r.tree.get(5), p);
    }

    #[test]
    fn clip_bounds_priority() {
        let r = PrioritizedReplay::new(4, 1, 0.6, 1e-6, Some(1.0)).unwrap();
        assert_eq!(r.priority(50.0), r.priority(1.0));
        assert!(r.priority(0.5) < r.priority(1.0));
        assert!(r.priority(0.0) > 0.0);
    }

    #[test]
    fn stratified_batch_covers_strata() {
        // Equal priorities: stratum k of a batch of 10 over 10 slots must
        // land exactly on slot k.
        let r = filled(10, 10);
        let mut b = Batch::new(10, 1);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        r.sample(0.4, &mut rng, &mut b);
        assert_eq!(b.indices, (0..10).collect::<Vec<_>>());
        assert!(b.weights.iter().all(|&w| (w - 1.0).abs() < 1e-6));
        let mut r = r;
        assert!(r.update(&[0], &[f32::NAN]).is_err());
    }
}
