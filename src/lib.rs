//! pro_dueling: local path planning with Pro-Dueling DQN on ROS 1.
//!
//! Layers (see docs/architecture.md): `bullet` (the only C++), `model`
//! (description files), `sim` (the simulator), `rl` (the learner), `report`
//! (run directories, metrics, plots) and `ros` (everything rosrust).
pub mod bullet;
pub mod input_file;
pub mod model;
pub mod report;
pub mod rl;
pub mod ros;
pub mod sim;
