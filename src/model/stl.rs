//! A small STL reader (binary and ASCII) producing a [`TriangleMesh`].
//!
//! Written here rather than taken from a crate: both formats fit in a page,
//! and the only crate candidates pull in more than they save.

use super::error::{read_bytes, ModelError};
use super::geometry::TriangleMesh;
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;
use std::path::Path;

/// Reads an STL file and multiplies every vertex by `scale` (per axis).
/// Identical vertices are merged so that the mesh is indexed.
pub fn load_stl(path: &Path, scale: Vector3<f64>) -> Result<TriangleMesh, ModelError> {
    let bytes = read_bytes(path, crate::input_file::Kind::Mesh)?;
    parse_stl(&bytes, scale, path)
}

/// Parses STL bytes; `source` is recorded in the mesh and in errors.
pub fn parse_stl(bytes: &[u8], scale: Vector3<f64>, source: &Path) -> Result<TriangleMesh, ModelError> {
    let err = |message: String| ModelError::Stl { file: source.to_path_buf(), message };
    // Binary STL: 80-byte header, u32 triangle count, 50 bytes per triangle.
    // Trap: many binary files start their header with "solid" too, so the
    // exact size decides first and the keyword only second.
    let triangles = if bytes.len() >= 84 && binary_size_matches(bytes) {
        parse_binary(bytes)
    } else if bytes.trim_ascii_start().starts_with(b"solid") {
        let text = std::str::from_utf8(bytes).map_err(|_| err("ASCII STL is not valid UTF-8".into()))?;
        parse_ascii(text).map_err(err)?
    } else if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]);
        return Err(err(format!(
            "binary STL header says {n} triangles ({} bytes) but the file has {} bytes",
            84 + 50 * n as u64,
            bytes.len()
        )));
    } else {
        return Err(err(format!("too short for an STL file ({} bytes)", bytes.len())));
    };
    if triangles.is_empty() {
        return Err(err("no triangles".into()));
    }
    if triangles.len() > super::limits::MAX_TRIANGLES {
        return Err(err(format!(
            "{} triangles is over the limit of {} per mesh",
            triangles.len(),
            super::limits::MAX_TRIANGLES
        )));
    }
    for (k, tri) in triangles.iter().enumerate() {
        for v in tri {
            for (c, s) in v.iter().zip([scale.x, scale.y, scale.z]) {
                if let Some(problem) = super::limits::coord_problem(f64::from(*c) * s) {
                    return Err(err(format!("triangle {k}: scaled vertex coordinate {problem}")));
                }
            }
        }
    }
    Ok(index_triangles(&triangles, scale, source))
}

fn binary_size_matches(bytes: &[u8]) -> bool {
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    84 + 50 * n == bytes.len() as u64
}

fn parse_binary(bytes: &[u8]) -> Vec<[[f32; 3]; 3]> {
    // The triangle count was checked against the file's size, which its
    // size cap bounds (input_file::Kind::Mesh).
    bytes[84..]
        .chunks_exact(50)
        .map(|rec| {
            // Each record: normal (3 f32, ignored: recomputed from winding
            // by whoever needs it), 3 vertices (3 f32 each), u16 attribute.
            let f = |i: usize| {
                let o = 12 + 4 * i;
                f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]])
            };
            [[f(0), f(1), f(2)], [f(3), f(4), f(5)], [f(6), f(7), f(8)]]
        })
        .collect()
}

fn parse_ascii(text: &str) -> Result<Vec<[[f32; 3]; 3]>, String> {
    let mut out = Vec::new();
    let mut current: Vec<[f32; 3]> = Vec::with_capacity(3);
    for (lineno, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("vertex") => {
                let mut v = [0.0f32; 3];
                for slot in &mut v {
                    let w = words.next().ok_or_else(|| format!("line {}: vertex needs 3 numbers", lineno + 1))?;
                    *slot = w
                        .parse::<f32>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| format!("line {}: vertex coordinate is not a finite number", lineno + 1))?;
                }
                current.push(v);
            }
            Some("endfacet") => {
                if current.len() != 3 {
                    return Err(format!("line {}: facet with {} vertices (need 3)", lineno + 1, current.len()));
                }
                out.push([current[0], current[1], current[2]]);
                current.clear();
            }
            _ => {}
        }
    }
    Ok(out)
}

