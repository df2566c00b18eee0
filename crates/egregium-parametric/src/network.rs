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
//! pairs are the edges whose midpoints fall in neighbouring cells of a hash grid of the
//! tolerance's size, so matching is linear in the number of edges, not quadratic.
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
//! the tolerance are merged into the first of them (union–find over the same hash grid), and
//! triangles whose corners merged (at collapsed edges) are left out. So a network whose
//! patches share edges exactly comes out without cracks, and a collapsed edge gives a fan
//! of `steps` triangles and no degenerate one. Triangles of cell `(i, j)` are
//! `(a, b, c), (a, c, d)` as in [`crate::tessellate()`], so each patch keeps its own
//! orientation (`S_u × S_v`).

use egregium_core::PolygonSoup;

use crate::bezier::{BezierPatch, BicubicPatch, casteljau};
use crate::cubic::CubicBasis;
use crate::error::Error;
use crate::surface::{DomainEdge, Regularity, Surface};
use crate::tessellate::{MAX_GRID_VERTICES, scalar_properties};
use crate::vec::{dot, norm, sub};

/// Samples per edge for matching and continuity.
const EDGE_SAMPLES: usize = 17;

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
    /// part in the pairs found first.
    pub ambiguous: Vec<PatchEdge>,
    /// The largest C⁰ gap over the shared edges (0 when none).
    pub c0_max_gap: f64,
    /// The largest G¹ angle in degrees.
    pub g1_max_angle_deg: f64,
    /// The largest C¹ jump.
    pub c1_max_jump: f64,
}

