//! URDF -> [`Robot`]: the only file that touches `urdf_rs` types.
//!
//! Reading happens in four passes, so that every failure names the element
//! and line: (1) roxmltree parses the text (syntax errors with line and
//! column); (2) a structural check over the roxmltree tree (required
//! elements and attributes, numbers) that urdf-rs would report without a
//! position; (3) urdf-rs builds the link/joint model, which is converted
//! here, meshes loaded; (4) the `<gazebo>` extension tags, which urdf-rs
//! ignores, are read from the roxmltree tree.

use super::error::{read_text, ModelError};
use super::geometry::{PlacedShape, Shape};
use super::robot::{DiffDrive, Joint, JointKind, Laser, Link, OdometrySource, Robot};
use super::search_path::{resolve_uri, ModelSearchPath, UriTarget};
use super::stl::load_stl;
use super::xml::{parse_document, parse_f64, xyz_rpy, XmlFile};
use nalgebra::{Isometry3, Vector3};
use roxmltree::Node;
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// Reads a URDF file; `package://` URIs resolve through `ROS_PACKAGE_PATH`.
pub fn load_robot(path: &Path) -> Result<Robot, ModelError> {
    load_robot_with(path, &ModelSearchPath::ros_packages_from_env())
}

/// Reads a URDF file, resolving `package://` URIs through `search`.
pub fn load_robot_with(path: &Path, search: &ModelSearchPath) -> Result<Robot, ModelError> {
    let xml = read_text(path, crate::input_file::Kind::Urdf)?;
    Robot::from_urdf_str_with(&xml, path, search)
}

impl Robot {
    /// Parses URDF text. `source` is the file it came from: errors name it
    /// and relative mesh paths resolve against its folder. `package://`
    /// URIs resolve through `ROS_PACKAGE_PATH`.
    pub fn from_urdf_str(xml: &str, source: &Path) -> Result<Robot, ModelError> {
        Self::from_urdf_str_with(xml, source, &ModelSearchPath::ros_packages_from_env())
    }

    /// As [`Robot::from_urdf_str`], with an explicit package search path.
    pub fn from_urdf_str_with(xml: &str, source: &Path, search: &ModelSearchPath) -> Result<Robot, ModelError> {
        let doc = parse_document(xml, source)?;
        let f = XmlFile::new(&doc, source);
        let root = doc.root_element();
        if root.tag_name().name() != "robot" {
            return Err(f.invalid(root, "the document element of a URDF must be <robot>"));
        }
        check_structure(&f, root)?;
        let urdf = urdf_rs::read_from_string(xml)
            .map_err(|e| ModelError::Urdf { file: source.to_path_buf(), message: e.to_string() })?;
        let base_dir = source.parent().unwrap_or(Path::new("."));

        let mut links = Vec::with_capacity(urdf.links.len());
        for l in &urdf.links {
            let node = find_named(root, "link", &l.name).unwrap_or(root);
            links.push(convert_link(&f, node, l, base_dir, search)?);
        }
        let mut joints = Vec::with_capacity(urdf.joints.len());
        for j in &urdf.joints {
            let node = find_named(root, "joint", &j.name).unwrap_or(root);
            joints.push(convert_joint(&f, node, j)?);
        }
        let root_link = find_root(&f, root, &links, &joints)?;

        let mut robot = Robot {
            name: urdf.name.clone(),
            root_link,
            links,
            joints,
            diff_drive: DiffDrive::gazebo_default(),
            laser: None,
            source: source.to_path_buf(),
            urdf_xml: xml.to_string(),
        };
        robot.diff_drive = match find_diff_drive_plugin(root) {
            Some(plugin) => read_diff_drive(&f, plugin, &robot)?,
            None => diff_drive_fallback(&f, root, &robot)?,
        };
        robot.laser = match find_ray_sensor(root) {
            Some((link_name, gazebo, sensor)) => Some(read_laser(&f, gazebo, sensor, link_name, &robot)?),
            None => laser_fallback(&robot),
        };
        Ok(robot)
    }
}

