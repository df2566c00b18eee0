//! The robust Laplacian of Sharp and Crane 2020, "A Laplacian for Nonmanifold Triangle
//! Meshes": the cotangent Laplacian and lumped mass of the intrinsic Delaunay triangulation
//! of the mollified tufted cover of any triangle soup, for the meshes where the plain
//! cotangent Laplacian fails (non-manifold edges and vertices, needles, zero-area faces,
//! obtuse angles that make off-diagonal weights positive).
//!
//! Steps: (1) side lengths from the positions, (2) mollification (every length increased by
//! the smallest ε giving each triangle the margin δ = `mollify_factor` · mean edge length),
//! (3) the tufted cover (each triangle doubled, glued around every edge in angular order),
//! (4) intrinsic Delaunay edge flips, (5) `L` and the barycentric lumped mass on the flipped
//! cover, both halved because the cover holds every triangle twice. These are the steps and
//! the defaults of robust-laplacian's `mesh_laplacian` (geometry-central's
//! `buildTuftedLaplacian`), whose matrices these equal up to rounding.
//!
//! Conventions: `L` is positive semi-definite with DESIGN.md's sign (`L_ij ≤ 0` off the
//! diagonal, `L·1 = 0`), rows indexed by the input vertices; `M` is diagonal, a third of each
//! intrinsic triangle's area per corner, so `Σ M` is the area of the mollified triangles
//! (Heron on the mollified lengths; flips preserve it), which exceeds the embedded area by
//! O(ε · perimeter). Vertices in no triangle get zero rows in both.

pub(crate) mod intrinsic;
mod mollify;
mod tufted;

use egregium_core::PolygonSoup;

use crate::Error;
use crate::error::check_position;
use crate::geodesic::HeatOperators;
use crate::geometry::{norm, sub};
use crate::sparse::SparseMatrix;
use intrinsic::next;

/// Settings of [`robust_laplacian`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustOptions {
    /// Mollification margin relative to the mean edge length (robust-laplacian's
    /// `mollify_factor`). Default 1e-5; 0 mollifies only triangles that violate the triangle
    /// inequality outright.
    pub mollify_factor: f64,
}

impl Default for RobustOptions {
    fn default() -> Self {
        Self {
            mollify_factor: 1e-5,
        }
    }
}

/// What [`robust_laplacian`] did.
#[derive(Clone, Debug, PartialEq)]
pub struct RobustReport {
    /// Triangles skipped because two of their corners are the same vertex.
    pub skipped_triangles: usize,
    /// Distinct edges of the input triangles.
    pub n_edges: usize,
    /// Edges with more than two triangles (glued in angular order by the tufted cover).
    pub nonmanifold_edges: usize,
    /// Edges with one triangle.
    pub boundary_edges: usize,
    /// The constant ε added to every edge length by the mollification (0 when no triangle
    /// needed it).
    pub mollify_shift: f64,
    /// Intrinsic edge flips done to reach the Delaunay triangulation.
    pub flips: usize,
    /// Whether the flips finished (every edge's cotangent weight ≥ −1e-10); false only if the
    /// flip budget (a hundred per side) ran out, which rounding cycles could cause.
    pub delaunay: bool,
    /// Total area of the mollified intrinsic triangulation, `= Σ M`.
    pub area: f64,
}

/// The robust Laplacian, its mass matrix and the report.
#[derive(Clone, Debug, PartialEq)]
pub struct RobustLaplacian {
    /// `L`, positive semi-definite, every off-diagonal entry ≤ 0.
    pub laplacian: SparseMatrix,
    /// `M`, diagonal (barycentric lumped mass of the intrinsic triangulation).
    pub mass: SparseMatrix,
    /// What was done.
    pub report: RobustReport,
}

/// The robust Laplacian of the triangles `triangles` over `positions` (see the module docs
/// for the method and conventions). The matrices have one row per position; a
/// [`TriangleMesh`](crate::TriangleMesh) is passed as `(&tm.positions, geom.triangles())`,
/// a polygon soup through [`robust_laplacian_soup`].
///
/// Cost: one sort of the 3F sides, linear passes, and the flips (typically a fraction of
/// the edges).
///
/// # Errors
/// [`Error::VertexIndex`] naming the first triangle with an out-of-range vertex,
/// [`Error::NonFinitePosition`] naming the first vertex of a triangle with a NaN or
/// infinite coordinate, [`Error::CoordinateTooLarge`] one beyond ±[`MAX_COORDINATE`](crate::MAX_COORDINATE).
pub fn robust_laplacian(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    opts: &RobustOptions,
) -> Result<RobustLaplacian, Error> {
    let flipped = flipped_cover(positions, triangles, opts, 1e-10)?;
    let (laplacian, mass, area) = assemble(positions.len(), &flipped.cover.tri, 0.5);
    Ok(RobustLaplacian {
        laplacian,
        mass: SparseMatrix::from_diagonal(&mass),
        report: flipped.report(area),
    })
}

