//! Matching each laser scan with the odometry pose of the same instant.
//!
//! `scan` and `odom` travel on separate TCP connections, so neither order
//! nor arrival together is guaranteed (see the lockstep protocol in
//! `sim_node`). In lockstep both carry the same stamp; in realtime odometry
//! runs at its own rate (30 Hz for the burger) and the stamps differ. A scan
//! is therefore held until an odometry message at or after its stamp has
//! arrived, then paired with the odometry closest to it in time; if none
//! arrives within a wall-clock wait, the newest older one is used.
//!
//! Simulated time jumps back on `/gazebo/reset_simulation`, and stamps
//! alone cannot tell a pose from before the reset from one after it (both
//! streams restart at 0). So odometry at or after an arriving pose's stamp
//! is dropped, and a scan whose stamp went back drops every pose newer than
//! itself and every pose that arrived before the previous scan (those are
//! from before the reset whatever their stamp).

use crate::model::Pose2;
use crate::rl::Observation;
use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// A laser scan, as much of it as the policy needs.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanData {
    /// Header stamp, ns of simulated time.
    pub stamp_ns: i64,
    /// Ranges, m (`+inf` no return, `-inf` below `range_min`).
    pub ranges: Vec<f32>,
    /// First ray angle, rad.
    pub angle_min: f32,
    /// Angle between rays, rad.
    pub angle_increment: f32,
    /// Sensor range, m.
    pub range_max: f32,
}

/// An odometry pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StampedPose {
    /// Header stamp, ns of simulated time.
    pub stamp_ns: i64,
    /// Pose of the robot base in the odometry frame.
    pub pose: Pose2,
}

/// How well the pose of a paired observation fits its scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PairQuality {
    /// Same stamp (lockstep).
    Exact,
    /// The closest odometry in time; `offset_s` = odometry minus scan stamp.
    Nearest { offset_s: f64 },
    /// No odometry at or after the scan came within the wait; the newest
    /// older one was used (`offset_s` < 0).
    Stale { offset_s: f64 },
}

/// Odometry kept for matching (about 2 s at 30 Hz).
const ODOM_KEPT: usize = 64;

/// Pairs scans with odometry; see the module docs.
#[derive(Debug, Clone, Default)]
pub struct Pairing {
    /// Odometry by arrival number, oldest first.
    odoms: VecDeque<(u64, StampedPose)>,
    /// Arrival number of the next odometry.
    arrivals: u64,
    /// `arrivals` when the previous scan came.
    arrivals_at_last_scan: u64,
    pending: Option<(ScanData, Instant)>,
    last_scan_ns: Option<i64>,
}

impl Pairing {
    /// Empty.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an odometry pose. Kept poses at or after its stamp are dropped
    /// first (a reset moved time back, or a repeat of the same instant).
    pub fn push_odom(&mut self, o: StampedPose) {
        while self.odoms.back().is_some_and(|(_, b)| b.stamp_ns >= o.stamp_ns) {
            self.odoms.pop_back();
        }
        self.odoms.push_back((self.arrivals, o));
        self.arrivals += 1;
        while self.odoms.len() > ODOM_KEPT {
            self.odoms.pop_front();
        }
    }

    /// Adds a scan received at `now` (wall clock); it replaces a scan still
    /// waiting for odometry (only the newest matters). Returns `true` when
    /// its stamp is older than the previous scan's: simulated time jumped
    /// back (a reset), and odometry from before the reset is dropped.
    pub fn push_scan(&mut self, s: ScanData, now: Instant) -> bool {
        let jumped = self.last_scan_ns.is_some_and(|last| s.stamp_ns < last);
        if jumped {
            let before = self.arrivals_at_last_scan;
            self.odoms.retain(|(n, o)| *n >= before && o.stamp_ns <= s.stamp_ns);
        }
        self.arrivals_at_last_scan = self.arrivals;
        self.last_scan_ns = Some(s.stamp_ns);
        self.pending = Some((s, now));
        jumped
    }

    /// True when a scan waits for its odometry.
    pub fn has_pending(&self) -> bool {
        self.pending.is_some()
    }

