//! Where `model://` and `package://` URIs are looked up.

use std::path::{Path, PathBuf};

/// Folders searched for Gazebo models (`model://NAME`) and ROS packages
/// (`package://PKG/...`).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ModelSearchPath {
    /// Folders holding model folders (`DIR/NAME/model.config`), searched in
    /// order: `GAZEBO_MODEL_PATH` entries first, then `<package>/models`.
    pub model_dirs: Vec<PathBuf>,
    /// ROS package roots (`ROS_PACKAGE_PATH` entries), searched in order.
    pub package_dirs: Vec<PathBuf>,
}

/// How deep below a `ROS_PACKAGE_PATH` entry to look for a package, as
/// rospack crawls it (it stops at the first folder holding a package.xml).
const PACKAGE_CRAWL_DEPTH: usize = 4;

impl ModelSearchPath {
    /// An explicit search path (for tests and for callers with their own
    /// configuration).
    pub fn new(model_dirs: Vec<PathBuf>, package_dirs: Vec<PathBuf>) -> Self {
        Self { model_dirs, package_dirs }
    }

    /// `GAZEBO_MODEL_PATH` entries, then `package_root/models`, for models;
    /// `ROS_PACKAGE_PATH` entries, then `package_root` itself (so that
    /// `package://pro_dueling/...` works from a source checkout without a
    /// ROS environment), for packages.
    pub fn from_env(package_root: &Path) -> Self {
        let mut model_dirs = split_path_var("GAZEBO_MODEL_PATH");
        model_dirs.push(package_root.join("models"));
        let mut package_dirs = split_path_var("ROS_PACKAGE_PATH");
        package_dirs.push(package_root.to_path_buf());
        Self { model_dirs, package_dirs }
    }

    /// Only `ROS_PACKAGE_PATH` (what a URDF needs).
    pub fn ros_packages_from_env() -> Self {
        Self { model_dirs: Vec::new(), package_dirs: split_path_var("ROS_PACKAGE_PATH") }
    }

    /// The folder of Gazebo model `name`: the first `DIR/name` of
    /// `model_dirs` that holds a `model.config` or a `model.sdf`.
    pub fn find_model(&self, name: &str) -> Option<PathBuf> {
        if name.is_empty() || name.contains("..") {
            return None;
        }
        self.model_dirs
            .iter()
            .map(|d| d.join(name))
            .find(|d| d.join("model.config").is_file() || d.join("model.sdf").is_file())
    }

    /// The root folder of ROS package `pkg`: a folder holding a package.xml
    /// whose `<name>` is `pkg`, or else a folder named `pkg`, found in
    /// or below a `package_dirs` entry (depth-first, in directory order
    /// sorted by name so that the result does not depend on the filesystem).
    pub fn find_package(&self, pkg: &str) -> Option<PathBuf> {
        if pkg.is_empty() || pkg.contains('/') || pkg.contains("..") {
            return None;
        }
        for root in &self.package_dirs {
            if let Some(found) = crawl_for_package(root, pkg, PACKAGE_CRAWL_DEPTH) {
                return Some(found);
            }
        }
        // Second chance: a folder named like the package without a manifest.
        for root in &self.package_dirs {
            if root.file_name().is_some_and(|n| n == pkg) && root.is_dir() {
                return Some(root.clone());
            }
            if root.join(pkg).is_dir() {
                return Some(root.join(pkg));
            }
        }
        None
    }

    /// Every folder that would be searched for a model, for error messages.
    pub fn model_dirs(&self) -> &[PathBuf] {
        &self.model_dirs
    }
}

fn split_path_var(var: &str) -> Vec<PathBuf> {
    std::env::var_os(var)
        .map(|v| std::env::split_paths(&v).filter(|p| !p.as_os_str().is_empty()).collect())
        .unwrap_or_default()
}

/// The `<name>` of the package.xml in `dir`, if there is a readable one.
pub(crate) fn package_name(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("package.xml")).ok()?;
    let doc = roxmltree::Document::parse(&text).ok()?;
    let name = doc
        .root_element()
        .children()
        .find(|c| c.is_element() && c.tag_name().name() == "name")?;
    Some(name.text()?.trim().to_string())
}

