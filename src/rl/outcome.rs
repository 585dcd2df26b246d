//! How an episode ends: the one [`Outcome`] of the crate. The learner
//! judges it (`reward`), the trainer records it, the report writes and
//! reads it (`episodes.csv`, `evals.csv`, `eval_path.csv`, `summary.json`)
//! and navigation maps its own end onto it (`nav::NavOutcome`). Plain data:
//! this module depends on nothing of the learner.

use serde::{Deserialize, Serialize};
use std::fmt;

/// How an episode ended. Serialized (CSV, JSON, YAML) as `goal`,
/// `collision` or `timeout`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The distance to the goal fell below the goal threshold (`c_d`)
    /// (terminal).
    Goal,
    /// The collision test fired: smallest laser range below `c_o`, or a
    /// contact (terminal).
    Collision,
    /// The step limit (400 in the paper) was reached. A truncation, not a
    /// terminal state: the transition still bootstraps from the next state.
    Timeout,
}

impl Outcome {
    /// The word used in files and logs: `goal`, `collision` or `timeout`.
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_the_serialized_names() {
        for o in [Outcome::Goal, Outcome::Collision, Outcome::Timeout] {
            assert_eq!(serde_json::to_string(&o).unwrap(), format!("\"{o}\""));
            assert_eq!(
                serde_json::from_str::<Outcome>(&format!("\"{}\"", o.as_str())).unwrap(),
                o
            );
        }
        assert_eq!(Outcome::Collision.as_str(), "collision");
        assert!(Outcome::Goal.is_success() && !Outcome::Timeout.is_success());
    }
}
