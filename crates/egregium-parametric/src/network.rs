//! Patch networks: the patches of a `.bpt` file as one surface — their shared edges, the
//! continuity across each, and one welded, crack-free tessellation.
//!
//! # Edges
//! Each patch has four boundary edges ([`DomainEdge`]). An edge is **collapsed** when all
//! its points coincide (its length, sampled at 17 points, is at most the tolerance: the
//! teapot's lid and bottom centres). Two edges of different patches (or of one patch) are
//! **shared** when their 17 sample points coincide within the tolerance, in the same or the
//! reversed direction; every other edge is **open**. The tolerance is `1e-9` of the
//! network's bounding-box diagonal by default ([`NetworkOptions::tolerance`]). Candidate
//! pairs are the edges whose midpoints fall in neighbouring cells of a sorted grid of the
//! tolerance's size, so matching is O(n log n) in the number of edges, not quadratic (an
//! edge with more than 64 candidates is ambiguous: [`Continuity::ambiguous`]).
//!
//! # Continuity across a shared edge
//! At the 17 samples: the **C⁰ gap** `|S_a − S_b|`; the **G¹ angle** between the tangent
//! planes, `acos |n_a · n_b|` in degrees (unoriented: 0 for G¹ continuity whatever the
//! patches' orientations; [`SharedEdge::orientation_flipped`] says whether `n_a · n_b < 0`);
//! the **C¹ jump** `|D_a + D_b|` of the outward cross-boundary derivatives (`D = ±S_u`,
//! `±S_v`, pointing out of each patch's domain), zero when the parametrisations join C¹,
//! and that jump relative to `max(|D_a|, |D_b|)`.
//!
//! # Tessellation
//! Every patch is sampled on the same `(steps + 1)²` grid, so adjacent patches have the same
//! rate along shared edges. A Bézier patch's boundary points are evaluated from the edge's
//! own control polygon (de Casteljau) in a canonical direction, so two patches sharing that
//! polygon produce bit-identical points; then the boundary vertices of all patches within
//! the tolerance are merged into the first of them (bit-identical ones by sorting, the
//! others by union–find over the same sorted grid), and triangles whose corners merged (at
//! collapsed edges) are left out. So a network whose
//! patches share edges exactly comes out without cracks, and a collapsed edge gives a fan
//! of `steps` triangles and no degenerate one. Triangles of cell `(i, j)` are
//! `(a, b, c), (a, c, d)` as in [`crate::tessellate()`], so each patch keeps its own
//! orientation (`S_u × S_v`).
//!
//! The evaluation is a grid evaluation: the basis rows (`T^(k)(t_i) M` of a bicubic net,
//! the Bernstein values of other degrees) are tabulated once per grid and shared by every
//! patch, each net is contracted along `v` once per grid column, and each point is then a
//! few dot products of length 4 — the same products summed in the same order as the
//! pointwise [`Surface::derivatives`], so every value is bit for bit the pointwise one, and
//! the curvatures come from these derivatives by [`crate::surface::regular_geometry`]'s own
//! arithmetic (singular points fall back to [`Surface::geometry`]). The weld sorts the
//! boundary points by grid cell instead of hashing them. [`PatchNetwork::tessellate_with`]
//! leaves out the attributes that are not wanted (positions only: 10 ms for the teapot at
//! 64 steps, against 25 ms with the exact geometry; BENCHMARKS.md).

use std::sync::OnceLock;

use egregium_core::PolygonSoup;
use egregium_core::pages::with_huge_capacity;

use crate::bezier::{BezierPatch, BicubicPatch, bernstein, casteljau, tensor};
use crate::cubic::{CubicBasis, power_rows, row_times};
use crate::error::Error;
use crate::surface::{
    DomainEdge, LocalGeometry, Regularity, Surface, SurfaceDerivatives, regular_curvatures,
};
use crate::tessellate::{MAX_GRID_VERTICES, normals_of, scalar_of, scalar_properties};
use crate::vec::{axpy, dot, norm, sub};

/// Samples per edge for matching and continuity.
const EDGE_SAMPLES: usize = 17;

/// The most other edge midpoints near one edge's that are compared with it; an edge with
/// more is ambiguous (a pile of overlapping patches). A manifold network has one.
const CROWD: usize = 64;

/// The four edges in index order.
const EDGES: [DomainEdge; 4] = [
    DomainEdge::UMin,
    DomainEdge::UMax,
    DomainEdge::VMin,
    DomainEdge::VMax,
];

/// Options of a [`PatchNetwork`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NetworkOptions {
    /// How the 4×4 nets are read: Bézier (any degree) or uniform B-spline (bicubic only).
    pub basis: CubicBasis,
    /// The distance below which points coincide, relative to the bounding-box diagonal of
    /// the control points (default `1e-9`).
    pub tolerance: f64,
}

impl Default for NetworkOptions {
    fn default() -> Self {
        Self {
            basis: CubicBasis::Bezier,
            tolerance: 1e-9,
        }
    }
}

/// Which per-vertex attributes [`PatchNetwork::tessellate_with`] computes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum VertexAttributes {
    /// The exact unit normals and `k1`, `k2`, `mean`, `gaussian` (what
    /// [`PatchNetwork::tessellate`] gives).
    #[default]
    Exact,
    /// The exact unit normals only.
    Normals,
    /// None: positions and triangles.
    None,
}

/// An edge of one patch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PatchEdge {
    /// The patch index.
    pub patch: usize,
    /// Which edge of its domain.
    pub edge: DomainEdge,
}

