//! The training loop over any [`RobotEnv`]: per step act -> env.step ->
//! reward -> store -> learn; one [`EpisodeRecord`] per finished episode to a
//! callback (the run-directory writer); checkpoints every K episodes and at
//! the end; resume from a checkpoint; greedy evaluation.

use super::agent::Agent;
use super::config::RlConfig;
use super::env::RobotEnv;
use super::outcome::Outcome;
use super::record::{episodes_since_goal, fewest_goal_steps, EpisodeRecord, EvalPoint, EvalResult, Progress, RunEnd};
use super::checkpoint::{Restored, Saved};
use super::reward::Shaping;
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
    /// The best of them and its online network's parameters.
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

    /// Writes the online network alone (for `navigate_node` and PyTorch).
    pub fn save_model(&self, path: &Path) -> Result<(), RlError> {
        super::checkpoint::save_model(self.agent.online(), &self.cfg, path)
    }

    /// Writes the network of [`Self::best`] (the online network when no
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

    /// [`Self::evaluate`] with the network of [`Self::best`] (the online
    /// network when there is none); the agent is left as it was.
    pub fn evaluate_best<E: RobotEnv + ?Sized>(&mut self, env: &mut E) -> Result<EvalResult, RlError> {
        let Some((_, params)) = &self.best else {
            return self.evaluate(env);
        };
        let mut net = QNetwork::from_params(*self.agent.shape(), params.clone())
            .ok_or_else(|| RlError::config("best network", params.len(), "does not fit the agent's shape"))?;
        std::mem::swap(&mut self.agent.learner.online, &mut net);
        let result = self.evaluate(env);
        std::mem::swap(&mut self.agent.learner.online, &mut net);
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
        };
        for _ in 0..runs {
            let e = self.evaluate(env)?;
            if e.outcome == Outcome::Goal {
                point.goals += 1;
            } else if point.outcome == Outcome::Goal {
                point.outcome = e.outcome;
            }
            point.steps += f64::from(e.steps) / f64::from(runs);
            point.total_reward += e.total_reward / f64::from(runs);
            point.path_length_m += e.path_length_m / f64::from(runs);
        }
        let best = point.beats(fewest_goal_steps(&self.evals), self.cfg.trainer.keep_within);
        if best {
            self.best = Some((point.clone(), self.agent.online().params().to_vec()));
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
        let epsilon = self.agent.epsilon();
        let obs = env.reset(self.task.start, goal)?;
        self.logic.observe(&obs, goal, &mut self.state)?;
        let mut pose = obs.pose;
        let mut phi = self.potential(&pose)?;
        let (mut steps, mut ret, mut path_len) = (0u32, 0.0f64, 0.0f64);
        let (mut loss_sum, mut loss_n) = (0.0f64, 0u32);
        let mut outcome = Outcome::Timeout;
        while steps < self.task.max_steps {
            if stop.is_some_and(|f| f.load(Ordering::Relaxed)) {
                return Ok(None);
            }
            let a = self.agent.act(&self.state)?;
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
            // Shaping: gamma * Phi(s') - Phi(s), Phi = 0 in terminal states.
            let next_phi = if j.terminal.is_some() { 0.0 } else { self.potential(&obs.pose)? };
            let shaped = self.cfg.agent.gamma * next_phi - phi;
            phi = next_phi;
            // The agent learns from scaled rewards; the record keeps paper
            // units and leaves the shaping out.
            let r = ((j.reward + shaped) * self.logic.learning_scale()) as f32;
            self.agent
                .observe(&self.state, a, r, &self.next_state, j.terminal.is_some())?;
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
        };
        self.records.push(rec.clone());
        if self.cfg.agent.exploration.restarts_after(episodes_since_goal(&self.records)) {
            self.agent.restart_exploration();
        }
        Ok(Some(rec))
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
            let a = self.agent.greedy(&self.state)?;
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
mod tests {
    use super::*;
    use crate::rl::agent::Algorithm;
    use crate::rl::test_env::KinematicEnv;

    fn small_cfg(algorithm: Algorithm) -> RlConfig {
        let mut c = RlConfig::default();
        c.agent.algorithm = algorithm;
        c.agent.hidden = [24, 16];
        c.agent.batch_size = 16;
        c.agent.learning_starts = 32;
        c.agent.target_update_every = 20;
        c.agent.replay.capacity = 300;
        c.agent.exploration.decay = 0.7;
        c.trainer.max_steps = 60;
        c
    }

    fn small_task() -> Task {
        Task { start: Pose2::new(-1.0, -1.0, 0.3), goal: [1.0, 1.0], max_steps: 60 }
    }

    fn small_env() -> KinematicEnv {
        KinematicEnv::new(3.0, vec![(0.0, 0.0, 0.3)])
    }

    fn temp_dir(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("pd_rl_{tag}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn assert_same_agent(a: &Agent, b: &Agent) {
        assert_eq!(a.online().params(), b.online().params());
        assert_eq!(a.target().params(), b.target().params());
        assert_eq!(a.learner.adam, b.learner.adam);
        assert_eq!(a.replay, b.replay);
        assert_eq!(a.counters(), b.counters());
        assert_eq!(a.rng, b.rng);
    }

    /// A record without its wall-clock fields, floats as bits.
    type Stripped = (u32, u32, u64, Outcome, u64, Option<u64>, u64);

    fn strip(r: &[EpisodeRecord]) -> Vec<Stripped> {
        r.iter()
            .map(|r| (r.episode, r.steps, r.total_reward.to_bits(), r.outcome, r.epsilon.to_bits(), r.mean_loss.map(f64::to_bits), r.learn_steps))
            .collect()
    }

    #[test]
    fn geodesic_shaping_changes_learning_not_the_records() {
        let mut cfg = small_cfg(Algorithm::ProDueling);
        cfg.reward.shaping = Shaping::Geodesic;
        // Without the field the run says what is missing.
        let mut t = Trainer::new(cfg.clone(), small_task()).unwrap();
        let e = t.run(&mut small_env(), 1, &mut |_| Ok(()), None).unwrap_err();
        assert!(e.to_string().contains("reward.shaping"), "{e}");

        let open = World { name: "open".into(), models: Vec::new(), source: Default::default() };
        let field = shaping_field(&cfg, &open, small_task().goal, 0.105).expect("geodesic asks for a field");
        assert!(shaping_field(&small_cfg(Algorithm::ProDueling), &open, [0.0, 0.0], 0.105).is_none());
        let mut shaped = Trainer::new(cfg, small_task()).unwrap();
        shaped.set_shaping_field(Some(field));
        let mut plain = Trainer::new(small_cfg(Algorithm::ProDueling), small_task()).unwrap();
        shaped.run(&mut small_env(), 6, &mut |_| Ok(()), None).unwrap();
        plain.run(&mut small_env(), 6, &mut |_| Ok(()), None).unwrap();
        // Episode 0 is pure exploration: same actions, and the record keeps
        // the unshaped return.
        let (a, b) = (&shaped.records()[0], &plain.records()[0]);
        assert_eq!((a.steps, a.total_reward, a.outcome), (b.steps, b.total_reward, b.outcome));
        // What the agent learned from differs.
        let losses = |t: &Trainer| t.records().iter().map(|r| r.mean_loss).collect::<Vec<_>>();
        assert_ne!(losses(&shaped), losses(&plain));
    }

    #[test]
    fn checkpoint_round_trip_continues_identically() {
        for alg in [Algorithm::ProDueling, Algorithm::Dqn] {
            let dir = temp_dir(&format!("ckpt_{}", alg.as_str()));
            let path = dir.join("checkpoints/last.safetensors");
            let mut a = Trainer::new(small_cfg(alg), small_task()).unwrap();
            a.set_checkpoint_path(Some(path.clone()));
            a.run(&mut small_env(), 5, &mut |_| Ok(()), None).unwrap();
            assert!(a.agent().counters().learn_steps > 0, "learning must have started");
            assert!(path.exists() && path.with_extension("json").exists());
            assert!(!dir.join("checkpoints/last.safetensors.tmp").exists());

            let mut b = Trainer::resume(&path).unwrap();
            assert_same_agent(&a.agent, &b.agent);
            assert_eq!(b.episodes_done(), 5);
            assert_eq!(strip(a.records()), strip(b.records()));
            assert_eq!(b.config(), a.config());

            // Same greedy actions on many states.
            for k in 0..50 {
                let s: Vec<f32> = (0..14).map(|i| ((k * 14 + i) as f32 * 0.77).sin().abs()).collect();
                assert_eq!(a.agent_mut().greedy(&s).unwrap(), b.agent_mut().greedy(&s).unwrap());
            }
            // Training continues bit-identically.
            a.run(&mut small_env(), 9, &mut |_| Ok(()), None).unwrap();
            b.run(&mut small_env(), 9, &mut |_| Ok(()), None).unwrap();
            assert_same_agent(&a.agent, &b.agent);
            assert_eq!(strip(a.records()), strip(b.records()));
            let _ = std::fs::remove_dir_all(&dir);
        }
    }

    /// `exploration.restart_after`: after every 3 timeouts in a row epsilon
    /// starts again from `restart_epsilon`; the restart is in the checkpoint,
    /// so a resumed run goes on identically.
    #[test]
    fn episodes_without_a_goal_restart_exploration_across_a_resume() {
        let dir = temp_dir("restart");
        let path = dir.join("checkpoints/last.safetensors");
        let mut cfg = small_cfg(Algorithm::ProDueling);
        cfg.agent.exploration.unit = crate::rl::schedule::DecayUnit::Step;
        cfg.agent.exploration.decay = 0.9;
        cfg.agent.exploration.restart_after = Some(3);
        cfg.agent.exploration.restart_epsilon = 0.5;
        cfg.trainer.eval_every = 0;
        // A goal out of reach in 8 steps: every episode times out.
        let task = Task { start: Pose2::new(-1.0, -1.0, 0.3), goal: [1.0, 1.0], max_steps: 8 };
        let env = || KinematicEnv::new(3.0, vec![]);
        let mut a = Trainer::new(cfg, task).unwrap();
        a.set_checkpoint_path(Some(path.clone()));
        a.run(&mut env(), 4, &mut |_| Ok(()), None).unwrap();
        let mut b = Trainer::resume(&path).unwrap();
        assert_eq!(b.agent().counters(), a.agent().counters());
        a.run(&mut env(), 7, &mut |_| Ok(()), None).unwrap();
        b.run(&mut env(), 7, &mut |_| Ok(()), None).unwrap();
        assert!(a.records().iter().all(|r| r.outcome == Outcome::Timeout && r.steps == 8));
        let eps: Vec<f64> = a.records().iter().map(|r| r.epsilon).collect();
        assert_eq!(eps[0], 1.0);
        assert!((eps[1] - 0.9f64.powi(8)).abs() < 1e-12, "{eps:?}");
        assert_eq!((eps[3], eps[6]), (0.5, 0.5), "restarted after episodes 3 and 6: {eps:?}");
        assert!((eps[4] - 0.5 * 0.9f64.powi(8)).abs() < 1e-12, "{eps:?}");
        assert_eq!(strip(a.records()), strip(b.records()));
        assert_same_agent(&a.agent, &b.agent);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn eval_point_order() {
        let p = |outcome, steps| {
            let goals = if outcome == Outcome::Goal { 3 } else { 2 };
            EvalPoint { episode: 0, runs: 3, goals, outcome, steps, total_reward: 0.0, path_length_m: 0.0 }
        };
        // Within 0: fewer steps than every earlier goal.
        assert!(p(Outcome::Goal, 90.0).beats(None, 0.0));
        assert!(!p(Outcome::Timeout, 400.0).beats(None, 0.0), "only goals in every run can be kept");
        assert!(p(Outcome::Goal, 90.0).beats(Some(91.0), 0.0));
        assert!(!p(Outcome::Goal, 90.0).beats(Some(90.0), 0.0), "a tie keeps the earlier network");
        assert!(!p(Outcome::Goal, 90.0).beats(Some(50.0), 0.0));
        // Within 5 %: a later network up to 5 % longer than the shortest so far replaces it.
        assert!(p(Outcome::Goal, 90.0).beats(Some(90.0), 0.05));
        assert!(p(Outcome::Goal, 104.9).beats(Some(100.0), 0.05));
        assert!(!p(Outcome::Goal, 105.0).beats(Some(100.0), 0.05));
        assert!(!p(Outcome::Collision, 5.0).beats(Some(300.0), 0.05));
        // Only evaluations that reached the goal in every run set the bar.
        let evals = [p(Outcome::Collision, 50.0), p(Outcome::Goal, 120.0), p(Outcome::Goal, 100.0), p(Outcome::Timeout, 400.0)];
        assert_eq!(fewest_goal_steps(&evals), Some(100.0));
        assert_eq!(fewest_goal_steps(&evals[..1]), None);
        assert!(p(Outcome::Goal, 300.0).beats(fewest_goal_steps(&evals[..1]), 0.0));
        assert_eq!(
            p(Outcome::Goal, 250.6).to_string(),
            "greedy runs after 0 episodes: 3/3 reached the goal, mean 251 steps, 0.00 m"
        );
    }

    /// A trainer whose task's goal is one step ahead, evaluated every 5
    /// episodes with 2 greedy runs, with `keep_within`.
    fn one_step_goal_trainer(keep_within: f64) -> Trainer {
        let mut cfg = small_cfg(Algorithm::ProDueling);
        cfg.trainer.eval_every = 5;
        cfg.trainer.eval_runs = 2;
        cfg.trainer.keep_within = keep_within;
        cfg.agent.learning_starts = 4;
        cfg.agent.batch_size = 4;
        let task = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [0.22, 0.0], max_steps: 60 };
        Trainer::new(cfg, task).unwrap()
    }

    /// With `keep_within` above 0, each later evaluation nearly as short as
    /// the shortest so far takes over: here every goal is one step, so the
    /// kept network is that of the last evaluation that reached it, and
    /// `evals.csv` marks each one that took over.
    #[test]
    fn a_later_network_nearly_as_short_replaces_the_kept_one() {
        let mut tr = one_step_goal_trainer(0.05);
        tr.run(&mut KinematicEnv::new(3.0, vec![]), 32, &mut |_| Ok(()), None).unwrap();
        let goals: Vec<&EvalPoint> = tr.evals().iter().filter(|e| e.outcome == Outcome::Goal).collect();
        assert!(goals.len() >= 2, "fewer than two greedy runs reached the goal: {:?}", tr.evals());
        assert!(goals.iter().all(|e| e.steps == 1.0));
        assert_eq!(tr.best(), goals.last().copied());
        let rows = crate::report::eval_rows(tr.evals(), 0.05);
        let marked: Vec<u32> = rows.iter().filter(|r| r.best).map(|r| r.episode).collect();
        assert_eq!(marked, goals.iter().map(|e| e.episode).collect::<Vec<_>>());
        let strict = crate::report::eval_rows(tr.evals(), 0.0);
        assert_eq!(strict.iter().filter(|r| r.best).count(), 1, "with keep_within 0 only the first goal is marked");
    }

    #[test]
    fn greedy_runs_keep_the_best_network_across_a_resume() {
        let dir = temp_dir("best");
        let path = dir.join("checkpoints/last.safetensors");
        // A goal one step ahead: every greedy run reaches it in one step, so
        // with keep_within 0 the first evaluation stays the best (a tie
        // keeps the earlier network) while learning goes on changing the
        // network.
        let env = || KinematicEnv::new(3.0, vec![]);
        let mut tr = one_step_goal_trainer(0.0);
        tr.set_checkpoint_path(Some(path.clone()));
        let mut seen = Vec::new();
        tr.run(&mut env(), 32, &mut |p| {
            if let Progress::Eval { point, best } = p {
                seen.push((point.episode, best));
            }
            Ok(())
        }, None)
        .unwrap();
        // Every 3 episodes and at the end of the run, reported and kept.
        let at: Vec<u32> = tr.evals().iter().map(|e| e.episode).collect();
        assert_eq!(at, vec![5, 10, 15, 20, 25, 30, 32]);
        assert_eq!(seen.iter().map(|s| s.0).collect::<Vec<_>>(), at);
        // The kept network is the first of the fewest-step goals.
        let goals: Vec<&EvalPoint> = tr.evals().iter().filter(|e| e.outcome == Outcome::Goal).collect();
        assert!(!goals.is_empty(), "the greedy policy never reached the goal: {:?}", tr.evals());
        assert!(tr.evals().iter().all(|e| e.runs == 2 && (e.outcome == Outcome::Goal) == (e.goals == 2)));
        let min = goals.iter().map(|e| e.steps).fold(f64::INFINITY, f64::min);
        let first = (*goals.iter().find(|e| e.steps == min).unwrap()).clone();
        assert_eq!((first.episode, first.steps), (5, 1.0));
        assert_ne!(tr.agent().online().params(), &tr.best.as_ref().unwrap().1[..], "learning went on after the kept network");
        assert_eq!(tr.best(), Some(&first));
        assert_eq!(seen.iter().filter(|s| s.1).last().unwrap().0, first.episode);
        // Driving the kept network again (the environment is deterministic)
        // gives the same run; the agent itself is untouched.
        let before = tr.agent().online().params().to_vec();
        let again = tr.evaluate_best(&mut env()).unwrap();
        assert_eq!((again.outcome, f64::from(again.steps)), (first.outcome, first.steps));
        assert_eq!(tr.agent().online().params(), &before[..]);
        // The model file holds the kept network.
        let model = dir.join("model.safetensors");
        assert!(tr.save_best_model(&model).unwrap());
        let (net, _) = crate::rl::checkpoint::load_network(&model).unwrap();
        assert_eq!(net.params(), &tr.best.as_ref().unwrap().1[..]);
        // A resumed trainer has the same greedy runs and best network, and
        // makes no greedy run twice.
        let mut back = Trainer::resume(&path).unwrap();
        assert_eq!(back.evals(), tr.evals());
        assert_eq!(back.best, tr.best);
        back.run(&mut env(), 32, &mut |_| Ok(()), None).unwrap();
        assert_eq!(back.evals().len(), 7);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_same_state_gives_the_same_file_bytes() {
        let dir = temp_dir("bytes");
        let mut tr = Trainer::new(small_cfg(Algorithm::ProDueling), small_task()).unwrap();
        tr.run(&mut small_env(), 3, &mut |_| Ok(()), None).unwrap();
        // safetensors takes the metadata as a HashMap, whose order differs
        // between maps; five writes would almost surely differ without the
        // sorted header.
        let (ck0, m0) = (dir.join("c0.safetensors"), dir.join("m0.safetensors"));
        tr.save_checkpoint(&ck0).unwrap();
        tr.save_model(&m0).unwrap();
        for k in 1..5 {
            let (ck, m) = (dir.join(format!("c{k}.safetensors")), dir.join(format!("m{k}.safetensors")));
            tr.save_checkpoint(&ck).unwrap();
            tr.save_model(&m).unwrap();
            assert_eq!(std::fs::read(&ck).unwrap(), std::fs::read(&ck0).unwrap());
            assert_eq!(std::fs::read(&m).unwrap(), std::fs::read(&m0).unwrap());
        }
        // Still a valid safetensors file, data aligned to 8 bytes, keys sorted.
        let bytes = std::fs::read(&ck0).unwrap();
        let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
        assert_eq!(n % 8, 0);
        let header = std::str::from_utf8(&bytes[8..8 + n]).unwrap();
        let (c, f, s) = (header.find("\"config\"").unwrap(), header.find("\"format\"").unwrap(), header.find("\"state\"").unwrap());
        assert!(c < f && f < s, "metadata keys not sorted: {}", &header[..80]);
        assert!(header.find("\"adam.exp_avg.fc1.bias\"").unwrap() < header.find("\"online.fc1.bias\"").unwrap());
        let st = safetensors::SafeTensors::deserialize(&bytes).unwrap();
        assert!(st.names().contains(&"replay.states"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Overwrites every value of tensor `name` in the safetensors file at
    /// `path` with NaN.
    fn poison(path: &Path, name: &str) {
        let mut bytes = std::fs::read(path).unwrap();
        let (start, len) = {
            let st = safetensors::SafeTensors::deserialize(&bytes).unwrap();
            let data = st.tensor(name).unwrap().data();
            (data.as_ptr() as usize - bytes.as_ptr() as usize, data.len())
        };
        for c in bytes[start..start + len].chunks_exact_mut(4) {
            c.copy_from_slice(&f32::NAN.to_le_bytes());
        }
        std::fs::write(path, bytes).unwrap();
    }

    #[test]
    fn non_finite_checkpoints_and_models_are_refused_by_name() {
        let dir = temp_dir("nan");
        let mut tr = Trainer::new(small_cfg(Algorithm::ProDueling), small_task()).unwrap();
        tr.run(&mut small_env(), 2, &mut |_| Ok(()), None).unwrap();
        for tensor in ["online.fc1.weight", "target.advantage.bias", "adam.exp_avg_sq.fc2.weight", "replay.rewards", "replay.states"] {
            let ck = dir.join("ck.safetensors");
            tr.save_checkpoint(&ck).unwrap();
            poison(&ck, tensor);
            // Before: an index-out-of-bounds panic in the first train step.
            let e = Trainer::resume(&ck).err().expect("a NaN checkpoint must not load").to_string();
            assert!(e.contains("ck.safetensors") && e.contains(tensor) && e.contains("non-finite"), "{e}");
            assert_eq!(e.lines().count(), 1, "{e}");
        }
        let m = dir.join("model.safetensors");
        tr.save_model(&m).unwrap();
        poison(&m, "online.fc2.weight");
        let e = crate::rl::Policy::load(&m).err().expect("a NaN model must not load").to_string();
        assert!(e.contains("model.safetensors") && e.contains("online.fc2.weight") && e.contains("non-finite"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn model_file_loads_as_policy() {
        let dir = temp_dir("model");
        let mut tr = Trainer::new(small_cfg(Algorithm::ProDueling), small_task()).unwrap();
        tr.run(&mut small_env(), 2, &mut |_| Ok(()), None).unwrap();
        let path = dir.join("model.safetensors");
        tr.save_model(&path).unwrap();
        let mut policy = crate::rl::Policy::load(&path).unwrap();
        let mut env = small_env();
        let obs = env.reset(small_task().start, small_task().goal).unwrap();
        let d = policy.decide(&obs, small_task().goal).unwrap();
        let mut logic = TaskLogic::new(tr.config()).unwrap();
        let mut s = vec![0.0; 14];
        logic.observe(&obs, small_task().goal, &mut s).unwrap();
        assert_eq!(d.action, tr.agent_mut().greedy(&s).unwrap());
        assert_eq!((d.linear, d.angular), tr.config().actions.command(d.action).unwrap());
        assert_eq!(d.done, None);
        // The tensor names a PyTorch user sees.
        let bytes = std::fs::read(&path).unwrap();
        let st = safetensors::SafeTensors::deserialize(&bytes).unwrap();
        let mut names = st.names();
        names.sort();
        assert_eq!(
            names,
            vec![
                "online.advantage.bias",
                "online.advantage.weight",
                "online.fc1.bias",
                "online.fc1.weight",
                "online.fc2.bias",
                "online.fc2.weight",
                "online.value.bias",
                "online.value.weight"
            ]
        );
        // A policy can also be read from a checkpoint.
        let ck = dir.join("ck.safetensors");
        tr.save_checkpoint(&ck).unwrap();
        let mut p2 = crate::rl::Policy::load(&ck).unwrap();
        assert_eq!(p2.decide(&obs, small_task().goal).unwrap().action, d.action);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn bad_checkpoints_are_named_errors() {
        let dir = temp_dir("badck");
        let missing = dir.join("nope.safetensors");
        assert!(matches!(Trainer::resume(&missing), Err(RlError::Io { .. })));
        let junk = dir.join("junk.safetensors");
        std::fs::write(&junk, b"not a safetensors file at all").unwrap();
        assert!(matches!(Trainer::resume(&junk), Err(RlError::Checkpoint { .. })));
        // A model file is not a checkpoint.
        let tr = Trainer::new(small_cfg(Algorithm::Dqn), small_task()).unwrap();
        let model = dir.join("model.safetensors");
        tr.save_model(&model).unwrap();
        match Trainer::resume(&model) {
            Err(RlError::Checkpoint { path, reason }) => {
                assert_eq!(path, model);
                assert!(reason.contains("format"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn episodes_end_and_timeouts_bootstrap() {
        // Collision: drive straight into the wall of a small arena.
        let mut c = small_cfg(Algorithm::ProDueling);
        c.agent.exploration.start = 0.0;
        c.agent.exploration.end = 0.0;
        let task = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [-0.9, 0.0], max_steps: 60 };
        let mut tr = Trainer::new(c.clone(), task).unwrap();
        let mut env = KinematicEnv::new(1.0, vec![]);
        let rec = tr.run_episode(&mut env).unwrap();
        assert_ne!(rec.outcome, Outcome::Goal);
        let store = tr.agent().replay().store();
        let last = store.len() - 1;
        match rec.outcome {
            Outcome::Collision => assert_eq!(store.terminals[last], 1),
            Outcome::Timeout => {
                assert_eq!(rec.steps, 60);
                // Truncation: stored as non-terminal so the target bootstraps.
                assert_eq!(store.terminals[last], 0);
            }
            Outcome::Goal => unreachable!(),
        }
        // Goal: start inside the goal radius of a goal straight ahead.
        let near = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [0.22, 0.0], max_steps: 60 };
        let mut tr = Trainer::new(c.clone(), near).unwrap();
        let rec = tr.run_episode(&mut KinematicEnv::new(3.0, vec![])).unwrap();
        assert_eq!((rec.outcome, rec.steps), (Outcome::Goal, 1));
        // The record is in paper units (C + r_goal), the replay in learning units.
        assert_eq!(rec.total_reward, 201.0);
        let store = tr.agent().replay().store();
        assert_eq!(store.terminals[0], 1);
        assert_eq!(store.rewards[0], (201.0 * 0.005) as f32);
        // Timeout: a 3-step limit in an open arena.
        let short = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [1.0, 1.0], max_steps: 3 };
        let mut tr = Trainer::new(c, short).unwrap();
        let rec = tr.run_episode(&mut KinematicEnv::new(3.0, vec![])).unwrap();
        assert_eq!((rec.outcome, rec.steps), (Outcome::Timeout, 3));
        assert_eq!(tr.agent().replay().store().terminals[..3], [0, 0, 0]);
        // Chords of arcs of 0.03 m: slightly shorter than 0.09 m when turning.
        assert!(rec.path_length_m > 0.089 && rec.path_length_m <= 0.09 + 1e-9, "{}", rec.path_length_m);
    }

    #[test]
    fn stop_flag_drops_partial_episode() {
        let stop = AtomicBool::new(false);
        let mut tr = Trainer::new(small_cfg(Algorithm::Dqn), small_task()).unwrap();
        let mut n = 0;
        let s = tr
            .run(&mut small_env(), 10, &mut |_| {
                n += 1;
                if n == 2 {
                    stop.store(true, Ordering::Relaxed);
                }
                Ok(())
            }, Some(&stop))
            .unwrap();
        assert_eq!(s, RunEnd { episodes_run: 2, stopped: true });
        assert_eq!(tr.episodes_done(), 2);
        assert_eq!(tr.agent().counters().episodes, 2);
        // A failing callback stops the run with its error.
        let mut tr = Trainer::new(small_cfg(Algorithm::Dqn), small_task()).unwrap();
        let r = tr.run(&mut small_env(), 3, &mut |p| match p {
            Progress::Episode(rec) => Err(RlError::Callback { episode: rec.episode, message: "disk full".into() }),
            Progress::Eval { .. } => Ok(()),
        }, None);
        assert!(matches!(r, Err(RlError::Callback { episode: 0, .. })));
    }
}
