//! `navigate_node`: drives the robot to goals with a trained model.
//!
//! # Interface
//!
//! | name | type | |
//! |---|---|---|
//! | `~scan_topic` (`scan`) | sensor_msgs/LaserScan, sub | each new scan is one decision |
//! | `~odom_topic` (`odom`) | nav_msgs/Odometry, sub | the pose the model sees (odometry frame) |
//! | `~goal_topic` (`move_base_simple/goal`) | geometry_msgs/PoseStamped, sub | rviz's "2D Nav Goal"; position only |
//! | `~cmd_vel_topic` (`cmd_vel`) | geometry_msgs/Twist, pub | one command per scan; zero twist at the end |
//! | `~path` | nav_msgs/Path, pub, latched | the driven path of the current or last run |
//! | `~result` | std_msgs/String, pub, latched | JSON [`NavReport`] of each finished run |
//! | `gazebo/spawn_sdf_model` | gazebo_msgs/SpawnModel, client | the task's temporary obstacles (`~spawn_obstacles`) |
//!
//! Parameters: [`NavigateParams`].
//!
//! # Loop
//!
//! Each scan is paired with the odometry of the same instant (see
//! [`crate::nav::pairing`]), turned into an [`Observation`] and given to the
//! [`Navigator`], whose command is published at once. That works in every
//! `sim_node` mode: in realtime the simulator holds the command until the
//! next scan; in lockstep the command is what advances the simulator by one
//! period, after which it publishes the next scan, so the loop runs as fast
//! as both processes allow. The first command waits until `cmd_vel` has a
//! subscriber, since a command sent before the simulator connected would be
//! lost and, in lockstep, nothing would ever move.
//!
//! A run ends at the goal, on collision (the collision test the model was
//! trained with: the smallest laser range below `c_o`; the node sees no
//! simulator contacts), after `~max_steps` commands, or when a new goal
//! arrives. The robot is then stopped with one zero twist. The observation
//! that follows (in lockstep, the one the zero twist produced) is kept, so
//! that a goal clicked later starts from it at once: in lockstep nothing
//! else would come.

use super::convert::{isometry_from_pose, pose_from_pose2, time_from_secs};
use super::error::RosError;
use super::gazebo_msgs::{SpawnModel, SpawnModelReq};
use super::publish::Outlet;
use super::service_client::{CallOptions, ServiceTarget};
use super::throttle::Throttle;
use crate::model::{self, AlgorithmPair, ObstacleSpec, Pose2, TaskSpec};
use crate::nav::{
    check_result_file, load_policy, NavResult, NavStep, NavigateParams, Navigator, NavigatorConfig,
    PairQuality, Pairing, ScanData, StampedPose,
};
use crate::report::PathRecord;
use crate::rl::Observation;
use rosrust_msg::geometry_msgs::{PoseStamped, Twist};
use rosrust_msg::nav_msgs::{Odometry, Path as PathMsg};
use rosrust_msg::sensor_msgs::LaserScan;
use rosrust_msg::std_msgs::{Header, String as StringMsg};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, RecvTimeoutError, Sender};
use std::time::{Duration, Instant};

/// How long a scan waits for odometry at or after its stamp before the
/// newest older pose is used (odometry runs at 30 Hz in realtime).
const PAIR_WAIT: Duration = Duration::from_millis(300);
/// How long the first command waits for `cmd_vel` to get a subscriber.
const CONNECT_WAIT: Duration = Duration::from_secs(10);
/// How long to wait for `gazebo/spawn_sdf_model` to be advertised.
const SERVICE_WAIT: Duration = Duration::from_secs(5);
/// The path message is rebuilt at most this often while driving (wall
/// clock): in lockstep the loop runs at hundreds of steps per second.
const PATH_PERIOD: Duration = Duration::from_millis(200);

/// One temporary obstacle the node tried to spawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpawnedObstacle {
    /// Model name.
    pub name: String,
    /// Commands driven in the run before it was spawned.
    pub after_steps: u32,
    /// Whether `gazebo/spawn_sdf_model` succeeded.
    pub ok: bool,
    /// The service's status message (or why the call failed).
    pub message: String,
}

