//! Which reader a world file goes to: the one place that knows both the SDF
//! reader ([`super::sdf`]) and the occupancy-map reader ([`super::occupancy`]),
//! so neither needs the other.

use super::error::{read_text, ModelError};
use super::occupancy::load_map_world;
use super::sdf::parse_sdf_world;
use super::search_path::ModelSearchPath;
use super::world::World;
use std::path::Path;

/// Loads a world: `.yaml`/`.yml` is read as a map_server occupancy map and
/// extruded to walls; anything else (`.world`, `.sdf`) as SDF.
pub fn load_world(path: &Path, search: &ModelSearchPath) -> Result<World, ModelError> {
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("yaml" | "yml") => load_map_world(path),
        _ => {
            let xml = read_text(path, crate::input_file::Kind::Sdf)?;
            parse_sdf_world(&xml, path, search)
        }
    }
}
