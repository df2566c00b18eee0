//! A bounding-volume hierarchy over primitives given by their boxes, and the triangle-mesh
//! index built on it.
//!
//! Build: binned surface-area heuristic (Wald 2007, "On fast construction of SAH-based
//! bounding volume hierarchies": [`BINS`] bins on each axis of the centroids' box, all
//! three axes binned in one pass over the primitives, the split of least
//! `N_left·A_left + N_right·A_right` against the cost of a leaf), leaves of at most
//! [`MAX_LEAF`] primitives unless they cannot be told apart (equal centroids: then halves).
//! Beyond depth [`MAX_DEPTH`] every split is an object median, so the depth is at most
//! `MAX_DEPTH + 32` whatever the input and the queries' fixed stacks cannot overflow.
//! O(n log n) time, iterative (no recursion).
//!
//! Layout: the binary tree is collapsed into 4-wide nodes of 128 bytes (two cache
//! lines), each holding the boxes of up to four children side by side, so that one fetch
//! tests four boxes in a loop the compiler vectorizes and a query descends half the levels
//! of the binary tree. The boxes are stored in `f32` rounded *outwards* (every `f64` point
//! of the child's box stays inside) and tested in `f64`, so pruning stays conservative and
//! results exact. Nodes are in depth-first order; the primitives' ids are permuted into
//! leaf order, and [`TriangleBvh`] copies the triangles' corners into that order too, so a
//! leaf's triangles are contiguous in memory.

use crate::aabb::Aabb;
use crate::error::{Error, Result, check_count};
use crate::ray::Ray;
use crate::triangle::{closest_point_on_triangle, ray_triangle};

/// Bins per axis of the SAH build.
pub const BINS: usize = 16;
/// Most primitives a leaf holds when they can be separated.
pub const MAX_LEAF: usize = 4;
/// Ranges above this many primitives are binned along their longest centroid axis only.
const LONGEST_AXIS_ONLY: usize = 1 << 12;
/// Depth beyond which the build splits at the object median.
pub const MAX_DEPTH: usize = 64;
/// The relative slack after `t_max` within which the ray traversal still enters boxes.
const RAY_SLACK: f64 = 1e-9;
/// The traversal stack: a packed node defers at most three children, and no tree the
/// build makes is deeper than `MAX_DEPTH + 32` levels.
pub(crate) const STACK: usize = 3 * (MAX_DEPTH + 33) + 1;

/// A node of the binary tree the build makes: a leaf when `count > 0` (slots
/// `first..first + count`), else internal with its left child next in the array and its
/// right child at `first`.
#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    first: u32,
    count: u32,
}

/// A child of a packed node: a leaf of `count > 0` slots from `link`, or the internal node
/// `link` (`count = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Child {
    pub(crate) link: u32,
    pub(crate) count: u32,
}

/// Lanes of a packed node.
pub(crate) const WIDTH: usize = 4;

/// The `count` of an unused lane of a packed node (lanes are filled from the first).
pub(crate) const UNUSED: u32 = u32::MAX;

/// A packed internal node: the outward-rounded `f32` boxes of up to four children and
/// where they are (the binary tree collapsed two levels at a time, Wald et al. 2008's
/// "getting rid of packets" BVH4). 128 bytes, two adjacent cache lines: a ray or a query
/// tests four boxes per memory fetch, with half the levels of the binary tree.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct Wide {
    /// `min[axis][lane]`: lanes side by side, so the four box tests vectorize.
    min: [[f32; WIDTH]; 3],
    max: [[f32; WIDTH]; 3],
    pub(crate) child: [Child; WIDTH],
}

impl Wide {
    /// The number of used lanes.
    #[inline(always)]
    pub(crate) fn len(&self) -> usize {
        self.child.iter().take_while(|c| c.count != UNUSED).count()
    }

    /// Child `c`'s box in `f64` (exact conversion of the rounded-out `f32` bounds).
    #[inline(always)]
    pub(crate) fn bounds(&self, c: usize) -> Aabb {
        Aabb {
            min: std::array::from_fn(|a| f64::from(self.min[a][c])),
            max: std::array::from_fn(|a| f64::from(self.max[a][c])),
        }
    }

    /// The lanes' [`Aabb::distance_squared`] from `q`, bit for bit (the same operations in
    /// the same order), four at once.
    // lanes indexed side by side in several arrays: the form the compiler vectorizes
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn distances(&self, q: [f64; 3]) -> [f64; WIDTH] {
        let mut d = [[0f64; WIDTH]; 3];
        for a in 0..3 {
            for l in 0..WIDTH {
                let (lo, hi) = (f64::from(self.min[a][l]), f64::from(self.max[a][l]));
                d[a][l] = if q[a] < lo {
                    lo - q[a]
                } else if q[a] > hi {
                    q[a] - hi
                } else {
                    0.0
                };
            }
        }
        std::array::from_fn(|l| d[0][l] * d[0][l] + d[1][l] * d[1][l] + d[2][l] * d[2][l])
    }

