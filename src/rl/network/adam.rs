//! Adam (Kingma & Ba 2015) exactly as PyTorch's `torch.optim.Adam` computes it
//! (no weight decay, no AMSGrad), and global-norm gradient clipping as
//! `torch.nn.utils.clip_grad_norm_`.

use serde::{Deserialize, Serialize};

/// Optimizer settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AdamConfig {
    /// Learning rate (default: `1e-4`, Table II).
    pub learning_rate: f64,
    /// First-moment decay (default: `0.9`, PyTorch's default; the paper is silent).
    pub beta1: f64,
    /// Second-moment decay (default: `0.999`, PyTorch's default).
    pub beta2: f64,
    /// Denominator term (default: `1e-8`, PyTorch's default).
    pub eps: f64,
    /// Clip the global L2 norm of the gradient to this value before the step;
    /// `null` disables clipping (default: `10.0`, as in stable-baselines3's DQN).
    pub max_grad_norm: Option<f64>,
}

impl Default for AdamConfig {
    fn default() -> Self {
        Self {
            learning_rate: 1e-4,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            max_grad_norm: Some(10.0),
        }
    }
}

/// Adam state for one flat parameter vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Adam {
    cfg: AdamConfig,
    /// First moments (PyTorch `exp_avg`).
    pub m: Vec<f32>,
    /// Second moments (PyTorch `exp_avg_sq`).
    pub v: Vec<f32>,
    /// Number of steps taken (PyTorch `step`).
    pub t: u64,
}

impl Adam {
    /// Zero moments for `n` parameters.
    pub fn new(cfg: AdamConfig, n: usize) -> Self {
        Self {
            cfg,
            m: vec![0.0; n],
            v: vec![0.0; n],
            t: 0,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &AdamConfig {
        &self.cfg
    }

    /// Sets the learning rate of the next steps (moments and step count
    /// stay).
    pub fn set_learning_rate(&mut self, learning_rate: f64) {
        self.cfg.learning_rate = learning_rate;
    }

    /// One update of `params` with `grads`.
    pub fn step(&mut self, params: &mut [f32], grads: &[f32]) {
        self.t += 1;
        let (b1, b2) = (self.cfg.beta1, self.cfg.beta2);
        // Bias corrections in f64 as PyTorch computes them (Python floats).
        let bc1 = 1.0 - b1.powi(self.t.min(i32::MAX as u64) as i32);
        let bc2 = 1.0 - b2.powi(self.t.min(i32::MAX as u64) as i32);
        let step_size = (self.cfg.learning_rate / bc1) as f32;
        let bc2_sqrt = bc2.sqrt() as f32;
        let eps = self.cfg.eps as f32;
        let (one_m_b1, b2f, one_m_b2) = ((1.0 - b1) as f32, b2 as f32, (1.0 - b2) as f32);
        for (((p, &g), m), v) in params
            .iter_mut()
            .zip(grads)
            .zip(self.m.iter_mut())
            .zip(self.v.iter_mut())
        {
            // exp_avg.lerp_(grad, 1 - beta1)
            *m += one_m_b1 * (g - *m);
            // exp_avg_sq.mul_(beta2).addcmul_(grad, grad, 1 - beta2)
            *v = *v * b2f + one_m_b2 * g * g;
            let denom = v.sqrt() / bc2_sqrt + eps;
            *p -= step_size * *m / denom;
        }
    }
}

/// Scales `grads` so that their global L2 norm is at most `max_norm` and
/// returns the norm before clipping (`clip_grad_norm_` semantics, including
/// its `1e-6` guard).
pub fn clip_grad_norm(grads: &mut [f32], max_norm: f64) -> f64 {
    let norm = grads.iter().map(|&g| (g as f64) * (g as f64)).sum::<f64>().sqrt();
    let coef = max_norm / (norm + 1e-6);
    if coef < 1.0 {
        let c = coef as f32;
        for g in grads.iter_mut() {
            *g *= c;
        }
    }
    norm
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_step_moves_by_learning_rate() {
        // With zero moments, the bias-corrected first step is lr * g/|g|
        // (up to eps), whatever the gradient scale.
        let mut adam = Adam::new(AdamConfig { learning_rate: 0.01, ..Default::default() }, 3);
        let mut p = vec![1.0f32, 1.0, 1.0];
        adam.step(&mut p, &[100.0, -0.001, 0.0]);
        assert!((p[0] - 0.99).abs() < 1e-6);
        assert!((p[1] - 1.01).abs() < 1e-5);
        assert_eq!(p[2], 1.0);
        assert_eq!(adam.t, 1);
    }

    #[test]
    fn matches_reference_formula_over_steps() {
        // Reference: the textbook form in f64.
        let cfg = AdamConfig::default();
        let mut adam = Adam::new(cfg.clone(), 1);
        let mut p = vec![0.5f32];
        let (mut m, mut v, mut pr) = (0.0f64, 0.0f64, 0.5f64);
        for t in 1..=50 {
            let g = ((t as f64) * 0.3).sin();
            adam.step(&mut p, &[g as f32]);
            m = cfg.beta1 * m + (1.0 - cfg.beta1) * g;
            v = cfg.beta2 * v + (1.0 - cfg.beta2) * g * g;
            let mh = m / (1.0 - cfg.beta1.powi(t));
            let vh = v / (1.0 - cfg.beta2.powi(t));
            pr -= cfg.learning_rate * mh / (vh.sqrt() + cfg.eps);
        }
        assert!((p[0] as f64 - pr).abs() < 1e-6, "{} vs {pr}", p[0]);
    }

    #[test]
    fn clipping() {
        let mut g = vec![3.0f32, 4.0];
        let n = clip_grad_norm(&mut g, 1.0);
        assert!((n - 5.0).abs() < 1e-12);
        assert!((g[0] - 0.6).abs() < 1e-6 && (g[1] - 0.8).abs() < 1e-6);
        let mut small = vec![0.3f32, 0.4];
        clip_grad_norm(&mut small, 1.0);
        assert_eq!(small, vec![0.3, 0.4]);
    }
}
