//! The [`Geometry`] cache: a triangle mesh's connectivity and positions, borrowed, with the
//! elementary quantities filled in lazily; and [`TriangleMesh`], an owned triangle mesh built
//! from a polygon soup.
//!
//! # Two vertex spaces
//!
//! A soup's vertex may be non-manifold: the half-edge build then splits it into one mesh
//! vertex per fan ([`SurfaceMesh::from_soup`]). Every per-vertex quantity of a [`Geometry`]
//! lives in one of two [`VertexSpace`]s:
//!
//! - [`VertexSpace::File`] (what [`Geometry::new`] gives): one row per vertex of the file, in
//!   loading order. Operators are sums of element matrices over the triangles, as libigl's
//!   `cotmatrix` and `massmatrix` on the same file, so a pinched vertex is one vertex.
//! - [`VertexSpace::Split`] ([`Geometry::split`]): one row per half-edge mesh vertex, each fan
//!   of a split vertex a vertex of its own (ids after the file's), for algorithms that need a
//!   manifold. On a mesh where nothing was split the two coincide.

use std::borrow::Cow;
use std::cell::OnceCell;

use egregium_core::{BuildReport, FaceId, HalfedgeId, PolygonSoup, SurfaceMesh, VertexId};

use crate::error::{Error, check_position};
use crate::laplacian::{self, MassKind};
use crate::normals::{self, NormalWeighting, VertexNormals};
use crate::sparse::SparseMatrix;

/// A face is treated as degenerate when `|e1 × e2| ≤ DEGENERATE_REL · |e1| |e2|` for two of
/// its edges: the sine of its angle is within a few rounding errors of zero, so its normal
/// direction and its cotangents are rounding noise. Relative, so it does not change under
/// uniform scaling. Public for the users of [`laplacian::mixed_voronoi_corners`].
pub const DEGENERATE_REL: f64 = 8.0 * f64::EPSILON;

pub(crate) use egregium_core::vec3::{cross, dot, norm, sub};

/// Per-face quantities computed in one pass (they share the edge vectors).
#[derive(Clone, Debug)]
pub(crate) struct FaceData {
    /// Area of each face.
    pub area: Vec<f64>,
    /// Unit normal (right-hand rule on the winding); `[0, 0, 0]` for degenerate faces.
    pub normal: Vec<[f64; 3]>,
    /// Cotangent of the angle at each corner; 0 for degenerate faces.
    pub cot: Vec<[f64; 3]>,
    /// Whether the face is degenerate (see [`Geometry::degenerate_faces`]).
    pub degenerate: Vec<bool>,
}

/// Which vertices the per-vertex quantities of a [`Geometry`] are indexed by (see the
/// module documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum VertexSpace {
    /// The file's vertices, in loading order (the default).
    #[default]
    File,
    /// The half-edge mesh's vertices: split non-manifold fans are vertices of their own.
    Split,
}

