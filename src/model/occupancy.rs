//! Occupancy maps in map_server's format (YAML + PGM), extruded to walls.

use super::error::{read_bytes, read_text, ModelError};
use super::geometry::{PlacedShape, Shape};
use super::world::{World, WorldModel};
use super::xml::xyz_rpy;
use nalgebra::{Isometry3, Vector3};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Height of the walls an occupied cell becomes (m): above the laser plane
/// of a TurtleBot-sized robot, below anything it could pass under.
pub const MAP_WALL_HEIGHT: f64 = 0.5;

/// The YAML half of a map, as `map_server` reads it (ROS 1).
#[derive(Debug, Clone, Deserialize)]
struct MapYaml {
    image: String,
    resolution: f64,
    origin: [f64; 3],
    #[serde(default)]
    negate: serde_yaml_ng::Value,
    occupied_thresh: f64,
    free_thresh: f64,
    #[serde(default)]
    mode: Option<String>,
}

/// One cell of the map, after thresholding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cell {
    /// Below `free_thresh`.
    Free,
    /// Above `occupied_thresh`: becomes wall.
    Occupied,
    /// In between (map_saver's grey 205): not a wall.
    Unknown,
}

/// A thresholded occupancy grid.
#[derive(Debug, Clone)]
pub struct OccupancyMap {
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Cell side in metres.
    pub resolution: f64,
    /// Pose of the lower-left corner of cell (0, 0) in the world: x, y (m),
    /// yaw (rad), as the YAML's `origin`.
    pub origin: [f64; 3],
    /// Row-major, row 0 at the bottom (lowest y), unlike the image whose
    /// first row is the top.
    pub cells: Vec<Cell>,
    /// The YAML file.
    pub source: PathBuf,
}

impl OccupancyMap {
    /// The cell in column `i` (x) and row `j` (y, from the bottom); `None`
    /// outside the map.
    pub fn get(&self, i: usize, j: usize) -> Option<Cell> {
        if i < self.width && j < self.height {
            Some(self.cells[j * self.width + i])
        } else {
            None
        }
    }

    /// Occupied cells as static boxes: each horizontal run of occupied cells
    /// is one box, and runs covering the same columns in consecutive rows
    /// are merged into one taller box (the same volume with fewer shapes
    /// for the physics broadphase). Poses in the map frame (origin pose
    /// applied by the model).
    pub fn wall_boxes(&self) -> Vec<PlacedShape> {
        // (i0, i1, j0, j1): columns i0..i1, rows j0..j1, half-open.
        let mut open: Vec<(usize, usize, usize, usize)> = Vec::new();
        let mut done = Vec::new();
        for j in 0..self.height {
            let mut runs = Vec::new();
            let mut i = 0;
            while i < self.width {
                if self.cells[j * self.width + i] == Cell::Occupied {
                    let start = i;
                    while i < self.width && self.cells[j * self.width + i] == Cell::Occupied {
                        i += 1;
                    }
                    runs.push((start, i));
                } else {
                    i += 1;
                }
            }
            let mut next_open = Vec::new();
            for (i0, i1) in runs {
                match open.iter().position(|r| r.0 == i0 && r.1 == i1) {
                    Some(k) => {
                        let r = open.swap_remove(k);
                        next_open.push((i0, i1, r.2, j + 1));
                    }
                    None => next_open.push((i0, i1, j, j + 1)),
                }
            }
            done.append(&mut open);
            open = next_open;
        }
        done.append(&mut open);
        done.sort();
        let r = self.resolution;
        done.into_iter()
            .enumerate()
            .map(|(k, (i0, i1, j0, j1))| PlacedShape {
                name: format!("wall_{k}"),
                pose: Isometry3::translation(
                    (i0 + i1) as f64 * 0.5 * r,
                    (j0 + j1) as f64 * 0.5 * r,
                    MAP_WALL_HEIGHT * 0.5,
                ),
                shape: Shape::Box { size: Vector3::new((i1 - i0) as f64 * r, (j1 - j0) as f64 * r, MAP_WALL_HEIGHT) },
            })
            .collect()
    }

    /// A world holding the ground plane and one static model `map` with the
    /// wall boxes, grey.
    pub fn to_world(&self, name: &str) -> World {
        let walls = self.wall_boxes();
        let map = WorldModel {
            name: "map".into(),
            pose: xyz_rpy([self.origin[0], self.origin[1], 0.0], [0.0, 0.0, self.origin[2]]),
            is_static: true,
            visuals: walls.clone(),
            collisions: walls,
            color: Some([0.5, 0.5, 0.5, 1.0]),
            motion: None,
        };
        World { name: name.to_string(), models: vec![WorldModel::ground_plane(), map], source: self.source.clone() }
    }
}

