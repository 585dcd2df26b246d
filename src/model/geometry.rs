//! Plain geometry types shared by robot and world descriptions.
//!
//! Units are SI (metres, radians); poses are `nalgebra::Isometry3<f64>`
//! mapping child-frame coordinates into the parent frame.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use std::path::PathBuf;

/// A collision or visual shape, in its own frame (centred at the origin;
/// cylinders along +z, as in URDF and SDF).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Full side lengths along x, y, z, in metres.
    Box {
        /// Side lengths (m).
        size: Vector3<f64>,
    },
    /// Radius and full length (along z), in metres.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Full length along z (m).
        length: f64,
    },
    /// Radius in metres.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// An infinite plane through the origin with this unit normal.
    Plane {
        /// Unit normal, pointing to the free side.
        normal: Vector3<f64>,
    },
    /// A triangle mesh, already loaded and scaled (metres).
    Mesh(TriangleMesh),
}

/// A triangle mesh loaded from a file (STL), with scale applied.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions in the shape's frame (m).
    pub vertices: Vec<Point3<f64>>,
    /// Indices into `vertices`, wound as in the file.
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
    /// The shape, in its own frame.
    pub shape: Shape,
}

/// A pose in the ground plane: position in metres, heading in radians
/// (counter-clockwise from +x), in whatever frame the owner states.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Pose2 {
    /// Position along x (m).
    pub x: f64,
    /// Position along y (m).
    pub y: f64,
    /// Heading (rad), counter-clockwise from +x.
    pub yaw: f64,
}

impl Pose2 {
    /// A pose from x, y (m) and yaw (rad).
    pub const fn new(x: f64, y: f64, yaw: f64) -> Self {
        Self { x, y, yaw }
    }

    /// This pose as a rigid transform at z = 0 (a rotation of `yaw` about +z).
    pub fn to_isometry(self) -> Isometry3<f64> {
        Isometry3::new(Vector3::new(self.x, self.y, 0.0), Vector3::new(0.0, 0.0, self.yaw))
    }

    /// The ground-plane part of a rigid transform: x, y and the heading
    /// ([`yaw_of`] its rotation).
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        let t = &iso.translation.vector;
        Self::new(t.x, t.y, yaw_of(&iso.rotation))
    }
}

/// Heading (rotation about +z) of a unit quaternion, in radians in (-pi, pi].
pub fn yaw_of(q: &UnitQuaternion<f64>) -> f64 {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
}
