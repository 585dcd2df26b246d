//! Moving obstacles: how a model moves, and where it is at a given time.
//!
//! Two sources describe motions, and both become a [`Script`] (keyframes
//! over simulated time) before the simulator plays them:
//!
//! - an SDF `<actor>`'s `<script>` ([`MotionSpec::Script`], read by
//!   [`super::sdf`]): `<loop>`, `<delay_start>`, `<auto_start>` and one or
//!   more `<trajectory>`s of `<waypoint><time><pose>`, played one after the
//!   other; waypoint poses are world poses, as in Gazebo;
//! - a task's obstacle in `config/tasks.yaml` ([`MotionSpec::Patrol`],
//!   [`MotionSpec::RandomWalk`]), whose random parts (speed, phase, the walk's
//!   corners) are drawn again at every episode reset from the simulator's
//!   seed ([`MotionSpec::realize`]).
//!
//! Between keyframes the position is interpolated linearly and the
//! orientation by slerp. Gazebo classic interpolates actor trajectories with
//! splines (`common::PoseAnimation`): the same keyframes, rounder corners.
//! A linear path is what an obstacle meant to cross a line does, and its
//! speed is constant and known, which the tests and the twist reported in
//! `/gazebo/model_states` use.

use super::limits::num;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// One keyframe: the model's world pose at `time` seconds of its script.
#[derive(Debug, Clone, PartialEq)]
pub struct Keyframe {
    pub time: f64,
    pub pose: Isometry3<f64>,
}

/// A playable motion: keyframes with strictly increasing times (the first
/// at 0), looped or held at the end, started after `delay_start` seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct Script {
    pub keyframes: Vec<Keyframe>,
    /// Start again from the first keyframe after the last (SDF `<loop>`).
    pub looped: bool,
    /// Seconds of simulated time before the motion starts (SDF
    /// `<delay_start>`); the model stands at its first keyframe until then.
    pub delay_start: f64,
    /// SDF `<auto_start>`: false leaves the model at its first keyframe (in
    /// Gazebo a plugin would start it; nothing here does).
    pub auto_start: bool,
    /// Seconds into the motion at which it starts (a task's random phase).
    pub phase: f64,
}

