//! The training loop over any [`RobotEnv`]: per step act -> env.step ->
//! reward -> store -> learn; one [`EpisodeRecord`] per finished episode to a
//! callback (the run-directory writer); checkpoints every K episodes and at
//! the end; resume from a checkpoint; greedy evaluation.

use super::agent::Agent;
use super::config::{RlConfig, TrainerConfig, HINDSIGHT_COLLISION_BACK};
use super::env::{Observation, RobotEnv};
use super::outcome::Outcome;
use super::record::{episodes_since_goal, fewest_goal_steps, has_converged, timeouts_in_a_row_since_goal, EpisodeRecord, EvalPoint, EvalResult, Progress, RunEnd};
use super::checkpoint::{Restored, Saved};
use super::reward::Shaping;
use super::state::wrap_angle;
use super::task::{Task, TaskLogic};
use super::RlError;
use super::network::QNetwork;
use crate::model::{GeodesicField, Pose2, World};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Agent plus task plus progress: everything a training run needs.
#[derive(Debug, Clone)]
pub struct Trainer {
    cfg: RlConfig,
    task: Task,
    agent: Agent,
    records: Vec<EpisodeRecord>,
    logic: TaskLogic,
    checkpoint_path: Option<PathBuf>,
    state: Vec<f32>,
    next_state: Vec<f32>,
    /// Distance field of `reward.shaping: geodesic` (set by the caller, who
    /// has the world).
    shaping_field: Option<Arc<GeodesicField>>,
    /// Greedy runs made during training, in order.
    evals: Vec<EvalPoint>,
    /// The best of them and its evaluated network's parameters ([`Agent::evaluated`]).
    best: Option<(EvalPoint, Vec<f32>)>,
}

/// The distance field `cfg` asks for, if any: geodesic distance to `goal`
/// in `world` for a disc of `robot_radius` m on a 5 cm grid.
pub fn shaping_field(cfg: &RlConfig, world: &World, goal: [f64; 2], robot_radius: f64) -> Option<Arc<GeodesicField>> {
    match cfg.reward.shaping {
        Shaping::None => None,
        Shaping::Geodesic => Some(Arc::new(GeodesicField::to_goal(world, goal, robot_radius, 0.05, None))),
    }
}

/// Whether the next training episode is relabelled too (the hindsight
/// rescue, [`TrainerConfig::hindsight_until_goals`]), after these records:
/// fewer goals than `hindsight_until_goals`, and `hindsight_after_misses`
/// misses in a row or `hindsight_after_timeouts` timeouts in a row since
/// the last goal.
pub fn hindsight_due(cfg: &TrainerConfig, records: &[EpisodeRecord]) -> bool {
    let goals = records.iter().filter(|r| r.outcome == Outcome::Goal).count();
    cfg.hindsight_until_goals.is_some_and(|n| goals < n as usize)
        && (episodes_since_goal(records) >= cfg.hindsight_after_misses
            || cfg.hindsight_after_timeouts.is_some_and(|k| timeouts_in_a_row_since_goal(records) >= k))
}

fn dist(a: &Pose2, b: &Pose2) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

impl Trainer {
    /// A fresh run of `task` with the configuration's agent.
    pub fn new(cfg: RlConfig, task: Task) -> Result<Self, RlError> {
        let cfg = cfg.resolved();
        cfg.validate()?;
        let agent = cfg.build_agent()?;
        Self::from_parts(cfg, task, agent, Vec::new())
    }

    pub(crate) fn from_parts(
        cfg: RlConfig,
        task: Task,
        agent: Agent,
        records: Vec<EpisodeRecord>,
    ) -> Result<Self, RlError> {
        if task.max_steps == 0 {
            return Err(RlError::config("task.max_steps", task.max_steps, "must be > 0"));
        }
        let logic = TaskLogic::new(&cfg)?;
        let dim = logic.state_dim();
        if agent.shape().input != dim || agent.shape().actions != logic.actions().len() {
            return Err(RlError::Dimension {
                what: "agent network vs. state/action configuration",
                expected: dim,
                got: agent.shape().input,
            });
        }
        Ok(Self {
            cfg,
            task,
            agent,
            records,
            logic,
            checkpoint_path: None,
            state: vec![0.0; dim],
            next_state: vec![0.0; dim],
            shaping_field: None,
            evals: Vec::new(),
            best: None,
        })
    }

