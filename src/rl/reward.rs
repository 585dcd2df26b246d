//! Rewards and the end of an episode ([`Outcome`]): the paper's Eq. 5 and
//! the sparse baseline.
//!
//! The paper gives no numbers (only that C and r_goal are positive integers
//! and r_collide a negative one). Chosen here, all in `config/agent.yaml`:
//! - `r_goal = +200`, `r_collide = -200`: the values of ROBOTIS'
//!   turtlebot3_machine_learning DQN stages, which this paper's setup
//!   (TurtleBot3, 5 actions, 0.15 m/s, +-1.5 rad/s) follows.
//! - `C = 1` per step, the smallest positive integer: the heading term must
//!   stay small against the terminal rewards. Trap: a timeout is a truncation
//!   (bootstrapped), so with gamma = 0.999 the heading term alone is worth up
//!   to C / (1 - gamma) = 1000 over the unbounded horizon, more than r_goal.
//!   Forward motion at constant speed earns +C exactly while the goal distance
//!   shrinks, so a policy that never arrives earns much less than that (about
//!   +0.17 per step for the circling policies seen in experiments, i.e. ~170),
//!   while reaching a goal 5 m away (~165 steps) is worth ~152 + 0.85 * 200 =
//!   322. Raise `goal` if a run settles into circling.
//! - `c_d = 0.2 m`: ROBOTIS' goal radius; about seven control periods of
//!   travel at 0.15 m/s, so the robot cannot step over the goal.
//! - `c_o = 0.18 m` measured from the laser at the robot centre: the footprint
//!   radius 0.105 m plus 0.075 m of margin (2.5 control periods of travel);
//!   a laser-only collision test must fire before the body touches.
//! - `scale = 0.005`: rewards are multiplied by this before learning (see the
//!   field).

use super::outcome::Outcome;
use super::state::Features;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// Which reward function an agent is trained with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RewardKind {
    /// Eq. 5: heading term `+-C` every step plus the terminal rewards.
    Paper,
    /// Terminal rewards only (`r_goal` / `r_collide`, 0 otherwise): the
    /// baseline DQN as the paper's text implies it.
    Sparse,
}

impl RewardKind {
    /// Both kinds.
    pub const ALL: [RewardKind; 2] = [RewardKind::Paper, RewardKind::Sparse];

    /// The config name (`paper`, `sparse`).
    pub fn as_str(self) -> &'static str {
        match self {
            RewardKind::Paper => "paper",
            RewardKind::Sparse => "sparse",
        }
    }
}

/// The config name, as [`RewardKind::as_str`] writes it (`~reward`,
/// `--reward`); the error lists the names.
impl std::str::FromStr for RewardKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        RewardKind::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| format!("'{}' is not one of paper, sparse", crate::input_file::clip(s, 40)))
    }
}

/// Reward values and thresholds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RewardConfig {
    /// Reward function; `None` = chosen by the algorithm: `sparse` for `dqn`,
    /// `paper` for the others (default: `None`).
    pub kind: Option<RewardKind>,
    /// `C` of Eq. 5: +C per step while |theta_g| < pi/2, else -C (default: `1.0`).
    pub heading: f64,
    /// `r_goal`, given when the goal distance drops below `goal_distance`
    /// (default: `200.0`).
    pub goal: f64,
    /// `r_collide`, given on collision (default: `-200.0`).
    pub collision: f64,
    /// `c_d`: goal reached when `D_g` < this, metres (default: `0.2`).
    pub goal_distance: f64,
    /// `c_o`: collision when the smallest laser range < this, metres, measured
    /// from the laser at the robot centre (default: `0.18`).
    pub collision_distance: f64,
    /// Which ranges `c_o` is tested on (default: `scan`, every ray).
    pub collision_rays: CollisionRays,
    /// Also end the episode as a collision when the simulator reports a
    /// contact (default: `true`; the paper only has the laser test, but a
    /// contact the laser misses, e.g. below `range_min`, is still a crash).
    pub use_contact: bool,
    /// Factor applied to every reward before it is stored for learning, so
    /// that the network learns Q in units where the terminal rewards are about
    /// 1 (default: `0.005` = 1 / r_goal). Episode returns in the records stay
    /// in the units above. Why: Adam moves each weight by about the learning
    /// rate (1e-4) per step whatever the gradient scale, so Q-values in the
    /// hundreds take tens of thousands of steps just to reach their scale;
    /// Mnih et al. (2015) clip rewards to [-1, 1] for the same reason.
    pub scale: f64,
    /// Potential-based shaping added to what the agent learns (not part of
    /// the paper; default: `none`). See [`Shaping`].
    pub shaping: Shaping,
    /// Potential per metre of geodesic distance, reward units (default:
    /// `10.0`: 0.3 per 3 cm step of progress along the way round).
    pub shaping_weight: f64,
    /// `C` from the episode after the run's `late_heading_from_goals`-th
    /// goal on (default `null`: `heading` for the whole run). Eq. 5 keeps its
    /// form; only its constant, which the paper does not give, drops once
    /// the run has found its goal: the heading term leads a run to its first
    /// goals, and later it pays for long ways that face the goal and for
    /// waiting in front of a wall. Transitions already stored keep the `C`
    /// they were judged with. Not in the paper.
    pub late_heading: Option<f64>,
    /// The goals after which [`Self::late_heading`] applies; set both or
    /// neither. The trainer decides at each episode's start.
    pub late_heading_from_goals: Option<u32>,
}

