//! Parametric curves and surfaces with exact differential geometry, and Bézier / B-spline /
//! NURBS patches (issue 14): the continuous half of Laga et al. §2.1.1–2.1.2 and the
//! parametric surfaces and patches of Smith §4.1.
//!
//! - [`Curve`]: point and derivatives to third order; Frenet frame, curvature, torsion, arc
//!   length (adaptive Gauss–Kronrod), its inverse and arc-length resampling. Built-ins in
//!   [`curves`] and the [`Polyline`] with its discrete curvature.
//!
//! Conventions (pinned for the whole project, see DESIGN.md): f64 everywhere; curvature
//! signs are such that a sphere with outward normals has `H = +1/r`, `K = 1/r²`, `k1 ≥ k2`.

pub mod cubic;
pub mod curve;
pub mod curves;
pub mod error;
pub mod polyline;
pub mod quadrature;
mod vec;

pub use cubic::CubicBasis;
pub use curve::{ArcSample, Curve, CurveDerivatives, Frenet, MAX_CURVE_SAMPLES};
pub use curves::{CubicBSplineCurve, CubicBezierCurve, Ellipse, Helix, Line};
pub use error::Error;
pub use polyline::Polyline;
pub use quadrature::{Quadrature, QuadratureOptions};
