//! The simulator node (cargo binary `pd_sim_node`; roslaunch starts it through
//! the wrapper `nodes/sim_node`). See `pro_dueling::ros::sim_node`.
//!
//! With `--respawn-on-crash` (what `train.launch` passes) this process only
//! supervises: it runs the node as a child process with the same arguments
//! and starts it again when it crashes (killed by a signal, or a panic's exit
//! status 101), at most [`MAX_CRASHES_PER_MINUTE`] times a minute. A clean
//! exit (status 0, e.g. `~exit_when_client_leaves`) or an error exit (status
//! 1: a broken world or parameter, which a restart would not fix) ends the
//! supervisor with the same status. roslaunch's own `respawn` cannot do this:
//! it restarts after clean exits too, so a launch would never end. The
//! trainer's reconnection takes over from there: the episode the crash cut
//! short is given up (`env/give_up_after_s`) and run again, so a crash costs
//! one episode.

use std::ffi::OsString;
use std::os::unix::process::ExitStatusExt;
use std::process::{Command, ExitStatus};
use std::time::{Duration, Instant};

const RESPAWN_FLAG: &str = "--respawn-on-crash";
/// Set in the supervised child, so that it runs the node itself.
const CHILD_ENV: &str = "PRO_DUELING_SIM_SUPERVISED";
/// More crashes than this within a minute end the supervisor (status 1).
const MAX_CRASHES_PER_MINUTE: usize = 5;

fn main() {
    let args: Vec<OsString> = std::env::args_os().skip(1).collect();
    if args.iter().any(|a| a == RESPAWN_FLAG) && std::env::var_os(CHILD_ENV).is_none() {
        std::process::exit(supervise(args.into_iter().filter(|a| a != RESPAWN_FLAG).collect()));
    }
    if let Err(e) = pro_dueling::ros::sim_node::run() {
        // One line naming the file or parameter and the problem.
        eprintln!("sim_node: {e}");
        std::process::exit(1);
    }
}

/// A crash is a death by signal or a panic (Rust's exit status 101).
fn crash(status: ExitStatus) -> Option<String> {
    match (status.signal(), status.code()) {
        (Some(sig), _) => Some(format!("was killed by signal {sig}")),
        (None, Some(101)) => Some("panicked (exit status 101)".into()),
        _ => None,
    }
}

fn supervise(args: Vec<OsString>) -> i32 {
    let exe = match std::env::current_exe() {
        Ok(e) => e,
        Err(e) => {
            eprintln!("sim_node: cannot find its own executable to supervise: {e}");
            return 1;
        }
    };
    let mut crashes: Vec<Instant> = Vec::new();
    loop {
        let status = match Command::new(&exe).args(&args).env(CHILD_ENV, "1").status() {
            Ok(s) => s,
            Err(e) => {
                eprintln!("sim_node: cannot start {}: {e}", exe.display());
                return 1;
            }
        };
        let Some(what) = crash(status) else {
            return status.code().unwrap_or(1);
        };
        let now = Instant::now();
        crashes.retain(|t| now.duration_since(*t) < Duration::from_secs(60));
        crashes.push(now);
        if crashes.len() > MAX_CRASHES_PER_MINUTE {
            eprintln!(
                "sim_node: the simulator {what}, the {}th crash within a minute; not restarting it",
                crashes.len()
            );
            return 1;
        }
        eprintln!("sim_node: the simulator {what}; starting it again (--respawn-on-crash)");
        std::thread::sleep(Duration::from_millis(300));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crashes_are_signals_and_panics_only() {
        assert!(crash(ExitStatus::from_raw(9)).is_some_and(|w| w.contains("signal 9")));
        assert!(crash(ExitStatus::from_raw(101 << 8)).is_some_and(|w| w.contains("panicked")));
        // A clean exit and an error exit end the supervisor instead.
        assert_eq!(crash(ExitStatus::from_raw(0)), None);
        assert_eq!(crash(ExitStatus::from_raw(1 << 8)), None);
    }
}
