//! A world: static and dynamic models with collision shapes, from SDF (or an
//! occupancy map extruded to walls).
//!
//! CONTRACT (shared by model/ and sim/): the type shapes below are agreed;
//! fields may be added, not renamed or removed, without telling the others.

use super::geometry::PlacedShape;
use nalgebra::Isometry3;
use std::path::PathBuf;

#[derive(Debug, Clone)]
pub struct World {
    pub name: String,
    pub models: Vec<WorldModel>,
    pub source: PathBuf,
}

/// One `<model>` of a world (or one spawned at run time).
#[derive(Debug, Clone)]
pub struct WorldModel {
    pub name: String,
    /// Model frame in the world frame.
    pub pose: Isometry3<f64>,
    pub is_static: bool,
    /// Collision shapes, poses relative to the model frame (link and
    /// collision poses already composed).
    pub collisions: Vec<PlacedShape>,
    /// Visual shapes, poses relative to the model frame.
    pub visuals: Vec<PlacedShape>,
    /// RGBA of the first visual material, if the file gives one.
    pub color: Option<[f32; 4]>,
}
