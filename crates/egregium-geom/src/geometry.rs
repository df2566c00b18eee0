//! The [`Geometry`] cache: a triangle mesh's connectivity and positions, borrowed, with the
//! elementary quantities filled in lazily; and [`TriangleMesh`], an owned triangle mesh built
//! from a polygon soup.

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

/// Derived geometry of a triangle mesh: the mesh and its positions are borrowed, every
/// quantity is computed on first use and cached (`OnceCell`). Because the borrow lasts as long
/// as the `Geometry`, the positions cannot change under a filled cache; to edit, drop it.
///
/// # Conventions
///
/// - Positions are indexed by **mesh** vertex (`positions.len() == mesh.n_vertices()`; split
///   non-manifold vertices have their own entries, see [`mesh_positions`]).
/// - Corner `k ∈ {0,1,2}` of face `f` is the tail of its `k`-th halfedge, starting at
///   [`SurfaceMesh::face_halfedge`] (for a manifold soup: the soup triangle's `k`-th corner).
///   The halfedge opposite corner `k` is the face's `(k+1) % 3`-th halfedge.
/// - Face normals follow the winding (right-hand rule); outward for an outward-oriented mesh.
/// - A face is *degenerate* when the sine of its angle between two edges is within a few
///   rounding errors of zero (`|e1 × e2| ≤ 8ε |e1||e2|`, invariant under scaling). Degenerate
///   faces keep their (tiny) area but contribute nothing to normals, cotangents, the
///   Laplacian, or the Voronoi part of the mass (their area goes to their corners by thirds),
///   so no infinite or NaN cotangent ever enters a result.
#[derive(Debug)]
pub struct Geometry<'m> {
    mesh: &'m SurfaceMesh,
    positions: &'m [[f64; 3]],
    /// Vertices of each face, corners in the order above.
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
}

impl<'m> Geometry<'m> {
    /// The geometry of `mesh` with `positions` (one per mesh vertex).
    ///
    /// Cost: one pass over the faces (their corner and halfedge ids are gathered once).
    ///
    /// # Errors
    /// [`Error::PositionCount`] if the lengths differ, [`Error::NotTriangle`] naming the
    /// first face with more than three corners, [`Error::NonFinitePosition`] naming the first
    /// non-isolated vertex with a NaN or infinite coordinate, [`Error::CoordinateTooLarge`]
    /// for one beyond ±[`MAX_COORDINATE`](crate::MAX_COORDINATE) (isolated vertices may hold
    /// anything: no quantity reads them).
    pub fn new(mesh: &'m SurfaceMesh, positions: &'m [[f64; 3]]) -> Result<Self, Error> {
        if positions.len() != mesh.n_vertices() {
            return Err(Error::PositionCount {
                expected: mesh.n_vertices(),
                found: positions.len(),
            });
        }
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
            tri.push([mesh.head(h2).0, mesh.head(h0).0, mesh.head(h1).0]);
            tri_he.push([h0.0, h1.0, h2.0]);
        }
        for v in mesh.vertices() {
            if !mesh.is_isolated(v) {
                check_position(v.0, &positions[v.idx()])?;
            }
        }
        Ok(Self {
            mesh,
            positions,
            tri,
            tri_he,
            face_data: OnceCell::new(),
            edge_lengths: OnceCell::new(),
            corner_angles: OnceCell::new(),
            edge_cotan_weights: OnceCell::new(),
            vertex_normals: Default::default(),
            vertex_areas: Default::default(),
            cotan_laplacian: OnceCell::new(),
        })
    }

    /// The borrowed mesh.
    #[inline]
    pub fn mesh(&self) -> &'m SurfaceMesh {
        self.mesh
    }

    /// The borrowed positions (one per mesh vertex).
    #[inline]
    pub fn positions(&self) -> &'m [[f64; 3]] {
        self.positions
    }

    /// Number of mesh vertices.
    #[inline]
    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }

    /// The three corner vertices of every face (see the type's corner convention).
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
            let p = self.positions;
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
                    let [a, b] = m.edge_vertices(e);
                    norm(sub(self.positions[b.idx()], self.positions[a.idx()]))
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
            let p = self.positions;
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
                    self.positions[m.head(h).idx()],
                    self.positions[m.tail(h).idx()],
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

    /// Unit vertex normals with the given weighting, cached per weighting (see
    /// [`normals::vertex_normals`]).
    pub fn vertex_normals(&self, weighting: NormalWeighting) -> &VertexNormals {
        let i = weighting as usize;
        self.vertex_normals[i].get_or_init(|| normals::vertex_normals(self, weighting))
    }

    /// Vertex areas (the lumped mass matrix's diagonal), cached per kind (see
    /// [`laplacian::vertex_areas`]).
    pub fn vertex_areas(&self, kind: MassKind) -> &[f64] {
        let i = kind as usize;
        self.vertex_areas[i].get_or_init(|| laplacian::vertex_areas(self, kind))
    }

    /// The positive semi-definite cotangent Laplacian, cached (see
    /// [`laplacian::cotan_laplacian`]).
    pub fn cotan_laplacian(&self) -> &SparseMatrix {
        self.cotan_laplacian
            .get_or_init(|| laplacian::cotan_laplacian(self))
    }
}