/// Reads a map_server YAML and its image into a world of walls.
pub fn load_map_world(path: &Path) -> Result<World, ModelError> {
    let map = load_occupancy_map(path)?;
    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "map".into());
    Ok(map.to_world(&name))
}

/// Reads a map_server YAML (`image`, `resolution`, `origin`, `negate`,
/// `occupied_thresh`, `free_thresh`, optional `mode`) and its PGM image.
///
/// A pixel's occupancy is p = (255 - v) / 255 for a grey value v scaled to
/// 0..255 (v / 255 when `negate` is set), as map_server computes it:
/// p > occupied_thresh is occupied, p < free_thresh free, else unknown.
/// Unknown cells are not walls. `mode: raw` and `scale` are rejected
/// (their values are not occupancy thresholds).
pub fn load_occupancy_map(path: &Path) -> Result<OccupancyMap, ModelError> {
    let text = read_text(path, crate::input_file::Kind::Yaml)?;
    let yaml_err = |message: String| ModelError::Yaml { file: path.to_path_buf(), message };
    let meta: MapYaml = serde_yaml_ng::from_str(&text).map_err(|e| yaml_err(format!("map metadata: {}", crate::input_file::parse_error(&e.to_string()))))?;
    if let Some(problem) = super::limits::size_problem(meta.resolution) {
        return Err(yaml_err(format!("resolution (metres per pixel) {problem}")));
    }
    if let Some(problem) = meta.origin.iter().find_map(|&v| super::limits::coord_problem(v)) {
        return Err(yaml_err(format!("origin {problem}")));
    }
    if !(0.0..=1.0).contains(&meta.free_thresh)
        || !(0.0..=1.0).contains(&meta.occupied_thresh)
        || meta.free_thresh > meta.occupied_thresh
    {
        return Err(yaml_err(format!(
            "need 0 <= free_thresh <= occupied_thresh <= 1, got {} and {}",
            meta.free_thresh, meta.occupied_thresh
        )));
    }
    if let Some(mode) = meta.mode.as_deref().filter(|m| *m != "trinary") {
        return Err(yaml_err(format!("mode {mode:?} is not supported (only trinary)")));
    }
    let negate = match &meta.negate {
        serde_yaml_ng::Value::Null => false,
        serde_yaml_ng::Value::Bool(b) => *b,
        serde_yaml_ng::Value::Number(n) if n.as_i64() == Some(0) => false,
        serde_yaml_ng::Value::Number(n) if n.as_i64() == Some(1) => true,
        other => return Err(yaml_err(format!("negate must be 0 or 1, got {other:?}"))),
    };
    let image_path = path.parent().unwrap_or(Path::new(".")).join(&meta.image);
    let img = read_pgm(&image_path)?;
    let mut cells = vec![Cell::Unknown; img.width * img.height];
    for row in 0..img.height {
        // Image row 0 is the top of the map (highest y).
        let j = img.height - 1 - row;
        for i in 0..img.width {
            let v = f64::from(img.pixels[row * img.width + i]) * 255.0 / f64::from(img.maxval);
            let p = if negate { v / 255.0 } else { (255.0 - v) / 255.0 };
            cells[j * img.width + i] = if p > meta.occupied_thresh {
                Cell::Occupied
            } else if p < meta.free_thresh {
                Cell::Free
            } else {
                Cell::Unknown
            };
        }
    }
    Ok(OccupancyMap {
        width: img.width,
        height: img.height,
        resolution: meta.resolution,
        origin: meta.origin,
        cells,
        source: path.to_path_buf(),
    })
}

/// A grey image, first row at the top.
#[derive(Debug)]
pub(crate) struct Pgm {
    pub width: usize,
    /// Rows.
    pub height: usize,
    pub maxval: u16,
    pub pixels: Vec<u16>,
}

/// Reads a PGM image: binary (P5, 8 or 16 bit big-endian) or ASCII (P2),
/// with `#` comments in the header.
pub(crate) fn read_pgm(path: &Path) -> Result<Pgm, ModelError> {
    let bytes = read_bytes(path, crate::input_file::Kind::MapImage)?;
    parse_pgm(&bytes).map_err(|message| ModelError::Image { file: path.to_path_buf(), message })
}

/// The most pixels a map image may have (10,000 x 10,000: 500 m square at
/// map_server's usual 0.05 m).
pub const MAX_MAP_PIXELS: usize = 100_000_000;

