//! The simulator: a URDF robot driven by the diff-drive model through a
//! Bullet world of static obstacles, with a laser, odometry and a clock.
//!
//! The robot is kinematic: each physics substep ramps the wheel speeds
//! towards the command (acceleration and torque limits), moves the robot
//! exactly along the resulting arc, then tests its collision shape against
//! the world. On a new contact the robot goes back to its last free pose and
//! its wheels stop; the contact is recorded. Obstacles never move unless told
//! to, whether or not their SDF marks them static (the robot cannot push
//! them). A Gazebo-like dynamic body would add mass, friction and solver
//! tuning without changing what the learner sees (it stops at the first
//! contact), and would be much slower.
//!
//! Beside it: input checks in `validate`, the world models in `model_set`,
//! odometry in `odometry`, the laser in `laser`.

use super::config::SimConfig;
use super::convert::{
    iso_is_finite, iso_to_pose2, laser_in_root, pose2_is_finite, pose2_to_iso, to_pose, to_primitive,
};
use super::diff_drive::{integrate_arc, ramp, wrap_angle, DriveParams, LEFT, RIGHT};
use super::laser::{laser_noise_rng, LaserModel, Scan};
use super::model_set::ModelSet;
use super::odometry::{self, Odometry};
use super::validate::{validate_config, validate_robot};
use super::SimError;
use crate::bullet::{self, BulletWorld};
use crate::model::{ConstantTwist, OdometrySource, Pose2, Robot, Shape, World, WorldModel};
use nalgebra::{Isometry3, Point3, Vector3};
use rand_chacha::ChaCha8Rng;

/// What [`Simulator::set_command`] did with a command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CommandStatus {
    /// Used as given.
    Accepted,
    /// Beyond `max_linear`/`max_angular`; these clamped values are used.
    Clamped { linear: f64, angular: f64 },
    /// A component was not finite; the previous command stays in force.
    Ignored,
}

/// A contact between the robot and a world model.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Name of the model touched.
    pub model: String,
    /// Name of its collision shape (may be empty).
    pub collision: String,
    /// Contact point on the model, world frame (m).
    pub point: Point3<f64>,
    /// Penetration depth (m).
    pub depth: f64,
}

/// The deterministic simulator; see the module docs.
#[derive(Debug)]
pub struct Simulator {
    robot: Robot,
    cfg: SimConfig,
    bullet: BulletWorld,
    models: ModelSet,
    drive: DriveParams,
    laser: Option<LaserModel>,
    odom_rng: ChaCha8Rng,

    time_ns: u64,
    /// `reset` calls since construction or `reseed` (part of the laser
    /// noise key).
    resets: u64,
    /// `reset`/`reset_world` calls since `reseed`: the episode number of the
    /// task motions' random draws.
    motion_epoch: u64,
    pose: Pose2,
    command: (f64, f64),
    /// Current rim speeds (m/s), left and right.
    rim: [f64; 2],
    /// Wheel joint angles (rad), left and right.
    wheel_angle: [f64; 2],
    encoder_pose: Pose2,
    /// Deepest penetration at the current pose (m); 0 when free.
    penetration: f64,
    contacts: Vec<Contact>,
    odom: Odometry,

    contact_buf: Vec<bullet::Contact>,
    ray_dirs: Vec<f64>,
    ray_hits: Vec<f64>,
}


impl Simulator {
    /// Builds the simulator: the robot at `cfg.spawn`, every model of `world`
    /// as a static obstacle, time 0.
    pub fn new(robot: &Robot, world: &World, cfg: SimConfig) -> Result<Self, SimError> {
        validate_config(&cfg)?;
        validate_robot(robot)?;
        let dd = &robot.diff_drive;
        let mass: f64 = robot
            .links
            .iter()
            .map(|l| l.mass)
            .filter(|m| m.is_finite() && *m > 0.0)
            .sum();
        let drive = DriveParams::new(
            dd.wheel_separation,
            dd.wheel_diameter,
            dd.wheel_acceleration,
            dd.wheel_torque,
            mass,
        );
        let laser = match (&robot.laser, laser_in_root(robot)?) {
            (Some(l), Some(p)) => Some(LaserModel::new(l, p)),
            _ => None,
        };

        let mut bullet = BulletWorld::new()?;
        let parts = robot.collisions_in_root();
        if parts.is_empty() {
            log::warn!(
                "robot '{}' has no collision shapes: it will never touch anything",
                robot.name
            );
        }
        for part in &parts {
            if matches!(part.shape, Shape::Plane { .. }) {
                log::warn!(
                    "robot '{}': plane collision '{}' skipped (a robot part must be finite)",
                    robot.name,
                    part.name
                );
                continue;
            }
            bullet
                .add_robot_part(&to_primitive(&part.shape), &to_pose(&part.pose))
                .map_err(|source| SimError::Shape {
                    model: robot.name.clone(),
                    collision: part.name.clone(),
                    source,
                })?;
        }

        let odom_rng = odometry::odom_rng(cfg.seed);
        let n_rays = laser.as_ref().map_or(0, |l| l.local_dirs.len());
        let spawn = Pose2::new(cfg.spawn.x, cfg.spawn.y, wrap_angle(cfg.spawn.yaw));
        let mut sim = Self {
            robot: robot.clone(),
            cfg,
            bullet,
            models: ModelSet::default(),
            drive,
            laser,
            odom_rng,
            time_ns: 0,
            resets: 0,
            motion_epoch: 0,
            pose: spawn,
            command: (0.0, 0.0),
            rim: [0.0; 2],
            wheel_angle: [0.0; 2],
            encoder_pose: spawn,
            penetration: 0.0,
            contacts: Vec::new(),
            odom: Odometry {
                pose: spawn,
                linear: 0.0,
                angular: 0.0,
                source: dd.odometry_source,
                time: 0.0,
            },
            contact_buf: Vec::new(),
            ray_dirs: Vec::with_capacity(3 * n_rays),
            ray_hits: vec![0.0; n_rays],
        };
        for m in &world.models {
            sim.add_model(m)?;
        }
        sim.reset();
        // Start the streams after the reset's odometry draw, so that
        // `reset(); reseed(seed)` replays a new simulator exactly.
        sim.reseed(sim.cfg.seed);
        Ok(sim)
    }