/// Positions per mesh vertex from positions per input vertex: split non-manifold vertices
/// get their input vertex's position ([`SurfaceMesh::vertex_origin`]).
///
/// # Panics
/// If `input_positions` has fewer than `mesh.n_input_vertices()` entries.
pub fn mesh_positions(mesh: &SurfaceMesh, input_positions: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let n_in = mesh.n_input_vertices();
    let mut p = input_positions[..n_in].to_vec();
    p.extend(
        (n_in..mesh.n_vertices())
            .map(|v| input_positions[mesh.vertex_origin(VertexId(v as u32)).idx()]),
    );
    p
}

/// An owned triangle mesh made from a polygon soup: the half-edge mesh of the soup's fan
/// triangulation, its positions per mesh vertex, and what the build repaired.
///
/// Polygons with more than three corners are fan-triangulated from their first corner,
/// `(c0,c1,c2), (c0,c2,c3), …` (the project's and the peers' convention, so that values per
/// vertex compare with libigl's row by row). The fan diagonals are ordinary edges of the
/// triangle mesh (they get cotangent weights in the Laplacian).
#[derive(Clone, Debug)]
pub struct TriangleMesh {
    /// The triangle mesh (mesh vertex `v < n_input_vertices()` is input vertex `v`).
    pub mesh: SurfaceMesh,
    /// Positions per mesh vertex (split non-manifold vertices included).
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
        let positions = mesh_positions(&mesh, &soup.positions);
        Ok(Self {
            mesh,
            positions,
            report,
            triangle_polygon,
        })
    }

    /// The geometry cache over this mesh.
    ///
    /// # Errors
    /// [`Error::NonFinitePosition`] if a vertex of a face has a NaN or infinite coordinate,
    /// [`Error::CoordinateTooLarge`] if one is beyond ±[`MAX_COORDINATE`](crate::MAX_COORDINATE).
    pub fn geometry(&self) -> Result<Geometry<'_>, Error> {
        Geometry::new(&self.mesh, &self.positions)
    }

    /// Number of input (soup) vertices.
    pub fn n_input_vertices(&self) -> usize {
        self.mesh.n_input_vertices()
    }

    /// Per-input-vertex values from per-mesh-vertex ones: input vertex `v` gets the value of
    /// mesh vertex `v` (for a split non-manifold vertex: its first fan's, the one that kept
    /// the input id; [`BuildReport::non_manifold_vertices`] lists them).
    ///
    /// # Panics
    /// If `values` has fewer than `n_input_vertices()` entries.
    pub fn to_input_order<T: Clone>(&self, values: &[T]) -> Vec<T> {
        values[..self.n_input_vertices()].to_vec()
    }
}
