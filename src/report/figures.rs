//! Turns loaded runs into the paper's figures (one set per world).

use super::error::ReportError;
use super::metrics::{rolling_success, MeanSd};
use super::paper::{algorithm_label, algorithm_order, paper_steps, world_order};
use super::plot::{
    plot_bars, plot_curves, plot_paths, Bar, BarGroup, BarSeries, CurvePlot, CurveSet, LabeledPath,
};
use super::options::{FigureOptions, ReportOptions};
use super::run_data::LoadedRun;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Runs of one algorithm in one world.
pub type AlgorithmRuns<'a> = (String, Vec<&'a LoadedRun>);
/// A world name and its runs by algorithm.
pub type WorldRuns<'a> = (String, Vec<AlgorithmRuns<'a>>);

type Sorted<'a> = BTreeMap<(usize, String), BTreeMap<(usize, String), Vec<&'a LoadedRun>>>;

/// Runs grouped by world (paper order first), each group by algorithm.
pub fn group_by_world<'a>(runs: &[&'a LoadedRun]) -> Vec<WorldRuns<'a>> {
    let mut worlds: Sorted<'a> = BTreeMap::new();
    for r in runs {
        worlds
            .entry(world_order(&r.summary.meta.world))
            .or_default()
            .entry(algorithm_order(&r.summary.meta.algorithm))
            .or_default()
            .push(*r);
    }
    worlds
        .into_iter()
        .map(|((_, w), algs)| (w, algs.into_iter().map(|((_, a), v)| (a, v)).collect()))
        .collect()
}

fn file_name(kind: &str, world: &str) -> String {
    if world.is_empty() {
        format!("{kind}.png")
    } else {
        format!("{kind}_{world}.png")
    }
}

fn seed_text(r: &LoadedRun) -> String {
    r.summary
        .meta
        .seed
        .map(|s| format!(" seed {s}"))
        .unwrap_or_default()
}

/// Draws, for every world among `runs`: `reward_WORLD.png` (return per
/// episode, mean over seeds, band, moving average), `success_WORLD.png`
/// (rolling success rate) and `paths_WORLD.png` (greedy paths over the map
/// with the lower-bound path); with `steps_plot`, also `steps.png` (greedy
/// steps per world beside the paper's). Returns the files written; figures
/// without data are skipped.
pub fn write_figures(
    runs: &[&LoadedRun],
    out_dir: &Path,
    report: &ReportOptions,
    steps_plot: bool,
) -> Result<Vec<PathBuf>, ReportError> {
    let opts = &report.figures;
    let conv = report.convergence;
    std::fs::create_dir_all(out_dir).map_err(|e| ReportError::io(out_dir, e))?;
    let mut written = Vec::new();
    let groups = group_by_world(runs);
    for (world, algs) in &groups {
        let wname = if world.is_empty() {
            "unnamed world".to_string()
        } else {
            world.clone()
        };
        let returns: Vec<CurveSet> = algs
            .iter()
            .map(|(a, rs)| CurveSet {
                label: algorithm_label(a),
                runs: rs
                    .iter()
                    .map(|r| r.episodes.iter().map(|e| e.episode_return).collect())
                    .collect(),
                color: algorithm_order(a).0,
            })
            .filter(|s| s.runs.iter().any(|r| !r.is_empty()))
            .collect();
        if !returns.is_empty() {
            let first = algs
                .iter()
                .flat_map(|(_, rs)| rs.iter())
                .filter_map(|r| r.episodes.first().map(|e| e.episode))
                .min()
                .unwrap_or(1);
            let p = out_dir.join(file_name("reward", world));
            plot_curves(
                &p,
                &returns,
                &CurvePlot {
                    title: format!("Average reward per episode, {wname}"),
                    y_label: "episode return (sum of rewards)".into(),
                    moving_average: opts.moving_average,
                    first_episode: first,
                    ..CurvePlot::default()
                },
                opts.size,
            )?;
            written.push(p);
            let success: Vec<CurveSet> = algs
                .iter()
                .map(|(a, rs)| CurveSet {
                    label: algorithm_label(a),
                    runs: rs
                        .iter()
                        .map(|r| {
                            let s: Vec<bool> =
                                r.episodes.iter().map(|e| e.outcome.is_success()).collect();
                            rolling_success(&s, conv.window)
                        })
                        .collect(),
                    color: algorithm_order(a).0,
                })
                .filter(|s| s.runs.iter().any(|r| !r.is_empty()))
                .collect();
            let p = out_dir.join(file_name("success", world));
            plot_curves(
                &p,
                &success,
                &CurvePlot {
                    title: format!(
                        "Success rate over the last {} episodes, {wname}",
                        conv.window
                    ),
                    y_label: "success rate".into(),
                    moving_average: 1,
                    y_range: Some((0.0, 1.02)),
                    reference: Some((
                        conv.fraction,
                        format!("{:.0} %: convergence threshold", conv.fraction * 100.0),
                    )),
                    first_episode: first,
                    ..CurvePlot::default()
                },
                opts.size,
            )?;
            written.push(p);
        }
        let all: Vec<&LoadedRun> = algs.iter().flat_map(|(_, rs)| rs.iter().copied()).collect();
        if let Some(map_run) = all.iter().find(|r| r.world.is_some()) {
            let map = map_run.world.as_ref().cloned().unwrap_or_default();
            let paths: Vec<LabeledPath> = all
                .iter()
                .filter_map(|r| {
                    let e = r.eval.as_ref()?;
                    let g = r.summary.greedy.as_ref()?;
                    let end = match e.outcome {
                        Some(o) if !o.is_success() => format!(" ({o})"),
                        _ => String::new(),
                    };
                    Some(LabeledPath {
                        label: format!(
                            "{}{}: {} steps, {:.2} m{end}",
                            algorithm_label(&r.summary.meta.algorithm),
                            seed_text(r),
                            g.steps,
                            g.metres
                        ),
                        points: e.points(),
                        color: algorithm_order(&r.summary.meta.algorithm).0,
                    })
                })
                .collect();
            let shortest = map_run.bound.as_ref().map(|b| {
                (
                    b.drawable_path(),
                    format!(
                        "shortest collision-free: {:.2} m, >= {} steps",
                        b.lower_m, b.min_steps
                    ),
                )
            });
            let p = out_dir.join(file_name("paths", world));
            plot_paths(
                &p,
                &map,
                &paths,
                shortest,
                &format!("Greedy paths, {wname}"),
                opts.size,
            )?;
            written.push(p);
        }
    }
    if steps_plot {
        if let Some(p) = steps_figure(&groups, out_dir, opts)? {
            written.push(p);
        }
    }
    Ok(written)
}

