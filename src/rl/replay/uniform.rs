//! Uniform experience replay (the baseline DQN, Mnih et al. 2015).

use super::storage::{Batch, Transition, TransitionStore};
use crate::rl::RlError;
use rand::Rng;

/// Transitions sampled uniformly with replacement.
#[derive(Debug, Clone, PartialEq)]
pub struct UniformReplay {
    pub(crate) store: TransitionStore,
}

impl UniformReplay {
    /// An empty buffer.
    pub fn new(capacity: usize, dim: usize) -> Result<Self, RlError> {
        Ok(Self {
            store: TransitionStore::new(capacity, dim)?,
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

    /// Stores a transition.
    pub fn push(&mut self, t: &Transition<'_>) -> Result<(), RlError> {
        self.store.push(t).map(|_| ())
    }

    /// Draws `batch.size()` transitions uniformly; all weights are 1.
    pub fn sample(&self, rng: &mut impl Rng, batch: &mut Batch) {
        let n = self.store.len();
        if n == 0 {
            return;
        }
        for row in 0..batch.size() {
            let slot = rng.gen_range(0..n);
            self.store.gather(slot, row, batch);
            batch.weights[row] = 1.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn samples_only_filled_slots_uniformly() {
        let mut r = UniformReplay::new(100, 1).unwrap();
        for k in 0..4 {
            r.push(&Transition::one_step(&[k as f32], 0, 0.0, &[0.0], false)).unwrap();
        }
        let mut b = Batch::new(1000, 1);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        r.sample(&mut rng, &mut b);
        let mut counts = [0usize; 4];
        for &i in &b.indices {
            counts[i] += 1;
        }
        // Each slot expected 250 times; 4 sigma ~ 55.
        assert!(counts.iter().all(|&c| (195..=305).contains(&c)), "{counts:?}");
        assert!(b.weights.iter().all(|&w| w == 1.0));
    }
}
