//! Errors of the simulation layer.

use crate::bullet::BulletError;
use crate::model::MotionError;

/// What went wrong, naming the robot, model or option involved.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// An option is out of range.
    #[error("simulator option {field} = {value} is invalid: {reason}")]
    InvalidConfig {
        field: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// The robot description cannot be simulated.
    #[error("robot '{robot}': {field} = {value} is invalid: {reason}")]
    InvalidRobot {
        robot: String,
        field: String,
        value: String,
        reason: String,
    },
    /// A collision shape was rejected by Bullet.
    #[error("model '{model}', collision '{collision}': {source}")]
    Shape {
        model: String,
        collision: String,
        #[source]
        source: BulletError,
    },
    /// The physics backend failed outside any one shape.
    #[error("physics backend: {0}")]
    Backend(#[from] BulletError),
    /// No model of that name.
    #[error("no model named '{name}'")]
    UnknownModel { name: String },
    /// A model of that name exists already.
    #[error("a model named '{name}' exists already")]
    DuplicateModel { name: String },
    /// A pose with a non-finite component.
    #[error("pose of '{name}' is not finite")]
    NonFinitePose { name: String },
    /// A twist with a non-finite component.
    #[error("twist of '{name}' is not finite")]
    NonFiniteTwist { name: String },
    /// A model's motion cannot be played.
    #[error("model '{model}': motion: {source}")]
    Motion {
        model: String,
        #[source]
        source: MotionError,
    },
}
