//! `pd_report`: summaries, figures and tables from run directories.
//!
//! ```text
//! pd_report summary RUN_DIR...              (re)write RUN/summary.json
//! pd_report brief RUN_DIR...                the end-of-training lines of each run
//! pd_report plot RUN_DIR...                 summary + RUN/plots/*.png per run
//! pd_report compare --out DIR [--wait] RUN_DIR...
//!                                           figures across runs (per world:
//!                                           reward, success, paths; steps.png)
//!                                           and DIR/table.md
//! pd_report table [--out FILE] [--wait] RUN_DIR...
//!                                           Markdown tables (stdout or FILE)
//! pd_report ablation [--out FILE] LABEL=EXPERIMENT_DIR...
//!                                           one row per variant (an
//!                                           experiment.sh --out folder), one
//!                                           column per world
//! pd_report bound [TASK OPTIONS] WORLD_2D_JSON|TASK...
//!                                           shortest-path lower bound, of a
//!                                           world_2d.json or of a task of
//!                                           config/tasks.yaml
//! pd_report world --out DIR [TASK OPTIONS] TASK...
//!                                           write DIR/TASK.world_2d.json and
//!                                           DIR/TASK.png (map, bound path)
//! common options: --options FILE.yaml (report::ReportOptions),
//!   --package DIR (default .: the package whose tasks bound and world read)
//! --wait: first wait until every RUN_DIR has a summary.json written after
//!   pd_report started (the runs of compare.launch train meanwhile), saying
//!   every 30 s what it waits for
//! task options: --robot-radius M (default: the footprint radius of
//!   urdf/pro_dueling_burger.urdf), --goal-tolerance M (default:
//!   reward.goal_distance of config/agent.yaml)
//! ```
//!
//! `pd_report --help` and `pd_report COMMAND --help` list the same. Arguments
//! roslaunch appends (`__name:=...`, `__log:=...`) are ignored, so the tool
//! also runs as a node of a launch file.

use anyhow::{bail, Context, Result};
use pro_dueling::input_file::{parse_error, read_text, Kind};
use pro_dueling::report::{
    self, finish_run, markdown_tables, shortest_path, steps_table, write_figures, LoadedRun,
    PlannerOptions, ReportOptions, WorldMap2d,
};
use clap::{Args, Parser, Subcommand};
use pro_dueling::{model, rl};
use std::ffi::OsString;
use std::path::{Path, PathBuf};

#[derive(Parser, Debug)]
#[command(name = "pd_report", about = "Summaries, figures and tables from run directories")]
struct Cli {
    /// report::ReportOptions as YAML [default: built-in defaults]
    #[arg(long, global = true, value_name = "FILE.yaml")]
    options: Option<PathBuf>,
    /// Package folder whose config/tasks.yaml, URDF and config/agent.yaml give the tasks (bound, world)
    #[arg(long, global = true, value_name = "DIR", default_value = ".")]
    package: PathBuf,
    #[command(subcommand)]
    command: Report,
}

#[derive(Subcommand, Debug)]
enum Report {
    /// (Re)write RUN/summary.json
    Summary(Runs),
    /// Success, convergence, the kept network's path, where the files are
    Brief(Runs),
    /// summary.json and RUN/plots/*.png for each run
    Plot(Runs),
    /// Comparison figures and DIR/table.md across runs
    Compare {
        /// Folder for the figures and table.md
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        #[command(flatten)]
        wait: Wait,
        #[command(flatten)]
        runs: Runs,
    },
    /// Markdown tables across runs
    Table {
        /// File for the tables [default: stdout]
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        #[command(flatten)]
        wait: Wait,
        #[command(flatten)]
        runs: Runs,
    },
    /// Success per variant (row) and world (column)
    Ablation {
        /// File for the table [default: stdout]
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// A label and an experiment.sh --out folder (DIR/WORLD/RUN/summary.json)
        #[arg(value_name = "LABEL=EXPERIMENT_DIR", required = true, value_parser = label_and_dir)]
        variants: Vec<(String, PathBuf)>,
    },
    /// Shortest collision-free path (lower bound) of world maps or tasks
    Bound {
        #[command(flatten)]
        task: TaskOptions,
        /// A world_2d.json file, or else a task of PACKAGE/config/tasks.yaml
        #[arg(value_name = "WORLD_2D_JSON|TASK", required = true)]
        maps: Vec<PathBuf>,
    },
    /// Write DIR/TASK.world_2d.json and DIR/TASK.png (map, bound path)
    World {
        /// Folder for the files
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        #[command(flatten)]
        task: TaskOptions,
        /// Tasks of PACKAGE/config/tasks.yaml
        #[arg(value_name = "TASK", required = true)]
        tasks: Vec<String>,
    },
}

