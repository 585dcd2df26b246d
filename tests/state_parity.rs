//! State and reward parity between Rust and Python: the fixture
//! `tests/fixtures/state_parity.json` holds a few dozen observations (scan
//! layouts of 1 to 360 rays, ranges with +-inf, NaN, zero, negative and
//! beyond-range values, robot poses with any yaw, goals near and far, the
//! contact flag) under four learner configurations (`config/agent.yaml`,
//! `config/agent_paper.yaml`, the built-in defaults, and a variant with
//! other sectors, field of view, no normalisation and the sparse reward),
//! with the state vectors, features, rewards and outcomes the real
//! `StateBuilder::build` and `RewardConfig::judge` give.
//!
//! This test recomputes every case from the fixture's inputs with the Rust
//! code and fails on any difference (beyond 1e-6: serde_json's float parser
//! may miss the last bit), and checks that the configurations in the
//! fixture are what the configuration files load to now.
//! `tests/state_parity.py` checks the Python implementation
//! (`python/pro_dueling/state.py`) against the same file.
//!
//! Regenerate after a deliberate change (of the code or of the config
//! files): `PD_WRITE_PARITY=1 cargo test --release --test state_parity`.

use pro_dueling::model::Pose2;
use pro_dueling::rl::state::Features;
use pro_dueling::rl::{Observation, RewardConfig, RewardKind, RlConfig, StateBuilder, StateConfig};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};
use std::f64::consts::PI;
use std::path::PathBuf;
use std::sync::Once;

const CASES_PER_CONFIG: usize = 12;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn fixture_path() -> PathBuf {
    root().join("tests/fixtures/state_parity.json")
}

/// One learner configuration of the fixture.
struct Config {
    name: &'static str,
    /// The file it is loaded from (relative to the package), if any.
    file: Option<&'static str>,
    state: StateConfig,
    reward: RewardConfig,
    kind: RewardKind,
    cfg: RlConfig,
}

