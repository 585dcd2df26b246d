//! The trainer's environment over ROS: [`RobotEnv`] implemented with the
//! topics and services a Gazebo training script uses, so the learner talks to
//! `sim_node` (or Gazebo) exactly as the paper's agent talks to Gazebo.
//!
//! Per step, on persistent topic connections: publish `cmd_vel`, then wait for
//! the next `scan` and an `odom` at least as new. In `sim_node`'s lockstep mode
//! the pair carries one stamp, exactly one control period later; in realtime
//! mode (and with Gazebo) the next scan arrives at the laser rate and the
//! newest odometry goes with it. Per episode, on services (a new TCP connection
//! each, about 0.3 ms, so never per step): `/gazebo/set_model_state` teleports
//! the robot to the start and moves the goal model, which is spawned once with
//! `/gazebo/spawn_sdf_model`.
//!
//! Collisions: the client reports no contacts (`Observation::collided` is
//! `false`); the paper's rule (minimum laser range below `c_o`) ends the
//! episode. For a round footprint with the laser at its centre covering the
//! front 180 degrees and a robot that always drives forwards, the two agree.
//!
//! A simulator that stops answering is reported (a warning naming the topic
//! every `warn_after_s`); the step fails with [`EnvError::Timeout`] after
//! `give_up_after_s`, and the train node waits for the simulator to come back
//! and runs the episode again. While the topics are silent the client
//! subscribes to them again at each warning, since rosrust never retries a
//! publisher connection that failed ([`RosEnv::resubscribe`]).

use super::convert::{pose_from_pose2, isometry_from_pose, secs_from_time};
use super::gazebo_msgs::{ModelState, SetModelState, SetModelStateReq, SpawnModel, SpawnModelReq};
use super::service_client::{CallError, CallOptions, ServiceTarget};
use crate::model::Pose2;
use crate::rl::{EnvError, Observation, RobotEnv};
use rosrust_msg::geometry_msgs::Twist;
use rosrust_msg::nav_msgs::Odometry;
use rosrust_msg::sensor_msgs::LaserScan;
use rosrust::ServicePair;
use rosrust_msg::std_srvs::{Empty, EmptyReq};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// How the robot is put back at the start of an episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ResetMethod {
    /// `/gazebo/set_model_state` on the robot: simulated time keeps running.
    SetModelState,
    /// `/gazebo/reset_simulation` (time back to 0, robot at its spawn pose),
    /// then `set_model_state` to the episode's start.
    ResetSimulation,
    /// `/gazebo/reset_world` (models, and their motions, back to their start
    /// with new random draws; time keeps running), then `set_model_state`:
    /// what train_node uses for a task with moving obstacles.
    ResetWorld,
}

/// Options of [`RosEnv`] (`~env/...` parameters of `train_node`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RosEnvConfig {
    /// Velocity command topic (default: `cmd_vel`, relative to the node's
    /// namespace like every name here).
    pub cmd_vel_topic: String,
    /// Laser topic (default: `scan`).
    pub scan_topic: String,
    /// Odometry topic (default: `odom`).
    pub odom_topic: String,
    /// Namespace of the Gazebo services (default: `gazebo`, resolved in the
    /// node's namespace, so `ns:=env0` gives `/env0/gazebo/...`).
    pub gazebo_ns: String,
    /// The robot's model name in the simulator (default: `pro_dueling_burger`,
    /// the URDF's name, which sim_node uses unless `~robot_name` says
    /// otherwise).
    pub robot_model: String,
    /// Name of the goal marker model (default: `goal`, drawn as a grey box).
    pub goal_model: String,
    /// SDF of the goal model, spawned when it does not exist yet (default:
    /// empty = a 0.2 m grey box without collision).
    pub goal_sdf: String,
    /// How episodes start (default: `set_model_state`).
    pub reset: ResetMethod,
    /// `true` when the simulator runs in lockstep (default: `true`): no stop
    /// command is sent before a teleport, since in lockstep every `cmd_vel`
    /// advances time.
    pub lockstep: bool,
    /// Seconds of silence after which a warning names the silent topic
    /// (default: `2.0`).
    pub warn_after_s: f64,
    /// Seconds of silence after which the step fails (default: `30.0`).
    pub give_up_after_s: f64,
    /// How close (m, rad) the odometry must be to the start pose after a
    /// teleport to count as the episode's first observation (default: `0.01`).
    pub reset_tolerance: f64,
}

