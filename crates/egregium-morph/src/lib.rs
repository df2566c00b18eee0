//! Morphable models (statistical shape models) of meshes in dense correspondence
//! (Smith, "Representing, Storing and Visualizing 3D Data", §4.1, eq. 4.1).
//!
//! Meshes of N vertices with the same connectivity are long vectors
//! `s = [x1 y1 z1 … xN yN zN]ᵀ`; after an optional generalized Procrustes alignment
//! ([`Align`]), PCA over the training set gives the mean `s̄`, orthonormal modes
//! `e₁ … e_k` and the standard deviations `σ₁ ≥ … ≥ σ_k` along them; any member is
//! `s = s̄ + Σ eⱼ σⱼ bⱼ` with `b` in units of σ.
//!
//! - [`TrainingSet`] gathers the shapes and checks their connectivity;
//!   [`MorphableModel::build`] aligns them and computes the PCA from the `n × n` Gram
//!   matrix (never the `3N × 3N` covariance).
//! - [`MorphableModel::synthesize`], [`MorphableModel::sample`] (seeded),
//!   [`MorphableModel::fit`] (least squares, optional Gaussian prior, after alignment),
//!   [`MorphableModel::mahalanobis`].
//! - [`evaluate`]: compactness, generalization (leave-one-out) and specificity curves.
//! - [`MorphableModel::save`] / [`MorphableModel::load`]: a documented `.npz` that
//!   `numpy.load` opens alone (see [`storage`]).
//!
//! ```
//! use egregium_morph::{BuildOptions, MorphableModel, TrainingSet};
//!
//! let mut set = TrainingSet::new();
//! for (i, s) in [1.0, 1.5, 2.0, 3.0].iter().enumerate() {
//!     let tri = [[0.0, 0.0, 0.0], [*s, 0.0, 0.0], [0.0, 1.0, s * s]];
//!     set.push_positions(&format!("shape {i}"), &tri).unwrap();
//! }
//! let model = MorphableModel::build(set, &BuildOptions::default()).unwrap();
//! assert_eq!(model.n_components(), 2);
//! let mean = model.synthesize(&[]).unwrap();
//! assert_eq!(mean, model.mean());
//! ```

pub mod align;
pub mod error;
pub mod model;
pub mod npz;
pub mod quality;
pub mod storage;

pub use align::{Align, Alignment, GpaOptions, Pose};
pub use error::Error;
pub use model::{BuildOptions, Components, Fit, FitOptions, MorphableModel, TrainingSet};
pub use quality::{Quality, QualityOptions, evaluate};
