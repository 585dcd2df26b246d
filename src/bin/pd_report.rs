//! `pd_report`: summaries, figures and tables from run directories.
//!
//! ```text
//! pd_report summary RUN_DIR...              (re)write RUN/summary.json
//! pd_report brief RUN_DIR...                the end-of-training lines of each run
//! pd_report plot RUN_DIR...                 summary + RUN/plots/*.png per run
//! pd_report compare --out DIR RUN_DIR...    figures across runs (per world:
//!                                           reward, success, paths; steps.png)
//!                                           and DIR/table.md
//! pd_report table [--out FILE] RUN_DIR...   Markdown tables (stdout or FILE)
//! pd_report ablation [--out FILE] LABEL=EXPERIMENT_DIR...
//!                                           one row per variant (an
//!                                           experiment.sh --out folder), one
//!                                           column per world
//! pd_report bound WORLD_2D_JSON|TASK...      shortest-path lower bound, of a
//!                                           world_2d.json or of a task of
//!                                           config/tasks.yaml
//! pd_report world --out DIR TASK...         write DIR/TASK.world_2d.json and
//!                                           DIR/TASK.png (map, bound path)
//! common option: --options FILE.yaml        report::ReportOptions
//! --wait (compare, table): first wait until every RUN_DIR has a
//!   summary.json written after pd_report started (the runs of
//!   compare.launch train meanwhile), saying every 30 s what it waits for
//! Arguments roslaunch appends (`__name:=...`, `__log:=...`) are ignored, so
//! the tool also runs as a node of a launch file.
//! task options: --package DIR (default .), --robot-radius M (default: the
//!   footprint radius of urdf/pro_dueling_burger.urdf), --goal-tolerance M
//!   (default: reward.goal_distance of config/agent.yaml)
//! ```

use anyhow::{bail, Context, Result};
use pro_dueling::report::{
    self, finish_run, markdown_tables, shortest_path, steps_table, write_figures, LoadedRun,
    PlannerOptions, ReportOptions, WorldMap2d,
};
use pro_dueling::{model, rl};
use std::path::PathBuf;

