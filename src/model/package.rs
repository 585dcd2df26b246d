//! The package's own folder (`worlds/`, `urdf/`, `config/`, `models/`),
//! found at run time, and the user-given names resolved against it.
//!
//! Nothing here is compiled in: a binary copied or installed elsewhere
//! (a catkin install space, another checkout) finds its package the way ROS
//! tools do, or is told where it is.

use super::search_path::{package_name, ModelSearchPath};
use std::path::{Path, PathBuf};

/// The package's name, as its package.xml gives it.
pub const PACKAGE: &str = "pro_dueling";

/// The environment variable that names the package folder outright.
pub const ROOT_VAR: &str = "PRO_DUELING_ROOT";

/// How many folders above the executable's to look for the package (a cargo
/// build puts binaries in `target/PROFILE/` and tests in
/// `target/PROFILE/deps/`; catkin in `lib/PACKAGE/` beside `share/PACKAGE/`).
const EXE_ANCESTORS: usize = 5;

/// No package folder was found; says where it looked.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "cannot find the {PACKAGE} package (a folder whose package.xml is named {PACKAGE}): {tried}; \
     set {ROOT_VAR}, or a node's ~package_root, to it"
)]
pub struct PackageNotFound {
    tried: String,
}

/// Whether `dir` is the package: it holds a package.xml named [`PACKAGE`].
pub fn is_package_root(dir: &Path) -> bool {
    package_name(dir).as_deref() == Some(PACKAGE)
}

/// The package folder, looked for in this order:
///
/// 1. `$PRO_DUELING_ROOT`, which must be the package (an error otherwise,
///    rather than a silent fallback);
/// 2. beside the running executable: the first of its folder's ancestors
///    that is the package, or holds it as `share/pro_dueling` (a catkin
///    install or devel space);
/// 3. `ROS_PACKAGE_PATH`, crawled as rospack does.
pub fn package_root() -> Result<PathBuf, PackageNotFound> {
    let exe = std::env::current_exe().and_then(|p| p.canonicalize()).ok();
    find_root(std::env::var_os(ROOT_VAR).map(PathBuf::from), exe.as_deref(), &ModelSearchPath::ros_packages_from_env())
}

/// [`package_root`] with its inputs given (for tests).
fn find_root(from_var: Option<PathBuf>, exe: Option<&Path>, ros: &ModelSearchPath) -> Result<PathBuf, PackageNotFound> {
    if let Some(dir) = from_var.filter(|d| !d.as_os_str().is_empty()) {
        return if is_package_root(&dir) {
            Ok(dir)
        } else {
            Err(PackageNotFound { tried: format!("{ROOT_VAR}={} holds no such package.xml", dir.display()) })
        };
    }
    let mut tried = Vec::new();
    if let Some(exe_dir) = exe.and_then(Path::parent) {
        for dir in exe_dir.ancestors().take(EXE_ANCESTORS) {
            for candidate in [dir.to_path_buf(), dir.join("share").join(PACKAGE)] {
                if is_package_root(&candidate) {
                    return Ok(candidate);
                }
            }
        }
        tried.push(format!("not in or above {}", exe_dir.display()));
    }
    if let Some(dir) = ros.find_package(PACKAGE).filter(|d| is_package_root(d)) {
        return Ok(dir);
    }
    tried.push(if ros.package_dirs.is_empty() {
        "ROS_PACKAGE_PATH is not set".to_string()
    } else {
        format!("not on ROS_PACKAGE_PATH ({})", std::env::join_paths(&ros.package_dirs).map_or_else(|_| "?".into(), |p| p.to_string_lossy().into_owned()))
    });
    Err(PackageNotFound { tried: tried.join("; ") })
}

/// `given` as the package root when it is not empty (a node's
/// `~package_root`, which roslaunch sets to `$(find pro_dueling)`), else
/// [`package_root`].
pub fn package_root_or(given: &str) -> Result<PathBuf, PackageNotFound> {
    if given.is_empty() {
        package_root()
    } else {
        Ok(PathBuf::from(given))
    }
}

