//! Wall-clock throttling for warnings.
//!
//! rosrust's `ros_warn_throttle!` measures its period on the node's clock,
//! which for the simulator is simulated time: it runs 20x faster than the
//! wall in lockstep and jumps back to zero on every reset (silencing the
//! warning for as long as the previous episode lasted). Warnings meant for a
//! human are throttled on the wall clock instead.

use std::time::{Duration, Instant};

/// Lets an event through at most once per `period` of wall time.
#[derive(Debug, Clone)]
pub struct Throttle {
    period: Duration,
    last: Option<Instant>,
    suppressed: u64,
}

impl Throttle {
    pub fn new(period: Duration) -> Self {
        Self {
            period,
            last: None,
            suppressed: 0,
        }
    }

    /// Whether an event at `now` may be reported. When it may, returns how
    /// many events were suppressed since the last report.
    pub fn ready_at(&mut self, now: Instant) -> Option<u64> {
        match self.last {
            Some(last) if now.saturating_duration_since(last) < self.period => {
                self.suppressed += 1;
                None
            }
            _ => {
                self.last = Some(now);
                Some(std::mem::take(&mut self.suppressed))
            }
        }
    }

    /// [`ready_at`](Self::ready_at) with the current time.
    pub fn ready(&mut self) -> Option<u64> {
        self.ready_at(Instant::now())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_report_per_period_counting_the_rest() {
        let mut t = Throttle::new(Duration::from_secs(5));
        let t0 = Instant::now();
        assert_eq!(t.ready_at(t0), Some(0));
        assert_eq!(t.ready_at(t0 + Duration::from_secs(1)), None);
        assert_eq!(t.ready_at(t0 + Duration::from_millis(4999)), None);
        assert_eq!(t.ready_at(t0 + Duration::from_secs(5)), Some(2));
        assert_eq!(t.ready_at(t0 + Duration::from_secs(6)), None);
        assert_eq!(t.ready_at(t0 + Duration::from_secs(11)), Some(1));
    }
}
