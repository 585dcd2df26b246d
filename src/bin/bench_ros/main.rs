//! `cargo run --release --bin bench_ros [-- --steps N --rounds N --world FILE --robot FILE --no-sim-time --ping-only SAMPLES]`
//!
//! Measures lockstep round trips per second (`cmd_vel` -> `scan`, sim node in
//! its own process) and the bare rosrust topic ping-pong between two
//! processes, on a private ROS master, and prints both and their ratio.
//! `--echo N` is the internal echo mode of the ping-pong.

use anyhow::{bail, Context, Result};
mod harness;

use harness::{BenchOptions, BenchReport, Timings};
use std::path::PathBuf;

fn main() {
    pro_dueling::cli_log::init("bench_ros");
    if let Err(e) = run() {
        eprintln!("bench_ros: error: {e:#}");
        std::process::exit(1);
    }
}

fn value<T: std::str::FromStr>(args: &mut impl Iterator<Item = String>, flag: &str) -> Result<T> {
    let v = args
        .next()
        .with_context(|| format!("{flag} needs a value"))?;
    v.parse()
        .map_err(|_| anyhow::anyhow!("{flag}: cannot parse {v:?}"))
}

fn run() -> Result<()> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut opts = BenchOptions {
        steps: 1000,
        warmup: 100,
        rounds: 10,
        world: root.join("worlds/empty.world"),
        robot: root.join("urdf/pro_dueling_burger.urdf"),
        sim_time: true,
        command: (0.15, 0.75),
        ping_only: None,
        with_odom: false,
    };
    let exe = std::env::current_exe().context("cannot find this binary")?;
    let mut sim_node = exe.with_file_name("pd_sim_node");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--echo" => {
                let samples: usize = value(&mut args, "--echo")?;
                return Ok(harness::echo_main(samples)?);
            }
            "--steps" => opts.steps = value(&mut args, "--steps")?,
            "--warmup" => opts.warmup = value(&mut args, "--warmup")?,
            "--rounds" => opts.rounds = value(&mut args, "--rounds")?,
            "--world" => opts.world = value(&mut args, "--world")?,
            "--robot" => opts.robot = value(&mut args, "--robot")?,
            "--no-sim-time" => opts.sim_time = false,
            "--odom" => opts.with_odom = true,
            "--sim-node" => sim_node = value(&mut args, "--sim-node")?,
            "--ping-only" => opts.ping_only = Some(value(&mut args, "--ping-only")?),
            "-h" | "--help" => {
                println!("usage: bench_ros [--steps N] [--warmup N] [--rounds N] [--world FILE] [--robot FILE] [--no-sim-time] [--odom] [--ping-only SAMPLES] [--sim-node FILE]");
                return Ok(());
            }
            other => bail!("unknown argument {other:?} (try --help)"),
        }
    }
    let report = harness::run(&opts, &exe, &sim_node)?;
    print_report(&opts, &report);
    Ok(())
}

fn line(name: &str, t: &Timings) {
    let cpu = t
        .cpu_us_per_trip()
        .map(|(c, s)| format!("   CPU/trip: client {c:>5.1} us, server {s:>5.1} us"))
        .unwrap_or_default();
    let switches = t
        .switches_per_trip()
        .map(|(c, s)| format!("   switches/trip: {c:.1} + {s:.1}"))
        .unwrap_or_default();
    println!(
        "  {name:<26} {:>8.0} round trips/s   p50 {:>6.0} us   p99 {:>6.0} us{cpu}{switches}",
        t.rate(),
        t.quantile_us(0.5),
        t.quantile_us(0.99)
    );
}

/// Mean CPU per trip over rounds: (client, server) in microseconds.
fn mean_cpu(list: &[Timings]) -> Option<(f64, f64)> {
    let v: Vec<(f64, f64)> = list.iter().filter_map(Timings::cpu_us_per_trip).collect();
    if v.is_empty() {
        return None;
    }
    let n = v.len() as f64;
    Some((v.iter().map(|x| x.0).sum::<f64>() / n, v.iter().map(|x| x.1).sum::<f64>() / n))
}

fn print_report(opts: &BenchOptions, r: &BenchReport) {
    if r.lockstep.is_empty() {
        println!(
            "bench_ros: {} rounds x {} ping-pongs, pong scans of {} ranges",
            opts.rounds, opts.steps, r.scan_samples
        );
    } else {
        println!(
            "bench_ros: {} rounds x {} steps, scan of {} ranges, control period {:.3} s, /use_sim_time {} for the sim node, client waits for {}",
            opts.rounds,
            opts.steps,
            r.scan_samples,
            r.period,
            opts.sim_time,
            if opts.with_odom { "scan and odom" } else { "scan" }
        );
    }
    for (i, p) in r.ping_pong.iter().enumerate() {
        println!("round {}:", i + 1);
        line("bare ping-pong", p);
        if let Some(l) = r.lockstep.get(i) {
            line(if opts.with_odom { "lockstep -> scan + odom" } else { "lockstep cmd_vel -> scan" }, l);
        }
    }
    if r.lockstep.is_empty() {
        return;
    }
    if let (Some(ratio), Some(median)) = (r.ratio(), r.median_round_ratio()) {
        println!(
            "all rounds: ping-pong {:.0}/s, lockstep {:.0}/s, ratio {:.2} (median round {:.2}; goal >= 0.75)",
            BenchReport::total_rate(&r.ping_pong),
            BenchReport::total_rate(&r.lockstep),
            ratio,
            median
        );
    }
    if let (Some(p), Some(l)) = (mean_cpu(&r.ping_pong), mean_cpu(&r.lockstep)) {
        println!(
            "CPU per round trip: ping-pong client {:.1} + echo {:.1} us; lockstep client {:.1} + sim node {:.1} us",
            p.0, p.1, l.0, l.1
        );
    }
    // From a reset (origin, heading +x) the command drives a circle of
    // radius v / w about (0, v / w).
    let (v, w) = opts.command;
    let radius = v / w;
    let d = (r.final_xy[0]).hypot(r.final_xy[1] - radius);
    println!(
        "checks: {} stamp errors; after the last round the robot is {:.3} m from the centre of its commanded circle (radius {:.3} m)",
        r.stamp_errors, d, radius
    );
}