/// Why a motion description is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MotionError {
    #[error("a trajectory needs at least one waypoint")]
    NoWaypoints,
    #[error("waypoint {index}: time {} is not after the previous waypoint's {}", num(*.time), num(*.previous))]
    TimesNotIncreasing { index: usize, time: f64, previous: f64 },
    #[error("{what} must be finite")]
    NonFinite { what: &'static str },
    #[error("{what} must be positive (got {})", num(*.value))]
    NotPositive { what: &'static str, value: f64 },
    #[error("{0}")]
    Invalid(String),
}

impl Script {
    /// Builds a script from one trajectory's waypoints `(time, pose)`, times
    /// relative to its start. Several trajectories are joined with
    /// [`Script::then`].
    pub fn from_waypoints(waypoints: Vec<Keyframe>, looped: bool) -> Result<Self, MotionError> {
        check_waypoints(&waypoints)?;
        let t0 = waypoints[0].time;
        let keyframes = waypoints.into_iter().map(|k| Keyframe { time: k.time - t0, pose: k.pose }).collect();
        Ok(Self { keyframes, looped, delay_start: 0.0, auto_start: true, phase: 0.0 })
    }

    /// Appends another trajectory, played after this one ends (Gazebo plays
    /// a script's trajectories in turn). Where the next one starts elsewhere
    /// than this one ended, the model jumps there in 1 ms.
    pub fn then(mut self, next: Vec<Keyframe>) -> Result<Self, MotionError> {
        check_waypoints(&next)?;
        let end = self.duration();
        let t0 = next[0].time;
        let last = self.keyframes[self.keyframes.len() - 1].pose;
        let jump = if next[0].pose == last { None } else { Some(JUMP_S) };
        for (i, k) in next.into_iter().enumerate() {
            let time = match (i, jump) {
                (0, None) => continue,
                (_, None) => end + (k.time - t0),
                (_, Some(j)) => end + j + (k.time - t0),
            };
            self.keyframes.push(Keyframe { time, pose: k.pose });
        }
        Ok(self)
    }

    /// Time from the first keyframe to the last (s); 0 for a single pose.
    pub fn duration(&self) -> f64 {
        self.keyframes.last().map_or(0.0, |k| k.time)
    }

    /// The time into the keyframes that simulated time `t` (seconds since
    /// the motion was started) corresponds to.
    fn local_time(&self, t: f64) -> f64 {
        if !self.auto_start {
            return 0.0;
        }
        let s = t - self.delay_start;
        if s < 0.0 {
            return 0.0;
        }
        let s = s + self.phase;
        let d = self.duration();
        if d <= 0.0 {
            0.0
        } else if self.looped {
            s.rem_euclid(d)
        } else {
            s.min(d)
        }
    }

    /// The segment containing local time `s`: indices i, i+1 and the
    /// fraction along it.
    fn segment(&self, s: f64) -> (usize, usize, f64) {
        let k = &self.keyframes;
        if k.len() == 1 {
            return (0, 0, 0.0);
        }
        // First keyframe with time > s; the segment ends there.
        let j = k.partition_point(|f| f.time <= s).clamp(1, k.len() - 1);
        let (a, b) = (&k[j - 1], &k[j]);
        let f = ((s - a.time) / (b.time - a.time)).clamp(0.0, 1.0);
        (j - 1, j, f)
    }

    /// World pose at `t` seconds since the motion started.
    pub fn pose_at(&self, t: f64) -> Isometry3<f64> {
        let (i, j, f) = self.segment(self.local_time(t));
        let (a, b) = (&self.keyframes[i].pose, &self.keyframes[j].pose);
        if i == j || f == 0.0 {
            return *a;
        }
        let p = a.translation.vector.lerp(&b.translation.vector, f);
        let r = a.rotation.try_slerp(&b.rotation, f, 1e-9).unwrap_or(b.rotation);
        Isometry3::from_parts(Translation3::from(p), r)
    }

    /// World-frame linear (m/s) and angular (rad/s) velocity at `t`: the
    /// segment's constant speed, zero while waiting or after the end.
    pub fn velocity_at(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let zero = (Vector3::zeros(), Vector3::zeros());
        let moving = self.auto_start && t >= self.delay_start && self.duration() > 0.0;
        let s = self.local_time(t);
        if !moving || (!self.looped && s >= self.duration()) {
            return zero;
        }
        let (i, j, _) = self.segment(s);
        if i == j {
            return zero;
        }
        let (a, b) = (&self.keyframes[i], &self.keyframes[j]);
        let dt = b.time - a.time;
        let v = (b.pose.translation.vector - a.pose.translation.vector) / dt;
        let w = (b.pose.rotation * a.pose.rotation.inverse()).scaled_axis() / dt;
        (v, w)
    }
}

fn check_waypoints(w: &[Keyframe]) -> Result<(), MotionError> {
    if w.is_empty() {
        return Err(MotionError::NoWaypoints);
    }
    for (i, k) in w.iter().enumerate() {
        let finite = k.time.is_finite()
            && k.pose.translation.vector.iter().all(|v| v.is_finite())
            && k.pose.rotation.coords.iter().all(|v| v.is_finite());
        if !finite {
            return Err(MotionError::NonFinite { what: "a waypoint's time and pose" });
        }
        if i > 0 && k.time <= w[i - 1].time {
            return Err(MotionError::TimesNotIncreasing { index: i, time: k.time, previous: w[i - 1].time });
        }
    }
    Ok(())
}

/// How long the jump between two trajectories that do not meet takes (s).
const JUMP_S: f64 = 1e-3;

/// A speed range in m/s, `[min, max]`; each realization draws one uniformly
/// (min = max for a fixed speed).
pub type SpeedRange = [f64; 2];

/// How a model moves: the SDF actor's fixed script, or a task's motion with
/// random parts drawn at each reset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum MotionSpec {
    /// Keyframes as given (an SDF `<actor>`); not in YAML.
    #[serde(skip)]
    Script(Script),
    /// Along `waypoints` (x, y world metres) from the model's own position
    /// and back to it: `closed: true` goes round (start, w1, ..., wn,
    /// start), `false` back and forth (start, w1, ..., wn, ..., w1, start).
    /// Heading is kept.
    Patrol {
        waypoints: Vec<[f64; 2]>,
        speed: SpeedRange,
        #[serde(default)]
        closed: bool,
        /// Start at a random point of the loop (drawn at each reset).
        #[serde(default)]
        random_phase: bool,
    },
    /// A bounded random walk: `legs` straight legs to points drawn uniformly
    /// in the box `bounds` ([[xmin, ymin], [xmax, ymax]]), each at a speed
    /// drawn from `speed`, the last leg back to the start, then again.
    RandomWalk {
        bounds: [[f64; 2]; 2],
        speed: SpeedRange,
        #[serde(default = "default_legs")]
        legs: u32,
    },
}

fn default_legs() -> u32 {
    8
}

