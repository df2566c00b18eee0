//! The directed-edge triangle mesh (Campagna, Kobbelt, Seidel, "Directed Edges — A Scalable
//! Representation for Triangle Meshes", 1998): the memory-efficient variant of the half-edge
//! structure for triangle meshes.
//!
//! # Conventions
//!
//! - Face `f`'s halfedges are `3f`, `3f + 1`, `3f + 2`; halfedge `3f + i` runs from corner `i`
//!   to corner `i + 1 (mod 3)`. `next`, `prev` and `face` are arithmetic; only the triangle's
//!   vertices and the twin (opposite halfedge) are stored, plus one outgoing halfedge per
//!   vertex.
//! - Every halfedge has a face. A halfedge on the boundary (or on an edge cut by the repair
//!   policy) has no twin: [`DirectedEdgeMesh::twin`] is `None`.
//! - Boundary loops are lists of these twin-less face halfedges, in the faces' winding order
//!   (the hole on their right) — the reverse of [`SurfaceMesh`](crate::SurfaceMesh)'s boundary
//!   halfedges.
//! - A boundary vertex's outgoing halfedge is its clockwise-most one (the outgoing halfedge
//!   without a twin), so a counter-clockwise one-ring walk starting there covers the fan.
//!
//! Vertex ids, face ids, the report and the repair policy are exactly those of
//! [`SurfaceMesh::from_soup`](crate::SurfaceMesh::from_soup) for the same soup.

use crate::error::Error;
use crate::ids::{FaceId, HalfedgeId, VertexId};
use crate::pages::{with_huge_capacity, zeroed_u32};
use crate::soup::PolygonSoup;
use crate::surface_mesh::{
    BuildReport, FanGraph, FastTarget, NONE, OPEN, Prepared, match_edges, match_manifold_triangles,
    prepare, split_fans,
};

/// A triangle mesh in directed-edge form: connectivity only (positions stay in the soup).
///
/// Storage (all `u32`): three vertices and three twins per triangle, one outgoing halfedge
/// per vertex, plus the origin maps of split vertices and (only when faces were skipped) of
/// faces: about 26 bytes per triangle. See [`DirectedEdgeMesh::connectivity_bytes`].
///
/// Every accessor is O(1). Ids out of range are caller bugs and panic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DirectedEdgeMesh {
    tris: Vec<[u32; 3]>,
    twin: Vec<u32>,
    v_out: Vec<u32>,
    n_edges: u32,
    n_input_vertices: u32,
    split_origin: Vec<u32>,
    face_origin: Vec<u32>,
}

struct DeFans<'a> {
    twin: &'a [u32],
    tris: &'a mut [[u32; 3]],
    out: &'a mut Vec<u32>,
}

#[inline]
fn de_next(h: u32) -> u32 {
    if h % 3 == 2 { h - 2 } else { h + 1 }
}

#[inline]
fn de_prev(h: u32) -> u32 {
    if h.is_multiple_of(3) { h + 2 } else { h - 1 }
}

impl FanGraph for DeFans<'_> {
    #[inline]
    fn prev(&self, h: u32) -> u32 {
        de_prev(h)
    }
    #[inline]
    fn next(&self, h: u32) -> u32 {
        de_next(h)
    }
    #[inline]
    fn twin(&self, h: u32) -> u32 {
        self.twin[h as usize]
    }
    #[inline]
    fn set_member(&mut self, h: u32, w: u32) {
        self.tris[(h / 3) as usize][(h % 3) as usize] = w;
    }
    #[inline]
    fn set_fan(&mut self, w: u32, start: Option<u32>, end: u32) {
        let out = start.unwrap_or(end);
        if w as usize == self.out.len() {
            self.out.push(out);
        } else {
            self.out[w as usize] = out;
        }
    }
    fn n_ids(&self) -> usize {
        self.twin.len()
    }
}

/// The corners `idx` as triangles, in an allocation advised for huge pages.
fn triangles(idx: &[u32]) -> Vec<[u32; 3]> {
    let (tris, _) = idx.as_chunks::<3>();
    let mut v = with_huge_capacity(tris.len());
    v.extend_from_slice(tris);
    v
}

