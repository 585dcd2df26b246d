//! The sim node's `~` parameters, as one `Default + Deserialize` struct that
//! loads the same from the parameter server and from `config/sim.yaml`.

use super::error::RosError;
use crate::sim::SimConfig;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// How simulated time advances (`~mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Paced against the wall clock by `~real_time_factor` (Gazebo's default).
    #[default]
    Realtime,
    /// As fast as the CPU allows, publishing at the simulated rates.
    Fast,
    /// Time stands still until a `cmd_vel` arrives; each one advances it by
    /// exactly `~control_period`, then odom, scan and clock are published.
    Lockstep,
}

impl Mode {
    /// The name used in `~mode`.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Realtime => "realtime",
            Mode::Fast => "fast",
            Mode::Lockstep => "lockstep",
        }
    }
}

/// Parameters of `sim_node` (all private, `~name`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimNodeParams {
    /// `realtime`, `fast` or `lockstep` (default: `realtime`).
    pub mode: Mode,
    /// Simulated seconds per wall second in `realtime` mode (default: `1.0`).
    pub real_time_factor: f64,
    /// Simulated seconds that one `cmd_vel` advances in `lockstep` mode
    /// (default: none = one laser period, `1 / update_rate` of the robot's
    /// ray sensor, or 0.2 s if the robot has no laser).
    pub control_period: Option<f64>,
    /// URDF file of the robot (default: empty = read the `robot_description`
    /// parameter, as Gazebo's `spawn_model -param` does).
    pub robot: String,
    /// World: a name in the package's `worlds/` folder (`empty` means
    /// `worlds/empty.world`, or `worlds/empty.yaml` for an occupancy map) or a
    /// file path (default: `empty`); empty with `~task` set: the task's world.
    pub world: String,
    /// A task of `~tasks_file` whose moving obstacles (those with a
    /// `motion:`) the simulator adds to the world; they restart at every
    /// reset (default: empty = none). Its standing obstacles are not added:
    /// clients spawn those (navigate_node's `~spawn_obstacles`).
    pub task: String,
    /// The task list (default: empty = `config/tasks.yaml` in the package).
    pub tasks_file: String,
    /// Model name of the robot in `/gazebo/*` services and
    /// `/gazebo/model_states` (default: empty = the URDF's `<robot name>`).
    pub robot_name: String,
    /// Spawn pose of the robot's root link in the world: x in m (default: `0`).
    pub x: f64,
    /// Spawn y in m (default: `0`).
    pub y: f64,
    /// Spawn heading in rad, counter-clockwise from +x (default: `0`).
    pub yaw: f64,
    /// Seed of the simulator's random generator, used for laser and
    /// odometry noise (default: `0`).
    pub seed: u64,
    /// Goal `[x, y]` in m, drawn as a grey box, unless a model named `goal`
    /// exists, which is drawn instead (default: none).
    pub goal: Option<[f64; 2]>,
    /// `/clock` messages per simulated second in `realtime` and `fast` modes
    /// (default: `100`). Lockstep publishes one per step.
    pub clock_rate: f64,
    /// The trajectory marker gets a new point when the robot has moved this
    /// far from the last one, in m (default: `0.01`).
    pub trajectory_spacing: f64,
    /// At most this many trajectory points are kept; beyond, every other
    /// point is dropped, so old parts get coarser (default: `10000`).
    pub trajectory_max_points: usize,
    /// Marker array refreshes per wall second while the trajectory grows
    /// (default: `2`). Model changes and resets republish at once.
    pub marker_rate: f64,
    /// Package root, where `worlds/` and `models/` are looked up (default:
    /// empty = the source folder the node was built from; launch files set
    /// it to `$(find pro_dueling)`).
    pub package_root: String,
    /// Exit (status 0) once the command topic has had a publisher and the
    /// last one has gone (default: `false`). `train.launch` sets it, so that
    /// the launch ends with the trainer and its summary, without a
    /// "REQUIRED process has died" error; a trainer killed without
    /// unregistering (`kill -9`) leaves the simulator running.
    pub exit_when_client_leaves: bool,
    /// Raises the size cap of every file the node reads (robot, world,
    /// meshes, maps) to this many MiB (default: `0` = the built-in caps of
    /// `input_file::Kind`, or `PRO_DUELING_MAX_FILE_MB`).
    pub max_file_mb: f64,
    /// Simulator options (`~sim/physics_rate_hz`, `~sim/laser_noise`,
    /// `~sim/odom_noise/...`, `~sim/max_linear`, ...; default:
    /// [`SimConfig::default`]). Its `seed` and `spawn` are overridden by
    /// `~seed` and `~x`, `~y`, `~yaw`.
    #[serde(skip_serializing)]
    pub sim: SimConfig,
}

