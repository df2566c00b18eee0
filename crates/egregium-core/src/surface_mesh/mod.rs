//! The half-edge [`SurfaceMesh`]: connectivity only, as a struct of `u32` arrays.
//!
//! # Conventions
//!
//! ```text
//!            head(h)
//!              ^ \
//!   face(h)    |  \  next(h)
//!   on the     h   \
//!   left       |    v
//!            tail(h) <--- prev(h)
//! ```
//!
//! - A halfedge `h` runs from `tail(h)` to `head(h)`; its face lies on its left. Faces are
//!   wound as in the soup (counter-clockwise seen from outside for an outward-oriented soup),
//!   so `next` goes counter-clockwise around a face.
//! - The twin of `h` is `h ^ 1` and its edge is `h >> 1` (PMP, geometry-central): edge `e` has
//!   the halfedges `2e` and `2e + 1`. Halfedge `2e` belongs to the earliest face using the edge;
//!   `2e + 1` belongs to the other face or is a boundary halfedge, so boundary halfedges are
//!   always odd.
//! - Edges are numbered in order of first appearance: walking the faces in order, and each
//!   face's corners in order, an edge gets the next id when it is first met.
//! - Boundary halfedges (no face) run around each hole with the hole on their left, i.e.
//!   opposite to the faces' winding; `next` links them into closed boundary loops.
//! - A boundary vertex's outgoing halfedge is its outgoing boundary halfedge, so a one-ring
//!   walk starting there covers the whole fan and [`SurfaceMesh::is_boundary_vertex`] is O(1).
//! - Vertex and face ids equal the soup's for manifold input (see [`SurfaceMesh::from_soup`]).
//!
//! Positions are not stored: the mesh is connectivity only, and vertex `v`'s position is the
//! soup's `positions[mesh.vertex_origin(v)]`.

mod build;
mod manifold;
mod prefetch;
mod report;
#[cfg(test)]
mod tests;

pub(crate) use build::{
    FanGraph, ManifoldTriangles, NONE, OPEN, Prepared, match_edges, match_manifold_triangles,
    prepare, split_fans,
};
pub use report::{BuildReport, NonManifoldEdge, SkipReason, SkippedFace, WindingConflict};

use crate::error::Error;
use crate::ids::{EdgeId, FaceId, HalfedgeId, VertexId};
use crate::soup::PolygonSoup;

/// A half-edge mesh of polygons of any size (three corners or more): connectivity only.
///
/// Storage (all `u32`): per halfedge `next`, `prev`, `head` and `face`; per vertex one
/// outgoing halfedge; per face one halfedge; plus the origin maps of split vertices and, only
/// when faces were skipped, of faces. See [`SurfaceMesh::connectivity_bytes`].
///
/// Every accessor is O(1). Ids from another mesh, or out of range, are caller bugs: the
/// accessors panic on them (`# Panics` below means exactly this).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SurfaceMesh {
    he_next: Vec<u32>,
    he_prev: Vec<u32>,
    he_head: Vec<u32>,
    he_face: Vec<u32>,
    v_out: Vec<u32>,
    f_he: Vec<u32>,
    n_input_vertices: u32,
    /// Input vertex of each vertex appended by splitting (mesh id `n_input_vertices + i`).
    split_origin: Vec<u32>,
    /// Mesh face → soup face; empty when no face was skipped (identity).
    face_origin: Vec<u32>,
}

/// The fan pass's view of a half-edge mesh under construction.
struct HeFans<'a> {
    next: &'a mut [u32],
    prev: &'a mut [u32],
    head: &'a mut [u32],
    face: &'a [u32],
    out: &'a mut Vec<u32>,
}

