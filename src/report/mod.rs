//! Run directories, metrics, the shortest-path lower bound, the paper's
//! plots and the comparison tables. No ROS, no simulator: plain data in,
//! files out. Definitions of every metric are in `docs/report.md`.
pub mod convert;
mod csv_io;
pub mod episode;
pub mod error;
pub mod figures;
mod finish;
pub mod metrics;
pub mod options;
pub mod paper;
pub mod path_record;
pub mod plot;
pub mod run_data;
pub mod run_dir;
pub mod shortest_path;
pub mod summary;
pub mod table;
pub mod world_map;

pub use episode::{EpisodeRow, EPISODE_COLUMNS};
/// The learner's [`crate::rl::Outcome`], the one type for how an episode ended.
pub use crate::rl::Outcome;
pub use error::ReportError;
pub use figures::write_figures;
pub use finish::finish_run;
pub use options::{FigureOptions, ReportOptions};
pub use metrics::{ConvergenceOptions, MeanSd, Smoothness};
pub use path_record::PathRecord;
pub use run_data::LoadedRun;
pub use convert::eval_rows;
pub use run_dir::{read_episodes, EvalRow, RunDir, RunDirOptions, RunFiles, EVALS_COLUMNS};
pub use shortest_path::{shortest_path, PlannerOptions, ShortestPath};
pub use summary::{BoundSummary, GreedySummary, RunMeta, RunSummary};
pub use table::{ablation_table, markdown_tables, steps_table, AblationRow};
pub use world_map::{Obstacle2d, WorldMap2d};