fn index_triangles(tris: &[[[f32; 3]; 3]], scale: Vector3<f64>, source: &Path) -> TriangleMesh {
    let mut index: HashMap<[u32; 3], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let mut triangles = Vec::with_capacity(tris.len());
    for tri in tris {
        let mut t = [0u32; 3];
        for (slot, v) in t.iter_mut().zip(tri) {
            let key = [v[0].to_bits(), v[1].to_bits(), v[2].to_bits()];
            *slot = *index.entry(key).or_insert_with(|| {
                vertices.push(Point3::new(
                    f64::from(v[0]) * scale.x,
                    f64::from(v[1]) * scale.y,
                    f64::from(v[2]) * scale.z,
                ));
                (vertices.len() - 1) as u32
            });
        }
        triangles.push(t);
    }
    TriangleMesh { vertices, triangles, source: source.to_path_buf() }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A binary STL of a unit tetrahedron whose header starts with "solid"
    /// (the trap the size check exists for).
    pub(crate) fn tetra_binary() -> Vec<u8> {
        let v = [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        let mut b = Vec::new();
        let mut header = b"solid but binary".to_vec();
        header.resize(80, b' ');
        b.extend_from_slice(&header);
        b.extend_from_slice(&(faces.len() as u32).to_le_bytes());
        for f in faces {
            b.extend_from_slice(&[0u8; 12]);
            for i in f {
                for c in v[i] {
                    b.extend_from_slice(&c.to_le_bytes());
                }
            }
            b.extend_from_slice(&[0u8; 2]);
        }
        b
    }

    #[test]
    fn binary_with_solid_header_is_read_as_binary_and_indexed() {
        let m = parse_stl(&tetra_binary(), Vector3::new(2.0, 3.0, 4.0), Path::new("t.stl")).unwrap();
        assert_eq!(m.triangles.len(), 4);
        assert_eq!(m.vertices.len(), 4, "shared vertices merged");
        let max = m.vertices.iter().fold(Vector3::zeros(), |a, p| a.sup(&p.coords));
        assert_eq!(max, Vector3::new(2.0, 3.0, 4.0));
    }

    #[test]
    fn ascii_is_read() {
        let text = "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n\
                    facet normal 0 0 1\n outer loop\n vertex 1 0 0\n vertex 1 1 0\n vertex 0 1 0\n endloop\n endfacet\nendsolid t\n";
        let m = parse_stl(text.as_bytes(), Vector3::repeat(1.0), Path::new("a.stl")).unwrap();
        assert_eq!(m.triangles.len(), 2);
        assert_eq!(m.vertices.len(), 4);
    }

    #[test]
    fn truncated_binary_and_bad_ascii_are_errors() {
        let mut b = tetra_binary();
        b.truncate(b.len() - 10);
        // Header starts with "solid", so it is tried as ASCII and has no facets.
        let e = parse_stl(&b, Vector3::repeat(1.0), Path::new("t.stl")).unwrap_err();
        assert!(matches!(e, ModelError::Stl { .. }), "{e}");
        b[0] = b'x';
        let e = parse_stl(&b, Vector3::repeat(1.0), Path::new("t.stl")).unwrap_err();
        assert!(e.to_string().contains("header says 4 triangles"), "{e}");
        let e = parse_stl(b"solid x\nfacet\nouter loop\nvertex 0 0 q\n", Vector3::repeat(1.0), Path::new("a.stl"))
            .unwrap_err();
        assert!(e.to_string().contains("line 4"), "{e}");
    }
}
