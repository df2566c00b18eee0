//! Laplace–Beltrami operators: the cotangent and uniform Laplacians as [`SparseMatrix`], the
//! lumped mass matrices (vertex areas) and the full finite-element mass matrix.
//!
//! Sign convention (pinned in DESIGN.md): `L` is **positive** semi-definite,
//! `L_ij = −½(cot α_ij + cot β_ij)` for an edge `ij`, `L_ii = −Σ_j L_ij`, and the
//! Laplace–Beltrami operator is `Δ ≈ −M⁻¹L`. libigl's `cotmatrix` is the negative of ours;
//! robust-laplacian's has our sign.
//!
//! Triangle meshes only; polygon meshes are fan-triangulated by
//! [`TriangleMesh::from_soup`](crate::TriangleMesh::from_soup) (the diagonals become edges
//! with their own weights, as in libigl on the same triangles).
//!
//! Every operator has one row per vertex of the geometry's [`VertexSpace`]: by default the
//! file's vertices, where each matrix is the sum of its triangles' element matrices (libigl's
//! `cotmatrix` and `massmatrix` on the same file, entry for entry, pinched and non-manifold
//! vertices included); on [`Geometry::split`] one row per fan of a split vertex.

use egregium_core::{HalfedgeId, SurfaceMesh, VertexId};

use crate::geometry::{Geometry, VertexSpace};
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

/// The area of every vertex (of the geometry's space), `Σ_v A_v = surface area` (to rounding):
/// a file vertex gets the area of all its fans. Isolated vertices
/// get 0. Degenerate faces (see [`Geometry`]) give a third of their area to each corner
/// under either kind.
///
/// Cost: one pass over the faces, scattering into the vertices.
pub fn vertex_areas(geom: &Geometry<'_>, kind: MassKind) -> Vec<f64> {
    let mut a = vec![0.0; geom.n_vertices()];
    let area = geom.face_areas();
    let cot = geom.corner_cotangents();
    let degenerate = &geom.face_data().degenerate;
    for (f, t) in geom.triangles().iter().enumerate() {
        let split = match kind {
            MassKind::Barycentric => [area[f] / 3.0; 3],
            MassKind::MixedVoronoi => mixed_voronoi_corners(area[f], cot[f], degenerate[f]),
        };
        for k in 0..3 {
            a[t[k] as usize] += split[k];
        }
    }
    a
}

/// The mixed Voronoi area of each corner of one face of area `af` with corner cotangents
/// `c` (they sum to `af`); a degenerate face gives thirds (its cotangents are meaningless).
/// Shared by [`vertex_areas`], the per-corner weights of the principal curvatures and
/// egregium-shape's Voronoi areas of a soup (with `c` and `degenerate` from the rule of
/// [`Geometry`] and [`DEGENERATE_REL`](crate::geometry::DEGENERATE_REL)).
pub fn mixed_voronoi_corners(af: f64, c: [f64; 3], degenerate: bool) -> [f64; 3] {
    if degenerate {
        return [af / 3.0; 3];
    }
    if let Some(k) = c.iter().position(|&x| x < 0.0) {
        let mut s = [0.25 * af; 3];
        s[k] = 0.5 * af;
        return s;
    }
    // Meyer et al.: A_a = (|ab|² cot c + |ac|² cot b) / 8, and cyclically. With the side
    // lengths from the cotangents, |ab|² = 2A (cot a + cot b), this is
    // A/4 · (cot a (cot b + cot c) + 2 cot b cot c): no position is read again, and for a
    // non-obtuse face every term is ≥ 0 (no cancellation).
    let q = 0.25 * af;
    [
        q * (c[0] * (c[1] + c[2]) + 2.0 * c[1] * c[2]),
        q * (c[1] * (c[2] + c[0]) + 2.0 * c[2] * c[0]),
        q * (c[2] * (c[0] + c[1]) + 2.0 * c[0] * c[1]),
    ]
}

/// The lumped mass matrix: the diagonal matrix of [`vertex_areas`].
pub fn mass_matrix(geom: &Geometry<'_>, kind: MassKind) -> SparseMatrix {
    SparseMatrix::from_diagonal(geom.vertex_areas(kind))
}

