//! Training sets, model building (alignment + PCA by the Gram matrix), synthesis,
//! projection, Mahalanobis distances and random samples.

use std::path::Path;

use egregium_core::PolygonSoup;
use egregium_core::rng::SplitMix64;
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{BlockStructure, matmul as tri_matmul};
use faer::{Accum, Mat, MatRef, Par, Side};

use crate::align::{self, Align, Alignment, GpaOptions, Pose};
use crate::error::Error;

/// Shapes in dense correspondence: the same vertex count and the same polygons in the same
/// order, each shape a vector of interleaved coordinates `[x1 y1 z1 x2 …]` (Smith eq. 4.1).
///
/// The coordinates are kept in one buffer, shape after shape (the `3N × n` data matrix in
/// column-major order), which the model building then aligns and centres in place: building
/// a model from a set needs the set's memory plus the `n × n` Gram matrix and the basis.
#[derive(Clone, Debug, Default)]
pub struct TrainingSet {
    names: Vec<String>,
    offsets: Vec<u32>,
    indices: Vec<u32>,
    n_vertices: usize,
    data: Vec<f64>,
}

impl TrainingSet {
    /// An empty set; the first shape pushed sets the connectivity.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty set with room for `n_samples` shapes of `n_vertices` vertices (so that
    /// pushing them does not reallocate).
    pub fn with_capacity(n_samples: usize, n_vertices: usize) -> Self {
        let mut s = Self::new();
        s.data
            .reserve_exact(n_samples.saturating_mul(n_vertices).saturating_mul(3));
        s
    }

    /// A set whose connectivity is given (polygon `f` has the corners
    /// `indices[offsets[f]..offsets[f+1]]`), for shapes pushed by
    /// [`TrainingSet::push_positions`].
    ///
    /// # Errors
    /// [`Error::Invalid`] when the offsets do not start at 0, decrease, or end past the
    /// indices, or an index is not below `n_vertices`.
    pub fn with_connectivity(
        n_vertices: usize,
        offsets: Vec<u32>,
        indices: Vec<u32>,
    ) -> Result<Self, Error> {
        check_connectivity(n_vertices, &offsets, &indices).map_err(Error::Invalid)?;
        Ok(Self {
            names: vec![],
            offsets,
            indices,
            n_vertices,
            data: vec![],
        })
    }

    /// A set from a buffer of coordinates, shape after shape (`data.len() = n · 3N`, each
    /// shape `3N` interleaved coordinates: the `3N × n` data matrix column-major, which is
    /// NumPy's `n × 3N` C-order matrix), taken without a copy; the shapes are named
    /// `shape 1`, `shape 2`, ….
    ///
    /// # Errors
    /// [`Error::Invalid`] for bad connectivity (as [`TrainingSet::with_connectivity`]), a
    /// zero vertex count, or a buffer length that is not a multiple of `3N`;
    /// [`Error::NonFinite`] naming the shape and vertex.
    pub fn from_coordinates(
        n_vertices: usize,
        offsets: Vec<u32>,
        indices: Vec<u32>,
        data: Vec<f64>,
    ) -> Result<Self, Error> {
        let mut set = Self::with_connectivity(n_vertices, offsets, indices)?;
        let n3 = 3 * n_vertices;
        if n3 == 0 || !data.len().is_multiple_of(n3) {
            return Err(Error::Invalid(format!(
                "{} coordinates are not a whole number of shapes of {n_vertices} vertices",
                data.len()
            )));
        }
        if let Some(i) = data.iter().position(|c| !c.is_finite()) {
            return Err(Error::NonFinite {
                file: format!("shape {}", i / n3 + 1),
                vertex: (i % n3) / 3,
            });
        }
        set.names = (1..=data.len() / n3)
            .map(|i| format!("shape {i}"))
            .collect();
        set.data = data;
        Ok(set)
    }

    /// Adds a shape. The first one sets the connectivity; the others must have the same
    /// vertex count and the same polygons (corner for corner, in the same order).
    ///
    /// # Errors
    /// [`Error::Empty`] for a shape without vertices, [`Error::Connectivity`] naming `name`,
    /// the first shape and the first difference, [`Error::NonFinite`] naming the vertex.
    pub fn push(&mut self, name: &str, soup: &PolygonSoup) -> Result<(), Error> {
        if self.names.is_empty() && self.n_vertices == 0 {
            if soup.positions.is_empty() {
                return Err(Error::Empty { file: name.into() });
            }
            let n = soup.positions.len();
            check_connectivity(n, &soup.offsets, &soup.indices).map_err(|r| {
                Error::Connectivity {
                    file: name.into(),
                    reference: name.into(),
                    difference: r,
                }
            })?;
            self.n_vertices = n;
            self.offsets = soup.offsets.clone();
            self.indices = soup.indices.clone();
        } else if let Some(d) = self.difference(soup) {
            return Err(Error::Connectivity {
                file: name.into(),
                reference: self.reference_name(),
                difference: d,
            });
        }
        self.push_positions(name, &soup.positions)
    }

