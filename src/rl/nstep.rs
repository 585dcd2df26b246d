//! The n-step queue of [`Agent`](super::Agent): the steps of the current
//! episode whose n-step return is not known yet, and the transitions they
//! become (`agent.n_step`, Sutton 1988; Hessel et al. 2018).

use super::replay::{Replay, Transition};
use super::RlError;

/// The steps of the current episode whose n-step transition is not complete
/// yet, oldest first (a ring of at most `n` entries, allocated once).
#[derive(Debug, Clone)]
pub(crate) struct NStepQueue {
    pub(crate) n: usize,
    dim: usize,
    states: Vec<f32>,
    actions: Vec<usize>,
    rewards: Vec<f32>,
    head: usize,
    pub(crate) len: usize,
    /// The newest next state (the bootstrap state of every pending entry
    /// when the episode is cut off by a timeout).
    last_next: Vec<f32>,
}

impl NStepQueue {
    pub(crate) fn new(n: usize, dim: usize) -> Self {
        Self {
            n,
            dim,
            states: vec![0.0; n * dim],
            actions: vec![0; n],
            rewards: vec![0.0; n],
            head: 0,
            len: 0,
            last_next: vec![0.0; dim],
        }
    }

    pub(crate) fn push(&mut self, state: &[f32], action: usize, reward: f32, next_state: &[f32]) {
        let i = (self.head + self.len) % self.n;
        self.states[i * self.dim..(i + 1) * self.dim].copy_from_slice(state);
        self.actions[i] = action;
        self.rewards[i] = reward;
        self.len += 1;
        self.last_next.copy_from_slice(next_state);
    }

    /// Stores the oldest pending step as a transition to `next` (the state
    /// after the newest pending step) and drops it.
    pub(crate) fn emit_front(&mut self, replay: &mut Replay, gamma: f64, next: &[f32], terminal: bool) -> Result<(), RlError> {
        let mut ret = 0.0f64;
        let mut discount = 1.0f64;
        for k in 0..self.len {
            ret += discount * self.rewards[(self.head + k) % self.n] as f64;
            discount *= gamma;
        }
        let h = self.head;
        replay.push(&Transition {
            state: &self.states[h * self.dim..(h + 1) * self.dim],
            action: self.actions[h],
            reward: ret as f32,
            next_state: next,
            terminal,
            horizon: self.len as u8,
        })?;
        self.head = (self.head + 1) % self.n;
        self.len -= 1;
        Ok(())
    }

    /// Stores every pending step (episode end).
    pub(crate) fn flush(&mut self, replay: &mut Replay, gamma: f64, terminal: bool) -> Result<(), RlError> {
        let next = std::mem::take(&mut self.last_next);
        let r = self.emit_all(replay, gamma, &next, terminal);
        self.last_next = next;
        r
    }

    /// Stores every pending step as a transition that bootstraps from
    /// `next`, the state of the step about to be pushed, whose action is
    /// not the greedy one (`agent.n_step_cut: exploratory`): the returns
    /// stop before the first action the greedy policy would not take, as in
    /// Watkins's Q(lambda) (Sutton and Barto 2018, section 12.10), so that
    /// no target carries the reward of an exploratory action taken later.
    pub(crate) fn cut(&mut self, replay: &mut Replay, gamma: f64, next: &[f32]) -> Result<(), RlError> {
        self.emit_all(replay, gamma, next, false)
    }

    fn emit_all(&mut self, replay: &mut Replay, gamma: f64, next: &[f32], terminal: bool) -> Result<(), RlError> {
        while self.len > 0 {
            self.emit_front(replay, gamma, next, terminal)?;
        }
        Ok(())
    }

    pub(crate) fn clear(&mut self) {
        self.head = 0;
        self.len = 0;
    }
}