impl Default for SimNodeParams {
    fn default() -> Self {
        Self {
            mode: Mode::Realtime,
            real_time_factor: 1.0,
            control_period: None,
            robot: String::new(),
            world: "empty".to_string(),
            task: String::new(),
            tasks_file: String::new(),
            robot_name: String::new(),
            x: 0.0,
            y: 0.0,
            yaw: 0.0,
            seed: 0,
            goal: None,
            clock_rate: 100.0,
            trajectory_spacing: 0.01,
            trajectory_max_points: 10_000,
            marker_rate: 2.0,
            package_root: String::new(),
            exit_when_client_leaves: false,
            max_file_mb: 0.0,
            sim: SimConfig::default(),
        }
    }
}

/// Default laser period when the robot has no ray sensor, in s (TurtleBot3's
/// 5 Hz LDS).
pub const DEFAULT_CONTROL_PERIOD: f64 = 0.2;

impl SimNodeParams {
    /// Deserialises a parameter tree (a JSON object, as the parameter server
    /// returns `~`) and validates it. Also returns the keys it did not know,
    /// so that the node can warn about typos.
    pub fn from_value(value: serde_json::Value) -> Result<(Self, Vec<String>), RosError> {
        let value = match value {
            serde_json::Value::Null => serde_json::Value::Object(Default::default()),
            v => v,
        };
        let known = known_keys();
        let unknown = match &value {
            serde_json::Value::Object(map) => map
                .keys()
                .filter(|k| !known.contains(k))
                .cloned()
                .collect(),
            other => {
                return Err(RosError::Param {
                    name: "~".into(),
                    reason: format!("expected a dictionary of parameters, got {other}"),
                })
            }
        };
        let params: Self = serde_json::from_value(value.clone()).map_err(|e| RosError::Param {
            name: culprit(&value).unwrap_or_else(|| "~".into()),
            reason: e.to_string(),
        })?;
        params.validate()?;
        Ok((params, unknown))
    }