/// More legs than this is a typo, not a walk.
const MAX_LEGS: u32 = 10_000;
/// More patrol waypoints than this, likewise.
const MAX_WAYPOINTS: usize = 10_000;

impl MotionSpec {
    /// Checks numbers and sizes (finite, positive speeds, a non-empty box).
    pub fn validate(&self) -> Result<(), MotionError> {
        let speed = |s: &SpeedRange| -> Result<(), MotionError> {
            if !s.iter().all(|v| v.is_finite()) {
                return Err(MotionError::NonFinite { what: "speed" });
            }
            if s[0] <= 0.0 {
                return Err(MotionError::NotPositive { what: "speed", value: s[0] });
            }
            if s[1] < s[0] {
                return Err(MotionError::Invalid(format!("speed range [{}, {}] has max < min", num(s[0]), num(s[1]))));
            }
            Ok(())
        };
        match self {
            MotionSpec::Script(s) => check_waypoints(&s.keyframes),
            MotionSpec::Patrol { waypoints, speed: s, .. } => {
                speed(s)?;
                if waypoints.is_empty() {
                    return Err(MotionError::NoWaypoints);
                }
                if waypoints.len() > MAX_WAYPOINTS {
                    return Err(MotionError::Invalid(format!("{} waypoints (at most {MAX_WAYPOINTS})", waypoints.len())));
                }
                if !waypoints.iter().flatten().all(|v| v.is_finite()) {
                    return Err(MotionError::NonFinite { what: "waypoints" });
                }
                Ok(())
            }
            MotionSpec::RandomWalk { bounds, speed: s, legs } => {
                speed(s)?;
                if !bounds.iter().flatten().all(|v| v.is_finite()) {
                    return Err(MotionError::NonFinite { what: "bounds" });
                }
                if bounds[1][0] < bounds[0][0] || bounds[1][1] < bounds[0][1] {
                    return Err(MotionError::Invalid("bounds: the max corner [[_, _], [xmax, ymax]] is below the min corner".into()));
                }
                if *legs == 0 || *legs > MAX_LEGS {
                    return Err(MotionError::Invalid(format!("legs must be 1..={MAX_LEGS} (got {legs})")));
                }
                Ok(())
            }
        }
    }

    /// The script to play from `start` (the model's initial pose), drawing
    /// what is random from `rng`. Call [`Self::validate`] first.
    pub fn realize(&self, start: &Isometry3<f64>, rng: &mut impl Rng) -> Script {
        match self {
            MotionSpec::Script(s) => s.clone(),
            MotionSpec::Patrol { waypoints, speed, closed, random_phase } => {
                let v = draw_speed(speed, rng);
                let mut points = vec![[start.translation.x, start.translation.y]];
                points.extend_from_slice(waypoints);
                if !closed {
                    points.extend(waypoints.iter().rev().skip(1).copied());
                }
                points.push(points[0]);
                let mut script = polyline(start, &points, |_| v);
                if *random_phase {
                    script.phase = rng.gen_range(0.0..1.0) * script.duration();
                }
                script
            }
            MotionSpec::RandomWalk { bounds, speed, legs } => {
                let mut points = vec![[start.translation.x, start.translation.y]];
                for _ in 0..*legs {
                    let x = bounds[0][0] + rng.gen_range(0.0..=1.0) * (bounds[1][0] - bounds[0][0]);
                    let y = bounds[0][1] + rng.gen_range(0.0..=1.0) * (bounds[1][1] - bounds[0][1]);
                    points.push([x, y]);
                }
                points.push(points[0]);
                let speeds: Vec<f64> = (0..points.len()).map(|_| draw_speed(speed, rng)).collect();
                polyline(start, &points, |i| speeds[i])
            }
        }
    }
}

fn draw_speed(s: &SpeedRange, rng: &mut impl Rng) -> f64 {
    if s[1] > s[0] {
        rng.gen_range(s[0]..=s[1])
    } else {
        s[0]
    }
}

/// A looped script through `points` (world xy) at the height and heading of
/// `start`, leg i at `speed(i)`; legs of zero length are dropped.
fn polyline(start: &Isometry3<f64>, points: &[[f64; 2]], speed: impl Fn(usize) -> f64) -> Script {
    let at = |p: [f64; 2]| {
        Isometry3::from_parts(Translation3::new(p[0], p[1], start.translation.z), start.rotation)
    };
    let mut keyframes = vec![Keyframe { time: 0.0, pose: at(points[0]) }];
    let mut t = 0.0;
    for (i, w) in points.windows(2).enumerate() {
        let d = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
        if d <= 1e-9 {
            continue;
        }
        t += d / speed(i);
        keyframes.push(Keyframe { time: t, pose: at(w[1]) });
    }
    Script { keyframes, looped: true, delay_start: 0.0, auto_start: true, phase: 0.0 }
}