/// A pair of patch edges that coincide, with the continuity across them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SharedEdge {
    /// The first edge (the lower patch index, then edge index).
    pub a: PatchEdge,
    /// The second edge.
    pub b: PatchEdge,
    /// Whether `b` runs in the opposite direction of `a`.
    pub reversed: bool,
    /// The largest distance between corresponding points.
    pub c0_gap: f64,
    /// The largest angle between the tangent planes, in degrees.
    pub g1_angle_deg: f64,
    /// The largest `|D_a + D_b|` of the outward cross-boundary derivatives.
    pub c1_jump: f64,
    /// The largest `|D_a + D_b| / max(|D_a|, |D_b|)`.
    pub c1_relative_jump: f64,
    /// Whether the oriented normals point to opposite sides (`n_a · n_b < 0` on average).
    pub orientation_flipped: bool,
}

/// The edge structure and continuity of a network.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Continuity {
    /// Every shared edge pair.
    pub shared: Vec<SharedEdge>,
    /// Edges shared with nothing (the network's boundary).
    pub open: Vec<PatchEdge>,
    /// Edges collapsed to a point.
    pub collapsed: Vec<PatchEdge>,
    /// Edges matching more than one other edge (non-manifold), each listed once; they take
    /// part in the pairs found first. An edge whose midpoint has more than 64 other edges'
    /// midpoints within the tolerance (a pile of overlapping patches) is ambiguous, and
    /// open, without being compared: so the matching stays linear on any file.
    pub ambiguous: Vec<PatchEdge>,
    /// The largest C⁰ gap over the shared edges (0 when none).
    pub c0_max_gap: f64,
    /// The largest G¹ angle in degrees.
    pub g1_max_angle_deg: f64,
    /// The largest C¹ jump.
    pub c1_max_jump: f64,
}

/// A tessellated network: the welded soup with the exact attributes (as
/// [`crate::Tessellation`]), and where each vertex and triangle came from.
///
/// Where they came from is kept as the weld's map of grid points and each patch's count
/// of triangles, and spelt out per vertex ([`origin`](Self::origin)) and per triangle
/// ([`face_patch`](Self::face_patch)) on first use: as lists built with the mesh they
/// were a third of its memory (24 bytes a vertex and 4 a triangle), fresh pages that a
/// one-shot `egregium patches -o t.obj` paid for and never read.
#[derive(Clone, Debug)]
pub struct NetworkMesh {
    /// Triangles, positions, exact normals and `k1`, `k2`, `mean`, `gaussian`.
    pub soup: PolygonSoup,
    /// The vertices whose geometry is not regular, ascending, with how it was obtained.
    pub irregular: Vec<(u32, Regularity)>,
    /// Cells along every patch edge.
    steps: usize,
    /// For each grid point (patch by patch, row by row), the first grid point it is welded
    /// to; the vertices are the points welded to themselves, in this order.
    root: Vec<u32>,
    /// The number of triangles of patches `0..=k`, for each `k`.
    patch_ends: Vec<u32>,
    origin: OnceLock<Vec<(u32, [f64; 2])>>,
    face_patch: OnceLock<Vec<u32>>,
}

/// Equal when the soups, the irregular vertices and where the vertices and triangles came
/// from are (whether or not [`NetworkMesh::origin`] and [`NetworkMesh::face_patch`] have
/// been asked for).
impl PartialEq for NetworkMesh {
    fn eq(&self, other: &Self) -> bool {
        (
            &self.soup,
            &self.irregular,
            self.steps,
            &self.root,
            &self.patch_ends,
        ) == (
            &other.soup,
            &other.irregular,
            other.steps,
            &other.root,
            &other.patch_ends,
        )
    }
}

impl NetworkMesh {
    /// The patch and `(u, v)` each vertex was evaluated at (the first patch that produced
    /// it), computed on the first call.
    pub fn origin(&self) -> &[(u32, [f64; 2])] {
        self.origin.get_or_init(|| {
            let side = self.steps + 1;
            let per = side * side;
            let ts: Vec<f64> = (0..side).map(|i| lerp01(i, self.steps)).collect();
            self.root
                .iter()
                .enumerate()
                .filter(|&(g, &r)| r as usize == g)
                .map(|(g, _)| {
                    let (k, ij) = (g / per, g % per);
                    (k as u32, [ts[ij / side], ts[ij % side]])
                })
                .collect()
        })
    }

    /// The patch of each triangle, computed on the first call.
    pub fn face_patch(&self) -> &[u32] {
        self.face_patch.get_or_init(|| {
            let mut patch = Vec::with_capacity(self.soup.n_faces());
            for (k, &end) in self.patch_ends.iter().enumerate() {
                patch.resize(end as usize, k as u32);
            }
            patch
        })
    }

    /// The exact per-vertex values of one of [`SCALAR_NAMES`](crate::SCALAR_NAMES), or
    /// `None` for another name or when they were not computed
    /// ([`PatchNetwork::tessellate_with`]).
    pub fn scalar(&self, name: &str) -> Option<&[f64]> {
        scalar_of(&self.soup, name)
    }

    /// The exact unit normals (empty when they were not computed).
    pub fn normals(&self) -> &[[f64; 3]] {
        normals_of(&self.soup)
    }
}

/// The patches of a `.bpt` file read in one basis.
#[derive(Clone, Debug, PartialEq)]
pub struct PatchNetwork {
    patches: Vec<BezierPatch>,
    opts: NetworkOptions,
    tol: f64,
}

/// One patch as a surface in the network's basis: bicubic patches in the matrix form (no
/// allocation per evaluation), others in the Bernstein basis. Short-lived, one per patch at
/// a time: the size difference of the variants does not matter.
#[allow(clippy::large_enum_variant)]
enum Piece<'a> {
    General(&'a BezierPatch),
    Bicubic(BicubicPatch),
}

impl Piece<'_> {
    fn surface(&self) -> &dyn Surface {
        match self {
            Piece::General(p) => *p,
            Piece::Bicubic(p) => p,
        }
    }
}

