//! The simulator, no ROS and no XML: diff drive, lidar, contacts, clock,
//! models added and removed at run time; deterministic for a given seed.
mod config;
mod convert;
mod diff_drive;
mod error;
mod laser;
mod model_services;
mod motion;
mod simulator;

pub use config::{OdomNoise, SimConfig};
pub use diff_drive::wrap_angle;
pub use error::SimError;
pub use laser::Scan;
pub use model_services::{ModelServices, ModelState, Moved};
pub use simulator::{CommandStatus, Contact, Odometry, Simulator};