    /// Sets the body twist command: `linear` (m/s), `angular` (rad/s).
    /// Values beyond the configured limits are clamped; a non-finite
    /// component makes the whole command ignored.
    pub fn set_command(&mut self, linear: f64, angular: f64) -> CommandStatus {
        if !(linear.is_finite() && angular.is_finite()) {
            return CommandStatus::Ignored;
        }
        let l = linear.clamp(-self.cfg.max_linear, self.cfg.max_linear);
        let a = angular.clamp(-self.cfg.max_angular, self.cfg.max_angular);
        self.command = (l, a);
        if l != linear || a != angular {
            CommandStatus::Clamped {
                linear: l,
                angular: a,
            }
        } else {
            CommandStatus::Accepted
        }
    }

    /// The command in force (clamped), linear m/s and angular rad/s.
    pub fn command(&self) -> (f64, f64) {
        self.command
    }

    /// Advances simulated time by `dt` seconds in equal substeps no longer
    /// than `1 / physics_rate_hz`. `contacts()` afterwards lists what the
    /// robot touched during this call. A non-finite or non-positive `dt` does
    /// nothing.
    pub fn step(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        let exact = dt * self.cfg.physics_rate_hz;
        // 0.2 s at 100 Hz is 20.000000000000004 in floating point: that is 20
        // substeps, not 21.
        let n = if (exact - exact.round()).abs() < 1e-6 {
            exact.round()
        } else {
            exact.ceil()
        }
        .max(1.0);
        let h = dt / n;
        self.contacts.clear();
        let t0 = self.time_ns;
        for k in 1..=n as u64 {
            if self.models.has_moving() {
                // The substep's contact test that follows sees a model that
                // moved into the robot.
                let now = t0.saturating_add((k as f64 * h * 1e9).round() as u64);
                self.models.move_all(&mut self.bullet, now);
            }
            self.substep(h);
        }
        self.time_ns = t0.saturating_add((dt * 1e9).round() as u64);
        self.refresh_odometry();
    }

    /// Number of physics substeps that `step(dt)` takes.
    pub fn substeps_for(&self, dt: f64) -> u64 {
        let exact = dt * self.cfg.physics_rate_hz;
        if !(exact.is_finite() && exact > 0.0) {
            return 0;
        }
        (if (exact - exact.round()).abs() < 1e-6 {
            exact.round()
        } else {
            exact.ceil()
        })
        .max(1.0) as u64
    }

    fn substep(&mut self, h: f64) {
        let target = self.drive.wheel_speeds(self.command.0, self.command.1);
        self.rim = ramp(self.rim, target, self.drive.max_rim_acceleration, h);
        let (v, w) = self.drive.twist(self.rim);
        let next = integrate_arc(self.pose, v, w, h);
        let mut depth = self.contacts_at(next);
        if depth > self.penetration && self.models.has_moving() {
            // A model may have moved into the robot where it stands: that is
            // a contact, and from there the robot may back out as it could
            // from a teleport into an obstacle. (Tested only on a new overlap,
            // so a free robot pays nothing.)
            let here = self.contacts_at(self.pose);
            if here > self.penetration {
                self.penetration = here;
                depth = self.contacts_at(next);
            }
        }
        if depth > 0.0 && !(self.penetration > 0.0 && depth <= self.penetration) {
            // A new (or deeper) overlap: stay at the last free pose and stop.
            // A robot that already overlaps (placed there) may move as long as
            // it does not dig in deeper, so it can back out.
            self.rim = [0.0; 2];
            return;
        }
        self.pose = next;
        self.penetration = depth;
        let slip = self.cfg.odom_noise.wheel_slip_stddev;
        let mut travel = [0.0; 2];
        for i in [LEFT, RIGHT] {
            travel[i] = self.rim[i] * h;
            self.wheel_angle[i] += travel[i] / self.drive.wheel_radius;
        }
        if self.robot.diff_drive.odometry_source == OdometrySource::Encoder {
            self.encoder_pose =
                odometry::encoder_step(self.encoder_pose, travel, slip, &self.drive, h, &mut self.odom_rng);
        }
    }

    /// Places the robot's collision shape at `pose`, records its contacts in
    /// `self.contacts` (one per model, the deepest) and returns the deepest
    /// penetration (0 when free).
    fn contacts_at(&mut self, pose: Pose2) -> f64 {
        let lifted = to_pose(&pose2_to_iso(pose, self.cfg.ground_clearance));
        if let Err(e) = self.bullet.set_robot_pose(&lifted) {
            // Poses are kept finite, so this is a bug, not bad input.
            log::error!("cannot place the robot at {pose:?}: {e}");
            return 0.0;
        }
        self.bullet.robot_contacts(&mut self.contact_buf);
        let mut deepest = 0.0f64;
        for c in &self.contact_buf {
            deepest = deepest.max(c.depth);
            let Some((model, part)) = self.models.owner(c.object) else {
                continue;
            };
            let point = Point3::new(c.point[0], c.point[1], c.point[2]);
            match self.contacts.iter_mut().find(|k| &k.model == model) {
                Some(k) if k.depth >= c.depth => {}
                Some(k) => {
                    k.collision.clone_from(&part.collision);
                    k.point = point;
                    k.depth = c.depth;
                }
                None => self.contacts.push(Contact {
                    model: model.clone(),
                    collision: part.collision.clone(),
                    point,
                    depth: c.depth,
                }),
            }
        }
        deepest
    }

    fn refresh_odometry(&mut self) {
        let twist = self.drive.twist(self.rim);
        let time = self.time();
        self.odom = odometry::sample(
            self.robot.diff_drive.odometry_source,
            self.pose,
            self.encoder_pose,
            twist,
            self.cfg.odom_noise,
            &mut self.odom_rng,
            time,
        );
    }

    /// Simulated seconds since start or the last `reset`.
    pub fn time(&self) -> f64 {
        self.time_ns as f64 * 1e-9
    }

