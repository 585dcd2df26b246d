//! The only door to C++: a Bullet collision world behind a `#[cxx::bridge]`.
//!
//! [`BulletWorld`] holds static objects (named by [`ObjectHandle`]s), one
//! robot shape that is *not* part of the world (rays never hit it), a contact
//! query of the robot against the world, and one batched ray cast per scan.
//! Nothing here knows about robots, URDF or SDF: callers convert their shapes
//! to [`Primitive`]s first.
//!
//! Bullet is built in single precision on Debian, so poses and distances pass
//! through `f32` inside: expect about 1e-6 m of rounding at a few metres.

mod bridge;

use bridge::ffi;
use std::fmt;

pub use bridge::ffi::Pose;

impl Pose {
    /// The identity transform.
    pub const IDENTITY: Pose = Pose {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        qx: 0.0,
        qy: 0.0,
        qz: 0.0,
        qw: 1.0,
    };

    /// A translation (m) and a unit quaternion `[x, y, z, w]`.
    pub fn new(translation: [f64; 3], rotation: [f64; 4]) -> Self {
        Pose {
            x: translation[0],
            y: translation[1],
            z: translation[2],
            qx: rotation[0],
            qy: rotation[1],
            qz: rotation[2],
            qw: rotation[3],
        }
    }
}

/// A world object. Small and `Copy`; ids are never reused within a world.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObjectHandle(u32);

impl ObjectHandle {
    /// The raw id Bullet stores (for diagnostics).
    pub fn index(self) -> u32 {
        self.0
    }
}

impl fmt::Display for ObjectHandle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "object #{}", self.0)
    }
}

/// A collision primitive in its own frame; cylinders run along +z.
#[derive(Debug, Clone, PartialEq)]
pub enum Primitive {
    /// Half side lengths along x, y, z (m).
    Box { half_extents: [f64; 3] },
    /// Radius and half length along z (m).
    Cylinder { radius: f64, half_length: f64 },
    /// Radius (m).
    Sphere { radius: f64 },
    /// An infinite plane through the frame origin with this normal (world
    /// objects only).
    Plane { normal: [f64; 3] },
    /// Triangles: `vertices` are x,y,z triples (m), `indices` index triples.
    /// A world mesh is used as is (concave allowed); a robot mesh is replaced
    /// by its convex hull, since Bullet cannot collide two concave meshes.
    Mesh {
        vertices: Vec<f64>,
        indices: Vec<u32>,
    },
}

impl Primitive {
    fn desc(&self, pose: &Pose) -> (ffi::ShapeDesc, &[f64], &[u32]) {
        let (kind, a, b, c) = match *self {
            Primitive::Box { half_extents: h } => (ffi::ShapeKind::Box, h[0], h[1], h[2]),
            Primitive::Cylinder {
                radius,
                half_length,
            } => (ffi::ShapeKind::Cylinder, radius, half_length, 0.0),
            Primitive::Sphere { radius } => (ffi::ShapeKind::Sphere, radius, 0.0, 0.0),
            Primitive::Plane { normal: n } => (ffi::ShapeKind::Plane, n[0], n[1], n[2]),
            Primitive::Mesh { .. } => (ffi::ShapeKind::Mesh, 0.0, 0.0, 0.0),
        };
        let (v, i): (&[f64], &[u32]) = match self {
            Primitive::Mesh { vertices, indices } => (vertices, indices),
            _ => (&[], &[]),
        };
        (
            ffi::ShapeDesc {
                kind,
                a,
                b,
                c,
                pose: *pose,
            },
            v,
            i,
        )
    }
}

/// One penetrating contact between the robot and a world object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    pub object: ObjectHandle,
    /// Contact point on the world object, world frame (m).
    pub point: [f64; 3],
    /// Penetration depth (m, > 0).
    pub depth: f64,
}

/// Errors of the Bullet layer; `operation` names the call, `message` is
/// what the C++ side said.
#[derive(Debug, thiserror::Error)]
pub enum BulletError {
    #[error("bullet: {operation} failed: {message}")]
    Rejected {
        operation: &'static str,
        message: String,
    },
    #[error("bullet: could not create the collision world")]
    CreateFailed,
}

