//! `sim_node`: Gazebo's ROS interface over [`Simulator`].
//!
//! Threads: the node's state sits behind one mutex. In lockstep the
//! `cmd_vel` callback (a rosrust thread) steps and publishes itself: handing
//! the command to another thread would cost one more thread wake-up per
//! step. Service handlers lock the same mutex, so they see the simulator
//! between two steps, never during one. The main thread paces realtime and
//! fast mode, and refreshes the markers.
//!
//! # Lockstep protocol
//!
//! - At start-up, and after every `reset_simulation`, `reset_world` and
//!   robot teleport (`set_model_state` on the robot), the node publishes the
//!   current observation once without advancing time.
//! - Each `cmd_vel` sets the command and advances simulated time by exactly
//!   `~control_period`, then publishes, all with the same stamp and in this
//!   order: `/clock`, `odom`, `joint_states`, `tf`, `scan`.
//! - `scan` and `odom` are latched in lockstep, so a client that subscribes
//!   late still gets the current observation.
//! - Topics are separate TCP connections: a client must not assume that
//!   `odom` arrived because `scan` did. Match stamps (and `header.seq`, which
//!   grows by one per message on each topic, since a reset repeats stamps).
//! - While paused (`pause_physics`), commands are stored but time does not
//!   advance, so no observation follows: as in Gazebo.

use super::convert::{
    diff_drive_covariance, isometry_from_pose, laser_range, pose_from_isometry, pose_from_pose2, time_from_nanos,
    transform_from_isometry, twist_from, twist_from_planar, world_twist,
};
use super::error::RosError;
use super::gazebo_msgs::{
    DeleteModel, DeleteModelRes, GetModelState, GetModelStateRes, ModelStates, SetModelState,
    SetModelStateRes, SpawnModel, SpawnModelRes,
};
use super::markers::{self, DrawnModel, Goal, Trajectory};
use super::params::{Mode, SimNodeParams};
use super::publish::Outlet;
use crate::model::RobotFrames;
use super::service_server::ServiceServer;
use super::throttle::Throttle;
use crate::model::{self, Laser, ModelSearchPath, Robot};
use crate::sim::{CommandStatus, ModelServices, ModelState, Moved, Simulator};
use nalgebra::Isometry3;
use rosrust_msg::geometry_msgs::{PoseWithCovariance, TransformStamped, Twist, TwistWithCovariance};
use rosrust_msg::nav_msgs::Odometry;
use rosrust_msg::rosgraph_msgs::Clock;
use rosrust_msg::sensor_msgs::{JointState, LaserScan};
use rosrust_msg::std_msgs::Header;
use rosrust_msg::std_srvs::{Empty, EmptyRes};
use rosrust_msg::tf2_msgs::TFMessage;
use rosrust_msg::visualization_msgs::MarkerArray;
use std::path::Path;
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

/// Name of the model drawn as the goal instead of as an obstacle.
pub const GOAL_MODEL: &str = "goal";

/// The node, shared by the main thread and rosrust's callback threads.
type Shared = Arc<Mutex<SimNode>>;

/// Locks the node. A panic while it was locked (a bug) leaves the state as
/// it was; carrying on beats taking the simulator down.
fn lock(node: &Shared) -> MutexGuard<'_, SimNode> {
    node.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Runs a service request on the node, then publishes what it changed.
fn call<R>(node: &Shared, f: impl FnOnce(&mut SimNode) -> R) -> R {
    let mut n = lock(node);
    let r = f(&mut n);
    n.log_error(|n| n.maybe_publish_markers());
    r
}

struct Outlets {
    clock: Outlet<Clock>,
    odom: Outlet<Odometry>,
    joints: Outlet<JointState>,
    tf: Outlet<TFMessage>,
    tf_static: Outlet<TFMessage>,
    scan: Option<Outlet<LaserScan>>,
    model_states: Outlet<ModelStates>,
    markers: Outlet<MarkerArray>,
}

