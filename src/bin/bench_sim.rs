//! `bench_sim`: simulation-only control steps per second in each paper world.
//!
//! One control step = one 0.2 s control period (all physics substeps) plus one
//! laser scan, as a lockstep training step costs without ROS. The robot drives
//! at 0.15 m/s with one of the paper's five angular speeds drawn per step from
//! a seeded RNG; an episode ends at a collision or after 400 steps and the
//! simulator is reset, as in training. Single-threaded (one core).
//!
//! Wall-clock rates suffer when other processes share the cores, so the rate
//! per CPU second of this thread (Linux `/proc/thread-self/schedstat`) is
//! printed beside it; on an idle machine the two agree.
//!
//! Each world is measured as it is (a dynamic task with its own movers),
//! then again with `--moving N` (default 10) extra moving obstacles: 0.1 m
//! cylinders on seeded random walks over the world's extent (they may pass
//! through walls: they are kinematic), so the cost of moving obstacles shows
//! in the same run.
//!
//! Usage: `cargo run --release --bin bench_sim -- [--steps 20000] [--rate 100]
//! [--world NAME] [--moving 10] [--root PACKAGE_DIR]` (`--help` says what each
//! option does and its default).

use anyhow::{Context, Result};
use clap::Parser;
use pro_dueling::model::{load_robot, load_tasks, load_world, MotionSpec, ModelSearchPath, PlacedShape, Shape, World, WorldModel};
use pro_dueling::sim::{SimConfig, Simulator};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Control period (s): one 5 Hz laser period, DESIGN.md section 3.
const CONTROL_PERIOD: f64 = 0.2;
/// The paper's Table I: angular speeds (rad/s) at 0.15 m/s.
const ACTIONS: [f64; 5] = [-1.5, -0.75, 0.0, 0.75, 1.5];
const MAX_EPISODE_STEPS: u32 = 400;

/// CPU time this thread has run, from the first field of
/// `/proc/thread-self/schedstat` (ns); `None` where that file does not exist.
fn thread_cpu_time() -> Option<Duration> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(ns))
}

#[derive(Parser, Debug)]
#[command(name = "bench_sim", about = "Simulation-only control steps per second in each paper world")]
struct Args {
    /// Control steps per world
    #[arg(long, value_name = "N", default_value_t = 20_000)]
    steps: u32,
    /// Physics rate, Hz
    #[arg(long, value_name = "HZ", default_value_t = SimConfig::default().physics_rate_hz)]
    rate: f64,
    /// Measure only this task of config/tasks.yaml [default: every task]
    #[arg(long, value_name = "NAME")]
    world: Option<String>,
    /// Extra moving obstacles of each world's second measurement (0: no second measurement)
    #[arg(long, value_name = "N", default_value_t = 10)]
    moving: usize,
    /// Package folder (config/, urdf/, worlds/, models/) [default: found at run time, as the nodes find it]
    #[arg(long, value_name = "PACKAGE_DIR")]
    root: Option<PathBuf>,
}

fn run() -> Result<()> {
    let args = Args::parse();
    let root = match args.root.clone() {
        Some(root) => root,
        None => pro_dueling::model::package_root().context("the package folder (--root)")?,
    };
    let robot_path = root.join("urdf/pro_dueling_burger.urdf");
    let robot =
        load_robot(&robot_path).with_context(|| format!("loading {}", robot_path.display()))?;
    let tasks = load_tasks(&root.join("config/tasks.yaml"))?;
    let search = ModelSearchPath::new(vec![root.join("models")], vec![root.clone()]);
    println!(
        "bench_sim: {} control steps of {CONTROL_PERIOD} s per world, physics {} Hz, one thread",
        args.steps, args.rate
    );
    println!(
        "{:<18} {:>6} {:>9} {:>10} {:>12} {:>8} {:>11} {:>9} {:>9} {:>8}",
        "world",
        "shapes",
        "substeps",
        "steps/s",
        "steps/cpu-s",
        "RTF",
        "substep us",
        "step us",
        "scan us",
        "resets"
    );
    for task in &tasks {
        if args.world.as_deref().is_some_and(|w| w != task.name) {
            continue;
        }
        let mut world = load_world(&task.world_path(&root), &search)?;
        world.models.extend(task.obstacles.iter().map(|o| o.to_world_model()));
        measure(&args, &robot, task, &task.name, &world)?;
        if args.moving > 0 {
            add_movers(&mut world, args.moving);
            measure(&args, &robot, task, &format!("{}+{}", task.name, args.moving), &world)?;
        }
    }
    Ok(())
}