    /// Reads a mesh file (OBJ, PLY, STL, OFF by extension; non-finite coordinates are
    /// refused by the reader) and adds it under its path.
    ///
    /// # Errors
    /// [`Error::Mesh`] when it cannot be read, then as [`TrainingSet::push`].
    pub fn push_file(&mut self, path: &Path) -> Result<(), Error> {
        let loaded = egregium_io::read(path)?;
        self.push(&path.display().to_string(), &loaded.soup)
    }

    /// Adds a shape by its positions alone (the connectivity is the set's).
    ///
    /// # Errors
    /// [`Error::VertexCount`] unless it has the set's vertex count (a set without
    /// connectivity takes this one's count and has no polygons), [`Error::NonFinite`].
    pub fn push_positions(&mut self, name: &str, positions: &[[f64; 3]]) -> Result<(), Error> {
        if self.n_vertices == 0 {
            if positions.is_empty() {
                return Err(Error::Empty { file: name.into() });
            }
            self.n_vertices = positions.len();
            self.offsets = vec![0];
        }
        if positions.len() != self.n_vertices {
            return Err(Error::VertexCount {
                file: name.into(),
                expected: self.n_vertices,
                found: positions.len(),
            });
        }
        if let Some(vertex) = positions
            .iter()
            .position(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(Error::NonFinite {
                file: name.into(),
                vertex,
            });
        }
        self.data.extend(positions.iter().flatten());
        self.names.push(name.into());
        Ok(())
    }

    fn reference_name(&self) -> String {
        self.names
            .first()
            .cloned()
            .unwrap_or_else(|| "the connectivity".into())
    }

    /// The first difference between the set's connectivity and the soup's, in words.
    fn difference(&self, soup: &PolygonSoup) -> Option<String> {
        if soup.positions.len() != self.n_vertices {
            return Some(format!(
                "{} vertices instead of {}",
                soup.positions.len(),
                self.n_vertices
            ));
        }
        let (nf, mf) = (self.offsets.len() - 1, soup.offsets.len().saturating_sub(1));
        for f in 0..nf.min(mf) {
            let a = &self.indices[self.offsets[f] as usize..self.offsets[f + 1] as usize];
            let b = soup
                .indices
                .get(soup.offsets[f] as usize..soup.offsets[f + 1] as usize)
                .unwrap_or(&[]);
            if a != b {
                return Some(format!(
                    "face {f} (0-based) has corners {b:?}, the reference's has {a:?}"
                ));
            }
        }
        if nf != mf {
            return Some(format!("{mf} faces instead of {nf}"));
        }
        None
    }

    /// Makes room for `additional` more shapes of the set's vertex count (call after the
    /// first shape, which sets it), so that pushing them does not reallocate: a set read
    /// from files then takes its final size once instead of growing by doubling (which
    /// can briefly hold twice the data).
    pub fn reserve(&mut self, additional: usize) {
        self.data
            .reserve_exact(additional.saturating_mul(3 * self.n_vertices));
    }

    /// The number of shapes.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether the set has no shape.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The vertex count `N` of every shape.
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }

    /// The shapes' names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Shape `i`'s `3N` interleaved coordinates.
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn shape(&self, i: usize) -> &[f64] {
        let n3 = 3 * self.n_vertices;
        &self.data[i * n3..(i + 1) * n3]
    }

    /// The set without shape `i` (leave-one-out).
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn without(&self, i: usize) -> TrainingSet {
        let n3 = 3 * self.n_vertices;
        let mut data = Vec::with_capacity(self.data.len() - n3);
        data.extend_from_slice(&self.data[..i * n3]);
        data.extend_from_slice(&self.data[(i + 1) * n3..]);
        let mut names = self.names.clone();
        names.remove(i);
        TrainingSet {
            names,
            offsets: self.offsets.clone(),
            indices: self.indices.clone(),
            n_vertices: self.n_vertices,
            data,
        }
    }
}

fn check_connectivity(n: usize, offsets: &[u32], indices: &[u32]) -> Result<(), String> {
    if offsets.first() != Some(&0) {
        return Err("the polygon offsets do not start at 0".into());
    }
    if let Some(f) = offsets.windows(2).position(|w| w[1] < w[0]) {
        return Err(format!("polygon offsets decrease at face {f}"));
    }
    if offsets.last().map(|&o| o as usize) != Some(indices.len()) {
        return Err("the polygon offsets do not end at the corner count".into());
    }
    if let Some(c) = indices.iter().position(|&i| i as usize >= n) {
        return Err(format!("corner {c} refers to vertex {} of {n}", indices[c]));
    }
    Ok(())
}

