//! An array-backed sum tree (with a parallel min tree) over a fixed number of
//! leaves, for proportional prioritized sampling (Schaul et al. 2016, App. B.2.1).
//!
//! Layout: the leaf count is padded to the next power of two `base`; node 1 is
//! the root, node `n` has children `2n` and `2n + 1`, leaf `i` is node
//! `base + i`. Padding leaves hold priority 0 (sum) and +inf (min), so any
//! capacity works and leaves stay in index order (stratified sampling is then
//! stratified over insertion slots). Every internal node is recomputed from
//! its two children on update (never by adding a delta), so the tree is a pure
//! function of its leaves: no drift, and a tree rebuilt from saved leaves is
//! bit-identical to the original.

use crate::rl::RlError;

/// Sum and min over leaf priorities, `O(log n)` update and search.
#[derive(Debug, Clone, PartialEq)]
pub struct SumTree {
    capacity: usize,
    base: usize,
    sum: Vec<f64>,
    min: Vec<f64>,
}

impl SumTree {
    /// A tree of `capacity` leaves, all at priority 0 (and not counted by
    /// [`Self::min`] until set).
    pub fn new(capacity: usize) -> Result<Self, RlError> {
        if capacity == 0 || capacity > (1 << 40) {
            return Err(RlError::config(
                "replay.capacity",
                capacity,
                "must be between 1 and 2^40",
            ));
        }
        let base = capacity.next_power_of_two();
        Ok(Self {
            capacity,
            base,
            sum: vec![0.0; 2 * base],
            min: vec![f64::INFINITY; 2 * base],
        })
    }

    /// Number of leaves.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Sets the priority of leaf `index`. Priorities must be finite and >= 0.
    pub fn set(&mut self, index: usize, priority: f64) -> Result<(), RlError> {
        if index >= self.capacity {
            return Err(RlError::config(
                "sum tree index",
                index,
                "is not below the capacity",
            ));
        }
        if !(priority.is_finite() && priority >= 0.0) {
            return Err(RlError::config(
                "sum tree priority",
                priority,
                "must be finite and >= 0",
            ));
        }
        let mut n = self.base + index;
        self.sum[n] = priority;
        self.min[n] = priority;
        while n > 1 {
            n /= 2;
            self.sum[n] = self.sum[2 * n] + self.sum[2 * n + 1];
            self.min[n] = self.min[2 * n].min(self.min[2 * n + 1]);
        }
        Ok(())
    }

    /// Priority of leaf `index` (0 for an index out of range).
    pub fn get(&self, index: usize) -> f64 {
        if index < self.capacity {
            self.sum[self.base + index]
        } else {
            0.0
        }
    }

    /// Sum of all leaf priorities.
    pub fn total(&self) -> f64 {
        self.sum[1]
    }

    /// Smallest priority among the leaves that have been set (+inf if none).
    pub fn min(&self) -> f64 {
        self.min[1]
    }

    /// The leaf whose prefix-sum interval contains `u`, for `u` in
    /// `[0, total)`. Never returns a zero-priority leaf: the descent only
    /// enters subtrees with a positive sum, so a `u` at or beyond the total
    /// (rounding) lands on the last positive leaf. `None` when the total is 0.
    pub fn find(&self, u: f64) -> Option<usize> {
        // Leaves are validated finite and >= 0, so every sum is too.
        if self.total() <= 0.0 {
            return None;
        }
        let mut u = if u.is_nan() { 0.0 } else { u.max(0.0) };
        let mut n = 1;
        while n < self.base {
            let left = self.sum[2 * n];
            let right = self.sum[2 * n + 1];
            if u < left || right <= 0.0 {
                n *= 2;
            } else {
                u -= left;
                n = 2 * n + 1;
            }
        }
        Some(n - self.base)
    }

    /// All leaf priorities in index order (for checkpoints).
    pub fn leaves(&self) -> &[f64] {
        &self.sum[self.base..self.base + self.capacity]
    }

    /// Which leaves have been set (their min-tree entry is finite).
    pub fn leaf_is_set(&self, index: usize) -> bool {
        index < self.capacity && self.min[self.base + index].is_finite()
    }

