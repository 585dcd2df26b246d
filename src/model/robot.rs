//! A robot description: URDF links and joints plus the Gazebo extension tags
//! (diff-drive plugin, ray sensor) that a Gazebo user would write.
//!
//! CONTRACT (shared by model/ and sim/): the type shapes below are agreed;
//! fields may be added, not renamed or removed, without telling the others.

use super::geometry::PlacedShape;
use nalgebra::{Isometry3, Vector3};
use std::path::PathBuf;

/// A parsed robot description.
#[derive(Debug, Clone)]
pub struct Robot {
    /// `<robot name=...>`.
    pub name: String,
    /// Name of the root link (for a TurtleBot-like robot: `base_footprint`,
    /// which lies on the ground plane, z = 0).
    pub root_link: String,
    /// Every `<link>`, in file order.
    pub links: Vec<Link>,
    /// Every `<joint>`, in file order; they form a tree rooted at `root_link`.
    pub joints: Vec<Joint>,
    /// From `libgazebo_ros_diff_drive.so`, or fallbacks from the URDF alone.
    pub diff_drive: DiffDrive,
    /// From `<gazebo reference=..><sensor type="ray">`, if any.
    pub laser: Option<Laser>,
    /// File the description came from (for error messages).
    pub source: PathBuf,
    /// The URDF text as read, for `robot_description`.
    pub urdf_xml: String,
}

/// One URDF `<link>`.
#[derive(Debug, Clone)]
pub struct Link {
    /// `<link name=...>`.
    pub name: String,
    /// Collision shapes, poses relative to this link's frame.
    pub collisions: Vec<PlacedShape>,
    /// Visual shapes, poses relative to this link's frame.
    pub visuals: Vec<PlacedShape>,
    /// Mass in kg (0 when the URDF has no `<inertial>`).
    pub mass: f64,
}

/// The URDF joint `type`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// `fixed`.
    Fixed,
    /// `continuous`: unlimited rotation.
    Continuous,
    /// `revolute`: limited rotation.
    Revolute,
    /// `prismatic`: sliding.
    Prismatic,
    /// `floating`: free 6-DOF.
    Floating,
    /// `planar`: moves in a plane.
    Planar,
}

/// One URDF `<joint>`.
#[derive(Debug, Clone)]
pub struct Joint {
    /// `<joint name=...>`.
    pub name: String,
    /// `<joint type=...>`.
    pub kind: JointKind,
    /// Parent link name.
    pub parent: String,
    /// Child link name.
    pub child: String,
    /// Pose of the child frame in the parent frame at zero joint position.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Vector3<f64>,
}

/// Where odometry comes from, as the Gazebo plugin's `odometrySource`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OdometrySource {
    /// Ground truth from the simulator (`world`, Gazebo's default `1`).
    World,
    /// Integrated from wheel encoders (`encoder`, `0`).
    Encoder,
}

/// Parameters of Gazebo's `libgazebo_ros_diff_drive.so` plugin.
#[derive(Debug, Clone)]
pub struct DiffDrive {
    /// `leftJoint`: the left wheel's joint.
    pub left_joint: String,
    /// `rightJoint`: the right wheel's joint.
    pub right_joint: String,
    /// Distance between the wheel centres, in metres.
    pub wheel_separation: f64,
    /// Wheel diameter, in metres.
    pub wheel_diameter: f64,
    /// Acceleration limit at the wheel rim, in m/s^2, as the plugin applies
    /// it (0 = unlimited).
    pub wheel_acceleration: f64,
    /// Torque limit per wheel, in N·m.
    pub wheel_torque: f64,
    /// `commandTopic`: the geometry_msgs/Twist subscription.
    pub command_topic: String,
    /// `odometryTopic`: the nav_msgs/Odometry publication.
    pub odometry_topic: String,
    /// `odometryFrame`: the odometry's parent frame.
    pub odometry_frame: String,
    /// `robotBaseFrame`: the odometry's child frame.
    pub robot_base_frame: String,
    /// Odometry and wheel tf publication rate, in Hz.
    pub update_rate: f64,
    /// `odometrySource`.
    pub odometry_source: OdometrySource,
    /// `publishOdomTF`: broadcast odom -> base frame.
    pub publish_odom_tf: bool,
    /// `publishWheelTF`: broadcast the wheel links' transforms.
    pub publish_wheel_tf: bool,
    /// `publishWheelJointState`: publish sensor_msgs/JointState for the wheels.
    pub publish_wheel_joint_state: bool,
}