const USAGE: &str =
    "usage: pd_report summary|brief|plot|compare|table|bound [--options FILE.yaml] [--out PATH] ARGS...
  summary RUN_DIR...             (re)write RUN/summary.json
  brief RUN_DIR...               success, convergence, the kept network's path, where the files are
  plot RUN_DIR...                summary.json and RUN/plots/*.png for each run
  compare --out DIR RUN_DIR...   comparison figures and DIR/table.md across runs
  table [--out FILE] RUN_DIR...  Markdown tables across runs
  ablation [--out FILE] LABEL=EXPERIMENT_DIR...  success per variant (row) and world (column)
  bound WORLD_2D_JSON|TASK...    shortest collision-free path (lower bound)
  world --out DIR TASK...        write DIR/TASK.world_2d.json and DIR/TASK.png
  --wait (compare, table)        first wait for a new summary.json in every RUN_DIR
  task options: --package DIR  --robot-radius M  --goal-tolerance M";

struct Args {
    command: String,
    options: ReportOptions,
    out: Option<PathBuf>,
    paths: Vec<PathBuf>,
    package: PathBuf,
    robot_radius: Option<f64>,
    goal_tolerance: Option<f64>,
    wait: bool,
}

fn parse() -> Result<Args> {
    // roslaunch appends __name:=NAME and __log:=FILE to a node's arguments.
    let mut it = std::env::args().skip(1).filter(|a| !(a.starts_with("__") && a.contains(":=")));
    let command = match it.next() {
        Some(c) if c == "-h" || c == "--help" => {
            println!("{USAGE}");
            std::process::exit(0);
        }
        Some(c) => c,
        None => bail!("{USAGE}"),
    };
    let mut options = ReportOptions::default();
    let mut out = None;
    let mut paths = Vec::new();
    let mut package = PathBuf::from(".");
    let mut robot_radius = None;
    let mut goal_tolerance = None;
    let mut wait = false;
    let number = |flag: &str, v: Option<String>| -> Result<f64> {
        let v = v.with_context(|| format!("{flag} needs a number"))?;
        v.parse::<f64>()
            .with_context(|| format!("{flag}: '{v}' is not a number"))
    };
    while let Some(a) = it.next() {
        match a.as_str() {
            "--options" => {
                let f = it.next().context("--options needs a file")?;
                let text = std::fs::read_to_string(&f).with_context(|| format!("reading {f}"))?;
                options = serde_yaml_ng::from_str(&text).with_context(|| format!("parsing {f}"))?;
            }
            "--out" => out = Some(PathBuf::from(it.next().context("--out needs a path")?)),
            "--package" => package = PathBuf::from(it.next().context("--package needs a folder")?),
            "--robot-radius" => robot_radius = Some(number("--robot-radius", it.next())?),
            "--goal-tolerance" => goal_tolerance = Some(number("--goal-tolerance", it.next())?),
            "--wait" => wait = true,
            s if s.starts_with("--") => bail!("unknown option {s}\n{USAGE}"),
            _ => paths.push(PathBuf::from(a)),
        }
    }
    if paths.is_empty() {
        bail!("{command}: no input given\n{USAGE}");
    }
    Ok(Args {
        command,
        options,
        out,
        paths,
        package,
        robot_radius,
        goal_tolerance,
        wait,
    })
}

/// Waits until every run directory has a `summary.json` written at or after
/// `since` (training writes it last). Says every 30 s which runs it waits
/// for and how many episodes they have, and warns when a run has not
/// finished an episode for 5 minutes (its trainer may have died).
fn wait_for_runs(paths: &[PathBuf], since: std::time::SystemTime) -> Result<()> {
    use std::time::{Duration, Instant};
    let fresh = |p: &PathBuf| {
        std::fs::metadata(p.join("summary.json"))
            .and_then(|m| m.modified())
            .is_ok_and(|t| t >= since)
    };
    let rows = |p: &PathBuf| {
        std::fs::read_to_string(p.join("episodes.csv")).map_or(0, |t| t.lines().count().saturating_sub(1))
    };
    let mut progress: Vec<(usize, Instant)> = paths.iter().map(|p| (rows(p), Instant::now())).collect();
    let mut last_note = Instant::now();
    loop {
        let waiting: Vec<usize> = (0..paths.len()).filter(|&i| !fresh(&paths[i])).collect();
        if waiting.is_empty() {
            return Ok(());
        }
        for &i in &waiting {
            let n = rows(&paths[i]);
            if n != progress[i].0 {
                progress[i] = (n, Instant::now());
            }
        }
        if last_note.elapsed() >= Duration::from_secs(30) {
            last_note = Instant::now();
            for &i in &waiting {
                let (n, t) = progress[i];
                let stalled = t.elapsed() >= Duration::from_secs(300);
                println!(
                    "pd_report: waiting for {} ({n} episodes so far){}",
                    paths[i].join("summary.json").display(),
                    if stalled { ": no new episode for 5 minutes; is its train_node still running?" } else { "" }
                );
            }
        }
        std::thread::sleep(Duration::from_millis(500));
    }
}

/// The map of a task of `PACKAGE/config/tasks.yaml`, with the robot's
/// footprint radius and the reward's goal distance unless overridden.
fn task_map(args: &Args, name: &str) -> Result<WorldMap2d> {
    let pkg = &args.package;
    let tasks_file = pkg.join("config/tasks.yaml");
    let tasks = model::load_tasks(&tasks_file)?;
    let task = model::find_task(&tasks, name).with_context(|| {
        let names: Vec<&str> = tasks.iter().map(|t| t.name.as_str()).collect();
        format!(
            "no task '{name}' in {} (tasks: {})",
            tasks_file.display(),
            names.join(", ")
        )
    })?;
    let world = model::load_world(
        &task.world_path(pkg),
        &model::ModelSearchPath::from_env(pkg),
    )?;
    let robot_radius = match args.robot_radius {
        Some(r) => r,
        None => model::load_robot(&pkg.join("urdf/pro_dueling_burger.urdf"))?.footprint_radius(),
    };
    let goal_tolerance = match args.goal_tolerance {
        Some(g) => g,
        None => {
            rl::RlConfig::load(&pkg.join("config/agent.yaml"))?
                .reward
                .goal_distance
        }
    };
    Ok(WorldMap2d::from_task(
        &world,
        task,
        robot_radius,
        goal_tolerance,
    ))
}

/// A `world_2d.json` file, or else a task name.
fn map_arg(args: &Args, p: &std::path::Path) -> Result<WorldMap2d> {
    if p.is_file() {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
        return serde_json::from_str(&text).with_context(|| format!("parsing {}", p.display()));
    }
    task_map(args, &p.to_string_lossy())
}

fn load_all(args: &Args) -> Result<Vec<LoadedRun>> {
    args.paths
        .iter()
        .map(|p| {
            LoadedRun::load(p, &args.options)
                .with_context(|| format!("loading run {}", p.display()))
        })
        .collect()
}

fn one_line(r: &LoadedRun) -> String {
    let s = &r.summary;
    let pct = |x: Option<f64>| {
        x.map(|v| format!("{:.0} %", v * 100.0))
            .unwrap_or_else(|| "-".into())
    };
    let greedy = s
        .greedy
        .as_ref()
        .map(|g| {
            format!(
                "{} steps {:.2} m ({})",
                g.steps,
                g.metres,
                g.outcome.map(|o| o.as_str()).unwrap_or("?")
            )
        })
        .unwrap_or_else(|| "no eval path".into());
    let bound = s
        .shortest_path
        .as_ref()
        .map(|b| format!(">= {} steps {:.3} m", b.min_steps, b.lower_m))
        .or_else(|| s.shortest_path_error.clone())
        .unwrap_or_default();
    format!(
        "{}: world {} algorithm {} seed {}: {} episodes, success last 50 {}, converged at {}, greedy {}, bound {}",
        r.root.display(),
        s.meta.world,
        s.meta.algorithm,
        s.meta.seed.map(|x| x.to_string()).unwrap_or_else(|| "-".into()),
        s.episodes,
        pct(s.success_rate_last_50),
        s.convergence_episode.map(|x| x.to_string()).unwrap_or_else(|| "never".into()),
        greedy,
        bound
    )
}

fn run() -> Result<()> {
    let started = std::time::SystemTime::now();
    let args = parse()?;
    if args.wait {
        if !matches!(args.command.as_str(), "compare" | "table") {
            bail!("--wait works with compare and table, not {}", args.command);
        }
        wait_for_runs(&args.paths, started)?;
    }
    match args.command.as_str() {
        "summary" => {
            for r in load_all(&args)? {
                r.write_summary()?;
                println!("{}", one_line(&r));
            }
        }
        "brief" => {
            for r in load_all(&args)? {
                println!("{}", r.summary.brief(&r.root));
            }
        }
        "plot" => {
            for p in &args.paths {
                let (r, pngs) =
                    finish_run(p, &args.options).with_context(|| format!("run {}", p.display()))?;
                println!("{}", one_line(&r));
                for f in pngs {
                    println!("  wrote {}", f.display());
                }
            }
        }
        "compare" => {
            let out = args.out.clone().context("compare needs --out DIR")?;
            let runs = load_all(&args)?;
            let refs: Vec<&LoadedRun> = runs.iter().collect();
            for f in write_figures(&refs, &out, &args.options, true)? {
                println!("wrote {}", f.display());
            }
            let summaries: Vec<_> = runs.iter().map(|r| r.summary.clone()).collect();
            let table = format!(
                "{}\n### Greedy path steps per world\n\n{}",
                markdown_tables(&summaries),
                steps_table(&summaries)
            );
            let t = out.join("table.md");
            std::fs::write(&t, table).with_context(|| format!("writing {}", t.display()))?;
            println!("wrote {}", t.display());
        }
        "table" => {
            let runs = load_all(&args)?;
            let summaries: Vec<_> = runs.iter().map(|r| r.summary.clone()).collect();
            let table = format!(
                "{}\n### Greedy path steps per world\n\n{}",
                markdown_tables(&summaries),
                steps_table(&summaries)
            );
            match &args.out {
                Some(f) => {
                    std::fs::write(f, table).with_context(|| format!("writing {}", f.display()))?
                }
                None => print!("{table}"),
            }
        }
        "ablation" => {
            // LABEL=DIR, DIR an experiment.sh --out folder: DIR/WORLD/ALG_seedS/.
            let mut loaded = Vec::new();
            for p in &args.paths {
                let text = p.to_string_lossy();
                let (label, dir) = text
                    .split_once('=')
                    .with_context(|| format!("ablation: expected LABEL=EXPERIMENT_DIR, got {text:?}"))?;
                let mut runs = Vec::new();
                for world in std::fs::read_dir(dir).with_context(|| format!("reading {dir}"))? {
                    let world = world?.path();
                    if !world.is_dir() {
                        continue;
                    }
                    for run in std::fs::read_dir(&world).with_context(|| format!("reading {}", world.display()))? {
                        let run = run?.path();
                        if run.join("summary.json").is_file() {
                            runs.push(LoadedRun::load(&run, &args.options).with_context(|| format!("loading run {}", run.display()))?.summary);
                        }
                    }
                }
                if runs.is_empty() {
                    bail!("ablation: no finished run (DIR/WORLD/RUN/summary.json) under {dir}");
                }
                loaded.push((label.to_string(), runs));
            }
            let rows: Vec<report::AblationRow<'_>> = loaded
                .iter()
                .map(|(label, runs)| report::AblationRow { label: label.clone(), runs: runs.iter().collect() })
                .collect();
            let table = report::ablation_table(&rows);
            match &args.out {
                Some(f) => std::fs::write(f, table).with_context(|| format!("writing {}", f.display()))?,
                None => print!("{table}"),
            }
        }
        "bound" => {
            for p in &args.paths {
                let w = map_arg(&args, p)?;
                let opts = PlannerOptions {
                    inflation_radius: w.robot_radius,
                    goal_tolerance: w.goal_tolerance,
                    ..args.options.planner.clone()
                };
                let sp = shortest_path(&w.obstacles, [w.start.x, w.start.y], w.goal, &opts)
                    .with_context(|| format!("planning in {}", p.display()))?;
                println!(
                    "{}: lower bound {:.4} m, collision-free path {} m, at least {} steps (robot radius {:.4} m, goal tolerance {} m, {} obstacles, {}-gons)",
                    p.display(),
                    sp.lower_m,
                    sp.upper_m.map(|u| format!("{u:.4}")).unwrap_or_else(|| "none".into()),
                    sp.min_steps,
                    opts.inflation_radius,
                    opts.goal_tolerance,
                    w.obstacles.len(),
                    opts.circle_segments
                );
                let pts: Vec<String> = sp
                    .drawable_path()
                    .iter()
                    .map(|q| format!("({:.3}, {:.3})", q[0], q[1]))
                    .collect();
                println!("  waypoints: {}", pts.join(" "));
            }
        }
        "world" => {
            let out = args.out.clone().context("world needs --out DIR")?;
            std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
            for p in &args.paths {
                let name = p.to_string_lossy();
                let w = task_map(&args, &name)?;
                let f = out.join(format!("{name}.world_2d.json"));
                let text = serde_json::to_string_pretty(&w)?;
                std::fs::write(&f, text).with_context(|| format!("writing {}", f.display()))?;
                println!("wrote {} ({} obstacles)", f.display(), w.obstacles.len());
                // The map with its lower-bound path, like the paper's
                // world figures (Figs. 5, 8, 11, 12).
                let opts = PlannerOptions {
                    inflation_radius: w.robot_radius,
                    goal_tolerance: w.goal_tolerance,
                    ..args.options.planner.clone()
                };
                let sp = shortest_path(&w.obstacles, [w.start.x, w.start.y], w.goal, &opts)
                    .with_context(|| format!("planning in task {name}"))?;
                let png = out.join(format!("{name}.png"));
                let label = format!(
                    "shortest collision-free: {:.2} m, >= {} steps",
                    sp.lower_m, sp.min_steps
                );
                report::plot::plot_paths(
                    &png,
                    &w,
                    &[],
                    Some((sp.drawable_path(), label)),
                    &format!("World {name}: obstacles and lower-bound path"),
                    args.options.figures.size,
                )?;
                println!("wrote {}", png.display());
            }
        }
        other => bail!("unknown command '{other}'\n{USAGE}"),
    }
    Ok(())
}

fn main() {
    pro_dueling::cli_log::init("pd_report");
    if let Err(e) = run() {
        eprintln!("pd_report: {e:#}");
        std::process::exit(1);
    }
}