/// What `~result` and `~result_file` hold for each finished run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NavReport {
    /// Outcome, steps, metres, smoothness, start, end, goal.
    #[serde(flatten)]
    pub result: NavResult,
    /// The model file driven.
    pub model: PathBuf,
    /// The algorithm it was trained with (`pro_dueling`, `dqn`, ...).
    pub algorithm: String,
    /// Goal tolerance used, m.
    pub goal_tolerance_m: f64,
    /// Step limit used.
    pub max_steps: u32,
    /// Odometry frame of the poses.
    pub frame: String,
    /// The task (`~task`), if any.
    pub task: Option<String>,
    /// Temporary obstacles spawned during this run.
    pub obstacles: Vec<SpawnedObstacle>,
    /// The paper's path lengths for the task (the real-scene test), m.
    pub paper_path_length_m: Option<AlgorithmPair<f64>>,
    /// Wall-clock duration of the run, s.
    pub wall_time_s: f64,
}

/// What the rosrust callback threads hand to the main thread.
enum Event {
    Scan(ScanData),
    Odom { frame: String, pose: StampedPose },
    Goal { frame: String, goal: [f64; 2] },
    /// A message that could not be used, with the reason.
    Bad(String),
}

/// Reads the parameters, loads the model (and task) and runs until
/// shutdown, or until the first result with `~exit_after_result`.
pub fn run() -> Result<(), RosError> {
    super::loopback::loopback_unless_configured();
    rosrust::try_init("navigate_node").map_err(|e| {
        let master = std::env::var("ROS_MASTER_URI").unwrap_or_else(|_| "http://localhost:11311/".into());
        RosError::ros("connect to the ROS master at", &master, e)
    })?;
    super::logger::install();
    let (params, unknown) = NavigateParams::from_value(super::params::private_params())?;
    for key in unknown {
        rosrust::ros_warn!("navigate_node: unknown parameter ~{} ignored", key);
    }
    let root = params.package_root()?;
    check_result_file(&params, &root)?;
    let (policy, model_path) = load_policy(&params.model, &root)?;
    let task = load_task(&params, &root)?;
    let cfg = NavigatorConfig {
        goal_tolerance: params.goal_tolerance.unwrap_or(policy.config().reward.goal_distance),
        max_steps: params.max_steps,
    };
    rosrust::ros_info!(
        "navigate_node: model {} ({}), goal tolerance {} m, at most {} steps per goal",
        model_path.display(),
        policy.config().agent.algorithm.as_str(),
        cfg.goal_tolerance,
        cfg.max_steps
    );
    let (tx, rx) = mpsc::channel();
    let _subscriptions = subscribe(&params, &tx)?;
    let mut node = NavigateNode::new(params, root, Navigator::new(policy, cfg), model_path, task)?;
    node.run(&rx)
}


/// The task `~task` names in `~tasks_file`, if any.
fn load_task(params: &NavigateParams, package_root: &Path) -> Result<Option<TaskSpec>, RosError> {
    if params.task.is_empty() {
        return Ok(None);
    }
    let path = params.tasks_path(package_root);
    let tasks = model::load_tasks(&path)?;
    match model::find_task(&tasks, &params.task) {
        Some(t) => Ok(Some(t.clone())),
        None => Err(RosError::Param {
            name: "~task".into(),
            reason: format!(
                "no task {:?} in {} (known: {})",
                params.task,
                path.display(),
                tasks.iter().map(|t| t.name.as_str()).collect::<Vec<_>>().join(", ")
            ),
        }),
    }
}

fn stamp_ns(h: &Header) -> i64 {
    i64::from(h.stamp.sec) * 1_000_000_000 + i64::from(h.stamp.nsec)
}