/// Derived geometry of a triangle mesh: the mesh and its positions are borrowed, every
/// quantity is computed on first use and cached (`OnceCell`). Because the borrow lasts as long
/// as the `Geometry`, the positions cannot change under a filled cache; to edit, drop it.
///
/// # Conventions
///
/// - Positions are the file's: one per input vertex of the [`TriangleMesh`], in loading
///   order (`soup.positions`). Per-vertex results are indexed the same way
///   ([`VertexSpace::File`]); [`split`](Self::split) gives the same geometry over the
///   half-edge mesh's vertices.
/// - Faces are the half-edge mesh's faces (the soup's fan triangles, without the skipped
///   ones: [`SurfaceMesh::face_origin`]). Corner `k ∈ {0,1,2}` of face `f` is the tail of its
///   `k`-th halfedge, starting at [`SurfaceMesh::face_halfedge`] (for a manifold soup: the
///   soup triangle's `k`-th corner). The halfedge opposite corner `k` is the face's
///   `(k+1) % 3`-th halfedge. Edges are the mesh's ([`egregium_core::EdgeId`]).
/// - Face normals follow the winding (right-hand rule); outward for an outward-oriented mesh.
/// - A face is *degenerate* when the sine of its angle between two edges is within a few
///   rounding errors of zero (`|e1 × e2| ≤ 8ε |e1||e2|`, invariant under scaling). Degenerate
///   faces keep their (tiny) area but contribute nothing to normals, cotangents, the
///   Laplacian, or the Voronoi part of the mass (their area goes to their corners by thirds),
///   so no infinite or NaN cotangent ever enters a result.
#[derive(Debug)]
pub struct Geometry<'m> {
    mesh: &'m SurfaceMesh,
    /// Positions of this space's vertices: the file's (borrowed), or per mesh vertex.
    positions: Cow<'m, [[f64; 3]]>,
    space: VertexSpace,
    /// Vertices of each face in this space, corners in the order above.
    tri: Vec<[u32; 3]>,
    /// Halfedges of each face, `tri_he[f][k]` leaving corner `k`.
    tri_he: Vec<[u32; 3]>,
    face_data: OnceCell<FaceData>,
    edge_lengths: OnceCell<Vec<f64>>,
    corner_angles: OnceCell<Vec<[f64; 3]>>,
    edge_cotan_weights: OnceCell<Vec<f64>>,
    vertex_normals: [OnceCell<VertexNormals>; 3],
    vertex_areas: [OnceCell<Vec<f64>>; 2],
    cotan_laplacian: OnceCell<SparseMatrix>,
    boundary: OnceCell<Vec<bool>>,
    /// The split-space geometry of a file-space one whose mesh split vertices.
    split: OnceCell<Box<Geometry<'m>>>,
    /// Whether the half-edge build cut sides two faces traverse the same way.
    winding_conflicts: bool,
}

impl<'m> Geometry<'m> {
    /// The geometry of `mesh` with the file's `positions` (one per input vertex, in loading
    /// order: the soup's), in [`VertexSpace::File`].
    ///
    /// Cost: one pass over the faces (their corner and halfedge ids are gathered once).
    ///
    /// # Errors
    /// [`Error::PositionCount`] if `positions` does not have one entry per input vertex,
    /// [`Error::NonFinitePosition`] naming the lowest-numbered vertex in a face with a NaN
    /// or infinite coordinate, [`Error::CoordinateTooLarge`] for one beyond
    /// ±[`MAX_COORDINATE`](crate::MAX_COORDINATE) (vertices in no face may hold anything: no
    /// quantity reads them).
    pub fn new(mesh: &'m TriangleMesh, positions: &'m [[f64; 3]]) -> Result<Self, Error> {
        let m = &mesh.mesh;
        if positions.len() != m.n_input_vertices() {
            return Err(Error::PositionCount {
                expected: m.n_input_vertices(),
                found: positions.len(),
            });
        }
        // Where nothing was split the mesh's ids are the file's: no map to look up.
        let (tri, tri_he) = if m.n_vertices() == m.n_input_vertices() {
            gather_triangles(m, |v| v.0)?
        } else {
            gather_triangles(m, |v| m.vertex_origin(v).0)?
        };
        check_face_positions(m, positions)?;
        let mut g = Self::from_parts(m, Cow::Borrowed(positions), VertexSpace::File, tri, tri_he);
        g.winding_conflicts = !mesh.report.winding_conflicts.is_empty();
        Ok(g)
    }

    /// The triangle mesh of this geometry's triangles with the winding made consistent
    /// (see `orient.rs`), when the file's is not: the curvature estimators run on its fans,
    /// which the file's winding conflicts would cut. `None` when there is no conflict (or
    /// in the split space, which is the mesh's own).
    pub(crate) fn consistently_wound(&self) -> Option<TriangleMesh> {
        if !self.winding_conflicts || self.space != VertexSpace::File {
            return None;
        }
        let flips = crate::orient::consistent_flips(&self.tri, self.face_areas());
        let tris: Vec<[u32; 3]> = self
            .tri
            .iter()
            .zip(&flips)
            .map(|(&[a, b, c], &f)| if f { [a, c, b] } else { [a, b, c] })
            .collect();
        let soup = PolygonSoup::from_triangles(self.positions.to_vec(), &tris);
        TriangleMesh::from_soup(&soup).ok()
    }