/// The full (consistent) finite-element mass matrix of the piecewise-linear hat functions,
/// `M_ij = ∫ φ_i φ_j`: `A_f / 12` from each face `f` holding the edge `ij`, `M_ii = Σ_f A_f / 6`
/// over the faces at `i` (libigl `MASSMATRIX_TYPE_FULL`), one row per vertex of the
/// geometry's space (as the Laplacian). Symmetric positive
/// definite on the vertices in faces of positive area (isolated vertices, and vertices
/// whose faces all have zero area, get a zero row); its rows sum to the barycentric
/// areas, its entries to the surface area, and `uᵀ M u = ∫ u²` exactly for a function
/// linear on each face. Degenerate faces (see [`Geometry`]) keep their (tiny) area here, as
/// in [`vertex_areas`]. Same pattern as the Laplacian: the diagonal and one entry per edge
/// end.
///
/// Cost: one pass over the edges and the Laplacian's assembly.
pub fn full_mass_matrix(geom: &Geometry<'_>) -> SparseMatrix {
    let mesh = geom.mesh();
    let area = geom.face_areas();
    let face_area = |h: u32| mesh.face(HalfedgeId(h)).map_or(0.0, |f| area[f.idx()]);
    // `assemble` writes −weight off the diagonal and −Σ(off-diagonal) on it; the mass wants
    // +A/12 off and +Σ on it (each face gives its corner A/6 = twice A/12): negate the
    // diagonal afterwards.
    let m = assemble_edges(geom, |e| {
        -(face_area(2 * e as u32) + face_area(2 * e as u32 + 1)) / 12.0
    });
    let (row_ptr, col, mut val) = m.into_csr();
    for i in 0..row_ptr.len() - 1 {
        for k in row_ptr[i]..row_ptr[i + 1] {
            if col[k] as usize == i {
                val[k] = -val[k];
            }
        }
    }
    SparseMatrix::from_parts_unchecked(row_ptr.len() - 1, row_ptr, col, val)
}

/// [`assemble`] over the mesh's edges in the geometry's vertex space.
fn assemble_edges(geom: &Geometry<'_>, weight: impl Fn(usize) -> f64) -> SparseMatrix {
    let mesh = geom.mesh();
    let n = geom.n_vertices();
    if geom.vertex_space() == VertexSpace::Split || !geom.has_split_vertices() {
        // The mesh's ids are this space's: no map to look up per edge end.
        assemble(mesh, n, |v| v.idx(), weight)
    } else {
        assemble(mesh, n, |v| mesh.vertex_origin(v).idx(), weight)
    }
}

/// Assembles the Laplacian with off-diagonal entries `−weight(e)` for every edge `e = ij`
/// (in both rows) and the diagonal `−Σ` of each row, over `n` vertices: mesh vertex `v` is
/// row `row(v)`. Edges that land on the same pair of rows (a multi-edge left by the cut
/// policy, or the edges of several fans of one file vertex to the same neighbour) are
/// summed, so with `row` = the input vertex this is the sum of the element matrices.
///
/// The pattern comes straight from the half-edge structure: row `i` holds `i` and the
/// endpoints of the edges at `i`, so the row lengths are 1 + valence. One sequential pass
/// over the edges counts them, a second scatters each edge into its two rows (independent
/// writes, no pointer chasing around the one-rings, no triplets, no global sort); then each
/// row's few entries are sorted by column and its diagonal set, in one sequential pass.
fn assemble(
    mesh: &SurfaceMesh,
    n: usize,
    row: impl Fn(VertexId) -> usize,
    weight: impl Fn(usize) -> f64,
) -> SparseMatrix {
    let ne = mesh.n_edges();
    let ends = |e: usize| {
        let h = HalfedgeId(2 * e as u32);
        (row(mesh.tail(h)), row(mesh.head(h)))
    };
    // Row lengths: the diagonal plus one entry per edge end.
    let mut row_ptr = vec![1usize; n + 1];
    row_ptr[0] = 0;
    for e in 0..ne {
        let (a, b) = ends(e);
        row_ptr[a + 1] += 1;
        row_ptr[b + 1] += 1;
    }
    for i in 0..n {
        row_ptr[i + 1] += row_ptr[i];
    }
    let nnz = row_ptr[n];
    let mut col = vec![0u32; nnz];
    let mut val = vec![0.0f64; nnz];
    // Fill position of each row; the diagonal goes first.
    let mut fill: Vec<usize> = row_ptr[..n].to_vec();
    for (v, f) in fill.iter_mut().enumerate() {
        col[*f] = v as u32;
        *f += 1;
    }
    for e in 0..ne {
        let (a, b) = ends(e);
        let w = -weight(e);
        let (sa, sb) = (fill[a], fill[b]);
        col[sa] = b as u32;
        val[sa] = w;
        col[sb] = a as u32;
        val[sb] = w;
        fill[a] = sa + 1;
        fill[b] = sb + 1;
    }
    drop(fill);
    // Per row: insertion sort by column (a handful of entries), then the diagonal.
    let mut duplicates = false;
    for v in 0..n {
        let (s, t) = (row_ptr[v], row_ptr[v + 1]);
        let (c, x) = (&mut col[s..t], &mut val[s..t]);
        for i in 1..c.len() {
            let (ci, xi) = (c[i], x[i]);
            let mut j = i;
            while j > 0 && c[j - 1] > ci {
                c[j] = c[j - 1];
                x[j] = x[j - 1];
                j -= 1;
            }
            c[j] = ci;
            x[j] = xi;
        }
        let mut diag = 0.0;
        let mut at = 0;
        for k in 0..c.len() {
            if c[k] as usize == v {
                at = k;
            } else {
                diag -= x[k];
            }
            duplicates |= k > 0 && c[k] == c[k - 1];
        }
        x[at] = diag;
    }
    if duplicates {
        // Multi-edges and fans meeting again: merge equal columns, compacting in place.
        let mut w = 0;
        let mut start = 0;
        for v in 0..n {
            let (s, t) = (row_ptr[v], row_ptr[v + 1]);
            row_ptr[v] = start;
            for k in s..t {
                if w > start && col[w - 1] == col[k] {
                    val[w - 1] += val[k];
                } else {
                    col[w] = col[k];
                    val[w] = val[k];
                    w += 1;
                }
            }
            start = w;
        }
        row_ptr[n] = w;
        col.truncate(w);
        val.truncate(w);
    }
    SparseMatrix::from_parts_unchecked(n, row_ptr, col, val)
}