    /// Simulated nanoseconds since start or the last `reset` (exact).
    pub fn time_nanos(&self) -> u64 {
        self.time_ns
    }

    /// Pose of the robot's root link (`base_footprint`) in the world.
    pub fn robot_pose(&self) -> Pose2 {
        self.pose
    }

    /// Body-frame linear (m/s) and angular (rad/s) speed.
    pub fn robot_twist(&self) -> (f64, f64) {
        self.drive.twist(self.rim)
    }

    /// Wheel joints (position rad, velocity rad/s), left then right.
    pub fn wheel_states(&self) -> [(f64, f64); 2] {
        let r = self.drive.wheel_radius;
        [
            (self.wheel_angle[LEFT], self.rim[LEFT] / r),
            (self.wheel_angle[RIGHT], self.rim[RIGHT] / r),
        ]
    }

    /// The latest odometry sample (taken at the end of each `step`, reset or
    /// pose change), per the robot's `odometrySource`, with the configured
    /// noise.
    pub fn odometry(&self) -> Odometry {
        self.odom
    }

    /// One laser scan from the current pose: one batched ray cast in the
    /// sensor's scan plane, ranges masked as Gazebo does, noise from the
    /// seed and the simulated time (see `super::laser::laser_noise_rng`) when `laser_noise` is on. A robot without a laser
    /// gets a scan with no ranges.
    pub fn scan(&mut self) -> Scan {
        let time = self.time();
        let Some(laser) = &self.laser else {
            return Scan {
                angle_min: 0.0,
                angle_max: 0.0,
                angle_increment: 0.0,
                time_increment: 0.0,
                scan_time: 0.0,
                range_min: 0.0,
                range_max: 0.0,
                ranges: Vec::new(),
                time,
            };
        };
        let sensor = pose2_to_iso(self.pose, 0.0) * laser.in_root;
        self.ray_dirs.clear();
        for d in &laser.local_dirs {
            let w = sensor.rotation * d;
            self.ray_dirs.extend_from_slice(&[w.x, w.y, w.z]);
        }
        let o = sensor.translation.vector;
        if let Err(e) = self.bullet.cast_rays(
            [o.x, o.y, o.z],
            &self.ray_dirs,
            laser.range_max,
            &mut self.ray_hits,
        ) {
            // Inputs are validated at construction, so this is a bug.
            log::error!("laser ray cast failed: {e}");
            self.ray_hits.fill(f64::INFINITY);
        }
        let noisy = self.cfg.laser_noise && (laser.noise_stddev > 0.0 || laser.noise_mean != 0.0);
        let mut ranges = Vec::with_capacity(self.ray_hits.len());
        laser.fill_ranges(
            &self.ray_hits,
            noisy.then(|| laser_noise_rng(self.cfg.seed, self.resets, self.time_ns)).as_mut(),
            &mut ranges,
        );
        laser.scan(ranges, time)
    }

    /// True when the robot touched something during the last `step` (or
    /// overlaps something after a reset or pose change).
    pub fn in_collision(&self) -> bool {
        !self.contacts.is_empty()
    }

    /// The contacts behind [`Self::in_collision`], one per model touched.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// Gazebo's `reset_simulation`: models and robot back to their initial
    /// poses, wheels and command zeroed, contacts cleared, time 0. The random
    /// streams continue (call [`Self::reseed`] to restart them).
    pub fn reset(&mut self) {
        self.time_ns = 0;
        self.resets = self.resets.wrapping_add(1);
        self.reset_world();
    }

    /// Gazebo's `reset_world`: like [`Self::reset`] but time keeps running.
    /// Every model's motion starts again from its initial pose, a task
    /// motion with new random draws (the next episode of its stream).
    pub fn reset_world(&mut self) {
        self.motion_epoch = self.motion_epoch.wrapping_add(1);
        self.models.return_to_initial_poses(&mut self.bullet);
        self.restart_motions();
        self.command = (0.0, 0.0);
        self.wheel_angle = [0.0; 2];
        self.encoder_pose = self.spawn();
        self.place_robot(self.spawn());
    }

    /// Restarts the random streams from `seed`. Called right after
    /// [`Self::reset`], the run that follows is bit-identical to that of a new
    /// simulator built with this seed.
    pub fn reseed(&mut self, seed: u64) {
        self.cfg.seed = seed;
        self.resets = 0;
        self.motion_epoch = 0;
        self.restart_motions();
        self.odom_rng = odometry::odom_rng(seed);
    }

    /// (Re)starts every model's own motion at the current time, from its
    /// initial pose, drawing from episode `motion_epoch`'s streams; commanded
    /// twists end.
    fn restart_motions(&mut self) {
        let (seed, epoch, now) = (self.cfg.seed, self.motion_epoch, self.time_ns);
        self.models.restart_motions(&mut self.bullet, seed, epoch, now);
    }

    fn spawn(&self) -> Pose2 {
        Pose2::new(
            self.cfg.spawn.x,
            self.cfg.spawn.y,
            wrap_angle(self.cfg.spawn.yaw),
        )
    }

    /// Teleports the robot (Gazebo's `set_model_state` on the robot): wheels
    /// stop, the command stays. Encoder odometry is not told, as in Gazebo. A
    /// non-finite pose is ignored with a warning.
    pub fn set_robot_pose(&mut self, pose: Pose2) {
        if !pose2_is_finite(pose) {
            log::warn!("ignoring non-finite robot pose {pose:?}");
            return;
        }
        self.place_robot(Pose2::new(pose.x, pose.y, wrap_angle(pose.yaw)));
    }

    fn place_robot(&mut self, pose: Pose2) {
        self.pose = pose;
        self.rim = [0.0; 2];
        self.contacts.clear();
        self.penetration = self.contacts_at(pose);
        self.refresh_odometry();
    }

    /// Adds a model (Gazebo's `spawn_sdf_model`) as a static obstacle; seen
    /// by the next scan and contact test. Names must be unique, and differ
    /// from the robot's.
    pub fn add_model(&mut self, m: &WorldModel) -> Result<(), SimError> {
        let (seed, epoch, now) = (self.cfg.seed, self.motion_epoch, self.time_ns);
        self.models.add(&mut self.bullet, m, &self.robot.name, seed, epoch, now)
    }

