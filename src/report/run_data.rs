//! A run directory read back whole: the input of figures, tables and
//! [`finish_run`](super::finish_run).

use super::episode::EpisodeRow;
use super::error::ReportError;
use super::options::ReportOptions;
use super::path_record::PathRecord;
use super::run_dir::{write_json, RunFiles};
use super::shortest_path::{shortest_path, PlannerOptions, ShortestPath};
use super::summary::{RunMeta, RunSummary};
use super::world_map::WorldMap2d;
use std::path::{Path, PathBuf};

/// One run directory, loaded and summarised.
#[derive(Debug, Clone)]
pub struct LoadedRun {
    pub root: PathBuf,
    pub summary: RunSummary,
    pub episodes: Vec<EpisodeRow>,
    pub eval: Option<PathRecord>,
    pub world: Option<WorldMap2d>,
    /// The lower bound planned over `world`, when it could be.
    pub bound: Option<ShortestPath>,
}

impl LoadedRun {
    /// Reads `root` and computes its summary. Meta (world, algorithm, seed)
    /// comes from `config.yaml`, overridden by `world_2d.json`'s name, then
    /// by the non-empty fields of an existing `summary.json` (the trainer
    /// knows best). Missing optional files leave their fields empty; a
    /// failed plan is noted in `shortest_path_error`.
    pub fn load(root: impl AsRef<Path>, opts: &ReportOptions) -> Result<Self, ReportError> {
        let files = RunFiles::new(root.as_ref());
        let episodes = files.episodes()?;
        let mut meta = match files.config() {
            Ok(cfg) => RunMeta::from_config(&cfg),
            // No config.yaml: meta may still come from the other files.
            Err(ReportError::Io { .. }) => RunMeta::default(),
            Err(e) => return Err(e),
        };
        let eval = files.eval_path()?;
        let world = files.world()?;
        let mut bound_err = None;
        let bound = match &world {
            Some(w) => {
                if !w.name.is_empty() {
                    meta.world = w.name.clone();
                }
                let popts = PlannerOptions {
                    inflation_radius: w.robot_radius,
                    goal_tolerance: w.goal_tolerance,
                    ..opts.planner.clone()
                };
                match shortest_path(&w.obstacles, [w.start.x, w.start.y], w.goal, &popts) {
                    Ok(s) => Some(s),
                    Err(e) => {
                        bound_err = Some(e.to_string());
                        None
                    }
                }
            }
            None => {
                bound_err = Some("no world_2d.json in the run directory".into());
                None
            }
        };
        if let Some(old) = files.summary()? {
            if !old.meta.world.is_empty() {
                meta.world = old.meta.world;
            }
            if !old.meta.algorithm.is_empty() {
                meta.algorithm = old.meta.algorithm;
            }
            if old.meta.seed.is_some() {
                meta.seed = old.meta.seed;
            }
        }
        let mut summary = RunSummary::compute(
            meta,
            &episodes,
            opts.convergence,
            eval.as_ref(),
            bound.as_ref(),
        );
        summary.shortest_path_error = bound_err;
        Ok(Self {
            root: root.as_ref().to_path_buf(),
            summary,
            episodes,
            eval,
            world,
            bound,
        })
    }

    /// Writes `summary.json` into the run directory.
    pub fn write_summary(&self) -> Result<(), ReportError> {
        write_json(&RunFiles::new(&self.root).summary_json(), &self.summary)
    }
}

#[cfg(test)]
mod tests {
    // The whole pipeline: load, finish_run, figures.
    use super::*;
    use crate::report::{finish_run, write_figures};
    use crate::model::Pose2;
    use crate::report::run_dir::{test_dir, RunDir};
    use crate::report::world_map::Obstacle2d;
    use crate::rl::Outcome;

