//! The run directory of one training run (DESIGN.md section 5):
//!
//! ```text
//! RUN/config.yaml       resolved configuration (any serde value)
//! RUN/episodes.csv      header + one row per finished episode
//! RUN/checkpoints/      learner checkpoints (written by rl)
//! RUN/plots/*.png       figures
//! RUN/summary.json      report::RunSummary
//! RUN/eval_path.csv     greedy evaluation path (report::PathRecord)
//! RUN/evals.csv         greedy runs during training (report::EvalRow)
//! RUN/world_2d.json     report::WorldMap2d, for maps and the lower bound
//! ```
//!
//! Crash safety of `episodes.csv`: every row is formatted in memory and
//! handed to the kernel in one `write` of the whole line, then flushed, so a
//! `kill -9` leaves at most one torn line at the end. Resuming truncates that
//! torn line and every row after the checkpointed episode.
//!
//! The trainer must append an episode's row BEFORE saving a checkpoint that
//! includes that episode. Then a kill between the two leaves an extra row,
//! which resume drops and the episode is re-run; the other order could lose
//! a row, which resume reports as [`ReportError::MissingRows`].

use super::csv_io::{self, display, display_opt, CsvError, CsvRows};
use super::episode::{episode_header, EpisodeRow, EPISODE_COLUMNS};
use super::error::ReportError;
use super::path_record::PathRecord;
use super::summary::RunSummary;
use super::world_map::WorldMap2d;
use crate::rl::Outcome;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Options of a run directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RunDirOptions {
    /// Episodes in the rolling success rate written to each row
    /// (default: 50, the window of the summary's success rate).
    pub rolling_window: usize,
    /// `fsync` after every row (default: `false`). Not needed for `kill -9`
    /// (the kernel keeps written data); only for power loss.
    pub sync_each_row: bool,
}

impl Default for RunDirOptions {
    fn default() -> Self {
        Self {
            rolling_window: 50,
            sync_each_row: false,
        }
    }
}

/// An open run directory, appending episode rows.
#[derive(Debug)]
pub struct RunDir {
    root: PathBuf,
    episodes: File,
    last_episode: Option<u32>,
    /// Success flag of every row in the file, in order.
    successes: Vec<bool>,
    options: RunDirOptions,
}

const EPISODES: &str = "episodes.csv";
const CONFIG: &str = "config.yaml";
const SUMMARY: &str = "summary.json";
const EVAL_PATH: &str = "eval_path.csv";
const EVALS: &str = "evals.csv";

/// Header of `RUN/evals.csv`, in column order.
pub const EVALS_COLUMNS: [&str; 9] = [
    "episode",
    "runs",
    "goals",
    "outcome",
    "steps",
    "return",
    "path_length_m",
    "best",
    "goal_steps",
];

/// One greedy run made during training (`trainer.eval_every`): a row of
/// `RUN/evals.csv`. `best` marks the runs whose network became the kept one
/// (the last marked row is the network in `model.safetensors`). Its serde
/// form is the CSV row (floats as `Display`, `best` as `1`/`0`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalRow {
    /// Training episodes finished before the evaluation.
    pub episode: u32,
    /// Greedy runs made, and how many reached the goal.
    pub runs: u32,
    pub goals: u32,
    /// `goal` when every run reached it, else the first other outcome.
    pub outcome: Outcome,
    /// Means over the runs.
    #[serde(serialize_with = "display")]
    pub steps: f64,
    #[serde(rename = "return", serialize_with = "display")]
    pub episode_return: f64,
    #[serde(serialize_with = "display")]
    pub path_length_m: f64,
    #[serde(with = "csv_io::bool_digit")]
    pub best: bool,
    /// Mean steps of the runs that reached the goal; empty when none did.
    /// `steps` is the mean over every run, failed ones included.
    #[serde(serialize_with = "display_opt", default)]
    pub goal_steps: Option<f64>,
}

const WORLD: &str = "world_2d.json";
const CHECKPOINTS: &str = "checkpoints";
const PLOTS: &str = "plots";

