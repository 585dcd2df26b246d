//! Learning-curve and path metrics. All pure functions over slices.
//!
//! Definitions (also in docs/report.md):
//! - success rate over the last N episodes: goal outcomes / min(N, episodes);
//! - episode of convergence: the first episode `e` such that at least
//!   `fraction` of the `window` episodes `e, e+1, .., e+window-1` succeed
//!   (default 90 % of 20). A window must be complete: a run that ends
//!   before one is full has not converged there;
//! - lowest window after convergence: the smallest success fraction of any
//!   complete `window`-episode window (default 50) that starts at or after
//!   the episode of convergence; a collapse after convergence shows here;
//! - 95 % confidence interval of a mean over seeds: the percentile bootstrap
//!   (Efron and Tibshirani 1993), 10,000 resamples with replacement from a
//!   fixed seed, so a table is the same every time it is made;
//! - path length: sum of the Euclidean lengths of the segments between
//!   consecutive positions, metres;
//! - total turning: sum over consecutive segments of the absolute change of
//!   the segment direction, wrapped to [-pi, pi], radians. Segments shorter
//!   than `min_segment` (default 1 mm) are skipped, since their direction is
//!   noise; the direction of the path's positions is used, not the odometry
//!   yaw, so turning on the spot is not counted and sideways drift is;
//! - turning per metre: total turning / path length (rad/m). A straight path
//!   scores 0; a circle of radius r scores 1/r.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Success rate over the last `n` entries (all of them when fewer);
/// `None` for an empty slice or `n == 0`.
pub fn success_rate_last(successes: &[bool], n: usize) -> Option<f64> {
    if successes.is_empty() || n == 0 {
        return None;
    }
    let tail = &successes[successes.len().saturating_sub(n)..];
    Some(tail.iter().filter(|&&s| s).count() as f64 / tail.len() as f64)
}

/// Options of [`convergence_index`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ConvergenceOptions {
    /// Episodes in the window (default: 20).
    pub window: usize,
    /// Fraction of the window that must succeed, 0..=1 (default: 0.9).
    pub fraction: f64,
}

impl Default for ConvergenceOptions {
    fn default() -> Self {
        Self {
            window: 20,
            fraction: 0.9,
        }
    }
}

/// Index (0-based, into `successes`) of the episode of convergence, or
/// `None` if no complete window reaches the fraction.
pub fn convergence_index(successes: &[bool], opts: ConvergenceOptions) -> Option<usize> {
    let w = opts.window;
    if w == 0 || successes.len() < w {
        return None;
    }
    // Integer threshold so that 0.9 * 20 = 18 is not lost to rounding.
    let need = (opts.fraction * w as f64 - 1e-9).ceil().max(0.0) as usize;
    let mut count = successes[..w].iter().filter(|&&s| s).count();
    for start in 0..=successes.len() - w {
        if start > 0 {
            count -= successes[start - 1] as usize;
            count += successes[start + w - 1] as usize;
        }
        if count >= need {
            return Some(start);
        }
    }
    None
}

/// The lowest success fraction of a complete `window` starting at index
/// `from` or later; `None` when no complete window starts there.
pub fn lowest_window_from(successes: &[bool], from: usize, window: usize) -> Option<f64> {
    if window == 0 || from + window > successes.len() {
        return None;
    }
    let mut count = successes[from..from + window].iter().filter(|&&s| s).count();
    let mut lowest = count;
    for start in from + 1..=successes.len() - window {
        count -= successes[start - 1] as usize;
        count += successes[start + window - 1] as usize;
        lowest = lowest.min(count);
    }
    Some(lowest as f64 / window as f64)
}