    /// A small finished run written through the public API.
    fn make_run(root: &Path, algorithm: &str, seed: u64, detour: f64) {
        let cfg =
            serde_json::json!({"algorithm": algorithm, "seed": seed, "task": {"world": "tiny"}});
        let mut run = RunDir::create(root, &cfg).unwrap();
        for e in 1..=60u32 {
            let outcome = if e > 25 || e % 4 == 0 {
                Outcome::Goal
            } else {
                Outcome::Collision
            };
            run.append_episode(EpisodeRow {
                episode: e,
                steps: 120,
                episode_return: if outcome.is_success() { 100.0 } else { -100.0 } + seed as f64,
                outcome,
                epsilon: 0.9f64.powi(e as i32),
                mean_loss: Some(0.5 / e as f64),
                wall_time_s: 0.1,
                env_steps_per_s: 1200.0,
                success_rate_rolling: 0.0,
            })
            .unwrap();
        }
        run.write_world(&WorldMap2d {
            name: "tiny".into(),
            obstacles: vec![Obstacle2d::Circle {
                center: [0.0, 0.0],
                radius: 0.3,
            }],
            start: Pose2::new(-1.5, 0.0, 0.0),
            goal: [1.5, 0.0],
            goal_tolerance: 0.1,
            robot_radius: 0.1,
            bounds: Some([-2.0, 2.0, -1.0, 1.0]),
        })
        .unwrap();
        // round the obstacle on an arc of radius `detour`, 0.03 m steps
        let n = (std::f64::consts::PI * detour / 0.03).ceil() as usize;
        let poses = (0..=n)
            .map(|k| {
                let a = std::f64::consts::PI * (1.0 - k as f64 / n as f64);
                Pose2::new(1.5 * a.cos(), detour * a.sin(), 0.0)
            })
            .collect();
        run.write_eval_path(&PathRecord {
            poses,
            outcome: Some(Outcome::Goal),
        })
        .unwrap();
    }

    #[test]
    fn finish_run_writes_summary_and_figures() {
        let dir = test_dir("finish_run");
        let a = dir.join("pd");
        make_run(&a, "pro_dueling", 1, 0.6);
        let (run, pngs) = finish_run(&a, &ReportOptions::default()).unwrap();
        let names: Vec<String> = pngs
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            ["reward_tiny.png", "success_tiny.png", "paths_tiny.png"]
        );
        assert!(pngs
            .iter()
            .all(|p| p.starts_with(a.join("plots")) && p.exists()));
        let s = RunFiles::new(a.clone()).summary().unwrap().unwrap();
        assert_eq!(s.meta, run.summary.meta);
        assert_eq!(s.greedy, run.summary.greedy);
        assert_eq!(s.meta.world, "tiny");
        assert_eq!(s.meta.algorithm, "pro_dueling");
        assert_eq!(s.meta.seed, Some(1));
        assert_eq!(s.episodes, 60);
        // successes: 4, 8, .., 24, then every episode from 26. The window
        // 22..=41 holds 24 and 26..=41 = 17; the window 23..=42 holds 18
        assert_eq!(s.convergence_episode, Some(23));
        // last 50 = 11..=60: 12, 16, 20, 24 and 26..=60 = 39
        assert_eq!(s.success_rate_last_50, Some(39.0 / 50.0));
        // the bound: around a disc of 0.4 m from 1.5 m either side, minus
        // the goal tolerance, over 0.03 m steps
        let b = s.shortest_path.as_ref().unwrap();
        let exact = 2.0 * (1.5f64.powi(2) - 0.16).sqrt()
            + 0.4 * (std::f64::consts::PI - 2.0 * (0.4f64 / 1.5).acos());
        assert!(b.lower_m <= exact && exact <= b.upper_m.unwrap());
        assert_eq!(b.min_steps, ((b.lower_m - 0.1) / 0.03 - 1e-9).ceil() as u32);
        let g = s.greedy.as_ref().unwrap();
        assert!(g.reached_goal() && g.metres > b.lower_m);
        assert!((s.env_steps_per_s.unwrap() - 1200.0).abs() < 1e-6);
    }

    #[test]
    fn comparison_figures_cover_both_algorithms() {
        let dir = test_dir("compare_figures");
        make_run(&dir.join("a"), "pro_dueling", 1, 0.6);
        make_run(&dir.join("b"), "dqn", 1, 0.9);
        make_run(&dir.join("c"), "dqn", 2, 0.8);
        let opts = ReportOptions::default();
        let runs: Vec<LoadedRun> = ["a", "b", "c"]
            .iter()
            .map(|n| LoadedRun::load(dir.join(n), &opts).unwrap())
            .collect();
        let refs: Vec<&LoadedRun> = runs.iter().collect();
        let out = dir.join("cmp");
        let pngs = write_figures(&refs, &out, &opts, true).unwrap();
        assert_eq!(pngs.len(), 4);
        assert!(out.join("steps.png").exists() && out.join("paths_tiny.png").exists());
        let summaries: Vec<RunSummary> = runs.iter().map(|r| r.summary.clone()).collect();
        let t = crate::report::table::markdown_tables(&summaries);
        assert!(t.contains("### tiny"), "{t}");
        let dqn = t.lines().find(|l| l.starts_with("| DQN |")).unwrap();
        assert!(
            dqn.starts_with("| DQN | 2 | 2/2 | 23 ± 0 [23, 23] | 78 ± 0 % [78, 78] | 78 % | – | 2/2 |"),
            "{dqn}"
        );
    }
}
