//! The `log` backend of the nodes: what the ROS-free layers log
//! (`log::warn!` in the simulator, `log::debug!` for skipped SDF elements)
//! reaches rosout, like the nodes' own `ros_*!` lines. The level is
//! `RUST_LOG`'s (default `info`), as for the command-line tools.
//!
//! rosrust's own records (target `rosrust...`) go to stderr instead: rosrust
//! logs some of them while it holds its rosout publisher's lock (a failed
//! send to rosout), and forwarding those to rosout would wait on that lock
//! for ever. A record logged while this thread is already forwarding one
//! goes to stderr for the same reason.

use log::{Level, Log, Metadata, Record};
use std::cell::Cell;

thread_local! {
    static FORWARDING: Cell<bool> = const { Cell::new(false) };
}

/// Whether a record from `target` may be forwarded to rosout.
fn to_rosout(target: &str) -> bool {
    !(target == "rosrust" || target.starts_with("rosrust::"))
}

struct Rosout;

impl Log for Rosout {
    fn enabled(&self, metadata: &Metadata<'_>) -> bool {
        metadata.level() <= log::max_level()
    }

    fn log(&self, record: &Record<'_>) {
        if !self.enabled(record.metadata()) {
            return;
        }
        use rosrust::msg::rosgraph_msgs::Log as L;
        let level = match record.level() {
            Level::Error => L::ERROR,
            Level::Warn => L::WARN,
            Level::Info => L::INFO,
            Level::Debug | Level::Trace => L::DEBUG,
        };
        let message = format!("{}: {}", record.target(), record.args());
        if !to_rosout(record.target()) || FORWARDING.with(Cell::get) {
            eprintln!("[{}] {message}", record.level());
            return;
        }
        FORWARDING.with(|f| f.set(true));
        // The record's own file and line, as the `ros_*!` macros give theirs.
        rosrust::log(level, message, record.file().unwrap_or("?"), record.line().unwrap_or(0));
        FORWARDING.with(|f| f.set(false));
    }

    fn flush(&self) {}
}

/// Installs the rosout backend; call after `rosrust::try_init`. Once per
/// process; later calls do nothing.
pub fn install() {
    if log::set_logger(&Rosout).is_ok() {
        log::set_max_level(crate::cli_log::level_from_env());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rosrusts_own_records_stay_off_rosout() {
        assert!(!to_rosout("rosrust"));
        assert!(!to_rosout("rosrust::api::ros"));
        assert!(to_rosout("rosrust_msg_user"));
        assert!(to_rosout("pro_dueling::sim::simulator"));
    }
}