    /// Loads from a YAML file in the same layout (e.g. `config/sim.yaml`).
    pub fn from_yaml_file(path: &Path) -> Result<(Self, Vec<String>), RosError> {
        let text = crate::input_file::read_text(path, crate::input_file::Kind::Yaml).map_err(|e| RosError::File {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        let value: serde_json::Value =
            serde_yaml_ng::from_str(&text).map_err(|e| RosError::File {
                path: path.to_path_buf(),
                reason: crate::input_file::parse_error(&e.to_string()),
            })?;
        Self::from_value(value)
    }

    /// Checks ranges: positive finite rates and periods, finite spawn pose.
    pub fn validate(&self) -> Result<(), RosError> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(RosError::Param {
                    name: format!("~{name}"),
                    reason: format!("must be a positive number, got {v}"),
                })
            }
        };
        positive("real_time_factor", self.real_time_factor)?;
        if let Some(p) = self.control_period {
            positive("control_period", p)?;
        }
        positive("clock_rate", self.clock_rate)?;
        if !(self.max_file_mb.is_finite() && self.max_file_mb >= 0.0) {
            return Err(RosError::Param {
                name: "~max_file_mb".into(),
                reason: format!("must be >= 0 (MiB; 0 = the built-in caps), got {}", self.max_file_mb),
            });
        }
        positive("marker_rate", self.marker_rate)?;
        if !(self.trajectory_spacing.is_finite() && self.trajectory_spacing >= 0.0) {
            return Err(RosError::Param {
                name: "~trajectory_spacing".into(),
                reason: format!("must be >= 0, got {}", self.trajectory_spacing),
            });
        }
        if self.trajectory_max_points < 2 {
            return Err(RosError::Param {
                name: "~trajectory_max_points".into(),
                reason: format!("must be at least 2, got {}", self.trajectory_max_points),
            });
        }
        for (name, v) in [("x", self.x), ("y", self.y), ("yaw", self.yaw)] {
            if !v.is_finite() {
                return Err(RosError::Param {
                    name: format!("~{name}"),
                    reason: format!("must be finite, got {v}"),
                });
            }
        }
        if let Some([gx, gy]) = self.goal {
            if !(gx.is_finite() && gy.is_finite()) {
                return Err(RosError::Param {
                    name: "~goal".into(),
                    reason: format!("must be finite, got [{gx}, {gy}]"),
                });
            }
        }
        Ok(())
    }

    /// The lockstep control period: `~control_period`, else one period of a
    /// laser scanning at `laser_rate_hz`, else [`DEFAULT_CONTROL_PERIOD`].
    pub fn control_period(&self, laser_rate_hz: Option<f64>) -> f64 {
        self.control_period
            .or_else(|| laser_rate_hz.filter(|r| r.is_finite() && *r > 0.0).map(|r| 1.0 / r))
            .unwrap_or(DEFAULT_CONTROL_PERIOD)
    }

    /// The package root: `~package_root`, else found at run time
    /// ([`crate::model::package_root`]).
    pub fn package_root(&self) -> Result<PathBuf, RosError> {
        Ok(crate::model::package_root_or(&self.package_root)?)
    }

    /// The simulator options: `~sim` with `~seed` and the spawn pose applied.
    pub fn sim_config(&self) -> SimConfig {
        SimConfig {
            seed: self.seed,
            spawn: crate::model::Pose2::new(self.x, self.y, self.yaw),
            ..self.sim.clone()
        }
    }

    /// The world file `~world` names; see [`crate::model::resolve_world`].
    /// An empty `~world` is the task's (`task`, from [`Self::task`]).
    pub fn world_path(&self, package_root: &Path, task: Option<&crate::model::TaskSpec>) -> Result<PathBuf, RosError> {
        match (self.world.is_empty(), task) {
            (false, _) => Ok(crate::model::resolve_world(&self.world, package_root)),
            (true, Some(t)) => Ok(t.world_path(package_root)),
            (true, None) => Err(RosError::Param {
                name: "~world".into(),
                reason: "is empty and no ~task is set: name a world (e.g. empty, mixed1) or a task".into(),
            }),
        }
    }

    /// The task `~task` names, read from `~tasks_file` (or the package's
    /// `config/tasks.yaml`); `None` when `~task` is empty.
    pub fn task(&self, package_root: &Path) -> Result<Option<crate::model::TaskSpec>, RosError> {
        if self.task.is_empty() {
            return Ok(None);
        }
        let file = if self.tasks_file.is_empty() {
            package_root.join("config/tasks.yaml")
        } else {
            crate::model::resolve_relative(&self.tasks_file, package_root)
        };
        let tasks = crate::model::load_tasks(&file)?;
        match crate::model::find_task(&tasks, &self.task) {
            Some(t) => Ok(Some(t.clone())),
            None => Err(RosError::Param {
                name: "~task".into(),
                reason: format!(
                    "no task {:?} in {} (it has: {})",
                    crate::input_file::clip(&self.task, 64),
                    file.display(),
                    tasks.iter().map(|t| t.name.as_str()).collect::<Vec<_>>().join(", ")
                ),
            }),
        }
    }
}

