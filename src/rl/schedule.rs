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
    /// Restart only once this many training episodes have reached the goal
    /// (default `null`: from the start). With a count, the restarts leave
    /// the search for the first goals alone and act on a run that stops
    /// reaching a goal it has learnt. Not in the paper.
    pub restart_from_goals: Option<u32>,
    /// Temporally extended exploration (Dabney, Ostrovski and Barreto 2021,
    /// "Temporally-extended epsilon-greedy exploration"): an exploratory
    /// action is held for `n` steps, `n` drawn from a zeta distribution
    /// truncated to `1..=hold_max` (default `null`: every exploratory action
    /// lasts one step, plain epsilon-greedy). Not in the paper.
    pub hold_max: Option<u32>,
    /// Exponent `mu` of the hold's zeta distribution, `P(n) ~ n^-mu`
    /// (default `2.0`, Dabney et al.'s choice).
    pub hold_exponent: f64,
    /// Start a hold with probability `epsilon / (m - epsilon (m - 1))`, `m`
    /// the mean hold, instead of `epsilon`, so that the share of exploratory
    /// steps stays `epsilon` and only their order changes (default `false`: Dabney et al.'s rule, under which
    /// holds multiply the share by the mean hold, 2.8 steps for
    /// `hold_max: 50`).
    pub hold_keeps_share: bool,
    /// Hold exploratory actions only until this many training episodes have
    /// reached the goal, plain epsilon-greedy after (default `null`: for
    /// the whole run). The trainer decides at each episode's start.
    pub hold_until_goals: Option<u32>,
    /// Hold exploratory actions only once this many training episodes have
    /// reached the goal (default `null`: from the start). With `1` the search
    /// for the first goal is plain epsilon-greedy, the run without holds
    /// draw for draw up to its first goal: holds before it led a held-out U
    /// run into the heading-reward trap (README, session 23). The trainer
    /// decides at each episode's start. Not in the paper.
    pub hold_from_goals: Option<u32>,
    /// Temperature `T` of the exploratory draw (default `null`: uniform over
    /// the actions, the paper's epsilon-greedy). When set, an exploratory
    /// action is drawn with probability proportional to `exp(Q(s, a) / T)`
    /// of the acting network (Boltzmann exploration, Sutton and Barto 2018,
    /// section 2.8, inside epsilon-greedy): epsilon stays the share of
    /// exploratory steps, and the actions that the network already knows to
    /// be bad (into a wall) are drawn less. `T` is in the learning's units
    /// (`reward.scale`). Not in the paper.
    pub temperature: Option<f64>,
    /// Epsilon's floor once `late_end_from_goals` training episodes have
    /// reached the goal, in place of [`Self::end`] and of
    /// `agent.after_convergence.epsilon_end` (default `null`: no change).
    /// A second, later step than `agent.after_convergence` (which the
    /// shipped configuration takes at the first goal): a run that has
    /// picked its way explores less into its walls. Not in the paper.
    pub late_end: Option<f64>,
    /// The goals after which [`Self::late_end`] applies; set both or
    /// neither. The trainer decides at each episode's start.
    pub late_end_from_goals: Option<u32>,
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
            restart_from_goals: None,
            hold_max: None,
            hold_exponent: 2.0,
            hold_keeps_share: false,
            hold_until_goals: None,
            hold_from_goals: None,
            temperature: None,
            late_end: None,
            late_end_from_goals: None,
        }
    }
}

impl EpsilonSchedule {
    /// Epsilon `episodes` finished episodes and `steps` environment steps
    /// after the schedule's last restart ([`Self::restart_after`]), or after
    /// the start of training when `restarted` is `false`.
    pub fn epsilon_since(&self, restarted: bool, episodes: u64, steps: u64) -> f64 {
        self.epsilon_since_to(restarted, episodes, steps, self.end)
    }