/// Percentile-bootstrap confidence interval `(low, high)` of the mean of
/// `values` at `level` (e.g. 0.95), from `resamples` resamples drawn with a
/// ChaCha8 RNG seeded by `seed`. `None` for fewer than 2 finite values.
pub fn bootstrap_mean_ci(values: &[f64], level: f64, resamples: usize, seed: u64) -> Option<(f64, f64)> {
    use rand::{Rng, SeedableRng};
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.len() < 2 || resamples == 0 {
        return None;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut means: Vec<f64> = (0..resamples)
        .map(|_| (0..v.len()).map(|_| v[rng.gen_range(0..v.len())]).sum::<f64>() / v.len() as f64)
        .collect();
    means.sort_by(f64::total_cmp);
    let tail = (1.0 - level.clamp(0.0, 1.0)) / 2.0;
    let at = |q: f64| means[((q * (resamples - 1) as f64).round() as usize).min(resamples - 1)];
    Some((at(tail), at(1.0 - tail)))
}

/// Trailing moving average: element `i` is the mean of
/// `values[i+1-window ..= i]` (fewer at the start). `window == 0` is read as 1.
pub fn rolling_mean(values: &[f64], window: usize) -> Vec<f64> {
    let w = window.max(1);
    let mut out = Vec::with_capacity(values.len());
    let mut sum = 0.0;
    for i in 0..values.len() {
        sum += values[i];
        if i >= w {
            sum -= values[i - w];
        }
        out.push(sum / (i + 1).min(w) as f64);
    }
    out
}

/// Trailing success rate, as [`rolling_mean`] of 0/1.
pub fn rolling_success(successes: &[bool], window: usize) -> Vec<f64> {
    let v: Vec<f64> = successes
        .iter()
        .map(|&s| if s { 1.0 } else { 0.0 })
        .collect();
    rolling_mean(&v, window)
}

/// Length of a polyline, metres.
pub fn path_length(points: &[[f64; 2]]) -> f64 {
    points
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

/// How much a path turns (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Smoothness {
    /// Sum of absolute heading changes, radians.
    pub total_turning_rad: f64,
    /// `total_turning_rad / length`, rad/m (0 for a path of zero length).
    pub turning_per_metre: f64,
    /// Path length, metres.
    pub length_m: f64,
}

/// Default `min_segment` of [`smoothness`]: 1 mm.
pub const MIN_SEGMENT_M: f64 = 1e-3;

/// Smoothness of a polyline; segments shorter than `min_segment` metres are
/// merged into the next (their direction is not trusted).
pub fn smoothness(points: &[[f64; 2]], min_segment: f64) -> Smoothness {
    let length_m = path_length(points);
    let mut total = 0.0;
    let mut prev_heading: Option<f64> = None;
    let mut anchor = match points.first() {
        Some(p) => *p,
        None => {
            return Smoothness {
                total_turning_rad: 0.0,
                turning_per_metre: 0.0,
                length_m,
            }
        }
    };
    for p in &points[1..] {
        let (dx, dy) = (p[0] - anchor[0], p[1] - anchor[1]);
        if dx.hypot(dy) < min_segment {
            continue;
        }
        let h = dy.atan2(dx);
        if let Some(ph) = prev_heading {
            total += wrap_angle(h - ph).abs();
        }
        prev_heading = Some(h);
        anchor = *p;
    }
    Smoothness {
        total_turning_rad: total,
        turning_per_metre: if length_m > 0.0 {
            total / length_m
        } else {
            0.0
        },
        length_m,
    }
}

/// Wraps an angle to [-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let mut x = (a + PI).rem_euclid(2.0 * PI) - PI;
    if x == -PI && a > 0.0 {
        x = PI;
    }
    x
}

/// Mean and sample standard deviation over seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanSd {
    pub mean: f64,
    /// Sample standard deviation (n - 1 in the denominator); `None` for n < 2.
    pub sd: Option<f64>,
    pub n: usize,
}

