//! The world models a simulator holds, in the order loaded or added: each
//! one's description (its pose kept current), its static shapes in the
//! Bullet world, the pose it returns to on reset and what moves it now (see
//! `super::motion`).

use super::convert::{iso_is_finite, to_pose, to_primitive};
use super::motion::{start_script, Moving};
use super::SimError;
use crate::bullet::{BulletWorld, ObjectHandle};
use crate::model::{ConstantTwist, WorldModel};
use nalgebra::{Isometry3, Vector3};

/// One collision shape of a model, as placed in the Bullet world.
#[derive(Debug, Clone)]
pub(super) struct ShapePart {
    handle: ObjectHandle,
    pub(super) collision: String,
    /// Shape pose in the model frame.
    local: Isometry3<f64>,
}

#[derive(Debug, Clone)]
struct ModelEntry {
    /// The description, with `pose` kept current.
    desc: WorldModel,
    /// Pose to return to on reset (as loaded or spawned).
    initial_pose: Isometry3<f64>,
    parts: Vec<ShapePart>,
    /// What moves it now, if anything (see `super::motion`).
    moving: Option<Moving>,
}

/// The simulator's world models; every call that changes a shape's pose
/// takes the Bullet world that holds it.
#[derive(Debug, Default)]
pub(super) struct ModelSet {
    entries: Vec<ModelEntry>,
    /// Models with a motion in force (the step skips motion work when 0).
    n_moving: usize,
}

impl ModelSet {
    /// True when some model moves (a script or a commanded twist).
    pub(super) fn has_moving(&self) -> bool {
        self.n_moving > 0
    }

    /// The name of the model, and its shape, that Bullet object `object`
    /// belongs to.
    pub(super) fn owner(&self, object: ObjectHandle) -> Option<(&String, &ShapePart)> {
        self.entries.iter().find_map(|m| {
            m.parts
                .iter()
                .find(|p| p.handle == object)
                .map(|p| (&m.desc.name, p))
        })
    }

    /// Adds `m` with its shapes as static obstacles in `bullet`, its motion
    /// (if any) started at `now_ns` from episode `epoch`'s draws of `seed`.
    /// Names must be unique and differ from `robot_name`.
    pub(super) fn add(
        &mut self,
        bullet: &mut BulletWorld,
        m: &WorldModel,
        robot_name: &str,
        seed: u64,
        epoch: u64,
        now_ns: u64,
    ) -> Result<(), SimError> {
        if m.name == robot_name || self.entries.iter().any(|e| e.desc.name == m.name) {
            return Err(SimError::DuplicateModel {
                name: m.name.clone(),
            });
        }
        if !iso_is_finite(&m.pose) {
            return Err(SimError::NonFinitePose {
                name: m.name.clone(),
            });
        }
        if let Some(spec) = &m.motion {
            spec.validate().map_err(|source| SimError::Motion { model: m.name.clone(), source })?;
        }
        let mut parts: Vec<ShapePart> = Vec::with_capacity(m.collisions.len());
        for c in &m.collisions {
            match bullet.add_static(&to_primitive(&c.shape), &to_pose(&(m.pose * c.pose))) {
                Ok(handle) => parts.push(ShapePart {
                    handle,
                    collision: c.name.clone(),
                    local: c.pose,
                }),
                Err(source) => {
                    for p in &parts {
                        // Just added, so removal cannot fail; nothing to report if it did.
                        let _ = bullet.remove(p.handle);
                    }
                    return Err(SimError::Shape {
                        model: m.name.clone(),
                        collision: c.name.clone(),
                        source,
                    });
                }
            }
        }
        let moving = m
            .motion
            .as_ref()
            .map(|spec| start_script(spec, &m.pose, seed, &m.name, epoch, now_ns));
        self.entries.push(ModelEntry {
            desc: m.clone(),
            initial_pose: m.pose,
            parts,
            moving: None,
        });
        if let Some(mv) = moving {
            let i = self.entries.len() - 1;
            let pose = mv.pose_at(now_ns);
            self.entries[i].moving = Some(mv);
            self.n_moving += 1;
            self.place(bullet, i, pose);
        }
        Ok(())
    }