    /// The pending scan paired with odometry, if its odometry has come or
    /// `max_wait` (wall clock) has passed since it arrived and some older
    /// odometry exists.
    pub fn take(&mut self, now: Instant, max_wait: Duration) -> Option<(Observation, PairQuality)> {
        let (scan, arrived) = self.pending.as_ref()?;
        let t = scan.stamp_ns;
        let (_, newest) = self.odoms.back()?;
        let (odom, quality) = if let Some((_, o)) = self.odoms.iter().find(|(_, o)| o.stamp_ns == t) {
            (*o, PairQuality::Exact)
        } else if newest.stamp_ns > t {
            let o = self
                .odoms
                .iter()
                .map(|(_, o)| *o)
                .min_by_key(|o| (o.stamp_ns - t).unsigned_abs())
                .unwrap_or(*newest);
            (o, PairQuality::Nearest { offset_s: (o.stamp_ns - t) as f64 * 1e-9 })
        } else if now.saturating_duration_since(*arrived) >= max_wait {
            (*newest, PairQuality::Stale { offset_s: (newest.stamp_ns - t) as f64 * 1e-9 })
        } else {
            return None;
        };
        let (scan, _) = self.pending.take()?;
        let obs = Observation {
            ranges: scan.ranges,
            angle_min: scan.angle_min,
            angle_increment: scan.angle_increment,
            range_max: scan.range_max,
            pose: odom.pose,
            collided: false,
            time: scan.stamp_ns as f64 / 1e9,
        };
        Some((obs, quality))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan(stamp_ns: i64) -> ScanData {
        ScanData { stamp_ns, ranges: vec![1.0; 4], angle_min: 0.0, angle_increment: 0.1, range_max: 3.5 }
    }

    fn odom(stamp_ns: i64, x: f64) -> StampedPose {
        StampedPose { stamp_ns, pose: Pose2::new(x, 0.0, 0.0) }
    }

    const WAIT: Duration = Duration::from_millis(500);

    #[test]
    fn lockstep_pairs_by_stamp_in_either_order() {
        let t0 = Instant::now();
        let mut p = Pairing::new();
        // Odometry first.
        p.push_odom(odom(0, 0.0));
        p.push_scan(scan(0), t0);
        let (obs, q) = p.take(t0, WAIT).unwrap();
        assert_eq!((obs.pose.x, q, obs.time), (0.0, PairQuality::Exact, 0.0));
        assert!(!p.has_pending());
        // Scan first: it waits, even past the wait, until its odometry.
        p.push_scan(scan(200_000_000), t0);
        assert!(p.take(t0, WAIT).is_none());
        p.push_odom(odom(200_000_000, 0.03));
        let (obs, q) = p.take(t0 + WAIT * 3, WAIT).unwrap();
        assert_eq!((obs.pose.x, q), (0.03, PairQuality::Exact));
        assert!((obs.time - 0.2).abs() < 1e-12);
    }

    #[test]
    fn realtime_takes_the_nearest_once_newer_odometry_came() {
        let t0 = Instant::now();
        let mut p = Pairing::new();
        for k in 0..10 {
            p.push_odom(odom(k * 33_333_333, k as f64));
        }
        p.push_scan(scan(200_000_000), t0);
        // Newest odometry (300 ms) is after the scan: nearest is k = 6 (200 ms).
        let (obs, q) = p.take(t0, WAIT).unwrap();
        assert_eq!(obs.pose.x, 6.0);
        match q {
            PairQuality::Nearest { offset_s } => assert!(offset_s.abs() < 1e-6, "{offset_s}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn no_newer_odometry_waits_then_goes_stale() {
        let t0 = Instant::now();
        let mut p = Pairing::new();
        p.push_scan(scan(100), t0);
        assert!(p.take(t0 + WAIT * 2, WAIT).is_none(), "no odometry at all: nothing to pair");
        p.push_odom(odom(50, 1.0));
        assert!(p.take(t0 + WAIT / 2, WAIT).is_none());
        let (obs, q) = p.take(t0 + WAIT, WAIT).unwrap();
        assert_eq!(obs.pose.x, 1.0);
        assert!(matches!(q, PairQuality::Stale { offset_s } if offset_s < 0.0));
    }

    #[test]
    fn a_reset_drops_odometry_from_before_it() {
        let t0 = Instant::now();
        let mut p = Pairing::new();
        for k in 0..5 {
            p.push_odom(odom(k * 200_000_000, k as f64));
            assert!(!p.push_scan(scan(k * 200_000_000), t0));
            p.take(t0, WAIT).unwrap();
        }
        // Reset: time back to 0, scan before its odometry.
        assert!(p.push_scan(scan(0), t0));
        assert!(p.take(t0, WAIT).is_none(), "old odometry must not pair with the new scan");
        p.push_odom(odom(0, -7.0));
        let (obs, q) = p.take(t0, WAIT).unwrap();
        assert_eq!((obs.pose.x, q), (-7.0, PairQuality::Exact));
        // Odometry first after another reset also replaces the old poses.
        p.push_odom(odom(400_000_000, 2.0));
        p.push_odom(odom(0, 5.0));
        p.push_scan(scan(0), t0);
        assert_eq!(p.take(t0, WAIT).unwrap().0.pose.x, 5.0);
    }

    #[test]
    fn a_newer_scan_replaces_a_waiting_one() {
        let t0 = Instant::now();
        let mut p = Pairing::new();
        p.push_scan(scan(100), t0);
        p.push_scan(scan(300), t0);
        p.push_odom(odom(300, 3.0));
        let (obs, _) = p.take(t0, WAIT).unwrap();
        assert_eq!(obs.time, 300e-9);
        assert!(p.take(t0, WAIT).is_none());
    }
}