/// The cotangent Laplacian, positive semi-definite: `L_ij = −½ Σ cot θ` over the corners
/// opposite the edge `ij` in every triangle holding it (two on an interior manifold edge,
/// one on a boundary edge, more on a non-manifold one), `L_ii = −Σ_j L_ij`, so `L·1 = 0`
/// exactly up to rounding of each row's sum. One row per vertex of the geometry's space;
/// in the file space it equals `−cotmatrix` of libigl on the same file (the sum of the
/// triangles' element matrices). Every diagonal entry is stored (0 for an isolated vertex).
/// On a mesh with obtuse angles some off-diagonal entries are positive; `L` is PSD on every
/// mesh (a sum of PSD element matrices).
///
/// Degenerate faces (see [`Geometry`]) contribute nothing.
///
/// Cost: the face pass of the cotangents, one scatter into the edges, and the three
/// sequential passes of the assembly (see the module source).
pub fn cotan_laplacian(geom: &Geometry<'_>) -> SparseMatrix {
    let w = geom.edge_cotan_weights();
    assemble_edges(geom, |e| w[e])
}

/// The uniform (umbrella, graph) Laplacian, positive semi-definite: `L_ij = −1` where the
/// vertices `i` and `j` share an edge (however many edges join them), `L_ii` = the number of
/// neighbours of `i`. Rows: the input vertices ([`VertexSpace::File`]) or the mesh's
/// ([`VertexSpace::Split`]). Needs only the connectivity (works on polygon meshes too: the
/// polygons' edges, no diagonals).
pub fn uniform_laplacian(mesh: &SurfaceMesh, space: VertexSpace) -> SparseMatrix {
    let (n, file) = match space {
        VertexSpace::File => (mesh.n_input_vertices(), true),
        VertexSpace::Split => (mesh.n_vertices(), false),
    };
    let row = |v: VertexId| {
        if file {
            mesh.vertex_origin(v).idx()
        } else {
            v.idx()
        }
    };
    let m = assemble(mesh, n, row, |_| 1.0);
    // Merged edges summed their weights: every neighbour counts once.
    let (row_ptr, col, mut val) = m.into_csr();
    for i in 0..n {
        let r = row_ptr[i]..row_ptr[i + 1];
        let degree = (r.len() - 1) as f64;
        for k in r {
            val[k] = if col[k] as usize == i { degree } else { -1.0 };
        }
    }
    SparseMatrix::from_parts_unchecked(n, row_ptr, col, val)
}
