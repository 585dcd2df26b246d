//! Checkpoints and model files in safetensors (loadable with PyTorch's
//! `safetensors.torch.load_file`).
//!
//! A **checkpoint** (`Trainer::save_checkpoint`) is one `.safetensors` file
//! holding every tensor needed to continue training bit-identically:
//!
//! | tensor | dtype | shape |
//! |---|---|---|
//! | `online.fc1.weight`, `online.fc1.bias`, `online.fc2.*`, `online.value.*`, `online.advantage.*` (dueling) or `online.out.*` (plain) | F32 | PyTorch `nn.Linear` |
//! | `target.*` | F32 | same |
//! | `average.*` (with `agent.act_average` or `agent.eval_average` only) | F32 | same: the moving average of the online network |
//! | `adam.exp_avg.*`, `adam.exp_avg_sq.*` | F32 | same (PyTorch's state names) |
//! | `best.*` (once a greedy run reached the goal) | F32 | same: the network of `Trainer::best` |
//! | `replay.states`, `replay.next_states` | F32 | `[capacity, state_dim]` |
//! | `replay.actions`, `replay.terminals` | U8 | `[capacity]` |
//! | `replay.rewards` | F32 | `[capacity]` |
//! | `replay.horizons` | U8 | `[capacity]` (steps to the bootstrap state; absent in files before n-step returns: all 1) |
//! | `replay.priorities` (prioritized only) | F64 | `[capacity]` (SumTree leaves, `p^alpha`) |
//! | `replay.priority_set` (prioritized only) | U8 | `[capacity]` |
//!
//! and, in the safetensors `__metadata__`: `format`
//! (`pro_dueling.checkpoint.v1`), `config` (the resolved configuration as
//! YAML) and `state` (YAML: counters, Adam step, RNG seed/stream/word
//! position, replay position, task, episode records, greedy runs and the
//! best of them). The header's keys are written sorted, so the same state
//! gives the same bytes. YAML because its float
//! parsing round-trips exactly (serde_json's default parser may be one ULP
//! off). The same content is written beside it as `<name>.json` for people
//! to read; the copy inside the safetensors file is the one that is loaded,
//! so the two files never need to be renamed together.
//!
//! A **model** file (`Trainer::save_model`) holds `online.*` only, with the
//! `format` `pro_dueling.model.v1`, `config` and `shape` metadata; load it
//! with [`super::Policy::load`].
//!
//! Every file is written to `<name>.tmp`, synced, then renamed over the old
//! one, so a crash leaves either the old or the new file, never a torn one.

use super::agent::{Agent, Counters};
use super::config::RlConfig;
use super::network::{NetworkShape, QNetwork};
use super::replay::Replay;
use super::task::Task;
use super::record::{EpisodeRecord, EvalPoint};
use super::RlError;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use safetensors::tensor::{Dtype, SafeTensors, TensorView};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// `format` metadata of a checkpoint.
pub const CHECKPOINT_FORMAT: &str = "pro_dueling.checkpoint.v1";
/// `format` metadata of a model file.
pub const MODEL_FORMAT: &str = "pro_dueling.model.v1";

