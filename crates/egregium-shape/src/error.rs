//! Errors of shape analysis, the deformation energies' included.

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

/// Why a shape computation could not be done. Each variant names what was wrong.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The spatial index over the symmetry measure's samples could not be built (more than
    /// `u32::MAX` samples; the samples are finite by then).
    #[error(transparent)]
    Spatial(#[from] egregium_spatial::Error),
    /// The soup's offsets or indices are malformed (see
    /// [`PolygonSoup::validate`](egregium_core::PolygonSoup::validate)).
    #[error("invalid polygon soup: {0}")]
    InvalidSoup(egregium_core::Error),
    /// A vertex that takes part has a NaN or infinite coordinate.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFinite {
        /// The first such vertex.
        vertex: usize,
    },
    /// The coordinates are finite but so large that the moments overflow `f64`.
    #[error("the coordinates are too large: the moments overflow f64")]
    Overflow,
    /// There is nothing to measure: no face with three corners and positive area (area
    /// measures), or no referenced vertex (vertex measures), or no point (Procrustes).
    #[error("the shape is empty: {what}")]
    Empty {
        /// What was missing.
        what: &'static str,
    },
    /// The enclosed-solid centroid needs a closed, consistently wound surface: every
    /// polygon edge used exactly twice, once in each direction.
    #[error(
        "the surface does not enclose a solid: edge {a}–{b} is {problem}; the solid centroid \
         needs a closed, consistently wound surface"
    )]
    NotClosed {
        /// One endpoint of the first offending edge (the smaller vertex index).
        a: u32,
        /// The other endpoint.
        b: u32,
        /// What is wrong with it (`"a boundary edge"`, `"used 3 times"`, `"wound the same way
        /// by both faces"`).
        problem: &'static str,
    },
    /// The enclosed volume is zero to rounding (a flat or self-cancelling surface).
    #[error("the enclosed volume {volume:e} is zero to rounding (|V| ≤ {threshold:e})")]
    ZeroVolume {
        /// The signed volume computed.
        volume: f64,
        /// The threshold it fell under (`1e-12·A^{3/2}`, `A` the surface area).
        threshold: f64,
    },
    /// An option is out of its range.
    #[error("invalid option {option} = {value}: it must be {requirement}")]
    InvalidOption {
        /// The option's name (a field of the options struct).
        option: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// More surface samples were asked for than
    /// [`MAX_SAMPLES`](crate::sample::MAX_SAMPLES) (refused before allocating).
    #[error("{requested} surface samples asked for: at most {limit} are drawn")]
    TooManySamples {
        /// The count asked for.
        requested: usize,
        /// The limit, [`MAX_SAMPLES`](crate::sample::MAX_SAMPLES).
        limit: usize,
    },
    /// Two configurations that must be in correspondence have different numbers of points.
    #[error("the shapes are not in correspondence: {source_len} points against {target_len}")]
    CountMismatch {
        /// Points of the first (source) shape.
        source_len: usize,
        /// Points of the second (target) shape.
        target_len: usize,
    },
    /// A configuration has all its points at one place to rounding: it has no size, so no
    /// scale or rotation can be fitted to it.
    #[error("the {which} configuration has zero size (all points coincide to rounding)")]
    ZeroSize {
        /// `"source"`, `"target"`, `"first"` or `"second"`.
        which: &'static str,
    },
    /// The two meshes of an energy comparison have different numbers of vertices.
    #[error(
        "the meshes are not in correspondence: {reference} reference vertices against {deformed} deformed"
    )]
    VertexCount {
        /// Vertices of the reference mesh.
        reference: usize,
        /// Vertices of the deformed mesh.
        deformed: usize,
    },
    /// The two meshes of an energy comparison have different numbers of faces.
    #[error(
        "the meshes are not in correspondence: {reference} reference faces against {deformed} deformed"
    )]
    FaceCount {
        /// Faces of the reference mesh.
        reference: usize,
        /// Faces of the deformed mesh.
        deformed: usize,
    },
    /// A face has different corners in the two meshes of an energy comparison (the
    /// connectivity must be the same).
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
    /// A mesh of an energy comparison could not be set up (malformed soup, non-finite
    /// coordinates or ones beyond ±[`egregium_geom::MAX_COORDINATE`], position count).
    #[error("{which} mesh: {source}")]
    Geometry {
        /// The mesh at fault.
        which: Which,
        /// What geometry reported.
        source: egregium_geom::Error,
    },
}