#[derive(Args, Debug)]
struct Runs {
    /// Run directories
    #[arg(value_name = "RUN_DIR", required = true)]
    runs: Vec<PathBuf>,
}

#[derive(Args, Debug)]
struct Wait {
    /// First wait until every RUN_DIR has a summary.json written after pd_report started (their training runs meanwhile)
    #[arg(long)]
    wait: bool,
}

#[derive(Args, Debug)]
struct TaskOptions {
    /// Robot radius, m [default: the footprint radius of PACKAGE/urdf/pro_dueling_burger.urdf]
    #[arg(long, value_name = "M")]
    robot_radius: Option<f64>,
    /// Goal tolerance, m [default: reward.goal_distance of PACKAGE/config/agent.yaml]
    #[arg(long, value_name = "M")]
    goal_tolerance: Option<f64>,
}

/// `LABEL=DIR`.
fn label_and_dir(text: &str) -> Result<(String, PathBuf), String> {
    match text.split_once('=') {
        Some((label, dir)) => Ok((label.to_string(), PathBuf::from(dir))),
        None => Err("expected LABEL=EXPERIMENT_DIR".into()),
    }
}

/// The command line without what roslaunch appends to a node's arguments
/// (`__name:=NAME`, `__log:=FILE`).
fn without_ros_arguments(args: impl IntoIterator<Item = OsString>) -> impl Iterator<Item = OsString> {
    args.into_iter().filter(|a| !a.to_str().is_some_and(|a| a.starts_with("__") && a.contains(":=")))
}

