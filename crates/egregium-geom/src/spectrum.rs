//! The smallest eigenpairs of the generalized problem `L φ = λ M φ` (Laplace spectrum,
//! "manifold harmonics"), by shift-invert block Lanczos with thick restarts, then (by
//! default) deflation checks that add the copies of exact multiplicities the block missed
//! ([`Multiplicities`]).
//!
//! Conventions: `L` is positive semi-definite (DESIGN.md sign, as [`cotan_laplacian`] and
//! [`robust_laplacian`] return it) and `M` a symmetric positive semi-definite mass matrix
//! (lumped ones are diagonal); eigenvalues are ascending and ≥ 0 up to rounding, eigenvectors
//! are M-orthonormal (`ΦᵀMΦ = I`), each with its largest-magnitude entry positive so the
//! result is deterministic. The problem splits into the connected components of the matrices'
//! pattern; each is solved on its own, so every zero eigenvalue (one per component) is found.
//! Rows whose `L` and `M` rows are both zero (unreferenced vertices) belong to no component
//! and are 0 in every eigenvector.
//!
//! The operator is `(L − σM)⁻¹M`, factored once per component by [`Cholesky`]; σ is slightly
//! negative (`−shift · tr L / tr M`, scipy's `sigma = −1e-8` made scale-free) so that the
//! factorization is definite though `L` is singular. When the rows of `L` sum to zero (a
//! Laplacian), the constant vector is each component's exact null vector: it is taken as the
//! first eigenvector and the Krylov basis is kept M-orthogonal to it, because its
//! `θ = −1/σ` would otherwise limit every other Ritz pair's accuracy to `ε/|σ|`. The
//! eigenvalues are the Rayleigh quotients `φᵀLφ / φᵀMφ` of the eigenvectors.
//!
//! [`cotan_laplacian`]: crate::cotan_laplacian
//! [`robust_laplacian`]: crate::robust::robust_laplacian
//! [`Cholesky`]: crate::Cholesky

mod deflation;
mod jacobi;
mod lanczos;

use crate::Error;
use crate::factor::Cholesky;
use crate::sparse::SparseMatrix;

/// Settings of [`spectrum`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectrumOptions {
    /// Convergence when every wanted Ritz pair's residual `‖Op x − θx‖_M ≤ tolerance · θ`
    /// (Op the shift-inverted operator). Default 1e-10, which leaves the eigenvalues, a
    /// quadratic function of that residual, accurate to ~1e-14 relative.
    pub tolerance: f64,
    /// At most this many thick restarts per component before [`Error::NotConverged`].
    /// Default 300.
    pub max_restarts: usize,
    /// Lanczos block size: one run finds eigenvalues of multiplicity up to this. Meshes
    /// with symmetries have exact multiplicities (up to 5 among the first eigenvalues of an
    /// icosphere) which a smaller block misses: rounding does not reveal them. Default 1
    /// (plain Lanczos, like ARPACK), with [`Multiplicities::Deflation`] finding the missed
    /// copies; a larger block costs more restarts (block 6 with
    /// [`Multiplicities::Block`], the former default, took 2–3× longer, BENCHMARKS.md).
    /// At most [`MAX_BLOCK_SIZE`].
    pub block_size: usize,
    /// How copies of exact multiplicities beyond the block size are found. Default
    /// [`Multiplicities::Deflation`].
    pub multiplicities: Multiplicities,
    /// Relative shift: σ = −shift · tr(L)/tr(M), positive so that `L − σM` is definite
    /// (`L` is singular). Default 1e-8.
    pub shift: f64,
}

