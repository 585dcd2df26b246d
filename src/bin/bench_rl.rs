//! Learner micro-benchmarks: microseconds per training step (batch 128,
//! including sampling and the priority update), per action selection (one
//! state), and per SumTree sample + update of a batch; plus the number of
//! heap allocations in each, counted by a wrapping global allocator.
//!
//! `cargo run --release --bin bench_rl [-- --quick]` (`--quick`: a tenth of
//! the repetitions). Single thread: matrixmultiply is built without its
//! `threading` feature.

use clap::Parser;
use pro_dueling::rl::replay::{Batch, PrioritizedReplay, Transition};
use pro_dueling::rl::{Agent, AgentConfig, Algorithm};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

#[derive(Parser, Debug)]
#[command(name = "bench_rl", about = "Learner micro-benchmarks: µs and heap allocations per operation")]
struct Args {
    /// A tenth of the repetitions (a rougher figure, ten times sooner)
    #[arg(long)]
    quick: bool,
}

struct Counting;
static ALLOCS: AtomicU64 = AtomicU64::new(0);

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        System.realloc(p, l, n)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Nanoseconds this thread has spent on a CPU (first field of
/// `/proc/thread-self/schedstat`), so that other processes competing for the
/// cores do not inflate the numbers; `None` where the file is missing.
fn thread_cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Per-call cost of `f`: median over 5 repetitions of `n` calls.
struct Timing {
    wall_us: f64,
    cpu_us: Option<f64>,
    allocs: f64,
}

fn time(n: usize, mut f: impl FnMut()) -> Timing {
    for _ in 0..n / 10 + 1 {
        f();
    }
    let mut wall = Vec::new();
    let mut cpu = Vec::new();
    let a0 = ALLOCS.load(Ordering::Relaxed);
    for _ in 0..5 {
        let c0 = thread_cpu_ns();
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        wall.push(t.elapsed().as_secs_f64() * 1e6 / n as f64);
        if let (Some(c0), Some(c1)) = (c0, thread_cpu_ns()) {
            cpu.push((c1 - c0) as f64 / 1e3 / n as f64);
        }
    }
    let allocs = (ALLOCS.load(Ordering::Relaxed) - a0) as f64 / (5 * n) as f64;
    wall.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    Timing {
        wall_us: wall[2],
        cpu_us: (cpu.len() == 5).then(|| cpu[2]),
        allocs,
    }
}

fn row(name: &str, t: &Timing) {
    let cpu = t.cpu_us.map_or("n/a".to_string(), |c| format!("{c:.2}"));
    println!("{name:<46} {:>11.2} {:>11} {:>10.2}", t.wall_us, cpu, t.allocs);
}

fn filled_agent(algorithm: Algorithm, rng: &mut ChaCha8Rng) -> anyhow::Result<Agent> {
    let mut cfg = AgentConfig {
        algorithm,
        ..Default::default()
    };
    // Late-training exploration, so epsilon-greedy mostly runs the network.
    cfg.exploration.start = 0.05;
    cfg.exploration.end = 0.05;
    let mut agent = Agent::new(cfg, 14, 5)?;
    let mut s = [0.0f32; 14];
    let mut s2 = [0.0f32; 14];
    for _ in 0..10_000 {
        s.iter_mut().for_each(|v| *v = rng.gen_range(0.0..1.0));
        s2.iter_mut().for_each(|v| *v = rng.gen_range(0.0..1.0));
        let a = rng.gen_range(0..5);
        agent.observe(&s, a, rng.gen_range(-1.0..1.0), &s2, rng.gen_bool(0.02))?;
    }
    Ok(agent)
}

fn run(args: &Args) -> anyhow::Result<()> {
    let scale = if args.quick { 10 } else { 1 };
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    println!("bench_rl: network 14-128-64-heads, batch 128, replay 10000 (full), one thread");
    println!("{:<46} {:>11} {:>11} {:>10}", "operation", "wall µs/op", "CPU µs/op", "allocs/op");
    for alg in [Algorithm::ProDueling, Algorithm::Dqn] {
        let mut agent = filled_agent(alg, &mut rng)?;
        let mut err = None;
        let t = time(2000 / scale, || {
            if let Err(e) = agent.learn() {
                err = Some(e);
            }
        });
        if let Some(e) = err {
            return Err(e.into());
        }
        row(&format!("train step ({})", alg.as_str()), &t);
    }
    let mut agent = filled_agent(Algorithm::ProDueling, &mut rng)?;
    let states: Vec<[f32; 14]> = (0..256)
        .map(|_| std::array::from_fn(|_| rng.gen_range(0.0..1.0)))
        .collect();
    let mut k = 0;
    let t = time(200_000 / scale, || {
        k = (k + 1) % states.len();
        black_box(agent.greedy(&states[k]).ok());
    });
    row("action selection, greedy (one state)", &t);
    let t = time(200_000 / scale, || {
        k = (k + 1) % states.len();
        black_box(agent.act(&states[k]).ok());
    });
    row("action selection, epsilon-greedy, eps 0.05", &t);

    let mut per = PrioritizedReplay::new(10_000, 14, 0.6, 1e-6, None)?;
    for i in 0..10_000 {
        per.push(&Transition::one_step(&[i as f32; 14], i % 5, 0.0, &[0.0; 14], false))?;
    }
    let mut batch = Batch::new(128, 14);
    let td: Vec<f32> = (0..128).map(|_| rng.gen_range(0.0..5.0)).collect();
    let mut idx = vec![0usize; 128];
    let mut err = None;
    let t = time(20_000 / scale, || {
        per.sample(0.4, &mut rng, &mut batch);
        idx.copy_from_slice(&batch.indices);
        if let Err(e) = per.update(&idx, &td) {
            err = Some(e);
        }
    });
    if let Some(e) = err {
        return Err(e.into());
    }
    row("PER sample + priority update, batch 128", &t);
    println!("goals: train step <= 500 µs, action selection <= 10 µs (CPU time on one core)");
    println!("allocs/op of a train step: matrixmultiply allocates its packing buffer inside each of the 11 sgemm calls; the learner itself allocates nothing");
    Ok(())
}

fn main() {
    pro_dueling::cli_log::init("bench_rl");
    let args = Args::parse();
    if let Err(e) = run(&args) {
        eprintln!("bench_rl: {e:#}");
        std::process::exit(1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn command_and_usage_block_agree() {
        pro_dueling::cli_doc::check::<Args>(include_str!("bench_rl.rs"));
    }

    #[test]
    fn quick_is_the_only_option() {
        assert!(!Args::try_parse_from(["bench_rl"]).expect("parses").quick);
        assert!(Args::try_parse_from(["bench_rl", "--quick"]).expect("parses").quick);
        assert!(Args::try_parse_from(["bench_rl", "--quik"]).is_err());
        assert!(Args::try_parse_from(["bench_rl", "quick"]).is_err());
    }
}
