//! egregium: representing, storing, analysing and visualising 3D shapes.
//!
//! This facade re-exports the workspace crates: [`core`] (ids, polygon soups, half-edge
//! meshes, topology diagnosis) and [`io`] (OBJ, PLY, STL, OFF). `use egregium::prelude::*`
//! brings the everyday types into scope.

pub use egregium_core as core;
pub use egregium_io as io;

/// The everyday types.
pub mod prelude {
    pub use egregium_core::{EdgeId, FaceId, HalfedgeId, PolygonSoup, VertexId};
    pub use egregium_io::{Format, read, write};
}
