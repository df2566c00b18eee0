//! A minimal compressed-sparse-row matrix: what the Laplacians are returned as.
//!
//! It is deliberately small (assembly, products, inspection): the solvers will wrap it for
//! the sparse backend (faer's `SparseRowMat` takes the same three arrays), so that the
//! public API never exposes the backend.

/// A square sparse matrix in compressed-sparse-row form.
///
/// Row `i` holds the entries `val[row_ptr[i]..row_ptr[i + 1]]` in the columns
/// `col[row_ptr[i]..row_ptr[i + 1]]`, **strictly ascending** within each row (no duplicates).
/// `row_ptr` has `n + 1` entries, starting at 0. Stored entries may be zero (the Laplacians
/// store every diagonal entry, also that of an isolated vertex); [`count_nonzeros`]
/// counts the entries that are not.
///
/// [`count_nonzeros`]: SparseMatrix::count_nonzeros
#[derive(Clone, Debug, PartialEq)]
pub struct SparseMatrix {
    n: usize,
    row_ptr: Vec<usize>,
    col: Vec<u32>,
    val: Vec<f64>,
}

/// Why [`SparseMatrix::from_csr`] refused its arrays.
#[derive(Debug, thiserror::Error, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum CsrError {
    /// `row_ptr` does not have `n + 1` entries starting at 0 and ending at `col.len()`, or
    /// decreases at `row`.
    #[error("row pointers are malformed at row {row}")]
    RowPointers {
        /// The first bad row.
        row: usize,
    },
    /// `col` and `val` differ in length.
    #[error("{cols} column indices but {vals} values")]
    Lengths {
        /// `col.len()`.
        cols: usize,
        /// `val.len()`.
        vals: usize,
    },
    /// A column index is out of range, or the columns of `row` are not strictly ascending.
    #[error("columns of row {row} are out of range or not strictly ascending")]
    Columns {
        /// The offending row.
        row: usize,
    },
}

impl SparseMatrix {
    /// A matrix from CSR arrays, checked (see the type's invariants).
    ///
    /// # Errors
    /// [`CsrError`] naming the first offending row.
    pub fn from_csr(
        n: usize,
        row_ptr: Vec<usize>,
        col: Vec<u32>,
        val: Vec<f64>,
    ) -> Result<Self, CsrError> {
        if col.len() != val.len() {
            return Err(CsrError::Lengths {
                cols: col.len(),
                vals: val.len(),
            });
        }
        if row_ptr.len() != n + 1 || row_ptr[0] != 0 || row_ptr[n] != col.len() {
            return Err(CsrError::RowPointers { row: 0 });
        }
        for i in 0..n {
            if row_ptr[i + 1] < row_ptr[i] {
                return Err(CsrError::RowPointers { row: i });
            }
            let c = &col[row_ptr[i]..row_ptr[i + 1]];
            if c.iter().any(|&j| j as usize >= n) || c.windows(2).any(|w| w[0] >= w[1]) {
                return Err(CsrError::Columns { row: i });
            }
        }
        Ok(Self {
            n,
            row_ptr,
            col,
            val,
        })
    }

    /// Assembly inside the crate, where the invariants hold by construction.
    pub(crate) fn from_parts_unchecked(
        n: usize,
        row_ptr: Vec<usize>,
        col: Vec<u32>,
        val: Vec<f64>,
    ) -> Self {
        debug_assert!(Self::from_csr(n, row_ptr.clone(), col.clone(), val.clone()).is_ok());
        Self {
            n,
            row_ptr,
            col,
            val,
        }
    }

    /// The diagonal matrix with the given diagonal (every diagonal entry stored).
    pub fn from_diagonal(d: &[f64]) -> Self {
        Self {
            n: d.len(),
            row_ptr: (0..=d.len()).collect(),
            col: (0..d.len() as u32).collect(),
            val: d.to_vec(),
        }
    }

    /// Number of rows (= columns).
    #[inline]
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of stored entries (explicit zeros included).
    #[inline]
    pub fn nnz(&self) -> usize {
        self.val.len()
    }

    /// Number of stored entries that are not zero.
    pub fn count_nonzeros(&self) -> usize {
        self.val.iter().filter(|&&v| v != 0.0).count()
    }