/// How [`spectrum`] finds every copy of an eigenvalue of exact multiplicity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Multiplicities {
    /// After the block Lanczos run, check by deflation: a further Lanczos run kept
    /// M-orthogonal to every pair found converges the smallest eigenvalue not yet found;
    /// while it lies below the k-th (by more than the tolerance in `θ = 1/(λ − σ)`), it is
    /// a missed copy that replaces the largest, and the check repeats, converging one
    /// pair more than the last check added. Costs one extreme pair (about 10–15 % more
    /// than block 1 alone, BENCHMARKS.md) on meshes without exact symmetry, a few more
    /// checks on symmetric ones. Default.
    #[default]
    Deflation,
    /// Trust the block: multiplicities up to [`SpectrumOptions::block_size`] are found,
    /// larger ones may lose copies. Cheapest with block 1 on meshes known to have no
    /// exact symmetry.
    Block,
}

/// The most eigenpairs [`spectrum`] computes: the Lanczos basis holds about `2k` vectors
/// of length n and its dense projection `(2k)²` entries, re-solved at every restart.
pub const MAX_EIGENPAIRS: usize = 1000;

/// The largest [`SpectrumOptions::block_size`]: the Krylov basis holds `4 · block_size`
/// vectors of length n beyond the wanted ones, so the block bounds the memory.
pub const MAX_BLOCK_SIZE: usize = 64;

impl SpectrumOptions {
    /// Checks the options (see [`Error::SpectrumInput`]).
    fn validate(&self) -> Result<(), Error> {
        let bad = |reason: String| Err(Error::SpectrumInput { reason });
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return bad(format!(
                "tolerance {} is not a positive finite number",
                self.tolerance
            ));
        }
        if !(self.shift > 0.0 && self.shift.is_finite()) {
            return bad(format!(
                "shift {} is not a positive finite number",
                self.shift
            ));
        }
        if !(1..=MAX_BLOCK_SIZE).contains(&self.block_size) {
            return bad(format!(
                "block size {} is not in 1..={MAX_BLOCK_SIZE}",
                self.block_size
            ));
        }
        Ok(())
    }
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_restarts: 300,
            block_size: 1,
            multiplicities: Multiplicities::Deflation,
            shift: 1e-8,
        }
    }
}

/// The result of [`spectrum`].
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// The eigenvalues, ascending.
    pub values: Vec<f64>,
    /// `vectors[j]` is the eigenvector of `values[j]`, one entry per matrix row,
    /// M-orthonormal.
    pub vectors: Vec<Vec<f64>>,
    /// Number of connected components that hold at least one row.
    pub n_components: usize,
    /// Thick restarts done, summed over the components and the deflation checks.
    pub restarts: usize,
}

