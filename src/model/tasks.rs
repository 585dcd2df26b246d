//! The paper's experiments: which world, where the robot starts, where the
//! goal is, how many episodes, what the paper reported (`config/tasks.yaml`).

use super::error::{read_text, ModelError};
use super::geometry::{PlacedShape, Pose2, Shape};
use super::motion::MotionSpec;
use super::world::WorldModel;
use super::xml::xyz_rpy;
use nalgebra::{Isometry3, Point2, Vector3};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One experiment of the paper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// Short name (`discrete`, `u_shape`, `mixed1`, `mixed2`, `corridor`).
    pub name: String,
    /// World file name, relative to the package's `worlds/` folder.
    pub world: String,
    /// Robot spawn pose in the world: x, y (m), yaw (rad).
    pub start: [f64; 3],
    /// Goal position in the world: x, y (m).
    pub goal: [f64; 2],
    /// Training episodes the paper ran in this world.
    #[serde(default)]
    pub episodes: u32,
    /// Steps per episode the paper's trained models needed (Fig. 16).
    #[serde(default)]
    pub paper_steps: Option<AlgorithmPair<u32>>,
    /// Path length the paper's trained models drove, in metres (the
    /// real-scene test).
    #[serde(default)]
    pub paper_path_length_m: Option<AlgorithmPair<f64>>,
    /// Temporary obstacles placed in the world for this task (spawned at
    /// run time, as the paper's real-scene test put boxes in a corridor).
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// What the world looks like and why, for people.
    #[serde(default)]
    pub description: String,
}

/// A number reported for each algorithm of the paper's comparison.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AlgorithmPair<T> {
    /// The paper's Pro-Dueling DQN.
    pub pro_dueling: T,
    /// The baseline DQN.
    pub dqn: T,
}

/// A temporary obstacle: an upright box or cylinder standing on the floor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObstacleSpec {
    /// Model name (unique in the world).
    pub name: String,
    /// Centre on the floor and heading: x, y (m), yaw (rad).
    pub pose: [f64; 3],
    /// Box or cylinder, with its sizes.
    #[serde(flatten)]
    pub shape: ObstacleShape,
    /// How it moves (`kind: patrol` or `kind: random_walk`, see
    /// [`MotionSpec`]); absent: it stands. Random parts are drawn from the
    /// simulator's seed at every episode reset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionSpec>,
}

/// The shape of an [`ObstacleSpec`], tagged by `shape:` in YAML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum ObstacleShape {
    /// An upright box.
    Box {
        /// Side lengths x, y, z (m).
        size: [f64; 3],
    },
    /// An upright cylinder.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Height (m).
        height: f64,
    },
}

impl TaskSpec {
    /// The spawn pose.
    pub fn start_pose(&self) -> Pose2 {
        Pose2::new(self.start[0], self.start[1], self.start[2])
    }

    /// The straight-line distance from start to goal (m).
    pub fn straight_distance(&self) -> f64 {
        (Point2::new(self.goal[0], self.goal[1]) - Point2::new(self.start[0], self.start[1])).norm()
    }

    /// The task's moving obstacles as world models (with their motions), for
    /// the simulator to add to the task's world: they belong to the world's
    /// dynamics and restart at every reset. Standing temporary obstacles are
    /// left to whoever spawns them (navigate_node's `~spawn_obstacles`).
    pub fn moving_obstacles(&self) -> Vec<WorldModel> {
        self.obstacles.iter().filter(|o| o.motion.is_some()).map(ObstacleSpec::to_world_model).collect()
    }

    /// True when some obstacle of the task moves.
    pub fn is_dynamic(&self) -> bool {
        self.obstacles.iter().any(|o| o.motion.is_some())
    }

    /// The world file under `package_root/worlds`.
    pub fn world_path(&self, package_root: &Path) -> PathBuf {
        package_root.join("worlds").join(&self.world)
    }
}

impl ObstacleSpec {
    fn shape_and_height(&self) -> (Shape, f64) {
        match self.shape {
            ObstacleShape::Box { size } => (Shape::Box { size: Vector3::from(size) }, size[2]),
            ObstacleShape::Cylinder { radius, height } => (Shape::Cylinder { radius, length: height }, height),
        }
    }

    /// The obstacle as a static grey model, ready for `Simulator::add_model`.
    pub fn to_world_model(&self) -> WorldModel {
        let (shape, height) = self.shape_and_height();
        let placed = PlacedShape { name: "collision".into(), pose: Isometry3::translation(0.0, 0.0, height * 0.5), shape };
        WorldModel {
            name: self.name.clone(),
            pose: xyz_rpy([self.pose[0], self.pose[1], 0.0], [0.0, 0.0, self.pose[2]]),
            is_static: true,
            visuals: vec![PlacedShape { name: "visual".into(), ..placed.clone() }],
            collisions: vec![placed],
            color: Some([0.5, 0.5, 0.5, 1.0]),
            motion: self.motion.clone(),
        }
    }

