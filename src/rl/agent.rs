//! Agents by configuration: the baseline DQN, Pro-Dueling DQN and the two
//! ablations, all the same learner with a different head and replay.
//!
//! | `algorithm`   | head    | replay      | default reward |
//! |---------------|---------|-------------|----------------|
//! | `dqn`         | plain   | uniform     | `sparse`       |
//! | `pro_dueling` | dueling | prioritized | `paper`        |
//! | `dueling`     | dueling | uniform     | `paper`        |
//! | `per`         | plain   | prioritized | `paper`        |
//!
//! The baseline defaults to the sparse reward because the paper presents the
//! refined reward as one of Pro-Dueling's three changes to "the traditional
//! DQN" ("to solve the convergence difficulty problem caused by sparse
//! rewards"); `reward.kind: paper` gives the fair ablation. The ablations keep
//! the paper reward so that each differs from `pro_dueling` in one component.
//!
//! All randomness (network initialisation, exploration, replay sampling)
//! comes from one `ChaCha8Rng` owned by the agent and seeded from the config.

use super::learner::{argmax, boltzmann_pick, LearnStats, Learner, LearnerConfig, LossKind};
use super::network::{AdamConfig, Aggregation, Head, NetworkShape, QNetwork, SingleScratch};
use super::nstep::NStepQueue;
use super::replay::{Batch, Replay, ReplayConfig, Transition};
use super::reward::RewardKind;
use super::schedule::EpsilonSchedule;
use super::RlError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Which agent to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// Plain head, uniform replay (the paper's "traditional DQN").
    Dqn,
    /// Dueling head, prioritized replay (the paper's algorithm).
    ProDueling,
    /// Dueling head, uniform replay (ablation).
    Dueling,
    /// Plain head, prioritized replay (ablation).
    Per,
}

impl Algorithm {
    /// Whether the network has the dueling head.
    pub fn dueling(self) -> bool {
        matches!(self, Algorithm::ProDueling | Algorithm::Dueling)
    }

    /// Whether replay is prioritized.
    pub fn prioritized(self) -> bool {
        matches!(self, Algorithm::ProDueling | Algorithm::Per)
    }

    /// The reward used when the config does not name one.
    pub fn default_reward(self) -> RewardKind {
        match self {
            Algorithm::Dqn => RewardKind::Sparse,
            _ => RewardKind::Paper,
        }
    }

    /// Every algorithm, in the order the docs list them.
    pub const ALL: [Algorithm; 4] = [Algorithm::ProDueling, Algorithm::Dqn, Algorithm::Dueling, Algorithm::Per];

    /// The config name (`dqn`, `pro_dueling`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Algorithm::Dqn => "dqn",
            Algorithm::ProDueling => "pro_dueling",
            Algorithm::Dueling => "dueling",
            Algorithm::Per => "per",
        }
    }
}

/// The config name, as [`Algorithm::as_str`] writes it (`~algorithm`,
/// `--algorithm`); the error lists the names.
impl std::str::FromStr for Algorithm {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Algorithm::ALL.into_iter().find(|a| a.as_str() == s).ok_or_else(|| {
            let names: Vec<&str> = Algorithm::ALL.iter().map(|a| a.as_str()).collect();
            format!("'{}' is not one of {}", crate::input_file::clip(s, 40), names.join(", "))
        })
    }
}

