//! pro_dueling: local path planning with Pro-Dueling DQN on ROS 1.
pub mod bullet;
pub mod model;
pub mod ros;
pub mod sim;
