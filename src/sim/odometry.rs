//! Odometry as the diff-drive plugin reports it: the [`Odometry`] sample,
//! its random stream, the encoder dead reckoning (wheel travel with slip
//! noise) and the noisy sample taken from the true pose (`world` source) or
//! the encoder pose (`encoder` source).

use super::config::OdomNoise;
use super::diff_drive::{integrate_arc, wrap_angle, DriveParams, LEFT, RIGHT};
use crate::model::{OdometrySource, Pose2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// Odometry as the diff-drive plugin reports it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Odometry {
    /// Pose of the robot's root link in the odometry frame. With the `world`
    /// source that frame is the world; with `encoder` it coincides with the
    /// world at start and after a reset (the spawn pose), then drifts.
    pub pose: Pose2,
    /// Body-frame linear speed (m/s).
    pub linear: f64,
    /// Angular speed (rad/s).
    pub angular: f64,
    pub source: OdometrySource,
    /// Simulated time of the sample (s).
    pub time: f64,
}

/// The odometry noise stream of `seed`: ChaCha8, stream 1 (the laser
/// noise has keys of its own, see `super::laser::laser_noise_rng`).
pub(super) fn odom_rng(seed: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    rng
}

/// The encoder pose after one substep of `h` seconds in which the wheels'
/// rims travelled `travel` metres (left, right): each travel is scaled by
/// `1 + slip * z` with `z` standard normal from `rng` (left first), then
/// integrated along the arc it implies.
pub(super) fn encoder_step(
    encoder_pose: Pose2,
    mut travel: [f64; 2],
    slip: f64,
    drive: &DriveParams,
    h: f64,
    rng: &mut ChaCha8Rng,
) -> Pose2 {
    for t in &mut travel {
        let z: f64 = rng.sample(StandardNormal);
        *t *= 1.0 + slip * z;
    }
    let (ev, ew) = drive.twist([travel[LEFT] / h, travel[RIGHT] / h]);
    integrate_arc(encoder_pose, ev, ew, h)
}

/// The odometry sample at simulated time `time` (s) for a robot at `pose`
/// (world) moving at body twist `(v, w)`: per `source`, the true pose with
/// Gaussian noise (`world`: x, y, yaw drawn in that order) or the encoder
/// pose as it is (`encoder`), then the twist with noise (linear, angular).
pub(super) fn sample(
    source: OdometrySource,
    pose: Pose2,
    encoder_pose: Pose2,
    (v, w): (f64, f64),
    n: OdomNoise,
    rng: &mut ChaCha8Rng,
    time: f64,
) -> Odometry {
    let mut gauss = |s: f64| -> f64 {
        let z: f64 = rng.sample(StandardNormal);
        s * z
    };
    let pose = match source {
        OdometrySource::World => Pose2::new(
            pose.x + gauss(n.position_stddev),
            pose.y + gauss(n.position_stddev),
            wrap_angle(pose.yaw + gauss(n.yaw_stddev)),
        ),
        OdometrySource::Encoder => encoder_pose,
    };
    Odometry {
        pose,
        linear: v + gauss(n.linear_stddev),
        angular: w + gauss(n.angular_stddev),
        source,
        time,
    }
}
