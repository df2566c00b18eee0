//! Errors of the point-cloud crate.

use std::path::PathBuf;

use thiserror::Error;

/// Why a point-cloud operation failed. Each variant names the offending file, line, point
/// or argument.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// A PLY or OBJ file failed in egregium-io's reader or writer (the message names the
    /// file and the line or byte offset).
    #[error(transparent)]
    Mesh(#[from] egregium_io::Error),
    /// A text cloud (XYZ, PTS, CSV) is malformed.
    #[error("{}{format}: line {line}: {reason}", path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Parse {
        /// The file, when read from one.
        path: Option<PathBuf>,
        /// `"XYZ"`, `"PTS"` or `"CSV"`.
        format: &'static str,
        /// 1-based line number.
        line: usize,
        /// What is wrong there.
        reason: String,
    },
    /// The extension names no point-cloud format.
    #[error(
        "{}: unknown point-cloud format (known: .ply, .xyz, .xyzn, .xyzrgb, .pts, .csv, .txt, .obj)",
        path.display()
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// What the file holds or the cloud carries cannot be represented.
    #[error("{}{reason}", path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Unsupported {
        /// The file, when there is one.
        path: Option<PathBuf>,
        /// What cannot be represented.
        reason: String,
    },
    /// A point has a NaN or infinite coordinate.
    #[error("point {index} has a non-finite coordinate: {value:?}")]
    NonFinite {
        /// Its index.
        index: usize,
        /// Its coordinates.
        value: [f64; 3],
    },
    /// An argument is out of its range (`k = 0`, a negative radius, …).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// An attribute has the wrong number of entries.
    #[error("{what} has {found} entries, but the cloud has {expected} points")]
    Length {
        /// Which attribute.
        what: String,
        /// Its length.
        found: usize,
        /// The number of points.
        expected: usize,
    },
    /// There is nothing to work on (an empty cloud, a mesh without area).
    #[error("empty input: {0}")]
    Empty(String),
    /// A depth image file is malformed or of a kind not read (the message names the file).
    #[error("{}: {reason}", path.display())]
    DepthFile {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The spatial index refused the points.
    #[error(transparent)]
    Spatial(#[from] egregium_spatial::Error),
    /// Sampling the mesh failed.
    #[error(transparent)]
    Shape(#[from] egregium_shape::Error),
}

/// `Result` with the point-cloud [`enum@Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
