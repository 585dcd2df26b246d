//! From the other layers' types to the report's: the one file that converts
//! `model` and `rl` types (plus [`WorldMap2d::from_task`]). The report
//! shares [`crate::rl::Outcome`] itself, with no conversion.

use super::episode::EpisodeRow;
use super::path_record::PathRecord;
use super::run_dir::EvalRow;
use super::world_map::{Obstacle2d, WorldMap2d};
use crate::model::{Footprint2d, TaskSpec, World};
use crate::rl;

impl From<&Footprint2d> for Obstacle2d {
    fn from(f: &Footprint2d) -> Self {
        match f {
            Footprint2d::Circle { center, radius } => Obstacle2d::Circle {
                center: [center.x, center.y],
                radius: *radius,
            },
            Footprint2d::Polygon { vertices } => Obstacle2d::Polygon {
                vertices: vertices.iter().map(|p| [p.x, p.y]).collect(),
            },
        }
    }
}

/// `success_rate_rolling` is left at 0: [`super::RunDir::append_episode`]
/// fills it in from the rows before.
impl From<&rl::EpisodeRecord> for EpisodeRow {
    fn from(r: &rl::EpisodeRecord) -> Self {
        Self {
            episode: r.episode,
            steps: r.steps,
            episode_return: r.total_reward,
            outcome: r.outcome,
            epsilon: r.epsilon,
            mean_loss: r.mean_loss,
            wall_time_s: r.wall_time_s,
            env_steps_per_s: r.env_steps_per_s,
            success_rate_rolling: 0.0,
        }
    }
}

/// Header of [`episode_ends_csv`], in column order.
pub const EPISODE_ENDS_COLUMNS: [&str; 7] = ["episode", "outcome", "steps", "end_x", "end_y", "end_yaw", "steps_since_random"];

/// One row of [`episode_ends_csv`].
#[derive(serde::Serialize)]
struct EpisodeEndRow {
    episode: u32,
    outcome: rl::Outcome,
    steps: u32,
    #[serde(serialize_with = "super::csv_io::display_opt")]
    end_x: Option<f64>,
    #[serde(serialize_with = "super::csv_io::display_opt")]
    end_y: Option<f64>,
    #[serde(serialize_with = "super::csv_io::display_opt")]
    end_yaw: Option<f64>,
    steps_since_random: Option<u32>,
}

/// Where each training episode ended, as CSV (`pd_train_sim train
/// --episode-ends`): the robot's pose at its end, and the actions taken
/// after its last random one (0: the last action was random; empty: none
/// was). A collision with a large `steps_since_random` is one the greedy
/// policy drove into. Records of older checkpoints have empty fields.
pub fn episode_ends_csv(records: &[rl::EpisodeRecord]) -> String {
    let rows = records.iter().map(|r| EpisodeEndRow {
        episode: r.episode,
        outcome: r.outcome,
        steps: r.steps,
        end_x: r.end_pose.map(|p| p.x),
        end_y: r.end_pose.map(|p| p.y),
        end_yaw: r.end_pose.map(|p| p.yaw),
        steps_since_random: r.steps_since_random,
    });
    let bytes = super::csv_io::to_csv(Some(&EPISODE_ENDS_COLUMNS), rows);
    String::from_utf8(bytes).expect("CSV of numbers and outcome words is UTF-8")
}

/// The rows of `RUN/evals.csv` for the trainer's greedy runs, `best` marking
/// each run whose network the trainer kept when it was made (with the run's
/// `trainer.keep_within`); the last marked one is `model.safetensors`.
pub fn eval_rows(evals: &[rl::EvalPoint], keep_within: f64) -> Vec<EvalRow> {
    let mut fewest: Option<f64> = None;
    evals
        .iter()
        .map(|e| {
            let is_best = e.beats(fewest, keep_within);
            if e.outcome == rl::Outcome::Goal {
                fewest = Some(fewest.map_or(e.steps, |f| f.min(e.steps)));
            }
            EvalRow {
                episode: e.episode,
                runs: e.runs,
                goals: e.goals,
                outcome: e.outcome,
                steps: e.steps,
                episode_return: e.total_reward,
                path_length_m: e.path_length_m,
                best: is_best,
                goal_steps: e.goal_steps,
            }
        })
        .collect()
}

/// The trainer's greedy path starts with the start pose and adds one pose
/// per control step, as [`PathRecord`] expects.
impl From<&rl::EvalResult> for PathRecord {
    fn from(e: &rl::EvalResult) -> Self {
        Self {
            poses: e.path.clone(),
            outcome: Some(e.outcome),
        }
    }
}