fn rejected(operation: &'static str) -> impl FnOnce(cxx::Exception) -> BulletError {
    move |e| BulletError::Rejected {
        operation,
        message: e.what().to_owned(),
    }
}

/// A Bullet collision world with static objects and one robot shape.
pub struct BulletWorld {
    inner: cxx::UniquePtr<ffi::World>,
    contact_buf: Vec<ffi::ContactPoint>,
}

impl fmt::Debug for BulletWorld {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("BulletWorld")
            .field("objects", &self.len())
            .finish()
    }
}

impl BulletWorld {
    /// An empty world with an empty robot shape.
    pub fn new() -> Result<Self, BulletError> {
        let inner = ffi::new_world();
        if inner.is_null() {
            return Err(BulletError::CreateFailed);
        }
        Ok(Self {
            inner,
            contact_buf: Vec::new(),
        })
    }

    /// Adds a static object at `pose` (world frame).
    pub fn add_static(
        &mut self,
        shape: &Primitive,
        pose: &Pose,
    ) -> Result<ObjectHandle, BulletError> {
        let (d, v, i) = shape.desc(pose);
        self.inner
            .pin_mut()
            .add_static(&d, v, i)
            .map(ObjectHandle)
            .map_err(rejected("add_static"))
    }

    /// Removes an object; an unknown handle is an error.
    pub fn remove(&mut self, handle: ObjectHandle) -> Result<(), BulletError> {
        self.inner
            .pin_mut()
            .remove(handle.0)
            .map_err(rejected("remove"))
    }

    /// Moves an object (seen by the next ray cast and contact test).
    pub fn set_pose(&mut self, handle: ObjectHandle, pose: &Pose) -> Result<(), BulletError> {
        self.inner
            .pin_mut()
            .set_pose(handle.0, pose)
            .map_err(rejected("set_pose"))
    }

    /// Number of world objects.
    pub fn len(&self) -> usize {
        self.inner.object_count()
    }

    /// True when the world has no objects.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Removes every part of the robot shape (the robot then touches nothing).
    pub fn clear_robot_shape(&mut self) {
        self.inner.pin_mut().clear_robot();
    }

    /// Adds a part to the robot's compound shape, `pose` in the robot frame.
    /// A plane cannot be a robot part; a mesh becomes its convex hull.
    pub fn add_robot_part(&mut self, shape: &Primitive, pose: &Pose) -> Result<(), BulletError> {
        let (d, v, i) = shape.desc(pose);
        self.inner
            .pin_mut()
            .add_robot_part(&d, v, i)
            .map_err(rejected("add_robot_part"))
    }

    /// Places the robot shape (world frame).
    pub fn set_robot_pose(&mut self, pose: &Pose) -> Result<(), BulletError> {
        self.inner
            .pin_mut()
            .set_robot_pose(pose)
            .map_err(rejected("set_robot_pose"))
    }

    /// Replaces `out` by every penetrating contact of the robot with the
    /// world, in a reproducible order (by object id, then Bullet's order).
    pub fn robot_contacts(&mut self, out: &mut Vec<Contact>) {
        self.contact_buf.clear();
        self.inner.pin_mut().contact_test(&mut self.contact_buf);
        out.clear();
        out.extend(self.contact_buf.iter().map(|c| Contact {
            object: ObjectHandle(c.id),
            point: [c.x, c.y, c.z],
            depth: -c.distance,
        }));
    }

