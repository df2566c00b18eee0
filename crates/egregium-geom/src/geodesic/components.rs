//! Connected components of a sparse symmetric matrix's graph.

use crate::sparse::SparseMatrix;

/// The component of every vertex in the graph whose edges are the nonzero off-diagonal
/// entries of `a` (a Laplacian's kernel is spanned by the indicator vectors of these
/// components), numbered `0..k` in order of their smallest vertex; and `k`.
pub(crate) fn matrix_components(a: &SparseMatrix) -> (Vec<u32>, usize) {
    let n = a.n();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            // Path halving keeps the trees shallow without recursion.
            let p = parent[parent[x as usize] as usize];
            parent[x as usize] = p;
            x = p;
        }
        x
    }
    for i in 0..n {
        let (cols, vals) = a.row(i);
        for (&j, &v) in cols.iter().zip(vals) {
            if j as usize > i && v != 0.0 {
                let (ri, rj) = (find(&mut parent, i as u32), find(&mut parent, j));
                if ri != rj {
                    // The smaller root wins, so every root is its component's smallest vertex.
                    let (lo, hi) = (ri.min(rj), ri.max(rj));
                    parent[hi as usize] = lo;
                }
            }
        }
    }
    let mut label = vec![u32::MAX; n];
    let mut k = 0u32;
    for i in 0..n {
        let r = find(&mut parent, i as u32) as usize;
        if label[r] == u32::MAX {
            label[r] = k;
            k += 1;
        }
        label[i] = label[r];
    }
    (label, k as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_of_a_path_and_a_singleton() {
        // 0–2 joined, 1 alone (explicit zero entry to 0 does not join), 3–4 joined.
        let t = [
            (0, 0, 1.0),
            (0, 1, 0.0),
            (0, 2, -1.0),
            (1, 0, 0.0),
            (2, 0, -1.0),
            (3, 4, -2.0),
            (4, 3, -2.0),
        ];
        let mut rp = vec![0usize];
        let (mut c, mut v) = (vec![], vec![]);
        for i in 0..5u32 {
            for &(r, j, x) in &t {
                if r == i {
                    c.push(j);
                    v.push(x);
                }
            }
            rp.push(c.len());
        }
        let a = SparseMatrix::from_csr(5, rp, c, v).unwrap();
        assert_eq!(matrix_components(&a), (vec![0, 1, 0, 2, 2], 3));
    }
}