/// How many principal components a model keeps.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Components {
    /// All with non-zero variance (at most `n − 1` for `n` shapes).
    #[default]
    All,
    /// The first `k` (at least 1; an error past the number with non-zero variance).
    Count(usize),
    /// The fewest whose cumulative explained-variance ratio exceeds the fraction
    /// (0 < F ≤ 1; scikit-learn's rule for `PCA(n_components=F)`); all for F = 1.
    Variance(f64),
}

/// Options of [`MorphableModel::build`].
#[derive(Clone, Debug, Default)]
pub struct BuildOptions {
    /// How the shapes are aligned before the PCA.
    pub align: Align,
    /// The GPA's tolerance and iteration cap.
    pub gpa: GpaOptions,
    /// How many components are kept.
    pub components: Components,
    /// Per-vertex weights `wᵥ ≥ 0` (e.g. 0 on a boundary band to ignore), `None` for all 1.
    /// They weight the Procrustes sums and the PCA's inner product (`‖x‖²_W = Σᵥ wᵥ ‖xᵥ‖²`).
    pub weights: Option<Vec<f64>>,
}

/// A morphable model: the mean `s̄` and the orthonormal modes `P = [e₁ … e_k]` of the
/// training shapes, with the standard deviations `σ₁ ≥ … ≥ σ_k > 0` of the training shapes
/// along each (Smith eq. 4.1: `s = P b + s̄`, here with `b` in units of σ: `s = s̄ + Σ eⱼ σⱼ bⱼ`).
///
/// Conventions: coordinates interleaved per vertex (`[x1 y1 z1 x2 …]`, length `3N`); the
/// basis is `3N × k`, stored row-major (`basis()[r * k + j]` is row `r` of mode `j`) and
/// orthonormal in the weighted inner product (`Pᵀ W P = I`, the usual `PᵀP = I` without
/// weights); each mode's sign makes its entry of largest magnitude positive (the first such
/// entry on ties; scikit-learn's `svd_flip` rule for `components_`); σⱼ² is the sample
/// variance along mode j with divisor `n − 1` (scikit-learn's `explained_variance_`).
#[derive(Clone, Debug, PartialEq)]
pub struct MorphableModel {
    pub(crate) mean: Vec<f64>,
    pub(crate) basis: Vec<f64>,
    pub(crate) sigma: Vec<f64>,
    pub(crate) ratio: Vec<f64>,
    pub(crate) total_variance: f64,
    pub(crate) n_samples: usize,
    pub(crate) weights: Vec<f64>,
    pub(crate) offsets: Vec<u32>,
    pub(crate) indices: Vec<u32>,
    pub(crate) alignment: Alignment,
    pub(crate) target: Vec<f64>,
}

/// Options of [`MorphableModel::fit`].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FitOptions {
    /// Use the first `k` components (`None`: all the model has).
    pub components: Option<usize>,
    /// The weight `λ ≥ 0` of the Gaussian prior: `b` minimises
    /// `‖x − s̄ − P diag(σ) b‖²_W + λ ‖b‖²` (a noise variance in squared model units; 0 is
    /// plain least squares).
    pub prior: f64,
}

/// The projection of a shape onto a model.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Fit {
    /// The coefficients, in units of σ (one per component used).
    pub b: Vec<f64>,
    /// The fitted shape in the input's coordinates (the model's fit mapped back by the
    /// inverse of the alignment), `3N` interleaved.
    pub fitted: Vec<f64>,
    /// The fitted shape in the model's coordinates, `s̄ + Σ eⱼ σⱼ bⱼ`.
    pub fitted_model: Vec<f64>,
    /// The input aligned onto the model's mean, in the model's coordinates.
    pub aligned: Vec<f64>,
    /// The root mean square of the per-vertex distances between the input and `fitted`,
    /// in the input's units, weighted: `√(Σᵥ wᵥ ‖xᵥ − fᵥ‖² / Σᵥ wᵥ)`.
    pub rms_error: f64,
    /// `‖b‖`, the Mahalanobis distance of the fit from the mean.
    pub mahalanobis: f64,
    /// The alignment's map from the input onto the model's mean.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub pose: Pose,
}

fn check_weights(w: &[f64], n: usize) -> Result<f64, Error> {
    if w.len() != n {
        return Err(Error::Weights {
            reason: format!("{} weights for {n} vertices", w.len()),
        });
    }
    if let Some(v) = w.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
        return Err(Error::Weights {
            reason: format!("vertex {v}: {} is not a finite non-negative weight", w[v]),
        });
    }
    let s: f64 = w.iter().sum();
    if s.is_nan() || s <= 0.0 {
        return Err(Error::Weights {
            reason: "they sum to zero".into(),
        });
    }
    Ok(s)
}