    /// Removes a model (Gazebo's `delete_model`).
    pub fn remove_model(&mut self, name: &str) -> Result<(), SimError> {
        self.models.remove(&mut self.bullet, name)
    }

    /// Moves a model (Gazebo's `set_model_state`); naming the robot moves the
    /// robot (its planar part, as [`Self::set_robot_pose`]). A moving model
    /// stops there (its script starts again at the next reset).
    pub fn set_model_pose(&mut self, name: &str, pose: Isometry3<f64>) -> Result<(), SimError> {
        self.set_model_state(name, pose, Vector3::zeros(), Vector3::zeros())
    }

    /// Gazebo's `set_model_state` with a twist: the model is placed at
    /// `pose`, then moves at world-frame `linear` (m/s) and `angular` (rad/s)
    /// velocities in simulated time, as a frictionless free body would, until
    /// the next state or reset; a zero twist leaves it standing. The robot
    /// is driven by its wheels: its twist is ignored (with a debug line).
    /// Nothing changes on an error (non-finite pose or twist, unknown name).
    pub fn set_model_state(
        &mut self,
        name: &str,
        pose: Isometry3<f64>,
        linear: Vector3<f64>,
        angular: Vector3<f64>,
    ) -> Result<(), SimError> {
        if !iso_is_finite(&pose) {
            return Err(SimError::NonFinitePose { name: name.into() });
        }
        if !(linear.iter().chain(angular.iter()).all(|v| v.is_finite())) {
            return Err(SimError::NonFiniteTwist { name: name.into() });
        }
        let twist = ConstantTwist { origin: pose, linear, angular };
        if name == self.robot.name {
            if !twist.is_zero() {
                log::debug!("set_model_state: the twist of robot '{name}' is ignored (its wheels drive it)");
            }
            self.set_robot_pose(iso_to_pose2(&pose));
            return Ok(());
        }
        self.models.set_twist(&mut self.bullet, name, twist, self.time_ns)
    }

    /// A model's world-frame linear (m/s) and angular (rad/s) velocity now:
    /// zero for one standing still, `None` for an unknown name (the robot's
    /// twist is [`Self::robot_twist`]).
    pub fn model_twist(&self, name: &str) -> Option<(Vector3<f64>, Vector3<f64>)> {
        self.models.twist(name, self.time_ns)
    }

    /// True when some model moves (a script or a commanded twist).
    pub fn has_moving_models(&self) -> bool {
        self.models.has_moving()
    }

    /// Every world model (not the robot) with its current pose, in the order
    /// loaded or added.
    pub fn models(&self) -> impl Iterator<Item = (&str, Isometry3<f64>)> {
        self.models.iter()
    }

    /// A model's description, with its current pose.
    pub fn model(&self, name: &str) -> Option<&WorldModel> {
        self.models.get(name)
    }

    /// The robot description the simulator was built from.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The options in force.
    pub fn config(&self) -> &SimConfig {
        &self.cfg
    }
}


#[cfg(test)]
mod tests {
    use crate::model::fixtures::{
        block, burger_robot, cylinder, ground_plane, single_shape_model, world,
    };
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn quiet() -> SimConfig {
        SimConfig {
            laser_noise: false,
            ..SimConfig::default()
        }
    }

    fn sim_with(models: Vec<WorldModel>, cfg: SimConfig) -> Simulator {
        let mut all = vec![ground_plane()];
        all.extend(models);
        Simulator::new(&burger_robot(), &world("test", all), cfg).unwrap()
    }

    /// Sensor origin and ray directions (2D, world frame) for the robot at `pose`.
    fn rays(sim: &Simulator, pose: Pose2) -> ([f64; 2], Vec<[f64; 2]>) {
        let laser = sim.laser.as_ref().unwrap();
        let n = laser.local_dirs.len();
        let origin = [pose.x, pose.y];
        let dirs = (0..n)
            .map(|i| {
                let a = pose.yaw + laser.angle_min + laser.angle_increment * i as f64;
                [a.cos(), a.sin()]
            })
            .collect();
        (origin, dirs)
    }

    fn ray_circle(o: [f64; 2], u: [f64; 2], c: [f64; 2], r: f64) -> Option<f64> {
        let d = [c[0] - o[0], c[1] - o[1]];
        let b = d[0] * u[0] + d[1] * u[1];
        let disc = b * b - (d[0] * d[0] + d[1] * d[1] - r * r);
        (disc >= 0.0 && b - disc.sqrt() > 0.0).then(|| b - disc.sqrt())
    }

    /// Ray against a rectangle centred at `c`, turned by `yaw`, full sides `size`.
    fn ray_rect(o: [f64; 2], u: [f64; 2], c: [f64; 2], yaw: f64, size: [f64; 2]) -> Option<f64> {
        let (cs, sn) = (yaw.cos(), yaw.sin());
        let rel = [o[0] - c[0], o[1] - c[1]];
        let lo = [cs * rel[0] + sn * rel[1], -sn * rel[0] + cs * rel[1]];
        let lu = [cs * u[0] + sn * u[1], -sn * u[0] + cs * u[1]];
        let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
        for k in 0..2 {
            let h = size[k] / 2.0;
            if lu[k].abs() < 1e-15 {
                if lo[k].abs() > h {
                    return None;
                }
            } else {
                let (a, b) = ((-h - lo[k]) / lu[k], (h - lo[k]) / lu[k]);
                t0 = t0.max(a.min(b));
                t1 = t1.min(a.max(b));
            }
        }
        (t0 <= t1 && t0 > 0.0).then_some(t0)
    }

