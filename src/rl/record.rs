//! What a training run records: one [`EpisodeRecord`] per finished
//! episode, one [`EvalPoint`] per greedy evaluation during training (each
//! made of [`EvalResult`]s), and what [`Trainer::run`](super::Trainer::run)
//! reports ([`Progress`]) and returns ([`RunEnd`]). Plain data: the
//! checkpoint keeps it, the report writes it.

use super::outcome::Outcome;
use crate::model::Pose2;
use serde::{Deserialize, Serialize};

/// One finished training episode, as the trainer records it (and its
/// checkpoints keep). Its row in the run directory's `episodes.csv` is a
/// `report::EpisodeRow`: these columns but `path_length_m`, `learn_steps`,
/// `end_pose` and `steps_since_random` (those two go to `pd_train_sim
/// train --episode-ends`), plus the run's rolling success rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// Episode number, from 0.
    pub episode: u32,
    /// Control steps taken.
    pub steps: u32,
    /// Undiscounted sum of rewards.
    #[serde(rename = "return")]
    pub total_reward: f64,
    pub outcome: Outcome,
    /// Exploration rate used during the episode.
    pub epsilon: f64,
    /// Mean training loss over the episode's learning steps (`None` before
    /// learning starts).
    pub mean_loss: Option<f64>,
    /// Wall-clock duration of the episode, seconds.
    pub wall_time_s: f64,
    /// Environment steps per wall-clock second during the episode
    /// (including learning).
    pub env_steps_per_s: f64,
    /// Distance driven, metres (sum of straight segments between poses).
    pub path_length_m: f64,
    /// Learning steps taken so far in the run.
    pub learn_steps: u64,
    /// The robot's pose at the episode's end (where it reached the goal,
    /// collided or timed out); `None` in checkpoints of older versions.
    #[serde(default)]
    pub end_pose: Option<Pose2>,
    /// Actions taken after the episode's last random one (0: the last
    /// action was random); `None` when every action was greedy (and in
    /// checkpoints of older versions). Tells a collision that exploration
    /// caused from one the greedy policy drove into.
    #[serde(default)]
    pub steps_since_random: Option<u32>,
}

/// A greedy (epsilon = 0, no learning) run of the task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalResult {
    pub outcome: Outcome,
    pub steps: u32,
    #[serde(rename = "return")]
    pub total_reward: f64,
    /// Robot poses from the start to the end, one per control step.
    pub path: Vec<Pose2>,
    pub path_length_m: f64,
}

/// One greedy evaluation during training ([`TrainerConfig::eval_every`](super::TrainerConfig::eval_every),
/// [`TrainerConfig::eval_runs`](super::TrainerConfig::eval_runs) runs): a row of `RUN/evals.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalPoint {
    /// Training episodes finished when the evaluation was made.
    pub episode: u32,
    /// Greedy runs made, and how many reached the goal.
    pub runs: u32,
    pub goals: u32,
    /// [`Outcome::Goal`] when every run reached the goal, else the outcome
    /// of the first run that did not.
    pub outcome: Outcome,
    /// Means over the runs.
    pub steps: f64,
    #[serde(rename = "return")]
    pub total_reward: f64,
    pub path_length_m: f64,
    /// Mean steps of the runs that reached the goal (`None` when none did;
    /// absent in checkpoints of older versions). Not `steps` when a run
    /// failed: a collision after 95 steps pulls the mean of two 290-step
    /// goals down to 225, which reads like a shorter way.
    #[serde(default)]
    pub goal_steps: Option<f64>,
}

impl EvalPoint {
    /// `true` when `self`, made after the evaluations that `fewest_before`
    /// sums up, replaces the kept network: every run reached the goal, and
    /// either no earlier evaluation did ([`fewest_goal_steps`] is `None`) or
    /// `self`'s mean steps are below `fewest_before * (1 + within)`. With
    /// `within = 0` that is "fewer steps than any earlier", a tie keeping the
    /// earlier network; with `within > 0` a later network nearly as short
    /// replaces an earlier one ([`TrainerConfig::keep_within`](super::TrainerConfig::keep_within)).
    pub fn beats(&self, fewest_before: Option<f64>, within: f64) -> bool {
        if self.outcome != Outcome::Goal {
            return false;
        }
        match fewest_before {
            None => true,
            Some(f) => self.steps < f * (1.0 + within),
        }
    }
}

/// Training episodes since the last one that reached the goal (all of them
/// when none did).
pub fn episodes_since_goal(records: &[EpisodeRecord]) -> u32 {
    let n = records.iter().rev().take_while(|r| r.outcome != Outcome::Goal).count();
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// The most training episodes in a row that ended by timeout since the
/// last one that reached the goal (among all of them when none did): the
/// signature of the heading-reward trap, a network that wanders without
/// touching anything (README, "What the trap is"), where a search still
/// ends in collisions now and then.
pub fn timeouts_in_a_row_since_goal(records: &[EpisodeRecord]) -> u32 {
    let (mut longest, mut run) = (0usize, 0usize);
    for r in records.iter().rev().take_while(|r| r.outcome != Outcome::Goal) {
        run = if r.outcome == Outcome::Timeout { run + 1 } else { 0 };
        longest = longest.max(run);
    }
    u32::try_from(longest).unwrap_or(u32::MAX)
}

/// The fewest mean steps of the evaluations in which every run reached the
/// goal (`None` when there is none).
pub fn fewest_goal_steps(evals: &[EvalPoint]) -> Option<f64> {
    evals.iter().filter(|e| e.outcome == Outcome::Goal).map(|e| e.steps).reduce(f64::min)
}

/// The log line of an evaluation: `greedy runs after 40 episodes: 3/3
/// reached the goal, mean 251 steps, 7.51 m`; when some but not all runs
/// did, their own mean follows (`2/3 reached the goal (in 290 steps), mean
/// 225 steps, ...`).
impl std::fmt::Display for EvalPoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "greedy runs after {} episodes: {}/{} reached the goal", self.episode, self.goals, self.runs)?;
        if let (Some(g), true) = (self.goal_steps, self.goals < self.runs) {
            write!(f, " (in {g:.0} steps)")?;
        }
        write!(f, ", mean {:.0} steps, {:.2} m", self.steps, self.path_length_m)
    }
}

/// Something [`Trainer::run`] reports to its caller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Progress<'a> {
    /// A training episode finished (one `episodes.csv` row).
    Episode(&'a EpisodeRecord),
    /// A greedy run finished; `best` when its network is the new
    /// [`Trainer::best`].
    Eval { point: &'a EvalPoint, best: bool },
}

/// How a call of [`Trainer::run`] ended (not a run's summary of results:
/// that is `report::RunSummary`, `summary.json`).
#[derive(Debug, Clone, PartialEq)]
pub struct RunEnd {
    /// Episodes finished in this call.
    pub episodes_run: u32,
    /// `true` when the stop flag ended the run early.
    pub stopped: bool,
}

/// Episodes in the window of the README's convergence definition.
pub const CONVERGENCE_WINDOW: usize = 20;
/// Goals that window needs (90 % of 20).
pub const CONVERGENCE_GOALS: usize = 18;

/// Whether some [`CONVERGENCE_WINDOW`] training episodes in a row hold at
/// least [`CONVERGENCE_GOALS`] goals: the README's convergence, which
/// `report::convergence_index` dates (with its default options).
pub fn has_converged(records: &[EpisodeRecord]) -> bool {
    records
        .windows(CONVERGENCE_WINDOW)
        .any(|w| w.iter().filter(|r| r.outcome == Outcome::Goal).count() >= CONVERGENCE_GOALS)
}
