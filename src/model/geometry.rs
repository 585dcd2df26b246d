//! Plain geometry types shared by robot and world descriptions.
//!
//! Units are SI (metres, radians); poses are `nalgebra::Isometry3<f64>`
//! mapping child-frame coordinates into the parent frame.

use nalgebra::{Isometry3, Point3, Vector3};
use std::path::PathBuf;

/// A collision or visual shape, in its own frame (centred at the origin;
/// cylinders along +z, as in URDF and SDF).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Full side lengths along x, y, z, in metres.
    Box { size: Vector3<f64> },
    /// Radius and full length (along z), in metres.
    Cylinder { radius: f64, length: f64 },
    /// Radius in metres.
    Sphere { radius: f64 },
    /// An infinite plane through the origin with this unit normal.
    Plane { normal: Vector3<f64> },
    /// A triangle mesh, already loaded and scaled (metres).
    Mesh(TriangleMesh),
}

/// A triangle mesh loaded from a file (STL), with scale applied.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangleMesh {
    pub vertices: Vec<Point3<f64>>,
    pub triangles: Vec<[u32; 3]>,
    /// The file it came from, for error messages.
    pub source: PathBuf,
}

/// A shape placed in a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedShape {
    /// Name from the description (`<collision name=...>`), may be empty.
    pub name: String,
    /// Pose of the shape in the owning frame (link or model).
    pub pose: Isometry3<f64>,
    pub shape: Shape,
}

/// A pose in the ground plane: position in metres, heading in radians
/// (counter-clockwise from +x), in whatever frame the owner states.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Pose2 {
    pub x: f64,
    pub y: f64,
    pub yaw: f64,
}

impl Pose2 {
    pub const fn new(x: f64, y: f64, yaw: f64) -> Self {
        Self { x, y, yaw }
    }
}