    /// Casts `out.len()` rays from `origin`, ray `i` along the unit vector
    /// `dirs[3i..3i+3]`, up to `max_dist` metres; writes the hit distance or
    /// `f64::INFINITY`. One FFI call for the whole batch.
    pub fn cast_rays(
        &self,
        origin: [f64; 3],
        dirs: &[f64],
        max_dist: f64,
        out: &mut [f64],
    ) -> Result<(), BulletError> {
        self.inner
            .cast_rays(&origin, dirs, max_dist, out)
            .map_err(rejected("cast_rays"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 0.1 m-radius, 0.2 m-tall cylinder standing on the robot's origin.
    fn add_small_robot(w: &mut BulletWorld) {
        let robot = Primitive::Cylinder {
            radius: 0.1,
            half_length: 0.1,
        };
        w.add_robot_part(&robot, &at(0.0, 0.0, 0.1)).unwrap();
    }

    fn at(x: f64, y: f64, z: f64) -> Pose {
        Pose::new([x, y, z], [0.0, 0.0, 0.0, 1.0])
    }

    #[test]
    fn ray_hits_box_face_and_misses_after_removal() {
        let mut w = BulletWorld::new().unwrap();
        let h = w
            .add_static(
                &Primitive::Box {
                    half_extents: [0.5, 0.5, 0.5],
                },
                &at(2.0, 0.0, 0.0),
            )
            .unwrap();
        let mut out = [0.0; 2];
        w.cast_rays(
            [0.0, 0.0, 0.0],
            &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            5.0,
            &mut out,
        )
        .unwrap();
        assert!((out[0] - 1.5).abs() < 1e-5, "{}", out[0]);
        assert!(out[1].is_infinite());
        w.remove(h).unwrap();
        w.cast_rays(
            [0.0, 0.0, 0.0],
            &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            5.0,
            &mut out,
        )
        .unwrap();
        assert!(out[0].is_infinite());
        assert!(w.remove(h).is_err(), "removing twice must fail, not crash");
    }

    #[test]
    fn moved_object_is_seen_at_its_new_pose() {
        let mut w = BulletWorld::new().unwrap();
        let h = w
            .add_static(&Primitive::Sphere { radius: 0.25 }, &at(1.0, 0.0, 0.0))
            .unwrap();
        w.set_pose(h, &at(3.0, 0.0, 0.0)).unwrap();
        let mut out = [0.0; 1];
        w.cast_rays([0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 5.0, &mut out)
            .unwrap();
        assert!((out[0] - 2.75).abs() < 1e-5, "{}", out[0]);
    }

    #[test]
    fn robot_contact_reports_object_and_depth() {
        let mut w = BulletWorld::new().unwrap();
        let wall = w
            .add_static(
                &Primitive::Box {
                    half_extents: [0.05, 1.0, 0.25],
                },
                &at(1.0, 0.0, 0.25),
            )
            .unwrap();
        add_small_robot(&mut w);
        let mut contacts = Vec::new();
        w.set_robot_pose(&at(0.0, 0.0, 0.0)).unwrap();
        w.robot_contacts(&mut contacts);
        assert!(contacts.is_empty());
        w.set_robot_pose(&at(0.86, 0.0, 0.0)).unwrap();
        w.robot_contacts(&mut contacts);
        assert!(!contacts.is_empty());
        assert_eq!(contacts[0].object, wall);
        let deepest = contacts.iter().map(|c| c.depth).fold(0.0, f64::max);
        assert!((deepest - 0.01).abs() < 2e-3, "depth {deepest}");
    }

    #[test]
    fn robot_touches_a_plane_only_where_it_reaches_it() {
        // The contact test skips a plane the robot's box lies wholly above
        // (bullet.cc, needsCollision); every plane it reaches is still tested.
        let mut w = BulletWorld::new().unwrap();
        let ground = w
            .add_static(&Primitive::Plane { normal: [0.0, 0.0, 1.0] }, &Pose::IDENTITY)
            .unwrap();
        let wall = w
            .add_static(&Primitive::Plane { normal: [-1.0, 0.0, 0.0] }, &at(1.0, 0.0, 0.0))
            .unwrap();
        add_small_robot(&mut w);
        let mut contacts = Vec::new();
        let deepest = |contacts: &[Contact], o: ObjectHandle| {
            contacts
                .iter()
                .filter(|c| c.object == o)
                .map(|c| c.depth)
                .fold(0.0, f64::max)
        };
        // Lifted 5 mm, in the open: nothing.
        w.set_robot_pose(&at(0.0, 0.0, 0.005)).unwrap();
        w.robot_contacts(&mut contacts);
        assert!(contacts.is_empty(), "{contacts:?}");
        // Sunk 2 cm into the ground.
        w.set_robot_pose(&at(0.0, 0.0, -0.02)).unwrap();
        w.robot_contacts(&mut contacts);
        let d = deepest(&contacts, ground);
        assert!((d - 0.02).abs() < 2e-3, "ground depth {d}");
        assert_eq!(deepest(&contacts, wall), 0.0);
        // Resting on it (no clearance): tested, and no overlap.
        w.set_robot_pose(&at(0.0, 0.0, 0.0)).unwrap();
        w.robot_contacts(&mut contacts);
        assert!(deepest(&contacts, ground) < 1e-3, "{contacts:?}");
        // Lifted, 3 cm into the wall plane at x = 1 (normal -x).
        w.set_robot_pose(&at(0.93, 0.0, 0.005)).unwrap();
        w.robot_contacts(&mut contacts);
        let d = deepest(&contacts, wall);
        assert!((d - 0.03).abs() < 2e-3, "wall depth {d}");
        assert_eq!(deepest(&contacts, ground), 0.0);
    }

    #[test]
    fn bad_input_is_an_error_not_a_crash() {
        let mut w = BulletWorld::new().unwrap();
        assert!(w
            .add_static(
                &Primitive::Box {
                    half_extents: [0.0, 1.0, 1.0]
                },
                &Pose::IDENTITY
            )
            .is_err());
        assert!(w
            .add_static(&Primitive::Sphere { radius: f64::NAN }, &Pose::IDENTITY)
            .is_err());
        assert!(w
            .add_static(
                &Primitive::Sphere { radius: 1.0 },
                &at(f64::INFINITY, 0.0, 0.0)
            )
            .is_err());
        let bad_mesh = Primitive::Mesh {
            vertices: vec![0.0; 9],
            indices: vec![0, 1, 7],
        };
        assert!(w.add_static(&bad_mesh, &Pose::IDENTITY).is_err());
        let plane = Primitive::Plane {
            normal: [0.0, 0.0, 1.0],
        };
        assert!(w.add_robot_part(&plane, &Pose::IDENTITY).is_err());
        assert!(w.set_robot_pose(&at(f64::NAN, 0.0, 0.0)).is_err());
        let mut out = [0.0; 2];
        assert!(w
            .cast_rays([0.0; 3], &[1.0, 0.0, 0.0], 5.0, &mut out)
            .is_err());
        assert_eq!(w.len(), 0);
    }

    #[test]
    fn tilted_ray_hits_the_ground_plane() {
        let mut w = BulletWorld::new().unwrap();
        w.add_static(
            &Primitive::Plane {
                normal: [0.0, 0.0, 1.0],
            },
            &Pose::IDENTITY,
        )
        .unwrap();
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let mut out = [0.0; 2];
        w.cast_rays([0.0, 0.0, 1.0], &[s, 0.0, -s, 1.0, 0.0, 0.0], 5.0, &mut out)
            .unwrap();
        assert!((out[0] - 2f64.sqrt()).abs() < 1e-6, "{}", out[0]);
        assert!(out[1].is_infinite(), "a level ray never meets the ground");
    }

    #[test]
    fn ray_from_inside_a_solid_hits_at_zero() {
        let mut w = BulletWorld::new().unwrap();
        w.add_static(
            &Primitive::Cylinder {
                radius: 0.5,
                half_length: 0.5,
            },
            &Pose::IDENTITY,
        )
        .unwrap();
        let mut out = [1.0; 1];
        w.cast_rays([0.1, 0.0, 0.0], &[1.0, 0.0, 0.0], 5.0, &mut out)
            .unwrap();
        assert_eq!(out[0], 0.0);
    }

    #[test]
    fn mesh_is_hit_by_rays() {
        let mut w = BulletWorld::new().unwrap();
        // One triangle in the plane x = 1 covering the +x ray.
        let mesh = Primitive::Mesh {
            vertices: vec![1.0, -1.0, -1.0, 1.0, 1.0, -1.0, 1.0, 0.0, 1.0],
            indices: vec![0, 1, 2],
        };
        w.add_static(&mesh, &Pose::IDENTITY).unwrap();
        let mut out = [0.0; 1];
        w.cast_rays([0.0; 3], &[1.0, 0.0, 0.0], 5.0, &mut out)
            .unwrap();
        assert!((out[0] - 1.0).abs() < 1e-5, "{}", out[0]);
    }
}
