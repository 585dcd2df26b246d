//! `bench_ros`: lockstep round trips (`cmd_vel` -> `scan`) against the bare
//! rosrust topic ping-pong between two processes, measured in one run on a
//! private ROS master.
//!
//! Processes: this one (the client, like a trainer), a `rosmaster` on a free
//! port, the sim node in lockstep mode, and an echo process (this binary
//! with `--echo`) that answers each `ping` (geometry_msgs/Twist, like
//! `cmd_vel`) with what the sim node publishes after a step when only this
//! client listens: a `pong_odom` (nav_msgs/Odometry, same frame names) and a
//! `pong` (sensor_msgs/LaserScan as large as the sim's scan), in that order,
//! both latched as the sim node's `odom` and `scan` are in lockstep, built
//! and sent from the subscriber callback as the sim node steps from it. Both
//! loops are the same on the client side: publish, then block until the
//! answer arrives (the scan, or with `--odom` the scan and the odometry), so
//! the ratio is the share of the transport's speed that the simulator keeps.

use pro_dueling::ros::publish::Outlet;
use pro_dueling::ros::service_client::{CallOptions, ServiceTarget};
use pro_dueling::ros::RosError;
use rosrust_msg::geometry_msgs::Twist;
use rosrust_msg::sensor_msgs::LaserScan;
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Options of one benchmark run (also `bench_ros`'s command-line options).
#[derive(Debug, Clone, clap::Args)]
pub struct BenchOptions {
    /// Measured round trips per loop and round
    #[arg(long, value_name = "N", default_value_t = 1000)]
    pub steps: usize,
    /// Unmeasured round trips before each measurement (connections warm up)
    #[arg(long, value_name = "N", default_value_t = 100)]
    pub warmup: usize,
    /// Rounds; each round measures ping-pong, then lockstep
    #[arg(long, value_name = "N", default_value_t = 10)]
    pub rounds: usize,
    /// World file for the sim node [default: worlds/empty.world of the package, found at run time]
    #[arg(long, value_name = "FILE")]
    pub world: Option<PathBuf>,
    /// URDF file for the sim node [default: urdf/pro_dueling_burger.urdf of the package]
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// Set `/use_sim_time` for the sim node, as `sim.launch` does (rosrust
    /// then subscribes the node to its own `/clock`); `--no-sim-time` does not.
    #[arg(long = "no-sim-time", action = clap::ArgAction::SetFalse, help = "Run the sim node with /use_sim_time false (sim.launch sets it true)")]
    pub sim_time: bool,
    /// Every command, linear m/s and angular rad/s (the robot drives in a
    /// circle, so it never reaches a wall however long the run).
    #[arg(skip = (0.15, 0.75))]
    pub command: (f64, f64),
    /// Measure the ping-pong only (no sim node), with pongs of this many ranges [default: ping-pong and lockstep]
    #[arg(long, value_name = "SAMPLES")]
    pub ping_only: Option<usize>,
    /// Also wait, each step, for the `odom` stamped like the scan, as a trainer does [default: cmd_vel -> scan only]
    #[arg(long = "odom")]
    pub with_odom: bool,
}

/// Timings of one loop.
#[derive(Debug, Clone)]
pub struct Timings {
    /// Round-trip durations, sorted.
    pub round_trips: Vec<Duration>,
    /// Wall time of the whole loop.
    pub total: Duration,
    /// CPU time used meanwhile by this (client) process and by the answering
    /// process (sim node or echo), all threads, in ns; `None` without Linux
    /// schedstat. Unlike wall time this hardly depends on what else the
    /// machine runs.
    pub cpu_ns: Option<(u64, u64)>,
    /// Context switches (voluntary + involuntary, all threads) meanwhile:
    /// (client, answering process); each is a thread going to sleep or being
    /// preempted, so this counts the thread hops a round trip costs.
    pub switches: Option<(u64, u64)>,
}

impl Timings {
    fn new(mut round_trips: Vec<Duration>, total: Duration) -> Self {
        round_trips.sort();
        Self {
            round_trips,
            total,
            cpu_ns: None,
            switches: None,
        }
    }

    /// CPU microseconds per round trip: (client, answering process).
    pub fn cpu_us_per_trip(&self) -> Option<(f64, f64)> {
        let (c, s) = self.cpu_ns?;
        let n = self.round_trips.len().max(1) as f64;
        Some((c as f64 / n * 1e-3, s as f64 / n * 1e-3))
    }

    /// Context switches per round trip: (client, answering process).
    pub fn switches_per_trip(&self) -> Option<(f64, f64)> {
        let (c, s) = self.switches?;
        let n = self.round_trips.len().max(1) as f64;
        Some((c as f64 / n, s as f64 / n))
    }

    /// Round trips per second over the whole loop.
    pub fn rate(&self) -> f64 {
        self.round_trips.len() as f64 / self.total.as_secs_f64().max(1e-12)
    }

    /// The `q` quantile (0..1) of the round-trip time, in microseconds.
    pub fn quantile_us(&self, q: f64) -> f64 {
        if self.round_trips.is_empty() {
            return f64::NAN;
        }
        let i = ((self.round_trips.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize;
        self.round_trips[i].as_secs_f64() * 1e6
    }
}

/// What one run measured.
#[derive(Debug, Clone)]
pub struct BenchReport {
    pub ping_pong: Vec<Timings>,
    pub lockstep: Vec<Timings>,
    /// Scan length the sim published (and the pong carried).
    pub scan_samples: usize,
    /// Lockstep control period seen in the scan stamps, in s.
    pub period: f64,
    /// Steps whose scan stamp did not advance by exactly one period.
    pub stamp_errors: usize,
    /// Robot position from odometry after the last round, in m.
    pub final_xy: [f64; 2],
}

impl BenchReport {
    /// Round trips per second over all rounds of a loop together.
    pub fn total_rate(list: &[Timings]) -> f64 {
        let n: usize = list.iter().map(|t| t.round_trips.len()).sum();
        let s: f64 = list.iter().map(|t| t.total.as_secs_f64()).sum();
        n as f64 / s.max(1e-12)
    }

    /// Lockstep rate over ping-pong rate, all rounds together. The two loops
    /// alternate round by round, so both see the same drift in machine load
    /// (on a shared machine the load changes more between minutes than
    /// between the two halves of a round).
    pub fn ratio(&self) -> Option<f64> {
        if self.lockstep.is_empty() || self.ping_pong.is_empty() {
            return None;
        }
        Some(Self::total_rate(&self.lockstep) / Self::total_rate(&self.ping_pong))
    }

    /// Median over rounds of the per-round ratio.
    pub fn median_round_ratio(&self) -> Option<f64> {
        let mut r: Vec<f64> = self
            .lockstep
            .iter()
            .zip(&self.ping_pong)
            .map(|(l, p)| l.rate() / p.rate())
            .collect();
        if r.is_empty() {
            return None;
        }
        r.sort_by(f64::total_cmp);
        Some(r[r.len() / 2])
    }
}

/// Kills a child process when dropped.
struct ChildGuard {
    name: &'static str,
    child: Child,
}

impl ChildGuard {
    fn spawn(name: &'static str, cmd: &mut Command) -> Result<Self, RosError> {
        let child = cmd.spawn().map_err(|e| RosError::File {
            path: PathBuf::from(cmd.get_program()),
            reason: format!("cannot start {name}: {e}"),
        })?;
        Ok(Self { name, child })
    }

    fn check_alive(&mut self) -> Result<(), RosError> {
        match self.child.try_wait() {
            Ok(Some(status)) => Err(RosError::ros(
                "keep running",
                self.name,
                format!("exited with {status}"),
            )),
            _ => Ok(()),
        }
    }
}

impl Drop for ChildGuard {
    fn drop(&mut self) {
        // Only the processes this benchmark started, by their own handles.
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// CPU time of every thread of process `pid` so far, in ns (Linux
/// `/proc/PID/task/*/schedstat`, first field).
fn cpu_ns(pid: u32) -> Option<u64> {
    let mut sum = 0u64;
    for task in std::fs::read_dir(format!("/proc/{pid}/task")).ok()?.flatten() {
        let text = std::fs::read_to_string(task.path().join("schedstat")).ok()?;
        sum += text.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(sum)
}

/// Context switches of every thread of process `pid` so far
/// (`/proc/PID/task/*/status`, voluntary plus nonvoluntary).
fn switches(pid: u32) -> Option<u64> {
    let mut sum = 0u64;
    for task in std::fs::read_dir(format!("/proc/{pid}/task")).ok()?.flatten() {
        let text = std::fs::read_to_string(task.path().join("status")).ok()?;
        for line in text.lines() {
            if let Some(v) = line
                .strip_prefix("voluntary_ctxt_switches:")
                .or_else(|| line.strip_prefix("nonvoluntary_ctxt_switches:"))
            {
                sum += v.trim().parse::<u64>().ok()?;
            }
        }
    }
    Some(sum)
}

/// Runs `f` and records the CPU time and context switches of this process
/// and `other` meanwhile.
fn with_cpu(other: u32, f: impl FnOnce() -> Result<Timings, RosError>) -> Result<Timings, RosError> {
    let me = std::process::id();
    let before = (cpu_ns(me), cpu_ns(other), switches(me), switches(other));
    let mut t = f()?;
    if let (Some(c0), Some(s0), Some(c1), Some(s1)) = (before.0, before.1, cpu_ns(me), cpu_ns(other)) {
        t.cpu_ns = Some((c1.saturating_sub(c0), s1.saturating_sub(s0)));
    }
    if let (Some(c0), Some(s0), Some(c1), Some(s1)) = (before.2, before.3, switches(me), switches(other)) {
        t.switches = Some((c1.saturating_sub(c0), s1.saturating_sub(s0)));
    }
    Ok(t)
}

fn free_port() -> Result<u16, RosError> {
    let l =
        TcpListener::bind("127.0.0.1:0").map_err(|e| RosError::ros("find", "a free port", e))?;
    l.local_addr()
        .map(|a| a.port())
        .map_err(|e| RosError::ros("find", "a free port", e))
}

fn wait_until(what: &str, timeout: Duration, mut ok: impl FnMut() -> bool) -> Result<(), RosError> {
    let end = Instant::now() + timeout;
    while Instant::now() < end {
        if ok() {
            return Ok(());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    Err(RosError::ros(
        "wait for",
        what,
        format!("nothing after {timeout:?}"),
    ))
}

/// Runs the whole benchmark. `exe` is this binary (for `--echo`) and
/// `sim_node` the sim node binary; `root` the package folder, for the
/// default `--world` and `--robot`.
pub fn run(opts: &BenchOptions, root: &Path, exe: &Path, sim_node: &Path) -> Result<BenchReport, RosError> {
    let world = opts.world.clone().unwrap_or_else(|| root.join("worlds/empty.world"));
    let robot = opts.robot.clone().unwrap_or_else(|| root.join("urdf/pro_dueling_burger.urdf"));
    let needed = if opts.ping_only.is_some() {
        vec![]
    } else {
        vec![world.as_path(), robot.as_path(), sim_node]
    };
    for f in needed {
        if !f.is_file() {
            return Err(RosError::File {
                path: f.to_path_buf(),
                reason: "not found".into(),
            });
        }
    }
    let port = free_port()?;
    let uri = format!("http://localhost:{port}/");
    // The children inherit these; this process reads them at init.
    std::env::set_var("ROS_MASTER_URI", &uri);
    if std::env::var_os("ROS_HOSTNAME").is_none() && std::env::var_os("ROS_IP").is_none() {
        std::env::set_var("ROS_HOSTNAME", "localhost");
    }
    let _master = ChildGuard::spawn(
        "rosmaster",
        Command::new("rosmaster")
            .args(["--core", "-p", &port.to_string()])
            .stdout(Stdio::null())
            .stderr(Stdio::null()),
    )?;
    wait_until("rosmaster", Duration::from_secs(15), || {
        TcpStream::connect(("127.0.0.1", port)).is_ok()
    })?;
    rosrust::try_init_with_options("bench_ros", false)
        .map_err(|e| RosError::ros("connect to", &uri, e))?;
    set_param("/use_sim_time", opts.sim_time)?;

    let mut sim = match opts.ping_only {
        Some(_) => None,
        None => Some(ChildGuard::spawn(
            "sim node",
            Command::new(sim_node)
                .arg("__name:=sim_node")
                .arg("_mode:=lockstep")
                .arg(format!("_world:={}", world.display()))
                .arg(format!("_robot:={}", robot.display()))
                .stdout(Stdio::null()),
        )?),
    };
    let mut lock = match sim.as_mut() {
        Some(s) => Some(LockstepClient::connect(s, opts.with_odom)?),
        None => None,
    };
    let scan_samples = lock
        .as_ref()
        .map_or(opts.ping_only.unwrap_or(0), |l| l.first_scan_len);

    // Echo processes must not follow /clock: only the sim node sees
    // /use_sim_time.
    set_param("/use_sim_time", false)?;
    let mut echo = ChildGuard::spawn(
        "echo",
        Command::new(exe)
            .args(["--echo", &scan_samples.to_string()])
            .stdout(Stdio::null()),
    )?;
    let mut ping = PingClient::connect(&mut echo, opts.with_odom)?;

    let mut report = BenchReport {
        ping_pong: Vec::new(),
        lockstep: Vec::new(),
        scan_samples,
        period: 0.0,
        stamp_errors: 0,
        final_xy: [f64::NAN; 2],
    };
    for _ in 0..opts.rounds.max(1) {
        ping.run(opts.warmup)?;
        let echo_pid = echo.child.id();
        report.ping_pong.push(with_cpu(echo_pid, || ping.run(opts.steps))?);
        if let (Some(lock), Some(sim)) = (lock.as_mut(), sim.as_mut()) {
            lock.reset()?;
            lock.run(opts.warmup, opts.command)?;
            let sim_pid = sim.child.id();
            report.lockstep.push(with_cpu(sim_pid, || lock.run(opts.steps, opts.command))?);
            sim.check_alive()?;
        }
        echo.check_alive()?;
    }
    if let Some(lock) = lock.as_mut() {
        report.period = lock.period.unwrap_or(f64::NAN);
        report.stamp_errors = lock.stamp_errors;
        report.final_xy = lock.final_position()?;
    }
    Ok(report)
}

fn set_param(name: &str, value: bool) -> Result<(), RosError> {
    rosrust::param(name)
        .ok_or_else(|| RosError::ros("resolve", name, "bad name"))?
        .set(&value)
        .map_err(|e| RosError::ros("set", name, e))
}

/// An answer of the echo: which ping it answers, and whether it is the
/// odometry (else the scan).
type Pong = (u32, bool);

struct PingClient {
    publisher: rosrust::Publisher<Twist>,
    answers: mpsc::Receiver<Pong>,
    _subscribers: Vec<rosrust::Subscriber>,
    with_odom: bool,
    next: u32,
}

impl PingClient {
    fn connect(echo: &mut ChildGuard, with_odom: bool) -> Result<Self, RosError> {
        let (tx, answers) = mpsc::channel();
        let odom_tx = tx.clone();
        let mut subscribers = vec![rosrust::subscribe("pong", 100, move |m: LaserScan| {
            let _ = tx.send((m.header.seq, false));
        })
        .map_err(|e| RosError::ros("subscribe to", "pong", e))?];
        if with_odom {
            subscribers.push(
                rosrust::subscribe("pong_odom", 100, move |m: rosrust_msg::nav_msgs::Odometry| {
                    let _ = odom_tx.send((m.header.seq, true));
                })
                .map_err(|e| RosError::ros("subscribe to", "pong_odom", e))?,
            );
        }
        let publisher = rosrust::publish::<Twist>("ping", 100)
            .map_err(|e| RosError::ros("advertise", "ping", e))?;
        wait_until("the echo process", Duration::from_secs(15), || {
            let _ = echo.check_alive();
            publisher.subscriber_count() > 0 && subscribers.iter().all(|s| s.publisher_count() > 0)
        })?;
        let client = Self {
            publisher,
            answers,
            _subscribers: subscribers,
            with_odom,
            next: 1,
        };
        // rosrust reports a publisher as soon as it starts connecting, so
        // the first pongs may be lost: ping (id 0) until one comes back.
        let end = Instant::now() + Duration::from_secs(15);
        loop {
            let mut msg = Twist::default();
            msg.linear.x = 0.0;
            client
                .publisher
                .send(msg)
                .map_err(|e| RosError::ros("publish on", "ping", e))?;
            if let Ok((0, false)) = client.answers.recv_timeout(Duration::from_millis(100)) {
                break;
            }
            if Instant::now() > end {
                return Err(RosError::ros("hear back on", "pong", "the echo never answered"));
            }
        }
        // Drop late duplicates of the handshake.
        std::thread::sleep(Duration::from_millis(100));
        while client.answers.try_recv().is_ok() {}
        Ok(client)
    }

    fn run(&mut self, n: usize) -> Result<Timings, RosError> {
        let mut trips = Vec::with_capacity(n);
        let start = Instant::now();
        for _ in 0..n {
            let id = self.next;
            self.next += 1;
            let t0 = Instant::now();
            let mut msg = Twist::default();
            msg.linear.x = f64::from(id);
            self.publisher
                .send(msg)
                .map_err(|e| RosError::ros("publish on", "ping", e))?;
            // Like the lockstep client: the scan, then (with odometry) the
            // odometry of the same step, which may have come first.
            let (mut scan, mut odom) = (false, !self.with_odom);
            while !(scan && odom) {
                match self.answers.recv_timeout(Duration::from_secs(5)) {
                    Ok((got, is_odom)) if got == id => {
                        if is_odom {
                            odom = true;
                        } else {
                            scan = true;
                        }
                    }
                    Ok(_) => continue,
                    Err(_) => {
                        return Err(RosError::ros(
                            "hear back on",
                            "pong",
                            format!("no answer to ping {id}"),
                        ))
                    }
                }
            }
            trips.push(t0.elapsed());
        }
        Ok(Timings::new(trips, start.elapsed()))
    }
}

/// What the client keeps of one scan or odometry message.
enum Heard {
    Scan { stamp_ns: i64, len: usize },
    Odom { stamp_ns: i64, x: f64, y: f64 },
}

struct LockstepClient {
    publisher: rosrust::Publisher<Twist>,
    heard: mpsc::Receiver<Heard>,
    _subscribers: Vec<rosrust::Subscriber>,
    /// Subscribed to odom; each step then waits for it too.
    with_odom: bool,
    last_odom_ns: i64,
    last_stamp_ns: i64,
    first_scan_len: usize,
    period: Option<f64>,
    stamp_errors: usize,
    last_xy: [f64; 2],
    /// Called through our bounded client (a dead sim is an error within
    /// `CallOptions::give_up_after`, not rosrust's 33 s of retries).
    reset: ServiceTarget,
}

impl LockstepClient {
    fn connect(sim: &mut ChildGuard, with_odom: bool) -> Result<Self, RosError> {
        let (tx, heard) = mpsc::channel();
        let odom_tx = tx.clone();
        let scan = rosrust::subscribe("scan", 100, move |m: LaserScan| {
            let _ = tx.send(Heard::Scan {
                stamp_ns: m.header.stamp.nanos(),
                len: m.ranges.len(),
            });
        })
        .map_err(|e| RosError::ros("subscribe to", "scan", e))?;
        let mut subscribers = vec![scan];
        if with_odom {
            subscribers.push(subscribe_odom(odom_tx)?);
        }
        let publisher = rosrust::publish::<Twist>("cmd_vel", 100)
            .map_err(|e| RosError::ros("advertise", "cmd_vel", e))?;
        wait_until("the sim node", Duration::from_secs(30), || {
            let _ = sim.check_alive();
            publisher.subscriber_count() > 0 && subscribers[0].publisher_count() > 0
        })?;
        let reset = ServiceTarget::new("gazebo/reset_simulation")
            .map_err(|e| RosError::ros("connect to", "gazebo/reset_simulation", e))?;
        let mut client = Self {
            reset,
            publisher,
            heard,
            _subscribers: subscribers,
            with_odom,
            last_odom_ns: -1,
            last_stamp_ns: -1,
            first_scan_len: 0,
            period: None,
            stamp_errors: 0,
            last_xy: [f64::NAN; 2],
        };
        // The sim publishes (latched) its first observation at start-up.
        client.first_scan_len = client.next_scan()?.1;
        Ok(client)
    }

    /// Blocks until a scan newer than the last one; returns (stamp, length).
    fn next_scan(&mut self) -> Result<(i64, usize), RosError> {
        loop {
            match self.heard.recv_timeout(Duration::from_secs(5)) {
                Ok(Heard::Scan { stamp_ns, len }) if stamp_ns > self.last_stamp_ns => {
                    let previous = self.last_stamp_ns;
                    self.last_stamp_ns = stamp_ns;
                    if previous >= 0 {
                        let step = (stamp_ns - previous) as f64 * 1e-9;
                        match self.period {
                            None => self.period = Some(step),
                            Some(p) if (step - p).abs() > 1e-6 => self.stamp_errors += 1,
                            Some(_) => {}
                        }
                    }
                    return Ok((stamp_ns, len));
                }
                Ok(Heard::Scan { .. }) => continue,
                Ok(Heard::Odom { stamp_ns, x, y }) => {
                    self.last_odom_ns = stamp_ns;
                    self.last_xy = [x, y];
                }
                Err(_) => {
                    return Err(RosError::ros(
                        "hear back on",
                        "scan",
                        "no scan within 5 s of a cmd_vel",
                    ))
                }
            }
        }
    }

    /// `reset_simulation`; the sim answers with a scan stamped 0.
    fn reset(&mut self) -> Result<(), RosError> {
        self.reset
            .call::<rosrust_msg::std_srvs::Empty>(
                &rosrust_msg::std_srvs::EmptyReq {},
                &CallOptions::default(),
                &rosrust::is_ok,
            )
            .map_err(|e| RosError::ros("call", "gazebo/reset_simulation", e))?;
        self.last_stamp_ns = -1;
        let (stamp, _) = self.next_scan()?;
        if stamp != 0 {
            return Err(RosError::ros("reset", "the sim", format!("first scan after the reset is stamped {stamp} ns")));
        }
        Ok(())
    }

    fn run(&mut self, n: usize, (linear, angular): (f64, f64)) -> Result<Timings, RosError> {
        let mut trips = Vec::with_capacity(n);
        let start = Instant::now();
        for _ in 0..n {
            let t0 = Instant::now();
            let mut cmd = Twist::default();
            cmd.linear.x = linear;
            cmd.angular.z = angular;
            self.publisher
                .send(cmd)
                .map_err(|e| RosError::ros("publish on", "cmd_vel", e))?;
            let (stamp, _) = self.next_scan()?;
            if self.with_odom {
                self.wait_odom(stamp)?;
            }
            trips.push(t0.elapsed());
        }
        Ok(Timings::new(trips, start.elapsed()))
    }

    /// Blocks until the odometry stamped `stamp_ns` (it may have come first).
    fn wait_odom(&mut self, stamp_ns: i64) -> Result<(), RosError> {
        while self.last_odom_ns < stamp_ns {
            match self.heard.recv_timeout(Duration::from_secs(5)) {
                Ok(Heard::Odom { stamp_ns, x, y }) => {
                    self.last_odom_ns = stamp_ns;
                    self.last_xy = [x, y];
                }
                Ok(Heard::Scan { .. }) => {}
                Err(_) => return Err(RosError::ros("hear back on", "odom", "no odometry with the scan's stamp")),
            }
        }
        Ok(())
    }

    /// Where odometry puts the robot now: `odom` is latched in lockstep, so a
    /// fresh subscriber gets the latest message. (A second subscription in
    /// the same process would share the first one's connection and get
    /// nothing, hence the shortcut.)
    fn final_position(&mut self) -> Result<[f64; 2], RosError> {
        if self.with_odom {
            return Ok(self.last_xy);
        }
        let (tx, rx) = mpsc::channel();
        let _sub = subscribe_odom(tx)?;
        match rx.recv_timeout(Duration::from_secs(5)) {
            Ok(Heard::Odom { x, y, .. }) => Ok([x, y]),
            _ => Err(RosError::ros("hear back on", "odom", "no latched odometry")),
        }
    }
}

fn subscribe_odom(tx: mpsc::Sender<Heard>) -> Result<rosrust::Subscriber, RosError> {
    rosrust::subscribe("odom", 100, move |m: rosrust_msg::nav_msgs::Odometry| {
        let _ = tx.send(Heard::Odom {
            stamp_ns: m.header.stamp.nanos(),
            x: m.pose.pose.position.x,
            y: m.pose.pose.position.y,
        });
    })
    .map_err(|e| RosError::ros("subscribe to", "odom", e))
}

/// The echo process: answers each `ping` with a `pong_odom` and a `pong`
/// scan of `samples` ranges, both with the ping's `linear.x` as `header.seq`.
pub fn echo_main(samples: usize) -> Result<(), RosError> {
    rosrust::try_init_with_options("bench_echo", true)
        .map_err(|e| RosError::ros("connect to", "the master", e))?;
    // Answered in the subscriber callback, the shortest path rosrust offers
    // (and the one the sim node takes in lockstep).
    // Latched, as the sim node's odom and scan are in lockstep; the same
    // frame names, so the messages have the sim node's sizes.
    let outlets = std::sync::Mutex::new((
        Outlet::<rosrust_msg::nav_msgs::Odometry>::new("pong_odom", 100, true)?,
        Outlet::<LaserScan>::new("pong", 100, true)?,
    ));
    let mut odom = rosrust_msg::nav_msgs::Odometry::default();
    odom.header.frame_id = "odom".into();
    odom.child_frame_id = "base_footprint".into();
    let mut scan = LaserScan {
        ranges: vec![1.0; samples],
        intensities: vec![0.0; samples],
        ..Default::default()
    };
    scan.header.frame_id = "base_scan".into();
    let _sub = rosrust::subscribe("ping", 100, move |m: Twist| {
        let mut guard = outlets.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let (odom_out, scan_out) = &mut *guard;
        let id = m.linear.x as u32;
        let sent = odom_out
            .publish_with(|_| {
                let mut msg = odom.clone();
                msg.header.seq = id;
                msg
            })
            .and_then(|_| {
                scan_out.publish_with(|_| {
                    let mut msg = scan.clone();
                    msg.header.seq = id;
                    msg
                })
            });
        if let Err(e) = sent {
            rosrust::ros_err!("bench echo: {}", e);
        }
    })
    .map_err(|e| RosError::ros("subscribe to", "ping", e))?;
    rosrust::spin();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timings_rate_and_quantiles() {
        let trips: Vec<_> = [300u64, 100, 200, 400]
            .iter()
            .map(|&u| Duration::from_micros(u))
            .collect();
        let t = Timings::new(trips, Duration::from_millis(2));
        assert!((t.rate() - 2000.0).abs() < 1e-9);
        assert!((t.quantile_us(0.0) - 100.0).abs() < 1e-9);
        assert!((t.quantile_us(1.0) - 400.0).abs() < 1e-9);
        assert!(Timings::new(vec![], Duration::ZERO)
            .quantile_us(0.5)
            .is_nan());
    }

    #[test]
    fn ratios_pool_the_rounds() {
        let t = |ms: u64| Timings::new(vec![Duration::from_micros(1); 10], Duration::from_millis(ms));
        let r = BenchReport {
            ping_pong: vec![t(2), t(1), t(1)],
            lockstep: vec![t(4), t(2), t(4)],
            scan_samples: 360,
            period: 0.2,
            stamp_errors: 0,
            final_xy: [0.0; 2],
        };
        // 30 trips in 4 ms against 30 trips in 10 ms.
        assert!((r.ratio().unwrap() - 0.4).abs() < 1e-12);
        // Per round: 0.5, 0.5, 0.25.
        assert!((r.median_round_ratio().unwrap() - 0.5).abs() < 1e-12);
    }
}
