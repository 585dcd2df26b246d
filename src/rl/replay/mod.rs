//! Experience replay: a ring buffer of transitions, sampled uniformly
//! (baseline DQN) or by priority through a SumTree (Pro-Dueling).

pub mod prioritized;
pub mod storage;
pub mod sum_tree;
pub mod uniform;

pub use prioritized::PrioritizedReplay;
pub use storage::{Batch, Transition, TransitionStore};
pub use sum_tree::SumTree;
pub use uniform::UniformReplay;

use super::RlError;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Replay settings. The prioritized-replay values are Schaul et al. (2016)'s
/// proportional variant defaults where the paper is silent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ReplayConfig {
    /// Transitions kept (default: `10000`, Table II "experience pool capacity").
    pub capacity: usize,
    /// Priority exponent alpha (default: `0.6`, Schaul et al. proportional).
    pub alpha: f64,
    /// Initial importance-sampling exponent beta (default: `0.4`, Schaul et al.).
    pub beta0: f64,
    /// Learning steps over which beta rises linearly from `beta0` to 1
    /// (default: `100000`, about 250 episodes of 400 steps, i.e. the length of
    /// the paper's runs; Schaul et al. anneal over the whole run).
    pub beta_steps: u64,
    /// Added to |TD error| so no transition gets priority 0 (default: `1e-6`).
    pub epsilon: f64,
    /// Upper bound on |TD error| before it becomes a priority; `null` = none
    /// (default: `null`). Schaul et al. bound errors at 1 because their Atari
    /// rewards are clipped to [-1, 1]; here rewards are scaled so terminal
    /// rewards are about 1 (`reward.scale`), ordinary errors stay well below
    /// 1 anyway, and the large ones (a collision or goal the network did not
    /// expect) are exactly the transitions prioritized replay should favour.
    pub priority_clip: Option<f64>,
}

impl Default for ReplayConfig {
    fn default() -> Self {
        Self {
            capacity: 10_000,
            alpha: 0.6,
            beta0: 0.4,
            beta_steps: 100_000,
            epsilon: 1e-6,
            priority_clip: None,
        }
    }
}

impl ReplayConfig {
    /// Beta after `step` learning steps: linear from `beta0` to 1.
    pub fn beta(&self, step: u64) -> f64 {
        if self.beta_steps == 0 {
            return 1.0;
        }
        let frac = (step as f64 / self.beta_steps as f64).min(1.0);
        self.beta0 + (1.0 - self.beta0) * frac
    }

    /// Checks the values.
    pub fn validate(&self) -> Result<(), RlError> {
        if self.capacity == 0 {
            return Err(RlError::config("replay.capacity", self.capacity, "must be at least 1"));
        }
        if !(self.alpha.is_finite() && self.alpha >= 0.0) {
            return Err(RlError::config("replay.alpha", self.alpha, "must be >= 0"));
        }
        if !(0.0..=1.0).contains(&self.beta0) {
            return Err(RlError::config("replay.beta0", self.beta0, "must be in [0, 1]"));
        }
        if !(self.epsilon.is_finite() && self.epsilon > 0.0) {
            return Err(RlError::config("replay.epsilon", self.epsilon, "must be > 0"));
        }
        if let Some(c) = self.priority_clip {
            if !(c.is_finite() && c > 0.0) {
                return Err(RlError::config("replay.priority_clip", c, "must be > 0 or null"));
            }
        }
        Ok(())
    }
}

/// Uniform or prioritized replay behind one interface.
#[derive(Debug, Clone, PartialEq)]
pub enum Replay {
    Uniform(UniformReplay),
    Prioritized(PrioritizedReplay),
}

impl Replay {
    /// An empty buffer of the given kind.
    pub fn new(cfg: &ReplayConfig, dim: usize, prioritized: bool) -> Result<Self, RlError> {
        cfg.validate()?;
        Ok(if prioritized {
            Replay::Prioritized(PrioritizedReplay::new(
                cfg.capacity,
                dim,
                cfg.alpha,
                cfg.epsilon,
                cfg.priority_clip,
            )?)
        } else {
            Replay::Uniform(UniformReplay::new(cfg.capacity, dim)?)
        })
    }

    /// Number of stored transitions.
    pub fn len(&self) -> usize {
        self.store().len()
    }

    /// `true` when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The transitions.
    pub fn store(&self) -> &TransitionStore {
        match self {
            Replay::Uniform(r) => &r.store,
            Replay::Prioritized(r) => &r.store,
        }
    }

    pub(crate) fn store_mut(&mut self) -> &mut TransitionStore {
        match self {
            Replay::Uniform(r) => &mut r.store,
            Replay::Prioritized(r) => &mut r.store,
        }
    }

    /// Stores a transition.
    pub fn push(&mut self, t: &Transition<'_>) -> Result<(), RlError> {
        match self {
            Replay::Uniform(r) => r.push(t),
            Replay::Prioritized(r) => r.push(t),
        }
    }

    /// Fills `batch`; `beta` is used by prioritized replay only.
    pub fn sample(&self, beta: f64, rng: &mut impl Rng, batch: &mut Batch) {
        match self {
            Replay::Uniform(r) => r.sample(rng, batch),
            Replay::Prioritized(r) => r.sample(beta, rng, batch),
        }
    }

    /// New priorities from the TD errors of the last batch (no-op for uniform).
    pub fn update_priorities(&mut self, indices: &[usize], td_errors: &[f32]) -> Result<(), RlError> {
        match self {
            Replay::Uniform(_) => Ok(()),
            Replay::Prioritized(r) => r.update(indices, td_errors),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beta_schedule_end_points() {
        let c = ReplayConfig::default();
        assert_eq!(c.beta(0), 0.4);
        assert!((c.beta(50_000) - 0.7).abs() < 1e-12);
        assert_eq!(c.beta(100_000), 1.0);
        assert_eq!(c.beta(10_000_000), 1.0);
        let instant = ReplayConfig { beta_steps: 0, ..Default::default() };
        assert_eq!(instant.beta(0), 1.0);
    }

    #[test]
    fn validation() {
        assert!(ReplayConfig::default().validate().is_ok());
        for bad in [
            ReplayConfig { capacity: 0, ..Default::default() },
            ReplayConfig { beta0: 1.5, ..Default::default() },
            ReplayConfig { epsilon: 0.0, ..Default::default() },
            ReplayConfig { priority_clip: Some(-1.0), ..Default::default() },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
