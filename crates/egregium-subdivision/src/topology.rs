//! The edge table of one level: every undirected edge once, numbered by first appearance.
//!
//! Edge order (pinned; the vertex order of the next level follows it): the faces are read
//! in order and each face's corners in order; corner `c` of a face with `k` corners starts
//! the half-edge from its vertex to the next corner's (the last to the first). An edge gets
//! the next number the first time one of its half-edges is met, and its endpoints are
//! stored in that half-edge's direction.
//!
//! Built without hashing: the half-edges are bucketed by their smaller vertex (a counting
//! sort, so each bucket lists its half-edges in corner order), each bucket is sorted by the
//! other vertex, and equal neighbours form one edge. Cost O(C log d) for C corners and
//! largest vertex degree d: a pole of any valence costs no more than its corners.

use std::borrow::Cow;

/// Face sides of an edge are counted up to this (any count above 2 means the same).
const MAX_SIDES: u8 = 0x7f;
/// The flag of an edge between faces wound against each other.
const INCONSISTENT: u8 = 0x80;

/// A polygon list as flat arrays (the soup's `indices` and `offsets`), borrowed from the
/// input at level 0.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Faces<'a> {
    pub indices: Cow<'a, [u32]>,
    pub offsets: Cow<'a, [u32]>,
}

impl Faces<'_> {
    pub fn n_faces(&self) -> usize {
        self.offsets.len() - 1
    }

    pub fn face(&self, f: usize) -> &[u32] {
        &self.indices[self.offsets[f] as usize..self.offsets[f + 1] as usize]
    }
}

/// The undirected edges of a face list.
#[derive(Debug)]
pub(crate) struct EdgeTable {
    /// Per corner: the edge of the half-edge it starts.
    pub edge_of_corner: Vec<u32>,
    /// Per edge: its endpoints, in the direction of its first half-edge.
    pub verts: Vec<[u32; 2]>,
    /// Per edge: how many half-edges (face sides) it has (1 on the boundary; counted up to
    /// [`MAX_SIDES`]) in the low bits, and [`INCONSISTENT`]: two of its half-edges run the
    /// same way (faces wound against each other across it).
    sides: Vec<u8>,
    /// Per vertex: where its bucket starts in `bucket` (`n_vertices + 1` entries).
    bucket_start: Vec<u32>,
    /// Half-edges by smaller vertex, each `other << 32 | corner`, sorted within a bucket
    /// (for a derived table: edges, each `other << 32 | edge`, built on demand).
    bucket: Vec<u64>,
    /// Whether `bucket` holds edges (a derived table) rather than corners.
    bucket_edges: bool,
}

impl EdgeTable {
    /// Builds the table of `faces` over `n_vertices` vertices (every index in range).
    pub fn new(faces: &Faces, n_vertices: usize) -> Self {
        Self::build(faces, n_vertices, false, true).0
    }

