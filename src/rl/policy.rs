//! A trained network driving the robot greedily (for `navigate_node`).

use super::agent::Agent;
use super::config::RlConfig;
use super::env::Observation;
use super::network::{QNetwork, SingleScratch};
use super::outcome::Outcome;
use super::state::Features;
use super::task::TaskLogic;
use super::RlError;
use std::path::Path;

/// What the policy decided for one observation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// Chosen action index (Table I).
    pub action: usize,
    /// Command to send: linear m/s, angular rad/s.
    pub linear: f64,
    pub angular: f64,
    /// Goal distance/bearing and the smallest range of this observation.
    pub features: Features,
    /// `Some` when this observation already ends the task (goal reached or
    /// collision by the training criteria): stop the robot instead.
    pub done: Option<Outcome>,
}

/// Greedy policy: network + the state/action configuration it was trained with.
#[derive(Debug, Clone)]
pub struct Policy {
    net: QNetwork,
    scratch: SingleScratch,
    q: Vec<f32>,
    input: Vec<f32>,
    logic: TaskLogic,
    config: RlConfig,
}

impl Policy {
    /// Loads a model file or a training checkpoint.
    pub fn load(path: &Path) -> Result<Self, RlError> {
        let (net, cfg) = super::checkpoint::load_network(path)?;
        Self::from_network(net, cfg)
    }

    /// The current evaluated network of an agent ([`Agent::evaluated`]).
    pub fn from_agent(agent: &Agent, cfg: &RlConfig) -> Result<Self, RlError> {
        Self::from_network(agent.evaluated().clone(), cfg.clone())
    }

    fn from_network(net: QNetwork, config: RlConfig) -> Result<Self, RlError> {
        let logic = TaskLogic::new(&config)?;
        let shape = *net.shape();
        if shape.input != logic.state_dim() || shape.actions != logic.actions().len() {
            return Err(RlError::Dimension {
                what: "policy network vs. configuration",
                expected: logic.state_dim(),
                got: shape.input,
            });
        }
        Ok(Self {
            scratch: SingleScratch::new(&shape),
            q: vec![0.0; shape.actions],
            input: vec![0.0; shape.input],
            net,
            logic,
            config,
        })
    }

    /// The configuration the network was trained with.
    pub fn config(&self) -> &RlConfig {
        &self.config
    }

    /// Q-values of the last decision.
    pub fn q_values(&self) -> &[f32] {
        &self.q
    }

    /// The greedy command for `obs` with the goal at `goal` (world frame).
    pub fn decide(&mut self, obs: &Observation, goal: [f64; 2]) -> Result<Decision, RlError> {
        let features = self.logic.observe(obs, goal, &mut self.input)?;
        let done = self.logic.judge(&features, obs.collided).terminal;
        self.net.q_single(&self.input, &mut self.scratch, &mut self.q);
        let mut action = 0;
        for (i, &v) in self.q.iter().enumerate() {
            if v > self.q[action] {
                action = i;
            }
        }
        let (linear, angular) = self.logic.actions().command(action)?;
        Ok(Decision {
            action,
            linear,
            angular,
            features,
            done,
        })
    }
}
