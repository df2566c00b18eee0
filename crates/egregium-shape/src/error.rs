//! Errors of shape analysis.

use thiserror::Error;

/// Why a shape computation could not be done. Each variant names what was wrong.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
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
    #[error("invalid option {option}: it must be {requirement}")]
    InvalidOption {
        /// The option's name (a field of the options struct).
        option: &'static str,
        /// What it must be.
        requirement: &'static str,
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
}