/// The `k` smallest eigenpairs of `L φ = λ M φ` (see the module docs for the conventions).
///
/// Cost: per component one sparse Cholesky factorization of `L − σM`, then one pair of
/// triangular solves per Krylov vector: `max(2k, k + 24) + 4 · block_size` for the first
/// cycle, about half of `24 + 3 · block_size` more per restart (a few restarts on typical meshes), plus
/// the full reorthogonalization, `O(n · basis)` per vector. Larger blocks cost more
/// restarts (see [`SpectrumOptions::block_size`]). Each deflation check
/// ([`Multiplicities::Deflation`]) is a run of the same kind for one to a few pairs.
///
/// ```
/// use egregium_geom::{MassKind, SpectrumOptions, TriangleMesh, mass_matrix, spectrum};
///
/// // A regular octahedron: λ₀ = 0 (constants), then a triple eigenvalue (the linear
/// // functions x, y, z, by symmetry).
/// let p = vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
///              [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
/// let f = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
///          [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
/// let tm = TriangleMesh::from_soup(&egregium_core::PolygonSoup::from_triangles(p, &f))?;
/// let g = tm.geometry()?;
/// let m = mass_matrix(&g, MassKind::MixedVoronoi);
/// let s = spectrum(g.cotan_laplacian(), &m, 4, &SpectrumOptions::default())?;
/// assert!(s.values[0].abs() < 1e-12);
/// assert!((s.values[1] - s.values[3]).abs() < 1e-9 * s.values[1]);
/// # Ok::<(), egregium_geom::Error>(())
/// ```
///
/// # Errors
/// - [`Error::SpectrumInput`] for invalid options (see [`SpectrumOptions`]) or `k` above
///   [`MAX_EIGENPAIRS`];
/// - [`Error::MatrixSize`] if `m` and `l` differ in size;
/// - [`Error::InvalidMass`] naming a row whose mass is negative or non-finite, or zero
///   while its `L` row is not;
/// - [`Error::TooManyEigenpairs`] if `k` exceeds the number of rows in components;
/// - [`Error::Factorization`] if `L − σM` is not positive definite (`L` not PSD);
/// - [`Error::NotConverged`] after `max_restarts` (in the main run or a check), or when
///   the deflation checks keep finding missed copies after `k` of them.
pub fn spectrum(
    l: &SparseMatrix,
    m: &SparseMatrix,
    k: usize,
    opts: &SpectrumOptions,
) -> Result<Spectrum, Error> {
    opts.validate()?;
    if k > MAX_EIGENPAIRS {
        return Err(Error::SpectrumInput {
            reason: format!("{k} eigenpairs requested, at most {MAX_EIGENPAIRS} are computed"),
        });
    }
    let n = l.n();
    if m.n() != n {
        return Err(Error::MatrixSize {
            expected: n,
            found: m.n(),
        });
    }
    let labels = components(l, m)?;
    let n_active = labels.iter().filter(|c| c.is_some()).count();
    if k > n_active {
        return Err(Error::TooManyEigenpairs {
            requested: k,
            available: n_active,
        });
    }
    let n_components = labels.iter().flatten().max().map_or(0, |c| c + 1);
    let (tl, tm) = (
        l.diagonal().iter().sum::<f64>(),
        m.diagonal().iter().sum::<f64>(),
    );
    let sigma = if tm > 0.0 && tl > 0.0 {
        -opts.shift * tl / tm
    } else {
        -opts.shift
    };
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); n_components];
    for (i, c) in labels.iter().enumerate() {
        if let Some(c) = c {
            members[*c].push(i as u32);
        }
    }
    // Eigenvectors stay on their component's rows until the global `k` are chosen: each
    // component finds up to `k` pairs, and scattering all of them to full length would
    // take `components · k · n` memory on a soup of many small pieces.
    let mut pairs: Vec<(f64, usize, Vec<f64>)> = Vec::new();
    let mut restarts = 0;
    for (c, rows) in members.iter().enumerate() {
        let (lc, mc) = (submatrix(l, rows), submatrix(m, rows));
        let plan = lanczos::Plan {
            k: k.min(rows.len()),
            block: opts.block_size,
            tolerance: opts.tolerance,
            max_restarts: opts.max_restarts,
            seed: 0x5EED ^ (c as u64).wrapping_mul(0x9E37_79B9),
        };
        let (found, r) = component_pairs(&lc, &mc, sigma, &plan, opts.multiplicities)?;
        restarts += r;
        for (x, _) in found.pairs {
            let lambda = lc.quadratic_form(&x) / mc.quadratic_form(&x);
            pairs.push((lambda, c, x));
        }
        // Keep only the k smallest so far (a stable sort keeps the component order of ties).
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        pairs.truncate(k);
    }
    let (values, vectors) = pairs
        .into_iter()
        .map(|(v, c, x)| {
            let mut full = vec![0.0; n];
            for (&r, xi) in members[c].iter().zip(&x) {
                full[r as usize] = *xi;
            }
            normalize_sign(&mut full);
            (v, full)
        })
        .unzip();
    Ok(Spectrum {
        values,
        vectors,
        n_components,
        restarts,
    })
}

