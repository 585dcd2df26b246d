//! Moving models at run time: which motion a model plays now, since when,
//! and the random stream its task motion is drawn from.
//!
//! A model moves by one of:
//! - its own [`MotionSpec`] (an SDF actor's script, a task's patrol or
//!   walk), (re)started at every reset with fresh random draws;
//! - a commanded [`ConstantTwist`] (`set_model_state` with a twist), which
//!   replaces the script until the next reset;
//! - nothing: placed by `set_model_state` without a twist, it stands there
//!   until the next reset, when its script starts again.

use crate::model::{ConstantTwist, MotionSpec, Script};
use nalgebra::{Isometry3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a model is doing now.
#[derive(Debug, Clone)]
pub(super) enum Moving {
    /// Playing a script started at `since_ns`.
    Script { script: Script, since_ns: u64 },
    /// Drifting at a commanded twist since `since_ns`.
    Twist { twist: ConstantTwist, since_ns: u64 },
}

impl Moving {
    /// Pose at simulated time `now_ns`.
    pub(super) fn pose_at(&self, now_ns: u64) -> Isometry3<f64> {
        match self {
            Moving::Script { script, since_ns } => script.pose_at(elapsed(*since_ns, now_ns)),
            Moving::Twist { twist, since_ns } => twist.pose_at(elapsed(*since_ns, now_ns)),
        }
    }

    /// World-frame linear and angular velocity at `now_ns`.
    pub(super) fn velocity_at(&self, now_ns: u64) -> (Vector3<f64>, Vector3<f64>) {
        match self {
            Moving::Script { script, since_ns } => script.velocity_at(elapsed(*since_ns, now_ns)),
            Moving::Twist { twist, .. } => (twist.linear, twist.angular),
        }
    }
}

fn elapsed(since_ns: u64, now_ns: u64) -> f64 {
    now_ns.saturating_sub(since_ns) as f64 * 1e-9
}

/// The random stream of one model's task motion for one episode: keyed by
/// the simulator's seed and the model's name (so the draw does not depend on
/// the order models were loaded or spawned in), one stream per reset since
/// the last reseed. It never meets the odometry or laser streams (own key).
pub(super) fn motion_rng(seed: u64, model: &str, epoch: u64) -> ChaCha8Rng {
    const MOTION_KEY: u64 = 0x4D4F_5449_4F4E_0001; // "MOTION" + version
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ MOTION_KEY ^ fnv1a(model.as_bytes()));
    rng.set_stream(epoch);
    rng
}

/// 64-bit FNV-1a (a stable hash: std's `DefaultHasher` may change between
/// Rust releases, which would change every random motion).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The script `spec` plays from `initial` in episode `epoch`.
pub(super) fn start_script(spec: &MotionSpec, initial: &Isometry3<f64>, seed: u64, model: &str, epoch: u64, now_ns: u64) -> Moving {
    let script = spec.realize(initial, &mut motion_rng(seed, model, epoch));
    Moving::Script { script, since_ns: now_ns }
}

#[cfg(test)]
mod tests {
    use crate::model::fixtures::{burger_robot, cylinder, ground_plane, world};
    use super::super::{SimConfig, SimError, Simulator};
    use super::*;
    use crate::model::{Keyframe, MotionSpec, WorldModel};

    fn quiet() -> SimConfig {
        SimConfig { laser_noise: false, ..SimConfig::default() }
    }

    fn sim_with(models: Vec<WorldModel>, cfg: SimConfig) -> Simulator {
        let mut all = vec![ground_plane()];
        all.extend(models);
        Simulator::new(&burger_robot(), &world("moving", all), cfg).unwrap()
    }