fn crawl_for_package(dir: &Path, pkg: &str, depth: usize) -> Option<PathBuf> {
    if !dir.is_dir() || dir.join("CATKIN_IGNORE").exists() {
        return None;
    }
    if dir.join("package.xml").is_file() {
        // rospack does not look inside a package for more packages.
        return (package_name(dir).as_deref() == Some(pkg)).then(|| dir.to_path_buf());
    }
    if depth == 0 {
        return None;
    }
    let mut subdirs: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.is_dir() && !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')))
        .collect();
    subdirs.sort();
    subdirs.into_iter().find_map(|d| crawl_for_package(&d, pkg, depth - 1))
}

/// What a URI in a description file points at.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum UriTarget {
    /// A file path, resolved.
    File(PathBuf),
    /// `model://NAME/...` with no such model on the search path.
    MissingModel { model: String },
    /// `package://PKG/...` with no such package on the search path.
    MissingPackage { package: String },
}

/// Resolves a file URI as Gazebo and ROS tools do: `model://NAME/rest`
/// through the model path, `package://PKG/rest` through the package path,
/// `file:///abs` and absolute paths as given, anything else relative to
/// `base_dir` (the folder of the file that names it).
pub(crate) fn resolve_uri(uri: &str, base_dir: &Path, search: &ModelSearchPath) -> UriTarget {
    if let Some(rest) = uri.strip_prefix("model://") {
        let (model, sub) = rest.split_once('/').unwrap_or((rest, ""));
        return match search.find_model(model) {
            Some(dir) => UriTarget::File(dir.join(sub)),
            None => UriTarget::MissingModel { model: model.to_string() },
        };
    }
    if let Some(rest) = uri.strip_prefix("package://") {
        let (pkg, sub) = rest.split_once('/').unwrap_or((rest, ""));
        return match search.find_package(pkg) {
            Some(dir) => UriTarget::File(dir.join(sub)),
            None => UriTarget::MissingPackage { package: pkg.to_string() },
        };
    }
    let path = uri.strip_prefix("file://").unwrap_or(uri);
    let p = Path::new(path);
    if p.is_absolute() {
        UriTarget::File(p.to_path_buf())
    } else {
        UriTarget::File(base_dir.join(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("pro_dueling_search_{tag}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn package_found_by_manifest_name_not_folder_name() {
        let root = temp_dir("pkg");
        let pkg = root.join("src").join("checkout_folder");
        std::fs::create_dir_all(pkg.join("meshes")).unwrap();
        std::fs::write(pkg.join("package.xml"), "<package format='3'><name>my_robot</name></package>").unwrap();
        // A folder named like the package but without the manifest loses to
        // the manifest match.
        std::fs::create_dir_all(root.join("my_robot")).unwrap();
        let s = ModelSearchPath::new(vec![], vec![root.clone()]);
        assert_eq!(s.find_package("my_robot"), Some(pkg.clone()));
        assert_eq!(
            resolve_uri("package://my_robot/meshes/a.stl", Path::new("/x"), &s),
            UriTarget::File(pkg.join("meshes/a.stl"))
        );
        assert_eq!(s.find_package("other"), None);
        // The plain folder is the fallback when no manifest names it.
        std::fs::create_dir_all(root.join("plain")).unwrap();
        assert_eq!(s.find_package("plain"), Some(root.join("plain")));
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn model_uri_uses_first_folder_with_model_config() {
        let a = temp_dir("models_a");
        let b = temp_dir("models_b");
        std::fs::create_dir_all(a.join("box")).unwrap(); // no model.config: skipped
        std::fs::create_dir_all(b.join("box")).unwrap();
        std::fs::write(b.join("box/model.config"), "<model/>").unwrap();
        let s = ModelSearchPath::new(vec![a.clone(), b.clone()], vec![]);
        assert_eq!(s.find_model("box"), Some(b.join("box")));
        assert_eq!(
            resolve_uri("model://box/meshes/m.stl", Path::new("/x"), &s),
            UriTarget::File(b.join("box/meshes/m.stl"))
        );
        assert_eq!(
            resolve_uri("model://nothing", Path::new("/x"), &s),
            UriTarget::MissingModel { model: "nothing".into() }
        );
        assert_eq!(resolve_uri("m.stl", Path::new("/x"), &s), UriTarget::File(PathBuf::from("/x/m.stl")));
        assert_eq!(resolve_uri("file:///y/m.stl", Path::new("/x"), &s), UriTarget::File(PathBuf::from("/y/m.stl")));
        std::fs::remove_dir_all(&a).unwrap();
        std::fs::remove_dir_all(&b).unwrap();
    }
}
