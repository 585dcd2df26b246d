//! Description files -> plain Rust types. Never touches Bullet; the only
//! layer that reads XML.
//!
//! - Robots: [`load_robot`] / [`Robot::from_urdf_str`] read URDF with
//!   urdf-rs, plus the Gazebo extension tags (read with roxmltree, since
//!   urdf-rs drops them) for the diff-drive plugin and the ray sensor.
//! - Worlds: [`load_world`] reads an SDF subset (see [`sdf`]) or a
//!   map_server occupancy map extruded to walls (see [`occupancy`]);
//!   [`parse_sdf_model`] reads one `<sdf><model>` for `spawn_sdf_model`.
//! - Tasks: [`load_tasks`] reads `config/tasks.yaml`.
//! - Footprints: [`WorldModel::footprint_2d`] for planning and plots.
//! - Plane geometry for the shortest-path bound: convex polygons
//!   (`convex_polygon`) and the visibility-graph search (`visibility`).
//!
//! # URDF: what is read, what is ignored
//!
//! Read: links (collision and visual geometry: box, cylinder, sphere, STL
//! mesh with scale; inertial mass), joints (type, parent, child, origin,
//! axis), `package://` URIs through `ROS_PACKAGE_PATH` (a folder whose
//! package.xml `<name>` is the package, else a folder of that name) and
//! relative mesh paths against the URDF's folder.
//!
//! Ignored: inertia tensors and inertial origins, joint limits, dynamics,
//! calibration, mimic and safety controllers, materials and textures,
//! non-STL visual meshes (COLLADA, OBJ: rviz reads them itself from
//! `robot_description`), `<transmission>`, and every `<gazebo>` tag other
//! than the two below (materials, friction `mu1`/`mu2`, other plugins).
//! Rejected with an error: capsules, spherical joints, non-STL collision
//! meshes.
//!
//! # Gazebo tags
//!
//! - `<gazebo><plugin filename="libgazebo_ros_diff_drive.so">`: leftJoint,
//!   rightJoint, wheelSeparation, wheelDiameter, wheelAcceleration,
//!   wheelTorque, commandTopic, odometryTopic, odometryFrame,
//!   robotBaseFrame, updateRate, odometrySource (`world`/`encoder`),
//!   publishOdomTF, publishWheelTF, publishWheelJointState; an absent tag
//!   takes the plugin's own default ([`DiffDrive::gazebo_default`]).
//! - `<gazebo reference="LINK"><sensor type="ray">` (or `gpu_ray`): `<pose>`,
//!   `<update_rate>`, `<ray><scan><horizontal>` samples/min_angle/max_angle,
//!   `<range>` min/max/resolution, `<noise>` gaussian mean/stddev; the
//!   plugin `libgazebo_ros_laser.so` (or `_gpu_laser`, or ROS 2's
//!   `libgazebo_ros_ray_sensor.so`) gives topicName and frameName. Absent
//!   SDF values take sdformat's defaults (640 samples, angles and ranges 0);
//!   absent plugin values are topic `scan` and frame = the link (Gazebo's
//!   own default, `/world`, is never what a robot means). The horizontal
//!   `<resolution>` multiplier and `<vertical>` rays are ignored: the scan
//!   is planar with `samples` rays.
//!
//! # Fallbacks without Gazebo tags
//!
//! - Drive: the first continuous joints whose names contain `left` and
//!   `right`; wheel separation = the distance between their frames (joints
//!   at zero); wheel diameter = twice the radius of the left wheel link's
//!   first cylinder (or sphere), collision before visual; everything else
//!   from [`DiffDrive::gazebo_default`]. Neither tag nor such joints: error.
//! - Laser: the first link named `base_scan`, `scan`, `laser`, `base_laser`
//!   or containing `lidar`/`laser` gets TurtleBot3's LDS-01 as
//!   turtlebot3_gazebo models it ([`Laser::turtlebot3_lds`]). Otherwise the
//!   robot has no laser (`Robot::laser` is `None`).

pub(crate) mod convex_polygon;
pub mod distance_field;
pub mod error;
#[cfg(test)]
pub(crate) mod fixtures;
pub mod footprint;
pub mod frames;
pub mod geometry;
pub mod limits;
pub mod motion;
pub mod occupancy;
pub mod package;
pub mod robot;
pub mod sdf;
pub mod search_path;
pub mod stl;
pub mod tasks;
#[cfg(test)]
mod paper_worlds;
mod urdf;
pub(crate) mod visibility;
pub mod world;
mod world_file;
mod xml;

pub use distance_field::GeodesicField;
pub use error::ModelError;
pub use footprint::{convex_hull, Footprint2d, FOOTPRINT_Z_MAX, FOOTPRINT_Z_MIN};
pub use frames::{FixedFrame, MovingJoint, RobotFrames};
pub use geometry::{PlacedShape, Pose2, Shape, TriangleMesh};
pub use motion::{ConstantTwist, Keyframe, MotionError, MotionSpec, Script};
pub use occupancy::{load_occupancy_map, Cell, OccupancyMap, MAP_WALL_HEIGHT};
pub use package::{package_root, package_root_or, resolve_relative, resolve_world, PackageNotFound};
pub use robot::{DiffDrive, Joint, JointKind, Laser, Link, OdometrySource, Robot};
pub use sdf::{parse_sdf_model, parse_sdf_world};
pub use search_path::ModelSearchPath;
pub use stl::load_stl;
pub use tasks::{find_task, load_tasks, AlgorithmPair, ObstacleShape, ObstacleSpec, TaskSpec};
pub use urdf::{load_robot, load_robot_with};
pub use world::{World, WorldModel};
pub use world_file::load_world;
