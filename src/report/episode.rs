//! One finished training episode = one row of `RUN/episodes.csv`.
//!
//! The CSV is written by hand (no quoting is ever needed: every field is a
//! number or an outcome word). Floats are written with Rust's shortest
//! round-trip formatting, so reading a row back gives bit-identical values.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// How an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Distance to the goal fell below the goal threshold (`c_d`).
    Goal,
    /// The collision test fired (minimum laser range below `c_o`, or contact).
    Collision,
    /// The step limit (400 in the paper) was reached.
    Timeout,
}

impl Outcome {
    /// The word used in CSV files and logs.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Goal => "goal",
            Self::Collision => "collision",
            Self::Timeout => "timeout",
        }
    }

    /// `true` for [`Outcome::Goal`].
    pub const fn is_success(self) -> bool {
        matches!(self, Self::Goal)
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Outcome {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "goal" => Ok(Self::Goal),
            "collision" => Ok(Self::Collision),
            "timeout" => Ok(Self::Timeout),
            other => Err(format!(
                "outcome '{other}' is not one of goal, collision, timeout"
            )),
        }
    }
}

/// One CSV row: the trainer's per-episode record plus the rolling success
/// rate, which [`crate::report::RunDir::append_episode`] fills in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// Episode number as the trainer counts it (the paper's "round"); rows
    /// are strictly increasing.
    pub episode: u32,
    /// Control steps taken (one step = one control period, 0.2 s).
    pub steps: u32,
    /// Sum of the rewards of the episode (undiscounted).
    #[serde(rename = "return")]
    pub episode_return: f64,
    pub outcome: Outcome,
    /// Exploration rate at the end of the episode.
    pub epsilon: f64,
    /// Mean training loss over the learning steps of the episode; `None`
    /// (an empty CSV field) when no learning step happened (replay warm-up).
    pub mean_loss: Option<f64>,
    /// Wall-clock seconds this episode took (not cumulative, so a resumed
    /// run needs no offset; a run's wall time is the sum).
    pub wall_time_s: f64,
    /// Environment steps per wall-clock second during this episode.
    pub env_steps_per_s: f64,
    /// Fraction of goal outcomes over the last `rolling_window` episodes
    /// including this one (fewer at the start of a run).
    pub success_rate_rolling: f64,
}

/// The CSV header, in column order.
pub const EPISODE_COLUMNS: [&str; 9] = [
    "episode",
    "steps",
    "return",
    "outcome",
    "epsilon",
    "mean_loss",
    "wall_time_s",
    "env_steps_per_s",
    "success_rate_rolling",
];

/// The header line, without a newline.
pub fn episode_header() -> String {
    EPISODE_COLUMNS.join(",")
}

impl EpisodeRecord {
    /// The row as one CSV line, terminated by `\n`.
    pub fn to_csv_line(&self) -> String {
        let loss = self.mean_loss.map(|l| l.to_string()).unwrap_or_default();
        format!(
            "{},{},{},{},{},{},{},{},{}\n",
            self.episode,
            self.steps,
            self.episode_return,
            self.outcome,
            self.epsilon,
            loss,
            self.wall_time_s,
            self.env_steps_per_s,
            self.success_rate_rolling
        )
    }

    /// Parses one line (without its newline) laid out as [`EPISODE_COLUMNS`].
    /// The error message names the column and the value.
    pub fn from_csv_line(line: &str) -> Result<Self, String> {
        let fields: Vec<&str> = line.trim_end_matches('\r').split(',').collect();
        if fields.len() != EPISODE_COLUMNS.len() {
            return Err(format!(
                "expected {} fields, found {}",
                EPISODE_COLUMNS.len(),
                fields.len()
            ));
        }
        fn num<T: FromStr>(fields: &[&str], i: usize) -> Result<T, String> {
            fields[i].trim().parse::<T>().map_err(|_| {
                format!(
                    "column '{}': '{}' is not a number of the expected kind",
                    EPISODE_COLUMNS[i], fields[i]
                )
            })
        }
        let mean_loss = if fields[5].trim().is_empty() {
            None
        } else {
            Some(num::<f64>(&fields, 5)?)
        };
        Ok(Self {
            episode: num(&fields, 0)?,
            steps: num(&fields, 1)?,
            episode_return: num(&fields, 2)?,
            outcome: fields[3]
                .parse()
                .map_err(|e| format!("column 'outcome': {e}"))?,
            epsilon: num(&fields, 4)?,
            mean_loss,
            wall_time_s: num(&fields, 6)?,
            env_steps_per_s: num(&fields, 7)?,
            success_rate_rolling: num(&fields, 8)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> EpisodeRecord {
        EpisodeRecord {
            episode: 7,
            steps: 123,
            episode_return: -0.1 + 0.2,
            outcome: Outcome::Collision,
            epsilon: 0.987_654_321,
            mean_loss: Some(1.0 / 3.0),
            wall_time_s: 0.25,
            env_steps_per_s: 492.0,
            success_rate_rolling: 0.4,
        }
    }

    #[test]
    fn csv_round_trip_is_bit_exact() {
        let r = sample();
        let line = r.to_csv_line();
        assert!(line.ends_with('\n'));
        assert_eq!(line.matches(',').count(), EPISODE_COLUMNS.len() - 1);
        let back = EpisodeRecord::from_csv_line(line.trim_end()).unwrap();
        assert_eq!(back, r);
        assert_eq!(back.episode_return.to_bits(), r.episode_return.to_bits());
    }

    #[test]
    fn missing_loss_is_an_empty_field() {
        let r = EpisodeRecord {
            mean_loss: None,
            ..sample()
        };
        let line = r.to_csv_line();
        assert!(line.contains(",collision,0.987654321,,0.25,"), "{line}");
        assert_eq!(EpisodeRecord::from_csv_line(line.trim_end()).unwrap(), r);
    }

    #[test]
    fn bad_rows_name_the_column() {
        let e = EpisodeRecord::from_csv_line("1,2,3,crashed,0,,1,1,0").unwrap_err();
        assert!(e.contains("outcome") && e.contains("crashed"), "{e}");
        let e = EpisodeRecord::from_csv_line("1,two,3,goal,0,,1,1,0").unwrap_err();
        assert!(e.contains("'steps'") && e.contains("two"), "{e}");
        let e = EpisodeRecord::from_csv_line("1,2,3,goal").unwrap_err();
        assert!(e.contains("expected 9 fields"), "{e}");
    }
}
