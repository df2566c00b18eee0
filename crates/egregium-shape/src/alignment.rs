//! The figures `egregium align --json` prints (and the Python package's `procrustes`
//! returns): the ordinary Procrustes fit of one configuration onto another and the
//! size-free distances between their shapes.

use crate::error::Error;
use crate::procrustes::{
    Procrustes, ProcrustesOptions, Reflection, Scaling, full_procrustes, procrustes,
};

/// An ordinary Procrustes superimposition and the shape distances of the same pair. With
/// the `serde` feature it serializes with these field names, in this order.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct AlignmentSummary {
    /// Corresponding points.
    pub n_points: usize,
    /// Whether a uniform scale was fitted.
    pub scaling: bool,
    /// Whether a reflection was allowed.
    pub reflection: bool,
    /// The fitted similarity as a homogeneous 4 × 4 matrix, rows by rows.
    pub transform: [[f64; 4]; 4],
    /// Its orthogonal part, rows by rows.
    pub rotation: [[f64; 3]; 3],
    /// Its scale (1 without scaling).
    pub scale: f64,
    /// Its translation (target units).
    pub translation: [f64; 3],
    /// Whether the orthogonal part is a reflection.
    pub reflected: bool,
    /// `Σᵢ ‖aligned_i − target_i‖²` (target units²).
    pub residual: f64,
    /// Root mean square distance of the fit (target units).
    pub rms: f64,
    /// Kendall's Riemannian shape distance ρ (size-free).
    pub kendall_distance: f64,
    /// Full Procrustes distance `sin ρ`.
    pub full_procrustes_distance: f64,
    /// Partial Procrustes distance `2 sin(ρ/2)`.
    pub partial_procrustes_distance: f64,
}

impl AlignmentSummary {
    /// Fits `source` onto `target` ([`procrustes`]) and measures their shapes' distance
    /// ([`full_procrustes`], with the same reflection rule); returns the fit too.
    ///
    /// # Errors
    /// As [`procrustes`] and [`full_procrustes`].
    pub fn new(
        source: &[[f64; 3]],
        target: &[[f64; 3]],
        opts: &ProcrustesOptions,
    ) -> Result<(Self, Procrustes), Error> {
        let fit = procrustes(source, target, opts)?;
        let shape = full_procrustes(source, target, opts.reflection)?;
        let sim = &fit.similarity;
        let summary = Self {
            n_points: fit.aligned.len(),
            scaling: opts.scaling == Scaling::Uniform,
            reflection: opts.reflection == Reflection::Allow,
            transform: sim.matrix(),
            rotation: sim.rotation,
            scale: sim.scale,
            translation: sim.translation,
            reflected: sim.is_reflection(),
            residual: fit.residual,
            rms: fit.rms,
            kendall_distance: shape.kendall_distance,
            full_procrustes_distance: shape.full_distance,
            partial_procrustes_distance: shape.partial_distance,
        };
        Ok((summary, fit))
    }
}
