//! `bench_ros`: lockstep round trips (`cmd_vel` -> `scan`) against the bare
//! rosrust topic ping-pong between two processes, measured in one run on a
//! private ROS master.
//!
//! Processes: this one (the client, like a trainer), a `rosmaster` on a free
//! port, the sim node in lockstep mode, and an echo process (this binary
//! with `--echo`) that answers each `ping` (geometry_msgs/Twist, like
//! `cmd_vel`) with a `pong` (sensor_msgs/LaserScan as large as the sim's
//! scan, published the way the sim node publishes). Both loops are the same
//! on the client side: publish, then block until the answer arrives, so the
//! ratio is the share of the transport's speed that the simulator keeps.

use super::error::RosError;
use super::publish::Outlet;
use rosrust_msg::geometry_msgs::Twist;
use rosrust_msg::sensor_msgs::LaserScan;
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Options of one benchmark run.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// Measured round trips per loop and round.
    pub steps: usize,
    /// Unmeasured round trips before each measurement (connections warm up).
    pub warmup: usize,
    /// Rounds; each round measures ping-pong, then lockstep.
    pub rounds: usize,
    /// World file for the sim node.
    pub world: PathBuf,
    /// URDF file for the sim node.
    pub robot: PathBuf,
    /// Set `/use_sim_time` for the sim node, as `sim.launch` does (rosrust
    /// then subscribes the node to its own `/clock`).
    pub sim_time: bool,
    /// Every command, linear m/s and angular rad/s (the robot drives in a
    /// circle, so it never reaches a wall however long the run).
    pub command: (f64, f64),
    /// Measure the ping-pong only (no sim node), with pongs of this many
    /// ranges.
    pub ping_only: Option<usize>,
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
}

impl Timings {
    fn new(mut round_trips: Vec<Duration>, total: Duration) -> Self {
        round_trips.sort();
        Self {
            round_trips,
            total,
            cpu_ns: None,
        }
    }