/// The node's private parameters (`~`) as one JSON tree; `Null` when none
/// is set (the master answers `~` with an error then).
pub fn private_params() -> serde_json::Value {
    rosrust::param("~")
        .and_then(|p| p.get::<serde_json::Value>().ok())
        .unwrap_or(serde_json::Value::Null)
}

/// The first parameter that fails to deserialise on its own (serde's
/// messages do not say which field an unknown enum variant belongs to).
fn culprit(value: &serde_json::Value) -> Option<String> {
    let map = value.as_object()?;
    map.iter()
        .find(|(k, v)| {
            let one = serde_json::json!({ k.as_str(): v });
            serde_json::from_value::<SimNodeParams>(one).is_err()
        })
        .map(|(k, _)| format!("~{k}"))
}

fn known_keys() -> Vec<String> {
    let mut keys = match serde_json::to_value(SimNodeParams::default()) {
        Ok(serde_json::Value::Object(map)) => map.keys().cloned().collect(),
        _ => Vec::new(),
    };
    // Not serialisable (SimConfig only deserialises), so listed by hand.
    keys.push("sim".to_string());
    keys
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn empty_tree_gives_defaults() {
        let (p, unknown) = SimNodeParams::from_value(serde_json::Value::Null).unwrap();
        assert_eq!(p, SimNodeParams::default());
        assert!(unknown.is_empty());
    }

    #[test]
    fn parameter_server_values_deserialise() {
        // Integers where floats are expected, as roslaunch passes `x:=1`.
        let v = json!({"mode": "lockstep", "x": 1, "y": -0.5, "real_time_factor": 2,
                       "goal": [2, 2.5], "control_period": 0.1, "typo_key": true,
                       "seed": 7, "sim": {"physics_rate_hz": 200, "laser_noise": false}});
        let (p, unknown) = SimNodeParams::from_value(v).unwrap();
        assert_eq!(p.mode, Mode::Lockstep);
        assert_eq!((p.x, p.y), (1.0, -0.5));
        assert_eq!(p.real_time_factor, 2.0);
        assert_eq!(p.goal, Some([2.0, 2.5]));
        assert_eq!(p.control_period(Some(5.0)), 0.1);
        assert_eq!(unknown, vec!["typo_key".to_string()]);
        let cfg = p.sim_config();
        assert_eq!(cfg.physics_rate_hz, 200.0);
        assert!(!cfg.laser_noise);
        assert_eq!(cfg.seed, 7);
        assert_eq!((cfg.spawn.x, cfg.spawn.y), (1.0, -0.5));
    }

    #[test]
    fn bad_values_name_the_parameter() {
        let err = SimNodeParams::from_value(json!({"x": 1.0, "mode": "slow"})).unwrap_err();
        assert!(err.to_string().contains("slow"), "{err}");
        assert!(err.to_string().starts_with("parameter ~mode:"), "{err}");
        let err = SimNodeParams::from_value(json!({"real_time_factor": 0})).unwrap_err();
        assert!(err.to_string().contains("~real_time_factor"), "{err}");
        let err = SimNodeParams::from_value(json!({"control_period": -0.2})).unwrap_err();
        assert!(err.to_string().contains("~control_period"), "{err}");
        let err = SimNodeParams::from_value(json!([1, 2])).unwrap_err();
        assert!(err.to_string().contains("dictionary"), "{err}");
    }

    #[test]
    fn control_period_defaults_to_the_laser_period() {
        let p = SimNodeParams::default();
        assert!((p.control_period(Some(5.0)) - 0.2).abs() < 1e-15);
        assert!((p.control_period(Some(10.0)) - 0.1).abs() < 1e-15);
        assert_eq!(p.control_period(None), DEFAULT_CONTROL_PERIOD);
        assert_eq!(p.control_period(Some(0.0)), DEFAULT_CONTROL_PERIOD);
    }

    #[test]
    fn the_shipped_config_loads() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("config/sim.yaml");
        let (_, unknown) = SimNodeParams::from_yaml_file(&path).unwrap();
        assert!(unknown.is_empty(), "unknown keys in config/sim.yaml: {unknown:?}");
    }
}
