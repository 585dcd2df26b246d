//! The end of a training run: `summary.json` and the run's figures.

use super::error::ReportError;
use super::figures::write_figures;
use super::options::ReportOptions;
use super::run_data::LoadedRun;
use super::run_dir::RunFiles;
use std::path::{Path, PathBuf};

/// End of a training run: (re)computes and writes `summary.json` and draws
/// the run's figures into `RUN/plots/`. Returns the run and the PNGs written.
pub fn finish_run(
    root: impl AsRef<Path>,
    opts: &ReportOptions,
) -> Result<(LoadedRun, Vec<PathBuf>), ReportError> {
    let run = LoadedRun::load(root, opts)?;
    run.write_summary()?;
    let pngs = write_figures(&[&run], &RunFiles::new(&run.root).plots_dir(), opts, false)?;
    Ok((run, pngs))
}

