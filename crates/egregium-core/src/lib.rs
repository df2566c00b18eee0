//! Mesh core of egregium: element ids, the [`PolygonSoup`] that readers produce, the
//! half-edge [`SurfaceMesh`] built from it, and the topology
//! diagnosis of a soup as given.
//!
//! Conventions (pinned for the whole project):
//! - vertices keep file order, all of them, unreferenced ones included;
//! - polygons are kept as polygons; where triangles are needed they are fan-triangulated
//!   from the first corner: `(c0,c1,c2), (c0,c2,c3), …`;
//! - coordinates are `f64`, indices `u32`.
//!
//! ```
//! use egregium_core::{PolygonSoup, SurfaceMesh, VertexId, diagnose};
//!
//! // A bowtie: two triangles sharing only vertex 0.
//! let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0],
//!              [-1.0, 0.0, 0.0], [-1.0, -1.0, 0.0]];
//! let soup = PolygonSoup::from_triangles(p, &[[0, 1, 2], [0, 3, 4]]);
//! // The diagnosis reports the file as given ...
//! let d = diagnose(&soup);
//! assert_eq!((d.n_nonmanifold_vertices, d.is_vertex_manifold), (1, false));
//! // ... the half-edge mesh repairs by its documented policy: vertex 0 splits into one
//! // vertex per fan, the new one after the input vertices.
//! let (mesh, report) = SurfaceMesh::from_soup(&soup)?;
//! assert_eq!((mesh.n_vertices(), report.n_split_vertices), (6, 1));
//! assert_eq!(mesh.vertex_origin(VertexId(5)), VertexId(0));
//! # Ok::<(), egregium_core::Error>(())
//! ```

pub mod attributes;
pub mod diagnosis;
pub mod error;
pub mod ids;
pub mod pages;
pub mod rng;
pub mod soup;
pub mod sum;
pub mod surface_mesh;
pub mod vec3;

pub use attributes::{
    Attributes, CornerAttribute, Element, FaceLabels, Layout, Property, PropertyData, ScalarType,
    ScalarTypes, SubdivisionTag, SubdivisionTags,
};
pub use diagnosis::{Diagnosis, diagnose};
pub use error::Error;
pub use ids::{EdgeId, FaceId, HalfedgeId, VertexId};
pub use soup::PolygonSoup;
pub use surface_mesh::{BuildReport, SurfaceMesh};
