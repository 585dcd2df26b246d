//! In-process training and driving, without ROS: `rl::Trainer` over
//! `rl::SimEnv` on a task of `config/tasks.yaml`, and the navigation core of
//! `navigate_node` driving a trained model through a task in the same
//! simulator (temporary obstacles added during the run, as the corridor test
//! does over ROS). Used to make the shipped model in `models/trained/` and to
//! check a model quickly before a ROS run.
//!
//! ```text
//! pd_train_sim train --out DIR [--task mixed1] [--tasks FILE] [--episodes N] [--seed S]
//!                    [--sim-seed S] [--algorithm pro_dueling|dqn|dueling|per]
//!                    [--reward paper|sparse] [--config FILE] [--overwrite [true|false]]
//!                    [--resume [true|false]] [--checkpoints [true|false]]
//!                    [--random-tasks NAME,NAME...] [--validate-every N [--validate-tasks 30]]
//!                    [--episode-ends FILE]
//! pd_train_sim drive --model FILE_OR_RUN_DIR [--task corridor] [--tasks FILE] [--world NAME]
//!                    [--start X,Y,YAW] [--goal X,Y] [--spawn-after 10] [--max-steps 1000]
//!                    [--seed 0] [--path-csv FILE] [--figure FILE.png]
//! pd_train_sim validate --model FILE_OR_RUN_DIR --random-tasks NAME,NAME... [--seed 1]
//!                    [--validate-tasks 30] [--max-steps 400]
//! ```
//!
//! `pd_train_sim train --help` (and `drive --help`, `validate --help`) says
//! what each option does and its default; an option it does not know is an
//! error.
//!
//! `--random-tasks` trains on a new random start and goal every episode,
//! each in one of the named tasks' worlds chosen at random (see
//! [`RandomTasks`]): a model for driving anywhere rather than one route.
//!
//! `--validate-every N` (with `--random-tasks`) runs the greedy policy every
//! N episodes on a fixed set of random tasks drawn from another seed and
//! keeps the network that reached the most goals (fewest steps on a tie) as
//! `model.safetensors`, the last one as `model_last.safetensors`: DQN's
//! greedy policy swings from one evaluation to the next, and the last
//! network is often not the best.
//!
//! `--episode-ends FILE` also writes where each training episode ended and
//! how many actions it took after its last random one
//! (`report::convert::episode_ends_csv`): a collision long after the last
//! random action is one the greedy policy drove into, not exploration's.
//!
//! `validate --model M --random-tasks ... [--seed S]` drives a model through
//! the same validation tasks with `navigate_node`'s `Navigator`.
//!
//! `train` writes the run directory train_node writes (`DIR/config.yaml`,
//! `episodes.csv`, `evals.csv` (the greedy runs every `trainer.eval_every`
//! episodes), `model.safetensors` (the network of the best of them),
//! `model_last.safetensors`, `eval_path.csv` (a greedy run of
//! `model.safetensors` after training), `world_2d.json`, `summary.json`,
//! `plots/`) and prints one line per episode. Without `--random-tasks`, the episodes are exactly those of
//! `train.launch` with the same seed in lockstep mode (the train rostest
//! checks it), in less time. `drive` prints the result as the JSON `navigate_node` publishes
//! (without the ROS-only fields); `--path-csv` writes the path, `--figure` draws it over the
//! task's map with the tracks of its moving obstacles during the run (and where each was at
//! the end).

use anyhow::{anyhow, bail, Context, Result};
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{ArgAction, Args, Parser, Subcommand};
use pro_dueling::model::{self, ModelSearchPath, Pose2, TaskSpec};
use pro_dueling::report::{self, PathRecord};
use pro_dueling::rl::sim_env::{SimEnv, SimEnvConfig};
use pro_dueling::rl::{Algorithm, EnvError, Observation, RewardKind, RobotEnv};
use pro_dueling::train::{self, Console, Overrides, RunPlan, TrainingRun};
use std::sync::atomic::AtomicBool;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use pro_dueling::nav::{load_policy, NavOutcome, NavStep, Navigator, NavigatorConfig};
use pro_dueling::sim::{SimConfig, Simulator};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Mixed into the seed of the validation tasks, so they differ from the
/// training tasks of the same seed.
const VALIDATION_SEED: u64 = 0x005E_ED0F_7E57;

/// The package folder, found once at start-up ([`model::package_root`]).
static ROOT: OnceLock<PathBuf> = OnceLock::new();

fn root() -> &'static Path {
    ROOT.get().expect("main sets the package root before anything else")
}