/// Subscribes to scan, odometry and goals; the callbacks convert and
/// forward to the main thread.
fn subscribe(params: &NavigateParams, tx: &Sender<Event>) -> Result<Vec<rosrust::Subscriber>, RosError> {
    let mut subs = Vec::new();
    let t = tx.clone();
    let topic = params.scan_topic.clone();
    subs.push(
        rosrust::subscribe(&topic, 10, move |m: LaserScan| {
            let _ = t.send(Event::Scan(ScanData {
                stamp_ns: stamp_ns(&m.header),
                ranges: m.ranges,
                angle_min: m.angle_min,
                angle_increment: m.angle_increment,
                range_max: m.range_max,
            }));
        })
        .map_err(|e| RosError::ros("subscribe to", &topic, e))?,
    );
    let t = tx.clone();
    let topic = params.odom_topic.clone();
    subs.push(
        rosrust::subscribe(&topic, 100, move |m: Odometry| {
            let event = match isometry_from_pose(&m.pose.pose, "odom.pose.pose") {
                Ok(iso) => Event::Odom {
                    frame: m.header.frame_id.clone(),
                    pose: StampedPose { stamp_ns: stamp_ns(&m.header), pose: Pose2::from_isometry(&iso) },
                },
                Err(e) => Event::Bad(e.to_string()),
            };
            let _ = t.send(event);
        })
        .map_err(|e| RosError::ros("subscribe to", &topic, e))?,
    );
    let t = tx.clone();
    let topic = params.goal_topic.clone();
    subs.push(
        rosrust::subscribe(&topic, 10, move |m: PoseStamped| {
            let p = &m.pose.position;
            let event = if p.x.is_finite() && p.y.is_finite() {
                Event::Goal { frame: m.header.frame_id.clone(), goal: [p.x, p.y] }
            } else {
                Event::Bad(format!("goal ({}, {}) is not finite", p.x, p.y))
            };
            let _ = t.send(event);
        })
        .map_err(|e| RosError::ros("subscribe to", &topic, e))?,
    );
    Ok(subs)
}

/// The node's state, owned by the main thread.
struct NavigateNode {
    params: NavigateParams,
    /// The package folder relative names are resolved against.
    package_root: PathBuf,
    nav: Navigator,
    model_path: PathBuf,
    task: Option<TaskSpec>,
    pairing: Pairing,
    cmd_vel: rosrust::Publisher<Twist>,
    cmd_connected: bool,
    path_out: Outlet<PathMsg>,
    path_sent: Option<Instant>,
    result_out: Outlet<StringMsg>,
    /// Frame of the last odometry message (`odom` until one arrives).
    odom_frame: String,
    /// The newest observation no command has answered yet (kept while
    /// idle, so that a new goal can start from it).
    unanswered: Option<Observation>,
    /// When the last command went out, while its scan is awaited.
    awaiting: Option<Instant>,
    /// Obstacles still to spawn (once per node, during the first run that
    /// gets far enough).
    to_spawn: Vec<ObstacleSpec>,
    spawned: Vec<SpawnedObstacle>,
    run_started: Instant,
    scan_warning: Throttle,
    stale_warning: Throttle,
    bad_warning: Throttle,
    clearance_logged: bool,
    finished: bool,
}

impl NavigateNode {
    fn new(
        params: NavigateParams,
        package_root: PathBuf,
        nav: Navigator,
        model_path: PathBuf,
        task: Option<TaskSpec>,
    ) -> Result<Self, RosError> {
        let cmd_vel = rosrust::publish::<Twist>(&params.cmd_vel_topic, 10)
            .map_err(|e| RosError::ros("advertise", &params.cmd_vel_topic, e))?;
        let to_spawn = match (&task, params.spawn_obstacles) {
            (Some(t), true) => t.obstacles.clone(),
            _ => Vec::new(),
        };
        Ok(Self {
            path_out: Outlet::new("~path", 2, true)?,
            result_out: Outlet::new("~result", 10, true)?,
            cmd_vel,
            cmd_connected: false,
            path_sent: None,
            odom_frame: "odom".into(),
            pairing: Pairing::new(),
            unanswered: None,
            awaiting: None,
            to_spawn,
            spawned: Vec::new(),
            run_started: Instant::now(),
            scan_warning: Throttle::new(Duration::from_secs(5)),
            stale_warning: Throttle::new(Duration::from_secs(5)),
            bad_warning: Throttle::new(Duration::from_secs(5)),
            clearance_logged: false,
            finished: false,
            package_root,
            params,
            nav,
            model_path,
            task,
        })
    }

