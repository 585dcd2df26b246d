//! SDF worlds and models (a subset) -> [`World`] / [`WorldModel`].
//!
//! Read: `<sdf><world>`, `<model>` (`<static>`, `<pose>`, nested `<model>`),
//! `<link>` (`<pose>`), `<collision>` and `<visual>` (`<pose>`,
//! `<geometry>` box/cylinder/sphere/plane/mesh (STL, `<scale>`), visual
//! `<material><ambient|diffuse>`), `<include>` (`<uri>`, `<name>`,
//! `<pose>`, `<static>`), `<actor>` (`<pose>`, `<link>`s, `<script>` with
//! `<loop>`, `<delay_start>`, `<auto_start>`, `<trajectory>`/`<waypoint>`;
//! see [`super::motion`]; `<skin>` and `<animation>` are read past).
//! Poses compose model -> link -> collision.
//!
//! Not read, on purpose: joints (a non-static model's links are welded
//! together at their initial poses), plugins, lights, physics, `<state>`
//! (a saved world's poses come from the `<model>` elements, not the
//! snapshot), `<pose relative_to>` / `<frame>` (an error), inertials.
//! Unknown elements are skipped with a `log::debug!` line.

use super::error::{read_text, ModelError};
use super::geometry::{PlacedShape, Shape};
use super::limits::num;
use super::motion::{Keyframe, MotionSpec, Script};
use super::search_path::{resolve_uri, ModelSearchPath, UriTarget};
use super::urdf::load_mesh_uri;
use super::world::{World, WorldModel};
use super::xml::{parse_document, parse_vec, XmlFile};
use nalgebra::{Isometry3, Vector3};
use roxmltree::Node;
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// Includes nested deeper than this are taken for a cycle.
const MAX_INCLUDE_DEPTH: usize = 16;

/// Parses SDF world text; `source` names the file (errors, relative URIs).
pub fn parse_sdf_world(xml: &str, source: &Path, search: &ModelSearchPath) -> Result<World, ModelError> {
    let doc = parse_document(xml, source)?;
    let f = XmlFile::new(&doc, source);
    let root = doc.root_element();
    if root.tag_name().name() != "sdf" {
        return Err(f.invalid(root, "the document element of an SDF file must be <sdf>"));
    }
    check_version(&f, root)?;
    let world = f.require_child(root, "world")?;
    let base_dir = source.parent().unwrap_or(Path::new("."));
    let mut models = Vec::new();
    let mut names = HashSet::new();
    for child in world.children().filter(|c| c.is_element()) {
        let model = match child.tag_name().name() {
            "model" => Some(read_model(&f, child, base_dir, search, 0)?),
            "actor" => Some(read_actor(&f, child, base_dir, search)?),
            "include" => read_include(&f, child, search, 0)?,
            other => {
                log::debug!("{}:{}: <world>: <{other}> skipped", source.display(), f.line(child));
                None
            }
        };
        if let Some(m) = model {
            if !names.insert(m.name.clone()) {
                return Err(f.invalid(child, format!("a model named {:?} already exists in this world", m.name)));
            }
            models.push(m);
        }
    }
    Ok(World {
        name: world.attribute("name").unwrap_or("default").to_string(),
        models,
        source: source.to_path_buf(),
    })
}

/// The SDFormat versions this subset reads: 1.0 to 1.12 (the newest
/// SDFormat specification; Gazebo classic 11 writes 1.6 or 1.7). A missing
/// `version` is accepted, as Gazebo classic does.
const SDF_VERSIONS: std::ops::RangeInclusive<u32> = 0..=12;

fn check_version(f: &XmlFile, sdf: Node) -> Result<(), ModelError> {
    let Some(v) = sdf.attribute("version") else { return Ok(()) };
    let parts: Vec<&str> = v.trim().split('.').collect();
    let ok = match parts.as_slice() {
        [major, minor] => *major == "1" && minor.parse::<u32>().is_ok_and(|m| SDF_VERSIONS.contains(&m)),
        [major] => *major == "1",
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        Err(f.unsupported(
            sdf,
            format!("SDF version {:?} (this reader knows SDFormat 1.0 to 1.12)", crate::input_file::clip(v, 16)),
        ))
    }
}