/// The first entry of `root` when it is a non-empty directory that holds
/// neither `config.yaml` nor `episodes.csv` (so not a run of ours); `None`
/// when it is missing, empty or a run.
fn foreign_entry(root: &Path) -> Result<Option<String>, ReportError> {
    let entries = match fs::read_dir(root) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(ReportError::io(root, e)),
    };
    let mut first = None;
    for e in entries {
        let name = e.map_err(|e| ReportError::io(root, e))?.file_name().to_string_lossy().into_owned();
        if name == CONFIG || name == EPISODES {
            return Ok(None);
        }
        first.get_or_insert(name);
    }
    Ok(first)
}

impl RunDir {
    /// Creates (or reuses an empty) run directory: the sub-directories,
    /// `config.yaml` from `config`, and `episodes.csv` with its header.
    /// Refuses a directory whose `episodes.csv` already holds rows.
    pub fn create(root: impl AsRef<Path>, config: &impl Serialize) -> Result<Self, ReportError> {
        Self::create_with(root, config, false)
    }

    /// [`RunDir::create`], or with `overwrite` a fresh run in any directory:
    /// an existing run's rows are dropped, and a directory that is not a run
    /// gets the run's files written among its own. Without `overwrite`, a
    /// non-empty directory that is not a run of ours
    /// ([`ReportError::NotARun`]) and a run with episodes
    /// ([`ReportError::RunExists`]) are errors.
    pub fn create_with(root: impl AsRef<Path>, config: &impl Serialize, overwrite: bool) -> Result<Self, ReportError> {
        let root = root.as_ref().to_path_buf();
        if !overwrite {
            if let Some(entry) = foreign_entry(&root)? {
                return Err(ReportError::NotARun { path: root, entry });
            }
        }
        for d in [root.clone(), root.join(CHECKPOINTS), root.join(PLOTS)] {
            fs::create_dir_all(&d).map_err(|e| ReportError::io(&d, e))?;
        }
        let csv = root.join(EPISODES);
        if csv.exists() && !overwrite {
            let rows = read_episodes(&csv)?.len();
            if rows > 0 {
                return Err(ReportError::RunExists { path: csv, rows });
            }
        }
        let yaml = serde_yaml_ng::to_string(config).map_err(|e| ReportError::Yaml {
            path: root.join(CONFIG),
            message: crate::input_file::parse_error(&e.to_string()),
        })?;
        write_atomic(&root.join(CONFIG), yaml.as_bytes())?;
        write_atomic(&csv, format!("{}\n", episode_header()).as_bytes())?;
        let episodes = open_append(&csv)?;
        Ok(Self {
            root,
            episodes,
            last_episode: None,
            successes: Vec::new(),
            options: RunDirOptions::default(),
        })
    }

    /// Reopens a killed run. Keeps the rows up to and including
    /// `checkpoint_episode` (`None`: no checkpoint yet, keep none) and
    /// truncates the file after them, dropping a torn last line and rows of
    /// episodes the checkpoint does not contain. Errors if a complete row
    /// before the cut does not parse, rows are out of order, or the rows end
    /// before the checkpoint (an episode would be lost).
    pub fn open_for_resume(
        root: impl AsRef<Path>,
        checkpoint_episode: Option<u32>,
    ) -> Result<Self, ReportError> {
        let root = root.as_ref().to_path_buf();
        for d in [root.join(CHECKPOINTS), root.join(PLOTS)] {
            fs::create_dir_all(&d).map_err(|e| ReportError::io(&d, e))?;
        }
        let csv = root.join(EPISODES);
        let bytes = fs::read(&csv).map_err(|e| ReportError::io(&csv, e))?;
        let scan = scan_rows(&csv, &bytes, checkpoint_episode)?;
        if !scan.standard_header {
            return Err(ReportError::Csv {
                path: csv,
                line: 1,
                message: format!(
                    "the header is not '{}', the order new rows are written in",
                    episode_header()
                ),
            });
        }
        if let Some(ckpt) = checkpoint_episode {
            let last = scan.rows.last().map(|r| r.episode);
            if last != Some(ckpt) {
                return Err(ReportError::MissingRows {
                    path: csv,
                    checkpoint: ckpt,
                    last_row: last,
                });
            }
        }
        let file = OpenOptions::new()
            .write(true)
            .open(&csv)
            .map_err(|e| ReportError::io(&csv, e))?;
        file.set_len(scan.keep_bytes as u64)
            .map_err(|e| ReportError::io(&csv, e))?;
        file.sync_all().map_err(|e| ReportError::io(&csv, e))?;
        drop(file);
        let episodes = open_append(&csv)?;
        Ok(Self {
            root,
            episodes,
            last_episode: scan.rows.last().map(|r| r.episode),
            successes: scan.rows.iter().map(|r| r.outcome.is_success()).collect(),
            options: RunDirOptions::default(),
        })
    }