/// `n` moving cylinders (radius 0.1 m) on random walks over the world's
/// extent, at 0.2-0.6 m/s, seeded.
fn add_movers(world: &mut World, n: usize) {
    let (lo, hi) = world.bounds_2d().map_or(([-3.0, -3.0], [3.0, 3.0]), |(a, b)| ([a.x, a.y], [b.x, b.y]));
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    for i in 0..n {
        let x = rng.gen_range(lo[0]..hi[0]);
        let y = rng.gen_range(lo[1]..hi[1]);
        let shape = PlacedShape {
            name: "collision".into(),
            pose: nalgebra::Isometry3::translation(0.0, 0.0, 0.25),
            shape: Shape::Cylinder { radius: 0.1, length: 0.5 },
        };
        world.models.push(WorldModel {
            name: format!("bench_mover_{i}"),
            pose: nalgebra::Isometry3::translation(x, y, 0.0),
            is_static: false,
            visuals: vec![shape.clone()],
            collisions: vec![shape],
            color: None,
            motion: Some(MotionSpec::RandomWalk { bounds: [lo, hi], speed: [0.2, 0.6], legs: 16 }),
        });
    }
}

/// One row of the table: `args.steps` control steps in `world`.
fn measure(args: &Args, robot: &pro_dueling::model::Robot, task: &pro_dueling::model::TaskSpec, label: &str, world: &World) -> Result<()> {
        let cfg = SimConfig {
            physics_rate_hz: args.rate,
            spawn: task.start_pose(),
            ..SimConfig::default()
        };
        let mut sim = Simulator::new(robot, world, cfg)?;
        let shapes: usize = world.models.iter().map(|m| m.collisions.len()).sum::<usize>();
        let substeps = sim.substeps_for(CONTROL_PERIOD);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let (mut t_step, mut t_scan) = (Duration::ZERO, Duration::ZERO);
        let (mut episode_steps, mut resets) = (0u32, 0u32);
        let mut checksum = 0.0f64;
        let start = Instant::now();
        let cpu_start = thread_cpu_time();
        for _ in 0..args.steps {
            sim.set_command(0.15, ACTIONS[rng.gen_range(0..ACTIONS.len())]);
            let t0 = Instant::now();
            sim.step(CONTROL_PERIOD);
            let t1 = Instant::now();
            let scan = sim.scan();
            t_scan += t1.elapsed();
            t_step += t1 - t0;
            checksum += scan
                .ranges
                .iter()
                .filter(|r| r.is_finite())
                .map(|&r| r as f64)
                .sum::<f64>();
            episode_steps += 1;
            if sim.in_collision() || episode_steps >= MAX_EPISODE_STEPS {
                sim.reset();
                episode_steps = 0;
                resets += 1;
            }
        }
        let wall = start.elapsed().as_secs_f64();
        let n = args.steps.max(1) as f64;
        let steps_per_s = n / wall;
        let steps_per_cpu_s = match (cpu_start, thread_cpu_time()) {
            (Some(a), Some(b)) if b > a => format!("{:.0}", n / (b - a).as_secs_f64()),
            _ => "n/a".to_owned(),
        };
        println!(
            "{:<18} {:>6} {:>9} {:>10.0} {:>12} {:>8.0} {:>11.2} {:>9.2} {:>9.2} {:>8}",
            label,
            shapes,
            substeps,
            steps_per_s,
            steps_per_cpu_s,
            steps_per_s * CONTROL_PERIOD,
            t_step.as_secs_f64() * 1e6 / (n * substeps as f64),
            t_step.as_secs_f64() * 1e6 / n,
            t_scan.as_secs_f64() * 1e6 / n,
            resets
        );
        // Keeps the scans from being optimised away and shows runs repeat.
        log::debug!("{label}: range checksum {checksum}");
    Ok(())
}

fn main() {
    pro_dueling::cli_log::init("bench_sim");
    if let Err(e) = run() {
        eprintln!("bench_sim: {e:#}");
        std::process::exit(1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn command_and_usage_block_agree() {
        pro_dueling::cli_doc::check::<Args>(include_str!("bench_sim.rs"));
    }

    #[test]
    fn defaults_and_errors() {
        let a = Args::try_parse_from(["bench_sim"]).expect("no arguments parse");
        assert_eq!((a.steps, a.rate, a.moving, a.world), (20_000, 100.0, 10, None));
        assert_eq!(a.root, None, "found at run time, not compiled in");
        let a = Args::try_parse_from(["bench_sim", "--steps", "5000", "--world", "mixed1", "--moving", "0"]).expect("parses");
        assert_eq!((a.steps, a.world.as_deref(), a.moving), (5000, Some("mixed1"), 0));
        for bad in [&["--step", "5"][..], &["--steps"], &["--rate", "fast"], &["mixed1"]] {
            assert!(Args::try_parse_from(std::iter::once("bench_sim").chain(bad.iter().copied())).is_err(), "{bad:?} parsed");
        }
    }
}
