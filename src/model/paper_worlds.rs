//! Checks on the package's own worlds and tasks (`worlds/`,
//! `config/tasks.yaml`): every paper world loads, its start and goal are
//! free for the robot, the straight start-goal segment is blocked, and a
//! detour at least 0.5 m wide exists.

use super::*;
use nalgebra::Point2;
use std::collections::VecDeque;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tasks() -> Vec<TaskSpec> {
    load_tasks(&root().join("config/tasks.yaml")).unwrap()
}

fn robot_radius() -> f64 {
    load_robot_with(&root().join("urdf/pro_dueling_burger.urdf"), &ModelSearchPath::default())
        .unwrap()
        .footprint_radius()
}

/// The task's world with its temporary (standing) obstacles added; moving
/// ones are checked by `moving_obstacles_keep_clear_of_start_goal_and_walls`.
fn world_of(task: &TaskSpec) -> World {
    let mut w = load_world(&task.world_path(&root()), &ModelSearchPath::from_env(&root())).unwrap();
    w.models.extend(task.obstacles.iter().filter(|o| o.motion.is_none()).map(ObstacleSpec::to_world_model));
    w
}

const PAPER_WORLDS: [&str; 5] = ["discrete", "u_shape", "mixed1", "mixed2", "corridor"];

#[test]
fn every_paper_world_has_a_task_with_the_papers_figures() {
    let t = tasks();
    let names: Vec<&str> = t.iter().take(5).map(|t| t.name.as_str()).collect();
    assert_eq!(names, PAPER_WORLDS);
    assert!(t[5..].iter().all(TaskSpec::is_dynamic), "tasks after the paper's are the dynamic ones");
    let steps = |n: &str| find_task(&t, n).and_then(|t| t.paper_steps).map(|p| (p.pro_dueling, p.dqn));
    assert_eq!(steps("discrete"), Some((235, 283)));
    assert_eq!(steps("u_shape"), Some((268, 298)));
    assert_eq!(steps("mixed1"), Some((258, 311)));
    assert_eq!(steps("mixed2"), Some((302, 337)));
    let corridor = find_task(&t, "corridor").unwrap();
    assert_eq!(corridor.paper_path_length_m, Some(AlgorithmPair { pro_dueling: 7.835, dqn: 8.563 }));
    let episodes: Vec<u32> = t.iter().take(5).map(|t| t.episodes).collect();
    assert_eq!(episodes, [200, 400, 500, 500, 0]);
    let starts: Vec<[f64; 2]> = t.iter().take(4).map(|t| [t.start[0], t.start[1]]).collect();
    assert_eq!(starts, [[-2.5, -2.5], [-2.0, 0.0], [-2.0, 2.0], [-2.0, -2.0]]);
    let goals: Vec<[f64; 2]> = t.iter().take(4).map(|t| t.goal).collect();
    assert_eq!(goals, [[2.0, 2.0], [1.5, 1.5], [2.1, -2.0], [2.5, 2.0]]);
}

#[test]
fn worlds_have_the_papers_sizes_and_grey_obstacles() {
    for (name, size) in [("discrete", 7.0), ("u_shape", 5.0), ("mixed1", 6.0), ("mixed2", 6.0), ("empty", 10.0)] {
        let w = load_world(&root().join(format!("worlds/{name}.world")), &ModelSearchPath::from_env(&root())).unwrap();
        // Outer walls 0.1 m thick outside the free square.
        let walls = w.model("outer_walls").unwrap_or_else(|| panic!("{name}: outer_walls"));
        let bounds = walls
            .footprint_2d()
            .iter()
            .map(Footprint2d::bounds)
            .reduce(|(a, b), (c, d)| (a.inf(&c), b.sup(&d)))
            .unwrap();
        let half = size / 2.0 + 0.1;
        assert!((bounds.0 - Point2::new(-half, -half)).norm() < 1e-9, "{name}: {bounds:?}");
        assert!((bounds.1 - Point2::new(half, half)).norm() < 1e-9, "{name}: {bounds:?}");
        let inner = size / 2.0;
        assert!(walls.footprint_2d().iter().all(|f| f.distance_to_point(Point2::new(inner - 1e-6, 0.0)) > 0.0));
        assert!(w.model("ground_plane").is_some(), "{name}");
        for m in w.models.iter().filter(|m| m.name != "ground_plane") {
            assert!(m.is_static, "{name}/{}", m.name);
            assert_eq!(m.color, Some([0.5, 0.5, 0.5, 1.0]), "{name}/{}", m.name);
        }
    }
    let corridor = load_world(&root().join("worlds/corridor.yaml"), &ModelSearchPath::default()).unwrap();
    let (lo, hi) = corridor.bounds_2d().unwrap();
    // 12 m of corridor plus 0.15 m walls; rooms make it deeper than 2.5 m.
    assert!(((hi.x - lo.x) - 12.3).abs() < 0.051, "{lo} {hi}");
    assert!(corridor.clearance_at(Point2::new(0.0, 1.2)) < 0.06 && corridor.clearance_at(Point2::new(0.0, 0.0)) > 1.2);
}

