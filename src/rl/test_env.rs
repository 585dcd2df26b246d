//! A kinematic 2D robot for learning tests (until `rl::SimEnv` over
//! `sim::Simulator` exists): exact unicycle integration over a 0.2 s control
//! period, a square arena with walls, circular obstacles, a 72-ray 360-degree
//! laser cast analytically, and contact when the 0.105 m footprint touches
//! anything. Deterministic, no noise.

use super::env::{Observation, RobotEnv};
use super::error::EnvError;
use crate::model::Pose2;
use std::f64::consts::PI;

pub(crate) struct KinematicEnv {
    pub half_size: f64,
    pub obstacles: Vec<(f64, f64, f64)>,
    pub pose: Pose2,
    pub time: f64,
    pub period: f64,
    pub radius: f64,
    pub rays: usize,
    pub range_max: f32,
    pending: Option<(f64, f64)>,
}

impl KinematicEnv {
    /// An arena of `size` x `size` metres centred on the origin.
    pub fn new(size: f64, obstacles: Vec<(f64, f64, f64)>) -> Self {
        Self {
            half_size: size / 2.0,
            obstacles,
            pose: Pose2::default(),
            time: 0.0,
            period: 0.2,
            radius: 0.105,
            rays: 72,
            range_max: 3.5,
            pending: None,
        }
    }

    fn cast(&self, angle: f64) -> f64 {
        let (ox, oy) = (self.pose.x, self.pose.y);
        let (dx, dy) = (angle.cos(), angle.sin());
        let mut best = f64::INFINITY;
        // Walls x = +-h, y = +-h.
        let h = self.half_size;
        for (d, o) in [(dx, ox), (dy, oy)] {
            if d.abs() > 1e-12 {
                for wall in [-h, h] {
                    let t = (wall - o) / d;
                    if t > 0.0 {
                        best = best.min(t);
                    }
                }
            }
        }
        for &(cx, cy, r) in &self.obstacles {
            // |o + t d - c|^2 = r^2
            let (fx, fy) = (ox - cx, oy - cy);
            let b = fx * dx + fy * dy;
            let c = fx * fx + fy * fy - r * r;
            let disc = b * b - c;
            if disc >= 0.0 {
                let t = -b - disc.sqrt();
                if t > 0.0 {
                    best = best.min(t);
                }
            }
        }
        best
    }

    fn contact(&self) -> bool {
        let h = self.half_size - self.radius;
        if self.pose.x.abs() > h || self.pose.y.abs() > h {
            return true;
        }
        self.obstacles
            .iter()
            .any(|&(cx, cy, r)| (self.pose.x - cx).hypot(self.pose.y - cy) < r + self.radius)
    }

    fn observe(&self) -> Observation {
        let inc = 2.0 * PI / self.rays as f64;
        let ranges = (0..self.rays)
            .map(|i| {
                let r = self.cast(self.pose.yaw + i as f64 * inc);
                if r > self.range_max as f64 {
                    f32::INFINITY
                } else {
                    r as f32
                }
            })
            .collect();
        Observation {
            ranges,
            angle_min: 0.0,
            angle_increment: inc as f32,
            range_max: self.range_max,
            pose: self.pose,
            collided: self.contact(),
            time: self.time,
        }
    }
}

impl RobotEnv for KinematicEnv {
    fn reset(&mut self, start: Pose2, _goal: [f64; 2]) -> Result<Observation, EnvError> {
        self.pose = start;
        self.time = 0.0;
        Ok(self.observe())
    }

    fn start_step(&mut self, v: f64, w: f64) -> Result<(), EnvError> {
        self.pending = Some((v, w));
        Ok(())
    }

    fn finish_step(&mut self) -> Result<Observation, EnvError> {
        let Some((v, w)) = self.pending.take() else {
            return Err(EnvError::InvalidObservation { reason: "finish_step without start_step".into() });
        };
        let dt = self.period;
        let th = self.pose.yaw;
        if w.abs() > 1e-9 {
            self.pose.x += v / w * ((th + w * dt).sin() - th.sin());
            self.pose.y -= v / w * ((th + w * dt).cos() - th.cos());
        } else {
            self.pose.x += v * dt * th.cos();
            self.pose.y += v * dt * th.sin();
        }
        self.pose.yaw = super::state::wrap_angle(th + w * dt);
        self.time += dt;
        Ok(self.observe())
    }
}