    fn assert_scan_matches(
        sim: &mut Simulator,
        expected: impl Fn([f64; 2], [f64; 2]) -> Option<f64>,
    ) {
        let pose = sim.robot_pose();
        let (o, dirs) = rays(sim, pose);
        let scan = sim.scan();
        assert_eq!(scan.ranges.len(), dirs.len());
        let mut hits = 0;
        for (i, (u, r)) in dirs.iter().zip(&scan.ranges).enumerate() {
            match expected(o, *u).filter(|d| *d < 3.5) {
                Some(d) => {
                    hits += 1;
                    assert!(
                        (*r as f64 - d).abs() < 1e-3,
                        "ray {i}: scan {r}, analytic {d}"
                    );
                }
                None => assert_eq!(*r, f32::INFINITY, "ray {i} should miss"),
            }
        }
        assert!(
            hits >= 3,
            "the obstacle must cover several rays, got {hits}"
        );
    }

    #[test]
    fn laser_matches_analytic_cylinder() {
        let cfg = SimConfig {
            spawn: Pose2::new(0.3, -0.2, 0.4),
            ..quiet()
        };
        let mut sim = sim_with(vec![cylinder("c", 1.5, 0.6, 0.25, 0.5)], cfg);
        assert_scan_matches(&mut sim, |o, u| ray_circle(o, u, [1.5, 0.6], 0.25));
    }

    #[test]
    fn laser_matches_analytic_box() {
        let mut sim = sim_with(vec![block("b", 1.2, -0.4, 0.0, [0.4, 0.6, 0.5])], quiet());
        assert_scan_matches(&mut sim, |o, u| {
            ray_rect(o, u, [1.2, -0.4], 0.0, [0.4, 0.6])
        });
    }

    #[test]
    fn laser_matches_analytic_rotated_box() {
        let cfg = SimConfig {
            spawn: Pose2::new(-0.5, 0.1, -0.3),
            ..quiet()
        };
        let mut sim = sim_with(vec![block("r", 0.6, 0.7, 0.6, [0.8, 0.3, 0.5])], cfg);
        assert_scan_matches(&mut sim, |o, u| ray_rect(o, u, [0.6, 0.7], 0.6, [0.8, 0.3]));
    }

    #[test]
    fn laser_sees_walls_of_an_arena_but_not_beyond_range() {
        let mut sim = sim_with(vec![block("near", 1.0, 0.0, 0.0, [0.1, 4.0, 0.5])], quiet());
        let s = sim.scan();
        assert!((s.ranges[30] - 0.95).abs() < 1e-3, "{}", s.ranges[30]);
        // The outermost rays run parallel to the wall and miss it.
        assert_eq!(s.ranges[0], f32::INFINITY);
        assert_eq!(s.ranges[60], f32::INFINITY);
        assert_eq!(s.range_min, 0.12);
        assert_eq!(s.range_max, 3.5);
        assert!(
            (s.angle_min + FRAC_PI_2 as f32).abs() < 1e-6
                && (s.angle_max - FRAC_PI_2 as f32).abs() < 1e-6
        );
    }

    #[test]
    fn obstacle_inside_range_min_reads_minus_infinity() {
        // Spawned touching a thin post 0.11 m ahead of the sensor.
        let mut sim = sim_with(vec![cylinder("post", 0.13, 0.0, 0.02, 0.5)], quiet());
        assert_eq!(sim.scan().ranges[30], f32::NEG_INFINITY);
    }

    #[test]
    fn straight_drive_covers_the_distance() {
        let mut sim = sim_with(vec![], quiet());
        sim.set_command(0.15, 0.0);
        for _ in 0..50 {
            sim.step(0.2);
        }
        let p = sim.robot_pose();
        let d = p.x.hypot(p.y);
        assert!((d - 1.5).abs() < 0.015, "covered {d} m");
        assert!(p.y.abs() < 1e-9 && p.yaw.abs() < 1e-9);
        assert!((sim.time() - 10.0).abs() < 1e-12);
        assert_eq!(sim.time_nanos(), 10_000_000_000);
        let (v, w) = sim.robot_twist();
        assert!((v - 0.15).abs() < 1e-12 && w.abs() < 1e-12);
        // Wheels turned by distance / radius.
        let [(ql, vl), (qr, _)] = sim.wheel_states();
        assert!((ql - d / 0.033).abs() < 1e-6 && (qr - ql).abs() < 1e-9);
        assert!((vl - 0.15 / 0.033).abs() < 1e-9);
    }

    #[test]
    fn turning_gives_the_commanded_yaw_rate() {
        for v in [0.0, 0.15] {
            let mut sim = sim_with(vec![], quiet());
            sim.set_command(v, 1.5);
            sim.step(0.4); // past the acceleration ramp
            let (lin, ang) = sim.robot_twist();
            assert!((ang - 1.5).abs() < 1e-12 && (lin - v).abs() < 1e-12);
            let yaw0 = sim.robot_pose().yaw;
            for _ in 0..5 {
                sim.step(0.2);
            }
            let turned = wrap_angle(sim.robot_pose().yaw - yaw0);
            assert!((turned - 1.5).abs() < 1e-9, "turned {turned} rad in 1 s");
        }
    }

    #[test]
    fn acceleration_is_limited() {
        let mut sim = sim_with(vec![], quiet());
        sim.set_command(0.15, 0.0);
        sim.step(0.05);
        // wheelAcceleration 1 m/s^2: 0.05 m/s after 0.05 s.
        assert!(
            (sim.robot_twist().0 - 0.05).abs() < 1e-9,
            "{:?}",
            sim.robot_twist()
        );
    }

    #[test]
    fn wall_stops_the_robot_and_is_reported() {
        let mut sim = sim_with(vec![block("wall", 1.0, 0.0, 0.0, [0.1, 2.0, 0.5])], quiet());
        sim.set_command(0.15, 0.0);
        for _ in 0..40 {
            sim.step(0.2);
        }
        let stopped = sim.robot_pose();
        for _ in 0..10 {
            sim.step(0.2);
            assert!(
                sim.in_collision(),
                "pushing into the wall keeps reporting it"
            );
        }
        let p = sim.robot_pose();
        // Front of the 0.105 m base at the wall face x = 0.95.
        assert!(
            p.x <= 0.95 - 0.105 + 1e-4 && p.x > 0.95 - 0.105 - 3e-3,
            "x = {}",
            p.x
        );
        assert!(
            (p.x - stopped.x).abs() < 3e-3,
            "the robot does not creep through"
        );
        let c = &sim.contacts()[0];
        assert_eq!(c.model, "wall");
        assert!(
            (c.point.x - 0.95).abs() < 5e-3 && c.depth > 0.0 && c.depth < 5e-3,
            "{c:?}"
        );
        // Backing away clears the contact.
        sim.set_command(-0.1, 0.0);
        sim.step(0.2);
        sim.step(0.2);
        assert!(!sim.in_collision());
        assert!(sim.robot_pose().x < p.x);
    }