/// `(u, v)` of sample `t ∈ [0, 1]` along an edge, in the edge's own direction (increasing
/// `v` on the u edges, increasing `u` on the v edges).
fn edge_uv(e: DomainEdge, t: f64) -> (f64, f64) {
    match e {
        DomainEdge::UMin => (0.0, t),
        DomainEdge::UMax => (1.0, t),
        DomainEdge::VMin => (t, 0.0),
        DomainEdge::VMax => (t, 1.0),
    }
}

impl PatchNetwork {
    /// The network of `patches` read in `opts.basis`.
    ///
    /// # Errors
    /// [`Error::InvalidControl`] when the basis is B-spline and a patch is not bicubic;
    /// [`Error::InvalidParameter`] for a tolerance that is not finite and ≥ 0.
    pub fn new(patches: Vec<BezierPatch>, opts: NetworkOptions) -> Result<Self, Error> {
        if !(opts.tolerance.is_finite() && opts.tolerance >= 0.0) {
            return Err(Error::InvalidParameter {
                object: "patch network".into(),
                name: "tolerance".into(),
                value: opts.tolerance,
                reason: "must be finite and ≥ 0".into(),
            });
        }
        if opts.basis == CubicBasis::BSpline
            && let Some(k) = patches.iter().position(|p| p.degree() != [3, 3])
        {
            return Err(Error::InvalidControl {
                object: "patch network",
                reason: format!(
                    "patch {k} has degrees {:?}; the B-spline basis needs bicubic patches",
                    patches[k].degree()
                ),
            });
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for c in patches.iter().flat_map(|p| p.control()) {
            for k in 0..3 {
                lo[k] = lo[k].min(c[k]);
                hi[k] = hi[k].max(c[k]);
            }
        }
        let diag = if patches.is_empty() {
            0.0
        } else {
            norm(sub(hi, lo))
        };
        Ok(Self {
            tol: opts.tolerance * diag,
            patches,
            opts,
        })
    }

    /// The patches.
    pub fn patches(&self) -> &[BezierPatch] {
        &self.patches
    }

    /// The absolute tolerance: the relative one times the bounding-box diagonal.
    pub fn tolerance(&self) -> f64 {
        self.tol
    }

    /// The differential geometry of patch `k` at `(u, v)`, evaluated as the tessellation
    /// evaluates it (bicubic nets in the matrix form of the network's basis, other degrees
    /// in the Bernstein basis).
    ///
    /// # Panics
    /// If `k` is not below the number of patches.
    pub fn geometry(&self, k: usize, u: f64, v: f64) -> LocalGeometry {
        self.piece(k).surface().geometry(u, v)
    }

    /// The network with every patch's orientation reversed: `u` and `v` exchanged
    /// ([`BezierPatch::transposed`]), so that every normal `S_u × S_v` turns over and with
    /// it the sign of the second fundamental form and the mean curvature (the teapot's
    /// patches face inwards: its flipped network has outward normals). The surface, its
    /// shared edges and their continuity are the same.
    pub fn flipped(&self) -> Self {
        Self {
            patches: self.patches.iter().map(BezierPatch::transposed).collect(),
            opts: self.opts,
            tol: self.tol,
        }
    }

    /// The basis the nets are read in.
    pub fn basis(&self) -> CubicBasis {
        self.opts.basis
    }

    fn piece(&self, k: usize) -> Piece<'_> {
        // In the B-spline basis every patch is bicubic (checked in `new`).
        match self.patches[k].to_bicubic(self.opts.basis) {
            Some(b) => Piece::Bicubic(b),
            None => Piece::General(&self.patches[k]),
        }
    }

    /// The points of an edge at the sample parameters `t_k = k/(n−1)`.
    fn edge_points(&self, piece: &Piece<'_>, e: DomainEdge, n: usize) -> Vec<[f64; 3]> {
        (0..n)
            .map(|k| {
                let (u, v) = edge_uv(e, crate::tessellate::lerp([0.0, 1.0], k, n - 1));
                piece.surface().point(u, v)
            })
            .collect()
    }

    /// The shared, open and collapsed edges and the continuity across the shared ones (see
    /// the module documentation).
    pub fn continuity(&self) -> Continuity {
        let pieces: Vec<Piece<'_>> = (0..self.patches.len()).map(|k| self.piece(k)).collect();
        let mut samples = Vec::new();
        let mut out = Continuity::default();
        for (p, piece) in pieces.iter().enumerate() {
            for e in EDGES {
                let pts = self.edge_points(piece, e, EDGE_SAMPLES);
                let len: f64 = pts.windows(2).map(|w| norm(sub(w[1], w[0]))).sum();
                let pe = PatchEdge { patch: p, edge: e };
                if len <= self.tol {
                    out.collapsed.push(pe);
                } else {
                    samples.push((pe, pts));
                }
            }
        }
        let close = |a: &[[f64; 3]], b: &[[f64; 3]], rev: bool| {
            (0..a.len()).all(|k| {
                let q = if rev { b[b.len() - 1 - k] } else { b[k] };
                norm(sub(a[k], q)) <= self.tol
            })
        };
        let mids: Vec<[f64; 3]> = samples.iter().map(|(_, p)| p[EDGE_SAMPLES / 2]).collect();
        let mut partner: Vec<Option<usize>> = vec![None; samples.len()];
        // A midpoint with more than CROWD others within the tolerance is a pile of
        // overlapping patches: ambiguous, not compared (linear time on any file).
        let (pairs, crowded) = near_pairs(&mids, self.tol, CROWD, usize::MAX);
        let mut ambiguous = crowded;
        for (i, j) in pairs.unwrap_or_default() {
            let (a, b) = (&samples[i].1, &samples[j].1);
            let rev = if close(a, b, false) {
                false
            } else if close(a, b, true) {
                true
            } else {
                continue;
            };
            if partner[i].is_some() || partner[j].is_some() {
                ambiguous[i] = true;
                ambiguous[j] = true;
                continue;
            }
            partner[i] = Some(j);
            partner[j] = Some(i);
            let (x, y) = if samples[i].0.patch <= samples[j].0.patch {
                (i, j)
            } else {
                (j, i)
            };
            out.shared
                .push(self.measure(&pieces, samples[x].0, samples[y].0, rev));
        }
        for (i, (pe, _)) in samples.iter().enumerate() {
            if partner[i].is_none() {
                out.open.push(*pe);
            }
            if ambiguous[i] {
                out.ambiguous.push(*pe);
            }
        }
        out.shared
            .sort_by_key(|s| (s.a.patch, s.a.edge as usize, s.b.patch, s.b.edge as usize));
        out.open.sort_by_key(|e| (e.patch, e.edge as usize));
        out.ambiguous.sort_by_key(|e| (e.patch, e.edge as usize));
        for s in &out.shared {
            out.c0_max_gap = out.c0_max_gap.max(s.c0_gap);
            out.g1_max_angle_deg = out.g1_max_angle_deg.max(s.g1_angle_deg);
            out.c1_max_jump = out.c1_max_jump.max(s.c1_jump);
        }
        out
    }