    fn run(&mut self, rx: &mpsc::Receiver<Event>) -> Result<(), RosError> {
        if let Some(goal) = self.params.goal.or(self.task.as_ref().map(|t| t.goal)) {
            self.start_goal(goal)?;
        } else {
            rosrust::ros_info!("navigate_node: waiting for a goal on {}", self.params.goal_topic);
        }
        while rosrust::is_ok() && !self.finished {
            let wait = if self.pairing.has_pending() { Duration::from_millis(20) } else { Duration::from_millis(100) };
            match rx.recv_timeout(wait) {
                Ok(e) => self.handle(e)?,
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => break,
            }
            // Whatever else queued up: only the newest scan is acted on.
            while let Ok(e) = rx.try_recv() {
                self.handle(e)?;
            }
            if let Some((obs, quality)) = self.pairing.take(Instant::now(), PAIR_WAIT) {
                if let PairQuality::Stale { offset_s } = quality {
                    if let Some(n) = self.stale_warning.ready() {
                        rosrust::ros_warn!(
                            "navigate_node: no odometry at the scan's stamp; using one {:.3} s older{}",
                            -offset_s,
                            suppressed(n)
                        );
                    }
                }
                self.on_observation(obs)?;
            }
            self.watchdog();
        }
        if self.finished {
            rosrust::shutdown();
        }
        Ok(())
    }

    fn handle(&mut self, e: Event) -> Result<(), RosError> {
        match e {
            Event::Scan(s) => {
                if self.pairing.push_scan(s, Instant::now()) && self.nav.is_running() {
                    rosrust::ros_info!("navigate_node: simulated time went back (a reset): the run starts over");
                    self.nav.restart();
                }
            }
            Event::Odom { frame, pose } => {
                if !frame.is_empty() {
                    self.odom_frame = frame;
                }
                self.pairing.push_odom(pose);
            }
            Event::Goal { frame, goal } => self.on_goal(&frame, goal)?,
            Event::Bad(reason) => {
                if let Some(n) = self.bad_warning.ready() {
                    rosrust::ros_warn!("navigate_node: message ignored: {}{}", reason, suppressed(n));
                }
            }
        }
        Ok(())
    }

    /// A goal from the goal topic: accepted in the odometry frame or one of
    /// `~goal_frames`, which coincide with it here.
    fn on_goal(&mut self, frame: &str, goal: [f64; 2]) -> Result<(), RosError> {
        let f = frame.trim_start_matches('/');
        let accepted = f.is_empty() || f == self.odom_frame || self.params.goal_frames.iter().any(|g| g == f);
        if !accepted {
            rosrust::ros_warn!(
                "navigate_node: goal ({:.2}, {:.2}) in frame {:?} refused: goals must be in {:?} or one of {:?} (no tf lookup is made)",
                goal[0],
                goal[1],
                frame,
                self.odom_frame,
                self.params.goal_frames
            );
            return Ok(());
        }
        self.start_goal(goal)
    }

    fn start_goal(&mut self, goal: [f64; 2]) -> Result<(), RosError> {
        let was_running = self.nav.is_running();
        if let Some(previous) = self.nav.set_goal(goal) {
            rosrust::ros_info!(
                "navigate_node: new goal: the run to ({:.2}, {:.2}) is preempted after {} steps, {:.2} m",
                previous.goal[0],
                previous.goal[1],
                previous.steps,
                previous.path_length_m
            );
            self.report(previous)?;
        }
        self.run_started = Instant::now();
        rosrust::ros_info!("navigate_node: goal ({:.2}, {:.2}) in frame {}", goal[0], goal[1], self.odom_frame);
        // A command is outstanding while a run was in progress: its scan
        // will start the new run. Otherwise start from the kept observation.
        if !was_running {
            if let Some(obs) = self.unanswered.take() {
                self.on_observation(obs)?;
            }
        }
        Ok(())
    }

    fn on_observation(&mut self, obs: Observation) -> Result<(), RosError> {
        self.awaiting = None;
        if !self.nav.is_running() {
            self.unanswered = Some(obs);
            return Ok(());
        }
        self.unanswered = None;
        let first = self.nav.path().is_empty();
        let step = self.nav.on_observation(&obs)?;
        if first {
            if let Some(goal) = self.nav.goal() {
                rosrust::ros_info!(
                    "navigate_node: driving from ({:.2}, {:.2}) to ({:.2}, {:.2}), {:.2} m away",
                    obs.pose.x,
                    obs.pose.y,
                    goal[0],
                    goal[1],
                    (goal[0] - obs.pose.x).hypot(goal[1] - obs.pose.y)
                );
            }
        }
        match step {
            None => {}
            Some(NavStep::Drive { linear, angular, .. }) => {
                self.maybe_spawn(obs.pose);
                self.send(linear, angular)?;
                self.awaiting = Some(Instant::now());
                let steps = self.nav.steps();
                if self.params.log_every > 0 && steps % self.params.log_every == 0 {
                    let to_go = self.nav.goal().map_or(f64::NAN, |g| (g[0] - obs.pose.x).hypot(g[1] - obs.pose.y));
                    rosrust::ros_info!(
                        "navigate_node: step {}: {:.2} m driven, {:.2} m to go",
                        steps,
                        self.nav.length_m(),
                        to_go
                    );
                }
                if self.path_sent.map_or(true, |t| t.elapsed() >= PATH_PERIOD) {
                    self.publish_path(self.nav.path().to_vec())?;
                }
            }
            Some(NavStep::Finished(result)) => {
                self.send(0.0, 0.0)?;
                self.awaiting = Some(Instant::now());
                self.report(result)?;
                if self.params.exit_after_result {
                    self.finished = true;
                }
            }
        }
        Ok(())
    }

