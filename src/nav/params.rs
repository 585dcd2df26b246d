//! `navigate_node`'s `~` parameters: one `Default + Deserialize` struct that
//! loads the same from the parameter server and from `config/navigate.yaml`.

use super::NavError;
use crate::model::resolve_relative;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Parameters of `navigate_node` (all private, `~name`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct NavigateParams {
    /// The trained model: a model file written by `rl::Trainer::save_model`
    /// (or a training checkpoint), or a run directory holding
    /// `model.safetensors` (else `checkpoints/last.safetensors`). Relative
    /// paths are taken from the current folder if they exist there, else
    /// from the package root (roslaunch starts nodes in `~/.ros`)
    /// (default: empty, which is an error: there is no built-in model).
    pub model: String,
    /// Goal `[x, y]` in m, in the odometry frame, driven to at start-up
    /// (default: none = the task's goal if `~task` is set, else wait for a
    /// goal on `~goal_topic`).
    pub goal: Option<[f64; 2]>,
    /// The robot is at the goal when closer than this, in m (default: none =
    /// the model's `reward.goal_distance`, the `c_d` it was trained with).
    pub goal_tolerance: Option<f64>,
    /// Steps (commands) per goal before giving up with outcome `timeout`
    /// (default: `1000`, 200 s at the 5 Hz laser; the corridor takes about
    /// 260 steps at 0.15 m/s).
    pub max_steps: u32,
    /// Laser topic (default: `scan`).
    pub scan_topic: String,
    /// Odometry topic; its pose is the robot pose the model sees (default:
    /// `odom`).
    pub odom_topic: String,
    /// Command topic (default: `cmd_vel`).
    pub cmd_vel_topic: String,
    /// Goals as `geometry_msgs/PoseStamped`, what rviz's "2D Nav Goal" tool
    /// sends (default: `move_base_simple/goal`, relative so that it follows
    /// the node's namespace as rviz's tool topic does; at the root namespace
    /// it is `/move_base_simple/goal`).
    pub goal_topic: String,
    /// Frames a goal may be given in besides the odometry message's own
    /// `header.frame_id`, because they coincide with it here: `sim_node`'s
    /// odometry uses the world pose (`odometrySource world`), and this
    /// package has no localisation that would separate `map` from `odom`
    /// (default: `["odom", "map", "world"]`). Goals in other frames are
    /// refused with a warning (no tf lookup is made). An empty frame means
    /// the odometry frame.
    pub goal_frames: Vec<String>,
    /// Name of a task in `~tasks_file` (e.g. `corridor`): gives the default
    /// goal, the temporary obstacles for `~spawn_obstacles` and the paper's
    /// numbers for the result (default: empty = none).
    pub task: String,
    /// Task list (default: empty = `config/tasks.yaml` of the package).
    pub tasks_file: String,
    /// Spawn the task's temporary obstacles through
    /// `gazebo/spawn_sdf_model` during the first run, after
    /// `~spawn_after_steps` steps, as the paper's real-scene test put boxes
    /// into the corridor while the robot drove (default: `false`).
    pub spawn_obstacles: bool,
    /// Steps driven before the obstacles appear (default: `10`, 0.3 m
    /// from the start at 0.15 m/s).
    pub spawn_after_steps: u32,
    /// Each obstacle is spawned only while the robot is at least this far
    /// from its centre, in m; a closer one waits (default: `0.6`).
    pub spawn_clearance: f64,
    /// Write the result JSON of each run here (the last run overwrites it),
    /// with the driven path beside it as `<stem>_path.csv` (default: empty
    /// = no file).
    pub result_file: String,
    /// Allow `result_file` to replace a file that exists when the node
    /// starts (default: `false`: an error, so that an earlier result is
    /// never lost by accident).
    pub overwrite_result: bool,
    /// Shut the node down after the first result (for scripted runs with
    /// `required="true"`) (default: `false`: stay and wait for new goals).
    pub exit_after_result: bool,
    /// Log progress every this many steps, 0 = only start and end (default:
    /// `50`).
    pub log_every: u32,
    /// Warn when no scan arrived this many wall seconds after a command
    /// (default: `5.0`).
    pub step_timeout: f64,
    /// Package root for relative paths and the default tasks file (default:
    /// empty = the source folder the node was built from; launch files set
    /// it to `$(find pro_dueling)`).
    pub package_root: String,
}

impl Default for NavigateParams {
    fn default() -> Self {
        Self {
            model: String::new(),
            goal: None,
            goal_tolerance: None,
            max_steps: 1000,
            scan_topic: "scan".into(),
            odom_topic: "odom".into(),
            cmd_vel_topic: "cmd_vel".into(),
            goal_topic: "move_base_simple/goal".into(),
            goal_frames: vec!["odom".into(), "map".into(), "world".into()],
            task: String::new(),
            tasks_file: String::new(),
            spawn_obstacles: false,
            spawn_after_steps: 10,
            spawn_clearance: 0.6,
            result_file: String::new(),
            overwrite_result: false,
            exit_after_result: false,
            log_every: 50,
            step_timeout: 5.0,
            package_root: String::new(),
        }
    }
}

fn param_err(name: &str, reason: String) -> NavError {
    NavError::Param {
        name: format!("~{name}"),
        reason,
    }
}

impl NavigateParams {
    /// Deserialises a parameter tree (a JSON object, as the parameter server
    /// returns `~`) and validates it. Also returns the keys it did not know,
    /// so that the node can warn about typos.
    pub fn from_value(value: serde_json::Value) -> Result<(Self, Vec<String>), NavError> {
        let value = match value {
            serde_json::Value::Null => serde_json::Value::Object(Default::default()),
            v => v,
        };
        let known: Vec<String> = match serde_json::to_value(Self::default()) {
            Ok(serde_json::Value::Object(map)) => map.keys().cloned().collect(),
            _ => Vec::new(),
        };
        let unknown = match &value {
            serde_json::Value::Object(map) => map.keys().filter(|k| !known.contains(k)).cloned().collect(),
            other => return Err(param_err("", format!("expected a dictionary of parameters, got {other}"))),
        };
        let params: Self = serde_json::from_value(value).map_err(|e| param_err("", e.to_string()))?;
        params.validate()?;
        Ok((params, unknown))
    }

    /// Loads from a YAML file in the same layout (`config/navigate.yaml`).
    pub fn from_yaml_file(path: &Path) -> Result<(Self, Vec<String>), NavError> {
        let file_err = |reason: String| NavError::File {
            path: path.to_path_buf(),
            reason,
        };
        let text = crate::input_file::read_text(path, crate::input_file::Kind::Yaml).map_err(|e| file_err(e.to_string()))?;
        let value: serde_json::Value =
            serde_yaml_ng::from_str(&text).map_err(|e| file_err(crate::input_file::parse_error(&e.to_string())))?;
        Self::from_value(value)
    }

    /// Checks values: finite goal, positive tolerance, steps and timeouts,
    /// non-empty topic names.
    pub fn validate(&self) -> Result<(), NavError> {
        if let Some([x, y]) = self.goal {
            if !(x.is_finite() && y.is_finite()) {
                return Err(param_err("goal", format!("must be finite, got [{x}, {y}]")));
            }
        }
        if let Some(t) = self.goal_tolerance {
            if !(t.is_finite() && t > 0.0) {
                return Err(param_err("goal_tolerance", format!("must be a positive number of metres, got {t}")));
            }
        }
        if self.max_steps == 0 {
            return Err(param_err("max_steps", "must be at least 1".into()));
        }
        if !(self.step_timeout.is_finite() && self.step_timeout > 0.0) {
            return Err(param_err("step_timeout", format!("must be a positive number of seconds, got {}", self.step_timeout)));
        }
        if !(self.spawn_clearance.is_finite() && self.spawn_clearance >= 0.0) {
            return Err(param_err("spawn_clearance", format!("must be >= 0 m, got {}", self.spawn_clearance)));
        }
        for (name, topic) in [
            ("scan_topic", &self.scan_topic),
            ("odom_topic", &self.odom_topic),
            ("cmd_vel_topic", &self.cmd_vel_topic),
            ("goal_topic", &self.goal_topic),
        ] {
            if topic.trim().is_empty() {
                return Err(param_err(name, "must name a topic".into()));
            }
        }
        if self.spawn_obstacles && self.task.is_empty() {
            return Err(param_err("spawn_obstacles", "needs ~task to say which obstacles (e.g. corridor)".into()));
        }
        Ok(())
    }

    /// The package root: `~package_root`, else found at run time
    /// ([`crate::model::package_root`]).
    pub fn package_root(&self) -> Result<PathBuf, NavError> {
        Ok(crate::model::package_root_or(&self.package_root)?)
    }

    /// The task list file: `~tasks_file` (relative to the package root
    /// unless it exists as given), else `config/tasks.yaml`.
    pub fn tasks_path(&self, package_root: &Path) -> PathBuf {
        if self.tasks_file.is_empty() {
            package_root.join("config/tasks.yaml")
        } else {
            resolve_relative(&self.tasks_file, package_root)
        }
    }

    /// Where to write the driven path of a result written to `result`:
    /// `<stem>_path.csv` beside it.
    pub fn path_file_for(result: &Path) -> PathBuf {
        let stem = result.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "result".into());
        result.with_file_name(format!("{stem}_path.csv"))
    }
}