    /// The continuity across one shared edge.
    fn measure(
        &self,
        pieces: &[Piece<'_>],
        a: PatchEdge,
        b: PatchEdge,
        reversed: bool,
    ) -> SharedEdge {
        let mut s = SharedEdge {
            a,
            b,
            reversed,
            c0_gap: 0.0,
            g1_angle_deg: 0.0,
            c1_jump: 0.0,
            c1_relative_jump: 0.0,
            orientation_flipped: false,
        };
        let mut orient = 0.0;
        for k in 0..EDGE_SAMPLES {
            let t = crate::tessellate::lerp([0.0, 1.0], k, EDGE_SAMPLES - 1);
            let tb = if reversed { 1.0 - t } else { t };
            let (ua, va) = edge_uv(a.edge, t);
            let (ub, vb) = edge_uv(b.edge, tb);
            let (sa, sb) = (pieces[a.patch].surface(), pieces[b.patch].surface());
            let (da, db) = (sa.derivatives(ua, va), sb.derivatives(ub, vb));
            s.c0_gap = s.c0_gap.max(norm(sub(da.point, db.point)));
            let (na, nb) = (sa.geometry(ua, va).normal, sb.geometry(ub, vb).normal);
            let c = dot(na, nb);
            if c.is_finite() {
                orient += c;
                s.g1_angle_deg = s.g1_angle_deg.max(c.abs().min(1.0).acos().to_degrees());
            }
            let out = |e: DomainEdge, d: &crate::surface::SurfaceDerivatives| match e {
                DomainEdge::UMin => crate::vec::scale(d.du, -1.0),
                DomainEdge::UMax => d.du,
                DomainEdge::VMin => crate::vec::scale(d.dv, -1.0),
                DomainEdge::VMax => d.dv,
            };
            let (oa, ob) = (out(a.edge, &da), out(b.edge, &db));
            let jump = norm(crate::vec::add(oa, ob));
            let big = norm(oa).max(norm(ob));
            s.c1_jump = s.c1_jump.max(jump);
            if big > 0.0 {
                s.c1_relative_jump = s.c1_relative_jump.max(jump / big);
            }
        }
        s.orientation_flipped = orient < 0.0;
        s
    }

    /// The welded tessellation with `steps` cells along every patch edge (see the module
    /// documentation).
    ///
    /// # Errors
    /// [`Error::InvalidCount`] when `steps` is 0 or the patches would have more than
    /// [`MAX_GRID_VERTICES`] grid vertices in all; [`Error::InvalidControl`] when distinct
    /// boundary points are piled within the tolerance so densely that welding them would
    /// compare more than `2²⁸ + 64 n` pairs (`n` distinct boundary points: patches
    /// perturbed at rounding level on top of one another; bit-identical points, as at
    /// shared and collapsed Bézier edges or repeated patches, are merged without it).
    pub fn tessellate(&self, steps: usize) -> Result<NetworkMesh, Error> {
        self.tessellate_with(steps, VertexAttributes::Exact)
    }

    /// [`tessellate`](Self::tessellate) computing only the vertex attributes asked for (the
    /// same positions and triangles in every case): the exact geometry is most of the
    /// work, so a mesh written as plain OBJ need not pay for it. Without geometry
    /// ([`VertexAttributes::None`]) [`NetworkMesh::irregular`] is empty.
    ///
    /// # Errors
    /// As [`tessellate`](Self::tessellate).
    pub fn tessellate_with(
        &self,
        steps: usize,
        attributes: VertexAttributes,
    ) -> Result<NetworkMesh, Error> {
        let per = steps.checked_add(1).and_then(|s| s.checked_mul(s));
        let total = per.and_then(|p| p.checked_mul(self.patches.len()));
        if steps == 0 || total.is_none_or(|t| t > MAX_GRID_VERTICES) {
            return Err(Error::InvalidCount {
                what: "steps per patch edge",
                value: steps,
                reason: format!("must be ≥ 1 with (steps + 1)² · patches ≤ {MAX_GRID_VERTICES}"),
            });
        }
        let side = steps + 1;
        let per = side * side;
        let n_grid = total.unwrap_or(0);
        // 1. The boundary points of every patch (from the canonical edge curves of a Bézier
        //    net, else evaluated), welded: the roots of all grid points.
        let edges: Vec<Option<[Vec<[f64; 3]>; 4]>> = (0..self.patches.len())
            .map(|k| self.canonical_edges(k, steps))
            .collect();
        let mut boundary = Vec::with_capacity(self.patches.len() * 4 * steps);
        let mut bpos = Vec::with_capacity(self.patches.len() * 4 * steps);
        for (k, e) in edges.iter().enumerate() {
            let piece = self.piece(k);
            for i in 0..side {
                for j in 0..side {
                    if i == 0 || j == 0 || i == steps || j == steps {
                        boundary.push((k * per + i * side + j) as u32);
                        bpos.push(boundary_point(e.as_ref(), &piece, (i, j), steps));
                    }
                }
            }
        }
        let root = weld(n_grid, &boundary, &bpos, self.tol)?;
        // 2. The roots in grid order: position, exact normal and curvatures. The basis is
        //    tabulated once per grid (per degree), each patch's net contracted along v once
        //    per column, so a point costs a few small dot products.
        let mut tables = GridTables::new(self.opts.basis, steps);
        let n_roots = (0..n_grid).filter(|&g| root[g] as usize == g).count();
        let mut id = vec![u32::MAX; n_grid];
        let max_faces = self.patches.len() * 2 * steps * steps;
        let mut mesh = NetworkMesh {
            soup: PolygonSoup::new(),
            irregular: Vec::new(),
            steps,
            root: Vec::new(),
            patch_ends: Vec::with_capacity(self.patches.len()),
            origin: OnceLock::new(),
            face_patch: OnceLock::new(),
        };
        // The mesh's arrays are written once into fresh memory (at 64 steps the teapot's
        // positions and corners are 3.1 MB each, ~770 pages of 4 KiB): most of each in a
        // few 2 MiB huge pages where the kernel has them (BENCHMARKS.md, the teapot's third
        // round: −1 100 page faults for `patches -o t.obj`, −1 900 for `-o t.ply`).
        mesh.soup.positions = fresh_array(n_roots);
        mesh.soup.indices = fresh_array(3 * max_faces);
        mesh.soup.offsets = fresh_array(max_faces + 1);
        mesh.soup.offsets.push(0);
        let (want_normals, want_curvatures) = match attributes {
            VertexAttributes::Exact => (true, true),
            VertexAttributes::Normals => (true, false),
            VertexAttributes::None => (false, false),
        };
        let cap = |want: bool| if want { n_roots } else { 0 };
        let mut normals = fresh_array(cap(want_normals));
        let mut scalars: [Vec<f64>; 4] = std::array::from_fn(|_| fresh_array(cap(want_curvatures)));
        let ts: Vec<f64> = (0..side).map(|i| lerp01(i, steps)).collect();
        for (k, e) in edges.iter().enumerate() {
            let piece = self.piece(k);
            let eval = tables.patch(&piece, &self.patches[k]);
            for i in 0..side {
                for j in 0..side {
                    let g = k * per + i * side + j;
                    if root[g] as usize != g {
                        continue;
                    }
                    let (u, v) = (ts[i], ts[j]);
                    let n = mesh.soup.positions.len() as u32;
                    id[g] = n;
                    let on_edge = i == 0 || j == 0 || i == steps || j == steps;
                    let point = if want_normals {
                        let d = eval.derivatives(i, j);
                        let (normal, c, regularity) = match regular_curvatures(&d) {
                            Some(c) => (c.normal, [c.k1, c.k2, c.mean, c.gaussian], None),
                            None => {
                                let g = piece.surface().geometry(u, v);
                                let c = [g.k1, g.k2, g.mean, g.gaussian];
                                (g.normal, c, Some(g.regularity))
                            }
                        };
                        if let Some(r) = regularity.filter(|r| *r != Regularity::Regular) {
                            mesh.irregular.push((n, r));
                        }
                        normals.push(normal);
                        if want_curvatures {
                            for (s, x) in scalars.iter_mut().zip(c) {
                                s.push(x);
                            }
                        }
                        d.point
                    } else if on_edge {
                        // Taken from the canonical edges below when there are some.
                        [0.0; 3]
                    } else {
                        eval.point(i, j)
                    };
                    let p = if on_edge {
                        boundary_point(e.as_ref(), &piece, (i, j), steps)
                    } else {
                        point
                    };
                    mesh.soup.positions.push(p);
                }
            }
        }
        // The vertex ids of two grid rows at a time, each looked up once.
        let (mut lower, mut upper) = (vec![0u32; side], vec![0u32; side]);
        for k in 0..self.patches.len() {
            let row = |i: usize, ids: &mut [u32]| {
                for (j, x) in ids.iter_mut().enumerate() {
                    *x = id[root[k * per + i * side + j] as usize];
                }
            };
            row(0, &mut lower);
            for i in 0..steps {
                row(i + 1, &mut upper);
                for j in 0..steps {
                    let (a, b, c, d) = (lower[j], upper[j], upper[j + 1], lower[j + 1]);
                    for tri in [[a, b, c], [a, c, d]] {
                        if tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2] {
                            // `push_polygon` without the call: at most 3 · 2²⁵ corners
                            // (2 triangles per cell, cells < MAX_GRID_VERTICES).
                            mesh.soup.indices.extend_from_slice(&tri);
                            mesh.soup.offsets.push(mesh.soup.indices.len() as u32);
                        }
                    }
                }
                std::mem::swap(&mut lower, &mut upper);
            }
            mesh.patch_ends.push((mesh.soup.offsets.len() - 1) as u32);
        }
        mesh.root = root;
        if want_normals {
            mesh.soup.attributes.vertex_normals = Some(normals);
        }
        if want_curvatures {
            mesh.soup.attributes.extra_vertex = scalar_properties(scalars);
        }
        Ok(mesh)
    }