/// The laser ranges of the collision test (`min_x < c_o` of Eq. 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionRays {
    /// Every ray of the scan (TurtleBot3's LDS: 360 degrees).
    #[default]
    Scan,
    /// The state's sector readings only (12 over the front 180 degrees): the
    /// agent sees every reading that can end its episode, as in the paper,
    /// whose laser input is those readings. A contact still ends it.
    State,
}

/// Potential-based reward shaping (Ng, Harada and Russell 1999): the agent
/// learns from `R + gamma * Phi(s') - Phi(s)` with `Phi(s) = -w * d(s)` and
/// `Phi = 0` in terminal states, which leaves the optimal policy unchanged.
/// Episode returns in the records stay the unshaped `R`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shaping {
    /// The paper's reward alone.
    #[default]
    None,
    /// `d` = geodesic distance to the goal round the obstacles of the world's
    /// map (`model::GeodesicField`, 5 cm grid, robot radius clearance). The
    /// map is used for the reward only; the state stays laser + goal.
    Geodesic,
}

impl Default for RewardConfig {
    fn default() -> Self {
        Self {
            kind: None,
            heading: 1.0,
            goal: 200.0,
            collision: -200.0,
            goal_distance: 0.2,
            collision_distance: 0.18,
            collision_rays: CollisionRays::Scan,
            use_contact: true,
            scale: 0.005,
            shaping: Shaping::None,
            shaping_weight: 10.0,
            late_heading: None,
            late_heading_from_goals: None,
        }
    }
}

/// The reward of one transition and whether it ended the episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Judgement {
    pub reward: f64,
    /// `Some(Goal | Collision)` when the episode ends here (terminal).
    pub terminal: Option<Outcome>,
}

impl RewardConfig {
    /// The reward kind after the algorithm default has been applied.
    pub fn resolved_kind(&self, default: RewardKind) -> RewardKind {
        self.kind.unwrap_or(default)
    }

