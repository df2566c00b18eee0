//! Discrete differential geometry on egregium meshes (issue 3): the lazily filled
//! [`Geometry`] cache, vertex and corner normals, Laplace–Beltrami operators (cotangent, uniform and
//! the robust intrinsic Delaunay Laplacian of Sharp and Crane), curvatures (mean, Gaussian,
//! principal with directions and point classes), gradient and divergence of
//! piecewise-linear fields, k-harmonic interpolation, the sparse [`Cholesky`] factorization, the
//! Laplace [`spectrum()`] and geodesic distances (the heat method and edge-graph Dijkstra).
//!
//! Conventions (pinned in DESIGN.md): `L` is the positive semi-definite cotangent matrix,
//! `L_ij = −½(cot α_ij + cot β_ij)`, `L_ii = −Σ_j L_ij`; `M` the lumped mass (mixed
//! Voronoi by default); `Δ ≈ −M⁻¹L`. With outward normals a sphere of radius r has
//! H = +1/r and K = 1/r². Every algorithm here needs triangles: polygon soups are
//! fan-triangulated from each polygon's first corner by [`TriangleMesh::from_soup`].
//! Per-vertex results are per vertex of the file, in loading order (see [`VertexSpace`]:
//! a non-manifold vertex is one row, its fans combined; [`Geometry::split`] gives one row
//! per fan).
//!
//! ```
//! use egregium_core::PolygonSoup;
//! use egregium_geom::{TriangleMesh, curvature, laplacian::MassKind};
//!
//! // A regular octahedron.
//! let p = vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
//!              [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
//! let f = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
//!          [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
//! let tm = TriangleMesh::from_soup(&PolygonSoup::from_triangles(p, &f)).unwrap();
//! let geom = tm.geometry().unwrap();
//! let area: f64 = geom.vertex_areas(MassKind::MixedVoronoi).iter().sum();
//! assert!((area - geom.surface_area()).abs() < 1e-12);
//! // Gauss–Bonnet: the angle defects sum to 2πχ = 4π.
//! let total = curvature::total_angle_defect(&geom);
//! assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-12);
//! let l = geom.cotan_laplacian();
//! assert!(l.matvec(&[1.0; 6]).iter().all(|x| x.abs() < 1e-12));
//! ```

pub mod corner_normals;
pub mod curvature;
pub mod error;
pub mod factor;
pub mod geodesic;
pub mod geometry;
pub mod gradient;
pub mod harmonic;
pub mod laplacian;
pub mod normals;
mod orient;
pub mod principal;
pub mod robust;
pub mod sparse;
pub mod spectrum;

pub use corner_normals::{CornerNormals, corner_normals};
pub use curvature::{
    Curvatures, NormalFallback, SoupCurvatures, Undefined, curvatures, soup_curvatures,
    soup_curvatures_with,
};
pub use error::{Error, MAX_COORDINATE};
pub use factor::Cholesky;
pub use geodesic::{
    GeodesicMethod, HeatBoundary, HeatGeodesics, HeatLaplacian, HeatOperators, HeatOptions,
    graph_distances, heat_distances, soup_geodesic,
};
pub use geometry::{Geometry, TriangleMesh, VertexSpace};
pub use gradient::{divergence, face_gradients};
pub use harmonic::{Harmonic, MAX_HARMONIC_ORDER, harmonic};
pub use laplacian::{
    MassKind, cotan_laplacian, full_mass_matrix, mass_matrix, uniform_laplacian, vertex_areas,
};
pub use normals::{NormalWeighting, VertexNormals, vertex_normals};
pub use principal::{
    BoundaryOperator, ClassifyOptions, PointClass, PrincipalCurvatures, PrincipalOptions, classify,
    point_classes, principal_curvatures, principal_curvatures_with,
};
pub use robust::{
    IntrinsicTriangulation, RobustLaplacian, RobustOptions, RobustReport, robust_intrinsic,
    robust_laplacian, robust_laplacian_soup,
};
pub use sparse::{CsrError, SparseMatrix};
pub use spectrum::{
    MAX_BLOCK_SIZE, MAX_EIGENPAIRS, Multiplicities, Spectrum, SpectrumOptions, spectrum,
};
