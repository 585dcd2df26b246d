//! The planar laser: ray directions, and ranges filled as Gazebo's ray sensor
//! fills them.
//!
//! Range masking follows gazebo-classic `gazebo/sensors/RaySensor.cc`
//! (`RaySensor::UpdateImpl`, Gazebo 9 and 11, which `gazebo_ros_laser` copies
//! into `sensor_msgs/LaserScan` unchanged): "Mask ranges outside of min/max to
//! +/- inf, as per REP 117" — a range `>= range_max` (or no hit) becomes
//! `+inf`, a range `<= range_min` becomes `-inf`, and only ranges in between
//! get Gaussian noise, after which they are clamped to `[range_min,
//! range_max]`. `gazebo_ros_laser` sets `time_increment` and `scan_time` to 0.
//!
//! One difference: Gazebo's rays start at `range_min`, so what it reports for
//! a surface closer than that depends on the physics engine (it may see
//! through it). Rays here start at the sensor origin, so such a surface is
//! always reported as `-inf`. Gazebo's `<range><resolution>` does not quantise
//! ranges either, so it is ignored here too.

use crate::model::Laser;
use nalgebra::{Isometry3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// One laser scan, fields as in `sensor_msgs/LaserScan`.
#[derive(Debug, Clone, PartialEq)]
pub struct Scan {
    /// Angle of the first ray, counter-clockwise from the sensor's +x (rad).
    pub angle_min: f32,
    /// Angle of the last ray (rad).
    pub angle_max: f32,
    /// Angle between rays (rad): `(angle_max - angle_min) / (samples - 1)`.
    pub angle_increment: f32,
    /// Time between rays (s); 0, the simulated scan is instantaneous.
    pub time_increment: f32,
    /// Time between scans (s); 0, as gazebo_ros_laser sets it.
    pub scan_time: f32,
    /// Shortest valid range (m).
    pub range_min: f32,
    /// Longest valid range (m).
    pub range_max: f32,
    /// Range per ray (m): `+inf` for no hit within `range_max`, `-inf` for a
    /// hit closer than `range_min`, otherwise in `[range_min, range_max]`.
    pub ranges: Vec<f32>,
    /// Simulated time of the scan (s since start or reset).
    pub time: f64,
}

/// The laser noise of the scan taken at simulated time `time_ns` after the
/// `resets`-th `reset` (time restarts at 0 there, and the noise must not
/// repeat): a ChaCha8 stream of its own per instant (the key mixes seed and
/// reset count with a constant, so it never meets the odometry stream).
/// Noise is thus a function of seed, reset count and simulated time, not of
/// how many scans were taken before: reading
/// the scan twice at one instant (lockstep's first observation after a
/// teleport, a second client) gives the same ranges and shifts nothing
/// later, so an in-process run and a ROS run of the same seed see the same
/// noise.
pub(super) fn laser_noise_rng(seed: u64, resets: u64, time_ns: u64) -> ChaCha8Rng {
    const LASER_KEY: u64 = 0x4C41_5345_5221_0001; // "LASER!" + version
    // Odd multiplier (2^64 / golden ratio): distinct reset counts give
    // distinct keys.
    let key = seed ^ LASER_KEY ^ resets.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut rng = ChaCha8Rng::seed_from_u64(key);
    rng.set_stream(time_ns);
    rng
}

/// A laser's fixed geometry, precomputed once.
#[derive(Debug, Clone)]
pub(crate) struct LaserModel {
    /// Sensor pose in the robot's root frame.
    pub in_root: Isometry3<f64>,
    /// Unit ray directions in the sensor frame (scan plane = sensor xy).
    pub local_dirs: Vec<Vector3<f64>>,
    pub angle_min: f64,
    pub angle_max: f64,
    pub angle_increment: f64,
    pub range_min: f64,
    pub range_max: f64,
    pub noise_mean: f64,
    pub noise_stddev: f64,
}

impl LaserModel {
    pub fn new(laser: &Laser, in_root: Isometry3<f64>) -> Self {
        let n = laser.samples.max(1) as usize;
        let inc = if n > 1 {
            (laser.max_angle - laser.min_angle) / (n - 1) as f64
        } else {
            0.0
        };
        let local_dirs = (0..n)
            .map(|i| laser.min_angle + inc * i as f64)
            .map(|a| Vector3::new(a.cos(), a.sin(), 0.0))
            .collect();
        Self {
            in_root,
            local_dirs,
            angle_min: laser.min_angle,
            angle_max: laser.max_angle,
            angle_increment: inc,
            range_min: laser.range_min,
            range_max: laser.range_max,
            noise_mean: laser.noise_mean,
            noise_stddev: laser.noise_stddev,
        }
    }

    /// Turns raw hit distances (`+inf` = no hit) into Gazebo ranges. `rng` is
    /// `Some` when noise is on; it is drawn once per in-range ray, in ray
    /// order.
    pub fn fill_ranges<R: Rng>(&self, raw: &[f64], mut rng: Option<&mut R>, out: &mut Vec<f32>) {
        out.clear();
        out.extend(raw.iter().map(|&d| {
            let r = if d.is_nan() || d >= self.range_max {
                f64::INFINITY
            } else if d <= self.range_min {
                f64::NEG_INFINITY
            } else if let Some(rng) = rng.as_deref_mut() {
                let z: f64 = rng.sample(StandardNormal);
                (d + self.noise_mean + self.noise_stddev * z).clamp(self.range_min, self.range_max)
            } else {
                d
            };
            r as f32
        }));
    }

    /// A scan message around `ranges`.
    pub fn scan(&self, ranges: Vec<f32>, time: f64) -> Scan {
        Scan {
            angle_min: self.angle_min as f32,
            angle_max: self.angle_max as f32,
            angle_increment: self.angle_increment as f32,
            time_increment: 0.0,
            scan_time: 0.0,
            range_min: self.range_min as f32,
            range_max: self.range_max as f32,
            ranges,
            time,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn model() -> LaserModel {
        let robot = crate::model::fixtures::burger_robot();
        LaserModel::new(robot.laser.as_ref().unwrap(), Isometry3::identity())
    }

    #[test]
    fn directions_span_the_field_of_view() {
        let m = model();
        assert_eq!(m.local_dirs.len(), 61);
        assert!((m.angle_increment - 3f64.to_radians()).abs() < 1e-12);
        let first = m.local_dirs[0];
        let mid = m.local_dirs[30];
        assert!(
            first.x.abs() < 1e-12 && (first.y + 1.0).abs() < 1e-12,
            "first ray points right"
        );
        assert!((mid.x - 1.0).abs() < 1e-12, "middle ray points ahead");
    }

    #[test]
    fn masking_follows_gazebo() {
        let m = model();
        let mut out = Vec::new();
        m.fill_ranges::<ChaCha8Rng>(&[f64::INFINITY, 3.5, 3.6, 0.12, 0.05, 1.0], None, &mut out);
        assert_eq!(
            out,
            vec![
                f32::INFINITY,
                f32::INFINITY,
                f32::INFINITY,
                f32::NEG_INFINITY,
                f32::NEG_INFINITY,
                1.0
            ]
        );
    }

    #[test]
    fn noise_is_clamped_to_the_valid_interval() {
        let mut m = model();
        m.noise_stddev = 1.0;
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut out = Vec::new();
        let raw = vec![0.13; 500];
        m.fill_ranges(&raw, Some(&mut rng), &mut out);
        assert!(out.iter().all(|&r| (0.12..=3.5).contains(&r)));
        assert!(out.iter().any(|&r| r != 0.13), "noise was applied");
    }
}