    /// Continues a run from a checkpoint written by [`Self::save_checkpoint`]:
    /// same agent, replay, RNG, counters and records; the configuration and
    /// task are the checkpoint's.
    pub fn resume(path: &Path) -> Result<Self, RlError> {
        let r: Restored = super::checkpoint::load_trainer(path)?;
        let mut tr = Self::from_parts(r.cfg, r.task, r.agent, r.records)?;
        tr.evals = r.evals;
        tr.best = r.best;
        Ok(tr)
    }

    /// Where [`Self::run`] writes checkpoints (`None`: nowhere).
    pub fn set_checkpoint_path(&mut self, path: Option<PathBuf>) {
        self.checkpoint_path = path;
    }

    /// Writes a checkpoint now (atomically; see [`super::checkpoint`]).
    pub fn save_checkpoint(&self, path: &Path) -> Result<(), RlError> {
        let saved = Saved {
            cfg: &self.cfg,
            task: &self.task,
            agent: &self.agent,
            records: &self.records,
            evals: &self.evals,
            best: self.best.as_ref(),
        };
        super::checkpoint::save_trainer(&saved, path)
    }

    /// Writes the evaluated network alone (for `navigate_node` and PyTorch):
    /// the online network, or its average with `agent.act_average` or
    /// `agent.eval_average` ([`Agent::evaluated`]).
    pub fn save_model(&self, path: &Path) -> Result<(), RlError> {
        super::checkpoint::save_model(self.agent.evaluated(), &self.cfg, path)
    }

    /// Writes the network of [`Self::best`] (the evaluated network when no
    /// greedy run has reached the goal yet); `true` when it was the best one.
    pub fn save_best_model(&self, path: &Path) -> Result<bool, RlError> {
        match &self.best {
            Some((_, params)) => {
                let net = QNetwork::from_params(*self.agent.shape(), params.clone())
                    .ok_or_else(|| RlError::config("best network", params.len(), "does not fit the agent's shape"))?;
                super::checkpoint::save_model(&net, &self.cfg, path)?;
                Ok(true)
            }
            None => {
                self.save_model(path)?;
                Ok(false)
            }
        }
    }

    /// The greedy runs made during training ([`TrainerConfig::eval_every`](super::TrainerConfig::eval_every)).
    pub fn evals(&self) -> &[EvalPoint] {
        &self.evals
    }

    /// The best greedy run so far (see [`EvalPoint::beats`]), whose network
    /// [`Self::save_best_model`] writes and [`Self::evaluate_best`] drives.
    pub fn best(&self) -> Option<&EvalPoint> {
        self.best.as_ref().map(|(p, _)| p)
    }

    /// [`Self::evaluate`] with the network of [`Self::best`] (the evaluated
    /// network when there is none); the agent is left as it was.
    pub fn evaluate_best<E: RobotEnv + ?Sized>(&mut self, env: &mut E) -> Result<EvalResult, RlError> {
        let Some((_, params)) = &self.best else {
            return self.evaluate(env);
        };
        let mut net = QNetwork::from_params(*self.agent.shape(), params.clone())
            .ok_or_else(|| RlError::config("best network", params.len(), "does not fit the agent's shape"))?;
        self.agent.swap_evaluated(&mut net);
        let result = self.evaluate(env);
        self.agent.swap_evaluated(&mut net);
        result
    }

    /// Greedy run due after `self.episodes_done()` episodes of a run of
    /// `episodes`, not made yet.
    fn eval_due(&self, episodes: u32) -> bool {
        let every = self.cfg.trainer.eval_every;
        let done = self.episodes_done();
        every > 0
            && done > 0
            && (done % every == 0 || done >= episodes)
            && self.evals.last().is_none_or(|e| e.episode != done)
    }

    /// Makes the greedy run of [`TrainerConfig::eval_every`](super::TrainerConfig::eval_every) and keeps the
    /// network if it is the best so far.
    fn periodic_eval<E: RobotEnv + ?Sized>(&mut self, env: &mut E) -> Result<bool, RlError> {
        let runs = self.cfg.trainer.eval_runs.max(1);
        let mut point = EvalPoint {
            episode: self.episodes_done(),
            runs,
            goals: 0,
            outcome: Outcome::Goal,
            steps: 0.0,
            total_reward: 0.0,
            path_length_m: 0.0,
            goal_steps: None,
        };
        let mut goal_steps = 0u64;
        for _ in 0..runs {
            let e = self.evaluate(env)?;
            if e.outcome == Outcome::Goal {
                point.goals += 1;
                goal_steps += u64::from(e.steps);
            } else if point.outcome == Outcome::Goal {
                point.outcome = e.outcome;
            }
            point.steps += f64::from(e.steps) / f64::from(runs);
            point.total_reward += e.total_reward / f64::from(runs);
            point.path_length_m += e.path_length_m / f64::from(runs);
        }
        if point.goals > 0 {
            point.goal_steps = Some(goal_steps as f64 / f64::from(point.goals));
        }
        let best = point.beats(fewest_goal_steps(&self.evals), self.cfg.trainer.keep_within);
        if best {
            self.best = Some((point.clone(), self.agent.evaluated().params().to_vec()));
        }
        self.evals.push(point);
        Ok(best)
    }