impl FanGraph for HeFans<'_> {
    #[inline]
    fn prev(&self, h: u32) -> u32 {
        self.prev[h as usize]
    }
    #[inline]
    fn next(&self, h: u32) -> u32 {
        self.next[h as usize]
    }
    #[inline]
    fn twin(&self, h: u32) -> u32 {
        if self.face[(h ^ 1) as usize] == NONE {
            NONE
        } else {
            h ^ 1
        }
    }
    #[inline]
    fn set_member(&mut self, h: u32, w: u32) {
        let p = self.prev[h as usize];
        self.head[p as usize] = w;
    }
    #[inline]
    fn set_fan(&mut self, w: u32, start: Option<u32>, end: u32) {
        let out = match start {
            Some(s) => {
                // Boundary halfedges: in along the start, out along the end's predecessor.
                let b_in = s ^ 1;
                let b_out = self.prev[end as usize] ^ 1;
                self.next[b_in as usize] = b_out;
                self.prev[b_out as usize] = b_in;
                self.head[b_in as usize] = w;
                b_out
            }
            None => end,
        };
        if w as usize == self.out.len() {
            self.out.push(out);
        } else {
            self.out[w as usize] = out;
        }
    }
    fn n_ids(&self) -> usize {
        self.face.len()
    }
}

impl SurfaceMesh {
    /// Builds the half-edge mesh of a polygon soup and reports what it had to repair.
    ///
    /// Positions are not read (only their count): the mesh is connectivity only.
    ///
    /// # Policy (the result is always a valid oriented 2-manifold mesh with boundary)
    ///
    /// - **Skipped faces.** Polygons with fewer than three corners or with a repeated vertex
    ///   are left out and listed in [`BuildReport::skipped_faces`]. The kept faces keep their
    ///   soup order; [`face_origin`](Self::face_origin) maps a mesh face to its soup face and is
    ///   the identity when nothing was skipped.
    /// - **Winding conflicts.** If exactly two faces traverse an edge in the same direction,
    ///   the edge is cut: each face gets its own boundary edge
    ///   ([`BuildReport::winding_conflicts`]).
    /// - **Non-manifold edges.** If more than two faces share an edge, the first face (in face
    ///   order) and the first later face of opposite direction keep the edge; every other face
    ///   gets its own copy, a boundary edge ([`BuildReport::non_manifold_edges`]).
    /// - **Non-manifold vertices.** A vertex whose faces form several fans (a bowtie, or after
    ///   the cuts above) is split into one vertex per fan. The fan holding the vertex's first
    ///   corner in face order keeps the input id; the other fans get new ids after all input
    ///   vertices, in the order of their first corners ([`BuildReport::non_manifold_vertices`],
    ///   [`vertex_origin`](Self::vertex_origin)).
    /// - **Unreferenced vertices** are kept as isolated vertices (no outgoing halfedge).
    ///
    /// A cut edge whose endpoints stay connected through other edges leaves two edges between
    /// the same two vertices (a multi-edge); everything else about the mesh stays valid.
    ///
    /// So an input vertex that is manifold keeps its id, and a manifold soup gives a mesh
    /// whose vertex and face ids are the soup's, each face starting at the soup polygon's
    /// first corner ([`face_halfedge`](Self::face_halfedge) leaves corner 0).
    ///
    /// Cost: O(corners) time with sequential passes and a counting sort (no hashing). A
    /// triangle soup without defects takes a fast path whose temporaries become the result's
    /// arrays (about 1 byte per vertex and 4 per boundary corner beyond the result, plus room
    /// for 8√V + 64 boundary halfedges, reserved untouched and given back); the general
    /// path's temporaries are about 16 bytes per corner. The result's arrays hold no spare
    /// capacity.
    ///
    /// # Errors
    ///
    /// The soup's structural defects, which no policy can repair: [`Error::BadOffsets`],
    /// [`Error::IndexOutOfRange`] (naming the face), and [`Error::TooLarge`] when the corners
    /// or vertices exceed the 32-bit id range (2³¹ corners).
    pub fn from_soup(soup: &PolygonSoup) -> Result<(SurfaceMesh, BuildReport), Error> {
        let mut prep = prepare(soup)?;
        if prep.all_triangles
            && let Some(m) = match_manifold_triangles(&mut prep)
        {
            return Ok(Self::from_manifold_triangles(prep, m));
        }
        Ok(Self::from_prepared(prep))
    }