    /// The row pointers (`n + 1` entries).
    #[inline]
    pub fn row_ptr(&self) -> &[usize] {
        &self.row_ptr
    }

    /// The column indices of all stored entries, row by row.
    #[inline]
    pub fn col(&self) -> &[u32] {
        &self.col
    }

    /// The values of all stored entries, row by row.
    #[inline]
    pub fn val(&self) -> &[f64] {
        &self.val
    }

    /// Row `i`: its columns (ascending) and values.
    ///
    /// # Panics
    /// If `i >= n()`.
    #[inline]
    pub fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let r = self.row_ptr[i]..self.row_ptr[i + 1];
        (&self.col[r.clone()], &self.val[r])
    }

    /// Entry `(i, j)`, 0 where nothing is stored (binary search in row `i`).
    ///
    /// # Panics
    /// If `i >= n()`.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (c, v) = self.row(i);
        match u32::try_from(j).ok().and_then(|j| c.binary_search(&j).ok()) {
            Some(k) => v[k],
            None => 0.0,
        }
    }

    /// The diagonal (`n` entries, 0 where nothing is stored).
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.get(i, i)).collect()
    }

    /// `y = A x`.
    ///
    /// # Panics
    /// If `x.len() != n()`.
    pub fn matvec(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(
            x.len(),
            self.n,
            "vector length differs from the matrix size"
        );
        (0..self.n)
            .map(|i| {
                let (c, v) = self.row(i);
                c.iter().zip(v).map(|(&j, &a)| a * x[j as usize]).sum()
            })
            .collect()
    }

    /// `A X` for `X` with three columns stored as rows `[x, y, z]` (positions, normals).
    ///
    /// # Panics
    /// If `x.len() != n()`.
    pub fn matvec3(&self, x: &[[f64; 3]]) -> Vec<[f64; 3]> {
        assert_eq!(
            x.len(),
            self.n,
            "vector length differs from the matrix size"
        );
        (0..self.n)
            .map(|i| {
                let (c, v) = self.row(i);
                let mut s = [0.0; 3];
                for (&j, &a) in c.iter().zip(v) {
                    let p = x[j as usize];
                    s[0] += a * p[0];
                    s[1] += a * p[1];
                    s[2] += a * p[2];
                }
                s
            })
            .collect()
    }

    /// The quadratic form `xᵀ A x`.
    ///
    /// # Panics
    /// If `x.len() != n()`.
    pub fn quadratic_form(&self, x: &[f64]) -> f64 {
        self.matvec(x).iter().zip(x).map(|(a, b)| a * b).sum()
    }

    /// The largest `|A_ij − A_ji|` over all stored entries, without forming the transpose
    /// (each entry's mirror is found by binary search in its column's row). A stored entry
    /// whose mirror is not stored counts with the mirror as 0.
    pub fn max_asymmetry(&self) -> f64 {
        let mut m = 0.0f64;
        for i in 0..self.n {
            let (c, v) = self.row(i);
            for (&j, &a) in c.iter().zip(v) {
                m = m.max((a - self.get(j as usize, i)).abs());
            }
        }
        m
    }

    /// Whether `|A_ij − A_ji| ≤ tol` for every stored entry (see
    /// [`max_asymmetry`](Self::max_asymmetry)).
    pub fn is_symmetric(&self, tol: f64) -> bool {
        self.max_asymmetry() <= tol
    }

    /// Sum of all entries.
    pub fn sum(&self) -> f64 {
        self.val.iter().sum()
    }

    /// Sum of the absolute values of all entries.
    pub fn abs_sum(&self) -> f64 {
        self.val.iter().map(|v| v.abs()).sum()
    }

    /// The stored entries as `(row, column, value)`, row by row, columns ascending.
    pub fn to_triplets(&self) -> Vec<(u32, u32, f64)> {
        let mut t = Vec::with_capacity(self.nnz());
        for i in 0..self.n {
            let (c, v) = self.row(i);
            t.extend(c.iter().zip(v).map(|(&j, &a)| (i as u32, j, a)));
        }
        t
    }

    /// `A + s B` for matrices of the same size, on the union of their patterns (entries
    /// stored in either are stored in the result, also where the sum is zero), e.g. the heat
    /// operator `M + t L` or the shifted `L − σ M`.
    ///
    /// # Panics
    /// If the sizes differ (a caller bug).
    pub fn add_scaled(&self, s: f64, other: &SparseMatrix) -> SparseMatrix {
        assert_eq!(self.n, other.n, "matrix sizes differ");
        let mut row_ptr = Vec::with_capacity(self.n + 1);
        let mut col = Vec::with_capacity(self.nnz().max(other.nnz()));
        let mut val = Vec::with_capacity(col.capacity());
        row_ptr.push(0);
        for i in 0..self.n {
            let (ca, va) = self.row(i);
            let (cb, vb) = other.row(i);
            let (mut a, mut b) = (0, 0);
            // Two-way merge of ascending column lists.
            while a < ca.len() || b < cb.len() {
                let ja = ca.get(a).copied().unwrap_or(u32::MAX);
                let jb = cb.get(b).copied().unwrap_or(u32::MAX);
                let j = ja.min(jb);
                let mut v = 0.0;
                if ja == j {
                    v += va[a];
                    a += 1;
                }
                if jb == j {
                    v += s * vb[b];
                    b += 1;
                }
                col.push(j);
                val.push(v);
            }
            row_ptr.push(col.len());
        }
        Self::from_parts_unchecked(self.n, row_ptr, col, val)
    }

    /// The three CSR arrays `(row_ptr, col, val)`, e.g. to hand to a sparse backend.
    pub fn into_csr(self) -> (Vec<usize>, Vec<u32>, Vec<f64>) {
        (self.row_ptr, self.col, self.val)
    }

    /// This matrix with the rows and columns of the `fixed` vertices replaced by those of
    /// the identity (their equations become `x_v = b_v`, decoupled from the rest; a
    /// symmetric matrix stays symmetric). A fixed row holds only its diagonal 1; free rows
    /// keep their pattern, with zeros in the fixed columns.
    pub(crate) fn with_identity_rows(&self, fixed: &[bool]) -> SparseMatrix {
        let n = self.n;
        let mut row_ptr = Vec::with_capacity(n + 1);
        let mut col = Vec::with_capacity(self.nnz() + 1);
        let mut val = Vec::with_capacity(self.nnz() + 1);
        row_ptr.push(0);
        for i in 0..n {
            let (c, v) = self.row(i);
            if fixed[i] {
                col.push(i as u32);
                val.push(1.0);
            } else {
                for (&j, &x) in c.iter().zip(v) {
                    col.push(j);
                    val.push(if fixed[j as usize] { 0.0 } else { x });
                }
            }
            row_ptr.push(col.len());
        }
        Self::from_parts_unchecked(n, row_ptr, col, val)
    }

    /// `self · diag(d) · other`, each entry summed in ascending inner index as `d_k (a_ik
    /// b_kj)`, so that `L D L` of a symmetric `L` is exactly symmetric. Gustavson's row by
    /// row product with a dense accumulator; the pattern is the two-step neighbourhood.
    pub(crate) fn scaled_product(&self, d: &[f64], other: &SparseMatrix) -> SparseMatrix {
        let n = self.n;
        let mut acc = vec![0.0; n];
        let mut seen = vec![u32::MAX; n];
        let mut cols: Vec<u32> = Vec::new();
        let mut row_ptr = Vec::with_capacity(n + 1);
        let (mut col, mut val) = (Vec::new(), Vec::new());
        row_ptr.push(0);
        for i in 0..n {
            cols.clear();
            let (ci, vi) = self.row(i);
            for (&k, &a) in ci.iter().zip(vi) {
                let (ck, vk) = other.row(k as usize);
                for (&j, &b) in ck.iter().zip(vk) {
                    if seen[j as usize] != i as u32 {
                        seen[j as usize] = i as u32;
                        acc[j as usize] = 0.0;
                        cols.push(j);
                    }
                    acc[j as usize] += d[k as usize] * (a * b);
                }
            }
            cols.sort_unstable();
            for &j in &cols {
                col.push(j);
                val.push(acc[j as usize]);
            }
            row_ptr.push(col.len());
        }
        Self::from_parts_unchecked(n, row_ptr, col, val)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identity_rows_decouple_fixed_vertices() {
        let a = SparseMatrix::from_csr(
            2,
            vec![0, 2, 4],
            vec![0, 1, 0, 1],
            vec![1.0, -1.0, -1.0, 1.0],
        )
        .unwrap();
        let b = a.with_identity_rows(&[true, false]);
        assert_eq!(b.to_triplets(), [(0, 0, 1.0), (1, 0, 0.0), (1, 1, 1.0)]);
    }

    #[test]
    fn scaled_product_of_a_path_laplacian() {
        // L = [[1, -1, 0], [-1, 2, -1], [0, -1, 1]], D = diag(1, 2, 4):
        // L D L = [[3, -5, 2], [-5, 13, -8], [2, -8, 6]].
        let l = SparseMatrix::from_csr(
            3,
            vec![0, 2, 5, 7],
            vec![0, 1, 0, 1, 2, 1, 2],
            vec![1.0, -1.0, -1.0, 2.0, -1.0, -1.0, 1.0],
        )
        .unwrap();
        let q = l.scaled_product(&[1.0, 2.0, 4.0], &l);
        let want = [[3.0, -5.0, 2.0], [-5.0, 13.0, -8.0], [2.0, -8.0, 6.0]];
        for (i, row) in want.iter().enumerate() {
            for (j, &w) in row.iter().enumerate() {
                assert_eq!(q.get(i, j), w, "({i}, {j})");
            }
        }
        assert_eq!(q.nnz(), 9);
        assert_eq!(q.max_asymmetry(), 0.0);
    }

    #[test]
    fn checked_construction_and_products() {
        // [[2, -1, 0], [-1, 2, -1], [0, -1, 2]]
        let a = SparseMatrix::from_csr(
            3,
            vec![0, 2, 5, 7],
            vec![0, 1, 0, 1, 2, 1, 2],
            vec![2.0, -1.0, -1.0, 2.0, -1.0, -1.0, 2.0],
        )
        .unwrap();
        assert_eq!(a.matvec(&[1.0, 2.0, 3.0]), vec![0.0, 0.0, 4.0]);
        assert_eq!(a.get(0, 2), 0.0);
        assert_eq!(a.get(2, 1), -1.0);
        assert_eq!(a.diagonal(), vec![2.0; 3]);
        assert_eq!(a.max_asymmetry(), 0.0);
        assert_eq!(a.quadratic_form(&[1.0, 1.0, 1.0]), 2.0);
        assert_eq!(a.to_triplets()[1], (0, 1, -1.0));
        let m3 = a.matvec3(&[[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 1.0]]);
        assert_eq!(m3[2], [4.0, 0.0, 2.0]);
        assert_eq!(
            SparseMatrix::from_csr(2, vec![0, 2, 2], vec![1, 0], vec![1.0, 1.0]),
            Err(CsrError::Columns { row: 0 })
        );
        assert_eq!(
            SparseMatrix::from_csr(2, vec![0, 1], vec![0], vec![1.0]),
            Err(CsrError::RowPointers { row: 0 })
        );
        let b = SparseMatrix::from_csr(2, vec![0, 1, 2], vec![1, 0], vec![1.0, 3.0]).unwrap();
        assert_eq!(b.max_asymmetry(), 2.0);
        assert!(!b.is_symmetric(1.0));
    }

    #[test]
    fn add_scaled_merges_patterns() {
        let a =
            SparseMatrix::from_csr(2, vec![0, 1, 3], vec![1, 0, 1], vec![1.0, 2.0, 3.0]).unwrap();
        let d = SparseMatrix::from_diagonal(&[10.0, 20.0]);
        let c = a.add_scaled(0.5, &d);
        assert_eq!(
            c.to_triplets(),
            vec![(0, 0, 5.0), (0, 1, 1.0), (1, 0, 2.0), (1, 1, 13.0)]
        );
        assert_eq!(d.add_scaled(-1.0, &d).nnz(), 2);
    }
}