    /// The lanes' entry parameters of [`Aabb::ray_interval`], four at once, NaN where the
    /// ray misses the box in `[t_min, t_max]`.
    // lanes indexed side by side in several arrays: the form the compiler vectorizes
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn entries(&self, ray: &Ray, t_min: f64, t_max: f64) -> [f64; WIDTH] {
        let mut t0 = [t_min; WIDTH];
        let mut t1 = [t_max; WIDTH];
        for a in 0..3 {
            let o = ray.origin[a];
            if ray.parallel[a] {
                for l in 0..WIDTH {
                    if o < f64::from(self.min[a][l]) || o > f64::from(self.max[a][l]) {
                        t0[l] = f64::NAN;
                    }
                }
                continue;
            }
            let (enter, exit) = if ray.negative[a] {
                (&self.max[a], &self.min[a])
            } else {
                (&self.min[a], &self.max[a])
            };
            let inv = ray.inv_direction[a];
            for l in 0..WIDTH {
                let near = (f64::from(enter[l]) - o) * inv;
                let far = (f64::from(exit[l]) - o) * inv;
                t0[l] = if near > t0[l] { near } else { t0[l] };
                let far = far + far.abs() * crate::aabb::EXIT_SLACK;
                t1[l] = if far < t1[l] { far } else { t1[l] };
            }
        }
        std::array::from_fn(|l| if t0[l] <= t1[l] { t0[l] } else { f64::NAN })
    }
}

/// `x` rounded to an `f32` not above it.
fn down(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) > x { y.next_down() } else { y }
}

/// `x` rounded to an `f32` not below it.
fn up(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) < x { y.next_up() } else { y }
}

/// A primitive during the build.
#[derive(Clone, Copy)]
struct Item {
    bounds: Aabb,
    id: u32,
}

impl Item {
    #[inline(always)]
    fn center(&self, a: usize) -> f64 {
        0.5 * (self.bounds.min[a] + self.bounds.max[a])
    }
}

/// A bounding-volume hierarchy over primitives known by their boxes: triangles (through
/// [`TriangleBvh`]), segments, polygons, metaball supports, anything with a box.
///
/// ```
/// use egregium_spatial::{Aabb, Bvh};
///
/// // The supports of three metaballs (centre, radius): which can reach a point?
/// let balls = [([0.0, 0.0, 0.0], 1.0), ([3.0, 0.0, 0.0], 1.0), ([0.5, 0.5, 0.0], 0.2)];
/// let boxes: Vec<Aabb> = balls.iter().map(|&(c, r)| Aabb::around(c, r)).collect();
/// let bvh = Bvh::new(&boxes)?;
/// assert_eq!(bvh.overlapping(&Aabb::point([0.6, 0.6, 0.0])), [0, 2]);
/// assert_eq!(bvh.within_distance([2.5, 0.0, 0.0], 0.0), [1]);
/// # Ok::<(), egregium_spatial::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Bvh {
    /// The packed internal nodes, depth-first.
    pub(crate) nodes: Vec<Wide>,
    /// The root: its exact box and where it is (`None` without primitives).
    pub(crate) root: Option<(Aabb, Child)>,
    /// The number of levels.
    depth: usize,
    /// The primitive id of each leaf slot.
    pub(crate) order: Vec<u32>,
    /// The primitive box of each leaf slot.
    boxes: Vec<Aabb>,
}

impl Bvh {
    /// Builds the hierarchy over `boxes` (primitive `i` has box `boxes[i]`). O(n log n).
    ///
    /// # Errors
    /// [`Error::NonFinite`] (`what = "box"`) naming the first box with a NaN or infinite
    /// bound; [`Error::EmptyBox`] for a box with `min > max`; [`Error::TooLarge`] beyond
    /// `u32::MAX` primitives.
    pub fn new(boxes: &[Aabb]) -> Result<Self> {
        check_count("primitives", boxes.len())?;
        for (index, b) in boxes.iter().enumerate() {
            for value in [b.min, b.max] {
                if !value.iter().all(|c| c.is_finite()) {
                    return Err(Error::NonFinite {
                        what: "box",
                        index,
                        value,
                    });
                }
            }
            if b.is_empty() {
                return Err(Error::EmptyBox {
                    index,
                    min: b.min,
                    max: b.max,
                });
            }
        }
        let mut work: Vec<Item> = boxes
            .iter()
            .enumerate()
            .map(|(i, b)| Item {
                bounds: *b,
                id: i as u32,
            })
            .collect();
        let tree = build(&mut work);
        let (nodes, root, depth) = pack(&tree);
        Ok(Self {
            nodes,
            root,
            depth,
            order: work.iter().map(|w| w.id).collect(),
            boxes: work.iter().map(|w| w.bounds).collect(),
        })
    }

    /// The number of primitives.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether there is no primitive.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// The box of all primitives ([`Aabb::EMPTY`] for none).
    pub fn bounds(&self) -> Aabb {
        self.root.map_or(Aabb::EMPTY, |r| r.0)
    }