impl MeanSd {
    /// `None` for an empty slice; non-finite values are skipped.
    pub fn of(values: &[f64]) -> Option<Self> {
        let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        let n = v.len();
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = (n >= 2)
            .then(|| (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt());
        Some(Self { mean, sd, n })
    }

    /// `"m ± s"` with `decimals` decimals (`"m"` alone when n < 2).
    pub fn format(&self, decimals: usize) -> String {
        match self.sd {
            Some(sd) => format!("{:.*} ± {:.*}", decimals, self.mean, decimals, sd),
            None => format!("{:.*}", decimals, self.mean),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flags(s: &str) -> Vec<bool> {
        s.chars().map(|c| c == '1').collect()
    }

    #[test]
    fn lowest_window_after_a_start() {
        let s = flags("0011101111");
        assert_eq!(lowest_window_from(&s, 2, 4), Some(0.75)); // 1110, 1101, 1011, 0111, 1111
        assert_eq!(lowest_window_from(&s, 6, 4), Some(1.0));
        assert_eq!(lowest_window_from(&s, 0, 3), Some(1.0 / 3.0)); // 001
        assert_eq!(lowest_window_from(&s, 7, 4), None);
        assert_eq!(lowest_window_from(&s, 0, 0), None);
    }

    #[test]
    fn bootstrap_interval_brackets_the_mean_and_narrows_with_agreement() {
        let v = [0.9, 1.0, 0.8, 0.95, 0.85, 1.0, 0.7, 0.9, 0.95, 1.0];
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let (lo, hi) = bootstrap_mean_ci(&v, 0.95, 10_000, 1).unwrap();
        assert!(lo < mean && mean < hi && lo >= 0.7 && hi <= 1.0, "{lo} {mean} {hi}");
        // Same seed, same interval; identical values, a point.
        assert_eq!(bootstrap_mean_ci(&v, 0.95, 10_000, 1), Some((lo, hi)));
        assert_eq!(bootstrap_mean_ci(&[0.5; 6], 0.95, 1000, 3), Some((0.5, 0.5)));
        // A wider spread gives a wider interval.
        let wide: Vec<f64> = v.iter().map(|x| 2.0 * x - mean).collect();
        let (wl, wh) = bootstrap_mean_ci(&wide, 0.95, 10_000, 1).unwrap();
        assert!(wh - wl > 1.5 * (hi - lo));
        assert_eq!(bootstrap_mean_ci(&[1.0], 0.95, 100, 1), None);
    }

    #[test]
    fn success_rate_over_the_tail() {
        let s = flags("0001101");
        assert_eq!(success_rate_last(&s, 4), Some(0.75)); // 1101
        assert_eq!(success_rate_last(&s, 100), Some(3.0 / 7.0));
        assert_eq!(success_rate_last(&s, 0), None);
        assert_eq!(success_rate_last(&[], 5), None);
    }

    #[test]
    fn convergence_is_the_first_complete_window() {
        let o = ConvergenceOptions {
            window: 4,
            fraction: 0.75,
        };
        // windows: 0100(1) 1001(2) 0011(2) 0111(3) -> start index 3
        assert_eq!(convergence_index(&flags("0100111"), o), Some(3));
        // the all-success tail "11" is no complete window: not converged
        assert_eq!(convergence_index(&flags("0000011"), o), None);
        assert_eq!(convergence_index(&flags("111"), o), None);
        assert_eq!(convergence_index(&flags("1111"), o), Some(0));
    }

    #[test]
    fn convergence_default_needs_18_of_20() {
        let d = ConvergenceOptions::default();
        // 5 failures, 17 successes, 3 failures: no 20-window holds 18
        let mut s = vec![false; 5];
        s.extend(vec![true; 17]);
        s.extend(vec![false; 3]);
        assert_eq!(convergence_index(&s, d), None);
        // 5 failures, 18 successes (indices 5..=22), 2 failures: windows
        // starting at 0, 1, 2 hold 15, 16, 17; the one at 3 (3..=22) holds 18
        let mut t = vec![false; 5];
        t.extend(vec![true; 18]);
        t.extend(vec![false; 2]);
        assert_eq!(convergence_index(&t, d), Some(3));
    }

    /// The trainer's `rl::has_converged` (which switches
    /// `agent.after_convergence` on) and this module's definition agree.
    #[test]
    fn the_trainers_convergence_is_the_reports() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let record = |goal: bool| crate::rl::EpisodeRecord {
            episode: 0,
            steps: 1,
            total_reward: 0.0,
            outcome: if goal { crate::rl::Outcome::Goal } else { crate::rl::Outcome::Collision },
            epsilon: 0.0,
            mean_loss: None,
            wall_time_s: 0.0,
            env_steps_per_s: 0.0,
            path_length_m: 0.0,
            learn_steps: 0,
            end_pose: None,
            steps_since_random: None,
        };
        let mut both = [0, 0];
        for _ in 0..400 {
            let p = rng.gen_range(0.6..1.0);
            let s: Vec<bool> = (0..rng.gen_range(0..60)).map(|_| rng.gen_bool(p)).collect();
            let records: Vec<_> = s.iter().map(|&g| record(g)).collect();
            let report = convergence_index(&s, ConvergenceOptions::default()).is_some();
            assert_eq!(crate::rl::has_converged(&records), report, "{s:?}");
            both[report as usize] += 1;
        }
        assert!(both[0] > 50 && both[1] > 50, "both answers tried: {both:?}");
    }

    #[test]
    fn rolling_mean_by_hand() {
        let r = rolling_mean(&[1.0, 2.0, 3.0, 4.0, 10.0], 3);
        assert_eq!(r, vec![1.0, 1.5, 2.0, 3.0, 17.0 / 3.0]);
        assert_eq!(rolling_mean(&[2.0, 4.0], 0), vec![2.0, 4.0]);
        assert_eq!(rolling_success(&flags("1010"), 2), vec![1.0, 0.5, 0.5, 0.5]);
    }

    #[test]
    fn length_and_smoothness_by_hand() {
        // an L: 3 m east, then 4 m north; one quarter turn
        let l = [[0.0, 0.0], [1.0, 0.0], [3.0, 0.0], [3.0, 4.0]];
        assert!((path_length(&l) - 7.0).abs() < 1e-12);
        let s = smoothness(&l, MIN_SEGMENT_M);
        assert!((s.total_turning_rad - PI / 2.0).abs() < 1e-12);
        assert!((s.turning_per_metre - PI / 14.0).abs() < 1e-12);
        // zig-zag: +45 deg, -45 deg, +45 deg -> turns of 90 deg twice
        let z = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]];
        assert!((smoothness(&z, MIN_SEGMENT_M).total_turning_rad - PI).abs() < 1e-12);
        // a tiny jitter segment is merged, not counted as a turn
        let j = [[0.0, 0.0], [1.0, 0.0], [1.0, 1e-5], [2.0, 0.0]];
        let sj = smoothness(&j, MIN_SEGMENT_M);
        assert!(sj.total_turning_rad < 1e-4, "{sj:?}");
        // turning across the +-pi seam is the short way round
        let back = [[0.0, 0.0], [-1.0, 0.01], [-2.0, -0.01]];
        assert!(smoothness(&back, MIN_SEGMENT_M).total_turning_rad < 0.03);
        assert_eq!(smoothness(&[], MIN_SEGMENT_M).total_turning_rad, 0.0);
    }