/// A commanded motion (Gazebo's `set_model_state` with a twist): from
/// `origin`, world-frame `linear` (m/s) and `angular` (rad/s) velocities held
/// for ever, as a frictionless free body keeps its momentum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantTwist {
    pub origin: Isometry3<f64>,
    pub linear: Vector3<f64>,
    pub angular: Vector3<f64>,
}

impl ConstantTwist {
    /// Pose `t` seconds after the command.
    pub fn pose_at(&self, t: f64) -> Isometry3<f64> {
        let p = self.origin.translation.vector + self.linear * t;
        let r = UnitQuaternion::from_scaled_axis(self.angular * t) * self.origin.rotation;
        Isometry3::from_parts(Translation3::from(p), r)
    }

    /// True when both velocities are zero.
    pub fn is_zero(&self) -> bool {
        self.linear == Vector3::zeros() && self.angular == Vector3::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn at(x: f64, y: f64) -> Isometry3<f64> {
        Isometry3::translation(x, y, 0.0)
    }

    fn kf(time: f64, x: f64, y: f64) -> Keyframe {
        Keyframe { time, pose: at(x, y) }
    }

    fn xy(p: Isometry3<f64>) -> [f64; 2] {
        [p.translation.x, p.translation.y]
    }

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9
    }

    #[test]
    fn waypoints_are_interpolated_in_time() {
        let s = Script::from_waypoints(vec![kf(0.0, 0.0, 0.0), kf(2.0, 2.0, 0.0), kf(4.0, 2.0, 2.0)], false).unwrap();
        assert!(close(xy(s.pose_at(0.0)), [0.0, 0.0]));
        assert!(close(xy(s.pose_at(1.0)), [1.0, 0.0]));
        assert!(close(xy(s.pose_at(3.0)), [2.0, 1.0]));
        // Not looped: holds the last pose.
        assert!(close(xy(s.pose_at(10.0)), [2.0, 2.0]));
        assert_eq!(s.velocity_at(1.0).0, Vector3::new(1.0, 0.0, 0.0));
        assert_eq!(s.velocity_at(3.0).0, Vector3::new(0.0, 1.0, 0.0));
        assert_eq!(s.velocity_at(10.0).0, Vector3::zeros());
    }

    #[test]
    fn a_looped_script_starts_again_and_delay_holds_the_first_pose() {
        let mut s = Script::from_waypoints(vec![kf(1.0, 0.0, 0.0), kf(3.0, 2.0, 0.0)], true).unwrap();
        assert_eq!(s.duration(), 2.0, "times are relative to the first waypoint");
        assert!(close(xy(s.pose_at(2.5)), [0.5, 0.0]), "loop wraps");
        s.delay_start = 1.5;
        assert!(close(xy(s.pose_at(1.0)), [0.0, 0.0]));
        assert_eq!(s.velocity_at(1.0).0, Vector3::zeros());
        assert!(close(xy(s.pose_at(2.5)), [1.0, 0.0]));
        s.auto_start = false;
        assert!(close(xy(s.pose_at(2.5)), [0.0, 0.0]), "auto_start off: it never starts");
        assert_eq!(s.velocity_at(2.5).0, Vector3::zeros());
    }

    #[test]
    fn trajectories_play_in_turn() {
        let s = Script::from_waypoints(vec![kf(0.0, 0.0, 0.0), kf(1.0, 1.0, 0.0)], false)
            .unwrap()
            .then(vec![kf(0.0, 1.0, 0.0), kf(2.0, 1.0, 2.0)])
            .unwrap();
        assert_eq!(s.duration(), 3.0);
        assert!(close(xy(s.pose_at(2.0)), [1.0, 1.0]));
    }

    #[test]
    fn rotation_is_slerped_and_reported_as_angular_velocity() {
        let a = Keyframe { time: 0.0, pose: Isometry3::identity() };
        let b = Keyframe { time: 2.0, pose: Isometry3::rotation(Vector3::new(0.0, 0.0, 1.0)) };
        let s = Script::from_waypoints(vec![a, b], false).unwrap();
        let yaw = s.pose_at(1.0).rotation.euler_angles().2;
        assert!((yaw - 0.5).abs() < 1e-12);
        assert!((s.velocity_at(1.0).1.z - 0.5).abs() < 1e-12);
    }

