//! The 2D view of a world that the report draws and plans in: obstacle
//! footprints in the world xy plane (metres), start, goal.
//!
//! Written by the trainer to `RUN/world_2d.json` so that `pd_report` can draw
//! maps and compute the lower bound without parsing world files.

use crate::model::Pose2;
use serde::{Deserialize, Serialize};

/// The footprint of an obstacle in the world xy plane, in metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Obstacle2d {
    /// A disc (a cylinder seen from above).
    Circle { center: [f64; 2], radius: f64 },
    /// A convex polygon, vertices in either winding order (a box seen from
    /// above has four). Non-convex input is rejected by the planner: taking
    /// its hull would enlarge the obstacle and break the lower bound.
    Polygon { vertices: Vec<[f64; 2]> },
}

impl Obstacle2d {
    /// An axis-aligned rectangle from its centre and full side lengths.
    pub fn rect(center: [f64; 2], size: [f64; 2]) -> Self {
        let (hx, hy) = (size[0] / 2.0, size[1] / 2.0);
        Self::Polygon {
            vertices: vec![
                [center[0] - hx, center[1] - hy],
                [center[0] + hx, center[1] - hy],
                [center[0] + hx, center[1] + hy],
                [center[0] - hx, center[1] + hy],
            ],
        }
    }

    /// A rectangle of full side lengths `size` centred at `center`, rotated
    /// by `yaw` radians counter-clockwise (a wall of an SDF world).
    pub fn oriented_rect(center: [f64; 2], size: [f64; 2], yaw: f64) -> Self {
        let (s, c) = yaw.sin_cos();
        let (hx, hy) = (size[0] / 2.0, size[1] / 2.0);
        let corner = |dx: f64, dy: f64| [center[0] + c * dx - s * dy, center[1] + s * dx + c * dy];
        Self::Polygon {
            vertices: vec![
                corner(-hx, -hy),
                corner(hx, -hy),
                corner(hx, hy),
                corner(-hx, hy),
            ],
        }
    }

    /// Axis-aligned bounding box `[xmin, xmax, ymin, ymax]`.
    pub fn bounds(&self) -> [f64; 4] {
        match self {
            Self::Circle { center, radius } => [
                center[0] - radius,
                center[0] + radius,
                center[1] - radius,
                center[1] + radius,
            ],
            Self::Polygon { vertices } => {
                let mut b = [
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ];
                for v in vertices {
                    b[0] = b[0].min(v[0]);
                    b[1] = b[1].max(v[0]);
                    b[2] = b[2].min(v[1]);
                    b[3] = b[3].max(v[1]);
                }
                b
            }
        }
    }
}

/// Everything about a world that the report needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WorldMap2d {
    /// World name as used in tables (`discrete`, `u_shape`, `mixed1`, ...)
    /// (default: empty).
    pub name: String,
    /// Static obstacle footprints (default: none).
    pub obstacles: Vec<Obstacle2d>,
    /// Robot start pose in the world frame (default: origin).
    pub start: Pose2,
    /// Goal position in the world frame, metres (default: origin).
    pub goal: [f64; 2],
    /// Distance to the goal below which an episode succeeds (`c_d`), metres
    /// (default: 0.0; the planner then plans to the goal point itself).
    pub goal_tolerance: f64,
    /// Radius of the robot's footprint disc used to inflate obstacles,
    /// metres (default: 0.105, TurtleBot3 Burger).
    pub robot_radius: f64,
    /// Map extent to draw, `[xmin, xmax, ymin, ymax]` in metres (default:
    /// none = the obstacles' and paths' extent plus a margin).
    pub bounds: Option<[f64; 4]>,
}

impl Default for WorldMap2d {
    fn default() -> Self {
        Self {
            name: String::new(),
            obstacles: Vec::new(),
            start: Pose2::default(),
            goal: [0.0, 0.0],
            goal_tolerance: 0.0,
            robot_radius: 0.105,
            bounds: None,
        }
    }
}

impl WorldMap2d {
    /// Bounding box of obstacles, start and goal, `[xmin, xmax, ymin, ymax]`.
    pub fn extent(&self) -> [f64; 4] {
        let mut b = [
            self.start.x.min(self.goal[0]),
            self.start.x.max(self.goal[0]),
            self.start.y.min(self.goal[1]),
            self.start.y.max(self.goal[1]),
        ];
        for o in &self.obstacles {
            let ob = o.bounds();
            b[0] = b[0].min(ob[0]);
            b[1] = b[1].max(ob[1]);
            b[2] = b[2].min(ob[2]);
            b[3] = b[3].max(ob[3]);
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_form_is_tagged_and_round_trips() {
        let m = WorldMap2d {
            name: "w".into(),
            obstacles: vec![
                Obstacle2d::Circle {
                    center: [1.0, 2.0],
                    radius: 0.15,
                },
                Obstacle2d::rect([0.0, 0.0], [2.0, 0.1]),
            ],
            goal: [2.0, 2.0],
            ..WorldMap2d::default()
        };
        let s = serde_json::to_string(&m).unwrap();
        assert!(
            s.contains(r#""kind":"circle""#) && s.contains(r#""kind":"polygon""#),
            "{s}"
        );
        let back: WorldMap2d = serde_json::from_str(&s).unwrap();
        assert_eq!(back, m);
        let partial: WorldMap2d = serde_json::from_str(r#"{"name":"x"}"#).unwrap();
        assert_eq!(partial.robot_radius, 0.105);
    }

    #[test]
    fn oriented_rect_turns_corners() {
        let Obstacle2d::Polygon { vertices } =
            Obstacle2d::oriented_rect([1.0, 0.0], [2.0, 0.0], std::f64::consts::FRAC_PI_2)
        else {
            panic!("a rectangle is a polygon");
        };
        assert!((vertices[0][0] - 1.0).abs() < 1e-12 && (vertices[0][1] + 1.0).abs() < 1e-12);
        assert!((vertices[1][0] - 1.0).abs() < 1e-12 && (vertices[1][1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn extent_covers_everything() {
        let m = WorldMap2d {
            obstacles: vec![Obstacle2d::Circle {
                center: [3.0, 0.0],
                radius: 0.5,
            }],
            start: Pose2::new(-1.0, -2.0, 0.0),
            goal: [0.0, 1.0],
            ..WorldMap2d::default()
        };
        assert_eq!(m.extent(), [-1.0, 3.5, -2.0, 1.0]);
    }
}
