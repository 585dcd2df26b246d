//! Conversions between the core's plain types (nalgebra, [`Pose2`], seconds)
//! and ROS messages. The one place where message fields are filled from, or
//! read into, core values.

use super::error::RosError;
use crate::model::Pose2;
use nalgebra::{Isometry3, Quaternion as NaQuaternion, Translation3, UnitQuaternion};
use rosrust_msg::geometry_msgs::{Point, Pose, Quaternion, Transform, Twist, Vector3 as MsgVector3};

/// Simulated seconds -> ROS time, rounded to the nanosecond. Negative or
/// non-finite values (which the simulator never produces) map to zero.
pub fn time_from_secs(t: f64) -> rosrust::Time {
    if !t.is_finite() || t <= 0.0 {
        return rosrust::Time::default();
    }
    rosrust::Time::from_nanos((t * 1e9).round() as i64)
}

/// Simulated nanoseconds -> ROS time, exactly.
pub fn time_from_nanos(ns: u64) -> rosrust::Time {
    rosrust::Time {
        sec: (ns / 1_000_000_000).min(u64::from(u32::MAX)) as u32,
        nsec: (ns % 1_000_000_000) as u32,
    }
}

/// ROS time -> seconds.
pub fn secs_from_time(t: rosrust::Time) -> f64 {
    f64::from(t.sec) + f64::from(t.nsec) * 1e-9
}

/// Rotation about +z by `yaw` radians.
pub fn quaternion_from_yaw(yaw: f64) -> Quaternion {
    let half = 0.5 * yaw;
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: half.sin(),
        w: half.cos(),
    }
}

/// A message quaternion as a unit quaternion, with Gazebo's leniency: one
/// whose norm is (nearly) zero, which is what a default-constructed
/// `geometry_msgs/Pose` holds, means "no rotation" (ignition's
/// `Quaternion::Normalize` does the same); others are normalised.
pub fn unit_quaternion(q: &Quaternion, field: &str) -> Result<UnitQuaternion<f64>, RosError> {
    if ![q.x, q.y, q.z, q.w].iter().all(|v| v.is_finite()) {
        return Err(RosError::BadMessage {
            field: field.to_string(),
            reason: format!("non-finite quaternion ({}, {}, {}, {})", q.x, q.y, q.z, q.w),
        });
    }
    let raw = NaQuaternion::new(q.w, q.x, q.y, q.z);
    if raw.norm() < 1e-6 {
        return Ok(UnitQuaternion::identity());
    }
    Ok(UnitQuaternion::from_quaternion(raw))
}

pub use crate::model::geometry::yaw_of;

/// A planar pose (z = 0) as a message pose.
pub fn pose_from_pose2(p: Pose2) -> Pose {
    Pose {
        position: Point { x: p.x, y: p.y, z: 0.0 },
        orientation: quaternion_from_yaw(p.yaw),
    }
}

/// A rigid transform as a message pose.
pub fn pose_from_isometry(iso: &Isometry3<f64>) -> Pose {
    let t = &iso.translation.vector;
    let q = &iso.rotation;
    Pose {
        position: Point { x: t.x, y: t.y, z: t.z },
        orientation: Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        },
    }
}

/// A message pose as a rigid transform; `field` names it in errors.
pub fn isometry_from_pose(p: &Pose, field: &str) -> Result<Isometry3<f64>, RosError> {
    let pos = &p.position;
    if let Some(problem) = [pos.x, pos.y, pos.z].iter().find_map(|&v| crate::model::limits::coord_problem(v)) {
        return Err(RosError::BadMessage {
            field: format!("{field}.position"),
            reason: format!("coordinate {problem}"),
        });
    }
    let rotation = unit_quaternion(&p.orientation, &format!("{field}.orientation"))?;
    Ok(Isometry3::from_parts(
        Translation3::new(pos.x, pos.y, pos.z),
        rotation,
    ))
}


/// A rigid transform as a tf transform.
pub fn transform_from_isometry(iso: &Isometry3<f64>) -> Transform {
    let p = pose_from_isometry(iso);
    Transform {
        translation: MsgVector3 {
            x: p.position.x,
            y: p.position.y,
            z: p.position.z,
        },
        rotation: p.orientation,
    }
}

/// World-frame linear (m/s) and angular (rad/s) velocity vectors as a
/// message twist.
pub fn twist_from(linear: &nalgebra::Vector3<f64>, angular: &nalgebra::Vector3<f64>) -> Twist {
    Twist {
        linear: MsgVector3 { x: linear.x, y: linear.y, z: linear.z },
        angular: MsgVector3 { x: angular.x, y: angular.y, z: angular.z },
    }
}

/// A planar velocity as a message twist: `linear` along +x (m/s), `angular`
/// about +z (rad/s).
pub fn twist_from_planar(linear_x: f64, linear_y: f64, angular: f64) -> Twist {
    Twist {
        linear: MsgVector3 {
            x: linear_x,
            y: linear_y,
            z: 0.0,
        },
        angular: MsgVector3 {
            x: 0.0,
            y: 0.0,
            z: angular,
        },
    }
}