    /// [`Self::epsilon_since`] with the floor `end` in place of
    /// [`Self::end`] (`agent.after_convergence.epsilon_end`).
    pub fn epsilon_since_to(&self, restarted: bool, episodes: u64, steps: u64, end: f64) -> f64 {
        self.epsilon_from(if restarted { self.restart_epsilon } else { self.start }, end, episodes, steps)
    }

    /// `true` when `since_goal` training episodes in a row without a goal
    /// restart the schedule (every [`Self::restart_after`]th).
    pub fn restarts_after(&self, since_goal: u32) -> bool {
        self.restart_after.is_some_and(|k| since_goal > 0 && since_goal % k == 0)
    }

    /// How long an exploratory action is held for a uniform draw `u` in
    /// `[0, 1)`: 1 without [`Self::hold_max`], else the smallest `n` whose
    /// cumulative zeta weight reaches `u`.
    pub fn hold_steps(&self, u: f64) -> u32 {
        let Some(max) = self.hold_max else { return 1 };
        let total: f64 = self.hold_weights(max).map(|(_, w)| w).sum();
        let mut acc = 0.0;
        for (n, w) in self.hold_weights(max) {
            acc += w;
            if u * total < acc {
                return n;
            }
        }
        max
    }

    /// Mean of [`Self::hold_steps`] (1 without holds).
    pub fn mean_hold(&self) -> f64 {
        let Some(max) = self.hold_max else { return 1.0 };
        let total: f64 = self.hold_weights(max).map(|(_, w)| w).sum();
        self.hold_weights(max).map(|(n, w)| n as f64 * w).sum::<f64>() / total
    }