/// The model and, when asked, the aligned training shapes (`3N × n`, column-major).
pub(crate) struct Built {
    pub model: MorphableModel,
    pub aligned: Vec<f64>,
}

impl MorphableModel {
    /// Builds a model from a training set: aligns the shapes ([`align::gpa`], see there
    /// for the iteration and its tolerance), takes their mean, and computes the principal
    /// components by the eigendecomposition of the `n × n` Gram matrix `G = Xᵀ W X` of the
    /// centred `3N × n` data matrix `X` (never the `3N × 3N` covariance): with
    /// `G = V Λ Vᵀ`, the modes are `P = X V Λ^{-1/2}` and `σⱼ = √(λⱼ / (n − 1))`.
    /// Components with `λⱼ ≤ 64 n ε λ₁` (zero to rounding: the centred data has rank at
    /// most `n − 1`) are dropped. The explained-variance ratio of mode j is
    /// `σⱼ² / (tr G / (n − 1))`, the share of the total variance.
    ///
    /// # Errors
    /// [`Error::TooFewSamples`] for fewer than 2 shapes, [`Error::Weights`],
    /// [`Error::Degenerate`] when a shape has zero size under similarity alignment or all
    /// aligned shapes are equal, [`Error::Invalid`] for a component count of 0 or past
    /// the non-zero ones, or a variance fraction outside (0, 1], [`Error::Eigen`].
    pub fn build(set: TrainingSet, opts: &BuildOptions) -> Result<MorphableModel, Error> {
        Ok(Self::build_inner(set, opts, false)?.model)
    }

    pub(crate) fn build_inner(
        set: TrainingSet,
        opts: &BuildOptions,
        keep_aligned: bool,
    ) -> Result<Built, Error> {
        let n = set.len();
        if n < 2 {
            return Err(Error::TooFewSamples { n });
        }
        let nv = set.n_vertices;
        let n3 = 3 * nv;
        let weights = opts.weights.clone().unwrap_or_else(|| vec![1.0; nv]);
        check_weights(&weights, nv)?;
        let unit = weights.iter().all(|&w| w == 1.0);
        let names = set.names;
        let mut data = set.data;
        let (alignment, target) = align::gpa(&mut data, n3, &weights, opts.align, &opts.gpa)
            .map_err(|i| Error::Degenerate {
                file: names.get(i).cloned().unwrap_or_default(),
                reason: "zero size: all its weighted vertices at one place".into(),
            })?;
        // mean and centring in place
        let mut mean = vec![0.0; n3];
        for s in data.chunks_exact(n3) {
            for (m, x) in mean.iter_mut().zip(s) {
                *m += x;
            }
        }
        mean.iter_mut().for_each(|m| *m /= n as f64);
        for s in data.chunks_exact_mut(n3) {
            for (x, m) in s.iter_mut().zip(&mean) {
                *x -= m;
            }
        }
        let aligned = keep_aligned.then(|| {
            let mut a = data.clone();
            for s in a.chunks_exact_mut(n3) {
                for (x, m) in s.iter_mut().zip(&mean) {
                    *x += m;
                }
            }
            a
        });
        let pca = pca(&data, n3, n, &weights, unit, opts.components)?;
        let lambda = pca.s2;
        let dof = (n - 1) as f64;
        let total_variance = pca.trace / dof;
        let ratio_all: Vec<f64> = lambda.iter().map(|l| l / pca.trace).collect();
        let k = choose_k(opts.components, &ratio_all)?;
        let p = match pca.modes {
            Modes::OfData(coef) => {
                let x = MatRef::from_column_major_slice(&data, n3, n);
                let mut p = Mat::<f64>::zeros(n3, k);
                matmul(
                    p.as_mut(),
                    Accum::Replace,
                    x,
                    coef.as_ref().subcols(0, k),
                    1.0,
                    Par::Seq,
                );
                p
            }
            Modes::Explicit(m) => m,
        };
        drop(data);
        let mut basis = vec![0.0; n3 * k];
        for j in 0..k {
            let col = p.col(j);
            // sign: the entry of largest magnitude positive (the first on ties)
            let mut best = 0;
            for r in 0..n3 {
                if col[r].abs() > col[best].abs() {
                    best = r;
                }
            }
            let sgn = if col[best] < 0.0 { -1.0 } else { 1.0 };
            for r in 0..n3 {
                basis[r * k + j] = sgn * col[r];
            }
        }
        drop(p);
        let sigma = lambda[..k].iter().map(|l| (l / dof).sqrt()).collect();
        let aligned = aligned.unwrap_or_default();
        Ok(Built {
            model: MorphableModel {
                mean,
                basis,
                sigma,
                ratio: ratio_all[..k].to_vec(),
                total_variance,
                n_samples: n,
                weights,
                offsets: set.offsets,
                indices: set.indices,
                alignment,
                target,
            },
            aligned,
        })
    }

