//! Conversions at the sim/bullet boundary.

use super::SimError;
use crate::bullet::{Pose, Primitive};
use crate::model::{Pose2, Robot, Shape};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// nalgebra isometry -> Bullet pose.
pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::new([t.x, t.y, t.z], [q.i, q.j, q.k, q.w])
}

/// A planar pose lifted to 3D at height `z`.
pub fn pose2_to_iso(p: Pose2, z: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.x, p.y, z),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), p.yaw),
    )
}

/// The planar part of a 3D pose: x, y and the heading of its x axis.
pub fn iso_to_pose2(iso: &Isometry3<f64>) -> Pose2 {
    let x_axis = iso.rotation * Vector3::x();
    Pose2::new(
        iso.translation.x,
        iso.translation.y,
        x_axis.y.atan2(x_axis.x),
    )
}

/// True when every component of `iso` is finite.
pub fn iso_is_finite(iso: &Isometry3<f64>) -> bool {
    iso.translation.vector.iter().all(|v| v.is_finite())
        && iso.rotation.coords.iter().all(|v| v.is_finite())
}

/// True when every component is finite.
pub fn pose2_is_finite(p: Pose2) -> bool {
    p.x.is_finite() && p.y.is_finite() && p.yaw.is_finite()
}

/// A description shape -> a Bullet primitive (cylinders along z in both).
pub fn to_primitive(shape: &Shape) -> Primitive {
    match shape {
        Shape::Box { size } => Primitive::Box {
            half_extents: [size.x / 2.0, size.y / 2.0, size.z / 2.0],
        },
        Shape::Cylinder { radius, length } => Primitive::Cylinder {
            radius: *radius,
            half_length: length / 2.0,
        },
        Shape::Sphere { radius } => Primitive::Sphere { radius: *radius },
        Shape::Plane { normal } => Primitive::Plane {
            normal: [normal.x, normal.y, normal.z],
        },
        Shape::Mesh(m) => Primitive::Mesh {
            vertices: m.vertices.iter().flat_map(|v| [v.x, v.y, v.z]).collect(),
            indices: m.triangles.iter().flatten().copied().collect(),
        },
    }
}

/// The laser's pose in the robot's root frame: link pose, then sensor pose.
pub fn laser_in_root(robot: &Robot) -> Result<Option<Isometry3<f64>>, SimError> {
    let Some(laser) = &robot.laser else {
        return Ok(None);
    };
    match robot.laser_pose() {
        Some(p) => Ok(Some(p)),
        None => Err(SimError::InvalidRobot {
            robot: robot.name.clone(),
            field: "laser link".into(),
            value: laser.link.clone(),
            reason: format!(
                "no such link connected to the root link '{}'",
                robot.root_link
            ),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn pose2_round_trip() {
        let p = Pose2::new(1.0, -2.0, 2.5);
        let q = iso_to_pose2(&pose2_to_iso(p, 0.3));
        assert!(
            (q.x - 1.0).abs() < 1e-12 && (q.y + 2.0).abs() < 1e-12 && (q.yaw - 2.5).abs() < 1e-12
        );
    }

    #[test]
    fn bullet_pose_matches_isometry() {
        let iso = pose2_to_iso(Pose2::new(0.5, 0.25, FRAC_PI_2), 1.0);
        let p = to_pose(&iso);
        assert_eq!((p.x, p.y, p.z), (0.5, 0.25, 1.0));
        assert!((p.qz - (FRAC_PI_2 / 2.0).sin()).abs() < 1e-12);
        assert!((p.qw - (FRAC_PI_2 / 2.0).cos()).abs() < 1e-12);
    }

    #[test]
    fn burger_laser_sits_on_top() {
        let robot = crate::model::fixtures::burger_robot();
        let l = laser_in_root(&robot).unwrap().unwrap();
        assert!((l.translation.z - 0.17).abs() < 1e-12);
        assert!(l.translation.x.abs() < 1e-12 && l.translation.y.abs() < 1e-12);
        assert_eq!(
            robot.collisions_in_root().len(),
            4,
            "base, wheels and laser housing"
        );
        assert!((robot.footprint_radius() - 0.105).abs() < 1e-12);
    }
}
