//! The state vector of Section III.A: 12 laser sector minima over the front
//! 180 degrees, the distance to the goal `D_g` and the goal bearing `theta_g`.
//!
//! Works with a scan of any size and field of view. Ranges are cleaned as a
//! Gazebo user expects: `+inf` (no return) and `NaN` become `range_max`;
//! `-inf` (REP 117: closer than the sensor can measure) becomes 0 so that it
//! counts as an obstacle touching the sensor; everything is capped at
//! `range_max`.

use super::env::Observation;
use super::error::{EnvError, RlError};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// How the state vector is built and presented to the network.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StateConfig {
    /// Number of laser sectors (default: `12`, Section III.A).
    pub sectors: usize,
    /// Field of view split into the sectors, degrees, centred on the robot's
    /// heading (default: `180`, Section III.A: sectors of 15 degrees from -90
    /// to +90 degrees).
    pub fov_deg: f64,
    /// Normalise the network input: ranges / `range_max`, `D_g` /
    /// `distance_scale`, `theta_g` / pi (default: `true`). The paper defines
    /// the raw vector; scaling keeps all inputs near [-1, 1], which Adam at
    /// lr 1e-4 needs to learn at a useful speed.
    pub normalize: bool,
    /// Distance that maps to 1.0 in the normalised input, metres
    /// (default: `5.0`, about the start-goal distance in the paper's worlds).
    pub distance_scale: f64,
}

impl Default for StateConfig {
    fn default() -> Self {
        Self {
            sectors: 12,
            fov_deg: 180.0,
            normalize: true,
            distance_scale: 5.0,
        }
    }
}

impl StateConfig {
    /// Length of the state vector: sectors + `D_g` + `theta_g`.
    pub fn dim(&self) -> usize {
        self.sectors + 2
    }

    /// Checks the values.
    pub fn validate(&self) -> Result<(), RlError> {
        if self.sectors == 0 || self.sectors > 255 {
            return Err(RlError::config(
                "state.sectors",
                self.sectors,
                "must be between 1 and 255",
            ));
        }
        if !(self.fov_deg > 0.0 && self.fov_deg <= 360.0) {
            return Err(RlError::config(
                "state.fov_deg",
                self.fov_deg,
                "must be in (0, 360]",
            ));
        }
        if !(self.distance_scale.is_finite() && self.distance_scale > 0.0) {
            return Err(RlError::config(
                "state.distance_scale",
                self.distance_scale,
                "must be positive",
            ));
        }
        Ok(())
    }
}

/// Quantities derived from one observation that the reward needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Features {
    /// Distance from the robot to the goal, metres (`D_g`).
    pub goal_distance: f64,
    /// Bearing of the goal in the robot frame, radians in [-pi, pi]
    /// (`theta_g`, counter-clockwise positive).
    pub goal_bearing: f64,
    /// Smallest cleaned range over the whole scan, metres (`min_x` of Eq. 5
    /// with `reward.collision_rays: scan`).
    pub min_range: f32,
    /// Smallest of the state's sector readings, metres: the laser the agent
    /// sees (`min_x` with `reward.collision_rays: state`).
    pub min_state: f32,
}

/// Which sector each ray of a given scan layout falls into. Rebuilt only when
/// the scan geometry changes, so building a state allocates nothing.
#[derive(Debug, Clone)]
struct ScanLayout {
    n: usize,
    angle_min: u32,
    angle_increment: u32,
    /// Sector index per ray, `u8::MAX` when the ray is outside the field of view.
    sector_of_ray: Vec<u8>,
    /// Per sector: `None` when some ray falls in it, else the ray nearest to
    /// its centre (its value stands in for the sector).
    fallback: Vec<Option<usize>>,
}

/// Builds state vectors from observations.
#[derive(Debug, Clone)]
pub struct StateBuilder {
    cfg: StateConfig,
    layout: Option<ScanLayout>,
}

/// Wraps an angle to [-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let mut w = (a + PI).rem_euclid(2.0 * PI) - PI;
    // rem_euclid can return exactly 2*pi for tiny negative inputs.
    if w > PI {
        w -= 2.0 * PI;
    }
    w
}

/// Cleans one range: `+inf`/`NaN` -> `range_max`, `-inf`/negative -> 0,
/// capped at `range_max`.
fn clean_range(r: f32, range_max: f32) -> f32 {
    if r.is_nan() {
        range_max
    } else if r <= 0.0 {
        0.0
    } else {
        r.min(range_max)
    }
}