    #[test]
    fn circle_turning_per_metre_is_curvature() {
        let r = 0.5;
        let pts: Vec<[f64; 2]> = (0..=400)
            .map(|i| {
                let a = i as f64 / 400.0 * 2.0 * PI;
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        let s = smoothness(&pts, MIN_SEGMENT_M);
        assert!((s.turning_per_metre - 1.0 / r).abs() < 0.01, "{s:?}");
    }

    #[test]
    fn wrap() {
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(-3.0 * PI / 2.0) - PI / 2.0).abs() < 1e-12);
        assert_eq!(wrap_angle(0.25), 0.25);
    }

    #[test]
    fn mean_and_sd_by_hand() {
        let m = MeanSd::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
        assert_eq!(m.mean, 5.0);
        // sum of squares 32, n - 1 = 7
        assert!((m.sd.unwrap() - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
        assert_eq!(m.n, 8);
        let one = MeanSd::of(&[3.0, f64::NAN]).unwrap();
        assert_eq!((one.mean, one.sd, one.n), (3.0, None, 1));
        assert_eq!(one.format(1), "3.0");
        assert_eq!(MeanSd::of(&[1.0, 3.0]).unwrap().format(2), "2.00 ± 1.41");
        assert!(MeanSd::of(&[]).is_none());
    }
}
