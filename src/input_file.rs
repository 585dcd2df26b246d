//! Bounded reading of the files a user hands us: robot descriptions, worlds,
//! meshes, maps, task lists, configurations, checkpoints and model files.
//!
//! Every loader in the crate reads through [`read`] or [`read_text`], which
//! refuse anything that is not a regular file (a FIFO would block for ever,
//! `/dev/zero` would never end) and anything larger than the cap of its
//! [`Kind`], checked both against the file's size and while reading (a file
//! that grows is cut off at the cap, not read to the end). The caps are
//! generous for the formats (the paper's worlds are a few kB, a 100,000-slot
//! checkpoint about 13 MB) and can be raised for the whole process with the
//! environment variable `PRO_DUELING_MAX_FILE_MB` (a number of MiB that
//! becomes the cap of every kind whose default is lower), or with
//! [`raise_limit`] (sim_node's `~max_file_mb` parameter).
//!
//! The errors are `std::io::Error`s so that each layer keeps its own error
//! type (which names the file); their messages say what the file is and
//! what the limit is, never what the file contains.

use std::fmt;
use std::io::{self, Read};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Once;

/// What a file is for; each kind has its own size cap.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A URDF robot description.
    Urdf,
    /// An SDF world or model (`.world`, `.sdf`, `model.sdf`, `model.config`).
    Sdf,
    /// A mesh (STL).
    Mesh,
    /// An occupancy map image (PGM).
    MapImage,
    /// A small YAML file: map metadata, task list, learner or navigation configuration.
    Yaml,
    /// A training checkpoint or a model file (safetensors).
    Checkpoint,
}

const MIB: u64 = 1024 * 1024;

impl Kind {
    const ALL: [Kind; 6] = [Kind::Urdf, Kind::Sdf, Kind::Mesh, Kind::MapImage, Kind::Yaml, Kind::Checkpoint];

    /// The built-in cap in bytes.
    pub const fn default_limit(self) -> u64 {
        match self {
            Kind::Urdf => 16 * MIB,
            Kind::Sdf => 64 * MIB,
            Kind::Mesh => 256 * MIB,
            Kind::MapImage => 256 * MIB,
            Kind::Yaml => 4 * MIB,
            // A 1,000,000-slot replay of 14-dimensional states is about 130 MB.
            Kind::Checkpoint => 2048 * MIB,
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Kind::Urdf => "URDF",
            Kind::Sdf => "SDF",
            Kind::Mesh => "mesh",
            Kind::MapImage => "map image",
            Kind::Yaml => "YAML",
            Kind::Checkpoint => "checkpoint/model",
        })
    }
}

/// Current caps, 0 meaning "the default" (so that statics need no init).
static LIMITS: [AtomicU64; 6] = [const { AtomicU64::new(0) }; 6];
static FROM_ENV: Once = Once::new();

/// The environment variable that raises every cap (MiB).
pub const LIMIT_ENV: &str = "PRO_DUELING_MAX_FILE_MB";

fn apply_env() {
    FROM_ENV.call_once(|| {
        if let Some(mb) = std::env::var(LIMIT_ENV).ok().and_then(|v| v.trim().parse::<f64>().ok()) {
            if mb.is_finite() && mb > 0.0 {
                raise_all((mb * MIB as f64).min(u64::MAX as f64) as u64);
            }
        }
    });
}

/// The cap for `kind` now, in bytes.
pub fn limit(kind: Kind) -> u64 {
    apply_env();
    current(kind)
}

fn current(kind: Kind) -> u64 {
    match LIMITS[kind.index()].load(Ordering::Relaxed) {
        0 => kind.default_limit(),
        n => n,
    }
}

/// Raises the cap of `kind` to `bytes` (a lower value leaves it as it is).
pub fn raise_limit(kind: Kind, bytes: u64) {
    if bytes > current(kind) {
        LIMITS[kind.index()].store(bytes, Ordering::Relaxed);
    }
}

/// Raises every cap to at least `bytes`.
pub fn raise_all(bytes: u64) {
    for k in Kind::ALL {
        raise_limit(k, bytes);
    }
}