    #[test]
    fn bad_waypoints_are_errors() {
        assert_eq!(Script::from_waypoints(vec![], true).unwrap_err(), MotionError::NoWaypoints);
        let e = Script::from_waypoints(vec![kf(0.0, 0.0, 0.0), kf(2.0, 1.0, 0.0), kf(2.0, 2.0, 0.0)], true).unwrap_err();
        assert_eq!(e, MotionError::TimesNotIncreasing { index: 2, time: 2.0, previous: 2.0 });
        let e = Script::from_waypoints(vec![kf(0.0, 0.0, 0.0), kf(f64::NAN, 1.0, 0.0)], true).unwrap_err();
        assert!(matches!(e, MotionError::NonFinite { .. }));
    }

    #[test]
    fn a_patrol_goes_there_and_back_at_its_speed() {
        let spec = MotionSpec::Patrol { waypoints: vec![[2.0, 0.0]], speed: [0.5, 0.5], closed: false, random_phase: false };
        spec.validate().unwrap();
        let s = spec.realize(&at(0.0, 0.0), &mut ChaCha8Rng::seed_from_u64(1));
        assert_eq!(s.duration(), 8.0);
        assert!(close(xy(s.pose_at(4.0)), [2.0, 0.0]));
        assert!(close(xy(s.pose_at(6.0)), [1.0, 0.0]));
        assert!(close(xy(s.pose_at(9.0)), [0.5, 0.0]), "loops");
        assert_eq!(s.velocity_at(5.0).0, Vector3::new(-0.5, 0.0, 0.0));
    }

    #[test]
    fn random_motions_follow_the_seed_and_stay_in_bounds() {
        let spec = MotionSpec::RandomWalk { bounds: [[-1.0, -1.0], [1.0, 2.0]], speed: [0.2, 0.4], legs: 6 };
        spec.validate().unwrap();
        let start = at(0.0, 0.0);
        let a = spec.realize(&start, &mut ChaCha8Rng::seed_from_u64(7));
        let b = spec.realize(&start, &mut ChaCha8Rng::seed_from_u64(7));
        let c = spec.realize(&start, &mut ChaCha8Rng::seed_from_u64(8));
        assert_eq!(a, b);
        assert_ne!(a, c);
        for k in &a.keyframes {
            let [x, y] = xy(k.pose);
            assert!((-1.0..=1.0).contains(&x) && (-1.0..=2.0).contains(&y), "{x} {y}");
        }
        for w in a.keyframes.windows(2) {
            let d = (w[1].pose.translation.vector - w[0].pose.translation.vector).norm();
            let v = d / (w[1].time - w[0].time);
            assert!((0.2 - 1e-9..=0.4 + 1e-9).contains(&v), "speed {v}");
        }
        assert!(close(xy(a.keyframes.last().unwrap().pose), [0.0, 0.0]), "the walk closes");
    }

    #[test]
    fn bad_task_motions_are_errors() {
        let bad = [
            MotionSpec::Patrol { waypoints: vec![], speed: [0.3, 0.3], closed: true, random_phase: false },
            MotionSpec::Patrol { waypoints: vec![[1.0, f64::NAN]], speed: [0.3, 0.3], closed: true, random_phase: false },
            MotionSpec::Patrol { waypoints: vec![[1.0, 0.0]], speed: [0.0, 0.3], closed: true, random_phase: false },
            MotionSpec::Patrol { waypoints: vec![[1.0, 0.0]], speed: [0.4, 0.3], closed: true, random_phase: false },
            MotionSpec::RandomWalk { bounds: [[1.0, 0.0], [0.0, 1.0]], speed: [0.3, 0.3], legs: 3 },
            MotionSpec::RandomWalk { bounds: [[0.0, 0.0], [1.0, 1.0]], speed: [0.3, f64::INFINITY], legs: 3 },
            MotionSpec::RandomWalk { bounds: [[0.0, 0.0], [1.0, 1.0]], speed: [0.3, 0.3], legs: 0 },
        ];
        for m in bad {
            assert!(m.validate().is_err(), "{m:?}");
        }
    }

    #[test]
    fn a_constant_twist_moves_a_free_body() {
        let t = ConstantTwist {
            origin: at(1.0, 0.0),
            linear: Vector3::new(0.5, 0.0, 0.0),
            angular: Vector3::new(0.0, 0.0, 1.0),
        };
        let p = t.pose_at(2.0);
        assert!(close(xy(p), [2.0, 0.0]), "the centre moves straight");
        assert!((p.rotation.euler_angles().2 - 2.0).abs() < 1e-12);
        assert!(!t.is_zero());
    }
}