    /// Builds the table and, with `fans`, a union–find forest over the corners in which
    /// two corners at one vertex are joined when their faces share an edge at it: the trees
    /// at a vertex are its fans (a bowtie vertex has more than one). Found while the edges
    /// are numbered, so it costs no pass of its own. Without `lookup` the forest reuses the
    /// memory [`find`](Self::find) needs, which then finds nothing.
    pub fn build(
        faces: &Faces,
        n_vertices: usize,
        fans: bool,
        lookup: bool,
    ) -> (Self, Option<Vec<u64>>) {
        let n_corners = faces.indices.len();
        // 1. count half-edges per smaller vertex
        let mut bucket_start = vec![0u32; n_vertices + 1];
        for_each_half_edge(faces, |_, _, a, b| bucket_start[a.min(b) as usize + 1] += 1);
        for v in 0..n_vertices {
            bucket_start[v + 1] += bucket_start[v];
        }
        // 2. fill the buckets in corner order
        let mut fill: Vec<u32> = bucket_start[..n_vertices].to_vec();
        let mut bucket = filled(n_corners, 0u64);
        for_each_half_edge(faces, |c, _, a, b| {
            let slot = &mut fill[a.min(b) as usize];
            bucket[*slot as usize] = (u64::from(a.max(b)) << 32) | c as u64;
            *slot += 1;
        });
        drop(fill);
        // 3. within a bucket, equal neighbours are one edge; its first corner represents it
        let mut rep = filled(n_corners, 0u32);
        for v in 0..n_vertices {
            let s = &mut bucket[bucket_start[v] as usize..bucket_start[v + 1] as usize];
            if s.len() > 1 {
                s.sort_unstable();
            }
            let mut i = 0;
            while i < s.len() {
                let other = s[i] >> 32;
                let first = s[i] as u32;
                let mut j = i;
                while j < s.len() && s[j] >> 32 == other {
                    rep[s[j] as u32 as usize] = first;
                    j += 1;
                }
                i = j;
            }
        }
        // 4. number the edges by first appearance, in place: rep[c] < c is already numbered
        let mut verts = egregium_core::pages::with_huge_capacity(n_corners / 2 + 1);
        let mut sides: Vec<u8> = egregium_core::pages::with_huge_capacity(n_corners / 2 + 1);
        // per edge, the corner after its first half-edge's (fans only)
        let mut first_next: Vec<u32> = Vec::new();
        let mut parent: Vec<u64> = Vec::new();
        if fans {
            first_next = egregium_core::pages::with_huge_capacity(n_corners / 2 + 1);
            if lookup {
                parent = egregium_core::pages::with_huge_capacity(n_corners);
                parent.extend(0..n_corners as u64);
            } else {
                // the buckets are read no more: their memory, already in place, holds it
                parent = std::mem::take(&mut bucket);
                for (i, x) in parent.iter_mut().enumerate() {
                    *x = i as u64;
                }
            }
        }
        for_each_half_edge(faces, |c, cn, a, b| {
            let r = rep[c] as usize;
            if r == c {
                let e = verts.len() as u32;
                rep[c] = e;
                verts.push([a, b]);
                sides.push(1);
                if fans {
                    first_next.push(cn as u32);
                }
            } else {
                let e = rep[r];
                rep[c] = e;
                let e = e as usize;
                let x = &mut sides[e];
                if *x & MAX_SIDES < MAX_SIDES {
                    *x += 1;
                }
                let same_way = verts[e][0] == a;
                if same_way && verts[e][0] != verts[e][1] {
                    *x |= INCONSISTENT;
                }
                if fans {
                    let (r, rn) = (r as u64, u64::from(first_next[e]));
                    let (c, cn) = (c as u64, cn as u64);
                    if same_way {
                        unite(&mut parent, c, r);
                        unite(&mut parent, cn, rn);
                    } else {
                        unite(&mut parent, c, rn);
                        unite(&mut parent, cn, r);
                    }
                }
            }
        });
        let table = Self {
            edge_of_corner: rep,
            verts,
            sides,
            bucket_start,
            bucket,
            bucket_edges: false,
        };
        (table, fans.then_some(parent))
    }

    /// Number of edges.
    pub fn n_edges(&self) -> usize {
        self.verts.len()
    }

    /// The edge between `a` and `b`, if there is one (both in range).
    pub fn find(&self, a: u32, b: u32) -> Option<u32> {
        let (lo, hi) = (a.min(b) as usize, u64::from(a.max(b)));
        if self.bucket.is_empty() {
            return None;
        }
        let s = &self.bucket[self.bucket_start[lo] as usize..self.bucket_start[lo + 1] as usize];
        let i = s.partition_point(|&x| x >> 32 < hi);
        (i < s.len() && s[i] >> 32 == hi).then(|| {
            if self.bucket_edges {
                s[i] as u32
            } else {
                self.edge_of_corner[s[i] as u32 as usize]
            }
        })
    }