fn mib(bytes: u64) -> String {
    if bytes >= MIB {
        format!("{:.0} MiB", bytes as f64 / MIB as f64)
    } else {
        format!("{bytes} bytes")
    }
}

fn too_large(kind: Kind, size: Option<u64>, cap: u64) -> io::Error {
    let size = size.map_or_else(|| "more than the limit".to_string(), |s| format!("{} bytes", s));
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!(
            "{size} is over the {} limit for {kind} files (raise it with {LIMIT_ENV}=<MiB>)",
            mib(cap)
        ),
    )
}

/// What kind of non-regular file `meta` describes, for the error.
fn file_type_name(meta: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Reads the whole of `path` (following symlinks) as a `kind` file: a
/// regular file of at most [`limit`]`(kind)` bytes.
pub fn read(path: &Path, kind: Kind) -> io::Result<Vec<u8>> {
    let cap = limit(kind);
    // Stat before opening: opening a FIFO for reading blocks until a writer
    // comes.
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("is {}, not a regular {kind} file", file_type_name(&meta)),
        ));
    }
    if meta.len() > cap {
        return Err(too_large(kind, Some(meta.len()), cap));
    }
    let file = std::fs::File::open(path)?;
    // The path may have been swapped between the two calls: check the file
    // actually opened too.
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("is {}, not a regular {kind} file", file_type_name(&meta)),
        ));
    }
    let mut out = Vec::with_capacity(meta.len().min(cap) as usize);
    file.take(cap + 1).read_to_end(&mut out)?;
    if out.len() as u64 > cap {
        return Err(too_large(kind, None, cap));
    }
    Ok(out)
}

/// [`read`] for a UTF-8 text file.
pub fn read_text(path: &Path, kind: Kind) -> io::Result<String> {
    let bytes = read(path, kind)?;
    String::from_utf8(bytes).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()),
        )
    })
}

/// Shortens `text` for an error message: at most `max` characters, with an
/// ellipsis and the full length when cut. Error messages quote values, never
/// whole inputs.
pub fn clip(text: &str, max: usize) -> String {
    let n = text.chars().count();
    if n <= max {
        return text.to_string();
    }
    let head: String = text.chars().take(max).collect();
    format!("{head}... ({n} characters)")
}

