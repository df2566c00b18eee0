//! Errors of the mesh core.

use thiserror::Error;

/// Why a core operation could not complete. Each variant names the offending element.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A polygon refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {vertex}, but there are only {n_vertices} vertices")]
    IndexOutOfRange {
        /// The face holding the bad index.
        face: usize,
        /// The index as stored.
        vertex: u32,
        /// Number of vertices in the soup.
        n_vertices: usize,
    },
    /// The polygon offsets are not a non-decreasing sequence that starts at 0 and ends at the
    /// number of corners.
    #[error("polygon offsets are malformed at face {face}")]
    BadOffsets {
        /// First face whose offsets are wrong.
        face: usize,
    },
    /// An attribute array does not have one entry per element.
    #[error("attribute `{name}` has {found} entries, expected {expected}")]
    AttributeLength {
        /// Attribute name.
        name: String,
        /// Entries found.
        found: usize,
        /// Entries expected.
        expected: usize,
    },
    /// The mesh is too large for 32-bit element ids.
    #[error("too many {what}: {count} exceeds the u32 id range")]
    TooLarge {
        /// Which elements overflowed.
        what: &'static str,
        /// How many there would be.
        count: usize,
    },
}