/// Parses an `<sdf><model>` string as `/gazebo/spawn_sdf_model` receives
/// it (a bare `<model>` is accepted too). `name_override` replaces the
/// model's name (the service's `model_name`). Relative URIs resolve against
/// the working directory.
pub fn parse_sdf_model(xml: &str, name_override: Option<&str>, search: &ModelSearchPath) -> Result<WorldModel, ModelError> {
    let source = Path::new("<spawn_sdf_model>");
    let doc = parse_document(xml, source)?;
    let f = XmlFile::new(&doc, source);
    let root = doc.root_element();
    let model = match root.tag_name().name() {
        "model" | "actor" => root,
        "sdf" => {
            check_version(&f, root)?;
            match f.child(root, "model") {
                Some(m) => m,
                None => f.child(root, "actor").ok_or_else(|| f.invalid(root, "expected <sdf><model> or <sdf><actor>"))?,
            }
        }
        _ => return Err(f.invalid(root, "expected <sdf><model>...</model></sdf>")),
    };
    let mut m = if model.tag_name().name() == "actor" {
        read_actor(&f, model, Path::new("."), search)?
    } else {
        read_model(&f, model, Path::new("."), search, 0)?
    };
    if let Some(name) = name_override.filter(|n| !n.is_empty()) {
        m.name = name.to_string();
    }
    Ok(m)
}

fn read_model(
    f: &XmlFile,
    node: Node,
    base_dir: &Path,
    search: &ModelSearchPath,
    depth: usize,
) -> Result<WorldModel, ModelError> {
    let name = f.require_attr(node, "name")?.to_string();
    let mut m = WorldModel {
        name,
        pose: f.pose_child(node)?,
        is_static: f.child_bool(node, "static", false)?,
        collisions: Vec::new(),
        visuals: Vec::new(),
        color: None,
        motion: None,
    };
    for child in node.children().filter(|c| c.is_element()) {
        match child.tag_name().name() {
            "link" => read_link(f, child, base_dir, search, &mut m)?,
            "model" => {
                let inner = read_model(f, child, base_dir, search, depth + 1)?;
                merge_into(&mut m, inner);
            }
            "include" => {
                if let Some(inner) = read_include(f, child, search, depth + 1)? {
                    merge_into(&mut m, inner);
                }
            }
            "pose" | "static" => {}
            other => log::debug!("{}:{}: <model {}>: <{other}> skipped", f.file.display(), f.line(child), m.name),
        }
    }
    Ok(m)
}

/// Radius (m) of the collision an `<actor>` without a link collision gets:
/// an upright cylinder about a standing adult's shoulder width.
pub const ACTOR_DEFAULT_RADIUS: f64 = 0.25;
/// Height (m) of that cylinder, centred on the actor's frame (Gazebo's walking
/// skin has its origin at the hips, about 1 m up; centred there or on the
/// floor, the cylinder crosses the laser's plane either way).
pub const ACTOR_DEFAULT_HEIGHT: f64 = 1.8;

/// An `<actor>`: a model that follows its `<script>` (see
/// [`super::motion`]). Its links' collisions are its obstacle; with none it
/// gets the default person-sized cylinder. Skins and animations (skeletal
/// meshes) are read past with one debug line: only the trajectory moves it.
/// Unlike Gazebo classic's actors, it is seen by the laser and the contact
/// test without any extra plugin.
fn read_actor(f: &XmlFile, node: Node, base_dir: &Path, search: &ModelSearchPath) -> Result<WorldModel, ModelError> {
    let name = f.require_attr(node, "name")?.to_string();
    let mut m = WorldModel {
        name,
        pose: f.pose_child(node)?,
        is_static: false,
        collisions: Vec::new(),
        visuals: Vec::new(),
        color: None,
        motion: None,
    };
    let mut skipped = Vec::new();
    for child in node.children().filter(|c| c.is_element()) {
        match child.tag_name().name() {
            "link" => read_link(f, child, base_dir, search, &mut m)?,
            "script" => m.motion = read_script(f, child)?.map(MotionSpec::Script),
            "pose" | "static" => {}
            other => skipped.push(other.to_string()),
        }
    }
    if !skipped.is_empty() {
        log::debug!(
            "{}:{}: <actor {}>: {} read and ignored (no skeletal animation here; only the script moves it)",
            f.file.display(),
            f.line(node),
            m.name,
            skipped.iter().map(|t| format!("<{t}>")).collect::<Vec<_>>().join(", ")
        );
    }
    if m.collisions.is_empty() {
        let shape = Shape::Cylinder { radius: ACTOR_DEFAULT_RADIUS, length: ACTOR_DEFAULT_HEIGHT };
        m.collisions.push(PlacedShape { name: "person".into(), pose: Isometry3::identity(), shape });
    }
    if m.visuals.is_empty() {
        m.visuals = m.collisions.iter().map(|c| PlacedShape { name: "visual".into(), ..c.clone() }).collect();
        m.color = Some([0.85, 0.55, 0.25, 1.0]);
    }
    Ok(m)
}