/// The node's state, owned by the main thread.
pub struct SimNode {
    sim: Simulator,
    params: SimNodeParams,
    mode: Mode,
    robot_name: String,
    frames: RobotFrames,
    /// For each moving joint of `frames`: index into `wheel_states()`
    /// (0 left, 1 right) or `None` (held at zero).
    wheel_of_joint: Vec<Option<usize>>,
    laser: Option<Laser>,
    odom_frame: String,
    base_frame: String,
    publish_odom_tf: bool,
    /// This node's resolved name (its caller id).
    node_name: String,
    out: Outlets,
    trajectory: Trajectory,
    paused: bool,
    control_period: f64,
    search: ModelSearchPath,
    clamp_warning: Throttle,
    nan_warning: Throttle,
    /// Models changed: republish the markers now.
    markers_dirty: bool,
    /// The trajectory grew since the last marker publication.
    trajectory_grew: bool,
    markers_sent: Option<Instant>,
    get_state_requests: u32,
    /// Realtime/fast: simulated time jumped (reset); reschedule.
    time_jumped: bool,
}

/// Reads the node's parameters, loads robot and world, and runs until
/// shutdown. Errors name the file or parameter at fault.
pub fn run() -> Result<(), RosError> {
    super::loopback::loopback_unless_configured();
    rosrust::try_init("sim_node").map_err(|e| {
        let master = std::env::var("ROS_MASTER_URI").unwrap_or_else(|_| "http://localhost:11311/".into());
        RosError::ros("connect to the ROS master at", &master, e)
    })?;
    super::logger::install();
    let (params, unknown) = SimNodeParams::from_value(super::params::private_params())?;
    for key in unknown {
        rosrust::ros_warn!("sim_node: unknown parameter ~{} ignored", key);
    }
    if params.max_file_mb > 0.0 {
        crate::input_file::raise_all((params.max_file_mb * 1024.0 * 1024.0).min(u64::MAX as f64) as u64);
    }
    let package_root = params.package_root()?;
    let search = ModelSearchPath::from_env(&package_root);
    let robot = load_robot(&params, &search)?;
    let task = params.task(&package_root)?;
    let world_path = params.world_path(&package_root, task.as_ref())?;
    if !world_path.is_file() {
        return Err(RosError::File {
            path: world_path,
            reason: format!("world file not found (~world = {:?})", params.world),
        });
    }
    let mut world = model::load_world(&world_path, &search)?;
    if let Some(t) = &task {
        let moving = t.moving_obstacles();
        if !moving.is_empty() {
            rosrust::ros_info!("sim_node: task {}: {} moving obstacle(s) added", t.name, moving.len());
        }
        world.models.extend(moving);
    }
    let sim = Simulator::new(&robot, &world, params.sim_config())?;
    let node: Shared = Arc::new(Mutex::new(SimNode::new(sim, params, search)?));
    let ros = connect(&node)?;
    let n = lock(&node);
    rosrust::ros_info!(
        "sim_node: {} in {} ({} mode{})",
        robot.source.display(),
        world.source.display(),
        n.mode.name(),
        if n.mode == Mode::Lockstep {
            format!(", {} s per cmd_vel", n.control_period)
        } else {
            String::new()
        }
    );
    let mode = n.mode;
    let mut watch = ClientWatch::new(n.params.exit_when_client_leaves);
    drop(n);
    lock(&node).publish_static_tf()?;
    let mut client_left = || watch.client_left(ros.subscriber.publisher_count());
    match mode {
        Mode::Lockstep => run_lockstep(&node, &mut client_left)?,
        Mode::Realtime | Mode::Fast => run_paced(&node, &mut client_left)?,
    }
    if watch.left {
        rosrust::ros_info!("sim_node: the last cmd_vel publisher has gone (~exit_when_client_leaves): exiting");
    }
    Ok(())
}

/// `~exit_when_client_leaves`: remembers whether the command topic ever had
/// a publisher, and says when it has none any more.
#[derive(Debug, Default)]
struct ClientWatch {
    enabled: bool,
    seen: bool,
    left: bool,
}