    /// [`from_soup`](Self::from_soup) without the fast path (tests compare the two).
    #[cfg(test)]
    pub(crate) fn from_soup_general(
        soup: &PolygonSoup,
    ) -> Result<(SurfaceMesh, BuildReport), Error> {
        Ok(Self::from_prepared(prepare(soup)?))
    }

    /// The general build: sort-based twin matching with the cut policy, then the fan pass.
    fn from_prepared(mut prep: Prepared<'_>) -> (SurfaceMesh, BuildReport) {
        let n_corners = prep.indices.len();
        // Corner → partner corner (NONE: boundary or cut). `match_edges` emits every corner
        // exactly once, so zeroed memory (no memset) will do.
        let mut corner_he = vec![0u32; n_corners];
        let mut n_edges = 0u32;
        match_edges(&mut prep, |c, p| {
            corner_he[c as usize] = p;
            if p != NONE {
                corner_he[p as usize] = c;
            }
            n_edges += 1;
        });
        let n_he = 2 * n_edges as usize;
        // Every halfedge's next, prev and head are written below (face halfedges in the face
        // pass, boundary ones in the fan pass), and its face in the face pass (NONE for the
        // twin of an unpaired corner): zeroed memory needs no memset.
        let mut next = vec![0u32; n_he];
        let mut prev = vec![0u32; n_he];
        let mut head = vec![0u32; n_he];
        let mut face = vec![0u32; n_he];
        let n_f = prep.n_faces();
        let mut f_he = vec![0u32; n_f];
        let mut out = vec![NONE; prep.n_vertices as usize];
        {
            // Edges are numbered in order of first appearance (faces in order, corners in
            // order), so that this pass writes the halfedge arrays almost sequentially. A
            // corner whose partner comes later marks the partner's slot with ASSIGNED | e; the
            // slot of each visited corner then holds its halfedge.
            const ASSIGNED: u32 = 1 << 31;
            let idx = &prep.indices[..];
            let mut e_next = 0u32;
            let mut number = |corner_he: &mut [u32], face: &mut [u32], c: usize| -> u32 {
                let v = corner_he[c];
                let h = if v == NONE {
                    face[(2 * e_next + 1) as usize] = NONE;
                    e_next += 1;
                    2 * (e_next - 1)
                } else if v & ASSIGNED != 0 {
                    2 * (v & !ASSIGNED) + 1
                } else {
                    corner_he[v as usize] = ASSIGNED | e_next;
                    e_next += 1;
                    2 * (e_next - 1)
                };
                corner_he[c] = h;
                h
            };
            if prep.all_triangles {
                for (f, (t, fh)) in idx.chunks_exact(3).zip(f_he.iter_mut()).enumerate() {
                    let c = 3 * f;
                    let h0 = number(&mut corner_he, &mut face, c);
                    let h1 = number(&mut corner_he, &mut face, c + 1);
                    let h2 = number(&mut corner_he, &mut face, c + 2);
                    for (h, hn, hp, v) in
                        [(h0, h1, h2, t[1]), (h1, h2, h0, t[2]), (h2, h0, h1, t[0])]
                    {
                        let h = h as usize;
                        head[h] = v;
                        face[h] = f as u32;
                        next[h] = hn;
                        prev[h] = hp;
                    }
                    *fh = h0;
                }
            } else {
                for (f, w) in prep.offsets.windows(2).enumerate() {
                    let (s, e) = (w[0] as usize, w[1] as usize);
                    for c in s..e {
                        number(&mut corner_he, &mut face, c);
                    }
                    let mut hp = corner_he[e - 1];
                    for c in s..e {
                        let h = corner_he[c];
                        let hn = if c + 1 == e { idx[s] } else { idx[c + 1] };
                        head[h as usize] = hn;
                        face[h as usize] = f as u32;
                        prev[h as usize] = hp;
                        next[hp as usize] = h;
                        hp = h;
                    }
                    f_he[f] = corner_he[s];
                }
            }
            debug_assert_eq!(e_next, n_edges);
        }
        let split_origin = {
            let mut g = HeFans {
                next: &mut next,
                prev: &mut prev,
                head: &mut head,
                face: &face,
                out: &mut out,
            };
            split_fans(&mut g, &mut prep, |c| corner_he[c as usize])
        };
        drop(corner_he);
        prep.report.n_split_vertices = split_origin.len();
        let mesh = SurfaceMesh {
            he_next: next,
            he_prev: prev,
            he_head: head,
            he_face: face,
            v_out: out,
            f_he,
            n_input_vertices: prep.n_vertices,
            split_origin,
            face_origin: std::mem::take(&mut prep.face_origin),
        };
        (mesh, prep.report)
    }