#[derive(Parser, Debug)]
#[command(name = "pd_train_sim", about = "Training and driving in the in-process simulator, without ROS")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Train on a task (or on random tasks) and write a run directory
    Train(TrainArgs),
    /// Drive a model through a task; print the result as navigate_node's JSON
    Drive(DriveArgs),
    /// Drive a model through the validation tasks of a seed; one letter per task
    Validate(ValidateArgs),
}

#[derive(Args, Debug)]
struct TrainArgs {
    /// Run directory to write (config.yaml, episodes.csv, model.safetensors, ...)
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Task of the tasks file: its world, start, goal and episodes
    #[arg(long, value_name = "NAME", default_value = "mixed1")]
    task: String,
    /// Tasks file [default: config/tasks.yaml of the package]
    #[arg(long, value_name = "FILE")]
    tasks: Option<PathBuf>,
    /// Episodes to train [default: the task's episodes]
    #[arg(long, value_name = "N")]
    episodes: Option<u32>,
    /// The learner's seed [default: agent.seed of the config]
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// The simulator's seed (laser noise, moving obstacles) [default: --seed]
    #[arg(long, value_name = "S")]
    sim_seed: Option<u64>,
    /// Learning algorithm [default: agent.algorithm of the config]
    #[arg(long, value_name = "NAME", value_parser = one_of::<Algorithm>(Algorithm::ALL.map(Algorithm::as_str)))]
    algorithm: Option<Algorithm>,
    /// Reward function [default: reward.kind of the config]
    #[arg(long, value_name = "NAME", value_parser = one_of::<RewardKind>(RewardKind::ALL.map(RewardKind::as_str)))]
    reward: Option<RewardKind>,
    /// Learner configuration [default: config/agent.yaml of the package]
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Start again in a DIR that holds a run or other files (`--overwrite` or `--overwrite true`)
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_value_t = false, default_missing_value = "true", action = ArgAction::Set)]
    overwrite: bool,
    /// Continue the run in DIR from its checkpoint (a fresh run when it has none)
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_value_t = false, default_missing_value = "true", action = ArgAction::Set)]
    resume: bool,
    /// Write DIR/checkpoints/checkpoint.safetensors every trainer.checkpoint_every episodes, for --resume
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_value_t = true, default_missing_value = "true", action = ArgAction::Set)]
    checkpoints: bool,
    /// Train on random starts and goals in these tasks' (or worlds/) maps, e.g. discrete,u_shape,mixed1,mixed2,empty [default: the task only]
    #[arg(long, value_name = "NAME,NAME...", value_delimiter = ',')]
    random_tasks: Option<Vec<String>>,
    /// With --random-tasks: every N episodes, keep the network that reaches the most validation goals (0: never)
    #[arg(long, value_name = "N", default_value_t = 0)]
    validate_every: u32,
    /// Random tasks in the validation set
    #[arg(long, value_name = "N", default_value_t = 30)]
    validate_tasks: usize,
    /// Also write FILE (CSV): where each training episode ended (x, y, yaw) and the actions after its last random one [default: not written]
    #[arg(long, value_name = "FILE")]
    episode_ends: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct DriveArgs {
    /// Model file, or a run directory (its model.safetensors)
    #[arg(long, value_name = "FILE_OR_RUN_DIR")]
    model: String,
    /// Task of the tasks file: its world, start, goal and obstacles
    #[arg(long, value_name = "NAME", default_value = "corridor")]
    task: String,
    /// Tasks file [default: config/tasks.yaml of the package]
    #[arg(long, value_name = "FILE")]
    tasks: Option<PathBuf>,
    /// World file, or a name in worlds/ [default: the task's world]
    #[arg(long, value_name = "NAME")]
    world: Option<String>,
    /// Start pose, m and rad [default: the task's start]
    #[arg(long, value_name = "X,Y,YAW", allow_hyphen_values = true, value_parser = pose)]
    start: Option<Pose2>,
    /// Goal, m [default: the task's goal]
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true, value_parser = point)]
    goal: Option<[f64; 2]>,
    /// Add the task's standing obstacles after N steps
    #[arg(long, value_name = "N", default_value_t = 10)]
    spawn_after: u32,
    /// Give up (timeout) after N steps
    #[arg(long, value_name = "N", default_value_t = 1000)]
    max_steps: u32,
    /// The simulator's seed (laser noise, moving obstacles)
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// Write the path as CSV to FILE [default: not written]
    #[arg(long, value_name = "FILE")]
    path_csv: Option<PathBuf>,
    /// Draw the path and the moving obstacles' tracks over the task's map [default: not drawn]
    #[arg(long, value_name = "FILE.png")]
    figure: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct ValidateArgs {
    /// Model file, or a run directory (its model.safetensors)
    #[arg(long, value_name = "FILE_OR_RUN_DIR")]
    model: String,
    /// Tasks or worlds to draw the validation tasks in, as train --random-tasks
    #[arg(long, value_name = "NAME,NAME...", value_delimiter = ',', required = true)]
    random_tasks: Vec<String>,
    /// The seed whose validation tasks to drive (train's --seed)
    #[arg(long, value_name = "S", default_value_t = 1)]
    seed: u64,
    /// Validation tasks to drive
    #[arg(long, value_name = "N", default_value_t = 30)]
    validate_tasks: usize,
    /// Give up (timeout) after N steps
    #[arg(long, value_name = "N", default_value_t = 400)]
    max_steps: u32,
}

