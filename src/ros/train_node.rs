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
use crate::model::{self, ModelSearchPath, TaskSpec};
use crate::report::{self, RunDir, WorldMap2d};
use crate::rl::{self, Algorithm, EnvError, RewardKind, RlConfig, RlError, Task, Trainer};
use anyhow::{anyhow, bail, Context};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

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

/// What the run directory's `config.yaml` holds: every value the run used.
#[derive(Debug, Clone, Serialize)]
pub struct ResolvedRun {
    pub world: String,
    pub algorithm: String,
    pub seed: u64,
    pub episodes: u32,
    pub task: TaskSpec,
    pub rl: RlConfig,
    pub env: RosEnvConfig,
}

/// Builds the learner configuration from the file and the overrides.
pub fn resolve_config(params: &TrainNodeParams, root: &Path, task: &TaskSpec) -> anyhow::Result<(RlConfig, u32)> {
    let path = or_default(root, &params.config, "config/agent.yaml");
    // Parsed without resolving: the reward kind left open in the file must
    // follow the algorithm chosen here.
    let text = crate::input_file::read_text(&path, crate::input_file::Kind::Yaml)
        .with_context(|| format!("cannot read the learner configuration {}", path.display()))?;
    let mut cfg: RlConfig = serde_yaml_ng::from_str(&text)
        .map_err(|e| RlError::ConfigParse { path: path.clone(), message: crate::input_file::parse_error(&e.to_string()) })?;
    if !params.algorithm.is_empty() {
        cfg.agent.algorithm = params.algorithm.parse::<Algorithm>().map_err(|e| anyhow!("parameter ~algorithm: {e}"))?;
    }
    if !params.reward.is_empty() {
        cfg.reward.kind = Some(params.reward.parse::<RewardKind>().map_err(|e| anyhow!("parameter ~reward: {e}"))?);
    }
    if params.seed >= 0 {
        cfg.agent.seed = params.seed as u64;
    }
    let episodes = if params.episodes > 0 { params.episodes } else { task.episodes };
    if episodes == 0 {
        bail!("task '{}' has no training episodes (a test-only task): set ~episodes", task.name);
    }
    let cfg = cfg.resolved();
    cfg.validate()?;
    Ok((cfg, episodes))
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
    let algorithm = cfg.agent.algorithm.as_str().to_string();
    let seed = cfg.agent.seed;
    let run_dir = if params.run_dir.is_empty() {
        root.join("runs").join(format!("{}_{}_seed{}", spec.name, algorithm, seed))
    } else {
        PathBuf::from(&params.run_dir)
    };
    let ckpt = run_dir.join("checkpoints").join("checkpoint.safetensors");

    let search = ModelSearchPath::from_env(&root);
    let world = model::load_world(&spec.world_path(&root), &search)?;
    let robot_path = or_default(&root, &params.robot, "urdf/pro_dueling_burger.urdf");
    let robot = model::load_robot_with(&robot_path, &search)?;
    let (mut trainer, mut run) = if params.resume && ckpt.is_file() {
        let trainer = Trainer::resume(&ckpt)?;
        let done = trainer.episodes_done();
        let run = RunDir::open_for_resume(&run_dir, done.checked_sub(1))?;
        rosrust::ros_info!("train_node: resuming {} after episode {} of {}", run_dir.display(), done, episodes);
        (trainer, run)
    } else {
        let task = Task { start: spec.start_pose(), goal: spec.goal, max_steps: cfg.trainer.max_steps };
        let resolved = ResolvedRun {
            world: spec.name.clone(),
            algorithm: algorithm.clone(),
            seed,
            episodes,
            task: spec.clone(),
            rl: cfg.clone(),
            env: params.env.clone(),
        };
        let run = RunDir::create_with(&run_dir, &resolved, params.overwrite).with_context(|| {
            format!(
                "run directory {} (pass resume:=true to continue a run, overwrite:=true to start again in it, or another run_dir)",
                run_dir.display()
            )
        })?;
        // The 2D map for plots and the lower bound, so the report never has
        // to parse world files.
        run.write_world(&WorldMap2d::from_task(&world, &spec, robot.footprint_radius(), cfg.reward.goal_distance))?;
        (Trainer::new(cfg, task)?, run)
    };
    trainer.set_checkpoint_path(Some(ckpt.clone()));
    let field = crate::rl::shaping_field(trainer.config(), &world, spec.goal, robot.footprint_radius());
    trainer.set_shaping_field(field);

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
        algorithm,
        spec.name,
        episodes,
        trainer.config().agent.seed,
        run_dir.display()
    );

    let stop = Arc::new(AtomicBool::new(false));
    let t0 = Instant::now();
    let steps_before: u64 = trainer.records().iter().map(|r| u64::from(r.steps)).sum();
    let mut evals = trainer.evals().to_vec();
    loop {
        let mut on_progress = |p: rl::Progress<'_>| -> Result<(), RlError> {
            let r = match p {
                rl::Progress::Episode(r) => r,
                rl::Progress::Eval { point, best } => {
                    evals.push(point.clone());
                    run.write_evals(&report::eval_rows(&evals))
                        .map_err(|e| RlError::Callback { episode: point.episode, message: e.to_string() })?;
                    rosrust::ros_info!("{}{}", point, if best { " (best so far: kept)" } else { "" });
                    return Ok(());
                }
            };
            let row = run
                .append_episode(report::EpisodeRow::from(r))
                .map_err(|e| RlError::Callback { episode: r.episode, message: e.to_string() })?;
            rosrust::ros_info!(
                "episode {:>4}/{}: {:>3} steps, return {:>8.1}, {:<9}, eps {:.3}, success(50) {:>5.1}%, {:>6.0} steps/s",
                r.episode + 1,
                episodes,
                r.steps,
                r.total_reward,
                format!("{:?}", r.outcome).to_lowercase(),
                r.epsilon,
                100.0 * row.success_rate_rolling,
                r.env_steps_per_s
            );
            if !rosrust::is_ok() {
                stop.store(true, Ordering::Relaxed);
            }
            Ok(())
        };
        match trainer.run(&mut env, episodes, &mut on_progress, Some(&stop)) {
            Ok(summary) if summary.stopped => {
                rosrust::ros_warn!(
                    "train_node: stopped after {} episodes; resume:=true continues from the checkpoint",
                    trainer.episodes_done()
                );
                return Ok(());
            }
            Ok(_) => break,
            Err(RlError::Env(e)) if rosrust::is_ok() => {
                // The simulator died or stalled mid-episode: that episode is
                // not recorded; wait for the simulator and run it again.
                rosrust::ros_err!("train_node: episode {} lost: {}; waiting for the simulator", trainer.episodes_done() + 1, e);
                wait_for_simulator_forever(&env)?;
            }
            Err(e) => return Err(e.into()),
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let steps: u64 = trainer.records().iter().map(|r| u64::from(r.steps)).sum::<u64>() - steps_before;
    // model.safetensors: the network of the best greedy run during training
    // (trainer.eval_every), the one navigate.launch drives; model_last: the
    // network after the last episode.
    trainer.save_model(&run_dir.join("model_last.safetensors"))?;
    if trainer.save_best_model(&run_dir.join("model.safetensors"))? {
        rosrust::ros_info!(
            "train_node: model.safetensors is the network after {} episodes (best greedy runs: mean {:.0} steps); model_last.safetensors after {}",
            trainer.best().map_or(0, |b| b.episode),
            trainer.best().map_or(0.0, |b| b.steps),
            trainer.episodes_done()
        );
    } else {
        rosrust::ros_info!("train_node: no greedy run reached the goal: model.safetensors is the last network");
    }
    if params.evaluate {
        let eval = trainer.evaluate_best(&mut env)?;
        run.write_eval_path(&report::PathRecord::from(&eval))?;
        rosrust::ros_info!(
            "train_node: greedy run: {:?} in {} steps, {:.3} m",
            eval.outcome,
            eval.steps,
            eval.path_length_m
        );
    }
    let done = format!(
        "train_node: done: {} episodes, {} env steps in {:.1} s ({:.0} env steps/s) -> {}",
        trainer.episodes_done(),
        steps,
        wall,
        steps as f64 / wall.max(1e-9),
        run_dir.display()
    );
    if params.plots {
        let (loaded, pngs) = report::finish_run(&run_dir, &report::ReportOptions::default())?;
        rosrust::ros_info!("train_node: {} plots in {}", pngs.len(), run_dir.join("plots").display());
        rosrust::ros_info!("{done}");
        // The last thing train_node says: what a user reads without opening a file.
        for line in loaded.summary.brief(&run_dir).lines() {
            rosrust::ros_info!("{line}");
        }
    } else {
        rosrust::ros_info!("{done}");
    }
    Ok(())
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

/// The run directory a launch file would use, for scripts: `<root>/runs/<task>_<algorithm>_seed<seed>`.
pub fn default_run_dir(root: &Path, task: &str, algorithm: &str, seed: u64) -> PathBuf {
    root.join("runs").join(format!("{task}_{algorithm}_seed{seed}"))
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
