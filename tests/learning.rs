//! Learning regression test: the paper's discrete-world protocol (200
//! episodes, the shipped `config/agent.yaml`, Pro-Dueling) with two fixed
//! seeds, run by `pd_train_sim` exactly as `scripts/experiment.sh` runs it.
//! It fails when learning breaks: each seed must converge, succeed in most of
//! its last 50 training episodes, and keep a network that drives to the goal.
//!
//! The thresholds sit well below what these seeds measured with the shipped
//! configuration (README, "Results"), so that a change has to hurt learning,
//! not merely move it by a few episodes, before the test fails. Both seeds
//! train at once (one per core); about a minute in all on the 2-core CI
//! machine.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Seeds of the test (both were among the seeds the defaults were tuned on).
const SEEDS: [u64; 2] = [1, 2];
/// Lowest accepted success over the last 50 training episodes.
const MIN_SUCCESS_LAST_50: f64 = 0.7;
/// Latest accepted convergence episode (200 episodes in all; the paper's
/// Pro-Dueling converged after about 100).
const MAX_CONVERGENCE_EPISODE: u64 = 160;

fn package_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn train(seed: u64, out: &Path) -> serde_json::Value {
    let log = out.with_extension("log");
    let status = Command::new(env!("CARGO_BIN_EXE_pd_train_sim"))
        .current_dir(package_root())
        .args(["train", "--task", "discrete", "--algorithm", "pro_dueling", "--seed", &seed.to_string()])
        .args(["--checkpoints", "false"])
        .arg("--config")
        .arg(package_root().join("config/agent.yaml"))
        .arg("--out")
        .arg(out)
        .stdout(std::fs::File::create(&log).expect("log file"))
        .stderr(std::process::Stdio::inherit())
        .status()
        .expect("pd_train_sim runs");
    assert!(status.success(), "pd_train_sim failed for seed {seed}: see {}", log.display());
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json written");
    serde_json::from_str(&text).expect("summary.json parses")
}

#[test]
fn pro_dueling_learns_the_discrete_world_with_two_seeds() {
    let base = std::env::temp_dir().join(format!("pd_learning_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    let runs: Vec<_> = SEEDS
        .iter()
        .map(|&seed| {
            let out = base.join(format!("discrete_seed{seed}"));
            std::thread::spawn(move || (seed, train(seed, &out)))
        })
        .collect();
    let mut problems = Vec::new();
    for h in runs {
        let (seed, s) = h.join().expect("training thread");
        let success = s["success_rate_last_50"].as_f64().unwrap_or(0.0);
        let converged = s["convergence_episode"].as_u64();
        let greedy = s["greedy"]["outcome"].as_str().unwrap_or("none").to_string();
        println!("seed {seed}: success last 50 {success:.2}, converged at {converged:?}, kept network's greedy run: {greedy}");
        if success < MIN_SUCCESS_LAST_50 {
            problems.push(format!("seed {seed}: success over the last 50 episodes {success:.2} < {MIN_SUCCESS_LAST_50}"));
        }
        match converged {
            Some(e) if e <= MAX_CONVERGENCE_EPISODE => {}
            other => problems.push(format!("seed {seed}: convergence episode {other:?}, expected <= {MAX_CONVERGENCE_EPISODE}")),
        }
        if greedy != "goal" {
            problems.push(format!("seed {seed}: the kept network's greedy run ended in {greedy}, not the goal"));
        }
    }
    assert!(problems.is_empty(), "learning regressed:\n{}", problems.join("\n"));
    let _ = std::fs::remove_dir_all(&base);
}
