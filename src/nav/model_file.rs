//! Finding and loading the trained model `~model` names.

use super::NavError;
use crate::model::resolve_relative;
use crate::rl::Policy;
use std::path::{Path, PathBuf};

/// The model file of a run directory (`rl::Trainer::save_model` output, as
/// the training launch files write it).
pub const RUN_MODEL: &str = "model.safetensors";
/// The fallback in a run directory: the last training checkpoint (a run
/// killed before it finished has no model file yet; a checkpoint holds the
/// same online network).
pub const RUN_CHECKPOINT: &str = "checkpoints/last.safetensors";

/// The file `~model` means: the file itself, or for a directory its
/// [`RUN_MODEL`], else its [`RUN_CHECKPOINT`]. Errors name the path that was
/// looked at.
pub fn resolve_model(given: &str, package_root: &Path) -> Result<PathBuf, NavError> {
    if given.trim().is_empty() {
        return Err(NavError::Param {
            name: "~model".into(),
            reason: "no model given: set it to a model file or a run directory (navigate.launch model:=RUN_DIR)"
                .into(),
        });
    }
    let path = resolve_relative(given, package_root);
    if path.is_dir() {
        for name in [RUN_MODEL, RUN_CHECKPOINT] {
            let candidate = path.join(name);
            if candidate.is_file() {
                return Ok(candidate);
            }
        }
        return Err(NavError::File {
            path,
            reason: format!("run directory holds neither {RUN_MODEL} nor {RUN_CHECKPOINT} (~model = {given:?})"),
        });
    }
    if !path.is_file() {
        return Err(NavError::File {
            path,
            reason: format!("model file not found (~model = {given:?})"),
        });
    }
    Ok(path)
}

/// Resolves and loads the policy; errors name the file.
pub fn load_policy(given: &str, package_root: &Path) -> Result<(Policy, PathBuf), NavError> {
    let path = resolve_model(given, package_root)?;
    let policy = Policy::load(&path)?;
    Ok((policy, path))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Pose2;
    use crate::rl::{RlConfig, Task, Trainer};

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("pd_nav_model_{tag}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn trainer() -> Trainer {
        let task = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [1.0, 0.0], max_steps: 10 };
        Trainer::new(RlConfig::default(), task).unwrap()
    }

    #[test]
    fn missing_and_broken_models_name_the_file() {
        let dir = temp_dir("bad");
        let missing = dir.join("nothing.safetensors");
        let msg = load_policy(missing.to_str().unwrap(), &dir).unwrap_err().to_string();
        assert!(msg.contains(missing.to_str().unwrap()) && msg.contains("not found"), "{msg}");
        assert!(!msg.contains('\n'), "one line: {msg}");

        let broken = dir.join("broken.safetensors");
        std::fs::write(&broken, b"\x10\x00\x00\x00\x00\x00\x00\x00{not json").unwrap();
        let msg = load_policy(broken.to_str().unwrap(), &dir).unwrap_err().to_string();
        assert!(msg.contains(broken.to_str().unwrap()), "{msg}");
        assert!(!msg.contains('\n'), "one line: {msg}");

        let empty_run = dir.join("run");
        std::fs::create_dir_all(&empty_run).unwrap();
        let msg = load_policy(empty_run.to_str().unwrap(), &dir).unwrap_err().to_string();
        assert!(msg.contains(empty_run.to_str().unwrap()) && msg.contains(RUN_MODEL), "{msg}");

        let msg = load_policy("", &dir).unwrap_err().to_string();
        assert!(msg.contains("~model"), "{msg}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn run_directories_and_relative_paths_resolve() {
        let dir = temp_dir("run");
        let tr = trainer();
        // A killed run: only the checkpoint.
        tr.save_checkpoint(&dir.join(RUN_CHECKPOINT)).unwrap();
        assert_eq!(resolve_model(dir.to_str().unwrap(), Path::new("/")).unwrap(), dir.join(RUN_CHECKPOINT));
        // A finished run: the model file wins.
        tr.save_model(&dir.join(RUN_MODEL)).unwrap();
        let (_, path) = load_policy(dir.to_str().unwrap(), Path::new("/")).unwrap();
        assert_eq!(path, dir.join(RUN_MODEL));
        // Relative to the package root.
        let (_, path) = load_policy("model.safetensors", &dir).unwrap();
        assert_eq!(path, dir.join(RUN_MODEL));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