    /// Spawns the task's obstacles once `~spawn_after_steps` commands were
    /// driven, each when the robot is clear of it.
    fn maybe_spawn(&mut self, pose: Pose2) {
        if self.to_spawn.is_empty() {
            return;
        }
        let driven = self.nav.steps().saturating_sub(1);
        if driven < self.params.spawn_after_steps {
            return;
        }
        let clearance = self.params.spawn_clearance;
        let (ready, waiting): (Vec<ObstacleSpec>, Vec<ObstacleSpec>) = std::mem::take(&mut self.to_spawn)
            .into_iter()
            .partition(|o| (o.pose[0] - pose.x).hypot(o.pose[1] - pose.y) >= clearance);
        if !waiting.is_empty() && !self.clearance_logged {
            rosrust::ros_info!(
                "navigate_node: the robot is within {} m of {}: spawning it later",
                clearance,
                waiting.iter().map(|o| o.name.as_str()).collect::<Vec<_>>().join(", ")
            );
            self.clearance_logged = true;
        }
        self.to_spawn = waiting;
        for o in ready {
            let (ok, message) = spawn(&o);
            if ok {
                rosrust::ros_info!(
                    "navigate_node: spawned temporary obstacle {} at ({:.2}, {:.2}) after {} steps",
                    o.name,
                    o.pose[0],
                    o.pose[1],
                    driven
                );
            } else {
                rosrust::ros_warn!("navigate_node: could not spawn {}: {}", o.name, message);
            }
            self.spawned.push(SpawnedObstacle { name: o.name.clone(), after_steps: driven, ok, message });
        }
    }

    fn send(&mut self, linear: f64, angular: f64) -> Result<(), RosError> {
        if !self.cmd_connected {
            let t0 = Instant::now();
            while self.cmd_vel.subscriber_count() == 0 && t0.elapsed() < CONNECT_WAIT && rosrust::is_ok() {
                std::thread::sleep(Duration::from_millis(10));
            }
            if self.cmd_vel.subscriber_count() == 0 {
                rosrust::ros_warn!(
                    "navigate_node: nobody subscribes to {} after {:?}; sending anyway",
                    self.params.cmd_vel_topic,
                    CONNECT_WAIT
                );
            }
            self.cmd_connected = true;
        }
        let mut t = Twist::default();
        t.linear.x = linear;
        t.angular.z = angular;
        self.cmd_vel
            .send(t)
            .map_err(|e| RosError::ros("publish on", &self.params.cmd_vel_topic, e))
    }

    fn publish_path(&mut self, path: Vec<(Pose2, f64)>) -> Result<(), RosError> {
        let frame = self.odom_frame.clone();
        let stamp = path.last().map_or(rosrust::Time::default(), |(_, t)| time_from_secs(*t));
        self.path_out.publish_with(|seq| PathMsg {
            header: Header { seq, stamp, frame_id: frame.clone() },
            poses: path
                .iter()
                .enumerate()
                .map(|(i, (p, t))| PoseStamped {
                    header: Header { seq: i as u32, stamp: time_from_secs(*t), frame_id: frame.clone() },
                    pose: pose_from_pose2(*p),
                })
                .collect(),
        })?;
        self.path_sent = Some(Instant::now());
        Ok(())
    }