impl Default for RosEnvConfig {
    fn default() -> Self {
        Self {
            cmd_vel_topic: "cmd_vel".into(),
            scan_topic: "scan".into(),
            odom_topic: "odom".into(),
            gazebo_ns: "gazebo".into(),
            robot_model: "pro_dueling_burger".into(),
            goal_model: "goal".into(),
            goal_sdf: String::new(),
            reset: ResetMethod::SetModelState,
            lockstep: true,
            warn_after_s: 2.0,
            give_up_after_s: 30.0,
            reset_tolerance: 0.01,
        }
    }
}

/// The default goal model: a grey 0.2 m box the laser does not see.
fn default_goal_sdf(name: &str) -> String {
    format!(
        "<sdf version='1.6'><model name='{name}'><static>true</static><link name='link'>\
         <visual name='visual'><geometry><box><size>0.2 0.2 0.2</size></box></geometry>\
         <material><ambient>0.5 0.5 0.5 1</ambient><diffuse>0.5 0.5 0.5 1</diffuse></material>\
         </visual></link></model></sdf>"
    )
}

/// The latest messages, filled by rosrust's callback threads.
#[derive(Default)]
struct Inbox {
    scan: Option<LaserScan>,
    scans: u64,
    /// Stamp (s) and pose of the newest odometry.
    odom: Option<(f64, Pose2)>,
    odoms: u64,
    /// Set when a scan's stamp is earlier than the one before: the simulator
    /// was restarted (or reset to time 0), so models placed before (the goal)
    /// may be gone. Cleared by the next reset.
    clock_went_back: bool,
}

impl Inbox {
    fn record_scan(&mut self, scan: LaserScan) {
        if self.scan.as_ref().is_some_and(|s| s.header.seq == scan.header.seq && s.header.stamp == scan.header.stamp) {
            // The same message again: a latched scan re-delivered to a new
            // subscription (RosEnv::resubscribe) is not a new observation.
            return;
        }
        let before = self.scan.as_ref().map(|s| secs_from_time(s.header.stamp));
        if before.is_some_and(|b| clock_went_back(b, secs_from_time(scan.header.stamp)).is_some()) {
            self.clock_went_back = true;
        }
        self.scan = Some(scan);
        self.scans += 1;
    }
}