/// The mollified, flipped tufted cover and what it took to build it.
struct FlippedCover {
    cover: tufted::Cover,
    skipped: usize,
    eps: f64,
    flips: usize,
    delaunay: bool,
}

impl FlippedCover {
    fn report(&self, area: f64) -> RobustReport {
        RobustReport {
            skipped_triangles: self.skipped,
            n_edges: self.cover.n_edges,
            nonmanifold_edges: self.cover.nonmanifold_edges,
            boundary_edges: self.cover.boundary_edges,
            mollify_shift: self.eps,
            flips: self.flips,
            delaunay: self.delaunay,
            area,
        }
    }
}

/// Steps (1)–(4) of the module docs, with the input checks of [`robust_laplacian`].
fn flipped_cover(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    opts: &RobustOptions,
    delaunay_tol: f64,
) -> Result<FlippedCover, Error> {
    let n = positions.len();
    let mut kept = Vec::with_capacity(triangles.len());
    for (f, t) in triangles.iter().enumerate() {
        if let Some(&v) = t.iter().find(|&&v| v as usize >= n) {
            return Err(Error::VertexIndex {
                face: f,
                vertex: v,
                n_vertices: n,
            });
        }
        for &v in t {
            check_position(v, &positions[v as usize])?;
        }
        if t[0] != t[1] && t[1] != t[2] && t[2] != t[0] {
            kept.push(*t);
        }
    }
    let sides: Vec<[f64; 3]> = kept
        .iter()
        .map(|t| {
            let p = |k: usize| positions[t[k] as usize];
            [
                norm(sub(p(1), p(0))),
                norm(sub(p(2), p(1))),
                norm(sub(p(0), p(2))),
            ]
        })
        .collect();
    let mut cover = tufted::tufted_cover(positions, &kept, &sides);
    let eps = mollify::mollify_shift(&sides, cover.mean_edge_length, opts.mollify_factor);
    if eps > 0.0 {
        cover.tri.len.iter_mut().for_each(|l| *l += eps);
    }
    let (flips, delaunay) = cover
        .tri
        .flip_to_delaunay(delaunay_tol, 100 * cover.tri.len.len());
    Ok(FlippedCover {
        cover,
        skipped: triangles.len() - kept.len(),
        eps,
        flips,
        delaunay,
    })
}

/// The intrinsic Delaunay triangulation behind [`robust_laplacian`], for methods that need
/// more than `L` and `M` (the heat method's gradient and divergence): every triangle of the
/// flipped tufted cover, with its intrinsic side lengths.
///
/// Conventions: the cover holds each input triangle twice, and `laplacian` and `mass` are
/// those of the **whole** cover, i.e. twice [`robust_laplacian`]'s (which halves them), so
/// that they are the cotangent Laplacian and barycentric lumped mass of exactly
/// `triangles` and `lengths`. A triangle may repeat a vertex and several triangles may share
/// two vertices (both are valid intrinsic triangulations).
#[derive(Clone, Debug, PartialEq)]
pub struct IntrinsicTriangulation {
    /// The corners of every cover triangle (input vertex ids).
    pub triangles: Vec<[u32; 3]>,
    /// `lengths[f][k]`: the intrinsic length of triangle `f`'s side from corner `k` to
    /// corner `(k+1) % 3` (mollified, then changed by the flips).
    pub lengths: Vec<[f64; 3]>,
    /// The cotangent Laplacian of the cover (PSD, DESIGN.md sign), one row per position.
    pub laplacian: SparseMatrix,
    /// The barycentric lumped mass of the cover per position (0 on vertices in no triangle).
    pub mass: Vec<f64>,
    /// Whether each position is a corner of an input boundary edge (an edge with one
    /// triangle). The cover itself is closed; these are where the input surface ends.
    pub boundary: Vec<bool>,
    /// Mean length of the intrinsic edges after the flips (0 without triangles).
    pub mean_edge_length: f64,
    /// What was done; `area` is the area of the input's mollified triangles (half the
    /// cover's).
    pub report: RobustReport,
}

impl IntrinsicTriangulation {
    /// The operators of the heat method on this triangulation.
    pub fn heat_operators(&self) -> HeatOperators<'_> {
        HeatOperators {
            triangles: &self.triangles,
            lengths: &self.lengths,
            laplacian: &self.laplacian,
            mass: &self.mass,
            boundary: &self.boundary,
            mean_edge_length: self.mean_edge_length,
        }
    }
}