/// Agent settings (`agent:` in `config/agent.yaml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AgentConfig {
    /// Agent variant (default: `pro_dueling`).
    pub algorithm: Algorithm,
    /// Seed of the agent's RNG (default: `1`).
    pub seed: u64,
    /// Hidden layer widths (default: `[128, 64]`, Fig. 4).
    pub hidden: [usize; 2],
    /// Dueling aggregation (default: `mean`, Wang et al.; `sum` = Eq. 4).
    pub aggregation: Aggregation,
    /// Optimizer (default: Adam, lr 1e-4 per Table II, PyTorch defaults otherwise).
    pub optimizer: AdamConfig,
    /// Loss on the TD error (default: `squared`, Eq. 1).
    pub loss: LossKind,
    /// Huber threshold when `loss: huber` (default: `1.0`).
    pub huber_delta: f64,
    /// Discount factor (default: `0.999`, Table II "attenuation factor").
    pub gamma: f64,
    /// Transitions per learning step (default: `128`, Table II).
    pub batch_size: usize,
    /// Learning starts once the buffer holds this many transitions
    /// (default: `128`, one batch).
    pub learning_starts: usize,
    /// One learning step every this many environment steps (default: `1`).
    pub learn_every: u64,
    /// Gradient steps (each on its own sampled batch) in every learning step
    /// (default: `1`; stable-baselines3 calls it `gradient_steps`). The
    /// target period, beta's annealing and `learn_steps` count gradient
    /// steps. The paper gives no value.
    pub gradient_steps: u32,
    /// Copy the online network into the target network every this many
    /// learning steps (default: `1000`, 2.5 full-length episodes; the paper
    /// gives no value). Measured in-process on the discrete world (200
    /// episodes, seeds 1-2) and a 5 m open-field task (seeds 1-3): 1000
    /// converged in every run, 200 in none, 500 with relapses; ROBOTIS uses
    /// 2000.
    pub target_update_every: u64,
    /// Target-network update weight: every `target_update_every` learning
    /// steps the target becomes `tau * online + (1 - tau) * target`
    /// (default: `1.0`, a hard copy as in Mnih et al. 2015; below 1 is
    /// Polyak averaging as in stable-baselines3's `tau`).
    pub target_tau: f64,
    /// Steps summed into each learning target (default: `1`, one-step
    /// Q-learning as in the paper): with `n > 1` a transition stores
    /// `r_t + gamma r_{t+1} + ... + gamma^(n-1) r_{t+n-1}` and bootstraps from
    /// `s_{t+n}` with `gamma^n` (Sutton 1988; Hessel et al. 2018 found n = 3
    /// best in Rainbow). Shorter at the end of an episode.
    pub n_step: usize,
    /// Where an n-step return stops before its `n` steps (default `never`;
    /// the paper has one-step returns): `exploratory` ends it before the
    /// first later action that is not the greedy one of the acting network,
    /// and bootstraps there (Watkins's Q(lambda), Sutton and Barto 2018,
    /// section 12.10), so that the targets are those of the greedy policy
    /// and not of the epsilon-greedy one.
    pub n_step_cut: NStepCut,
    /// Double-DQN targets (van Hasselt et al. 2016) (default: `false`; the
    /// paper has none).
    pub double_dqn: bool,
    /// Weight of the acting network's average (default `null`: the online
    /// network acts, as in the paper). When set, greedy actions (those of
    /// epsilon-greedy, of the greedy evaluations and of the kept model) come
    /// from an exponential moving average of the online network's
    /// parameters, `acting <- tau * online + (1 - tau) * acting` after every
    /// gradient step (Polyak and Juditsky 1992's averaging of the iterates),
    /// so that the policy follows the learning without its step-to-step
    /// noise. Learning itself is unchanged: the targets still come from the
    /// target network.
    pub act_average: Option<f64>,
    /// Weight of the evaluated network's average (default `null`: the
    /// online network is evaluated and kept). The same moving average as
    /// `act_average`, but only the greedy evaluations, the kept model and the
    /// model files use it; the online network still acts in training
    /// (Polyak-Ruppert averaging of the final iterate). Not with
    /// `act_average`.
    pub eval_average: Option<f64>,
    /// Replay buffer (uniform or prioritized by `algorithm`).
    pub replay: ReplayConfig,
    /// Epsilon-greedy schedule.
    pub exploration: EpsilonSchedule,
    /// Values that replace `n_step`, `target_update_every` and others once
    /// the training run has converged, or after its `from_goals`-th goal
    /// (default `null`: none, the paper's; `config/agent.yaml` sets 5-step
    /// returns and a 500-step target period after the first goal). README,
    /// "Where we differ from the paper".
    pub after_convergence: Option<AfterConvergence>,
}

/// `agent.n_step_cut`: where an n-step return may stop early.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NStepCut {
    /// Always `n` steps (shorter only at the episode's end).
    #[default]
    Never,
    /// Before the first later step whose action is not the greedy one.
    Exploratory,
}