impl DiffDrive {
    /// The values `libgazebo_ros_diff_drive.so` (gazebo_ros_pkgs, Noetic)
    /// uses when a tag is absent: joints `left_joint`/`right_joint`,
    /// separation 0.34 m, diameter 0.15 m, acceleration 0 (unlimited),
    /// torque 5 N·m, topics `cmd_vel`/`odom`, frames `odom`/`base_footprint`,
    /// 100 Hz, odometry from the world, odom tf on, wheel tf and wheel joint
    /// states off.
    pub fn gazebo_default() -> Self {
        Self {
            left_joint: "left_joint".into(),
            right_joint: "right_joint".into(),
            wheel_separation: 0.34,
            wheel_diameter: 0.15,
            wheel_acceleration: 0.0,
            wheel_torque: 5.0,
            command_topic: "cmd_vel".into(),
            odometry_topic: "odom".into(),
            odometry_frame: "odom".into(),
            robot_base_frame: "base_footprint".into(),
            update_rate: 100.0,
            odometry_source: OdometrySource::World,
            publish_odom_tf: true,
            publish_wheel_tf: false,
            publish_wheel_joint_state: false,
        }
    }

    /// TurtleBot3 Burger's drive as turtlebot3_gazebo's
    /// `turtlebot3_burger.gazebo.xacro` sets it: wheelSeparation 0.160 m,
    /// wheelDiameter 0.066 m, wheelAcceleration 1, wheelTorque 10,
    /// updateRate 30 Hz, wheel joint states published, no wheel tf.
    pub fn turtlebot3_burger() -> Self {
        Self {
            left_joint: "wheel_left_joint".into(),
            right_joint: "wheel_right_joint".into(),
            wheel_separation: 0.160,
            wheel_diameter: 0.066,
            wheel_acceleration: 1.0,
            wheel_torque: 10.0,
            update_rate: 30.0,
            publish_wheel_joint_state: true,
            ..Self::gazebo_default()
        }
    }
}

impl Laser {
    /// The TurtleBot3 LDS-01 as turtlebot3_gazebo's `turtlebot3_burger.gazebo.xacro`
    /// models it: 360 samples over 0..2 pi, 5 Hz, range 0.12..3.5 m with
    /// 0.015 m resolution, gaussian noise stddev 0.01 m, topic `scan`, frame
    /// = the link. Used for a laser-like link without a `<sensor>` tag.
    // 6.28319 is the literal of turtlebot3_gazebo, kept as written (it is
    // 5e-6 rad above 2 pi), hence the allow.
    #[allow(clippy::approx_constant)]
    pub fn turtlebot3_lds(link: &str) -> Self {
        Self {
            link: link.to_string(),
            pose: Isometry3::identity(),
            update_rate: 5.0,
            samples: 360,
            min_angle: 0.0,
            max_angle: 6.28319,
            range_min: 0.12,
            range_max: 3.5,
            range_resolution: 0.015,
            noise_mean: 0.0,
            noise_stddev: 0.01,
            topic: "scan".into(),
            frame: link.to_string(),
        }
    }

    /// Angle between neighbouring rays (rad), as Gazebo computes it:
    /// (max - min) / (samples - 1); 0 for a single ray.
    pub fn angle_increment(&self) -> f64 {
        if self.samples > 1 {
            (self.max_angle - self.min_angle) / f64::from(self.samples - 1)
        } else {
            0.0
        }
    }
}

// ---------------------------------------------------------------- pass 2

const GEOMETRIES: [&str; 5] = ["box", "cylinder", "sphere", "mesh", "capsule"];
const JOINT_TYPES: [&str; 7] = ["fixed", "continuous", "revolute", "prismatic", "floating", "planar", "spherical"];