/// A value parser for one of `names`, parsed with `T::from_str` (so
/// `--help` lists the names).
fn one_of<T>(names: impl IntoIterator<Item = &'static str>) -> impl TypedValueParser<Value = T>
where
    T: std::str::FromStr<Err = String> + Clone + Send + Sync + 'static,
{
    PossibleValuesParser::new(names).try_map(|s| s.parse::<T>())
}

/// Comma-separated numbers, spaces allowed around each.
fn numbers(text: &str) -> Result<Vec<f64>, String> {
    text.split(',').map(|s| s.trim().parse::<f64>().map_err(|e| format!("{s:?}: {e}"))).collect()
}

/// `X,Y,YAW`.
fn pose(text: &str) -> Result<Pose2, String> {
    match numbers(text)?[..] {
        [x, y, yaw] => Ok(Pose2::new(x, y, yaw)),
        _ => Err("needs three numbers, X,Y,YAW".into()),
    }
}

/// `X,Y`.
fn point(text: &str) -> Result<[f64; 2], String> {
    match numbers(text)?[..] {
        [x, y] => Ok([x, y]),
        _ => Err("needs two numbers, X,Y".into()),
    }
}

fn task(name: &str, file: Option<&Path>) -> Result<TaskSpec> {
    let path = file.map_or_else(|| root().join("config/tasks.yaml"), Path::to_path_buf);
    let tasks = model::load_tasks(&path)?;
    model::find_task(&tasks, name)
        .cloned()
        .ok_or_else(|| anyhow!("no task {name:?} in {}", path.display()))
}

/// The task's world with its moving obstacles (as sim_node's `~task` adds
/// them), the robot spawned at the task's start.
fn simulator(task: &TaskSpec, seed: u64) -> Result<Simulator> {
    simulator_with(&task.world_path(root()), task.start_pose(), seed, task.moving_obstacles())
}

/// The environment of a task: its simulator, episodes started with
/// `reset_world` when obstacles move (as train_node does over ROS).
fn task_env(task: &TaskSpec, seed: u64) -> Result<SimEnv> {
    let cfg = SimEnvConfig { reset_world: task.is_dynamic(), ..SimEnvConfig::default() };
    Ok(SimEnv::new(simulator(task, seed)?, cfg)?)
}

fn simulator_with(world: &std::path::Path, spawn: Pose2, seed: u64, extra: Vec<model::WorldModel>) -> Result<Simulator> {
    let search = ModelSearchPath::from_env(root());
    let robot = model::load_robot_with(&root().join("urdf/pro_dueling_burger.urdf"), &search)?;
    let mut world = model::load_world(world, &search)?;
    world.models.extend(extra);
    let cfg = SimConfig { seed, spawn, ..SimConfig::default() };
    Ok(Simulator::new(&robot, &world, cfg)?)
}

/// One world of [`RandomTasks`]: its simulator and where to sample.
struct Arena {
    name: String,
    env: SimEnv,
    /// `[xmin, xmax, ymin, ymax]` of the world's obstacles (walls), m.
    bounds: [f64; 4],
}

/// One drawn task: arena index, start pose, goal.
type Drawn = (usize, Pose2, [f64; 2]);

/// Random tasks: every episode a world, a start and a goal drawn from a
/// seeded RNG, with at least `clearance` m free around both (checked with
/// the laser looking both ways) and `distance` m apart.
///
/// The trainer has one fixed goal, but what the agent sees does not depend
/// on where the world is: only the laser and the goal's distance and bearing
/// (state section of DESIGN.md). So the poses this environment reports are
/// the true poses shifted by `trainer goal - true goal`: the trainer's goal
/// then lies exactly where the true goal is relative to the robot, and
/// distances (path lengths) are unchanged.
struct RandomTasks {
    arenas: Vec<Arena>,
    rng: ChaCha8Rng,
    current: usize,
    shift: [f64; 2],
    clearance: f32,
    distance: (f64, f64),
    /// Replay these tasks (arena, start, goal) in turn instead of drawing
    /// new ones, from index `.1` (the validation set).
    fixed: Option<(Vec<Drawn>, usize)>,
}

impl RandomTasks {
    fn new(arenas: Vec<Arena>, seed: u64) -> Self {
        Self {
            arenas,
            rng: ChaCha8Rng::seed_from_u64(seed),
            current: 0,
            shift: [0.0, 0.0],
            clearance: 0.4,
            distance: (1.0, 7.0),
            fixed: None,
        }
    }

    /// A new world, start and goal.
    fn draw(&mut self) -> Result<Drawn, EnvError> {
        loop {
            self.current = self.rng.gen_range(0..self.arenas.len());
            let Some(s) = self.sample_point(None)? else { continue };
            let Some(g) = self.sample_point(Some(s))? else { continue };
            let yaw = self.rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
            return Ok((self.current, Pose2::new(s[0], s[1], yaw), g));
        }
    }

    /// Draws `n` tasks once and replays them from then on.
    fn freeze(&mut self, n: usize) -> Result<(), EnvError> {
        let tasks = (0..n).map(|_| self.draw()).collect::<Result<Vec<_>, _>>()?;
        self.fixed = Some((tasks, 0));
        Ok(())
    }

    /// Replays the frozen tasks from the first.
    fn rewind(&mut self) {
        if let Some((_, i)) = &mut self.fixed {
            *i = 0;
        }
    }

    fn shifted(&self, obs: Observation) -> Observation {
        let pose = Pose2::new(obs.pose.x + self.shift[0], obs.pose.y + self.shift[1], obs.pose.yaw);
        Observation { pose, ..obs }
    }

    /// Smallest valid range seen from `(x, y)` looking both ways, and
    /// whether the robot touches anything there.
    fn free(env: &mut SimEnv, x: f64, y: f64) -> Result<(f32, bool), EnvError> {
        let mut min = f32::INFINITY;
        let mut touching = false;
        for yaw in [0.0, std::f64::consts::PI] {
            let o = env.reset(Pose2::new(x, y, yaw), [x, y])?;
            touching |= o.collided;
            for &r in &o.ranges {
                // -inf: closer than range_min, i.e. very close.
                let r = if r == f32::NEG_INFINITY { 0.0 } else { r };
                if !r.is_nan() {
                    min = min.min(r);
                }
            }
        }
        Ok((min, touching))
    }

    fn sample_point(&mut self, near: Option<[f64; 2]>) -> Result<Option<[f64; 2]>, EnvError> {
        let margin = f64::from(self.clearance);
        for _ in 0..500 {
            let b = self.arenas[self.current].bounds;
            let x = self.rng.gen_range(b[0] + margin..b[1] - margin);
            let y = self.rng.gen_range(b[2] + margin..b[3] - margin);
            if let Some(p) = near {
                let d = (x - p[0]).hypot(y - p[1]);
                if d < self.distance.0 || d > self.distance.1 {
                    continue;
                }
            }
            let (min, touching) = Self::free(&mut self.arenas[self.current].env, x, y)?;
            if !touching && min >= self.clearance {
                return Ok(Some([x, y]));
            }
        }
        Ok(None)
    }
}

impl RobotEnv for RandomTasks {
    fn reset(&mut self, _start: Pose2, goal: [f64; 2]) -> Result<Observation, EnvError> {
        let (arena, start, g) = match &mut self.fixed {
            Some((tasks, i)) if !tasks.is_empty() => {
                let t = tasks[*i % tasks.len()];
                *i += 1;
                t
            }
            _ => self.draw()?,
        };
        self.current = arena;
        self.shift = [goal[0] - g[0], goal[1] - g[1]];
        let obs = self.arenas[arena].env.reset(start, g)?;
        Ok(self.shifted(obs))
    }

    fn start_step(&mut self, linear: f64, angular: f64) -> Result<(), EnvError> {
        self.arenas[self.current].env.start_step(linear, angular)
    }

    fn finish_step(&mut self) -> Result<Observation, EnvError> {
        let obs = self.arenas[self.current].env.finish_step()?;
        Ok(self.shifted(obs))
    }
}

/// The world of a task, or a world of `worlds/` by name.
fn arena(name: &str, seed: u64) -> Result<Arena> {
    // A task's arena has its moving obstacles (restarted every episode).
    let (path, moving) = match task(name, None) {
        Ok(t) => (t.world_path(root()), t.moving_obstacles()),
        Err(_) => (model::resolve_world(name, root()), Vec::new()),
    };
    let search = ModelSearchPath::from_env(root());
    let world = model::load_world(&path, &search)?;
    let mut b = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
    for f in world.footprint_2d() {
        let ob = report::Obstacle2d::from(&f).bounds();
        b = [b[0].min(ob[0]), b[1].max(ob[1]), b[2].min(ob[2]), b[3].max(ob[3])];
    }
    if !b.iter().all(|v| v.is_finite()) || b[1] - b[0] < 2.0 || b[3] - b[2] < 2.0 {
        // No walls (the empty world): a 6 m square, like the mixed worlds.
        b = [-3.0, 3.0, -3.0, 3.0];
    }
    let cfg = SimEnvConfig { reset_world: !moving.is_empty(), ..SimEnvConfig::default() };
    let env = SimEnv::new(simulator_with(&path, Pose2::default(), seed, moving)?, cfg)?;
    Ok(Arena { name: name.to_string(), env, bounds: b })
}

/// What `config.yaml` records of the environment of a `pd_train_sim` run.
#[derive(Debug, serde::Serialize)]
struct InProcess<'a> {
    /// The in-process simulator (`rl::SimEnv`), not ROS.
    in_process: bool,
    sim_seed: u64,
    sim_env: SimEnvConfig,
    random_tasks: Option<&'a [String]>,
}

