//! The learner, without ROS: state builder, rewards, Q-network, replay,
//! agents (DQN, Pro-Dueling and the ablations), checkpoints, and the training
//! loop over any [`RobotEnv`].
//!
//! Typical use (the ROS trainer does the same over its environment client):
//! ```no_run
//! # use pro_dueling::rl::*;
//! # use pro_dueling::model::Pose2;
//! # fn demo(env: &mut dyn RobotEnv) -> Result<(), RlError> {
//! let cfg = RlConfig::load(std::path::Path::new("config/agent.yaml"))?;
//! let task = Task { start: Pose2::new(-2.5, -2.5, 0.0), goal: [2.0, 2.0], max_steps: cfg.trainer.max_steps };
//! let mut trainer = Trainer::new(cfg, task)?;
//! trainer.set_checkpoint_path(Some("run/checkpoints/last.safetensors".into()));
//! trainer.run(env, 200, &mut |p| {
//!     match p {
//!         Progress::Episode(rec) => println!("{rec:?}"),
//!         Progress::Eval { point, best } => println!("greedy: {point:?} (best: {best})"),
//!     }
//!     Ok(())
//! }, None)?;
//! // The network of the best greedy run during training (trainer.eval_every).
//! let eval = trainer.evaluate_best(env)?;
//! trainer.save_best_model(std::path::Path::new("run/model.safetensors"))?;
//! # let _ = eval; Ok(()) }
//! ```

pub mod action;
pub mod agent;
pub mod checkpoint;
pub mod config;
pub mod env;
pub mod error;
pub mod learner;
pub mod network;
mod nstep;
pub mod outcome;
pub mod policy;
pub mod record;
pub mod replay;
pub mod reward;
pub mod schedule;
pub mod sim_env;
pub mod state;
pub mod task;
pub mod trainer;

#[cfg(test)]
pub(crate) mod test_env;

pub use action::ActionConfig;
pub use agent::{AfterConvergence, Agent, AgentConfig, Algorithm, Counters, NStepCut, RestartPoint};
pub use config::{RlConfig, TrainerConfig};
pub use env::{Observation, RobotEnv};
pub use error::{EnvError, RlError};
pub use learner::{LearnStats, LossKind};
pub use network::{Aggregation, Head, NetworkShape};
pub use policy::{Decision, Policy};
pub use outcome::Outcome;
pub use reward::{CollisionRays, RewardConfig, RewardKind, Shaping};
pub use schedule::EpsilonSchedule;
pub use sim_env::{SimEnv, SimEnvConfig};
pub use state::{StateBuilder, StateConfig};
pub use task::{Task, TaskLogic};
pub use record::{episodes_since_goal, fewest_goal_steps, has_converged, timeouts_in_a_row_since_goal, EpisodeRecord, EvalPoint, EvalResult, Progress, RunEnd};
pub use trainer::{hindsight_due, shaping_field, Trainer};
