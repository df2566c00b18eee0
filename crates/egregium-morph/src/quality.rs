//! Model quality as ShapeWorks measures it: compactness, generalization and specificity,
//! each as a curve over the number of components k = 1, 2, ….

use crate::error::Error;
use crate::model::{
    BuildOptions, Components, FitOptions, MorphableModel, TrainingSet, random_normals,
};

/// Options of [`evaluate`].
#[derive(Clone, Debug)]
pub struct QualityOptions {
    /// The models' alignment and weights (`components` is ignored: every model keeps all).
    pub build: BuildOptions,
    /// The largest k evaluated (`None`: `n − 2`, the most a leave-one-out model has).
    pub max_components: Option<usize>,
    /// Random samples drawn per k for the specificity. Default 100.
    pub specificity_samples: usize,
    /// Their seed. Default 0.
    pub seed: u64,
}

impl Default for QualityOptions {
    fn default() -> Self {
        Self {
            build: BuildOptions::default(),
            max_components: None,
            specificity_samples: 100,
            seed: 0,
        }
    }
}

/// The three curves, entry `k − 1` for k components.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Quality {
    /// Cumulative explained-variance ratio of the model of all shapes.
    pub compactness: Vec<f64>,
    /// Leave-one-out: for each shape, the model of the others (aligned the same way) fits
    /// it with k components; the mean over the shape's vertices of the (weighted) distance
    /// between its aligned vertices and the fit's, in the model's coordinates, averaged
    /// over the shapes.
    pub generalization: Vec<f64>,
    /// The model of all shapes draws `specificity_samples` shapes with k components; each
    /// one's mean vertex distance to the nearest aligned training shape, averaged.
    pub specificity: Vec<f64>,
}

/// `Σᵥ wᵥ ‖aᵥ − bᵥ‖ / Σᵥ wᵥ`, the weighted mean vertex distance.
fn mean_distance(a: &[f64], b: &[f64], w: &[f64], wsum: f64) -> f64 {
    let mut s = 0.0;
    for ((p, q), &wv) in a.chunks_exact(3).zip(b.chunks_exact(3)).zip(w) {
        let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
        s += wv * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    }
    s / wsum
}

/// Compactness, generalization and specificity of the models of `set` for k = 1 to K,
/// `K = min(max_components, n − 2, components of the leave-one-out models)`.
///
/// # Errors
/// [`Error::TooFewSamples`] for fewer than 3 shapes, [`Error::Invalid`] for a
/// `max_components` of 0 or a `specificity_samples` of 0, and the errors of
/// [`MorphableModel::build`].
pub fn evaluate(set: &TrainingSet, opts: &QualityOptions) -> Result<Quality, Error> {
    let n = set.len();
    if n < 3 {
        return Err(Error::TooFewSamples { n });
    }
    if opts.max_components == Some(0) {
        return Err(Error::Invalid("--max-components must be at least 1".into()));
    }
    if opts.specificity_samples == 0 {
        return Err(Error::Invalid("specificity needs at least 1 sample".into()));
    }
    let build = BuildOptions {
        components: Components::All,
        ..opts.build.clone()
    };
    let full = MorphableModel::build_inner(set.clone(), &build, true)?;
    let model = full.model;
    let w = model.weights().to_vec();
    let wsum: f64 = w.iter().sum();
    let mut kmax = opts.max_components.unwrap_or(n - 2).min(n - 2);
    kmax = kmax.min(model.n_components());
    // generalization
    let mut gen_sum = vec![0.0; kmax];
    for i in 0..n {
        let loo = MorphableModel::build(set.without(i), &build)?;
        kmax = kmax.min(loo.n_components());
        let fit = loo.fit_coords(set.shape(i), &FitOptions::default())?;
        // the fit with k components, incrementally
        let kk = loo.n_components();
        let mut s = loo.mean().to_vec();
        for (j, g) in gen_sum.iter_mut().enumerate().take(kmax) {
            let c = fit.b[j] * loo.sigma()[j];
            for (x, row) in s.iter_mut().zip(loo.basis().chunks_exact(kk)) {
                *x += row[j] * c;
            }
            *g += mean_distance(&s, &fit.aligned, &w, wsum);
        }
    }
    gen_sum.truncate(kmax);
    let generalization = gen_sum.iter().map(|g| g / n as f64).collect();
    // specificity
    let aligned = &full.aligned;
    let n3 = 3 * model.n_vertices();
    let kk = model.n_components();
    let m = opts.specificity_samples;
    let mut spec = vec![0.0; kmax];
    for b in random_normals(m, kmax, opts.seed) {
        let mut s = model.mean().to_vec();
        for (j, sp) in spec.iter_mut().enumerate() {
            let c = b[j] * model.sigma()[j];
            for (x, row) in s.iter_mut().zip(model.basis().chunks_exact(kk)) {
                *x += row[j] * c;
            }
            let nearest = aligned
                .chunks_exact(n3)
                .map(|t| mean_distance(&s, t, &w, wsum))
                .fold(f64::INFINITY, f64::min);
            *sp += nearest;
        }
    }
    let specificity = spec.iter().map(|s| s / m as f64).collect();
    let mut compactness = model.compactness();
    compactness.truncate(kmax);
    Ok(Quality {
        compactness,
        generalization,
        specificity,
    })
}
