//! The navigation logic without ROS: a trained [`Policy`] driven from one
//! observation to the next towards a goal, with the driven path, the step
//! count and the end of the run. `navigate_node` feeds it observations from
//! `scan` + `odom` and sends what it returns on `cmd_vel`; the tests feed it
//! the simulator directly.

use crate::model::Pose2;
use crate::report::metrics::{path_length, smoothness, Smoothness, MIN_SEGMENT_M};
use crate::rl::{Observation, Outcome, Policy, RlError};
use serde::{Deserialize, Serialize};

/// How a run towards a goal ended. Not [`Outcome`]: a navigation run can
/// also end because a new goal replaced it ([`NavOutcome::Preempted`]),
/// which no training episode can. The other three mean what they mean in
/// training ([`NavOutcome::as_training_outcome`]) and serialize to the same
/// words; `Goal` uses the navigator's `goal_tolerance` (by default the
/// model's `c_d`) and `Timeout` its `max_steps`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NavOutcome {
    /// Closer to the goal than the tolerance.
    Goal,
    /// The model's collision test fired (smallest laser range below the
    /// `c_o` it was trained with).
    Collision,
    /// `max_steps` commands without reaching the goal.
    Timeout,
    /// A new goal arrived before this one was reached.
    Preempted,
}

impl NavOutcome {
    /// `goal`, `collision`, `timeout` or `preempted`.
    pub fn as_str(self) -> &'static str {
        match self {
            NavOutcome::Goal => "goal",
            NavOutcome::Collision => "collision",
            NavOutcome::Timeout => "timeout",
            NavOutcome::Preempted => "preempted",
        }
    }

    /// The same end as an [`Outcome`], the learner's and the report's type
    /// (`None` for a preempted run, which neither knows).
    pub fn as_training_outcome(self) -> Option<Outcome> {
        match self {
            NavOutcome::Goal => Some(Outcome::Goal),
            NavOutcome::Collision => Some(Outcome::Collision),
            NavOutcome::Timeout => Some(Outcome::Timeout),
            NavOutcome::Preempted => None,
        }
    }
}

/// Limits of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NavigatorConfig {
    /// At the goal when closer than this, m.
    pub goal_tolerance: f64,
    /// Commands per goal before a timeout.
    pub max_steps: u32,
}

/// What one finished run did. Poses are in the odometry frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NavResult {
    pub outcome: NavOutcome,
    /// Goal `[x, y]`, m.
    pub goal: [f64; 2],
    /// Pose at the first observation of the run.
    pub start: Pose2,
    /// Pose at the last observation.
    pub end: Pose2,
    /// Commands sent (one per control period; the final stop not counted).
    pub steps: u32,
    /// Length of the driven path, m (straight segments between the poses of
    /// consecutive observations).
    pub path_length_m: f64,
    /// Straight-line distance from start to goal, m.
    pub straight_line_m: f64,
    /// Distance to the goal at the end, m.
    pub final_goal_distance_m: f64,
    /// How much the path turns (see `report::metrics`).
    pub smoothness: Smoothness,
    /// Simulated time from the first to the last observation, s.
    pub duration_s: f64,
    /// Pose and time (s) of every observation of the run, first = start
    /// (not in the JSON: `navigate_node` publishes it as a `nav_msgs/Path`
    /// and writes it as CSV).
    #[serde(skip)]
    pub path: Vec<(Pose2, f64)>,
}

/// The run in progress.
#[derive(Debug, Clone)]
struct Run {
    goal: [f64; 2],
    /// Pose and time (s) of every observation of the run, first = start.
    path: Vec<(Pose2, f64)>,
    steps: u32,
    length: f64,
}

/// What to do after an observation.
#[derive(Debug, Clone, PartialEq)]
pub enum NavStep {
    /// Send this command (linear m/s, angular rad/s) for the next period.
    Drive {
        linear: f64,
        angular: f64,
        /// The chosen action (Table I index).
        action: usize,
    },
    /// The run ended: stop the robot.
    Finished(NavResult),
}

/// A trained policy plus the run towards the current goal.
#[derive(Debug, Clone)]
pub struct Navigator {
    policy: Policy,
    cfg: NavigatorConfig,
    run: Option<Run>,
}

fn dist(a: &Pose2, b: &Pose2) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

fn goal_dist(p: &Pose2, g: [f64; 2]) -> f64 {
    (p.x - g[0]).hypot(p.y - g[1])
}

