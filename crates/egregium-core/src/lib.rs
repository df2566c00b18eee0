//! Mesh core of egregium: element ids, the [`PolygonSoup`] that readers produce, the
//! half-edge [`SurfaceMesh`] built from it, and the topology
//! diagnosis of a soup as given.
//!
//! Conventions (pinned for the whole project):
//! - vertices keep file order, all of them, unreferenced ones included;
//! - polygons are kept as polygons; where triangles are needed they are fan-triangulated
//!   from the first corner: `(c0,c1,c2), (c0,c2,c3), …`;
//! - coordinates are `f64`, indices `u32`.

pub mod attributes;
pub mod diagnosis;
pub mod error;
pub mod ids;
pub mod soup;
pub mod surface_mesh;
pub mod vec3;

pub use attributes::{
    Attributes, CornerAttribute, Element, FaceLabels, Layout, Property, PropertyData, ScalarType,
    ScalarTypes,
};
pub use diagnosis::{Diagnosis, diagnose};
pub use error::Error;
pub use ids::{EdgeId, FaceId, HalfedgeId, VertexId};
pub use soup::PolygonSoup;
pub use surface_mesh::{BuildReport, SurfaceMesh};
