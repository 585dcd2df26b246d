//! The simulator on the package's own robot and task worlds.

use super::*;
use crate::model::{load_robot, load_tasks, load_world, ModelSearchPath};
use std::path::Path;

/// The package's own robot in every task world: the start is free, the
/// laser sees walls, and a drive towards the goal never yields NaN.
#[test]
fn package_robot_runs_in_every_task_world() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let robot = load_robot(&root.join("urdf/pro_dueling_burger.urdf")).unwrap();
    let search = ModelSearchPath::new(vec![root.join("models")], vec![root.to_path_buf()]);
    let tasks = load_tasks(&root.join("config/tasks.yaml")).unwrap();
    assert!(tasks.len() >= 5);
    for task in &tasks {
        let world = load_world(&task.world_path(root), &search).unwrap();
        let cfg = SimConfig {
            spawn: task.start_pose(),
            laser_noise: false,
            ..SimConfig::default()
        };
        let mut sim = Simulator::new(&robot, &world, cfg).unwrap();
        for o in &task.obstacles {
            sim.add_model(&o.to_world_model()).unwrap();
        }
        assert!(
            !sim.in_collision(),
            "{}: start is in collision: {:?}",
            task.name,
            sim.contacts()
        );
        let scan = sim.scan();
        assert_eq!(scan.ranges.len(), 61, "{}", task.name);
        // Turn towards the goal and drive; the straight line is blocked,
        // so the robot meets an obstacle (or the laser sees one close).
        let (dx, dy) = (task.goal[0] - task.start[0], task.goal[1] - task.start[1]);
        sim.set_robot_pose(Pose2::new(task.start[0], task.start[1], dy.atan2(dx)));
        sim.set_command(0.15, 0.0);
        let mut nearest = f32::INFINITY;
        for _ in 0..200 {
            sim.step(0.2);
            let s = sim.scan();
            assert!(s.ranges.iter().all(|r| !r.is_nan()));
            nearest = nearest.min(s.ranges[30]);
            if sim.in_collision() {
                break;
            }
        }
        assert!(
            sim.in_collision(),
            "{}: the straight line to the goal should be blocked",
            task.name
        );
        assert!(
            nearest < 0.2,
            "{}: the obstacle ahead was seen before contact ({nearest})",
            task.name
        );
    }
}
