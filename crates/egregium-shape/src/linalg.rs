//! Small dense linear algebra: 3-vectors, 3×3 matrices, the symmetric eigen-decomposition
//! (cyclic Jacobi to machine precision) and the 3×3 singular value decomposition built on
//! it.
//!
//! Why our own and not nalgebra: everything here is 3×3, and the algorithms need control
//! that a general library does not give — eigenvalues ordered descending with a pinned
//! tie rule, rotations (det +1) rather than orthogonal matrices, *signed* singular values
//! (Kabsch's reflection fix). The whole module is ~300 lines; nalgebra would add ~18 s to
//! a clean build of every crate that depends on this one and still leave all of that to us.

/// A 3×3 matrix, row-major: `m[i][j]` is row `i`, column `j`.
pub type Mat3 = [[f64; 3]; 3];

/// The identity matrix.
pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

pub(crate) use egregium_core::sum::Sum;
pub(crate) use egregium_core::vec3::{add, cross, dot, norm, scale, sub};

#[inline]
pub(crate) fn normalized(a: [f64; 3]) -> [f64; 3] {
    scale(a, 1.0 / norm(a))
}

/// `m · v`.
#[inline]
pub fn mat_vec(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

/// `a · b`.
pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    r
}

/// `mᵀ`.
pub fn transpose(m: &Mat3) -> Mat3 {
    [
        [m[0][0], m[1][0], m[2][0]],
        [m[0][1], m[1][1], m[2][1]],
        [m[0][2], m[1][2], m[2][2]],
    ]
}

/// The determinant.
pub fn det(m: &Mat3) -> f64 {
    dot(m[0], cross(m[1], m[2]))
}

/// Eigen-decomposition of a symmetric 3×3 matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymmetricEigen {
    /// Eigenvalues, descending (ties keep the order of the Jacobi result's diagonal).
    pub values: [f64; 3],
    /// Unit eigenvectors as **rows**: `vectors[i]` belongs to `values[i]`. The rows form a
    /// rotation (determinant +1); the sign of each individual vector is otherwise whatever
    /// the iteration produced, i.e. not canonical.
    pub vectors: Mat3,
}

/// Eigenvalues and eigenvectors of the symmetric matrix `a` (only its upper triangle is
/// read: `a[0][1]`, `a[0][2]`, `a[1][2]` and the diagonal), by cyclic Jacobi rotations
/// until the off-diagonal part is zero to machine precision.
///
/// Jacobi is backward stable and computes the eigenvectors to within `ε·‖a‖/gap` of the
/// true ones (`gap` the distance to the nearest other eigenvalue), like LAPACK's `syev`;
/// a 3×3 matrix takes 3–6 sweeps. Non-finite entries give non-finite results (no panic).
pub fn symmetric_eigen(a: &Mat3) -> SymmetricEigen {
    let mut m = [
        [a[0][0], a[0][1], a[0][2]],
        [a[0][1], a[1][1], a[1][2]],
        [a[0][2], a[1][2], a[2][2]],
    ];
    // v accumulates the rotations: columns are the eigenvectors
    let mut v = IDENTITY;
    for _sweep in 0..64 {
        let off = m[0][1].abs() + m[0][2].abs() + m[1][2].abs();
        if off == 0.0 || !off.is_finite() {
            break;
        }
        let mut rotated = false;
        for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
            let apq = m[p][q];
            if apq == 0.0 {
                continue;
            }
            let (app, aqq) = (m[p][p], m[q][q]);
            // an off-diagonal entry below half an ulp of both diagonal entries cannot change
            // them any more: set it to zero (the classical Jacobi threshold)
            if apq.abs() * 2.0f64.powi(53) <= app.abs().min(aqq.abs())
                && app.abs().min(aqq.abs()) > 0.0
            {
                m[p][q] = 0.0;
                m[q][p] = 0.0;
                continue;
            }
            rotated = true;
            // Rutishauser's formulation: t = tan φ, the smaller root, for stability
            let theta = (aqq - app) / (2.0 * apq);
            let t = if theta.is_infinite() {
                1.0 / (2.0 * theta)
            } else {
                theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
            };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            let tau = s / (1.0 + c);
            m[p][p] = app - t * apq;
            m[q][q] = aqq + t * apq;
            m[p][q] = 0.0;
            m[q][p] = 0.0;
            let r = 3 - p - q; // the third index
            let (arp, arq) = (m[r][p], m[r][q]);
            m[r][p] = arp - s * (arq + tau * arp);
            m[p][r] = m[r][p];
            m[r][q] = arq + s * (arp - tau * arq);
            m[q][r] = m[r][q];
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = vp - s * (vq + tau * vp);
                row[q] = vq + s * (vp - tau * vq);
            }
        }
        if !rotated {
            break;
        }
    }
    let d = [m[0][0], m[1][1], m[2][2]];
    let mut order = [0usize, 1, 2];
    // descending; a stable sort keeps ties in diagonal order (deterministic)
    order.sort_by(|&i, &j| d[j].total_cmp(&d[i]));
    let vt = transpose(&v);
    let mut vectors = [vt[order[0]], vt[order[1]], vt[order[2]]];
    if det(&vectors) < 0.0 {
        vectors[2] = scale(vectors[2], -1.0);
    }
    SymmetricEigen {
        values: [d[order[0]], d[order[1]], d[order[2]]],
        vectors,
    }
}

