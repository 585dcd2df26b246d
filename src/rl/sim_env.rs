//! [`RobotEnv`] over the in-process simulator: the same environment the ROS
//! client offers, without ROS, so learning can be tested quickly and the ROS
//! overhead measured on its own.

use super::env::{Observation, RobotEnv};
use super::error::EnvError;
use crate::model::Pose2;
use crate::sim::{Scan, SimError, Simulator};

/// Options of [`SimEnv`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimEnvConfig {
    /// Simulated seconds per step (default: `0.2`, one period of the
    /// robot's 5 Hz laser, as `sim_node`'s lockstep mode).
    pub control_period: f64,
    /// Start every episode with the simulator's `reset_world` (models and
    /// their motions back to their start, new random draws) before the
    /// teleport, as the ROS client does for a task with moving obstacles
    /// (default: `false`).
    pub reset_world: bool,
}

impl Default for SimEnvConfig {
    fn default() -> Self {
        Self { control_period: 0.2, reset_world: false }
    }
}

/// The simulator as an environment: `reset` teleports the robot (time keeps
/// running, as after `/gazebo/set_model_state`; with `reset_world`, after
/// `/gazebo/reset_world`), `step` holds the command for
/// one control period and scans at its end.
pub struct SimEnv {
    sim: Simulator,
    cfg: SimEnvConfig,
    command: Option<(f64, f64)>,
}

impl SimEnv {
    /// Wraps a simulator. Fails on a non-positive or non-finite period.
    pub fn new(sim: Simulator, cfg: SimEnvConfig) -> Result<Self, EnvError> {
        if !(cfg.control_period.is_finite() && cfg.control_period > 0.0) {
            return Err(EnvError::Backend {
                backend: "sim".into(),
                message: format!("control_period = {} s: must be finite and > 0", cfg.control_period),
            });
        }
        Ok(Self { sim, cfg, command: None })
    }

    /// The wrapped simulator (to add obstacles, read contacts, ...).
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    /// The wrapped simulator, mutable.
    pub fn simulator_mut(&mut self) -> &mut Simulator {
        &mut self.sim
    }

    fn observe(&mut self) -> Observation {
        let Scan { ranges, angle_min, angle_increment, range_max, .. } = self.sim.scan();
        Observation {
            ranges,
            angle_min,
            angle_increment,
            range_max,
            pose: self.sim.robot_pose(),
            collided: self.sim.in_collision(),
            time: self.sim.time(),
        }
    }
}

fn backend(e: SimError) -> EnvError {
    EnvError::Backend { backend: "sim".into(), message: e.to_string() }
}

impl RobotEnv for SimEnv {
    fn reset(&mut self, start: Pose2, _goal: [f64; 2]) -> Result<Observation, EnvError> {
        if !(start.x.is_finite() && start.y.is_finite() && start.yaw.is_finite()) {
            return Err(backend(SimError::NonFinitePose { name: "start".into() }));
        }
        self.command = None;
        if self.cfg.reset_world {
            self.sim.reset_world();
        }
        self.sim.set_command(0.0, 0.0);
        self.sim.set_robot_pose(start);
        Ok(self.observe())
    }

    fn start_step(&mut self, linear: f64, angular: f64) -> Result<(), EnvError> {
        self.command = Some((linear, angular));
        Ok(())
    }

    fn finish_step(&mut self) -> Result<Observation, EnvError> {
        let Some((linear, angular)) = self.command.take() else {
            return Err(EnvError::InvalidObservation {
                reason: "finish_step without start_step".into(),
            });
        };
        // Out-of-limit commands are clamped and non-finite ones ignored by the
        // simulator; the learner only sends Table I commands.
        self.sim.set_command(linear, angular);
        self.sim.step(self.cfg.control_period);
        Ok(self.observe())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::{Algorithm, Outcome, RlConfig, Task, Trainer};
    use crate::model::fixtures;
    use crate::sim::SimConfig;

    fn open_world_env(seed: u64) -> SimEnv {
        let robot = fixtures::burger_robot();
        let world = fixtures::world("open", vec![fixtures::ground_plane()]);
        let cfg = SimConfig { seed, ..SimConfig::default() };
        SimEnv::new(Simulator::new(&robot, &world, cfg).unwrap(), SimEnvConfig::default()).unwrap()
    }

    #[test]
    fn a_step_is_one_control_period_and_reset_teleports() {
        let mut env = open_world_env(3);
        let o0 = env.reset(Pose2::new(1.0, -1.0, 0.5), [0.0, 0.0]).unwrap();
        assert_eq!(o0.pose, Pose2::new(1.0, -1.0, 0.5));
        let t0 = o0.time;
        let o1 = env.step(0.15, 0.0).unwrap();
        assert!((o1.time - t0 - 0.2).abs() < 1e-9, "{} -> {}", t0, o1.time);
        assert!(!o1.collided);
        assert_eq!(o1.ranges.len(), 61);
        assert!(env.finish_step().is_err(), "finish_step without a command must fail");
        assert!(SimEnv::new(env.sim, SimEnvConfig { control_period: f64::NAN, ..SimEnvConfig::default() }).is_err());
    }

    /// The whole learner on the simulator: in an open world, Pro-Dueling DQN
    /// with the paper's reward learns to reach a goal 1.2 m away, seeded.
    #[test]
    fn pro_dueling_learns_to_reach_a_goal_in_an_open_world() {
        let mut cfg = RlConfig::default();
        cfg.agent.algorithm = Algorithm::ProDueling;
        cfg.agent.exploration.decay = 0.85;
        let task = Task { start: Pose2::new(0.0, 0.0, 0.6), goal: [1.2, 0.0], max_steps: 120 };
        let mut tr = Trainer::new(cfg, task).unwrap();
        let mut env = open_world_env(0);
        tr.run(&mut env, 40, &mut |_| Ok(()), None).unwrap();
        let last = &tr.records()[30..];
        let goals = last.iter().filter(|r| r.outcome == Outcome::Goal).count();
        assert!(goals >= 7, "only {goals} of the last 10 episodes reached the goal: {:?}",
            last.iter().map(|r| r.outcome).collect::<Vec<_>>());
        let eval = tr.evaluate(&mut env).unwrap();
        assert_eq!(eval.outcome, Outcome::Goal, "{eval:?}");
        // 1.2 m minus the 0.2 m goal radius plus the turn; 2 m rules out
        // orbiting (the step limit allows 3.6 m).
        assert!(eval.path_length_m < 2.0, "greedy path {} m", eval.path_length_m);
    }
}