    #[test]
    fn low_obstacle_is_not_seen_but_collides() {
        let mut sim = sim_with(vec![block("curb", 0.6, 0.0, 0.0, [0.1, 1.0, 0.1])], quiet());
        let s = sim.scan();
        assert!(
            s.ranges.iter().all(|r| r.is_infinite() && *r > 0.0),
            "the 0.1 m curb is below the 0.17 m scan plane"
        );
        sim.set_command(0.15, 0.0);
        for _ in 0..30 {
            sim.step(0.2);
        }
        assert!(sim.in_collision());
        assert_eq!(sim.contacts()[0].model, "curb");
        assert!(sim.robot_pose().x < 0.55 - 0.105 + 1e-4);
    }

    #[test]
    fn ground_plane_and_floor_slab_are_not_collisions() {
        // A 0.1 m floor slab whose top is the ground (z = 0), under the ground plane.
        let slab = single_shape_model(
            "floor",
            Isometry3::translation(0.0, 0.0, -0.05),
            Shape::Box {
                size: nalgebra::Vector3::new(5.0, 5.0, 0.1),
            },
        );
        let mut sim = sim_with(vec![slab], quiet());
        assert!(!sim.in_collision(), "{:?}", sim.contacts());
        sim.set_command(0.15, 0.5);
        sim.step(2.0);
        assert!(!sim.in_collision(), "{:?}", sim.contacts());
        // A 3 mm mat is below the 5 mm clearance; without the lift the
        // wheels sink into it.
        let mat = || {
            single_shape_model(
                "mat",
                Isometry3::translation(0.0, 0.0, -0.047),
                Shape::Box {
                    size: nalgebra::Vector3::new(5.0, 5.0, 0.1),
                },
            )
        };
        assert!(!sim_with(vec![mat()], quiet()).in_collision());
        let flush = sim_with(
            vec![mat()],
            SimConfig {
                ground_clearance: 0.0,
                ..quiet()
            },
        );
        assert!(flush.in_collision());
        assert_eq!(flush.contacts()[0].model, "mat");
    }

    #[test]
    fn non_finite_input_never_yields_nan() {
        let mut sim = sim_with(
            vec![cylinder("c", 1.0, 0.0, 0.2, 0.5)],
            SimConfig::default(),
        );
        assert_eq!(sim.set_command(f64::NAN, 0.0), CommandStatus::Ignored);
        assert_eq!(sim.set_command(0.1, f64::INFINITY), CommandStatus::Ignored);
        assert_eq!(
            sim.set_command(f64::NEG_INFINITY, f64::NAN),
            CommandStatus::Ignored
        );
        assert_eq!(sim.command(), (0.0, 0.0));
        assert_eq!(
            sim.set_command(1.0, -5.0),
            CommandStatus::Clamped {
                linear: 0.22,
                angular: -2.84
            }
        );
        assert_eq!(sim.set_command(0.15, 1.5), CommandStatus::Accepted);
        sim.step(f64::NAN);
        sim.step(-1.0);
        sim.step(f64::INFINITY);
        assert_eq!(sim.time(), 0.0);
        sim.set_robot_pose(Pose2::new(f64::NAN, 0.0, 0.0));
        assert!(sim
            .set_model_pose("c", Isometry3::translation(f64::NAN, 0.0, 0.0))
            .is_err());
        for _ in 0..20 {
            sim.set_command(f64::NAN, f64::NAN);
            sim.step(0.2);
            let p = sim.robot_pose();
            assert!(p.x.is_finite() && p.y.is_finite() && p.yaw.is_finite());
            assert!(sim.scan().ranges.iter().all(|r| !r.is_nan()));
            let o = sim.odometry();
            assert!(o.pose.x.is_finite() && o.linear.is_finite());
        }
    }

    #[test]
    fn models_added_and_removed_change_the_next_scan() {
        let mut sim = sim_with(vec![], quiet());
        assert_eq!(sim.scan().ranges[30], f32::INFINITY);
        sim.add_model(&cylinder("new", 1.0, 0.0, 0.25, 0.5))
            .unwrap();
        assert!((sim.scan().ranges[30] - 0.75).abs() < 1e-3);
        sim.set_model_pose("new", Isometry3::translation(2.0, 0.0, 0.25))
            .unwrap();
        assert!((sim.scan().ranges[30] - 1.75).abs() < 1e-3);
        assert_eq!(
            sim.models().map(|(n, _)| n).collect::<Vec<_>>(),
            vec!["ground_plane", "new"]
        );
        assert!(matches!(
            sim.add_model(&cylinder("new", 0.0, 1.0, 0.1, 0.5)),
            Err(SimError::DuplicateModel { .. })
        ));
        assert!(matches!(
            sim.add_model(&cylinder("burger", 0.0, 1.0, 0.1, 0.5)),
            Err(SimError::DuplicateModel { .. })
        ));
        sim.remove_model("new").unwrap();
        assert_eq!(sim.scan().ranges[30], f32::INFINITY);
        assert!(matches!(
            sim.remove_model("new"),
            Err(SimError::UnknownModel { .. })
        ));
        // A model with a broken shape is refused as a whole, naming it.
        let mut bad = cylinder("bad", 1.0, 0.0, 0.25, 0.5);
        bad.collisions.push(crate::model::PlacedShape {
            name: "flat".into(),
            pose: Isometry3::identity(),
            shape: Shape::Sphere { radius: 0.0 },
        });
        match sim.add_model(&bad) {
            Err(SimError::Shape {
                model, collision, ..
            }) => {
                assert_eq!((model.as_str(), collision.as_str()), ("bad", "flat"))
            }
            other => panic!("expected a shape error, got {other:?}"),
        }
        assert_eq!(
            sim.scan().ranges[30],
            f32::INFINITY,
            "nothing of the refused model remains"
        );
        // A spawned model is an obstacle for contacts too.
        sim.add_model(&cylinder("late", 0.5, 0.0, 0.1, 0.5))
            .unwrap();
        sim.set_command(0.15, 0.0);
        sim.step(3.0);
        assert_eq!(sim.contacts()[0].model, "late");
    }