/// A singular value decomposition `a = U · diag(σ) · Vᵀ` with `U` and `V` **rotations**
/// (determinant +1) and *signed* singular values: `σ[0] ≥ σ[1] ≥ |σ[2]|`, `σ[2] < 0` exactly
/// when `det a < 0`. This is the form that Kabsch / Procrustes problems need: the rotation
/// `R` maximising `tr(Rᵀ a)` is `U Vᵀ`, with maximum `σ[0] + σ[1] + σ[2]`; allowing
/// reflections, `U diag(1, 1, sign σ[2]) Vᵀ` with maximum `σ[0] + σ[1] + |σ[2]|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Svd {
    /// Left singular vectors as **columns** of a rotation.
    pub u: Mat3,
    /// Signed singular values, `σ[0] ≥ σ[1] ≥ |σ[2]|`.
    pub sigma: [f64; 3],
    /// Right singular vectors as **columns** of a rotation.
    pub v: Mat3,
}

/// The signed singular value decomposition of a 3×3 matrix (see [`Svd`]).
///
/// Computed from the symmetric eigen-decomposition of `aᵀa` (its eigenvectors are `V`, the
/// square roots of its eigenvalues `|σ|`), then `u₀ = a v₀ / σ₀`, `u₁ = a v₁ / σ₁`
/// orthogonalised against `u₀`, `u₂ = u₀ × u₁`, `σ₂ = u₂ᵀ a v₂`. Rank-deficient matrices
/// (planar or collinear point sets in Procrustes) are handled: where `σ₁` (or `σ₀`) is zero
/// to rounding, `u₁` (`u₀`) is completed to an orthonormal frame deterministically.
/// The singular values are accurate to `ε·‖a‖`; the vectors, where singular values are
/// distinct, to about `ε·‖a‖²/gap(σ²)`.
pub fn svd(a: &Mat3) -> Svd {
    let at = transpose(a);
    let ata = mat_mul(&at, a);
    let e = symmetric_eigen(&ata);
    let v_rows = e.vectors; // rows: v0, v1, v2 (a rotation)
    let s0 = e.values[0].max(0.0).sqrt();
    let tiny = s0 * 1e-14;
    let av0 = mat_vec(a, v_rows[0]);
    let u0 = if s0 > 0.0 {
        normalized(av0)
    } else {
        [1.0, 0.0, 0.0]
    };
    let av1 = mat_vec(a, v_rows[1]);
    let w = sub(av1, scale(u0, dot(u0, av1)));
    let u1 = if norm(w) > tiny && norm(w) > 0.0 {
        normalized(w)
    } else {
        any_perpendicular(u0)
    };
    let u2 = cross(u0, u1);
    let sigma = [dot(u0, av0), dot(u1, av1), dot(u2, mat_vec(a, v_rows[2]))];
    Svd {
        u: transpose(&[u0, u1, u2]),
        sigma,
        v: transpose(&v_rows),
    }
}

/// A unit vector perpendicular to the unit vector `u`, chosen deterministically.
pub(crate) fn any_perpendicular(u: [f64; 3]) -> [f64; 3] {
    // cross with the coordinate axis least aligned with u
    let k = (0..3)
        .min_by(|&i, &j| u[i].abs().total_cmp(&u[j].abs()))
        .unwrap_or(0);
    let mut e = [0.0; 3];
    e[k] = 1.0;
    normalized(cross(u, e))
}

/// `N` compensated sums fed with plain partial sums of blocks of [`Blocked::BLOCK`] terms:
/// the error of each block's plain sum is at most `BLOCK·ε` of the block's absolute sum
/// (typically `√BLOCK·ε`), and the blocks are added without further loss. This keeps the
/// inner loops branch-free (they vectorise) at ~1e-14 relative accuracy.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Blocked<const N: usize> {
    total: [Sum; N],
    block: [f64; N],
    n: usize,
}

impl<const N: usize> Blocked<N> {
    pub(crate) const BLOCK: usize = 256;

    pub(crate) fn new() -> Self {
        Self {
            total: [Sum::default(); N],
            block: [0.0; N],
            n: 0,
        }
    }

    #[inline]
    pub(crate) fn add(&mut self, x: &[f64; N]) {
        for (b, x) in self.block.iter_mut().zip(x) {
            *b += x;
        }
        self.n += 1;
        if self.n == Self::BLOCK {
            self.flush();
        }
    }

    #[inline]
    fn flush(&mut self) {
        for (t, b) in self.total.iter_mut().zip(self.block.iter_mut()) {
            t.add(*b);
            *b = 0.0;
        }
        self.n = 0;
    }