    /// For a Bézier patch, its four boundary curves at `steps + 1` points each (indexed by
    /// [`DomainEdge`], along increasing parameter), evaluated from each edge's control
    /// polygon in the direction that is lexicographically smaller, so that patches sharing
    /// the polygon get the same bits. `None` in the B-spline basis (its edges depend on
    /// three rows of control points).
    fn canonical_edges(&self, k: usize, steps: usize) -> Option<[Vec<[f64; 3]>; 4]> {
        if self.opts.basis != CubicBasis::Bezier {
            return None;
        }
        let p = &self.patches[k];
        let [m, n] = p.degree();
        let polygon = |e: DomainEdge| -> Vec<[f64; 3]> {
            match e {
                DomainEdge::UMin => (0..=n).map(|j| p.control_point(0, j)).collect(),
                DomainEdge::UMax => (0..=n).map(|j| p.control_point(m, j)).collect(),
                DomainEdge::VMin => (0..=m).map(|i| p.control_point(i, 0)).collect(),
                DomainEdge::VMax => (0..=m).map(|i| p.control_point(i, n)).collect(),
            }
        };
        Some(EDGES.map(|e| {
            let poly = polygon(e);
            let mut rev = poly.clone();
            rev.reverse();
            let flip = rev
                .iter()
                .flatten()
                .map(|x| x.to_bits())
                .lt(poly.iter().flatten().map(|x| x.to_bits()));
            let (src, flip) = if flip { (rev, true) } else { (poly, false) };
            (0..=steps)
                .map(|s| casteljau(&src, lerp01(if flip { steps - s } else { s }, steps)))
                .collect()
        }))
    }
}