/// Refuses a `~result_file` that exists before the node wrote anything,
/// unless `~overwrite_result` is set.
pub fn check_result_file(params: &NavigateParams, package_root: &Path) -> Result<(), NavError> {
    if params.result_file.is_empty() || params.overwrite_result {
        return Ok(());
    }
    let file = resolve_relative(&params.result_file, package_root);
    if file.exists() {
        return Err(param_err(
            "result_file",
            format!(
                "{} exists; pass overwrite_result:=true to replace it, or name another file",
                file.display()
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn an_existing_result_file_is_kept_unless_overwrite_is_asked() {
        let dir = std::env::temp_dir().join(format!("pd_nav_result_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("r.json");
        let _ = std::fs::remove_file(&file);
        let mut p = NavigateParams { result_file: file.display().to_string(), ..Default::default() };
        check_result_file(&p, &dir).unwrap();
        std::fs::write(&file, "{}").unwrap();
        let e = check_result_file(&p, &dir).unwrap_err().to_string();
        assert!(e.contains("~result_file") && e.contains("r.json exists") && e.contains("overwrite_result:=true"), "{e}");
        p.overwrite_result = true;
        check_result_file(&p, &dir).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn empty_tree_gives_defaults() {
        let (p, unknown) = NavigateParams::from_value(serde_json::Value::Null).unwrap();
        assert_eq!(p, NavigateParams::default());
        assert!(unknown.is_empty());
        assert_eq!(p.goal_topic, "move_base_simple/goal");
    }

    #[test]
    fn parameter_server_values_deserialise() {
        // Integers where floats are expected, as roslaunch passes `goal_x:=2`.
        let v = json!({"model": "/runs/a", "goal": [2, -1.5], "goal_tolerance": 0.25,
                       "max_steps": 300, "task": "corridor", "spawn_obstacles": true,
                       "tpyo": 1});
        let (p, unknown) = NavigateParams::from_value(v).unwrap();
        assert_eq!(p.goal, Some([2.0, -1.5]));
        assert_eq!(p.goal_tolerance, Some(0.25));
        assert_eq!(p.max_steps, 300);
        assert!(p.spawn_obstacles);
        assert_eq!(unknown, vec!["tpyo".to_string()]);
    }

    #[test]
    fn bad_values_name_the_parameter() {
        for (v, name) in [
            (json!({"goal_tolerance": 0}), "~goal_tolerance"),
            (json!({"max_steps": 0}), "~max_steps"),
            (json!({"scan_topic": " "}), "~scan_topic"),
            (json!({"step_timeout": -1}), "~step_timeout"),
            (json!({"spawn_obstacles": true}), "~spawn_obstacles"),
        ] {
            let err = NavigateParams::from_value(v.clone()).unwrap_err().to_string();
            assert!(err.contains(name), "{v}: {err}");
        }
        let err = NavigateParams::from_value(json!({"goal": [1, "x"]})).unwrap_err().to_string();
        assert!(err.contains("~"), "{err}");
    }

    #[test]
    fn the_shipped_config_loads() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("config/navigate.yaml");
        let (p, unknown) = NavigateParams::from_yaml_file(&path).unwrap();
        assert!(unknown.is_empty(), "unknown keys in config/navigate.yaml: {unknown:?}");
        assert_eq!(p.max_steps, NavigateParams::default().max_steps);
    }

    #[test]
    fn path_file_sits_beside_the_result() {
        assert_eq!(
            NavigateParams::path_file_for(Path::new("/tmp/r/corridor.json")),
            PathBuf::from("/tmp/r/corridor_path.csv")
        );
    }
}
