//! Pass 3 of URDF reading: urdf-rs's links and joints converted to
//! [`Link`] and [`Joint`] (shapes, STL meshes loaded through the package
//! search path), and the tree checked for its one root.

use crate::model::error::ModelError;
use crate::model::geometry::{PlacedShape, Shape, TriangleMesh};
use crate::model::robot::{Joint, JointKind, Link};
use crate::model::search_path::{resolve_uri, ModelSearchPath, UriTarget};
use crate::model::stl::load_stl;
use crate::model::xml::{xyz_rpy, XmlFile};
use nalgebra::{Isometry3, Vector3};
use roxmltree::Node;
use std::collections::{HashMap, HashSet};
use std::path::Path;

pub(super) fn find_named<'a, 'i>(root: Node<'a, 'i>, tag: &str, name: &str) -> Option<Node<'a, 'i>> {
    root.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag && c.attribute("name") == Some(name))
}

fn pose_of(p: &urdf_rs::Pose) -> Isometry3<f64> {
    xyz_rpy(p.xyz.0, p.rpy.0)
}

pub(super) fn convert_link(
    f: &XmlFile,
    node: Node,
    l: &urdf_rs::Link,
    base_dir: &Path,
    search: &ModelSearchPath,
) -> Result<Link, ModelError> {
    let mut collisions = Vec::with_capacity(l.collision.len());
    let collision_nodes: Vec<Node> = f.children(node, "collision").collect();
    for (i, c) in l.collision.iter().enumerate() {
        let at = collision_nodes.get(i).copied().unwrap_or(node);
        let shape = convert_geometry(f, at, &c.geometry, base_dir, search)?;
        collisions.push(PlacedShape { name: c.name.clone().unwrap_or_default(), pose: pose_of(&c.origin), shape });
    }
    let mut visuals = Vec::with_capacity(l.visual.len());
    let visual_nodes: Vec<Node> = f.children(node, "visual").collect();
    for (i, v) in l.visual.iter().enumerate() {
        let at = visual_nodes.get(i).copied().unwrap_or(node);
        // Visual meshes in formats other than STL (COLLADA, OBJ) matter only
        // to rviz, which reads robot_description itself: skip them here.
        if let urdf_rs::Geometry::Mesh { filename, .. } = &v.geometry {
            if !is_stl(filename) {
                log::debug!("{}: link {}: visual mesh {filename} is not STL, skipped", f.file.display(), l.name);
                continue;
            }
        }
        let shape = convert_geometry(f, at, &v.geometry, base_dir, search)?;
        visuals.push(PlacedShape { name: v.name.clone().unwrap_or_default(), pose: pose_of(&v.origin), shape });
    }
    Ok(Link { name: l.name.clone(), collisions, visuals, mass: l.inertial.mass.value })
}

fn is_stl(filename: &str) -> bool {
    filename.to_ascii_lowercase().ends_with(".stl")
}

fn convert_geometry(
    f: &XmlFile,
    node: Node,
    g: &urdf_rs::Geometry,
    base_dir: &Path,
    search: &ModelSearchPath,
) -> Result<Shape, ModelError> {
    Ok(match g {
        urdf_rs::Geometry::Box { size } => Shape::Box { size: Vector3::from(size.0) },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder { radius: *radius, length: *length },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
        urdf_rs::Geometry::Capsule { .. } => {
            return Err(f.unsupported(node, "capsule geometry (use a cylinder and two spheres)"));
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.map(|s| Vector3::from(s.0)).unwrap_or_else(|| Vector3::repeat(1.0));
            let mesh_node = node
                .descendants()
                .find(|n| n.is_element() && n.tag_name().name() == "mesh")
                .unwrap_or(node);
            Shape::Mesh(load_mesh_uri(f, mesh_node, filename, scale, base_dir, search)?)
        }
    })
}

/// Loads the STL a URDF or SDF mesh element names.
pub(crate) fn load_mesh_uri(
    f: &XmlFile,
    node: Node,
    uri: &str,
    scale: Vector3<f64>,
    base_dir: &Path,
    search: &ModelSearchPath,
) -> Result<TriangleMesh, ModelError> {
    if !is_stl(uri) {
        return Err(f.unsupported(node, format!("mesh {uri}: only STL meshes can be used for collisions")));
    }
    match resolve_uri(uri, base_dir, search) {
        UriTarget::File(path) => load_stl(&path, scale),
        UriTarget::MissingPackage { package } => Err(ModelError::MissingPackage {
            file: f.file.to_path_buf(),
            element: f.describe(node),
            line: f.line(node),
            uri: uri.to_string(),
            package,
            searched: search.package_dirs.clone(),
        }),
        UriTarget::MissingModel { .. } => Err(ModelError::MissingInclude {
            file: f.file.to_path_buf(),
            element: f.describe(node),
            line: f.line(node),
            uri: uri.to_string(),
            searched: search.model_dirs.clone(),
        }),
    }
}

pub(super) fn convert_joint(f: &XmlFile, node: Node, j: &urdf_rs::Joint) -> Result<Joint, ModelError> {
    let kind = match j.joint_type {
        urdf_rs::JointType::Fixed => JointKind::Fixed,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        urdf_rs::JointType::Floating => JointKind::Floating,
        urdf_rs::JointType::Planar => JointKind::Planar,
        urdf_rs::JointType::Spherical => return Err(f.unsupported(node, "spherical joints")),
    };
    let axis = Vector3::from(j.axis.xyz.0);
    let norm = axis.norm();
    if norm < 1e-12 {
        return Err(f.invalid(node, "joint axis has zero length"));
    }
    Ok(Joint {
        name: j.name.clone(),
        kind,
        parent: j.parent.link.clone(),
        child: j.child.link.clone(),
        origin: pose_of(&j.origin),
        axis: axis / norm,
    })
}

/// The one link that is no joint's child; checks that every joint names
/// known links, that no link has two parents and that there is no cycle.
pub(super) fn find_root(f: &XmlFile, root: Node, links: &[Link], joints: &[Joint]) -> Result<String, ModelError> {
    if links.is_empty() {
        return Err(f.invalid(root, "a robot needs at least one <link>"));
    }
    let names: HashSet<&str> = links.iter().map(|l| l.name.as_str()).collect();
    let mut parent_of: HashMap<&str, &str> = HashMap::new();
    for j in joints {
        let node = find_named(root, "joint", &j.name).unwrap_or(root);
        for (end, link) in [("parent", &j.parent), ("child", &j.child)] {
            if !names.contains(link.as_str()) {
                return Err(f.invalid(node, format!("{end} link {link:?} is not a <link> of this robot")));
            }
        }
        if parent_of.insert(j.child.as_str(), j.parent.as_str()).is_some() {
            return Err(f.invalid(node, format!("link {:?} is the child of two joints", j.child)));
        }
    }
    let roots: Vec<&str> = links.iter().map(|l| l.name.as_str()).filter(|n| !parent_of.contains_key(n)).collect();
    if roots.len() != 1 {
        return Err(f.invalid(
            root,
            format!("the links must form one tree with one root, found roots {roots:?}"),
        ));
    }
    // With one root and at most one parent each, a link that cannot reach
    // the root within |links| steps sits on a cycle.
    for l in links {
        let mut cur = l.name.as_str();
        let mut steps = 0;
        while let Some(p) = parent_of.get(cur) {
            cur = p;
            steps += 1;
            if steps > links.len() {
                return Err(f.invalid(root, format!("the joints form a cycle through link {:?}", l.name)));
            }
        }
    }
    Ok(roots[0].to_string())
}
