//! Everything that touches rosrust: message conversion, parameters, the
//! simulator node's publishers and services, and `navigate_node`. Nothing
//! below `src/ros/` sees a ROS type.

pub mod convert;
pub mod env_client;
pub mod error;
pub mod gazebo_msgs;
pub mod logger;
pub mod loopback;
pub mod markers;
pub mod navigate;
pub mod params;
pub mod publish;
pub mod service_client;
pub mod service_server;
pub mod sim_node;
pub mod throttle;
pub mod train_node;

pub use error::RosError;
pub use params::{Mode, SimNodeParams};