    fn drive_script(sim: &mut Simulator) -> (Vec<Vec<u32>>, Vec<[u64; 3]>) {
        let actions = [-1.5, -0.75, 0.0, 0.75, 1.5];
        let mut scans = Vec::new();
        let mut poses = Vec::new();
        for k in 0..120usize {
            sim.set_command(0.15, actions[(k * 7 + k / 3) % 5]);
            sim.step(0.2);
            scans.push(sim.scan().ranges.iter().map(|r| r.to_bits()).collect());
            let p = sim.odometry().pose;
            poses.push([p.x.to_bits(), p.y.to_bits(), p.yaw.to_bits()]);
        }
        (scans, poses)
    }

    #[test]
    fn same_seed_same_run_bit_for_bit() {
        let scene = || {
            vec![
                block("wall", 1.2, 0.0, 0.3, [0.1, 2.0, 0.5]),
                cylinder("c", -0.5, 0.8, 0.2, 0.5),
                cylinder("d", 0.3, -0.9, 0.3, 0.5),
            ]
        };
        let noisy = |seed| SimConfig {
            seed,
            odom_noise: crate::sim::OdomNoise {
                position_stddev: 0.01,
                yaw_stddev: 0.01,
                ..Default::default()
            },
            ..SimConfig::default()
        };
        let mut first = sim_with(scene(), noisy(42));
        let a = drive_script(&mut first);
        let b = drive_script(&mut sim_with(scene(), noisy(42)));
        assert_eq!(a, b);
        // reset alone continues the random streams; reseed restarts them.
        first.reset();
        assert_ne!(drive_script(&mut first).0, a.0);
        first.reset();
        first.reseed(42);
        assert_eq!(drive_script(&mut first), a);
        let c = drive_script(&mut sim_with(scene(), noisy(43)));
        assert_ne!(a.0, c.0, "another seed gives other laser noise");
        assert_ne!(a.1, c.1, "another seed gives other odometry noise");
        // Noise is really on: scans differ from the noiseless truth.
        let truth = drive_script(&mut sim_with(
            scene(),
            SimConfig {
                laser_noise: false,
                ..noisy(42)
            },
        ));
        assert_ne!(a.0, truth.0);
    }

    #[test]
    fn laser_noise_depends_on_time_not_on_how_often_one_looks() {
        let cfg = SimConfig { seed: 9, ..SimConfig::default() };
        let scene = || vec![cylinder("c", 1.0, 0.0, 0.3, 0.5)];
        let mut once = sim_with(scene(), cfg.clone());
        let mut twice = sim_with(scene(), cfg);
        let bits = |s: &Scan| s.ranges.iter().map(|r| r.to_bits()).collect::<Vec<_>>();
        // Same instant, same noise; an extra look shifts nothing later.
        assert_eq!(bits(&twice.scan()), bits(&twice.scan()));
        for sim in [&mut once, &mut twice] {
            sim.set_command(0.1, 0.2);
            sim.step(0.2);
        }
        let later = bits(&once.scan());
        assert_eq!(later, bits(&twice.scan()));
        // Another instant, other noise (the pose barely changed).
        once.step(0.01);
        assert_ne!(bits(&once.scan()), later);
        // A reset restarts time but not the noise.
        let at_zero = {
            let mut fresh = sim_with(scene(), SimConfig { seed: 9, ..SimConfig::default() });
            bits(&fresh.scan())
        };
        once.reset();
        assert_ne!(bits(&once.scan()), at_zero);
        once.reseed(9);
        assert_eq!(bits(&once.scan()), at_zero);
    }

    #[test]
    fn reset_returns_to_spawn_and_reset_world_keeps_time() {
        let cfg = SimConfig {
            spawn: Pose2::new(-1.0, 0.5, PI / 2.0),
            ..quiet()
        };
        let mut sim = sim_with(vec![cylinder("c", 2.0, 2.0, 0.2, 0.5)], cfg);
        sim.set_command(0.15, 0.5);
        sim.step(2.0);
        sim.set_model_pose("c", Isometry3::translation(0.0, 0.0, 5.0))
            .unwrap();
        sim.reset_world();
        assert_eq!(sim.robot_pose(), Pose2::new(-1.0, 0.5, PI / 2.0));
        assert!((sim.time() - 2.0).abs() < 1e-12);
        assert_eq!(
            sim.model("c").unwrap().pose,
            Isometry3::translation(2.0, 2.0, 0.25)
        );
        assert_eq!(sim.robot_twist(), (0.0, 0.0));
        assert_eq!(sim.command(), (0.0, 0.0));
        sim.set_command(0.15, 0.0);
        sim.step(1.0);
        sim.reset();
        assert_eq!(sim.time(), 0.0);
        assert_eq!(sim.robot_pose(), Pose2::new(-1.0, 0.5, PI / 2.0));
        assert_eq!(sim.wheel_states(), [(0.0, 0.0), (0.0, 0.0)]);
        assert!(!sim.in_collision());
    }

    #[test]
    fn teleported_into_an_obstacle_the_robot_can_back_out() {
        let mut sim = sim_with(vec![block("wall", 1.0, 0.0, 0.0, [0.1, 2.0, 0.5])], quiet());
        sim.set_robot_pose(Pose2::new(0.86, 0.0, 0.0));
        assert!(sim.in_collision());
        assert_eq!(sim.contacts()[0].model, "wall");
        sim.set_command(0.15, 0.0);
        sim.step(0.4);
        assert!(
            sim.robot_pose().x <= 0.86 + 1e-12,
            "it may not dig in deeper"
        );
        sim.set_command(-0.15, 0.0);
        sim.step(0.6);
        sim.step(0.2);
        assert!(!sim.in_collision());
        assert!(sim.robot_pose().x < 0.845);
    }