impl ClientWatch {
    fn new(enabled: bool) -> Self {
        Self { enabled, ..Default::default() }
    }

    /// Called with the current publisher count; `true` once the last
    /// publisher has gone after one was there.
    fn client_left(&mut self, publishers: usize) -> bool {
        if !self.enabled {
            return false;
        }
        if publishers > 0 {
            self.seen = true;
        } else if self.seen {
            self.left = true;
        }
        self.left
    }
}


fn load_robot(params: &SimNodeParams, search: &ModelSearchPath) -> Result<Robot, RosError> {
    if !params.robot.is_empty() {
        let path = Path::new(&params.robot);
        if !path.is_file() {
            return Err(RosError::File {
                path: path.to_path_buf(),
                reason: "robot file not found (~robot)".into(),
            });
        }
        return Ok(model::load_robot_with(path, search)?);
    }
    let xml: Option<String> = rosrust::param("robot_description").and_then(|p| p.get().ok());
    match xml {
        Some(xml) => Ok(Robot::from_urdf_str_with(&xml, Path::new("robot_description"), search)?),
        None => Err(RosError::Param {
            name: "~robot".into(),
            reason: "no robot: set ~robot to a URDF file or robot_description to its text".into(),
        }),
    }
}

/// Subscribes to the command topic and advertises the services.
fn connect(node: &Shared) -> Result<Connections, RosError> {
    let (topic, mode) = {
        let n = lock(node);
        (n.sim.robot().diff_drive.command_topic.clone(), n.mode)
    };
    // Lockstep: every command is a step, keep them all; otherwise only the
    // latest matters.
    let queue = if mode == Mode::Lockstep { 1000 } else { 10 };
    let shared = Arc::clone(node);
    let subscriber = rosrust::subscribe(&topic, queue, move |t: Twist| {
        let mut n = lock(&shared);
        n.apply_command(t.linear.x, t.angular.z);
        if n.mode == Mode::Lockstep && !n.paused {
            let period = n.control_period;
            n.sim.step(period);
            n.log_error(|n| n.publish_observation());
            n.log_error(|n| n.maybe_publish_markers());
        }
    })
    .map_err(|e| RosError::ros("subscribe to", &topic, e))?;

    // Our own TCPROS server: rosrust 0.9.12's answers one request per
    // connection, which breaks persistent clients (issue 11).
    let mut services = Vec::new();
    let empty = |name: &str, f: fn(&mut SimNode)| -> Result<ServiceServer, RosError> {
        let shared = Arc::clone(node);
        ServiceServer::new::<Empty, _>(name, move |_| {
            call(&shared, f);
            Ok(EmptyRes {})
        })
        .map_err(|e| RosError::ros("advertise", name, e))
    };
    services.push(empty("gazebo/reset_simulation", SimNode::reset_simulation)?);
    services.push(empty("gazebo/reset_world", SimNode::reset_world)?);
    services.push(empty("gazebo/pause_physics", |n| n.paused = true)?);
    services.push(empty("gazebo/unpause_physics", |n| n.paused = false)?);

    let name = "gazebo/set_model_state";
    let shared = Arc::clone(node);
    services.push(
        ServiceServer::new::<SetModelState, _>(name, move |req| {
            Ok(call(&shared, |n| n.set_model_state(&req.model_state)))
        })
        .map_err(|e| RosError::ros("advertise", name, e))?,
    );
    let name = "gazebo/get_model_state";
    let shared = Arc::clone(node);
    services.push(
        ServiceServer::new::<GetModelState, _>(name, move |req| {
            Ok(call(&shared, |n| n.get_model_state(&req.model_name, &req.relative_entity_name)))
        })
        .map_err(|e| RosError::ros("advertise", name, e))?,
    );
    let name = "gazebo/spawn_sdf_model";
    let shared = Arc::clone(node);
    services.push(
        ServiceServer::new::<SpawnModel, _>(name, move |req| Ok(call(&shared, |n| n.spawn_sdf_model(&req))))
            .map_err(|e| RosError::ros("advertise", name, e))?,
    );
    let name = "gazebo/delete_model";
    let shared = Arc::clone(node);
    services.push(
        ServiceServer::new::<DeleteModel, _>(name, move |req| Ok(call(&shared, |n| n.delete_model(&req.model_name))))
            .map_err(|e| RosError::ros("advertise", name, e))?,
    );
    Ok(Connections {
        subscriber,
        _services: services,
    })
}

