//! One training run, without ROS: what `train_node` (over ROS) and
//! `pd_train_sim train` (in-process) both do around [`Trainer::run`].
//!
//! - [`resolve_config`]: the learner configuration from its file and the
//!   command line's or parameters' overrides ([`Overrides`]);
//! - [`TrainingRun::open`]: a new run directory (`config.yaml` with every
//!   value the run uses, `episodes.csv`'s header, `world_2d.json`) or one
//!   reopened to resume from its checkpoint, and the trainer for it;
//! - [`TrainingRun::train`]: the episodes, each one a row of `episodes.csv`
//!   and a progress line, each greedy evaluation a row of `evals.csv`;
//! - [`TrainingRun::keep_models`], [`TrainingRun::greedy_run`] and
//!   [`TrainingRun::finish`]: the kept network (`model.safetensors`, the best
//!   greedy evaluation's) and the last one, the greedy path of the kept
//!   network, `summary.json`, the plots and the summary a user reads.
//!
//! The environment is the caller's ([`RobotEnv`]: `ros::RosEnv` or
//! `rl::SimEnv`), and so is where the lines go ([`Console`]: rosout or
//! stdout). Both callers therefore write the same run directory, row for
//! row; `tests/train.test` checks that the episodes are the same too.

use crate::model::{self, ModelSearchPath, TaskSpec};
use crate::report::{self, RunDir, WorldMap2d};
use crate::rl::{self, Algorithm, EvalResult, RewardKind, RlConfig, RlError, RobotEnv, RunEnd, Task, Trainer};
use anyhow::{bail, Context};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Where a run's lines go: rosout for `train_node`, stdout for
/// `pd_train_sim`. Lines carry no tool name; the implementation adds what
/// its medium needs.
pub trait Console {
    fn info(&mut self, line: &str);
    fn warn(&mut self, line: &str);
    /// Polled after each episode: `true` ends the run after it (ROS shut
    /// down, a signal), with a checkpoint to resume from.
    fn stop_requested(&mut self) -> bool {
        false
    }
}

/// Lines to stdout (warnings to stderr), for command-line tools.
#[derive(Debug, Default)]
pub struct Stdout;

impl Console for Stdout {
    fn info(&mut self, line: &str) {
        println!("{line}");
    }

    fn warn(&mut self, line: &str) {
        eprintln!("warning: {line}");
    }
}

/// What the caller changes in the configuration file's values.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    pub algorithm: Option<Algorithm>,
    pub reward: Option<RewardKind>,
    pub seed: Option<u64>,
    /// Episodes to train, counting those before a resume (default: the
    /// task's, as in the paper: 200 / 400 / 500 / 500).
    pub episodes: Option<u32>,
}

/// The learner configuration of `path` with `over` applied, resolved (the
/// reward kind left open in the file follows the algorithm chosen here) and
/// validated, and the number of episodes to train.
pub fn resolve_config(path: &Path, over: &Overrides, task: &TaskSpec) -> anyhow::Result<(RlConfig, u32)> {
    // Parsed without resolving or validating: the overrides come first.
    let text = crate::input_file::read_text(path, crate::input_file::Kind::Yaml)
        .with_context(|| format!("cannot read the learner configuration {}", path.display()))?;
    let mut cfg: RlConfig = serde_yaml_ng::from_str(&text)
        .map_err(|e| RlError::ConfigParse { path: path.to_path_buf(), message: crate::input_file::parse_error(&e.to_string()) })?;
    if let Some(a) = over.algorithm {
        cfg.agent.algorithm = a;
    }
    if let Some(k) = over.reward {
        cfg.reward.kind = Some(k);
    }
    if let Some(s) = over.seed {
        cfg.agent.seed = s;
    }
    let episodes = over.episodes.filter(|&e| e > 0).unwrap_or(task.episodes);
    if episodes == 0 {
        bail!(
            "task '{}' has no training episodes (a test-only task): give a number of episodes (~episodes, --episodes)",
            task.name
        );
    }
    let cfg = cfg.resolved();
    cfg.validate()?;
    Ok((cfg, episodes))
}

