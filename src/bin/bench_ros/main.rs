//! `cargo run --release --bin bench_ros [-- --steps 1000 --warmup 100 --rounds 10
//! --world FILE --robot FILE --no-sim-time --odom --ping-only SAMPLES --sim-node FILE]`
//!
//! Measures lockstep round trips per second (`cmd_vel` -> `scan`, sim node in
//! its own process) and the bare rosrust topic ping-pong between two
//! processes, on a private ROS master, and prints both and their ratio.
//! `--echo N` is the internal echo mode of the ping-pong. `--help` says what
//! each option does and its default.

use anyhow::{Context, Result};
use clap::Parser;
mod harness;

use harness::{BenchOptions, BenchReport, Timings};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(name = "bench_ros", about = "Lockstep round trips per second against the bare rosrust ping-pong")]
struct Cli {
    #[command(flatten)]
    opts: BenchOptions,
    /// The sim node binary [default: pd_sim_node beside this binary]
    #[arg(long, value_name = "FILE")]
    sim_node: Option<PathBuf>,
    /// Internal: run as the ping-pong's echo process, answering with scans of N ranges [default: run the benchmark]
    #[arg(long, value_name = "N", exclusive = true)]
    echo: Option<usize>,
}

fn main() {
    pro_dueling::cli_log::init("bench_ros");
    if let Err(e) = run() {
        eprintln!("bench_ros: error: {e:#}");
        std::process::exit(1);
    }
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    if let Some(samples) = cli.echo {
        return Ok(harness::echo_main(samples)?);
    }
    let exe = std::env::current_exe().context("cannot find this binary")?;
    let sim_node = cli.sim_node.unwrap_or_else(|| exe.with_file_name("pd_sim_node"));
    let root = pro_dueling::model::package_root().context("the package folder (for the default --world and --robot)")?;
    let report = harness::run(&cli.opts, &root, &exe, &sim_node)?;
    print_report(&cli.opts, &report);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
        Cli::try_parse_from(std::iter::once("bench_ros").chain(args.iter().copied()))
    }

    #[test]
    fn command_and_usage_block_agree() {
        let docs = [include_str!("main.rs"), include_str!("harness.rs")].concat();
        pro_dueling::cli_doc::check::<Cli>(&docs);
    }

    #[test]
    fn defaults_are_the_documented_ones() {
        let c = parse(&[]).expect("no arguments parse");
        let o = &c.opts;
        assert_eq!((o.steps, o.warmup, o.rounds, o.sim_time, o.with_odom, o.ping_only), (1000, 100, 10, true, false, None));
        assert_eq!(o.command, (0.15, 0.75));
        // The package's empty world and robot, found at run time (not compiled in).
        assert_eq!((o.world.clone(), o.robot.clone()), (None, None));
        assert!(c.sim_node.is_none() && c.echo.is_none());
    }

    #[test]
    fn readme_invocations_and_flags_parse() {
        let c = parse(&["--steps", "2000", "--rounds", "2", "--no-sim-time", "--odom", "--ping-only", "61"]).expect("parses");
        assert_eq!((c.opts.steps, c.opts.rounds, c.opts.sim_time, c.opts.with_odom, c.opts.ping_only), (2000, 2, false, true, Some(61)));
        // The harness starts this binary with `--echo N` as the echo process.
        assert_eq!(parse(&["--echo", "61"]).expect("parses").echo, Some(61));
    }

    #[test]
    fn unknown_and_mixed_arguments_are_errors() {
        for args in [&["--step", "5"][..], &["--steps"], &["--rounds", "x"], &["--echo", "61", "--steps", "5"], &["fast"]] {
            assert!(parse(args).is_err(), "{args:?} parsed");
        }
    }
}