/// An actor's `<script>`: `<loop>` (default true), `<delay_start>` (0),
/// `<auto_start>` (true) and its `<trajectory>`s, played in the order of
/// their `id`s. `None` when it has no trajectory (the actor stands).
fn read_script(f: &XmlFile, node: Node) -> Result<Option<Script>, ModelError> {
    let looped = f.child_bool(node, "loop", true)?;
    let delay_start = f.child_f64(node, "delay_start", 0.0)?;
    if !(delay_start.is_finite() && delay_start >= 0.0) {
        let at = f.child(node, "delay_start").unwrap_or(node);
        return Err(f.invalid(at, format!("<delay_start> must be a finite number of seconds >= 0 (got {})", num(delay_start))));
    }
    let auto_start = f.child_bool(node, "auto_start", true)?;
    let mut trajectories = Vec::new();
    for t in f.children(node, "trajectory") {
        let id: i64 = match t.attribute("id") {
            None => 0,
            Some(v) => v.trim().parse().map_err(|_| f.invalid(t, format!("id {:?} is not an integer", crate::input_file::clip(v, 24))))?,
        };
        trajectories.push((id, t));
    }
    // Stable: equal ids keep file order.
    trajectories.sort_by_key(|(id, _)| *id);
    let mut script: Option<Script> = None;
    for (_, t) in trajectories {
        let mut waypoints = Vec::new();
        for w in f.children(t, "waypoint") {
            let time_node = f.require_child(w, "time")?;
            let time = f.f64_of(time_node)?;
            let pose = f.pose_of(f.require_child(w, "pose")?)?;
            if !time.is_finite() {
                return Err(f.invalid(time_node, "<time> must be finite"));
            }
            if let Some(prev) = waypoints.last().map(|k: &Keyframe| k.time) {
                if time <= prev {
                    return Err(f.invalid(
                        time_node,
                        format!("waypoint times must increase: {} follows {}", num(time), num(prev)),
                    ));
                }
            }
            waypoints.push(Keyframe { time, pose });
        }
        if waypoints.is_empty() {
            return Err(f.invalid(t, "<trajectory> has no <waypoint>: give at least one <waypoint><time><pose>"));
        }
        let joined = match script {
            None => Script::from_waypoints(waypoints, looped),
            Some(s) => s.then(waypoints),
        };
        script = Some(joined.map_err(|e| f.invalid(t, e.to_string()))?);
    }
    Ok(script.map(|s| Script { delay_start, auto_start, ..s }))
}

/// Welds a nested model into its parent: shapes re-expressed in the
/// parent's model frame.
fn merge_into(parent: &mut WorldModel, inner: WorldModel) {
    let at = inner.pose;
    let moved = |s: PlacedShape| PlacedShape { pose: at * s.pose, ..s };
    parent.collisions.extend(inner.collisions.into_iter().map(moved));
    parent.visuals.extend(inner.visuals.into_iter().map(moved));
    if parent.color.is_none() {
        parent.color = inner.color;
    }
}

fn read_link(
    f: &XmlFile,
    link: Node,
    base_dir: &Path,
    search: &ModelSearchPath,
    m: &mut WorldModel,
) -> Result<(), ModelError> {
    let link_pose = f.pose_child(link)?;
    for child in link.children().filter(|c| c.is_element()) {
        let tag = child.tag_name().name();
        match tag {
            "collision" | "visual" => {
                let pose = link_pose * f.pose_child(child)?;
                let geometry = f.require_child(child, "geometry")?;
                let Some(shape) = read_geometry(f, geometry, tag == "visual", base_dir, search)? else {
                    continue;
                };
                let placed = PlacedShape { name: child.attribute("name").unwrap_or("").to_string(), pose, shape };
                if tag == "collision" {
                    m.collisions.push(placed);
                } else {
                    if m.color.is_none() {
                        m.color = read_color(f, child)?;
                    }
                    m.visuals.push(placed);
                }
            }
            "pose" => {}
            other => log::debug!("{}:{}: <link>: <{other}> skipped", f.file.display(), f.line(child)),
        }
    }
    Ok(())
}