    /// The table of `child`, the faces a refinement makes from `faces` (this table's
    /// faces, none of them naming a vertex twice), derived
    /// without a search: the same table [`new`](Self::new) gives (same numbers, same
    /// directions, same sides and flags), in two passes over the child's corners.
    ///
    /// Every child edge is half of a parent edge or joins an edge point to a face point
    /// (quad split, `quads`) or to another edge point of the same triangle (Loop split),
    /// so each child corner's edge is known from its parent corner: first in a provisional
    /// numbering (`2e` and `2e + 1` the halves of parent edge `e` at its first and second
    /// endpoint, each with the parent's sides and flags; then, quad split, `2E + c` the edge
    /// from the edge point of parent corner `c`'s edge to its face's point; Loop split,
    /// `2E + 3f + k` the edge from edge point `k` to edge point `k − 1` (mod 3) of triangle
    /// `f`; these have two sides), then renumbered by first appearance.
    ///
    /// The lookup [`find`](Self::find) needs is built by [`with_lookup`](Self::with_lookup).
    pub fn derive(&self, faces: &Faces, child: &Faces, quads: bool) -> Self {
        let ne = self.n_edges();
        let nc = faces.indices.len();
        let n_child = 2 * ne + nc;
        let base = 2 * ne as u32;
        let eoc = &self.edge_of_corner;
        // the child half of parent edge `e` at its endpoint `v`
        let half = |e: u32, v: u32| 2 * e + u32::from(self.verts[e as usize][0] != v);
        // 1. the provisional edge of every child corner
        let mut edge_of_corner: Vec<u32> = egregium_core::pages::with_huge_capacity(4 * nc);
        if quads {
            for f in 0..faces.n_faces() {
                let s = faces.offsets[f] as usize;
                let q = faces.face(f);
                let k = q.len();
                for (i, &v) in q.iter().enumerate() {
                    let prev = if i == 0 { k - 1 } else { i - 1 };
                    // the quad (v, e_i, f, e_prev)
                    edge_of_corner.extend_from_slice(&[
                        half(eoc[s + i], v),
                        base + (s + i) as u32,
                        base + (s + prev) as u32,
                        half(eoc[s + prev], v),
                    ]);
                }
            }
        } else {
            for f in 0..faces.n_faces() {
                let s = 3 * f;
                let [v0, v1, v2] = [faces.indices[s], faces.indices[s + 1], faces.indices[s + 2]];
                let [e0, e1, e2] = [eoc[s], eoc[s + 1], eoc[s + 2]];
                let i = base + s as u32;
                // (v0, e0, e2), (v1, e1, e0), (v2, e2, e1), (e0, e1, e2)
                edge_of_corner.extend_from_slice(&[
                    half(e0, v0),
                    i,
                    half(e2, v0),
                    half(e1, v1),
                    i + 1,
                    half(e0, v1),
                    half(e2, v2),
                    i + 2,
                    half(e1, v2),
                    i + 1,
                    i + 2,
                    i,
                ]);
            }
        }
        debug_assert_eq!(edge_of_corner.len(), child.indices.len());
        // 2. numbered by first appearance, directed by the first half-edge met
        let mut renumber = filled(n_child, u32::MAX);
        let mut verts: Vec<[u32; 2]> = egregium_core::pages::with_huge_capacity(n_child);
        let mut sides: Vec<u8> = egregium_core::pages::with_huge_capacity(n_child);
        for_each_half_edge(child, |c, _, a, b| {
            let d = edge_of_corner[c] as usize;
            let r = &mut renumber[d];
            if *r == u32::MAX {
                *r = verts.len() as u32;
                verts.push([a, b]);
                sides.push(if d < 2 * ne { self.sides[d / 2] } else { 2 });
            }
            edge_of_corner[c] = *r;
        });
        Self {
            edge_of_corner,
            verts,
            sides,
            bucket_start: Vec::new(),
            bucket: Vec::new(),
            bucket_edges: true,
        }
    }

