//! egregium: representing, storing, analysing and visualising 3D shapes.
//!
//! This facade re-exports the workspace crates: [`core`] (ids, polygon soups, half-edge
//! meshes, topology diagnosis), [`io`] (OBJ, PLY, STL, OFF), [`geom`] (normals, Laplacians,
//! curvatures, gradient and divergence, spectra, geodesics), [`shape`] (normalization,
//! symmetry, alignment, deformation energies), [`render`] (pictures), [`parametric`]
//! (parametric curves and surfaces with exact differential geometry, patches, `.bpt`
//! networks), [`subdivision`] (Loop, Catmull–Clark, bilinear and midpoint refinement
//! with OpenSubdiv's creases, corners and boundary rules), [`spatial`] (the k-d tree and
//! the triangle BVH: nearest neighbours, closest points, watertight ray casting) and
//! [`implicit`] (implicit surfaces: quadrics, metaballs, CSG, level-set curvature, marching
//! cubes, ray casting) and [`morph`] (morphable models: PCA shape models of meshes in dense
//! correspondence, stored as `.npz`).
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
//!
//! // Geometry: one row per file vertex (quads fan-triangulated), one error type for `?`.
//! let tm = TriangleMesh::from_soup(&loaded.soup)?;
//! let geom = tm.geometry()?;
//! let c = curvatures(&geom);
//! // Gauss–Bonnet: the angle defects of a closed genus-0 surface sum to 4π.
//! let total: f64 = c.angle_defect.iter().sum();
//! assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-12);
//! let n = normalize(&loaded.soup, &NormalizeOptions::default())?;
//! assert_eq!(n.transform.len(), 4);
//! # Ok::<(), egregium::Error>(())
//! ```
//!
//! Parametric surfaces and patch networks, with their exact differential geometry:
//!
//! ```
//! use egregium::parametric::catalog::surface_by_name;
//! use egregium::parametric::{NetworkOptions, PatchNetwork, read_bpt_file, tessellate};
//!
//! let torus = surface_by_name("torus", &[("R", 2.0), ("r", 0.5)])?;
//! let g = torus.geometry(0.3, 1.1); // forms, shape operator, k1 ≥ k2, directions, H, K
//! let want = 1.1f64.cos() / (0.5 * (2.0 + 0.5 * 1.1f64.cos()));
//! assert!((g.gaussian - want).abs() < 1e-12);
//! let t = tessellate(torus.as_ref(), 64, 24)?; // welded, exact curvatures per vertex
//! assert_eq!(t.soup.n_vertices(), 64 * 24);
//!
//! let teapot = std::path::Path::new("../egregium-parametric/tests/data/teapot.bpt");
//! let net = PatchNetwork::new(read_bpt_file(teapot)?, NetworkOptions::default())?.flipped();
//! assert_eq!(net.continuity().shared.len(), 52);
//! let mesh = net.tessellate(8)?; // one crack-free mesh, outward normals once flipped
//! assert_eq!(mesh.soup.n_faces(), 32 * 2 * 64 - 8 * 8);
//! # Ok::<(), egregium::Error>(())
//! ```
//!
//! Subdivision surfaces, with OpenSubdiv's creases read from the OBJ `t` tags:
//!
//! ```
//! use egregium::subdivision::{Scheme, SubdivideOptions, subdivide};
//!
//! // The unit cube with its top square an infinitely sharp crease, two Catmull–Clark levels.
//! let cube = egregium::io::read_bytes(
//!     b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
//!       f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n\
//!       t crease 5/1/0 4 5 6 7 4 10\n",
//!     egregium::io::Format::Obj,
//!     &Default::default(),
//! )?
//! .soup;
//! let opts = SubdivideOptions { levels: 2, ..Default::default() };
//! let s = subdivide(&cube, Scheme::CatmullClark, &opts)?;
//! assert_eq!((s.soup.n_vertices(), s.soup.n_faces()), (98, 96));
//! assert_eq!(s.report.n_creases, 4);
//! // the crease stays in the plane z = 1; its children are written back as tags
//! assert_eq!(s.soup.positions[4][2], 1.0);
//! assert_eq!(s.tags.creases.len(), 16);
//! # Ok::<(), egregium::Error>(())
//! ```
//!
//! Implicit surfaces, polygonized into closed manifolds:
//!
//! ```
//! use egregium::implicit::{GridOptions, Implicit, Torus, curvature, polygonize};
//!
//! let torus = Torus::new(1.0, 0.4)?;
//! let c = curvature(&torus, [0.0, 1.4, 0.0]).unwrap(); // outer equator: k1 = 1/r, k2 = 1/(R + r)
//! assert!((c.k1 - 2.5).abs() < 1e-12 && (c.k2 - 1.0 / 1.4).abs() < 1e-12);
//! let mesh = polygonize(&torus, [[-1.5; 3], [1.5; 3]], [64; 3], &GridOptions::default())?;
//! let d = egregium::core::diagnose(&mesh);
//! assert!(d.is_watertight && d.is_edge_manifold && d.genus == Some(1));
//! # Ok::<(), egregium::Error>(())
//! ```
//!
//! Runnable programs for everyday tasks are in `crates/egregium/examples/`
//! (`cargo run --release -p egregium --example curvature_csv`, and `geodesic`,
//! `eigenfunctions`, `symmetry_planes`, `picture`).

