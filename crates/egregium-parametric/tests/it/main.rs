//! Integration tests of egregium-parametric: analytic truth for curves and surfaces,
//! convergence of the discrete estimators on tessellations, patches against geomdl's
//! reference values, `.bpt` networks (the teapot) and bad input.

mod curves;
mod network;
mod patches;
mod surfaces;
mod tessellation;
