//! Seeded fuzz harness over every loader of user files: URDF, SDF worlds,
//! occupancy maps (YAML + PGM), STL meshes, checkpoints and model files.
//!
//! Each case is one of the package's own files (or a small generated one)
//! with a few random mutations: bytes flipped, ranges cut or repeated, and
//! hostile values written over numbers (`1e308`, `nan`, `-0`, 20 digits,
//! `/dev/zero`, a path out of the package). The invariant: the loader returns
//! `Ok` or `Err` (never panics), each case finishes within [`CASE_BOUND`]
//! (never hangs), and no single allocation exceeds [`ALLOCATION_CAP`] (the
//! file size caps of `input_file` and the count limits of `model::limits`
//! hold). The seed is fixed, so a failure reproduces; `FUZZ_CASES=N` runs N
//! cases per loader instead of the default, and the run prints how many cases
//! it ran and how long they took.

use nalgebra::Vector3;
use pro_dueling::model::{self, ModelSearchPath, Pose2, Robot};
use pro_dueling::rl::{Policy, RlConfig, SimEnv, SimEnvConfig, Task, Trainer};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::alloc::{GlobalAlloc, Layout, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Largest single allocation seen, in bytes.
static LARGEST: AtomicUsize = AtomicUsize::new(0);

struct Watch;

// SAFETY: forwards to the system allocator unchanged; only records sizes.
unsafe impl GlobalAlloc for Watch {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LARGEST.fetch_max(new_size, Ordering::Relaxed);
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Watch = Watch;

const SEED: u64 = 0x5eed_2026_1216;
/// Cases per loader unless `FUZZ_CASES` says otherwise.
const DEFAULT_CASES: usize = 1000;
/// No case may take longer (a hang guard, not a speed goal).
const CASE_BOUND: Duration = Duration::from_secs(20);
/// No single allocation may be larger.
const ALLOCATION_CAP: usize = 256 << 20;

/// Values written over numbers and at random places.
const HOSTILE: [&str; 16] = [
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-0",
    "0",
    "-1",
    "99999999999999999999",
    "1e-320",
    "4294967296",
    "/dev/zero",
    "../../../../etc/shadow",
    "\"",
    "<",
    "&amp;&#0;",
    "\u{feff}",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn cases() -> usize {
    std::env::var("FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(DEFAULT_CASES)
}

/// One to four random mutations of `input`; with `head` > 0, half of the
/// positions fall in the first `head` bytes (a binary format's header).
fn mutate(rng: &mut ChaCha8Rng, input: &[u8], head: usize) -> Vec<u8> {
    let mut b = input.to_vec();
    for _ in 0..rng.gen_range(1..=4) {
        if b.is_empty() {
            b.extend_from_slice(HOSTILE[rng.gen_range(0..HOSTILE.len())].as_bytes());
            continue;
        }
        let span = if head > 0 && rng.gen_bool(0.5) { head.min(b.len()) } else { b.len() };
        let at = rng.gen_range(0..span);
        match rng.gen_range(0..5) {
            0 => b[at] = rng.gen(),
            1 => {
                let end = (at + rng.gen_range(1..64)).min(b.len());
                b.drain(at..end);
            }
            2 => {
                let end = (at + rng.gen_range(1..64)).min(b.len());
                let piece = b[at..end].to_vec();
                for _ in 0..rng.gen_range(1..4) {
                    b.splice(at..at, piece.iter().copied());
                }
            }
            _ => {
                // Over the number that starts at or after `at`, if any.
                let start = b[at..].iter().position(|c| c.is_ascii_digit()).map(|p| at + p).unwrap_or(at);
                let end = start + b[start..].iter().take_while(|c| c.is_ascii_digit() || **c == b'.' || **c == b'e').count();
                let v = HOSTILE[rng.gen_range(0..HOSTILE.len())];
                b.splice(start..end, v.bytes());
            }
        }
    }
    b
}

struct Tally {
    name: &'static str,
    cases: usize,
    ok: usize,
    started: Instant,
}

impl Tally {
    fn new(name: &'static str) -> Self {
        Self { name, cases: 0, ok: 0, started: Instant::now() }
    }

    /// Runs one case: no panic, within the bound, allocations under the cap.
    fn case(&mut self, what: &str, f: impl FnOnce() -> bool + std::panic::UnwindSafe) {
        let t0 = Instant::now();
        let result = std::panic::catch_unwind(f);
        let took = t0.elapsed();
        self.cases += 1;
        match result {
            Ok(ok) => self.ok += usize::from(ok),
            Err(_) => panic!("{}: case {} ({what}) panicked", self.name, self.cases),
        }
        assert!(took < CASE_BOUND, "{}: case {} ({what}) took {took:?}", self.name, self.cases);
        let largest = LARGEST.load(Ordering::Relaxed);
        assert!(largest <= ALLOCATION_CAP, "{}: case {} ({what}) allocated {largest} bytes at once", self.name, self.cases);
    }

    fn report(&self) {
        eprintln!(
            "fuzz {}: {} cases ({} loaded, {} refused) in {:.2} s",
            self.name,
            self.cases,
            self.ok,
            self.cases - self.ok,
            self.started.elapsed().as_secs_f64()
        );
        // The mutations must not all be trivially refused or all accepted.
        assert!(self.ok < self.cases, "{}: every mutated case loaded", self.name);
    }
}

#[test]
fn urdf_loader() {
    let path = root().join("urdf/pro_dueling_burger.urdf");
    let text = std::fs::read(&path).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let mut t = Tally::new("urdf");
    let search = ModelSearchPath::from_env(&root());
    for _ in 0..cases() {
        let m = String::from_utf8_lossy(&mutate(&mut rng, &text, 0)).into_owned();
        let (p, s) = (path.clone(), search.clone());
        t.case("mutated burger", move || Robot::from_urdf_str_with(&m, &p, &s).is_ok());
    }
    t.report();
}

#[test]
fn sdf_loader() {
    let mut rng = ChaCha8Rng::seed_from_u64(SEED + 1);
    let mut t = Tally::new("sdf");
    let search = ModelSearchPath::from_env(&root());
    let worlds: Vec<(PathBuf, Vec<u8>)> = ["discrete", "u_shape", "mixed1", "mixed2", "empty"]
        .iter()
        .map(|w| {
            let p = root().join(format!("worlds/{w}.world"));
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect();
    for k in 0..cases() {
        let (path, bytes) = &worlds[k % worlds.len()];
        let m = String::from_utf8_lossy(&mutate(&mut rng, bytes, 0)).into_owned();
        let (p, s) = (path.clone(), search.clone());
        t.case(&path.display().to_string(), move || model::parse_sdf_world(&m, &p, &s).is_ok());
    }
    t.report();
}

#[test]
fn occupancy_map_loader() {
    let dir = std::env::temp_dir().join(format!("pd_fuzz_map_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let yaml = std::fs::read(root().join("worlds/corridor.yaml")).unwrap();
    let yaml = String::from_utf8(yaml).unwrap();
    let image = yaml.lines().find_map(|l| l.strip_prefix("image:")).unwrap().trim().to_string();
    let yaml = yaml.replace(&image, "m.pgm").into_bytes();
    let pgm = std::fs::read(root().join("worlds").join(&image)).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(SEED + 2);
    let mut t = Tally::new("map");
    for _ in 0..cases() {
        let (y, p) = if rng.gen_bool(0.5) { (mutate(&mut rng, &yaml, 0), pgm.clone()) } else { (yaml.clone(), mutate(&mut rng, &pgm, 64)) };
        std::fs::write(dir.join("m.yaml"), &y).unwrap();
        std::fs::write(dir.join("m.pgm"), &p).unwrap();
        let path = dir.join("m.yaml");
        t.case("mutated corridor map", move || model::load_occupancy_map(&path).is_ok());
    }
    t.report();
    let _ = std::fs::remove_dir_all(&dir);
}

/// A unit cube as binary and as ASCII STL.
fn cube_stl() -> (Vec<u8>, Vec<u8>) {
    let v = |i: usize| [(i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32];
    let faces = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1], [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]];
    let mut bin = vec![0u8; 80];
    bin.extend((faces.len() as u32).to_le_bytes());
    let mut ascii = String::from("solid cube\n");
    for f in faces {
        bin.extend([0u8; 12]);
        ascii.push_str("facet normal 0 0 0\nouter loop\n");
        for i in f {
            for c in v(i) {
                bin.extend(c.to_le_bytes());
            }
            let [x, y, z] = v(i);
            ascii.push_str(&format!("vertex {x} {y} {z}\n"));
        }
        bin.extend([0u8; 2]);
        ascii.push_str("endloop\nendfacet\n");
    }
    ascii.push_str("endsolid cube\n");
    (bin, ascii.into_bytes())
}

#[test]
fn stl_loader() {
    let (bin, ascii) = cube_stl();
    assert!(model::stl::parse_stl(&bin, Vector3::repeat(1.0), Path::new("cube.stl")).is_ok());
    assert!(model::stl::parse_stl(&ascii, Vector3::repeat(1.0), Path::new("cube.stl")).is_ok());
    let mut rng = ChaCha8Rng::seed_from_u64(SEED + 3);
    let mut t = Tally::new("stl");
    for k in 0..cases() {
        let m = if k % 2 == 0 { mutate(&mut rng, &bin, 84) } else { mutate(&mut rng, &ascii, 0) };
        t.case("mutated cube", move || model::stl::parse_stl(&m, Vector3::repeat(1.0), Path::new("cube.stl")).is_ok());
    }
    t.report();
}

/// A small checkpoint and model file: one short episode in the empty world.
fn small_run(dir: &Path) -> (PathBuf, PathBuf) {
    let search = ModelSearchPath::from_env(&root());
    let robot = model::load_robot_with(&root().join("urdf/pro_dueling_burger.urdf"), &search).unwrap();
    let world = model::load_world(&root().join("worlds/empty.world"), &search).unwrap();
    let sim = pro_dueling::sim::Simulator::new(&robot, &world, Default::default()).unwrap();
    let mut env = SimEnv::new(sim, SimEnvConfig::default()).unwrap();
    let mut cfg = RlConfig::default();
    cfg.agent.hidden = [16, 8];
    cfg.agent.batch_size = 8;
    cfg.agent.learning_starts = 8;
    cfg.agent.replay.capacity = 64;
    cfg.trainer.max_steps = 20;
    let cfg = cfg.resolved();
    let task = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [1.0, 0.0], max_steps: 20 };
    let mut tr = Trainer::new(cfg, task).unwrap();
    tr.run(&mut env, 1, &mut |_| Ok(()), None).unwrap();
    let (ck, m) = (dir.join("ck.safetensors"), dir.join("model.safetensors"));
    tr.save_checkpoint(&ck).unwrap();
    tr.save_model(&m).unwrap();
    (ck, m)
}

#[test]
fn checkpoint_and_model_loaders() {
    let dir = std::env::temp_dir().join(format!("pd_fuzz_ck_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (ck, m) = small_run(&dir);
    let (ck_bytes, m_bytes) = (std::fs::read(&ck).unwrap(), std::fs::read(&m).unwrap());
    let header = |b: &[u8]| 8 + u64::from_le_bytes(b[..8].try_into().unwrap()) as usize;
    let (ck_head, m_head) = (header(&ck_bytes), header(&m_bytes));
    let mut rng = ChaCha8Rng::seed_from_u64(SEED + 4);
    let mut t = Tally::new("checkpoint");
    let case_path = dir.join("case.safetensors");
    for k in 0..cases() {
        let model = k % 2 == 1;
        let bytes = if model { mutate(&mut rng, &m_bytes, m_head) } else { mutate(&mut rng, &ck_bytes, ck_head) };
        std::fs::write(&case_path, &bytes).unwrap();
        let p = case_path.clone();
        if model {
            t.case("mutated model file", move || Policy::load(&p).is_ok());
        } else {
            t.case("mutated checkpoint", move || Trainer::resume(&p).is_ok());
        }
    }
    t.report();
    let _ = std::fs::remove_dir_all(&dir);
}