struct Shared {
    inbox: Mutex<Inbox>,
    arrived: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, Inbox> {
        // A panicking callback thread cannot leave the inbox half-written
        // (every field is assigned whole), so a poisoned lock is still usable.
        self.inbox.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// The environment client. Construct after `rosrust::init`.
pub struct RosEnv {
    cfg: RosEnvConfig,
    shared: Arc<Shared>,
    /// The command publisher (`None` only inside [`RosEnv::readvertise`]).
    cmd: Option<rosrust::Publisher<Twist>>,
    /// The scan and odometry subscriptions (dropped and made again by
    /// [`RosEnv::resubscribe`]).
    subs: Option<(rosrust::Subscriber, rosrust::Subscriber)>,
    /// Scans counted, and the newest scan's stamp (s), when the current step
    /// was sent.
    sent_at_scan: Option<(u64, f64)>,
    goal_placed: Option<[f64; 2]>,
}

/// Why a step's scan stamped `now` (s) cannot follow one stamped `before`:
/// the simulator's clock went back, so it was restarted (or reset) while the
/// step was under way.
fn clock_went_back(before: f64, now: f64) -> Option<String> {
    (now + 1e-6 < before).then(|| {
        format!(
            "the simulator's clock went back from {before:.3} s to {now:.3} s during a step: it was restarted, so this episode cannot go on"
        )
    })
}

fn backend(message: String) -> EnvError {
    EnvError::Backend { backend: "ros".into(), message }
}

/// Advertises the command topic.
fn advertise_command(cfg: &RosEnvConfig) -> Result<rosrust::Publisher<Twist>, EnvError> {
    rosrust::publish(&cfg.cmd_vel_topic, 10).map_err(|e| backend(format!("cannot advertise {}: {e}", cfg.cmd_vel_topic)))
}

/// Subscribes to the scan and odometry topics, feeding `shared`'s inbox.
fn subscribe_observations(
    cfg: &RosEnvConfig,
    shared: &Arc<Shared>,
) -> Result<(rosrust::Subscriber, rosrust::Subscriber), EnvError> {
    let s = Arc::clone(shared);
    let scan_sub = rosrust::subscribe(&cfg.scan_topic, 10, move |m: LaserScan| {
        s.lock().record_scan(m);
        s.arrived.notify_all();
    })
    .map_err(|e| backend(format!("cannot subscribe to {}: {e}", cfg.scan_topic)))?;
    let s = Arc::clone(shared);
    let odom_sub = rosrust::subscribe(&cfg.odom_topic, 10, move |m: Odometry| {
        let Ok(iso) = isometry_from_pose(&m.pose.pose, "odom.pose.pose") else {
            return; // a non-finite pose is not an observation; the step waits on
        };
        let mut inbox = s.lock();
        inbox.odom = Some((secs_from_time(m.header.stamp), Pose2::from_isometry(&iso)));
        inbox.odoms += 1;
        drop(inbox);
        s.arrived.notify_all();
    })
    .map_err(|e| backend(format!("cannot subscribe to {}: {e}", cfg.odom_topic)))?;
    Ok((scan_sub, odom_sub))
}

/// A failed service call as the learner sees it: a timeout stays one (the
/// trainer gives the episode up and waits for the simulator).
fn env_error(e: CallError) -> EnvError {
    match e {
        CallError::Timeout { service, waited_s, last } => {
            EnvError::Timeout { what: format!("service {service} ({last})"), waited_s }
        }
        CallError::Stopped { .. } => backend("ROS is shutting down".into()),
        e => backend(e.to_string()),
    }
}

fn near(a: Pose2, b: Pose2, tol: f64) -> bool {
    let dyaw = crate::sim::wrap_angle(a.yaw - b.yaw);
    (a.x - b.x).abs() <= tol && (a.y - b.y).abs() <= tol && dyaw.abs() <= tol
}

impl RosEnv {
    /// Subscribes and advertises. Does not wait for the simulator: the first
    /// reset does, with warnings.
    pub fn new(cfg: RosEnvConfig) -> Result<Self, EnvError> {
        let shared = Arc::new(Shared { inbox: Mutex::new(Inbox::default()), arrived: Condvar::new() });
        let subs = Some(subscribe_observations(&cfg, &shared)?);
        let cmd = Some(advertise_command(&cfg)?);
        Ok(Self {
            cfg,
            shared,
            cmd,
            subs,
            sent_at_scan: None,
            goal_placed: None,
        })
    }

    /// Drops the scan and odometry subscriptions and makes them again.
    ///
    /// rosrust 0.9.12 counts a publisher as connected as soon as it has
    /// asked for the TCP connection: if that connection then fails (the
    /// publisher was not listening yet, or went away), the subscription
    /// stays silent for good and rosrust never tries again; a publisher
    /// update from the master for the same URI is skipped as already
    /// connected. Only a new subscription, made after the last handle to
    /// the topic is gone, connects anew. The sim's `scan` and `odom` are
    /// latched in lockstep, so the new subscription gets the current
    /// observation; a re-delivered scan is not counted twice
    /// (`Inbox::record_scan`).
    fn resubscribe(&mut self) -> Result<(), EnvError> {
        self.subs = None; // the old handles first, or rosrust keeps the old connection
        self.subs = Some(subscribe_observations(&self.cfg, &self.shared)?);
        Ok(())
    }

    /// Withdraws the command topic and advertises it again: the other side
    /// of [`Self::resubscribe`]. A simulator (rosrust, like this node) whose
    /// connection to this publisher failed counts it as connected and never
    /// tries again; the master's update without this node, then the one with
    /// it, make it connect anew.
    fn readvertise(&mut self) -> Result<(), EnvError> {
        self.cmd = None; // unregisters: the last handle to the topic
        std::thread::sleep(Duration::from_millis(100));
        self.cmd = Some(advertise_command(&self.cfg)?);
        Ok(())
    }

    fn service(&self, name: &str) -> String {
        format!("{}/{}", self.cfg.gazebo_ns.trim_end_matches('/'), name)
    }

    /// Bounds for one service call: each attempt to reach the service
    /// within `warn_after_s` (a warning naming the service after a failed
    /// one), the whole call within `give_up_after_s`.
    fn call_options(&self) -> CallOptions {
        let warn = Duration::from_secs_f64(self.cfg.warn_after_s.max(0.05));
        CallOptions {
            attempt_timeout: warn,
            give_up_after: Duration::from_secs_f64(self.cfg.give_up_after_s.max(0.05)),
            warn_every: Some(warn),
        }
    }

    /// Calls the simulator's service `gazebo/NAME` through our bounded
    /// client (`service_client`), not rosrust's: rosrust's retries a failed
    /// connection for 32.8 s without noticing a shutdown.
    fn call<T: ServicePair>(&self, name: &str, req: &T::Request) -> Result<T::Response, EnvError> {
        let target = ServiceTarget::new(&self.service(name)).map_err(|e| backend(e.to_string()))?;
        target.call::<T>(req, &self.call_options(), &rosrust::is_ok).map_err(env_error)
    }

    /// Waits (with a warning every `warn_after_s`) until the simulator's
    /// services answer; gives up after `give_up_after_s`.
    pub fn wait_for_simulator(&self) -> Result<(), EnvError> {
        let name = self.service("set_model_state");
        let target = ServiceTarget::new(&name).map_err(|e| backend(e.to_string()))?;
        let t0 = Instant::now();
        loop {
            let left = self.cfg.give_up_after_s - t0.elapsed().as_secs_f64();
            if left <= 0.0 {
                return Err(EnvError::Timeout { what: format!("service {name}"), waited_s: self.cfg.give_up_after_s });
            }
            // One warning per slice, this one (the client's own are off).
            let slice = Duration::from_secs_f64(self.cfg.warn_after_s.min(left).max(0.05));
            let opts = CallOptions { attempt_timeout: slice, give_up_after: slice, warn_every: None };
            match target.probe(&opts, &rosrust::is_ok) {
                Ok(()) => return Ok(()),
                Err(CallError::Timeout { last, .. }) => {
                    rosrust::ros_warn!(
                        "train_node: no simulator: service {} has not answered for {:.0} s ({}; is sim_node running?)",
                        name,
                        t0.elapsed().as_secs_f64(),
                        last
                    );
                }
                Err(e) => return Err(env_error(e)),
            }
        }
    }

    fn set_model_state(&self, model: &str, pose: Pose2, z: f64) -> Result<bool, EnvError> {
        let mut p = pose_from_pose2(pose);
        p.position.z = z;
        let req = SetModelStateReq {
            model_state: ModelState {
                model_name: model.into(),
                pose: p,
                twist: Twist::default(),
                reference_frame: "world".into(),
            },
        };
        Ok(self.call::<SetModelState>("set_model_state", &req)?.success)
    }

    /// Calls one of the simulator's `std_srvs/Empty` services (`gazebo/NAME`).
    fn call_empty(&self, name: &str) -> Result<(), EnvError> {
        self.call::<Empty>(name, &EmptyReq {}).map(drop)
    }

    fn place_goal(&mut self, goal: [f64; 2]) -> Result<(), EnvError> {
        if self.goal_placed == Some(goal) {
            return Ok(());
        }
        let model = self.cfg.goal_model.clone();
        let pose = Pose2::new(goal[0], goal[1], 0.0);
        if !self.set_model_state(&model, pose, 0.1)? {
            let xml = if self.cfg.goal_sdf.is_empty() { default_goal_sdf(&model) } else { self.cfg.goal_sdf.clone() };
            let mut initial_pose = pose_from_pose2(pose);
            initial_pose.position.z = 0.1;
            let req = SpawnModelReq {
                model_name: model.clone(),
                model_xml: xml,
                robot_namespace: String::new(),
                initial_pose,
                reference_frame: "world".into(),
            };
            let res = self.call::<SpawnModel>("spawn_sdf_model", &req)?;
            if !res.success {
                return Err(backend(format!(
                    "{}: cannot spawn goal model '{model}': {}",
                    self.service("spawn_sdf_model"),
                    res.status_message
                )));
            }
        }
        self.goal_placed = Some(goal);
        Ok(())
    }

    /// Waits until `done` accepts the inbox, warning while the topics are
    /// silent and failing after `give_up_after_s`.
    fn wait_until(&mut self, what: &str, mut done: impl FnMut(&Inbox) -> bool) -> Result<Observation, EnvError> {
        let t0 = Instant::now();
        let mut next_warning = self.cfg.warn_after_s;
        let mut inbox = self.shared.lock();
        loop {
            if done(&inbox) {
                let scan = inbox.scan.clone().ok_or_else(|| EnvError::InvalidObservation { reason: "no scan".into() })?;
                let (_, pose) = inbox.odom.ok_or_else(|| EnvError::InvalidObservation { reason: "no odometry".into() })?;
                return Ok(Observation {
                    time: secs_from_time(scan.header.stamp),
                    ranges: scan.ranges,
                    angle_min: scan.angle_min,
                    angle_increment: scan.angle_increment,
                    range_max: scan.range_max,
                    pose,
                    collided: false,
                });
            }
            let waited = t0.elapsed().as_secs_f64();
            if waited >= self.cfg.give_up_after_s {
                return Err(EnvError::Timeout { what: what.into(), waited_s: waited });
            }
            if waited >= next_warning {
                rosrust::ros_warn!(
                    "train_node: waited {:.0} s for {} (topics {} and {}; is the simulator running or paused?); subscribing to them again",
                    waited,
                    what,
                    self.cfg.scan_topic,
                    self.cfg.odom_topic
                );
                next_warning += self.cfg.warn_after_s;
                // A silent subscription may be one whose connection failed
                // (see `resubscribe`): the inbox is unlocked meanwhile, since
                // rosrust's callbacks take it.
                drop(inbox);
                self.resubscribe()?;
                inbox = self.shared.lock();
                continue;
            }
            if !rosrust::is_ok() {
                return Err(backend("ROS is shutting down".into()));
            }
            let slice = Duration::from_millis(100);
            inbox = self.shared.arrived.wait_timeout(inbox, slice).map(|(g, _)| g).unwrap_or_else(|p| p.into_inner().0);
        }
    }

    /// Waits until the simulator subscribes to the command topic. A message
    /// published before the subscriber's connection is up is lost (TCPROS
    /// connects asynchronously), and in lockstep a lost command is a step that
    /// never happens.
    fn wait_for_command_subscriber(&mut self) -> Result<(), EnvError> {
        let t0 = Instant::now();
        let mut next_warning = self.cfg.warn_after_s;
        while self.cmd.as_ref().map_or(0, |c| c.subscriber_count()) == 0 {
            let waited = t0.elapsed().as_secs_f64();
            if waited >= self.cfg.give_up_after_s {
                return Err(EnvError::Timeout {
                    what: format!("a subscriber on {}", self.cfg.cmd_vel_topic),
                    waited_s: waited,
                });
            }
            if !rosrust::is_ok() {
                return Err(backend("ROS is shutting down".into()));
            }
            if waited >= next_warning {
                rosrust::ros_warn!(
                    "train_node: nobody subscribes to {} yet ({:.0} s; is sim_node running?); advertising it again",
                    self.cfg.cmd_vel_topic,
                    waited
                );
                next_warning += self.cfg.warn_after_s;
                self.readvertise()?;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        Ok(())
    }

    fn send(&self, linear: f64, angular: f64) -> Result<(), EnvError> {
        let mut t = Twist::default();
        t.linear.x = linear;
        t.angular.z = angular;
        let cmd = self.cmd.as_ref().ok_or_else(|| backend(format!("{} is not advertised", self.cfg.cmd_vel_topic)))?;
        cmd.send(t).map_err(|e| backend(format!("cannot publish {}: {e}", self.cfg.cmd_vel_topic)))
    }
}

impl RobotEnv for RosEnv {
    fn reset(&mut self, start: Pose2, goal: [f64; 2]) -> Result<Observation, EnvError> {
        self.sent_at_scan = None;
        if std::mem::take(&mut self.shared.lock().clock_went_back) {
            // A restarted simulator has no goal model: place it again.
            self.goal_placed = None;
        }
        self.wait_for_command_subscriber()?;
        if !self.cfg.lockstep {
            self.send(0.0, 0.0)?;
        }
        if self.cfg.reset == ResetMethod::ResetWorld {
            // Before the goal is placed: reset_world would send a goal moved
            // since its spawn back there.
            self.call_empty("reset_world")?;
            self.goal_placed = None;
        }
        self.place_goal(goal)?;
        if self.cfg.reset == ResetMethod::ResetSimulation {
            self.call_empty("reset_simulation")?;
        }
        let before = self.shared.lock().scans;
        let model = self.cfg.robot_model.clone();
        if !self.set_model_state(&model, start, 0.0)? {
            return Err(backend(format!(
                "set_model_state: the simulator has no model '{model}' (set ~env/robot_model)"
            )));
        }
        // The first observation: a scan sent after the teleport with odometry
        // at the start pose (sim_node in lockstep publishes one at once; in
        // realtime the next scan comes within a laser period).
        let tol = self.cfg.reset_tolerance;
        self.wait_until("the first scan after the teleport", |i| {
            i.scans > before && i.odom.is_some_and(|(_, p)| near(p, start, tol))
        })
    }

    fn start_step(&mut self, linear: f64, angular: f64) -> Result<(), EnvError> {
        let sent = {
            let i = self.shared.lock();
            (i.scans, i.scan.as_ref().map_or(f64::NEG_INFINITY, |s| secs_from_time(s.header.stamp)))
        };
        self.sent_at_scan = Some(sent);
        self.send(linear, angular)
    }

    fn finish_step(&mut self) -> Result<Observation, EnvError> {
        let Some((sent, sent_stamp)) = self.sent_at_scan.take() else {
            return Err(EnvError::InvalidObservation { reason: "finish_step without start_step".into() });
        };
        let lockstep = self.cfg.lockstep;
        // Lockstep: odometry with the scan's stamp (published just before it,
        // on another connection, so it may arrive just after). Realtime: the
        // newest odometry at the time of the scan.
        self.wait_until("the scan after a command", |i| {
            if i.scans <= sent {
                return false;
            }
            let stamp = i.scan.as_ref().map_or(f64::INFINITY, |s| secs_from_time(s.header.stamp));
            !lockstep || i.odom.is_some_and(|(t, _)| t >= stamp)
        })
        .and_then(|obs| match clock_went_back(sent_stamp, obs.time) {
            // A simulator that was restarted mid-episode (its supervisor
            // after a crash) starts again at time 0 with the robot at its
            // spawn pose: the episode cannot go on. The trainer gives it up
            // and runs it again, so the crash costs one episode and no
            // transition spans the jump.
            Some(message) => Err(backend(message)),
            None => Ok(obs),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_defaults_and_yaml() {
        let c: RosEnvConfig = serde_yaml_ng::from_str("reset: reset_simulation\nlockstep: false\n").unwrap();
        assert_eq!(c.reset, ResetMethod::ResetSimulation);
        assert!(!c.lockstep);
        assert_eq!(c.scan_topic, "scan");
        assert!(serde_yaml_ng::from_str::<RosEnvConfig>("scan_topik: x\n").is_err());
    }

    #[test]
    fn the_inbox_notices_a_restarted_simulator() {
        let scan = |secs: u32| {
            let mut m = LaserScan::default();
            m.header.stamp.sec = secs;
            m
        };
        let mut inbox = Inbox::default();
        inbox.record_scan(scan(3));
        inbox.record_scan(scan(4));
        assert!(!inbox.clock_went_back);
        assert_eq!(inbox.scans, 2);
        inbox.record_scan(scan(0));
        assert!(inbox.clock_went_back);
        assert_eq!(inbox.scans, 3);
    }

    #[test]
    fn a_scan_delivered_again_is_not_a_new_observation() {
        let scan = |seq: u32, secs: u32| {
            let mut m = LaserScan::default();
            m.header.seq = seq;
            m.header.stamp.sec = secs;
            m
        };
        let mut inbox = Inbox::default();
        inbox.record_scan(scan(7, 3));
        // A new subscription to a latched topic gets the last scan again.
        inbox.record_scan(scan(7, 3));
        assert_eq!(inbox.scans, 1);
        inbox.record_scan(scan(8, 3));
        inbox.record_scan(scan(9, 4));
        assert_eq!(inbox.scans, 3);
        assert!(!inbox.clock_went_back);
    }

    #[test]
    fn a_clock_that_goes_back_is_a_restarted_simulator() {
        assert_eq!(clock_went_back(12.4, 12.6), None);
        assert_eq!(clock_went_back(12.4, 12.4), None);
        assert_eq!(clock_went_back(f64::NEG_INFINITY, 0.0), None);
        let m = clock_went_back(12.4, 0.0).unwrap();
        assert!(m.contains("from 12.400 s to 0.000 s") && m.contains("restarted"), "{m}");
    }

    #[test]
    fn teleport_tolerance_wraps_yaw() {
        let a = Pose2::new(1.0, 2.0, std::f64::consts::PI - 0.001);
        let b = Pose2::new(1.0, 2.0, -std::f64::consts::PI + 0.001);
        assert!(near(a, b, 0.01));
        assert!(!near(a, Pose2::new(1.02, 2.0, a.yaw), 0.01));
    }

    #[test]
    fn the_default_goal_parses_as_an_sdf_model_without_collision() {
        let search = crate::model::ModelSearchPath::new(vec![], vec![]);
        let m = crate::model::parse_sdf_model(&default_goal_sdf("goal"), None, &search).unwrap();
        assert_eq!(m.name, "goal");
        assert!(m.collisions.is_empty());
        assert_eq!(m.visuals.len(), 1);
    }
}