    /// The resolved configuration.
    pub fn config(&self) -> &RlConfig {
        &self.cfg
    }

    /// The task.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The agent.
    pub fn agent(&self) -> &Agent {
        &self.agent
    }

    /// The agent, mutable.
    pub fn agent_mut(&mut self) -> &mut Agent {
        &mut self.agent
    }

    /// Records of all finished episodes of the run (across resumes).
    pub fn records(&self) -> &[EpisodeRecord] {
        &self.records
    }

    /// Number of finished episodes (the next episode's number).
    pub fn episodes_done(&self) -> u32 {
        self.records.len() as u32
    }

    /// Trains until `episodes` episodes of the run are finished (counting
    /// those before a resume), calling `on_progress` after each episode and
    /// each greedy run, and writing a checkpoint every
    /// `trainer.checkpoint_every` episodes and at the end.
    ///
    /// The callback runs before the checkpoint, so after a crash the CSV may
    /// hold rows past the checkpoint: truncate to [`Self::episodes_done`] of
    /// the resumed trainer. `stop` is polled every step; a stop mid-episode
    /// drops that episode (not recorded, no checkpoint: the last checkpoint
    /// stays consistent) and returns `stopped = true`.
    ///
    /// Greedy runs ([`TrainerConfig::eval_every`](super::TrainerConfig::eval_every)) follow the checkpoint of
    /// their episode and are checkpointed themselves; one that fails (the
    /// environment died) is made again by the next call, before the next
    /// training episode, so a resumed or retried run makes the same ones.
    pub fn run<E: RobotEnv + ?Sized>(
        &mut self,
        env: &mut E,
        episodes: u32,
        on_progress: &mut dyn FnMut(Progress<'_>) -> Result<(), RlError>,
        stop: Option<&AtomicBool>,
    ) -> Result<RunEnd, RlError> {
        let mut run = 0;
        let stopped = |s: Option<&AtomicBool>| s.is_some_and(|f| f.load(Ordering::Relaxed));
        loop {
            if self.eval_due(episodes) {
                if stopped(stop) {
                    return Ok(RunEnd { episodes_run: run, stopped: true });
                }
                let best = self.periodic_eval(env)?;
                let point = self.evals.last().expect("just pushed").clone();
                on_progress(Progress::Eval { point: &point, best })?;
                if let Some(p) = &self.checkpoint_path {
                    self.save_checkpoint(p)?;
                }
            }
            if self.episodes_done() >= episodes {
                break;
            }
            if stopped(stop) {
                return Ok(RunEnd { episodes_run: run, stopped: true });
            }
            let Some(rec) = self.run_episode_inner(env, stop)? else {
                return Ok(RunEnd { episodes_run: run, stopped: true });
            };
            run += 1;
            on_progress(Progress::Episode(&rec))?;
            let due = self.episodes_done() % self.cfg.trainer.checkpoint_every == 0
                || self.episodes_done() >= episodes;
            if due {
                if let Some(p) = &self.checkpoint_path {
                    self.save_checkpoint(p)?;
                }
            }
        }
        Ok(RunEnd { episodes_run: run, stopped: false })
    }

    /// Runs one training episode and records it.
    pub fn run_episode<E: RobotEnv + ?Sized>(&mut self, env: &mut E) -> Result<EpisodeRecord, RlError> {
        match self.run_episode_inner(env, None)? {
            Some(r) => Ok(r),
            None => unreachable!("no stop flag given"),
        }
    }

    /// Sets the distance field `reward.shaping: geodesic` needs: the task's
    /// world, its goal (see [`shaping_field`]). Not saved in checkpoints; set
    /// it again after a resume.
    pub fn set_shaping_field(&mut self, field: Option<Arc<GeodesicField>>) {
        self.shaping_field = field;
    }

    /// The potential `Phi` of a pose (0 without shaping).
    fn potential(&self, p: &Pose2) -> Result<f64, RlError> {
        match self.cfg.reward.shaping {
            Shaping::None => Ok(0.0),
            Shaping::Geodesic => match &self.shaping_field {
                Some(f) => Ok(-self.cfg.reward.shaping_weight * f.distance([p.x, p.y])),
                None => Err(RlError::config(
                    "reward.shaping",
                    "geodesic",
                    "needs the world's distance field: the trainer's caller must set it (set_shaping_field)",
                )),
            },
        }
    }

    fn run_episode_inner<E: RobotEnv + ?Sized>(
        &mut self,
        env: &mut E,
        stop: Option<&AtomicBool>,
    ) -> Result<Option<EpisodeRecord>, RlError> {
        let t0 = Instant::now();
        let goal = self.task.goal;
        // Steps of an episode given up before (a dead simulator, a stop) are
        // not joined to this one's n-step returns.
        self.agent.abandon_episode();
        let goals_so_far = self.records.iter().filter(|r| r.outcome == Outcome::Goal).count();
        if let Some(after) = self.cfg.agent.after_convergence {
            self.agent.set_switched(match after.from_goals {
                Some(k) => goals_so_far >= k as usize,
                None => has_converged(&self.records),
            });
        }
        let from = |limit: Option<u32>| limit.is_some_and(|n| goals_so_far >= n as usize);
        self.agent.use_late_floor(from(self.cfg.agent.exploration.late_end_from_goals));
        let reward = &self.cfg.reward;
        self.logic.set_heading(reward.late_heading.filter(|_| from(reward.late_heading_from_goals)).unwrap_or(reward.heading));
        let epsilon = self.agent.epsilon();
        let mut start = self.task.start;
        let spread = self.cfg.trainer.start_yaw_spread;
        let before = |limit: Option<u32>| limit.map_or(true, |n| goals_so_far < n as usize);
        let exploration = &self.cfg.agent.exploration;
        let holds_begun = exploration.hold_from_goals.map_or(true, |n| goals_so_far >= n as usize);
        self.agent.allow_holds(holds_begun && before(exploration.hold_until_goals));
        if spread > 0.0 && before(self.cfg.trainer.start_yaw_until_goals) {
            start.yaw = wrap_angle(start.yaw + self.agent.draw_symmetric(spread));
        }
        let obs = env.reset(start, goal)?;
        self.logic.observe(&obs, goal, &mut self.state)?;
        // The observations and actions a hindsight episode replays.
        let hindsight = hindsight_due(&self.cfg.trainer, &self.records);
        let mut trace: Vec<Observation> = Vec::new();
        let mut taken: Vec<usize> = Vec::new();
        if hindsight {
            trace.push(obs.clone());
        }
        let mut pose = obs.pose;
        let mut phi = self.potential(&pose)?;
        let (mut steps, mut ret, mut path_len) = (0u32, 0.0f64, 0.0f64);
        let (mut loss_sum, mut loss_n) = (0.0f64, 0u32);
        let mut outcome = Outcome::Timeout;
        let mut since_random: Option<u32> = None;
        while steps < self.task.max_steps {
            if stop.is_some_and(|f| f.load(Ordering::Relaxed)) {
                return Ok(None);
            }
            let a = self.agent.act(&self.state)?;
            since_random = if self.agent.last_action_random() { Some(0) } else { since_random.map(|k| k + 1) };
            let (v, w) = self.logic.actions().command(a)?;
            // Learn while the environment steps: a remote simulator (ROS
            // lockstep) computes the period on the other core meanwhile. The
            // learning step samples the replay before this step's transition
            // is stored; that ordering is the same for every environment, so
            // runs stay deterministic.
            env.start_step(v, w)?;
            if let Some(s) = self.agent.learn()? {
                loss_sum += s.loss as f64;
                loss_n += 1;
            }
            let obs = env.finish_step()?;
            let f = self.logic.observe(&obs, goal, &mut self.next_state)?;
            let j = self.logic.judge(&f, obs.collided);
            if hindsight {
                trace.push(obs.clone());
                taken.push(a);
            }
            // The step limit ends the episode as a terminal one only with
            // trainer.timeout_terminal; else it is a truncation.
            let ends = j.terminal.is_some()
                || (self.cfg.trainer.timeout_terminal && steps + 1 == self.task.max_steps);
            // Shaping: gamma * Phi(s') - Phi(s), Phi = 0 in terminal states.
            let next_phi = if ends { 0.0 } else { self.potential(&obs.pose)? };
            let shaped = self.cfg.agent.gamma * next_phi - phi;
            phi = next_phi;
            // The agent learns from scaled rewards; the record keeps paper
            // units and leaves the shaping out.
            let r = ((j.reward + shaped) * self.logic.learning_scale()) as f32;
            self.agent.observe(&self.state, a, r, &self.next_state, ends)?;
            steps += 1;
            ret += j.reward;
            path_len += dist(&pose, &obs.pose);
            pose = obs.pose;
            std::mem::swap(&mut self.state, &mut self.next_state);
            if let Some(o) = j.terminal {
                outcome = o;
                break;
            }
        }
        self.agent.end_episode()?;
        if hindsight {
            self.store_hindsight(&trace, &taken, outcome)?;
        }
        let wall = t0.elapsed().as_secs_f64();
        let rec = EpisodeRecord {
            episode: self.records.len() as u32,
            steps,
            total_reward: ret,
            outcome,
            epsilon,
            mean_loss: (loss_n > 0).then(|| loss_sum / loss_n as f64),
            wall_time_s: wall,
            env_steps_per_s: if wall > 0.0 { steps as f64 / wall } else { 0.0 },
            path_length_m: path_len,
            learn_steps: self.agent.counters().learn_steps,
            end_pose: Some(pose),
            steps_since_random: since_random,
        };
        self.records.push(rec.clone());
        let exploration = &self.cfg.agent.exploration;
        let goals = goals_so_far + usize::from(rec.outcome == Outcome::Goal);
        if exploration.restarts_after(episodes_since_goal(&self.records))
            && exploration.restart_from_goals.is_none_or(|n| goals >= n as usize)
        {
            self.agent.restart_exploration();
        }
        Ok(Some(rec))
    }

    /// Stores a training episode that missed the goal again, as if the goal
    /// had been where it ended ([`TrainerConfig::hindsight_until_goals`](super::TrainerConfig::hindsight_until_goals)):
    /// `trace` holds its observations from the reset on, `taken` its
    /// actions. The states and Eq. 5 are those of the new goal; the episode
    /// ends at its first step within `c_d` of it.
    fn store_hindsight(&mut self, trace: &[Observation], taken: &[usize], outcome: Outcome) -> Result<(), RlError> {
        let end = match outcome {
            Outcome::Goal => return Ok(()),
            Outcome::Collision => trace.len().checked_sub(1 + HINDSIGHT_COLLISION_BACK),
            Outcome::Timeout => trace.len().checked_sub(1),
        };
        let Some(end) = end.filter(|&e| e > 0) else {
            return Ok(());
        };
        let goal = [trace[end].pose.x, trace[end].pose.y];
        if dist(&trace[0].pose, &trace[end].pose) < self.cfg.reward.goal_distance {
            return Ok(());
        }
        let scale = self.logic.learning_scale();
        self.logic.observe(&trace[0], goal, &mut self.state)?;
        for (obs, &a) in trace[1..=end].iter().zip(taken) {
            let f = self.logic.observe(obs, goal, &mut self.next_state)?;
            let j = self.logic.judge(&f, obs.collided);
            let terminal = j.terminal.is_some();
            self.agent.observe_uncounted(&self.state, a, (j.reward * scale) as f32, &self.next_state, terminal)?;
            std::mem::swap(&mut self.state, &mut self.next_state);
            if terminal {
                break;
            }
        }
        self.agent.end_hindsight_episode()
    }

    /// Greedy run of the task (epsilon 0, nothing stored or learned, the
    /// agent's RNG untouched).
    pub fn evaluate<E: RobotEnv + ?Sized>(&mut self, env: &mut E) -> Result<EvalResult, RlError> {
        let goal = self.task.goal;
        let obs = env.reset(self.task.start, goal)?;
        self.logic.observe(&obs, goal, &mut self.state)?;
        let mut path = vec![obs.pose];
        let (mut steps, mut ret, mut len) = (0u32, 0.0f64, 0.0f64);
        let mut outcome = Outcome::Timeout;
        while steps < self.task.max_steps {
            let a = self.agent.greedy_evaluated(&self.state)?;
            let (v, w) = self.logic.actions().command(a)?;
            let obs = env.step(v, w)?;
            let f = self.logic.observe(&obs, goal, &mut self.state)?;
            let j = self.logic.judge(&f, obs.collided);
            steps += 1;
            ret += j.reward;
            len += dist(path.last().unwrap_or(&obs.pose), &obs.pose);
            path.push(obs.pose);
            if let Some(o) = j.terminal {
                outcome = o;
                break;
            }
        }
        Ok(EvalResult {
            outcome,
            steps,
            total_reward: ret,
            path,
            path_length_m: len,
        })
    }
}

#[cfg(test)]
mod tests;
