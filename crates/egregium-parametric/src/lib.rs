//! Parametric curves and surfaces with exact differential geometry, and Bézier / B-spline /
//! NURBS patches (issue 14): the continuous half of Laga et al. §2.1.1–2.1.2 and the
//! parametric surfaces and patches of Smith §4.1.
//!
//! - [`Curve`]: point and derivatives to third order; Frenet frame, curvature, torsion, arc
//!   length (adaptive Gauss–Kronrod), its inverse and arc-length resampling. Built-ins in
//!   [`curves`] and the [`Polyline`] with its discrete curvature.
//! - [`Surface`]: point and partial derivatives to second order; [`LocalGeometry`] with the
//!   normal, both fundamental forms, the shape operator, `k1 ≥ k2` with 3D directions, `H`,
//!   `K` and the area element, and documented values at singular points
//!   ([`surface`](crate::surface#singular-points)). Built-ins in [`surfaces`].
//! - [`tessellate()`]: any surface on its parameter grid as a welded triangle soup with the
//!   exact normals and curvatures as vertex attributes.
//! - Patches: the seed's bicubic [`BicubicPatch`] (`U M P Mᵀ Vᵀ`, Bézier or B-spline), Bézier
//!   patches of any degree ([`BezierPatch`]: Bernstein and de Casteljau, subdivision) and
//!   tensor-product B-spline / NURBS surfaces ([`BSplineSurface`]), all [`Surface`]s.
//! - [`bpt`] files and [`PatchNetwork`]s: shared edges, C⁰/G¹/C¹ continuity across each, one
//!   welded crack-free tessellation (a grid evaluation: the teapot at 64 steps per patch
//!   edge, 131 k vertices with their exact curvatures, in ~25 ms; BENCHMARKS.md).
//! - [`catalog`]: the built-ins by name with named parameters (what the CLI exposes);
//!   [`report`]: the reports of the CLI's `curve`, `surface`, `patches` and the Python
//!   package's functions of those names (`Serialize` with the `serde` feature).
//!
//! # Accuracy (tests/it)
//! - Exact geometry to 1e-12 relative at random parameters: helix κ, τ, arc length; sphere,
//!   torus, ellipsoid `k1`, `k2`, `H`, `K`; `H = 0` on the helicoid, catenoid and Enneper's
//!   surface; arc lengths of ellipses against the Gauss–Kummer series.
//! - Patches: the matrix form, de Casteljau and the Bernstein basis agree to ~40 ulp;
//!   B-spline and NURBS points and derivatives to second order agree with geomdl to 1e-12.
//! - Polyline curvature → κ: order 2.00 on equal arc-length spacing, 1.98 on smoothly
//!   varying spacing, 1.00 where the spacing jumps.
//! - egregium-geom's estimators on [`tessellate()`] grids `nu × 2nu`, nu = 64–256 (observed
//!   order of the max error):
//!
//! | surface | mean (cotan) | Gaussian (angle defect) | k1 / k2 (Rusinkiewicz) |
//! |---|---|---|---|
//! | sphere | 1.95 | 1.99 | exact to rounding |
//! | torus | 2.00 | 2.00 | 2.00 / 2.00 |
//! | ellipsoid, all vertices | 0.01 (O(1) error at the poles) | 0.02 (the poles) | 1.89 / 1.66 |
//! | ellipsoid, polar angle in [0.2, π − 0.2] | 0.93 | 1.05 | |
//!
//! Conventions (pinned for the whole project, see DESIGN.md): f64 everywhere; curvature
//! signs are such that a sphere with outward normals has `H = +1/r`, `K = 1/r²`, `k1 ≥ k2`.

pub mod bezier;
pub mod bpt;
pub mod bspline;
pub mod catalog;
pub mod cubic;
pub mod curve;
pub mod curves;
pub mod error;
pub mod network;
pub mod polyline;
pub mod quadrature;
pub mod report;
pub mod surface;
pub mod surfaces;
pub mod tessellate;
mod vec;

pub use bezier::{BezierPatch, BicubicPatch, MAX_BEZIER_DEGREE};
pub use bpt::{read_bpt, read_bpt_file, write_bpt};
pub use bspline::{BSplineSurface, GridDerivatives, MAX_SPLINE_DEGREE};
pub use cubic::CubicBasis;
pub use curve::{ArcSample, Curve, CurveDerivatives, Frenet, MAX_CURVE_SAMPLES};
pub use curves::{CubicBSplineCurve, CubicBezierCurve, Ellipse, Helix, Line};
pub use error::Error;
pub use network::{
    Continuity, NetworkMesh, NetworkOptions, PatchEdge, PatchNetwork, SharedEdge, VertexAttributes,
};
pub use polyline::Polyline;
pub use quadrature::{Quadrature, QuadratureOptions};
pub use surface::{Domain, DomainEdge, LocalGeometry, Regularity, Surface, SurfaceDerivatives};
pub use surfaces::{
    Catenoid, Cone, Cylinder, Ellipsoid, Enneper, HeightJet, Helicoid, MongePatch, Plane,
    Revolution, Torus,
};
pub use tessellate::{MAX_GRID_VERTICES, SCALAR_NAMES, Tessellation, tessellate};