/// Lockstep: the `cmd_vel` callback does the stepping; this thread hands
/// out the first observation and keeps the trajectory marker fresh.
fn run_lockstep(node: &Shared, client_left: &mut dyn FnMut() -> bool) -> Result<(), RosError> {
    lock(node).publish_observation()?;
    while rosrust::is_ok() && !client_left() {
        std::thread::sleep(Duration::from_millis(100));
        lock(node).maybe_publish_markers()?;
    }
    Ok(())
}

/// The period of something published at `hz`, in nanoseconds. A rate of 0
/// (SDF's default `<update_rate>`, and what a diff drive's `updateRate` 0
/// means) is Gazebo's "every world update": one physics step.
fn period_ns(hz: f64, physics_hz: f64) -> u64 {
    let hz = if hz.is_finite() && hz > 0.0 { hz } else { physics_hz };
    ((1e9 / hz).round() as u64).max(1)
}

/// Realtime (paced by `~real_time_factor`) and fast (unpaced): step from one
/// publication to the next, in integer nanoseconds so that rates do not
/// drift. The node is unlocked while this thread waits, so commands and
/// services get in between.
fn run_paced(node: &Shared, client_left: &mut dyn FnMut() -> bool) -> Result<(), RosError> {
    let (clock_ns, odom_ns, scan_ns, pace, rtf) = {
        let n = lock(node);
        let physics_hz = n.sim.config().physics_rate_hz;
        (
            period_ns(n.params.clock_rate, physics_hz),
            period_ns(n.sim.robot().diff_drive.update_rate, physics_hz),
            n.laser.as_ref().map(|l| period_ns(l.update_rate, physics_hz)),
            n.mode == Mode::Realtime,
            n.params.real_time_factor,
        )
    };
    let mut anchor = (Instant::now(), lock(node).sim.time_nanos());
    let mut next = [0u64; 3]; // clock, odom, scan
    let mut checked = Instant::now();
    while rosrust::is_ok() {
        if checked.elapsed() >= Duration::from_millis(100) {
            checked = Instant::now();
            if client_left() {
                break;
            }
        }
        let mut n = lock(node);
        if n.time_jumped {
            n.time_jumped = false;
            let t = n.sim.time_nanos();
            next = [t; 3];
            anchor = (Instant::now(), t);
        }
        n.maybe_publish_markers()?;
        if n.paused {
            drop(n);
            std::thread::sleep(Duration::from_millis(20));
            anchor = (Instant::now(), lock(node).sim.time_nanos());
            continue;
        }

        let t = n.sim.time_nanos();
        let stamp = time_from_nanos(t);
        if t >= next[0] {
            n.publish_clock(stamp)?;
            next[0] = t + clock_ns;
        }
        if t >= next[1] {
            n.publish_odometry(stamp)?;
            n.publish_model_states(stamp)?;
            next[1] = t + odom_ns;
        }
        if let Some(scan_ns) = scan_ns {
            if t >= next[2] {
                n.publish_scan(stamp)?;
                next[2] = t + scan_ns;
            }
        }
        let due = next[0].min(next[1]).min(if scan_ns.is_some() { next[2] } else { u64::MAX });

        if pace {
            let wall = Duration::from_secs_f64((due - anchor.1) as f64 * 1e-9 / rtf);
            let target = anchor.0 + wall;
            let now = Instant::now();
            if now > target + Duration::from_millis(500) {
                // Far behind (slow machine, debugger): run on from here
                // rather than race to catch up.
                anchor = (now, t);
            } else if target > now {
                // Wait unlocked, in short naps so that a reset or pause is
                // seen soon; time has not moved, so nothing is due again.
                drop(n);
                std::thread::sleep((target - now).min(Duration::from_millis(20)));
                continue;
            }
        }
        n.sim.step((due - t) as f64 * 1e-9);
    }
    Ok(())
}

