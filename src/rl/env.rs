//! The environment contract shared by the ROS client and the in-process
//! simulator (see `docs/architecture.md`).

use super::error::EnvError;
use crate::model::Pose2;

/// What the robot perceives after a reset or one control period.
///
/// The laser is assumed to be mounted at the robot's centre and aligned with its
/// heading (TurtleBot3 burger: `base_scan` on the `base_link` axis); ray `i`
/// points at `angle_min + i * angle_increment` radians, counter-clockwise from
/// the robot's +x axis, as in `sensor_msgs/LaserScan`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Observation {
    /// Ranges in metres; `+inf` = no return (Gazebo), `NaN` = invalid,
    /// `-inf` = closer than the sensor's minimum (REP 117).
    pub ranges: Vec<f32>,
    /// Angle of the first ray, radians.
    pub angle_min: f32,
    /// Angle between consecutive rays, radians (may be negative).
    pub angle_increment: f32,
    /// Maximum range of the sensor, metres.
    pub range_max: f32,
    /// Robot pose (x, y in metres, yaw in radians) in the world/odom frame,
    /// the frame the goal is given in.
    pub pose: Pose2,
    /// Simulator contact, if the environment knows it (else `false`).
    pub collided: bool,
    /// Simulated time in seconds.
    pub time: f64,
}

/// A robot that can be reset to a start pose and driven one control period at
/// a time. Implemented by the ROS environment client and by the in-process
/// simulator wrapper.
///
/// A step is split in two so that the trainer can learn while a remote
/// simulator steps: [`start_step`](Self::start_step) sends the command and
/// returns at once, [`finish_step`](Self::finish_step) waits for the
/// observation at the end of the period. [`step`](Self::step) does both.
pub trait RobotEnv {
    /// Places the robot at `start` (world frame) with the goal at `goal`
    /// (x, y in metres) and returns the first observation.
    fn reset(&mut self, start: Pose2, goal: [f64; 2]) -> Result<Observation, EnvError>;
    /// Applies the command (linear m/s, angular rad/s) for the next control
    /// period, without waiting for its end.
    fn start_step(&mut self, linear: f64, angular: f64) -> Result<(), EnvError>;
    /// Waits for the end of the period started by the last `start_step` and
    /// returns the observation then.
    fn finish_step(&mut self) -> Result<Observation, EnvError>;
    /// One whole control period.
    fn step(&mut self, linear: f64, angular: f64) -> Result<Observation, EnvError> {
        self.start_step(linear, angular)?;
        self.finish_step()
    }
}

impl<E: RobotEnv + ?Sized> RobotEnv for &mut E {
    fn reset(&mut self, start: Pose2, goal: [f64; 2]) -> Result<Observation, EnvError> {
        (**self).reset(start, goal)
    }
    fn start_step(&mut self, linear: f64, angular: f64) -> Result<(), EnvError> {
        (**self).start_step(linear, angular)
    }
    fn finish_step(&mut self) -> Result<Observation, EnvError> {
        (**self).finish_step()
    }
}
