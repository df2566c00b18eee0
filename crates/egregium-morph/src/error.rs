//! The errors of egregium-morph.

use std::path::PathBuf;

/// What can go wrong building, using, reading or writing a morphable model.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A training shape whose connectivity differs from the first one's: `difference`
    /// names the first difference (vertex count, face count, or the first face whose
    /// corners differ).
    #[error("{file}: connectivity differs from {reference}'s: {difference}")]
    Connectivity {
        /// The shape that differs.
        file: String,
        /// The first shape, which sets the connectivity.
        reference: String,
        /// The first difference.
        difference: String,
    },
    /// A model needs at least two training shapes.
    #[error("a morphable model needs at least 2 training shapes, got {n}")]
    TooFewSamples {
        /// How many there were.
        n: usize,
    },
    /// A shape with no vertex.
    #[error("{file}: the shape has no vertex")]
    Empty {
        /// The shape.
        file: String,
    },
    /// A NaN or infinite coordinate.
    #[error("{file}: vertex {vertex} has a non-finite coordinate")]
    NonFinite {
        /// The shape.
        file: String,
        /// The first bad vertex (0-based).
        vertex: usize,
    },
    /// A shape with all its (weighted) vertices at one place, which a similarity cannot
    /// scale, or a training set whose aligned shapes are all the same.
    #[error("{file}: {reason}")]
    Degenerate {
        /// The shape or set.
        file: String,
        /// What is degenerate.
        reason: String,
    },
    /// Per-vertex weights that are not one finite non-negative number per vertex with a
    /// positive sum.
    #[error("weights: {reason}")]
    Weights {
        /// What is wrong.
        reason: String,
    },
    /// A shape with another vertex count than the model's.
    #[error("{file}: {found} vertices, the model has {expected}")]
    VertexCount {
        /// The shape.
        file: String,
        /// The model's vertex count.
        expected: usize,
        /// The shape's.
        found: usize,
    },
    /// A bad argument: a component count or variance fraction out of range, a coefficient
    /// vector longer than the model, a non-finite number.
    #[error("{0}")]
    Invalid(String),
    /// Reading a training or target mesh file.
    #[error(transparent)]
    Mesh(#[from] egregium_io::Error),
    /// A file or folder that cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A model file (`.npz`) that is not one, is damaged, or lies about its arrays:
    /// `reason` names the entry or array and what is wrong.
    #[error("{}: {reason}", path.as_ref().map_or("model".into(), |p| p.display().to_string()))]
    ModelFile {
        /// The file, when read from one.
        path: Option<PathBuf>,
        /// What is wrong.
        reason: String,
    },
    /// The dense eigensolver did not converge (not seen in practice; reported rather than
    /// panicking).
    #[error("the eigendecomposition of the Gram matrix did not converge")]
    Eigen,
}

impl Error {
    pub(crate) fn model(reason: impl Into<String>) -> Self {
        Self::ModelFile {
            path: None,
            reason: reason.into(),
        }
    }

    pub(crate) fn with_path(self, p: &std::path::Path) -> Self {
        match self {
            Self::ModelFile { path: None, reason } => Self::ModelFile {
                path: Some(p.to_path_buf()),
                reason,
            },
            e => e,
        }
    }
}