    /// Removes a model and its shapes.
    pub(super) fn remove(&mut self, bullet: &mut BulletWorld, name: &str) -> Result<(), SimError> {
        let i = self.index_of(name)?;
        let entry = self.entries.remove(i);
        if entry.moving.is_some() {
            self.n_moving -= 1;
        }
        for p in &entry.parts {
            bullet.remove(p.handle)?;
        }
        Ok(())
    }

    /// Places model `name` at `twist.origin` and lets it drift at `twist`
    /// from `now_ns` on (a zero twist: it stands there); its script, if
    /// any, waits for the next reset.
    pub(super) fn set_twist(
        &mut self,
        bullet: &mut BulletWorld,
        name: &str,
        twist: ConstantTwist,
        now_ns: u64,
    ) -> Result<(), SimError> {
        let i = self.index_of(name)?;
        let pose = twist.origin;
        let was_moving = self.entries[i].moving.is_some();
        let now_moving = !twist.is_zero();
        self.entries[i].moving = now_moving.then_some(Moving::Twist { twist, since_ns: now_ns });
        match (was_moving, now_moving) {
            (false, true) => self.n_moving += 1,
            (true, false) => self.n_moving -= 1,
            _ => {}
        }
        self.place(bullet, i, pose);
        Ok(())
    }

    /// A model's world-frame linear (m/s) and angular (rad/s) velocity at
    /// `now_ns`: zero for one standing still, `None` for an unknown name.
    pub(super) fn twist(&self, name: &str, now_ns: u64) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let e = self.entries.iter().find(|e| e.desc.name == name)?;
        Some(e.moving.as_ref().map_or((Vector3::zeros(), Vector3::zeros()), |m| m.velocity_at(now_ns)))
    }

    /// Moves every moving model to its pose at `now_ns`.
    pub(super) fn move_all(&mut self, bullet: &mut BulletWorld, now_ns: u64) {
        for i in 0..self.entries.len() {
            if let Some(m) = &self.entries[i].moving {
                let pose = m.pose_at(now_ns);
                self.place(bullet, i, pose);
            }
        }
    }

    /// Puts every model back at its initial pose.
    pub(super) fn return_to_initial_poses(&mut self, bullet: &mut BulletWorld) {
        for i in 0..self.entries.len() {
            let initial = self.entries[i].initial_pose;
            self.place(bullet, i, initial);
        }
    }

    /// (Re)starts every model's own motion at `now_ns`, from its initial
    /// pose, drawing from episode `epoch`'s streams of `seed`; commanded
    /// twists end.
    pub(super) fn restart_motions(&mut self, bullet: &mut BulletWorld, seed: u64, epoch: u64, now_ns: u64) {
        self.n_moving = 0;
        for i in 0..self.entries.len() {
            let pose = {
                let e = &mut self.entries[i];
                e.moving = e.desc.motion.as_ref().map(|spec| start_script(spec, &e.initial_pose, seed, &e.desc.name, epoch, now_ns));
                e.moving.as_ref().map(|m| m.pose_at(now_ns))
            };
            if let Some(pose) = pose {
                self.n_moving += 1;
                self.place(bullet, i, pose);
            }
        }
    }

    fn place(&mut self, bullet: &mut BulletWorld, i: usize, pose: Isometry3<f64>) {
        let entry = &mut self.entries[i];
        entry.desc.pose = pose;
        for p in &entry.parts {
            if let Err(e) = bullet.set_pose(p.handle, &to_pose(&(pose * p.local))) {
                // Handles are ours and poses finite, so this is a bug.
                log::error!("cannot move model '{}': {e}", entry.desc.name);
            }
        }
    }

    fn index_of(&self, name: &str) -> Result<usize, SimError> {
        self.entries
            .iter()
            .position(|e| e.desc.name == name)
            .ok_or_else(|| SimError::UnknownModel { name: name.into() })
    }

    /// Every model with its current pose, in the order loaded or added.
    pub(super) fn iter(&self) -> impl Iterator<Item = (&str, Isometry3<f64>)> {
        self.entries
            .iter()
            .map(|e| (e.desc.name.as_str(), e.desc.pose))
    }

    /// A model's description, with its current pose.
    pub(super) fn get(&self, name: &str) -> Option<&WorldModel> {
        self.entries
            .iter()
            .find(|e| e.desc.name == name)
            .map(|e| &e.desc)
    }
}
