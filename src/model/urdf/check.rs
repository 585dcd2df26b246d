//! Pass 2 of URDF reading: a structural check over the roxmltree tree
//! (names, required children, numeric attributes and their limits), so that
//! what urdf-rs would reject without a position is reported with the file,
//! element and line.

use crate::model::error::ModelError;
use crate::model::xml::{parse_f64, XmlFile};
use roxmltree::Node;
use std::collections::HashSet;

const GEOMETRIES: [&str; 5] = ["box", "cylinder", "sphere", "mesh", "capsule"];
const JOINT_TYPES: [&str; 7] = ["fixed", "continuous", "revolute", "prismatic", "floating", "planar", "spherical"];

/// Checks what urdf-rs would reject without saying where: names, required
/// children, numeric attributes.
pub(super) fn check_structure(f: &XmlFile, root: Node) -> Result<(), ModelError> {
    let mut link_names = HashSet::new();
    for link in f.children(root, "link") {
        let name = f.require_attr(link, "name")?;
        if !link_names.insert(name) {
            return Err(f.invalid(link, format!("duplicate link name {name:?}")));
        }
        for tag in ["visual", "collision"] {
            for vc in f.children(link, tag) {
                check_origin(f, vc)?;
                let geometry = f.require_child(vc, "geometry")?;
                let shapes: Vec<Node> = geometry.children().filter(|c| c.is_element()).collect();
                let Some(shape) = shapes.first() else {
                    return Err(f.invalid(geometry, format!("needs one of {GEOMETRIES:?}")));
                };
                check_geometry(f, *shape)?;
                if let Some(material) = f.child(vc, "material") {
                    f.require_attr(material, "name")?;
                }
            }
        }
        if let Some(inertial) = f.child(link, "inertial") {
            check_origin(f, inertial)?;
            let mass = f.require_child(inertial, "mass")?;
            check_attr_numbers(f, mass, "value", 1, Check::NonNegative)?;
            let inertia = f.require_child(inertial, "inertia")?;
            for a in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
                check_attr_numbers(f, inertia, a, 1, Check::Finite)?;
            }
        }
    }
    let mut joint_names = HashSet::new();
    for joint in f.children(root, "joint") {
        let name = f.require_attr(joint, "name")?;
        if !joint_names.insert(name) {
            return Err(f.invalid(joint, format!("duplicate joint name {name:?}")));
        }
        let kind = f.require_attr(joint, "type")?;
        if !JOINT_TYPES.contains(&kind) {
            return Err(f.invalid(joint, format!("unknown joint type {kind:?} (one of {JOINT_TYPES:?})")));
        }
        check_origin(f, joint)?;
        for end in ["parent", "child"] {
            let e = f.require_child(joint, end)?;
            f.require_attr(e, "link")?;
        }
        if let Some(axis) = f.child(joint, "axis") {
            check_attr_numbers(f, axis, "xyz", 3, Check::Finite)?;
        }
        if matches!(kind, "revolute" | "prismatic") {
            let limit = f.require_child(joint, "limit")?;
            for a in ["lower", "upper", "effort", "velocity"] {
                if limit.attribute(a).is_some() {
                    check_attr_numbers(f, limit, a, 1, Check::Finite)?;
                }
            }
        }
    }
    Ok(())
}

fn check_origin(f: &XmlFile, parent: Node) -> Result<(), ModelError> {
    if let Some(origin) = f.child(parent, "origin") {
        for a in ["xyz", "rpy"] {
            if origin.attribute(a).is_some() {
                check_attr_numbers(f, origin, a, 3, Check::Coordinate)?;
            }
        }
    }
    Ok(())
}

fn check_geometry(f: &XmlFile, shape: Node) -> Result<(), ModelError> {
    match shape.tag_name().name() {
        "box" => check_attr_numbers(f, shape, "size", 3, Check::Size),
        "cylinder" | "capsule" => {
            check_attr_numbers(f, shape, "radius", 1, Check::Size)?;
            check_attr_numbers(f, shape, "length", 1, Check::Size)
        }
        "sphere" => check_attr_numbers(f, shape, "radius", 1, Check::Size),
        "mesh" => {
            f.require_attr(shape, "filename")?;
            if shape.attribute("scale").is_some() {
                check_attr_numbers(f, shape, "scale", 3, Check::Scale)?;
            }
            Ok(())
        }
        other => Err(f.invalid(shape, format!("unknown geometry <{other}> (one of {GEOMETRIES:?})"))),
    }
}

/// What the numbers of an attribute must be.
#[derive(Clone, Copy)]
enum Check {
    /// Finite (inertia, axes, joint limits).
    Finite,
    /// Finite and not negative (mass).
    NonNegative,
    /// A pose coordinate or angle: finite and within `limits::MAX_COORD`.
    Coordinate,
    /// A size, radius or length: positive and within `limits::MAX_EXTENT_M`.
    Size,
    /// A mesh scale: non-zero (negative mirrors) and within `limits::MAX_EXTENT_M`.
    Scale,
}

/// A required attribute holding `n` numbers that pass `check`.
fn check_attr_numbers(f: &XmlFile, node: Node, attr: &str, n: usize, check: Check) -> Result<(), ModelError> {
    use crate::model::limits::{coord_problem, size_problem};
    let text = f.require_attr(node, attr)?;
    let values: Option<Vec<f64>> = text.split_whitespace().map(parse_f64).collect();
    match values {
        Some(v) if v.len() == n => {
            let problem = v.iter().find_map(|&x| match check {
                Check::Finite => None,
                Check::NonNegative => (x < 0.0).then(|| format!("must not be negative, got {}", crate::model::limits::num(x))),
                Check::Coordinate => coord_problem(x),
                Check::Size => size_problem(x),
                Check::Scale => size_problem(x.abs()),
            });
            match problem {
                None => Ok(()),
                Some(p) => Err(f.invalid(node, format!("attribute {attr}: {p}"))),
            }
        }
        _ => {
            let count = if n == 1 { "one finite number".to_string() } else { format!("{n} finite numbers") };
            Err(f.bad_number(node, text, &format!("attribute {attr}: {count}")))
        }
    }
}