/// `agent.after_convergence`: what changes once a training run has
/// converged, by the README's definition ([`has_converged`](super::has_converged):
/// 18 goals in some 20 episodes in a row), or after the run's
/// `from_goals`-th goal. The trainer switches at the start of the next
/// episode; a key left out keeps the value above.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AfterConvergence {
    /// `agent.n_step` from then on.
    pub n_step: Option<usize>,
    /// `agent.target_update_every` from then on.
    pub target_update_every: Option<u64>,
    /// `agent.optimizer.learning_rate` from then on (Adam's moments stay).
    pub learning_rate: Option<f64>,
    /// `agent.gradient_steps` from then on.
    pub gradient_steps: Option<u32>,
    /// Switch once this many training episodes in all have reached the
    /// goal, instead of at convergence (default `null`: at convergence).
    pub from_goals: Option<u32>,
    /// `agent.exploration.end` from then on: the schedule goes on decaying
    /// to this floor instead (a larger value raises epsilon to it).
    pub epsilon_end: Option<f64>,
    /// `agent.n_step_cut` from then on.
    pub n_step_cut: Option<NStepCut>,
    /// `agent.double_dqn` from then on.
    pub double_dqn: Option<bool>,
    /// `agent.exploration.temperature` from then on.
    pub temperature: Option<f64>,
}

impl Default for AgentConfig {
    fn default() -> Self {
        Self {
            algorithm: Algorithm::ProDueling,
            seed: 1,
            hidden: [128, 64],
            aggregation: Aggregation::Mean,
            optimizer: AdamConfig::default(),
            loss: LossKind::Squared,
            huber_delta: 1.0,
            gamma: 0.999,
            batch_size: 128,
            learning_starts: 128,
            learn_every: 1,
            gradient_steps: 1,
            target_update_every: 1000,
            target_tau: 1.0,
            n_step: 1,
            n_step_cut: NStepCut::Never,
            double_dqn: false,
            act_average: None,
            eval_average: None,
            replay: ReplayConfig::default(),
            exploration: EpsilonSchedule::default(),
            after_convergence: None,
        }
    }
}