    /// The number of packed nodes (each holds up to four children's boxes; fewer than n).
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// The number of levels, leaves included (0 for an empty hierarchy, 1 for one leaf).
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Calls `f` with the id of every primitive whose box overlaps `query` (closed boxes:
    /// touching counts), in leaf order. O(log n + m) for m results on well-spread boxes.
    pub fn for_each_overlapping(&self, query: &Aabb, mut f: impl FnMut(u32)) {
        self.visit(
            |b| b.overlaps(query),
            |s| {
                if self.boxes[s].overlaps(query) {
                    f(self.order[s])
                }
            },
        );
    }

    /// The ids of the primitives whose box overlaps `query`, ascending.
    pub fn overlapping(&self, query: &Aabb) -> Vec<u32> {
        let mut out = Vec::new();
        self.for_each_overlapping(query, |i| out.push(i));
        out.sort_unstable();
        out
    }

    /// Calls `f` with the id of every primitive whose box is within distance `r` of
    /// `center` (its box's squared distance ≤ `r · r`), in leaf order: the candidates of a
    /// ball query, to be refined with the primitive's own distance. Nothing for a negative
    /// or NaN `r` or a non-finite centre.
    pub fn for_each_within_distance(&self, center: [f64; 3], r: f64, mut f: impl FnMut(u32)) {
        if (r.is_nan() || r < 0.0) || !center.iter().all(|c| c.is_finite()) {
            return;
        }
        let r2 = r * r;
        self.visit(
            |b| b.distance_squared(center) <= r2,
            |s| {
                if self.boxes[s].distance_squared(center) <= r2 {
                    f(self.order[s])
                }
            },
        );
    }

    /// The ids of the primitives whose box is within distance `r` of `center`, ascending.
    pub fn within_distance(&self, center: [f64; 3], r: f64) -> Vec<u32> {
        let mut out = Vec::new();
        self.for_each_within_distance(center, r, |i| out.push(i));
        out.sort_unstable();
        out
    }

    /// The primitive nearest to `q` under the caller's squared distance `dist2(id)`, and
    /// that distance: the least distance, ties to the lowest id. `dist2` must never be below
    /// the squared distance from `q` to the primitive's box (true of any exact distance to a
    /// primitive inside its box); then the result equals a brute-force scan. `None` when
    /// there are no primitives, `q` is not finite, or every distance is NaN.
    /// O(log n) expected on well-spread primitives.
    pub fn nearest_by(&self, q: [f64; 3], mut dist2: impl FnMut(u32) -> f64) -> Option<(u32, f64)> {
        if !q.iter().all(|c| c.is_finite()) {
            return None;
        }
        let mut best: Option<(u32, f64)> = None;
        self.visit_nearest(q, f64::INFINITY, |s| {
            let id = self.order[s];
            let d = dist2(id);
            if best.is_none_or(|(bi, bd)| d < bd || (d == bd && id < bi)) && !d.is_nan() {
                best = Some((id, d));
            }
            best.map_or(f64::INFINITY, |b| b.1)
        });
        best
    }

    /// The first primitive `ray` meets in `[t_min, t_max]` under the caller's intersection
    /// `hit(id, t_max) -> Option<t>` (which should return only `t` in `[t_min, t_max]`): the
    /// least `t`, ties to the lowest id, with that `t`.
    pub fn first_hit_by(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        mut hit: impl FnMut(u32, f64) -> Option<f64>,
    ) -> Option<(u32, f64)> {
        let mut best: Option<(u32, f64)> = None;
        self.visit_ray(ray, t_min, t_max, |s, tm| {
            let id = self.order[s];
            if let Some(t) = hit(id, tm)
                && best.is_none_or(|(bi, bt)| t < bt || (t == bt && id < bi))
            {
                best = Some((id, t));
            }
            best.map_or(tm, |b| b.1)
        });
        best
    }

    /// Depth-first over the nodes whose box passes `keep`, calling `leaf` on their slots.
    fn visit(&self, keep: impl Fn(&Aabb) -> bool, mut leaf: impl FnMut(usize)) {
        let Some((bounds, root)) = self.root else {
            return;
        };
        if !keep(&bounds) {
            return;
        }
        let mut stack = [0u32; STACK];
        let mut sp = 0;
        let mut pending = Some(root);
        while let Some(c) = pending.take() {
            if c.count > 0 {
                for s in c.link..c.link + c.count {
                    leaf(s as usize);
                }
            } else {
                let w = &self.nodes[c.link as usize];
                for k in 0..w.len() {
                    if keep(&w.bounds(k)) {
                        let ch = w.child[k];
                        if ch.count > 0 {
                            for s in ch.link..ch.link + ch.count {
                                leaf(s as usize);
                            }
                        } else {
                            stack[sp] = ch.link;
                            sp += 1;
                        }
                    }
                }
            }
            if sp > 0 {
                sp -= 1;
                pending = Some(Child {
                    link: stack[sp],
                    count: 0,
                });
            }
        }
    }

    /// Nearest-first over the nodes whose box is within the current bound of `q`: `leaf`
    /// gets each candidate slot and returns the new (non-increasing) squared bound. A node
    /// is pruned only when its box's squared distance is strictly above the bound.
    pub(crate) fn visit_nearest(&self, q: [f64; 3], bound: f64, leaf: impl FnMut(usize) -> f64) {
        let mut leaf = leaf;
        let Some((root, _)) = self.root else { return };
        self.visit_ordered(
            bound,
            Some(root.distance_squared(q)),
            |w, _| w.distances(q),
            |d, bound| d <= bound,
            |s, _| leaf(s),
        );
    }

    /// Front-to-back over the nodes the ray enters in `[t_min, t_max]`: `leaf` gets each
    /// candidate slot and the current `t_max`, and returns the new (non-increasing) `t_max`.
    /// A node is pruned only when the ray enters it after `t_max · (1 + RAY_SLACK)`
    /// (for positive `t_max`).
    pub(crate) fn visit_ray(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        leaf: impl FnMut(usize, f64) -> f64,
    ) {
        if t_min.partial_cmp(&t_max).is_none_or(|o| o.is_gt()) {
            return;
        }
        // Boxes are entered up to `RAY_SLACK · |t_max|` after t_max: a hit at t_max on a
        // box's surface (a shared vertex, a tie) is not lost to the rounding of the entry.
        let slack = |t: f64| t + RAY_SLACK * t.abs();
        let Some((root, _)) = self.root else { return };
        self.visit_ordered(
            t_max,
            root.ray_interval(ray, t_min, slack(t_max)).map(|i| i.0),
            |w, t_max| w.entries(ray, t_min, slack(t_max)),
            |t, t_max| t <= slack(t_max),
            leaf,
        );
    }

    /// The ordered traversal both of the above are: `root_key` is the root box's key (box
    /// distance, entry `t`; `None` for a miss), `keys(node, bound)` its lanes' keys (NaN for
    /// a miss); children are visited in increasing key, leaves as soon as they are met;
    /// `still(key, bound)` says whether a key is within the bound, when a node is met and
    /// again when a deferred one is popped; `leaf(slot, bound)` returns the new bound.
    fn visit_ordered(
        &self,
        mut bound: f64,
        root_key: Option<f64>,
        keys: impl Fn(&Wide, f64) -> [f64; WIDTH],
        still: impl Fn(f64, f64) -> bool,
        mut leaf: impl FnMut(usize, f64) -> f64,
    ) {
        let Some((_, root)) = self.root else {
            return;
        };
        if !root_key.is_some_and(|k| still(k, bound)) {
            return;
        }
        if root.count > 0 {
            for s in root.link..root.link + root.count {
                bound = leaf(s as usize, bound);
            }
            return;
        }
        let mut stack = [(0u32, 0f64); STACK];
        let mut sp = 0;
        let mut node = root.link as usize;
        loop {
            let w = &self.nodes[node];
            // the lanes the bound keeps, sorted by key (insertion; at most four)
            let mut hits = [(0f64, 0usize); WIDTH];
            let mut n = 0;
            let ks = keys(w, bound);
            for (k, &kk) in ks.iter().enumerate().take(w.len()) {
                if still(kk, bound) {
                    let mut at = n;
                    while at > 0 && hits[at - 1].0 > kk {
                        hits[at] = hits[at - 1];
                        at -= 1;
                    }
                    hits[at] = (kk, k);
                    n += 1;
                }
            }
            let mut next = None;
            let mut deferred = [(0u32, 0f64); WIDTH];
            let mut nd = 0;
            for &(kk, k) in &hits[..n] {
                if !still(kk, bound) {
                    continue;
                }
                let ch = w.child[k];
                if ch.count > 0 {
                    for s in ch.link..ch.link + ch.count {
                        bound = leaf(s as usize, bound);
                    }
                } else if next.is_none() {
                    next = Some(ch.link as usize);
                } else {
                    deferred[nd] = (ch.link, kk);
                    nd += 1;
                }
            }
            // the nearer deferred child on top
            for &d in deferred[..nd].iter().rev() {
                stack[sp] = d;
                sp += 1;
            }
            if let Some(n) = next {
                node = n;
                continue;
            }
            loop {
                if sp == 0 {
                    return;
                }
                sp -= 1;
                if still(stack[sp].1, bound) {
                    node = stack[sp].0 as usize;
                    break;
                }
            }
        }
    }
}

/// Packs the binary tree into [`Wide`] nodes (internal nodes only, depth-first): each
/// takes the children of a binary node and, while it has fewer than four, opens its
/// internal child of largest area. Returns the nodes, the root's exact box and where it
/// is, and the binary tree's number of levels.
fn pack(tree: &[Node]) -> (Vec<Wide>, Option<(Aabb, Child)>, usize) {
    let Some(root) = tree.first() else {
        return (Vec::new(), None, 0);
    };
    let mut level = vec![0usize; tree.len()];
    level[0] = 1;
    let mut depth = 1;
    for (i, n) in tree.iter().enumerate() {
        depth = depth.max(level[i]);
        if n.count == 0 {
            level[i + 1] = level[i] + 1;
            level[n.first as usize] = level[i] + 1;
        }
    }
    if root.count > 0 {
        let leaf = Child {
            link: root.first,
            count: root.count,
        };
        return (Vec::new(), Some((root.bounds, leaf)), depth);
    }
    let mut nodes: Vec<Wide> = Vec::with_capacity(tree.len() / 3 + 1);
    // (binary node to pack, (packed parent, lane) to point at it)
    let mut todo: Vec<(usize, Option<(usize, usize)>)> = vec![(0, None)];
    while let Some((b, parent)) = todo.pop() {
        let me = nodes.len();
        if let Some((p, lane)) = parent {
            nodes[p].child[lane].link = me as u32;
        }
        let kids_of = |i: usize| [i + 1, tree[i].first as usize];
        let mut kids: Vec<usize> = kids_of(b).to_vec();
        while kids.len() < WIDTH {
            let open = kids
                .iter()
                .enumerate()
                .filter(|(_, k)| tree[**k].count == 0)
                .max_by(|a, b| {
                    tree[*a.1]
                        .bounds
                        .half_area()
                        .total_cmp(&tree[*b.1].bounds.half_area())
                });
            let Some((at, &k)) = open else { break };
            let [l, r] = kids_of(k);
            kids[at] = l;
            kids.insert(at + 1, r);
        }
        let mut w = Wide {
            min: [[f32::INFINITY; WIDTH]; 3],
            max: [[f32::NEG_INFINITY; WIDTH]; 3],
            child: [Child {
                link: 0,
                count: UNUSED,
            }; WIDTH],
        };
        for (lane, &k) in kids.iter().enumerate() {
            let n = &tree[k];
            for a in 0..3 {
                w.min[a][lane] = down(n.bounds.min[a]);
                w.max[a][lane] = up(n.bounds.max[a]);
            }
            w.child[lane] = Child {
                link: if n.count > 0 { n.first } else { 0 },
                count: n.count,
            };
        }
        nodes.push(w);
        // depth-first: the first lane's subtree right after this node
        for (lane, &k) in kids.iter().enumerate().rev() {
            if tree[k].count == 0 {
                todo.push((k, Some((me, lane))));
            }
        }
    }
    let root_child = Child { link: 0, count: 0 };
    (nodes, Some((root.bounds, root_child)), depth)
}

/// One bin of the SAH: the primitives' box and their number.
#[derive(Clone, Copy)]
struct Bin {
    bounds: Aabb,
    count: usize,
}

const EMPTY_BIN: Bin = Bin {
    bounds: Aabb::EMPTY,
    count: 0,
};

/// The box and the centroids' box of some items.
fn bounds_of(items: &[Item]) -> (Aabb, Aabb) {
    let mut b = Aabb::EMPTY;
    let mut c = Aabb::EMPTY;
    for it in items {
        b = b.union(&it.bounds);
        c.grow([it.center(0), it.center(1), it.center(2)]);
    }
    (b, c)
}

/// A range of the build: its items, depth, box and centroids' box, and the node whose right
/// child it is.
struct Task {
    start: usize,
    end: usize,
    depth: usize,
    bounds: Aabb,
    centers: Aabb,
    parent: u32,
}

/// Builds the binary tree over `work`, permuting it into leaf order.
fn build(work: &mut [Item]) -> Vec<Node> {
    const NONE: u32 = u32::MAX;
    let n = work.len();
    let mut nodes = Vec::with_capacity(if n == 0 { 0 } else { 2 * n - 1 });
    if n == 0 {
        return nodes;
    }
    let (bounds, centers) = bounds_of(work);
    let mut tasks = vec![Task {
        start: 0,
        end: n,
        depth: 0,
        bounds,
        centers,
        parent: NONE,
    }];
    while let Some(t) = tasks.pop() {
        let me = nodes.len() as u32;
        if t.parent != NONE {
            nodes[t.parent as usize].first = me;
        }
        let items = &mut work[t.start..t.end];
        match split(items, &t.bounds, &t.centers, t.depth) {
            None => nodes.push(Node {
                bounds: t.bounds,
                first: t.start as u32,
                count: (t.end - t.start) as u32,
            }),
            Some((mid, left, right)) => {
                nodes.push(Node {
                    bounds: t.bounds,
                    first: NONE,
                    count: 0,
                });
                tasks.push(Task {
                    start: t.start + mid,
                    end: t.end,
                    depth: t.depth + 1,
                    bounds: right.0,
                    centers: right.1,
                    parent: me,
                });
                tasks.push(Task {
                    start: t.start,
                    end: t.start + mid,
                    depth: t.depth + 1,
                    bounds: left.0,
                    centers: left.1,
                    parent: NONE,
                });
            }
        }
    }
    nodes
}

/// A split of a range: where, and the (box, centroids' box) of each side.
type Split = (usize, (Aabb, Aabb), (Aabb, Aabb));

/// Where to split `items` (partitioning them so that `items[..mid]` is the left child), or
/// `None` for a leaf.
fn split(items: &mut [Item], bounds: &Aabb, centers: &Aabb, depth: usize) -> Option<Split> {
    let n = items.len();
    if n <= 1 {
        return None;
    }
    let ext = centers.extent();
    let mut axis = 0;
    for a in 1..3 {
        if ext[a] > ext[axis] {
            axis = a;
        }
    }
    let halves = |items: &mut [Item]| {
        let (l, r) = items.split_at(n / 2);
        Some((n / 2, bounds_of(l), bounds_of(r)))
    };
    let median = |items: &mut [Item], axis: usize| {
        items.select_nth_unstable_by(n / 2, |x, y| {
            x.center(axis)
                .total_cmp(&y.center(axis))
                .then(x.id.cmp(&y.id))
        });
        halves(items)
    };
    if depth >= MAX_DEPTH {
        return median(items, axis);
    }
    if ext[axis].is_nan() || ext[axis] <= 0.0 {
        // All centroids equal: nothing to tell apart; halves keep the depth logarithmic.
        return if n <= MAX_LEAF { None } else { halves(items) };
    }
    // As many bins as primitives up to BINS (a small range needs no more candidate
    // planes); the three axes binned in one pass, the longest alone for large ranges
    // (where the sweep's memory traffic, not the choice of axis, is what costs).
    let nb = n.min(BINS);
    let axes: &[usize] = if n > LONGEST_AXIS_ONLY {
        &[axis]
    } else {
        &[0, 1, 2]
    };
    let scale: [f64; 3] = std::array::from_fn(|a| {
        if ext[a] > 0.0 {
            nb as f64 / ext[a]
        } else {
            0.0
        }
    });
    let lo = centers.min;
    let bin_of = |c: f64, a: usize| (((c - lo[a]) * scale[a]) as usize).min(nb - 1);
    let mut bins = [[EMPTY_BIN; BINS]; 3];
    for it in items.iter() {
        for &a in axes {
            let b = &mut bins[a][bin_of(it.center(a), a)];
            b.bounds = b.bounds.union(&it.bounds);
            b.count += 1;
        }
    }
    let mut best = (f64::INFINITY, 0usize, 0usize); // (cost, axis, last bin of the left side)
    for &a in axes {
        if ext[a] <= 0.0 {
            continue;
        }
        let mut right = [(0.0f64, 0usize); BINS];
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for i in (1..nb).rev() {
            acc = acc.union(&bins[a][i].bounds);
            cnt += bins[a][i].count;
            right[i] = (acc.half_area(), cnt);
        }
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for i in 0..nb - 1 {
            acc = acc.union(&bins[a][i].bounds);
            cnt += bins[a][i].count;
            let (ra, rc) = right[i + 1];
            if cnt == 0 || rc == 0 {
                continue;
            }
            let cost = cnt as f64 * acc.half_area() + rc as f64 * ra;
            if cost < best.0 {
                best = (cost, a, i);
            }
        }
    }
    if best.0 == f64::INFINITY {
        return median(items, axis);
    }
    let area = bounds.half_area();
    let leaf_cost = n as f64 * area;
    let split_cost = area + best.0; // one traversal step, then the children's primitives
    if n <= MAX_LEAF && leaf_cost <= split_cost {
        return None;
    }
    let (a, last) = (best.1, best.2);
    let mut mid = 0;
    let (mut lc, mut rc) = (Aabb::EMPTY, Aabb::EMPTY);
    for i in 0..n {
        let c = [items[i].center(0), items[i].center(1), items[i].center(2)];
        if bin_of(c[a], a) <= last {
            lc.grow(c);
            items.swap(i, mid);
            mid += 1;
        } else {
            rc.grow(c);
        }
    }
    if mid == 0 || mid == n {
        return median(items, axis);
    }
    let side = |bins: &[Bin]| bins.iter().fold(Aabb::EMPTY, |b, x| b.union(&x.bounds));
    Some((
        mid,
        (side(&bins[a][..=last]), lc),
        (side(&bins[a][last + 1..nb]), rc),
    ))
}

/// The closest point of a triangle mesh to a query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestPoint {
    /// The triangle it lies on (index into the triangles given).
    pub face: u32,
    /// The closest point.
    pub point: [f64; 3],
    /// Its barycentric coordinates in `face`: weights of the triangle's corners in the
    /// order of its index triple.
    pub barycentric: [f64; 3],
    /// The squared distance from the query.
    pub distance_squared: f64,
}