    /// Rebuilds the tree from saved leaves; `set[i]` says whether leaf `i`
    /// was ever set (unset leaves do not count in the min).
    pub fn rebuild(&mut self, leaves: &[f64], set: &[bool]) -> Result<(), RlError> {
        if leaves.len() != self.capacity || set.len() != self.capacity {
            return Err(RlError::Dimension {
                what: "sum tree leaves",
                expected: self.capacity,
                got: leaves.len().min(set.len()),
            });
        }
        if let Some(bad) = leaves.iter().find(|p| !(p.is_finite() && **p >= 0.0)) {
            return Err(RlError::config("sum tree priority", bad, "must be finite and >= 0"));
        }
        self.sum.fill(0.0);
        self.min.fill(f64::INFINITY);
        for (i, (&p, &s)) in leaves.iter().zip(set).enumerate() {
            self.sum[self.base + i] = p;
            if s {
                self.min[self.base + i] = p;
            }
        }
        for n in (1..self.base).rev() {
            self.sum[n] = self.sum[2 * n] + self.sum[2 * n + 1];
            self.min[n] = self.min[2 * n].min(self.min[2 * n + 1]);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn root_is_sum_of_leaves_after_random_updates() {
        // Property over seeded random sequences, several capacities
        // (powers of two and not).
        for (seed, capacity) in [(1u64, 1usize), (2, 7), (3, 10_000), (4, 1024), (5, 33)] {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut tree = SumTree::new(capacity).unwrap();
            let mut shadow = vec![0.0f64; capacity];
            let mut set = vec![false; capacity];
            for _ in 0..5_000 {
                let i = rng.gen_range(0..capacity);
                let p = if rng.gen_bool(0.1) { 0.0 } else { rng.gen_range(0.0..100.0) };
                tree.set(i, p).unwrap();
                shadow[i] = p;
                set[i] = true;
                let exact: f64 = shadow.iter().sum();
                assert!(
                    (tree.total() - exact).abs() <= 1e-9 * exact.max(1.0),
                    "capacity {capacity}: {} vs {exact}",
                    tree.total()
                );
            }
            let min = shadow
                .iter()
                .zip(&set)
                .filter(|(_, s)| **s)
                .map(|(p, _)| *p)
                .fold(f64::INFINITY, f64::min);
            assert_eq!(tree.min(), min);
            assert_eq!(tree.leaves(), &shadow[..]);
            // Rebuilding from the leaves gives the identical tree.
            let mut rebuilt = SumTree::new(capacity).unwrap();
            rebuilt.rebuild(&shadow, &set).unwrap();
            assert_eq!(rebuilt, tree);
        }
    }

    #[test]
    fn sampling_frequencies_follow_priorities() {
        // Chi-square goodness of fit of 200,000 draws over 10 leaves
        // (9 degrees of freedom; the 0.999 quantile is 27.88).
        let priorities = [1.0, 2.0, 3.0, 4.0, 0.5, 10.0, 0.25, 6.0, 1.5, 2.75];
        let mut tree = SumTree::new(priorities.len()).unwrap();
        for (i, &p) in priorities.iter().enumerate() {
            tree.set(i, p).unwrap();
        }
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let draws = 200_000;
        let mut counts = [0usize; 10];
        for _ in 0..draws {
            let u = rng.gen::<f64>() * tree.total();
            counts[tree.find(u).unwrap()] += 1;
        }
        let total: f64 = priorities.iter().sum();
        let chi2: f64 = counts
            .iter()
            .zip(&priorities)
            .map(|(&c, &p)| {
                let e = draws as f64 * p / total;
                (c as f64 - e).powi(2) / e
            })
            .sum();
        assert!(chi2 < 27.88, "chi-square {chi2}, counts {counts:?}");
    }

    #[test]
    fn zero_priority_leaves_never_drawn() {
        let mut tree = SumTree::new(13).unwrap();
        for i in (0..13).step_by(3) {
            tree.set(i, 1.0 + i as f64).unwrap();
        }
        // A leaf set to 0 after having a priority.
        tree.set(3, 0.0).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..20_000 {
            let u = rng.gen::<f64>() * tree.total();
            let i = tree.find(u).unwrap();
            assert!(tree.get(i) > 0.0, "drew leaf {i}");
        }
        // Edges: u at and beyond the total, u negative, u NaN.
        for u in [tree.total(), tree.total() * 2.0, -1.0, f64::NAN, 0.0] {
            let i = tree.find(u).unwrap();
            assert!(tree.get(i) > 0.0, "u = {u} drew leaf {i}");
        }
        assert_eq!(tree.find(tree.total()), Some(12));
        assert_eq!(SumTree::new(4).unwrap().find(0.5), None);
    }

    #[test]
    fn invalid_input_is_an_error() {
        let mut tree = SumTree::new(4).unwrap();
        assert!(tree.set(4, 1.0).is_err());
        assert!(tree.set(0, f64::NAN).is_err());
        assert!(tree.set(0, -1.0).is_err());
        assert!(tree.set(0, f64::INFINITY).is_err());
        assert!(SumTree::new(0).is_err());
        assert_eq!(tree.total(), 0.0);
    }
}