/// The shape in a `<geometry>`; `None` for `<empty/>` and for visual-only
/// geometry this subset cannot use (skipped with a debug line). A collision
/// geometry that cannot be used is an error: dropping it would silently
/// remove an obstacle.
fn read_geometry(
    f: &XmlFile,
    geometry: Node,
    is_visual: bool,
    base_dir: &Path,
    search: &ModelSearchPath,
) -> Result<Option<Shape>, ModelError> {
    let Some(g) = geometry.children().find(|c| c.is_element()) else {
        return Err(f.invalid(geometry, "needs one of <box>, <cylinder>, <sphere>, <plane>, <mesh>, <empty>"));
    };
    let positive = |node: Node, v: f64| match super::limits::size_problem(v) {
        None => Ok(v),
        Some(problem) => Err(f.invalid(node, problem)),
    };
    let shape = match g.tag_name().name() {
        "box" => {
            let size_node = f.require_child(g, "size")?;
            let s = f.vec_of::<3>(size_node)?;
            for v in s {
                positive(size_node, v)?;
            }
            Shape::Box { size: Vector3::from(s) }
        }
        "cylinder" => {
            let r = f.require_child(g, "radius")?;
            let l = f.require_child(g, "length")?;
            Shape::Cylinder { radius: positive(r, f.f64_of(r)?)?, length: positive(l, f.f64_of(l)?)? }
        }
        "sphere" => {
            let r = f.require_child(g, "radius")?;
            Shape::Sphere { radius: positive(r, f.f64_of(r)?)? }
        }
        "plane" => {
            let normal = match f.child(g, "normal") {
                Some(n) => {
                    let v = Vector3::from(f.vec_of::<3>(n)?);
                    if v.norm() < 1e-12 {
                        return Err(f.invalid(n, "plane normal has zero length"));
                    }
                    v.normalize()
                }
                None => Vector3::z(),
            };
            Shape::Plane { normal }
        }
        "mesh" => {
            let uri_node = f.require_child(g, "uri")?;
            let uri = f.text(uri_node);
            if is_visual && !uri.to_ascii_lowercase().ends_with(".stl") {
                log::debug!("{}:{}: visual mesh {uri} is not STL, skipped", f.file.display(), f.line(g));
                return Ok(None);
            }
            if f.child(g, "submesh").is_some() {
                return Err(f.unsupported(g, "<submesh>"));
            }
            let scale = match f.child(g, "scale") {
                Some(s) => Vector3::from(f.vec_of::<3>(s)?),
                None => Vector3::repeat(1.0),
            };
            Shape::Mesh(load_mesh_uri(f, uri_node, uri, scale, base_dir, search)?)
        }
        "empty" => return Ok(None),
        other if is_visual => {
            log::debug!("{}:{}: visual geometry <{other}> skipped", f.file.display(), f.line(g));
            return Ok(None);
        }
        other => return Err(f.unsupported(g, format!("collision geometry <{other}>"))),
    };
    Ok(Some(shape))
}

/// `<material><ambient>` (else `<diffuse>`): "r g b a" (or "r g b"), 0..1.
fn read_color(f: &XmlFile, visual: Node) -> Result<Option<[f32; 4]>, ModelError> {
    let Some(material) = f.child(visual, "material") else {
        return Ok(None);
    };
    let Some(c) = f.child(material, "ambient").or_else(|| f.child(material, "diffuse")) else {
        return Ok(None);
    };
    let text = f.text(c);
    let rgba = parse_vec::<4>(text).or_else(|| parse_vec::<3>(text).map(|v| [v[0], v[1], v[2], 1.0]));
    match rgba {
        Some(v) => Ok(Some(v.map(|x| x as f32))),
        None => Err(f.bad_number(c, text, "a colour: 4 numbers r g b a")),
    }
}

fn read_include(
    f: &XmlFile,
    include: Node,
    search: &ModelSearchPath,
    depth: usize,
) -> Result<Option<WorldModel>, ModelError> {
    if depth > MAX_INCLUDE_DEPTH {
        return Err(f.invalid(include, format!("includes nested deeper than {MAX_INCLUDE_DEPTH}: a cycle?")));
    }
    let uri_node = f.require_child(include, "uri")?;
    let uri = f.text(uri_node).to_string();
    let mut model = match uri.as_str() {
        // Built-ins (Gazebo's model database always has them).
        "model://sun" => return Ok(None),
        "model://ground_plane" => WorldModel::ground_plane(),
        _ => {
            let base_dir = f.file.parent().unwrap_or(Path::new("."));
            let missing = || ModelError::MissingInclude {
                file: f.file.to_path_buf(),
                element: f.describe(include),
                line: f.line(include),
                uri: uri.clone(),
                searched: search.model_dirs.clone(),
            };
            let target = match resolve_uri(&uri, base_dir, search) {
                UriTarget::File(p) => p,
                _ => return Err(missing()),
            };
            let (sdf_file, model_dir) = if target.is_dir() {
                (model_sdf_file(&target).ok_or_else(missing)?, target)
            } else if target.is_file() {
                let dir = target.parent().map(Path::to_path_buf).unwrap_or_default();
                (target, dir)
            } else {
                return Err(missing());
            };
            read_model_file(&sdf_file, &model_dir, search, depth)?
        }
    };
    if let Some(n) = f.child(include, "name") {
        model.name = f.text(n).to_string();
    }
    if let Some(p) = f.child(include, "pose") {
        // As in sdformat: the include's pose replaces the model's own.
        model.pose = f.pose_of(p)?;
    }
    if let Some(s) = f.child(include, "static") {
        model.is_static = f.bool_of(s)?;
    }
    Ok(Some(model))
}

