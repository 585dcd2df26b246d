//! The one error type of the model layer.

use std::path::PathBuf;
use thiserror::Error;

/// Everything that can go wrong while reading a robot, a world, a map or the
/// task list. Every variant names the file; those about a particular element
/// also name it and, when the XML parser knows it, the line (1-based; 0 when
/// unknown, e.g. for a value that came from urdf-rs, which keeps no positions).
#[derive(Debug, Error)]
pub enum ModelError {
    /// The file could not be read (missing, unreadable, not UTF-8, not a
    /// regular file, over its size cap).
    #[error("{file}: cannot read: {source}")]
    Read {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },

    /// The text is not well-formed XML.
    #[error("{file}:{line}:{column}: malformed XML: {message}")]
    Xml {
        file: PathBuf,
        line: u32,
        column: u32,
        message: String,
    },

    /// A required element or attribute is missing, or an element is in the
    /// wrong place, or a reference (joint parent, plugin joint) is dangling.
    #[error("{file}:{line}: <{element}>: {message}")]
    Invalid {
        file: PathBuf,
        element: String,
        line: u32,
        message: String,
    },

    /// A number (or a vector of numbers, or a boolean) could not be parsed.
    #[error("{file}:{line}: <{element}>: cannot read {text:?} as {expected}")]
    BadNumber {
        file: PathBuf,
        element: String,
        line: u32,
        text: String,
        expected: String,
    },

    /// A feature of the format this subset deliberately does not implement.
    #[error("{file}:{line}: <{element}>: not supported: {message}")]
    Unsupported {
        file: PathBuf,
        element: String,
        line: u32,
        message: String,
    },

    /// urdf-rs rejected the description after the XML itself parsed.
    #[error("{file}: <robot>: URDF rejected: {message}")]
    Urdf { file: PathBuf, message: String },

    /// An `<include>` (or a mesh) names a `model://` URI that no folder of
    /// the search path holds.
    #[error("{file}:{line}: <{element}>: {uri} not found in the model search path {searched:?} (GAZEBO_MODEL_PATH, then the package's models/)")]
    MissingInclude {
        file: PathBuf,
        element: String,
        line: u32,
        uri: String,
        searched: Vec<PathBuf>,
    },

    /// A `package://` URI names a package that ROS_PACKAGE_PATH does not hold.
    #[error("{file}:{line}: <{element}>: {uri}: package {package:?} not found in ROS_PACKAGE_PATH {searched:?}")]
    MissingPackage {
        file: PathBuf,
        element: String,
        line: u32,
        uri: String,
        package: String,
        searched: Vec<PathBuf>,
    },

    /// A mesh file is not a readable STL.
    #[error("{file}: bad STL: {message}")]
    Stl { file: PathBuf, message: String },

    /// A PGM image (occupancy map) is malformed.
    #[error("{file}: bad PGM image: {message}")]
    Image { file: PathBuf, message: String },

    /// A YAML file (map metadata, task list) is malformed or misses a field.
    #[error("{file}: {message}")]
    Yaml { file: PathBuf, message: String },
}

impl ModelError {
    /// The file this error is about.
    pub fn file(&self) -> &std::path::Path {
        match self {
            Self::Read { file, .. }
            | Self::Xml { file, .. }
            | Self::Invalid { file, .. }
            | Self::BadNumber { file, .. }
            | Self::Unsupported { file, .. }
            | Self::Urdf { file, .. }
            | Self::MissingInclude { file, .. }
            | Self::MissingPackage { file, .. }
            | Self::Stl { file, .. }
            | Self::Image { file, .. }
            | Self::Yaml { file, .. } => file,
        }
    }
}

/// Reads a whole text file of `kind`, bounded (see [`crate::input_file`]),
/// mapping the failure to [`ModelError::Read`].
pub(crate) fn read_text(path: &std::path::Path, kind: crate::input_file::Kind) -> Result<String, ModelError> {
    crate::input_file::read_text(path, kind).map_err(|source| ModelError::Read {
        file: path.to_path_buf(),
        source,
    })
}

/// Reads a whole binary file of `kind`, bounded (see [`crate::input_file`]),
/// mapping the failure to [`ModelError::Read`].
pub(crate) fn read_bytes(path: &std::path::Path, kind: crate::input_file::Kind) -> Result<Vec<u8>, ModelError> {
    crate::input_file::read(path, kind).map_err(|source| ModelError::Read {
        file: path.to_path_buf(),
        source,
    })
}