/// Training episodes in a row without a goal after which [`trap_warning`]
/// speaks, and again after each as many more.
pub const TRAP_WARNING_EVERY: u32 = 100;

/// The warning after `since_goal` training episodes in a row without a goal,
/// at every [`TRAP_WARNING_EVERY`]th: the run may be in the heading-reward
/// trap of Eq. 5 (README, "What the trap is"), which some seeds of the
/// configurations the README measured fall into and leave late or never.
pub fn trap_warning(since_goal: u32) -> Option<String> {
    (since_goal > 0 && since_goal % TRAP_WARNING_EVERY == 0).then(|| {
        format!(
            "no goal in the last {since_goal} training episodes: the agent may be caught in the heading-reward \
             trap (Eq. 5 pays +C for any heading within 90 degrees of the goal, so it can wander with the goal \
             ahead until it first reaches it; README, \"What the trap is\"); the run goes on (with \
             trainer.hindsight_until_goals set, as shipped, it also stores each missed episode relabelled \
             with the goal where it ended, from trainer.hindsight_after_misses misses or \
             trainer.hindsight_after_timeouts timeouts in a row on) and may \
             still leave it, or train again with another seed"
        )
    })
}

/// The line that says the hindsight rescue begins with the next episode
/// (`trainer.hindsight_until_goals`), and which of its triggers started it.
pub fn rescue_line(cfg: &rl::TrainerConfig, records: &[rl::EpisodeRecord]) -> String {
    let misses = rl::episodes_since_goal(records);
    let why = match cfg.hindsight_after_timeouts {
        Some(k) if misses < cfg.hindsight_after_misses && rl::timeouts_in_a_row_since_goal(records) >= k => {
            format!("{k} training episodes in a row timed out (trainer.hindsight_after_timeouts)")
        }
        _ => format!("{misses} training episodes in a row missed the goal (trainer.hindsight_after_misses)"),
    };
    format!(
        "hindsight rescue from episode {} on: {why}, a sign of the heading-reward trap (README, \"What the trap is\"); \
         each missed episode is also stored as if the goal had been where it ended, until {}",
        records.len() + 1,
        match cfg.hindsight_until_goals.unwrap_or(0) {
            1 => "a training episode reaches the goal".to_string(),
            n => format!("{n} training episodes have reached the goal"),
        }
    )
}

/// The run directory a launch file uses: `<root>/runs/<task>_<algorithm>_seed<seed>`.
pub fn default_run_dir(root: &Path, task: &str, algorithm: &str, seed: u64) -> PathBuf {
    root.join("runs").join(format!("{task}_{algorithm}_seed{seed}"))
}

/// What the run directory's `config.yaml` holds: every value the run used;
/// `env` is the environment's own configuration (the ROS client's, or the
/// in-process simulator's).
#[derive(Debug, Clone, Serialize)]
pub struct ResolvedRun<'a, E: Serialize> {
    pub world: &'a str,
    pub algorithm: &'a str,
    pub seed: u64,
    pub episodes: u32,
    pub task: &'a TaskSpec,
    pub rl: &'a RlConfig,
    pub env: &'a E,
}

/// One run to make.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// The package folder (world files are resolved against it).
    pub root: PathBuf,
    pub task: TaskSpec,
    /// Resolved and validated ([`resolve_config`]); a resumed run uses its
    /// checkpoint's instead.
    pub config: RlConfig,
    pub episodes: u32,
    pub run_dir: PathBuf,
    /// The robot description (its footprint radius for the report's map
    /// and the shaping field).
    pub robot: PathBuf,
    /// Continue the run in `run_dir` from its checkpoint, if it has one.
    pub resume: bool,
    /// Start again in a `run_dir` that holds a run or other files.
    pub overwrite: bool,
    /// Write `checkpoints/checkpoint.safetensors` every
    /// `trainer.checkpoint_every` episodes (a killed run resumes from it).
    pub checkpoints: bool,
    /// How to resume or overwrite, in the caller's words (`resume:=true`,
    /// `--resume`), for the error about a run directory in use.
    pub hint: String,
}