    /// Replaces the options (the rolling rate of later rows uses the new
    /// window over every row already in the file).
    pub fn with_options(mut self, options: RunDirOptions) -> Self {
        self.options = options;
        self
    }

    /// Appends one row and flushes it. Fills `success_rate_rolling` from the
    /// outcomes so far (window [`RunDirOptions::rolling_window`]) and returns
    /// the row as written. The episode number must exceed the last one.
    pub fn append_episode(&mut self, mut rec: EpisodeRow) -> Result<EpisodeRow, ReportError> {
        let csv = self.episodes_csv();
        if let Some(prev) = self.last_episode {
            if rec.episode <= prev {
                return Err(ReportError::EpisodeOrder {
                    path: csv,
                    line: self.successes.len() + 2,
                    previous: prev,
                    episode: rec.episode,
                });
            }
        }
        self.successes.push(rec.outcome.is_success());
        let window = self.options.rolling_window.max(1);
        let recent = &self.successes[self.successes.len().saturating_sub(window)..];
        rec.success_rate_rolling =
            recent.iter().filter(|&&s| s).count() as f64 / recent.len() as f64;
        let line = rec.to_csv_line();
        // One write of the whole line: a kill leaves it whole or absent,
        // except for the rare torn write that resume repairs.
        let res = self
            .episodes
            .write_all(&line)
            .and_then(|_| self.episodes.flush())
            .and_then(|_| {
                if self.options.sync_each_row {
                    self.episodes.sync_data()
                } else {
                    Ok(())
                }
            });
        if let Err(e) = res {
            self.successes.pop();
            return Err(ReportError::io(csv, e));
        }
        self.last_episode = Some(rec.episode);
        Ok(rec)
    }

    /// Last episode in the file.
    pub fn last_episode(&self) -> Option<u32> {
        self.last_episode
    }

    /// Rows in the file.
    pub fn rows(&self) -> usize {
        self.successes.len()
    }

    pub fn root(&self) -> &Path {
        &self.root
    }
    pub fn episodes_csv(&self) -> PathBuf {
        self.root.join(EPISODES)
    }
    pub fn config_yaml(&self) -> PathBuf {
        self.root.join(CONFIG)
    }
    pub fn checkpoints_dir(&self) -> PathBuf {
        self.root.join(CHECKPOINTS)
    }
    pub fn plots_dir(&self) -> PathBuf {
        self.root.join(PLOTS)
    }
    pub fn summary_json(&self) -> PathBuf {
        self.root.join(SUMMARY)
    }
    pub fn eval_path_csv(&self) -> PathBuf {
        self.root.join(EVAL_PATH)
    }
    pub fn world_json(&self) -> PathBuf {
        self.root.join(WORLD)
    }

    /// Writes `summary.json` (atomically: temp file + rename).
    pub fn write_summary(&self, s: &RunSummary) -> Result<(), ReportError> {
        write_json(&self.summary_json(), s)
    }

    /// Writes `eval_path.csv` (atomically).
    pub fn write_eval_path(&self, p: &PathRecord) -> Result<(), ReportError> {
        write_atomic(&self.eval_path_csv(), p.to_csv().as_bytes())
    }

    /// Rewrites `evals.csv` with `rows` (atomically): the trainer's list is
    /// the truth (it is checkpointed), so a resumed run writes it whole again.
    pub fn write_evals(&self, rows: &[EvalRow]) -> Result<(), ReportError> {
        let text = csv_io::to_csv(Some(&EVALS_COLUMNS), rows);
        write_atomic(&self.root.join(EVALS), &text)
    }