/// A parser's error message (serde_yaml's, serde_json's) made safe to log:
/// what the parser quotes from the file (between backticks or double
/// quotes) is kept only when it is a short name after `unknown field` or
/// `unknown variant`, or in an `expected ...` list (the schema's names, so a
/// misspelt key is still shown); every other quoted text (a value, a line
/// of a file that was never YAML, such as `/etc/shadow`) becomes its length,
/// and so does a key path in front of the message that is not made of names.
/// One line, at most 300 characters.
pub fn parse_error(message: &str) -> String {
    let mut out = String::new();
    let mut rest = message;
    // serde_yaml puts the path of the key in front ("tasks[0].start: ..."):
    // a key that is no name (a line of some other file) becomes its length.
    if let Some((path, tail)) = message.split_once(": ") {
        let pathlike = !path.contains(' ');
        let name_like = path.len() <= 80 && path.chars().all(|c| c.is_ascii_alphanumeric() || "_-.[]".contains(c));
        if pathlike && !name_like {
            out.push_str(&format!("a key of {} characters: ", path.chars().count()));
            rest = tail;
        }
    }
    while let Some(start) = rest.find(['`', '"']) {
        let quote = rest[start..].chars().next().unwrap_or('"');
        let Some(len) = rest[start + 1..].find(quote) else { break };
        let (before, inner) = (&rest[..start], &rest[start + 1..start + 1 + len]);
        out.push_str(before);
        let context = out.trim_end();
        let names_a_key = ["unknown field", "unknown variant", "missing field", "duplicate field"].iter().any(|k| context.ends_with(k));
        let in_expected_list = context.rsplit(['.', ';']).next().is_some_and(|s| s.contains("expected"));
        let name_like = inner.len() <= 40 && !inner.is_empty() && inner.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
        if name_like && (names_a_key || in_expected_list) {
            out.push(quote);
            out.push_str(inner);
            out.push(quote);
        } else {
            out.push_str(&format!("{quote}...{quote} ({} characters)", inner.chars().count()));
        }
        rest = &rest[start + 1 + len + 1..];
    }
    out.push_str(rest);
    clip(&out.replace(['\n', '\r'], " "), 300)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("pd_input_file_{}_{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn parse_errors_name_keys_but_never_quote_values_or_foreign_lines() {
        let shadow = serde_yaml_ng::from_str::<std::collections::BTreeMap<String, u32>>("root:*:19000:0:99999:7:::\n")
            .unwrap_err()
            .to_string();
        let safe = parse_error(&shadow);
        assert!(!safe.contains("root") && !safe.contains("19000"), "{safe}");
        #[derive(serde::Deserialize, Debug)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct Cfg {
            episodes: u32,
            name: Option<String>,
        }
        let typo = parse_error(&serde_yaml_ng::from_str::<Cfg>("episdoes: 3\n").unwrap_err().to_string());
        assert!(typo.contains("unknown field `episdoes`") && typo.contains("`episodes`"), "{typo}");
        let value = parse_error(&serde_yaml_ng::from_str::<Cfg>("episodes: hunter2\n").unwrap_err().to_string());
        assert!(!value.contains("hunter2") && value.contains("(7 characters)") && value.contains("line 1"), "{value}");
        let secret_key = parse_error(&serde_yaml_ng::from_str::<Cfg>("API_KEY=abc123: 1\n").unwrap_err().to_string());
        assert!(!secret_key.contains("abc123"), "{secret_key}");
        let long = parse_error(&format!("invalid value: \"{}\"\nat line 2", "x".repeat(1000)));
        assert!(long.len() < 320 && !long.contains('\n'), "{long}");
        assert_eq!(parse_error("no quotes at line 3"), "no quotes at line 3");
        assert_eq!(parse_error("a stray ` quote"), "a stray ` quote");
    }

    #[test]
    fn reads_a_regular_file() {
        let d = scratch("regular");
        let p = d.join("a.yaml");
        std::fs::write(&p, "x: 1\n").unwrap();
        assert_eq!(read_text(&p, Kind::Yaml).unwrap(), "x: 1\n");
    }

    #[test]
    fn refuses_a_fifo_without_blocking() {
        let d = scratch("fifo");
        let p = d.join("pipe.pgm");
        let ok = std::process::Command::new("mkfifo").arg(&p).status().unwrap();
        assert!(ok.success());
        let e = read(&p, Kind::MapImage).unwrap_err();
        assert!(e.to_string().contains("is a FIFO, not a regular map image file"), "{e}");
    }

    #[test]
    fn refuses_a_symlink_to_dev_zero_and_a_directory() {
        let d = scratch("zero");
        let p = d.join("mesh.stl");
        std::os::unix::fs::symlink("/dev/zero", &p).unwrap();
        let e = read(&p, Kind::Mesh).unwrap_err();
        assert!(e.to_string().contains("is a character device, not a regular mesh file"), "{e}");
        let e = read(&d, Kind::Urdf).unwrap_err();
        assert!(e.to_string().contains("is a directory"), "{e}");
    }

    #[test]
    fn the_cap_is_enforced_and_named() {
        let d = scratch("cap");
        let p = d.join("big.yaml");
        std::fs::write(&p, vec![b'#'; (Kind::Yaml.default_limit() + 1) as usize]).unwrap();
        let e = read(&p, Kind::Yaml).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("over the 4 MiB limit for YAML files") && m.contains(LIMIT_ENV), "{m}");
        // Not about the contents.
        assert!(!m.contains('#'), "{m}");
    }

    #[test]
    fn clip_keeps_short_text_and_cuts_long_text() {
        assert_eq!(clip("0.5", 10), "0.5");
        let long = "1".repeat(309);
        let c = clip(&long, 24);
        assert!(c.starts_with(&"1".repeat(24)) && c.ends_with("(309 characters)"), "{c}");
    }
}
