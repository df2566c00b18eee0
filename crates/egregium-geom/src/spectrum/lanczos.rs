//! Thick-restart block Lanczos in the `M` inner product on `Op = (L − σM)⁻¹ M`, for one
//! connected component of the operator pair.
//!
//! `Op` is self-adjoint in `⟨x, y⟩_M = xᵀMy`, and its largest eigenvalues `θ = 1/(λ − σ)`
//! belong to the smallest `λ` of `Lφ = λMφ`. The basis is kept M-orthonormal by full
//! Gram–Schmidt done twice ("twice is enough"), so the projected matrix `T = VᵀM·Op·V` is
//! read off the Gram–Schmidt coefficients. A block of `b` start vectors lets eigenvalues of
//! multiplicity up to `b` (symmetric meshes) be found in exact arithmetic; an invariant
//! subspace (breakdown) is left by injecting a fresh vector orthogonal to the basis. On a
//! restart the wanted Ritz vectors plus some spare ones are kept (Wu and Simon's thick
//! restart), with the unexpanded block appended; their couplings are recomputed by the next
//! expansions.

use egregium_core::rng::SplitMix64;

use super::jacobi::symmetric_eigen;
use crate::Error;
use crate::factor::Cholesky;
use crate::sparse::SparseMatrix;

/// Eigenpairs of one component: values `θ` descending, M-orthonormal vectors.
pub(crate) struct RitzPairs {
    pub vectors: Vec<Vec<f64>>,
    pub restarts: usize,
}

/// Solver settings resolved for one component.
pub(crate) struct Plan {
    pub k: usize,
    pub block: usize,
    pub tolerance: f64,
    pub max_restarts: usize,
    pub seed: u64,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn axpy(y: &mut [f64], s: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += s * xi;
    }
}

struct Krylov<'a> {
    m: &'a SparseMatrix,
    factor: &'a Cholesky,
    /// Known eigenvectors, M-orthonormal, with `M v`: kept out of the basis, the constant
    /// null vector so that its huge `θ = −1/σ` does not swamp the others' accuracy, the
    /// pairs already found when a deflated run looks for missed ones.
    locked: &'a [(Vec<f64>, Vec<f64>)],
    /// M-orthonormal basis and `M v` of each basis vector.
    v: Vec<Vec<f64>>,
    mv: Vec<Vec<f64>>,
    /// Projected matrix, row-major `cap × cap`.
    t: Vec<f64>,
    cap: usize,
    /// The start and injection vectors' generator.
    rng: SplitMix64,
}

impl Krylov<'_> {
    /// Orthogonalizes `z` against the basis (twice), returning the coefficients and the
    /// M-norm of what is left, with `M z` for the normalization.
    fn orthogonalize(&self, z: &mut [f64]) -> (Vec<f64>, Vec<f64>, f64) {
        let mut h = vec![0.0; self.v.len()];
        for _ in 0..2 {
            for (v, mv) in self.locked {
                let c = dot(mv, z);
                axpy(z, -c, v);
            }
            for (i, (v, mv)) in self.v.iter().zip(&self.mv).enumerate() {
                let c = dot(mv, z);
                h[i] += c;
                axpy(z, -c, v);
            }
        }
        let mz = self.m.matvec(z);
        let norm = dot(&mz, z).max(0.0).sqrt();
        (h, mz, norm)
    }

    fn push(&mut self, mut z: Vec<f64>, mut mz: Vec<f64>, norm: f64) {
        let inv = 1.0 / norm;
        z.iter_mut().for_each(|x| *x *= inv);
        mz.iter_mut().for_each(|x| *x *= inv);
        self.v.push(z);
        self.mv.push(mz);
    }

    /// A fresh random vector orthogonal to the basis; false when the basis spans the space.
    fn inject(&mut self) -> bool {
        let n = self.m.n();
        let mut r: Vec<f64> = (0..n).map(|_| self.rng.uniform() - 0.5).collect();
        let before = dot(&self.m.matvec(&r), &r).sqrt();
        let (_, mr, norm) = self.orthogonalize(&mut r);
        // Less than 1e-8 of the vector left: it lay in the span (to rounding).
        if norm <= 1e-8 * before || self.v.len() + self.locked.len() >= n {
            return false;
        }
        self.push(r, mr, norm);
        true
    }

    /// Applies `Op` to basis vector `s`, fills column and row `s` of `T`, and appends the
    /// new direction. False when the space is exhausted.
    fn expand(&mut self, s: usize) -> bool {
        let mut z = self.factor.solve(&self.mv[s]);
        let before = dot(&self.m.matvec(&z), &z).sqrt();
        let (h, mz, beta) = self.orthogonalize(&mut z);
        let cap = self.cap;
        for (i, &hi) in h.iter().enumerate() {
            self.t[i * cap + s] = hi;
            self.t[s * cap + i] = hi;
        }
        let new = self.v.len();
        // A relative breakdown: Op v_s lies in the basis, the Krylov space is invariant.
        if beta > 1e-10 * before {
            self.push(z, mz, beta);
            self.t[new * cap + s] = beta;
            self.t[s * cap + new] = beta;
            true
        } else {
            self.inject()
        }
    }
}