    /// The unnormalised zeta weights `(n, n^-mu)` for `n` in `1..=max`.
    fn hold_weights(&self, max: u32) -> impl Iterator<Item = (u32, f64)> + '_ {
        (1..=max).map(move |n| (n, (n as f64).powf(-self.hold_exponent)))
    }

    /// Probability that a step not inside a hold starts an exploratory
    /// action, at exploration rate `epsilon`.
    pub fn start_probability(&self, epsilon: f64) -> f64 {
        self.start_probability_given(epsilon, self.mean_hold())
    }

    /// [`Self::start_probability`] with the mean hold already known (the
    /// agent computes it once, not at every step).
    pub fn start_probability_given(&self, epsilon: f64, mean_hold: f64) -> f64 {
        if self.hold_keeps_share && self.hold_max.is_some() {
            // Share of exploratory steps p m / (1 - p + p m) = epsilon.
            let m = mean_hold;
            epsilon / (m - epsilon * (m - 1.0))
        } else {
            epsilon
        }
    }

    /// Epsilon after `episodes` finished episodes and `steps` environment steps.
    pub fn epsilon(&self, episodes: u64, steps: u64) -> f64 {
        self.epsilon_from(self.start, self.end, episodes, steps)
    }

    /// The schedule's epsilon with `start` and `end` in place of
    /// [`Self::start`] and [`Self::end`].
    fn epsilon_from(&self, start: f64, end: f64, episodes: u64, steps: u64) -> f64 {
        let n = match self.unit {
            DecayUnit::Episode => episodes,
            DecayUnit::Step => steps,
        };
        match self.kind {
            DecayKind::Exponential => {
                let e = start * self.decay.powf(n as f64);
                e.max(end)
            }
            DecayKind::Linear => {
                if self.duration == 0 {
                    return end;
                }
                let frac = (n as f64 / self.duration as f64).min(1.0);
                start + (end - start) * frac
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
        if self.restart_from_goals == Some(0) {
            return Err(RlError::config("exploration.restart_from_goals", 0, "must be > 0 (null: from the start)"));
        }
        if !(0.0..=1.0).contains(&self.restart_epsilon) {
            return Err(RlError::config("exploration.restart_epsilon", self.restart_epsilon, "must be in [0, 1]"));
        }
        if self.hold_max == Some(0) {
            return Err(RlError::config("exploration.hold_max", 0, "must be > 0 (null: one step)"));
        }
        if self.hold_from_goals == Some(0) {
            return Err(RlError::config("exploration.hold_from_goals", 0, "must be > 0 (null: from the start)"));
        }
        if let (Some(from), Some(until)) = (self.hold_from_goals, self.hold_until_goals) {
            if from >= until {
                return Err(RlError::config(
                    "exploration.hold_from_goals",
                    from,
                    &format!("must be below exploration.hold_until_goals ({until}), or no episode holds"),
                ));
            }
        }
        if let Some(t) = self.temperature.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(RlError::config("exploration.temperature", t, "must be a number > 0 or null"));
        }
        RlError::check_from_goals(
            ("exploration.late_end", self.late_end),
            |e| (0.0..=1.0).contains(&e),
            "must be in [0, 1] or null",
            ("exploration.late_end_from_goals", self.late_end_from_goals),
        )?;
        if !(self.hold_exponent.is_finite() && self.hold_exponent > 0.0) {
            return Err(RlError::config("exploration.hold_exponent", self.hold_exponent, "must be a number > 0"));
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
        let e = EpsilonSchedule { restart_from_goals: Some(0), ..Default::default() }.validate().unwrap_err();
        assert!(e.to_string().contains("exploration.restart_from_goals"), "{e}");
    }

    #[test]
    fn holds_follow_a_truncated_zeta_distribution() {
        assert_eq!(EpsilonSchedule::default().hold_steps(0.99), 1, "no hold unless asked for");
        let s = EpsilonSchedule { hold_max: Some(50), ..Default::default() };
        let n = 100_000;
        let draws: Vec<u32> = (0..n).map(|i| s.hold_steps((i as f64 + 0.5) / n as f64)).collect();
        assert!(draws.iter().all(|&d| (1..=50).contains(&d)));
        // P(1) = 1 / H(50, 2) = 0.6145, P(2) = P(1) / 4.
        let share = |k: u32| draws.iter().filter(|&&d| d == k).count() as f64 / n as f64;
        assert!((share(1) - 0.6145).abs() < 1e-3, "{}", share(1));
        assert!((share(2) - 0.6145 / 4.0).abs() < 1e-3, "{}", share(2));
        assert_eq!(s.hold_steps(0.999_999), 50);
        let mean = draws.iter().map(|&d| d as f64).sum::<f64>() / n as f64;
        assert!((s.mean_hold() - 2.7687).abs() < 1e-3 && (mean - s.mean_hold()).abs() < 0.01, "{} {mean}", s.mean_hold());
        assert_eq!(s.start_probability(0.05), 0.05, "Dabney et al.'s rule: holds add exploratory steps");
        let kept = EpsilonSchedule { hold_keeps_share: true, ..s.clone() };
        let p = kept.start_probability(0.05);
        let m = kept.mean_hold();
        assert!((p * m / (1.0 - p + p * m) - 0.05).abs() < 1e-12, "share of exploratory steps with p = {p}");
        assert_eq!(kept.start_probability(1.0), 1.0);
        assert!(EpsilonSchedule { hold_max: Some(0), ..Default::default() }.validate().is_err());
        assert!(EpsilonSchedule { hold_exponent: f64::NAN, ..Default::default() }.validate().is_err());
    }

    #[test]
    fn a_late_floor_needs_its_goal_count() {
        let late = |late_end, late_end_from_goals| EpsilonSchedule { late_end, late_end_from_goals, ..Default::default() };
        assert!(late(Some(0.02), Some(20)).validate().is_ok());
        for (bad, key) in [
            (late(Some(1.5), Some(20)), "exploration.late_end"),
            (late(Some(f64::NAN), Some(20)), "exploration.late_end"),
            (late(Some(0.02), Some(0)), "exploration.late_end_from_goals"),
            (late(Some(0.02), None), "exploration.late_end"),
            (late(None, Some(20)), "exploration.late_end_from_goals"),
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains(key), "{e}");
        }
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
