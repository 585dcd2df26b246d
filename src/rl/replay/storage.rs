//! Fixed-size ring buffer of transitions in flat arrays (no allocation per
//! transition), and the preallocated batch it is sampled into.

use crate::rl::RlError;

/// One transition as the replay stores it: `(s, a, r, s', terminal)` plus the
/// number of environment steps from `s` to `s'`. With one-step returns the
/// horizon is 1; with n-step returns (`agent.n_step`) `reward` is the
/// discounted sum of up to `n` rewards and the target bootstraps from `s'`
/// with `gamma^horizon`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition<'a> {
    pub state: &'a [f32],
    pub action: usize,
    /// Learning-scale reward (summed and discounted over the horizon).
    pub reward: f32,
    pub next_state: &'a [f32],
    /// Goal or collision within the horizon: no bootstrap. A timeout is not
    /// terminal (it is a truncation).
    pub terminal: bool,
    /// Environment steps from `state` to `next_state`, at least 1.
    pub horizon: u8,
}

impl<'a> Transition<'a> {
    /// A one-step transition.
    pub fn one_step(state: &'a [f32], action: usize, reward: f32, next_state: &'a [f32], terminal: bool) -> Self {
        Self { state, action, reward, next_state, terminal, horizon: 1 }
    }
}

/// Transitions `(s, a, r, s', terminal, horizon)` in flat arrays; the oldest
/// is overwritten once `capacity` is reached.
#[derive(Debug, Clone, PartialEq)]
pub struct TransitionStore {
    capacity: usize,
    dim: usize,
    len: usize,
    head: usize,
    pub(crate) states: Vec<f32>,
    pub(crate) next_states: Vec<f32>,
    pub(crate) actions: Vec<u8>,
    pub(crate) rewards: Vec<f32>,
    /// 1 for terminal transitions (goal, collision, or a timeout with
    /// `trainer.timeout_terminal`: no bootstrap), else 0.
    pub(crate) terminals: Vec<u8>,
    /// Environment steps from `s` to `s'` (1 without n-step returns).
    pub(crate) horizons: Vec<u8>,
}

impl TransitionStore {
    /// An empty store for `capacity` transitions of states of length `dim`.
    pub fn new(capacity: usize, dim: usize) -> Result<Self, RlError> {
        if capacity == 0 {
            return Err(RlError::config("replay.capacity", capacity, "must be at least 1"));
        }
        Ok(Self {
            capacity,
            dim,
            len: 0,
            head: 0,
            states: vec![0.0; capacity * dim],
            next_states: vec![0.0; capacity * dim],
            actions: vec![0; capacity],
            rewards: vec![0.0; capacity],
            terminals: vec![0; capacity],
            horizons: vec![1; capacity],
        })
    }

    /// Maximum number of transitions.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// State length.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of stored transitions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// `true` when nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Slot the next push writes to.
    pub fn head(&self) -> usize {
        self.head
    }

