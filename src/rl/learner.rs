//! One learning step of (double) DQN on a sampled batch: TD targets from the
//! target network, the importance-weighted loss of Eq. 1 (or Huber), the
//! backward pass, global-norm clipping and Adam. Every buffer is allocated
//! when the learner is built.

use super::network::{clip_grad_norm, Adam, AdamConfig, NetworkShape, QNetwork, Workspace};
use super::replay::Batch;
use serde::{Deserialize, Serialize};

/// The per-sample loss on the TD error `delta = Q(s, a) - y`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LossKind {
    /// `0.5 * delta^2`, Eq. 1 of the paper.
    Squared,
    /// Huber with threshold `huber_delta` (PyTorch `HuberLoss`): quadratic
    /// inside, linear outside, so large TD errors give bounded gradients.
    Huber,
}

/// Settings of the learning step.
#[derive(Debug, Clone, PartialEq)]
pub struct LearnerConfig {
    pub gamma: f64,
    pub loss: LossKind,
    pub huber_delta: f64,
    pub double_dqn: bool,
    pub optimizer: AdamConfig,
}

/// Diagnostics of one learning step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LearnStats {
    /// Importance-weighted mean loss of the batch (before the update).
    pub loss: f32,
    /// Global gradient norm before clipping.
    pub grad_norm: f64,
    /// Mean Q(s, a) of the batch.
    pub mean_q: f32,
}

/// Online and target networks with their optimizer and scratch buffers.
#[derive(Debug, Clone)]
pub struct Learner {
    cfg: LearnerConfig,
    pub(crate) online: QNetwork,
    pub(crate) target: QNetwork,
    pub(crate) adam: Adam,
    ws: Workspace,
    ws_next: Workspace,
    /// Online network on s' (double DQN only).
    ws_next_online: Option<Workspace>,
    grads: Vec<f32>,
    /// `gamma^h` for horizons `h` = 0..=255 (n-step transitions bootstrap
    /// with `gamma^horizon`; entry 1 is exactly `gamma as f32`).
    discounts: Vec<f32>,
    targets: Vec<f32>,
    /// |TD error| of the last batch, for the priority update.
    td_abs: Vec<f32>,
}

/// Index of the first largest value (the greedy action; ties go to the
/// lower index).
pub(crate) fn argmax(q: &[f32]) -> usize {
    let mut best = 0;
    for (i, &v) in q.iter().enumerate() {
        if v > q[best] {
            best = i;
        }
    }
    best
}

/// The action whose cumulative Boltzmann weight `exp((q - max q) / t)`
/// first exceeds `u` (in `[0, 1)`) of the total: a draw from the softmax of
/// `q / t`, stable for any `q` (the largest weight is 1).
pub(crate) fn boltzmann_pick(q: &[f32], t: f64, u: f64) -> usize {
    let top = q[argmax(q)] as f64;
    let weight = |v: f32| ((v as f64 - top) / t).exp();
    let total: f64 = q.iter().map(|&v| weight(v)).sum();
    let mut acc = 0.0;
    for (i, &v) in q.iter().enumerate() {
        acc += weight(v);
        if u * total < acc {
            return i;
        }
    }
    argmax(q)
}

impl Learner {
    /// A learner whose target starts as a copy of `online`.
    pub fn new(cfg: LearnerConfig, online: QNetwork, batch_size: usize) -> Self {
        let shape = *online.shape();
        let n = shape.param_count();
        Self {
            target: online.clone(),
            adam: Adam::new(cfg.optimizer.clone(), n),
            ws: Workspace::new(&shape, batch_size),
            ws_next: Workspace::new(&shape, batch_size),
            ws_next_online: cfg.double_dqn.then(|| Workspace::new(&shape, batch_size)),
            grads: vec![0.0; n],
            discounts: (0..=u8::MAX as i32).map(|h| cfg.gamma.powi(h) as f32).collect(),
            targets: vec![0.0; batch_size],
            td_abs: vec![0.0; batch_size],
            online,
            cfg,
        }
    }

    /// Turns double DQN's targets on or off (`agent.after_convergence.double_dqn`).
    pub fn set_double_dqn(&mut self, on: bool) {
        self.cfg.double_dqn = on;
        if on != self.ws_next_online.is_some() {
            let shape = *self.online.shape();
            self.ws_next_online = on.then(|| Workspace::new(&shape, self.targets.len()));
        }
    }

    /// Whether the targets are double DQN's.
    pub fn double_dqn(&self) -> bool {
        self.ws_next_online.is_some()
    }

    /// The network shape.
    pub fn shape(&self) -> &NetworkShape {
        self.online.shape()
    }

    /// The online network.
    pub fn online(&self) -> &QNetwork {
        &self.online
    }

    /// The target network.
    pub fn target(&self) -> &QNetwork {
        &self.target
    }