impl AgentConfig {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), RlError> {
        if self.hidden.contains(&0) {
            return Err(RlError::config("agent.hidden", format!("{:?}", self.hidden), "widths must be > 0"));
        }
        if !(self.gamma.is_finite() && (0.0..=1.0).contains(&self.gamma)) {
            return Err(RlError::config("agent.gamma", self.gamma, "must be in [0, 1]"));
        }
        if self.batch_size == 0 {
            return Err(RlError::config("agent.batch_size", self.batch_size, "must be > 0"));
        }
        if self.learn_every == 0 {
            return Err(RlError::config("agent.learn_every", self.learn_every, "must be > 0"));
        }
        if !(1..=MAX_GRADIENT_STEPS).contains(&self.gradient_steps) {
            return Err(RlError::config(
                "agent.gradient_steps",
                self.gradient_steps,
                "must be in 1..=64 (MAX_GRADIENT_STEPS)",
            ));
        }
        if self.target_update_every == 0 {
            return Err(RlError::config(
                "agent.target_update_every",
                self.target_update_every,
                "must be > 0",
            ));
        }
        if !(self.target_tau.is_finite() && self.target_tau > 0.0 && self.target_tau <= 1.0) {
            return Err(RlError::config("agent.target_tau", self.target_tau, "must be in (0, 1]"));
        }
        for (key, v) in [("agent.act_average", self.act_average), ("agent.eval_average", self.eval_average)] {
            if let Some(t) = v.filter(|t| !(t.is_finite() && *t > 0.0 && *t <= 1.0)) {
                return Err(RlError::config(key, t, "must be in (0, 1] or null"));
            }
        }
        if self.act_average.is_some() && self.eval_average.is_some() {
            return Err(RlError::config("agent.eval_average", self.eval_average.unwrap_or_default(), "cannot go with agent.act_average (which already evaluates the average)"));
        }
        if !(1..=MAX_N_STEP).contains(&self.n_step) {
            return Err(RlError::config("agent.n_step", self.n_step, "must be in 1..=32 (MAX_N_STEP)"));
        }
        if !(self.huber_delta.is_finite() && self.huber_delta > 0.0) {
            return Err(RlError::config("agent.huber_delta", self.huber_delta, "must be > 0"));
        }
        let o = &self.optimizer;
        if !(o.learning_rate.is_finite() && o.learning_rate > 0.0) {
            return Err(RlError::config("agent.optimizer.learning_rate", o.learning_rate, "must be > 0"));
        }
        for (f, v) in [("agent.optimizer.beta1", o.beta1), ("agent.optimizer.beta2", o.beta2)] {
            if !(0.0..1.0).contains(&v) {
                return Err(RlError::config(f, v, "must be in [0, 1)"));
            }
        }
        if !(o.eps.is_finite() && o.eps > 0.0) {
            return Err(RlError::config("agent.optimizer.eps", o.eps, "must be > 0"));
        }
        if let Some(c) = o.max_grad_norm {
            if !(c.is_finite() && c > 0.0) {
                return Err(RlError::config("agent.optimizer.max_grad_norm", c, "must be > 0 or null"));
            }
        }
        if let Some(a) = &self.after_convergence {
            if a.n_step.is_some_and(|n| !(1..=MAX_N_STEP).contains(&n)) {
                return Err(RlError::config("agent.after_convergence.n_step", a.n_step.unwrap_or(0), "must be in 1..=32 (MAX_N_STEP)"));
            }
            if a.target_update_every == Some(0) {
                return Err(RlError::config("agent.after_convergence.target_update_every", 0, "must be > 0"));
            }
            if let Some(lr) = a.learning_rate.filter(|lr| !(lr.is_finite() && *lr > 0.0)) {
                return Err(RlError::config("agent.after_convergence.learning_rate", lr, "must be > 0"));
            }
            if let Some(g) = a.gradient_steps.filter(|g| !(1..=MAX_GRADIENT_STEPS).contains(g)) {
                return Err(RlError::config("agent.after_convergence.gradient_steps", g, "must be in 1..=64 (MAX_GRADIENT_STEPS)"));
            }
            if a.from_goals == Some(0) {
                return Err(RlError::config("agent.after_convergence.from_goals", 0, "must be > 0 or null"));
            }
            if let Some(e) = a.epsilon_end.filter(|e| !(0.0..=1.0).contains(e)) {
                return Err(RlError::config("agent.after_convergence.epsilon_end", e, "must be in [0, 1]"));
            }
            if let Some(t) = a.temperature.filter(|t| !(t.is_finite() && *t > 0.0)) {
                return Err(RlError::config("agent.after_convergence.temperature", t, "must be a number > 0"));
            }
        }
        self.replay.validate()?;
        self.exploration.validate()
    }

    /// The weight of the online network's moving average (`act_average` or
    /// `eval_average`), if one is kept.
    pub fn average_tau(&self) -> Option<f64> {
        self.act_average.or(self.eval_average)
    }

    /// The largest n-step horizon a transition of this configuration can
    /// have (`n_step`, or `after_convergence.n_step` if larger).
    pub fn max_n_step(&self) -> usize {
        let after = self.after_convergence.and_then(|a| a.n_step).unwrap_or(1);
        self.n_step.max(after).max(1)
    }

    /// The network shape for states of length `input` and `actions` actions.
    pub fn shape(&self, input: usize, actions: usize) -> NetworkShape {
        NetworkShape {
            input,
            hidden1: self.hidden[0],
            hidden2: self.hidden[1],
            actions,
            head: if self.algorithm.dueling() {
                Head::Dueling(self.aggregation)
            } else {
                Head::Plain
            },
        }
    }
}

/// Largest `agent.n_step`.
pub const MAX_N_STEP: usize = 32;

/// Largest `agent.gradient_steps`.
pub const MAX_GRADIENT_STEPS: u32 = 64;

/// Counters that define where an agent is in its training.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Counters {
    /// Transitions observed.
    pub env_steps: u64,
    /// Learning steps taken.
    pub learn_steps: u64,
    /// Episodes finished ([`Agent::end_episode`] calls).
    pub episodes: u64,
    /// Episodes and environment steps at the last restart of the epsilon
    /// schedule ([`Agent::restart_exploration`]); `None` before any.
    #[serde(default)]
    pub exploration_restart: Option<RestartPoint>,
}

/// Where the epsilon schedule last started again ([`Counters::exploration_restart`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct RestartPoint {
    pub episodes: u64,
    pub env_steps: u64,
}

