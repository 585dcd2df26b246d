//! The learner, without ROS: state builder, rewards, Q-network, replay,
//! agents (DQN, Pro-Dueling and the ablations), checkpoints, and the training
//! loop over any [`RobotEnv`].

pub mod action;
pub mod agent;
pub mod env;
pub mod error;
pub mod learner;
pub mod network;
pub mod replay;
pub mod reward;
pub mod schedule;
pub mod state;

pub use action::ActionConfig;
pub use env::{Observation, RobotEnv};
pub use error::{EnvError, RlError};
pub use reward::{Outcome, RewardConfig, RewardKind};
pub use state::{StateBuilder, StateConfig};
