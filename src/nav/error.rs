//! The navigation core's error type.

use std::path::PathBuf;

/// A parameter, file or model the navigation core cannot use. Each variant
/// names the parameter or file; `ros::RosError` wraps them one for one, so
/// the node prints the same words.
#[derive(Debug, thiserror::Error)]
pub enum NavError {
    /// A `~` parameter has the wrong type or an invalid value.
    #[error("parameter {name}: {reason}")]
    Param { name: String, reason: String },
    /// A file the node was pointed at is missing or unreadable.
    #[error("{}: {reason}", path.display())]
    File { path: PathBuf, reason: String },
    /// The learner refused a model file (its error names the file).
    #[error(transparent)]
    Rl(Box<crate::rl::RlError>),
}

impl From<crate::rl::RlError> for NavError {
    fn from(e: crate::rl::RlError) -> Self {
        NavError::Rl(Box::new(e))
    }
}

impl From<crate::model::PackageNotFound> for NavError {
    fn from(e: crate::model::PackageNotFound) -> Self {
        NavError::Param { name: "~package_root".into(), reason: e.to_string() }
    }
}