/// An empty vector for `n` elements written once into fresh memory. Of 1 MiB or more, its
/// capacity is `n` plus 2 MiB, advised with [`with_huge_capacity`]: only the 2 MiB-aligned
/// blocks of an allocation can be huge pages, and the padding puts all of the data past its
/// first 2 MiB boundary in them (without it a 3 MB array holds one such block half the
/// time, none otherwise). The padding is address space only: past the last 2 MiB block the
/// data touches it is never faulted in, and that block is backed whole (up to 2 MiB − 4 KiB
/// more resident memory than 4 KiB pages, per array).
fn fresh_array<T>(n: usize) -> Vec<T> {
    const HUGE: usize = 2 << 20;
    let size = size_of::<T>().max(1);
    if n.saturating_mul(size) < HUGE / 2 {
        return Vec::with_capacity(n);
    }
    with_huge_capacity(n.saturating_add(HUGE / size))
}

/// The position of boundary grid point `(i, j)` of a patch: from its canonical edge curves
/// when it has them (a Bézier net), else evaluated.
fn boundary_point(
    edges: Option<&[Vec<[f64; 3]>; 4]>,
    piece: &Piece<'_>,
    (i, j): (usize, usize),
    steps: usize,
) -> [f64; 3] {
    match edges {
        Some(e) if i == 0 => e[0][j],
        Some(e) if i == steps => e[1][j],
        Some(e) if j == 0 => e[2][i],
        Some(e) => e[3][i],
        None => piece.surface().point(lerp01(i, steps), lerp01(j, steps)),
    }
}

/// For each of `n` grid points, the first grid point it is welded to: the `boundary` points
/// (at `pos`) within `tol` of each other in every coordinate merged by union–find, every
/// other point its own. Bit-identical points (most of the coincident ones: shared edges of
/// Bézier nets, collapsed edges, repeated patches) are merged first by sorting, so that the
/// near-pair search sees each position once.
///
/// # Errors
/// [`Error::InvalidControl`] when the distinct boundary points are piled so densely within
/// the tolerance that the search would compare more than `2²⁸ + 64 n` pairs (an
/// adversarial pile of patches perturbed at rounding level; no real network comes near).
fn weld(n: usize, boundary: &[u32], pos: &[[f64; 3]], tol: f64) -> Result<Vec<u32>, Error> {
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn find(p: &mut [u32], mut x: u32) -> u32 {
        while p[x as usize] != x {
            p[x as usize] = p[p[x as usize] as usize];
            x = p[x as usize];
        }
        x
    }
    let union = |parent: &mut [u32], a: u32, b: u32| {
        let (ri, rj) = (find(parent, a), find(parent, b));
        let (lo, hi) = (ri.min(rj), ri.max(rj));
        parent[hi as usize] = lo;
    };
    // Exact duplicates: sorted by their bits (−0 as +0), each run joined to its first. The
    // keys are made once and sorted as tuples with their index, as in `near_pairs` (a key
    // made at every comparison, an array map that did not inline, was a tenth of a 64-step
    // teapot's `patches -o t.obj`); the roots are the smallest of each class (`union`),
    // whatever the order within a run.
    let bits = |x: f64| (if x == 0.0 { 0.0 } else { x }).to_bits();
    let mut order: Vec<((u64, u64, u64), u32)> = pos
        .iter()
        .zip(0..)
        .map(|(p, k)| ((bits(p[0]), bits(p[1]), bits(p[2])), k))
        .collect();
    order.sort_unstable();
    let mut reps = Vec::new();
    for (r, &(key, k)) in order.iter().enumerate() {
        let k = k as usize;
        if r > 0 && key == order[r - 1].0 {
            let first = boundary[reps.last().copied().unwrap_or(k)];
            union(&mut parent, first, boundary[k]);
        } else {
            reps.push(k);
        }
    }
    let rep_pos: Vec<[f64; 3]> = reps.iter().map(|&k| pos[k]).collect();
    let budget = (1usize << 28).saturating_add(64usize.saturating_mul(reps.len()));
    let (pairs, _) = near_pairs(&rep_pos, tol, usize::MAX, budget);
    let Some(pairs) = pairs else {
        return Err(Error::InvalidControl {
            object: "patch network",
            reason: format!(
                "the patches' boundary points are piled up within the tolerance {tol:e} \
                 (more than {budget} near pairs to compare): overlapping patches"
            ),
        });
    };
    for (a, b) in pairs {
        union(&mut parent, boundary[reps[a]], boundary[reps[b]]);
    }
    for &b in boundary {
        let r = find(&mut parent, b);
        parent[b as usize] = r;
    }
    Ok(parent)
}

