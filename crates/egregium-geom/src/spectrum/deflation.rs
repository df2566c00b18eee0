//! Missed copies of multiple eigenvalues, found by deflation.
//!
//! Block-1 Lanczos from one start vector finds, in exact arithmetic, a single vector of each
//! eigenspace: the other copies of an exact multiplicity are orthogonal to the whole Krylov
//! space. A further Lanczos run whose start and basis are kept M-orthogonal to every pair
//! found so far converges the largest `θ` of the deflated operator, i.e. the smallest
//! eigenvalue not yet found. If it lies below the current k-th, it is a missed copy: it is
//! added, the largest dropped, and the check repeated; one that is not below ends it. Each
//! check converges only a few extreme pairs with the main run's basis size for them (29
//! vectors for one; 13 or 7 took as many instructions on fertility.off, by restarting).

use super::lanczos::{self, Plan};
use crate::Error;
use crate::factor::Cholesky;
use crate::sparse::SparseMatrix;

/// Pairs of one component: `(x, M x)` and their Rayleigh quotients `λ`, in any order.
pub(crate) struct Found {
    pub pairs: Vec<(Vec<f64>, Vec<f64>)>,
    pub lambda: Vec<f64>,
}

/// Adds the missed copies to `found` (the `k` pairs of the main run on the component
/// `(l, m)` with `factor` of `L − σM`) and returns the k smallest with the restarts done.
///
/// A candidate counts as missed when its `θ = 1/(λ − σ)` exceeds the k-th one's by more
/// than the relative `tolerance`: the solver's `θ` are that accurate, so a candidate
/// within it is another copy of the k-th eigenvalue itself, an equally valid k-th pair.
/// Every pair found stays deflated, dropped ones too (their `λ` are not below the k-th,
/// so the complement of all of them holds every eigenvalue that could still be missed).
pub(crate) fn add_missed(
    l: &SparseMatrix,
    m: &SparseMatrix,
    factor: &Cholesky,
    sigma: f64,
    mut found: Found,
    plan: &Plan,
) -> Result<(Found, usize), Error> {
    let k = plan.k;
    let mut kept: Vec<usize> = (0..found.pairs.len()).collect();
    let mut restarts = 0;
    // After a check that found copies, the next converges one pair more than it added:
    // a symmetric mesh misses copies of several eigenvalues at once.
    let mut width = 1;
    // Each check but the last adds at least one of the k wanted pairs.
    for round in 0..=k as u64 {
        let check = Plan {
            k: width.min(k),
            block: 1,
            seed: plan.seed ^ (round + 1).wrapping_mul(0xD1B5_4A32_D192_ED03),
            ..*plan
        };
        let ritz = lanczos::largest(m, factor, &found.pairs, &check)?;
        restarts += ritz.restarts;
        let mut added = 0;
        for x in ritz.vectors {
            let lambda = l.quadratic_form(&x) / m.quadratic_form(&x);
            let (worst, kth) = largest_kept(&found.lambda, &kept);
            if lambda - sigma >= (kth - sigma) / (1.0 + plan.tolerance) {
                break;
            }
            kept.swap_remove(worst);
            kept.push(found.pairs.len());
            let mx = m.matvec(&x);
            found.pairs.push((x, mx));
            found.lambda.push(lambda);
            added += 1;
        }
        if added == 0 {
            let pairs = kept.iter().map(|&i| found.pairs[i].clone()).collect();
            let lambda = kept.iter().map(|&i| found.lambda[i]).collect();
            return Ok((Found { pairs, lambda }, restarts));
        }
        width = added + 1;
    }
    Err(Error::NotConverged {
        wanted: k,
        restarts,
    })
}

/// The position in `kept` of the largest `λ`, and that `λ`.
fn largest_kept(lambda: &[f64], kept: &[usize]) -> (usize, f64) {
    kept.iter()
        .enumerate()
        .map(|(p, &i)| (p, lambda[i]))
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a })
}
