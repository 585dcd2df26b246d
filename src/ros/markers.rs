//! rviz markers for the paper's figures: obstacles (grey), the goal (a grey
//! box) and the robot's trajectory (a blue line strip).
//!
//! The node publishes one latched `visualization_msgs/MarkerArray` that
//! always holds the whole scene, starting with a DELETEALL, so an rviz that
//! connects late (it gets only the last latched message) sees everything and
//! markers of deleted models disappear.

use crate::model::{PlacedShape, Shape};
use nalgebra::{Isometry3, Vector3};
use rosrust_msg::geometry_msgs::{Point, Vector3 as MsgVector3};
use rosrust_msg::std_msgs::{ColorRGBA, Header};
use rosrust_msg::visualization_msgs::{Marker, MarkerArray};

use super::convert::pose_from_isometry;

/// Obstacle colour: mid grey, opaque.
pub const OBSTACLE_RGBA: [f32; 4] = [0.55, 0.55, 0.55, 1.0];
/// Goal colour: a lighter grey, slightly transparent so the robot shows
/// through when it arrives.
pub const GOAL_RGBA: [f32; 4] = [0.75, 0.75, 0.75, 0.85];
/// Trajectory colour: blue.
pub const TRAJECTORY_RGBA: [f32; 4] = [0.1, 0.3, 1.0, 1.0];
/// Side of the goal box when the goal has no shapes of its own, in m.
pub const GOAL_BOX_SIDE: f64 = 0.25;
/// Width of the trajectory line, in m.
pub const TRAJECTORY_WIDTH: f64 = 0.02;
/// Height of the trajectory line above the ground, in m (keeps it visible
/// over a ground plane).
pub const TRAJECTORY_Z: f64 = 0.01;

/// One model to draw: world pose and its shapes (relative to the model).
pub struct DrawnModel<'a> {
    pub name: &'a str,
    pub pose: Isometry3<f64>,
    pub shapes: &'a [PlacedShape],
}

/// The goal to draw: a model's shapes, or a plain box at a point.
pub enum Goal<'a> {
    Model(DrawnModel<'a>),
    Point([f64; 2]),
}

fn rgba(c: [f32; 4]) -> ColorRGBA {
    ColorRGBA {
        r: c[0],
        g: c[1],
        b: c[2],
        a: c[3],
    }
}

fn base_marker(frame: &str, ns: &str, id: i32, kind: u8, color: [f32; 4]) -> Marker {
    Marker {
        header: Header {
            seq: 0,
            // Stamp zero: rviz uses the latest transform, so static markers
            // stay put whatever the simulated time.
            stamp: rosrust::Time::default(),
            frame_id: frame.to_string(),
        },
        ns: ns.to_string(),
        id,
        type_: i32::from(kind),
        action: i32::from(Marker::ADD),
        color: rgba(color),
        frame_locked: false,
        ..Default::default()
    }
}

fn vec3(x: f64, y: f64, z: f64) -> MsgVector3 {
    MsgVector3 { x, y, z }
}

/// One marker for one shape at `pose` (world frame); `None` for planes, which
/// are the ground and would hide everything else.
pub fn shape_marker(
    frame: &str,
    ns: &str,
    id: i32,
    pose: &Isometry3<f64>,
    shape: &Shape,
    color: [f32; 4],
) -> Option<Marker> {
    let (kind, scale) = match shape {
        Shape::Box { size } => (Marker::CUBE, vec3(size.x, size.y, size.z)),
        Shape::Cylinder { radius, length } => {
            (Marker::CYLINDER, vec3(2.0 * radius, 2.0 * radius, *length))
        }
        Shape::Sphere { radius } => {
            (Marker::SPHERE, vec3(2.0 * radius, 2.0 * radius, 2.0 * radius))
        }
        Shape::Mesh(_) => (Marker::TRIANGLE_LIST, vec3(1.0, 1.0, 1.0)),
        Shape::Plane { .. } => return None,
    };
    let mut m = base_marker(frame, ns, id, kind, color);
    m.pose = pose_from_isometry(pose);
    m.scale = scale;
    if let Shape::Mesh(mesh) = shape {
        m.points = mesh
            .triangles
            .iter()
            .flat_map(|t| t.iter())
            .filter_map(|&i| mesh.vertices.get(i as usize))
            .map(|v| Point { x: v.x, y: v.y, z: v.z })
            .collect();
        if m.points.len() % 3 != 0 || m.points.is_empty() {
            return None;
        }
    }
    Some(m)
}