/// The basis values of one grid's parameters `t_i = i/steps`, tabulated once and shared by
/// every patch: for bicubic nets the rows `T^(k)(t_i) M` of the network's basis (`k = 0, 1,
/// 2`), for Bézier nets of other degrees the Bernstein values and derivatives per degree.
struct GridTables {
    steps: usize,
    cubic: Vec<[[f64; 4]; 3]>,
    /// Per degree: the values `[order][i]`, each `degree + 1` long.
    bernstein: Vec<(usize, Vec<[Vec<f64>; 3]>)>,
}

/// One patch's grid evaluator (see [`GridTables`]).
enum PatchGrid<'a> {
    /// Bicubic: per grid column `j`, the net contracted along `v` for each order `l`,
    /// `R[j][l][a] = Σ_b T^(l)(v_j) M_b P_ab`, as [`BicubicPatch`] sums it.
    Cubic {
        rows: &'a [[[f64; 4]; 3]],
        columns: Vec<[[[f64; 3]; 4]; 3]>,
    },
    /// Other degrees: the Bernstein tables of `u` and `v` and the net.
    General {
        bu: &'a [[Vec<f64>; 3]],
        bv: &'a [[Vec<f64>; 3]],
        patch: &'a BezierPatch,
    },
}

impl GridTables {
    fn new(basis: CubicBasis, steps: usize) -> Self {
        let m = basis.matrix();
        let cubic = (0..=steps)
            .map(|i| {
                let t = power_rows(lerp01(i, steps));
                std::array::from_fn(|k| row_times(&t[k], m))
            })
            .collect();
        Self {
            steps,
            cubic,
            bernstein: Vec::new(),
        }
    }

    /// The Bernstein table of degree `n`, made on first use.
    fn bernstein(&mut self, n: usize) -> usize {
        if let Some(k) = self.bernstein.iter().position(|(d, _)| *d == n) {
            return k;
        }
        let rows = (0..=self.steps)
            .map(|i| {
                let mut out: [Vec<f64>; 3] = Default::default();
                bernstein(n, lerp01(i, self.steps), &mut out);
                out
            })
            .collect();
        self.bernstein.push((n, rows));
        self.bernstein.len() - 1
    }

    /// The evaluator of one patch (`piece` is `patch` in the network's basis).
    fn patch<'a>(&'a mut self, piece: &Piece<'_>, patch: &'a BezierPatch) -> PatchGrid<'a> {
        match piece {
            Piece::Bicubic(b) => {
                let columns = self
                    .cubic
                    .iter()
                    .map(|rows| {
                        std::array::from_fn(|l| {
                            std::array::from_fn(|a| {
                                let mut r = [0.0; 3];
                                for (w, p) in rows[l].iter().zip(&b.control[a]) {
                                    r = axpy(r, *w, *p);
                                }
                                r
                            })
                        })
                    })
                    .collect();
                PatchGrid::Cubic {
                    rows: &self.cubic,
                    columns,
                }
            }
            Piece::General(p) => {
                let [m, n] = p.degree();
                let (ku, kv) = (self.bernstein(m), self.bernstein(n));
                PatchGrid::General {
                    bu: &self.bernstein[ku].1,
                    bv: &self.bernstein[kv].1,
                    patch,
                }
            }
        }
    }
}

impl PatchGrid<'_> {
    /// The point at grid point `(i, j)`, bit for bit that of
    /// [`derivatives`](Self::derivatives).
    #[inline]
    fn point(&self, i: usize, j: usize) -> [f64; 3] {
        match self {
            PatchGrid::Cubic { rows, columns } => {
                let mut out = [0.0; 3];
                for (w, x) in rows[i][0].iter().zip(&columns[j][0]) {
                    out = axpy(out, *w, *x);
                }
                out
            }
            PatchGrid::General { bu, bv, patch } => {
                let n = patch.degree()[1];
                tensor(patch.control(), n + 1, &bu[i][0], &bv[j][0])
            }
        }
    }

    /// The derivatives at grid point `(i, j)`: bit for bit those of the patch's
    /// [`Surface::derivatives`] at `(t_i, t_j)` (the same products summed in the same order).
    #[inline]
    fn derivatives(&self, i: usize, j: usize) -> SurfaceDerivatives {
        match self {
            PatchGrid::Cubic { rows, columns } => {
                let (a, r) = (&rows[i], &columns[j]);
                let dot = |k: usize, l: usize| {
                    let mut out = [0.0; 3];
                    for (w, x) in a[k].iter().zip(&r[l]) {
                        out = axpy(out, *w, *x);
                    }
                    out
                };
                SurfaceDerivatives::from_orders(dot)
            }
            PatchGrid::General { bu, bv, patch } => {
                let n = patch.degree()[1];
                SurfaceDerivatives::from_orders(|k, l| {
                    tensor(patch.control(), n + 1, &bu[i][k], &bv[j][l])
                })
            }
        }
    }
}