/// A run directory and its trainer, from creation to the summary.
pub struct TrainingRun {
    trainer: Trainer,
    run: RunDir,
    dir: PathBuf,
    episodes: u32,
    /// Episodes and steps the run had when this process took it over.
    steps_before: u64,
    train_wall_s: f64,
}

impl TrainingRun {
    /// Creates `plan.run_dir` (or reopens it to resume) and the trainer.
    /// `env` goes into `config.yaml` as the environment's configuration.
    pub fn open(plan: RunPlan, env: &impl Serialize, console: &mut dyn Console) -> anyhow::Result<Self> {
        let search = ModelSearchPath::from_env(&plan.root);
        let world = model::load_world(&plan.task.world_path(&plan.root), &search)?;
        let robot = model::load_robot_with(&plan.robot, &search)?;
        let robot_radius = robot.footprint_radius();
        let ckpt = checkpoint_path(&plan.run_dir);
        let (mut trainer, run) = if plan.resume && ckpt.is_file() {
            let trainer = Trainer::resume(&ckpt)?;
            let done = trainer.episodes_done();
            let run = RunDir::open_for_resume(&plan.run_dir, done.checked_sub(1))?;
            console.info(&format!("resuming {} after episode {} of {}", plan.run_dir.display(), done, plan.episodes));
            (trainer, run)
        } else {
            let cfg = &plan.config;
            let resolved = ResolvedRun {
                world: &plan.task.name,
                algorithm: cfg.agent.algorithm.as_str(),
                seed: cfg.agent.seed,
                episodes: plan.episodes,
                task: &plan.task,
                rl: cfg,
                env,
            };
            let run = RunDir::create_with(&plan.run_dir, &resolved, plan.overwrite)
                .with_context(|| format!("run directory {} ({})", plan.run_dir.display(), plan.hint))?;
            // The 2D map for plots and the lower bound, so the report never
            // has to parse world files.
            run.write_world(&WorldMap2d::from_task(&world, &plan.task, robot_radius, cfg.reward.goal_distance))?;
            let task = Task { start: plan.task.start_pose(), goal: plan.task.goal, max_steps: cfg.trainer.max_steps };
            (Trainer::new(cfg.clone(), task)?, run)
        };
        if plan.checkpoints {
            trainer.set_checkpoint_path(Some(ckpt));
        }
        trainer.set_shaping_field(rl::shaping_field(trainer.config(), &world, plan.task.goal, robot_radius));
        let steps_before = trainer.records().iter().map(|r| u64::from(r.steps)).sum();
        Ok(Self {
            trainer,
            run,
            dir: plan.run_dir,
            episodes: plan.episodes,
            steps_before,
            train_wall_s: 0.0,
        })
    }

    pub fn trainer(&self) -> &Trainer {
        &self.trainer
    }

    pub fn trainer_mut(&mut self) -> &mut Trainer {
        &mut self.trainer
    }