/// The whole scene as one marker array, in `frame` (the odometry frame,
/// which is the world frame when the diff-drive plugin's `odometrySource` is
/// `world`, Gazebo's default).
pub fn scene(
    frame: &str,
    obstacles: &[DrawnModel<'_>],
    goal: Option<&Goal<'_>>,
    trajectory: &Trajectory,
) -> MarkerArray {
    let mut markers = Vec::new();
    let mut clear = base_marker(frame, "", 0, Marker::CUBE, [0.0; 4]);
    clear.action = i32::from(Marker::DELETEALL);
    markers.push(clear);

    let mut id = 0;
    for m in obstacles {
        for s in m.shapes {
            let pose = m.pose * s.pose;
            if let Some(marker) = shape_marker(frame, "obstacles", id, &pose, &s.shape, OBSTACLE_RGBA) {
                markers.push(marker);
                id += 1;
            }
        }
    }

    match goal {
        Some(Goal::Model(m)) if m.shapes.iter().any(|s| !matches!(s.shape, Shape::Plane { .. })) => {
            for (i, s) in m.shapes.iter().enumerate() {
                let pose = m.pose * s.pose;
                if let Some(marker) = shape_marker(frame, "goal", i as i32, &pose, &s.shape, GOAL_RGBA) {
                    markers.push(marker);
                }
            }
        }
        Some(Goal::Model(m)) => {
            let t = m.pose.translation.vector;
            markers.push(goal_box(frame, [t.x, t.y]));
        }
        Some(Goal::Point(p)) => markers.push(goal_box(frame, *p)),
        None => {}
    }

    if trajectory.points().len() >= 2 {
        let mut line = base_marker(frame, "trajectory", 0, Marker::LINE_STRIP, TRAJECTORY_RGBA);
        line.pose.orientation.w = 1.0;
        line.scale = vec3(TRAJECTORY_WIDTH, 0.0, 0.0);
        line.points = trajectory
            .points()
            .iter()
            .map(|p| Point { x: p[0], y: p[1], z: TRAJECTORY_Z })
            .collect();
        markers.push(line);
    }
    MarkerArray { markers }
}

fn goal_box(frame: &str, p: [f64; 2]) -> Marker {
    let side = GOAL_BOX_SIDE;
    let pose = Isometry3::translation(p[0], p[1], side / 2.0);
    let shape = Shape::Box {
        size: Vector3::new(side, side, side),
    };
    // A box always yields a marker.
    shape_marker(frame, "goal", 0, &pose, &shape, GOAL_RGBA).unwrap_or_default()
}

/// The robot's path in the ground plane, thinned to one point per `spacing`
/// metres and capped in length.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    points: Vec<[f64; 2]>,
    spacing: f64,
    max_points: usize,
}

impl Trajectory {
    /// `max_points` is raised to 2 if smaller.
    pub fn new(spacing: f64, max_points: usize) -> Self {
        Self {
            points: Vec::new(),
            spacing: spacing.max(0.0),
            max_points: max_points.max(2),
        }
    }

    /// Adds the robot's position if it is at least `spacing` from the last
    /// point; returns whether it was added. Non-finite points are ignored.
    pub fn push(&mut self, x: f64, y: f64) -> bool {
        if !(x.is_finite() && y.is_finite()) {
            return false;
        }
        if let Some(last) = self.points.last() {
            if (x - last[0]).hypot(y - last[1]) < self.spacing {
                return false;
            }
        }
        if self.points.len() >= self.max_points {
            // Keep the first point, the newest, and every other one between:
            // the line keeps its shape, at half the resolution in its old part.
            let mut i = 0;
            self.points.retain(|_| {
                i += 1;
                i % 2 == 1
            });
        }
        self.points.push([x, y]);
        true
    }

    pub fn clear(&mut self) {
        self.points.clear();
    }

    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::TriangleMesh;
    use nalgebra::Point3;

    fn cylinder(r: f64, l: f64) -> PlacedShape {
        PlacedShape {
            name: "c".into(),
            pose: Isometry3::translation(0.0, 0.0, l / 2.0),
            shape: Shape::Cylinder { radius: r, length: l },
        }
    }