    fn from_parts(
        mesh: &'m SurfaceMesh,
        positions: Cow<'m, [[f64; 3]]>,
        space: VertexSpace,
        tri: Vec<[u32; 3]>,
        tri_he: Vec<[u32; 3]>,
    ) -> Self {
        Self {
            mesh,
            positions,
            space,
            tri,
            tri_he,
            face_data: OnceCell::new(),
            edge_lengths: OnceCell::new(),
            corner_angles: OnceCell::new(),
            edge_cotan_weights: OnceCell::new(),
            vertex_normals: Default::default(),
            vertex_areas: Default::default(),
            cotan_laplacian: OnceCell::new(),
            boundary: OnceCell::new(),
            split: OnceCell::new(),
            winding_conflicts: false,
        }
    }

    /// The same geometry over the half-edge mesh's vertices ([`VertexSpace::Split`]): each
    /// fan of a split non-manifold vertex is a vertex of its own, with the mesh's ids (the
    /// file's vertices first, split fans after them, see [`SurfaceMesh::vertex_origin`]).
    /// For algorithms that need a manifold neighbourhood at every vertex. `self` when this
    /// already is the split space or the mesh split nothing (then the spaces coincide).
    ///
    /// Cost, when the spaces differ: a copy of the positions per mesh vertex and, on first
    /// use of each, the split geometry's own caches (face quantities are computed again).
    pub fn split(&self) -> &Geometry<'m> {
        if self.space == VertexSpace::Split || !self.has_split_vertices() {
            return self;
        }
        self.split.get_or_init(|| {
            let m = self.mesh;
            let n_in = m.n_input_vertices();
            let mut p = self.positions[..n_in].to_vec();
            p.extend(
                (n_in..m.n_vertices())
                    .map(|v| self.positions[m.vertex_origin(VertexId(v as u32)).idx()]),
            );
            let tri = self
                .tri_he
                .iter()
                .map(|he| he.map(|h| m.tail(HalfedgeId(h)).0))
                .collect();
            Box::new(Self::from_parts(
                m,
                Cow::Owned(p),
                VertexSpace::Split,
                tri,
                self.tri_he.clone(),
            ))
        })
    }

    /// Which vertices the per-vertex quantities are indexed by.
    #[inline]
    pub fn vertex_space(&self) -> VertexSpace {
        self.space
    }

    /// Whether the half-edge build split some non-manifold vertex into fans (then the
    /// [`VertexSpace`]s differ).
    #[inline]
    pub fn has_split_vertices(&self) -> bool {
        self.mesh.n_vertices() != self.mesh.n_input_vertices()
    }

    /// The vertex of this space that mesh vertex `v` belongs to: `v` itself in the split
    /// space, its input vertex in the file space.
    #[inline]
    pub fn vertex_of(&self, v: VertexId) -> VertexId {
        match self.space {
            VertexSpace::File => self.mesh.vertex_origin(v),
            VertexSpace::Split => v,
        }
    }

    /// Whether each vertex of this space lies on the boundary: it is an end of an edge of
    /// this space (a pair of its vertices joined by a triangle side) that exactly one
    /// triangle holds, as libigl's `boundary_facets` on the file in [`VertexSpace::File`].
    /// The operators sum the triangles at such a pair, so a side that the half-edge build
    /// cut (a face wound against its neighbours, a non-manifold edge) is on the boundary
    /// only if one triangle holds it in all; a pinched vertex is on it if one of its fans is
    /// open.
    ///
    /// Cost: one pass over the mesh's boundary edges, and where there are some one pass
    /// over the edges (each looked up among them).
    pub fn boundary_vertices(&self) -> &[bool] {
        self.boundary.get_or_init(|| {
            let m = self.mesh;
            let ends = |e: egregium_core::EdgeId| {
                let [a, b] = m.edge_vertices(e).map(|v| self.vertex_of(v).0);
                (a.min(b), a.max(b))
            };
            // Candidates: the pairs of the mesh's one-face edges, sorted.
            let mut one: Vec<(u32, u32)> = m
                .edges()
                .filter(|&e| m.is_boundary_edge(e))
                .map(ends)
                .collect();
            let mut b = vec![false; self.n_vertices()];
            if one.is_empty() {
                return b;
            }
            one.sort_unstable();
            // Faces at each candidate pair, over every mesh edge that lands on it.
            let mut faces = vec![0u32; one.len()];
            let mut touched = vec![false; self.n_vertices()];
            for &(x, _) in &one {
                touched[x as usize] = true;
            }
            for e in m.edges() {
                let key = ends(e);
                if !touched[key.0 as usize] {
                    continue;
                }
                let i = one.partition_point(|k| *k < key);
                if one.get(i) == Some(&key) {
                    let n = m
                        .edge_halfedges(e)
                        .iter()
                        .filter(|&&h| m.face(h).is_some())
                        .count();
                    faces[i] += n as u32;
                }
            }
            // A pair that several one-face edges land on (a cut side) is counted at its
            // first entry in `one` (where `partition_point` finds it); the others stay 0.
            for (i, &(x, y)) in one.iter().enumerate() {
                if faces[i] == 1 {
                    b[x as usize] = true;
                    b[y as usize] = true;
                }
            }
            b
        })
    }

    /// Whether each vertex of this space has a face (isolated: referenced by no face the
    /// mesh kept).
    pub fn vertex_in_face(&self) -> Vec<bool> {
        let mut r = vec![false; self.n_vertices()];
        for t in &self.tri {
            for &v in t {
                r[v as usize] = true;
            }
        }
        r
    }

    /// The borrowed half-edge mesh (its vertex ids are the split space's; map them with
    /// [`vertex_of`](Self::vertex_of)).
    #[inline]
    pub fn mesh(&self) -> &'m SurfaceMesh {
        self.mesh
    }

    /// The positions of this space's vertices (the file's in [`VertexSpace::File`]).
    #[inline]
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    /// Number of vertices of this space.
    #[inline]
    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }

    /// The three corner vertices (ids of this space) of every face (see the type's corner
    /// convention).
    #[inline]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.tri
    }

    /// The three halfedges of every face, the `k`-th leaving corner `k`.
    #[inline]
    pub fn triangle_halfedges(&self) -> &[[u32; 3]] {
        &self.tri_he
    }

    pub(crate) fn face_data(&self) -> &FaceData {
        self.face_data.get_or_init(|| {
            let n = self.tri.len();
            let mut d = FaceData {
                area: Vec::with_capacity(n),
                normal: Vec::with_capacity(n),
                cot: Vec::with_capacity(n),
                degenerate: Vec::with_capacity(n),
            };
            let p = &*self.positions;
            for t in &self.tri {
                let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
                let (ab, bc, ca) = (sub(b, a), sub(c, b), sub(a, c));
                let nv = cross(ab, sub(c, a));
                let dn = norm(nv);
                let (lab, lca) = (dot(ab, ab), dot(ca, ca));
                d.area.push(0.5 * dn);
                // |ab|·|ca| as a product of roots: no overflow before the coordinates do.
                if dn <= DEGENERATE_REL * (lab.sqrt() * lca.sqrt()) || dn == 0.0 {
                    d.normal.push([0.0; 3]);
                    d.cot.push([0.0; 3]);
                    d.degenerate.push(true);
                } else {
                    let inv = 1.0 / dn;
                    d.normal.push([nv[0] * inv, nv[1] * inv, nv[2] * inv]);
                    // cot at a corner = (u·v) / |u × v|, with |u × v| = dn for every corner.
                    d.cot
                        .push([-dot(ab, ca) * inv, -dot(bc, ab) * inv, -dot(ca, bc) * inv]);
                    d.degenerate.push(false);
                }
            }
            d
        })
    }

    /// Area of every face.
    pub fn face_areas(&self) -> &[f64] {
        &self.face_data().area
    }

    /// Total surface area (sum of the face areas).
    pub fn surface_area(&self) -> f64 {
        self.face_areas().iter().sum()
    }

    /// Unit normal of every face (right-hand rule on the winding); `[0, 0, 0]` for a
    /// degenerate face (listed by [`degenerate_faces`](Self::degenerate_faces)).
    pub fn face_normals(&self) -> &[[f64; 3]] {
        &self.face_data().normal
    }

    /// The degenerate faces (see the type's conventions), ascending.
    pub fn degenerate_faces(&self) -> Vec<FaceId> {
        self.face_data()
            .degenerate
            .iter()
            .enumerate()
            .filter(|(_, d)| **d)
            .map(|(f, _)| FaceId(f as u32))
            .collect()
    }

    /// Cotangent of the angle at every corner (`[f][k]` at corner `k`); 0 for degenerate
    /// faces.
    pub fn corner_cotangents(&self) -> &[[f64; 3]] {
        &self.face_data().cot
    }

    /// Length of every edge, indexed by [`EdgeId`](egregium_core::EdgeId).
    pub fn edge_lengths(&self) -> &[f64] {
        self.edge_lengths.get_or_init(|| {
            let m = self.mesh;
            m.edges()
                .map(|e| {
                    let [a, b] = m.edge_vertices(e).map(|v| self.vertex_of(v).idx());
                    norm(sub(self.positions[b], self.positions[a]))
                })
                .collect()
        })
    }

    /// The interior angle at every corner, in radians (`[f][k]` at corner `k`), computed as
    /// `atan2(|u × v|, u · v)` (accurate for angles near 0 and π, unlike the law of cosines).
    /// Degenerate faces get the limits of nearby triangles, so that every face's angles
    /// still sum to π (and Gauss–Bonnet holds): collinear corners 0, 0 and π as computed;
    /// where exactly two corners coincide, π/2 at each of them and 0 at the third; where all
    /// three coincide, π/3 each.
    pub fn corner_angles(&self) -> &[[f64; 3]] {
        self.corner_angles.get_or_init(|| {
            use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};
            let p = &*self.positions;
            self.tri
                .iter()
                .map(|t| {
                    let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
                    match (a == b, b == c, c == a) {
                        (true, true, _) => return [FRAC_PI_3; 3],
                        (true, false, _) => return [FRAC_PI_2, FRAC_PI_2, 0.0],
                        (false, true, _) => return [0.0, FRAC_PI_2, FRAC_PI_2],
                        (false, false, true) => return [FRAC_PI_2, 0.0, FRAC_PI_2],
                        _ => {}
                    }
                    let ang = |o: [f64; 3], x: [f64; 3], y: [f64; 3]| {
                        let (u, v) = (sub(x, o), sub(y, o));
                        norm(cross(u, v)).atan2(dot(u, v))
                    };
                    [ang(a, b, c), ang(b, c, a), ang(c, a, b)]
                })
                .collect()
        })
    }

    /// The signed dihedral angle of every edge, indexed by
    /// [`EdgeId`](egregium_core::EdgeId): the angle between the unit normals of its two
    /// faces, in `(−π, π]`, **positive where the surface is convex** (it bends away from the
    /// side the normals point to: every edge of a sphere with outward normals), 0 where flat.
    /// `None` for a boundary edge (one face) and for an edge with a degenerate face (no
    /// normal). Computed as `atan2((n₁ × n₂) · ê, n₁ · n₂)` with `ê` the unit edge vector
    /// along the halfedge `2e`, whose face gives `n₁`.
    pub fn dihedral_angles(&self) -> Vec<Option<f64>> {
        let m = self.mesh;
        let fnorm = self.face_normals();
        let deg = &self.face_data().degenerate;
        m.edges()
            .map(|e| {
                let [h, t] = m.edge_halfedges(e);
                let (f1, f2) = (m.face(h)?, m.face(t)?);
                if deg[f1.idx()] || deg[f2.idx()] {
                    return None;
                }
                let (n1, n2) = (fnorm[f1.idx()], fnorm[f2.idx()]);
                let d = sub(
                    self.positions[self.vertex_of(m.head(h)).idx()],
                    self.positions[self.vertex_of(m.tail(h)).idx()],
                );
                let l = norm(d);
                let s = dot(cross(n1, n2), d) / l;
                Some(s.atan2(dot(n1, n2)))
            })
            .collect()
    }

    /// The cotangent weight `w_e = ½ (cot α + cot β)` of every edge (the angles opposite the
    /// edge in its two faces; one term on the boundary, zero terms from degenerate faces),
    /// indexed by [`EdgeId`](egregium_core::EdgeId). `L_ij = −w_e` for the edge `e = ij`.
    pub fn edge_cotan_weights(&self) -> &[f64] {
        self.edge_cotan_weights.get_or_init(|| {
            let cot = self.corner_cotangents();
            let mut w = vec![0.0; self.mesh.n_edges()];
            for (he, c) in self.tri_he.iter().zip(cot) {
                for k in 0..3 {
                    w[(he[(k + 1) % 3] >> 1) as usize] += 0.5 * c[k];
                }
            }
            w
        })
    }

    /// The cotangent weight of the edge of halfedge `h` (see
    /// [`edge_cotan_weights`](Self::edge_cotan_weights)).
    ///
    /// # Panics
    /// If `h` is out of range.
    pub fn cotan_weight(&self, h: HalfedgeId) -> f64 {
        self.edge_cotan_weights()[self.mesh.edge(h).idx()]
    }

    /// Unit normals of this space's vertices with the given weighting, cached per weighting (see
    /// [`normals::vertex_normals`]).
    pub fn vertex_normals(&self, weighting: NormalWeighting) -> &VertexNormals {
        let i = weighting as usize;
        self.vertex_normals[i].get_or_init(|| normals::vertex_normals(self, weighting))
    }

    /// Vertex areas of this space (the lumped mass matrix's diagonal), cached per kind (see
    /// [`laplacian::vertex_areas`]).
    pub fn vertex_areas(&self, kind: MassKind) -> &[f64] {
        let i = kind as usize;
        self.vertex_areas[i].get_or_init(|| laplacian::vertex_areas(self, kind))
    }

    /// The positive semi-definite cotangent Laplacian of this space's vertices, cached (see
    /// [`laplacian::cotan_laplacian`]).
    pub fn cotan_laplacian(&self) -> &SparseMatrix {
        self.cotan_laplacian
            .get_or_init(|| laplacian::cotan_laplacian(self))
    }
}

