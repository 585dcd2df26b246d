//! The comparison tables for the README: one Markdown table per world,
//! mean +- sample sd over seeds, next to the paper's numbers and the lower
//! bound, plus a steps-per-world table (Fig. 16 as numbers).

use super::metrics::{bootstrap_mean_ci, MeanSd};
use super::paper::{
    algorithm_label, algorithm_order, paper_steps, paper_world, world_order,
};
use super::summary::RunSummary;
use std::collections::BTreeMap;
use std::fmt::Write;

type Groups<'a> = BTreeMap<(usize, String), BTreeMap<(usize, String), Vec<&'a RunSummary>>>;

fn group(summaries: &[RunSummary]) -> Groups<'_> {
    let mut g: Groups = BTreeMap::new();
    for s in summaries {
        g.entry(world_order(&s.meta.world))
            .or_default()
            .entry(algorithm_order(&s.meta.algorithm))
            .or_default()
            .push(s);
    }
    g
}

fn cell(values: &[f64], decimals: usize) -> String {
    MeanSd::of(values)
        .map(|m| m.format(decimals))
        .unwrap_or_else(|| "–".into())
}

/// Seed of the bootstrap resampling, fixed so that a table is the same
/// every time it is made.
const BOOTSTRAP_SEED: u64 = 2024;
const BOOTSTRAP_RESAMPLES: usize = 10_000;

/// `" [lo, hi]"`: the 95 % percentile-bootstrap interval of the mean
/// (empty for fewer than 2 values).
fn ci(values: &[f64], decimals: usize) -> String {
    match bootstrap_mean_ci(values, 0.95, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED) {
        Some((lo, hi)) => format!(" [{lo:.decimals$}, {hi:.decimals$}]"),
        None => String::new(),
    }
}

/// `"m ± s [lo, hi]"`: [`cell`] with [`ci`].
fn cell_ci(values: &[f64], decimals: usize) -> String {
    format!("{}{}", cell(values, decimals), ci(values, decimals))
}

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map(|x| x.to_string()).unwrap_or_else(|| "–".into())
}

