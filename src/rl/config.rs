//! The learner's configuration file (`config/agent.yaml`): agent, state,
//! reward, actions and trainer sections, each a `Default` struct.

use super::action::ActionConfig;
use super::agent::{Agent, AgentConfig};
use super::reward::{RewardConfig, RewardKind};
use super::state::StateConfig;
use super::RlError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Everything the learner reads from `config/agent.yaml`. Missing sections
/// and fields take their documented defaults; unknown fields are errors (a
/// typo must not silently fall back to a default).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RlConfig {
    pub agent: AgentConfig,
    pub state: StateConfig,
    pub reward: RewardConfig,
    pub actions: ActionConfig,
    pub trainer: TrainerConfig,
}

impl RlConfig {
    /// Parses and validates YAML; `source` names the file in errors. A
    /// `reward.kind` left open (`null`) stays open, so an algorithm chosen
    /// after loading (a launch argument) still picks its own reward; call
    /// [`Self::resolved`] once every override is in.
    pub fn from_yaml_str(text: &str, source: &Path) -> Result<Self, RlError> {
        let cfg: RlConfig = serde_yaml_ng::from_str(text).map_err(|e| RlError::ConfigParse {
            path: source.to_path_buf(),
            message: crate::input_file::parse_error(&e.to_string()),
        })?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Reads, resolves and validates a YAML file.
    pub fn load(path: &Path) -> Result<Self, RlError> {
        let text = crate::input_file::read_text(path, crate::input_file::Kind::Yaml).map_err(|source| RlError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_yaml_str(&text, path)
    }

    /// The YAML text of this configuration (what a run directory saves).
    pub fn to_yaml(&self) -> Result<String, RlError> {
        serde_yaml_ng::to_string(self).map_err(|e| RlError::ConfigParse {
            path: "<resolved config>".into(),
            message: e.to_string(),
        })
    }

    /// Fills the values that depend on others (the reward kind from the
    /// algorithm), so the saved config states what actually ran.
    pub fn resolved(mut self) -> Self {
        self.reward.kind = Some(self.reward_kind());
        self
    }

    /// The reward the agent is trained with.
    pub fn reward_kind(&self) -> RewardKind {
        self.reward
            .resolved_kind(self.agent.algorithm.default_reward())
    }

    /// Checks every section.
    pub fn validate(&self) -> Result<(), RlError> {
        self.agent.validate()?;
        self.state.validate()?;
        self.reward.validate()?;
        self.actions.validate()?;
        let shaped = self.reward.shaping != super::reward::Shaping::None;
        if let Some(n) = self.trainer.hindsight_until_goals.filter(|_| shaped) {
            return Err(RlError::config(
                "trainer.hindsight_until_goals",
                n,
                "cannot go with reward.shaping (its potential is the task goal's, not a hindsight goal's)",
            ));
        }
        self.trainer.validate()
    }

    /// A fresh agent sized for this state and action space.
    pub fn build_agent(&self) -> Result<Agent, RlError> {
        Agent::new(self.agent.clone(), self.state.dim(), self.actions.len())
    }
}

/// Trainer settings (`trainer:` in `config/agent.yaml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainerConfig {
    /// Steps per episode before a timeout (default: `400`, Table II). The
    /// trainer uses [`Task::max_steps`](super::Task::max_steps); build the task from this value.
    pub max_steps: u32,
    /// Write a checkpoint after every this many episodes (default: `1`, so a
    /// killed run loses no finished episode; a checkpoint with a full replay
    /// buffer is about 1.4 MB and takes a few ms, small next to an episode).
    pub checkpoint_every: u32,
    /// Run the greedy policy on the task every this many episodes and at the
    /// end of the run (0: never). The network of the best of these runs
    /// (a goal, then the fewest steps) is kept as [`Trainer::best`](super::Trainer::best): the
    /// greedy policy of a DQN changes from one episode to the next and the
    /// last network is often not the one that drives best. Default `10`.
    pub eval_every: u32,
    /// Greedy runs per evaluation (default `3`): each starts after a reset,
    /// so it sees other laser noise, and a network counts as reaching the
    /// goal only if every run does. One run alone selects networks that got
    /// lucky with the noise once.
    pub eval_runs: u32,
    /// A later evaluation in which every run reached the goal replaces the
    /// kept network when its mean steps are below the fewest of any earlier
    /// one times `1 + keep_within` (default `0`: only fewer steps replace
    /// it, a tie keeping the earlier network). Meant against the winner's
    /// curse of taking the fewest steps of some 40 noisy 3-run evaluations;
    /// measured with `0.05` (README, "What we measured on the way": the
    /// `final+keep_within0.05` row), it kept networks that reached the goal
    /// about as often and drove longer, so the default stays 0.
    pub keep_within: f64,
    /// Training episodes start with the task's yaw plus a draw, uniform in
    /// `[-start_yaw_spread, start_yaw_spread]` radians, from the agent's
    /// seeded RNG (default `0`: the task's yaw, no draw, the paper's fixed
    /// start). Greedy evaluations always start at the task's pose. Not in the
    /// paper: exploring starts, tried against the heading-reward trap
    /// (README, "What the trap is"); measured as the `start_yaw` rows, they
    /// delayed first goals instead.
    pub start_yaw_spread: f64,
    /// Draw start headings ([`Self::start_yaw_spread`]) only until this many
    /// training episodes have reached the goal (default `null`: for the
    /// whole run), so that the rest of the run starts where the task does.
    pub start_yaw_until_goals: Option<u32>,
    /// Hindsight relabelling (Andrychowicz et al. 2017, HER, the "final"
    /// strategy): until this many training episodes have reached the goal,
    /// each training episode that did not is stored a second time as if the
    /// goal had been where it ended (a timeout: its last position; a
    /// collision: where it was [`HINDSIGHT_COLLISION_BACK`] steps before),
    /// with Eq. 5 computed for that goal and cut at its first step within
    /// `c_d` of it (default `null`: never, the paper's). Against the
    /// heading-reward trap before the first goal (README, "What the trap
    /// is"): the buffer holds goal rewards before the task's goal is found.
    /// Not with `reward.shaping: geodesic` (its potential is the task goal's).
    pub hindsight_until_goals: Option<u32>,
    /// Relabel ([`Self::hindsight_until_goals`]) only once this many
    /// training episodes in a row have missed the goal (default `0`: from
    /// the first episode on). A rescue for runs caught in the trap that
    /// leaves runs which find the goal sooner as they are.
    pub hindsight_after_misses: u32,
    /// Relabel ([`Self::hindsight_until_goals`]) also once this many
    /// training episodes in a row since the last goal have ended by timeout,
    /// even before [`Self::hindsight_after_misses`] misses (default `null`:
    /// misses only). A timeout is the trap's signature, a network that
    /// wanders without touching anything; a run still searching collides
    /// now and then, breaks the streak and keeps the later rescue.
    pub hindsight_after_timeouts: Option<u32>,
    /// Store a training episode's last transition at a timeout as terminal,
    /// so that its target does not bootstrap (default `false`: a timeout is
    /// a truncation, Pardo et al. 2018, and bootstraps, as in ROBOTIS'
    /// turtlebot3_machine_learning, which stores the step before it sets
    /// `done` at the limit). Not in the paper; tried against the
    /// heading-reward trap, whose value `C / (1 - gamma)` comes from
    /// bootstrapping past the step limit.
    pub timeout_terminal: bool,
}

/// Steps back from a collision to the goal of its hindsight episode
/// ([`TrainerConfig::hindsight_until_goals`]): 10 control steps, 0.3 m at
/// 0.15 m/s, so the relabelled episode ends clear of what it hit.
pub const HINDSIGHT_COLLISION_BACK: usize = 10;

impl Default for TrainerConfig {
    fn default() -> Self {
        Self {
            max_steps: 400,
            checkpoint_every: 1,
            eval_every: 10,
            eval_runs: 3,
            keep_within: 0.0,
            start_yaw_spread: 0.0,
            start_yaw_until_goals: None,
            hindsight_until_goals: None,
            hindsight_after_misses: 0,
            hindsight_after_timeouts: None,
            timeout_terminal: false,
        }
    }
}

impl TrainerConfig {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), RlError> {
        if self.max_steps == 0 {
            return Err(RlError::config("trainer.max_steps", self.max_steps, "must be > 0"));
        }
        if self.eval_runs == 0 {
            return Err(RlError::config("trainer.eval_runs", self.eval_runs, "must be > 0"));
        }
        if !(self.keep_within.is_finite() && self.keep_within >= 0.0) {
            return Err(RlError::config("trainer.keep_within", self.keep_within, "must be a number >= 0"));
        }
        if !(self.start_yaw_spread.is_finite() && (0.0..=std::f64::consts::PI).contains(&self.start_yaw_spread)) {
            return Err(RlError::config(
                "trainer.start_yaw_spread",
                self.start_yaw_spread,
                "must be a number of radians in [0, pi]",
            ));
        }
        if self.hindsight_after_timeouts == Some(0) {
            return Err(RlError::config(
                "trainer.hindsight_after_timeouts",
                0,
                "must be > 0 (null: the rescue waits for hindsight_after_misses misses only)",
            ));
        }
        if self.checkpoint_every == 0 {
            return Err(RlError::config(
                "trainer.checkpoint_every",
                self.checkpoint_every,
                "must be > 0",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::agent::Algorithm;

    #[test]
    fn paper_config_parses_to_defaults() {
        let text = include_str!("../../config/agent_paper.yaml");
        let cfg = RlConfig::from_yaml_str(text, Path::new("config/agent_paper.yaml")).unwrap();
        assert_eq!(cfg, RlConfig::default());
        assert_eq!(cfg.reward_kind(), RewardKind::Paper);
        assert_eq!(cfg.resolved().reward.kind, Some(RewardKind::Paper));
    }

    /// The shipped configuration is the paper's plus exactly the ten
    /// changes the README lists under "Where we differ from the paper" (the
    /// hindsight rescue's row names both of its triggers); it is the
    /// screening row `final+hindsight_after_timeouts20`, and without the
    /// streak trigger it is the ablation row `final` and the screening row
    /// session 23 chose it as
    /// (`final+hold50_until20+late_eps0.02_from20+restart10_from20`).
    #[test]
    fn shipped_config_is_the_paper_plus_ten_named_changes() {
        use crate::rl::schedule::DecayUnit;
        let text = include_str!("../../config/agent.yaml");
        let cfg = RlConfig::from_yaml_str(text, Path::new("config/agent.yaml")).unwrap();
        let mut want = RlConfig::default();
        want.agent.gamma = 0.99;
        want.agent.exploration.unit = DecayUnit::Step;
        want.agent.exploration.decay = 0.999;
        want.agent.exploration.hold_max = Some(50);
        want.agent.exploration.hold_until_goals = Some(20);
        want.agent.exploration.late_end = Some(0.02);
        want.agent.exploration.late_end_from_goals = Some(20);
        want.agent.exploration.restart_after = Some(10);
        want.agent.exploration.restart_epsilon = 0.5;
        want.agent.exploration.restart_from_goals = Some(20);
        want.agent.n_step = 3;
        want.agent.replay.capacity = 100_000;
        want.reward.goal = 1000.0;
        want.agent.after_convergence =
            Some(crate::rl::AfterConvergence {
                n_step: Some(5),
                target_update_every: Some(500),
                from_goals: Some(1),
                ..Default::default()
            });
        want.trainer.hindsight_until_goals = Some(1);
        want.trainer.hindsight_after_misses = 100;
        want.trainer.hindsight_after_timeouts = Some(20);
        assert_eq!(cfg, want);
        let row = RlConfig::from_yaml_str(
            include_str!("../../config/ablation/screening/final+hindsight_after_timeouts20.yaml"),
            Path::new("final+hindsight_after_timeouts20.yaml"),
        )
        .unwrap();
        assert_eq!(row, want);
        // Session 23's file, which the ablation and the screening row it was
        // chosen as measured: the shipped one without session 27's streak rule.
        let mut session23 = want.clone();
        session23.trainer.hindsight_after_timeouts = None;
        let row = RlConfig::from_yaml_str(include_str!("../../config/ablation/final.yaml"), Path::new("final.yaml")).unwrap();
        assert_eq!(row, session23);
        let row = RlConfig::from_yaml_str(
            include_str!("../../config/ablation/screening/final+hold50_until20+late_eps0.02_from20+restart10_from20.yaml"),
            Path::new("final+hold50_until20+late_eps0.02_from20+restart10_from20.yaml"),
        )
        .unwrap();
        assert_eq!(row, session23);
        let paper = RlConfig::from_yaml_str(include_str!("../../config/ablation/paper.yaml"), Path::new("paper.yaml")).unwrap();
        assert_eq!(paper, RlConfig::default());
    }

    /// Every row kept in config/ablation (the ablation's and the screening
    /// runs the README reports, rerun by scripts/ablation.sh) still loads:
    /// no key renamed or removed since it was measured.
    #[test]
    fn every_ablation_and_screening_row_loads() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("config/ablation");
        let mut files = Vec::new();
        for dir in [root.clone(), root.join("screening")] {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.extension().is_some_and(|e| e == "yaml") {
                    files.push(path);
                }
            }
        }
        assert!(files.len() >= 20, "only {} rows found under {}", files.len(), root.display());
        for f in &files {
            let cfg = RlConfig::load(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            // Each row but `paper` changes something.
            if !f.ends_with("paper.yaml") {
                assert_ne!(cfg, RlConfig::default(), "{} changes nothing", f.display());
            }
        }
    }

    /// The key paths of a YAML mapping's leaves (`reward.goal`, ...).
    fn leaf_keys(v: &serde_yaml_ng::Value, prefix: &str, out: &mut Vec<String>) {
        let serde_yaml_ng::Value::Mapping(m) = v else {
            out.push(prefix.to_string());
            return;
        };
        for (k, v) in m {
            let k = k.as_str().unwrap_or("?");
            leaf_keys(v, &if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") }, out);
        }
    }

    /// A `final+X` screening row is the shipped configuration of its session
    /// plus X. Keys left out take the paper's defaults, so a row that forgets
    /// one measures something else than its name says: rows of sessions 19-22
    /// left out `reward.goal` and ran with r_goal 200. Each row must set the
    /// keys of `final.yaml` that every shipped configuration since session 12
    /// has set (the rescue and `after_convergence` came later, and older rows
    /// were written before them); it may give them other values.
    #[test]
    fn final_plus_rows_set_the_shipped_keys() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("config/ablation");
        let yaml = |p: &Path| -> serde_yaml_ng::Value {
            serde_yaml_ng::from_str(&std::fs::read_to_string(p).unwrap()).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        };
        let always = ["agent.gamma", "agent.n_step", "agent.replay.capacity", "agent.exploration.unit", "reward.goal"];
        let mut shipped = Vec::new();
        leaf_keys(&yaml(&root.join("final.yaml")), "", &mut shipped);
        assert!(always.iter().all(|k| shipped.iter().any(|s| s == k)), "final.yaml has {shipped:?}");
        let mut rows = 0;
        for entry in std::fs::read_dir(root.join("screening")).unwrap() {
            let path = entry.unwrap().path();
            if !path.file_name().unwrap().to_string_lossy().starts_with("final+") {
                continue;
            }
            let mut have = Vec::new();
            leaf_keys(&yaml(&path), "", &mut have);
            let missing: Vec<&&str> = always.iter().filter(|k| !have.iter().any(|h| h == *k)).collect();
            assert!(missing.is_empty(), "{} leaves out {missing:?}, which final.yaml sets", path.display());
            rows += 1;
        }
        assert!(rows >= 20, "only {rows} final+ rows");
    }

    #[test]
    fn reward_default_follows_algorithm() {
        let dqn = RlConfig::from_yaml_str("agent: {algorithm: dqn}", Path::new("x.yaml")).unwrap();
        assert_eq!(dqn.agent.algorithm, Algorithm::Dqn);
        assert_eq!(dqn.reward_kind(), RewardKind::Sparse);
        assert_eq!(dqn.resolved().reward.kind, Some(RewardKind::Sparse));
        // The algorithm may be chosen after loading; the open reward follows.
        let mut later = RlConfig::from_yaml_str("agent: {algorithm: pro_dueling}", Path::new("x.yaml")).unwrap();
        later.agent.algorithm = Algorithm::Dqn;
        assert_eq!(later.resolved().reward_kind(), RewardKind::Sparse);
        let fair = RlConfig::from_yaml_str("agent: {algorithm: dqn}\nreward: {kind: paper}", Path::new("x.yaml")).unwrap();
        assert_eq!(fair.reward_kind(), RewardKind::Paper);
    }

    #[test]
    fn errors_name_the_problem() {
        let typo = RlConfig::from_yaml_str("agent: {gama: 0.9}", Path::new("bad.yaml"));
        match typo {
            Err(RlError::ConfigParse { path, message }) => {
                assert_eq!(path, Path::new("bad.yaml"));
                assert!(message.contains("gama"), "{message}");
            }
            other => panic!("{other:?}"),
        }
        let range = RlConfig::from_yaml_str("agent: {gamma: 2.0}", Path::new("bad.yaml"));
        assert!(matches!(range, Err(RlError::Config { field, .. }) if field == "agent.gamma"));
    }

    #[test]
    fn yaml_round_trip_is_exact() {
        let mut cfg = RlConfig::default().resolved();
        cfg.agent.optimizer.learning_rate = 0.1 + 0.2; // needs 17 digits
        let back = RlConfig::from_yaml_str(&cfg.to_yaml().unwrap(), Path::new("x")).unwrap();
        assert_eq!(back, cfg);
    }
}
