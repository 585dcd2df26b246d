//! The report layer's single error type.

use std::path::PathBuf;

/// Everything that can go wrong while writing or reading a run directory,
/// planning the lower-bound path, or drawing a plot. Every variant names the
/// file (and line, when there is one) or the input element at fault.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}:{line}: {message}")]
    Csv {
        path: PathBuf,
        /// 1-based line number in the file.
        line: usize,
        message: String,
    },
    /// A JSON file that did not parse (or a value that did not serialise);
    /// `message` is the parser's, through [`crate::input_file::parse_error`],
    /// so it never quotes the file.
    #[error("{path}: {message}")]
    Json { path: PathBuf, message: String },
    /// The same for YAML.
    #[error("{path}: {message}")]
    Yaml { path: PathBuf, message: String },
    #[error(
        "{path}: already holds {rows} episode rows; resume the run or choose another run directory"
    )]
    RunExists { path: PathBuf, rows: usize },
    /// The directory holds files but no run of ours (no `config.yaml`, no
    /// `episodes.csv`): writing into it would overwrite someone's files.
    #[error(
        "{path}: is not empty and is not a run directory (it holds {entry:?}, but no config.yaml or episodes.csv); choose another run directory, or overwrite it explicitly"
    )]
    NotARun { path: PathBuf, entry: String },
    #[error("{path}: the checkpoint is episode {checkpoint} but the last complete row is episode {last_row:?}; rows between were lost (append the row before saving the checkpoint)")]
    MissingRows {
        path: PathBuf,
        checkpoint: u32,
        last_row: Option<u32>,
    },
    #[error("{path}:{line}: episode {episode} does not follow episode {previous}; rows must be strictly increasing")]
    EpisodeOrder {
        path: PathBuf,
        line: usize,
        previous: u32,
        episode: u32,
    },
    #[error("obstacle {index}: {message}")]
    BadObstacle { index: usize, message: String },
    #[error("the {which} ({x}, {y}) lies inside obstacle {index} inflated by {radius} m")]
    PointBlocked {
        which: &'static str,
        x: f64,
        y: f64,
        index: usize,
        radius: f64,
    },
    #[error("no collision-free path from ({start_x}, {start_y}) to ({goal_x}, {goal_y}) with obstacles inflated by {radius} m")]
    NoPath {
        start_x: f64,
        start_y: f64,
        goal_x: f64,
        goal_y: f64,
        radius: f64,
    },
    #[error("plot {path}: {message}")]
    Plot { path: PathBuf, message: String },
    #[error("{what}: {message}")]
    InvalidInput { what: String, message: String },
}

impl ReportError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    pub(crate) fn invalid(what: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidInput {
            what: what.into(),
            message: message.into(),
        }
    }
}
