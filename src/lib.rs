//! pro_dueling: local path planning with Pro-Dueling DQN on ROS 1.
//!
//! Layers (see docs/architecture.md): `bullet` (the only C++), `model`
//! (description files, the package folder), `sim` (the simulator), `rl`
//! (the learner), `report` (run directories, metrics, plots), `nav`
//! (driving a trained model to a goal), `train` (one training run: run
//! directory, trainer, kept network, summary) and `ros` (everything rosrust); `master_client` is the ROS master's
//! XML-RPC API without rosrust, under our own service server and client.
pub mod bullet;
pub mod cli_doc;
pub mod cli_log;
pub mod input_file;
pub mod master_client;
pub mod model;
pub mod nav;
pub mod report;
pub mod rl;
pub mod ros;
pub mod sim;
pub mod train;
