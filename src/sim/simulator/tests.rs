//! Unit tests of the simulator on small fixture models.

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