/// Checks the position of every input vertex that is in a face (one of its fans is), in
/// ascending order, so the error names the lowest such vertex.
fn check_face_positions(m: &SurfaceMesh, positions: &[[f64; 3]]) -> Result<(), Error> {
    let n_in = m.n_input_vertices();
    if m.n_vertices() == n_in {
        // One sequential pass, no scatter.
        for v in m.vertices() {
            if !m.is_isolated(v) {
                check_position(v.0, &positions[v.idx()])?;
            }
        }
        return Ok(());
    }
    let mut in_face = vec![false; n_in];
    for v in m.vertices() {
        if !m.is_isolated(v) {
            in_face[m.vertex_origin(v).idx()] = true;
        }
    }
    for (v, _) in in_face.iter().enumerate().filter(|(_, f)| **f) {
        check_position(v as u32, &positions[v])?;
    }
    Ok(())
}

/// Three ids per face: its corner vertices, and its halfedges.
type Corners = (Vec<[u32; 3]>, Vec<[u32; 3]>);

/// The corner vertices (through `vertex`) and halfedges of every face of `mesh`.
///
/// # Errors
/// [`Error::NotTriangle`] naming the first face with more than three corners.
fn gather_triangles(
    mesh: &SurfaceMesh,
    vertex: impl Fn(VertexId) -> u32,
) -> Result<Corners, Error> {
    let mut tri = Vec::with_capacity(mesh.n_faces());
    let mut tri_he = Vec::with_capacity(mesh.n_faces());
    for f in mesh.faces() {
        let h0 = mesh.face_halfedge(f);
        let h1 = mesh.next(h0);
        let h2 = mesh.next(h1);
        if mesh.next(h2) != h0 {
            return Err(Error::NotTriangle {
                face: f.0,
                corners: mesh.face_degree(f),
            });
        }
        // tail(h_k) = head(h_{k-1}) inside a triangle: no load from the twins.
        tri.push([mesh.head(h2), mesh.head(h0), mesh.head(h1)].map(&vertex));
        tri_he.push([h0.0, h1.0, h2.0]);
    }
    Ok((tri, tri_he))
}

