//! `train_node`: the learner on ROS. Trains one algorithm on one task of
//! `config/tasks.yaml` against a simulator reached only through topics and
//! services ([`RosEnv`]), writes a run directory (resolved configuration,
//! `episodes.csv`, checkpoints, the model, the greedy path, plots,
//! `summary.json`) and resumes a killed run from its last checkpoint.
//!
//! Order of writes after each episode: the CSV row (flushed), then the
//! checkpoint (atomic rename). A kill between the two leaves one row more than
//! the checkpoint holds; `resume:=true` cuts it, and the episode runs again.

use super::env_client::{ResetMethod, RosEnv, RosEnvConfig};
use crate::model::{self, TaskSpec};
use crate::rl::{Algorithm, EnvError, RewardKind, RlConfig, RlError};
use crate::train::{self, Console, Overrides, RunPlan, TrainingRun};
use anyhow::{anyhow, Context};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// `~` parameters of `train_node`. Empty strings mean "the default".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TrainNodeParams {
    /// Task name in the task file (default: `mixed1`, the paper's mixed
    /// obstacles environment (1)).
    pub task: String,
    /// Task file (default: `<package>/config/tasks.yaml`).
    pub tasks_file: String,
    /// Learner configuration (default: `<package>/config/agent.yaml`).
    pub config: String,
    /// Overrides `agent.algorithm`: `pro_dueling`, `dqn`, `dueling`, `per`
    /// (default: empty = the configuration's).
    pub algorithm: String,
    /// Overrides `reward.kind`: `paper` or `sparse` (default: empty = the
    /// configuration's, which by default is `paper` for the dueling/PER
    /// variants and `sparse` for `dqn`).
    pub reward: String,
    /// Overrides `agent.seed` (default: negative = the configuration's).
    pub seed: i64,
    /// Episodes to train, counting those before a resume (default: 0 = the
    /// task's, as in the paper: 200 / 400 / 500 / 500).
    pub episodes: u32,
    /// Run directory (default: `<package>/runs/<task>_<algorithm>_seed<seed>`).
    pub run_dir: String,
    /// Continue the run in `run_dir` from its checkpoint (default: `false`).
    /// Without it an existing run directory with episodes is an error.
    pub resume: bool,
    /// Start a fresh run in `run_dir` even when it holds a run with episodes
    /// or files that are not a run (default: `false`: both are errors).
    pub overwrite: bool,
    /// Robot description, for the footprint radius used by the report
    /// (default: `<package>/urdf/pro_dueling_burger.urdf`).
    pub robot: String,
    /// Also write where each training episode ended and how long after its
    /// last random action, as CSV, to this file, at the end and at a stop
    /// (default: empty = no file; `pd_train_sim train --episode-ends`).
    pub episode_ends: String,
    /// Drive the trained model greedily once at the end (default: `true`).
    pub evaluate: bool,
    /// Write `summary.json` and PNG plots at the end (default: `true`).
    pub plots: bool,
    /// The environment client (default: see [`RosEnvConfig`]).
    pub env: RosEnvConfig,
    /// Package root (default: found at run time, see `model::package_root`).
    pub package_root: String,
}

impl Default for TrainNodeParams {
    fn default() -> Self {
        Self {
            task: "mixed1".into(),
            tasks_file: String::new(),
            config: String::new(),
            algorithm: String::new(),
            reward: String::new(),
            seed: -1,
            episodes: 0,
            run_dir: String::new(),
            resume: false,
            overwrite: false,
            robot: String::new(),
            episode_ends: String::new(),
            evaluate: true,
            plots: true,
            env: RosEnvConfig::default(),
            package_root: String::new(),
        }
    }
}

impl TrainNodeParams {
    /// `~package_root`, else found at run time ([`model::package_root`]).
    fn package_root(&self) -> anyhow::Result<PathBuf> {
        model::package_root_or(&self.package_root).context("parameter ~package_root")
    }
}

/// `value` as a path, or `default` under the package root when empty.
fn or_default(root: &Path, value: &str, default: &str) -> PathBuf {
    if value.is_empty() {
        root.join(default)
    } else {
        PathBuf::from(value)
    }
}