/// The `plan.k` smallest pairs of one component (`x`, `M x`) and the restarts done.
fn component_pairs(
    l: &SparseMatrix,
    m: &SparseMatrix,
    sigma: f64,
    plan: &lanczos::Plan,
    mode: Multiplicities,
) -> Result<(deflation::Found, usize), Error> {
    let factor = Cholesky::new(&l.add_scaled(-sigma, m))?;
    let mut pairs = constant_null_vector(l, m);
    // The locked null vector is one of the k: Lanczos converges only the others.
    let main = lanczos::Plan {
        k: plan.k.saturating_sub(pairs.len()),
        ..*plan
    };
    let ritz = lanczos::largest(m, &factor, &pairs, &main)?;
    pairs.extend(ritz.vectors.into_iter().map(|x| {
        let mx = m.matvec(&x);
        (x, mx)
    }));
    pairs.truncate(plan.k);
    let lambda = pairs
        .iter()
        .map(|(x, _)| l.quadratic_form(x) / m.quadratic_form(x))
        .collect();
    let found = deflation::Found { pairs, lambda };
    match mode {
        Multiplicities::Block => Ok((found, ritz.restarts)),
        Multiplicities::Deflation => {
            let (found, r) = deflation::add_missed(l, m, &factor, sigma, found, plan)?;
            Ok((found, ritz.restarts + r))
        }
    }
}

/// The M-normalized constant vector (with `M 1`) when it is a null vector of `l` (a
/// Laplacian: every row sums to zero, to 1e-10 of the largest diagonal entry), else nothing.
fn constant_null_vector(l: &SparseMatrix, m: &SparseMatrix) -> Vec<(Vec<f64>, Vec<f64>)> {
    let n = l.n();
    let scale = l.diagonal().iter().fold(0.0f64, |a, d| a.max(d.abs()));
    let ones = vec![1.0; n];
    if l.matvec(&ones).iter().any(|r| r.abs() > 1e-10 * scale) {
        return Vec::new();
    }
    let m1 = m.matvec(&ones);
    let inv = 1.0 / m1.iter().sum::<f64>().sqrt();
    vec![(vec![inv; n], m1.iter().map(|x| x * inv).collect())]
}

/// Flips `x` so that its largest-magnitude entry is positive.
fn normalize_sign(x: &mut [f64]) {
    let big = x
        .iter()
        .copied()
        .fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
    if big < 0.0 {
        x.iter_mut().for_each(|v| *v = -*v);
    }
}

/// The component of every row in the union of the patterns of `l` and `m` (nonzero entries
/// only), `None` for rows that are zero in both; components numbered by their first row.
fn components(l: &SparseMatrix, m: &SparseMatrix) -> Result<Vec<Option<usize>>, Error> {
    let n = l.n();
    let nonzero = |a: &SparseMatrix, i: usize| a.row(i).1.iter().any(|&v| v != 0.0);
    let mut labels = vec![None; n];
    for i in 0..n {
        let mass = m.get(i, i);
        if !mass.is_finite() || mass < 0.0 || (mass == 0.0 && nonzero(l, i)) {
            return Err(Error::InvalidMass { row: i });
        }
    }
    let mut count = 0;
    let mut stack = Vec::new();
    for s in 0..n {
        if labels[s].is_some() || !(nonzero(l, s) || nonzero(m, s)) {
            continue;
        }
        labels[s] = Some(count);
        stack.push(s);
        while let Some(i) = stack.pop() {
            for a in [l, m] {
                let (c, v) = a.row(i);
                for (&j, &x) in c.iter().zip(v) {
                    let j = j as usize;
                    if x != 0.0 && labels[j].is_none() {
                        labels[j] = Some(count);
                        stack.push(j);
                    }
                }
            }
        }
        count += 1;
    }
    Ok(labels)
}

/// The principal submatrix on the ascending rows `rows` (their columns keep the order).
fn submatrix(a: &SparseMatrix, rows: &[u32]) -> SparseMatrix {
    let mut local = vec![u32::MAX; a.n()];
    for (k, &r) in rows.iter().enumerate() {
        local[r as usize] = k as u32;
    }
    let (mut rp, mut col, mut val) = (vec![0usize], Vec::new(), Vec::new());
    for &r in rows {
        let (c, v) = a.row(r as usize);
        for (&j, &x) in c.iter().zip(v) {
            if local[j as usize] != u32::MAX {
                col.push(local[j as usize]);
                val.push(x);
            }
        }
        rp.push(col.len());
    }
    SparseMatrix::from_parts_unchecked(rows.len(), rp, col, val)
}
