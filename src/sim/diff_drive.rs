//! Differential-drive kinematics with the limits of Gazebo's
//! `libgazebo_ros_diff_drive.so`: per-wheel rim acceleration
//! (`wheelAcceleration`, m/s^2, 0 = unlimited) and the torque limit
//! (`wheelTorque`), here turned into an acceleration through the robot mass.
//!
//! Reference for the plugin's behaviour: gazebo_ros_pkgs,
//! `gazebo_plugins/src/gazebo_ros_diff_drive.cpp`, `UpdateChild` (rim speeds
//! `wheel_speed_` in m/s, ramped by `wheel_accel * seconds_since_last_update`).

use crate::model::Pose2;

/// Wheel index: left.
pub const LEFT: usize = 0;
/// Wheel index: right.
pub const RIGHT: usize = 1;

/// Geometry and limits of the drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveParams {
    /// Distance between wheel centres (m).
    pub wheel_separation: f64,
    /// Wheel radius (m).
    pub wheel_radius: f64,
    /// Largest change of a wheel's rim speed (m/s^2); `f64::INFINITY` when
    /// neither the acceleration nor the torque limit applies.
    pub max_rim_acceleration: f64,
}

impl DriveParams {
    /// From the plugin's parameters. `mass` is the robot's total mass (kg).
    ///
    /// The torque limit gives each wheel a force `torque / radius` that has to
    /// accelerate half the robot, so `a = 2 torque / (radius mass)`; wheel
    /// inertia and rolling friction are neglected. Non-positive limits (or a
    /// massless robot, for the torque) mean "no limit", as in the plugin.
    pub fn new(
        wheel_separation: f64,
        wheel_diameter: f64,
        wheel_acceleration: f64,
        wheel_torque: f64,
        mass: f64,
    ) -> Self {
        let wheel_radius = wheel_diameter / 2.0;
        let accel = if wheel_acceleration > 0.0 {
            wheel_acceleration
        } else {
            f64::INFINITY
        };
        let torque_accel = if wheel_torque > 0.0 && mass > 0.0 {
            2.0 * wheel_torque / (wheel_radius * mass)
        } else {
            f64::INFINITY
        };
        Self {
            wheel_separation,
            wheel_radius,
            max_rim_acceleration: accel.min(torque_accel),
        }
    }

    /// Rim speeds (left, right) in m/s for a body twist.
    pub fn wheel_speeds(&self, linear: f64, angular: f64) -> [f64; 2] {
        let half = angular * self.wheel_separation / 2.0;
        [linear - half, linear + half]
    }

    /// Body twist (linear m/s, angular rad/s) for rim speeds.
    pub fn twist(&self, rim: [f64; 2]) -> (f64, f64) {
        (
            (rim[LEFT] + rim[RIGHT]) / 2.0,
            (rim[RIGHT] - rim[LEFT]) / self.wheel_separation,
        )
    }
}

/// Moves each rim speed towards its target by at most `max_accel * dt`.
///
/// Gazebo's plugin does the same per wheel, but snaps both wheels to their
/// targets as soon as either one is within 0.01 m/s; each wheel is limited on
/// its own here, which is what the parameter describes.
pub fn ramp(current: [f64; 2], target: [f64; 2], max_accel: f64, dt: f64) -> [f64; 2] {
    let step = max_accel * dt;
    let mut out = current;
    for i in 0..2 {
        let diff = target[i] - current[i];
        out[i] = if diff.abs() <= step {
            target[i]
        } else {
            current[i] + step.copysign(diff)
        };
    }
    out
}

/// The pose after moving for `dt` seconds at a constant body twist: an exact
/// circular arc (a straight line when `angular` is 0). Yaw is wrapped to
/// (-pi, pi].
pub fn integrate_arc(pose: Pose2, linear: f64, angular: f64, dt: f64) -> Pose2 {
    let dyaw = angular * dt;
    let (x, y) = if dyaw.abs() < 1e-9 {
        // Second-order expansion of the arc; exact to rounding for tiny turns.
        let mid = pose.yaw + dyaw / 2.0;
        (
            pose.x + linear * dt * mid.cos(),
            pose.y + linear * dt * mid.sin(),
        )
    } else {
        let r = linear / angular;
        let yaw1 = pose.yaw + dyaw;
        (
            pose.x + r * (yaw1.sin() - pose.yaw.sin()),
            pose.y - r * (yaw1.cos() - pose.yaw.cos()),
        )
    };
    Pose2::new(x, y, wrap_angle(pose.yaw + dyaw))
}

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::PI;
    let w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn wheel_speeds_and_twist_are_inverse() {
        let p = DriveParams::new(0.16, 0.066, 0.0, 0.0, 0.0);
        let rim = p.wheel_speeds(0.15, 1.5);
        assert!((rim[LEFT] - 0.03).abs() < 1e-12 && (rim[RIGHT] - 0.27).abs() < 1e-12);
        let (v, w) = p.twist(rim);
        assert!((v - 0.15).abs() < 1e-12 && (w - 1.5).abs() < 1e-12);
        assert_eq!(p.max_rim_acceleration, f64::INFINITY);
    }

    #[test]
    fn torque_limit_through_mass() {
        // 0.1 N·m on a 0.033 m wheel pushing half of 1 kg: 6.06 m/s^2.
        let p = DriveParams::new(0.16, 0.066, 10.0, 0.1, 1.0);
        assert!((p.max_rim_acceleration - 2.0 * 0.1 / (0.033 * 1.0)).abs() < 1e-9);
        let q = DriveParams::new(0.16, 0.066, 1.0, 10.0, 1.0);
        assert_eq!(q.max_rim_acceleration, 1.0);
    }

    #[test]
    fn ramp_limits_each_wheel() {
        let r = ramp([0.0, 0.0], [0.15, -0.05], 1.0, 0.01);
        assert!((r[0] - 0.01).abs() < 1e-12 && (r[1] + 0.01).abs() < 1e-12);
        let r = ramp([0.145, 0.0], [0.15, 0.0], 1.0, 0.01);
        assert_eq!(r, [0.15, 0.0]);
        assert_eq!(
            ramp([0.0, 0.0], [0.3, 0.1], f64::INFINITY, 0.01),
            [0.3, 0.1]
        );
    }

    #[test]
    fn arc_closes_a_circle() {
        // 2 pi / w seconds at constant twist returns to the start.
        let mut p = Pose2::new(1.0, -2.0, 0.3);
        let (v, w) = (0.15, 1.5);
        let n = 1000;
        let dt = 2.0 * PI / w / n as f64;
        for _ in 0..n {
            p = integrate_arc(p, v, w, dt);
        }
        assert!(
            (p.x - 1.0).abs() < 1e-9 && (p.y + 2.0).abs() < 1e-9,
            "{p:?}"
        );
        assert!(wrap_angle(p.yaw - 0.3).abs() < 1e-9);
    }

    #[test]
    fn arc_matches_circle_geometry() {
        // Quarter turn left of radius 0.1 from the origin heading +x ends at (0.1, 0.1).
        let p = integrate_arc(Pose2::default(), 0.15, 1.5, PI / 2.0 / 1.5);
        assert!((p.x - 0.1).abs() < 1e-12 && (p.y - 0.1).abs() < 1e-12);
        assert!((p.yaw - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn wrap_angle_range() {
        for a in [-10.0, -PI, -1.0, 0.0, PI, 3.5, 100.0] {
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            assert!(
                ((a - w) / (2.0 * PI)).fract().abs() < 1e-9
                    || ((a - w) / (2.0 * PI)).fract().abs() > 1.0 - 1e-9
            );
        }
    }
}