    /// The vertex count `N`.
    pub fn n_vertices(&self) -> usize {
        self.mean.len() / 3
    }

    /// The number of components `k`.
    pub fn n_components(&self) -> usize {
        self.sigma.len()
    }

    /// The number of training shapes the model was built from.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }

    /// The mean shape, `3N` interleaved coordinates.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// The basis, `3N × k` row-major (see the type's conventions).
    pub fn basis(&self) -> &[f64] {
        &self.basis
    }

    /// Mode `j` as a `3N` vector.
    ///
    /// # Panics
    /// If `j >= self.n_components()`.
    pub fn mode(&self, j: usize) -> Vec<f64> {
        let k = self.n_components();
        assert!(j < k, "mode {j} of {k}");
        self.basis.iter().skip(j).step_by(k).copied().collect()
    }

    /// The standard deviations σⱼ of the training shapes along the modes (descending).
    pub fn sigma(&self) -> &[f64] {
        &self.sigma
    }

    /// The explained-variance ratios `σⱼ² / total variance`.
    pub fn explained_variance_ratio(&self) -> &[f64] {
        &self.ratio
    }

    /// The total variance of the training shapes (sum over all coordinates, divisor `n − 1`),
    /// including what the dropped components held.
    pub fn total_variance(&self) -> f64 {
        self.total_variance
    }

    /// Compactness (ShapeWorks): the cumulative explained-variance ratio for k = 1, 2, ….
    pub fn compactness(&self) -> Vec<f64> {
        self.ratio
            .iter()
            .scan(0.0, |a, r| {
                *a += r;
                Some(*a)
            })
            .collect()
    }

    /// The per-vertex weights (all 1 unless the model was built with weights).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// How the training shapes were aligned.
    pub fn alignment(&self) -> &Alignment {
        &self.alignment
    }

    /// The shape new shapes are aligned onto ([`MorphableModel::fit`]): the GPA's final
    /// reference, onto which every training shape was aligned (for similarity it has unit
    /// weighted RMS radius, while the mean of the aligned shapes is slightly smaller); for
    /// [`Align::None`] the raw mean of the training shapes.
    pub fn alignment_target(&self) -> &[f64] {
        &self.target
    }

    /// The polygons' offsets and corner indices (the training shapes' connectivity).
    pub fn connectivity(&self) -> (&[u32], &[u32]) {
        (&self.offsets, &self.indices)
    }

    /// The model with its first `k` components only.
    ///
    /// # Errors
    /// [`Error::Invalid`] for `k` of 0 or past [`MorphableModel::n_components`].
    pub fn truncated(&self, k: usize) -> Result<MorphableModel, Error> {
        let kk = self.n_components();
        if k == 0 || k > kk {
            return Err(Error::Invalid(format!(
                "{k} components asked for, the model has {kk}"
            )));
        }
        let basis = self
            .basis
            .chunks_exact(kk)
            .flat_map(|row| row[..k].iter().copied())
            .collect();
        Ok(MorphableModel {
            basis,
            sigma: self.sigma[..k].to_vec(),
            ratio: self.ratio[..k].to_vec(),
            ..self.clone()
        })
    }

    /// A soup with the model's connectivity and the given `3N` interleaved coordinates.
    ///
    /// # Panics
    /// If `coords.len()` is not `3N`.
    pub fn soup(&self, coords: &[f64]) -> PolygonSoup {
        assert_eq!(coords.len(), self.mean.len(), "coordinate count");
        PolygonSoup {
            positions: coords.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            indices: self.indices.clone(),
            offsets: self.offsets.clone(),
            ..PolygonSoup::new()
        }
    }

    /// Synthesis `s = s̄ + Σⱼ eⱼ σⱼ bⱼ` with `b` in units of σ (Smith eq. 4.1); `b` may be
    /// shorter than k (the rest are 0). Returns `3N` interleaved coordinates.
    ///
    /// # Errors
    /// [`Error::Invalid`] when `b` is longer than k or holds a non-finite value.
    pub fn synthesize(&self, b: &[f64]) -> Result<Vec<f64>, Error> {
        let k = self.n_components();
        if b.len() > k {
            return Err(Error::Invalid(format!(
                "{} coefficients for a model of {k} components",
                b.len()
            )));
        }
        if let Some(j) = b.iter().position(|v| !v.is_finite()) {
            return Err(Error::Invalid(format!(
                "coefficient {} is not finite",
                j + 1
            )));
        }
        let c: Vec<f64> = b.iter().zip(&self.sigma).map(|(b, s)| b * s).collect();
        let mut s = self.mean.clone();
        for (out, row) in s.iter_mut().zip(self.basis.chunks_exact(k)) {
            let mut acc = 0.0;
            for (p, c) in row.iter().zip(&c) {
                acc += p * c;
            }
            *out += acc;
        }
        Ok(s)
    }