/// The `plan.k` largest eigenpairs of `Op` on one component (`m` restricted to it, every
/// mass positive; `factor` that of `L − σM` there), in the M-orthogonal complement of the
/// eigenvectors `locked` (with their `M v`), which are not returned.
pub(crate) fn largest(
    m: &SparseMatrix,
    factor: &Cholesky,
    locked: &[(Vec<f64>, Vec<f64>)],
    plan: &Plan,
) -> Result<RitzPairs, Error> {
    let dim = m.n().saturating_sub(locked.len());
    let k = plan.k.min(dim);
    if k == 0 {
        return Ok(RitzPairs {
            vectors: Vec::new(),
            restarts: 0,
        });
    }
    let n = dim;
    let b = plan.block.clamp(1, n);
    // A block of b adds b vectors per Krylov degree: 4b more room keeps the polynomial
    // degree per cycle high enough (with only + b, block 6 took 6 restarts on bunny_ascii
    // instead of 2).
    let cap = ((2 * k).max(k + 24) + 4 * b).min(n);
    let mut kr = Krylov {
        m,
        locked,
        factor,
        v: Vec::with_capacity(cap),
        mv: Vec::with_capacity(cap),
        t: vec![0.0; cap * cap],
        cap,
        rng: SplitMix64::new(plan.seed),
    };
    for _ in 0..b {
        if !kr.inject() {
            break;
        }
    }
    let mut e = 0;
    let mut full = false;
    for restart in 0..=plan.max_restarts {
        // A basis as large as the space is complete: expand it all, the projection is exact.
        while e < kr.v.len() && (kr.v.len() < cap || full || kr.v.len() >= n) {
            if !kr.expand(e) {
                full = true;
            }
            e += 1;
        }
        let (theta, y) = project(&kr.t, cap, e);
        let residual = |j: usize| -> f64 {
            (e..kr.v.len())
                .map(|r| {
                    let s: f64 = (0..e).map(|i| kr.t[r * cap + i] * y[i * e + j]).sum();
                    s * s
                })
                .sum::<f64>()
                .sqrt()
        };
        let converged = (0..k).all(|j| residual(j) <= plan.tolerance * theta[j].abs());
        let keep = if converged {
            k
        } else {
            // Wanted plus half the spare room; leave room for at least one expansion.
            (k + (cap - b - k) / 2)
                .min(e)
                .min(cap - (kr.v.len() - e) - 1)
        };
        let ritz = combine(&kr.v, &y, e, keep);
        if converged {
            return Ok(RitzPairs {
                vectors: ritz,
                restarts: restart,
            });
        }
        let mritz = combine(&kr.mv, &y, e, keep);
        let rest_v = kr.v.split_off(e);
        let rest_mv = kr.mv.split_off(e);
        kr.v = ritz;
        kr.mv = mritz;
        kr.v.extend(rest_v);
        kr.mv.extend(rest_mv);
        // The Ritz block of T is diagonal; the rest's couplings are filled by expansion.
        kr.t.iter_mut().for_each(|x| *x = 0.0);
        for (j, th) in theta.iter().take(keep).enumerate() {
            kr.t[j * cap + j] = *th;
        }
        e = keep;
    }
    Err(Error::NotConverged {
        wanted: k,
        restarts: plan.max_restarts,
    })
}

/// Rayleigh–Ritz on the leading `e × e` block of `T`: values descending, vectors `e × e`.
fn project(t: &[f64], cap: usize, e: usize) -> (Vec<f64>, Vec<f64>) {
    let mut te = vec![0.0; e * e];
    for i in 0..e {
        for j in 0..e {
            // Symmetrize: the two triangles are two estimates of the same coupling.
            te[i * e + j] = 0.5 * (t[i * cap + j] + t[j * cap + i]);
        }
    }
    symmetric_eigen(&te, e)
}

/// The first `keep` Ritz combinations `Σ_i y[i][j] basis_i`.
fn combine(basis: &[Vec<f64>], y: &[f64], e: usize, keep: usize) -> Vec<Vec<f64>> {
    (0..keep)
        .map(|j| {
            let mut x = vec![0.0; basis[0].len()];
            for (i, b) in basis.iter().take(e).enumerate() {
                axpy(&mut x, y[i * e + j], b);
            }
            x
        })
        .collect()
}