impl ClosestPoint {
    /// The Euclidean distance.
    pub fn distance(&self) -> f64 {
        self.distance_squared.sqrt()
    }
}

/// A ray's hit on a triangle mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// The ray parameter: the point is `ray.at(t)`.
    pub t: f64,
    /// The triangle hit (index into the triangles given).
    pub face: u32,
    /// Barycentric coordinates of the hit in `face`, weights of its corners in the order of
    /// its index triple.
    pub barycentric: [f64; 3],
}

/// `64 ε`: the relative slack of the closest-point search's pruning (see
/// [`TriangleBvh::closest_point`]).
const SLACK: f64 = 64.0 * f64::EPSILON;

/// A BVH over the triangles of a mesh: closest point, first and all ray hits (watertight),
/// box and ball queries.
///
/// ```
/// use egregium_spatial::{Ray, TriangleBvh};
///
/// // Two triangles making the unit square in z = 0.
/// let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
/// let bvh = TriangleBvh::new(&p, &[[0, 1, 2], [0, 2, 3]])?;
/// let c = bvh.closest_point([0.25, 0.75, 2.0]).unwrap();
/// assert_eq!((c.face, c.point, c.distance_squared), (1, [0.25, 0.75, 0.0], 4.0));
/// // a ray exactly through the shared diagonal hits both triangles, at the same t
/// let ray = Ray::new([0.5, 0.5, 1.0], [0.0, 0.0, -1.0])?;
/// let hit = bvh.first_hit(&ray).unwrap();
/// assert_eq!((hit.t, hit.face), (1.0, 0)); // equal t: the lower face
/// assert_eq!(bvh.all_hits(&ray).len(), 2);
/// # Ok::<(), egregium_spatial::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct TriangleBvh {
    bvh: Bvh,
    /// The triangles' corners in leaf-slot order.
    pub(crate) corners: Vec<[[f64; 3]; 3]>,
    /// The largest coordinate magnitude of any corner.
    scale: f64,
    /// The per-node expansions of the fast winding number, built on its first use.
    pub(crate) moments: std::sync::OnceLock<crate::winding::Moments>,
}

