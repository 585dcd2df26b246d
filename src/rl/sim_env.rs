//! [`RobotEnv`] over the in-process simulator (no ROS): the same contract the
//! ROS environment client implements, so learning can be tested quickly and
//! the ROS overhead measured separately.
//!
//! One `step` = one control period (default 0.2 s, a 5 Hz laser as in
//! TurtleBot3's Gazebo model): set the command, advance the simulator, then
//! read the scan. The pose is the simulator's ground truth in the world frame,
//! which is what Gazebo's diff-drive plugin publishes as odometry with
//! `odometrySource world` (TurtleBot3's setting).

use super::env::{Observation, RobotEnv};
use super::error::{EnvError, RlError};
use crate::model::Pose2;
use crate::sim::{CommandStatus, Simulator};

/// The simulator seen as a [`RobotEnv`].
pub struct SimEnv {
    sim: Simulator,
    control_period: f64,
}

impl SimEnv {
    /// Wraps `sim`; each [`RobotEnv::step`] advances it by `control_period`
    /// seconds.
    pub fn new(sim: Simulator, control_period: f64) -> Result<Self, RlError> {
        if !(control_period.is_finite() && control_period > 0.0) {
            return Err(RlError::config(
                "control_period",
                control_period,
                "must be a positive number of seconds",
            ));
        }
        Ok(Self {
            sim,
            control_period,
        })
    }

    /// The simulator.
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    /// The simulator, mutable (to add obstacles, reseed, ...).
    pub fn simulator_mut(&mut self) -> &mut Simulator {
        &mut self.sim
    }

    /// Seconds per step.
    pub fn control_period(&self) -> f64 {
        self.control_period
    }

    fn observe(&mut self) -> Observation {
        let scan = self.sim.scan();
        Observation {
            ranges: scan.ranges,
            angle_min: scan.angle_min,
            angle_increment: scan.angle_increment,
            range_max: scan.range_max,
            pose: self.sim.robot_pose(),
            collided: self.sim.in_collision(),
            time: self.sim.time(),
        }
    }
}

impl RobotEnv for SimEnv {
    /// Gazebo's `reset_simulation` followed by `set_model_state` of the robot
    /// to `start`. The goal is not part of the simulation (nothing to place).
    fn reset(&mut self, start: Pose2, _goal: [f64; 2]) -> Result<Observation, EnvError> {
        if !(start.x.is_finite() && start.y.is_finite() && start.yaw.is_finite()) {
            return Err(EnvError::Backend {
                backend: "sim".into(),
                message: format!("non-finite start pose {start:?}"),
            });
        }
        self.sim.reset();
        self.sim.set_robot_pose(start);
        Ok(self.observe())
    }

    fn step(&mut self, linear: f64, angular: f64) -> Result<Observation, EnvError> {
        if let CommandStatus::Ignored = self.sim.set_command(linear, angular) {
            return Err(EnvError::Backend {
                backend: "sim".into(),
                message: format!("command ({linear}, {angular}) ignored: not finite"),
            });
        }
        self.sim.step(self.control_period);
        Ok(self.observe())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{fixtures, SimConfig};

    fn env(obstacles: Vec<crate::model::WorldModel>) -> SimEnv {
        let mut models = vec![fixtures::ground_plane()];
        models.extend(obstacles);
        let world = fixtures::world("test", models);
        let sim = Simulator::new(&fixtures::burger_robot(), &world, SimConfig::default()).unwrap();
        SimEnv::new(sim, 0.2).unwrap()
    }

    #[test]
    fn reset_places_robot_and_steps_advance_time() {
        let mut e = env(vec![]);
        let obs = e.reset(Pose2::new(1.0, -0.5, 0.3), [2.0, 2.0]).unwrap();
        assert!((obs.pose.x - 1.0).abs() < 1e-9 && (obs.pose.y + 0.5).abs() < 1e-9);
        assert_eq!(obs.time, 0.0);
        assert!(!obs.ranges.is_empty() && obs.range_max > 0.0);
        assert!(!obs.collided);
        let mut last = obs;
        for _ in 0..10 {
            last = e.step(0.15, 0.0).unwrap();
        }
        assert!((last.time - 2.0).abs() < 1e-9);
        let moved = (last.pose.x - 1.0).hypot(last.pose.y + 0.5);
        // At most 0.15 m/s for 2 s; the wheels need a moment to accelerate.
        assert!(moved > 0.2 && moved <= 0.3 + 1e-6, "moved {moved}");
        assert!(e.step(f64::NAN, 0.0).is_err());
        assert!(e.reset(Pose2::new(f64::NAN, 0.0, 0.0), [0.0, 0.0]).is_err());
    }

    #[test]
    fn obstacle_seen_and_collision_reported() {
        let mut e = env(vec![fixtures::cylinder("post", 0.5, 0.0, 0.15, 0.5)]);
        let obs = e.reset(Pose2::new(0.0, 0.0, 0.0), [2.0, 0.0]).unwrap();
        let mut builder = crate::rl::StateBuilder::new(Default::default()).unwrap();
        let (mut raw, mut input) = (vec![0.0; 14], vec![0.0; 14]);
        let f = builder.build(&obs, [2.0, 0.0], &mut raw, &mut input).unwrap();
        // The post is straight ahead: front sectors 5 and 6 see it at
        // about 0.5 - 0.15 m (the laser sits a little behind the centre).
        assert!(raw[5] < 0.45 && raw[6] < 0.45, "{raw:?}");
        assert!(raw[0] > 1.0 && raw[11] > 1.0, "{raw:?}");
        assert!(f.min_range < 0.45);
        let mut collided = false;
        for _ in 0..30 {
            if e.step(0.15, 0.0).unwrap().collided {
                collided = true;
                break;
            }
        }
        assert!(collided);
    }

    /// A short seeded Pro-Dueling run in an obstacle-free world: the goal is
    /// 1.2 m away, 34 degrees to the right of the start heading. Defaults of
    /// `config/agent.yaml` except a faster exploration decay and a shorter
    /// episode, to fit a unit test. (With `reward.scale: 1`, i.e. Q-values in
    /// the hundreds, this budget reaches the goal in about 2 of the last 10
    /// episodes: the reason for the default scale.)
    #[test]
    fn pro_dueling_learns_open_world_goal() {
        use crate::rl::{Outcome, RlConfig, Task, Trainer};
        let mut cfg = RlConfig::default();
        cfg.agent.exploration.decay = 0.85;
        let task = Task { start: Pose2::new(0.0, 0.0, 0.6), goal: [1.2, 0.0], max_steps: 120 };
        let mut e = env(vec![]);
        let mut tr = Trainer::new(cfg, task).unwrap();
        let mut outcomes = Vec::new();
        tr.run(&mut e, 40, &mut |r| {
            outcomes.push(r.outcome);
            Ok(())
        }, None)
        .unwrap();
        let last_goals = outcomes[30..].iter().filter(|o| **o == Outcome::Goal).count();
        assert!(last_goals >= 7, "goals in the last 10 episodes: {last_goals}, outcomes {outcomes:?}");
        let eval = tr.evaluate(&mut e).unwrap();
        assert_eq!(eval.outcome, Outcome::Goal, "{eval:?}");
        // Straight-line distance 1.2 m minus the 0.2 m goal radius, plus the
        // turn towards the goal; 2 m rules out orbiting (the step limit
        // allows 3.6 m) while leaving room for a short, unpolished policy.
        assert!(eval.path_length_m < 2.0, "path {} m", eval.path_length_m);
    }
}