/// Builds the learner configuration from the file and the overrides.
pub fn resolve_config(params: &TrainNodeParams, root: &Path, task: &TaskSpec) -> anyhow::Result<(RlConfig, u32)> {
    let path = or_default(root, &params.config, "config/agent.yaml");
    let over = Overrides {
        algorithm: match params.algorithm.as_str() {
            "" => None,
            a => Some(a.parse::<Algorithm>().map_err(|e| anyhow!("parameter ~algorithm: {e}"))?),
        },
        reward: match params.reward.as_str() {
            "" => None,
            r => Some(r.parse::<RewardKind>().map_err(|e| anyhow!("parameter ~reward: {e}"))?),
        },
        seed: u64::try_from(params.seed).ok(),
        episodes: Some(params.episodes).filter(|&e| e > 0),
    };
    train::resolve_config(&path, &over, task)
}

/// Lines to rosout; stops when ROS shuts down.
struct Rosout;

impl Console for Rosout {
    fn info(&mut self, line: &str) {
        rosrust::ros_info!("{line}");
    }

    fn warn(&mut self, line: &str) {
        rosrust::ros_warn!("{line}");
    }

    fn stop_requested(&mut self) -> bool {
        !rosrust::is_ok()
    }
}

fn unknown_keys(value: &serde_json::Value) -> Vec<String> {
    let known = match serde_json::to_value(TrainNodeParams::default()) {
        Ok(serde_json::Value::Object(m)) => m.keys().cloned().collect::<Vec<_>>(),
        _ => Vec::new(),
    };
    match value {
        serde_json::Value::Object(m) => m.keys().filter(|k| !known.contains(k)).cloned().collect(),
        _ => Vec::new(),
    }
}

/// Reads the parameters, trains, reports. Errors name the file or parameter.
pub fn run() -> anyhow::Result<()> {
    super::loopback::loopback_unless_configured();
    rosrust::try_init("train_node").map_err(|e| {
        let master = std::env::var("ROS_MASTER_URI").unwrap_or_else(|_| "http://localhost:11311/".into());
        anyhow!("cannot connect to the ROS master at {master}: {e}")
    })?;
    super::logger::install();
    let raw = match super::params::private_params() {
        serde_json::Value::Null => serde_json::json!({}),
        v => v,
    };
    for key in unknown_keys(&raw) {
        rosrust::ros_warn!("train_node: unknown parameter ~{} ignored", key);
    }
    let params: TrainNodeParams =
        serde_json::from_value(raw).map_err(|e| anyhow!("parameters of train_node (~): {e}"))?;
    let root = params.package_root()?;
    let tasks_path = or_default(&root, &params.tasks_file, "config/tasks.yaml");
    let tasks = model::load_tasks(&tasks_path)?;
    let spec = model::find_task(&tasks, &params.task)
        .ok_or_else(|| {
            let names: Vec<&str> = tasks.iter().map(|t| t.name.as_str()).collect();
            anyhow!("parameter ~task: no task '{}' in {} (tasks: {})", params.task, tasks_path.display(), names.join(", "))
        })?
        .clone();
    let (cfg, episodes) = resolve_config(&params, &root, &spec)?;
    let run_dir = if params.run_dir.is_empty() {
        train::default_run_dir(&root, &spec.name, cfg.agent.algorithm.as_str(), cfg.agent.seed)
    } else {
        PathBuf::from(&params.run_dir)
    };
    let console = &mut Rosout;
    let plan = RunPlan {
        robot: or_default(&root, &params.robot, "urdf/pro_dueling_burger.urdf"),
        root,
        task: spec.clone(),
        config: cfg,
        episodes,
        run_dir: run_dir.clone(),
        resume: params.resume,
        overwrite: params.overwrite,
        checkpoints: true,
        hint: "pass resume:=true to continue a run, overwrite:=true to start again in it, or another run_dir".into(),
    };
    let mut run = TrainingRun::open(plan, &params.env, console)?;

    let mut env_cfg = params.env.clone();
    if spec.is_dynamic() && env_cfg.reset == ResetMethod::SetModelState {
        // Moving obstacles restart with each episode (as pd_train_sim's
        // SimEnv does), which a teleport alone would not do.
        env_cfg.reset = ResetMethod::ResetWorld;
        rosrust::ros_info!("train_node: task {} has moving obstacles: episodes start with gazebo/reset_world", spec.name);
    }
    let mut env = RosEnv::new(env_cfg)?;
    env.wait_for_simulator()?;
    rosrust::ros_info!(
        "train_node: {} on task {} ({} episodes, seed {}) -> {}",
        run.trainer().config().agent.algorithm.as_str(),
        spec.name,
        episodes,
        run.trainer().config().agent.seed,
        run_dir.display()
    );

    let stop = AtomicBool::new(false);
    loop {
        match run.train(&mut env, episodes, &stop, console) {
            Ok(end) if end.stopped => {
                rosrust::ros_warn!(
                    "train_node: stopped after {} episodes; resume:=true continues from the checkpoint",
                    run.trainer().episodes_done()
                );
                return write_episode_ends(&run, &params);
            }
            Ok(_) => break,
            // Ctrl-C during an episode (or a service call): the episode in
            // progress is dropped, as at any other stop.
            Err(RlError::Env(_)) if !rosrust::is_ok() => {
                rosrust::ros_warn!(
                    "train_node: stopped after {} episodes; resume:=true continues from the checkpoint",
                    run.trainer().episodes_done()
                );
                return write_episode_ends(&run, &params);
            }
            Err(RlError::Env(e)) => {
                // The simulator died or stalled mid-episode: that episode is
                // not recorded; wait for the simulator and run it again.
                rosrust::ros_err!(
                    "train_node: episode {} lost: {}; waiting for the simulator",
                    run.trainer().episodes_done() + 1,
                    e
                );
                wait_for_simulator_forever(&env)?;
            }
            Err(e) => return Err(e.into()),
        }
    }
    run.keep_models(console)?;
    if params.evaluate {
        run.greedy_run(&mut env, console)?;
    }
    write_episode_ends(&run, &params)?;
    // The last thing train_node says: what a user reads without opening a file.
    run.finish(params.plots, console)
}