    // ----- counts and ranges -----

    /// Number of vertices: the input vertices (isolated ones included) plus those appended by
    /// splitting non-manifold vertices.
    #[inline]
    pub fn n_vertices(&self) -> usize {
        self.v_out.len()
    }

    /// Number of input (soup) vertices; mesh vertices `0..n_input_vertices()` are the input
    /// vertices with the same ids.
    #[inline]
    pub fn n_input_vertices(&self) -> usize {
        self.n_input_vertices as usize
    }

    /// Number of halfedges (twice the number of edges).
    #[inline]
    pub fn n_halfedges(&self) -> usize {
        self.he_next.len()
    }

    /// Number of edges.
    #[inline]
    pub fn n_edges(&self) -> usize {
        self.he_next.len() / 2
    }

    /// Number of faces.
    #[inline]
    pub fn n_faces(&self) -> usize {
        self.f_he.len()
    }

    /// Euler characteristic `V − E + F`, isolated vertices included (each adds 1).
    pub fn euler_characteristic(&self) -> i64 {
        self.n_vertices() as i64 - self.n_edges() as i64 + self.n_faces() as i64
    }

    /// All vertex ids, ascending.
    pub fn vertices(&self) -> impl ExactSizeIterator<Item = VertexId> + use<> {
        (0..self.n_vertices() as u32).map(VertexId)
    }

    /// All halfedge ids, ascending.
    pub fn halfedges(&self) -> impl ExactSizeIterator<Item = HalfedgeId> + use<> {
        (0..self.n_halfedges() as u32).map(HalfedgeId)
    }

    /// All edge ids, ascending.
    pub fn edges(&self) -> impl ExactSizeIterator<Item = EdgeId> + use<> {
        (0..self.n_edges() as u32).map(EdgeId)
    }

    /// All face ids, ascending.
    pub fn faces(&self) -> impl ExactSizeIterator<Item = FaceId> + use<> {
        (0..self.n_faces() as u32).map(FaceId)
    }

    // ----- halfedge navigation -----