/// Handles a rosrust registration must keep alive.
pub struct Connections {
    subscriber: rosrust::Subscriber,
    _services: Vec<ServiceServer>,
}

impl SimNode {
    fn new(sim: Simulator, params: SimNodeParams, search: ModelSearchPath) -> Result<Self, RosError> {
        let robot = sim.robot().clone();
        let mode = params.mode;
        let frames = RobotFrames::new(&robot);
        let dd = &robot.diff_drive;
        let wheel_of_joint = frames
            .moving
            .iter()
            .map(|j| {
                if j.name == dd.left_joint {
                    Some(0)
                } else if j.name == dd.right_joint {
                    Some(1)
                } else {
                    None
                }
            })
            .collect();
        let lockstep = mode == Mode::Lockstep;
        let queue = 100;
        let scan = match &robot.laser {
            Some(l) => Some(Outlet::new(&l.topic, queue, lockstep)?),
            None => None,
        };
        let out = Outlets {
            clock: Outlet::new("clock", queue, false)?,
            odom: Outlet::new(&dd.odometry_topic, queue, lockstep)?,
            joints: Outlet::new("joint_states", queue, false)?,
            tf: Outlet::new("tf", queue, false)?,
            tf_static: Outlet::new("tf_static", queue, true)?,
            scan,
            model_states: Outlet::new("gazebo/model_states", queue, false)?,
            markers: Outlet::new("visualization_marker_array", 10, true)?,
        };
        let robot_name = if params.robot_name.is_empty() {
            robot.name.clone()
        } else {
            params.robot_name.clone()
        };
        let control_period = params.control_period(robot.laser.as_ref().map(|l| l.update_rate));
        Ok(Self {
            trajectory: Trajectory::new(params.trajectory_spacing, params.trajectory_max_points),
            laser: robot.laser.clone(),
            odom_frame: dd.odometry_frame.clone(),
            base_frame: dd.robot_base_frame.clone(),
            publish_odom_tf: dd.publish_odom_tf,
            node_name: rosrust::name(),
            sim,
            mode,
            robot_name,
            frames,
            wheel_of_joint,
            out,
            paused: false,
            control_period,
            search,
            clamp_warning: Throttle::new(Duration::from_secs(5)),
            nan_warning: Throttle::new(Duration::from_secs(5)),
            markers_dirty: true,
            trajectory_grew: false,
            markers_sent: None,
            get_state_requests: 0,
            time_jumped: false,
            params,
        })
    }

    /// Logs an error of a publication made from a rosrust thread, where
    /// there is no caller to return it to.
    fn log_error(&mut self, f: impl FnOnce(&mut Self) -> Result<(), RosError>) {
        if let Err(e) = f(self) {
            rosrust::ros_err!("sim_node: {}", e);
        }
    }

    fn apply_command(&mut self, linear: f64, angular: f64) {
        match self.sim.set_command(linear, angular) {
            CommandStatus::Accepted => {}
            CommandStatus::Clamped { linear: l, angular: a } => {
                if let Some(n) = self.clamp_warning.ready() {
                    rosrust::ros_warn!(
                        "cmd_vel ({}, {}) is beyond the limits, clamped to ({}, {}){}",
                        model::limits::num(linear),
                        model::limits::num(angular),
                        model::limits::num(l),
                        model::limits::num(a),
                        suppressed(n)
                    );
                }
            }
            CommandStatus::Ignored => {
                if let Some(n) = self.nan_warning.ready() {
                    rosrust::ros_warn!(
                        "cmd_vel ({}, {}) is not finite, ignored (the previous command stays){}",
                        linear,
                        angular,
                        suppressed(n)
                    );
                }
            }
        }
    }