    /// The obstacle as an `<sdf><model>` string, for `/gazebo/spawn_sdf_model`
    /// (what a training script written for Gazebo sends).
    pub fn to_sdf(&self) -> String {
        let (_, height) = self.shape_and_height();
        let geometry = match self.shape {
            ObstacleShape::Box { size } => format!("<box><size>{} {} {}</size></box>", size[0], size[1], size[2]),
            ObstacleShape::Cylinder { radius, height } => {
                format!("<cylinder><radius>{radius}</radius><length>{height}</length></cylinder>")
            }
        };
        let z = height * 0.5;
        format!(
            "<?xml version=\"1.0\"?>\n<sdf version=\"1.6\">\n  <model name=\"{name}\">\n    <static>true</static>\n    \
             <pose>{x} {y} 0 0 0 {yaw}</pose>\n    <link name=\"link\">\n      <collision name=\"collision\">\n        \
             <pose>0 0 {z} 0 0 0</pose>\n        <geometry>{geometry}</geometry>\n      </collision>\n      \
             <visual name=\"visual\">\n        <pose>0 0 {z} 0 0 0</pose>\n        <geometry>{geometry}</geometry>\n        \
             <material><ambient>0.5 0.5 0.5 1</ambient><diffuse>0.5 0.5 0.5 1</diffuse></material>\n      </visual>\n    \
             </link>\n  </model>\n</sdf>\n",
            name = xml_escape(&self.name),
            x = self.pose[0],
            y = self.pose[1],
            yaw = self.pose[2],
        )
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    tasks: Vec<TaskSpec>,
}

/// Reads the task list (`config/tasks.yaml`: `tasks: [ {name, world, start,
/// goal, ...}, ... ]`). Names must be unique; numbers finite.
pub fn load_tasks(path: &Path) -> Result<Vec<TaskSpec>, ModelError> {
    let text = read_text(path, crate::input_file::Kind::Yaml)?;
    let err = |message: String| ModelError::Yaml { file: path.to_path_buf(), message };
    let file: TaskFile = serde_yaml_ng::from_str(&text).map_err(|e| err(format!("task list: {}", crate::input_file::parse_error(&e.to_string()))))?;
    for (k, t) in file.tasks.iter().enumerate() {
        if file.tasks[..k].iter().any(|o| o.name == t.name) {
            return Err(err(format!("task {:?} is listed twice", t.name)));
        }
        let finite = t.start.iter().chain(t.goal.iter()).all(|v| v.is_finite());
        if !finite {
            return Err(err(format!("task {:?}: start and goal must be finite", t.name)));
        }
        for o in &t.obstacles {
            let ok = match o.shape {
                ObstacleShape::Box { size } => size.iter().all(|v| *v > 0.0 && v.is_finite()),
                ObstacleShape::Cylinder { radius, height } => radius > 0.0 && height > 0.0 && radius.is_finite() && height.is_finite(),
            };
            if !ok || !o.pose.iter().all(|v| v.is_finite()) {
                return Err(err(format!("task {:?}: obstacle {:?} needs a finite pose and positive sizes", t.name, o.name)));
            }
            if let Some(m) = &o.motion {
                m.validate().map_err(|e| err(format!("task {:?}: obstacle {:?}: motion: {e}", t.name, o.name)))?;
            }
        }
    }
    Ok(file.tasks)
}

/// The task called `name`.
pub fn find_task<'a>(tasks: &'a [TaskSpec], name: &str) -> Option<&'a TaskSpec> {
    tasks.iter().find(|t| t.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::search_path::ModelSearchPath;

    #[test]
    fn obstacle_sdf_round_trips_through_the_sdf_reader() {
        let o = ObstacleSpec {
            name: "bin".into(),
            pose: [1.0, -2.0, 0.3],
            shape: ObstacleShape::Cylinder { radius: 0.2, height: 0.6 },
            motion: None,
        };
        let parsed = crate::model::parse_sdf_model(&o.to_sdf(), None, &ModelSearchPath::default()).unwrap();
        let direct = o.to_world_model();
        assert_eq!(parsed.name, "bin");
        assert!(parsed.is_static);
        assert_eq!(parsed.collisions[0].shape, direct.collisions[0].shape);
        let a = parsed.pose * parsed.collisions[0].pose;
        let b = direct.pose * direct.collisions[0].pose;
        assert!((a.translation.vector - b.translation.vector).norm() < 1e-12);
        assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
        assert_eq!(parsed.color, direct.color);
    }

    #[test]
    fn bad_task_files_name_the_problem() {
        let dir = std::env::temp_dir().join(format!("pro_dueling_tasks_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.yaml");
        std::fs::write(&p, "tasks:\n  - name: a\n    world: a.world\n    start: [0, 0]\n    goal: [1, 1]\n").unwrap();
        let e = load_tasks(&p).unwrap_err();
        assert!(matches!(&e, ModelError::Yaml { file, .. } if file == &p), "{e}");
        std::fs::write(
            &p,
            "tasks:\n  - {name: a, world: a.world, start: [0, 0, 0], goal: [1, 1]}\n  - {name: a, world: b.world, start: [0, 0, 0], goal: [1, 1]}\n",
        )
        .unwrap();
        assert!(load_tasks(&p).unwrap_err().to_string().contains("listed twice"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