/// A DQN-family agent: networks, optimizer, replay, RNG and counters.
#[derive(Debug, Clone)]
pub struct Agent {
    pub(crate) cfg: AgentConfig,
    pub(crate) learner: Learner,
    pub(crate) replay: Replay,
    batch: Batch,
    single: SingleScratch,
    q: Vec<f32>,
    /// Pending steps for n-step returns (`None` when `n_step` is 1).
    nstep: Option<NStepQueue>,
    pub(crate) rng: ChaCha8Rng,
    pub(crate) counters: Counters,
    /// An exploratory action being held (`exploration.hold_max`) and the
    /// steps it has left; cleared at every episode's end, so never part of
    /// a checkpoint.
    held: Option<(usize, u32)>,
    /// `false` turns holds off (the trainer's `exploration.hold_until_goals`).
    holds_allowed: bool,
    /// Whether [`Self::act`]'s last action was a random one (drawn, or a
    /// held draw) rather than the greedy one.
    last_random: bool,
    /// `exploration.mean_hold()`, computed once.
    mean_hold: f64,
    /// Whether `agent.after_convergence` applies (set by the trainer).
    switched: bool,
    /// Whether `exploration.late_end` applies (set by the trainer).
    late_floor: bool,
    /// The moving average of the online network (`agent.act_average` or
    /// `agent.eval_average`); `None` without either.
    pub(crate) average: Option<QNetwork>,
}

