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
mod tests;

#[cfg(test)]
mod paper_world_tests;
