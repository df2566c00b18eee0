//! Discrete differential geometry on egregium meshes (issue 3, in progress): the lazily
//! filled `Geometry` cache, vertex normals, Laplace–Beltrami operators and curvatures.
//!
//! Conventions (pinned in DESIGN.md): `L` is the positive semi-definite cotangent matrix,
//! `L_ij = −½(cot α_ij + cot β_ij)`, `L_ii = −Σ_j L_ij`; `M` the lumped mass (mixed
//! Voronoi by default); `Δ ≈ −M⁻¹L`. With outward normals a sphere of radius r has
//! H = +1/r and K = 1/r².