impl Agent {
    /// A fresh agent for states of length `input` and `actions` actions.
    pub fn new(cfg: AgentConfig, input: usize, actions: usize) -> Result<Self, RlError> {
        cfg.validate()?;
        if input == 0 {
            return Err(RlError::config("state dimension", input, "must be > 0"));
        }
        if actions == 0 || actions > 255 {
            return Err(RlError::config("number of actions", actions, "must be in 1..=255"));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let shape = cfg.shape(input, actions);
        let online = QNetwork::new(shape, &mut rng);
        Self::assemble(cfg, online, rng)
    }

    /// Builds the agent around an online network (used by `new` and by
    /// checkpoint loading, which then overwrites the state).
    pub(crate) fn assemble(cfg: AgentConfig, online: QNetwork, rng: ChaCha8Rng) -> Result<Self, RlError> {
        let shape = *online.shape();
        let average = cfg.average_tau().map(|_| online.clone());
        let lcfg = LearnerConfig {
            gamma: cfg.gamma,
            loss: cfg.loss,
            huber_delta: cfg.huber_delta,
            double_dqn: cfg.double_dqn,
            optimizer: cfg.optimizer.clone(),
        };
        Ok(Self {
            learner: Learner::new(lcfg, online, cfg.batch_size),
            replay: Replay::new(&cfg.replay, shape.input, cfg.algorithm.prioritized())?,
            batch: Batch::new(cfg.batch_size, shape.input),
            single: SingleScratch::new(&shape),
            q: vec![0.0; shape.actions],
            nstep: (cfg.n_step > 1).then(|| NStepQueue::new(cfg.n_step, shape.input)),
            rng,
            counters: Counters::default(),
            held: None,
            holds_allowed: true,
            late_floor: false,
            last_random: false,
            mean_hold: cfg.exploration.mean_hold(),
            switched: false,
            average,
            cfg,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &AgentConfig {
        &self.cfg
    }

    /// The network shape.
    pub fn shape(&self) -> &NetworkShape {
        self.learner.shape()
    }

    /// The online network.
    pub fn online(&self) -> &QNetwork {
        self.learner.online()
    }

    /// The target network.
    pub fn target(&self) -> &QNetwork {
        self.learner.target()
    }

    /// The network whose greedy actions the agent takes in training: the
    /// average with `agent.act_average`, else the online network.
    pub fn acting(&self) -> &QNetwork {
        if self.cfg.act_average.is_some() {
            self.evaluated()
        } else {
            &self.learner.online
        }
    }

    /// The network that the greedy evaluations drive and the model files
    /// hold: the average with `agent.act_average` or `agent.eval_average`,
    /// else the online network.
    pub fn evaluated(&self) -> &QNetwork {
        self.average.as_ref().unwrap_or(&self.learner.online)
    }

    /// Swaps `net` into the evaluated slot ([`Self::evaluated`]); swapping
    /// back restores the agent.
    pub(crate) fn swap_evaluated(&mut self, net: &mut QNetwork) {
        match self.average.as_mut() {
            Some(a) => std::mem::swap(a, net),
            None => std::mem::swap(&mut self.learner.online, net),
        }
    }

    /// The greedy action of [`Self::evaluated`] (first maximum on ties).
    pub fn greedy_evaluated(&mut self, state: &[f32]) -> Result<usize, RlError> {
        Ok(argmax(self.q_of(state, true)?))
    }

    /// The replay buffer.
    pub fn replay(&self) -> &Replay {
        &self.replay
    }

    /// Training counters.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// Current exploration rate.
    pub fn epsilon(&self) -> f64 {
        let c = &self.counters;
        let r = c.exploration_restart.unwrap_or_default();
        let end = match self.cfg.exploration.late_end.filter(|_| self.late_floor) {
            Some(late) => late,
            None => self.after().epsilon_end.unwrap_or(self.cfg.exploration.end),
        };
        self.cfg.exploration.epsilon_since_to(
            c.exploration_restart.is_some(),
            c.episodes - r.episodes,
            c.env_steps - r.env_steps,
            end,
        )
    }

    /// Starts the epsilon schedule again from `exploration.restart_epsilon`
    /// (the trainer calls it after `exploration.restart_after` episodes in a
    /// row without a goal).
    pub fn restart_exploration(&mut self) {
        self.counters.exploration_restart =
            Some(RestartPoint { episodes: self.counters.episodes, env_steps: self.counters.env_steps });
    }

    /// Allows or forbids holding exploratory actions from the next one on
    /// (`exploration.hold_max`; allowed unless said otherwise).
    pub fn allow_holds(&mut self, allowed: bool) {
        self.holds_allowed = allowed;
    }

    /// Puts epsilon's floor at `exploration.late_end` (when set) or back
    /// (the trainer's `exploration.late_end_from_goals`).
    pub fn use_late_floor(&mut self, late: bool) {
        self.late_floor = late;
    }

    /// Switches `agent.after_convergence` on or off. Call it between
    /// episodes: the n-step queue, empty then, is rebuilt for the new
    /// horizon; an unfinished episode's steps would be dropped.
    pub fn set_switched(&mut self, switched: bool) {
        if switched == self.switched {
            return;
        }
        self.switched = switched;
        let lr = self.after().learning_rate.unwrap_or(self.cfg.optimizer.learning_rate);
        self.learner.adam.set_learning_rate(lr);
        self.learner.set_double_dqn(self.after().double_dqn.unwrap_or(self.cfg.double_dqn));
        let n = self.n_step_now();
        if self.nstep.as_ref().map_or(1, |q| q.n) != n {
            let dim = self.shape().input;
            self.nstep = (n > 1).then(|| NStepQueue::new(n, dim));
        }
    }

    /// Whether `agent.after_convergence` applies now ([`Self::set_switched`]).
    #[cfg(test)]
    pub(crate) fn switched(&self) -> bool {
        self.switched
    }

    /// The `after_convergence` values in force (none before the switch).
    fn after(&self) -> AfterConvergence {
        self.cfg.after_convergence.filter(|_| self.switched).unwrap_or_default()
    }

    /// The n-step horizon in force.
    fn n_step_now(&self) -> usize {
        self.after().n_step.unwrap_or(self.cfg.n_step)
    }

    /// The target period in force.
    fn target_update_every_now(&self) -> u64 {
        self.after().target_update_every.unwrap_or(self.cfg.target_update_every)
    }

    /// Whether exploratory actions may be held now ([`Self::allow_holds`]).
    #[cfg(test)]
    pub(crate) fn holds_allowed(&self) -> bool {
        self.holds_allowed
    }

    /// A draw uniform in `[-half_width, half_width]` from the agent's RNG
    /// (checkpointed with it), for the trainer's randomized starts. It
    /// advances the RNG: the trainer calls it only when a spread is asked
    /// for, so that runs without one stay bit-identical.
    pub fn draw_symmetric(&mut self, half_width: f64) -> f64 {
        self.rng.gen_range(-half_width..=half_width)
    }

    /// Current importance-sampling exponent (prioritized replay).
    pub fn beta(&self) -> f64 {
        self.cfg.replay.beta(self.counters.learn_steps)
    }

    fn check_state(&self, state: &[f32]) -> Result<(), RlError> {
        let d = self.shape().input;
        if state.len() != d {
            return Err(RlError::Dimension {
                what: "state",
                expected: d,
                got: state.len(),
            });
        }
        Ok(())
    }

    /// Q-values of one state (a view valid until the next call).
    pub fn q_values(&mut self, state: &[f32]) -> Result<&[f32], RlError> {
        self.q_of(state, false)
    }

    /// Q-values of [`Self::evaluated`] (`evaluated`) or [`Self::acting`].
    fn q_of(&mut self, state: &[f32], evaluated: bool) -> Result<&[f32], RlError> {
        self.check_state(state)?;
        let net = match &self.average {
            Some(a) if evaluated || self.cfg.act_average.is_some() => a,
            _ => &self.learner.online,
        };
        net.q_single(state, &mut self.single, &mut self.q);
        Ok(&self.q)
    }

    /// The greedy action (first maximum on ties); no randomness.
    pub fn greedy(&mut self, state: &[f32]) -> Result<usize, RlError> {
        let q = self.q_values(state)?;
        Ok(argmax(q))
    }

    /// An epsilon-greedy action at the current epsilon.
    pub fn act(&mut self, state: &[f32]) -> Result<usize, RlError> {
        self.check_state(state)?;
        self.last_random = true;
        if let Some((a, left)) = self.held {
            self.held = (left > 1).then(|| (a, left - 1));
            return Ok(a);
        }
        let holds = self.holds_allowed && self.cfg.exploration.hold_max.is_some();
        let eps = if holds {
            self.cfg.exploration.start_probability_given(self.epsilon(), self.mean_hold)
        } else {
            self.epsilon()
        };
        if self.rng.gen::<f64>() < eps {
            let a = self.exploratory_action(state)?;
            if holds {
                let n = self.cfg.exploration.hold_steps(self.rng.gen::<f64>());
                self.held = (n > 1).then(|| (a, n - 1));
            }
            Ok(a)
        } else {
            self.last_random = false;
            self.greedy(state)
        }
    }

    /// An exploratory action: uniform, or drawn from the acting network's
    /// Boltzmann distribution at `exploration.temperature` (one draw of the
    /// RNG either way).
    fn exploratory_action(&mut self, state: &[f32]) -> Result<usize, RlError> {
        let Some(t) = self.after().temperature.or(self.cfg.exploration.temperature) else {
            return Ok(self.rng.gen_range(0..self.shape().actions));
        };
        let u = self.rng.gen::<f64>();
        Ok(boltzmann_pick(self.q_values(state)?, t, u))
    }

    /// Whether the last action of [`Self::act`] was random (an epsilon draw,
    /// or a step of a held one) rather than the greedy one. A random draw
    /// may still pick the greedy action.
    pub fn last_action_random(&self) -> bool {
        self.last_random
    }

    /// Stores a transition. `terminal` is true for goal and collision only; a
    /// timeout is a truncation and must be stored with `terminal = false` so
    /// that the target bootstraps from `next_state`. With `n_step > 1` the
    /// step waits until its n-step return is known (n steps later, or the
    /// episode's end: a terminal step or [`Self::end_episode`]).
    pub fn observe(
        &mut self,
        state: &[f32],
        action: usize,
        reward: f32,
        next_state: &[f32],
        terminal: bool,
    ) -> Result<(), RlError> {
        self.observe_uncounted(state, action, reward, next_state, terminal)?;
        self.counters.env_steps += 1;
        Ok(())
    }

    /// Ends a hindsight episode: stores its pending n-step transitions
    /// (bootstrapped, as at a timeout); no episode is counted
    /// ([`Self::end_episode`] does this and counts one).
    pub fn end_hindsight_episode(&mut self) -> Result<(), RlError> {
        match self.nstep.as_mut() {
            Some(q) => q.flush(&mut self.replay, self.cfg.gamma, false),
            None => Ok(()),
        }
    }

    /// Stores a transition as [`Self::observe`] does, but moves no counter:
    /// for the steps the environment did not make, those of a hindsight
    /// episode (`trainer.hindsight_until_goals`: the same steps with another
    /// goal), so that the exploration and learning schedules count real
    /// steps only. Store a whole hindsight episode between two real ones
    /// and end it with [`Self::end_hindsight_episode`].
    pub fn observe_uncounted(
        &mut self,
        state: &[f32],
        action: usize,
        reward: f32,
        next_state: &[f32],
        terminal: bool,
    ) -> Result<(), RlError> {
        if action >= self.shape().actions {
            return Err(RlError::Action {
                action,
                n_actions: self.shape().actions,
            });
        }
        if !reward.is_finite() {
            return Err(RlError::config("reward", reward, "must be finite"));
        }
        // Checked here, not only by the replay: the n-step queue copies the
        // states before the replay sees them.
        self.check_state(state)?;
        if next_state.len() != self.shape().input {
            return Err(RlError::Dimension {
                what: "next state",
                expected: self.shape().input,
                got: next_state.len(),
            });
        }
        let cut = self.after().n_step_cut.unwrap_or(self.cfg.n_step_cut) == NStepCut::Exploratory
            && self.nstep.as_ref().is_some_and(|q| q.len > 0)
            && self.greedy(state)? != action;
        match self.nstep.as_mut() {
            None => self.replay.push(&Transition::one_step(state, action, reward, next_state, terminal))?,
            Some(q) => {
                if cut {
                    q.cut(&mut self.replay, self.cfg.gamma, state)?;
                }
                q.push(state, action, reward, next_state);
                if terminal {
                    q.flush(&mut self.replay, self.cfg.gamma, true)?;
                } else if q.len == q.n {
                    q.emit_front(&mut self.replay, self.cfg.gamma, next_state, false)?;
                }
            }
        }
        Ok(())
    }

    /// Whether [`Self::learn`] would take a step now.
    pub fn ready_to_learn(&self) -> bool {
        self.replay.len() >= self.cfg.learning_starts.max(self.cfg.batch_size)
            && self.counters.env_steps % self.cfg.learn_every == 0
    }

    /// One learning step if the buffer holds `learning_starts` transitions
    /// and the step is due: `gradient_steps` times sample, update,
    /// priorities and (when due) the target copy. The stats are the mean
    /// over the gradient steps.
    pub fn learn(&mut self) -> Result<Option<LearnStats>, RlError> {
        if !self.ready_to_learn() {
            return Ok(None);
        }
        let n = self.after().gradient_steps.unwrap_or(self.cfg.gradient_steps);
        let (mut loss, mut grad_norm, mut mean_q) = (0.0f64, 0.0f64, 0.0f64);
        for _ in 0..n {
            let s = self.gradient_step()?;
            loss += s.loss as f64;
            grad_norm += s.grad_norm;
            mean_q += s.mean_q as f64;
        }
        let k = n as f64;
        Ok(Some(LearnStats {
            loss: (loss / k) as f32,
            grad_norm: grad_norm / k,
            mean_q: (mean_q / k) as f32,
        }))
    }

    /// One gradient step: sample a batch, update, write its priorities back
    /// and copy the target when due.
    fn gradient_step(&mut self) -> Result<LearnStats, RlError> {
        let beta = self.beta();
        self.replay.sample(beta, &mut self.rng, &mut self.batch);
        let stats = self.learner.step(&self.batch);
        self.counters.learn_steps += 1;
        if !stats.loss.is_finite() {
            return Err(RlError::Diverged {
                step: self.counters.learn_steps,
                loss: stats.loss,
            });
        }
        self.replay
            .update_priorities(&self.batch.indices, self.learner.td_abs())?;
        if let (Some(avg), Some(tau)) = (self.average.as_mut(), self.cfg.average_tau()) {
            avg.blend_towards(&self.learner.online, tau as f32);
        }
        if self.counters.learn_steps % self.target_update_every_now() == 0 {
            if self.cfg.target_tau >= 1.0 {
                self.learner.sync_target();
            } else {
                self.learner.soft_update_target(self.cfg.target_tau as f32);
            }
        }
        Ok(stats)
    }

    /// Marks the end of an episode: stores the n-step transitions still
    /// pending (a timeout: they bootstrap from the last state) and advances a
    /// per-episode epsilon schedule.
    pub fn end_episode(&mut self) -> Result<(), RlError> {
        self.end_hindsight_episode()?;
        self.counters.episodes += 1;
        self.held = None;
        Ok(())
    }

    /// Drops the steps of an episode that was given up (not finished, not
    /// counted), so that none of them is joined to the next episode's.
    pub fn abandon_episode(&mut self) {
        if let Some(q) = self.nstep.as_mut() {
            q.clear();
        }
        self.held = None;
    }
}

#[cfg(test)]
mod tests;
