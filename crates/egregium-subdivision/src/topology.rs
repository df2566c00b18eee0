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
    /// Per edge: how many half-edges (face sides) it has; 1 on the boundary.
    pub n_sides: Vec<u32>,
    /// Per edge: whether two of its half-edges run the same way (faces wound against each
    /// other across it).
    pub inconsistent: Vec<bool>,
    /// Per vertex: where its bucket starts in `bucket` (`n_vertices + 1` entries).
    bucket_start: Vec<u32>,
    /// Half-edges by smaller vertex, each `other << 32 | corner`, sorted within a bucket.
    bucket: Vec<u64>,
}

impl EdgeTable {
    /// Builds the table of `faces` over `n_vertices` vertices (every index in range).
    pub fn new(faces: &Faces, n_vertices: usize) -> Self {
        let n_corners = faces.indices.len();
        // 1. count half-edges per smaller vertex
        let mut bucket_start = vec![0u32; n_vertices + 1];
        for_each_half_edge(faces, |_, a, b| bucket_start[a.min(b) as usize + 1] += 1);
        for v in 0..n_vertices {
            bucket_start[v + 1] += bucket_start[v];
        }
        // 2. fill the buckets in corner order
        let mut fill: Vec<u32> = bucket_start[..n_vertices].to_vec();
        let mut bucket = vec![0u64; n_corners];
        for_each_half_edge(faces, |c, a, b| {
            let slot = &mut fill[a.min(b) as usize];
            bucket[*slot as usize] = (u64::from(a.max(b)) << 32) | c as u64;
            *slot += 1;
        });
        drop(fill);
        // 3. within a bucket, equal neighbours are one edge; its first corner represents it
        let mut rep = vec![0u32; n_corners];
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
        let mut verts = Vec::with_capacity(n_corners / 2 + 1);
        let mut n_sides = Vec::with_capacity(n_corners / 2 + 1);
        let mut inconsistent = Vec::with_capacity(n_corners / 2 + 1);
        for_each_half_edge(faces, |c, a, b| {
            let r = rep[c] as usize;
            if r == c {
                let e = verts.len() as u32;
                rep[c] = e;
                verts.push([a, b]);
                n_sides.push(1);
                inconsistent.push(false);
            } else {
                let e = rep[r];
                rep[c] = e;
                let e = e as usize;
                n_sides[e] += 1;
                if verts[e][0] == a && verts[e][0] != verts[e][1] {
                    inconsistent[e] = true;
                }
            }
        });
        Self {
            edge_of_corner: rep,
            verts,
            n_sides,
            inconsistent,
            bucket_start,
            bucket,
        }
    }

    /// Number of edges.
    pub fn n_edges(&self) -> usize {
        self.verts.len()
    }

    /// The edge between `a` and `b`, if there is one (both in range).
    pub fn find(&self, a: u32, b: u32) -> Option<u32> {
        let (lo, hi) = (a.min(b) as usize, u64::from(a.max(b)));
        let s = &self.bucket[self.bucket_start[lo] as usize..self.bucket_start[lo + 1] as usize];
        let i = s.partition_point(|&x| x >> 32 < hi);
        (i < s.len() && s[i] >> 32 == hi).then(|| self.edge_of_corner[s[i] as u32 as usize])
    }

    /// Whether edge `e` is topologically sharp: on the boundary, shared by more than two
    /// faces, or between faces wound against each other.
    #[inline]
    pub fn is_topologically_sharp(&self, e: usize) -> bool {
        self.n_sides[e] != 2 || self.inconsistent[e]
    }
}

/// Calls `f(corner, vertex, next vertex)` for every corner in order.
#[inline]
fn for_each_half_edge(faces: &Faces, mut f: impl FnMut(usize, u32, u32)) {
    for w in faces.offsets.windows(2) {
        let (s, e) = (w[0] as usize, w[1] as usize);
        let p = &faces.indices[s..e];
        for (k, &a) in p.iter().enumerate() {
            let b = if k + 1 == p.len() { p[0] } else { p[k + 1] };
            f(s + k, a, b);
        }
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
        assert_eq!(t.n_sides, vec![1, 2, 1, 1, 1]);
        assert_eq!(t.inconsistent, vec![false; 5]);
        assert_eq!(t.find(2, 1), Some(1));
        assert_eq!(t.find(0, 3), None);
    }

    #[test]
    fn inconsistent_and_nonmanifold_edges_are_flagged() {
        let f = faces(&[&[0, 1, 2], &[1, 2, 3], &[1, 2, 4], &[0, 1, 5]]);
        let t = EdgeTable::new(&f, 6);
        let e12 = t.find(1, 2).unwrap() as usize;
        let e01 = t.find(0, 1).unwrap() as usize;
        assert_eq!(t.n_sides[e12], 3);
        assert!(t.is_topologically_sharp(e12));
        assert_eq!(t.n_sides[e01], 2);
        assert!(t.inconsistent[e01]);
    }
}
