//! The Q-network of Fig. 4: `input -> FC(h1) ReLU -> FC(h2) ReLU -> head`,
//! with a plain head (`h2 -> actions`) for DQN or a dueling head (value `h2 -> 1`
//! and advantage `h2 -> actions`, Wang et al. 2016) for Pro-Dueling.
//!
//! All parameters live in one flat `f32` vector (so the optimizer, the target
//! copy and the checkpoint are single slice operations), in PyTorch
//! `nn.Linear` layout: `weight` is `[out, in]` row-major, `bias` is `[out]`.
//! The dueling value and advantage layers are stored as one fused
//! `[1 + actions, h2]` matrix (row 0 = value) so the head is one product;
//! [`NetworkShape::tensors`] exposes them as the separate PyTorch tensors.
//!
//! Backpropagation is written out by hand; the test module checks it against
//! finite differences of an independent f64 implementation.

use super::linalg::{matmul_ab, matmul_atb, matmul_xwt, matvec_bias};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// How the dueling head combines value and advantages into Q.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aggregation {
    /// `Q = V + A - mean(A)` (Wang et al. 2016, Eq. 9): identifiable, the default.
    Mean,
    /// `Q = V + A`: the paper's Eq. 4 taken literally.
    Sum,
}

/// The output layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Head {
    /// One linear layer `h2 -> actions` (the baseline DQN).
    Plain,
    /// Value and advantage streams combined by the aggregation.
    Dueling(Aggregation),
}

/// Layer sizes and head of a Q-network.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct NetworkShape {
    pub input: usize,
    pub hidden1: usize,
    pub hidden2: usize,
    pub actions: usize,
    pub head: Head,
}

/// One named parameter tensor: a contiguous slice of the flat vector.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TensorSpec {
    /// Name below the network prefix, as a PyTorch module would call it
    /// (`fc1.weight`, `value.bias`, ...).
    pub name: &'static str,
    /// PyTorch shape: `[out, in]` for weights, `[out]` for biases.
    pub shape: Vec<usize>,
    /// Offset into the flat parameter vector.
    pub offset: usize,
    /// Fan-in of the layer (for the initialisation bound).
    pub fan_in: usize,
}

impl TensorSpec {
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.shape.iter().product()
    }

    /// `true` for a tensor without elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl NetworkShape {
    /// The paper's network: 14 -> 128 -> 64 -> head over 5 actions.
    pub fn paper(head: Head) -> Self {
        Self {
            input: 14,
            hidden1: 128,
            hidden2: 64,
            actions: 5,
            head,
        }
    }

    /// Width of the head layer: `actions` (plain) or `1 + actions` (dueling).
    pub fn head_out(&self) -> usize {
        match self.head {
            Head::Plain => self.actions,
            Head::Dueling(_) => 1 + self.actions,
        }
    }

    fn offsets(&self) -> Offsets {
        let w1 = 0;
        let b1 = w1 + self.hidden1 * self.input;
        let w2 = b1 + self.hidden1;
        let b2 = w2 + self.hidden2 * self.hidden1;
        let wh = b2 + self.hidden2;
        let bh = wh + self.head_out() * self.hidden2;
        let total = bh + self.head_out();
        Offsets {
            w1,
            b1,
            w2,
            b2,
            wh,
            bh,
            total,
        }
    }

    /// Number of parameters.
    pub fn param_count(&self) -> usize {
        self.offsets().total
    }

    /// The parameter tensors in PyTorch module order (the order in which they
    /// are initialised).
    pub fn tensors(&self) -> Vec<TensorSpec> {
        let o = self.offsets();
        let (i, h1, h2, a) = (self.input, self.hidden1, self.hidden2, self.actions);
        let t = |name, shape: Vec<usize>, offset, fan_in| TensorSpec {
            name,
            shape,
            offset,
            fan_in,
        };
        let mut v = vec![
            t("fc1.weight", vec![h1, i], o.w1, i),
            t("fc1.bias", vec![h1], o.b1, i),
            t("fc2.weight", vec![h2, h1], o.w2, h1),
            t("fc2.bias", vec![h2], o.b2, h1),
        ];
        match self.head {
            Head::Plain => {
                v.push(t("out.weight", vec![a, h2], o.wh, h2));
                v.push(t("out.bias", vec![a], o.bh, h2));
            }
            Head::Dueling(_) => {
                v.push(t("value.weight", vec![1, h2], o.wh, h2));
                v.push(t("value.bias", vec![1], o.bh, h2));
                v.push(t("advantage.weight", vec![a, h2], o.wh + h2, h2));
                v.push(t("advantage.bias", vec![a], o.bh + 1, h2));
            }
        }
        v
    }
}

