//! A static k-d tree over 3-D points: nearest, k nearest, radius neighbours, batches.
//!
//! Layout: the points are copied in tree order, so that every subtree is one contiguous
//! range whose median slot `lo + len/2` is the splitting node, and ranges of at most
//! [`LEAF`] points are scanned linearly (Bentley 1975, with the implicit layout of
//! "balanced" trees). Three flat arrays (points, their input indices, split axes); no
//! pointers. The median split halves every range, so the depth is ⌈log₂ n⌉ whatever the
//! input (all points equal, collinear, duplicated), and the recursion of build and query is
//! at most that deep.
//!
//! Exactness: distances are [`distance_squared`] of the input coordinates, and the search
//! prunes a subtree only when a lower bound *computed in the same floating-point order*
//! exceeds the current k-th distance (rounding is monotone, so the computed bound never
//! exceeds a computed distance inside). Results are therefore those of a brute-force scan
//! under the same order: by squared distance, then by input index.

use crate::distance_squared;
use crate::error::{Error, Result, check_count, check_finite};

/// Ranges this small are leaves, scanned linearly.
pub const LEAF: usize = 8;

/// One neighbour of a query: the point's index in the slice the tree was built from and its
/// squared distance to the query ([`distance_squared`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neighbour {
    /// Index into the points given to [`KdTree::new`].
    pub index: u32,
    /// Squared Euclidean distance to the query.
    pub distance_squared: f64,
}

impl Neighbour {
    /// The Euclidean distance.
    pub fn distance(&self) -> f64 {
        self.distance_squared.sqrt()
    }

    /// The order of results: by squared distance, then by index.
    #[inline]
    fn before(d: f64, i: u32, e: f64, j: u32) -> bool {
        d < e || (d == e && i < j)
    }
}

/// The k-nearest neighbours of many queries, row-major like scipy's `cKDTree.query`:
/// row `q` holds `k` neighbours of query `q`, sorted by distance then index.
#[derive(Clone, Debug, PartialEq)]
pub struct KnnBatch {
    /// Neighbours per row: `min(k, n_points)`.
    pub k: usize,
    /// Point indices, `k` per query.
    pub indices: Vec<u32>,
    /// Squared distances, `k` per query, aligned with `indices`.
    pub distances_squared: Vec<f64>,
}

impl KnnBatch {
    /// Row `q`: the indices and squared distances of query `q`'s neighbours.
    ///
    /// # Panics
    /// If `q` is not a query of the batch.
    pub fn row(&self, q: usize) -> (&[u32], &[f64]) {
        let r = q * self.k..(q + 1) * self.k;
        (&self.indices[r.clone()], &self.distances_squared[r])
    }
}

/// A k-d tree over a fixed set of points.
///
/// ```
/// use egregium_spatial::KdTree;
///
/// let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [1.0, 0.0, 0.0]];
/// let tree = KdTree::new(&points)?;
/// let n = tree.nearest([0.9, 0.1, 0.0]).unwrap();
/// assert_eq!(n.index, 1); // a tie with point 3: the lower index
/// let k = tree.k_nearest([0.0, 0.0, 0.0], 3);
/// assert_eq!(k.iter().map(|n| n.index).collect::<Vec<_>>(), [0, 1, 3]);
/// let mut near = tree.within_radius([0.0; 3], 1.0);
/// near.sort_by_key(|n| n.index);
/// assert_eq!(near.len(), 3); // distance ≤ 1 counts
/// # Ok::<(), egregium_spatial::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct KdTree {
    /// The points in tree order.
    points: Vec<[f64; 3]>,
    /// Input index of each slot.
    index: Vec<u32>,
    /// Split axis of each internal node's median slot (0 elsewhere).
    axis: Vec<u8>,
}

