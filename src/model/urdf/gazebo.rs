//! Pass 4 of URDF reading: the `<gazebo>` extension tags urdf-rs ignores,
//! the `libgazebo_ros_diff_drive.so` plugin ([`DiffDrive`]) and the ray
//! sensor ([`Laser`]), their defaults as Gazebo and turtlebot3_gazebo set
//! them, and the fallbacks for a URDF without them.

use crate::model::error::ModelError;
use crate::model::geometry::Shape;
use crate::model::robot::{DiffDrive, Joint, JointKind, Laser, OdometrySource, Robot};
use crate::model::xml::XmlFile;
use nalgebra::Isometry3;
use roxmltree::Node;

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

pub(super) fn find_diff_drive_plugin<'a, 'i>(root: Node<'a, 'i>) -> Option<Node<'a, 'i>> {
    root.children()
        .filter(|c| c.is_element() && c.tag_name().name() == "gazebo")
        .flat_map(|g| g.children())
        .find(|p| {
            p.is_element()
                && p.tag_name().name() == "plugin"
                && p.attribute("filename").is_some_and(|n| n.ends_with("gazebo_ros_diff_drive.so"))
        })
}

pub(super) fn read_diff_drive(f: &XmlFile, plugin: Node, robot: &Robot) -> Result<DiffDrive, ModelError> {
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
pub(super) fn diff_drive_fallback(f: &XmlFile, root: Node, robot: &Robot) -> Result<DiffDrive, ModelError> {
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
pub(super) fn find_ray_sensor<'a, 'i>(root: Node<'a, 'i>) -> Option<(&'a str, Node<'a, 'i>, Node<'a, 'i>)> {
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

pub(super) fn read_laser(f: &XmlFile, gazebo: Node, sensor: Node, link: &str, robot: &Robot) -> Result<Laser, ModelError> {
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
    if samples > crate::model::limits::MAX_LASER_SAMPLES {
        return Err(f.invalid(
            horizontal,
            format!("{samples} samples is over the limit of {} per laser", crate::model::limits::MAX_LASER_SAMPLES),
        ));
    }
    if range_max > crate::model::limits::MAX_EXTENT_M {
        return Err(f.invalid(range, format!("max {}", crate::model::limits::size_problem(range_max).unwrap_or_default())));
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
    if update_rate < 0.0 || update_rate > crate::model::limits::MAX_RATE_HZ {
        return Err(f.invalid(
            sensor,
            format!(
                "update_rate must be in 0..{} Hz (0: every physics step, as in Gazebo), got {}",
                crate::model::limits::num(crate::model::limits::MAX_RATE_HZ),
                crate::model::limits::num(update_rate)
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
pub(super) fn laser_fallback(robot: &Robot) -> Option<Laser> {
    let looks_like_laser = |name: &str| {
        let n = name.to_ascii_lowercase();
        matches!(n.as_str(), "base_scan" | "scan" | "laser" | "base_laser") || n.contains("lidar") || n.contains("laser")
    };
    let link = robot.links.iter().find(|l| looks_like_laser(&l.name))?;
    log::debug!("{}: no ray sensor tag; link {} gets TurtleBot3 LDS defaults", robot.source.display(), link.name);
    Some(Laser::turtlebot3_lds(&link.name))
}
