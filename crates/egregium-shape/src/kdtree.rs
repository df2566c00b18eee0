//! A static kd-tree over 3-D points for nearest-neighbour queries (the symmetry measure's
//! reflected-sample look-ups).
//!
//! Implicit layout: the points are reordered so that every subtree is a contiguous range
//! whose median (`lo + len/2`) is the splitting node; ranges of at most [`LEAF`] points
//! are scanned linearly. No pointers, two flat arrays, built by `select_nth_unstable`
//! (deterministic for a given input) in `O(n log n)`.

use crate::linalg::sub;

/// Ranges this small are leaves.
const LEAF: usize = 8;

/// The tree: points in tree order, with their original indices and per-node split axes.
#[derive(Clone, Debug)]
pub(crate) struct KdTree {
    points: Vec<[f64; 3]>,
    original: Vec<u32>,
    axis: Vec<u8>,
}

impl KdTree {
    /// Builds the tree over `points` (at most `u32::MAX` of them; finite coordinates).
    pub(crate) fn new(points: &[[f64; 3]]) -> Self {
        let mut order: Vec<u32> = (0..points.len() as u32).collect();
        let mut axis = vec![0u8; points.len()];
        build(points, &mut order, &mut axis, 0);
        Self {
            points: order.iter().map(|&i| points[i as usize]).collect(),
            original: order,
            axis,
        }
    }

    /// The index (into the slice given to [`KdTree::new`]) of the point nearest to `q`
    /// among those at squared distance below `r2`, and its squared distance; ties go to
    /// whichever the search meets first (deterministic). `None` when there is none. The
    /// bound prunes the search, which makes queries far from every point cheap.
    pub(crate) fn nearest_within(&self, q: [f64; 3], r2: f64) -> Option<(usize, f64)> {
        let mut best = (usize::MAX, r2);
        self.search(q, 0, self.points.len(), &mut best);
        (best.0 != usize::MAX).then(|| (self.original[best.0] as usize, best.1))
    }

    fn search(&self, q: [f64; 3], lo: usize, hi: usize, best: &mut (usize, f64)) {
        if hi - lo <= LEAF {
            for i in lo..hi {
                let d = dist2(self.points[i], q);
                if d < best.1 {
                    *best = (i, d);
                }
            }
            return;
        }
        let mid = lo + (hi - lo) / 2;
        let a = self.axis[mid] as usize;
        let d = dist2(self.points[mid], q);
        if d < best.1 {
            *best = (mid, d);
        }
        let diff = q[a] - self.points[mid][a];
        let (near, far) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.search(q, near.0, near.1, best);
        if diff * diff < best.1 {
            self.search(q, far.0, far.1, best);
        }
    }
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = sub(a, b);
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
}

/// Arranges `order` (a range starting at `offset` in the whole) into tree order, splitting
/// on the axis of largest extent; ties in a coordinate are broken by index.
fn build(points: &[[f64; 3]], order: &mut [u32], axis: &mut [u8], offset: usize) {
    let n = order.len();
    if n <= LEAF {
        return;
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for &i in order.iter() {
        let p = points[i as usize];
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let a = (0..3)
        .max_by(|&i, &j| (hi[i] - lo[i]).total_cmp(&(hi[j] - lo[j])))
        .unwrap_or(0);
    let mid = n / 2;
    order.select_nth_unstable_by(mid, |&i, &j| {
        points[i as usize][a]
            .total_cmp(&points[j as usize][a])
            .then(i.cmp(&j))
    });
    axis[offset + mid] = a as u8;
    let (left, rest) = order.split_at_mut(mid);
    build(points, left, axis, offset);
    build(points, &mut rest[1..], axis, offset + mid + 1);
}

#[cfg(test)]
mod tests {
    use super::*;
    use egregium_core::rng::SplitMix64;

    #[test]
    fn nearest_matches_brute_force() {
        let mut rng = SplitMix64::new(7);
        let mut pts: Vec<[f64; 3]> = (0..2000)
            .map(|_| [rng.uniform(), rng.uniform(), 0.1 * rng.uniform()])
            .collect();
        // duplicates and a coordinate tie plane must not break the search
        pts.extend_from_slice(&[[0.5, 0.5, 0.05]; 20]);
        let tree = KdTree::new(&pts);
        for _ in 0..500 {
            let q = [
                1.4 * rng.uniform() - 0.2,
                1.4 * rng.uniform() - 0.2,
                rng.uniform() - 0.5,
            ];
            let (i, d) = tree.nearest_within(q, f64::INFINITY).unwrap();
            let best = pts
                .iter()
                .map(|p| dist2(*p, q))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(d, best);
            assert_eq!(dist2(pts[i], q), best);
        }
        assert!(
            KdTree::new(&[])
                .nearest_within([0.0; 3], f64::INFINITY)
                .is_none()
        );
        // bounded: only points strictly closer than the bound
        let q = [0.5, 0.5, 1.0];
        let (_, d) = tree.nearest_within(q, f64::INFINITY).unwrap();
        assert_eq!(tree.nearest_within(q, d * 1.0001).map(|r| r.1), Some(d));
        assert!(tree.nearest_within(q, d).is_none());
    }
}