/// A tessellated network: the welded soup with the exact attributes (as
/// [`crate::Tessellation`]), and where each vertex came from.
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkMesh {
    /// Triangles, positions, exact normals and `k1`, `k2`, `mean`, `gaussian`.
    pub soup: PolygonSoup,
    /// The patch and `(u, v)` each vertex was evaluated at (the first patch that produced
    /// it).
    pub origin: Vec<(u32, [f64; 2])>,
    /// The patch of each triangle.
    pub face_patch: Vec<u32>,
    /// The vertices whose geometry is not regular, ascending, with how it was obtained.
    pub irregular: Vec<(u32, Regularity)>,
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
        let mut ambiguous = vec![false; samples.len()];
        for (i, j) in near_pairs(&mids, self.tol) {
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
    /// [`MAX_GRID_VERTICES`] grid vertices in all.
    pub fn tessellate(&self, steps: usize) -> Result<NetworkMesh, Error> {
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
        // Grid points of all patches: the geometry once per point, the position from the
        // canonical edge curves on the boundary, and which points are on a boundary.
        let n_total = total.unwrap_or(0);
        let mut geo = Vec::with_capacity(n_total);
        let mut pos: Vec<[f64; 3]> = Vec::with_capacity(n_total);
        let mut boundary = Vec::new();
        for k in 0..self.patches.len() {
            let piece = self.piece(k);
            let edges = self.canonical_edges(k, steps);
            for i in 0..side {
                for j in 0..side {
                    let g = piece.surface().geometry(lerp01(i, steps), lerp01(j, steps));
                    let on_edge = i == 0 || j == 0 || i == steps || j == steps;
                    let p = match (&edges, on_edge) {
                        (Some(e), true) if i == 0 => e[0][j],
                        (Some(e), true) if i == steps => e[1][j],
                        (Some(e), true) if j == 0 => e[2][i],
                        (Some(e), true) => e[3][i],
                        _ => g.point,
                    };
                    if on_edge {
                        boundary.push(pos.len());
                    }
                    pos.push(p);
                    geo.push(g);
                }
            }
        }
        let root = self.weld(&pos, &boundary);
        // Number the roots in order and evaluate their geometry.
        let mut id = vec![u32::MAX; pos.len()];
        let mut mesh = NetworkMesh {
            soup: PolygonSoup::new(),
            origin: Vec::new(),
            face_patch: Vec::new(),
            irregular: Vec::new(),
        };
        let mut normals = Vec::new();
        let mut scalars: [Vec<f64>; 4] = Default::default();
        for g in 0..pos.len() {
            if root[g] != g {
                continue;
            }
            let (k, rest) = (g / (side * side), g % (side * side));
            let (u, v) = (lerp01(rest / side, steps), lerp01(rest % side, steps));
            let geo = &geo[g];
            let n = mesh.origin.len() as u32;
            id[g] = n;
            if geo.regularity != Regularity::Regular {
                mesh.irregular.push((n, geo.regularity));
            }
            mesh.soup.positions.push(pos[g]);
            mesh.origin.push((k as u32, [u, v]));
            normals.push(geo.normal);
            for (s, x) in scalars
                .iter_mut()
                .zip([geo.k1, geo.k2, geo.mean, geo.gaussian])
            {
                s.push(x);
            }
        }
        for k in 0..self.patches.len() {
            let vid = |i: usize, j: usize| id[root[k * side * side + i * side + j]];
            for i in 0..steps {
                for j in 0..steps {
                    let (a, b, c, d) = (vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1));
                    for tri in [[a, b, c], [a, c, d]] {
                        if tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2] {
                            mesh.soup.push_polygon(&tri);
                            mesh.face_patch.push(k as u32);
                        }
                    }
                }
            }
        }
        mesh.soup.attributes.vertex_normals = Some(normals);
        mesh.soup.attributes.extra_vertex = scalar_properties(scalars);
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

    /// For each grid point, the first grid point it is welded to: the boundary points within
    /// the tolerance (in every coordinate) merged by union–find.
    fn weld(&self, pos: &[[f64; 3]], boundary: &[usize]) -> Vec<usize> {
        let mut parent: Vec<usize> = (0..pos.len()).collect();
        fn find(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        let pts: Vec<[f64; 3]> = boundary.iter().map(|&b| pos[b]).collect();
        for (a, b) in near_pairs(&pts, self.tol) {
            let (ri, rj) = (
                find(&mut parent, boundary[a]),
                find(&mut parent, boundary[b]),
            );
            let (lo, hi) = (ri.min(rj), ri.max(rj));
            parent[hi] = lo;
        }
        (0..pos.len()).map(|x| find(&mut parent, x)).collect()
    }
}

/// The pairs `(i, j)`, `i < j`, of points within `tol` of each other in every coordinate,
/// ascending: points are bucketed in a hash grid of cells of side `tol` (by their exact bits
/// when `tol` is 0) and compared with the 27 neighbouring cells, so the cost is linear in
/// the points plus the pairs found.
fn near_pairs(points: &[[f64; 3]], tol: f64) -> Vec<(usize, usize)> {
    use std::collections::HashMap;
    let key = |p: [f64; 3]| -> [i64; 3] {
        if tol > 0.0 {
            // Saturating float-to-int casts: huge coordinates share the extreme cells.
            p.map(|x| (x / tol).floor() as i64)
        } else {
            p.map(|x| (if x == 0.0 { 0.0 } else { x }).to_bits() as i64)
        }
    };
    let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (i, p) in points.iter().enumerate() {
        cells.entry(key(*p)).or_default().push(i);
    }
    let reach: i64 = if tol > 0.0 { 1 } else { 0 };
    let mut out = Vec::new();
    for (i, p) in points.iter().enumerate() {
        let k = key(*p);
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                for dz in -reach..=reach {
                    let c = [
                        k[0].saturating_add(dx),
                        k[1].saturating_add(dy),
                        k[2].saturating_add(dz),
                    ];
                    for &j in cells.get(&c).map_or(&[][..], Vec::as_slice) {
                        if j > i && (0..3).all(|a| (points[j][a] - p[a]).abs() <= tol) {
                            out.push((i, j));
                        }
                    }
                }
            }
        }
    }
    out.sort_unstable();
    out
}

/// `k / n`, exactly 1 at `k = n`.
fn lerp01(k: usize, n: usize) -> f64 {
    crate::tessellate::lerp([0.0, 1.0], k, n)
}