/// An owned triangle mesh made from a polygon soup: the half-edge mesh of the soup's fan
/// triangulation, the soup's positions, and what the build repaired.
///
/// Polygons with more than three corners are fan-triangulated from their first corner,
/// `(c0,c1,c2), (c0,c2,c3), …` (the project's and the peers' convention, so that values per
/// vertex compare with libigl's row by row). The fan diagonals are ordinary edges of the
/// triangle mesh (they get cotangent weights in the Laplacian).
///
/// This is the one way from a file to a [`Geometry`]:
///
/// ```
/// use egregium_core::PolygonSoup;
/// use egregium_geom::{Geometry, TriangleMesh};
///
/// // Two quads sharing an edge (any soup a reader returns will do).
/// let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0],
///              [0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [2.0, 1.0, 0.0]];
/// let soup = PolygonSoup::from_polygons(p, &[[0u32, 1, 4, 3], [1, 2, 5, 4]]);
/// let tm = TriangleMesh::from_soup(&soup)?;
/// let geom = tm.geometry()?; // or Geometry::new(&tm, &other_positions) for another embedding
/// assert_eq!(geom.n_vertices(), 6); // one row per file vertex
/// assert!((geom.surface_area() - 2.0).abs() < 1e-15);
/// # Ok::<(), egregium_geom::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct TriangleMesh {
    /// The half-edge mesh of the triangles (mesh vertex `v < n_input_vertices()` is input
    /// vertex `v`; split fans of non-manifold vertices come after them).
    pub mesh: SurfaceMesh,
    /// The soup's positions, one per input vertex, in loading order.
    pub positions: Vec<[f64; 3]>,
    /// What [`SurfaceMesh::from_soup`] found and repaired (face ids are those of the
    /// triangulated soup, see [`triangle_polygon`](Self::triangle_polygon)).
    pub report: BuildReport,
    /// For each triangle of the fan-triangulated soup, the soup polygon it came from (empty
    /// when the soup was made of triangles: the identity).
    pub triangle_polygon: Vec<u32>,
}