fn train(a: &TrainArgs) -> Result<()> {
    let out = &a.out;
    let spec = task(&a.task, a.tasks.as_deref())?;
    let config_path = a.config.clone().unwrap_or_else(|| root().join("config/agent.yaml"));
    let over = Overrides { algorithm: a.algorithm, reward: a.reward, seed: a.seed, episodes: a.episodes };
    let (mut cfg, episodes) = train::resolve_config(&config_path, &over, &spec)?;
    let seed = cfg.agent.seed;
    // The simulator's seed (laser noise) is the learner's unless given, as
    // train.launch does with its one `seed` argument.
    let sim_seed = a.sim_seed.unwrap_or(seed);
    if a.random_tasks.is_some() {
        // Greedy runs of the fixed task mean nothing on random tasks;
        // --validate-every does the model selection there.
        cfg.trainer.eval_every = 0;
        if cfg.reward.shaping != pro_dueling::rl::Shaping::None {
            bail!("reward.shaping needs one task's map; it does not work with --random-tasks");
        }
    }
    let (validate_every, validate_tasks) = (a.validate_every, a.validate_tasks);
    let arenas = |seed: u64| -> Result<Option<Vec<Arena>>> {
        match &a.random_tasks {
            None => Ok(None),
            Some(list) => list.iter().map(|n| arena(n.trim(), seed)).collect::<Result<Vec<_>>>().map(Some),
        }
    };
    let mut env: Box<dyn RobotEnv> = match arenas(seed)? {
        None => Box::new(task_env(&spec, sim_seed)?),
        Some(arenas) => {
            for a in &arenas {
                println!("random tasks in {}: x {:.2}..{:.2}, y {:.2}..{:.2}", a.name, a.bounds[0], a.bounds[1], a.bounds[2], a.bounds[3]);
            }
            Box::new(RandomTasks::new(arenas, seed))
        }
    };
    // A fixed set of random tasks, drawn from another seed than training's.
    let mut validation = match (validate_every, arenas(seed ^ VALIDATION_SEED)?) {
        (0, _) => None,
        (_, None) => bail!("--validate-every needs --random-tasks"),
        (_, Some(a)) => {
            let mut v = RandomTasks::new(a, seed ^ VALIDATION_SEED);
            v.freeze(validate_tasks)?;
            Some(v)
        }
    };
    if validation.is_some() && a.resume {
        bail!("--resume does not work with --validate-every (the best validation is not checkpointed)");
    }
    let env_record = InProcess {
        in_process: true,
        sim_seed,
        sim_env: SimEnvConfig { reset_world: spec.is_dynamic(), ..SimEnvConfig::default() },
        random_tasks: a.random_tasks.as_deref(),
    };
    // Ctrl-C (or a SIGTERM) ends the run: the episode in progress is
    // dropped, the checkpoint of the ones before is what --resume continues.
    let stop = std::sync::Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, stop.clone()).context("cannot install the signal handler")?;
    }
    let console = &mut train::Stdout;
    let plan = RunPlan {
        root: root().to_path_buf(),
        task: spec.clone(),
        config: cfg,
        episodes,
        run_dir: out.clone(),
        robot: root().join("urdf/pro_dueling_burger.urdf"),
        resume: a.resume,
        overwrite: a.overwrite,
        checkpoints: a.checkpoints,
        hint: "--resume continues a run, --overwrite starts again in it".into(),
    };
    let mut run = TrainingRun::open(plan, &env_record, console)?;
    let model_path = out.join("model.safetensors");
    // Best validation so far: (goals, -mean steps of the goals), episode.
    let mut best: Option<((usize, f64), u32)> = None;
    let chunk = if validate_every == 0 { episodes } else { validate_every };
    let mut target = 0;
    while target < episodes {
        target = (target + chunk).min(episodes);
        if run.train(&mut *env, target, &stop, console)?.stopped {
            console.warn(&format!(
                "stopped after {} episodes; --resume continues from the checkpoint",
                run.trainer().episodes_done()
            ));
            return a.episode_ends.as_deref().map_or(Ok(()), |p| run.write_episode_ends(p));
        }
        let Some(v) = validation.as_mut() else { continue };
        v.rewind();
        let (mut goals, mut goal_steps) = (0usize, 0u64);
        for _ in 0..validate_tasks {
            let e = run.trainer_mut().evaluate(v)?;
            if e.outcome == pro_dueling::rl::Outcome::Goal {
                goals += 1;
                goal_steps += u64::from(e.steps);
            }
        }
        let mean = if goals > 0 { goal_steps as f64 / goals as f64 } else { f64::INFINITY };
        let score = (goals, -mean);
        let better = best.map_or(true, |(b, _)| score.0 > b.0 || (score.0 == b.0 && score.1 > b.1));
        println!("validation after {target} episodes: {goals}/{validate_tasks} goals, mean {mean:.0} steps{}", if better { " (best so far: saved)" } else { "" });
        if better {
            best = Some((score, target));
            run.trainer().save_model(&model_path)?;
        }
    }
    match best {
        Some((_, at)) => {
            run.trainer().save_model(&out.join("model_last.safetensors"))?;
            println!("model.safetensors is the network after {at} episodes (best validation); model_last.safetensors after {episodes}");
        }
        // Without --validate-every: the network of the best greedy run of
        // the task during training (trainer.eval_every), as train_node.
        None => run.keep_models(console)?,
    }
    // The greedy path on the named task (not a random one): in the training
    // simulator, as train_node does, so both give the same path.
    if a.random_tasks.is_some() {
        run.greedy_run(&mut task_env(&spec, sim_seed)?, console)?;
    } else {
        run.greedy_run(&mut *env, console)?;
    }
    if let Some(p) = a.episode_ends.as_deref() {
        run.write_episode_ends(p)?;
    }
    run.finish(true, console)
}