#[derive(Debug, Clone, Copy)]
struct Offsets {
    w1: usize,
    b1: usize,
    w2: usize,
    b2: usize,
    wh: usize,
    bh: usize,
    total: usize,
}

/// Activations and gradients of a batch, allocated once for a maximum batch
/// size so that training allocates nothing per step.
#[derive(Debug, Clone)]
pub struct Workspace {
    capacity: usize,
    h1: Vec<f32>,
    h2: Vec<f32>,
    head: Vec<f32>,
    /// Q-values of the last forward pass, `[batch, actions]` row-major.
    pub q: Vec<f32>,
    /// dLoss/dQ for the backward pass, `[batch, actions]`; the caller fills it.
    pub dq: Vec<f32>,
    d_head: Vec<f32>,
    d_h2: Vec<f32>,
    d_h1: Vec<f32>,
}

impl Workspace {
    /// Buffers for batches of up to `capacity` states.
    pub fn new(shape: &NetworkShape, capacity: usize) -> Self {
        Self {
            capacity,
            h1: vec![0.0; capacity * shape.hidden1],
            h2: vec![0.0; capacity * shape.hidden2],
            head: vec![0.0; capacity * shape.head_out()],
            q: vec![0.0; capacity * shape.actions],
            dq: vec![0.0; capacity * shape.actions],
            d_head: vec![0.0; capacity * shape.head_out()],
            d_h2: vec![0.0; capacity * shape.hidden2],
            d_h1: vec![0.0; capacity * shape.hidden1],
        }
    }

    /// Largest batch these buffers hold.
    pub fn capacity(&self) -> usize {
        self.capacity
    }
}

/// Buffers for single-state inference.
#[derive(Debug, Clone)]
pub struct SingleScratch {
    h1: Vec<f32>,
    h2: Vec<f32>,
    head: Vec<f32>,
}

impl SingleScratch {
    /// Buffers sized for `shape`.
    pub fn new(shape: &NetworkShape) -> Self {
        Self {
            h1: vec![0.0; shape.hidden1],
            h2: vec![0.0; shape.hidden2],
            head: vec![0.0; shape.head_out()],
        }
    }
}

/// A Q-network: shape plus flat parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct QNetwork {
    shape: NetworkShape,
    params: Vec<f32>,
}

/// Adds the bias to every row and applies ReLU in place.
fn bias_relu(rows: usize, width: usize, bias: &[f32], y: &mut [f32]) {
    for row in y[..rows * width].chunks_exact_mut(width) {
        for (v, &b) in row.iter_mut().zip(bias) {
            *v = (*v + b).max(0.0);
        }
    }
}

fn add_bias(rows: usize, width: usize, bias: &[f32], y: &mut [f32]) {
    for row in y[..rows * width].chunks_exact_mut(width) {
        for (v, &b) in row.iter_mut().zip(bias) {
            *v += b;
        }
    }
}

/// Sums the rows of `d` (`[rows, width]`) into `out` (`[width]`).
fn column_sums(rows: usize, width: usize, d: &[f32], out: &mut [f32]) {
    out[..width].fill(0.0);
    for row in d[..rows * width].chunks_exact(width) {
        for (o, &v) in out.iter_mut().zip(row) {
            *o += v;
        }
    }
}

/// ReLU backward: zero the gradient where the activation was not positive
/// (PyTorch also uses 0 as the derivative at exactly 0).
///
/// Written as a select that stores every element, not as a conditional
/// store: the compiler then vectorises it, and the branch on whether a unit
/// was active (about half of them are) is gone. That branch cost about 8 %
/// of a training run (`perf`, session 24). The values are the same.
fn relu_mask(n: usize, act: &[f32], grad: &mut [f32]) {
    for (g, &a) in grad[..n].iter_mut().zip(&act[..n]) {
        *g = if a <= 0.0 { 0.0 } else { *g };
    }
}

