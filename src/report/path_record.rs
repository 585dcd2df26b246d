//! A driven path (the greedy evaluation of a trained model), as poses.

use super::csv_io::{self, display, CsvError, CsvRows};
use crate::model::Pose2;
use crate::rl::Outcome;
use serde::{Deserialize, Serialize};

/// The poses of one evaluation episode: the start pose first, then one pose
/// after each control step, so `steps() == poses.len() - 1`. World frame,
/// metres and radians.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PathRecord {
    pub poses: Vec<Pose2>,
    /// How the evaluation episode ended, if known.
    pub outcome: Option<Outcome>,
}

/// Header of `RUN/eval_path.csv`. `outcome` repeats the episode's outcome on
/// every row (empty when unknown) so the file stands alone.
pub const PATH_COLUMNS: [&str; 5] = ["step", "x", "y", "yaw", "outcome"];

/// One line of `eval_path.csv`: a pose. `step` is written, not read (the
/// poses are in file order).
#[derive(Debug, Serialize, Deserialize)]
struct PathRow {
    #[serde(skip_deserializing)]
    step: usize,
    #[serde(serialize_with = "display")]
    x: f64,
    #[serde(serialize_with = "display")]
    y: f64,
    #[serde(serialize_with = "display")]
    yaw: f64,
    outcome: Option<Outcome>,
}

impl PathRecord {
    /// Control steps driven.
    pub fn steps(&self) -> usize {
        self.poses.len().saturating_sub(1)
    }

    /// Positions only.
    pub fn points(&self) -> Vec<[f64; 2]> {
        self.poses.iter().map(|p| [p.x, p.y]).collect()
    }

    /// The whole CSV file, header included.
    pub fn to_csv(&self) -> String {
        let rows = self.poses.iter().enumerate().map(|(step, p)| PathRow {
            step,
            x: p.x,
            y: p.y,
            yaw: p.yaw,
            outcome: self.outcome,
        });
        String::from_utf8(csv_io::to_csv(Some(&PATH_COLUMNS), rows))
            .expect("numbers and outcome words are ASCII")
    }

    /// Parses a whole CSV file, by column name (`step` is not needed); the
    /// error is `(1-based line, message)`. The outcome is the last
    /// non-empty one.
    pub fn from_csv(text: &str) -> Result<Self, (usize, String)> {
        let err = |e: CsvError| (e.line, e.message);
        let mut rows = CsvRows::new(text.as_bytes(), &PATH_COLUMNS[1..]).map_err(err)?;
        let mut rec = PathRecord::default();
        while rows.next_row().map_err(err)? {
            let row: PathRow = rows.parse().map_err(err)?;
            rec.poses.push(Pose2::new(row.x, row.y, row.yaw));
            rec.outcome = row.outcome.or(rec.outcome);
        }
        Ok(rec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip() {
        let p = PathRecord {
            poses: vec![Pose2::new(0.0, 0.0, 0.1), Pose2::new(0.03, 0.001, -0.2)],
            outcome: Some(Outcome::Goal),
        };
        assert_eq!(p.steps(), 1);
        let text = p.to_csv();
        assert!(
            text.starts_with("step,x,y,yaw,outcome\n0,0,0,0.1,goal\n"),
            "{text}"
        );
        assert_eq!(PathRecord::from_csv(&text).unwrap(), p);
        let none = PathRecord { outcome: None, ..p };
        assert_eq!(PathRecord::from_csv(&none.to_csv()).unwrap(), none);
    }

    #[test]
    fn bad_rows_give_the_line() {
        let (line, msg) =
            PathRecord::from_csv("step,x,y,yaw,outcome\n0,0,0,0,\n1,a,0,0,\n").unwrap_err();
        assert_eq!(line, 3);
        assert!(msg.contains("'x'"), "{msg}");
        assert!(msg.contains("'x': 'a'"), "{msg}");
        assert_eq!(PathRecord::from_csv("x,y\n").unwrap_err().0, 1);
        let (line, msg) = PathRecord::from_csv("step,x,y,yaw,outcome\n0,0,0,0,lost\n").unwrap_err();
        assert!(
            line == 2 && msg.contains("'outcome'") && msg.contains("lost"),
            "{msg}"
        );
    }
}
