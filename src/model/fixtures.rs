//! Hand-built robots and scenes for unit tests, so that the
//! simulator can be exercised without description files.
//!
//! [`burger_robot`] is TurtleBot3-Burger-sized: footprint radius 0.105 m,
//! the burger's drive ([`DiffDrive::turtlebot3_burger`]) and its LDS-01
//! ([`Laser::turtlebot3_lds`]) cut to 61 samples over 180 degrees, 0.17 m
//! above the ground on `base_scan`. Compiled for unit tests only.

use crate::model::{DiffDrive, Joint, JointKind, Laser, Link, PlacedShape, Robot, Shape, World, WorldModel};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

fn placed(name: &str, pose: Isometry3<f64>, shape: Shape) -> PlacedShape {
    PlacedShape {
        name: name.into(),
        pose,
        shape,
    }
}

fn link(name: &str, mass: f64, collisions: Vec<PlacedShape>) -> Link {
    Link {
        name: name.into(),
        visuals: collisions.clone(),
        collisions,
        mass,
    }
}

fn joint(name: &str, parent: &str, child: &str, origin: Isometry3<f64>, kind: JointKind) -> Joint {
    Joint {
        name: name.into(),
        kind,
        parent: parent.into(),
        child: child.into(),
        origin,
        axis: Vector3::z(),
    }
}

/// A TurtleBot3-Burger-sized differential-drive robot with a laser on top.
///
/// Collision: a base cylinder (radius 0.105 m, z 0.010..0.150), two wheels
/// (radius 0.033 m, 0.018 m wide, axles at y = +-0.08, z = 0.033) and the
/// laser housing (radius 0.035 m, z 0.150..0.190). Root link
/// `base_footprint` lies on the ground.
pub fn burger_robot() -> Robot {
    let wheel = |name: &str| {
        link(
            name,
            0.03,
            vec![placed(
                name,
                Isometry3::identity(),
                Shape::Cylinder {
                    radius: 0.033,
                    length: 0.018,
                },
            )],
        )
    };
    // Wheel joints turn the wheel's z axis (the cylinder axis) onto the
    // robot's y axis, as TurtleBot3's URDF does with rpy = (-pi/2, 0, 0).
    // Axles are 0.033 m above the ground, 0.023 m above base_link.
    let wheel_origin = |y: f64| {
        Isometry3::from_parts(
            Translation3::new(0.0, y, 0.023),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -FRAC_PI_2),
        )
    };
    let links = vec![
        link("base_footprint", 0.0, vec![]),
        link(
            "base_link",
            0.9,
            vec![placed(
                "base",
                at(0.0, 0.0, 0.07),
                Shape::Cylinder {
                    radius: 0.105,
                    length: 0.14,
                },
            )],
        ),
        wheel("wheel_left_link"),
        wheel("wheel_right_link"),
        link(
            "base_scan",
            0.1,
            vec![placed(
                "lds",
                at(0.0, 0.0, 0.0),
                Shape::Cylinder {
                    radius: 0.035,
                    length: 0.04,
                },
            )],
        ),
    ];
    let joints = vec![
        joint(
            "base_joint",
            "base_footprint",
            "base_link",
            at(0.0, 0.0, 0.010),
            JointKind::Fixed,
        ),
        joint(
            "wheel_left_joint",
            "base_link",
            "wheel_left_link",
            wheel_origin(0.08),
            JointKind::Continuous,
        ),
        joint(
            "wheel_right_joint",
            "base_link",
            "wheel_right_link",
            wheel_origin(-0.08),
            JointKind::Continuous,
        ),
        joint(
            "scan_joint",
            "base_link",
            "base_scan",
            at(0.0, 0.0, 0.160),
            JointKind::Fixed,
        ),
    ];
    Robot {
        name: "burger".into(),
        root_link: "base_footprint".into(),
        links,
        joints,
        diff_drive: DiffDrive::turtlebot3_burger(),
        laser: Some(Laser {
            samples: 61,
            min_angle: -FRAC_PI_2,
            max_angle: FRAC_PI_2,
            ..Laser::turtlebot3_lds("base_scan")
        }),
        source: PathBuf::from("<fixtures::burger_robot>"),
        urdf_xml: String::new(),
    }
}

/// A static model with one collision shape at `pose` (model frame = shape
/// frame).
pub fn single_shape_model(name: &str, pose: Isometry3<f64>, shape: Shape) -> WorldModel {
    let collisions = vec![placed(name, Isometry3::identity(), shape)];
    WorldModel {
        name: name.into(),
        pose,
        is_static: true,
        visuals: collisions.clone(),
        collisions,
        color: Some([0.5, 0.5, 0.5, 1.0]),
        motion: None,
    }
}

/// A vertical cylinder standing on the ground at (x, y).
pub fn cylinder(name: &str, x: f64, y: f64, radius: f64, height: f64) -> WorldModel {
    single_shape_model(
        name,
        at(x, y, height / 2.0),
        Shape::Cylinder {
            radius,
            length: height,
        },
    )
}

/// A box standing on the ground, centred at (x, y), turned by `yaw` (rad).
pub fn block(name: &str, x: f64, y: f64, yaw: f64, size: [f64; 3]) -> WorldModel {
    let pose = Isometry3::from_parts(
        Translation3::new(x, y, size[2] / 2.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
    );
    single_shape_model(
        name,
        pose,
        Shape::Box {
            size: Vector3::from(size),
        },
    )
}

/// Gazebo's `model://ground_plane` ([`WorldModel::ground_plane`]).
pub fn ground_plane() -> WorldModel {
    WorldModel::ground_plane()
}

/// A world made of these models.
pub fn world(name: &str, models: Vec<WorldModel>) -> World {
    World {
        name: name.into(),
        models,
        source: PathBuf::from(format!("<fixtures::{name}>")),
    }
}