    /// Writes `world_2d.json` (atomically).
    pub fn write_world(&self, w: &WorldMap2d) -> Result<(), ReportError> {
        write_json(&self.world_json(), w)
    }
}

/// Read-only access to the files of a run directory (finished, running or
/// killed), for `pd_report`.
#[derive(Debug, Clone)]
pub struct RunFiles {
    pub root: PathBuf,
}

impl RunFiles {
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self { root: root.into() }
    }
    /// All complete rows (a torn last line is skipped).
    pub fn episodes(&self) -> Result<Vec<EpisodeRow>, ReportError> {
        read_episodes(&self.root.join(EPISODES))
    }
    /// `config.yaml` as a generic YAML value.
    pub fn config(&self) -> Result<serde_yaml_ng::Value, ReportError> {
        let p = self.root.join(CONFIG);
        let text = fs::read_to_string(&p).map_err(|e| ReportError::io(&p, e))?;
        serde_yaml_ng::from_str(&text)
            .map_err(|e| ReportError::Yaml { path: p, message: crate::input_file::parse_error(&e.to_string()) })
    }
    /// `eval_path.csv`, `None` when the file does not exist.
    pub fn eval_path(&self) -> Result<Option<PathRecord>, ReportError> {
        let p = self.root.join(EVAL_PATH);
        if !p.exists() {
            return Ok(None);
        }
        let text = fs::read_to_string(&p).map_err(|e| ReportError::io(&p, e))?;
        PathRecord::from_csv(&text)
            .map(Some)
            .map_err(|(line, message)| ReportError::Csv {
                path: p,
                line,
                message,
            })
    }
    /// `world_2d.json`, `None` when the file does not exist.
    pub fn world(&self) -> Result<Option<WorldMap2d>, ReportError> {
        read_json_opt(&self.root.join(WORLD))
    }
    /// `summary.json`, `None` when the file does not exist.
    pub fn summary(&self) -> Result<Option<RunSummary>, ReportError> {
        read_json_opt(&self.root.join(SUMMARY))
    }
    pub fn plots_dir(&self) -> PathBuf {
        self.root.join(PLOTS)
    }
    pub fn summary_json(&self) -> PathBuf {
        self.root.join(SUMMARY)
    }
}

/// Reads every complete row of an `episodes.csv`, by column name; a torn
/// last line (no newline) is skipped, any other bad line is an error naming
/// it.
pub fn read_episodes(path: &Path) -> Result<Vec<EpisodeRow>, ReportError> {
    let bytes = fs::read(path).map_err(|e| ReportError::io(path, e))?;
    scan_rows(path, &bytes, Some(u32::MAX)).map(|s| s.rows)
}

struct Scan {
    rows: Vec<EpisodeRow>,
    /// Bytes of the file to keep (header + kept rows).
    keep_bytes: usize,
    /// The header is [`EPISODE_COLUMNS`] in that order (rows can be appended).
    standard_header: bool,
}

/// Reads the file's rows. Keeps complete rows with `episode <= cut`
/// (`None` = keep nothing), stops at the first row past the cut or at a torn
/// final line.
fn scan_rows(path: &Path, bytes: &[u8], cut: Option<u32>) -> Result<Scan, ReportError> {
    let csv_err = |e: CsvError| ReportError::Csv {
        path: path.to_path_buf(),
        line: e.line,
        message: e.message,
    };
    // A torn write may end the file in the middle of anything: read whole
    // lines only.
    let whole = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    if whole == 0 && !bytes.is_empty() {
        return Err(csv_err(CsvError {
            line: 1,
            message: format!("the header '{}' is not a whole line", episode_header()),
        }));
    }
    let mut reader = CsvRows::new(&bytes[..whole], &EPISODE_COLUMNS).map_err(csv_err)?;
    let standard_header = reader.header().iter().eq(EPISODE_COLUMNS);
    let mut rows: Vec<EpisodeRow> = Vec::new();
    let mut keep = reader.end_byte();
    loop {
        // Everything after the checkpointed row is dropped unread.
        let reached = match cut {
            None => true,
            Some(c) => rows.last().is_some_and(|r| r.episode >= c),
        };
        if reached || !reader.next_row().map_err(csv_err)? {
            break;
        }
        let rec: EpisodeRow = reader.parse().map_err(csv_err)?;
        if let Some(prev) = rows.last() {
            if rec.episode <= prev.episode {
                return Err(ReportError::EpisodeOrder {
                    path: path.to_path_buf(),
                    line: reader.line(),
                    previous: prev.episode,
                    episode: rec.episode,
                });
            }
        }
        match cut {
            Some(c) if rec.episode <= c => {
                rows.push(rec);
                keep = reader.end_byte();
            }
            _ => break,
        }
    }
    Ok(Scan {
        rows,
        keep_bytes: keep,
        standard_header,
    })
}