    /// CPU microseconds per round trip: (client, answering process).
    pub fn cpu_us_per_trip(&self) -> Option<(f64, f64)> {
        let (c, s) = self.cpu_ns?;
        let n = self.round_trips.len().max(1) as f64;
        Some((c as f64 / n * 1e-3, s as f64 / n * 1e-3))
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
    /// Best round of a loop.
    pub fn best(list: &[Timings]) -> Option<&Timings> {
        list.iter().max_by(|a, b| a.rate().total_cmp(&b.rate()))
    }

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

/// Runs `f` and records the CPU time this process and `other` used meanwhile.
fn with_cpu(other: u32, f: impl FnOnce() -> Result<Timings, RosError>) -> Result<Timings, RosError> {
    let me = std::process::id();
    let before = (cpu_ns(me), cpu_ns(other));
    let mut t = f()?;
    if let (Some(c0), Some(s0), Some(c1), Some(s1)) = (before.0, before.1, cpu_ns(me), cpu_ns(other)) {
        t.cpu_ns = Some((c1.saturating_sub(c0), s1.saturating_sub(s0)));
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
/// `sim_node` the sim node binary.
pub fn run(opts: &BenchOptions, exe: &Path, sim_node: &Path) -> Result<BenchReport, RosError> {
    let needed = if opts.ping_only.is_some() {
        vec![]
    } else {
        vec![opts.world.as_path(), opts.robot.as_path(), sim_node]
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
                .arg(format!("_world:={}", opts.world.display()))
                .arg(format!("_robot:={}", opts.robot.display()))
                .stdout(Stdio::null()),
        )?),
    };
    let mut lock = match sim.as_mut() {
        Some(s) => Some(LockstepClient::connect(s)?),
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
    let mut ping = PingClient::connect(&mut echo)?;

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
    if let Some(lock) = &lock {
        report.period = lock.period.unwrap_or(f64::NAN);
        report.stamp_errors = lock.stamp_errors;
        report.final_xy = lock.last_xy;
    }
    Ok(report)
}

fn set_param(name: &str, value: bool) -> Result<(), RosError> {
    rosrust::param(name)
        .ok_or_else(|| RosError::ros("resolve", name, "bad name"))?
        .set(&value)
        .map_err(|e| RosError::ros("set", name, e))
}

struct PingClient {
    publisher: rosrust::Publisher<Twist>,
    answers: mpsc::Receiver<u32>,
    _subscriber: rosrust::Subscriber,
    next: u32,
}

impl PingClient {
    fn connect(echo: &mut ChildGuard) -> Result<Self, RosError> {
        let (tx, answers) = mpsc::channel();
        let subscriber = rosrust::subscribe("pong", 100, move |m: LaserScan| {
            let _ = tx.send(m.header.seq);
        })
        .map_err(|e| RosError::ros("subscribe to", "pong", e))?;
        let publisher = rosrust::publish::<Twist>("ping", 100)
            .map_err(|e| RosError::ros("advertise", "ping", e))?;
        wait_until("the echo process", Duration::from_secs(15), || {
            let _ = echo.check_alive();
            publisher.subscriber_count() > 0 && subscriber.publisher_count() > 0
        })?;
        let client = Self {
            publisher,
            answers,
            _subscriber: subscriber,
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
            if let Ok(0) = client.answers.recv_timeout(Duration::from_millis(100)) {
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
            loop {
                match self.answers.recv_timeout(Duration::from_secs(5)) {
                    Ok(got) if got == id => break,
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
    Odom { x: f64, y: f64 },
}

struct LockstepClient {
    publisher: rosrust::Publisher<Twist>,
    heard: mpsc::Receiver<Heard>,
    _subscribers: [rosrust::Subscriber; 2],
    last_stamp_ns: i64,
    first_scan_len: usize,
    period: Option<f64>,
    stamp_errors: usize,
    last_xy: [f64; 2],
    reset: rosrust::Client<rosrust_msg::std_srvs::Empty>,
}

impl LockstepClient {
    fn connect(sim: &mut ChildGuard) -> Result<Self, RosError> {
        let (tx, heard) = mpsc::channel();
        let tx2 = tx.clone();
        let scan = rosrust::subscribe("scan", 100, move |m: LaserScan| {
            let _ = tx.send(Heard::Scan {
                stamp_ns: m.header.stamp.nanos(),
                len: m.ranges.len(),
            });
        })
        .map_err(|e| RosError::ros("subscribe to", "scan", e))?;
        let odom = rosrust::subscribe("odom", 100, move |m: rosrust_msg::nav_msgs::Odometry| {
            let _ = tx2.send(Heard::Odom {
                x: m.pose.pose.position.x,
                y: m.pose.pose.position.y,
            });
        })
        .map_err(|e| RosError::ros("subscribe to", "odom", e))?;
        let publisher = rosrust::publish::<Twist>("cmd_vel", 100)
            .map_err(|e| RosError::ros("advertise", "cmd_vel", e))?;
        wait_until("the sim node", Duration::from_secs(30), || {
            let _ = sim.check_alive();
            publisher.subscriber_count() > 0 && scan.publisher_count() > 0
        })?;
        let reset = rosrust::client::<rosrust_msg::std_srvs::Empty>("gazebo/reset_simulation")
            .map_err(|e| RosError::ros("connect to", "gazebo/reset_simulation", e))?;
        let mut client = Self {
            reset,
            publisher,
            heard,
            _subscribers: [scan, odom],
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
                Ok(Heard::Odom { x, y }) => self.last_xy = [x, y],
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
            .req(&rosrust_msg::std_srvs::EmptyReq {})
            .map_err(|e| RosError::ros("call", "gazebo/reset_simulation", e))?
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
            self.next_scan()?;
            trips.push(t0.elapsed());
        }
        let total = start.elapsed();
        // Odometry of the last step was published before its scan; collect it.
        while let Ok(h) = self.heard.recv_timeout(Duration::from_millis(50)) {
            if let Heard::Odom { x, y } = h {
                self.last_xy = [x, y];
            }
        }
        Ok(Timings::new(trips, total))
    }
}

/// The echo process: answers each `ping` with a `pong` scan of `samples`
/// ranges whose `header.seq` is the ping's `linear.x`.
pub fn echo_main(samples: usize) -> Result<(), RosError> {
    rosrust::try_init_with_options("bench_echo", true)
        .map_err(|e| RosError::ros("connect to", "the master", e))?;
    let mut pong = Outlet::<LaserScan>::new("pong", 100, false)?;
    let (tx, rx) = mpsc::channel::<u32>();
    let _sub = rosrust::subscribe("ping", 100, move |m: Twist| {
        let _ = tx.send(m.linear.x as u32);
    })
    .map_err(|e| RosError::ros("subscribe to", "ping", e))?;
    let template = LaserScan {
        ranges: vec![1.0; samples],
        intensities: vec![0.0; samples],
        ..Default::default()
    };
    while rosrust::is_ok() {
        let Ok(id) = rx.recv_timeout(Duration::from_millis(200)) else {
            continue;
        };
        pong.publish_with(|_| {
            let mut m = template.clone();
            m.header.seq = id;
            m
        })?;
    }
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
        assert!((BenchReport::best(&r.lockstep).unwrap().rate() - 5000.0).abs() < 1e-6);
    }
}
