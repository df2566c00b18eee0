//! Sparse Cholesky factorization of symmetric positive-definite matrices, the solver behind
//! the heat method and the shift-invert eigensolver.
//!
//! The backend is faer's supernodal `LLᵀ` with a fill-reducing (AMD) ordering, run on one
//! thread; it stays private so that the public API only shows [`SparseMatrix`] and slices.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{MatMut, Side};

use crate::Error;
use crate::sparse::SparseMatrix;

/// A factored symmetric positive-definite matrix `A = LLᵀ`, reusable for any number of
/// solves.
///
/// Only the lower triangle of the matrix given to [`Cholesky::new`] is read, so the matrix
/// must be symmetric for the result to mean anything (the Laplacians and mass matrices of
/// this crate are, and so are their sums).
#[derive(Debug, Clone)]
pub struct Cholesky {
    llt: Llt<usize, f64>,
    n: usize,
}

impl Cholesky {
    /// Factors `a`.
    ///
    /// # Errors
    /// [`Error::Factorization`] when `a` is not numerically positive definite (a zero or
    /// negative pivot: a singular Laplacian, an isolated vertex with no mass, NaN entries).
    pub fn new(a: &SparseMatrix) -> Result<Self, Error> {
        let n = a.n();
        let fail = |reason: String| Error::Factorization { n, reason };
        if a.val().iter().any(|v| !v.is_finite()) {
            return Err(fail("non-finite entry".into()));
        }
        // A symmetric CSR matrix is its own CSC transpose: row i of CSR is column i of CSC.
        let col_idx: Vec<usize> = a.col().iter().map(|&j| j as usize).collect();
        let symbolic = SymbolicSparseColMatRef::new_checked(n, n, a.row_ptr(), None, &col_idx);
        let mat = SparseColMatRef::new(symbolic, a.val());
        let sym =
            SymbolicLlt::try_new(symbolic, Side::Lower).map_err(|e| fail(format!("{e:?}")))?;
        let llt = Llt::try_new_with_symbolic(sym, mat, Side::Lower)
            .map_err(|e| fail(format!("{e:?}")))?;
        Ok(Self { llt, n })
    }

    /// The matrix size.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Overwrites `b` with `A⁻¹ b`.
    ///
    /// # Panics
    /// If `b.len() != n()` (a caller bug).
    pub fn solve_in_place(&self, b: &mut [f64]) {
        assert_eq!(
            b.len(),
            self.n,
            "right-hand side length differs from the matrix size"
        );
        let rhs = MatMut::from_column_major_slice_mut(b, self.n, 1);
        self.llt.solve_in_place(rhs);
    }

    /// `A⁻¹ b` as a new vector.
    ///
    /// # Panics
    /// If `b.len() != n()` (a caller bug).
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x);
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 1D Dirichlet Laplacian tridiag(−1, 2, −1), n×n.
    fn tridiag(n: usize) -> SparseMatrix {
        let (mut rp, mut c, mut v) = (vec![0], vec![], vec![]);
        for i in 0..n {
            for (j, a) in [(i.wrapping_sub(1), -1.0), (i, 2.0), (i + 1, -1.0)] {
                if j < n {
                    c.push(j as u32);
                    v.push(a);
                }
            }
            rp.push(c.len());
        }
        SparseMatrix::from_csr(n, rp, c, v).unwrap()
    }

    #[test]
    fn solves_to_round_off() {
        let a = tridiag(200);
        let x: Vec<f64> = (0..200).map(|i| (i as f64 * 0.37).sin()).collect();
        let b = a.matvec(&x);
        let y = Cholesky::new(&a).unwrap().solve(&b);
        // cond(A) ≈ 4n²/π² ≈ 1.6e4, so 1e-10 leaves a wide margin over round-off.
        let err = x
            .iter()
            .zip(&y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-10, "error {err}");
    }

    #[test]
    fn refuses_singular_and_indefinite_matrices() {
        // The Neumann Laplacian [[1, −1], [−1, 1]] is singular.
        let l = SparseMatrix::from_csr(
            2,
            vec![0, 2, 4],
            vec![0, 1, 0, 1],
            vec![1.0, -1.0, -1.0, 1.0],
        )
        .unwrap();
        assert!(matches!(
            Cholesky::new(&l),
            Err(Error::Factorization { n: 2, .. })
        ));
        let neg = SparseMatrix::from_diagonal(&[1.0, -1.0]);
        assert!(Cholesky::new(&neg).is_err());
        let nan = SparseMatrix::from_diagonal(&[1.0, f64::NAN]);
        assert!(Cholesky::new(&nan).is_err());
        // Shifting the singular one makes it definite.
        let shifted = l.add_scaled(1e-3, &SparseMatrix::from_diagonal(&[1.0, 1.0]));
        assert_eq!(Cholesky::new(&shifted).unwrap().n(), 2);
    }
}
