//! The `log` backend of the command-line tools: records at or above the
//! level `RUST_LOG` names (`error`, `warn`, `info`, `debug`, `trace`;
//! default `info`) go to stderr as `TOOL: LEVEL: message`. The nodes forward
//! the same records to rosout instead (`ros::logger`).

use log::{Level, LevelFilter, Log, Metadata, Record};

/// The level `RUST_LOG` asks for; `info` when unset or not a level name
/// (module filters as env_logger reads them are not supported).
pub fn level_from_env() -> LevelFilter {
    std::env::var("RUST_LOG").ok().and_then(|v| v.trim().parse().ok()).unwrap_or(LevelFilter::Info)
}

struct Stderr {
    tool: &'static str,
}

impl Log for Stderr {
    fn enabled(&self, metadata: &Metadata<'_>) -> bool {
        metadata.level() <= log::max_level()
    }

    fn log(&self, record: &Record<'_>) {
        if self.enabled(record.metadata()) {
            let level = match record.level() {
                Level::Error => "error",
                Level::Warn => "warning",
                Level::Info => "info",
                Level::Debug => "debug",
                Level::Trace => "trace",
            };
            eprintln!("{}: {level}: {}", self.tool, record.args());
        }
    }

    fn flush(&self) {}
}

/// Installs the stderr backend for `tool` (once; later calls do nothing).
pub fn init(tool: &'static str) {
    if log::set_boxed_logger(Box::new(Stderr { tool })).is_ok() {
        log::set_max_level(level_from_env());
    }
}