    /// Trains until the run has `until` episodes (at most the plan's),
    /// appending each to `episodes.csv` and rewriting `evals.csv` after each
    /// greedy evaluation, with a line for each. `stop` ends the run early
    /// (`RunEnd::stopped`), as does [`Console::stop_requested`].
    pub fn train(
        &mut self,
        env: &mut dyn RobotEnv,
        until: u32,
        stop: &AtomicBool,
        console: &mut dyn Console,
    ) -> Result<RunEnd, RlError> {
        let t0 = Instant::now();
        let total = self.episodes;
        let mut evals = self.trainer.evals().to_vec();
        let keep_within = self.trainer.config().trainer.keep_within;
        let mut since_goal = rl::episodes_since_goal(self.trainer.records());
        let rescue = self.trainer.config().trainer.clone();
        let mut records = self.trainer.records().to_vec();
        let mut rescuing = rl::hindsight_due(&rescue, &records);
        let run = &mut self.run;
        let mut on_progress = |p: rl::Progress<'_>| -> Result<(), RlError> {
            let r = match p {
                rl::Progress::Episode(r) => r,
                rl::Progress::Eval { point, best } => {
                    evals.push(point.clone());
                    run.write_evals(&report::eval_rows(&evals, keep_within))
                        .map_err(|e| RlError::Callback { episode: point.episode, message: e.to_string() })?;
                    console.info(&format!("{point}{}", if best { " (best so far: kept)" } else { "" }));
                    return Ok(());
                }
            };
            let row = run
                .append_episode(report::EpisodeRow::from(r))
                .map_err(|e| RlError::Callback { episode: r.episode, message: e.to_string() })?;
            console.info(&format!(
                "episode {:>4}/{}: {:>3} steps, return {:>8.1}, {:<9}, eps {:.3}, success(50) {:>5.1}%, {:>6.0} steps/s",
                r.episode + 1,
                total,
                r.steps,
                r.total_reward,
                r.outcome.as_str(),
                r.epsilon,
                100.0 * row.success_rate_rolling,
                r.env_steps_per_s
            ));
            since_goal = if r.outcome == rl::Outcome::Goal { 0 } else { since_goal + 1 };
            if let Some(line) = trap_warning(since_goal) {
                console.warn(&line);
            }
            records.push(r.clone());
            let due = rl::hindsight_due(&rescue, &records);
            if due && !rescuing {
                console.info(&rescue_line(&rescue, &records));
            }
            rescuing = due;
            if console.stop_requested() {
                stop.store(true, Ordering::Relaxed);
            }
            Ok(())
        };
        let end = self.trainer.run(env, until.min(total), &mut on_progress, Some(stop));
        self.train_wall_s += t0.elapsed().as_secs_f64();
        end
    }

    /// `model_last.safetensors`, the network after the last episode, and
    /// `model.safetensors`, the network of the best greedy evaluation during
    /// training (`trainer.eval_every`; the last network when none reached
    /// the goal): the one `navigate.launch` drives.
    pub fn keep_models(&self, console: &mut dyn Console) -> anyhow::Result<()> {
        let t = &self.trainer;
        t.save_model(&self.dir.join("model_last.safetensors"))?;
        if t.save_best_model(&self.dir.join("model.safetensors"))? {
            let (episode, steps) = t.best().map_or((0, 0.0), |b| (b.episode, b.steps));
            console.info(&format!(
                "model.safetensors is the network after {episode} episodes (best greedy runs: mean {steps:.0} steps); model_last.safetensors after {}",
                t.episodes_done()
            ));
        } else {
            console.info("no greedy run reached the goal: model.safetensors is the last network");
        }
        Ok(())
    }

    /// Writes [`report::convert::episode_ends_csv`] of every episode of the
    /// run (a resumed run's earlier ones too) to `path`: where each training
    /// episode ended and how long after its last random action
    /// (`pd_train_sim train --episode-ends`, `train_node`'s `~episode_ends`).
    pub fn write_episode_ends(&self, path: &Path) -> anyhow::Result<()> {
        std::fs::write(path, report::convert::episode_ends_csv(self.trainer.records()))
            .with_context(|| format!("writing {}", path.display()))
    }

    /// One greedy run of the kept network (the online one without greedy
    /// evaluations) in `env`, written to `eval_path.csv`.
    pub fn greedy_run(&mut self, env: &mut dyn RobotEnv, console: &mut dyn Console) -> anyhow::Result<EvalResult> {
        let eval = self.trainer.evaluate_best(env)?;
        self.run.write_eval_path(&report::PathRecord::from(&eval))?;
        console.info(&format!(
            "greedy run: {} in {} steps, {:.3} m",
            eval.outcome.as_str(),
            eval.steps,
            eval.path_length_m
        ));
        Ok(eval)
    }

    /// The end: a line with the episodes and speed, then (with `plots`)
    /// `summary.json`, the plots and the summary a user reads without
    /// opening a file (success over the last 50 episodes, convergence, the
    /// kept network's greedy run against the paper's, where the files are).
    pub fn finish(self, plots: bool, console: &mut dyn Console) -> anyhow::Result<()> {
        let steps = self.trainer.records().iter().map(|r| u64::from(r.steps)).sum::<u64>() - self.steps_before;
        let wall = self.train_wall_s;
        let done = format!(
            "done: {} episodes, {} env steps in {:.1} s ({:.0} env steps/s) -> {}",
            self.trainer.episodes_done(),
            steps,
            wall,
            steps as f64 / wall.max(1e-9),
            self.dir.display()
        );
        if !plots {
            console.info(&done);
            return Ok(());
        }
        let (loaded, pngs) = report::finish_run(&self.dir, &report::ReportOptions::default())?;
        console.info(&format!("{} plots in {}", pngs.len(), self.dir.join("plots").display()));
        console.info(&done);
        for line in loaded.summary.brief(&self.dir).lines() {
            console.info(line);
        }
        Ok(())
    }
}