/// The intrinsic Delaunay triangulation of the mollified tufted cover of `triangles` over
/// `positions`: steps (1)–(4) of the module docs, flipping while some edge's cotangent
/// weight is below −1e-6 (geometry-central's `flipToDelaunay` default, which potpourri3d's
/// heat method uses). [`robust_laplacian`] flips down to −1e-10; on nearly cocircular
/// quads (a torus's parameter grid) that gives another, equally Delaunay, triangulation:
/// the same Laplacian up to those weights, other triangles for a gradient.
///
/// # Errors
/// As [`robust_laplacian`].
pub fn robust_intrinsic(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    opts: &RobustOptions,
) -> Result<IntrinsicTriangulation, Error> {
    let n = positions.len();
    let flipped = flipped_cover(positions, triangles, opts, 1e-6)?;
    let tri = &flipped.cover.tri;
    let (laplacian, mass, area) = assemble(n, tri, 1.0);
    let n_tri = tri.tail.len() / 3;
    let triangles = (0..n_tri)
        .map(|t| [tri.tail[3 * t], tri.tail[3 * t + 1], tri.tail[3 * t + 2]])
        .collect();
    let lengths = (0..n_tri)
        .map(|t| [tri.len[3 * t], tri.len[3 * t + 1], tri.len[3 * t + 2]])
        .collect();
    let mean_edge_length = one_sheet_mean_length(tri);
    let report = flipped.report(0.5 * area);
    Ok(IntrinsicTriangulation {
        triangles,
        lengths,
        laplacian,
        mass,
        boundary: flipped.cover.boundary,
        mean_edge_length,
        report,
    })
}

/// Mean intrinsic edge length of one sheet of the cover: the cover doubles every interior
/// edge but glues a boundary edge front to back once, so edges between the two copies of
/// one input triangle (its boundary edges, or what flips made of them) count twice. Equal
/// to the input's mean edge length when nothing was flipped or mollified.
fn one_sheet_mean_length(tri: &intrinsic::Intrinsic) -> f64 {
    let (mut sum, mut count) = (0.0, 0.0);
    for (s, &l) in tri.len.iter().enumerate() {
        let g = tri.twin[s] as usize;
        let w = if s / 6 == g / 6 && s / 3 != g / 3 {
            2.0
        } else {
            1.0
        };
        sum += w * l;
        count += w;
    }
    if count > 0.0 { sum / count } else { 0.0 }
}

/// [`robust_laplacian`] of a polygon soup, fan-triangulated from each polygon's first
/// corner (the project's loading convention); one row per soup vertex.
///
/// # Errors
/// As [`robust_laplacian`], and [`Error::Mesh`] for a structurally invalid soup.
pub fn robust_laplacian_soup(
    soup: &PolygonSoup,
    opts: &RobustOptions,
) -> Result<RobustLaplacian, Error> {
    soup.validate()?;
    let (tris, _) = soup.fan_triangles();
    robust_laplacian(&soup.positions, &tris, opts)
}

/// `L` and the lumped mass of the cover on `n` vertices, both scaled by `share` (½ undoes
/// the doubling of every triangle by the cover), and the scaled total area `Σ M`. Edges
/// from a vertex to itself cancel in `L` and are skipped.
fn assemble(n: usize, tri: &intrinsic::Intrinsic, share: f64) -> (SparseMatrix, Vec<f64>, f64) {
    // Off-diagonal weights keyed by (lo, hi), summed over parallel edges in one order so
    // that both triangles get bit-identical values (exact symmetry).
    let mut edges: Vec<(u32, u32, f64)> = Vec::with_capacity(tri.tail.len() / 2);
    for s in 0..tri.tail.len() {
        let g = tri.twin[s] as usize;
        let (i, j) = (tri.tail[s], tri.tail[next(s)]);
        if s < g && i != j {
            edges.push((i.min(j), i.max(j), share * tri.weight(s)));
        }
    }
    edges.sort_by_key(|e| (e.0, e.1));
    edges.dedup_by(|later, kept| {
        let same = (later.0, later.1) == (kept.0, kept.1);
        if same {
            kept.2 += later.2;
        }
        same
    });
    let mut entries: Vec<(u32, u32, f64)> = (0..n as u32).map(|i| (i, i, 0.0)).collect();
    entries.extend(edges.iter().flat_map(|&(i, j, w)| [(i, j, -w), (j, i, -w)]));
    let mut mass = vec![0.0; n];
    let mut area = 0.0;
    for t in 0..tri.tail.len() / 3 {
        let a = share * tri.area(t);
        area += a;
        for k in 0..3 {
            mass[tri.tail[3 * t + k] as usize] += a / 3.0;
        }
    }
    (csr_with_diagonal(n, entries), mass, area)
}

