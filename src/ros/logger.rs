//! The `log` backend of the nodes: what the ROS-free layers log
//! (`log::warn!` in the simulator, `log::debug!` for skipped SDF elements)
//! reaches rosout, like the nodes' own `ros_*!` lines. The level is
//! `RUST_LOG`'s (default `info`), as for the command-line tools.

use log::{Level, Log, Metadata, Record};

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
        // The record's own file and line, as the `ros_*!` macros give theirs.
        let message = format!("{}: {}", record.target(), record.args());
        rosrust::log(level, message, record.file().unwrap_or("?"), record.line().unwrap_or(0));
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