/// Fig. 16: greedy steps per world, ours (mean +- sd over the seeds whose
/// greedy path reached the goal) beside the paper's, lower bound dashed.
fn steps_figure(
    groups: &[WorldRuns<'_>],
    out_dir: &Path,
    opts: &FigureOptions,
) -> Result<Option<PathBuf>, ReportError> {
    let mut algorithms: Vec<String> = groups
        .iter()
        .flat_map(|(_, algs)| algs.iter().map(|(a, _)| a.clone()))
        .collect();
    algorithms.sort_by_key(|a| algorithm_order(a));
    algorithms.dedup();
    let paper_algs: Vec<&str> = ["pro_dueling", "dqn"]
        .into_iter()
        .filter(|a| groups.iter().any(|(w, _)| paper_steps(w, a).is_some()))
        .collect();
    let mut series: Vec<BarSeries> = algorithms
        .iter()
        .map(|a| BarSeries {
            label: format!("{} (ours)", algorithm_label(a)),
            color: algorithm_order(a).0,
            light: false,
        })
        .collect();
    series.extend(paper_algs.iter().map(|a| BarSeries {
        label: format!("{} (paper)", algorithm_label(a)),
        color: algorithm_order(a).0,
        light: true,
    }));
    let mut bar_groups = Vec::new();
    for (world, algs) in groups {
        let mut bars: Vec<Option<Bar>> = algorithms
            .iter()
            .map(|a| {
                let steps: Vec<f64> = algs
                    .iter()
                    .filter(|(x, _)| x == a)
                    .flat_map(|(_, rs)| rs.iter())
                    .filter_map(|r| r.summary.greedy.as_ref())
                    .filter(|g| g.reached_goal())
                    .map(|g| g.steps as f64)
                    .collect();
                MeanSd::of(&steps).map(|m| Bar {
                    value: m.mean,
                    sd: m.sd,
                })
            })
            .collect();
        bars.extend(paper_algs.iter().map(|a| {
            paper_steps(world, a).map(|v| Bar {
                value: v as f64,
                sd: None,
            })
        }));
        let reference = algs
            .iter()
            .flat_map(|(_, rs)| rs.iter())
            .find_map(|r| r.summary.shortest_path.as_ref())
            .map(|b| b.min_steps as f64);
        if bars.iter().any(Option::is_some) {
            bar_groups.push(BarGroup {
                label: if world.is_empty() {
                    "unnamed".into()
                } else {
                    world.clone()
                },
                bars,
                reference,
            });
        }
    }
    if bar_groups.is_empty() {
        return Ok(None);
    }
    let p = out_dir.join("steps.png");
    plot_bars(
        &p,
        &series,
        &bar_groups,
        "Greedy path steps per world",
        "control steps to the goal",
        "lower bound (shortest collision-free path)",
        opts.size,
    )?;
    Ok(Some(p))
}