/// Markdown for every world among `summaries`.
pub fn markdown_tables(summaries: &[RunSummary]) -> String {
    let mut out = String::new();
    let groups = group(summaries);
    for ((_, world), algs) in &groups {
        let title = if world.is_empty() {
            "(unnamed world)"
        } else {
            world.as_str()
        };
        let _ = writeln!(out, "### {title}\n");
        let _ = writeln!(
            out,
            "| algorithm | seeds | converged | convergence episode [95 % CI] | success, last 50 [95 % CI] | worst seed | lowest 50-episode window after convergence | greedy reached goal | greedy steps | paper steps | steps / lower bound | greedy metres | turning (rad/m) | wall time (s) | env steps/s |"
        );
        let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for ((_, alg), runs) in algs {
            let n = runs.len();
            let conv: Vec<f64> = runs
                .iter()
                .filter_map(|r| r.convergence_episode)
                .map(f64::from)
                .collect();
            let succ: Vec<f64> = runs
                .iter()
                .filter_map(|r| r.success_rate_last_50)
                .map(|x| 100.0 * x)
                .collect();
            let reached: Vec<_> = runs
                .iter()
                .filter_map(|r| r.greedy.as_ref())
                .filter(|g| g.reached_goal())
                .collect();
            let evaluated = runs.iter().filter(|r| r.greedy.is_some()).count();
            let steps: Vec<f64> = reached.iter().map(|g| g.steps as f64).collect();
            let metres: Vec<f64> = reached.iter().map(|g| g.metres).collect();
            let turning: Vec<f64> = reached.iter().map(|g| g.turning_per_metre).collect();
            let wall: Vec<f64> = runs.iter().map(|r| r.wall_time_s).collect();
            let sps: Vec<f64> = runs.iter().filter_map(|r| r.env_steps_per_s).collect();
            let succ_cell = if succ.is_empty() {
                "–".into()
            } else {
                format!("{} %{}", cell(&succ, 0), ci(&succ, 0))
            };
            let worst = succ.iter().copied().reduce(f64::min).map(|w| format!("{w:.0} %")).unwrap_or_else(|| "–".into());
            // Over the seeds that converged; the worst of them.
            let lowest = runs
                .iter()
                .filter_map(|r| r.lowest_window_after_convergence)
                .reduce(f64::min)
                .map(|w| format!("{:.0} %", 100.0 * w))
                .unwrap_or_else(|| "–".into());
            let min_steps = runs.iter().find_map(|r| r.shortest_path.as_ref()).map(|b| b.min_steps);
            let ratio = match (MeanSd::of(&steps), min_steps) {
                (Some(m), Some(b)) if b > 0 => format!("{:.2}", m.mean / b as f64),
                _ => "–".into(),
            };
            let _ = writeln!(
                out,
                "| {} | {n} | {}/{n} | {} | {} | {worst} | {lowest} | {}/{evaluated} | {} | {} | {ratio} | {} | {} | {} | {} |",
                algorithm_label(alg),
                conv.len(),
                cell_ci(&conv, 0),
                succ_cell,
                reached.len(),
                cell(&steps, 0),
                opt(paper_steps(world, alg)),
                cell(&metres, 2),
                cell(&turning, 2),
                cell(&wall, 1),
                cell(&sps, 0),
            );
        }
        let all: Vec<&RunSummary> = algs.values().flatten().copied().collect();
        let bounds: Vec<_> = all
            .iter()
            .filter_map(|r| r.shortest_path.as_ref())
            .collect();
        out.push('\n');
        if let Some(b) = bounds.first() {
            let same = bounds.iter().all(|x| x.lower_m == b.lower_m);
            let _ = writeln!(
                out,
                "Shortest collision-free path (lower bound, robot radius {} m, goal tolerance {} m): {:.3} m (a collision-free path of {} m exists) = at least {} control steps at 0.03 m per step{}.",
                b.inflation_radius,
                b.goal_tolerance,
                b.lower_m,
                opt(b.upper_m.map(|u| format!("{u:.3}"))),
                b.min_steps,
                if same { "" } else { " (runs disagree: their world files differ)" }
            );
            // A greedy path shorter than the bound cannot have been driven
            // in this world: the map and the simulated world disagree.
            let below: Vec<String> = all
                .iter()
                .filter(|r| {
                    let (Some(g), Some(b)) = (r.greedy.as_ref(), r.shortest_path.as_ref()) else {
                        return false;
                    };
                    g.reached_goal() && g.metres < b.lower_m - b.goal_tolerance - 1e-6
                })
                .map(|r| {
                    let seed = r
                        .meta
                        .seed
                        .map(|s| format!(" seed {s}"))
                        .unwrap_or_default();
                    format!("{}{seed}", r.meta.algorithm)
                })
                .collect();
            if !below.is_empty() {
                let _ = writeln!(
                    out,
                    "\n**Check:** greedy paths shorter than the lower bound ({}): world_2d.json does not match the simulated world.",
                    below.join(", ")
                );
            }
        } else if let Some(e) = all.iter().find_map(|r| r.shortest_path_error.as_ref()) {
            let _ = writeln!(out, "Lower bound not available: {e}.");
        }
        if let Some(p) = paper_world(world) {
            let mut bits = Vec::new();
            if let Some(c) = p.pro_dueling_converges_after {
                bits.push(format!("Pro-Dueling \"tends to converge\" after about episode {c} (read off its reward curve, no definition given)"));
            }
            if p.episodes > 0 {
                bits.push(format!("{} training episodes", p.episodes));
            }
            bits.push("one run per algorithm, no spread reported".into());
            let _ = writeln!(out, "\nPaper: {}.", bits.join("; "));
        }
        let _ = writeln!(
            out,
            "\nConvergence: first episode from which >= {:.0} % of the next {} succeed, mean over the seeds that converged. Success: mean ± sd over the seeds, with the 95 % percentile-bootstrap interval of the mean in brackets; worst seed: the lowest; lowest window: the fewest successes in any 50 consecutive episodes from a seed's convergence on, worst seed. Greedy steps, metres and turning: mean ± sd over the seeds whose greedy path reached the goal; steps / lower bound: their mean over the bound's control steps.\n",
            all.first().map(|r| r.convergence.fraction * 100.0).unwrap_or(90.0),
            all.first().map(|r| r.convergence.window).unwrap_or(20),
        );
    }
    out
}