fn configs() -> Vec<Config> {
    let mut out = Vec::new();
    for (name, file) in [("agent", "config/agent.yaml"), ("agent_paper", "config/agent_paper.yaml")] {
        let cfg = RlConfig::load(&root().join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        out.push(Config {
            name,
            file: Some(file),
            state: cfg.state.clone(),
            reward: cfg.reward.clone(),
            kind: cfg.reward_kind(),
            cfg,
        });
    }
    let d = RlConfig::default();
    out.push(Config { name: "defaults", file: None, state: d.state.clone(), reward: d.reward.clone(), kind: d.reward_kind(), cfg: d });
    let mut v = RlConfig::default();
    v.state = StateConfig { sectors: 8, fov_deg: 270.0, normalize: false, distance_scale: 3.0 };
    v.reward.kind = Some(RewardKind::Sparse);
    v.reward.use_contact = false;
    v.reward.goal_distance = 0.3;
    v.reward.collision_distance = 0.25;
    v.reward.collision_rays = pro_dueling::rl::CollisionRays::State;
    v.reward.goal = 500.0;
    v.reward.collision = -100.0;
    out.push(Config { name: "variant", file: None, state: v.state.clone(), reward: v.reward.clone(), kind: v.reward_kind(), cfg: v });
    out
}

fn config_json(c: &Config) -> Value {
    json!({
        "file": c.file,
        "state": serde_json::to_value(&c.state).unwrap(),
        "reward": serde_json::to_value(&c.reward).unwrap(),
        "reward_kind": c.kind.as_str(),
        "actions": serde_json::to_value(&c.cfg.actions).unwrap(),
        "max_steps": c.cfg.trainer.max_steps,
    })
}

/// A range as JSON: a number, or "inf", "-inf", "nan" (JSON has none).
fn range_json(r: f32) -> Value {
    if r.is_nan() {
        json!("nan")
    } else if r == f32::INFINITY {
        json!("inf")
    } else if r == f32::NEG_INFINITY {
        json!("-inf")
    } else {
        json!(r)
    }
}

fn range_from(v: &Value) -> f32 {
    match v {
        Value::String(s) if s == "nan" => f32::NAN,
        Value::String(s) if s == "inf" => f32::INFINITY,
        Value::String(s) if s == "-inf" => f32::NEG_INFINITY,
        Value::Number(n) => n.as_f64().expect("a number") as f32,
        other => panic!("bad range {other}"),
    }
}

/// Scan layouts: (name, rays, angle_min, angle_increment, range_max).
fn layouts() -> Vec<(&'static str, usize, f32, f32, f32)> {
    vec![
        // sim_node's laser (urdf/pro_dueling_burger.urdf): 61 rays over the front half.
        ("sim_61", 61, (-PI / 2.0) as f32, (PI / 60.0) as f32, 3.5),
        // TurtleBot3's LDS: 360 rays over 0..2 pi.
        ("turtlebot_360", 360, 0.0, (2.0 * PI / 360.0) as f32, 3.5),
        // A handful of rays: sectors without a ray take the nearest one.
        ("sparse_3", 3, (-PI / 3.0) as f32, (PI / 3.0) as f32, 3.5),
        // Counter-ordered rays (negative increment).
        ("reversed_20", 20, (PI / 2.0) as f32, (-PI / 19.0) as f32, 5.0),
        ("single", 1, 0.1, 0.0, 2.0),
        // All round from -pi, with a longer range.
        ("wide_240", 240, (-PI) as f32, (2.0 * PI / 240.0) as f32, 12.0),
    ]
}

struct Input {
    layout: &'static str,
    obs: Observation,
    goal: [f64; 2],
    contact: bool,
}

fn draw_input(rng: &mut ChaCha8Rng, k: usize) -> Input {
    let ls = layouts();
    let (layout, n, angle_min, inc, range_max) = ls[k % ls.len()];
    // Every third case has an obstacle at the sensor (zero, -inf, negative
    // or close ranges: a collision); the others only far, missing (+inf),
    // invalid (NaN) and beyond-range values.
    let hazards = k % 3 == 2;
    let ranges = (0..n)
        .map(|_| match rng.gen_range(0..30) {
            0 => f32::INFINITY,
            1 => f32::NAN,
            2 => range_max * 3.0,
            3 if hazards => f32::NEG_INFINITY,
            4 if hazards => 0.0,
            5 if hazards => -0.5,
            6 if hazards => rng.gen_range(0.01..0.3f32),
            _ => rng.gen_range(0.25..range_max * 1.1),
        })
        .collect();
    let pose = Pose2::new(rng.gen_range(-3.0..3.0), rng.gen_range(-3.0..3.0), rng.gen_range(-4.0..4.0));
    let goal = match k % 4 {
        // Near the robot (a goal unless a collision wins).
        0 => {
            let a: f64 = rng.gen_range(-PI..PI);
            let d: f64 = rng.gen_range(0.0..0.35);
            [pose.x + d * a.cos(), pose.y + d * a.sin()]
        }
        _ => [rng.gen_range(-3.0..3.0), rng.gen_range(-3.0..3.0)],
    };
    Input {
        layout,
        obs: Observation { ranges, angle_min, angle_increment: inc, range_max, pose, collided: false, time: 0.0 },
        goal,
        contact: rng.gen_bool(0.2),
    }
}

/// What the Rust code gives for one input.
struct Output {
    raw: Vec<f32>,
    input: Vec<f32>,
    features: Features,
    reward: f64,
    outcome: Option<&'static str>,
}

fn compute(c: &Config, i: &Input) -> Output {
    let mut b = StateBuilder::new(c.state.clone()).unwrap();
    let mut raw = vec![0.0; b.dim()];
    let mut input = vec![0.0; b.dim()];
    let features = b.build(&i.obs, i.goal, &mut raw, &mut input).unwrap();
    let j = c.reward.judge(c.kind, &features, i.contact);
    Output { raw, input, features, reward: j.reward, outcome: j.terminal.map(|o| o.as_str()) }
}

fn case_json(c: &Config, i: &Input) -> Value {
    let o = compute(c, i);
    json!({
        "config": c.name,
        "layout": i.layout,
        "ranges": i.obs.ranges.iter().map(|&r| range_json(r)).collect::<Vec<_>>(),
        "angle_min": i.obs.angle_min,
        "angle_increment": i.obs.angle_increment,
        "range_max": i.obs.range_max,
        "pose": [i.obs.pose.x, i.obs.pose.y, i.obs.pose.yaw],
        "goal": i.goal,
        "contact": i.contact,
        "expected": {
            "raw_state": o.raw,
            "state": o.input,
            "goal_distance": o.features.goal_distance,
            "goal_bearing": o.features.goal_bearing,
            "min_range": o.features.min_range,
            "min_state": o.features.min_state,
            "reward": o.reward,
            "outcome": o.outcome,
        }
    })
}

fn input_from(case: &Value) -> Input {
    let f = |k: &str| case[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    let pose = &case["pose"];
    let layout = layouts()
        .into_iter()
        .find(|l| l.0 == case["layout"].as_str().unwrap())
        .map(|l| l.0)
        .unwrap_or("unknown");
    Input {
        layout,
        obs: Observation {
            ranges: case["ranges"].as_array().unwrap().iter().map(range_from).collect(),
            angle_min: f("angle_min") as f32,
            angle_increment: f("angle_increment") as f32,
            range_max: f("range_max") as f32,
            pose: Pose2::new(pose[0].as_f64().unwrap(), pose[1].as_f64().unwrap(), pose[2].as_f64().unwrap()),
            collided: false,
            time: 0.0,
        },
        goal: [case["goal"][0].as_f64().unwrap(), case["goal"][1].as_f64().unwrap()],
        contact: case["contact"].as_bool().unwrap(),
    }
}

fn generate() -> Value {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let cs = configs();
    let mut cases = Vec::new();
    for c in &cs {
        for k in 0..CASES_PER_CONFIG {
            cases.push(case_json(c, &draw_input(&mut rng, k)));
        }
    }
    let configs: serde_json::Map<String, Value> = cs.iter().map(|c| (c.name.to_string(), config_json(c))).collect();
    json!({
        "about": "State vectors and rewards of the Rust learner (StateBuilder::build, RewardConfig::judge) for the Python parity test; written by `PD_WRITE_PARITY=1 cargo test --release --test state_parity` (tests/state_parity.rs), checked by it and by tests/state_parity.py. Ranges: numbers or \"inf\", \"-inf\", \"nan\" (float32); poses and goals float64.",
        "tolerance": 1e-5,
        "configs": configs,
        "cases": cases,
    })
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// The fixture as text: one case per line.
fn fixture_text(v: &Value) -> String {
    let mut head = v.clone();
    let cases = head.as_object_mut().unwrap().remove("cases").unwrap();
    let head = serde_json::to_string_pretty(&head).unwrap();
    let lines: Vec<String> = cases.as_array().unwrap().iter().map(|c| serde_json::to_string(c).unwrap()).collect();
    format!("{},\n  \"cases\": [\n    {}\n  ]\n}}\n", head.trim_end().trim_end_matches('}').trim_end(), lines.join(",\n    "))
}

/// The fixture, first rewritten when PD_WRITE_PARITY=1.
fn fixture() -> Value {
    static WRITE: Once = Once::new();
    let path = fixture_path();
    WRITE.call_once(|| {
        if std::env::var("PD_WRITE_PARITY").is_ok_and(|v| v == "1") {
            std::fs::write(&path, fixture_text(&generate())).unwrap();
            eprintln!("state_parity: wrote {}", path.display());
        }
    });
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (write it with PD_WRITE_PARITY=1)", path.display()));
    serde_json::from_str(&text).unwrap()
}

#[test]
fn the_fixture_matches_the_rust_state_and_reward() {
    let fixture = fixture();
    let regenerate = "regenerate it with PD_WRITE_PARITY=1 cargo test --release --test state_parity if the change is meant";

    // The configurations are what the files load to now.
    let cs = configs();
    for c in &cs {
        assert_eq!(fixture["configs"][c.name], config_json(c), "configuration {} differs from the fixture: {regenerate}", c.name);
    }

    let cases = fixture["cases"].as_array().unwrap();
    assert_eq!(cases.len(), cs.len() * CASES_PER_CONFIG);
    let (mut goals, mut collisions, mut neither, mut specials) = (0, 0, 0, 0);
    let mut failures = Vec::new();
    for (n, case) in cases.iter().enumerate() {
        let c = cs.iter().find(|c| c.name == case["config"].as_str().unwrap()).expect("a known config");
        let input = input_from(case);
        specials += input.obs.ranges.iter().filter(|r| !r.is_finite()).count();
        let o = compute(c, &input);
        let e = &case["expected"];
        let vec_of = |k: &str| e[k].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect::<Vec<_>>();
        let mut bad = Vec::new();
        for (k, got) in [("raw_state", &o.raw), ("state", &o.input)] {
            let want = vec_of(k);
            if want.len() != got.len() || want.iter().zip(got.iter()).any(|(w, g)| !close(*w, *g as f64, 1e-6)) {
                bad.push(format!("{k}: fixture {want:?}, Rust {got:?}"));
            }
        }
        for (k, got) in [
            ("goal_distance", o.features.goal_distance),
            ("goal_bearing", o.features.goal_bearing),
            ("min_range", o.features.min_range as f64),
            ("min_state", o.features.min_state as f64),
            ("reward", o.reward),
        ] {
            let want = e[k].as_f64().unwrap();
            if !close(want, got, 1e-6) {
                bad.push(format!("{k}: fixture {want}, Rust {got}"));
            }
        }
        if e["outcome"].as_str() != o.outcome {
            bad.push(format!("outcome: fixture {}, Rust {:?}", e["outcome"], o.outcome));
        }
        match o.outcome {
            Some("goal") => goals += 1,
            Some("collision") => collisions += 1,
            _ => neither += 1,
        }
        if !bad.is_empty() {
            failures.push(format!("case {n} ({}, {}): {}", c.name, input.layout, bad.join("; ")));
        }
    }
    assert!(failures.is_empty(), "{} of {} cases differ ({regenerate}):\n{}", failures.len(), cases.len(), failures.join("\n"));
    // The cases cover every outcome and the special values.
    assert!(goals >= 2 && collisions >= 2 && neither >= 2, "goals {goals}, collisions {collisions}, neither {neither}");
    assert!(specials >= 10, "only {specials} non-finite ranges");
}