    #[test]
    fn scene_starts_with_deleteall_and_draws_each_shape() {
        let shapes = [cylinder(0.15, 0.5), cylinder(0.1, 0.3)];
        let plane = [PlacedShape {
            name: "ground".into(),
            pose: Isometry3::identity(),
            shape: Shape::Plane { normal: Vector3::z() },
        }];
        let obstacles = [
            DrawnModel { name: "pillars", pose: Isometry3::translation(1.0, 2.0, 0.0), shapes: &shapes },
            DrawnModel { name: "ground_plane", pose: Isometry3::identity(), shapes: &plane },
        ];
        let mut traj = Trajectory::new(0.0, 100);
        traj.push(0.0, 0.0);
        traj.push(1.0, 0.0);
        let arr = scene("odom", &obstacles, Some(&Goal::Point([2.0, 2.0])), &traj);
        let m = &arr.markers;
        assert_eq!(m[0].action, i32::from(Marker::DELETEALL));
        let obst: Vec<_> = m.iter().filter(|x| x.ns == "obstacles").collect();
        assert_eq!(obst.len(), 2, "planes are not drawn");
        assert_eq!(obst[0].type_, i32::from(Marker::CYLINDER));
        assert!((obst[0].scale.x - 0.3).abs() < 1e-12 && (obst[0].scale.z - 0.5).abs() < 1e-12);
        assert!((obst[0].pose.position.x - 1.0).abs() < 1e-12);
        assert!((obst[0].pose.position.z - 0.25).abs() < 1e-12);
        assert_eq!(obst[0].color.r, obst[0].color.b, "grey");
        let goal: Vec<_> = m.iter().filter(|x| x.ns == "goal").collect();
        assert_eq!(goal.len(), 1);
        assert_eq!(goal[0].type_, i32::from(Marker::CUBE));
        assert_eq!(goal[0].color.r, goal[0].color.g);
        let line: Vec<_> = m.iter().filter(|x| x.ns == "trajectory").collect();
        assert_eq!(line.len(), 1);
        assert_eq!(line[0].type_, i32::from(Marker::LINE_STRIP));
        assert_eq!(line[0].points.len(), 2);
        assert!(line[0].color.b > line[0].color.r, "blue");
        assert!(m.iter().all(|x| x.header.frame_id == "odom"));
    }

    #[test]
    fn an_empty_trajectory_is_not_drawn() {
        let arr = scene("odom", &[], None, &Trajectory::new(0.01, 10));
        assert_eq!(arr.markers.len(), 1, "only the DELETEALL");
    }

    #[test]
    fn goal_model_without_shapes_becomes_a_box() {
        let goal = Goal::Model(DrawnModel { name: "goal", pose: Isometry3::translation(1.5, -1.0, 0.0), shapes: &[] });
        let arr = scene("odom", &[], Some(&goal), &Trajectory::new(0.01, 10));
        let g = &arr.markers[1];
        assert_eq!((g.ns.as_str(), g.type_), ("goal", i32::from(Marker::CUBE)));
        assert!((g.pose.position.x - 1.5).abs() < 1e-12 && (g.pose.position.y + 1.0).abs() < 1e-12);
    }

    #[test]
    fn meshes_become_triangle_lists() {
        let mesh = Shape::Mesh(TriangleMesh {
            vertices: vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)],
            triangles: vec![[0, 1, 2]],
            source: "tri.stl".into(),
        });
        let m = shape_marker("odom", "obstacles", 0, &Isometry3::identity(), &mesh, OBSTACLE_RGBA).unwrap();
        assert_eq!(m.type_, i32::from(Marker::TRIANGLE_LIST));
        assert_eq!(m.points.len(), 3);
    }

    #[test]
    fn trajectory_thins_and_caps() {
        let mut t = Trajectory::new(0.01, 8);
        assert!(t.push(0.0, 0.0));
        assert!(!t.push(0.005, 0.0), "closer than the spacing");
        assert!(!t.push(f64::NAN, 0.0));
        for i in 1..=20 {
            t.push(0.02 * f64::from(i), 0.0);
        }
        assert!(t.points().len() <= 8);
        assert_eq!(t.points()[0], [0.0, 0.0], "the start is kept");
        assert_eq!(*t.points().last().unwrap(), [0.4, 0.0], "the newest is kept");
        let xs: Vec<f64> = t.points().iter().map(|p| p[0]).collect();
        assert!(xs.windows(2).all(|w| w[0] < w[1]), "order is kept: {xs:?}");
        t.clear();
        assert!(t.points().is_empty());
    }
}
