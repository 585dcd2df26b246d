//! What the report layer can be told: [`ReportOptions`] (convergence,
//! lower-bound planner, figures), read from YAML/JSON with a default for
//! every field.

use super::metrics::ConvergenceOptions;
use super::plot::PlotSize;
use super::shortest_path::PlannerOptions;
use serde::{Deserialize, Serialize};

/// Everything the report layer can be told; loads from YAML/JSON with
/// defaults for every field.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ReportOptions {
    /// Episode-of-convergence window and fraction (default: 90 % of 20).
    pub convergence: ConvergenceOptions,
    /// Lower-bound planner. Its `inflation_radius` and `goal_tolerance` are
    /// replaced by the run's `world_2d.json` `robot_radius` and
    /// `goal_tolerance` (default: see [`PlannerOptions`]).
    pub planner: PlannerOptions,
    /// Figures (default: see [`FigureOptions`]).
    pub figures: FigureOptions,
}

/// Options of the figures. The success figure's window and threshold line
/// are the convergence window and fraction of [`ReportOptions`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FigureOptions {
    /// Image size (default: 1400 x 800 px).
    pub size: PlotSize,
    /// Moving-average window of the reward figure (default: 10 episodes).
    pub moving_average: usize,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            size: PlotSize::default(),
            moving_average: 10,
        }
    }
}