impl TriangleBvh {
    /// Builds the index over the triangles `triangles` of the vertices `positions` (each
    /// triple indexes `positions`; faces are numbered by their place in `triangles`).
    /// Degenerate triangles (repeated indices, zero area) are kept: their closest points
    /// are those of their edges and rays never hit them. Vertices no triangle uses are not
    /// looked at. O(n log n) time; memory about 150 bytes per triangle (72 of corners, 48
    /// of box, 4 of id, ~25 of nodes: 1.07 M triangles hold 200 k nodes of 128 bytes), and
    /// ~180 more per triangle while building.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for an index past the last vertex; [`Error::NonFinite`]
    /// (`what = "vertex"`) naming the first used vertex with a NaN or infinite coordinate;
    /// [`Error::TooLarge`] beyond `u32::MAX` triangles.
    pub fn new(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Result<Self> {
        check_count("triangles", triangles.len())?;
        let mut boxes = Vec::with_capacity(triangles.len());
        let mut scale = 0.0f64;
        for (t, tri) in triangles.iter().enumerate() {
            let mut b = Aabb::EMPTY;
            for &v in tri {
                let p = *positions.get(v as usize).ok_or(Error::IndexOutOfRange {
                    triangle: t,
                    vertex: v,
                    n_vertices: positions.len(),
                })?;
                if !p.iter().all(|c| c.is_finite()) {
                    return Err(Error::NonFinite {
                        what: "vertex",
                        index: v as usize,
                        value: p,
                    });
                }
                scale = scale.max(p[0].abs()).max(p[1].abs()).max(p[2].abs());
                b.grow(p);
            }
            boxes.push(b);
        }
        let bvh = Bvh::new(&boxes)?;
        let corners = bvh
            .order
            .iter()
            .map(|&f| triangles[f as usize].map(|v| positions[v as usize]))
            .collect();
        Ok(Self {
            bvh,
            corners,
            scale,
            moments: std::sync::OnceLock::new(),
        })
    }

    /// The number of triangles.
    pub fn len(&self) -> usize {
        self.bvh.len()
    }

    /// Whether there is no triangle.
    pub fn is_empty(&self) -> bool {
        self.bvh.is_empty()
    }

    /// The hierarchy over the triangles' boxes (primitive ids are face ids).
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// The closest point of the mesh to `q`: on the face of least squared distance, ties to
    /// the lowest face (a query nearest to an edge or vertex gets the lowest incident face).
    /// `None` for an empty mesh or a non-finite query.
    ///
    /// Each triangle's point is [`closest_point_on_triangle`]; the result equals a
    /// brute-force scan of it over all faces. The search prunes a node only when its box is
    /// farther than the best distance plus `64 ε · max(|q|∞, max |corner|)`, more than the
    /// rounding of a triangle's closest point can take it out of its box, so no face that
    /// could win or tie is skipped. O(log n) expected for queries near the surface.
    pub fn closest_point(&self, q: [f64; 3]) -> Option<ClosestPoint> {
        self.closest_point_within(q, f64::INFINITY)
    }

    /// [`closest_point`](Self::closest_point) among the points at distance at most
    /// `max_distance` (`None` when there is none; a narrow band is cheaper to search).
    pub fn closest_point_within(&self, q: [f64; 3], max_distance: f64) -> Option<ClosestPoint> {
        if !q.iter().all(|c| c.is_finite()) || (max_distance.is_nan() || max_distance < 0.0) {
            return None;
        }
        let delta = SLACK * self.scale.max(q[0].abs()).max(q[1].abs()).max(q[2].abs());
        let pad = |d2: f64| {
            let d = d2.sqrt() + delta;
            d * d
        };
        let max2 = max_distance * max_distance;
        let mut best: Option<ClosestPoint> = None;
        self.bvh.visit_nearest(q, pad(max2), |s| {
            let [a, b, c] = self.corners[s];
            let t = closest_point_on_triangle(q, a, b, c);
            let face = self.bvh.order[s];
            let better = match &best {
                None => t.distance_squared <= max2,
                Some(b) => {
                    t.distance_squared < b.distance_squared
                        || (t.distance_squared == b.distance_squared && face < b.face)
                }
            };
            if better {
                best = Some(ClosestPoint {
                    face,
                    point: t.point,
                    barycentric: t.barycentric,
                    distance_squared: t.distance_squared,
                });
            }
            pad(best.map_or(max2, |b| b.distance_squared))
        });
        best
    }

    /// The first hit of `ray` for `t ≥ 0`: see [`first_hit_in`](Self::first_hit_in).
    pub fn first_hit(&self, ray: &Ray) -> Option<Hit> {
        self.first_hit_in(ray, 0.0, f64::INFINITY)
    }

    /// The hit of least `t` in `[t_min, t_max]`, ties to the lowest face (a ray through a
    /// shared edge meets both triangles at one `t`). Triangles are two-sided and the test is
    /// watertight ([`ray_triangle`]): a ray through an edge or vertex shared by triangles of
    /// the mesh hits one of them. `None` when nothing is hit (or `t_min > t_max`).
    /// O(log n) expected.
    pub fn first_hit_in(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        self.bvh.visit_ray(ray, t_min, t_max, |s, tm| {
            let [a, b, c] = self.corners[s];
            if let Some(h) = ray_triangle(ray, a, b, c, t_min, tm) {
                let face = self.bvh.order[s];
                if best.is_none_or(|b| h.t < b.t || (h.t == b.t && face < b.face)) {
                    best = Some(Hit {
                        t: h.t,
                        face,
                        barycentric: h.barycentric,
                    });
                }
            }
            best.map_or(tm, |b| b.t)
        });
        best
    }

    /// Every hit of `ray` for `t ≥ 0`, sorted by `t` then face. A ray through a shared edge
    /// or vertex lists each triangle there (merge equal `t` to count surface crossings).
    /// O(log n + m) expected for m hits.
    pub fn all_hits(&self, ray: &Ray) -> Vec<Hit> {
        self.all_hits_in(ray, 0.0, f64::INFINITY)
    }

    /// [`all_hits`](Self::all_hits) for `t` in `[t_min, t_max]`.
    pub fn all_hits_in(&self, ray: &Ray, t_min: f64, t_max: f64) -> Vec<Hit> {
        let mut out = Vec::new();
        self.bvh.visit_ray(ray, t_min, t_max, |s, tm| {
            let [a, b, c] = self.corners[s];
            if let Some(h) = ray_triangle(ray, a, b, c, t_min, tm) {
                out.push(Hit {
                    t: h.t,
                    face: self.bvh.order[s],
                    barycentric: h.barycentric,
                });
            }
            tm
        });
        out.sort_unstable_by(|a, b| a.t.total_cmp(&b.t).then(a.face.cmp(&b.face)));
        out
    }

    /// The faces whose bounding box overlaps `query`, ascending (a conservative candidate
    /// set: a face's box may overlap where the face does not).
    pub fn faces_overlapping(&self, query: &Aabb) -> Vec<u32> {
        self.bvh.overlapping(query)
    }

    /// The faces at distance at most `r` from `center` (their closest point's squared
    /// distance ≤ `r · r`), ascending; exact, not a box test. Nothing for a negative or NaN
    /// `r` or a non-finite centre.
    pub fn faces_within(&self, center: [f64; 3], r: f64) -> Vec<u32> {
        let mut out = Vec::new();
        if (r.is_nan() || r < 0.0) || !center.iter().all(|c| c.is_finite()) {
            return out;
        }
        let r2 = r * r;
        let delta = SLACK
            * self
                .scale
                .max(center.iter().fold(0.0, |m, c| m.max(c.abs())));
        let pad = (r + delta) * (r + delta);
        self.bvh.visit(
            |b| b.distance_squared(center) <= pad,
            |s| {
                let [a, b, c] = self.corners[s];
                if closest_point_on_triangle(center, a, b, c).distance_squared <= r2 {
                    out.push(self.bvh.order[s]);
                }
            },
        );
        out.sort_unstable();
        out
    }

    /// The squared distance from `q` to the mesh (∞ for an empty mesh; NaN query: ∞).
    pub fn distance_squared(&self, q: [f64; 3]) -> f64 {
        self.closest_point(q)
            .map_or(f64::INFINITY, |c| c.distance_squared)
    }
}