    pub(crate) fn value(mut self) -> [f64; N] {
        self.flush();
        self.total.map(Sum::value)
    }
}

#[cfg(test)]
// matrix formulas read best with explicit indices
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    /// A matrix of uniform entries in `[-1, 1)`.
    fn random_mat(rng: &mut egregium_testkit::Rng) -> Mat3 {
        let mut m = [[0.0; 3]; 3];
        for x in m.iter_mut().flatten() {
            *x = rng.range(-1.0, 1.0);
        }
        m
    }

    fn max_abs_diff(a: &Mat3, b: &Mat3) -> f64 {
        (0..9)
            .map(|k| (a[k / 3][k % 3] - b[k / 3][k % 3]).abs())
            .fold(0.0, f64::max)
    }

    fn reconstruct(e: &SymmetricEigen) -> Mat3 {
        let mut r = [[0.0; 3]; 3];
        for k in 0..3 {
            for i in 0..3 {
                for j in 0..3 {
                    r[i][j] += e.values[k] * e.vectors[k][i] * e.vectors[k][j];
                }
            }
        }
        r
    }

    #[test]
    fn eigen_of_random_symmetric_matrices() {
        let mut rng = egregium_testkit::Rng(0x9E37_79B9_7F4A_7C15);
        for _ in 0..2000 {
            let b = random_mat(&mut rng);
            let a = mat_mul(&transpose(&b), &b); // symmetric PSD, entries O(1)
            let e = symmetric_eigen(&a);
            assert!(e.values[0] >= e.values[1] && e.values[1] >= e.values[2]);
            // backward error: a few ulps of ‖a‖ (entries ≤ 3)
            assert!(max_abs_diff(&reconstruct(&e), &a) < 1e-14, "{a:?} {e:?}");
            let vvt = mat_mul(&e.vectors, &transpose(&e.vectors));
            assert!(max_abs_diff(&vvt, &IDENTITY) < 1e-15);
            assert!((det(&e.vectors) - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn eigen_of_diagonal_and_repeated() {
        let e = symmetric_eigen(&[[1.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 2.0]]);
        assert_eq!(e.values, [3.0, 2.0, 1.0]);
        assert_eq!(e.vectors[0], [0.0, 1.0, 0.0]);
        // a triple eigenvalue: any rotation, here the identity
        let e = symmetric_eigen(&IDENTITY);
        assert_eq!(e.values, [1.0; 3]);
        assert_eq!(e.vectors, IDENTITY);
        // tiny and huge scales keep full relative accuracy
        for s in [1e-150, 1e150] {
            let a = [[2.0 * s, s, 0.0], [s, 2.0 * s, 0.0], [0.0, 0.0, 5.0 * s]];
            let e = symmetric_eigen(&a);
            for (got, want) in e.values.iter().zip([5.0, 3.0, 1.0]) {
                assert!((got / s - want).abs() < 4e-16 * 5.0, "{got} {want}");
            }
        }
    }

    #[test]
    fn svd_reconstructs_with_rotations() {
        let mut rng = egregium_testkit::Rng(12345);
        for i in 0..2000 {
            let mut a = random_mat(&mut rng);
            if i % 3 == 1 {
                // rank 2: a planar configuration
                a[2] = add(scale(a[0], 0.3), scale(a[1], -2.0));
            } else if i % 3 == 2 {
                // rank 1
                a[1] = scale(a[0], 0.5);
                a[2] = scale(a[0], -1.5);
            }
            let s = svd(&a);
            assert!((det(&s.u) - 1.0).abs() < 1e-14 && (det(&s.v) - 1.0).abs() < 1e-14);
            assert!(s.sigma[0] >= s.sigma[1] && s.sigma[1] >= s.sigma[2].abs() - 1e-15);
            let mut r = [[0.0; 3]; 3];
            for k in 0..3 {
                for p in 0..3 {
                    for q in 0..3 {
                        r[p][q] += s.u[p][k] * s.sigma[k] * s.v[q][k];
                    }
                }
            }
            // backward error relative to ‖a‖ (entries ≤ 1; rank-deficient cases ≤ 3)
            assert!(max_abs_diff(&r, &a) < 2e-14, "{i}: {a:?} -> {s:?}");
            if det(&a) < -1e-12 {
                assert!(s.sigma[2] < 0.0);
            }
        }
    }

    #[test]
    fn blocked_sum_is_accurate() {
        // Σ_{i<n} (i + 0.1): the exact sum is n(n−1)/2 + 0.1·n up to the rounding of 0.1
        let n = 1_000_000u64;
        let mut b = Blocked::<1>::new();
        for i in 0..n {
            b.add(&[i as f64 + 0.1]);
        }
        let exact = (n * (n - 1) / 2) as f64 + 0.1 * n as f64;
        // a plain running sum is off by ~1e-11 relative here; the blocks by ~1e-16
        assert!(
            (b.value()[0] - exact).abs() <= 1e-14 * exact,
            "{}",
            b.value()[0] - exact
        );
    }
}