impl StateBuilder {
    /// A builder for the given (validated) configuration.
    pub fn new(cfg: StateConfig) -> Result<Self, RlError> {
        cfg.validate()?;
        Ok(Self { cfg, layout: None })
    }

    /// The configuration.
    pub fn config(&self) -> &StateConfig {
        &self.cfg
    }

    /// Length of the state vector.
    pub fn dim(&self) -> usize {
        self.cfg.dim()
    }

    fn layout_for(&mut self, obs: &Observation) -> &ScanLayout {
        let n = obs.ranges.len();
        let key = (n, obs.angle_min.to_bits(), obs.angle_increment.to_bits());
        let stale = match &self.layout {
            Some(l) => (l.n, l.angle_min, l.angle_increment) != key,
            None => true,
        };
        if stale {
            self.layout = Some(Self::make_layout(&self.cfg, obs));
        }
        // Just set above when it was missing.
        match &self.layout {
            Some(l) => l,
            None => unreachable!("layout set above"),
        }
    }

    fn make_layout(cfg: &StateConfig, obs: &Observation) -> ScanLayout {
        let n = obs.ranges.len();
        let half = cfg.fov_deg.to_radians() / 2.0;
        let width = 2.0 * half / cfg.sectors as f64;
        let ray_angle =
            |i: usize| wrap_angle(obs.angle_min as f64 + i as f64 * obs.angle_increment as f64);
        let mut sector_of_ray = vec![u8::MAX; n];
        let mut seen = vec![false; cfg.sectors];
        for (i, slot) in sector_of_ray.iter_mut().enumerate() {
            let a = ray_angle(i);
            // Tolerance for rays that sit on a sector boundary up to rounding
            // (a 1-degree scan has rays at exactly -75, -60, ... degrees).
            const TOL: f64 = 1e-6;
            if a < -half - TOL || a > half + TOL {
                continue;
            }
            let k = (((a + half) / width) + TOL).floor().max(0.0) as usize;
            let k = k.min(cfg.sectors - 1);
            *slot = k as u8;
            seen[k] = true;
        }
        let fallback = (0..cfg.sectors)
            .map(|k| {
                if seen[k] || n == 0 {
                    return None;
                }
                let centre = -half + (k as f64 + 0.5) * width;
                (0..n).min_by(|&i, &j| {
                    let di = wrap_angle(ray_angle(i) - centre).abs();
                    let dj = wrap_angle(ray_angle(j) - centre).abs();
                    di.total_cmp(&dj)
                })
            })
            .collect();
        ScanLayout {
            n,
            angle_min: obs.angle_min.to_bits(),
            angle_increment: obs.angle_increment.to_bits(),
            sector_of_ray,
            fallback,
        }
    }

