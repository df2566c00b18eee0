//! Shape analysis (issue 4): what is left of a shape when translation, scale
//! and rotation are filtered away (Kendall), after Laga et al., *3D Shape Analysis*, §2.2.
//!
//! - [`normalize`](normalize::normalize) — the similarity that takes a mesh to a canonical
//!   pose: centre ([`Center`]: vertex mean, surface centroid, Voronoi-weighted vertices,
//!   enclosed solid), size ([`Scale`]: unit area, unit bounding sphere about the centre,
//!   unit minimal enclosing sphere) and rotation ([`Rotate`]: PCA of the surface or the
//!   vertices with a deterministic third-moment sign rule and a proper rotation), with the
//!   ambiguities the shape leaves reported, not hidden.
//! - [`symmetry`](symmetry::symmetry) — planar reflection symmetry after Podolak et al.
//!   2006: a symmetry score of a plane on deterministic surface samples
//!   ([`sample_surface`]), the plane of maximal symmetry, the three principal symmetry
//!   planes and the centre of symmetry ([`Rotate::Symmetry`] normalises by them).
//! - [`procrustes`](procrustes::procrustes) and
//!   [`full_procrustes`] — alignment of configurations in
//!   correspondence and Kendall's shape distances.
//! - [`energies`] and [`mesh_energies`] — bending (discrete shells, Willmore and
//!   shape-operator differences) and stretching (Cauchy–Green strain, membrane energy,
//!   area/shape split, metric difference) between a reference and a deformed mesh
//!   ([`energy`]).
//! - [`min_enclosing_sphere`] (Welzl) and the small dense linear algebra they need
//!   ([`linalg`]: symmetric 3×3 eigen-decomposition by Jacobi rotations, signed 3×3 SVD).
//!
//! Conventions (those of the workspace): `f64` coordinates, polygons fan-triangulated from
//! their first corner where triangles are needed, vertex measures over referenced vertices
//! only.

pub mod alignment;
pub mod energy;
pub mod error;
pub mod linalg;
pub mod measure;
pub mod normalize;
pub mod procrustes;
pub mod sample;
pub mod sphere;
pub mod symmetry;

pub use alignment::AlignmentSummary;
pub use energy::{
    EnergyCounts, EnergyOptions, EnergyTotals, FaceEnergy, MeshEnergies, SoupEnergies, energies,
    mesh_energies,
};
pub use error::{Error, Which};
pub use measure::{centroid, covariance, enclosed_volume, vertex_voronoi_areas};
pub use normalize::{
    Ambiguity, Center, Moments, Normalization, NormalizeOptions, Rotate, Scale, SignRule, normalize,
};
pub use procrustes::{
    FullProcrustes, Procrustes, ProcrustesOptions, Reflection, Scaling, Similarity,
    full_procrustes, procrustes,
};
pub use sample::{MAX_SAMPLES, SurfaceSamples, sample_surface};
pub use sphere::{Sphere, min_enclosing_sphere};
pub use symmetry::{
    Constraint, MAX_VOTE_SAMPLES, Plane, ScoredPlane, Symmetry, SymmetryMeasure, SymmetryOptions,
    symmetry,
};