    /// `count` coefficient vectors of k independent standard normal values each (Box–Muller
    /// on [`SplitMix64`] seeded with `seed`): the same seed gives the same vectors on every
    /// platform, and the first j values of each vector do not depend on k.
    pub fn random_coefficients(&self, count: usize, seed: u64) -> Vec<Vec<f64>> {
        random_normals(count, self.n_components(), seed)
    }

    /// The same coefficient vectors as [`MorphableModel::random_coefficients`], one at a
    /// time and without end (for many samples without holding them all).
    pub fn random_coefficients_iter(&self, seed: u64) -> impl Iterator<Item = Vec<f64>> + use<> {
        let k = self.n_components();
        let mut next = normal_stream(seed);
        std::iter::repeat_with(move || (0..k).map(|_| next()).collect())
    }

    /// `count` random shapes drawn from the model's Gaussian, `b ~ N(0, I)`, with their
    /// coefficients ([`MorphableModel::random_coefficients`]).
    pub fn sample(&self, count: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
        self.random_coefficients(count, seed)
            .into_iter()
            .map(|b| {
                let s = self.synthesize(&b).unwrap_or_default();
                (b, s)
            })
            .collect()
    }

    /// Projects a shape (`N` positions in the model's vertex order) onto the model: aligns it
    /// onto [`MorphableModel::alignment_target`] as the training shapes were aligned (weighted Procrustes, rigid or
    /// similarity, or not at all), then solves for `b` (see [`FitOptions::prior`]; with
    /// `PᵀWP = I` the solution is `bⱼ = σⱼ eⱼᵀW(x − s̄) / (σⱼ² + λ)`), and maps the fit back
    /// to the input's coordinates.
    ///
    /// # Errors
    /// [`Error::VertexCount`], [`Error::NonFinite`], [`Error::Degenerate`] for a shape of
    /// zero size under similarity alignment, [`Error::Invalid`] for a component count of
    /// 0 or past k, or a negative or non-finite prior weight.
    pub fn fit(&self, positions: &[[f64; 3]], opts: &FitOptions) -> Result<Fit, Error> {
        let nv = self.n_vertices();
        if positions.len() != nv {
            return Err(Error::VertexCount {
                file: "the shape".into(),
                expected: nv,
                found: positions.len(),
            });
        }
        if let Some(vertex) = positions
            .iter()
            .position(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(Error::NonFinite {
                file: "the shape".into(),
                vertex,
            });
        }
        let x: Vec<f64> = positions.iter().flatten().copied().collect();
        self.fit_coords(&x, opts)
    }

    pub(crate) fn fit_coords(&self, x: &[f64], opts: &FitOptions) -> Result<Fit, Error> {
        let kk = self.n_components();
        let k = opts.components.unwrap_or(kk);
        if k == 0 || k > kk {
            return Err(Error::Invalid(format!(
                "{k} components asked for, the model has {kk} (1 to {kk})"
            )));
        }
        if !(opts.prior.is_finite() && opts.prior >= 0.0) {
            return Err(Error::Invalid(format!(
                "prior weight {} is not finite and non-negative",
                opts.prior
            )));
        }
        let wsum: f64 = self.weights.iter().sum();
        let pose = match self.alignment.method {
            Align::None => Pose::IDENTITY,
            m => align::procrustes(x, &self.target, &self.weights, wsum, m == Align::Similarity)
                .ok_or_else(|| Error::Degenerate {
                    file: "the shape".into(),
                    reason: "zero size: all its weighted vertices at one place".into(),
                })?,
        };
        let mut aligned = x.to_vec();
        align::apply(&pose, &mut aligned);
        // c = Pᵀ W (x − s̄)
        let mut c = vec![0.0; k];
        for (v, ((row3, a3), m3)) in self
            .basis
            .chunks_exact(3 * kk)
            .zip(aligned.chunks_exact(3))
            .zip(self.mean.chunks_exact(3))
            .enumerate()
        {
            let w = self.weights[v];
            if w == 0.0 {
                continue;
            }
            for d in 0..3 {
                let r = w * (a3[d] - m3[d]);
                let row = &row3[d * kk..d * kk + k];
                for (cj, p) in c.iter_mut().zip(row) {
                    *cj += p * r;
                }
            }
        }
        let b: Vec<f64> = c
            .iter()
            .zip(&self.sigma)
            .map(|(c, s)| s * c / (s * s + opts.prior))
            .collect();
        let fitted_model = self.synthesize(&b)?;
        let fitted: Vec<f64> = fitted_model
            .chunks_exact(3)
            .flat_map(|q| pose.invert([q[0], q[1], q[2]]))
            .collect();
        let rms_error = align::weighted_rms(x, &fitted, &self.weights, wsum);
        let mahalanobis = b.iter().map(|v| v * v).sum::<f64>().sqrt();
        Ok(Fit {
            b,
            fitted,
            fitted_model,
            aligned,
            rms_error,
            mahalanobis,
            pose,
        })
    }

