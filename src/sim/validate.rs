//! Input checks at construction: a [`SimConfig`] and a [`Robot`] the
//! simulator can run (finite rates, limits and noise; wheels, laser angles
//! and ranges that make sense), each failure naming the field and value.

use super::config::SimConfig;
use super::SimError;
use crate::model::Robot;

fn check(field: &'static str, value: f64, ok: bool, reason: &'static str) -> Result<(), SimError> {
    if ok {
        Ok(())
    } else {
        Err(SimError::InvalidConfig {
            field,
            value,
            reason,
        })
    }
}

fn invalid_robot(robot: &Robot, field: &str, value: impl ToString, reason: &str) -> SimError {
    SimError::InvalidRobot {
        robot: robot.name.clone(),
        field: field.into(),
        value: value.to_string(),
        reason: reason.into(),
    }
}

pub(super) fn validate_config(cfg: &SimConfig) -> Result<(), SimError> {
    let r = cfg.physics_rate_hz;
    check(
        "physics_rate_hz",
        r,
        r.is_finite() && r > 0.0,
        "must be finite and > 0",
    )?;
    check(
        "max_linear",
        cfg.max_linear,
        cfg.max_linear.is_finite() && cfg.max_linear >= 0.0,
        "must be finite and >= 0",
    )?;
    check(
        "max_angular",
        cfg.max_angular,
        cfg.max_angular.is_finite() && cfg.max_angular >= 0.0,
        "must be finite and >= 0",
    )?;
    let g = cfg.ground_clearance;
    check(
        "ground_clearance",
        g,
        g.is_finite() && g >= 0.0,
        "must be finite and >= 0",
    )?;
    for (field, v) in cfg.odom_noise.fields() {
        check(
            field,
            v,
            v.is_finite() && v >= 0.0,
            "must be finite and >= 0",
        )?;
    }
    for (field, v) in [
        ("spawn.x", cfg.spawn.x),
        ("spawn.y", cfg.spawn.y),
        ("spawn.yaw", cfg.spawn.yaw),
    ] {
        check(field, v, v.is_finite(), "must be finite")?;
    }
    Ok(())
}

pub(super) fn validate_robot(robot: &Robot) -> Result<(), SimError> {
    let d = &robot.diff_drive;
    for (field, v) in [
        ("wheelSeparation", d.wheel_separation),
        ("wheelDiameter", d.wheel_diameter),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(invalid_robot(robot, field, v, "must be finite and > 0"));
        }
    }
    for (field, v) in [
        ("wheelAcceleration", d.wheel_acceleration),
        ("wheelTorque", d.wheel_torque),
    ] {
        if v.is_nan() {
            return Err(invalid_robot(robot, field, v, "must be a number"));
        }
    }
    if let Some(l) = &robot.laser {
        if l.samples == 0 {
            return Err(invalid_robot(
                robot,
                "laser samples",
                l.samples,
                "must be >= 1",
            ));
        }
        if !(l.min_angle.is_finite() && l.max_angle.is_finite() && l.min_angle <= l.max_angle) {
            return Err(invalid_robot(
                robot,
                "laser min_angle/max_angle",
                format!("{}/{}", l.min_angle, l.max_angle),
                "must be finite with min <= max",
            ));
        }
        if !(l.range_min.is_finite()
            && l.range_max.is_finite()
            && 0.0 <= l.range_min
            && l.range_min < l.range_max)
        {
            return Err(invalid_robot(
                robot,
                "laser range min/max",
                format!("{}/{}", l.range_min, l.range_max),
                "must be finite with 0 <= min < max",
            ));
        }
        if !(l.noise_mean.is_finite() && l.noise_stddev.is_finite() && l.noise_stddev >= 0.0) {
            return Err(invalid_robot(
                robot,
                "laser noise mean/stddev",
                format!("{}/{}", l.noise_mean, l.noise_stddev),
                "must be finite with stddev >= 0",
            ));
        }
    }
    Ok(())
}
