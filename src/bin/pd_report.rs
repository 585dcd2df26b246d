//! `pd_report`: summaries, figures and tables from run directories.
//!
//! ```text
//! pd_report summary RUN_DIR...              (re)write RUN/summary.json
//! pd_report plot RUN_DIR...                 summary + RUN/plots/*.png per run
//! pd_report compare --out DIR RUN_DIR...    figures across runs (per world:
//!                                           reward, success, paths; steps.png)
//!                                           and DIR/table.md
//! pd_report table [--out FILE] RUN_DIR...   Markdown tables (stdout or FILE)
//! pd_report bound WORLD_2D_JSON             shortest-path lower bound
//! common option: --options FILE.yaml        report::ReportOptions
//! ```

use anyhow::{bail, Context, Result};
use pro_dueling::report::{
    finish_run, markdown_tables, shortest_path, steps_table, write_figures, LoadedRun,
    PlannerOptions, ReportOptions, WorldMap2d,
};
use std::path::PathBuf;

const USAGE: &str = "usage: pd_report summary|plot|compare|table|bound [--options FILE.yaml] [--out PATH] ARGS...
  summary RUN_DIR...             (re)write RUN/summary.json
  plot RUN_DIR...                summary.json and RUN/plots/*.png for each run
  compare --out DIR RUN_DIR...   comparison figures and DIR/table.md across runs
  table [--out FILE] RUN_DIR...  Markdown tables across runs
  bound WORLD_2D_JSON            shortest collision-free path (lower bound)";

struct Args {
    command: String,
    options: ReportOptions,
    out: Option<PathBuf>,
    paths: Vec<PathBuf>,
}

fn parse() -> Result<Args> {
    let mut it = std::env::args().skip(1);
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
    while let Some(a) = it.next() {
        match a.as_str() {
            "--options" => {
                let f = it.next().context("--options needs a file")?;
                let text = std::fs::read_to_string(&f).with_context(|| format!("reading {f}"))?;
                options = serde_yaml_ng::from_str(&text).with_context(|| format!("parsing {f}"))?;
            }
            "--out" => out = Some(PathBuf::from(it.next().context("--out needs a path")?)),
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
    })
}

fn load_all(args: &Args) -> Result<Vec<LoadedRun>> {
    args.paths
        .iter()
        .map(|p| LoadedRun::load(p, &args.options).with_context(|| format!("loading run {}", p.display())))
        .collect()
}

fn one_line(r: &LoadedRun) -> String {
    let s = &r.summary;
    let pct = |x: Option<f64>| x.map(|v| format!("{:.0} %", v * 100.0)).unwrap_or_else(|| "-".into());
    let greedy = s
        .greedy
        .as_ref()
        .map(|g| format!("{} steps {:.2} m ({})", g.steps, g.metres, g.outcome.map(|o| o.as_str()).unwrap_or("?")))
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
    let args = parse()?;
    match args.command.as_str() {
        "summary" => {
            for r in load_all(&args)? {
                r.write_summary()?;
                println!("{}", one_line(&r));
            }
        }
        "plot" => {
            for p in &args.paths {
                let (r, pngs) = finish_run(p, &args.options).with_context(|| format!("run {}", p.display()))?;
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
            for f in write_figures(&refs, &out, &args.options.figures, true)? {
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
                Some(f) => std::fs::write(f, table).with_context(|| format!("writing {}", f.display()))?,
                None => print!("{table}"),
            }
        }
        "bound" => {
            for p in &args.paths {
                let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
                let w: WorldMap2d =
                    serde_json::from_str(&text).with_context(|| format!("parsing {}", p.display()))?;
                let opts = PlannerOptions {
                    inflation_radius: w.robot_radius,
                    goal_tolerance: w.goal_tolerance,
                    ..args.options.planner.clone()
                };
                let sp = shortest_path(&w.obstacles, [w.start.x, w.start.y], w.goal, &opts)
                    .with_context(|| format!("planning in {}", p.display()))?;
                println!(
                    "{}: lower bound {:.4} m, collision-free path {} m, at least {} steps (robot radius {} m, goal tolerance {} m, {}-gons)",
                    p.display(),
                    sp.lower_m,
                    sp.upper_m.map(|u| format!("{u:.4}")).unwrap_or_else(|| "none".into()),
                    sp.min_steps,
                    opts.inflation_radius,
                    opts.goal_tolerance,
                    opts.circle_segments
                );
                let pts: Vec<String> = sp.drawable_path().iter().map(|q| format!("({:.3}, {:.3})", q[0], q[1])).collect();
                println!("  waypoints: {}", pts.join(" "));
            }
        }
        other => bail!("unknown command '{other}'\n{USAGE}"),
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("pd_report: {e:#}");
        std::process::exit(1);
    }
}