    // ----- publishing -----

    /// Everything a client needs after a step or a reset, one stamp, in the
    /// documented order.
    fn publish_observation(&mut self) -> Result<(), RosError> {
        let stamp = time_from_nanos(self.sim.time_nanos());
        self.publish_clock(stamp)?;
        self.publish_odometry(stamp)?;
        self.publish_scan(stamp)?;
        self.publish_model_states(stamp)
    }

    fn publish_clock(&mut self, stamp: rosrust::Time) -> Result<(), RosError> {
        // With /use_sim_time, rosrust subscribes this node to its own clock;
        // a step then costs two more thread wake-ups for nothing.
        if self.out.clock.wanted_by_others(&self.node_name) {
            self.out.clock.send(|_| Clock { clock: stamp })?;
        }
        Ok(())
    }

    /// `odom`, `joint_states` and `tf` (in that order), and the trajectory.
    fn publish_odometry(&mut self, stamp: rosrust::Time) -> Result<(), RosError> {
        let odom = self.sim.odometry();
        let cov = diff_drive_covariance();
        let (odom_frame, base_frame) = (&self.odom_frame, &self.base_frame);
        self.out.odom.publish_with(|seq| Odometry {
            header: header(seq, stamp, odom_frame),
            child_frame_id: base_frame.clone(),
            pose: PoseWithCovariance {
                pose: pose_from_pose2(odom.pose),
                covariance: cov,
            },
            twist: TwistWithCovariance {
                twist: twist_from_planar(odom.linear, 0.0, odom.angular),
                covariance: cov,
            },
        })?;

        let wheels = self.sim.wheel_states();
        let state = |w: &Option<usize>| w.map_or((0.0, 0.0), |i| wheels[i]);
        let frames = &self.frames;
        let wheel_of_joint = &self.wheel_of_joint;
        self.out.joints.publish_with(|seq| JointState {
            header: header(seq, stamp, ""),
            name: frames.moving.iter().map(|j| j.name.clone()).collect(),
            position: wheel_of_joint.iter().map(|w| state(w).0).collect(),
            velocity: wheel_of_joint.iter().map(|w| state(w).1).collect(),
            effort: vec![],
        })?;

        let publish_odom_tf = self.publish_odom_tf;
        self.out.tf.publish_with(|seq| {
            let mut transforms = Vec::with_capacity(frames.moving.len() + 1);
            if publish_odom_tf {
                transforms.push(stamped(seq, stamp, odom_frame, base_frame, &odom.pose.to_isometry()));
            }
            for (j, w) in frames.moving.iter().zip(wheel_of_joint) {
                transforms.push(stamped(seq, stamp, &j.parent, &j.child, &j.transform(state(w).0)));
            }
            TFMessage { transforms }
        })?;

        let p = self.sim.robot_pose();
        if self.trajectory.push(p.x, p.y) {
            self.trajectory_grew = true;
        }
        Ok(())
    }

    fn publish_scan(&mut self, stamp: rosrust::Time) -> Result<(), RosError> {
        let (Some(outlet), Some(laser)) = (self.out.scan.as_mut(), self.laser.as_ref()) else {
            return Ok(());
        };
        if !outlet.wanted() {
            return Ok(());
        }
        let s = self.sim.scan();
        let frame = &laser.frame;
        outlet.publish_with(|seq| LaserScan {
            header: header(seq, stamp, frame),
            angle_min: s.angle_min,
            angle_max: s.angle_max,
            angle_increment: s.angle_increment,
            time_increment: s.time_increment,
            scan_time: s.scan_time,
            range_min: s.range_min,
            range_max: s.range_max,
            intensities: vec![0.0; s.ranges.len()],
            ranges: s.ranges.iter().map(|&r| laser_range(r)).collect(),
        })?;
        Ok(())
    }

