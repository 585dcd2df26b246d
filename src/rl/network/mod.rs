//! A small hand-written MLP on `matrixmultiply::sgemm`: forward, backward,
//! Adam. Chosen over candle because candle's per-operation overhead makes a
//! single-state action selection take tens of microseconds and a batch-128
//! training step about 0.65 ms on this machine; see the README benchmark.

pub mod adam;
pub mod linalg;
pub mod mlp;

pub use adam::{clip_grad_norm, Adam, AdamConfig};
pub use mlp::{Aggregation, Head, NetworkShape, QNetwork, SingleScratch, TensorSpec, Workspace};