/// Fig. 16 as a table: greedy steps per world and algorithm, ours beside
/// the paper's, with the lower bound.
pub fn steps_table(summaries: &[RunSummary]) -> String {
    let groups = group(summaries);
    let mut algs: Vec<String> = groups
        .values()
        .flat_map(|a| a.keys().map(|(_, n)| n.clone()))
        .collect();
    algs.sort_by_key(|a| algorithm_order(a));
    algs.dedup();
    let mut out = String::from("| world |");
    for a in &algs {
        let _ = write!(
            out,
            " {} (ours) | {} (paper) |",
            algorithm_label(a),
            algorithm_label(a)
        );
    }
    out.push_str(" lower bound |\n|---|");
    for _ in &algs {
        out.push_str("---|---|");
    }
    out.push_str("---|\n");
    for ((_, world), by_alg) in &groups {
        let _ = write!(
            out,
            "| {} |",
            if world.is_empty() { "(unnamed)" } else { world }
        );
        for a in &algs {
            let steps: Vec<f64> = by_alg
                .iter()
                .filter(|((_, x), _)| x == a)
                .flat_map(|(_, rs)| rs.iter())
                .filter_map(|r| r.greedy.as_ref())
                .filter(|g| g.reached_goal())
                .map(|g| g.steps as f64)
                .collect();
            let _ = write!(
                out,
                " {} | {} |",
                cell(&steps, 0),
                opt(paper_steps(world, a))
            );
        }
        let lb = by_alg
            .values()
            .flatten()
            .find_map(|r| r.shortest_path.as_ref())
            .map(|b| b.min_steps);
        let _ = writeln!(out, " {} |", opt(lb));
    }
    out
}

/// One row of an ablation table: a label and the runs of that variant.
pub struct AblationRow<'a> {
    pub label: String,
    pub runs: Vec<&'a RunSummary>,
}

