//! The discrete action space: Table I of the paper.

use super::error::RlError;
use serde::{Deserialize, Serialize};

/// Linear speed and the angular speed of every action.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActionConfig {
    /// Constant forward speed in m/s (default: `0.15`, Section III.A).
    pub linear_speed: f64,
    /// Angular speed of action `i` in rad/s, counter-clockwise positive
    /// (default: `[-1.5, -0.75, 0.0, 0.75, 1.5]`, Table I).
    pub angular_speeds: Vec<f64>,
}

impl Default for ActionConfig {
    fn default() -> Self {
        Self {
            linear_speed: 0.15,
            angular_speeds: vec![-1.5, -0.75, 0.0, 0.75, 1.5],
        }
    }
}

impl ActionConfig {
    /// Number of actions.
    pub fn len(&self) -> usize {
        self.angular_speeds.len()
    }

    /// `true` when there is no action (an invalid configuration).
    pub fn is_empty(&self) -> bool {
        self.angular_speeds.is_empty()
    }

    /// The command (linear m/s, angular rad/s) of action `action`.
    pub fn command(&self, action: usize) -> Result<(f64, f64), RlError> {
        self.angular_speeds
            .get(action)
            .map(|&w| (self.linear_speed, w))
            .ok_or(RlError::Action {
                action,
                n_actions: self.len(),
            })
    }

    /// Checks that the action space is usable.
    pub fn validate(&self) -> Result<(), RlError> {
        if !self.linear_speed.is_finite() {
            return Err(RlError::config(
                "actions.linear_speed",
                self.linear_speed,
                "must be finite",
            ));
        }
        if self.angular_speeds.is_empty() || self.angular_speeds.len() > 255 {
            return Err(RlError::config(
                "actions.angular_speeds",
                format!("{:?}", self.angular_speeds),
                "needs between 1 and 255 actions",
            ));
        }
        if let Some(w) = self.angular_speeds.iter().find(|w| !w.is_finite()) {
            return Err(RlError::config(
                "actions.angular_speeds",
                w,
                "every angular speed must be finite",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_one() {
        let a = ActionConfig::default();
        assert_eq!(a.len(), 5);
        assert_eq!(a.command(0).unwrap(), (0.15, -1.5));
        assert_eq!(a.command(2).unwrap(), (0.15, 0.0));
        assert_eq!(a.command(4).unwrap(), (0.15, 1.5));
        assert!(matches!(a.command(5), Err(RlError::Action { action: 5, .. })));
    }
}
