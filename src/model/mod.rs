//! Description files -> plain Rust types. Never touches Bullet.
pub mod geometry;
pub mod robot;
pub mod world;

pub use geometry::{PlacedShape, Pose2, Shape, TriangleMesh};
pub use robot::{DiffDrive, Joint, JointKind, Laser, Link, OdometrySource, Robot};
pub use world::{World, WorldModel};
