//! The `#[cxx::bridge]` declaration: shared plain structs and the C++
//! `World` facade implemented in `src/bullet/bullet.cc`. Only
//! [`super::BulletWorld`] calls into it.

#[cxx::bridge(namespace = "pro_dueling::bullet")]
pub(crate) mod ffi {
    /// A rigid transform: translation in metres, rotation as a unit
    /// quaternion (x, y, z, w).
    #[derive(Debug, Clone, Copy, PartialEq)]
    struct Pose {
        x: f64,
        y: f64,
        z: f64,
        qx: f64,
        qy: f64,
        qz: f64,
        qw: f64,
    }

    /// Which primitive a [`ShapeDesc`] describes.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    enum ShapeKind {
        /// `a, b, c` = half extents along x, y, z (m).
        Box,
        /// `a` = radius, `b` = half length along z (m).
        Cylinder,
        /// `a` = radius (m).
        Sphere,
        /// `a, b, c` = unit normal; the plane passes through the pose origin.
        Plane,
        /// Vertices and indices are passed beside the description.
        Mesh,
    }

    /// A shape and its pose (in the world for static objects, in the robot
    /// frame for robot parts).
    #[derive(Debug, Clone, Copy, PartialEq)]
    struct ShapeDesc {
        kind: ShapeKind,
        a: f64,
        b: f64,
        c: f64,
        pose: Pose,
    }

    /// One penetrating contact between the robot and a world object.
    #[derive(Debug, Clone, Copy, PartialEq)]
    struct ContactPoint {
        /// Id of the world object (from `add_static`).
        id: u32,
        /// Contact point on the world object, world frame (m).
        x: f64,
        y: f64,
        z: f64,
        /// Signed distance (m); negative = penetration depth.
        distance: f64,
    }

    unsafe extern "C++" {
        include!("pro_dueling/bullet.h");

        type World;

        fn new_world() -> UniquePtr<World>;
        fn add_static(
            self: Pin<&mut World>,
            shape: &ShapeDesc,
            vertices: &[f64],
            indices: &[u32],
        ) -> Result<u32>;
        fn remove(self: Pin<&mut World>, id: u32) -> Result<()>;
        fn set_pose(self: Pin<&mut World>, id: u32, pose: &Pose) -> Result<()>;
        fn object_count(self: &World) -> usize;
        fn clear_robot(self: Pin<&mut World>);
        fn add_robot_part(
            self: Pin<&mut World>,
            shape: &ShapeDesc,
            vertices: &[f64],
            indices: &[u32],
        ) -> Result<()>;
        fn set_robot_pose(self: Pin<&mut World>, pose: &Pose) -> Result<()>;
        fn contact_test(self: Pin<&mut World>, out: &mut Vec<ContactPoint>) -> usize;
        fn cast_rays(
            self: &World,
            origin: &[f64],
            dirs: &[f64],
            max_dist: f64,
            out: &mut [f64],
        ) -> Result<()>;
    }
}

// SAFETY: a `World` owns its Bullet objects outright and touches no
// thread-local or shared mutable state, so it may move between threads
// (the ROS node keeps the simulator behind a mutex). It is not `Sync`:
// Bullet does not document its queries as safe to run concurrently.
unsafe impl Send for ffi::World {}
