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
    /// Training episodes in a row without a goal after which the schedule
    /// starts again from `restart_epsilon`, counting its units from there
    /// (default `null`: never). Not in the paper: against the heading-reward
    /// trap of Eq. 5, in which a network that has never reached the goal
    /// wanders with the goal ahead (README, "What the trap is").
    pub restart_after: Option<u32>,
    /// Epsilon a restart starts from (default `0.5`).
    pub restart_epsilon: f64,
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
            restart_after: None,
            restart_epsilon: 0.5,
        }
    }
}

impl EpsilonSchedule {
    /// Epsilon `episodes` finished episodes and `steps` environment steps
    /// after the schedule's last restart ([`Self::restart_after`]), or after
    /// the start of training when `restarted` is `false`.
    pub fn epsilon_since(&self, restarted: bool, episodes: u64, steps: u64) -> f64 {
        self.epsilon_from(if restarted { self.restart_epsilon } else { self.start }, episodes, steps)
    }

    /// `true` when `since_goal` training episodes in a row without a goal
    /// restart the schedule (every [`Self::restart_after`]th).
    pub fn restarts_after(&self, since_goal: u32) -> bool {
        self.restart_after.is_some_and(|k| since_goal > 0 && since_goal % k == 0)
    }

    /// Epsilon after `episodes` finished episodes and `steps` environment steps.
    pub fn epsilon(&self, episodes: u64, steps: u64) -> f64 {
        self.epsilon_from(self.start, episodes, steps)
    }

    /// The schedule's epsilon with `start` in place of [`Self::start`].
    fn epsilon_from(&self, start: f64, episodes: u64, steps: u64) -> f64 {
        let n = match self.unit {
            DecayUnit::Episode => episodes,
            DecayUnit::Step => steps,
        };
        match self.kind {
            DecayKind::Exponential => {
                let e = start * self.decay.powf(n as f64);
                e.max(self.end)
            }
            DecayKind::Linear => {
                if self.duration == 0 {
                    return self.end;
                }
                let frac = (n as f64 / self.duration as f64).min(1.0);
                start + (self.end - start) * frac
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
        if self.restart_after == Some(0) {
            return Err(RlError::config("exploration.restart_after", 0, "must be > 0 (null: never)"));
        }
        if !(0.0..=1.0).contains(&self.restart_epsilon) {
            return Err(RlError::config("exploration.restart_epsilon", self.restart_epsilon, "must be in [0, 1]"));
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
    fn a_restart_starts_again_from_restart_epsilon() {
        let s = EpsilonSchedule { unit: DecayUnit::Step, decay: 0.999, restart_after: Some(100), restart_epsilon: 0.5, ..Default::default() };
        assert_eq!(s.epsilon_since(false, 0, 0), 1.0);
        assert_eq!(s.epsilon_since(true, 0, 0), 0.5);
        assert!((s.epsilon_since(true, 3, 100) - 0.5 * 0.999f64.powi(100)).abs() < 1e-12);
        assert_eq!(s.epsilon_since(true, 0, 100_000), 0.05);
        let fired: Vec<u32> = (0..=300).filter(|&n| s.restarts_after(n)).collect();
        assert_eq!(fired, [100, 200, 300]);
        assert!(!EpsilonSchedule::default().restarts_after(100), "no restart unless asked for");
        assert!(EpsilonSchedule { restart_after: Some(0), ..Default::default() }.validate().is_err());
        assert!(EpsilonSchedule { restart_epsilon: 1.5, ..Default::default() }.validate().is_err());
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
