//! Gazebo's model services over a [`Simulator`], without ROS: the frame,
//! pose and twist logic of `/gazebo/set_model_state`, `get_model_state`,
//! `spawn_sdf_model` and `delete_model`, and the refusals, in
//! gazebo_ros's words. `sim_node` converts the messages and calls these;
//! everything here is unit-tested without a master.
//!
//! A frame named by a request's `reference_frame` (or
//! `relative_entity_name`) is the world when empty, `world` or `map`, else
//! a model, the robot included. Each answer is `Ok(status_message)` or
//! `Err(status_message)` (`success: false`, nothing changed).

use super::Simulator;
use crate::model::{self, ModelSearchPath, Pose2};
use nalgebra::{Isometry3, Vector3};

/// A model's pose and twist (linear m/s, angular rad/s), both in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelState {
    pub pose: Isometry3<f64>,
    pub linear: Vector3<f64>,
    pub angular: Vector3<f64>,
}

/// What a successful `set_model_state` moved.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Moved {
    /// The robot was teleported (its twist is never set: its wheels drive it).
    Robot { message: String },
    /// Another model got the pose and twist.
    Model { message: String },
}

/// The model services of one simulator whose robot is called `robot_name`.
pub struct ModelServices<'a> {
    pub sim: &'a mut Simulator,
    pub robot_name: &'a str,
}