#[test]
fn start_and_goal_are_free_and_the_straight_segment_is_blocked() {
    let r = robot_radius();
    assert!((r - 0.105).abs() < 1e-9);
    for task in tasks() {
        let w = world_of(&task);
        let start = Point2::new(task.start[0], task.start[1]);
        let goal = Point2::new(task.goal[0], task.goal[1]);
        let (cs, cg) = (w.clearance_at(start), w.clearance_at(goal));
        // Free for the robot disc, and the design margin of 0.4 m.
        assert!(cs > r && cs >= 0.4 - 1e-9, "{}: start clearance {cs}", task.name);
        assert!(cg > r && cg >= 0.4 - 1e-9, "{}: goal clearance {cg}", task.name);
        // A dynamic task's line may be open between its movers' passes.
        let along = w.clearance_along(start, goal);
        assert!(along < r || task.is_dynamic(), "{}: straight segment is not blocked (clearance {along})", task.name);
    }
}

/// Breadth-first search on a grid of `cell` m over the world's bounds: is
/// there a chain of cells from `a` to `b` whose centres all keep `clearance`
/// from every footprint?
fn connected(w: &World, a: Point2<f64>, b: Point2<f64>, clearance: f64, cell: f64) -> bool {
    let fp = w.footprint_2d();
    let (lo, hi) = w.bounds_2d().unwrap();
    let nx = ((hi.x - lo.x) / cell).ceil() as usize;
    let ny = ((hi.y - lo.y) / cell).ceil() as usize;
    let centre = |i: usize, j: usize| Point2::new(lo.x + (i as f64 + 0.5) * cell, lo.y + (j as f64 + 0.5) * cell);
    let free = |i: usize, j: usize| fp.iter().all(|f| f.distance_to_point(centre(i, j)) >= clearance);
    let index = |p: Point2<f64>| (((p.x - lo.x) / cell) as usize, ((p.y - lo.y) / cell) as usize);
    let (s, g) = (index(a), index(b));
    let mut seen = vec![false; nx * ny];
    let mut queue = VecDeque::from([s]);
    seen[s.1 * nx + s.0] = true;
    while let Some((i, j)) = queue.pop_front() {
        if (i, j) == g {
            return true;
        }
        for (di, dj) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
            let (ni, nj) = (i as i64 + di, j as i64 + dj);
            if ni < 0 || nj < 0 || ni >= nx as i64 || nj >= ny as i64 {
                continue;
            }
            let (ni, nj) = (ni as usize, nj as usize);
            if !seen[nj * nx + ni] && free(ni, nj) {
                seen[nj * nx + ni] = true;
                queue.push_back((ni, nj));
            }
        }
    }
    false
}

#[test]
fn a_detour_half_a_metre_wide_exists() {
    for task in tasks() {
        let w = world_of(&task);
        let start = Point2::new(task.start[0], task.start[1]);
        let goal = Point2::new(task.goal[0], task.goal[1]);
        // Cells whose centres keep 0.25 m from everything: a 0.5 m lane.
        assert!(connected(&w, start, goal, 0.25, 0.05), "{}: no 0.5 m wide detour", task.name);
    }
    // The check can fail: a wall across the whole world disconnects it.
    let t = tasks();
    let u = find_task(&t, "u_shape").unwrap();
    let mut w = world_of(u);
    w.models.push(
        ObstacleSpec { name: "cut".into(), pose: [0.8, 0.0, 0.0], shape: ObstacleShape::Box { size: [0.1, 6.0, 0.5] }, motion: None }
            .to_world_model(),
    );
    assert!(!connected(&w, Point2::new(u.start[0], u.start[1]), Point2::new(u.goal[0], u.goal[1]), 0.25, 0.05));
}

