//! Laplace–Beltrami operators: the cotangent and uniform Laplacians as [`SparseMatrix`], and
//! the lumped mass matrices (vertex areas).
//!
//! Sign convention (pinned in DESIGN.md): `L` is **positive** semi-definite,
//! `L_ij = −½(cot α_ij + cot β_ij)` for an edge `ij`, `L_ii = −Σ_j L_ij`, and the
//! Laplace–Beltrami operator is `Δ ≈ −M⁻¹L`. libigl's `cotmatrix` is the negative of ours;
//! robust-laplacian's has our sign.
//!
//! Triangle meshes only; polygon meshes are fan-triangulated by
//! [`TriangleMesh::from_soup`](crate::TriangleMesh::from_soup) (the diagonals become edges
//! with their own weights, as in libigl on the same triangles).

use egregium_core::{SurfaceMesh, VertexId};

use crate::geometry::Geometry;
use crate::sparse::SparseMatrix;

/// Which lumped mass matrix (vertex area).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MassKind {
    /// A third of each incident face's area (libigl `MASSMATRIX_TYPE_BARYCENTRIC`).
    Barycentric = 0,
    /// Mixed Voronoi area (Meyer, Desbrun, Schröder and Barr 2003): the Voronoi region inside
    /// non-obtuse faces, and for an obtuse face half its area to the obtuse corner and a
    /// quarter to each other corner (libigl `MASSMATRIX_TYPE_VORONOI`, its default).
    #[default]
    MixedVoronoi = 1,
}

/// The area of every mesh vertex, `Σ_v A_v = surface area` (to rounding). Isolated vertices
/// get 0. Degenerate faces (see [`Geometry`]) give a third of their area to each corner
/// under either kind.
///
/// Cost: one pass over the faces, scattering into the vertices.
pub fn vertex_areas(geom: &Geometry<'_>, kind: MassKind) -> Vec<f64> {
    let mut a = vec![0.0; geom.n_vertices()];
    let area = geom.face_areas();
    let p = geom.positions();
    let cot = geom.corner_cotangents();
    let degenerate = &geom.face_data().degenerate;
    for (f, t) in geom.triangles().iter().enumerate() {
        let af = area[f];
        let c = cot[f];
        let obtuse = c.iter().position(|&x| x < 0.0);
        let split = match (kind, obtuse) {
            (MassKind::Barycentric, _) => [af / 3.0; 3],
            // A degenerate face has no meaningful cotangents: thirds of its (tiny) area.
            (MassKind::MixedVoronoi, _) if degenerate[f] => [af / 3.0; 3],
            (MassKind::MixedVoronoi, Some(k)) => {
                let mut s = [0.25 * af; 3];
                s[k] = 0.5 * af;
                s
            }
            (MassKind::MixedVoronoi, None) => {
                // A_a = (|ab|² cot c + |ac|² cot b) / 8, and cyclically.
                let q = |i: usize, j: usize| {
                    let (x, y) = (p[t[i] as usize], p[t[j] as usize]);
                    let d = [y[0] - x[0], y[1] - x[1], y[2] - x[2]];
                    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
                };
                let (l01, l12, l20) = (q(0, 1), q(1, 2), q(2, 0));
                [
                    (l01 * c[2] + l20 * c[1]) / 8.0,
                    (l12 * c[0] + l01 * c[2]) / 8.0,
                    (l20 * c[1] + l12 * c[0]) / 8.0,
                ]
            }
        };
        for k in 0..3 {
            a[t[k] as usize] += split[k];
        }
    }
    a
}

/// The lumped mass matrix: the diagonal matrix of [`vertex_areas`].
pub fn mass_matrix(geom: &Geometry<'_>, kind: MassKind) -> SparseMatrix {
    SparseMatrix::from_diagonal(geom.vertex_areas(kind))
}

/// Assembles a Laplacian row by row from the vertex one-rings: row `v` holds `weight(h)` for
/// each outgoing halfedge `h` in the column of its head (multi-edges summed), and the
/// diagonal `−Σ` of the row. The pattern comes straight from the half-edge structure: no
/// triplets, no global sort (only each row's few entries are sorted).
fn assemble(mesh: &SurfaceMesh, weight: impl Fn(u32) -> f64) -> SparseMatrix {
    let n = mesh.n_vertices();
    let cap = n + 2 * mesh.n_edges();
    let mut row_ptr = Vec::with_capacity(n + 1);
    let mut col: Vec<u32> = Vec::with_capacity(cap);
    let mut val: Vec<f64> = Vec::with_capacity(cap);
    row_ptr.push(0);
    let mut buf: Vec<(u32, f64)> = Vec::with_capacity(32);
    for v in 0..n as u32 {
        buf.clear();
        let mut diag = 0.0;
        for h in mesh.outgoing_halfedges(VertexId(v)) {
            let w = weight(h.0);
            diag -= w;
            buf.push((mesh.head(h).0, w));
        }
        buf.push((v, diag));
        // Insertion sort: rows have a handful of entries.
        for i in 1..buf.len() {
            let mut j = i;
            while j > 0 && buf[j - 1].0 > buf[j].0 {
                buf.swap(j - 1, j);
                j -= 1;
            }
        }
        let start = col.len();
        for &(c, w) in &buf {
            if col.len() > start && col[col.len() - 1] == c {
                *val.last_mut().expect("entry pushed above") += w;
            } else {
                col.push(c);
                val.push(w);
            }
        }
        row_ptr.push(col.len());
    }
    SparseMatrix::from_parts_unchecked(n, row_ptr, col, val)
}

/// The cotangent Laplacian, positive semi-definite: `L_ij = −½(cot α_ij + cot β_ij)` for
/// every edge `ij` (one cotangent on a boundary edge; the two edges of a multi-edge summed),
/// `L_ii = −Σ_j L_ij`, so `L·1 = 0` exactly up to rounding of each row's sum. Equal to
/// `−cotmatrix` of libigl. Every diagonal entry is stored (0 for an isolated vertex). On a
/// mesh with obtuse angles some off-diagonal entries are positive; `L` stays PSD on a
/// Delaunay mesh.
///
/// Degenerate faces (see [`Geometry`]) contribute nothing.
///
/// Cost: the face pass of the cotangents, one scatter into the edges, and one pass over the
/// one-rings that writes the CSR arrays in order.
pub fn cotan_laplacian(geom: &Geometry<'_>) -> SparseMatrix {
    let w = geom.edge_cotan_weights();
    assemble(geom.mesh(), |h| -w[(h >> 1) as usize])
}

/// The uniform (umbrella, graph) Laplacian, positive semi-definite: `L_ij = −1` per edge `ij`
/// (a multi-edge counts once per edge), `L_ii` = the number of edges at `i`. Needs only the
/// connectivity (works on polygon meshes too: the polygons' edges, no diagonals).
pub fn uniform_laplacian(mesh: &SurfaceMesh) -> SparseMatrix {
    assemble(mesh, |_| -1.0)
}
