//! Geodesic distances from source vertices: the heat method of Crane, Weischedel and
//! Wardetzky (2013) as a solver object that factors once ([`HeatGeodesics`]), exact
//! shortest paths along the mesh edges ([`graph_distances`], Dijkstra), and both per input
//! vertex of a polygon soup ([`soup_geodesic`]).
//!
//! Conventions shared by every function here: distances are per **mesh** vertex (per input
//! vertex for [`soup_geodesic`]), 0 at the sources, `+∞` on every vertex that no path from a
//! source reaches (other connected components, isolated vertices); a source may be given
//! more than once.

mod components;
pub(crate) use components::matrix_components;
mod graph;
mod heat;
mod soup;

pub use graph::graph_distances;
pub use heat::{
    HeatBoundary, HeatGeodesics, HeatLaplacian, HeatOperators, HeatOptions, heat_distances,
};
pub use soup::{GeodesicMethod, soup_geodesic};

use egregium_core::VertexId;

use crate::Error;

/// Checks that there is at least one source and that every source is a vertex.
fn check_sources(sources: &[VertexId], n_vertices: usize) -> Result<(), Error> {
    if sources.is_empty() {
        return Err(Error::NoSource);
    }
    match sources.iter().find(|s| s.idx() >= n_vertices) {
        Some(s) => Err(Error::SourceOutOfRange {
            vertex: s.0,
            n_vertices,
        }),
        None => Ok(()),
    }
}
