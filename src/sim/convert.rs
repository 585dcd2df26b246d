//! Conversions at the sim/bullet boundary, and the robot's kinematic tree
//! flattened into its root frame (at zero joint positions).

use super::SimError;
use crate::bullet::{Pose, Primitive};
use crate::model::{PlacedShape, Pose2, Robot, Shape};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;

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

/// Pose of every link reachable from the root, in the root frame, with all
/// joints at zero. Links not connected to the root are left out.
pub fn link_poses(robot: &Robot) -> HashMap<&str, Isometry3<f64>> {
    let mut poses: HashMap<&str, Isometry3<f64>> = HashMap::new();
    poses.insert(robot.root_link.as_str(), Isometry3::identity());
    // Joints may be listed in any order; sweep until nothing changes. The
    // bound keeps a malformed (cyclic) description from looping forever.
    for _ in 0..=robot.joints.len() {
        let mut changed = false;
        for j in &robot.joints {
            if poses.contains_key(j.child.as_str()) {
                continue;
            }
            if let Some(parent) = poses.get(j.parent.as_str()).copied() {
                poses.insert(j.child.as_str(), parent * j.origin);
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    poses
}

/// Every collision shape of the robot, placed in the root frame.
pub fn collisions_in_root(robot: &Robot) -> Vec<PlacedShape> {
    let poses = link_poses(robot);
    robot
        .links
        .iter()
        .filter_map(|l| poses.get(l.name.as_str()).map(|p| (l, *p)))
        .flat_map(|(l, p)| {
            l.collisions.iter().map(move |c| PlacedShape {
                name: c.name.clone(),
                pose: p * c.pose,
                shape: c.shape.clone(),
            })
        })
        .collect()
}

/// The laser's pose in the robot's root frame: link pose, then sensor pose.
pub fn laser_in_root(robot: &Robot) -> Result<Option<Isometry3<f64>>, SimError> {
    let Some(laser) = &robot.laser else {
        return Ok(None);
    };
    let poses = link_poses(robot);
    match poses.get(laser.link.as_str()) {
        Some(p) => Ok(Some(p * laser.pose)),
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
        let robot = super::super::fixtures::burger_robot();
        let l = laser_in_root(&robot).unwrap().unwrap();
        assert!((l.translation.z - 0.17).abs() < 1e-12);
        assert!(l.translation.x.abs() < 1e-12 && l.translation.y.abs() < 1e-12);
        let shapes = collisions_in_root(&robot);
        assert!(shapes.len() >= 3, "base, wheels and laser housing");
    }
}