/// A CSR matrix from distinct `(row, col, value)` entries, one `(i, i, _)` per row, with
/// each diagonal set to minus the sum of its row's other entries (so `L·1 = 0`).
fn csr_with_diagonal(n: usize, mut entries: Vec<(u32, u32, f64)>) -> SparseMatrix {
    entries.sort_unstable_by_key(|e| (e.0, e.1));
    let mut row_ptr = vec![0usize; n + 1];
    let mut col = Vec::with_capacity(entries.len());
    let mut val = Vec::with_capacity(entries.len());
    for &(i, j, v) in &entries {
        col.push(j);
        val.push(v);
        row_ptr[i as usize + 1] += 1;
    }
    for i in 0..n {
        row_ptr[i + 1] += row_ptr[i];
        let r = row_ptr[i]..row_ptr[i + 1];
        let off: f64 = r
            .clone()
            .filter(|&k| col[k] as usize != i)
            .map(|k| val[k])
            .sum();
        if let Some(k) = r.clone().find(|&k| col[k] as usize == i) {
            val[k] = -off;
        }
    }
    SparseMatrix::from_parts_unchecked(n, row_ptr, col, val)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid with jittered vertices (many obtuse triangles) plus a three-page book edge.
    fn dirty() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let soup = egregium_testkit::grid(12, 9);
        let mut p = soup.positions.clone();
        let mut rng = egregium_testkit::Rng(1);
        for q in p.iter_mut() {
            for c in q.iter_mut().take(2) {
                *c += 0.45 * (rng.uniform() - 0.5);
            }
        }
        let mut t: Vec<[u32; 3]> = soup.polygons().map(|f| [f[0], f[1], f[2]]).collect();
        let apex = p.len() as u32;
        p.push([3.0, 3.0, 2.0]);
        t.push([14, 15, apex]);
        (p, t)
    }

    #[test]
    fn flipped_cover_is_a_valid_delaunay_triangulation() {
        let (p, t) = dirty();
        let sides: Vec<[f64; 3]> = t
            .iter()
            .map(|f| {
                let q = |k: usize| p[f[k] as usize];
                [
                    norm(sub(q(1), q(0))),
                    norm(sub(q(2), q(1))),
                    norm(sub(q(0), q(2))),
                ]
            })
            .collect();
        let mut cover = tufted::tufted_cover(&p, &t, &sides);
        assert_eq!(cover.nonmanifold_edges, 1);
        let area0: f64 = (0..cover.tri.tail.len() / 3)
            .map(|f| cover.tri.area(f))
            .sum();
        let (flips, done) = cover.tri.flip_to_delaunay(1e-10, 1_000_000);
        assert!(done && flips > 0, "{flips}");
        let tri = &cover.tri;
        for s in 0..tri.tail.len() {
            let g = tri.twin[s] as usize;
            // Gluing is an involution between opposite sides of one edge of equal length.
            assert_eq!(tri.twin[g] as usize, s);
            assert_eq!(tri.tail[g], tri.tail[next(s)]);
            assert_eq!(tri.len[g], tri.len[s]);
            // Every edge Delaunay.
            assert!(tri.weight(s) >= -1e-10, "slot {s}: {}", tri.weight(s));
        }
        // Flips preserve the total area.
        let area1: f64 = (0..tri.tail.len() / 3).map(|f| tri.area(f)).sum();
        assert!((area1 - area0).abs() < 1e-12 * area0);
    }

    #[test]
    fn intrinsic_triangulation_holds_the_whole_cover() {
        let (p, t) = dirty();
        let idt = robust_intrinsic(&p, &t, &RobustOptions::default()).unwrap();
        let half = robust_laplacian(&p, &t, &RobustOptions::default()).unwrap();
        assert_eq!(idt.triangles.len(), 2 * t.len());
        assert_eq!(idt.report, half.report);
        // L and M of the whole cover: twice the halved ones, exactly (scaling by 2 is exact).
        let twice = |m: &SparseMatrix| {
            let mut x = m.to_triplets();
            x.iter_mut().for_each(|e| e.2 *= 2.0);
            x
        };
        assert_eq!(idt.laplacian.to_triplets(), twice(&half.laplacian));
        let mass: Vec<f64> = half.mass.to_triplets().iter().map(|e| 2.0 * e.2).collect();
        assert_eq!(idt.mass, mass);
        // Side lengths close up into triangles whose areas sum to twice the report's.
        let area: f64 = idt
            .lengths
            .iter()
            .map(|l| intrinsic::heron(l[0], l[1], l[2]))
            .sum();
        assert!((area - 2.0 * idt.report.area).abs() < 1e-12 * area);
        // The grid's outline and the book page (vertices 14, 15 and the apex) are the boundary.
        let outline = (0..p.len()).filter(|&v| idt.boundary[v]).count();
        assert_eq!(outline, 2 * (12 + 9) + 3);
        let h = idt.mean_edge_length;
        assert!(h > 0.0 && h.is_finite());
    }
}