/// A body-frame planar velocity seen in the world frame: the linear part
/// rotated by the heading `yaw` (the angular part about +z is the same).
pub fn world_twist(yaw: f64, linear: f64, angular: f64) -> Twist {
    twist_from_planar(linear * yaw.cos(), linear * yaw.sin(), angular)
}

/// Pose covariance of Gazebo's `libgazebo_ros_diff_drive.so`, row-major 6x6
/// (x, y, z, roll, pitch, yaw): 1e-5 m^2 in x and y, 1e12 for the three
/// unobserved coordinates, 1e-3 rad^2 in yaw. Source: gazebo_ros_pkgs,
/// `gazebo_plugins/src/gazebo_ros_diff_drive.cpp`, `publishOdometry`. We put
/// the same diagonal on the twist (Gazebo leaves it zero), so that
/// filters that reject all-zero covariances accept our odometry.
pub fn diff_drive_covariance() -> [f64; 36] {
    let mut c = [0.0; 36];
    c[0] = 1e-5;
    c[7] = 1e-5;
    c[14] = 1e12;
    c[21] = 1e12;
    c[28] = 1e12;
    c[35] = 1e-3;
    c
}

/// A range as the laser publishes it. The simulator already masks ranges as
/// Gazebo does (REP 117: `+inf` for no return within `range_max`, `-inf` for
/// a hit closer than `range_min`); this only guarantees that a NaN, which
/// would break every client's `min()`, is never published: it becomes `+inf`.
pub fn laser_range(r: f32) -> f32 {
    if r.is_nan() {
        f32::INFINITY
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn time_rounds_to_the_nanosecond() {
        let t = time_from_secs(0.2 * 100.0 - 1e-12);
        assert_eq!((t.sec, t.nsec), (20, 0));
        let t = time_from_secs(1.5);
        assert_eq!((t.sec, t.nsec), (1, 500_000_000));
        assert_eq!(time_from_secs(-3.0), rosrust::Time::default());
        assert_eq!(time_from_secs(f64::NAN), rosrust::Time::default());
        assert!((secs_from_time(time_from_secs(12.345_678_9)) - 12.345_678_9).abs() < 1e-9);
        let t = time_from_nanos(20_200_000_001);
        assert_eq!((t.sec, t.nsec), (20, 200_000_001));
    }

    #[test]
    fn yaw_round_trips_through_quaternions() {
        for &yaw in &[0.0, 0.3, -1.2, PI - 1e-9, -PI + 1e-9, 2.5] {
            let q = quaternion_from_yaw(yaw);
            let u = unit_quaternion(&q, "q").unwrap();
            assert!((yaw_of(&u) - yaw).abs() < 1e-9, "yaw {yaw}");
        }
    }

    #[test]
    fn zero_quaternion_means_identity_and_nan_is_refused() {
        let zero = Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 0.0 };
        assert_eq!(unit_quaternion(&zero, "q").unwrap(), UnitQuaternion::identity());
        let nan = Quaternion { x: f64::NAN, y: 0.0, z: 0.0, w: 1.0 };
        let err = unit_quaternion(&nan, "pose.orientation").unwrap_err();
        assert!(err.to_string().contains("pose.orientation"), "{err}");
        // An unnormalised quaternion is normalised, not rejected.
        let big = Quaternion { x: 0.0, y: 0.0, z: 2.0, w: 2.0 };
        let u = unit_quaternion(&big, "q").unwrap();
        assert!((yaw_of(&u) - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn pose_and_isometry_agree() {
        let iso = Isometry3::new(nalgebra::Vector3::new(1.0, -2.0, 0.5), nalgebra::Vector3::new(0.1, -0.2, 0.7));
        let back = isometry_from_pose(&pose_from_isometry(&iso), "p").unwrap();
        assert!((back.translation.vector - iso.translation.vector).norm() < 1e-12);
        assert!(back.rotation.angle_to(&iso.rotation) < 1e-12);
        let p2 = Pose2::new(0.5, 0.25, -0.8);
        let q = Pose2::from_isometry(&p2.to_isometry());
        assert!((q.x - p2.x).abs() < 1e-12 && (q.y - p2.y).abs() < 1e-12);
        assert!((q.yaw - p2.yaw).abs() < 1e-12);
        let mut bad = pose_from_pose2(p2);
        bad.position.y = f64::INFINITY;
        assert!(isometry_from_pose(&bad, "initial_pose").is_err());
    }

    #[test]
    fn world_twist_rotates_the_linear_part() {
        let t = world_twist(PI / 2.0, 0.15, 0.75);
        assert!(t.linear.x.abs() < 1e-12);
        assert!((t.linear.y - 0.15).abs() < 1e-12);
        assert_eq!(t.angular.z, 0.75);
    }

    #[test]
    fn ranges_are_never_nan() {
        assert_eq!(laser_range(f32::NAN), f32::INFINITY);
        assert_eq!(laser_range(f32::NEG_INFINITY), f32::NEG_INFINITY);
        assert_eq!(laser_range(1.25), 1.25);
        assert_eq!(laser_range(f32::INFINITY), f32::INFINITY);
    }

    #[test]
    fn covariance_is_diagonal_and_positive() {
        let c = diff_drive_covariance();
        for i in 0..6 {
            for j in 0..6 {
                assert_eq!(c[i * 6 + j] > 0.0, i == j, "({i}, {j})");
            }
        }
    }
}