    /// Logs, publishes and (with `~result_file`) writes a finished run.
    fn report(&mut self, mut result: NavResult) -> Result<(), RosError> {
        let path = std::mem::take(&mut result.path);
        self.publish_path(path.clone())?;
        let paper = self.task.as_ref().and_then(|t| t.paper_path_length_m);
        let paper_note = paper.map_or(String::new(), |p| {
            format!("; paper: Pro-Dueling {} m, DQN {} m", p.pro_dueling, p.dqn)
        });
        rosrust::ros_info!(
            "navigate_node: {} after {} steps, {:.3} m driven (straight line {:.3} m, {:.2} m from the goal, turning {:.2} rad/m){}",
            result.outcome.as_str(),
            result.steps,
            result.path_length_m,
            result.straight_line_m,
            result.final_goal_distance_m,
            result.smoothness.turning_per_metre,
            paper_note
        );
        let report = NavReport {
            model: self.model_path.clone(),
            algorithm: self.nav.policy().config().agent.algorithm.as_str().to_string(),
            goal_tolerance_m: self.nav.config().goal_tolerance,
            max_steps: self.nav.config().max_steps,
            frame: self.odom_frame.clone(),
            task: self.task.as_ref().map(|t| t.name.clone()),
            obstacles: std::mem::take(&mut self.spawned),
            paper_path_length_m: paper,
            wall_time_s: self.run_started.elapsed().as_secs_f64(),
            result,
        };
        let json = serde_json::to_string_pretty(&report).map_err(|e| RosError::BadMessage {
            field: "~result".into(),
            reason: e.to_string(),
        })?;
        self.result_out.publish_with(|_| StringMsg { data: json.clone() })?;
        if !self.params.result_file.is_empty() {
            let file = model::resolve_relative(&self.params.result_file, &self.package_root);
            write_result(&file, &json, &report, &path)?;
            rosrust::ros_info!("navigate_node: result written to {}", file.display());
        }
        Ok(())
    }

    fn watchdog(&mut self) {
        if let Some(t) = self.awaiting {
            let waited = t.elapsed().as_secs_f64();
            if waited >= self.params.step_timeout {
                if let Some(n) = self.scan_warning.ready() {
                    rosrust::ros_warn!(
                        "navigate_node: no scan on {} for {:.1} s after the last command: is the simulator running (and not paused)?{}",
                        self.params.scan_topic,
                        waited,
                        suppressed(n)
                    );
                }
            }
        }
    }
}

/// Writes the JSON to `file` and the path as `report::PathRecord` CSV
/// beside it (see [`NavigateParams::path_file_for`]).
fn write_result(file: &Path, json: &str, report: &NavReport, path: &[(Pose2, f64)]) -> Result<(), RosError> {
    let io = |p: &Path, e: std::io::Error| RosError::File { path: p.to_path_buf(), reason: e.to_string() };
    if let Some(dir) = file.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    }
    std::fs::write(file, format!("{json}\n")).map_err(|e| io(file, e))?;
    let record = PathRecord {
        poses: path.iter().map(|(p, _)| *p).collect(),
        outcome: report.result.outcome.as_training_outcome(),
    };
    let csv = NavigateParams::path_file_for(file);
    std::fs::write(&csv, record.to_csv()).map_err(|e| io(&csv, e))
}

fn spawn(o: &ObstacleSpec) -> (bool, String) {
    // Our bounded client (service_client): rosrust's `wait_for_service` and
    // `Client::req` have no deadline on the master lookup, name resolution
    // or the answer, and retry a refused connect for 33 s.
    let name = "gazebo/spawn_sdf_model";
    let target = match ServiceTarget::new(name) {
        Ok(t) => t,
        Err(e) => return (false, e.to_string()),
    };
    let mut req = SpawnModelReq {
        model_name: o.name.clone(),
        model_xml: o.to_sdf(),
        reference_frame: "world".into(),
        ..Default::default()
    };
    // The obstacle's pose is in its SDF; the initial pose goes on top of it.
    req.initial_pose.orientation.w = 1.0;
    let opts = CallOptions { give_up_after: SERVICE_WAIT, ..CallOptions::default() };
    match target.call::<SpawnModel>(&req, &opts, &rosrust::is_ok) {
        Ok(res) => (res.success, res.status_message),
        Err(e) => (false, e.to_string()),
    }
}

fn suppressed(n: u64) -> String {
    if n == 0 {
        String::new()
    } else {
        format!(" ({n} more since the last warning)")
    }
}