impl Navigator {
    /// An idle navigator (no goal yet).
    pub fn new(policy: Policy, cfg: NavigatorConfig) -> Self {
        Self { policy, cfg, run: None }
    }

    /// The policy.
    pub fn policy(&self) -> &Policy {
        &self.policy
    }

    /// The limits.
    pub fn config(&self) -> &NavigatorConfig {
        &self.cfg
    }

    /// True while driving towards a goal.
    pub fn is_running(&self) -> bool {
        self.run.is_some()
    }

    /// The goal of the run in progress.
    pub fn goal(&self) -> Option<[f64; 2]> {
        self.run.as_ref().map(|r| r.goal)
    }

    /// Commands sent in the run in progress (0 when idle).
    pub fn steps(&self) -> u32 {
        self.run.as_ref().map_or(0, |r| r.steps)
    }

    /// Metres driven in the run in progress (0 when idle).
    pub fn length_m(&self) -> f64 {
        self.run.as_ref().map_or(0.0, |r| r.length)
    }

    /// Poses and times (s) of the run in progress, first = start.
    pub fn path(&self) -> &[(Pose2, f64)] {
        self.run.as_ref().map_or(&[], |r| &r.path)
    }

    /// Starts a run towards `goal` (odometry frame, m); the next observation
    /// is its start. A run in progress ends as [`NavOutcome::Preempted`] and
    /// its result is returned.
    pub fn set_goal(&mut self, goal: [f64; 2]) -> Option<NavResult> {
        let previous = self.finish(NavOutcome::Preempted);
        self.run = Some(Run { goal, path: Vec::new(), steps: 0, length: 0.0 });
        previous
    }

    /// Starts the run towards the current goal over (after the simulator was
    /// reset: the path so far no longer connects to the robot).
    pub fn restart(&mut self) {
        if let Some(r) = &mut self.run {
            *r = Run { goal: r.goal, path: Vec::new(), steps: 0, length: 0.0 };
        }
    }

    /// Ends the run in progress now, if any.
    pub fn finish(&mut self, outcome: NavOutcome) -> Option<NavResult> {
        let run = self.run.take()?;
        let (end, t_end) = run.path.last().copied().unwrap_or((Pose2::default(), 0.0));
        let (start, t_start) = run.path.first().copied().unwrap_or((end, t_end));
        let points: Vec<[f64; 2]> = run.path.iter().map(|(p, _)| [p.x, p.y]).collect();
        Some(NavResult {
            outcome,
            goal: run.goal,
            start,
            end,
            steps: run.steps,
            path_length_m: path_length(&points),
            straight_line_m: goal_dist(&start, run.goal),
            final_goal_distance_m: goal_dist(&end, run.goal),
            smoothness: smoothness(&points, MIN_SEGMENT_M),
            duration_s: t_end - t_start,
            path: run.path,
        })
    }