fn open_append(path: &Path) -> Result<File, ReportError> {
    OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(|e| ReportError::io(path, e))
}

/// Writes a file through a temporary sibling and a rename, so readers never
/// see half a file.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let mut f = File::create(&tmp).map_err(|e| ReportError::io(&tmp, e))?;
    f.write_all(bytes)
        .and_then(|_| f.sync_all())
        .map_err(|e| ReportError::io(&tmp, e))?;
    fs::rename(&tmp, path).map_err(|e| ReportError::io(path, e))
}

pub(crate) fn write_json(path: &Path, value: &impl Serialize) -> Result<(), ReportError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| ReportError::Json {
        path: path.to_path_buf(),
        message: crate::input_file::parse_error(&e.to_string()),
    })?;
    write_atomic(path, format!("{text}\n").as_bytes())
}

pub(crate) fn read_json_opt<T: DeserializeOwned>(path: &Path) -> Result<Option<T>, ReportError> {
    if !path.exists() {
        return Ok(None);
    }
    let text = fs::read_to_string(path).map_err(|e| ReportError::io(path, e))?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| ReportError::Json {
            path: path.to_path_buf(),
            message: crate::input_file::parse_error(&e.to_string()),
        })
}

/// A fresh, empty directory under the system temp dir for a test; removed
/// when the test passes, kept for inspection when it fails.
#[cfg(test)]
pub(crate) struct TestDir(PathBuf);