    /// Builds the lookup of a [derived](Self::derive) table over `n_vertices` vertices
    /// (a no-op for a table [built](Self::build) with its lookup).
    pub fn with_lookup(mut self, n_vertices: usize) -> Self {
        if !self.bucket_edges || !self.bucket.is_empty() {
            return self;
        }
        let mut start = vec![0u32; n_vertices + 1];
        for &[a, b] in &self.verts {
            start[a.min(b) as usize + 1] += 1;
        }
        for v in 0..n_vertices {
            start[v + 1] += start[v];
        }
        let mut fill: Vec<u32> = start[..n_vertices].to_vec();
        let mut bucket = vec![0u64; self.verts.len()];
        for (e, &[a, b]) in self.verts.iter().enumerate() {
            let slot = &mut fill[a.min(b) as usize];
            bucket[*slot as usize] = (u64::from(a.max(b)) << 32) | e as u64;
            *slot += 1;
        }
        for v in 0..n_vertices {
            bucket[start[v] as usize..start[v + 1] as usize].sort_unstable();
        }
        self.bucket_start = start;
        self.bucket = bucket;
        self
    }

    /// Whether edge `e` is topologically sharp: on the boundary, shared by more than two
    /// faces, or between faces wound against each other.
    #[inline]
    pub fn is_topologically_sharp(&self, e: usize) -> bool {
        self.sides[e] != 2
    }

    /// How many face sides edge `e` has (counted up to 127).
    #[inline]
    pub fn n_sides(&self, e: usize) -> u32 {
        u32::from(self.sides[e] & MAX_SIDES)
    }

    /// Whether two sides of edge `e` run the same way.
    #[inline]
    pub fn inconsistent(&self, e: usize) -> bool {
        self.sides[e] & INCONSISTENT != 0
    }
}

/// `n` copies of `x` in memory advised for transparent huge pages (this crate's large
/// arrays are written once, front to back or scattered: 4 KiB page faults were most of a
/// level's time on the dev VM; BENCHMARKS.md).
pub(crate) fn filled<T: Clone>(n: usize, x: T) -> Vec<T> {
    let mut v = egregium_core::pages::with_huge_capacity(n);
    v.resize(n, x);
    v
}

/// Calls `f(corner, next corner, vertex, next vertex)` for every corner in order.
#[inline]
fn for_each_half_edge(faces: &Faces, mut f: impl FnMut(usize, usize, u32, u32)) {
    for w in faces.offsets.windows(2) {
        let (s, e) = (w[0] as usize, w[1] as usize);
        let p = &faces.indices[s..e];
        for (k, &a) in p.iter().enumerate() {
            let (kn, b) = if k + 1 == p.len() {
                (0, p[0])
            } else {
                (k + 1, p[k + 1])
            };
            f(s + k, s + kn, a, b);
        }
    }
}

/// The root of `x`'s tree (with path halving).
pub(crate) fn find(parent: &mut [u64], mut x: u64) -> u64 {
    while parent[x as usize] != x {
        let p = parent[parent[x as usize] as usize];
        parent[x as usize] = p;
        x = p;
    }
    x
}

