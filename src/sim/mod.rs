//! The simulator, no ROS and no XML: diff drive, lidar, contacts, clock,
//! models added and removed at run time; deterministic for a given seed.
mod config;
mod convert;
mod diff_drive;
mod error;
mod laser;
mod model_services;
mod model_set;
mod motion;
mod odometry;
mod simulator;
mod validate;

pub use config::{OdomNoise, SimConfig};
pub use diff_drive::wrap_angle;
pub use error::SimError;
pub use laser::Scan;
pub use model_services::{ModelServices, ModelState, Moved};
pub use odometry::Odometry;
pub use simulator::{CommandStatus, Contact, Simulator};