impl DirectedEdgeMesh {
    /// Builds the directed-edge mesh of a triangle soup and reports what it had to repair.
    ///
    /// The policy is that of [`SurfaceMesh::from_soup`](crate::SurfaceMesh::from_soup):
    /// triangles with a repeated vertex are skipped; on an edge with a winding conflict or
    /// more than two faces, the first face and the first later face of opposite direction are
    /// twins and the other faces' halfedges have no twin; vertices joining several fans are
    /// split, new ids appended. Vertex and face ids, and the report, are identical to the
    /// half-edge build's.
    ///
    /// # Errors
    ///
    /// [`Error::NotTriangles`] if a polygon has other than three corners (including
    /// degenerate polygons with fewer), and the soup's structural defects:
    /// [`Error::BadOffsets`], [`Error::IndexOutOfRange`], [`Error::TooLarge`].
    pub fn from_soup(soup: &PolygonSoup) -> Result<(DirectedEdgeMesh, BuildReport), Error> {
        let mut prep = prepare(soup, true)?;
        // Fast path (no defects): the twins are the partner corners, and each vertex's
        // outgoing halfedge is its fan's first corner (closed) or its clockwise-most corner.
        if let Some(m) = match_manifold_triangles(&mut prep, FastTarget::DirectedEdge) {
            let mut v_out = m.fan;
            for x in v_out.iter_mut().filter(|x| **x != NONE) {
                *x &= !OPEN;
            }
            let mesh = DirectedEdgeMesh {
                tris: triangles(&prep.indices),
                n_edges: (m.partner.len() as u32 + m.n_boundary) / 2,
                twin: m.partner,
                v_out,
                n_input_vertices: prep.n_vertices,
                split_origin: Vec::new(),
                face_origin: std::mem::take(&mut prep.face_origin),
            };
            return Ok((mesh, prep.report));
        }
        Ok(Self::from_prepared(prep))
    }

    /// [`from_soup`](Self::from_soup) without the fast path (tests compare the two).
    #[cfg(test)]
    pub(crate) fn from_soup_general(
        soup: &PolygonSoup,
    ) -> Result<(DirectedEdgeMesh, BuildReport), Error> {
        Ok(Self::from_prepared(prepare(soup, true)?))
    }

    /// The general build: sort-based twin matching with the cut policy, then the fan pass.
    fn from_prepared(mut prep: Prepared<'_>) -> (DirectedEdgeMesh, BuildReport) {
        let n = prep.indices.len();
        // `match_edges` emits every corner exactly once: zeroed memory (no memset) will do.
        let mut twin = zeroed_u32(n);
        let mut n_edges = 0u32;
        match_edges(&mut prep, |c, p| {
            twin[c as usize] = p;
            if p != NONE {
                twin[p as usize] = c;
            }
            n_edges += 1;
        });
        let mut tris = triangles(&prep.indices);
        let mut out = vec![NONE; prep.n_vertices as usize];
        let split_origin = {
            let mut g = DeFans {
                twin: &twin,
                tris: &mut tris,
                out: &mut out,
            };
            split_fans(&mut g, &mut prep, |c| c)
        };
        prep.report.n_split_vertices = split_origin.len();
        let mesh = DirectedEdgeMesh {
            tris,
            twin,
            v_out: out,
            n_edges,
            n_input_vertices: prep.n_vertices,
            split_origin,
            face_origin: std::mem::take(&mut prep.face_origin),
        };
        (mesh, prep.report)
    }

    // ----- counts -----

    /// Number of vertices: input vertices (isolated ones included) plus split ones.
    #[inline]
    pub fn n_vertices(&self) -> usize {
        self.v_out.len()
    }

    /// Number of input (soup) vertices; mesh vertices `0..n_input_vertices()` keep their ids.
    #[inline]
    pub fn n_input_vertices(&self) -> usize {
        self.n_input_vertices as usize
    }

    /// Number of triangles.
    #[inline]
    pub fn n_faces(&self) -> usize {
        self.tris.len()
    }

    /// Number of halfedges, `3 × n_faces()`. All of them have a face.
    #[inline]
    pub fn n_halfedges(&self) -> usize {
        self.twin.len()
    }