/// Combines one head row into Q-values.
#[inline]
fn aggregate(head: Head, h: &[f32], q: &mut [f32]) {
    match head {
        Head::Plain => q.copy_from_slice(h),
        Head::Dueling(agg) => {
            let v = h[0];
            let adv = &h[1..];
            let offset = match agg {
                Aggregation::Mean => v - adv.iter().sum::<f32>() / adv.len() as f32,
                Aggregation::Sum => v,
            };
            for (qq, &a) in q.iter_mut().zip(adv) {
                *qq = a + offset;
            }
        }
    }
}

impl QNetwork {
    /// A network initialised as PyTorch's `nn.Linear` does
    /// (`kaiming_uniform_(a = sqrt(5))` for weights, which is
    /// U(-1/sqrt(fan_in), 1/sqrt(fan_in)), and the same bound for biases),
    /// drawing from `rng` tensor by tensor in module order.
    pub fn new(shape: NetworkShape, rng: &mut impl Rng) -> Self {
        let mut params = vec![0.0f32; shape.param_count()];
        for t in shape.tensors() {
            let bound = 1.0 / (t.fan_in as f32).sqrt();
            for p in &mut params[t.offset..t.offset + t.len()] {
                *p = rng.gen_range(-bound..bound);
            }
        }
        Self { shape, params }
    }

    /// A network with the given flat parameters; `None` if the length is wrong.
    pub fn from_params(shape: NetworkShape, params: Vec<f32>) -> Option<Self> {
        (params.len() == shape.param_count()).then_some(Self { shape, params })
    }

    /// The shape.
    pub fn shape(&self) -> &NetworkShape {
        &self.shape
    }

    /// The flat parameters.
    pub fn params(&self) -> &[f32] {
        &self.params
    }

    /// The flat parameters, mutable (for the optimizer).
    pub fn params_mut(&mut self) -> &mut [f32] {
        &mut self.params
    }

    /// Copies all parameters from `other` (the target-network update).
    pub fn copy_from(&mut self, other: &QNetwork) {
        self.params.copy_from_slice(&other.params);
    }

    /// Polyak averaging towards `other`: `self <- tau * other + (1 - tau) * self`.
    pub fn blend_towards(&mut self, other: &QNetwork, tau: f32) {
        for (p, &o) in self.params.iter_mut().zip(&other.params) {
            *p += tau * (o - *p);
        }
    }

    /// Q-values of one state into `q` (length `actions`), without allocating.
    pub fn q_single(&self, x: &[f32], s: &mut SingleScratch, q: &mut [f32]) {
        let sh = &self.shape;
        let o = sh.offsets();
        let p = &self.params;
        matvec_bias(sh.input, sh.hidden1, &p[o.w1..o.b1], &p[o.b1..o.w2], x, &mut s.h1);
        for v in &mut s.h1 {
            *v = v.max(0.0);
        }
        matvec_bias(sh.hidden1, sh.hidden2, &p[o.w2..o.b2], &p[o.b2..o.wh], &s.h1, &mut s.h2);
        for v in &mut s.h2 {
            *v = v.max(0.0);
        }
        matvec_bias(sh.hidden2, sh.head_out(), &p[o.wh..o.bh], &p[o.bh..o.total], &s.h2, &mut s.head);
        aggregate(sh.head, &s.head, &mut q[..sh.actions]);
    }

