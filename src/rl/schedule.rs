//! The epsilon-greedy exploration schedule.
//!
//! Default: exponential decay per finished episode, `eps = max(end, start *
//! decay^episodes)`, with start 1.0, end 0.05, decay 0.98. Per episode rather
//! than per step because the paper counts training in episodes ("rounds") and
//! its episodes vary from a few steps (early collisions) to 400: a per-step
//! schedule would stop exploring after a handful of long episodes, or never
//! for a run of short ones. 0.98 reaches the floor after 148 episodes, i.e.
//! three quarters of the shortest run (200 episodes, discrete world); the
//! multiplicative form mirrors ROBOTIS' turtlebot3_dqn (decay 0.99, floor 0.05).

use serde::{Deserialize, Serialize};

/// Shape of the decay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DecayKind {
    /// `start * decay^n`, floored at `end`.
    Exponential,
    /// From `start` to `end` linearly over `duration` units, then `end`.
    Linear,
}

/// What `n` counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DecayUnit {
    /// Finished episodes.
    Episode,
    /// Environment steps (transitions stored).
    Step,
}

/// Epsilon-greedy schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EpsilonSchedule {
    /// Decay shape (default: `exponential`).
    pub kind: DecayKind,
    /// What the schedule counts (default: `episode`).
    pub unit: DecayUnit,
    /// Epsilon before the first episode/step (default: `1.0`).
    pub start: f64,
    /// Floor (default: `0.05`).
    pub end: f64,
    /// Factor per unit for `exponential` (default: `0.98`).
    pub decay: f64,
    /// Units from `start` to `end` for `linear` (default: `150`).
    pub duration: u64,
}

impl Default for EpsilonSchedule {
    fn default() -> Self {
        Self {
            kind: DecayKind::Exponential,
            unit: DecayUnit::Episode,
            start: 1.0,
            end: 0.05,
            decay: 0.98,
            duration: 150,
        }
    }
}

impl EpsilonSchedule {
    /// Epsilon after `episodes` finished episodes and `steps` environment steps.
    pub fn epsilon(&self, episodes: u64, steps: u64) -> f64 {
        let n = match self.unit {
            DecayUnit::Episode => episodes,
            DecayUnit::Step => steps,
        };
        match self.kind {
            DecayKind::Exponential => {
                let e = self.start * self.decay.powf(n as f64);
                e.max(self.end)
            }
            DecayKind::Linear => {
                if self.duration == 0 {
                    return self.end;
                }
                let frac = (n as f64 / self.duration as f64).min(1.0);
                self.start + (self.end - self.start) * frac
            }
        }
    }

    /// Checks the values.
    pub fn validate(&self) -> Result<(), super::RlError> {
        use super::RlError;
        for (f, v) in [("exploration.start", self.start), ("exploration.end", self.end)] {
            if !(0.0..=1.0).contains(&v) {
                return Err(RlError::config(f, v, "must be in [0, 1]"));
            }
        }
        if !(self.decay > 0.0 && self.decay <= 1.0) {
            return Err(RlError::config("exploration.decay", self.decay, "must be in (0, 1]"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponential_per_episode() {
        let s = EpsilonSchedule::default();
        assert_eq!(s.epsilon(0, 12345), 1.0);
        assert!((s.epsilon(10, 0) - 0.98f64.powi(10)).abs() < 1e-12);
        assert_eq!(s.epsilon(1000, 0), 0.05);
    }

    #[test]
    fn linear_per_step() {
        let s = EpsilonSchedule {
            kind: DecayKind::Linear,
            unit: DecayUnit::Step,
            start: 1.0,
            end: 0.1,
            duration: 100,
            ..Default::default()
        };
        assert_eq!(s.epsilon(99, 0), 1.0);
        assert!((s.epsilon(0, 50) - 0.55).abs() < 1e-12);
        assert!((s.epsilon(0, 100) - 0.1).abs() < 1e-12);
        assert!((s.epsilon(0, 1000) - 0.1).abs() < 1e-12);
    }
}