    /// The next halfedge around the face (or boundary loop) of `h`.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn next(&self, h: HalfedgeId) -> HalfedgeId {
        HalfedgeId(self.he_next[h.idx()])
    }

    /// The previous halfedge around the face (or boundary loop) of `h`.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn prev(&self, h: HalfedgeId) -> HalfedgeId {
        HalfedgeId(self.he_prev[h.idx()])
    }

    /// The opposite halfedge, `h ^ 1`. Every halfedge has one (on the boundary it is a
    /// boundary halfedge).
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn twin(&self, h: HalfedgeId) -> HalfedgeId {
        assert!(h.idx() < self.n_halfedges(), "halfedge {h} out of range");
        HalfedgeId(h.0 ^ 1)
    }

    /// The vertex `h` points to.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn head(&self, h: HalfedgeId) -> VertexId {
        VertexId(self.he_head[h.idx()])
    }

    /// The vertex `h` leaves (the head of its twin).
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn tail(&self, h: HalfedgeId) -> VertexId {
        assert!(h.idx() < self.n_halfedges(), "halfedge {h} out of range");
        VertexId(self.he_head[(h.0 ^ 1) as usize])
    }

    /// The face on the left of `h`, `None` for a boundary halfedge.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn face(&self, h: HalfedgeId) -> Option<FaceId> {
        let f = self.he_face[h.idx()];
        (f != NONE).then_some(FaceId(f))
    }

    /// The edge of `h`, `h >> 1`.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn edge(&self, h: HalfedgeId) -> EdgeId {
        assert!(h.idx() < self.n_halfedges(), "halfedge {h} out of range");
        EdgeId(h.0 >> 1)
    }

    /// The two halfedges of edge `e`: `[2e, 2e + 1]`. The first always has a face.
    ///
    /// # Panics
    /// If `e` is out of range.
    #[inline]
    pub fn edge_halfedges(&self, e: EdgeId) -> [HalfedgeId; 2] {
        assert!(e.idx() < self.n_edges(), "edge {e} out of range");
        [HalfedgeId(2 * e.0), HalfedgeId(2 * e.0 + 1)]
    }

    /// The endpoints of edge `e`: tail and head of its halfedge `2e`.
    ///
    /// # Panics
    /// If `e` is out of range.
    #[inline]
    pub fn edge_vertices(&self, e: EdgeId) -> [VertexId; 2] {
        let h = self.edge_halfedges(e)[0];
        [self.tail(h), self.head(h)]
    }

    /// An outgoing halfedge of `v`: its outgoing boundary halfedge if `v` is on the boundary;
    /// `None` for an isolated vertex.
    ///
    /// # Panics
    /// If `v` is out of range.
    #[inline]
    pub fn vertex_halfedge(&self, v: VertexId) -> Option<HalfedgeId> {
        let h = self.v_out[v.idx()];
        (h != NONE).then_some(HalfedgeId(h))
    }

    /// The halfedge of face `f` that leaves the face's first corner (corner 0 of the soup
    /// polygon) and goes to corner 1.
    ///
    /// # Panics
    /// If `f` is out of range.
    #[inline]
    pub fn face_halfedge(&self, f: FaceId) -> HalfedgeId {
        HalfedgeId(self.f_he[f.idx()])
    }

    /// Whether `h` has no face.
    ///
    /// # Panics
    /// If `h` is out of range.
    #[inline]
    pub fn is_boundary_halfedge(&self, h: HalfedgeId) -> bool {
        self.he_face[h.idx()] == NONE
    }

    /// Whether `v` lies on the boundary (O(1): its outgoing halfedge is a boundary one).
    /// Isolated vertices are not boundary vertices.
    ///
    /// # Panics
    /// If `v` is out of range.
    #[inline]
    pub fn is_boundary_vertex(&self, v: VertexId) -> bool {
        self.vertex_halfedge(v)
            .is_some_and(|h| self.is_boundary_halfedge(h))
    }

    /// Whether `e` has a boundary halfedge (only one face).
    ///
    /// # Panics
    /// If `e` is out of range.
    #[inline]
    pub fn is_boundary_edge(&self, e: EdgeId) -> bool {
        self.is_boundary_halfedge(self.edge_halfedges(e)[1])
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

    /// The input (soup) vertex that mesh vertex `v` came from: `v` itself for
    /// `v < n_input_vertices()`, the split vertex's input vertex otherwise.
    ///
    /// # Panics
    /// If `v` is out of range.
    #[inline]
    pub fn vertex_origin(&self, v: VertexId) -> VertexId {
        if v.0 < self.n_input_vertices {
            v
        } else {
            VertexId(self.split_origin[(v.0 - self.n_input_vertices) as usize])
        }
    }

    /// The map mesh vertex → input vertex as a vector (`n_vertices()` entries).
    pub fn vertex_origins(&self) -> Vec<VertexId> {
        self.vertices().map(|v| self.vertex_origin(v)).collect()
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

    /// Bytes held by the connectivity: `4 × (4 H + V + F)` for `H` halfedges, `V` vertices
    /// and `F` faces, plus 4 bytes per split vertex, plus 4 bytes per face when faces were
    /// skipped. For a closed triangle mesh (`H = 3F`, `V ≈ F/2`) this is about 54 bytes per
    /// triangle.
    pub fn connectivity_bytes(&self) -> usize {
        4 * (self.he_next.len()
            + self.he_prev.len()
            + self.he_head.len()
            + self.he_face.len()
            + self.v_out.len()
            + self.f_he.len()
            + self.split_origin.len()
            + self.face_origin.len())
    }

    /// Bytes allocated beyond [`connectivity_bytes`](Self::connectivity_bytes) (capacity
    /// minus length of each array): what a build's growth left behind.
    #[cfg(test)]
    pub(crate) fn spare_capacity_bytes(&self) -> usize {
        [
            &self.he_next,
            &self.he_prev,
            &self.he_head,
            &self.he_face,
            &self.v_out,
            &self.f_he,
            &self.split_origin,
            &self.face_origin,
        ]
        .iter()
        .map(|v| 4 * (v.capacity() - v.len()))
        .sum()
    }

    // ----- iterators -----

    /// The outgoing halfedges of `v`, counter-clockwise (`h → twin(prev(h))`), starting at
    /// [`vertex_halfedge`](Self::vertex_halfedge): for a boundary vertex the outgoing boundary
    /// halfedge comes first and the walk then covers the whole fan. Empty for an isolated
    /// vertex.
    ///
    /// # Panics
    /// If `v` is out of range.
    pub fn outgoing_halfedges(&self, v: VertexId) -> OutgoingHalfedges<'_> {
        let start = self.v_out[v.idx()];
        OutgoingHalfedges {
            mesh: self,
            start,
            cur: start,
            left: self.n_halfedges(),
        }
    }

    /// The neighbouring vertices of `v` (heads of its outgoing halfedges), in the order of
    /// [`outgoing_halfedges`](Self::outgoing_halfedges). A boundary vertex's first neighbour
    /// is the head of its outgoing boundary halfedge.
    ///
    /// # Panics
    /// If `v` is out of range.
    pub fn vertex_vertices(&self, v: VertexId) -> impl Iterator<Item = VertexId> + '_ {
        self.outgoing_halfedges(v).map(|h| self.head(h))
    }

    /// The faces around `v` (on the left of its outgoing halfedges), counter-clockwise in the
    /// order of [`outgoing_halfedges`](Self::outgoing_halfedges), the boundary gap skipped.
    ///
    /// # Panics
    /// If `v` is out of range.
    pub fn vertex_faces(&self, v: VertexId) -> impl Iterator<Item = FaceId> + '_ {
        self.outgoing_halfedges(v).filter_map(|h| self.face(h))
    }

    /// Number of edges at `v` (0 for an isolated vertex).
    ///
    /// # Panics
    /// If `v` is out of range.
    pub fn valence(&self, v: VertexId) -> usize {
        self.outgoing_halfedges(v).count()
    }

    /// The halfedges of face `f` in winding order, starting at
    /// [`face_halfedge`](Self::face_halfedge) (the one leaving corner 0).
    ///
    /// # Panics
    /// If `f` is out of range.
    pub fn face_halfedges(&self, f: FaceId) -> HalfedgeLoop<'_> {
        self.halfedge_loop(self.face_halfedge(f))
    }

    /// The corners of face `f`, in the soup polygon's order starting at its first corner
    /// (mapped through [`vertex_origin`](Self::vertex_origin) they equal the soup polygon).
    ///
    /// # Panics
    /// If `f` is out of range.
    pub fn face_vertices(&self, f: FaceId) -> impl Iterator<Item = VertexId> + '_ {
        self.face_halfedges(f).map(|h| self.tail(h))
    }

    /// The faces across the edges of `f`, in the order of
    /// [`face_halfedges`](Self::face_halfedges); boundary edges are skipped. A face appears
    /// once per shared edge.
    ///
    /// # Panics
    /// If `f` is out of range.
    pub fn face_faces(&self, f: FaceId) -> impl Iterator<Item = FaceId> + '_ {
        self.face_halfedges(f)
            .filter_map(|h| self.face(HalfedgeId(h.0 ^ 1)))
    }

    /// Number of corners of face `f`.
    ///
    /// # Panics
    /// If `f` is out of range.
    pub fn face_degree(&self, f: FaceId) -> usize {
        self.face_halfedges(f).count()
    }

    /// The halfedges reached from `h` by `next` until `h` comes back: a face loop for a face
    /// halfedge, a boundary loop for a boundary halfedge.
    ///
    /// # Panics
    /// If `h` is out of range.
    pub fn halfedge_loop(&self, h: HalfedgeId) -> HalfedgeLoop<'_> {
        assert!(h.idx() < self.n_halfedges(), "halfedge {h} out of range");
        HalfedgeLoop {
            mesh: self,
            start: h.0,
            cur: h.0,
            left: self.n_halfedges(),
        }
    }

    /// All boundary loops, each as its boundary halfedges in `next` order (the hole on their
    /// left; the vertices of a loop are the halfedges' heads, or tails). Each loop starts at
    /// its smallest halfedge id; loops are in ascending order of that id.
    pub fn boundary_loops(&self) -> Vec<Vec<HalfedgeId>> {
        let mut seen = vec![false; self.n_halfedges()];
        let mut loops = Vec::new();
        // Boundary halfedges are odd.
        for h in (1..self.n_halfedges() as u32).step_by(2) {
            if self.he_face[h as usize] != NONE || seen[h as usize] {
                continue;
            }
            let l: Vec<HalfedgeId> = self.halfedge_loop(HalfedgeId(h)).collect();
            for x in &l {
                seen[x.idx()] = true;
            }
            loops.push(l);
        }
        loops
    }

    /// The halfedge from `a` to `b`, if they are joined by an edge (O(valence of `a`)). If the
    /// cut policy left several edges between `a` and `b`, the first in one-ring order.
    ///
    /// # Panics
    /// If `a` or `b` is out of range.
    pub fn find_halfedge(&self, a: VertexId, b: VertexId) -> Option<HalfedgeId> {
        assert!(b.idx() < self.n_vertices(), "vertex {b} out of range");
        self.outgoing_halfedges(a).find(|&h| self.head(h) == b)
    }
}