    /// A cylinder of radius `r` crossing the robot's straight-ahead line
    /// (x = 1) from y = -1 to y = 1 in 2 s, then back (looped).
    fn crosser(r: f64) -> WorldModel {
        let mut m = cylinder("crosser", 1.0, -1.0, r, 0.5);
        let at = |y: f64| Isometry3::translation(1.0, y, 0.25);
        let keys = vec![
            Keyframe { time: 0.0, pose: at(-1.0) },
            Keyframe { time: 2.0, pose: at(1.0) },
            Keyframe { time: 4.0, pose: at(-1.0) },
        ];
        m.motion = Some(MotionSpec::Script(Script::from_waypoints(keys, true).unwrap()));
        m
    }

    fn y_of(sim: &Simulator, name: &str) -> f64 {
        sim.models().find(|(n, _)| *n == name).unwrap().1.translation.y
    }

    #[test]
    fn the_laser_sees_a_moving_obstacle_where_its_script_puts_it() {
        let mut sim = sim_with(vec![crosser(0.25)], quiet());
        // t = 0: at y = -1, off the forward ray.
        assert_eq!(sim.scan().ranges[30], f32::INFINITY);
        sim.step(1.0);
        // t = 1: on the line, 0.75 m ahead.
        assert!((y_of(&sim, "crosser")).abs() < 1e-9, "y {} at t {}", y_of(&sim, "crosser"), sim.time());
        assert!((sim.scan().ranges[30] - 0.75).abs() < 1e-3, "{}", sim.scan().ranges[30]);
        let (v, _) = sim.model_twist("crosser").unwrap();
        assert!((v.y - 1.0).abs() < 1e-9, "{v:?}");
        sim.step(0.8);
        assert!((y_of(&sim, "crosser") - 0.8).abs() < 1e-9);
        assert_eq!(sim.scan().ranges[30], f32::INFINITY, "passed by");
        sim.step(1.2);
        // t = 3: on its way back, on the line again; velocity reversed.
        assert!((y_of(&sim, "crosser")).abs() < 1e-9);
        assert!(sim.model_twist("crosser").unwrap().0.y < 0.0);
    }

    #[test]
    fn an_obstacle_that_runs_into_the_standing_robot_is_a_contact() {
        let mut m = cylinder("rammer", 1.0, 0.0, 0.2, 0.5);
        let keys = vec![
            Keyframe { time: 0.0, pose: Isometry3::translation(1.0, 0.0, 0.25) },
            Keyframe { time: 1.0, pose: Isometry3::translation(0.25, 0.0, 0.25) },
        ];
        m.motion = Some(MotionSpec::Script(Script::from_waypoints(keys, false).unwrap()));
        let mut sim = sim_with(vec![m], quiet());
        sim.step(0.2);
        assert!(!sim.in_collision());
        let mut touched_at = None;
        for k in 0..10 {
            sim.step(0.1);
            if sim.in_collision() {
                touched_at = Some(k);
                break;
            }
        }
        assert!(touched_at.is_some(), "the robot never noticed the obstacle");
        assert_eq!(sim.contacts()[0].model, "rammer");
        // The robot may still back away from it, once it has stopped.
        sim.step(0.5);
        let before = sim.robot_pose().x;
        sim.set_command(-0.2, 0.0);
        sim.step(1.0);
        assert!(sim.robot_pose().x < before - 0.05, "{} -> {}", before, sim.robot_pose().x);
    }

    fn walker() -> WorldModel {
        let mut m = cylinder("walker", 0.0, 1.0, 0.15, 0.5);
        m.motion = Some(MotionSpec::RandomWalk { bounds: [[-1.0, 0.5], [1.0, 1.5]], speed: [0.2, 0.5], legs: 4 });
        m
    }

    fn track(sim: &mut Simulator, steps: usize) -> Vec<[u64; 2]> {
        (0..steps)
            .map(|_| {
                sim.step(0.2);
                let p = sim.models().find(|(n, _)| *n == "walker").unwrap().1.translation;
                [p.x.to_bits(), p.y.to_bits()]
            })
            .collect()
    }