    /// Checks the values.
    pub fn validate(&self) -> Result<(), super::RlError> {
        use super::RlError;
        for (field, v) in [
            ("reward.heading", self.heading),
            ("reward.goal", self.goal),
            ("reward.collision", self.collision),
        ] {
            if !v.is_finite() {
                return Err(RlError::config(field, v, "must be finite"));
            }
        }
        if !(self.shaping_weight.is_finite() && self.shaping_weight >= 0.0) {
            return Err(RlError::config("reward.shaping_weight", self.shaping_weight, "must be >= 0"));
        }
        RlError::check_from_goals(
            ("reward.late_heading", self.late_heading),
            f64::is_finite,
            "must be finite or null",
            ("reward.late_heading_from_goals", self.late_heading_from_goals),
        )?;
        if !(self.scale.is_finite() && self.scale > 0.0) {
            return Err(RlError::config("reward.scale", self.scale, "must be > 0"));
        }
        for (field, v) in [
            ("reward.goal_distance", self.goal_distance),
            ("reward.collision_distance", self.collision_distance),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(RlError::config(field, v, "must be a distance >= 0 in metres"));
            }
        }
        Ok(())
    }

    /// Judges the state reached after a step. A collision wins over reaching
    /// the goal in the same step (touching an obstacle is never a success).
    pub fn judge(&self, kind: RewardKind, f: &Features, contact: bool) -> Judgement {
        let min_x = match self.collision_rays {
            CollisionRays::Scan => f.min_range,
            CollisionRays::State => f.min_state,
        };
        let collided = (min_x as f64) < self.collision_distance || (self.use_contact && contact);
        let terminal = if collided {
            Some(Outcome::Collision)
        } else if f.goal_distance < self.goal_distance {
            Some(Outcome::Goal)
        } else {
            None
        };
        let r_t = match terminal {
            Some(Outcome::Goal) => self.goal,
            Some(Outcome::Collision) => self.collision,
            _ => 0.0,
        };
        let r_theta = match kind {
            // Eq. 5: strict inequalities, so exactly +-pi/2 gets -C.
            RewardKind::Paper if f.goal_bearing.abs() < FRAC_PI_2 => self.heading,
            RewardKind::Paper => -self.heading,
            RewardKind::Sparse => 0.0,
        };
        Judgement {
            reward: r_theta + r_t,
            terminal,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reward_names_round_trip_and_match_serde() {
        for k in RewardKind::ALL {
            assert_eq!(k.as_str().parse::<RewardKind>(), Ok(k));
            assert_eq!(serde_yaml_ng::from_str::<RewardKind>(k.as_str()).unwrap(), k);
        }
        assert_eq!("dense".parse::<RewardKind>().unwrap_err(), "'dense' is not one of paper, sparse");
    }

    fn f(d: f64, theta: f64, min: f32) -> Features {
        Features {
            goal_distance: d,
            goal_bearing: theta,
            min_range: min,
            min_state: min,
        }
    }

    #[test]
    fn the_collision_test_uses_the_chosen_rays() {
        // Something 0.1 m away behind the robot: in the scan, not in the state.
        let behind = Features { goal_distance: 2.0, goal_bearing: 0.0, min_range: 0.1, min_state: 1.0 };
        let mut r = RewardConfig::default();
        assert_eq!(r.judge(RewardKind::Paper, &behind, false).terminal, Some(Outcome::Collision));
        r.collision_rays = CollisionRays::State;
        assert_eq!(r.judge(RewardKind::Paper, &behind, false).terminal, None);
        assert_eq!(r.judge(RewardKind::Paper, &behind, true).terminal, Some(Outcome::Collision), "a contact still counts");
        let ahead = Features { min_state: 0.1, ..behind };
        assert_eq!(r.judge(RewardKind::Paper, &ahead, false).terminal, Some(Outcome::Collision));
        assert_eq!(serde_yaml_ng::from_str::<RewardConfig>("collision_rays: state").unwrap().collision_rays, CollisionRays::State);
    }

    #[test]
    fn a_late_heading_needs_its_goal_count() {
        let late = |late_heading, late_heading_from_goals| RewardConfig { late_heading, late_heading_from_goals, ..Default::default() };
        assert!(late(Some(1.0), Some(1)).validate().is_ok());
        for (bad, key) in [
            (late(Some(f64::INFINITY), Some(1)), "reward.late_heading"),
            (late(Some(1.0), Some(0)), "reward.late_heading_from_goals"),
            (late(Some(1.0), None), "reward.late_heading"),
            (late(None, Some(1)), "reward.late_heading_from_goals"),
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains(key), "{e}");
        }
    }

    #[test]
    fn paper_reward_eq5() {
        let r = RewardConfig::default();
        let k = RewardKind::Paper;
        assert_eq!(r.judge(k, &f(2.0, 0.3, 1.0), false), Judgement { reward: 1.0, terminal: None });
        assert_eq!(r.judge(k, &f(2.0, -2.0, 1.0), false).reward, -1.0);
        assert_eq!(r.judge(k, &f(2.0, FRAC_PI_2, 1.0), false).reward, -1.0);
        let goal = r.judge(k, &f(0.1, 0.0, 1.0), false);
        assert_eq!(goal, Judgement { reward: 201.0, terminal: Some(Outcome::Goal) });
        let crash = r.judge(k, &f(2.0, 3.0, 0.1), false);
        assert_eq!(crash, Judgement { reward: -201.0, terminal: Some(Outcome::Collision) });
        // Collision wins over the goal.
        assert_eq!(r.judge(k, &f(0.1, 0.0, 0.1), false).terminal, Some(Outcome::Collision));
    }

    #[test]
    fn sparse_reward_and_contact() {
        let r = RewardConfig::default();
        let k = RewardKind::Sparse;
        assert_eq!(r.judge(k, &f(2.0, 0.3, 1.0), false).reward, 0.0);
        assert_eq!(r.judge(k, &f(0.1, 0.3, 1.0), false).reward, 200.0);
        let c = r.judge(k, &f(2.0, 0.3, 1.0), true);
        assert_eq!(c, Judgement { reward: -200.0, terminal: Some(Outcome::Collision) });
        let no_contact = RewardConfig { use_contact: false, ..Default::default() };
        assert_eq!(no_contact.judge(k, &f(2.0, 0.3, 1.0), true).terminal, None);
    }
}
