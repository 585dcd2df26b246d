//! The tf tree of a robot description: what `robot_state_publisher` would
//! broadcast for it, so that rviz's RobotModel display works without one.
//!
//! Fixed joints go on `tf_static` once; moving joints (the wheels) go on `tf`
//! with their current positions. If the laser plugin's `frameName` is not a
//! link of the URDF, a fixed frame is added under the sensor's link at the
//! sensor `<pose>`, so the scan can still be placed.

use super::robot::{JointKind, Robot};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

/// A transform that never changes: `child` in `parent` coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedFrame {
    pub parent: String,
    pub child: String,
    pub transform: Isometry3<f64>,
}

/// A joint whose transform depends on its position.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingJoint {
    pub name: String,
    pub parent: String,
    pub child: String,
    pub kind: JointKind,
    /// Child frame in the parent frame at position zero.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint (= child at zero) frame.
    pub axis: Vector3<f64>,
}

impl MovingJoint {
    /// Child frame in the parent frame at `position` (rad for revolute and
    /// continuous joints, m for prismatic ones).
    pub fn transform(&self, position: f64) -> Isometry3<f64> {
        let axis = Unit::try_new(self.axis, 1e-12).unwrap_or(Vector3::z_axis());
        let motion = match self.kind {
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(axis.into_inner() * position),
                UnitQuaternion::identity(),
            ),
            _ => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&axis, position),
            ),
        };
        self.origin * motion
    }
}

/// The frames of one robot, split by how they are published.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RobotFrames {
    pub fixed: Vec<FixedFrame>,
    pub moving: Vec<MovingJoint>,
}

impl RobotFrames {
    /// Splits the robot's joints. Floating and planar joints have no state
    /// here and are published fixed at their origin.
    pub fn new(robot: &Robot) -> Self {
        let mut frames = RobotFrames::default();
        for j in &robot.joints {
            match j.kind {
                JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => {
                    frames.moving.push(MovingJoint {
                        name: j.name.clone(),
                        parent: j.parent.clone(),
                        child: j.child.clone(),
                        kind: j.kind,
                        origin: j.origin,
                        axis: j.axis,
                    })
                }
                JointKind::Fixed | JointKind::Floating | JointKind::Planar => {
                    frames.fixed.push(FixedFrame {
                        parent: j.parent.clone(),
                        child: j.child.clone(),
                        transform: j.origin,
                    })
                }
            }
        }
        if let Some(laser) = &robot.laser {
            let is_link = robot.links.iter().any(|l| l.name == laser.frame);
            if !laser.frame.is_empty() && !is_link {
                frames.fixed.push(FixedFrame {
                    parent: laser.link.clone(),
                    child: laser.frame.clone(),
                    transform: laser.pose,
                });
            }
        }
        frames
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::fixtures::burger_robot as burger;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn fixed_and_moving_joints_are_split() {
        let f = RobotFrames::new(&burger());
        let fixed: Vec<_> = f.fixed.iter().map(|x| x.child.as_str()).collect();
        assert_eq!(fixed, ["base_link", "base_scan"]);
        let moving: Vec<_> = f.moving.iter().map(|x| x.name.as_str()).collect();
        assert_eq!(moving, ["wheel_left_joint", "wheel_right_joint"]);
    }

    #[test]
    fn a_laser_frame_that_is_no_link_hangs_under_its_link() {
        let mut r = burger();
        if let Some(l) = r.laser.as_mut() {
            l.frame = "laser_optical".into();
            l.pose = Isometry3::translation(0.0, 0.0, 0.05);
        }
        let f = RobotFrames::new(&r);
        let last = f.fixed.last().unwrap();
        assert_eq!((last.parent.as_str(), last.child.as_str()), ("base_scan", "laser_optical"));
        assert!((last.transform.translation.vector.z - 0.05).abs() < 1e-12);
    }

    #[test]
    fn wheel_transform_rotates_about_the_axis_after_the_origin() {
        let f = RobotFrames::new(&burger());
        let left = &f.moving[0];
        let t = left.transform(FRAC_PI_2);
        // Origin translation is kept.
        assert!((t.translation.vector - Vector3::new(0.0, 0.08, 0.023)).norm() < 1e-12);
        // A quarter turn about +y sends the child's +x to the parent's -z.
        let x = t.rotation * Vector3::x();
        assert!((x - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12, "{x}");
        let slide = MovingJoint { kind: JointKind::Prismatic, ..left.clone() };
        let s = slide.transform(0.5);
        assert!((s.translation.vector - Vector3::new(0.0, 0.58, 0.023)).norm() < 1e-12);
    }
}