#[derive(Debug, Clone, Serialize, Deserialize)]
struct RngState {
    /// 32-byte ChaCha seed, hex.
    seed: String,
    stream: u64,
    /// Word position (u128) in decimal: JSON numbers cannot hold it.
    word_pos: String,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct ReplayMeta {
    prioritized: bool,
    capacity: usize,
    dim: usize,
    len: usize,
    head: usize,
    /// `f64::to_bits` of the running maximum priority (exact).
    max_priority_bits: u64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct CheckpointState {
    algorithm: String,
    shape: NetworkShape,
    counters: Counters,
    /// Informational: recomputed from the counters on load.
    epsilon: f64,
    adam_step: u64,
    rng: RngState,
    replay: ReplayMeta,
    task: Task,
    records: Vec<EpisodeRecord>,
    /// Greedy runs during training (absent in checkpoints of older versions).
    #[serde(default)]
    evals: Vec<EvalPoint>,
    /// The best of them; its network is the `best.*` tensors.
    #[serde(default)]
    best: Option<EvalPoint>,
}

fn ck_err(path: &Path, reason: impl Into<String>) -> RlError {
    RlError::Checkpoint {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> RlError + '_ {
    move |source| RlError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `bytes` to `path` via `<path>.tmp`, fsync and rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RlError> {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(io_err(&parent))?;
    let mut name = path
        .file_name()
        .ok_or_else(|| ck_err(path, "not a file path"))?
        .to_os_string();
    name.push(".tmp");
    let tmp = parent.join(name);
    {
        let mut f = std::fs::File::create(&tmp).map_err(io_err(&tmp))?;
        f.write_all(bytes).map_err(io_err(&tmp))?;
        f.sync_all().map_err(io_err(&tmp))?;
    }
    std::fs::rename(&tmp, path).map_err(io_err(path))?;
    // Make the rename itself durable; not every filesystem allows syncing a
    // directory, and the data is already safe in either name, so ignore errors.
    if let Ok(d) = std::fs::File::open(&parent) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// Tensors being collected for one file.
#[derive(Default)]
struct TensorSet {
    entries: Vec<(String, Dtype, Vec<usize>, Vec<u8>)>,
}

impl TensorSet {
    fn f32(&mut self, name: String, shape: Vec<usize>, data: &[f32]) {
        let bytes = data.iter().flat_map(|v| v.to_le_bytes()).collect();
        self.entries.push((name, Dtype::F32, shape, bytes));
    }
    fn f64(&mut self, name: String, shape: Vec<usize>, data: &[f64]) {
        let bytes = data.iter().flat_map(|v| v.to_le_bytes()).collect();
        self.entries.push((name, Dtype::F64, shape, bytes));
    }
    fn u8(&mut self, name: String, shape: Vec<usize>, data: Vec<u8>) {
        self.entries.push((name, Dtype::U8, shape, data));
    }
    fn network(&mut self, prefix: &str, shape: &NetworkShape, flat: &[f32]) {
        for t in shape.tensors() {
            self.f32(format!("{prefix}.{}", t.name), t.shape.clone(), &flat[t.offset..t.offset + t.len()]);
        }
    }
    fn serialize(&self, meta: HashMap<String, String>, path: &Path) -> Result<Vec<u8>, RlError> {
        let views = self
            .entries
            .iter()
            .map(|(n, d, s, b)| {
                TensorView::new(*d, s.clone(), b)
                    .map(|v| (n.clone(), v))
                    .map_err(|e| ck_err(path, format!("tensor {n}: {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let bytes = safetensors::serialize(views, Some(meta)).map_err(|e| ck_err(path, e.to_string()))?;
        canonical_header(bytes).map_err(|e| ck_err(path, e))
    }
}

/// Rewrites a safetensors file's JSON header with its keys (and the keys of
/// `__metadata__`) in sorted order. `safetensors::serialize` takes the
/// metadata as a `HashMap`, whose iteration order changes from one process
/// to the next; sorted keys make the same training state give the same bytes.
/// The tensor data and its offsets are untouched (readers locate tensors by
/// their offsets, not by the order of the header's keys).
fn canonical_header(bytes: Vec<u8>) -> Result<Vec<u8>, String> {
    use std::collections::BTreeMap;
    let n = bytes
        .get(..8)
        .map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")) as usize)
        .ok_or("file shorter than its header length")?;
    let header = bytes.get(8..8 + n).ok_or("header longer than the file")?;
    let mut top: BTreeMap<String, serde_json::Value> =
        serde_json::from_slice(header).map_err(|e| format!("header: {e}"))?;
    let meta: Option<BTreeMap<String, String>> = top
        .remove("__metadata__")
        .map(serde_json::from_value)
        .transpose()
        .map_err(|e| format!("header __metadata__: {e}"))?;
    let mut out = String::from("{");
    let mut first = true;
    let mut entry = |k: &str, v: String| {
        if !std::mem::take(&mut first) {
            out.push(',');
        }
        out.push_str(&serde_json::Value::from(k).to_string());
        out.push(':');
        out.push_str(&v);
    };
    if let Some(m) = meta {
        entry("__metadata__", serde_json::to_string(&m).map_err(|e| e.to_string())?);
    }
    for (k, v) in &top {
        entry(k, v.to_string());
    }
    out.push('}');
    let mut header = out.into_bytes();
    // safetensors aligns the data to 8 bytes by padding the header with spaces.
    header.resize(header.len().next_multiple_of(8), b' ');
    let mut file = Vec::with_capacity(8 + header.len() + bytes.len() - 8 - n);
    file.extend((header.len() as u64).to_le_bytes());
    file.extend(&header);
    file.extend(&bytes[8 + n..]);
    Ok(file)
}

/// A parsed safetensors file with typed accessors that name what is wrong.
struct Loaded<'a> {
    path: &'a Path,
    st: SafeTensors<'a>,
    meta: HashMap<String, String>,
}

impl<'a> Loaded<'a> {
    fn parse(path: &'a Path, bytes: &'a [u8]) -> Result<Self, RlError> {
        let (_, metadata) =
            SafeTensors::read_metadata(bytes).map_err(|e| ck_err(path, format!("not a safetensors file: {e}")))?;
        let meta = metadata.metadata().clone().unwrap_or_default();
        let st = SafeTensors::deserialize(bytes).map_err(|e| ck_err(path, format!("not a safetensors file: {e}")))?;
        Ok(Self { path, st, meta })
    }

    fn meta(&self, key: &str) -> Result<&str, RlError> {
        self.meta
            .get(key)
            .map(String::as_str)
            .ok_or_else(|| ck_err(self.path, format!("metadata key `{key}` missing")))
    }

    fn raw(&self, name: &str, dtype: Dtype, shape: &[usize]) -> Result<&'a [u8], RlError> {
        let t = self
            .st
            .tensor(name)
            .map_err(|_| ck_err(self.path, format!("tensor `{name}` missing")))?;
        if t.dtype() != dtype || t.shape() != shape {
            return Err(ck_err(
                self.path,
                format!(
                    "tensor `{name}` is {:?} {:?}, expected {:?} {:?}",
                    t.dtype(),
                    t.shape(),
                    dtype,
                    shape
                ),
            ));
        }
        Ok(t.data())
    }

    fn has(&self, name: &str) -> bool {
        self.st.tensor(name).is_ok()
    }

    /// Reads an F32 tensor; every value must be finite (no file we write
    /// holds NaN or inf, and a network with one gives NaN Q-values).
    fn f32_into(&self, name: &str, shape: &[usize], out: &mut [f32]) -> Result<(), RlError> {
        let data = self.raw(name, Dtype::F32, shape)?;
        for (o, c) in out.iter_mut().zip(data.chunks_exact(4)) {
            *o = f32::from_le_bytes([c[0], c[1], c[2], c[3]]);
        }
        self.all_finite(name, out.iter().map(|&v| f64::from(v)))
    }

    /// Reads an F64 tensor; every value must be finite.
    fn f64_vec(&self, name: &str, shape: &[usize]) -> Result<Vec<f64>, RlError> {
        let data = self.raw(name, Dtype::F64, shape)?;
        let v: Vec<f64> = data
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect();
        self.all_finite(name, v.iter().copied())?;
        Ok(v)
    }

    fn all_finite(&self, name: &str, values: impl Iterator<Item = f64>) -> Result<(), RlError> {
        let mut bad = values.enumerate().filter(|(_, v)| !v.is_finite());
        match bad.next() {
            None => Ok(()),
            Some((i, v)) => Err(ck_err(
                self.path,
                format!("tensor `{name}` holds non-finite values ({v} at index {i}, {} in all)", 1 + bad.count()),
            )),
        }
    }

    fn u8_into(&self, name: &str, shape: &[usize], out: &mut [u8]) -> Result<(), RlError> {
        out.copy_from_slice(self.raw(name, Dtype::U8, shape)?);
        Ok(())
    }

    fn network(&self, prefix: &str, shape: &NetworkShape, flat: &mut [f32]) -> Result<(), RlError> {
        for t in shape.tensors() {
            self.f32_into(&format!("{prefix}.{}", t.name), &t.shape, &mut flat[t.offset..t.offset + t.len()])?;
        }
        Ok(())
    }

    fn config(&self) -> Result<RlConfig, RlError> {
        let yaml = self.meta("config")?;
        RlConfig::from_yaml_str(yaml, self.path)
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn unhex(s: &str, path: &Path) -> Result<[u8; 32], RlError> {
    let mut out = [0u8; 32];
    if s.len() != 64 || !s.is_ascii() {
        return Err(ck_err(path, "rng seed is not 64 hex digits"));
    }
    for (i, o) in out.iter_mut().enumerate() {
        *o = u8::from_str_radix(&s[2 * i..2 * i + 2], 16)
            .map_err(|_| ck_err(path, "rng seed is not 64 hex digits"))?;
    }
    Ok(out)
}

fn read_file(path: &Path) -> Result<Vec<u8>, RlError> {
    crate::input_file::read(path, crate::input_file::Kind::Checkpoint).map_err(io_err(path))
}

/// What a training checkpoint holds, borrowed from the trainer that saves it.
pub(crate) struct Saved<'a> {
    pub cfg: &'a RlConfig,
    pub task: &'a Task,
    pub agent: &'a Agent,
    pub records: &'a [EpisodeRecord],
    pub evals: &'a [EvalPoint],
    /// The best greedy evaluation and its evaluated network's parameters.
    pub best: Option<&'a (EvalPoint, Vec<f32>)>,
}

/// What a training checkpoint gives back, for `Trainer::resume`.
pub(crate) struct Restored {
    pub cfg: RlConfig,
    pub task: Task,
    pub agent: Agent,
    pub records: Vec<EpisodeRecord>,
    pub evals: Vec<EvalPoint>,
    pub best: Option<(EvalPoint, Vec<f32>)>,
}

/// Writes a full training checkpoint (see the module docs).
pub(crate) fn save_trainer(tr: &Saved<'_>, path: &Path) -> Result<(), RlError> {
    let agent = &tr.agent;
    let shape = *agent.shape();
    let mut ts = TensorSet::default();
    ts.network("online", &shape, agent.learner.online.params());
    ts.network("target", &shape, agent.learner.target.params());
    if let Some(avg) = &agent.average {
        ts.network("average", &shape, avg.params());
    }
    ts.network("adam.exp_avg", &shape, &agent.learner.adam.m);
    ts.network("adam.exp_avg_sq", &shape, &agent.learner.adam.v);
    if let Some((_, params)) = tr.best {
        ts.network("best", &shape, params);
    }
    let store = agent.replay.store();
    let (cap, dim) = (store.capacity(), store.dim());
    ts.f32("replay.states".into(), vec![cap, dim], &store.states);
    ts.f32("replay.next_states".into(), vec![cap, dim], &store.next_states);
    ts.u8("replay.actions".into(), vec![cap], store.actions.clone());
    ts.f32("replay.rewards".into(), vec![cap], &store.rewards);
    ts.u8("replay.terminals".into(), vec![cap], store.terminals.clone());
    ts.u8("replay.horizons".into(), vec![cap], store.horizons.clone());
    let max_priority = match &agent.replay {
        Replay::Prioritized(p) => {
            ts.f64("replay.priorities".into(), vec![cap], p.tree.leaves());
            let set = (0..cap).map(|i| p.tree.leaf_is_set(i) as u8).collect();
            ts.u8("replay.priority_set".into(), vec![cap], set);
            p.max_priority
        }
        Replay::Uniform(_) => 1.0,
    };
    let state = CheckpointState {
        algorithm: agent.config().algorithm.as_str().to_string(),
        shape,
        counters: agent.counters(),
        epsilon: agent.epsilon(),
        adam_step: agent.learner.adam.t,
        rng: RngState {
            seed: hex(&agent.rng.get_seed()),
            stream: agent.rng.get_stream(),
            word_pos: agent.rng.get_word_pos().to_string(),
        },
        replay: ReplayMeta {
            prioritized: matches!(agent.replay, Replay::Prioritized(_)),
            capacity: cap,
            dim,
            len: store.len(),
            head: store.head(),
            max_priority_bits: max_priority.to_bits(),
        },
        task: *tr.task,
        records: tr.records.to_vec(),
        evals: tr.evals.to_vec(),
        best: tr.best.map(|(p, _)| p.clone()),
    };
    // YAML, not JSON: serde_json's default float parser can be one ULP off,
    // and the records must survive a resume exactly.
    let state_yaml = serde_yaml_ng::to_string(&state).map_err(|e| ck_err(path, e.to_string()))?;
    let config_yaml = tr.cfg.to_yaml()?;
    let meta = HashMap::from([
        ("format".to_string(), CHECKPOINT_FORMAT.to_string()),
        ("config".to_string(), config_yaml),
        ("state".to_string(), state_yaml),
    ]);
    let bytes = ts.serialize(meta, path)?;
    write_atomic(path, &bytes)?;
    let sidecar = serde_json::json!({
        "format": CHECKPOINT_FORMAT,
        "tensors": path.file_name().map(|n| n.to_string_lossy().into_owned()),
        "config": tr.cfg,
        "state": state,
    });
    let text = serde_json::to_string_pretty(&sidecar).map_err(|e| ck_err(path, e.to_string()))?;
    write_atomic(&path.with_extension("json"), text.as_bytes())
}

/// Loads a checkpoint written by [`save_trainer`].
pub(crate) fn load_trainer(path: &Path) -> Result<Restored, RlError> {
    let bytes = read_file(path)?;
    let f = Loaded::parse(path, &bytes)?;
    let format = f.meta("format")?;
    if format != CHECKPOINT_FORMAT {
        return Err(ck_err(path, format!("format `{format}`, expected `{CHECKPOINT_FORMAT}`")));
    }
    let cfg = f.config()?;
    let state: CheckpointState =
        serde_yaml_ng::from_str(f.meta("state")?)
            .map_err(|e| ck_err(path, format!("state: {}", crate::input_file::parse_error(&e.to_string()))))?;
    let shape = cfg.agent.shape(cfg.state.dim(), cfg.actions.len());
    if shape != state.shape {
        return Err(ck_err(path, format!("network shape {:?} does not match the config's {shape:?}", state.shape)));
    }
    let mut online = vec![0.0f32; shape.param_count()];
    f.network("online", &shape, &mut online)?;
    let online = QNetwork::from_params(shape, online).ok_or_else(|| ck_err(path, "online parameter count"))?;
    let mut rng = ChaCha8Rng::from_seed(unhex(&state.rng.seed, path)?);
    rng.set_stream(state.rng.stream);
    let word_pos: u128 = state
        .rng
        .word_pos
        .parse()
        .map_err(|_| ck_err(path, format!("rng word_pos `{}` is not a number", state.rng.word_pos)))?;
    rng.set_word_pos(word_pos);
    let mut agent = Agent::assemble(cfg.agent.clone(), online, rng)?;
    f.network("target", &shape, agent.learner.target.params_mut())?;
    if let Some(avg) = agent.average.as_mut() {
        f.network("average", &shape, avg.params_mut())?;
    }
    f.network("adam.exp_avg", &shape, &mut agent.learner.adam.m)?;
    f.network("adam.exp_avg_sq", &shape, &mut agent.learner.adam.v)?;
    agent.learner.adam.t = state.adam_step;
    agent.counters = state.counters;

    let meta = &state.replay;
    let prioritized = matches!(agent.replay, Replay::Prioritized(_));
    let store = agent.replay.store();
    if meta.prioritized != prioritized || meta.capacity != store.capacity() || meta.dim != store.dim() {
        return Err(ck_err(
            path,
            format!(
                "replay (prioritized {}, capacity {}, dim {}) does not match the config (prioritized {prioritized}, capacity {}, dim {})",
                meta.prioritized,
                meta.capacity,
                meta.dim,
                store.capacity(),
                store.dim()
            ),
        ));
    }
    let (cap, dim) = (meta.capacity, meta.dim);
    let agent_actions = cfg.actions.len();
    let n_step = cfg.agent.max_n_step();
    {
        let store = agent.replay.store_mut();
        f.f32_into("replay.states", &[cap, dim], &mut store.states)?;
        f.f32_into("replay.next_states", &[cap, dim], &mut store.next_states)?;
        f.u8_into("replay.actions", &[cap], &mut store.actions)?;
        f.f32_into("replay.rewards", &[cap], &mut store.rewards)?;
        f.u8_into("replay.terminals", &[cap], &mut store.terminals)?;
        let actions = agent_actions;
        if let Some(i) = store.actions.iter().position(|&a| usize::from(a) >= actions) {
            return Err(ck_err(f.path, format!("tensor `replay.actions` has {} at slot {i} (the config has {actions} actions)", store.actions[i])));
        }
        if let Some(i) = store.terminals.iter().position(|&t| t > 1) {
            return Err(ck_err(f.path, format!("tensor `replay.terminals` has {} at slot {i} (0 or 1)", store.terminals[i])));
        }
        if f.has("replay.horizons") {
            f.u8_into("replay.horizons", &[cap], &mut store.horizons)?;
            if let Some(i) = store.horizons.iter().position(|&h| h == 0 || usize::from(h) > n_step) {
                return Err(ck_err(
                    f.path,
                    format!("tensor `replay.horizons` has {} at slot {i} (1 to the config's largest n_step {n_step})", store.horizons[i]),
                ));
            }
        } else {
            store.horizons.fill(1);
        }
        store.set_position(meta.len, meta.head)?;
    }
    if let Replay::Prioritized(p) = &mut agent.replay {
        let leaves = f.f64_vec("replay.priorities", &[cap])?;
        let mut set = vec![0u8; cap];
        f.u8_into("replay.priority_set", &[cap], &mut set)?;
        let set: Vec<bool> = set.iter().map(|&s| s != 0).collect();
        if let Some(i) = leaves.iter().position(|&l| l < 0.0) {
            return Err(ck_err(f.path, format!("tensor `replay.priorities` is negative at slot {i}")));
        }
        p.tree.rebuild(&leaves, &set)?;
        p.max_priority = f64::from_bits(meta.max_priority_bits);
        if !(p.max_priority.is_finite() && p.max_priority > 0.0) {
            return Err(ck_err(f.path, format!("replay max_priority {} is not a positive number", p.max_priority)));
        }
    }
    if (state.records.len() as u64) != agent.counters.episodes {
        return Err(ck_err(
            path,
            format!(
                "{} episode records but the agent counted {} episodes",
                state.records.len(),
                agent.counters.episodes
            ),
        ));
    }
    let best = match state.best {
        Some(p) => {
            let mut params = vec![0.0f32; shape.param_count()];
            f.network("best", &shape, &mut params)?;
            Some((p, params))
        }
        None => None,
    };
    Ok(Restored { cfg, task: state.task, agent, records: state.records, evals: state.evals, best })
}

/// Writes a network (the evaluated one) with its configuration, as `online.*`
/// (see the module docs).
pub(crate) fn save_model(net: &QNetwork, cfg: &RlConfig, path: &Path) -> Result<(), RlError> {
    let shape = *net.shape();
    let mut ts = TensorSet::default();
    ts.network("online", &shape, net.params());
    let meta = HashMap::from([
        ("format".to_string(), MODEL_FORMAT.to_string()),
        ("config".to_string(), cfg.to_yaml()?),
        (
            "shape".to_string(),
            serde_json::to_string(&shape).map_err(|e| ck_err(path, e.to_string()))?,
        ),
    ]);
    let bytes = ts.serialize(meta, path)?;
    write_atomic(path, &bytes)
}

/// Reads the network and configuration from a model file or a checkpoint:
/// a checkpoint's evaluated network, its `average.*` with `agent.act_average`
/// or `agent.eval_average`.
pub(crate) fn load_network(path: &Path) -> Result<(QNetwork, RlConfig), RlError> {
    let bytes = read_file(path)?;
    let f = Loaded::parse(path, &bytes)?;
    let format = f.meta("format")?;
    if format != CHECKPOINT_FORMAT && format != MODEL_FORMAT {
        return Err(ck_err(path, format!("format `{format}` is neither a model nor a checkpoint")));
    }
    let cfg = f.config()?;
    let shape = cfg.agent.shape(cfg.state.dim(), cfg.actions.len());
    let mut params = vec![0.0f32; shape.param_count()];
    let evaluated = if format == CHECKPOINT_FORMAT && cfg.agent.average_tau().is_some() { "average" } else { "online" };
    f.network(evaluated, &shape, &mut params)?;
    let net = QNetwork::from_params(shape, params).ok_or_else(|| ck_err(path, "parameter count"))?;
    Ok((net, cfg))
}