impl WorldMap2d {
    /// The map of a task: the footprints of every model of `world` plus the
    /// task's temporary obstacles, its start and goal. `robot_radius` is
    /// usually `Robot::footprint_radius()`, `goal_tolerance` the reward's
    /// `goal_distance` (`c_d`).
    pub fn from_task(
        world: &World,
        task: &TaskSpec,
        robot_radius: f64,
        goal_tolerance: f64,
    ) -> Self {
        let mut obstacles: Vec<Obstacle2d> =
            world.footprint_2d().iter().map(Obstacle2d::from).collect();
        // Moving obstacles are nowhere in particular: the map (and the lower
        // bound planned on it) holds the standing ones only.
        for o in task.obstacles.iter().filter(|o| o.motion.is_none()) {
            obstacles.extend(
                o.to_world_model()
                    .footprint_2d()
                    .iter()
                    .map(Obstacle2d::from),
            );
        }
        Self {
            name: task.name.clone(),
            obstacles,
            start: task.start_pose(),
            goal: task.goal,
            goal_tolerance,
            robot_radius,
            bounds: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ObstacleShape, ObstacleSpec, Pose2};
    use nalgebra::Point2;

    #[test]
    fn footprints_and_records_convert() {
        let c = Footprint2d::Circle {
            center: Point2::new(1.0, 2.0),
            radius: 0.5,
        };
        assert_eq!(
            Obstacle2d::from(&c),
            Obstacle2d::Circle {
                center: [1.0, 2.0],
                radius: 0.5
            }
        );
        let p = Footprint2d::Polygon {
            vertices: vec![
                Point2::new(0.0, 0.0),
                Point2::new(1.0, 0.0),
                Point2::new(0.0, 1.0),
            ],
        };
        assert_eq!(
            Obstacle2d::from(&p),
            Obstacle2d::Polygon {
                vertices: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]
            }
        );
        let r = rl::EpisodeRecord {
            episode: 3,
            steps: 40,
            total_reward: -12.5,
            outcome: rl::Outcome::Timeout,
            epsilon: 0.5,
            mean_loss: Some(0.25),
            wall_time_s: 0.04,
            env_steps_per_s: 1000.0,
            path_length_m: 1.2,
            learn_steps: 99,
            end_pose: None,
            steps_since_random: None,
        };
        let e = EpisodeRow::from(&r);
        assert_eq!(
            (e.episode, e.steps, e.outcome),
            (3, 40, rl::Outcome::Timeout)
        );
        assert_eq!((e.episode_return, e.mean_loss), (-12.5, Some(0.25)));
        // Where episodes ended: a record of an older checkpoint has empty
        // fields, a new one its pose and the actions since its last random one.
        let newer = rl::EpisodeRecord {
            episode: 4,
            outcome: rl::Outcome::Collision,
            end_pose: Some(Pose2::new(0.5, -1.25, 3.0)),
            steps_since_random: Some(17),
            ..r.clone()
        };
        assert_eq!(
            episode_ends_csv(&[r.clone(), newer]),
            "episode,outcome,steps,end_x,end_y,end_yaw,steps_since_random\n\
             3,timeout,40,,,,\n\
             4,collision,40,0.5,-1.25,3,17\n"
        );
        let ev = rl::EvalResult {
            outcome: rl::Outcome::Goal,
            steps: 1,
            total_reward: 1.0,
            path: vec![Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.03, 0.0, 0.0)],
            path_length_m: 0.03,
        };
        let pr = PathRecord::from(&ev);
        assert_eq!(pr.steps(), 1);
        assert_eq!(pr.outcome, Some(rl::Outcome::Goal));
    }

    #[test]
    fn task_map_includes_temporary_obstacles() {
        let world = World {
            name: "empty".into(),
            models: vec![],
            source: "empty.world".into(),
        };
        let task = TaskSpec {
            name: "t".into(),
            world: "empty.world".into(),
            start: [-1.0, 0.0, 0.5],
            goal: [1.0, 0.0],
            episodes: 0,
            paper_steps: None,
            paper_path_length_m: None,
            obstacles: vec![ObstacleSpec {
                name: "bin".into(),
                pose: [0.0, 0.0, 0.0],
                shape: ObstacleShape::Cylinder {
                    radius: 0.2,
                    height: 0.4,
                },
                motion: None,
            }],
            description: String::new(),
        };
        let m = WorldMap2d::from_task(&world, &task, 0.1, 0.2);
        assert_eq!(m.obstacles.len(), 1);
        assert!(
            matches!(m.obstacles[0], Obstacle2d::Circle { radius, .. } if (radius - 0.2).abs() < 1e-12)
        );
        assert_eq!(
            (m.start.yaw, m.goal, m.robot_radius, m.goal_tolerance),
            (0.5, [1.0, 0.0], 0.1, 0.2)
        );
    }
}