pub use egregium_core as core;
pub use egregium_geom as geom;
pub use egregium_implicit as implicit;
pub use egregium_io as io;
pub use egregium_morph as morph;
pub use egregium_parametric as parametric;
pub use egregium_points as points;
pub use egregium_render as render;
pub use egregium_shape as shape;
pub use egregium_spatial as spatial;
pub use egregium_subdivision as subdivision;

/// Any error of the workspace's crates, so that one `?` works across reading, geometry,
/// shape analysis and pictures. Each variant is the crate's own error, unchanged (its
/// message names the offending file line, element or option).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A soup that no mesh can be built from (egregium-core).
    #[error(transparent)]
    Mesh(#[from] egregium_core::Error),
    /// Reading or writing a mesh file (egregium-io).
    #[error(transparent)]
    Io(#[from] egregium_io::Error),
    /// A geometry computation (egregium-geom).
    #[error(transparent)]
    Geometry(#[from] egregium_geom::Error),
    /// Shape analysis (egregium-shape).
    #[error(transparent)]
    Shape(#[from] egregium_shape::Error),
    /// A picture (egregium-render).
    #[error(transparent)]
    Render(#[from] egregium_render::Error),
    /// A parametric curve, surface, patch or `.bpt` file (egregium-parametric).
    #[error(transparent)]
    Parametric(#[from] egregium_parametric::Error),
    /// Subdivision: a bad tag, a face a scheme cannot refine, an output past the size cap
    /// (egregium-subdivision).
    #[error(transparent)]
    Subdivision(#[from] egregium_subdivision::Error),
    /// A spatial index or its queries (egregium-spatial).
    #[error(transparent)]
    Spatial(#[from] egregium_spatial::Error),
    /// An implicit field, grid or polygonization (egregium-implicit).
    #[error(transparent)]
    Implicit(#[from] egregium_implicit::Error),
    /// A point cloud, its file, sampling or normals (egregium-points).
    #[error(transparent)]
    Points(#[from] egregium_points::Error),
    /// A morphable model: its training set, a fit, or its `.npz` file (egregium-morph).
    #[error(transparent)]
    Morph(#[from] egregium_morph::Error),
    /// The operating system, for files a program writes itself (CSV, reports).
    #[error(transparent)]
    Os(#[from] std::io::Error),
}

/// `Result` with the workspace's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// The everyday types and functions: `use egregium::prelude::*;` reaches reading and
/// writing, the soup and the half-edge mesh, the diagnosis, [`Geometry`](geom::Geometry)
/// and its operators, curvatures, geodesics, the Laplace spectrum, normalization,
/// symmetry, pictures, the spatial indices, and the one [`Error`].
pub mod prelude {
    pub use crate::{Error, Result};
    pub use egregium_core::diagnosis::{Diagnosis, diagnose};
    pub use egregium_core::{EdgeId, FaceId, HalfedgeId, PolygonSoup, SurfaceMesh, VertexId};
    pub use egregium_geom::{
        Curvatures, GeodesicMethod, Geometry, HeatOptions, MassKind, NormalWeighting,
        PrincipalCurvatures, Spectrum, SpectrumOptions, TriangleMesh, VertexSpace, curvatures,
        graph_distances, heat_distances, mass_matrix, principal_curvatures, soup_curvatures,
        soup_geodesic, spectrum,
    };
    pub use egregium_io::{Format, Loaded, ReadOptions, WriteOptions, read, read_with, write};
    pub use egregium_render::{RenderOptions, render};
    pub use egregium_shape::{
        Normalization, NormalizeOptions, Symmetry, SymmetryOptions, normalize, symmetry,
    };
    pub use egregium_spatial::{KdTree, Ray, TriangleBvh};
}