    /// Builds the raw state (the paper's 14-vector: sector minima in metres,
    /// `D_g` in metres, `theta_g` in radians) into `raw` and the network input
    /// (normalised if configured) into `input`. Both must have length
    /// [`Self::dim`].
    pub fn build(
        &mut self,
        obs: &Observation,
        goal: [f64; 2],
        raw: &mut [f32],
        input: &mut [f32],
    ) -> Result<Features, RlError> {
        let dim = self.dim();
        if raw.len() != dim {
            return Err(RlError::Dimension {
                what: "raw state buffer",
                expected: dim,
                got: raw.len(),
            });
        }
        if input.len() != dim {
            return Err(RlError::Dimension {
                what: "network input buffer",
                expected: dim,
                got: input.len(),
            });
        }
        if obs.ranges.is_empty() {
            return Err(EnvError::InvalidObservation {
                reason: "laser scan has no rays".into(),
            }
            .into());
        }
        let range_max = obs.range_max;
        if !(range_max.is_finite() && range_max > 0.0) {
            return Err(EnvError::InvalidObservation {
                reason: format!("laser range_max = {range_max} is not a positive number"),
            }
            .into());
        }
        if !(obs.pose.x.is_finite() && obs.pose.y.is_finite() && obs.pose.yaw.is_finite()) {
            return Err(EnvError::InvalidObservation {
                reason: format!("non-finite robot pose {:?}", obs.pose),
            }
            .into());
        }
        if !obs.angle_min.is_finite() || !obs.angle_increment.is_finite() {
            return Err(EnvError::InvalidObservation {
                reason: format!(
                    "non-finite scan angles: angle_min = {}, angle_increment = {}",
                    obs.angle_min, obs.angle_increment
                ),
            }
            .into());
        }
        let sectors = self.cfg.sectors;
        let layout = self.layout_for(obs);
        let sector_raw = &mut raw[..sectors];
        sector_raw.fill(f32::INFINITY);
        let mut min_range = f32::INFINITY;
        for (&r, &k) in obs.ranges.iter().zip(&layout.sector_of_ray) {
            let r = clean_range(r, range_max);
            min_range = min_range.min(r);
            if let Some(slot) = sector_raw.get_mut(k as usize) {
                *slot = slot.min(r);
            }
        }
        for (slot, fb) in sector_raw.iter_mut().zip(&layout.fallback) {
            if let Some(i) = fb {
                *slot = clean_range(obs.ranges[*i], range_max);
            }
        }
        let dx = goal[0] - obs.pose.x;
        let dy = goal[1] - obs.pose.y;
        let goal_distance = dx.hypot(dy);
        let goal_bearing = wrap_angle(dy.atan2(dx) - obs.pose.yaw);
        raw[sectors] = goal_distance as f32;
        raw[sectors + 1] = goal_bearing as f32;
        if self.cfg.normalize {
            for (dst, &src) in input[..sectors].iter_mut().zip(&raw[..sectors]) {
                *dst = src / range_max;
            }
            input[sectors] = (goal_distance / self.cfg.distance_scale) as f32;
            input[sectors + 1] = (goal_bearing / PI) as f32;
        } else {
            input.copy_from_slice(raw);
        }
        let min_state = raw[..sectors].iter().copied().fold(f32::INFINITY, f32::min);
        Ok(Features {
            goal_distance,
            goal_bearing,
            min_range,
            min_state,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Pose2;

    fn obs(ranges: Vec<f32>, angle_min: f32, inc: f32) -> Observation {
        Observation {
            ranges,
            angle_min,
            angle_increment: inc,
            range_max: 3.5,
            pose: Pose2::new(0.0, 0.0, 0.0),
            collided: false,
            time: 0.0,
        }
    }

    fn build(b: &mut StateBuilder, o: &Observation, goal: [f64; 2]) -> (Vec<f32>, Vec<f32>, Features) {
        let mut raw = vec![0.0; b.dim()];
        let mut input = vec![0.0; b.dim()];
        let f = b.build(o, goal, &mut raw, &mut input).unwrap();
        (raw, input, f)
    }

    #[test]
    fn wrap_angle_range() {
        for k in -20..=20 {
            let a = k as f64 * 0.7;
            let w = wrap_angle(a);
            assert!((-PI..=PI).contains(&w), "{a} -> {w}");
            assert!((a.sin() - w.sin()).abs() < 1e-9 && (a.cos() - w.cos()).abs() < 1e-9);
        }
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn turtlebot_360_scan_sectors() {
        // TurtleBot3 LDS: 360 rays, 0..2pi, 1 degree apart. Put a distinct
        // value in each front ray so every sector minimum is known.
        let n = 360;
        let inc = (2.0 * std::f32::consts::PI) / n as f32;
        let mut ranges = vec![3.0f32; n];
        // Sector 0 covers [-90, -75) degrees = rays 270..285.
        ranges[280] = 0.5;
        // Sector 6 covers [0, 15) = rays 0..15; ray 14 is inside.
        ranges[14] = 0.7;
        // Ray 15 (exactly 15 degrees) belongs to sector 7, not 6.
        ranges[15] = 0.9;
        // Sector 11 covers [75, 90]; ray 90 (exactly +90) is included.
        ranges[90] = 1.1;
        // A ray behind the robot changes no sector but is a collision range.
        ranges[180] = 0.1;
        let o = obs(ranges, 0.0, inc);
        let mut b = StateBuilder::new(StateConfig::default()).unwrap();
        let (raw, _, f) = build(&mut b, &o, [1.0, 0.0]);
        assert_eq!(raw.len(), 14);
        assert_eq!(raw[0], 0.5);
        assert_eq!(raw[6], 0.7);
        assert_eq!(raw[7], 0.9);
        assert_eq!(raw[11], 1.1);
        for k in [1, 2, 3, 4, 5, 8, 9, 10] {
            assert_eq!(raw[k], 3.0, "sector {k}");
        }
        assert_eq!(f.min_range, 0.1);
        assert!((raw[12] - 1.0).abs() < 1e-6);
        assert!(raw[13].abs() < 1e-6);
    }

    #[test]
    fn non_finite_ranges_cleaned() {
        let n = 12;
        let inc = (PI / 12.0) as f32;
        let start = (-PI / 2.0 + PI / 24.0) as f32; // one ray per sector centre
        let mut ranges = vec![2.0f32; n];
        ranges[0] = f32::INFINITY;
        ranges[1] = f32::NAN;
        ranges[2] = f32::NEG_INFINITY;
        ranges[3] = 10.0;
        let o = obs(ranges, start, inc);
        let mut b = StateBuilder::new(StateConfig::default()).unwrap();
        let (raw, input, f) = build(&mut b, &o, [0.0, 2.0]);
        assert_eq!(&raw[..5], &[3.5, 3.5, 0.0, 3.5, 2.0]);
        assert_eq!(f.min_range, 0.0);
        // Normalised input: ranges / range_max, D_g / 5, theta / pi.
        assert_eq!(input[0], 1.0);
        assert!((input[4] - 2.0 / 3.5).abs() < 1e-6);
        assert!((input[12] - 0.4).abs() < 1e-6);
        assert!((input[13] - 0.5).abs() < 1e-6);
    }

    #[test]
    fn sparse_scan_uses_nearest_ray() {
        // Only three rays: -60, 0, +60 degrees. Sectors without a ray take the
        // value of the ray nearest to their centre.
        let o = obs(vec![1.0, 2.0, 3.0], (-PI / 3.0) as f32, (PI / 3.0) as f32);
        let mut b = StateBuilder::new(StateConfig::default()).unwrap();
        let (raw, _, _) = build(&mut b, &o, [1.0, 0.0]);
        // Sector 0 centre -82.5 deg -> nearest ray -60 (1.0);
        // sector 2 [-60, -45) holds the -60 ray itself; sector 5 centre -7.5 -> ray 0 (2.0);
        // sector 11 centre 82.5 -> ray +60 (3.0).
        assert_eq!(raw[0], 1.0);
        assert_eq!(raw[2], 1.0);
        assert_eq!(raw[5], 2.0);
        assert_eq!(raw[6], 2.0);
        assert_eq!(raw[11], 3.0);
        assert_eq!(raw[10], 3.0);
    }

    #[test]
    fn goal_bearing_in_robot_frame() {
        let mut o = obs(vec![1.0; 10], -1.0, 0.2);
        // Robot at (1, 1) facing +y; goal at (0, 1) is to its left (+90 deg).
        o.pose = Pose2::new(1.0, 1.0, PI / 2.0);
        let mut b = StateBuilder::new(StateConfig { normalize: false, ..Default::default() }).unwrap();
        let (raw, input, f) = build(&mut b, &o, [0.0, 1.0]);
        assert!((f.goal_bearing - PI / 2.0).abs() < 1e-12);
        assert!((f.goal_distance - 1.0).abs() < 1e-12);
        assert_eq!(raw, input);
        // Goal behind and slightly right: bearing near -pi, wrapped.
        o.pose = Pose2::new(0.0, 0.0, 0.0);
        let (_, _, f) = build(&mut b, &o, [-1.0, -1e-3]);
        assert!(f.goal_bearing < -3.0 && f.goal_bearing >= -PI);
    }

    #[test]
    fn layout_rebuilt_when_geometry_changes() {
        let mut b = StateBuilder::new(StateConfig::default()).unwrap();
        let o1 = obs(vec![1.0; 360], 0.0, (2.0 * PI / 360.0) as f32);
        let (r1, _, _) = build(&mut b, &o1, [1.0, 0.0]);
        let mut ranges = vec![3.0; 5];
        ranges[2] = 0.4; // the ray at 0 degrees
        let o2 = obs(ranges, (-PI / 2.0) as f32, (PI / 4.0) as f32);
        let (r2, _, _) = build(&mut b, &o2, [1.0, 0.0]);
        assert!(r1[..12].iter().all(|&v| v == 1.0));
        assert_eq!(r2[6], 0.4);
        assert_eq!(r2[0], 3.0);
    }

    #[test]
    fn bad_observations_are_errors() {
        let mut b = StateBuilder::new(StateConfig::default()).unwrap();
        let mut raw = vec![0.0; 14];
        let mut input = vec![0.0; 14];
        let empty = obs(vec![], 0.0, 0.1);
        assert!(matches!(
            b.build(&empty, [0.0, 0.0], &mut raw, &mut input),
            Err(RlError::Env(EnvError::InvalidObservation { .. }))
        ));
        let mut bad = obs(vec![1.0], 0.0, 0.1);
        bad.range_max = f32::NAN;
        assert!(b.build(&bad, [0.0, 0.0], &mut raw, &mut input).is_err());
        let ok = obs(vec![1.0], 0.0, 0.1);
        let mut short = vec![0.0; 3];
        assert!(matches!(
            b.build(&ok, [0.0, 0.0], &mut short, &mut input),
            Err(RlError::Dimension { .. })
        ));
    }
}