    fn publish_model_states(&mut self, _stamp: rosrust::Time) -> Result<(), RosError> {
        if !self.out.model_states.wanted() {
            return Ok(());
        }
        let mut msg = ModelStates::default();
        for (name, pose) in self.sim.models() {
            msg.name.push(name.to_string());
            msg.pose.push(pose_from_isometry(&pose));
            msg.twist.push(self.sim.model_twist(name).map_or_else(Twist::default, |(v, w)| twist_from(&v, &w)));
        }
        let p = self.sim.robot_pose();
        let (v, w) = self.sim.robot_twist();
        msg.name.push(self.robot_name.clone());
        msg.pose.push(pose_from_pose2(p));
        msg.twist.push(world_twist(p.yaw, v, w));
        self.out.model_states.publish_with(|_| msg)?;
        Ok(())
    }

    fn publish_static_tf(&mut self) -> Result<(), RosError> {
        let frames = &self.frames;
        self.out.tf_static.publish_with(|seq| TFMessage {
            transforms: frames
                .fixed
                .iter()
                .map(|f| stamped(seq, rosrust::Time::default(), &f.parent, &f.child, &f.transform))
                .collect(),
        })?;
        Ok(())
    }

    /// Republishes the scene when models changed, or (at most
    /// `~marker_rate` times per wall second) when the trajectory grew.
    fn maybe_publish_markers(&mut self) -> Result<(), RosError> {
        let due = match self.markers_sent {
            None => true,
            Some(t) => {
                self.markers_dirty
                    || ((self.trajectory_grew || self.sim.has_moving_models())
                        && t.elapsed().as_secs_f64() >= 1.0 / self.params.marker_rate)
            }
        };
        if !due {
            return Ok(());
        }
        let scene = self.scene();
        self.out.markers.publish_with(|_| scene)?;
        self.markers_sent = Some(Instant::now());
        self.markers_dirty = false;
        self.trajectory_grew = false;
        Ok(())
    }

    fn scene(&self) -> MarkerArray {
        let shapes = |m: &model::WorldModel| {
            if m.visuals.is_empty() {
                m.collisions.clone()
            } else {
                m.visuals.clone()
            }
        };
        let owned: Vec<(String, Isometry3<f64>, Vec<model::PlacedShape>)> = self
            .sim
            .models()
            .filter_map(|(name, pose)| self.sim.model(name).map(|m| (name.to_string(), pose, shapes(m))))
            .collect();
        let obstacles: Vec<DrawnModel<'_>> = owned
            .iter()
            .filter(|(name, _, _)| name != GOAL_MODEL)
            .map(|(name, pose, s)| DrawnModel {
                name,
                pose: *pose,
                shapes: s,
            })
            .collect();
        let goal = owned
            .iter()
            .find(|(name, _, _)| name == GOAL_MODEL)
            .map(|(name, pose, s)| {
                Goal::Model(DrawnModel {
                    name,
                    pose: *pose,
                    shapes: s,
                })
            })
            .or_else(|| self.params.goal.map(Goal::Point));
        markers::scene(&self.odom_frame, &obstacles, goal.as_ref(), &self.trajectory)
    }

    // ----- services -----

    /// After a reset or a teleport: clear the line, redraw, and in lockstep
    /// hand the client its first observation.
    fn after_jump(&mut self) {
        self.trajectory.clear();
        self.markers_dirty = true;
        self.time_jumped = true;
        if self.mode == Mode::Lockstep {
            self.log_error(|n| n.publish_observation());
        }
    }

    fn reset_simulation(&mut self) {
        self.sim.reset();
        self.after_jump();
    }

    fn reset_world(&mut self) {
        self.sim.reset_world();
        self.after_jump();
    }

