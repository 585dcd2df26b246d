//! Simulator options.

use crate::model::Pose2;
use serde::Deserialize;

/// Options of [`super::Simulator`]; every field has a default, so a YAML
/// file or a `~` parameter set may name only what it changes.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default)]
pub struct SimConfig {
    /// Physics substeps per simulated second (default: `100.0`). Each
    /// substep integrates the diff drive exactly along an arc and runs one
    /// contact test, so the rate bounds how far the robot can move into an
    /// obstacle before the contact is seen (1.5 mm at 0.15 m/s) and how finely
    /// wheel acceleration is ramped. A 0.2 s control period takes 20 substeps.
    pub physics_rate_hz: f64,
    /// Seed of the simulator's random streams (laser and odometry noise)
    /// (default: `0`).
    pub seed: u64,
    /// Add the laser noise the robot description asks for (default: `true`,
    /// as Gazebo does).
    pub laser_noise: bool,
    /// Odometry noise (default: none).
    pub odom_noise: OdomNoise,
    /// Pose of the robot's root link at start and after a reset, world frame
    /// (default: the origin, heading +x).
    pub spawn: Pose2,
    /// Largest accepted |linear| command in m/s (default: `0.22`, a
    /// TurtleBot3 Burger's limit); larger commands are clamped.
    pub max_linear: f64,
    /// Largest accepted |angular| command in rad/s (default: `2.84`, a
    /// TurtleBot3 Burger's limit); larger commands are clamped.
    pub max_angular: f64,
    /// Height (m) by which the robot's collision shape is lifted for contact
    /// tests (default: `0.005`). Wheels rest on the ground at z = 0; without
    /// the lift every ground plane or floor slab would count as a collision.
    /// Obstacles lower than this are driven over.
    pub ground_clearance: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            physics_rate_hz: 100.0,
            seed: 0,
            laser_noise: true,
            odom_noise: OdomNoise::default(),
            spawn: Pose2::default(),
            max_linear: 0.22,
            max_angular: 2.84,
            ground_clearance: 0.005,
        }
    }
}

/// Gaussian odometry noise; every standard deviation defaults to `0.0`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(default)]
pub struct OdomNoise {
    /// On the reported x and y (m), drawn anew for each report; `world`
    /// source only (default: `0.0`).
    pub position_stddev: f64,
    /// On the reported yaw (rad), `world` source only (default: `0.0`).
    pub yaw_stddev: f64,
    /// On the reported body-frame linear speed (m/s) (default: `0.0`).
    pub linear_stddev: f64,
    /// On the reported angular speed (rad/s) (default: `0.0`).
    pub angular_stddev: f64,
    /// Relative error on each wheel's travel per physics substep, `encoder`
    /// source only (default: `0.0`); integrates into drift like wheel slip.
    pub wheel_slip_stddev: f64,
}

impl OdomNoise {
    pub(crate) fn fields(&self) -> [(&'static str, f64); 5] {
        [
            ("odom_noise.position_stddev", self.position_stddev),
            ("odom_noise.yaw_stddev", self.yaw_stddev),
            ("odom_noise.linear_stddev", self.linear_stddev),
            ("odom_noise.angular_stddev", self.angular_stddev),
            ("odom_noise.wheel_slip_stddev", self.wheel_slip_stddev),
        ]
    }
}
