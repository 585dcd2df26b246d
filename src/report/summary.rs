//! `RUN/summary.json`: the numbers of one run.

use super::episode::EpisodeRow;
use super::metrics::{
    convergence_index, lowest_window_from, smoothness, success_rate_last, ConvergenceOptions, MIN_SEGMENT_M,
};
use super::path_record::PathRecord;
use super::shortest_path::ShortestPath;
use crate::rl::Outcome;
use serde::{Deserialize, Serialize};

/// Episodes in the summary's success rate and mean return (the issue's
/// "success rate over the last 50 episodes").
pub const LAST_N: usize = 50;

/// What run this is: the keys tables group by.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct RunMeta {
    /// World name (`discrete`, `u_shape`, `mixed1`, `mixed2`, ...).
    pub world: String,
    /// Algorithm key (`pro_dueling`, `dqn`, `dueling`, `per`).
    pub algorithm: String,
    pub seed: Option<u64>,
}

impl RunMeta {
    /// Finds `world`, `algorithm` and `seed` in a resolved configuration:
    /// the first key of that name in a breadth-first walk of the mappings
    /// (so `algorithm: dqn` at the top or `task: {world: ...}` both work).
    /// A world given as a file path is reduced to its file stem.
    pub fn from_config(cfg: &serde_yaml_ng::Value) -> Self {
        let world = find_key(cfg, "world")
            .and_then(|v| v.as_str().map(str::to_string))
            .map(|w| {
                std::path::Path::new(&w)
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or(w)
            })
            .unwrap_or_default();
        let algorithm = find_key(cfg, "algorithm")
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        let seed = find_key(cfg, "seed").and_then(|v| v.as_u64());
        Self {
            world,
            algorithm,
            seed,
        }
    }
}

fn find_key<'a>(v: &'a serde_yaml_ng::Value, key: &str) -> Option<&'a serde_yaml_ng::Value> {
    let mut queue = std::collections::VecDeque::from([v]);
    while let Some(v) = queue.pop_front() {
        if let Some(m) = v.as_mapping() {
            if let Some(found) = m.get(key) {
                return Some(found);
            }
            queue.extend(m.values());
        }
    }
    None
}

/// The greedy evaluation path of the trained model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GreedySummary {
    pub outcome: Option<Outcome>,
    /// Control steps driven.
    pub steps: usize,
    /// Path length, metres.
    pub metres: f64,
    /// Total absolute heading change, radians (metrics module docs).
    pub total_turning_rad: f64,
    /// `total_turning_rad / metres`, rad/m.
    pub turning_per_metre: f64,
}

impl GreedySummary {
    pub fn of(path: &PathRecord) -> Self {
        let s = smoothness(&path.points(), MIN_SEGMENT_M);
        Self {
            outcome: path.outcome,
            steps: path.steps(),
            metres: s.length_m,
            total_turning_rad: s.total_turning_rad,
            turning_per_metre: s.turning_per_metre,
        }
    }

    /// `true` when the path is known to have reached the goal.
    pub fn reached_goal(&self) -> bool {
        self.outcome == Some(Outcome::Goal)
    }
}

/// The shortest-path lower bound of the run's task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoundSummary {
    /// <= the true shortest collision-free length, metres.
    pub lower_m: f64,
    /// >= the true length (a collision-free path), metres.
    pub upper_m: Option<f64>,
    /// Lower bound on the control steps of a successful episode.
    pub min_steps: u32,
    pub inflation_radius: f64,
    pub goal_tolerance: f64,
}

impl From<&ShortestPath> for BoundSummary {
    fn from(s: &ShortestPath) -> Self {
        Self {
            lower_m: s.lower_m,
            upper_m: s.upper_m,
            min_steps: s.min_steps,
            inflation_radius: s.options.inflation_radius,
            goal_tolerance: s.options.goal_tolerance,
        }
    }
}

