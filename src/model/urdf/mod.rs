//! URDF -> [`Robot`]: the only module that touches `urdf_rs` types.
//!
//! Reading happens in four passes, so that every failure names the element
//! and line: (1) roxmltree parses the text (syntax errors with line and
//! column); (2) a structural check over the roxmltree tree (required
//! elements and attributes, numbers) that urdf-rs would report without a
//! position; (3) urdf-rs builds the link/joint model, which is converted
//! here, meshes loaded; (4) the `<gazebo>` extension tags, which urdf-rs
//! ignores, are read from the roxmltree tree.
//!
//! Here: the entry points and the order of the passes. Pass 2 is in
//! `check`, pass 3 in `convert`, pass 4 (and the Gazebo plugin's defaults)
//! in `gazebo`.

mod check;
mod convert;
mod gazebo;

use super::error::{read_text, ModelError};
use super::robot::{DiffDrive, Robot};
use super::search_path::ModelSearchPath;
use super::xml::{parse_document, XmlFile};
use check::check_structure;
pub(crate) use convert::load_mesh_uri;
use convert::{convert_joint, convert_link, find_named, find_root};
use gazebo::{diff_drive_fallback, find_diff_drive_plugin, find_ray_sensor, laser_fallback, read_diff_drive, read_laser};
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::geometry::Shape;
    use crate::model::robot::OdometrySource;
    use nalgebra::Vector3;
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