/// Where a run's checkpoint lives.
pub fn checkpoint_path(run_dir: &Path) -> PathBuf {
    run_dir.join("checkpoints").join("checkpoint.safetensors")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::SimEnv;
    use crate::sim::{SimConfig, Simulator};

    fn root() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
    }

    fn discrete() -> TaskSpec {
        let tasks = model::load_tasks(&root().join("config/tasks.yaml")).unwrap();
        model::find_task(&tasks, "discrete").unwrap().clone()
    }

    fn env(task: &TaskSpec) -> SimEnv {
        let search = ModelSearchPath::from_env(&root());
        let robot = model::load_robot_with(&root().join("urdf/pro_dueling_burger.urdf"), &search).unwrap();
        let world = model::load_world(&task.world_path(&root()), &search).unwrap();
        let sim = Simulator::new(&robot, &world, SimConfig { seed: 1, spawn: task.start_pose(), ..SimConfig::default() });
        SimEnv::new(sim.unwrap(), rl::SimEnvConfig::default()).unwrap()
    }

    /// Collects the lines; asks to stop once `stop_after` episode lines came.
    #[derive(Default)]
    struct Lines {
        lines: Vec<String>,
        stop_after: Option<usize>,
    }

    impl Console for Lines {
        fn info(&mut self, line: &str) {
            self.lines.push(line.to_string());
        }
        fn warn(&mut self, line: &str) {
            self.lines.push(format!("warning: {line}"));
        }
        fn stop_requested(&mut self) -> bool {
            let episodes = self.lines.iter().filter(|l| l.starts_with("episode ")).count();
            self.stop_after.is_some_and(|n| episodes >= n)
        }
    }

    fn plan(dir: &Path, resume: bool) -> RunPlan {
        let task = discrete();
        let (mut config, _) = resolve_config(&root().join("config/agent.yaml"), &Overrides::default(), &task).unwrap();
        config.trainer.max_steps = 30;
        config.trainer.eval_every = 2;
        config.trainer.eval_runs = 1;
        RunPlan {
            root: root(),
            task,
            config,
            episodes: 4,
            run_dir: dir.to_path_buf(),
            robot: root().join("urdf/pro_dueling_burger.urdf"),
            resume,
            overwrite: false,
            checkpoints: true,
            hint: "the hint".into(),
        }
    }

    /// The trap warning counts from the last goal, also across a resume
    /// (from the records), and speaks at 100, 200, ... episodes without one;
    /// the rescue line names the trigger that started the rescue.
    #[test]
    fn a_hundred_episodes_without_a_goal_bring_the_trap_warning() {
        let rec = |episode, outcome| rl::EpisodeRecord {
            episode,
            steps: 400,
            total_reward: 0.0,
            outcome,
            epsilon: 0.05,
            mean_loss: None,
            wall_time_s: 0.0,
            env_steps_per_s: 0.0,
            path_length_m: 0.0,
            learn_steps: 0,
            end_pose: None,
            steps_since_random: None,
        };
        assert_eq!(rl::episodes_since_goal(&[]), 0);
        let mut records: Vec<_> = (0..30).map(|e| rec(e, rl::Outcome::Collision)).collect();
        assert_eq!(rl::episodes_since_goal(&records), 30);
        records.push(rec(30, rl::Outcome::Goal));
        assert_eq!(rl::episodes_since_goal(&records), 0);
        records.extend((31..43).map(|e| rec(e, rl::Outcome::Timeout)));
        assert_eq!(rl::episodes_since_goal(&records), 12);
        // The trap's signature: the longest streak of timeouts since the last goal.
        assert_eq!(rl::timeouts_in_a_row_since_goal(&records), 12);
        records.push(rec(43, rl::Outcome::Collision));
        records.extend((44..49).map(|e| rec(e, rl::Outcome::Timeout)));
        assert_eq!(rl::timeouts_in_a_row_since_goal(&records), 12, "a collision ends a streak, not the longest");
        records.push(rec(49, rl::Outcome::Goal));
        records.extend((50..53).map(|e| rec(e, rl::Outcome::Timeout)));
        assert_eq!(rl::timeouts_in_a_row_since_goal(&records), 3, "streaks before the last goal do not count");
        assert_eq!(rl::timeouts_in_a_row_since_goal(&records[..30]), 0, "collisions only");
        let spoken: Vec<u32> = (0..=350).filter(|&n| trap_warning(n).is_some()).collect();
        assert_eq!(spoken, [100, 200, 300]);
        // The rescue line: 30 collisions, a goal, 12 timeouts.
        let twelve = &records[..43];
        let mut cfg = rl::TrainerConfig { hindsight_until_goals: Some(2), hindsight_after_misses: 100, ..Default::default() };
        assert!(!rl::hindsight_due(&cfg, twelve), "12 misses, not 100");
        cfg.hindsight_after_timeouts = Some(12);
        assert!(rl::hindsight_due(&cfg, twelve), "12 timeouts in a row");
        let line = rescue_line(&cfg, twelve);
        assert!(line.contains("from episode 44 on") && line.contains("12 training episodes in a row timed out"), "{line}");
        assert!(line.ends_with("until 2 training episodes have reached the goal"), "{line}");
        cfg.hindsight_after_timeouts = Some(13);
        assert!(!rl::hindsight_due(&cfg, twelve));
        cfg.hindsight_after_misses = 12;
        assert!(rescue_line(&cfg, twelve).contains("12 training episodes in a row missed the goal"));
        assert!(!rl::hindsight_due(&cfg, &records), "two goals: the rescue is over");
        cfg.hindsight_until_goals = None;
        assert!(!rl::hindsight_due(&cfg, twelve), "no rescue configured");
        let line = trap_warning(200).unwrap();
        assert!(line.contains("no goal in the last 200 training episodes") && line.contains("What the trap is"), "{line}");
    }

    #[test]
    fn overrides_and_episodes() {
        let task = discrete();
        let path = root().join("config/agent.yaml");
        let over = Overrides { algorithm: Some(Algorithm::Dqn), seed: Some(7), ..Overrides::default() };
        let (cfg, episodes) = resolve_config(&path, &over, &task).unwrap();
        assert_eq!((cfg.agent.algorithm, cfg.agent.seed, episodes), (Algorithm::Dqn, 7, 200));
        // The file leaves the reward open: it follows the algorithm chosen here.
        assert_eq!(cfg.reward.kind, Some(RewardKind::Sparse));
        let over = Overrides { reward: Some(RewardKind::Paper), episodes: Some(9), ..over };
        let (cfg, episodes) = resolve_config(&path, &over, &task).unwrap();
        assert_eq!((cfg.reward.kind, episodes), (Some(RewardKind::Paper), 9));
        let test_only = TaskSpec { episodes: 0, ..task.clone() };
        let e = resolve_config(&path, &Overrides::default(), &test_only).unwrap_err().to_string();
        assert!(e.contains("no training episodes") && e.contains("--episodes"), "{e}");
        let e = resolve_config(Path::new("/nonexistent/agent.yaml"), &Overrides::default(), &task).unwrap_err();
        assert!(format!("{e:#}").contains("/nonexistent/agent.yaml"), "{e:#}");
    }

    #[test]
    fn a_run_stops_resumes_and_ends_with_its_files() {
        let tmp = crate::report::run_dir::test_dir("train_run");
        let dir = tmp.join("run");
        let task = discrete();
        let stop = AtomicBool::new(false);

        // Two episodes, then a stop request: a checkpoint to resume from.
        let mut lines = Lines { stop_after: Some(2), ..Lines::default() };
        let mut run = TrainingRun::open(plan(&dir, false), &"test env", &mut lines).unwrap();
        let end = run.train(&mut env(&task), 4, &stop, &mut lines).unwrap();
        assert!(end.stopped, "{:?}", lines.lines);
        assert_eq!(run.trainer().episodes_done(), 2);
        assert!(checkpoint_path(&dir).is_file());
        drop(run);
        let config = std::fs::read_to_string(dir.join("config.yaml")).unwrap();
        assert!(config.contains("world: discrete") && config.contains("env: test env"), "{config}");

        // The directory is in use: an error naming it and the caller's hint.
        let e = TrainingRun::open(plan(&dir, false), &"test env", &mut Lines::default()).err().unwrap();
        let e = format!("{e:#}");
        assert!(e.contains(&dir.display().to_string()) && e.contains("the hint"), "{e}");

        // Resumed: episodes 3 and 4, each row once, then the kept network,
        // the greedy path and the summary line.
        let mut lines = Lines::default();
        let stop = AtomicBool::new(false);
        let mut run = TrainingRun::open(plan(&dir, true), &"test env", &mut lines).unwrap();
        assert!(lines.lines[0].starts_with("resuming") && lines.lines[0].contains("after episode 2 of 4"), "{:?}", lines.lines);
        let end = run.train(&mut env(&task), 4, &stop, &mut lines).unwrap();
        assert_eq!((end.episodes_run, end.stopped), (2, false));
        let episodes: Vec<_> = lines.lines.iter().filter(|l| l.starts_with("episode ")).collect();
        assert!(episodes[0].starts_with("episode    3/4:") && episodes[1].starts_with("episode    4/4:"), "{episodes:?}");
        assert!(lines.lines.iter().any(|l| l.starts_with("greedy runs after 4 episodes")), "{:?}", lines.lines);
        let rows = report::read_episodes(&dir.join("episodes.csv")).unwrap();
        assert_eq!(rows.iter().map(|r| r.episode).collect::<Vec<_>>(), vec![0, 1, 2, 3]);
        run.keep_models(&mut lines).unwrap();
        run.greedy_run(&mut env(&task), &mut lines).unwrap();
        run.finish(false, &mut lines).unwrap();
        for f in ["model.safetensors", "model_last.safetensors", "eval_path.csv", "evals.csv", "world_2d.json"] {
            assert!(dir.join(f).is_file(), "{f} missing");
        }
        let last = lines.lines.last().unwrap();
        assert!(last.starts_with("done: 4 episodes,") && last.contains("env steps/s"), "{last}");
    }
}