    /// Stores a transition and returns its slot.
    pub fn push(&mut self, t: &Transition<'_>) -> Result<usize, RlError> {
        let Transition { state, action, reward, next_state, terminal, horizon } = *t;
        if horizon == 0 {
            return Err(RlError::config("transition horizon", horizon, "must be at least 1"));
        }
        if state.len() != self.dim {
            return Err(RlError::Dimension {
                what: "state",
                expected: self.dim,
                got: state.len(),
            });
        }
        if next_state.len() != self.dim {
            return Err(RlError::Dimension {
                what: "next state",
                expected: self.dim,
                got: next_state.len(),
            });
        }
        let action = u8::try_from(action).map_err(|_| RlError::Action {
            action,
            n_actions: 256,
        })?;
        let i = self.head;
        let d = self.dim;
        self.states[i * d..(i + 1) * d].copy_from_slice(state);
        self.next_states[i * d..(i + 1) * d].copy_from_slice(next_state);
        self.actions[i] = action;
        self.rewards[i] = reward;
        self.terminals[i] = terminal as u8;
        self.horizons[i] = horizon;
        self.head = (self.head + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
        Ok(i)
    }

    /// Copies transition `slot` into row `row` of `batch`.
    pub(crate) fn gather(&self, slot: usize, row: usize, batch: &mut Batch) {
        let d = self.dim;
        batch.states[row * d..(row + 1) * d].copy_from_slice(&self.states[slot * d..(slot + 1) * d]);
        batch.next_states[row * d..(row + 1) * d]
            .copy_from_slice(&self.next_states[slot * d..(slot + 1) * d]);
        batch.actions[row] = self.actions[slot] as usize;
        batch.rewards[row] = self.rewards[slot];
        batch.terminals[row] = self.terminals[slot] as f32;
        batch.horizons[row] = self.horizons[slot];
        batch.indices[row] = slot;
    }

    /// Restores the ring position after loading the arrays from a checkpoint.
    pub(crate) fn set_position(&mut self, len: usize, head: usize) -> Result<(), RlError> {
        if len > self.capacity || head >= self.capacity || (len < self.capacity && head != len) {
            return Err(RlError::config(
                "replay position",
                format!("len {len}, head {head}"),
                "inconsistent with the capacity",
            ));
        }
        self.len = len;
        self.head = head;
        Ok(())
    }
}

/// A sampled minibatch, allocated once for the batch size.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    size: usize,
    dim: usize,
    /// Store slots the rows came from (for the priority update).
    pub indices: Vec<usize>,
    /// `[size, dim]` row-major.
    pub states: Vec<f32>,
    pub actions: Vec<usize>,
    pub rewards: Vec<f32>,
    /// `[size, dim]` row-major.
    pub next_states: Vec<f32>,
    /// 1.0 where the transition is terminal, else 0.0.
    pub terminals: Vec<f32>,
    /// Environment steps from state to next state (the bootstrap is
    /// discounted by `gamma^horizon`).
    pub horizons: Vec<u8>,
    /// Importance-sampling weights (1 for uniform replay).
    pub weights: Vec<f32>,
}

impl Batch {
    /// An empty batch of `size` rows of length `dim`.
    pub fn new(size: usize, dim: usize) -> Self {
        Self {
            size,
            dim,
            indices: vec![0; size],
            states: vec![0.0; size * dim],
            actions: vec![0; size],
            rewards: vec![0.0; size],
            next_states: vec![0.0; size * dim],
            terminals: vec![0.0; size],
            horizons: vec![1; size],
            weights: vec![1.0; size],
        }
    }

    /// Number of rows.
    pub fn size(&self) -> usize {
        self.size
    }

    /// State length.
    pub fn dim(&self) -> usize {
        self.dim
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_around_overwrites_oldest() {
        let mut s = TransitionStore::new(3, 2).unwrap();
        for k in 0..5 {
            let x = k as f32;
            let (st, nx) = ([x, x], [x + 1.0, x + 1.0]);
            let slot = s.push(&Transition { horizon: 1 + (k % 3) as u8, ..Transition::one_step(&st, k % 2, x * 10.0, &nx, k == 4) }).unwrap();
            assert_eq!(slot, k % 3);
        }
        assert_eq!(s.len(), 3);
        assert_eq!(s.head(), 2);
        // Slots now hold transitions 3, 4, 2.
        assert_eq!(s.rewards, vec![30.0, 40.0, 20.0]);
        assert_eq!(&s.states[..2], &[3.0, 3.0]);
        assert_eq!(s.terminals, vec![0, 1, 0]);
        assert_eq!(s.horizons, vec![1, 2, 3]);
        let mut b = Batch::new(1, 2);
        s.gather(1, 0, &mut b);
        assert_eq!((b.actions[0], b.rewards[0], b.terminals[0], b.indices[0]), (0, 40.0, 1.0, 1));
        assert_eq!(b.horizons[0], 2);
        assert_eq!(b.next_states, vec![5.0, 5.0]);
    }

    #[test]
    fn bad_input_is_an_error() {
        let mut s = TransitionStore::new(3, 2).unwrap();
        let (one, two) = ([0.0f32], [0.0f32, 0.0]);
        assert!(s.push(&Transition::one_step(&one, 0, 0.0, &two, false)).is_err());
        assert!(s.push(&Transition::one_step(&two, 300, 0.0, &two, false)).is_err());
        assert!(s.push(&Transition { horizon: 0, ..Transition::one_step(&two, 0, 0.0, &two, false) }).is_err());
        assert!(TransitionStore::new(0, 2).is_err());
        assert!(s.set_position(2, 1).is_err());
        assert!(s.set_position(3, 1).is_ok());
    }
}
