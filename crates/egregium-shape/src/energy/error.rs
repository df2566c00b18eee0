//! Errors of the deformation energies.

use thiserror::Error;

/// Which of the two meshes of an energy comparison an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// The reference (undeformed) mesh.
    Reference,
    /// The deformed mesh.
    Deformed,
}

impl std::fmt::Display for Which {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Which::Reference => "reference",
            Which::Deformed => "deformed",
        })
    }
}

/// Why two meshes could not be compared. Each variant names the mesh and element at fault.
///
/// Kept beside the energies (not in [`crate::Error`]) so that the comparison's
/// correspondence errors name both meshes.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum EnergyError {
    /// The two meshes have different numbers of vertices.
    #[error(
        "the meshes are not in correspondence: {reference} reference vertices against {deformed} deformed"
    )]
    VertexCount {
        /// Vertices of the reference mesh.
        reference: usize,
        /// Vertices of the deformed mesh.
        deformed: usize,
    },
    /// The two meshes have different numbers of faces.
    #[error(
        "the meshes are not in correspondence: {reference} reference faces against {deformed} deformed"
    )]
    FaceCount {
        /// Faces of the reference mesh.
        reference: usize,
        /// Faces of the deformed mesh.
        deformed: usize,
    },
    /// A face has different corners in the two meshes (the connectivity must be the same).
    #[error(
        "the meshes have different connectivity: face {face} is {reference:?} in the reference and {deformed:?} in the deformed mesh"
    )]
    Connectivity {
        /// The first such face (file order).
        face: usize,
        /// Its corners in the reference.
        reference: Vec<u32>,
        /// Its corners in the deformed mesh.
        deformed: Vec<u32>,
    },
    /// A mesh could not be set up (malformed soup, non-finite coordinates, position count).
    #[error("{which} mesh: {source}")]
    Geometry {
        /// The mesh at fault.
        which: Which,
        /// What geometry reported.
        source: egregium_geom::Error,
    },
    /// An option is out of its range.
    #[error("option {name} = {value} is invalid: it must be finite and ≥ 0")]
    InvalidOption {
        /// The option's field name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}