/// `~episode_ends`, when given ([`TrainingRun::write_episode_ends`]).
fn write_episode_ends(run: &TrainingRun, params: &TrainNodeParams) -> anyhow::Result<()> {
    match params.episode_ends.as_str() {
        "" => Ok(()),
        path => run.write_episode_ends(Path::new(path)).context("parameter ~episode_ends"),
    }
}

fn wait_for_simulator_forever(env: &RosEnv) -> anyhow::Result<()> {
    loop {
        match env.wait_for_simulator() {
            Ok(()) => return Ok(()),
            Err(EnvError::Timeout { .. }) if rosrust::is_ok() => continue,
            Err(e) => return Err(e.into()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> &'static Path {
        Path::new(env!("CARGO_MANIFEST_DIR"))
    }

    fn spec(episodes: u32) -> TaskSpec {
        let tasks = model::load_tasks(&root().join("config/tasks.yaml")).unwrap();
        let mut t = model::find_task(&tasks, "mixed1").unwrap().clone();
        t.episodes = episodes;
        t
    }

    #[test]
    fn overrides_apply_and_bad_values_name_the_parameter() {
        let mut p = TrainNodeParams { algorithm: "dqn".into(), seed: 5, ..Default::default() };
        let (cfg, episodes) = resolve_config(&p, root(), &spec(500)).unwrap();
        assert_eq!(cfg.agent.algorithm, Algorithm::Dqn);
        assert_eq!(cfg.agent.seed, 5);
        assert_eq!(episodes, 500);
        assert_eq!(cfg.reward_kind(), RewardKind::Sparse);
        p.reward = "paper".into();
        p.episodes = 7;
        let (cfg, episodes) = resolve_config(&p, root(), &spec(500)).unwrap();
        assert_eq!(cfg.reward_kind(), RewardKind::Paper);
        assert_eq!(episodes, 7);
        p.algorithm = "ddqn".into();
        let e = resolve_config(&p, root(), &spec(500)).unwrap_err().to_string();
        assert!(e.contains("~algorithm") && e.contains("ddqn"), "{e}");
        p.algorithm.clear();
        p.episodes = 0;
        let e = resolve_config(&p, root(), &spec(0)).unwrap_err().to_string();
        assert!(e.contains("~episodes"), "{e}");
        p.config = "/nonexistent/agent.yaml".into();
        let e = resolve_config(&p, root(), &spec(10)).unwrap_err().to_string();
        assert!(e.contains("/nonexistent/agent.yaml"), "{e}");
    }

    #[test]
    fn unknown_parameters_are_reported() {
        let v = serde_json::json!({"task": "discrete", "episods": 3});
        assert_eq!(unknown_keys(&v), vec!["episods".to_string()]);
    }
}
