//! Navigation with a trained model, without ROS: the [`Navigator`] that
//! turns observations into commands towards a goal, the pairing of scans
//! with odometry, `navigate_node`'s parameters and the model files it loads.
//! `ros::navigate` is the node around it; `pd_train_sim drive` drives the
//! in-process simulator with the same [`Navigator`].

pub mod error;
pub mod model_file;
pub mod navigator;
pub mod pairing;
pub mod params;

pub use error::NavError;
pub use model_file::{load_policy, resolve_model, RUN_CHECKPOINT, RUN_MODEL};
pub use navigator::{NavOutcome, NavResult, NavStep, Navigator, NavigatorConfig};
pub use pairing::{PairQuality, Pairing, ScanData, StampedPose};
pub use params::{check_result_file, NavigateParams};