/// The SDF file of a model folder: the `<sdf>` entry of `model.config` with
/// the highest `version` (Gazebo's choice), else `model.sdf`.
fn model_sdf_file(dir: &Path) -> Option<PathBuf> {
    let config = dir.join("model.config");
    if let Ok(text) = crate::input_file::read_text(&config, crate::input_file::Kind::Sdf) {
        if let Ok(doc) = roxmltree::Document::parse(&text) {
            let best = doc
                .descendants()
                .filter(|n| n.is_element() && n.tag_name().name() == "sdf")
                .filter_map(|n| {
                    let file = n.text()?.trim();
                    let version: Vec<u32> = n
                        .attribute("version")
                        .unwrap_or("0")
                        .split('.')
                        .map(|p| p.parse().unwrap_or(0))
                        .collect();
                    (!file.is_empty()).then(|| (version, file.to_string()))
                })
                .max_by(|a, b| a.0.cmp(&b.0));
            if let Some((_, file)) = best {
                return Some(dir.join(file));
            }
        }
    }
    let fallback = dir.join("model.sdf");
    fallback.is_file().then_some(fallback)
}

fn read_model_file(
    sdf_file: &Path,
    model_dir: &Path,
    search: &ModelSearchPath,
    depth: usize,
) -> Result<WorldModel, ModelError> {
    let xml = read_text(sdf_file, crate::input_file::Kind::Sdf)?;
    let doc = parse_document(&xml, sdf_file)?;
    let f = XmlFile::new(&doc, sdf_file);
    let root = doc.root_element();
    let model = match root.tag_name().name() {
        "sdf" => {
            check_version(&f, root)?;
            f.require_child(root, "model")?
        }
        "model" => root,
        _ => return Err(f.invalid(root, "a model file must hold <sdf><model>")),
    };
    read_model(&f, model, model_dir, search, depth)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::load_world;

    /// The mixed1 world with `from` replaced by `to` (once), parsed.
    fn mutated_world(from: &str, to: &str) -> Result<World, ModelError> {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/mixed1.world");
        let xml = std::fs::read_to_string(&path).unwrap();
        assert!(xml.contains(from), "{from}");
        parse_sdf_world(&xml.replacen(from, to, 1), &path, &ModelSearchPath::default())
    }

    #[test]
    fn absurd_sizes_poses_and_versions_are_refused() {
        // Before: all three loaded, and the obstacle was gone from the scan.
        let e = mutated_world("<radius>0.25</radius>", "<radius>1e308</radius>").unwrap_err().to_string();
        assert!(e.contains("mixed1.world:") && e.contains("geometry/cylinder/radius") && e.contains("over the limit of 10000 m"), "{e}");
        let e = mutated_world("<size>6.2 0.1 0.5</size>", "<size>6.2 0 0.5</size>").unwrap_err().to_string();
        assert!(e.contains("must be positive, got 0"), "{e}");
        let e = mutated_world("<pose>0 3.05 0.25 0 0 0</pose>", "<pose>1e308 3.05 0.25 0 0 0</pose>").unwrap_err().to_string();
        assert!(e.contains("/pose") && e.contains("pose 1.000e308 is over the limit"), "{e}");
        let e = mutated_world(r#"<sdf version="1.6">"#, r#"<sdf version="99">"#).unwrap_err().to_string();
        assert!(e.contains("not supported: SDF version \"99\""), "{e}");
        assert!(mutated_world(r#"<sdf version="1.6">"#, r#"<sdf version="1.9">"#).is_ok());
        assert!(mutated_world(r#"<sdf version="1.6">"#, "<sdf>").is_ok());
    }
    use crate::model::footprint::Footprint2d;

    fn actor_world() -> (PathBuf, String) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds/actor_crossing.world");
        let xml = std::fs::read_to_string(&path).unwrap();
        (path, xml)
    }

    #[test]
    fn actors_move_along_their_waypoints() {
        let (path, xml) = actor_world();
        let w = parse_sdf_world(&xml, &path, &no_search()).unwrap();
        let walker = w.model("walker").unwrap();
        // No <link>: the default person cylinder, drawn as itself.
        assert_eq!(walker.collisions.len(), 1);
        assert_eq!(walker.collisions[0].shape, Shape::Cylinder { radius: ACTOR_DEFAULT_RADIUS, length: ACTOR_DEFAULT_HEIGHT });
        assert_eq!(walker.visuals.len(), 1);
        let Some(MotionSpec::Script(s)) = &walker.motion else { panic!("{:?}", walker.motion) };
        assert!(s.looped && s.auto_start && s.delay_start == 0.0);
        assert_eq!(s.duration(), 9.0);
        assert!((s.pose_at(2.0).translation.y - 0.0).abs() < 1e-12);
        assert!((s.pose_at(11.0).translation.y - 0.0).abs() < 1e-12, "looped");
        // With a link: its collision; delayed, not looped.
        let cart = w.model("cart").unwrap();
        assert!(matches!(cart.collisions[0].shape, Shape::Box { .. }));
        let Some(MotionSpec::Script(s)) = &cart.motion else { panic!() };
        assert!(!s.looped && s.delay_start == 2.0);
        assert_eq!(s.pose_at(1.0).translation.x, -2.0);
        assert!((s.pose_at(6.0).translation.x - 0.0).abs() < 1e-12);
        assert_eq!(s.pose_at(100.0).translation.x, 2.0);
        // spawn_sdf_model takes an actor too.
        let spawned = parse_sdf_model(
            "<sdf version='1.6'><actor name='p'><script><trajectory><waypoint><time>0</time><pose>0 0 0 0 0 0</pose></waypoint>\
             <waypoint><time>1</time><pose>1 0 0 0 0 0</pose></waypoint></trajectory></script></actor></sdf>",
            None,
            &no_search(),
        )
        .unwrap();
        assert!(spawned.motion.is_some());
    }

    #[test]
    fn broken_actor_scripts_name_the_file_and_element() {
        let (path, xml) = actor_world();
        let parse = |from: &str, to: &str| {
            assert!(xml.contains(from), "{from}");
            parse_sdf_world(&xml.replacen(from, to, 1), &path, &no_search()).unwrap_err().to_string()
        };
        let e = parse("<time>4</time>", "<time>0</time>");
        assert!(e.contains("actor_crossing.world:") && e.contains("actor[walker]/script/trajectory/waypoint/time"), "{e}");
        assert!(e.contains("waypoint times must increase: 0 follows 0"), "{e}");
        let e = parse(
            "<waypoint><time>0</time><pose>-2 2 0 0 0 0</pose></waypoint>\n          <waypoint><time>8</time><pose>2 2 0 0 0 0</pose></waypoint>",
            "",
        );
        assert!(e.contains("actor[cart]/script/trajectory") && e.contains("has no <waypoint>"), "{e}");
        let e = parse("<time>4</time>", "<time>nan</time>");
        assert!(e.contains("waypoint/time"), "{e}");
        let e = parse("<delay_start>2</delay_start>", "<delay_start>-1</delay_start>");
        assert!(e.contains("delay_start") && e.contains(">= 0"), "{e}");
    }

    fn no_search() -> ModelSearchPath {
        ModelSearchPath::default()
    }

    #[test]
    fn poses_compose_model_link_collision_and_color_is_read() {
        let xml = r#"<sdf version="1.6"><world name="w">
          <include><uri>model://sun</uri></include>
          <include><uri>model://ground_plane</uri></include>
          <light name="l" type="directional"/>
          <model name="post">
            <static>true</static>
            <pose>1 2 0 0 0 1.5707963267948966</pose>
            <link name="l"><pose>1 0 0 0 0 0</pose>
              <collision name="c"><pose>0 0 0.25 0 0 0</pose>
                <geometry><cylinder><radius>0.2</radius><length>0.5</length></cylinder></geometry></collision>
              <visual name="v"><geometry><cylinder><radius>0.2</radius><length>0.5</length></cylinder></geometry>
                <material><ambient>0.5 0.5 0.5 1</ambient></material></visual>
            </link>
          </model></world></sdf>"#;
        let w = parse_sdf_world(xml, Path::new("w.world"), &no_search()).unwrap();
        assert_eq!(w.name, "w");
        let names: Vec<&str> = w.models.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names, ["ground_plane", "post"]);
        let post = &w.models[1];
        assert!(post.is_static);
        assert_eq!(post.color, Some([0.5, 0.5, 0.5, 1.0]));
        // Link x offset 1 turned by the model's 90 degree yaw: world (1, 3).
        let world_pose = post.pose * post.collisions[0].pose;
        let t = world_pose.translation.vector;
        assert!((t - Vector3::new(1.0, 3.0, 0.25)).norm() < 1e-12, "{t}");
        match &post.footprint_2d()[..] {
            [Footprint2d::Circle { center, radius }] => {
                assert!((center.x - 1.0).abs() < 1e-12 && (center.y - 3.0).abs() < 1e-12 && *radius == 0.2)
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn spawn_model_string_with_name_override() {
        let xml = "<?xml version='1.0'?><sdf version='1.6'><model name='goal'><pose>1 1 0 0 0 0</pose>\
                   <link name='l'><collision name='c'><geometry><box><size>0.2 0.2 0.2</size></box></geometry></collision></link>\
                   </model></sdf>";
        let m = parse_sdf_model(xml, Some("goal_3"), &no_search()).unwrap();
        assert_eq!(m.name, "goal_3");
        assert!(!m.is_static);
        assert_eq!(m.collisions.len(), 1);
    }

    #[test]
    fn missing_include_names_uri_and_search_path() {
        let xml = "<sdf><world name='w'>\n<include>\n<uri>model://no_such_thing</uri></include></world></sdf>";
        let search = ModelSearchPath::new(vec![PathBuf::from("/nowhere/models")], vec![]);
        let e = parse_sdf_world(xml, Path::new("w.world"), &search).unwrap_err();
        match &e {
            ModelError::MissingInclude { file, line, uri, searched, .. } => {
                assert_eq!(file, Path::new("w.world"));
                assert_eq!(*line, 2);
                assert_eq!(uri, "model://no_such_thing");
                assert_eq!(searched, &[PathBuf::from("/nowhere/models")]);
            }
            other => panic!("{other:?}"),
        }
        let msg = e.to_string();
        assert!(msg.contains("model://no_such_thing") && msg.contains("/nowhere/models"), "{msg}");
    }

    #[test]
    fn bad_number_names_element_and_text() {
        let xml = "<sdf><world name='w'><model name='m'><link name='l'><collision name='c'><geometry>\n\
                   <box><size>1 two 3</size></box></geometry></collision></link></model></world></sdf>";
        let e = parse_sdf_world(xml, Path::new("w.world"), &no_search()).unwrap_err();
        match &e {
            ModelError::BadNumber { element, text, line, .. } => {
                assert_eq!(element, "world[w]/model[m]/link[l]/collision[c]/geometry/box/size");
                assert_eq!(text, "1 two 3");
                assert_eq!(*line, 2);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn malformed_xml_gives_line_and_column() {
        let xml = "<sdf><world name='w'>\n  <model name='m'>\n  </world></sdf>";
        let e = parse_sdf_world(xml, Path::new("broken.world"), &no_search()).unwrap_err();
        match e {
            ModelError::Xml { file, line, column, .. } => {
                assert_eq!(file, Path::new("broken.world"));
                assert_eq!(line, 3);
                assert!(column > 0);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn missing_required_elements_are_named() {
        let no_world = parse_sdf_world("<sdf version='1.6'/>", Path::new("a.world"), &no_search()).unwrap_err();
        assert!(matches!(&no_world, ModelError::Invalid { element, message, .. }
            if element == "sdf" && message.contains("<world>")), "{no_world}");
        let xml = "<sdf><world name='w'><model name='m'><link name='l'><collision name='c'>\
                   <geometry><cylinder><radius>1</radius></cylinder></geometry></collision></link></model></world></sdf>";
        let e = parse_sdf_world(xml, Path::new("a.world"), &no_search()).unwrap_err();
        assert!(matches!(&e, ModelError::Invalid { element, message, .. }
            if element.ends_with("geometry/cylinder") && message.contains("<length>")), "{e}");
    }

    fn fixture(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
    }

    #[test]
    fn fixture_worlds_fail_with_file_element_and_line() {
        let search = ModelSearchPath::new(vec![PathBuf::from("/nonexistent/models")], vec![]);
        let path = fixture("broken.world");
        match load_world(&path, &search).unwrap_err() {
            ModelError::Xml { file, line, column, message } => {
                assert_eq!(file, path);
                // roxmltree notices the unclosed <model> at </world>.
                assert_eq!(line, 12, "{message}");
                assert!(column > 0);
            }
            other => panic!("{other}"),
        }
        let path = fixture("missing_include.world");
        match load_world(&path, &search).unwrap_err() {
            ModelError::MissingInclude { file, element, line, uri, searched } => {
                assert_eq!((file, element.as_str(), line, uri.as_str()), (path, "world[missing_include]/include", 7, "model://no_such_model"));
                assert_eq!(searched, [PathBuf::from("/nonexistent/models")]);
            }
            other => panic!("{other}"),
        }
        let path = fixture("bad_number.world");
        match load_world(&path, &search).unwrap_err() {
            ModelError::BadNumber { file, element, line, text, .. } => {
                assert_eq!((file, element.as_str(), line, text.as_str()), (path, "world[bad_number]/model[post]/pose", 5, "1.0 2.0 0 0 0 zero"));
            }
            other => panic!("{other}"),
        }
        let path = fixture("no_such.world");
        let e = load_world(&path, &search).unwrap_err();
        assert!(matches!(&e, ModelError::Read { file, .. } if file == &path), "{e}");
        let path = fixture("no_such_map.yaml");
        let e = load_world(&path, &search).unwrap_err();
        assert!(matches!(&e, ModelError::Read { file, .. } if file == &path), "{e}");
    }

    #[test]
    fn nested_model_and_model_uri_mesh_are_welded_into_the_parent() {
        let root = std::env::temp_dir().join(format!("pro_dueling_sdf_mesh_{}", std::process::id()));
        let dir = root.join("rock");
        std::fs::create_dir_all(dir.join("meshes")).unwrap();
        std::fs::write(dir.join("model.sdf"), "<sdf version='1.6'><model name='rock'/></sdf>").unwrap();
        std::fs::write(dir.join("meshes/rock.stl"), crate::model::stl::tests::tetra_binary()).unwrap();
        let search = ModelSearchPath::new(vec![root.clone()], vec![]);
        let xml = "<sdf><world name='w'><model name='outer'><pose>1 0 0 0 0 0</pose>\
                   <model name='inner'><pose>0 2 0 0 0 0</pose><link name='l'><collision name='m'><geometry>\
                   <mesh><uri>model://rock/meshes/rock.stl</uri><scale>2 2 2</scale></mesh></geometry></collision>\
                   <visual name='v'><geometry><mesh><uri>model://rock/meshes/rock.dae</uri></mesh></geometry></visual></link></model>\
                   </model></world></sdf>";
        let w = parse_sdf_world(xml, Path::new("w.world"), &search).unwrap();
        let outer = w.model("outer").unwrap();
        assert_eq!(outer.collisions.len(), 1);
        assert!(outer.visuals.is_empty(), "the COLLADA visual is skipped");
        assert!((outer.collisions[0].pose.translation.vector - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-12);
        match &outer.collisions[0].shape {
            Shape::Mesh(m) => assert_eq!(m.vertices.iter().map(|v| v.z).fold(0.0, f64::max), 2.0),
            other => panic!("{other:?}"),
        }
        // A COLLADA collision mesh is refused, not dropped.
        let bad = xml.replace("rock.stl", "rock.dae");
        let e = parse_sdf_world(&bad, Path::new("w.world"), &search).unwrap_err();
        assert!(matches!(&e, ModelError::Unsupported { element, .. } if element.ends_with("collision[m]/geometry/mesh/uri")), "{e}");
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn include_resolves_model_folder_config_and_overrides() {
        let root = std::env::temp_dir().join(format!("pro_dueling_sdf_inc_{}", std::process::id()));
        let dir = root.join("crate_box");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("model.config"),
            "<model><name>crate</name><sdf version='1.4'>old.sdf</sdf><sdf version='1.6'>crate.sdf</sdf></model>",
        )
        .unwrap();
        std::fs::write(
            dir.join("crate.sdf"),
            "<sdf version='1.6'><model name='crate'><pose>9 9 9 0 0 0</pose><link name='l'>\
             <collision name='c'><geometry><box><size>1 1 1</size></box></geometry></collision></link></model></sdf>",
        )
        .unwrap();
        let search = ModelSearchPath::new(vec![root.clone()], vec![]);
        let xml = "<sdf><world name='w'><include><uri>model://crate_box</uri><name>c1</name>\
                   <pose>1 0 0.5 0 0 0</pose><static>true</static></include>\
                   <include><uri>model://crate_box</uri><name>c2</name></include></world></sdf>";
        let w = parse_sdf_world(xml, Path::new("w.world"), &search).unwrap();
        assert_eq!(w.models.len(), 2);
        assert_eq!(w.models[0].name, "c1");
        assert!(w.models[0].is_static);
        assert!((w.models[0].pose.translation.vector - Vector3::new(1.0, 0.0, 0.5)).norm() < 1e-12);
        // Without an include pose the model keeps its own.
        assert!((w.models[1].pose.translation.vector - Vector3::new(9.0, 9.0, 9.0)).norm() < 1e-12);
        assert!(!w.models[1].is_static);
        // Two includes without <name> would clash: an error, not a silent drop.
        let dup = "<sdf><world name='w'><include><uri>model://crate_box</uri></include>\
                   <include><uri>model://crate_box</uri></include></world></sdf>";
        let e = parse_sdf_world(dup, Path::new("w.world"), &search).unwrap_err();
        assert!(e.to_string().contains("already exists"), "{e}");
        std::fs::remove_dir_all(&root).unwrap();
    }
}
