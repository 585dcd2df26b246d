//! Everything that touches rosrust: message conversion, parameters, and the
//! simulator node's publishers and services. Nothing below `src/ros/` sees a
//! ROS type.

pub mod bench;
pub mod convert;
pub mod error;
pub mod gazebo_msgs;
pub mod markers;
pub mod params;
pub mod publish;
pub mod robot_frames;
pub mod sim_node;
pub mod throttle;

pub use error::RosError;
pub use params::{Mode, SimNodeParams};