/// SimEnv reports contacts; navigate_node cannot see them, so neither does
/// this check.
fn without_contacts(obs: Observation) -> Observation {
    Observation { collided: false, ..obs }
}

fn drive(a: &DriveArgs) -> Result<()> {
    let spec = task(&a.task, a.tasks.as_deref())?;
    let goal = a.goal.unwrap_or(spec.goal);
    let start = a.start.unwrap_or_else(|| spec.start_pose());
    let world = match &a.world {
        None => spec.world_path(root()),
        Some(w) => model::resolve_world(w, root()),
    };
    let (spawn_after, max_steps, seed) = (a.spawn_after, a.max_steps, a.seed);
    let (policy, path) = load_policy(&a.model, root())?;
    let tolerance = policy.config().reward.goal_distance;
    let mut nav = Navigator::new(policy, NavigatorConfig { goal_tolerance: tolerance, max_steps });
    // Moving obstacles are part of the world from the start (sim_node's
    // `~task`); standing ones are spawned after `--spawn-after` steps.
    let mut env = SimEnv::new(simulator_with(&world, start, seed, spec.moving_obstacles())?, SimEnvConfig::default())?;
    let mut obs = without_contacts(env.reset(start, goal)?);
    nav.set_goal(goal);
    let mut spawned = false;
    let movers: Vec<String> = spec.moving_obstacles().into_iter().map(|m| m.name).collect();
    let mut tracks: Vec<Vec<[f64; 2]>> = vec![Vec::new(); movers.len()];
    let mut record_tracks = |sim: &Simulator| {
        for (name, track) in movers.iter().zip(tracks.iter_mut()) {
            if let Some((_, p)) = sim.models().find(|(n, _)| n == name) {
                track.push([p.translation.x, p.translation.y]);
            }
        }
    };
    record_tracks(env.simulator());
    let result = loop {
        match nav.on_observation(&obs)? {
            Some(NavStep::Drive { linear, angular, .. }) => {
                if !spawned && nav.steps() > spawn_after {
                    for ob in spec.obstacles.iter().filter(|o| o.motion.is_none()) {
                        env.simulator_mut().add_model(&ob.to_world_model())?;
                    }
                    spawned = true;
                }
                obs = without_contacts(env.step(linear, angular)?);
                record_tracks(env.simulator());
            }
            Some(NavStep::Finished(r)) => break r,
            None => bail!("navigator idle during a run"),
        }
    };
    let record = PathRecord {
        poses: result.path.iter().map(|(p, _)| *p).collect(),
        outcome: result.outcome.as_training_outcome().map(report::Outcome::from),
    };
    if let Some(csv) = &a.path_csv {
        std::fs::write(csv, record.to_csv()).with_context(|| format!("writing {}", csv.display()))?;
    }
    if let Some(png) = &a.figure {
        let search = ModelSearchPath::from_env(root());
        let world_model = model::load_world(&world, &search)?;
        let robot = model::load_robot_with(&root().join("urdf/pro_dueling_burger.urdf"), &search)?;
        let map = report::WorldMap2d::from_task(&world_model, &spec, robot.footprint_radius(), tolerance);
        let mut paths = vec![report::plot::LabeledPath {
            label: format!("robot: {:?} in {} steps", result.outcome, result.steps).to_lowercase(),
            points: record.poses.iter().map(|p| [p.x, p.y]).collect(),
            color: 0,
        }];
        for (i, (name, track)) in movers.iter().zip(&tracks).enumerate() {
            paths.push(report::plot::LabeledPath { label: format!("{name} (track)"), points: track.clone(), color: 1 + i % 5 });
            // Where it was when the run ended: a short stub the size of the obstacle.
            if let Some(&[x, y]) = track.last() {
                paths.push(report::plot::LabeledPath {
                    label: format!("{name} at the end"),
                    points: (0..=16).map(|k| {
                        let a = f64::from(k) * std::f64::consts::TAU / 16.0;
                        [x + 0.15 * a.cos(), y + 0.15 * a.sin()]
                    }).collect(),
                    color: 1 + i % 5,
                });
            }
        }
        let title = format!("{} (seed {seed}): robot path, moving obstacles' tracks", spec.name);
        report::plot::plot_paths(png, &map, &paths, None, &title, report::plot::PlotSize::default())?;
        eprintln!("figure: {}", png.display());
    }
    eprintln!("model {} in {} (task {}, its obstacles after {spawn_after} steps)", path.display(), world.display(), spec.name);
    println!("{}", serde_json::to_string_pretty(&result)?);
    Ok(())
}

