//! One finished training episode = one row of `RUN/episodes.csv`.
//!
//! Written and read with the `csv` crate ([`super::csv_io`]); floats in
//! Rust's shortest round-trip form, so reading a row back gives
//! bit-identical values.

use super::csv_io::{self, display, display_opt};
use crate::rl::Outcome;
use serde::{Deserialize, Serialize};

/// One row of `episodes.csv`: the columns of the trainer's
/// [`crate::rl::EpisodeRecord`] that the file keeps (not its
/// `path_length_m`, `learn_steps`, `end_pose`, `steps_since_random`) plus
/// the run's rolling success rate, which
/// [`crate::report::RunDir::append_episode`] fills in. What the report
/// reads back, so a type of its own. Its serde form is the CSV row (columns
/// [`EPISODE_COLUMNS`], floats as `Display`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRow {
    /// Episode number as the trainer counts it (the paper's "round"); rows
    /// are strictly increasing.
    pub episode: u32,
    /// Control steps taken (one step = one control period, 0.2 s).
    pub steps: u32,
    /// Sum of the rewards of the episode (undiscounted).
    #[serde(rename = "return", serialize_with = "display")]
    pub episode_return: f64,
    pub outcome: Outcome,
    /// Exploration rate at the end of the episode.
    #[serde(serialize_with = "display")]
    pub epsilon: f64,
    /// Mean training loss over the learning steps of the episode; `None`
    /// (an empty CSV field) when no learning step happened (replay warm-up).
    #[serde(serialize_with = "display_opt")]
    pub mean_loss: Option<f64>,
    /// Wall-clock seconds this episode took (not cumulative, so a resumed
    /// run needs no offset; a run's wall time is the sum).
    #[serde(serialize_with = "display")]
    pub wall_time_s: f64,
    /// Environment steps per wall-clock second during this episode.
    #[serde(serialize_with = "display")]
    pub env_steps_per_s: f64,
    /// Fraction of goal outcomes over the last `rolling_window` episodes
    /// including this one (fewer at the start of a run).
    #[serde(serialize_with = "display")]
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

impl EpisodeRow {
    /// The row as one CSV line, terminated by `\n`.
    pub fn to_csv_line(&self) -> Vec<u8> {
        csv_io::to_csv(None, [self])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> EpisodeRow {
        EpisodeRow {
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

    /// One line under the header, read back.
    fn parse(line: &[u8]) -> Result<EpisodeRow, csv_io::CsvError> {
        let text = [format!("{}\n", episode_header()).as_bytes(), line].concat();
        let mut rows = csv_io::CsvRows::new(&text, &EPISODE_COLUMNS)?;
        assert!(rows.next_row()?);
        rows.parse()
    }

    #[test]
    fn header_is_the_serde_field_names() {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.serialize(sample()).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert_eq!(text.lines().next(), Some(episode_header().as_str()));
    }

    #[test]
    fn csv_round_trip_is_bit_exact() {
        let r = sample();
        let line = r.to_csv_line();
        assert_eq!(
            String::from_utf8(line.clone()).unwrap(),
            "7,123,0.1,collision,0.987654321,0.3333333333333333,0.25,492,0.4\n"
        );
        let back = parse(&line).unwrap();
        assert_eq!(back, r);
        assert_eq!(back.episode_return.to_bits(), r.episode_return.to_bits());
    }

    #[test]
    fn missing_loss_is_an_empty_field() {
        let r = EpisodeRow {
            mean_loss: None,
            ..sample()
        };
        let line = r.to_csv_line();
        let text = String::from_utf8(line.clone()).unwrap();
        assert!(text.contains(",collision,0.987654321,,0.25,"), "{text}");
        assert_eq!(parse(&line).unwrap(), r);
    }

    #[test]
    fn small_and_whole_floats_keep_their_display_form() {
        let r = EpisodeRow {
            episode_return: -211.0,
            epsilon: 1.0,
            mean_loss: Some(1e-7),
            wall_time_s: 0.001632221,
            ..sample()
        };
        let text = String::from_utf8(r.to_csv_line()).unwrap();
        assert!(
            text.starts_with("7,123,-211,collision,1,0.0000001,0.001632221,492,"),
            "{text}"
        );
    }

    #[test]
    fn bad_rows_name_the_column() {
        let e = parse(b"1,2,3,crashed,0,,1,1,0\n").unwrap_err();
        assert_eq!(e.line, 2);
        assert!(
            e.message.contains("'outcome'") && e.message.contains("crashed"),
            "{e:?}"
        );
        let e = parse(b"1,two,3,goal,0,,1,1,0\n").unwrap_err();
        assert_eq!(
            e.message,
            "column 'steps': 'two': invalid digit found in string"
        );
        let e = parse(b"1,2,3,goal\n").unwrap_err();
        assert!(e.message.contains("expected 9 fields"), "{e:?}");
    }
}