/// Checks what urdf-rs would reject without saying where: names, required
/// children, numeric attributes.
fn check_structure(f: &XmlFile, root: Node) -> Result<(), ModelError> {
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
    use super::limits::{coord_problem, size_problem};
    let text = f.require_attr(node, attr)?;
    let values: Option<Vec<f64>> = text.split_whitespace().map(parse_f64).collect();
    match values {
        Some(v) if v.len() == n => {
            let problem = v.iter().find_map(|&x| match check {
                Check::Finite => None,
                Check::NonNegative => (x < 0.0).then(|| format!("must not be negative, got {}", super::limits::num(x))),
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

// ---------------------------------------------------------------- pass 3

fn find_named<'a, 'i>(root: Node<'a, 'i>, tag: &str, name: &str) -> Option<Node<'a, 'i>> {
    root.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag && c.attribute("name") == Some(name))
}

fn pose_of(p: &urdf_rs::Pose) -> Isometry3<f64> {
    xyz_rpy(p.xyz.0, p.rpy.0)
}

fn convert_link(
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
) -> Result<super::geometry::TriangleMesh, ModelError> {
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

fn convert_joint(f: &XmlFile, node: Node, j: &urdf_rs::Joint) -> Result<Joint, ModelError> {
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
fn find_root(f: &XmlFile, root: Node, links: &[Link], joints: &[Joint]) -> Result<String, ModelError> {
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

// ---------------------------------------------------------------- pass 4

fn find_diff_drive_plugin<'a, 'i>(root: Node<'a, 'i>) -> Option<Node<'a, 'i>> {
    root.children()
        .filter(|c| c.is_element() && c.tag_name().name() == "gazebo")
        .flat_map(|g| g.children())
        .find(|p| {
            p.is_element()
                && p.tag_name().name() == "plugin"
                && p.attribute("filename").is_some_and(|n| n.ends_with("gazebo_ros_diff_drive.so"))
        })
}

fn read_diff_drive(f: &XmlFile, plugin: Node, robot: &Robot) -> Result<DiffDrive, ModelError> {
    let d = DiffDrive::gazebo_default();
    let odometry_source = match f.child(plugin, "odometrySource") {
        None => d.odometry_source,
        Some(n) => match f.text(n) {
            "world" | "1" => OdometrySource::World,
            "encoder" | "0" => OdometrySource::Encoder,
            other => return Err(f.bad_number(n, other, "an odometry source: world or encoder")),
        },
    };
    let out = DiffDrive {
        left_joint: f.child_text(plugin, "leftJoint", &d.left_joint),
        right_joint: f.child_text(plugin, "rightJoint", &d.right_joint),
        wheel_separation: f.child_f64(plugin, "wheelSeparation", d.wheel_separation)?,
        wheel_diameter: f.child_f64(plugin, "wheelDiameter", d.wheel_diameter)?,
        wheel_acceleration: f.child_f64(plugin, "wheelAcceleration", d.wheel_acceleration)?,
        wheel_torque: f.child_f64(plugin, "wheelTorque", d.wheel_torque)?,
        command_topic: f.child_text(plugin, "commandTopic", &d.command_topic),
        odometry_topic: f.child_text(plugin, "odometryTopic", &d.odometry_topic),
        odometry_frame: f.child_text(plugin, "odometryFrame", &d.odometry_frame),
        robot_base_frame: f.child_text(plugin, "robotBaseFrame", &d.robot_base_frame),
        update_rate: f.child_f64(plugin, "updateRate", d.update_rate)?,
        odometry_source,
        publish_odom_tf: f.child_bool(plugin, "publishOdomTF", d.publish_odom_tf)?,
        publish_wheel_tf: f.child_bool(plugin, "publishWheelTF", d.publish_wheel_tf)?,
        publish_wheel_joint_state: f.child_bool(plugin, "publishWheelJointState", d.publish_wheel_joint_state)?,
    };
    for (tag, joint) in [("leftJoint", &out.left_joint), ("rightJoint", &out.right_joint)] {
        if robot.joint(joint).is_none() {
            let at = f.child(plugin, tag).unwrap_or(plugin);
            return Err(f.invalid(at, format!("diff-drive joint {joint:?} is not a <joint> of this robot")));
        }
    }
    for (tag, v) in [("wheelSeparation", out.wheel_separation), ("wheelDiameter", out.wheel_diameter)] {
        if v <= 0.0 {
            let at = f.child(plugin, tag).unwrap_or(plugin);
            return Err(f.invalid(at, format!("{tag} must be positive, got {v}")));
        }
    }
    for (tag, v) in [("wheelAcceleration", out.wheel_acceleration), ("wheelTorque", out.wheel_torque), ("updateRate", out.update_rate)] {
        if v < 0.0 {
            let at = f.child(plugin, tag).unwrap_or(plugin);
            return Err(f.invalid(at, format!("{tag} must not be negative, got {v}")));
        }
    }
    Ok(out)
}

/// Without a plugin tag: the first continuous joints whose names contain
/// "left" and "right", their distance as the separation, the left wheel's
/// cylinder (or sphere) radius for the diameter, Gazebo's defaults for the
/// rest.
fn diff_drive_fallback(f: &XmlFile, root: Node, robot: &Robot) -> Result<DiffDrive, ModelError> {
    let wheel = |side: &str| {
        robot
            .joints
            .iter()
            .find(|j| j.kind == JointKind::Continuous && j.name.to_ascii_lowercase().contains(side))
    };
    let (Some(left), Some(right)) = (wheel("left"), wheel("right")) else {
        return Err(f.invalid(
            root,
            "no libgazebo_ros_diff_drive.so plugin and no pair of continuous joints named with 'left' and 'right'",
        ));
    };
    let pose = |j: &Joint| robot.link_pose(&j.child).map(|p| p.translation.vector);
    let (Some(pl), Some(pr)) = (pose(left), pose(right)) else {
        return Err(f.invalid(root, "wheel links are not connected to the root link"));
    };
    let radius = robot
        .link(&left.child)
        .into_iter()
        .flat_map(|l| l.collisions.iter().chain(l.visuals.iter()))
        .find_map(|s| match s.shape {
            Shape::Cylinder { radius, .. } | Shape::Sphere { radius } => Some(radius),
            _ => None,
        });
    let Some(radius) = radius else {
        return Err(f.invalid(
            root,
            format!("no diff-drive plugin, and wheel link {:?} has no cylinder to take the wheel diameter from", left.child),
        ));
    };
    log::debug!(
        "{}: no diff-drive plugin; using joints {} / {} from the URDF",
        f.file.display(),
        left.name,
        right.name
    );
    Ok(DiffDrive {
        left_joint: left.name.clone(),
        right_joint: right.name.clone(),
        wheel_separation: (pl - pr).norm(),
        wheel_diameter: 2.0 * radius,
        ..DiffDrive::gazebo_default()
    })
}

/// The first `<gazebo reference=LINK><sensor type="ray">` (or `gpu_ray`).
fn find_ray_sensor<'a, 'i>(root: Node<'a, 'i>) -> Option<(&'a str, Node<'a, 'i>, Node<'a, 'i>)> {
    root.children()
        .filter(|c| c.is_element() && c.tag_name().name() == "gazebo")
        .filter_map(|g| Some((g.attribute("reference")?, g)))
        .find_map(|(link, g)| {
            g.children()
                .find(|s| {
                    s.is_element()
                        && s.tag_name().name() == "sensor"
                        && matches!(s.attribute("type"), Some("ray" | "gpu_ray"))
                })
                .map(|s| (link, g, s))
        })
}

fn read_laser(f: &XmlFile, gazebo: Node, sensor: Node, link: &str, robot: &Robot) -> Result<Laser, ModelError> {
    if robot.link(link).is_none() {
        return Err(f.invalid(gazebo, format!("reference {link:?} is not a <link> of this robot")));
    }
    let ray = f.require_child(sensor, "ray")?;
    let horizontal = f
        .child(ray, "scan")
        .and_then(|s| f.child(s, "horizontal"))
        .ok_or_else(|| f.invalid(ray, "missing required element <scan><horizontal>"))?;
    let range = f.require_child(ray, "range")?;
    // SDF defaults (sdformat ray.sdf): 640 samples, angles 0, range 0..0,
    // resolution 0, update rate 0; noise absent = none.
    let samples = f.child_u32(horizontal, "samples", 640)?;
    let min_angle = f.child_f64(horizontal, "min_angle", 0.0)?;
    let max_angle = f.child_f64(horizontal, "max_angle", 0.0)?;
    let range_min = f.child_f64(range, "min", 0.0)?;
    let range_max = f.child_f64(range, "max", 0.0)?;
    let range_resolution = f.child_f64(range, "resolution", 0.0)?;
    let (mut noise_mean, mut noise_stddev) = (0.0, 0.0);
    if let Some(noise) = f.child(ray, "noise").or_else(|| f.child(sensor, "noise")) {
        match f.child_text(noise, "type", "none").as_str() {
            "none" => {}
            "gaussian" | "gaussian_quantized" => {
                noise_mean = f.child_f64(noise, "mean", 0.0)?;
                noise_stddev = f.child_f64(noise, "stddev", 0.0)?;
            }
            other => return Err(f.unsupported(noise, format!("noise type {other:?} (gaussian or none)"))),
        }
    }
    if samples == 0 {
        return Err(f.invalid(horizontal, "samples must be at least 1"));
    }
    if samples > super::limits::MAX_LASER_SAMPLES {
        return Err(f.invalid(
            horizontal,
            format!("{samples} samples is over the limit of {} per laser", super::limits::MAX_LASER_SAMPLES),
        ));
    }
    if range_max > super::limits::MAX_EXTENT_M {
        return Err(f.invalid(range, format!("max {}", super::limits::size_problem(range_max).unwrap_or_default())));
    }
    if max_angle < min_angle {
        return Err(f.invalid(horizontal, format!("max_angle {max_angle} is below min_angle {min_angle}")));
    }
    if !(range_max > range_min && range_min >= 0.0) {
        return Err(f.invalid(range, format!("need 0 <= min < max, got min {range_min}, max {range_max}")));
    }
    if noise_stddev < 0.0 {
        return Err(f.invalid(ray, format!("noise stddev must not be negative, got {noise_stddev}")));
    }
    let update_rate = f.child_f64(sensor, "update_rate", 0.0)?;
    if update_rate < 0.0 || update_rate > super::limits::MAX_RATE_HZ {
        return Err(f.invalid(
            sensor,
            format!(
                "update_rate must be in 0..{} Hz (0: every physics step, as in Gazebo), got {}",
                super::limits::num(super::limits::MAX_RATE_HZ),
                super::limits::num(update_rate)
            ),
        ));
    }
    let (mut topic, mut frame) = ("scan".to_string(), link.to_string());
    let plugin = sensor.children().find(|p| {
        p.is_element()
            && p.tag_name().name() == "plugin"
            && p.attribute("filename").is_some_and(|n| {
                n.ends_with("gazebo_ros_laser.so") || n.ends_with("gazebo_ros_gpu_laser.so") || n.ends_with("gazebo_ros_ray_sensor.so")
            })
    });
    if let Some(p) = plugin {
        topic = f.child_text(p, "topicName", &topic);
        frame = f.child_text(p, "frameName", &f.child_text(p, "frame_name", &frame));
        // gazebo_ros_ray_sensor (ROS 2) names its topic by remapping ~/out.
        if let Some(remap) = p
            .descendants()
            .filter(|n| n.is_element() && n.tag_name().name() == "remapping")
            .find_map(|n| f.text(n).strip_prefix("~/out:=").map(str::to_string))
        {
            topic = remap;
        }
    }
    Ok(Laser {
        link: link.to_string(),
        pose: f.pose_child(sensor)?,
        update_rate,
        samples,
        min_angle,
        max_angle,
        range_min,
        range_max,
        range_resolution,
        noise_mean,
        noise_stddev,
        topic,
        frame,
    })
}

/// Without a sensor tag: a link named like a laser gets TurtleBot3's LDS.
fn laser_fallback(robot: &Robot) -> Option<Laser> {
    let looks_like_laser = |name: &str| {
        let n = name.to_ascii_lowercase();
        matches!(n.as_str(), "base_scan" | "scan" | "laser" | "base_laser") || n.contains("lidar") || n.contains("laser")
    };
    let link = robot.links.iter().find(|l| looks_like_laser(&l.name))?;
    log::debug!("{}: no ray sensor tag; link {} gets TurtleBot3 LDS defaults", robot.source.display(), link.name);
    Some(Laser::turtlebot3_lds(&link.name))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn package_file(rel: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
    }

    fn burger() -> Robot {
        load_robot_with(&package_file("urdf/pro_dueling_burger.urdf"), &ModelSearchPath::default()).unwrap()
    }

    /// The package robot with `from` replaced by `to` (once), loaded.
    fn mutated_burger(from: &str, to: &str) -> Result<Robot, ModelError> {
        let path = package_file("urdf/pro_dueling_burger.urdf");
        let xml = std::fs::read_to_string(&path).unwrap();
        assert!(xml.contains(from), "{from}");
        Robot::from_urdf_str_with(&xml.replacen(from, to, 1), &path, &ModelSearchPath::default())
    }

    #[test]
    fn absurd_numbers_are_refused_with_the_limit() {
        // Before: 1e8 samples started, never published and took 5-7 GB; a
        // 1e308 radius was accepted and the robot vanished from Bullet.
        let e = mutated_burger("<samples>61</samples>", "<samples>100000000</samples>").unwrap_err().to_string();
        assert!(e.contains("pro_dueling_burger.urdf:") && e.contains("100000000 samples is over the limit of 20000"), "{e}");
        let e = mutated_burger(r#"radius="0.105""#, r#"radius="1e308""#).unwrap_err().to_string();
        assert!(e.contains(":59: <link[base_link]/visual/geometry/cylinder>") && e.contains("1.000e308 m is over the limit"), "{e}");
        assert!(e.len() < 300, "{e}");
        let e = mutated_burger(r#"length="0.160""#, r#"length="0""#).unwrap_err().to_string();
        assert!(e.contains("attribute length: must be positive, got 0"), "{e}");
        let e = mutated_burger(r#"<origin xyz="0 0 0.010""#, r#"<origin xyz="1e308 0 0.010""#).unwrap_err().to_string();
        assert!(e.contains("attribute xyz") && e.contains("over the limit"), "{e}");
        let e = mutated_burger("<update_rate>5</update_rate>", "<update_rate>1e9</update_rate>").unwrap_err().to_string();
        assert!(e.contains("update_rate must be in 0..100000 Hz") && e.contains("1.000e9"), "{e}");
        let e = mutated_burger("<max>3.5</max>", "<max>1e300</max>").unwrap_err().to_string();
        assert!(e.contains("over the limit of 10000 m"), "{e}");
        // A 309-digit number is quoted short.
        let e = mutated_burger(r#"radius="0.105""#, &format!(r#"radius="{}x""#, "9".repeat(309))).unwrap_err().to_string();
        assert!(e.len() < 300 && e.contains("(310 characters)"), "{e}");
    }

    #[test]
    fn package_robot_has_the_burger_figures() {
        let r = burger();
        assert_eq!(r.root_link, "base_footprint");
        assert_eq!(r.links.len(), 6);
        let d = &r.diff_drive;
        assert_eq!((d.left_joint.as_str(), d.right_joint.as_str()), ("wheel_left_joint", "wheel_right_joint"));
        assert_eq!((d.wheel_separation, d.wheel_diameter), (0.160, 0.066));
        assert_eq!((d.wheel_acceleration, d.wheel_torque, d.update_rate), (1.0, 10.0, 30.0));
        assert_eq!(d.odometry_source, OdometrySource::World);
        assert_eq!((d.command_topic.as_str(), d.odometry_topic.as_str()), ("cmd_vel", "odom"));
        assert_eq!((d.odometry_frame.as_str(), d.robot_base_frame.as_str()), ("odom", "base_footprint"));
        assert!(d.publish_odom_tf && d.publish_wheel_joint_state && !d.publish_wheel_tf);
        let l = r.laser.as_ref().unwrap();
        assert_eq!((l.link.as_str(), l.topic.as_str(), l.frame.as_str()), ("base_scan", "scan", "base_scan"));
        assert_eq!(l.samples, 61);
        assert!((l.min_angle + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((l.max_angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((l.angle_increment() - 3f64.to_radians()).abs() < 1e-12);
        assert_eq!((l.update_rate, l.range_min, l.range_max, l.range_resolution), (5.0, 0.12, 3.5, 0.015));
        assert_eq!((l.noise_mean, l.noise_stddev), (0.0, 0.01));
        // Scan plane 0.182 m above the floor, on the axle centre.
        let scan = r.laser_pose().unwrap().translation.vector;
        assert!((scan - Vector3::new(0.0, 0.0, 0.182)).norm() < 1e-12, "{scan}");
        assert!((r.footprint_radius() - 0.105).abs() < 1e-9, "{}", r.footprint_radius());
        assert!((r.total_mass() - 0.979).abs() < 1e-9);
    }

    #[test]
    fn origins_compose_along_the_tree() {
        let r = burger();
        // Left wheel: base_link 0.010 up, then (0, 0.08, 0.023), rolled -90 degrees.
        let p = r.link_pose("wheel_left_link").unwrap();
        assert!((p.translation.vector - Vector3::new(0.0, 0.08, 0.033)).norm() < 1e-12);
        assert!(((p.rotation * Vector3::z()) - Vector3::y()).norm() < 1e-12, "wheel axis along +y");
        assert!(r.link_pose("nope").is_none());
        // The wheel's collision cylinder in the root frame lies along y.
        let wheel = r.collisions_in_root().into_iter().find(|c| c.name == "wheel_left").unwrap();
        assert!(((wheel.pose.rotation * Vector3::z()) - Vector3::y()).norm() < 1e-12);
        let body = r.collisions_in_root().into_iter().find(|c| c.name == "body").unwrap();
        assert!((body.pose.translation.vector.z - 0.095).abs() < 1e-12);
    }

    #[test]
    fn check_urdf_accepts_the_package_robot() {
        let out = std::process::Command::new("check_urdf")
            .arg(package_file("urdf/pro_dueling_burger.urdf"))
            .output()
            .expect("check_urdf (Debian package liburdfdom-tools) must be installed: scripts/setup.sh installs it");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "check_urdf failed: {stdout}{}", String::from_utf8_lossy(&out.stderr));
        assert!(stdout.contains("root Link: base_footprint"), "{stdout}");
    }

    const NO_TAGS: &str = r#"<robot name="plain">
      <link name="base_footprint"/>
      <link name="chassis"><collision><origin xyz="0 0 0.1"/><geometry><box size="0.3 0.2 0.1"/></geometry></collision></link>
      <link name="left_wheel"><collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision></link>
      <link name="right_wheel"><collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision></link>
      <link name="front_lidar_link"/>
      <joint name="chassis_joint" type="fixed"><parent link="base_footprint"/><child link="chassis"/></joint>
      <joint name="joint_left" type="continuous"><parent link="chassis"/><child link="left_wheel"/>
        <origin xyz="0 0.12 0.05" rpy="-1.5708 0 0"/><axis xyz="0 0 1"/></joint>
      <joint name="joint_right" type="continuous"><parent link="chassis"/><child link="right_wheel"/>
        <origin xyz="0 -0.12 0.05" rpy="-1.5708 0 0"/><axis xyz="0 0 1"/></joint>
      <joint name="lidar_joint" type="fixed"><parent link="chassis"/><child link="front_lidar_link"/><origin xyz="0.1 0 0.2"/></joint>
    </robot>"#;

    #[test]
    fn fallbacks_without_gazebo_tags() {
        let r = Robot::from_urdf_str_with(NO_TAGS, Path::new("plain.urdf"), &ModelSearchPath::default()).unwrap();
        let d = &r.diff_drive;
        assert_eq!((d.left_joint.as_str(), d.right_joint.as_str()), ("joint_left", "joint_right"));
        assert!((d.wheel_separation - 0.24).abs() < 1e-12);
        assert!((d.wheel_diameter - 0.10).abs() < 1e-12);
        // Everything else: the plugin's defaults.
        assert_eq!((d.wheel_torque, d.update_rate, d.wheel_acceleration), (5.0, 100.0, 0.0));
        let l = r.laser.as_ref().unwrap();
        assert_eq!(l.link, "front_lidar_link");
        assert_eq!((l.samples, l.update_rate, l.range_max), (360, 5.0, 3.5));
        // Box corners (+-0.15, +-0.1) are the farthest.
        assert!((r.footprint_radius() - (0.15f64.powi(2) + 0.1f64.powi(2)).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn robot_without_drive_is_an_error() {
        let xml = r#"<robot name="arm"><link name="a"/><link name="b"/>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>"#;
        let e = Robot::from_urdf_str_with(xml, Path::new("arm.urdf"), &ModelSearchPath::default()).unwrap_err();
        assert!(matches!(&e, ModelError::Invalid { message, .. } if message.contains("diff_drive")), "{e}");
    }

    fn fixture_error(name: &str) -> ModelError {
        let path = package_file(&format!("tests/fixtures/{name}"));
        let e = load_robot_with(&path, &ModelSearchPath::default()).unwrap_err();
        assert_eq!(e.file(), path, "{e}");
        e
    }

    #[test]
    fn broken_urdfs_name_file_element_and_line() {
        match fixture_error("broken_xml.urdf") {
            ModelError::Xml { line, column, .. } => assert_eq!((line, column > 0), (6, true)),
            other => panic!("{other}"),
        }
        match fixture_error("missing_geometry.urdf") {
            ModelError::Invalid { element, line, message, .. } => {
                assert_eq!(element, "link[base_link]/collision[body]");
                assert_eq!(line, 4);
                assert!(message.contains("<geometry>"), "{message}");
            }
            other => panic!("{other}"),
        }
        match fixture_error("bad_number.urdf") {
            ModelError::BadNumber { element, line, text, .. } => {
                assert_eq!((element.as_str(), line, text.as_str()), ("link[base_link]/collision/geometry/cylinder", 5, "0.1O"));
            }
            other => panic!("{other}"),
        }
        match fixture_error("dangling_joint.urdf") {
            ModelError::Invalid { element, line, message, .. } => {
                assert_eq!((element.as_str(), line), ("joint[wheel_joint]", 5));
                assert!(message.contains("\"wheeel\""), "{message}");
            }
            other => panic!("{other}"),
        }
        match fixture_error("plugin_bad_joint.urdf") {
            ModelError::Invalid { element, line, message, .. } => {
                assert_eq!((element.as_str(), line), ("gazebo/plugin[dd]/rightJoint", 11));
                assert!(message.contains("\"rigth\""), "{message}");
            }
            other => panic!("{other}"),
        }
        let missing = package_file("tests/fixtures/does_not_exist.urdf");
        let e = load_robot(&missing).unwrap_err();
        assert!(matches!(&e, ModelError::Read { file, .. } if file == &missing), "{e}");
        assert!(e.to_string().contains("does_not_exist.urdf"));
    }

    #[test]
    fn package_mesh_is_resolved_loaded_and_scaled() {
        let root = std::env::temp_dir().join(format!("pro_dueling_urdf_pkg_{}", std::process::id()));
        let pkg = root.join("some_folder");
        std::fs::create_dir_all(pkg.join("meshes")).unwrap();
        std::fs::write(pkg.join("package.xml"), "<package format='3'><name>mesh_bot</name></package>").unwrap();
        std::fs::write(pkg.join("meshes/tetra.STL"), crate::model::stl::tests::tetra_binary()).unwrap();
        let xml = NO_TAGS.replace(
            r#"<box size="0.3 0.2 0.1"/>"#,
            r#"<mesh filename="package://mesh_bot/meshes/tetra.STL" scale="0.5 0.5 0.5"/>"#,
        );
        let search = ModelSearchPath::new(vec![], vec![root.clone()]);
        let r = Robot::from_urdf_str_with(&xml, Path::new("m.urdf"), &search).unwrap();
        let mesh = match &r.link("chassis").unwrap().collisions[0].shape {
            Shape::Mesh(m) => m.clone(),
            other => panic!("{other:?}"),
        };
        assert_eq!(mesh.triangles.len(), 4);
        assert_eq!(mesh.source, pkg.join("meshes/tetra.STL"));
        let max = mesh.vertices.iter().map(|v| v.x).fold(0.0, f64::max);
        assert_eq!(max, 0.5);
        // The same URDF without the package on the path: a named error.
        let e = Robot::from_urdf_str_with(&xml, Path::new("m.urdf"), &ModelSearchPath::default()).unwrap_err();
        assert!(matches!(&e, ModelError::MissingPackage { package, element, .. }
            if package == "mesh_bot" && element == "link[chassis]/collision/geometry/mesh"), "{e}");
        std::fs::remove_dir_all(&root).unwrap();
    }
}