/// A planar ray sensor (`<sensor type="ray">` with the laser plugin).
#[derive(Debug, Clone)]
pub struct Laser {
    /// Link the sensor is attached to (`<gazebo reference=...>`).
    pub link: String,
    /// Sensor `<pose>` relative to that link.
    pub pose: Isometry3<f64>,
    /// Scans per second, in Hz.
    pub update_rate: f64,
    /// Rays per scan (`<horizontal><samples>`), spread evenly from
    /// `min_angle` to `max_angle` inclusive.
    pub samples: u32,
    /// First ray's angle in radians, counter-clockwise from the sensor's +x axis.
    pub min_angle: f64,
    /// Last ray's angle in radians.
    pub max_angle: f64,
    /// Shortest reported range, in metres.
    pub range_min: f64,
    /// Longest reported range, in metres (beyond it: `inf`).
    pub range_max: f64,
    /// Range quantum, in metres (0 = none).
    pub range_resolution: f64,
    /// Mean of the gaussian noise on each range, in metres.
    pub noise_mean: f64,
    /// Standard deviation of that noise, in metres (0 = none).
    pub noise_stddev: f64,
    /// The laser plugin's `topicName` (default `scan`).
    pub topic: String,
    /// The laser plugin's `frameName` (default: the link).
    pub frame: String,
}

impl Robot {
    /// The link called `name`.
    pub fn link(&self, name: &str) -> Option<&Link> {
        self.links.iter().find(|l| l.name == name)
    }

    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// Pose of link `link` in the root link's frame with every joint at zero,
    /// composed along the kinematic tree (root -> ... -> link). `None` for an
    /// unknown link.
    pub fn link_pose(&self, link: &str) -> Option<Isometry3<f64>> {
        self.link(link)?;
        let mut pose = Isometry3::identity();
        let mut current = link;
        // The loader rejects cycles; the bound keeps a hand-built robot with
        // one from looping forever.
        for _ in 0..=self.joints.len() {
            if current == self.root_link {
                return Some(pose);
            }
            let joint = self.joints.iter().find(|j| j.child == current)?;
            pose = joint.origin * pose;
            current = &joint.parent;
        }
        None
    }

    /// Every collision shape with its pose in the root link's frame (joints
    /// at zero). For a TurtleBot-like robot the root is `base_footprint`, so
    /// these are relative to the ground point under the wheel axle centre.
    pub fn collisions_in_root(&self) -> Vec<PlacedShape> {
        self.links
            .iter()
            .filter_map(|l| self.link_pose(&l.name).map(|p| (l, p)))
            .flat_map(|(l, p)| {
                l.collisions.iter().map(move |c| PlacedShape { name: c.name.clone(), pose: p * c.pose, shape: c.shape.clone() })
            })
            .collect()
    }

    /// The largest horizontal distance from the root origin's vertical axis
    /// to any collision shape (m): the radius of the disc a planner must keep
    /// clear. 0 for a robot without collision shapes.
    pub fn footprint_radius(&self) -> f64 {
        self.collisions_in_root()
            .iter()
            .map(|c| super::footprint::max_xy_distance(&c.shape, &c.pose))
            .fold(0.0, f64::max)
    }

    /// Pose of the laser frame (sensor `<pose>` included) in the root frame.
    pub fn laser_pose(&self) -> Option<Isometry3<f64>> {
        let laser = self.laser.as_ref()?;
        Some(self.link_pose(&laser.link)? * laser.pose)
    }

    /// Total mass of all links, in kg.
    pub fn total_mass(&self) -> f64 {
        self.links.iter().map(|l| l.mass).sum()
    }
}