#[cfg(test)]
pub(crate) fn test_dir(name: &str) -> TestDir {
    let d = std::env::temp_dir().join(format!("pd_report_{}_{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d)
        .map_err(|e| format!("{}: {e}", d.display()))
        .unwrap();
    TestDir(d)
}

#[cfg(test)]
impl std::ops::Deref for TestDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

#[cfg(test)]
impl AsRef<Path> for TestDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

#[cfg(test)]
impl Drop for TestDir {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = fs::remove_dir_all(&self.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ep(episode: u32, outcome: Outcome) -> EpisodeRow {
        EpisodeRow {
            episode,
            steps: 100 + episode,
            episode_return: episode as f64 * 0.5 - 3.0,
            outcome,
            epsilon: 1.0 / episode as f64,
            mean_loss: (episode > 1).then_some(0.1 * episode as f64),
            wall_time_s: 0.2,
            env_steps_per_s: 500.0,
            success_rate_rolling: -1.0, // overwritten by the run dir
        }
    }

    fn outcome(i: u32) -> Outcome {
        if i % 3 == 0 {
            Outcome::Collision
        } else {
            Outcome::Goal
        }
    }

    #[test]
    fn broken_run_files_are_named_but_never_quoted() {
        let d = test_dir("quoted");
        fs::write(d.join(SUMMARY), "{\"episodes\": \"hunter2-secret\"}\n").unwrap();
        fs::write(d.join(CONFIG), "hunter2:19000: 1\nhunter2:19000: 2\n").unwrap();
        let files = RunFiles::new(d.to_path_buf());
        for e in [files.summary().unwrap_err(), files.config().unwrap_err()] {
            // `{:#}` is how the binaries print an error with its causes.
            let shown = format!("{:#}", anyhow::Error::from(e));
            assert!(!shown.contains("hunter2") && !shown.contains("19000"), "{shown}");
            assert!(shown.contains(&d.display().to_string()), "{shown}");
        }
    }

    #[test]
    fn layout_and_rolling_rate() {
        let root = test_dir("layout");
        let cfg = serde_json::json!({"algorithm": "dqn", "seed": 1});
        let mut run = RunDir::create(&root, &cfg)
            .unwrap()
            .with_options(RunDirOptions {
                rolling_window: 2,
                sync_each_row: true,
            });
        assert!(run.checkpoints_dir().is_dir() && run.plots_dir().is_dir());
        let written = run.append_episode(ep(1, Outcome::Goal)).unwrap();
        assert_eq!(written.success_rate_rolling, 1.0);
        let written = run.append_episode(ep(2, Outcome::Timeout)).unwrap();
        assert_eq!(written.success_rate_rolling, 0.5);
        let written = run.append_episode(ep(3, Outcome::Collision)).unwrap();
        assert_eq!(written.success_rate_rolling, 0.0);
        // episode numbers must increase
        assert!(matches!(
            run.append_episode(ep(3, Outcome::Goal)),
            Err(ReportError::EpisodeOrder {
                previous: 3,
                episode: 3,
                ..
            })
        ));
        let files = RunFiles::new(root.to_path_buf());
        let rows = files.episodes().unwrap();
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[2], written);
        let text = fs::read_to_string(run.episodes_csv()).unwrap();
        assert!(text.starts_with(
            "episode,steps,return,outcome,epsilon,mean_loss,wall_time_s,env_steps_per_s,success_rate_rolling\n1,101,-2.5,goal,1,,0.2,500,1\n"
        ), "{text}");
        assert_eq!(files.config().unwrap()["algorithm"].as_str(), Some("dqn"));
        // a second create would clobber the rows
        assert!(matches!(
            RunDir::create(&root, &cfg),
            Err(ReportError::RunExists { rows: 3, .. })
        ));
    }

    #[test]
    fn a_directory_that_is_not_a_run_is_left_alone_unless_overwritten() {
        let guard = test_dir("foreign");
        let root = guard.to_path_buf();
        fs::write(root.join("notes.txt"), "mine").unwrap();
        // Before: config.yaml written over silently.
        match RunDir::create(&root, &"cfg") {
            Err(e @ ReportError::NotARun { .. }) => {
                let m = e.to_string();
                assert!(m.contains("notes.txt") && m.contains("is not a run directory"), "{m}");
            }
            other => panic!("{:?}", other.map(|_| ())),
        }
        assert!(!root.join(CONFIG).exists());
        let mut run = RunDir::create_with(&root, &"cfg", true).unwrap();
        run.append_episode(ep(1, Outcome::Goal)).unwrap();
        drop(run);
        assert_eq!(fs::read_to_string(root.join("notes.txt")).unwrap(), "mine");
        // A run with rows: an error, or a fresh start when overwriting.
        assert!(matches!(RunDir::create(&root, &"cfg"), Err(ReportError::RunExists { rows: 1, .. })));
        drop(RunDir::create_with(&root, &"cfg", true).unwrap());
        assert_eq!(RunFiles::new(root.clone()).episodes().unwrap().len(), 0);
        // Empty and missing directories are fine.
        let empty = test_dir("empty");
        RunDir::create(empty.to_path_buf(), &"cfg").unwrap();
        RunDir::create(empty.join("missing"), &"cfg").unwrap();
    }

    #[test]
    fn resume_drops_torn_line_and_rows_after_the_checkpoint() {
        let root = test_dir("resume");
        let mut run = RunDir::create(&root, &"cfg").unwrap();
        let mut expected = Vec::new();
        for i in 1..=8 {
            let r = run.append_episode(ep(i, outcome(i))).unwrap();
            expected.push(r);
        }
        drop(run);
        // a kill in the middle of writing row 9: half a line, no newline
        let csv = root.join(EPISODES);
        let row9 = ep(9, Outcome::Goal).to_csv_line();
        let mut f = OpenOptions::new().append(true).open(&csv).unwrap();
        f.write_all(&row9[..row9.len() / 2]).unwrap();
        drop(f);
        // the last checkpoint holds episode 6: rows 7 and 8 must go too
        let mut run = RunDir::open_for_resume(&root, Some(6)).unwrap();
        assert_eq!(run.last_episode(), Some(6));
        assert_eq!(read_episodes(&csv).unwrap(), expected[..6].to_vec());
        // the re-run episodes 7.. follow without duplicates; the rolling
        // rate continues from the kept rows (default window 50)
        for i in 7..=10 {
            let r = run.append_episode(ep(i, outcome(i))).unwrap();
            let wins = (1..=i).filter(|&k| outcome(k).is_success()).count();
            assert_eq!(r.success_rate_rolling, wins as f64 / i as f64);
        }
        let rows = read_episodes(&csv).unwrap();
        let numbers: Vec<u32> = rows.iter().map(|r| r.episode).collect();
        assert_eq!(numbers, (1..=10).collect::<Vec<_>>());
        assert_eq!(rows[..6], expected[..6]);
        // the file is whole lines only
        let text = fs::read_to_string(&csv).unwrap();
        assert!(text.ends_with('\n'));
        assert_eq!(text.lines().count(), 11);
    }

    #[test]
    fn resume_edge_cases() {
        let root = test_dir("resume_edges");
        let mut run = RunDir::create(&root, &"cfg").unwrap();
        for i in 1..=3 {
            run.append_episode(ep(i, Outcome::Goal)).unwrap();
        }
        drop(run);
        let csv = root.join(EPISODES);
        // a checkpoint newer than the rows: an episode would be lost
        assert!(matches!(
            RunDir::open_for_resume(&root, Some(5)),
            Err(ReportError::MissingRows {
                checkpoint: 5,
                last_row: Some(3),
                ..
            })
        ));
        // the failed attempt must not have changed the file
        assert_eq!(read_episodes(&csv).unwrap().len(), 3);
        // a torn line only: the checkpoint at the last whole row keeps all
        let mut f = OpenOptions::new().append(true).open(&csv).unwrap();
        f.write_all(b"4,1").unwrap();
        drop(f);
        let run = RunDir::open_for_resume(&root, Some(3)).unwrap();
        assert_eq!(run.rows(), 3);
        drop(run);
        // no checkpoint yet: start over with the header only
        let run = RunDir::open_for_resume(&root, None).unwrap();
        assert_eq!(run.last_episode(), None);
        assert_eq!(
            fs::read_to_string(&csv).unwrap(),
            format!("{}\n", episode_header())
        );
        // a corrupt complete row after the checkpointed row is dropped unread
        fs::write(
            &csv,
            format!("{}\n1,1,1,goal,1,,1,1,1\nbad row\n", episode_header()),
        )
        .unwrap();
        assert_eq!(RunDir::open_for_resume(&root, Some(1)).unwrap().rows(), 1);
        // ... but one before the cut is an error naming the line
        fs::write(
            &csv,
            format!("{}\n1,1,1,goal,1,,1,1,1\nbad row\n", episode_header()),
        )
        .unwrap();
        match RunDir::open_for_resume(&root, Some(2)) {
            Err(ReportError::Csv { line: 3, .. }) => {}
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn side_files_round_trip() {
        use crate::model::Pose2;
        use crate::report::world_map::{Obstacle2d, WorldMap2d};
        let root = test_dir("side_files");
        let run = RunDir::create(&root, &"cfg").unwrap();
        let p = PathRecord {
            poses: vec![Pose2::new(1.0, 2.0, 0.5)],
            outcome: Some(Outcome::Timeout),
        };
        run.write_eval_path(&p).unwrap();
        let w = WorldMap2d {
            name: "discrete".into(),
            obstacles: vec![Obstacle2d::rect([0.0, 0.0], [1.0, 1.0])],
            ..WorldMap2d::default()
        };
        run.write_world(&w).unwrap();
        let s = RunSummary {
            episodes: 4,
            ..RunSummary::default()
        };
        run.write_summary(&s).unwrap();
        let files = RunFiles::new(root.to_path_buf());
        assert_eq!(files.eval_path().unwrap(), Some(p));
        assert_eq!(files.world().unwrap(), Some(w));
        assert_eq!(files.summary().unwrap(), Some(s));
        assert!(!root.join("summary.json.tmp").exists());
        assert_eq!(RunFiles::new(root.join("nope")).summary().unwrap(), None);
    }
}