/// The report options of `--options`, or the defaults.
fn report_options(file: Option<&Path>) -> Result<ReportOptions> {
    let Some(f) = file else { return Ok(ReportOptions::default()) };
    let text = read_text(f, Kind::Yaml).with_context(|| format!("reading {}", f.display()))?;
    serde_yaml_ng::from_str(&text).map_err(|e| anyhow::anyhow!("parsing {}: {}", f.display(), parse_error(&e.to_string())))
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
fn task_map(pkg: &Path, opts: &TaskOptions, name: &str) -> Result<WorldMap2d> {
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
    let robot_radius = match opts.robot_radius {
        Some(r) => r,
        None => model::load_robot(&pkg.join("urdf/pro_dueling_burger.urdf"))?.footprint_radius(),
    };
    let goal_tolerance = match opts.goal_tolerance {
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
fn map_arg(pkg: &Path, opts: &TaskOptions, p: &Path) -> Result<WorldMap2d> {
    if p.is_file() {
        // world_2d.json is a small file of ours: the YAML cap bounds it too.
        let text = read_text(p, Kind::Yaml).with_context(|| format!("reading {}", p.display()))?;
        return serde_json::from_str(&text).map_err(|e| anyhow::anyhow!("parsing {}: {}", p.display(), parse_error(&e.to_string())));
    }
    task_map(pkg, opts, &p.to_string_lossy())
}

fn load_all(runs: &Runs, options: &ReportOptions) -> Result<Vec<LoadedRun>> {
    runs.runs
        .iter()
        .map(|p| {
            LoadedRun::load(p, options)
                .with_context(|| format!("loading run {}", p.display()))
        })
        .collect()
}

/// The Markdown tables of `table` and `compare`'s table.md.
fn tables(runs: &[LoadedRun]) -> String {
    let summaries: Vec<_> = runs.iter().map(|r| r.summary.clone()).collect();
    format!(
        "{}\n### Greedy path steps per world\n\n{}",
        markdown_tables(&summaries),
        steps_table(&summaries)
    )
}

/// Writes `text` to `file`, or prints it without one.
fn write_or_print(file: Option<&Path>, text: &str) -> Result<()> {
    match file {
        Some(f) => std::fs::write(f, text).with_context(|| format!("writing {}", f.display())),
        None => {
            print!("{text}");
            Ok(())
        }
    }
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
    let cli = Cli::parse_from(without_ros_arguments(std::env::args_os()));
    let options = report_options(cli.options.as_deref())?;
    let pkg = cli.package.as_path();
    match &cli.command {
        Report::Summary(runs) => {
            for r in load_all(runs, &options)? {
                r.write_summary()?;
                println!("{}", one_line(&r));
            }
        }
        Report::Brief(runs) => {
            for r in load_all(runs, &options)? {
                println!("{}", r.summary.brief(&r.root));
            }
        }
        Report::Plot(runs) => {
            for p in &runs.runs {
                let (r, pngs) =
                    finish_run(p, &options).with_context(|| format!("run {}", p.display()))?;
                println!("{}", one_line(&r));
                for f in pngs {
                    println!("  wrote {}", f.display());
                }
            }
        }
        Report::Compare { out, wait, runs } => {
            if wait.wait {
                wait_for_runs(&runs.runs, started)?;
            }
            let runs = load_all(runs, &options)?;
            let refs: Vec<&LoadedRun> = runs.iter().collect();
            for f in write_figures(&refs, out, &options, true)? {
                println!("wrote {}", f.display());
            }
            let t = out.join("table.md");
            std::fs::write(&t, tables(&runs)).with_context(|| format!("writing {}", t.display()))?;
            println!("wrote {}", t.display());
        }
        Report::Table { out, wait, runs } => {
            if wait.wait {
                wait_for_runs(&runs.runs, started)?;
            }
            write_or_print(out.as_deref(), &tables(&load_all(runs, &options)?))?;
        }
        Report::Ablation { out, variants } => {
            // LABEL=DIR, DIR an experiment.sh --out folder: DIR/WORLD/ALG_seedS/.
            let mut loaded = Vec::new();
            for (label, dir) in variants {
                let mut runs = Vec::new();
                for world in std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
                    let world = world?.path();
                    if !world.is_dir() {
                        continue;
                    }
                    for run in std::fs::read_dir(&world).with_context(|| format!("reading {}", world.display()))? {
                        let run = run?.path();
                        if run.join("summary.json").is_file() {
                            runs.push(LoadedRun::load(&run, &options).with_context(|| format!("loading run {}", run.display()))?.summary);
                        }
                    }
                }
                if runs.is_empty() {
                    bail!("ablation: no finished run (DIR/WORLD/RUN/summary.json) under {}", dir.display());
                }
                loaded.push((label.clone(), runs));
            }
            let rows: Vec<report::AblationRow<'_>> = loaded
                .iter()
                .map(|(label, runs)| report::AblationRow { label: label.clone(), runs: runs.iter().collect() })
                .collect();
            write_or_print(out.as_deref(), &report::ablation_table(&rows))?;
        }
        Report::Bound { task, maps } => {
            for p in maps {
                let w = map_arg(pkg, task, p)?;
                let opts = PlannerOptions {
                    inflation_radius: w.robot_radius,
                    goal_tolerance: w.goal_tolerance,
                    ..options.planner.clone()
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
        Report::World { out, task, tasks } => {
            std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
            for name in tasks {
                let w = task_map(pkg, task, name)?;
                let f = out.join(format!("{name}.world_2d.json"));
                let text = serde_json::to_string_pretty(&w)?;
                std::fs::write(&f, text).with_context(|| format!("writing {}", f.display()))?;
                println!("wrote {} ({} obstacles)", f.display(), w.obstacles.len());
                // The map with its lower-bound path, like the paper's
                // world figures (Figs. 5, 8, 11, 12).
                let opts = PlannerOptions {
                    inflation_radius: w.robot_radius,
                    goal_tolerance: w.goal_tolerance,
                    ..options.planner.clone()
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
                    options.figures.size,
                )?;
                println!("wrote {}", png.display());
            }
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
        let all = std::iter::once("pd_report").chain(args.iter().copied()).map(OsString::from);
        Cli::try_parse_from(without_ros_arguments(all))
    }

    #[test]
    fn command_and_usage_block_agree() {
        pro_dueling::cli_doc::check::<Cli>(include_str!("pd_report.rs"));
    }

    #[test]
    fn a_broken_options_file_is_named_but_never_quoted() {
        let dir = std::env::temp_dir().join(format!("pd_report_options_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("o.yaml");
        std::fs::write(&f, "planner: \"root:hunter2:19000\"\n").unwrap();
        let e = format!("{:#}", report_options(Some(&f)).unwrap_err());
        assert!(e.contains(&f.display().to_string()) && !e.contains("hunter2"), "{e}");
        std::fs::write(&f, "convergance: {}\n").unwrap();
        let e = format!("{:#}", report_options(Some(&f)).unwrap_err());
        // A misspelt key is a name: kept, so the user sees what to fix.
        assert!(e.contains("convergance"), "{e}");
        assert!(report_options(Some(&dir.join("missing.yaml"))).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn compare_launch_arguments_parse() {
        // launch/compare.launch, with what roslaunch appends.
        let cli = parse(&[
            "compare", "--wait", "--package", "/pkg", "--out", "/d/compare", "/d/pro_dueling_seed1", "/d/dqn_seed1",
            "__name:=compare", "__log:=/tmp/compare.log",
        ])
        .expect("parses");
        assert_eq!(cli.package, PathBuf::from("/pkg"));
        let Report::Compare { out, wait, runs } = cli.command else { panic!("not compare") };
        assert_eq!(out, PathBuf::from("/d/compare"));
        assert!(wait.wait);
        assert_eq!(runs.runs, [PathBuf::from("/d/pro_dueling_seed1"), PathBuf::from("/d/dqn_seed1")]);
    }

    #[test]
    fn script_invocations_parse() {
        // scripts/main.sh, scripts/experiment.sh, scripts/ablation.sh, README.
        for args in [
            &["brief", "runs/r"][..],
            &["table", "--out", "results.md", "a", "b"],
            &["ablation", "--out", "ablation.md", "base=/x/base", "eps=0.01=/x/eps"],
            &["bound", "discrete", "u_shape"],
            &["world", "--out", "maps", "--robot-radius", "0.2", "mixed1"],
            &["summary", "--options", "o.yaml", "runs/r"],
        ] {
            parse(args).unwrap_or_else(|e| panic!("{args:?}: {e}"));
        }
        let Report::Ablation { variants, .. } = parse(&["ablation", "eps=0.01=/x"]).unwrap().command else { panic!() };
        assert_eq!(variants, [("eps".to_string(), PathBuf::from("0.01=/x"))]);
        assert_eq!(parse(&["bound", "t"]).unwrap().package, PathBuf::from("."));
    }

    #[test]
    fn misplaced_unknown_and_missing_arguments_are_errors() {
        for args in [
            &["summary", "--wait", "r"][..],
            &["brief", "--out", "f", "r"],
            &["table", "--outt", "f", "r"],
            &["plot"],
            &["compare", "r"],
            &["ablation", "no_label"],
            &["bound", "--robot-radius", "wide", "t"],
            &["report", "r"],
        ] {
            assert!(parse(args).is_err(), "{args:?} parsed");
        }
    }
}