    /// Raw head outputs of the last single-state evaluation: `[V, A_0..]` for a
    /// dueling head, Q for a plain head.
    pub fn last_head<'a>(&self, s: &'a SingleScratch) -> &'a [f32] {
        &s.head
    }

    /// Forward pass of `m` states (`x` is `[m, input]` row-major); Q-values
    /// land in `ws.q[..m * actions]`.
    pub fn forward(&self, x: &[f32], m: usize, ws: &mut Workspace) {
        assert!(m <= ws.capacity, "batch {m} exceeds workspace {}", ws.capacity);
        let sh = &self.shape;
        let o = sh.offsets();
        let p = &self.params;
        let (i, h1, h2, ho, a) = (sh.input, sh.hidden1, sh.hidden2, sh.head_out(), sh.actions);
        matmul_xwt(m, i, h1, x, &p[o.w1..o.b1], &mut ws.h1);
        bias_relu(m, h1, &p[o.b1..o.w2], &mut ws.h1);
        matmul_xwt(m, h1, h2, &ws.h1, &p[o.w2..o.b2], &mut ws.h2);
        bias_relu(m, h2, &p[o.b2..o.wh], &mut ws.h2);
        matmul_xwt(m, h2, ho, &ws.h2, &p[o.wh..o.bh], &mut ws.head);
        add_bias(m, ho, &p[o.bh..o.total], &mut ws.head);
        for (hrow, qrow) in ws.head[..m * ho]
            .chunks_exact(ho)
            .zip(ws.q[..m * a].chunks_exact_mut(a))
        {
            aggregate(sh.head, hrow, qrow);
        }
    }

    /// Backward pass after [`Self::forward`] on the same `x`/`m`: reads
    /// dLoss/dQ from `ws.dq` and writes the full parameter gradient into
    /// `grads` (same layout as the parameters, overwritten).
    pub fn backward(&self, x: &[f32], m: usize, ws: &mut Workspace, grads: &mut [f32]) {
        assert!(m <= ws.capacity && grads.len() == self.params.len());
        let sh = &self.shape;
        let o = sh.offsets();
        let p = &self.params;
        let (i, h1, h2, ho, a) = (sh.input, sh.hidden1, sh.hidden2, sh.head_out(), sh.actions);
        // Through the aggregation: dQ -> d[V, A].
        match sh.head {
            Head::Plain => ws.d_head[..m * a].copy_from_slice(&ws.dq[..m * a]),
            Head::Dueling(agg) => {
                for (dq, dh) in ws.dq[..m * a]
                    .chunks_exact(a)
                    .zip(ws.d_head[..m * ho].chunks_exact_mut(ho))
                {
                    let s: f32 = dq.iter().sum();
                    dh[0] = s;
                    let shift = match agg {
                        Aggregation::Mean => s / a as f32,
                        Aggregation::Sum => 0.0,
                    };
                    for (d, &g) in dh[1..].iter_mut().zip(dq) {
                        *d = g - shift;
                    }
                }
            }
        }
        let (g_low, g_head) = grads.split_at_mut(o.wh);
        let (g_wh, g_bh) = g_head.split_at_mut(o.bh - o.wh);
        matmul_atb(m, ho, h2, &ws.d_head, &ws.h2, g_wh);
        column_sums(m, ho, &ws.d_head, g_bh);
        matmul_ab(m, ho, h2, &ws.d_head, &p[o.wh..o.bh], &mut ws.d_h2);
        relu_mask(m * h2, &ws.h2, &mut ws.d_h2);

        let (g_first, g_second) = g_low.split_at_mut(o.w2);
        let (g_w2, g_b2) = g_second.split_at_mut(o.b2 - o.w2);
        matmul_atb(m, h2, h1, &ws.d_h2, &ws.h1, g_w2);
        column_sums(m, h2, &ws.d_h2, g_b2);
        matmul_ab(m, h2, h1, &ws.d_h2, &p[o.w2..o.b2], &mut ws.d_h1);
        relu_mask(m * h1, &ws.h1, &mut ws.d_h1);

        let (g_w1, g_b1) = g_first.split_at_mut(o.b1);
        matmul_atb(m, h1, i, &ws.d_h1, x, g_w1);
        column_sums(m, h1, &ws.d_h1, g_b1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn paper_shapes_and_pytorch_names() {
        let d = NetworkShape::paper(Head::Dueling(Aggregation::Mean));
        let names: Vec<_> = d.tensors().iter().map(|t| (t.name, t.shape.clone())).collect();
        assert_eq!(
            names,
            vec![
                ("fc1.weight", vec![128, 14]),
                ("fc1.bias", vec![128]),
                ("fc2.weight", vec![64, 128]),
                ("fc2.bias", vec![64]),
                ("value.weight", vec![1, 64]),
                ("value.bias", vec![1]),
                ("advantage.weight", vec![5, 64]),
                ("advantage.bias", vec![5]),
            ]
        );
        // 14*128+128 + 128*64+64 + 64+1 + 64*5+5
        assert_eq!(d.param_count(), 1920 + 8256 + 65 + 325);
        let p = NetworkShape::paper(Head::Plain);
        assert_eq!(p.tensors()[4].name, "out.weight");
        assert_eq!(p.param_count(), 1920 + 8256 + 325);
        // Tensors tile the flat vector exactly.
        let total: usize = d.tensors().iter().map(|t| t.len()).sum();
        assert_eq!(total, d.param_count());
    }

    #[test]
    fn init_bounds_follow_fan_in() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let shape = NetworkShape::paper(Head::Dueling(Aggregation::Mean));
        let net = QNetwork::new(shape, &mut rng);
        for t in shape.tensors() {
            let bound = 1.0 / (t.fan_in as f32).sqrt();
            let vals = &net.params()[t.offset..t.offset + t.len()];
            assert!(vals.iter().all(|v| v.abs() <= bound), "{}", t.name);
            if t.len() > 100 {
                // Uniform: the largest magnitude is close to the bound.
                let max = vals.iter().fold(0.0f32, |m, v| m.max(v.abs()));
                assert!(max > 0.9 * bound, "{}: {max} vs {bound}", t.name);
            }
        }
        // Same seed -> same network.
        let again = QNetwork::new(shape, &mut ChaCha8Rng::seed_from_u64(1));
        assert_eq!(net, again);
    }

    #[test]
    fn mean_aggregation_centres_advantages() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let shape = NetworkShape::paper(Head::Dueling(Aggregation::Mean));
        let net = QNetwork::new(shape, &mut rng);
        let mut s = SingleScratch::new(&shape);
        let mut q = [0.0f32; 5];
        for k in 0..50 {
            let x: Vec<f32> = (0..14).map(|i| ((k * 14 + i) as f32 * 0.37).sin()).collect();
            net.q_single(&x, &mut s, &mut q);
            let head = net.last_head(&s);
            let (v, adv) = (head[0], &head[1..]);
            // Q - V are the centred advantages: they average to zero.
            let centred_mean = q.iter().map(|qa| qa - v).sum::<f32>() / 5.0;
            assert!(centred_mean.abs() < 1e-5, "state {k}: {centred_mean}");
            let argmax = |xs: &[f32]| (0..xs.len()).fold(0, |b, i| if xs[i] > xs[b] { i } else { b });
            assert_eq!(argmax(&q), argmax(adv), "state {k}");
        }
    }

    #[test]
    fn sum_aggregation_adds() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let shape = NetworkShape::paper(Head::Dueling(Aggregation::Sum));
        let net = QNetwork::new(shape, &mut rng);
        let mut s = SingleScratch::new(&shape);
        let mut q = [0.0f32; 5];
        let x = [0.3f32; 14];
        net.q_single(&x, &mut s, &mut q);
        let head = net.last_head(&s).to_vec();
        for a in 0..5 {
            assert!((q[a] - (head[0] + head[1 + a])).abs() < 1e-6);
        }
    }

    #[test]
    fn batch_forward_matches_single() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        for head in [Head::Plain, Head::Dueling(Aggregation::Mean)] {
            let shape = NetworkShape::paper(head);
            let net = QNetwork::new(shape, &mut rng);
            let m = 37;
            let x: Vec<f32> = (0..m * 14).map(|i| (i as f32 * 0.11).cos()).collect();
            let mut ws = Workspace::new(&shape, 64);
            net.forward(&x, m, &mut ws);
            let mut s = SingleScratch::new(&shape);
            let mut q = [0.0f32; 5];
            for r in 0..m {
                net.q_single(&x[r * 14..(r + 1) * 14], &mut s, &mut q);
                for (qa, &b) in q.iter().zip(&ws.q[r * 5..(r + 1) * 5]) {
                    assert!((qa - b).abs() <= 1e-5 * (1.0 + b.abs()), "{head:?} row {r}");
                }
            }
        }
    }
}