/// Joins the trees of `a` and `b` (the smaller root becomes the root).
fn unite(parent: &mut [u64], a: u64, b: u64) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        parent[ra.max(rb) as usize] = ra.min(rb);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn faces(p: &[&[u32]]) -> Faces<'static> {
        let (mut indices, mut offsets) = (vec![], vec![0]);
        for q in p {
            indices.extend_from_slice(q);
            offsets.push(indices.len() as u32);
        }
        Faces {
            indices: indices.into(),
            offsets: offsets.into(),
        }
    }

    #[test]
    fn edges_are_numbered_by_first_appearance() {
        // two triangles sharing edge 1-2
        let f = faces(&[&[0, 1, 2], &[2, 1, 3]]);
        let t = EdgeTable::new(&f, 4);
        assert_eq!(t.verts, vec![[0, 1], [1, 2], [2, 0], [1, 3], [3, 2]]);
        assert_eq!(t.edge_of_corner, vec![0, 1, 2, 1, 3, 4]);
        let sides: Vec<u32> = (0..5).map(|e| t.n_sides(e)).collect();
        assert_eq!(sides, vec![1, 2, 1, 1, 1]);
        assert!((0..5).all(|e| !t.inconsistent(e)));
        assert_eq!(t.find(2, 1), Some(1));
        assert_eq!(t.find(0, 3), None);
    }

    #[test]
    fn inconsistent_and_nonmanifold_edges_are_flagged() {
        let f = faces(&[&[0, 1, 2], &[1, 2, 3], &[1, 2, 4], &[0, 1, 5]]);
        let t = EdgeTable::new(&f, 6);
        let e12 = t.find(1, 2).unwrap() as usize;
        let e01 = t.find(0, 1).unwrap() as usize;
        assert_eq!(t.n_sides(e12), 3);
        assert!(t.is_topologically_sharp(e12));
        assert_eq!(t.n_sides(e01), 2);
        assert!(t.inconsistent(e01));
        assert!(t.is_topologically_sharp(e01));
    }

    /// The faces a refinement makes of `f` (the order of `refine`).
    fn child_faces(f: &Faces, t: &EdgeTable, nv: u32, quads: bool) -> Faces<'static> {
        let eoc = &t.edge_of_corner;
        let ne = t.n_edges() as u32;
        let mut p: Vec<Vec<u32>> = Vec::new();
        for fi in 0..f.n_faces() {
            let s = f.offsets[fi] as usize;
            let q = f.face(fi);
            let k = q.len();
            if quads {
                for i in 0..k {
                    let prev = (i + k - 1) % k;
                    let fp = nv + ne + fi as u32;
                    p.push(vec![q[i], nv + eoc[s + i], fp, nv + eoc[s + prev]]);
                }
            } else {
                let [e0, e1, e2] = [nv + eoc[s], nv + eoc[s + 1], nv + eoc[s + 2]];
                p.extend([
                    vec![q[0], e0, e2],
                    vec![q[1], e1, e0],
                    vec![q[2], e2, e1],
                    vec![e0, e1, e2],
                ]);
            }
        }
        let p: Vec<&[u32]> = p.iter().map(|x| x.as_slice()).collect();
        faces(&p)
    }

    /// The derived table has the searched one's edges, corner by corner, with their sides
    /// and flags, and the documented numbering.
    fn check_derived(f: &Faces, nv: usize, quads: bool) {
        let t = EdgeTable::new(f, nv);
        let child = child_faces(f, &t, nv as u32, quads);
        let n_child_v = nv + t.n_edges() + if quads { f.n_faces() } else { 0 };
        let searched = EdgeTable::new(&child, n_child_v);
        let derived = t.derive(f, &child, quads).with_lookup(n_child_v);
        assert_eq!(derived.verts, searched.verts);
        assert_eq!(derived.edge_of_corner, searched.edge_of_corner);
        assert_eq!(derived.sides, searched.sides);
        assert!(searched.sides.iter().any(|&s| s != 2));
        for (e, &[a, b]) in derived.verts.iter().enumerate() {
            assert_eq!(derived.find(b, a), Some(e as u32));
        }
        // parent edges are split: their endpoints are no child edge
        assert_eq!(derived.find(0, 1), None);
    }

    #[test]
    fn derived_tables_match_searched_ones() {
        // a quad and a pentagon sharing an edge, a triangle wound against the quad, a fin
        // (three faces on edge 1-2)
        let f = faces(&[&[0, 1, 2, 3], &[1, 4, 5, 6, 2], &[0, 1, 7], &[1, 2, 8]]);
        check_derived(&f, 9, true);
        let tris = faces(&[&[0, 1, 2], &[2, 1, 3], &[1, 2, 4], &[0, 1, 5], &[3, 1, 0]]);
        check_derived(&tris, 6, false);
        check_derived(&tris, 6, true);
    }
}