/// Contents of `summary.json`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct RunSummary {
    #[serde(flatten)]
    pub meta: RunMeta,
    /// Finished episodes.
    pub episodes: usize,
    /// Goal fraction over the last [`LAST_N`] episodes.
    pub success_rate_last_50: Option<f64>,
    /// Mean return over the last [`LAST_N`] episodes.
    pub mean_return_last_50: Option<f64>,
    /// Episode number of convergence (metrics module docs), `None` if never.
    pub convergence_episode: Option<u32>,
    /// The window and fraction used for `convergence_episode`.
    pub convergence: ConvergenceOptions,
    /// Lowest success fraction of a [`LAST_N`]-episode window from the
    /// episode of convergence on (`None` before convergence or when no full
    /// window follows it): a collapse after convergence shows here.
    pub lowest_window_after_convergence: Option<f64>,
    pub greedy: Option<GreedySummary>,
    pub shortest_path: Option<BoundSummary>,
    /// Why the bound is missing, when it is.
    pub shortest_path_error: Option<String>,
    /// Sum of the episodes' wall times, seconds.
    pub wall_time_s: f64,
    /// Sum of the episodes' steps.
    pub env_steps: u64,
    /// `env_steps / wall_time_s`.
    pub env_steps_per_s: Option<f64>,
}

impl RunSummary {
    /// Computes every field from the run's records.
    pub fn compute(
        meta: RunMeta,
        episodes: &[EpisodeRow],
        convergence: ConvergenceOptions,
        eval: Option<&PathRecord>,
        bound: Option<&ShortestPath>,
    ) -> Self {
        let successes: Vec<bool> = episodes.iter().map(|e| e.outcome.is_success()).collect();
        let converged_at = convergence_index(&successes, convergence);
        let tail = &episodes[episodes.len().saturating_sub(LAST_N)..];
        let wall: f64 = episodes.iter().map(|e| e.wall_time_s).sum();
        let steps: u64 = episodes.iter().map(|e| e.steps as u64).sum();
        Self {
            meta,
            episodes: episodes.len(),
            success_rate_last_50: success_rate_last(&successes, LAST_N),
            mean_return_last_50: (!tail.is_empty())
                .then(|| tail.iter().map(|e| e.episode_return).sum::<f64>() / tail.len() as f64),
            convergence_episode: converged_at.map(|i| episodes[i].episode),
            convergence,
            lowest_window_after_convergence: converged_at.and_then(|i| lowest_window_from(&successes, i, LAST_N)),
            greedy: eval.map(GreedySummary::of),
            shortest_path: bound.map(BoundSummary::from),
            shortest_path_error: None,
            wall_time_s: wall,
            env_steps: steps,
            env_steps_per_s: (wall > 0.0).then(|| steps as f64 / wall),
        }
    }
}

