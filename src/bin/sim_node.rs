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
//!
//! The simulator does not outlive its supervisor: SIGINT, SIGTERM and SIGHUP
//! are passed on, and if the supervisor is killed outright (SIGKILL, which
//! cannot be passed on) the kernel sends the simulator SIGTERM
//! (`PR_SET_PDEATHSIG`). `tests/supervisor.sh` checks both.

use std::ffi::OsString;
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::process::{Command, ExitStatus};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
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
    // roslaunch stops a node with SIGINT (then SIGTERM), a shell or systemd
    // with SIGTERM or SIGHUP: each is passed on to the simulator, and its
    // exit then ends the supervisor instead of counting as a crash.
    let pending = Arc::new(AtomicUsize::new(0));
    for sig in FORWARDED {
        if let Err(e) = signal_hook::flag::register_usize(sig, Arc::clone(&pending), sig as usize) {
            eprintln!("sim_node: cannot handle signal {sig}: {e}");
            return 1;
        }
    }
    let supervisor = std::process::id() as libc::pid_t;
    run_supervised(|| {
        let mut c = Command::new(&exe);
        c.args(&args).env(CHILD_ENV, "1");
        // SAFETY: the closure runs in the forked child before exec and only
        // makes async-signal-safe system calls (prctl, getppid).
        unsafe {
            c.pre_exec(move || {
                // A SIGKILL to the supervisor (roslaunch's last resort when a
                // node ignores SIGINT and SIGTERM) cannot be passed on: the
                // kernel then sends the simulator SIGTERM instead, so it does
                // not outlive its supervisor. Set by the spawning thread, the
                // main thread, which lives as long as the supervisor.
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                // The supervisor died before prctl took effect.
                if libc::getppid() != supervisor {
                    return Err(std::io::Error::from_raw_os_error(libc::ESRCH));
                }
                Ok(())
            });
        }
        c
    }, &pending)
}

/// Signals the supervisor passes on to the simulator.
const FORWARDED: [i32; 3] = [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM, signal_hook::consts::SIGHUP];

/// Runs `command`'s process and starts it again after each crash. A signal
/// number stored in `pending` (by the handlers of [`supervise`]) is sent on
/// to the process, whose exit then ends this loop: status its exit code, or
/// 128 + the signal when it died of one.
fn run_supervised(mut command: impl FnMut() -> Command, pending: &AtomicUsize) -> i32 {
    let mut crashes: Vec<Instant> = Vec::new();
    loop {
        let mut child = match command().spawn() {
            Ok(c) => c,
            Err(e) => {
                eprintln!("sim_node: cannot start {:?}: {e}", command().get_program());
                return 1;
            }
        };
        let mut stopping = None;
        let status = loop {
            let sig = pending.swap(0, Ordering::SeqCst);
            if sig != 0 {
                // SAFETY: kill(2) with the pid of our own child, which has
                // not been reaped yet (try_wait below has not returned it).
                unsafe { libc::kill(child.id() as libc::pid_t, sig as libc::c_int) };
                stopping = Some(sig as i32);
            }
            match child.try_wait() {
                Ok(Some(status)) => break status,
                Ok(None) => std::thread::sleep(Duration::from_millis(20)),
                Err(e) => {
                    eprintln!("sim_node: cannot wait for the simulator: {e}");
                    return 1;
                }
            }
        };
        if let Some(sig) = stopping {
            return status.code().unwrap_or(128 + status.signal().unwrap_or(sig));
        }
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
        let sig = pending.swap(0, Ordering::SeqCst);
        if sig != 0 {
            // Stopped while the simulator was down: nothing to pass on.
            return 128 + sig as i32;
        }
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

    fn sh(script: &'static str) -> impl FnMut() -> Command {
        move || {
            let mut c = Command::new("sh");
            c.args(["-c", script]);
            c
        }
    }

    #[test]
    fn a_signal_is_passed_on_and_ends_the_supervisor() {
        let pending = Arc::new(AtomicUsize::new(0));
        let p = Arc::clone(&pending);
        let t0 = Instant::now();
        let run = std::thread::spawn(move || {
            run_supervised(sh("trap 'exit 7' TERM; while :; do sleep 0.02; done"), &p)
        });
        std::thread::sleep(Duration::from_millis(400));
        pending.store(signal_hook::consts::SIGTERM as usize, Ordering::SeqCst);
        // The child's trap answered (exit 7): not a crash, no restart.
        assert_eq!(run.join().unwrap(), 7);
        assert!(t0.elapsed() < Duration::from_secs(5));
        // A child that does not catch it dies of it: 128 + 15.
        let p = Arc::new(AtomicUsize::new(signal_hook::consts::SIGTERM as usize));
        assert_eq!(run_supervised(sh("sleep 30"), &p), 128 + 15);
    }

    #[test]
    fn crashes_restart_clean_and_error_exits_end() {
        let idle = AtomicUsize::new(0);
        assert_eq!(run_supervised(sh("exit 0"), &idle), 0);
        assert_eq!(run_supervised(sh("exit 1"), &idle), 1);
        let mut starts = 0;
        let crashing = || {
            starts += 1;
            let mut c = Command::new("sh");
            c.args(["-c", "kill -9 $$"]);
            c
        };
        assert_eq!(run_supervised(crashing, &idle), 1);
        assert_eq!(starts, MAX_CRASHES_PER_MINUTE + 1);
    }
}