    /// |TD errors| of the last batch.
    pub fn td_abs(&self) -> &[f32] {
        &self.td_abs
    }

    /// Gradient of the last [`Self::compute_gradient`].
    pub fn gradient(&self) -> &[f32] {
        &self.grads
    }

    /// Copies the online parameters into the target network.
    pub fn sync_target(&mut self) {
        self.target.copy_from(&self.online);
    }

    /// Polyak averaging: `target <- tau * online + (1 - tau) * target`.
    pub fn soft_update_target(&mut self, tau: f32) {
        self.target.blend_towards(&self.online, tau);
    }

    /// TD targets `y = r + gamma^h (1 - terminal) Q_target(s', a*)` (`h` the
    /// transition's horizon, 1 without n-step returns), with
    /// `a* = argmax Q_target(s')` or, for double DQN, `argmax Q_online(s')`.
    fn compute_targets(&mut self, b: &Batch) {
        let m = b.size();
        let a = self.shape().actions;
        self.target.forward(&b.next_states, m, &mut self.ws_next);
        if let Some(wso) = self.ws_next_online.as_mut() {
            self.online.forward(&b.next_states, m, wso);
        }
        for i in 0..m {
            let qt = &self.ws_next.q[i * a..(i + 1) * a];
            let next = match &self.ws_next_online {
                Some(wso) => qt[argmax(&wso.q[i * a..(i + 1) * a])],
                None => qt[argmax(qt)],
            };
            let gamma = self.discounts[b.horizons[i] as usize];
            self.targets[i] = b.rewards[i] + gamma * (1.0 - b.terminals[i]) * next;
        }
    }

    /// Loss of the batch and its gradient (into [`Self::gradient`]) without
    /// updating anything; also fills [`Self::td_abs`]. Returns (loss, mean Q).
    pub fn compute_gradient(&mut self, b: &Batch) -> (f32, f32) {
        let m = b.size();
        let a = self.shape().actions;
        self.compute_targets(b);
        self.online.forward(&b.states, m, &mut self.ws);
        self.ws.dq[..m * a].fill(0.0);
        let inv_m = 1.0 / m as f32;
        let kappa = self.cfg.huber_delta as f32;
        let mut loss = 0.0f32;
        let mut q_sum = 0.0f32;
        for i in 0..m {
            let act = b.actions[i];
            let q = self.ws.q[i * a + act];
            let delta = q - self.targets[i];
            let w = b.weights[i];
            let (l, g) = match self.cfg.loss {
                LossKind::Squared => (0.5 * delta * delta, delta),
                LossKind::Huber => {
                    if delta.abs() <= kappa {
                        (0.5 * delta * delta, delta)
                    } else {
                        (kappa * (delta.abs() - 0.5 * kappa), kappa * delta.signum())
                    }
                }
            };
            loss += w * l;
            q_sum += q;
            self.ws.dq[i * a + act] = w * g * inv_m;
            self.td_abs[i] = delta.abs();
        }
        self.online.backward(&b.states, m, &mut self.ws, &mut self.grads);
        (loss * inv_m, q_sum * inv_m)
    }