impl RunSummary {
    /// The few lines a user reads at the end of a training run (train_node,
    /// `pd_train_sim train`, `scripts/main.sh`): success, convergence, the
    /// kept network's greedy path against the paper's, and where the files
    /// are. `run_dir` is the run directory.
    pub fn brief(&self, run_dir: &std::path::Path) -> String {
        let m = &self.meta;
        let mut out = format!(
            "Training finished: {} on {}, seed {}, {} episodes.\n",
            super::paper::algorithm_label(&m.algorithm),
            if m.world.is_empty() { "(unnamed world)" } else { &m.world },
            m.seed.map_or_else(|| "-".into(), |s| s.to_string()),
            self.episodes
        );
        let pct = |x: f64| format!("{:.0} %", 100.0 * x);
        out += &format!(
            "  success over the last {LAST_N} episodes: {}\n",
            self.success_rate_last_50.map_or_else(|| "-".into(), pct)
        );
        let (w, f) = (self.convergence.window, self.convergence.fraction);
        out += &match self.convergence_episode {
            Some(e) => format!(
                "  converged at episode {e} ({:.0} % of the next {w} reached the goal){}\n",
                100.0 * f,
                super::paper::paper_world(&m.world)
                    .and_then(|p| p.pro_dueling_converges_after)
                    .map_or_else(String::new, |c| format!("; the paper's Pro-Dueling: about {c}"))
            ),
            None => format!("  did not converge (no {w} episodes in a row with {:.0} % goals)\n", 100.0 * f),
        };
        let paper = super::paper::paper_steps(&m.world, &m.algorithm).map_or_else(String::new, |p| format!("; paper: {p} steps"));
        let bound = self.shortest_path.as_ref().map_or_else(String::new, |b| {
            format!("; shortest possible: {} steps, {:.2} m", b.min_steps, b.lower_m)
        });
        out += &match &self.greedy {
            Some(g) => format!(
                "  kept network (model.safetensors), greedy: {} in {} steps, {:.2} m{paper}{bound}\n",
                g.outcome.map_or("?", |o| o.as_str()),
                g.steps,
                g.metres
            ),
            None => "  kept network: no greedy run recorded\n".into(),
        };
        out += &format!(
            "  plots: {}; summary: {}",
            run_dir.join("plots").display(),
            run_dir.join("summary.json").display()
        );
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Pose2;

    fn ep(episode: u32, outcome: Outcome, ret: f64) -> EpisodeRow {
        EpisodeRow {
            episode,
            steps: 10,
            episode_return: ret,
            outcome,
            epsilon: 0.5,
            mean_loss: None,
            wall_time_s: 0.5,
            env_steps_per_s: 20.0,
            success_rate_rolling: 0.0,
        }
    }

    #[test]
    fn compute_by_hand() {
        // 60 episodes numbered from 1: failures up to 30, then successes
        let eps: Vec<EpisodeRow> = (1..=60)
            .map(|i| {
                if i > 30 {
                    ep(i, Outcome::Goal, 10.0)
                } else {
                    ep(i, Outcome::Collision, -10.0)
                }
            })
            .collect();
        let path = PathRecord {
            poses: vec![
                Pose2::new(0.0, 0.0, 0.0),
                Pose2::new(3.0, 0.0, 0.0),
                Pose2::new(3.0, 4.0, 0.0),
            ],
            outcome: Some(Outcome::Goal),
        };
        let s = RunSummary::compute(
            RunMeta::default(),
            &eps,
            ConvergenceOptions::default(),
            Some(&path),
            None,
        );
        assert_eq!(s.episodes, 60);
        // last 50 = episodes 11..=60: 30 successes
        assert_eq!(s.success_rate_last_50, Some(0.6));
        assert_eq!(
            s.mean_return_last_50,
            Some((30.0 * 10.0 - 20.0 * 10.0) / 50.0)
        );
        // 18 of 20 first reached by the window 29..=48 (episodes 31..48 win)
        assert_eq!(s.convergence_episode, Some(29));
        // no complete 50-episode window starts at index 28 of 60
        assert_eq!(s.lowest_window_after_convergence, None);
        // 100 more episodes with a dip of 20 failures after the first 30:
        // the worst window after convergence holds 30 of 50
        let mut long = eps.clone();
        long.extend((61..=160).map(|i| ep(i, if (91..=110).contains(&i) { Outcome::Timeout } else { Outcome::Goal }, 0.0)));
        let l = RunSummary::compute(RunMeta::default(), &long, ConvergenceOptions::default(), None, None);
        assert_eq!(l.convergence_episode, Some(29));
        assert_eq!(l.lowest_window_after_convergence, Some(0.6));
        let brief = RunSummary {
            meta: RunMeta { world: "mixed1".into(), algorithm: "pro_dueling".into(), seed: Some(3) },
            ..l
        }
        .brief(std::path::Path::new("/runs/x"));
        for want in [
            "Pro-Dueling DQN on mixed1, seed 3, 160 episodes",
            "success over the last 50 episodes: 100 %",
            "converged at episode 29 (90 % of the next 20 reached the goal); the paper's Pro-Dueling: about 380",
            "plots: /runs/x/plots; summary: /runs/x/summary.json",
        ] {
            assert!(brief.contains(want), "{want:?} not in\n{brief}");
        }
        let g = s.greedy.unwrap();
        assert_eq!((g.steps, g.metres), (2, 7.0));
        assert!((g.total_turning_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(s.wall_time_s, 30.0);
        assert_eq!(s.env_steps, 600);
        assert_eq!(s.env_steps_per_s, Some(20.0));
    }

    #[test]
    fn meta_is_found_anywhere_in_the_config() {
        let cfg: serde_yaml_ng::Value = serde_yaml_ng::from_str(
            "agent:\n  algorithm: dqn\n  lr: 0.0001\ntask:\n  world: worlds/mixed1.world\nseed: 3\n",
        )
        .unwrap();
        let m = RunMeta::from_config(&cfg);
        assert_eq!(m.world, "mixed1");
        assert_eq!(m.algorithm, "dqn");
        assert_eq!(m.seed, Some(3));
        let empty = RunMeta::from_config(&serde_yaml_ng::Value::Null);
        assert_eq!(empty, RunMeta::default());
    }

    #[test]
    fn json_is_flat_and_round_trips() {
        let s = RunSummary {
            meta: RunMeta {
                world: "u_shape".into(),
                algorithm: "pro_dueling".into(),
                seed: Some(1),
            },
            episodes: 3,
            ..RunSummary::default()
        };
        let text = serde_json::to_string(&s).unwrap();
        assert!(text.contains(r#""world":"u_shape""#), "{text}");
        assert_eq!(serde_json::from_str::<RunSummary>(&text).unwrap(), s);
    }
}