    #[test]
    fn random_motions_follow_the_seed_and_restart_at_each_reset() {
        let cfg = |seed| SimConfig { seed, ..quiet() };
        let mut a = sim_with(vec![walker()], cfg(5));
        let mut b = sim_with(vec![walker()], cfg(5));
        let mut c = sim_with(vec![walker()], cfg(6));
        let ta = track(&mut a, 40);
        assert_eq!(ta, track(&mut b, 40), "same seed, same motion, bit for bit");
        assert_ne!(ta, track(&mut c, 40), "another seed, another walk");
        for &[x, y] in &ta {
            let (x, y) = (f64::from_bits(x), f64::from_bits(y));
            assert!((-1.0..=1.0).contains(&x) && (0.5..=1.5).contains(&y), "left its box: {x} {y}");
        }
        // A reset starts the motion again from the initial pose, with the
        // next episode's draw: not a replay of the first episode, the same
        // for the same seed.
        a.reset();
        b.reset();
        assert_eq!(y_of(&a, "walker"), 1.0);
        let second = track(&mut a, 40);
        assert_ne!(second, ta);
        assert_eq!(second, track(&mut b, 40));
        // reseed after reset replays a new simulator exactly.
        a.reset();
        a.reseed(5);
        assert_eq!(track(&mut a, 40), ta);
    }

    #[test]
    fn a_commanded_twist_moves_a_model_until_stopped_or_reset() {
        let mut sim = sim_with(vec![cylinder("box", 2.0, 0.0, 0.2, 0.5)], quiet());
        let start = Isometry3::translation(2.0, 0.0, 0.25);
        sim.set_model_state("box", start, Vector3::new(0.0, 0.5, 0.0), Vector3::zeros()).unwrap();
        assert!(sim.has_moving_models());
        sim.step(2.0);
        assert!((y_of(&sim, "box") - 1.0).abs() < 1e-9);
        assert_eq!(sim.model_twist("box").unwrap().0, Vector3::new(0.0, 0.5, 0.0));
        // A non-finite twist is refused and changes nothing.
        let e = sim.set_model_state("box", start, Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros()).unwrap_err();
        assert!(matches!(e, SimError::NonFiniteTwist { .. }), "{e}");
        sim.step(1.0);
        assert!((y_of(&sim, "box") - 1.5).abs() < 1e-9, "still moving as before");
        // A zero twist stops it where it is put.
        let here = Isometry3::translation(2.0, 1.5, 0.25);
        sim.set_model_state("box", here, Vector3::zeros(), Vector3::zeros()).unwrap();
        assert!(!sim.has_moving_models());
        sim.step(1.0);
        assert!((y_of(&sim, "box") - 1.5).abs() < 1e-9);
        assert_eq!(sim.model_twist("box").unwrap().0, Vector3::zeros());
        // Reset returns it to its start and ends the command.
        sim.set_model_state("box", here, Vector3::new(1.0, 0.0, 0.0), Vector3::zeros()).unwrap();
        sim.reset();
        assert_eq!(y_of(&sim, "box"), 0.0);
        sim.step(1.0);
        assert_eq!(y_of(&sim, "box"), 0.0);
        assert!(sim.model_twist("nobody").is_none());
    }

    #[test]
    fn a_model_with_a_broken_motion_is_refused() {
        let mut m = cylinder("bad", 1.0, 0.0, 0.2, 0.5);
        m.motion = Some(MotionSpec::Patrol { waypoints: vec![], speed: [0.3, 0.3], closed: true, random_phase: false });
        let mut sim = sim_with(vec![], quiet());
        match sim.add_model(&m) {
            Err(SimError::Motion { model, .. }) => assert_eq!(model, "bad"),
            other => panic!("expected a motion error, got {other:?}"),
        }
        assert!(sim.model("bad").is_none());
    }

    #[test]
    fn fnv1a_is_the_published_function() {
        // Test vectors of the FNV reference (Fowler, Noll, Vo: "FNV-1a 64").
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }
}