/// Drives the model greedily through the validation tasks of `--seed`
/// (what `train --validate-every` scores) and prints one letter per task.
fn validate(a: &ValidateArgs) -> Result<()> {
    let (seed, n, max_steps) = (a.seed, a.validate_tasks, a.max_steps);
    let arenas = a.random_tasks.iter().map(|t| arena(t.trim(), seed ^ VALIDATION_SEED)).collect::<Result<Vec<_>>>()?;
    let mut env = RandomTasks::new(arenas, seed ^ VALIDATION_SEED);
    env.freeze(n)?;
    let (policy, _) = load_policy(&a.model, root())?;
    let tolerance = policy.config().reward.goal_distance;
    let mut nav = Navigator::new(policy, NavigatorConfig { goal_tolerance: tolerance, max_steps });
    let (mut letters, mut goals) = (String::new(), 0);
    for _ in 0..n {
        let mut obs = without_contacts(env.reset(Pose2::default(), [0.0, 0.0])?);
        nav.set_goal([0.0, 0.0]);
        let r = loop {
            match nav.on_observation(&obs)? {
                Some(NavStep::Drive { linear, angular, .. }) => obs = without_contacts(env.step(linear, angular)?),
                Some(NavStep::Finished(r)) => break r,
                None => bail!("navigator idle during a run"),
            }
        };
        goals += usize::from(r.outcome == NavOutcome::Goal);
        letters.push(r.outcome.as_str().chars().next().unwrap_or('?').to_ascii_uppercase());
    }
    println!("{goals}/{n} goals: {letters}");
    Ok(())
}