    /// The Mahalanobis distance `‖b‖ = √(Σⱼ bⱼ²)` of the shape with coefficients `b` (in
    /// units of σ) from the mean.
    pub fn mahalanobis(b: &[f64]) -> f64 {
        b.iter().map(|v| v * v).sum::<f64>().sqrt()
    }
}

/// `count` vectors of `k` standard normals, Box–Muller on splitmix64.
pub(crate) fn random_normals(count: usize, k: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut next = normal_stream(seed);
    (0..count)
        .map(|_| (0..k).map(|_| next()).collect())
        .collect()
}

/// Standard normals, Box–Muller on splitmix64 (both values of each pair used).
fn normal_stream(seed: u64) -> impl FnMut() -> f64 {
    let mut rng = SplitMix64::new(seed);
    let mut spare: Option<f64> = None;
    move || {
        if let Some(z) = spare.take() {
            return z;
        }
        let u1 = 1.0 - rng.uniform(); // (0, 1]
        let u2 = rng.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let t = std::f64::consts::TAU * u2;
        spare = Some(r * t.sin());
        r * t.cos()
    }
}

/// The principal components of the centred data matrix held column-major in `data`.
struct Pca {
    /// Squared singular values `λⱼ` of `W^{1/2} X`, descending, the non-zero ones only.
    s2: Vec<f64>,
    /// `Σ λⱼ` over all, `tr G`.
    trace: f64,
    /// The modes, one column per entry of `s2`.
    modes: Modes,
}

enum Modes {
    /// `X · coef` (`n × r`).
    OfData(Mat<f64>),
    /// The modes themselves (`3N × r`).
    Explicit(Mat<f64>),
}

/// Eigenvalues of the Gram matrix are accurate to about `ε λ₁` (absolute), so `σⱼ²` to
/// `ε λ₁ / λⱼ` relative: the Gram matrix's answer is taken where that bound is below this
/// for every kept component, a thin SVD of the data is computed otherwise.
const GRAM_ACCURACY: f64 = 1e-11;

/// The number of components `components` asks for, given the ratios of the non-zero ones.
fn choose_k(components: Components, ratio: &[f64]) -> Result<usize, Error> {
    let rank = ratio.len();
    match components {
        Components::All => Ok(rank),
        Components::Count(k) => {
            if k == 0 || k > rank {
                return Err(Error::Invalid(format!(
                    "{k} components asked for, the training set has {rank} (1 to {rank})"
                )));
            }
            Ok(k)
        }
        Components::Variance(f) => {
            if !(f > 0.0 && f <= 1.0) {
                return Err(Error::Invalid(format!(
                    "variance fraction {f} is not in (0, 1]"
                )));
            }
            let mut acc = 0.0;
            for (j, r) in ratio.iter().enumerate() {
                acc += r;
                if acc > f {
                    return Ok(j + 1);
                }
            }
            Ok(rank)
        }
    }
}

