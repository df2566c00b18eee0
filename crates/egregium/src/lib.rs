//! egregium: representing, storing, analysing and visualising 3D shapes.
//!
//! This facade re-exports the workspace crates: [`core`] (ids, polygon soups, half-edge
//! meshes, topology diagnosis), [`io`] (OBJ, PLY, STL, OFF), [`geom`] (normals, Laplacians,
//! curvatures, gradient and divergence, spectra, geodesics), [`shape`] (normalization,
//! symmetry, alignment, deformation energies) and [`render`] (pictures).
//! `use egregium::prelude::*` brings the everyday types into scope.
//!
//! ```
//! use egregium::prelude::*;
//!
//! // A unit cube of six quads, written as OBJ and read back.
//! let quads: [[u32; 4]; 6] =
//!     [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]];
//! let corners = (0..8u32).map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64]);
//! let mut positions: Vec<[f64; 3]> = corners.collect();
//! positions.swap(2, 3); // vertices 0..4 go round the bottom face
//! positions.swap(6, 7);
//! let soup = PolygonSoup::from_polygons(positions, &quads);
//! let mut obj = Vec::new();
//! egregium::io::write_to(&mut obj, &soup, Format::Obj, &Default::default())?;
//! let loaded = egregium::io::read_bytes(&obj, Format::Obj, &Default::default())?;
//! assert_eq!(loaded.soup, soup); // nothing lost, nothing reordered
//!
//! // What the file holds, before any repair.
//! let d = diagnose(&loaded.soup);
//! assert_eq!((d.n_vertices, d.n_edges, d.n_faces, d.genus), (8, 12, 6, Some(0)));
//! assert!((d.volume - 1.0).abs() < 1e-12);
//!
//! // The half-edge mesh: O(1) navigation, one-rings in counter-clockwise order.
//! let (mesh, report) = SurfaceMesh::from_soup(&loaded.soup)?;
//! assert!(report.is_manifold());
//! let v = VertexId(0);
//! assert_eq!(mesh.valence(v), 3);
//! for h in mesh.outgoing_halfedges(v) {
//!     assert_eq!(mesh.tail(h), v);
//!     assert_eq!(mesh.twin(mesh.twin(h)), h);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub use egregium_core as core;
pub use egregium_geom as geom;
pub use egregium_io as io;
pub use egregium_render as render;
pub use egregium_shape as shape;

/// The everyday types.
pub mod prelude {
    pub use egregium_core::diagnosis::{Diagnosis, diagnose};
    pub use egregium_core::{EdgeId, FaceId, HalfedgeId, PolygonSoup, SurfaceMesh, VertexId};
    pub use egregium_io::{Format, read, write};
}