impl KdTree {
    /// Builds the tree over `points` in O(n log n) time (a `select_nth_unstable` median split
    /// per level, on the axis of the range's largest extent) and O(n) memory (a copy of the
    /// points in tree order, 4 + 1 bytes of index and axis each). The caller's slice is not
    /// reordered; results name its indices.
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming the first point with a NaN or infinite coordinate;
    /// [`Error::TooLarge`] beyond `u32::MAX` points.
    pub fn new(points: &[[f64; 3]]) -> Result<Self> {
        check_count("points", points.len())?;
        check_finite("point", points)?;
        let mut work: Vec<([f64; 3], u32)> = points
            .iter()
            .enumerate()
            .map(|(i, &p)| (p, i as u32))
            .collect();
        let mut axis = vec![0u8; points.len()];
        build(&mut work, &mut axis);
        Ok(Self {
            points: work.iter().map(|w| w.0).collect(),
            index: work.iter().map(|w| w.1).collect(),
            axis,
        })
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the tree holds no point.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The nearest point to `q`: the least squared distance, ties to the lowest index.
    /// `None` for an empty tree or a query with a NaN or infinite coordinate.
    /// O(log n) expected for well-spread points, O(n) at worst.
    pub fn nearest(&self, q: [f64; 3]) -> Option<Neighbour> {
        self.k_nearest(q, 1).pop()
    }

    /// [`nearest`](Self::nearest) among the points at distance at most `r` (squared
    /// distance ≤ `r · r`): `None` when there is none, for a negative or NaN `r` or a
    /// non-finite query. The bound prunes the search, so queries far from every point are
    /// cheap (a narrow band, a matching radius).
    pub fn nearest_within(&self, q: [f64; 3], r: f64) -> Option<Neighbour> {
        if r.is_nan() || r < 0.0 || self.is_empty() || !q.iter().all(|c| c.is_finite()) {
            return None;
        }
        let mut c = Bounded {
            r2: r * r,
            best: None,
        };
        self.search(q, 0, self.len(), [0.0; 3], &mut c);
        c.best
    }

    /// The `min(k, n)` nearest points to `q`, sorted by squared distance and then by index
    /// (deterministic, and equal to a brute-force scan sorted the same way). Empty for
    /// `k = 0` or a non-finite query. O(k log n) expected; O(n log k) at worst.
    pub fn k_nearest(&self, q: [f64; 3], k: usize) -> Vec<Neighbour> {
        let mut out = Vec::new();
        self.k_nearest_into(q, k, &mut out);
        out
    }

    /// [`k_nearest`](Self::k_nearest) into a vector the caller reuses (cleared first).
    pub fn k_nearest_into(&self, q: [f64; 3], k: usize, out: &mut Vec<Neighbour>) {
        out.clear();
        let k = k.min(self.len());
        if k == 0 || !q.iter().all(|c| c.is_finite()) {
            return;
        }
        if k == self.len() {
            out.extend(
                self.points
                    .iter()
                    .zip(&self.index)
                    .map(|(&p, &i)| Neighbour {
                        index: i,
                        distance_squared: distance_squared(p, q),
                    }),
            );
            sort(out);
            return;
        }
        if k <= 48 {
            let mut best = Sorted { k, items: out };
            self.search(q, 0, self.len(), [0.0; 3], &mut best);
        } else {
            let mut heap = Heap {
                k,
                items: std::collections::BinaryHeap::with_capacity(k),
            };
            self.search(q, 0, self.len(), [0.0; 3], &mut heap);
            out.extend(heap.items.into_iter().map(|c| Neighbour {
                index: c.1,
                distance_squared: c.0,
            }));
            sort(out);
        }
    }

    /// Every point at distance at most `r` from `q` (squared distance ≤ `r · r`), in tree
    /// order (deterministic, not sorted). Empty for a negative or NaN `r` or a non-finite
    /// query; `r = ∞` gives all points. O(log n + m) expected for m results.
    pub fn within_radius(&self, q: [f64; 3], r: f64) -> Vec<Neighbour> {
        let mut out = Vec::new();
        self.within_radius_into(q, r, &mut out);
        out
    }

    /// [`within_radius`](Self::within_radius) sorted by squared distance, then index.
    pub fn within_radius_sorted(&self, q: [f64; 3], r: f64) -> Vec<Neighbour> {
        let mut out = self.within_radius(q, r);
        sort(&mut out);
        out
    }

    /// [`within_radius`](Self::within_radius) into a vector the caller reuses (cleared
    /// first).
    pub fn within_radius_into(&self, q: [f64; 3], r: f64, out: &mut Vec<Neighbour>) {
        out.clear();
        if (r.is_nan() || r < 0.0) || self.is_empty() || !q.iter().all(|c| c.is_finite()) {
            return;
        }
        let mut c = Radius {
            r2: r * r,
            items: out,
        };
        self.search(q, 0, self.len(), [0.0; 3], &mut c);
    }

    /// The `k` nearest neighbours of every query, row-major ([`KnnBatch`]): the form of
    /// scipy's `cKDTree.query(queries, k)`. O(m · k log n) expected for m queries; memory
    /// `12 · m · min(k, n)` bytes.
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming the first query with a NaN or infinite coordinate;
    /// [`Error::TooLarge`] when `m · min(k, n)` does not fit in memory's index range.
    pub fn k_nearest_batch(&self, queries: &[[f64; 3]], k: usize) -> Result<KnnBatch> {
        check_finite("query", queries)?;
        let k = k.min(self.len());
        let total = queries.len().checked_mul(k).ok_or(Error::TooLarge {
            what: "neighbours (queries × k)",
            count: usize::MAX,
        })?;
        // Reserve at most 16 Mi rows up front: a batch asking for more grows as it is
        // answered instead of claiming it all before the first query.
        let reserve = total.min(1 << 24);
        let mut indices = Vec::with_capacity(reserve);
        let mut distances_squared = Vec::with_capacity(reserve);
        let mut row = Vec::with_capacity(k);
        for &q in queries {
            self.k_nearest_into(q, k, &mut row);
            indices.extend(row.iter().map(|n| n.index));
            distances_squared.extend(row.iter().map(|n| n.distance_squared));
        }
        Ok(KnnBatch {
            k,
            indices,
            distances_squared,
        })
    }

    /// The search over the slots `lo..hi`; `off` holds, per axis, the distance from `q` to
    /// the slab the range lies in (0 where `q` is inside), so that `off · off` summed as
    /// [`distance_squared`] sums is a lower bound of every computed distance in the range
    /// (Arya & Mount 1993).
    fn search<C: Collector>(&self, q: [f64; 3], lo: usize, hi: usize, off: [f64; 3], c: &mut C) {
        if hi - lo <= LEAF {
            for s in lo..hi {
                c.offer(distance_squared(self.points[s], q), self.index[s]);
            }
            return;
        }
        let mid = lo + (hi - lo) / 2;
        let p = self.points[mid];
        c.offer(distance_squared(p, q), self.index[mid]);
        let a = self.axis[mid] as usize;
        let diff = q[a] - p[a];
        let (near, far) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.search(q, near.0, near.1, off, c);
        let mut far_off = off;
        far_off[a] = diff.abs().max(off[a]);
        let bound = far_off[0] * far_off[0] + far_off[1] * far_off[1] + far_off[2] * far_off[2];
        if bound <= c.worst() {
            self.search(q, far.0, far.1, far_off, c);
        }
    }
}

/// Sorts neighbours by squared distance, then index.
fn sort(v: &mut [Neighbour]) {
    v.sort_unstable_by(|a, b| {
        a.distance_squared
            .total_cmp(&b.distance_squared)
            .then(a.index.cmp(&b.index))
    });
}

/// Arranges `work` into tree order, splitting on the axis of largest extent; ties in the
/// coordinate are broken by input index, so the tree depends on the point set alone.
fn build(work: &mut [([f64; 3], u32)], axis: &mut [u8]) {
    let n = work.len();
    if n <= LEAF {
        return;
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (p, _) in work.iter() {
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let mut a = 0;
    for d in 1..3 {
        if hi[d] - lo[d] > hi[a] - lo[a] {
            a = d;
        }
    }
    let mid = n / 2;
    work.select_nth_unstable_by(mid, |x, y| x.0[a].total_cmp(&y.0[a]).then(x.1.cmp(&y.1)));
    axis[mid] = a as u8;
    let (left, rest) = work.split_at_mut(mid);
    let (laxis, raxis) = axis.split_at_mut(mid);
    build(left, laxis);
    build(&mut rest[1..], &mut raxis[1..]);
}

/// What a search collects.
trait Collector {
    /// The squared distance beyond which nothing more is wanted (`∞` until full).
    fn worst(&self) -> f64;
    /// A candidate.
    fn offer(&mut self, d: f64, i: u32);
}

/// The k best so far, sorted ascending (insertion; small k).
struct Sorted<'a> {
    k: usize,
    items: &'a mut Vec<Neighbour>,
}

impl Collector for Sorted<'_> {
    #[inline]
    fn worst(&self) -> f64 {
        if self.items.len() < self.k {
            f64::INFINITY
        } else {
            self.items[self.k - 1].distance_squared
        }
    }

    #[inline]
    fn offer(&mut self, d: f64, i: u32) {
        let n = self.items.len();
        if n == self.k {
            let w = self.items[n - 1];
            if !Neighbour::before(d, i, w.distance_squared, w.index) {
                return;
            }
            self.items.pop();
        }
        let mut at = self.items.len();
        while at > 0 {
            let x = self.items[at - 1];
            if !Neighbour::before(d, i, x.distance_squared, x.index) {
                break;
            }
            at -= 1;
        }
        self.items.insert(
            at,
            Neighbour {
                index: i,
                distance_squared: d,
            },
        );
    }
}

/// A candidate ordered by (squared distance, index), for the max-heap of large k.
#[derive(Clone, Copy, PartialEq)]
struct Cand(f64, u32);

impl Eq for Cand {}

impl PartialOrd for Cand {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Cand {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0).then(self.1.cmp(&other.1))
    }
}