    /// Number of undirected edges: twin pairs plus twin-less halfedges.
    #[inline]
    pub fn n_edges(&self) -> usize {
        self.n_edges as usize
    }

    /// Euler characteristic `V − E + F`, isolated vertices included.
    pub fn euler_characteristic(&self) -> i64 {
        self.n_vertices() as i64 - self.n_edges() as i64 + self.n_faces() as i64
    }

    /// The triangles as mesh vertex ids (split vertices applied), in face order.
    #[inline]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.tris
    }

    // ----- navigation -----

    /// Halfedge `3f + i` of face `f`: from corner `i` to corner `i + 1 (mod 3)`.
    ///
    /// # Panics
    /// If `f` is out of range or `i > 2`.
    #[inline]
    pub fn halfedge(&self, f: FaceId, i: usize) -> HalfedgeId {
        assert!(
            f.idx() < self.n_faces() && i < 3,
            "face {f} corner {i} out of range"
        );
        HalfedgeId(3 * f.0 + i as u32)
    }

    /// The next halfedge in the triangle.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn next(&self, h: HalfedgeId) -> HalfedgeId {
        assert!(h.idx() < self.n_halfedges(), "halfedge {h} out of range");
        HalfedgeId(de_next(h.0))
    }

    /// The previous halfedge in the triangle.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn prev(&self, h: HalfedgeId) -> HalfedgeId {
        assert!(h.idx() < self.n_halfedges(), "halfedge {h} out of range");
        HalfedgeId(de_prev(h.0))
    }

    /// The opposite halfedge, `None` on the boundary (and on edges cut by the repair policy).
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn twin(&self, h: HalfedgeId) -> Option<HalfedgeId> {
        let t = self.twin[h.idx()];
        (t != NONE).then_some(HalfedgeId(t))
    }

    /// The vertex `h` points to.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn head(&self, h: HalfedgeId) -> VertexId {
        let n = de_next(h.0);
        VertexId(self.tris[h.idx() / 3][(n % 3) as usize])
    }

    /// The vertex `h` leaves.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn tail(&self, h: HalfedgeId) -> VertexId {
        VertexId(self.tris[h.idx() / 3][h.idx() % 3])
    }

    /// The face of `h`, `h / 3` (every directed edge has one).
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn face(&self, h: HalfedgeId) -> FaceId {
        assert!(h.idx() < self.n_halfedges(), "halfedge {h} out of range");
        FaceId(h.0 / 3)
    }

    /// The halfedge `3f` of face `f` (leaving corner 0).
    ///
    /// # Panics
    /// If `f` is out of range.
    #[inline]
    pub fn face_halfedge(&self, f: FaceId) -> HalfedgeId {
        self.halfedge(f, 0)
    }

    /// An outgoing halfedge of `v`: for a boundary vertex the clockwise-most one (it has no
    /// twin); `None` for an isolated vertex.
    ///
    /// # Panics
    /// If `v` is out of range.
    #[inline]
    pub fn vertex_halfedge(&self, v: VertexId) -> Option<HalfedgeId> {
        let h = self.v_out[v.idx()];
        (h != NONE).then_some(HalfedgeId(h))
    }

    /// Whether `h` has no twin.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn is_boundary_halfedge(&self, h: HalfedgeId) -> bool {
        self.twin[h.idx()] == NONE
    }

    /// Whether `v` is on the boundary (O(1)). Isolated vertices are not.
    ///
    /// # Panics
    /// If `v` is out of range.
    #[inline]
    pub fn is_boundary_vertex(&self, v: VertexId) -> bool {
        self.vertex_halfedge(v)
            .is_some_and(|h| self.is_boundary_halfedge(h))
    }

    /// Whether `v` has no incident face.
    ///
    /// # Panics
    /// If `v` is out of range.
    #[inline]
    pub fn is_isolated(&self, v: VertexId) -> bool {
        self.v_out[v.idx()] == NONE
    }

    // ----- origin maps -----

    /// The input (soup) vertex that mesh vertex `v` came from.
    ///
    /// # Panics
    /// If `v` is out of range.
    #[inline]
    pub fn vertex_origin(&self, v: VertexId) -> VertexId {
        assert!(v.idx() < self.n_vertices(), "vertex {v} out of range");
        if v.0 < self.n_input_vertices {
            v
        } else {
            VertexId(self.split_origin[(v.0 - self.n_input_vertices) as usize])
        }
    }

    /// The soup face that mesh face `f` came from (`f` itself unless faces were skipped).
    ///
    /// # Panics
    /// If `f` is out of range.
    #[inline]
    pub fn face_origin(&self, f: FaceId) -> FaceId {
        assert!(f.idx() < self.n_faces(), "face {f} out of range");
        if self.face_origin.is_empty() {
            f
        } else {
            FaceId(self.face_origin[f.idx()])
        }
    }

    /// Bytes held by the connectivity: `4 × (6F + V)` plus 4 per split vertex, plus 4 per
    /// face when faces were skipped; about 26 bytes per triangle for a closed mesh.
    pub fn connectivity_bytes(&self) -> usize {
        4 * (3 * self.tris.len()
            + self.twin.len()
            + self.v_out.len()
            + self.split_origin.len()
            + self.face_origin.len())
    }

    /// Bytes allocated beyond [`connectivity_bytes`](Self::connectivity_bytes) (capacity
    /// minus length of each array): what a build's growth left behind.
    #[cfg(test)]
    pub(crate) fn spare_capacity_bytes(&self) -> usize {
        12 * (self.tris.capacity() - self.tris.len())
            + [
                &self.twin,
                &self.v_out,
                &self.split_origin,
                &self.face_origin,
            ]
            .iter()
            .map(|v| 4 * (v.capacity() - v.len()))
            .sum::<usize>()
    }

    // ----- iterators -----

    /// The corners of face `f` (mesh vertex ids), in the soup triangle's order.
    ///
    /// # Panics
    /// If `f` is out of range.
    #[inline]
    pub fn face_vertices(&self, f: FaceId) -> [VertexId; 3] {
        self.tris[f.idx()].map(VertexId)
    }

    /// The halfedges `3f, 3f + 1, 3f + 2` of face `f`.
    ///
    /// # Panics
    /// If `f` is out of range.
    #[inline]
    pub fn face_halfedges(&self, f: FaceId) -> [HalfedgeId; 3] {
        let h = self.face_halfedge(f).0;
        [HalfedgeId(h), HalfedgeId(h + 1), HalfedgeId(h + 2)]
    }

    /// The faces across the edges of `f`, in halfedge order, boundary edges skipped.
    ///
    /// # Panics
    /// If `f` is out of range.
    pub fn face_faces(&self, f: FaceId) -> impl Iterator<Item = FaceId> + '_ {
        self.face_halfedges(f)
            .into_iter()
            .filter_map(|h| self.twin(h).map(|t| FaceId(t.0 / 3)))
    }

    /// The outgoing halfedges of `v`, counter-clockwise (`h → twin(prev(h))`), starting at
    /// [`vertex_halfedge`](Self::vertex_halfedge). A boundary vertex with `k` faces has `k`
    /// outgoing halfedges (one per face; there are no boundary halfedges). Empty for an
    /// isolated vertex.
    ///
    /// # Panics
    /// If `v` is out of range.
    pub fn outgoing_halfedges(&self, v: VertexId) -> DeOutgoing<'_> {
        let start = self.v_out[v.idx()];
        DeOutgoing {
            mesh: self,
            start,
            cur: start,
            left: self.n_halfedges(),
            last: NONE,
        }
    }

    /// The faces around `v`, counter-clockwise in the order of
    /// [`outgoing_halfedges`](Self::outgoing_halfedges).
    ///
    /// # Panics
    /// If `v` is out of range.
    pub fn vertex_faces(&self, v: VertexId) -> impl Iterator<Item = FaceId> + '_ {
        self.outgoing_halfedges(v).map(|h| FaceId(h.0 / 3))
    }

    /// The neighbouring vertices of `v`, counter-clockwise: the heads of
    /// [`outgoing_halfedges`](Self::outgoing_halfedges), and for a boundary vertex finally
    /// the far end of its last face's incoming boundary edge (so `k + 1` neighbours for `k`
    /// faces).
    ///
    /// # Panics
    /// If `v` is out of range.
    pub fn vertex_vertices(&self, v: VertexId) -> impl Iterator<Item = VertexId> + '_ {
        let mut it = self.outgoing_halfedges(v);
        let mut done = false;
        std::iter::from_fn(move || {
            if done {
                return None;
            }
            if let Some(h) = it.next() {
                return Some(self.head(h));
            }
            done = true;
            // Open fan: the walk stopped at a halfedge whose predecessor has no twin.
            let last = it.last;
            (last != NONE && self.twin[de_prev(last) as usize] == NONE)
                .then(|| self.tail(HalfedgeId(de_prev(last))))
        })
    }

    /// Number of edges at `v`.
    ///
    /// # Panics
    /// If `v` is out of range.
    pub fn valence(&self, v: VertexId) -> usize {
        self.vertex_vertices(v).count()
    }

    /// The twin-less halfedge that follows the twin-less halfedge `h` along its boundary
    /// loop (in winding order: it leaves `head(h)`). `None` if `h` has a twin.
    ///
    /// # Panics
    /// If `h` is out of range.
    pub fn next_boundary(&self, h: HalfedgeId) -> Option<HalfedgeId> {
        if !self.is_boundary_halfedge(h) {
            return None;
        }
        // Clockwise around head(h), from next(h), to the outgoing halfedge without a twin.
        let mut g = de_next(h.0);
        for _ in 0..self.n_halfedges() {
            let t = self.twin[g as usize];
            if t == NONE {
                return Some(HalfedgeId(g));
            }
            g = de_next(t);
        }
        debug_assert!(false, "boundary walk did not end");
        None
    }

    /// All boundary loops, each as its twin-less halfedges in winding order (see
    /// [`next_boundary`](Self::next_boundary); the loop's vertices are the tails). Each loop
    /// starts at its smallest halfedge id; loops are in ascending order of that id.
    pub fn boundary_loops(&self) -> Vec<Vec<HalfedgeId>> {
        let mut seen = vec![false; self.n_halfedges()];
        let mut loops = Vec::new();
        for h in 0..self.n_halfedges() as u32 {
            if self.twin[h as usize] != NONE || seen[h as usize] {
                continue;
            }
            let mut l = Vec::new();
            let mut x = HalfedgeId(h);
            loop {
                seen[x.idx()] = true;
                l.push(x);
                match self.next_boundary(x) {
                    Some(n) if n.0 != h && l.len() < self.n_halfedges() => x = n,
                    _ => break,
                }
            }
            loops.push(l);
        }
        loops
    }

    /// The halfedge from `a` to `b`, if there is one (O(valence of `a`)). On the boundary
    /// only one direction of an edge exists. If the cut policy left several edges between
    /// `a` and `b`, the first in one-ring order.
    ///
    /// # Panics
    /// If `a` or `b` is out of range.
    pub fn find_halfedge(&self, a: VertexId, b: VertexId) -> Option<HalfedgeId> {
        assert!(b.idx() < self.n_vertices(), "vertex {b} out of range");
        self.outgoing_halfedges(a).find(|&h| self.head(h) == b)
    }
}

/// Outgoing halfedges of a vertex of a [`DirectedEdgeMesh`], counter-clockwise; see
/// [`DirectedEdgeMesh::outgoing_halfedges`]. Bounded by the number of halfedges.
#[derive(Clone, Debug)]
pub struct DeOutgoing<'m> {
    mesh: &'m DirectedEdgeMesh,
    start: u32,
    cur: u32,
    left: usize,
    last: u32,
}

impl Iterator for DeOutgoing<'_> {
    type Item = HalfedgeId;
    #[inline]
    fn next(&mut self) -> Option<HalfedgeId> {
        if self.cur == NONE {
            return None;
        }
        let h = self.cur;
        self.last = h;
        let n = self.mesh.twin[de_prev(h) as usize];
        self.left -= 1;
        self.cur = if n == self.start || n == NONE {
            NONE
        } else if self.left == 0 {
            debug_assert!(false, "vertex circulation did not close");
            NONE
        } else {
            n
        };
        Some(HalfedgeId(h))
    }
}