    /// The Gazebo model services of this simulator ([`ModelServices`]).
    fn services(&mut self) -> ModelServices<'_> {
        ModelServices { sim: &mut self.sim, robot_name: &self.robot_name }
    }

    fn set_model_state(&mut self, s: &super::gazebo_msgs::ModelState) -> SetModelStateRes {
        let answer = isometry_from_pose(&s.pose, "model_state.pose")
            .map_err(|e| format!("SetModelState: {e}"))
            .and_then(|pose| {
                let (l, a) = (&s.twist.linear, &s.twist.angular);
                let state = ModelState {
                    pose,
                    linear: nalgebra::Vector3::new(l.x, l.y, l.z),
                    angular: nalgebra::Vector3::new(a.x, a.y, a.z),
                };
                self.services().set_model_state(&s.model_name, &s.reference_frame, &state)
            });
        match answer {
            Ok(Moved::Robot { message }) => {
                self.after_jump();
                SetModelStateRes { success: true, status_message: message }
            }
            Ok(Moved::Model { message }) => {
                self.markers_dirty = true;
                SetModelStateRes { success: true, status_message: message }
            }
            Err(status_message) => SetModelStateRes { success: false, status_message },
        }
    }

    fn get_model_state(&mut self, name: &str, relative: &str) -> GetModelStateRes {
        self.get_state_requests = self.get_state_requests.wrapping_add(1);
        let mut res = GetModelStateRes {
            header: header(self.get_state_requests, time_from_nanos(self.sim.time_nanos()), relative),
            ..Default::default()
        };
        match self.services().get_model_state(name, relative) {
            Ok(state) => {
                res.pose = pose_from_isometry(&state.pose);
                res.twist = twist_from(&state.linear, &state.angular);
                res.success = true;
                res.status_message = "GetModelState: got properties".into();
            }
            Err(message) => res.status_message = message,
        }
        res
    }

    fn spawn_sdf_model(&mut self, req: &super::gazebo_msgs::SpawnModelReq) -> SpawnModelRes {
        let answer = isometry_from_pose(&req.initial_pose, "initial_pose")
            .map_err(|e| format!("SpawnModel: {e}"))
            .and_then(|initial| {
                let mut services = ModelServices { sim: &mut self.sim, robot_name: &self.robot_name };
                services.spawn_sdf_model(&self.search, &req.model_name, &req.model_xml, &req.reference_frame, &initial)
            });
        if answer.is_ok() {
            self.markers_dirty = true;
        }
        let success = answer.is_ok();
        SpawnModelRes { success, status_message: answer.unwrap_or_else(|e| e) }
    }

    fn delete_model(&mut self, name: &str) -> DeleteModelRes {
        let answer = self.services().delete_model(name);
        if answer.is_ok() {
            self.markers_dirty = true;
        }
        let success = answer.is_ok();
        DeleteModelRes { success, status_message: answer.unwrap_or_else(|e| e) }
    }
}

fn header(seq: u32, stamp: rosrust::Time, frame: &str) -> Header {
    Header {
        seq,
        stamp,
        frame_id: frame.to_string(),
    }
}

fn stamped(seq: u32, stamp: rosrust::Time, parent: &str, child: &str, iso: &Isometry3<f64>) -> TransformStamped {
    TransformStamped {
        header: header(seq, stamp, parent),
        child_frame_id: child.to_string(),
        transform: transform_from_isometry(iso),
    }
}

fn suppressed(n: u64) -> String {
    if n == 0 {
        String::new()
    } else {
        format!(" ({n} more since the last warning)")
    }
}

#[cfg(test)]
mod tests {
    use super::ClientWatch;

    #[test]
    fn client_watch_fires_only_after_a_client_came_and_went() {
        let mut w = ClientWatch::new(true);
        assert!(!w.client_left(0), "nobody has come yet");
        assert!(!w.client_left(1));
        assert!(!w.client_left(2));
        assert!(w.client_left(0));
        assert!(w.client_left(1), "once gone, the node exits");
        let mut off = ClientWatch::new(false);
        assert!(!off.client_left(1) && !off.client_left(0));
    }
}