/// Turns a `world:=` argument into a file: a bare name (no `/`, no
/// extension) is looked up as `worlds/NAME.world`, then `worlds/NAME.sdf`,
/// then `worlds/NAME.yaml` under `package_root`; anything else is a path,
/// taken as given if it exists and otherwise relative to `package_root`
/// (roslaunch starts nodes in `~/.ros`, so relative paths rarely mean the
/// current folder). A name that matches nothing maps to the `.world` file, so
/// the error names the file that was expected.
pub fn resolve_world(world: &str, package_root: &Path) -> PathBuf {
    let as_path = Path::new(world);
    let bare = !world.contains('/') && as_path.extension().is_none();
    if bare {
        let dir = package_root.join("worlds");
        for ext in ["world", "sdf", "yaml"] {
            let candidate = dir.join(format!("{world}.{ext}"));
            if candidate.is_file() {
                return candidate;
            }
        }
        return dir.join(format!("{world}.world"));
    }
    resolve_relative(world, package_root)
}

/// A user-given path: as given if absolute or if it exists from the current
/// folder, else relative to `package_root`.
pub fn resolve_relative(given: &str, package_root: &Path) -> PathBuf {
    let p = Path::new(given);
    if p.is_absolute() || p.exists() {
        p.to_path_buf()
    } else {
        package_root.join(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("pd_package_{name}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn manifest(dir: &Path, name: &str) {
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(dir.join("package.xml"), format!("<package format=\"2\"><name>{name}</name></package>")).unwrap();
    }

    #[test]
    fn this_test_binary_finds_its_checkout() {
        // target/PROFILE/deps/THIS_TEST -> the checkout, whatever the
        // environment says (the variable is not set under cargo test).
        let exe = std::env::current_exe().unwrap().canonicalize().unwrap();
        let found = find_root(None, Some(&exe), &ModelSearchPath::default()).unwrap();
        assert!(found.join("worlds/mixed1.world").is_file(), "{}", found.display());
        assert!(is_package_root(&found));
    }

    #[test]
    fn the_variable_wins_and_must_be_right() {
        let dir = scratch("var");
        manifest(&dir.join("pkg"), PACKAGE);
        manifest(&dir.join("other"), "other_pkg");
        let exe = std::env::current_exe().unwrap();
        assert_eq!(find_root(Some(dir.join("pkg")), Some(&exe), &ModelSearchPath::default()).unwrap(), dir.join("pkg"));
        let e = find_root(Some(dir.join("other")), Some(&exe), &ModelSearchPath::default()).unwrap_err();
        assert!(e.to_string().contains("PRO_DUELING_ROOT=") && e.to_string().contains("other"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_installed_binary_finds_share_and_else_ros_package_path() {
        let dir = scratch("install");
        // catkin's install layout: lib/pro_dueling/NODE and share/pro_dueling/package.xml.
        manifest(&dir.join("share").join(PACKAGE), PACKAGE);
        std::fs::create_dir_all(dir.join("lib").join(PACKAGE)).unwrap();
        let exe = dir.join("lib").join(PACKAGE).join("pd_sim_node");
        assert_eq!(find_root(None, Some(&exe), &ModelSearchPath::default()).unwrap(), dir.join("share").join(PACKAGE));
        // A binary with no package near it: ROS_PACKAGE_PATH, crawled.
        let lone = scratch("lone");
        let ws = scratch("ws");
        manifest(&ws.join("src").join("checkout"), PACKAGE);
        let ros = ModelSearchPath::new(Vec::new(), vec![ws.join("src")]);
        assert_eq!(find_root(None, Some(&lone.join("bin/x")), &ros).unwrap(), ws.join("src/checkout"));
        // Nowhere: the error says where it looked and what to set.
        let e = find_root(None, Some(&lone.join("bin/x")), &ModelSearchPath::default()).unwrap_err().to_string();
        assert!(e.contains("ROS_PACKAGE_PATH is not set") && e.contains(ROOT_VAR) && e.contains("~package_root"), "{e}");
        for d in [dir, lone, ws] {
            std::fs::remove_dir_all(&d).unwrap();
        }
    }

    #[test]
    fn worlds_resolve_by_name_or_path() {
        let dir = scratch("worlds");
        std::fs::create_dir_all(dir.join("worlds")).unwrap();
        std::fs::write(dir.join("worlds/maze.yaml"), "image: m.pgm\n").unwrap();
        assert_eq!(resolve_world("maze", &dir), dir.join("worlds/maze.yaml"));
        assert_eq!(resolve_world("nothing", &dir), dir.join("worlds/nothing.world"));
        assert_eq!(resolve_world("/abs/a.world", &dir), PathBuf::from("/abs/a.world"));
        assert_eq!(resolve_world("worlds/x.world", &dir), dir.join("worlds/x.world"));
        assert_eq!(resolve_relative("/abs/b", &dir), PathBuf::from("/abs/b"));
        assert_eq!(resolve_relative("no/such/file", &dir), dir.join("no/such/file"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
