//! One navigation task (start pose, goal, step limit) and the per-step logic
//! on top of any environment: observation -> state vector, reward, end.

use super::action::ActionConfig;
use super::config::RlConfig;
use super::env::Observation;
use super::reward::{Judgement, RewardConfig, RewardKind};
use super::state::{Features, StateBuilder};
use super::RlError;
use crate::model::Pose2;
use serde::{Deserialize, Serialize};

/// Where an episode starts and where it should end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Task {
    /// Start pose in the world frame (m, m, rad).
    pub start: Pose2,
    /// Goal position in the world frame (m).
    pub goal: [f64; 2],
    /// Step limit per episode (Table II: 400); reaching it is a timeout.
    pub max_steps: u32,
}

/// State building and judging for one configuration.
#[derive(Debug, Clone)]
pub struct TaskLogic {
    builder: StateBuilder,
    reward: RewardConfig,
    kind: RewardKind,
    actions: ActionConfig,
    raw: Vec<f32>,
}

impl TaskLogic {
    /// Logic for a (resolved) configuration.
    pub fn new(cfg: &RlConfig) -> Result<Self, RlError> {
        let builder = StateBuilder::new(cfg.state.clone())?;
        cfg.reward.validate()?;
        cfg.actions.validate()?;
        Ok(Self {
            raw: vec![0.0; builder.dim()],
            builder,
            reward: cfg.reward.clone(),
            kind: cfg.reward_kind(),
            actions: cfg.actions.clone(),
        })
    }

    /// Length of the state vector.
    pub fn state_dim(&self) -> usize {
        self.builder.dim()
    }

    /// The action table.
    pub fn actions(&self) -> &ActionConfig {
        &self.actions
    }

    /// Builds the network input for `obs` into `input`; the raw 14-vector is
    /// then available from [`Self::raw_state`].
    pub fn observe(&mut self, obs: &Observation, goal: [f64; 2], input: &mut [f32]) -> Result<Features, RlError> {
        self.builder.build(obs, goal, &mut self.raw, input)
    }

    /// The raw state of the last [`Self::observe`]: sector minima (m), `D_g`
    /// (m), `theta_g` (rad).
    pub fn raw_state(&self) -> &[f32] {
        &self.raw
    }

    /// Factor from reward units to learning units (`reward.scale`).
    pub fn learning_scale(&self) -> f64 {
        self.reward.scale
    }

    /// Sets Eq. 5's `C` from now on (`reward.heading`, or
    /// `reward.late_heading` once it applies).
    pub fn set_heading(&mut self, c: f64) {
        self.reward.heading = c;
    }

    /// Eq. 5's `C` in force.
    pub fn heading(&self) -> f64 {
        self.reward.heading
    }

    /// Reward and end of episode for the state reached.
    pub fn judge(&self, f: &Features, contact: bool) -> Judgement {
        self.reward.judge(self.kind, f, contact)
    }
}