/// The k best so far in a max-heap (large k).
struct Heap {
    k: usize,
    items: std::collections::BinaryHeap<Cand>,
}

impl Collector for Heap {
    #[inline]
    fn worst(&self) -> f64 {
        if self.items.len() < self.k {
            f64::INFINITY
        } else {
            self.items.peek().map_or(f64::INFINITY, |c| c.0)
        }
    }

    #[inline]
    fn offer(&mut self, d: f64, i: u32) {
        if self.items.len() < self.k {
            self.items.push(Cand(d, i));
        } else if let Some(mut top) = self.items.peek_mut()
            && Neighbour::before(d, i, top.0, top.1)
        {
            *top = Cand(d, i);
        }
    }
}

/// The nearest within a squared radius.
struct Bounded {
    r2: f64,
    best: Option<Neighbour>,
}

impl Collector for Bounded {
    #[inline]
    fn worst(&self) -> f64 {
        self.best.map_or(self.r2, |b| b.distance_squared)
    }

    #[inline]
    fn offer(&mut self, d: f64, i: u32) {
        let better = match self.best {
            None => d <= self.r2,
            Some(b) => Neighbour::before(d, i, b.distance_squared, b.index),
        };
        if better {
            self.best = Some(Neighbour {
                index: i,
                distance_squared: d,
            });
        }
    }
}

/// Everything within a squared radius.
struct Radius<'a> {
    r2: f64,
    items: &'a mut Vec<Neighbour>,
}

impl Collector for Radius<'_> {
    #[inline]
    fn worst(&self) -> f64 {
        self.r2
    }

    #[inline]
    fn offer(&mut self, d: f64, i: u32) {
        if d <= self.r2 {
            self.items.push(Neighbour {
                index: i,
                distance_squared: d,
            });
        }
    }
}