/// The pairs `(i, j)`, `i < j`, of points within `tol` of each other in every coordinate,
/// ascending. Sorting, not hashing: the points are sorted by the cell of a grid of side
/// `8·tol` they fall in (by their exact bits when `tol` is 0), and each is compared with
/// the points of the cells that `[p − 2·tol, p + 2·tol]` reaches in each axis, found by
/// binary search. Rounding is monotone, so a point `q` within `tol` of `p` has its cell
/// index between those of `p − 2·tol` and `p + 2·tol`: at most three values per axis
/// (one or two but where the coordinates' precision is coarser than the tolerance), and a
/// point is within `2·tol` of a cell face in an axis with probability 1/2, so about 3.4
/// cells are searched per point: O(n log n) in all, no allocation per cell. The cells are
/// counted from the points' smallest coordinates, so that they never saturate.
///
/// The work is bounded for piles of points: a point that would be compared with more than
/// `per_point` others is **crowded** (second value; its pairs are left out), and once more
/// than `budget` comparisons are made in all the search stops (first value `None`).
fn near_pairs(
    points: &[[f64; 3]],
    tol: f64,
    per_point: usize,
    budget: usize,
) -> (Option<Vec<(usize, usize)>>, Vec<bool>) {
    let cell = 8.0 * tol;
    let mut lo = [f64::INFINITY; 3];
    for p in points {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
        }
    }
    // Offsets from the smallest coordinates are ≥ 0, so truncation is floor; saturating
    // float-to-int casts only where a coordinate is more than 2⁶³ cells from the smallest.
    let index = |x: f64, a: usize| ((x - lo[a]) / cell) as i64;
    let key = |p: &[f64; 3]| -> [i64; 3] {
        if tol > 0.0 {
            [index(p[0], 0), index(p[1], 1), index(p[2], 2)]
        } else {
            p.map(|x| (if x == 0.0 { 0.0 } else { x }).to_bits() as i64)
        }
    };
    // Tuples, not arrays: their comparison inlines (the sort and the searches are most of
    // the cost). u32 indices: the callers pass at most MAX_GRID_VERTICES points.
    let mut order: Vec<((i64, i64, i64), u32)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let [x, y, z] = key(p);
            ((x, y, z), i as u32)
        })
        .collect();
    order.sort_unstable();
    let mut out = Vec::new();
    let mut crowded = vec![false; points.len()];
    let mut mine = Vec::new();
    let mut spent = 0usize;
    for (i, p) in points.iter().enumerate() {
        let k = key(p);
        // The cells each axis must search: those of p − 2·tol, p and p + 2·tol.
        let cells = |a: usize| -> ([i64; 3], usize) {
            if tol > 0.0 {
                let mut c = [index(p[a] - 2.0 * tol, a), k[a], index(p[a] + 2.0 * tol, a)];
                c.sort_unstable();
                let mut n = 1;
                for t in 1..3 {
                    if c[t] != c[n - 1] {
                        c[n] = c[t];
                        n += 1;
                    }
                }
                (c, n)
            } else {
                ([k[a]; 3], 1)
            }
        };
        let ((xs, nx), (ys, ny), (zs, nz)) = (cells(0), cells(1), cells(2));
        mine.clear();
        let mut seen = 0usize;
        'cells: for &cx in &xs[..nx] {
            for &cy in &ys[..ny] {
                let lo = (cx, cy, zs[0]);
                let hi = (cx, cy, zs[nz - 1]);
                let start = order.partition_point(|(c, _)| *c < lo);
                for &(c, j) in &order[start..] {
                    if c > hi {
                        break;
                    }
                    let j = j as usize;
                    if j == i {
                        continue;
                    }
                    seen += 1;
                    spent += 1;
                    if seen > per_point {
                        crowded[i] = true;
                        break 'cells;
                    }
                    if spent > budget {
                        return (None, crowded);
                    }
                    if j > i && (0..3).all(|a| (points[j][a] - p[a]).abs() <= tol) {
                        mine.push(j);
                    }
                }
            }
        }
        if !crowded[i] {
            mine.sort_unstable();
            out.extend(mine.iter().map(|&j| (i, j)));
        }
    }
    (Some(out), crowded)
}

/// `k / n`, exactly 1 at `k = n`.
fn lerp01(k: usize, n: usize) -> f64 {
    crate::tessellate::lerp([0.0, 1.0], k, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `near_pairs` finds exactly the pairs a brute-force comparison finds, on clusters of
    /// points straddling cell faces, exact duplicates, and with a zero tolerance.
    #[test]
    fn near_pairs_is_the_brute_force_answer() {
        let mut rng = egregium_testkit::Rng(14);
        let mut next = || rng.uniform();
        let tol = 1e-3;
        let mut pts = Vec::new();
        for _ in 0..300 {
            let c = [next(), next(), next()].map(|x| (x * 20.0).round() * 0.004);
            // A cluster around a point on (or near) the cell grid.
            for _ in 0..4 {
                pts.push(c.map(|x| x + (next() - 0.5) * 2.4 * tol));
            }
            pts.push(c);
            pts.push(c);
        }
        for t in [tol, 0.0] {
            let mut brute = Vec::new();
            for i in 0..pts.len() {
                for j in i + 1..pts.len() {
                    if (0..3).all(|a| (pts[j][a] - pts[i][a]).abs() <= t) {
                        brute.push((i, j));
                    }
                }
            }
            let (found, crowded) = near_pairs(&pts, t, usize::MAX, usize::MAX);
            let found = found.unwrap();
            assert!(!crowded.contains(&true));
            assert_eq!(found, brute, "tol {t}");
            // Every cluster holds a duplicated point; with tol > 0 its others pair up too.
            assert!(
                found.len() >= if t > 0.0 { 1500 } else { 300 },
                "{}",
                found.len()
            );
            // Far from the origin the cells, counted from the smallest coordinates, do not
            // saturate (before, every point beyond 2⁶³ cells shared one extreme cell).
            let far: Vec<[f64; 3]> = pts.iter().map(|p| p.map(|x| x + 1e12)).collect();
            let mut brute = Vec::new();
            for i in 0..far.len() {
                for j in i + 1..far.len() {
                    if (0..3).all(|a| (far[j][a] - far[i][a]).abs() <= t) {
                        brute.push((i, j));
                    }
                }
            }
            assert_eq!(
                near_pairs(&far, t, usize::MAX, usize::MAX).0.unwrap(),
                brute
            );
        }
        // A pile: each point has 999 others in reach, more than 64: all crowded, no pairs;
        // with a budget of 10⁴ comparisons the search stops.
        let pile = vec![[0.5; 3]; 1000];
        let (pairs, crowded) = near_pairs(&pile, tol, 64, usize::MAX);
        assert_eq!(pairs, Some(vec![]));
        assert!(crowded.iter().all(|&c| c));
        assert_eq!(near_pairs(&pile, tol, usize::MAX, 10_000).0, None);
        assert_eq!(
            near_pairs(&pile, tol, 999, usize::MAX).0.unwrap().len(),
            999 * 500
        );
    }
}