impl TriangleMesh {
    /// Fan-triangulates (if needed) and builds the mesh of `soup`.
    ///
    /// # Errors
    /// The structural soup defects of [`SurfaceMesh::from_soup`] ([`Error::Mesh`]).
    pub fn from_soup(soup: &PolygonSoup) -> Result<Self, Error> {
        let (built, triangle_polygon) = if soup.is_triangle_mesh() {
            (SurfaceMesh::from_soup(soup)?, Vec::new())
        } else {
            soup.validate()?;
            let (tris, origin) = soup.fan_triangles();
            let t = PolygonSoup::from_triangles(soup.positions.clone(), &tris);
            (SurfaceMesh::from_soup(&t)?, origin)
        };
        let (mesh, report) = built;
        Ok(Self {
            mesh,
            positions: soup.positions.clone(),
            report,
            triangle_polygon,
        })
    }

    /// The geometry cache over this mesh and its own positions, in [`VertexSpace::File`].
    ///
    /// # Errors
    /// As [`Geometry::new`]: [`Error::NonFinitePosition`] if a vertex of a face has a NaN or
    /// infinite coordinate, [`Error::CoordinateTooLarge`] if one is beyond
    /// ±[`MAX_COORDINATE`](crate::MAX_COORDINATE).
    pub fn geometry(&self) -> Result<Geometry<'_>, Error> {
        Geometry::new(self, &self.positions)
    }

    /// Number of input (soup) vertices.
    pub fn n_input_vertices(&self) -> usize {
        self.mesh.n_input_vertices()
    }

    /// The soup polygon of mesh face `f` (fan triangles of one polygon share it).
    ///
    /// # Panics
    /// If `f` is not a face of the mesh.
    pub fn polygon_of(&self, f: FaceId) -> usize {
        let t = self.mesh.face_origin(f).idx();
        self.triangle_polygon.get(t).map_or(t, |&p| p as usize)
    }
}