/// PCA of the centred `3N × n` matrix `X` (column-major in `data`) in the inner product
/// `W`, never forming the `3N × 3N` covariance.
///
/// 1. `G = Xᵀ W X = V Λ Vᵀ` (the `n × n` Gram matrix, lower triangle by a symmetric rank-k
///    product, and its symmetric eigendecomposition); the non-zero eigenvalues are those
///    above `64 n ε λ₁`, at most `n − 1`.
/// 2. When the components asked for have `ε λ₁ / λ_k ≤ 1e-11`, these are the answer:
///    `σⱼ² (n − 1) = λⱼ`, modes `X V_k Λ_k^{-1/2}`. This is the fast, memory-lean path
///    (the data matrix, `G`, and the `3N × k` basis).
/// 3. Otherwise (ill-conditioned data, where squaring the condition number in `G` costs
///    the small components their accuracy) the thin SVD `W^{1/2} X = U Σ Vᵀ` (faer: a QR
///    of the tall matrix, then the SVD of its `n × n` factor; about 3 copies of the data
///    matrix in memory), backward stable: singular values to `ε σ₁` absolute; the
///    non-zero ones are those above `64 n ε σ₁`. Modes `W^{-1/2} U` (rows of weight 0:
///    `X V Σ^{-1}`).
fn pca(
    data: &[f64],
    n3: usize,
    n: usize,
    w: &[f64],
    unit: bool,
    components: Components,
) -> Result<Pca, Error> {
    let x = MatRef::from_column_major_slice(data, n3, n);
    let g = gram(x, w, unit);
    let trace: f64 = (0..n).map(|i| g[(i, i)]).sum();
    let evd = g
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| Error::Eigen)?;
    let (u, s) = (evd.U(), evd.S().column_vector());
    let lambda: Vec<f64> = (0..n).rev().map(|i| s[i].max(0.0)).collect();
    let l1 = lambda[0];
    if !(l1 > 0.0 && l1.is_finite() && trace > 0.0) {
        return Err(Error::Degenerate {
            file: "the training set".into(),
            reason: "all aligned shapes are the same: no variance".into(),
        });
    }
    let cut = 64.0 * n as f64 * f64::EPSILON * l1;
    let r = lambda.iter().take(n - 1).take_while(|&&l| l > cut).count();
    let ratio: Vec<f64> = lambda[..r].iter().map(|l| l / trace).collect();
    let k = choose_k(components, &ratio)?;
    if f64::EPSILON * l1 / lambda[k - 1] <= GRAM_ACCURACY {
        // V_r Λ_r^{-1/2}, columns descending
        let mut m = Mat::<f64>::zeros(n, r);
        for j in 0..r {
            let inv = 1.0 / lambda[j].sqrt();
            for i in 0..n {
                m[(i, j)] = u[(i, n - 1 - j)] * inv;
            }
        }
        return Ok(Pca {
            s2: lambda[..r].to_vec(),
            trace,
            modes: Modes::OfData(m),
        });
    }
    drop(evd);
    let sq: Vec<f64> = w.iter().map(|v| v.sqrt()).collect();
    let weighted;
    let xw = if unit {
        x
    } else {
        weighted = Mat::<f64>::from_fn(n3, n, |i, j| sq[i / 3] * x[(i, j)]);
        weighted.as_ref()
    };
    let svd = xw.thin_svd().map_err(|_| Error::Eigen)?;
    let sig = svd.S().column_vector();
    let s1 = sig[0];
    let cut = 64.0 * n as f64 * f64::EPSILON * s1;
    let r = (0..n.min(n3))
        .take(n - 1)
        .take_while(|&j| sig[j] > cut)
        .count();
    let uu = svd.U();
    let mut modes = Mat::<f64>::zeros(n3, r);
    let zero_rows = sq.contains(&0.0);
    let mut xv = Mat::<f64>::zeros(0, 0);
    if zero_rows {
        let mut vs = Mat::<f64>::zeros(n, r);
        for j in 0..r {
            for i in 0..n {
                vs[(i, j)] = svd.V()[(i, j)] / sig[j];
            }
        }
        xv = Mat::<f64>::zeros(n3, r);
        matmul(xv.as_mut(), Accum::Replace, x, vs.as_ref(), 1.0, Par::Seq);
    }
    for j in 0..r {
        for i in 0..n3 {
            let q = sq[i / 3];
            modes[(i, j)] = if q > 0.0 { uu[(i, j)] / q } else { xv[(i, j)] };
        }
    }
    Ok(Pca {
        s2: (0..r).map(|j| sig[j] * sig[j]).collect(),
        trace,
        modes: Modes::Explicit(modes),
    })
}

/// `G = Xᵀ W X` for the centred `3N × n` matrix (only the lower triangle is computed; the
/// eigensolver reads that one).
fn gram(x: MatRef<'_, f64>, w: &[f64], unit: bool) -> Mat<f64> {
    let n = x.ncols();
    let mut g = Mat::<f64>::zeros(n, n);
    if unit {
        tri_matmul(
            g.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Replace,
            x.transpose(),
            BlockStructure::Rectangular,
            x,
            BlockStructure::Rectangular,
            1.0,
            Par::Seq,
        );
        return g;
    }
    // weighted: in blocks of rows, G += X_bᵀ (W X_b)
    const ROWS: usize = 3 * 1024;
    let mut wx = Mat::<f64>::zeros(ROWS.min(x.nrows()), n);
    let mut r0 = 0;
    while r0 < x.nrows() {
        let rows = ROWS.min(x.nrows() - r0);
        let xb = x.subrows(r0, rows);
        for j in 0..n {
            for i in 0..rows {
                wx[(i, j)] = w[(r0 + i) / 3] * xb[(i, j)];
            }
        }
        tri_matmul(
            g.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Add,
            xb.transpose(),
            BlockStructure::Rectangular,
            wx.as_ref().subrows(0, rows),
            BlockStructure::Rectangular,
            1.0,
            Par::Seq,
        );
        r0 += rows;
    }
    g
}