/// Outgoing halfedges of a vertex, counter-clockwise; see
/// [`SurfaceMesh::outgoing_halfedges`]. Bounded by the number of halfedges.
#[derive(Clone, Debug)]
pub struct OutgoingHalfedges<'m> {
    mesh: &'m SurfaceMesh,
    start: u32,
    cur: u32,
    left: usize,
}

impl Iterator for OutgoingHalfedges<'_> {
    type Item = HalfedgeId;
    #[inline]
    fn next(&mut self) -> Option<HalfedgeId> {
        if self.cur == NONE {
            return None;
        }
        let h = self.cur;
        let n = self.mesh.he_prev[h as usize] ^ 1;
        self.left -= 1;
        self.cur = if n == self.start {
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

/// Halfedges following `next` around a face or boundary loop; see
/// [`SurfaceMesh::halfedge_loop`]. Bounded by the number of halfedges.
#[derive(Clone, Debug)]
pub struct HalfedgeLoop<'m> {
    mesh: &'m SurfaceMesh,
    start: u32,
    cur: u32,
    left: usize,
}

impl Iterator for HalfedgeLoop<'_> {
    type Item = HalfedgeId;
    #[inline]
    fn next(&mut self) -> Option<HalfedgeId> {
        if self.cur == NONE {
            return None;
        }
        let h = self.cur;
        let n = self.mesh.he_next[h as usize];
        self.left -= 1;
        self.cur = if n == self.start {
            NONE
        } else if self.left == 0 {
            debug_assert!(false, "halfedge loop did not close");
            NONE
        } else {
            n
        };
        Some(HalfedgeId(h))
    }
}