#[test]
fn generated_files_match_the_generator() {
    // The committed worlds are the generator's output: regenerate into a
    // scratch copy and compare, so a hand edit that the generator would
    // undo is caught.
    let scratch = std::env::temp_dir().join(format!("pro_dueling_gen_{}", std::process::id()));
    let scripts = scratch.join("scripts");
    std::fs::create_dir_all(&scripts).unwrap();
    std::fs::create_dir_all(scratch.join("worlds")).unwrap();
    std::fs::copy(root().join("scripts/gen_worlds.py"), scripts.join("gen_worlds.py")).unwrap();
    let status = std::process::Command::new("python3")
        .arg(scripts.join("gen_worlds.py"))
        .status()
        .expect("python3 runs the world generator");
    assert!(status.success());
    for f in ["discrete.world", "u_shape.world", "mixed1.world", "mixed2.world", "empty.world", "corridor.yaml", "corridor.pgm"] {
        let ours = std::fs::read(root().join("worlds").join(f)).unwrap();
        let fresh = std::fs::read(scratch.join("worlds").join(f)).unwrap();
        assert!(ours == fresh, "worlds/{f} differs from scripts/gen_worlds.py's output: rerun it");
    }
    std::fs::remove_dir_all(&scratch).unwrap();
}

#[test]
fn corridor_map_extrudes_to_few_boxes() {
    let map = load_occupancy_map(Path::new(&root().join("worlds/corridor.yaml"))).unwrap();
    assert_eq!((map.width, map.height, map.resolution), (260, 120, 0.05));
    let boxes = map.wall_boxes();
    // Wall runs merge: far fewer boxes than occupied cells.
    let occupied = map.cells.iter().filter(|c| **c == Cell::Occupied).count();
    assert!(boxes.len() * 10 < occupied, "{} boxes for {occupied} cells", boxes.len());
    let area: f64 = boxes
        .iter()
        .map(|b| match b.shape {
            Shape::Box { size } => size.x * size.y,
            _ => 0.0,
        })
        .sum();
    assert!((area - occupied as f64 * 0.0025).abs() < 1e-9);
}

#[test]
fn goal_box_model_resolves_from_the_package_models_folder() {
    let search = ModelSearchPath::new(vec![root().join("models")], vec![]);
    let xml = "<sdf version='1.6'><world name='w'><include><uri>model://goal_box</uri><name>goal</name>\
               <pose>2 2 0 0 0 0</pose></include></world></sdf>";
    let w = parse_sdf_world(xml, Path::new("w.world"), &search).unwrap();
    let goal = w.model("goal").unwrap();
    assert!(goal.collisions.is_empty(), "the goal marker must not collide");
    assert_eq!(goal.visuals.len(), 1);
    assert_eq!(goal.color, Some([0.5, 0.5, 0.5, 1.0]));
    assert!((goal.pose.translation.vector.x - 2.0).abs() < 1e-12);
    assert!(goal.footprint_2d().is_empty());
}

/// Every moving obstacle of a dynamic task, over two full periods of its
/// motion and for several seeds, stays clear of the start and the goal (by
/// the robot's radius plus 0.2 m) and of the world's standing obstacles.
#[test]
fn moving_obstacles_keep_clear_of_start_goal_and_walls() {
    use rand::SeedableRng;
    let r_robot = robot_radius();
    let dynamic: Vec<TaskSpec> = tasks().into_iter().filter(TaskSpec::is_dynamic).collect();
    assert_eq!(dynamic.iter().map(|t| t.name.as_str()).collect::<Vec<_>>(), ["mixed1_dynamic", "corridor_people"]);
    for task in &dynamic {
        let world = world_of(task);
        for o in task.obstacles.iter().filter(|o| o.motion.is_some()) {
            let ObstacleShape::Cylinder { radius, .. } = o.shape else { panic!("{}: movers are cylinders", o.name) };
            let m = o.to_world_model();
            let spec = m.motion.as_ref().unwrap();
            spec.validate().unwrap();
            for seed in 0..5u64 {
                let script = spec.realize(&m.pose, &mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
                let period = script.duration();
                assert!(period > 1.0, "{}/{}: period {period}", task.name, o.name);
                for k in 0..=400 {
                    let t = 2.0 * period * f64::from(k) / 400.0;
                    let p = script.pose_at(t).translation;
                    let p = Point2::new(p.x, p.y);
                    let to = |q: [f64; 2]| (p - Point2::new(q[0], q[1])).norm();
                    let start = [task.start[0], task.start[1]];
                    assert!(to(start) > radius + r_robot + 0.2, "{}/{} at t {t:.1}: too near the start", task.name, o.name);
                    assert!(to(task.goal) > radius + r_robot + 0.2, "{}/{} at t {t:.1}: too near the goal", task.name, o.name);
                    let clear = world.clearance_at(p);
                    assert!(clear > radius, "{}/{} at t {t:.1} ({:.2}, {:.2}): runs into a standing obstacle ({clear:.2})", task.name, o.name, p.x, p.y);
                }
            }
        }
    }
}