fn main() {
    pro_dueling::cli_log::init("pd_train_sim");
    let cli = Cli::parse();
    match model::package_root() {
        Ok(dir) => {
            ROOT.set(dir).expect("set once");
        }
        Err(e) => {
            eprintln!("pd_train_sim: {e}");
            std::process::exit(1);
        }
    }
    let result = match &cli.command {
        Command::Train(a) => train(a),
        Command::Drive(a) => drive(a),
        Command::Validate(a) => validate(a),
    };
    if let Err(e) = result {
        eprintln!("pd_train_sim: {e:#}");
        std::process::exit(1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Command, clap::Error> {
        Cli::try_parse_from(std::iter::once("pd_train_sim").chain(args.iter().copied())).map(|c| c.command)
    }

    fn train_args(args: &[&str]) -> TrainArgs {
        let all: Vec<&str> = ["train", "--out", "DIR"].iter().chain(args).copied().collect();
        match parse(&all) {
            Ok(Command::Train(a)) => a,
            other => panic!("{all:?}: {other:?}"),
        }
    }

    #[test]
    fn command_and_usage_block_agree() {
        pro_dueling::cli_doc::check::<Cli>(include_str!("train_sim.rs"));
    }

    #[test]
    fn misspelled_and_unknown_options_are_errors() {
        for args in [
            &["train", "--out", "DIR", "--episode", "5"][..],
            &["drive", "--model", "M", "--path_csv", "p.csv"],
            &["validate", "--model", "M", "--random-tasks", "empty", "--validate-every", "5"],
            &["train", "--out", "DIR", "extra"],
            &["navigate", "--model", "M"],
        ] {
            let e = parse(args).expect_err(&format!("{args:?} parsed"));
            assert!(matches!(e.kind(), clap::error::ErrorKind::UnknownArgument | clap::error::ErrorKind::InvalidSubcommand), "{args:?}: {e}");
        }
    }

    #[test]
    fn required_options_and_bad_values_are_errors() {
        for args in [
            &["train"][..],
            &["drive"],
            &["validate", "--model", "M"],
            &["train", "--out", "DIR", "--episodes", "many"],
            &["train", "--out", "DIR", "--algorithm", "ppo"],
            &["train", "--out", "DIR", "--overwrite", "yes"],
            &["drive", "--model", "M", "--start", "1,2"],
            &["drive", "--model", "M", "--goal", "1,x"],
        ] {
            assert!(parse(args).is_err(), "{args:?} parsed");
        }
    }

    #[test]
    fn train_defaults_are_those_of_the_config_and_task() {
        let a = train_args(&[]);
        assert_eq!(a.out, PathBuf::from("DIR"));
        assert_eq!(a.task, "mixed1");
        assert!(a.tasks.is_none() && a.config.is_none() && a.episodes.is_none());
        assert!(a.seed.is_none() && a.sim_seed.is_none() && a.algorithm.is_none() && a.reward.is_none());
        assert!(!a.overwrite && a.random_tasks.is_none());
        assert_eq!((a.validate_every, a.validate_tasks), (0, 30));
    }

    #[test]
    fn train_options_parse_as_scripts_give_them() {
        // scripts/experiment.sh, models/trained/*/PROVENANCE.md.
        let a = train_args(&[
            "--task", "u_shape", "--algorithm", "dqn", "--seed", "3", "--sim-seed", "4", "--episodes", "800",
            "--reward", "sparse", "--random-tasks", "discrete, u_shape,empty", "--validate-every", "50",
            "--validate-tasks", "60",
        ]);
        assert_eq!((a.task.as_str(), a.algorithm, a.reward), ("u_shape", Some(Algorithm::Dqn), Some(RewardKind::Sparse)));
        assert_eq!((a.seed, a.sim_seed, a.episodes), (Some(3), Some(4), Some(800)));
        assert_eq!(a.random_tasks.as_deref(), Some(&["discrete".to_string(), " u_shape".into(), "empty".into()][..]));
        assert_eq!((a.validate_every, a.validate_tasks), (50, 60));
        assert!(train_args(&["--overwrite", "true"]).overwrite);
        assert!(!train_args(&["--overwrite", "false"]).overwrite);
        assert!(train_args(&["--overwrite", "--seed", "2"]).overwrite);
        assert!(train_args(&["--seed", "2", "--overwrite"]).overwrite);
    }

    #[test]
    fn drive_takes_comma_lists_with_negative_numbers() {
        let Ok(Command::Drive(a)) = parse(&["drive", "--model", "runs/r", "--start", "-2.5,-2.5, 0.785", "--goal", "-1,2"]) else {
            panic!("drive did not parse");
        };
        assert_eq!(a.start, Some(Pose2::new(-2.5, -2.5, 0.785)));
        assert_eq!(a.goal, Some([-1.0, 2.0]));
        assert_eq!((a.task.as_str(), a.spawn_after, a.max_steps, a.seed), ("corridor", 10, 1000, 0));
        assert!(a.world.is_none() && a.path_csv.is_none() && a.figure.is_none());
    }

    #[test]
    fn validate_defaults() {
        let Ok(Command::Validate(a)) = parse(&["validate", "--model", "M", "--random-tasks", "mixed1,empty"]) else {
            panic!("validate did not parse");
        };
        assert_eq!(a.random_tasks, ["mixed1", "empty"]);
        assert_eq!((a.seed, a.validate_tasks, a.max_steps), (1, 30, 400));
    }
}