pub(crate) fn parse_pgm(bytes: &[u8]) -> Result<Pgm, String> {
    let mut pos = 0;
    // Header tokens: magic, width, height, maxval; whitespace and comments
    // between them; exactly one whitespace byte before P5 raster data.
    let token = |pos: &mut usize| -> Option<&[u8]> {
        loop {
            while *pos < bytes.len() && bytes[*pos].is_ascii_whitespace() {
                *pos += 1;
            }
            if *pos < bytes.len() && bytes[*pos] == b'#' {
                while *pos < bytes.len() && bytes[*pos] != b'\n' {
                    *pos += 1;
                }
                continue;
            }
            break;
        }
        let start = *pos;
        while *pos < bytes.len() && !bytes[*pos].is_ascii_whitespace() {
            *pos += 1;
        }
        // Header tokens and ASCII pixels are short; the error messages
        // below never quote a token, so a hostile file cannot fill a log.
        (*pos > start).then(|| &bytes[start..*pos])
    };
    let magic = token(&mut pos).ok_or("empty file")?;
    if magic != b"P5".as_slice() && magic != b"P2".as_slice() {
        return Err("no PGM magic number at the start: only PGM (P5 binary, P2 ASCII) images are supported".into());
    }
    let binary = magic == b"P5".as_slice();
    let number = |pos: &mut usize, what: &str| -> Result<usize, String> {
        let t = token(pos).ok_or(format!("header ends before {what}"))?;
        std::str::from_utf8(t)
            .ok()
            .filter(|t| t.len() <= 12)
            .and_then(|t| t.parse::<usize>().ok())
            .ok_or_else(|| format!("{what} is not a non-negative integer"))
    };
    let width = number(&mut pos, "width")?;
    let height = number(&mut pos, "height")?;
    let maxval = number(&mut pos, "maxval")?;
    if width == 0 || height == 0 {
        return Err(format!("size {width} x {height} has no pixels"));
    }
    if width.saturating_mul(height) > MAX_MAP_PIXELS {
        return Err(format!(
            "{width} x {height} pixels is over the limit of {MAX_MAP_PIXELS} pixels per map"
        ));
    }
    if maxval == 0 || maxval > 65535 {
        return Err(format!("maxval {maxval} outside 1..65535"));
    }
    let n = width * height;
    let mut pixels = Vec::with_capacity(n);
    if binary {
        pos += 1; // the single whitespace byte after maxval
        let bpp = if maxval > 255 { 2 } else { 1 };
        let data = bytes.get(pos..).unwrap_or(&[]);
        // Exactly: a raster longer than the header says is a header that
        // lies (it would load as a corner of the real image).
        if data.len() != n * bpp {
            return Err(format!(
                "raster has {} bytes, the header's {width} x {height} at {} byte(s) per pixel needs exactly {}",
                data.len(),
                bpp,
                n * bpp
            ));
        }
        for k in 0..n {
            pixels.push(if bpp == 2 {
                u16::from_be_bytes([data[2 * k], data[2 * k + 1]])
            } else {
                u16::from(data[k])
            });
        }
    } else {
        for k in 0..n {
            let v = number(&mut pos, "pixel").map_err(|e| format!("pixel {k}: {e}"))?;
            if v > maxval {
                return Err(format!("pixel {k} is {v}, above maxval {maxval}"));
            }
            pixels.push(v as u16);
        }
        if token(&mut pos).is_some() {
            return Err(format!("more pixels than the header's {width} x {height}"));
        }
    }
    if let Some(k) = pixels.iter().position(|&v| usize::from(v) > maxval) {
        return Err(format!("pixel {k} exceeds maxval {maxval}"));
    }
    Ok(Pgm { width, height, maxval: maxval as u16, pixels })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    fn write_map(tag: &str, yaml: &str, pgm: &[u8]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("pro_dueling_map_{tag}_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("m.pgm"), pgm).unwrap();
        let p = dir.join("m.yaml");
        std::fs::write(&p, yaml).unwrap();
        p
    }

    const YAML: &str = "image: m.pgm\nresolution: 0.5\norigin: [-1.0, -1.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn ascii_pgm_extrudes_runs_and_merges_rows() {
        // 4 x 3 image, top row first:
        //   # # . #      (0 = black = occupied, 255 = white = free,
        //   # # . .       205 = map_saver's unknown grey)
        //   . ? . .
        let pgm = b"P2\n# comment\n4 3\n255\n0 0 255 0\n0 0 255 255\n255 205 255 255\n";
        let path = write_map("ascii", YAML, pgm);
        let map = load_occupancy_map(&path).unwrap();
        assert_eq!(map.get(0, 2), Some(Cell::Occupied));
        assert_eq!(map.get(1, 0), Some(Cell::Unknown));
        assert_eq!(map.get(3, 1), Some(Cell::Free));
        assert_eq!(map.get(4, 0), None);
        let boxes = map.wall_boxes();
        // The 2-wide run in the top two rows is one box; the lone top-right
        // cell another.
        assert_eq!(boxes.len(), 2, "{boxes:?}");
        let world = map.to_world("m");
        let walls = world.model("map").unwrap();
        // Top-left block covers x -1..0, y -0.5..0.5 in the world.
        let fp = walls.footprint_2d();
        let block = fp
            .iter()
            .find(|f| f.distance_to_point(Point2::new(-0.5, 0.0)) == 0.0)
            .expect("block at (-0.5, 0)");
        let (lo, hi) = block.bounds();
        assert!((lo - Point2::new(-1.0, -0.5)).norm() < 1e-9 && (hi - Point2::new(0.0, 0.5)).norm() < 1e-9);
        assert!(world.clearance_at(Point2::new(0.25, -0.75)) > 0.2);
        std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
    }

    #[test]
    fn binary_pgm_with_negate() {
        let mut pgm = b"P5 2 1 255\n".to_vec();
        pgm.extend_from_slice(&[0, 255]);
        let path = write_map("bin", &YAML.replace("negate: 0", "negate: 1"), &pgm);
        let map = load_occupancy_map(&path).unwrap();
        // Negated: black is free, white occupied.
        assert_eq!(map.cells, vec![Cell::Free, Cell::Occupied]);
        std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
    }

    #[test]
    fn bad_maps_are_errors_naming_the_file() {
        let path = write_map("bad", YAML, b"P5 4 4 255\n\x00\x00");
        let e = load_occupancy_map(&path).unwrap_err();
        assert!(matches!(&e, ModelError::Image { file, message } if file.ends_with("m.pgm") && message.contains("raster")), "{e}");
        std::fs::write(&path, "image: m.pgm\nresolution: 0.5\n").unwrap();
        let e = load_occupancy_map(&path).unwrap_err();
        assert!(matches!(&e, ModelError::Yaml { file, message } if file.ends_with("m.yaml") && message.contains("origin")), "{e}");
        std::fs::write(&path, YAML.replace("m.pgm", "missing.pgm")).unwrap();
        let e = load_occupancy_map(&path).unwrap_err();
        assert!(matches!(&e, ModelError::Read { file, .. } if file.ends_with("missing.pgm")), "{e}");
        assert!(parse_pgm(b"P6 1 1 255\n\0\0\0").unwrap_err().contains("only PGM"));
        // 65546 would wrap to 10 in 16 bits: caught before the conversion.
        assert!(parse_pgm(b"P2 1 1 255\n65546\n").unwrap_err().contains("above maxval"));
        std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
    }

    #[test]
    fn hostile_maps_are_refused_without_quoting_them() {
        // A header that lies: 10 x 10 over a 260 x 120 raster. Before: an
        // empty 10 x 10 map.
        let mut pgm = b"P5 10 10 255\n".to_vec();
        pgm.extend(std::iter::repeat(255u8).take(260 * 120));
        let path = write_map("lying", YAML, &pgm);
        let e = load_occupancy_map(&path).unwrap_err().to_string();
        assert!(e.contains("m.pgm") && e.contains("raster has 31200 bytes") && e.contains("needs exactly 100"), "{e}");
        assert!(parse_pgm(b"P2 1 1 255\n7 7\n").unwrap_err().contains("more pixels than the header's 1 x 1"));
        // Not an image (here a password file): its contents stay out of the error.
        std::fs::write(path.with_file_name("m.pgm"), "root:*:19000:0:99999:7:::\n").unwrap();
        let e = load_occupancy_map(&path).unwrap_err().to_string();
        assert!(e.contains("no PGM magic number") && !e.contains("root"), "{e}");
        // A 100 MB token gives a short error.
        let mut long = b"P5 ".to_vec();
        long.extend(std::iter::repeat(b'9').take(1 << 20));
        let e = parse_pgm(&long).unwrap_err();
        assert!(e.len() < 100, "{e}");
        // The pixel cap.
        assert!(parse_pgm(b"P5 100000 100000 255\n").unwrap_err().contains("over the limit of 100000000 pixels"));
        // `image: /dev/zero` (before: 10.5 GB in 15 s) and absurd numbers.
        std::fs::write(&path, YAML.replace("m.pgm", "/dev/zero")).unwrap();
        let e = load_occupancy_map(&path).unwrap_err().to_string();
        assert!(e.contains("/dev/zero") && e.contains("is a character device, not a regular map image file"), "{e}");
        std::fs::write(&path, YAML.replace("resolution: 0.5", "resolution: 1e308")).unwrap();
        let e = load_occupancy_map(&path).unwrap_err().to_string();
        assert!(e.contains("m.yaml") && e.contains("resolution (metres per pixel) 1.000e308 m is over the limit"), "{e}");
        std::fs::write(&path, YAML.replace("[-1.0, -1.0, 0.0]", "[1.0e308, -1.0, 0.0]")).unwrap();
        let e = load_occupancy_map(&path).unwrap_err().to_string();
        assert!(e.contains("origin 1.000e308 is over the limit"), "{e}");
        std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
    }
}