    /// One optimisation step on the batch.
    pub fn step(&mut self, b: &Batch) -> LearnStats {
        let (loss, mean_q) = self.compute_gradient(b);
        let grad_norm = match self.cfg.optimizer.max_grad_norm {
            Some(max) => clip_grad_norm(&mut self.grads, max),
            None => self.grads.iter().map(|&g| (g as f64).powi(2)).sum::<f64>().sqrt(),
        };
        self.adam.step(self.online.params_mut(), &self.grads);
        LearnStats {
            loss,
            grad_norm,
            mean_q,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::network::{Aggregation, Head};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Independent f64 forward pass of one state (straightforward loops).
    fn q_ref(shape: &NetworkShape, p: &[f64], x: &[f64]) -> Vec<f64> {
        let t = shape.tensors();
        let get = |name: &str| {
            let s = t.iter().find(|s| s.name == name).unwrap();
            &p[s.offset..s.offset + s.len()]
        };
        let linear = |w: &[f64], b: &[f64], x: &[f64], relu: bool| -> Vec<f64> {
            b.iter()
                .enumerate()
                .map(|(o, &bo)| {
                    let z: f64 = bo + x.iter().enumerate().map(|(i, xi)| w[o * x.len() + i] * xi).sum::<f64>();
                    if relu { z.max(0.0) } else { z }
                })
                .collect()
        };
        let h1 = linear(get("fc1.weight"), get("fc1.bias"), x, true);
        let h2 = linear(get("fc2.weight"), get("fc2.bias"), &h1, true);
        match shape.head {
            Head::Plain => linear(get("out.weight"), get("out.bias"), &h2, false),
            Head::Dueling(agg) => {
                let v = linear(get("value.weight"), get("value.bias"), &h2, false)[0];
                let adv = linear(get("advantage.weight"), get("advantage.bias"), &h2, false);
                let mean = adv.iter().sum::<f64>() / adv.len() as f64;
                adv.iter()
                    .map(|a| match agg {
                        Aggregation::Mean => v + a - mean,
                        Aggregation::Sum => v + a,
                    })
                    .collect()
            }
        }
    }

    fn loss_ref(shape: &NetworkShape, p: &[f64], b: &Batch, y: &[f64], loss: LossKind, kappa: f64) -> f64 {
        let d = shape.input;
        let m = b.size();
        (0..m)
            .map(|i| {
                let x: Vec<f64> = b.states[i * d..(i + 1) * d].iter().map(|&v| v as f64).collect();
                let delta = q_ref(shape, p, &x)[b.actions[i]] - y[i];
                let l = match loss {
                    LossKind::Squared => 0.5 * delta * delta,
                    LossKind::Huber if delta.abs() <= kappa => 0.5 * delta * delta,
                    LossKind::Huber => kappa * (delta.abs() - 0.5 * kappa),
                };
                b.weights[i] as f64 * l
            })
            .sum::<f64>()
            / m as f64
    }

    fn random_batch(rng: &mut ChaCha8Rng, m: usize, d: usize, actions: usize) -> Batch {
        let mut b = Batch::new(m, d);
        for v in b.states.iter_mut().chain(b.next_states.iter_mut()) {
            *v = rng.gen_range(-1.0..1.0);
        }
        for i in 0..m {
            b.actions[i] = rng.gen_range(0..actions);
            b.rewards[i] = rng.gen_range(-2.0..2.0);
            b.terminals[i] = (i % 3 == 0) as u8 as f32;
            b.weights[i] = rng.gen_range(0.2..1.0);
        }
        b
    }

    #[test]
    fn boltzmann_picks_follow_the_softmax_and_its_limits() {
        let q = [0.0f32, 1.0, -50.0, 1.0, 0.5];
        // Cold: the two best actions share the draws; warm: the draws' quantiles.
        for (u, a) in [(0.0, 1), (0.49, 1), (0.51, 3), (0.999, 3)] {
            assert_eq!(boltzmann_pick(&q, 1e-4, u), a);
        }
        let w: Vec<f64> = q.iter().map(|&v| (v as f64 - 1.0).exp()).collect();
        let total: f64 = w.iter().sum();
        let mut edge = 0.0;
        for (i, wi) in w.iter().enumerate().filter(|(i, _)| *i != 2) {
            assert_eq!(boltzmann_pick(&q, 1.0, (edge + 1e-9) / total), i, "just above the lower edge");
            edge += wi;
            if i == 1 {
                edge += w[2];
            }
            assert_eq!(boltzmann_pick(&q, 1.0, (edge - 1e-9) / total), i, "just below the upper edge");
        }
        // Action 2 is 51 units worse: its weight e^-51 is never drawn in practice.
        assert!((0..1000).all(|k| boltzmann_pick(&q, 1.0, k as f64 / 1000.0) != 2));
        // Large values do not overflow.
        assert_eq!(boltzmann_pick(&[1e30, 0.0], 1e-3, 0.5), 0);
    }

    /// The analytic gradient agrees with central finite differences of the
    /// independent f64 loss, for every parameter tensor of both heads (and
    /// both aggregations) and both losses.
    #[test]
    fn gradient_matches_finite_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(2024);
        for head in [Head::Plain, Head::Dueling(Aggregation::Mean), Head::Dueling(Aggregation::Sum)] {
            for loss in [LossKind::Squared, LossKind::Huber] {
                let shape = NetworkShape { input: 3, hidden1: 6, hidden2: 5, actions: 4, head };
                let online = QNetwork::new(shape, &mut rng);
                let cfg = LearnerConfig {
                    gamma: 0.9,
                    loss,
                    huber_delta: 0.5,
                    double_dqn: false,
                    optimizer: AdamConfig::default(),
                };
                let m = 8;
                let mut learner = Learner::new(cfg, online, m);
                // A target network different from the online one.
                learner.target = QNetwork::new(shape, &mut rng);
                let b = random_batch(&mut rng, m, shape.input, shape.actions);
                let (loss_val, _) = learner.compute_gradient(&b);
                let y: Vec<f64> = learner.targets.iter().map(|&v| v as f64).collect();
                let p0: Vec<f64> = learner.online.params().iter().map(|&v| v as f64).collect();
                let l0 = loss_ref(&shape, &p0, &b, &y, loss, 0.5);
                assert!((loss_val as f64 - l0).abs() < 1e-5 * (1.0 + l0), "{head:?} {loss:?}: loss {loss_val} vs {l0}");
                if loss == LossKind::Huber {
                    // Both regimes of the Huber loss are exercised.
                    assert!(learner.td_abs.iter().any(|&d| d < 0.5) && learner.td_abs.iter().any(|&d| d > 0.5));
                }
                for t in shape.tensors() {
                    for j in t.offset..t.offset + t.len() {
                        let h = 1e-6;
                        let mut p = p0.clone();
                        p[j] += h;
                        let lp = loss_ref(&shape, &p, &b, &y, loss, 0.5);
                        p[j] -= 2.0 * h;
                        let lm = loss_ref(&shape, &p, &b, &y, loss, 0.5);
                        let fd = (lp - lm) / (2.0 * h);
                        let an = learner.gradient()[j] as f64;
                        assert!(
                            (an - fd).abs() <= 1e-4 + 1e-3 * fd.abs(),
                            "{head:?} {loss:?} {}[{}]: analytic {an} vs fd {fd}",
                            t.name,
                            j - t.offset
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn targets_plain_and_double() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let shape = NetworkShape { input: 2, hidden1: 4, hidden2: 4, actions: 3, head: Head::Plain };
        let cfg = |double| LearnerConfig {
            gamma: 0.5,
            loss: LossKind::Squared,
            huber_delta: 1.0,
            double_dqn: double,
            optimizer: AdamConfig::default(),
        };
        let online = QNetwork::new(shape, &mut rng);
        let target = QNetwork::new(shape, &mut rng);
        let mut b = random_batch(&mut rng, 6, 2, 3);
        // n-step transitions bootstrap with gamma^horizon.
        b.horizons.copy_from_slice(&[1, 2, 3, 1, 4, 2]);
        for double in [false, true] {
            let mut l = Learner::new(cfg(double), online.clone(), 6);
            l.target = target.clone();
            l.compute_targets(&b);
            for i in 0..6 {
                let x = [b.next_states[2 * i] as f64, b.next_states[2 * i + 1] as f64];
                let pt: Vec<f64> = target.params().iter().map(|&v| v as f64).collect();
                let po: Vec<f64> = online.params().iter().map(|&v| v as f64).collect();
                let qt = q_ref(&shape, &pt, &x);
                let qo = q_ref(&shape, &po, &x);
                let pick = if double {
                    argmax(&qo.iter().map(|&v| v as f32).collect::<Vec<_>>())
                } else {
                    argmax(&qt.iter().map(|&v| v as f32).collect::<Vec<_>>())
                };
                let discount = 0.5f64.powi(b.horizons[i] as i32);
                let expect = b.rewards[i] as f64 + discount * (1.0 - b.terminals[i] as f64) * qt[pick];
                assert!((l.targets[i] as f64 - expect).abs() < 1e-5, "double {double}, row {i}");
            }
        }
        // Switched on or off later (agent.after_convergence.double_dqn), a
        // learner's targets are those of one built that way.
        let wide = NetworkShape { input: 2, hidden1: 16, hidden2: 16, actions: 5, head: Head::Plain };
        let (online, target) = (QNetwork::new(wide, &mut rng), QNetwork::new(wide, &mut rng));
        let b = random_batch(&mut rng, 64, 2, 5);
        let targets = |mut l: Learner| {
            l.target = target.clone();
            l.compute_targets(&b);
            l.targets
        };
        let (plain, double) = (targets(Learner::new(cfg(false), online.clone(), 64)), targets(Learner::new(cfg(true), online.clone(), 64)));
        assert_ne!(plain, double, "this batch tells the two targets apart");
        let mut on = Learner::new(cfg(false), online.clone(), 64);
        on.set_double_dqn(true);
        assert!(on.double_dqn());
        assert_eq!(targets(on), double);
        let mut off = Learner::new(cfg(true), online.clone(), 64);
        off.set_double_dqn(false);
        assert!(!off.double_dqn());
        assert_eq!(targets(off), plain);
    }

    #[test]
    fn step_reduces_loss_on_fixed_batch() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let shape = NetworkShape { input: 4, hidden1: 16, hidden2: 16, actions: 3, head: Head::Dueling(Aggregation::Mean) };
        let cfg = LearnerConfig {
            gamma: 0.0,
            loss: LossKind::Squared,
            huber_delta: 1.0,
            double_dqn: false,
            optimizer: AdamConfig { learning_rate: 1e-2, ..Default::default() },
        };
        let mut l = Learner::new(cfg, QNetwork::new(shape, &mut rng), 16);
        let b = random_batch(&mut rng, 16, 4, 3);
        let first = l.step(&b).loss;
        let mut last = first;
        for _ in 0..300 {
            last = l.step(&b).loss;
        }
        assert!(last < 0.05 * first, "loss {first} -> {last}");
        assert_eq!(l.adam.t, 301);
    }
}