    /// Takes one observation (pose in the goal's frame): `None` when idle,
    /// else the command for the next period or the end of the run. The end
    /// tests run in the learner's order: collision (the policy's own test,
    /// as in training), then goal (within the tolerance), then the step
    /// limit.
    pub fn on_observation(&mut self, obs: &Observation) -> Result<Option<NavStep>, RlError> {
        let Some(run) = self.run.as_mut() else {
            return Ok(None);
        };
        if let Some((last, _)) = run.path.last() {
            run.length += dist(last, &obs.pose);
        }
        run.path.push((obs.pose, obs.time));
        let goal = run.goal;
        let steps = run.steps;
        let decision = self.policy.decide(obs, goal)?;
        let end = if decision.done == Some(Outcome::Collision) {
            Some(NavOutcome::Collision)
        } else if decision.features.goal_distance < self.cfg.goal_tolerance {
            Some(NavOutcome::Goal)
        } else if steps >= self.cfg.max_steps {
            Some(NavOutcome::Timeout)
        } else {
            None
        };
        if let Some(outcome) = end {
            return Ok(self.finish(outcome).map(NavStep::Finished));
        }
        if let Some(r) = self.run.as_mut() {
            r.steps += 1;
        }
        Ok(Some(NavStep::Drive {
            linear: decision.linear,
            angular: decision.angular,
            action: decision.action,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Pose2;
    use crate::rl::{RlConfig, Task, Trainer};
    use crate::model::fixtures;
    use crate::sim::{SimConfig, Simulator};

    /// An untrained but deterministic policy (the mechanics do not depend on
    /// what it learned).
    fn untrained() -> Policy {
        let task = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [1.0, 0.0], max_steps: 10 };
        let tr = Trainer::new(RlConfig::default(), task).unwrap();
        Policy::from_agent(tr.agent(), tr.config()).unwrap()
    }

    fn sim_with(models: Vec<crate::model::WorldModel>, start: Pose2) -> Simulator {
        let mut all = vec![fixtures::ground_plane()];
        all.extend(models);
        let world = fixtures::world("navigate", all);
        let cfg = SimConfig { spawn: start, laser_noise: false, ..SimConfig::default() };
        Simulator::new(&fixtures::burger_robot(), &world, cfg).unwrap()
    }

    fn observe(sim: &mut Simulator) -> Observation {
        let s = sim.scan();
        Observation {
            ranges: s.ranges,
            angle_min: s.angle_min,
            angle_increment: s.angle_increment,
            range_max: s.range_max,
            pose: sim.robot_pose(),
            collided: false,
            time: sim.time(),
        }
    }

    /// Drives `nav` in `sim` until the run ends (or `limit` observations).
    fn drive(nav: &mut Navigator, sim: &mut Simulator, limit: usize) -> (NavResult, usize) {
        for k in 0..limit {
            match nav.on_observation(&observe(sim)).unwrap() {
                Some(NavStep::Drive { linear, angular, .. }) => {
                    sim.set_command(linear, angular);
                    sim.step(0.2);
                }
                Some(NavStep::Finished(r)) => return (r, k + 1),
                None => panic!("navigator idle during a run"),
            }
        }
        panic!("run did not end in {limit} observations");
    }

    #[test]
    fn idle_without_a_goal() {
        let mut nav = Navigator::new(untrained(), NavigatorConfig { goal_tolerance: 0.2, max_steps: 5 });
        let mut sim = sim_with(vec![], Pose2::default());
        assert_eq!(nav.on_observation(&observe(&mut sim)).unwrap(), None);
        assert!(!nav.is_running());
    }

    #[test]
    fn timeout_counts_steps_and_metres() {
        let mut nav = Navigator::new(untrained(), NavigatorConfig { goal_tolerance: 0.2, max_steps: 7 });
        let mut sim = sim_with(vec![], Pose2::default());
        assert!(nav.set_goal([50.0, 0.0]).is_none());
        let (r, observations) = drive(&mut nav, &mut sim, 100);
        assert_eq!(r.outcome, NavOutcome::Timeout);
        assert_eq!(r.steps, 7);
        assert_eq!(observations, 8, "start + one observation per step");
        // Every action drives forward at 0.15 m/s: 7 periods of 0.2 s, a
        // little less along the chords of any arcs.
        assert!(r.path_length_m > 0.15 && r.path_length_m <= 7.0 * 0.03 + 1e-6, "{}", r.path_length_m);
        assert_eq!(r.start, Pose2::default());
        assert!((r.duration_s - 1.4).abs() < 1e-9, "{}", r.duration_s);
        assert!((r.straight_line_m - 50.0).abs() < 1e-12);
        assert!(!nav.is_running());
    }

    #[test]
    fn a_goal_within_the_tolerance_ends_at_once() {
        let mut nav = Navigator::new(untrained(), NavigatorConfig { goal_tolerance: 0.3, max_steps: 5 });
        let mut sim = sim_with(vec![], Pose2::new(1.0, 1.0, 0.0));
        nav.set_goal([1.2, 1.1]);
        let (r, _) = drive(&mut nav, &mut sim, 3);
        assert_eq!((r.outcome, r.steps), (NavOutcome::Goal, 0));
        assert!(r.final_goal_distance_m < 0.3 && r.path_length_m == 0.0);
    }

    #[test]
    fn a_wall_in_front_is_a_collision() {
        // A block whose face is 0.12 m ahead of the base (at most 0.16 m from
        // the laser, wherever on the robot it sits): below c_o = 0.18 m.
        let wall = fixtures::block("wall", 0.32, 0.0, 0.0, [0.4, 2.0, 0.5]);
        let mut nav = Navigator::new(untrained(), NavigatorConfig { goal_tolerance: 0.2, max_steps: 50 });
        let mut sim = sim_with(vec![wall], Pose2::default());
        nav.set_goal([3.0, 0.0]);
        let (r, _) = drive(&mut nav, &mut sim, 3);
        assert_eq!((r.outcome, r.steps), (NavOutcome::Collision, 0));
    }

    #[test]
    fn a_new_goal_preempts_and_restart_clears_the_path() {
        let mut nav = Navigator::new(untrained(), NavigatorConfig { goal_tolerance: 0.2, max_steps: 50 });
        let mut sim = sim_with(vec![], Pose2::default());
        nav.set_goal([5.0, 0.0]);
        for _ in 0..3 {
            if let Some(NavStep::Drive { linear, angular, .. }) = nav.on_observation(&observe(&mut sim)).unwrap() {
                sim.set_command(linear, angular);
                sim.step(0.2);
            }
        }
        assert_eq!(nav.steps(), 3);
        assert_eq!(nav.path().len(), 3);
        nav.restart();
        assert_eq!((nav.steps(), nav.path().len(), nav.length_m()), (0, 0, 0.0));
        assert_eq!(nav.goal(), Some([5.0, 0.0]));
        nav.on_observation(&observe(&mut sim)).unwrap();
        let r = nav.set_goal([-5.0, 0.0]).unwrap();
        assert_eq!((r.outcome, r.steps, r.goal), (NavOutcome::Preempted, 1, [5.0, 0.0]));
        assert_eq!(nav.goal(), Some([-5.0, 0.0]));
        assert_eq!(nav.steps(), 0);
    }

    /// The model shipped in `models/trained/` in the package's own worlds,
    /// robot and tasks, without ROS: what `navigate.launch` does by default.
    fn shipped(world: &str, start: Pose2, obstacles: &[crate::model::ObstacleSpec], goal: [f64; 2]) -> NavResult {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let search = crate::model::ModelSearchPath::from_env(root);
        let robot = crate::model::load_robot_with(&root.join("urdf/pro_dueling_burger.urdf"), &search).unwrap();
        let world = crate::model::load_world(&crate::model::resolve_world(world, root), &search).unwrap();
        let cfg = SimConfig { spawn: start, ..SimConfig::default() };
        let mut sim = Simulator::new(&robot, &world, cfg).unwrap();
        let (policy, _) = crate::nav::load_policy("models/trained/pro_dueling_random_tasks", root).unwrap();
        let tolerance = policy.config().reward.goal_distance;
        let mut nav = Navigator::new(policy, NavigatorConfig { goal_tolerance: tolerance, max_steps: 1000 });
        nav.set_goal(goal);
        for _ in 0..1001 {
            if nav.steps() == 10 {
                for o in obstacles {
                    if sim.model(&o.name).is_none() {
                        sim.add_model(&o.to_world_model()).unwrap();
                    }
                }
            }
            match nav.on_observation(&observe(&mut sim)).unwrap() {
                Some(NavStep::Drive { linear, angular, .. }) => {
                    sim.set_command(linear, angular);
                    sim.step(0.2);
                }
                Some(NavStep::Finished(r)) => return r,
                None => unreachable!("running"),
            }
        }
        panic!("no end after 1000 steps");
    }

    #[test]
    fn the_shipped_model_drives_to_goals_in_the_open() {
        for goal in [[2.0, 1.0], [-2.0, 1.5], [3.0, -3.0]] {
            let r = shipped("empty", Pose2::default(), &[], goal);
            assert_eq!(r.outcome, NavOutcome::Goal, "to {goal:?}: {r:?}");
            assert!(r.path_length_m < 1.6 * r.straight_line_m, "to {goal:?}: {} m", r.path_length_m);
        }
    }

    #[test]
    fn the_shipped_model_passes_the_corridor_with_its_temporary_obstacles() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let tasks = crate::model::load_tasks(&root.join("config/tasks.yaml")).unwrap();
        let t = crate::model::find_task(&tasks, "corridor").unwrap();
        assert_eq!(t.obstacles.len(), 2);
        let r = shipped("corridor", t.start_pose(), &t.obstacles, t.goal);
        assert_eq!(r.outcome, NavOutcome::Goal, "{r:?}");
        // The straight line (7.5 m) is blocked by both obstacles.
        assert!(r.path_length_m > 7.5 && r.path_length_m < 10.0, "{} m", r.path_length_m);
    }

    #[test]
    fn outcomes_have_their_names() {
        let names: Vec<&str> = [NavOutcome::Goal, NavOutcome::Collision, NavOutcome::Timeout, NavOutcome::Preempted]
            .iter()
            .map(|o| o.as_str())
            .collect();
        assert_eq!(names, ["goal", "collision", "timeout", "preempted"]);
        let json = serde_json::to_string(&NavOutcome::Preempted).unwrap();
        assert_eq!(json, "\"preempted\"");
        assert_eq!(NavOutcome::Goal.as_training_outcome(), Some(Outcome::Goal));
        assert_eq!(NavOutcome::Preempted.as_training_outcome(), None);
    }
}