/// The ablation table: one row per variant, one column per world, each cell
/// the success over the last 50 training episodes (mean ± sd over the
/// seeds), the worst seed, and how many seeds converged.
pub fn ablation_table(rows: &[AblationRow<'_>]) -> String {
    let mut worlds: Vec<(usize, String)> = rows
        .iter()
        .flat_map(|r| r.runs.iter().map(|s| world_order(&s.meta.world)))
        .collect();
    worlds.sort();
    worlds.dedup();
    let mut out = String::from("| variant | seeds |");
    for (_, w) in &worlds {
        let _ = write!(out, " {w} |");
    }
    out.push_str("\n|---|---|");
    for _ in &worlds {
        out.push_str("---|");
    }
    out.push('\n');
    for row in rows {
        let mut seeds: Vec<u64> = row.runs.iter().filter_map(|r| r.meta.seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        let _ = write!(out, "| {} | {} |", row.label, seeds.len());
        for (_, w) in &worlds {
            let runs: Vec<&&RunSummary> = row.runs.iter().filter(|r| &r.meta.world == w).collect();
            let succ: Vec<f64> = runs.iter().filter_map(|r| r.success_rate_last_50).map(|x| 100.0 * x).collect();
            if succ.is_empty() {
                out.push_str(" – |");
                continue;
            }
            let worst = succ.iter().copied().fold(f64::INFINITY, f64::min);
            let conv = runs.iter().filter(|r| r.convergence_episode.is_some()).count();
            let _ = write!(out, " {} % (worst {worst:.0} %, {conv}/{} conv.) |", cell(&succ, 0), runs.len());
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::summary::{BoundSummary, GreedySummary, RunMeta};
    use crate::rl::Outcome;

    fn run(
        world: &str,
        alg: &str,
        seed: u64,
        conv: Option<u32>,
        steps: usize,
        goal: bool,
    ) -> RunSummary {
        RunSummary {
            meta: RunMeta {
                world: world.into(),
                algorithm: alg.into(),
                seed: Some(seed),
            },
            episodes: 200,
            success_rate_last_50: Some(0.8 + 0.1 * seed as f64),
            convergence_episode: conv,
            greedy: Some(GreedySummary {
                outcome: Some(if goal {
                    Outcome::Goal
                } else {
                    Outcome::Collision
                }),
                steps,
                metres: steps as f64 * 0.03,
                total_turning_rad: 1.0,
                turning_per_metre: 0.5,
            }),
            shortest_path: Some(BoundSummary {
                lower_m: 6.0,
                upper_m: Some(6.004),
                min_steps: 194,
                inflation_radius: 0.105,
                goal_tolerance: 0.18,
            }),
            wall_time_s: 10.0 * seed as f64,
            env_steps: 1000,
            env_steps_per_s: Some(1000.0),
            ..RunSummary::default()
        }
    }

    #[test]
    fn tables_by_hand() {
        let s = vec![
            run("discrete", "dqn", 1, None, 300, true),
            run("discrete", "pro_dueling", 1, Some(100), 230, true),
            run("discrete", "pro_dueling", 2, Some(120), 250, true),
            run("discrete", "pro_dueling", 0, Some(110), 999, false),
        ];
        let t = markdown_tables(&s);
        // Pro-Dueling row first: 3 seeds, all converged, mean 110 sd 10;
        // success (80, 90, 100) % -> 90 ± 10; 2 of 3 greedy reached the goal
        // with 230 and 250 steps -> 240 ± 14 (sd = 14.14)
        let pd = t
            .lines()
            .find(|l| l.starts_with("| Pro-Dueling DQN"))
            .unwrap();
        assert!(
            pd.contains("| 3 | 3/3 | 110 ± 10 [100, 120] | 90 ± 10 % [80, 100] | 80 % | – | 2/3 | 240 ± 14 | 235 | 1.24 |"),
            "{pd}"
        );
        let dqn = t.lines().find(|l| l.starts_with("| DQN")).unwrap();
        assert!(
            dqn.contains("| 1 | 0/1 | – | 90 % | 90 % | – | 1/1 | 300 | 283 | 1.55 |"),
            "{dqn}"
        );
        assert!(t.find("| Pro-Dueling DQN").unwrap() < t.find("| DQN").unwrap());
        assert!(
            t.contains("6.000 m") && t.contains("at least 194 control steps"),
            "{t}"
        );
        assert!(t.contains("after about episode 100"));
        assert!(!t.contains("**Check:**"));
        // 150 steps = 4.5 m < 6.0 - 0.18 m: flagged
        let mut bad = s.clone();
        bad.push(run("discrete", "dqn", 2, None, 150, true));
        assert!(markdown_tables(&bad)
            .contains("**Check:** greedy paths shorter than the lower bound (dqn seed 2)"));
        let ab = ablation_table(&[
            AblationRow { label: "all".into(), runs: s.iter().collect() },
            AblationRow { label: "dqn only".into(), runs: s.iter().filter(|r| r.meta.algorithm == "dqn").collect() },
        ]);
        assert!(ab.starts_with("| variant | seeds | discrete |\n|---|---|---|\n"), "{ab}");
        // seeds 0, 1, 1, 2 -> 3 distinct; success 80, 90, 100, 90 (seed 0 is 80 %)
        assert!(ab.contains("| all | 3 | 90 ± 8 % (worst 80 %, 3/4 conv.) |"), "{ab}");
        assert!(ab.contains("| dqn only | 1 | 90 % (worst 90 %, 0/1 conv.) |"), "{ab}");
        let st = steps_table(&s);
        assert!(
            st.contains("| discrete | 240 ± 14 | 235 | 300 | 283 | 194 |"),
            "{st}"
        );
    }
}
