//! The ROS layer's error type.

use std::path::PathBuf;

/// Everything that can go wrong in `src/ros/`. Each variant names what it was
/// doing and on which name (parameter, topic, service, file).
#[derive(Debug, thiserror::Error)]
pub enum RosError {
    /// A `~` parameter has the wrong type or an invalid value.
    #[error("parameter {name}: {reason}")]
    Param { name: String, reason: String },
    /// A rosrust call (publish, subscribe, advertise, connect) failed.
    #[error("cannot {action} {name}: {reason}")]
    Ros {
        action: &'static str,
        name: String,
        reason: String,
    },
    /// A description file the node was pointed at is missing or unreadable.
    #[error("{}: {reason}", path.display())]
    File { path: PathBuf, reason: String },
    /// A robot, world or spawned model description is missing or broken
    /// (the model layer's error names the file and element). Boxed, like the
    /// two below, to keep `Result<_, RosError>` small.
    #[error(transparent)]
    Model(Box<crate::model::ModelError>),
    /// The simulator refused a robot, world or request.
    #[error(transparent)]
    Sim(Box<crate::sim::SimError>),
    /// The learner refused a model file or an observation (its error names
    /// the file, or the field and value).
    #[error(transparent)]
    Rl(Box<crate::rl::RlError>),
    /// A message field that cannot be used (non-finite pose, bad quaternion).
    #[error("{field}: {reason}")]
    BadMessage { field: String, reason: String },
}

impl From<crate::model::ModelError> for RosError {
    fn from(e: crate::model::ModelError) -> Self {
        RosError::Model(Box::new(e))
    }
}

impl From<crate::model::PackageNotFound> for RosError {
    fn from(e: crate::model::PackageNotFound) -> Self {
        RosError::Param { name: "~package_root".into(), reason: e.to_string() }
    }
}

impl From<crate::nav::NavError> for RosError {
    fn from(e: crate::nav::NavError) -> Self {
        use crate::nav::NavError;
        match e {
            NavError::Param { name, reason } => RosError::Param { name, reason },
            NavError::File { path, reason } => RosError::File { path, reason },
            NavError::Rl(e) => RosError::Rl(e),
        }
    }
}

impl From<crate::sim::SimError> for RosError {
    fn from(e: crate::sim::SimError) -> Self {
        RosError::Sim(Box::new(e))
    }
}

impl From<crate::rl::RlError> for RosError {
    fn from(e: crate::rl::RlError) -> Self {
        RosError::Rl(Box::new(e))
    }
}

impl RosError {
    /// Wraps a rosrust error (they are not `std::error::Error + Send + Sync`
    /// in a way thiserror can hold, so the text is kept).
    pub fn ros(action: &'static str, name: &str, err: impl std::fmt::Display) -> Self {
        RosError::Ros {
            action,
            name: name.to_string(),
            reason: err.to_string(),
        }
    }
}