impl ModelServices<'_> {
    /// The pose of the frame `name` in the world (see the module docs),
    /// `None` when no such model exists.
    pub fn reference(&self, name: &str) -> Option<Isometry3<f64>> {
        match name {
            "" | "world" | "map" => Some(Isometry3::identity()),
            n if n == self.robot_name => Some(self.sim.robot_pose().to_isometry()),
            n => self.sim.model(n).map(|m| m.pose),
        }
    }

    /// `set_model_state`: `state` is given in `reference_frame`, as Gazebo
    /// reads it. A non-zero twist makes a model drift at it until the next
    /// state or reset; the robot is teleported and its twist ignored.
    pub fn set_model_state(&mut self, name: &str, reference_frame: &str, state: &ModelState) -> Result<Moved, String> {
        let Some(reference) = self.reference(reference_frame) else {
            return Err(format!("SetModelState: reference frame [{reference_frame}] is not world, map or a model"));
        };
        let pose = reference * state.pose;
        if let Some(problem) = pose.translation.vector.iter().find_map(|&v| model::limits::coord_problem(v)) {
            return Err(format!("SetModelState: the pose in the world: coordinate {problem}"));
        }
        if let Some(bad) = state.linear.iter().chain(state.angular.iter()).find(|v| !v.is_finite()) {
            return Err(format!("SetModelState: model_state.twist has a non-finite component ({bad}); nothing moved"));
        }
        let moving = state.linear.iter().chain(state.angular.iter()).any(|v| *v != 0.0);
        if name == self.robot_name {
            self.sim.set_robot_pose(Pose2::from_isometry(&pose));
            let message = if moving {
                "SetModelState: set model state done (twist of the robot ignored: its wheels drive it)"
            } else {
                "SetModelState: set model state done"
            };
            return Ok(Moved::Robot { message: message.into() });
        }
        let linear = reference.rotation * state.linear;
        let angular = reference.rotation * state.angular;
        self.sim.set_model_state(name, pose, linear, angular).map_err(|e| format!("SetModelState: {e}"))?;
        Ok(Moved::Model { message: "SetModelState: set model state done".into() })
    }

    /// `get_model_state`: the pose and twist of `name` in the frame
    /// `relative` (the robot's twist from its body-frame velocities).
    pub fn get_model_state(&self, name: &str, relative: &str) -> Result<ModelState, String> {
        let Some(reference) = self.reference(relative) else {
            return Err(format!("GetModelState: reference relative_entity_name [{relative}] does not exist"));
        };
        let (pose, linear, angular) = if name == self.robot_name {
            let p = self.sim.robot_pose();
            let (v, w) = self.sim.robot_twist();
            (p.to_isometry(), Vector3::new(v * p.yaw.cos(), v * p.yaw.sin(), 0.0), Vector3::new(0.0, 0.0, w))
        } else if let Some(m) = self.sim.model(name) {
            let (v, w) = self.sim.model_twist(name).unwrap_or_default();
            (m.pose, v, w)
        } else {
            return Err(format!("GetModelState: model [{name}] does not exist"));
        };
        let inv = reference.inverse();
        Ok(ModelState { pose: inv * pose, linear: inv.rotation * linear, angular: inv.rotation * angular })
    }

    /// `spawn_sdf_model`: `initial` (in `reference_frame`) is applied on
    /// top of the pose the model's own XML gives, as gazebo_ros does.
    pub fn spawn_sdf_model(
        &mut self,
        search: &ModelSearchPath,
        model_name: &str,
        model_xml: &str,
        reference_frame: &str,
        initial: &Isometry3<f64>,
    ) -> Result<String, String> {
        let Some(reference) = self.reference(reference_frame) else {
            return Err(format!("SpawnModel: reference frame [{reference_frame}] is not world, map or a model"));
        };
        if model_name.trim().is_empty() {
            return Err("SpawnModel: model_name is empty (every model needs a name to be set or deleted by)".into());
        }
        let mut m = model::parse_sdf_model(model_xml, Some(model_name), search).map_err(|e| format!("SpawnModel: {e}"))?;
        if m.name == self.robot_name {
            return Err(format!("SpawnModel: Failure - model name {} already exists.", m.name));
        }
        m.pose = reference * initial * m.pose;
        if let Some(problem) = m.pose.translation.vector.iter().find_map(|&v| model::limits::coord_problem(v)) {
            return Err(format!("SpawnModel: the model's pose in the world: coordinate {problem}"));
        }
        self.sim.add_model(&m).map_err(|e| format!("SpawnModel: {e}"))?;
        Ok("SpawnModel: Successfully spawned entity".into())
    }

    /// `delete_model`: any model but the robot.
    pub fn delete_model(&mut self, name: &str) -> Result<String, String> {
        if name == self.robot_name {
            return Err(format!("DeleteModel: [{name}] is the simulated robot and cannot be deleted"));
        }
        self.sim.remove_model(name).map_err(|e| format!("DeleteModel: {e}"))?;
        Ok(format!("DeleteModel: successfully deleted model [{name}]"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::fixtures::{block, burger_robot, ground_plane, world};
    use crate::sim::SimConfig;
    use std::f64::consts::FRAC_PI_2;

    const BOX: &str = "<sdf version='1.6'><model name='crate'><pose>0 0 0.25 0 0 0</pose><link name='l'>\
        <collision name='c'><geometry><box><size>0.5 0.5 0.5</size></box></geometry></collision></link></model></sdf>";

    /// The robot at (1, 2) facing +y, a box called `wall` at (3, 0).
    fn sim() -> Simulator {
        let w = world("services", vec![ground_plane(), block("wall", 3.0, 0.0, 0.0, [0.2, 1.0, 0.5])]);
        let cfg = SimConfig { spawn: Pose2::new(1.0, 2.0, FRAC_PI_2), ..SimConfig::default() };
        Simulator::new(&burger_robot(), &w, cfg).unwrap()
    }

    fn state(x: f64, y: f64, linear: [f64; 3]) -> ModelState {
        ModelState { pose: Isometry3::translation(x, y, 0.0), linear: Vector3::from(linear), angular: Vector3::zeros() }
    }

    fn near(a: Vector3<f64>, b: [f64; 3]) -> bool {
        (a - Vector3::from(b)).norm() < 1e-9
    }

    #[test]
    fn frames_are_the_world_the_robot_or_a_model() {
        let mut sim = sim();
        let s = ModelServices { sim: &mut sim, robot_name: "burger" };
        for w in ["", "world", "map"] {
            assert_eq!(s.reference(w), Some(Isometry3::identity()), "{w:?}");
        }
        let robot = s.reference("burger").unwrap();
        assert!(near(robot.translation.vector, [1.0, 2.0, 0.0]));
        assert!(near(robot.rotation * Vector3::x(), [0.0, 1.0, 0.0]));
        assert!(near(s.reference("wall").unwrap().translation.vector, [3.0, 0.0, 0.25]));
        assert_eq!(s.reference("nobody"), None);
    }

    #[test]
    fn a_state_in_the_robots_frame_is_composed_and_its_twist_rotated() {
        let mut sim = sim();
        let mut s = ModelServices { sim: &mut sim, robot_name: "burger" };
        // One metre ahead of the robot (which faces +y), moving ahead at 1 m/s.
        let moved = s.set_model_state("wall", "burger", &state(1.0, 0.0, [1.0, 0.0, 0.0])).unwrap();
        assert_eq!(moved, Moved::Model { message: "SetModelState: set model state done".into() });
        assert!(near(s.sim.model("wall").unwrap().pose.translation.vector, [1.0, 3.0, 0.0]));
        let (lin, ang) = s.sim.model_twist("wall").unwrap();
        assert!(near(lin, [0.0, 1.0, 0.0]) && near(ang, [0.0; 3]), "{lin} {ang}");
        // Read back in the robot's frame: what was asked for.
        let back = s.get_model_state("wall", "burger").unwrap();
        assert!(near(back.pose.translation.vector, [1.0, 0.0, 0.0]));
        assert!(near(back.linear, [1.0, 0.0, 0.0]), "{}", back.linear);
        // And in the world.
        let w = s.get_model_state("wall", "").unwrap();
        assert!(near(w.pose.translation.vector, [1.0, 3.0, 0.0]) && near(w.linear, [0.0, 1.0, 0.0]));
    }

    #[test]
    fn the_robot_is_teleported_and_its_twist_ignored() {
        let mut sim = sim();
        let mut s = ModelServices { sim: &mut sim, robot_name: "burger" };
        let Moved::Robot { message } = s.set_model_state("burger", "world", &state(-1.0, 0.5, [0.3, 0.0, 0.0])).unwrap()
        else {
            panic!("the robot moved as a model")
        };
        assert!(message.contains("twist of the robot ignored"), "{message}");
        let p = s.sim.robot_pose();
        assert!((p.x + 1.0).abs() < 1e-9 && (p.y - 0.5).abs() < 1e-9 && p.yaw.abs() < 1e-9, "{p:?}");
        let Moved::Robot { message } = s.set_model_state("burger", "", &state(0.0, 0.0, [0.0; 3])).unwrap() else {
            panic!()
        };
        assert_eq!(message, "SetModelState: set model state done");
        // At rest, the robot reports no twist.
        let st = s.get_model_state("burger", "world").unwrap();
        assert!(near(st.linear, [0.0; 3]) && near(st.angular, [0.0; 3]));
    }

    #[test]
    fn bad_states_are_refused_and_nothing_moves() {
        let mut sim = sim();
        let mut s = ModelServices { sim: &mut sim, robot_name: "burger" };
        let before = s.sim.model("wall").unwrap().pose;
        let e = s.set_model_state("wall", "nowhere", &state(0.0, 0.0, [0.0; 3])).unwrap_err();
        assert_eq!(e, "SetModelState: reference frame [nowhere] is not world, map or a model");
        let e = s.set_model_state("wall", "", &state(0.0, 0.0, [f64::NAN, 0.0, 0.0])).unwrap_err();
        assert!(e.contains("non-finite component (NaN); nothing moved"), "{e}");
        let e = s.set_model_state("wall", "", &state(1e308, 0.0, [0.0; 3])).unwrap_err();
        assert!(e.starts_with("SetModelState: the pose in the world: coordinate"), "{e}");
        let e = s.set_model_state("ghost", "", &state(0.0, 0.0, [0.0; 3])).unwrap_err();
        assert!(e.starts_with("SetModelState: ") && e.contains("ghost"), "{e}");
        assert_eq!(s.sim.model("wall").unwrap().pose, before);
        assert_eq!(s.sim.model_twist("wall").map(|(v, _)| v), Some(Vector3::zeros()));
        let e = s.get_model_state("ghost", "").unwrap_err();
        assert_eq!(e, "GetModelState: model [ghost] does not exist");
        let e = s.get_model_state("wall", "ghost").unwrap_err();
        assert_eq!(e, "GetModelState: reference relative_entity_name [ghost] does not exist");
    }

    #[test]
    fn spawn_composes_frame_initial_pose_and_the_models_own_then_delete() {
        let mut sim = sim();
        let search = ModelSearchPath::default();
        let mut s = ModelServices { sim: &mut sim, robot_name: "burger" };
        let initial = Isometry3::translation(0.5, 0.0, 0.0);
        assert_eq!(s.spawn_sdf_model(&search, "box1", BOX, "burger", &initial).unwrap(), "SpawnModel: Successfully spawned entity");
        // Robot at (1, 2) facing +y; 0.5 m ahead; the XML lifts it 0.25 m.
        assert!(near(s.sim.model("box1").unwrap().pose.translation.vector, [1.0, 2.5, 0.25]));
        let e = s.spawn_sdf_model(&search, " ", BOX, "", &initial).unwrap_err();
        assert!(e.contains("model_name is empty"), "{e}");
        let e = s.spawn_sdf_model(&search, "burger", BOX, "", &initial).unwrap_err();
        assert_eq!(e, "SpawnModel: Failure - model name burger already exists.");
        let e = s.spawn_sdf_model(&search, "box2", BOX, "ghost", &initial).unwrap_err();
        assert!(e.contains("reference frame [ghost]"), "{e}");
        let far = Isometry3::translation(1e308, 0.0, 0.0);
        let e = s.spawn_sdf_model(&search, "box3", BOX, "", &far).unwrap_err();
        assert!(e.contains("the model's pose in the world: coordinate"), "{e}");
        let e = s.spawn_sdf_model(&search, "box4", "<sdf><model", "", &initial).unwrap_err();
        assert!(e.starts_with("SpawnModel: "), "{e}");
        assert!(s.sim.model("box2").is_none() && s.sim.model("box3").is_none() && s.sim.model("box4").is_none());

        assert_eq!(s.delete_model("box1").unwrap(), "DeleteModel: successfully deleted model [box1]");
        assert!(s.sim.model("box1").is_none());
        assert!(s.delete_model("box1").unwrap_err().starts_with("DeleteModel: "));
        assert_eq!(s.delete_model("burger").unwrap_err(), "DeleteModel: [burger] is the simulated robot and cannot be deleted");
    }
}
