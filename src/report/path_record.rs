//! A driven path (the greedy evaluation of a trained model), as poses.

use super::episode::Outcome;
use crate::model::Pose2;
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
        let outcome = self.outcome.map(|o| o.as_str()).unwrap_or("");
        let mut s = PATH_COLUMNS.join(",");
        s.push('\n');
        for (i, p) in self.poses.iter().enumerate() {
            s.push_str(&format!("{i},{},{},{},{outcome}\n", p.x, p.y, p.yaw));
        }
        s
    }

    /// Parses a whole CSV file; the error is `(1-based line, message)`.
    pub fn from_csv(text: &str) -> Result<Self, (usize, String)> {
        let mut lines = text.lines().enumerate();
        match lines.next() {
            Some((_, h)) if h.trim() == PATH_COLUMNS.join(",") => {}
            Some((_, h)) => {
                return Err((
                    1,
                    format!("header '{h}' is not '{}'", PATH_COLUMNS.join(",")),
                ))
            }
            None => return Err((1, "empty file".into())),
        }
        let mut rec = PathRecord::default();
        for (i, line) in lines {
            if line.trim().is_empty() {
                continue;
            }
            let f: Vec<&str> = line.split(',').collect();
            if f.len() != PATH_COLUMNS.len() {
                return Err((i + 1, format!("expected 5 fields, found {}", f.len())));
            }
            let num = |k: usize| {
                f[k].trim().parse::<f64>().map_err(|_| {
                    (
                        i + 1,
                        format!("column '{}': '{}' is not a number", PATH_COLUMNS[k], f[k]),
                    )
                })
            };
            rec.poses.push(Pose2::new(num(1)?, num(2)?, num(3)?));
            if !f[4].trim().is_empty() {
                rec.outcome = Some(f[4].parse().map_err(|e| (i + 1, e))?);
            }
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
        assert_eq!(PathRecord::from_csv("x,y\n").unwrap_err().0, 1);
    }
}
