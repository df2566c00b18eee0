//! Errors of the spatial indices.

use thiserror::Error;

/// Why an index could not be built or a batch of queries could not be answered. Each
/// variant names the offending element.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A point, vertex, query or box has a NaN or infinite coordinate.
    #[error("{what} {index} has a non-finite coordinate: {value:?}")]
    NonFinite {
        /// What the element is: `"point"`, `"vertex"`, `"query"`, `"box"`, `"ray"`.
        what: &'static str,
        /// Its index in the slice given.
        index: usize,
        /// Its coordinates as given (for a box, the corner that is not finite).
        value: [f64; 3],
    },
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "triangle {triangle} refers to vertex {vertex}, but there are only {n_vertices} vertices"
    )]
    IndexOutOfRange {
        /// The triangle holding the bad index.
        triangle: usize,
        /// The index as stored.
        vertex: u32,
        /// Number of vertices given.
        n_vertices: usize,
    },
    /// A primitive's box has `min > max` on some axis (an empty box can never be found).
    #[error("box {index} is empty: min {min:?} is above max {max:?}")]
    EmptyBox {
        /// The primitive's index.
        index: usize,
        /// The box's lower corner.
        min: [f64; 3],
        /// The box's upper corner.
        max: [f64; 3],
    },
    /// A ray's direction is zero (every component is 0 or subnormal).
    #[error("ray direction {direction:?} is zero")]
    ZeroDirection {
        /// The direction as given.
        direction: [f64; 3],
    },
    /// More elements than 32-bit ids can number.
    #[error("too many {what}: {count} exceeds the u32 id range")]
    TooLarge {
        /// Which elements overflowed.
        what: &'static str,
        /// How many were given.
        count: usize,
    },
    /// A parameter of a query is NaN or out of its range.
    #[error("invalid parameter `{name}` = {value} ({reason})")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
}

/// `Result` with the spatial [`enum@Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// The index of the first element of `items` with a non-finite coordinate, as an error.
pub(crate) fn check_finite(what: &'static str, items: &[[f64; 3]]) -> Result<()> {
    match items.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite {
            what,
            index,
            value: items[index],
        }),
    }
}

/// `count` as a u32 id range, or [`Error::TooLarge`].
pub(crate) fn check_count(what: &'static str, count: usize) -> Result<()> {
    if count > u32::MAX as usize {
        return Err(Error::TooLarge { what, count });
    }
    Ok(())
}