    #[test]
    fn encoder_odometry_integrates_wheels() {
        let mut robot = burger_robot();
        robot.diff_drive.odometry_source = OdometrySource::Encoder;
        let mut sim = Simulator::new(&robot, &world("empty", vec![]), quiet()).unwrap();
        sim.set_command(0.15, 0.75);
        for _ in 0..20 {
            sim.step(0.2);
        }
        let (o, p) = (sim.odometry(), sim.robot_pose());
        assert_eq!(o.source, OdometrySource::Encoder);
        assert!(
            (o.pose.x - p.x).abs() < 1e-9 && (o.pose.y - p.y).abs() < 1e-9,
            "noise-free encoders track truth"
        );
        let cfg = SimConfig {
            odom_noise: crate::sim::OdomNoise {
                wheel_slip_stddev: 0.05,
                ..Default::default()
            },
            ..quiet()
        };
        let mut slipping = Simulator::new(&robot, &world("empty", vec![]), cfg).unwrap();
        slipping.set_command(0.15, 0.75);
        for _ in 0..20 {
            slipping.step(0.2);
        }
        let drift = (slipping.odometry().pose.x - slipping.robot_pose().x)
            .hypot(slipping.odometry().pose.y - slipping.robot_pose().y);
        assert!(drift > 1e-4 && drift < 0.1, "slip drifts a little: {drift}");
    }

    #[test]
    fn bad_configuration_and_robot_are_errors() {
        let w = world("empty", vec![]);
        let r = burger_robot();
        let e = Simulator::new(
            &r,
            &w,
            SimConfig {
                physics_rate_hz: 0.0,
                ..SimConfig::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("physics_rate_hz"), "{e}");
        let mut bad = r.clone();
        bad.diff_drive.wheel_separation = f64::NAN;
        let e = Simulator::new(&bad, &w, SimConfig::default()).unwrap_err();
        assert!(e.to_string().contains("wheelSeparation"), "{e}");
        let mut bad = r.clone();
        bad.laser.as_mut().unwrap().link = "nowhere".into();
        assert!(Simulator::new(&bad, &w, SimConfig::default())
            .unwrap_err()
            .to_string()
            .contains("nowhere"));
        let dup = world(
            "dup",
            vec![
                cylinder("a", 1.0, 0.0, 0.1, 0.5),
                cylinder("a", 2.0, 0.0, 0.1, 0.5),
            ],
        );
        assert!(matches!(
            Simulator::new(&r, &dup, SimConfig::default()),
            Err(SimError::DuplicateModel { .. })
        ));
    }

    #[test]
    fn simulator_can_move_to_another_thread() {
        fn assert_send<T: Send>() {}
        assert_send::<Simulator>();
    }

    #[test]
    fn substep_count_follows_the_rate() {
        let sim = sim_with(vec![], quiet());
        assert_eq!(sim.substeps_for(0.2), 20);
        assert_eq!(sim.substeps_for(0.015), 2);
        assert_eq!(sim.substeps_for(0.0), 0);
    }

    #[test]
    fn config_deserializes_with_defaults() {
        let cfg: SimConfig =
            serde_yaml_ng::from_str("seed: 7\nspawn: {x: 1.0, y: 2.0, yaw: 0.5}\n").unwrap();
        assert_eq!(cfg.seed, 7);
        assert_eq!(cfg.spawn, Pose2::new(1.0, 2.0, 0.5));
        assert_eq!(cfg.physics_rate_hz, 100.0);
        assert!(cfg.laser_noise);
    }
}

#[cfg(test)]
mod paper_world_tests {
    use super::*;
    use crate::model::{load_robot, load_tasks, load_world, ModelSearchPath};
    use std::path::Path;

    /// The package's own robot in every task world: the start is free, the
    /// laser sees walls, and a drive towards the goal never yields NaN.
    #[test]
    fn package_robot_runs_in_every_task_world() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let robot = load_robot(&root.join("urdf/pro_dueling_burger.urdf")).unwrap();
        let search = ModelSearchPath::new(vec![root.join("models")], vec![root.to_path_buf()]);
        let tasks = load_tasks(&root.join("config/tasks.yaml")).unwrap();
        assert!(tasks.len() >= 5);
        for task in &tasks {
            let world = load_world(&task.world_path(root), &search).unwrap();
            let cfg = SimConfig {
                spawn: task.start_pose(),
                laser_noise: false,
                ..SimConfig::default()
            };
            let mut sim = Simulator::new(&robot, &world, cfg).unwrap();
            for o in &task.obstacles {
                sim.add_model(&o.to_world_model()).unwrap();
            }
            assert!(
                !sim.in_collision(),
                "{}: start is in collision: {:?}",
                task.name,
                sim.contacts()
            );
            let scan = sim.scan();
            assert_eq!(scan.ranges.len(), 61, "{}", task.name);
            // Turn towards the goal and drive; the straight line is blocked,
            // so the robot meets an obstacle (or the laser sees one close).
            let (dx, dy) = (task.goal[0] - task.start[0], task.goal[1] - task.start[1]);
            sim.set_robot_pose(Pose2::new(task.start[0], task.start[1], dy.atan2(dx)));
            sim.set_command(0.15, 0.0);
            let mut nearest = f32::INFINITY;
            for _ in 0..200 {
                sim.step(0.2);
                let s = sim.scan();
                assert!(s.ranges.iter().all(|r| !r.is_nan()));
                nearest = nearest.min(s.ranges[30]);
                if sim.in_collision() {
                    break;
                }
            }
            assert!(
                sim.in_collision(),
                "{}: the straight line to the goal should be blocked",
                task.name
            );
            assert!(
                nearest < 0.2,
                "{}: the obstacle ahead was seen before contact ({nearest})",
                task.name
            );
        }
    }
}
