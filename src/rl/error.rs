//! The learner's error type: one enum for the whole `rl` layer.

use std::path::PathBuf;

/// Errors of the environment behind [`crate::rl::RobotEnv`]. The ROS client and
/// the in-process simulator both report through this type so that the trainer
/// can tell a dead simulator from a bad configuration.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    /// The environment did not answer in time (a ROS topic or service).
    #[error("environment timed out after {waited_s:.1} s waiting for {what}")]
    Timeout { what: String, waited_s: f64 },
    /// The backend failed (simulator error, ROS connection lost, ...).
    #[error("environment backend `{backend}` failed: {message}")]
    Backend { backend: String, message: String },
    /// The environment produced an observation that cannot be used.
    #[error("invalid observation: {reason}")]
    InvalidObservation { reason: String },
}

/// Errors of the `rl` layer. Every variant names what was wrong and where.
#[derive(Debug, thiserror::Error)]
pub enum RlError {
    /// A configuration value is out of its valid range.
    #[error("invalid configuration `{field}` = {value}: {reason}")]
    Config {
        field: String,
        value: String,
        reason: String,
    },
    /// A configuration file could not be parsed.
    #[error("cannot parse {path}: {message}")]
    ConfigParse { path: PathBuf, message: String },
    /// A file could not be read or written.
    #[error("I/O error on {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A checkpoint file is malformed or does not match the configuration.
    #[error("checkpoint {path}: {reason}")]
    Checkpoint { path: PathBuf, reason: String },
    /// An input vector has the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    Dimension {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    /// An action index outside the action space.
    #[error("action {action} out of range (the action space has {n_actions} actions)")]
    Action { action: usize, n_actions: usize },
    /// Training produced a non-finite loss (diverged).
    #[error("training diverged at learning step {step}: loss = {loss}")]
    Diverged { step: u64, loss: f32 },
    /// The environment failed.
    #[error(transparent)]
    Env(#[from] EnvError),
    /// A callback of the trainer (the run-directory writer) failed.
    #[error("episode callback failed at episode {episode}: {message}")]
    Callback { episode: u32, message: String },
}

impl RlError {
    /// Shorthand for [`RlError::Config`].
    pub fn config(field: &str, value: impl std::fmt::Display, reason: &str) -> Self {
        RlError::Config {
            field: field.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }

    /// Checks a value that applies from a run's Nth goal on and its count,
    /// set both or neither (`reward.late_heading` with
    /// `late_heading_from_goals`, ...): `valid` says which values are
    /// allowed, `rule` says it in the error.
    pub fn check_from_goals(
        (key, value): (&str, Option<f64>),
        valid: impl Fn(f64) -> bool,
        rule: &str,
        (goals_key, goals): (&str, Option<u32>),
    ) -> Result<(), Self> {
        if let Some(v) = value.filter(|v| !valid(*v)) {
            return Err(Self::config(key, v, rule));
        }
        if goals == Some(0) {
            return Err(Self::config(goals_key, 0, "must be > 0 or null"));
        }
        match (value, goals) {
            (Some(v), None) => Err(Self::config(key, v, &format!("needs {goals_key}"))),
            (None, Some(n)) => Err(Self::config(goals_key, n, &format!("needs {key}"))),
            _ => Ok(()),
        }
    }
}
