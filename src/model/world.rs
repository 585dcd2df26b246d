//! A world: static and dynamic models with collision shapes, from SDF (or an
//! occupancy map extruded to walls).
//!
//! CONTRACT (shared by model/ and sim/): the type shapes below are agreed;
//! fields may be added, not renamed or removed, without telling the others.

use super::footprint::Footprint2d;
use super::geometry::{PlacedShape, Shape};
use super::motion::MotionSpec;
use nalgebra::{Isometry3, Point2, Vector3};
use std::path::PathBuf;

/// A loaded world.
#[derive(Debug, Clone)]
pub struct World {
    /// `<world name=...>` (a map world: the YAML's file stem).
    pub name: String,
    /// Every model, in file order (names unique).
    pub models: Vec<WorldModel>,
    /// The file it came from.
    pub source: PathBuf,
}

/// One `<model>` of a world (or one spawned at run time).
#[derive(Debug, Clone)]
pub struct WorldModel {
    /// Model name, unique in its world.
    pub name: String,
    /// Model frame in the world frame.
    pub pose: Isometry3<f64>,
    /// `<static>`: immovable (walls, obstacles) or free to be pushed.
    pub is_static: bool,
    /// Collision shapes, poses relative to the model frame (link and
    /// collision poses already composed).
    pub collisions: Vec<PlacedShape>,
    /// Visual shapes, poses relative to the model frame.
    pub visuals: Vec<PlacedShape>,
    /// RGBA of the first visual material, if the file gives one.
    pub color: Option<[f32; 4]>,
    /// How it moves, if it does (an SDF `<actor>`'s script, a task's
    /// motion); `None` stays where it is put.
    pub motion: Option<MotionSpec>,
}

impl WorldModel {
    /// Gazebo's `model://ground_plane`: a static infinite plane z = 0.
    pub fn ground_plane() -> Self {
        let plane = PlacedShape { name: "collision".into(), pose: Isometry3::identity(), shape: Shape::Plane { normal: Vector3::z() } };
        Self {
            name: "ground_plane".into(),
            pose: Isometry3::identity(),
            is_static: true,
            collisions: vec![plane.clone()],
            visuals: vec![PlacedShape { name: "visual".into(), ..plane }],
            color: Some([0.8, 0.8, 0.8, 1.0]),
            motion: None,
        }
    }

    /// Footprints of the collision shapes in the world's xy plane, at the
    /// model's current `pose`; only shapes reaching into the band
    /// [`FOOTPRINT_Z_MIN`](super::footprint::FOOTPRINT_Z_MIN)..
    /// [`FOOTPRINT_Z_MAX`](super::footprint::FOOTPRINT_Z_MAX) (m) count, so
    /// the ground plane and floor tiles have none.
    pub fn footprint_2d(&self) -> Vec<Footprint2d> {
        self.collisions
            .iter()
            .filter_map(|c| Footprint2d::of_shape(&c.shape, &(self.pose * c.pose)))
            .collect()
    }
}

impl World {
    /// The model called `name`.
    pub fn model(&self, name: &str) -> Option<&WorldModel> {
        self.models.iter().find(|m| m.name == name)
    }

    /// Footprints of every model (see [`WorldModel::footprint_2d`]).
    pub fn footprint_2d(&self) -> Vec<Footprint2d> {
        self.models.iter().flat_map(|m| m.footprint_2d()).collect()
    }

    /// Smallest distance from `p` (world xy, m) to any footprint
    /// (infinity in an empty world). A disc robot of radius r centred at
    /// `p` touches an obstacle iff this is below r.
    pub fn clearance_at(&self, p: Point2<f64>) -> f64 {
        self.footprint_2d().iter().map(|f| f.distance_to_point(p)).fold(f64::INFINITY, f64::min)
    }

    /// Smallest distance from the segment `a`-`b` to any footprint: a disc
    /// of radius r sweeping the segment hits an obstacle iff this is below r.
    pub fn clearance_along(&self, a: Point2<f64>, b: Point2<f64>) -> f64 {
        self.footprint_2d().iter().map(|f| f.distance_to_segment(a, b)).fold(f64::INFINITY, f64::min)
    }

    /// Axis-aligned bounds of all footprints (min, max corner), `None` for a
    /// world without any.
    pub fn bounds_2d(&self) -> Option<(Point2<f64>, Point2<f64>)> {
        self.footprint_2d().iter().map(Footprint2d::bounds).reduce(|(a, b), (c, d)| (a.inf(&c), b.sup(&d)))
    }
}
