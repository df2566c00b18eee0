//! The topology and defect diagnosis of a [`PolygonSoup`] as given, before any repair.
//!
//! [`diagnose`] takes one of two paths, which give the same counts, flags and bounding box
//! bit for bit and the same sums (area, volume, centroid, mean edge length) to rounding
//! (the tests run both on every soup the first one takes):
//!
//! - **Triangles** (every face a triangle of three distinct, valid corners; every vertex
//!   with one fan — the common case of a clean mesh, with or without boundary): a pass
//!   over the triangles that validates them and counts each vertex's corners, one that
//!   sums the measures and the edge lengths (in blocks, see "Measures" below) while it
//!   scatters the corners into per-vertex buckets (a counting sort; each entry the face's
//!   next and previous vertex), and one pass over the vertices that checks that each
//!   vertex's faces form one fan. A closed fan (the usual vertex) is recognised by
//!   following its links and needs nothing more; anything else sorts its handful of edges,
//!   and finds duplicate faces in the bucket of their smallest corner. One fan per vertex
//!   makes the face components those of the vertices joined by edges (union-find over
//!   vertices) and the boundary loops those of the boundary edges on the vertices. It
//!   gives up as soon as a vertex has two fans, and the general path starts over.
//! - **General** (polygons, invalid faces, repeated corners, several fans at a vertex): one
//!   pass over the faces (validity, polygon sizes, referenced vertices, repeated corners),
//!   one that scatters every face edge into a bucket of its smaller endpoint and accumulates
//!   the measures, one over the buckets (edge matching by sorting each small bucket,
//!   union-find of faces and of corners), and one over the corners (vertex manifoldness).
//!   Duplicate faces are counted by a counting sort on their smallest corner.
//!
//! Neither hashes edges or faces. Duplicate positions (both paths) go through a bitmap
//! filter, which sends only the vertices whose coordinate hash collides to an exact hash
//! table of those few.
//!
//! # Topology is that of the stored polygons
//!
//! Edges, manifoldness, watertightness, winding, components, boundary loops and the Euler
//! characteristic are computed on the polygons as stored, not on their triangulation. The
//! peers (libigl, trimesh; see `../shared/peers/oracle.py`) compute them on the
//! fan-triangulated mesh. On a triangle mesh the two agree by construction. On a polygon mesh
//! they agree as long as no fan diagonal coincides with an edge or a diagonal of another
//! face; where one does (Blender's Suzanne: two folded quads `(70,196,138,137)` and
//! `(70,137,138,197)` whose fans share the diagonal `70–138` and produce the same triangle
//! twice), the triangulation has a non-manifold edge and a duplicate face that the polygons
//! do not have, and one edge fewer, so its Euler characteristic is one higher. We report the
//! polygons: the defect belongs to the triangulation, not to the file.
//!
//! # Measures are those of the fan triangulation
//!
//! `surface_area`, `volume` and `centroid_area_weighted` are sums over the fan triangles
//! `(c0,c1,c2), (c0,c2,c3), …` of each face, evaluated with the peers' own per-triangle
//! formulas (libigl's `doublearea`, trimesh's mass-properties integrand) and summed with
//! Neumaier's compensated summation, so that they agree with the peers to ~1e-15 relative.
//! The triangle path takes one cross product per triangle (libigl's) for all three and sums
//! plainly within blocks of 128 triangles, compensated across blocks: within ~1.5e-14 of
//! the sum of the terms' absolute values (the bound is at `FaceSums`), ~1e-16 relative on
//! the meshes of `../shared/meshes`.
//!
//! # Which faces take part
//!
//! A face takes part in the topology and the measures when its offsets are well formed,
//! every corner refers to an existing vertex, and it has at least three corners. Faces
//! with fewer corners are counted in `n_faces`, `polygon_sides_histogram` and
//! `n_faces_under_3_corners` only (they have no triangle, no area and, like in the peers,
//! do not reference their vertices); invalid faces (which no reader produces) only in
//! `n_faces` and `n_faces_invalid`. The Euler characteristic counts the faces that take
//! part.

use std::collections::BTreeMap;

use crate::PolygonSoup;
use crate::sum::Sum;

/// What a soup contains, computed on the soup as given (before any repair).
///
/// Field names are the stable keys of `egregium info --json`. Each field says how it is
/// defined and, where the definition differs from the reference value of
/// `../shared/peers/oracle.py` (libigl / trimesh on the fan-triangulated mesh), how.
/// "Faces that take part" are those of the module documentation: valid, with at least three
/// corners.
#[derive(Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Diagnosis {
    /// All vertices of the soup, referenced or not (oracle `n_vertices`).
    pub n_vertices: usize,
    /// Vertices that at least one face taking part refers to (oracle
    /// `n_referenced_vertices`).
    pub n_referenced_vertices: usize,
    /// `n_vertices − n_referenced_vertices` (oracle `n_unreferenced_vertices`).
    pub n_unreferenced_vertices: usize,
    /// Stored faces (polygons), all of them, as the file holds them. The oracle's `n_faces`
    /// counts triangles; ours compares with its `n_polygons` (OBJ/OFF) and, on triangle
    /// meshes, with its `n_faces`.
    pub n_faces: usize,
    /// Triangles of the fan triangulation: `Σ (k − 2)` over faces taking part with `k`
    /// corners (oracle `n_faces`).
    pub n_triangles: usize,
    /// Number of stored faces by number of corners, invalid faces excepted (oracle
    /// `polygon_sides_histogram`, which it gives for OBJ and OFF files).
    pub polygon_sides_histogram: BTreeMap<usize, usize>,
    /// Undirected edges `{a, b}` of the stored faces taking part: the pairs of cyclically
    /// consecutive corners; fan diagonals are not edges. A repeated corner `(…, a, a, …)`
    /// gives the edge `{a, a}`, as in the peers. The oracle's `n_edges` counts the edges of
    /// the triangulation; ours compares with its `n_polygon_edges` (OBJ/OFF) and, on
    /// triangle meshes, with its `n_edges`.
    pub n_edges: usize,
    /// Edges used by exactly one face corner pair (oracle `n_boundary_edges`).
    pub n_boundary_edges: usize,
    /// Edges used more than twice (oracle `n_nonmanifold_edges`; on the triangulation).
    /// An edge used twice by one face counts as used twice.
    pub n_nonmanifold_edges: usize,
    /// Referenced vertices whose incident faces do not form one edge-connected fan: the
    /// faces around the vertex, joined when they share an edge at that vertex, form more
    /// than one group. This is libigl's `is_vertex_manifold`, which the oracle uses; as
    /// there, a vertex on a non-manifold edge whose fans all meet at that edge is not
    /// counted (it is reported through `n_nonmanifold_edges`).
    pub n_nonmanifold_vertices: usize,
    /// Connected components of the faces taking part, two faces connected when they share
    /// an edge (non-manifold edges included), as libigl's `facet_components` (oracle
    /// `n_components`).
    pub n_components: usize,
    /// Boundary loops: connected components of the graph of boundary edges whose nodes
    /// are the vertex *fans* (the groups of `n_nonmanifold_vertices`), so that two loops
    /// that only touch at a non-manifold vertex stay two loops, as they become in a
    /// half-edge mesh that splits such vertices. On a manifold vertex the fan is the vertex.
    /// Equals the oracle's `n_boundary_loops` (libigl's `boundary_loop_all`) on
    /// edge-manifold meshes, pinched ones included; on meshes with non-manifold edges the
    /// oracle counts components of the boundary graph on *vertices*, which is our
    /// `n_boundary_components`.
    pub n_boundary_loops: usize,
    /// Number of boundary edges of each boundary loop, descending. On a simple cycle this
    /// is its number of vertices, libigl's loop length (oracle `boundary_loop_lengths`,
    /// given only for edge-manifold meshes). Where loops touch at a vertex, libigl's walk
    /// counts that vertex in the first loop only (a bowtie's triangles give `[3, 2]`); we
    /// count edges (`[3, 3]`).
    pub boundary_loop_lengths: Vec<usize>,
    /// Connected components of the graph of boundary edges on the vertices: loops that
    /// touch at a vertex count as one. The oracle's `n_boundary_loops` on meshes that are
    /// not edge-manifold; equal to `n_boundary_loops` on vertex-manifold meshes.
    pub n_boundary_components: usize,
    /// `n_referenced_vertices − n_edges + F`, `F` the faces taking part. On the stored
    /// polygons (see the module documentation); the oracle's `euler_characteristic` is that
    /// of the triangulation and agrees unless fan diagonals coincide.
    pub euler_characteristic: i64,
    /// `Σ` over components of the genus, `(2·n_components − χ − n_boundary_loops) / 2`, given
    /// only where the mesh is edge-manifold, vertex-manifold and consistently wound (and
    /// non-empty); `None` otherwise. The oracle's `genus` is the same formula, reported
    /// always, with `genus_valid` saying whether it means anything.
    pub genus: Option<i64>,
    /// No edge is used more than twice (libigl's `is_edge_manifold`; true when empty).
    pub is_edge_manifold: bool,
    /// `n_nonmanifold_vertices == 0` (libigl's `is_vertex_manifold` over referenced
    /// vertices).
    pub is_vertex_manifold: bool,
    /// At least one face takes part and every edge is used exactly twice (trimesh's
    /// `is_watertight`).
    pub is_watertight: bool,
    /// At least one face takes part and every edge used exactly twice is used once in each
    /// direction; edges used once or more than twice are not judged (trimesh's
    /// `is_winding_consistent`).
    pub is_winding_consistent: bool,
    /// Faces taking part whose fan triangles all have exactly zero area by libigl's
    /// `doublearea` formula. On triangle meshes the oracle's `n_faces_zero_area`; on
    /// polygon meshes the oracle counts zero-area triangles instead.
    pub n_faces_zero_area: usize,
    /// Faces taking part in which some vertex appears more than once. The oracle counts
    /// triangles of the triangulation; equal on triangle meshes.
    pub n_faces_repeated_index: usize,
    /// Faces taking part whose multiset of corners equals that of an earlier face
    /// (oracle `n_duplicate_faces`, on triangles; see the module documentation for why
    /// Suzanne's differs).
    pub n_duplicate_faces: usize,
    /// Vertices (all of them) whose coordinates equal, by `==` on each coordinate, those of
    /// an earlier vertex: `0.0 == -0.0`, and a vertex with a NaN coordinate equals none
    /// (numpy's `unique` semantics; oracle `n_duplicate_vertex_positions`).
    pub n_duplicate_vertex_positions: usize,
    /// Vertices with a NaN or infinite coordinate.
    pub n_nonfinite_vertices: usize,
    /// Stored faces with fewer than three corners (taking no part, see the module docs).
    pub n_faces_under_3_corners: usize,
    /// Stored faces with malformed offsets or a corner that refers to no vertex (taking no
    /// part). Readers never produce them; a soup that fails
    /// [`PolygonSoup::validate`] on offsets or indices has some. If the offsets array as a
    /// whole is malformed (not starting at 0, decreasing, not ending at the number of
    /// corners) or there are `u32::MAX` faces or more, every face counts as invalid.
    pub n_faces_invalid: usize,
    /// Sum of the areas of the fan triangles, `½‖(b − a) × (c − a)‖` evaluated as libigl's
    /// `doublearea` does (oracle `surface_area`).
    pub surface_area: f64,
    /// Signed volume enclosed by the fan triangles, by the divergence theorem, with
    /// trimesh's integrand (oracle `volume`, from `trimesh.volume`): each triangle
    /// contributes `((b − a) × (c − b))ₓ · ((aₓ − oₓ) + (bₓ − oₓ) + (cₓ − oₓ)) / 6`. The
    /// reference point `o` is trimesh's: the centre of the bounding box of the corners of
    /// every `(T/10 + 1)`-th triangle (`T` triangles). On a closed, consistently wound
    /// surface the volume does not depend on `o`; on an open one it does, and this choice
    /// makes it the same as trimesh's. Positive for outward orientation.
    pub volume: f64,
    /// Area-weighted mean of the fan triangles' centroids (trimesh's `centroid`); `None`
    /// when `surface_area` is not positive.
    pub centroid_area_weighted: Option<[f64; 3]>,
    /// Coordinate-wise minimum over referenced vertices with finite coordinates (oracle
    /// `bbox_min`); `None` when there is none.
    pub bbox_min: Option<[f64; 3]>,
    /// Coordinate-wise maximum over the same vertices (oracle `bbox_max`).
    pub bbox_max: Option<[f64; 3]>,
    /// Length of `bbox_max − bbox_min` (oracle `bbox_diagonal`).
    pub bbox_diagonal: Option<f64>,
    /// Mean length of the `n_edges` edges, each counted once; `None` without edges. On
    /// triangle meshes this is the oracle's `mean_unique_edge_length`; on polygon meshes
    /// the oracle's includes the fan diagonals. (The oracle's `mean_edge_length`, libigl's
    /// `avg_edge_length`, is a different quantity: a mean over face-edge incidences.)
    pub mean_unique_edge_length: Option<f64>,
}

/// Diagnoses a soup as given: topology, defects and measures, without repairing anything.
///
/// Never panics and never fails: faces that the soup's invariants do not allow (malformed
/// offsets, out-of-range indices; see [`PolygonSoup::validate`]) are counted in
/// [`Diagnosis::n_faces_invalid`] and otherwise ignored. Runs in time linear in corners
/// and vertices (plus the sorting of small buckets); see the module documentation for the
/// two paths and BENCHMARKS.md for their cost.
///
/// An empty soup gives zero counts, `false` for `is_watertight` and
/// `is_winding_consistent`, `None` for the genus, centroid, bounding box and mean edge
/// length.
pub fn diagnose(soup: &PolygonSoup) -> Diagnosis {
    triangles_fast(soup).unwrap_or_else(|| diagnose_general(soup))
}

/// [`diagnose`] for any soup: polygons, invalid faces, repeated corners, vertices with
/// several fans.
fn diagnose_general(soup: &PolygonSoup) -> Diagnosis {
    Diagnoser::new(soup).run()
}

/// Union-find over `u32` ids, path halving, the smaller root wins (deterministic).
struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        Self {
            parent: (0..n as u32).collect(),
        }
    }

    #[inline]
    fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let g = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = g;
            x = g;
        }
        x
    }

    /// Joins the set of root `r` with that of `x`; returns the root of the joined set and
    /// counts in `joins` whether they were two sets.
    ///
    /// Without a branch on the data where `x` is a root or a root's child (the common
    /// case: the loop of `find` would end after one step or two, a guess the CPU misses
    /// about as often as it makes it).
    #[inline]
    fn join(&mut self, r: u32, x: u32, joins: &mut usize) -> u32 {
        let p = self.parent[x as usize];
        let g = self.parent[p as usize];
        let rx = if g == p { p } else { self.find(g) };
        *joins += usize::from(rx != r);
        let (lo, hi) = (rx.min(r), rx.max(r));
        self.parent[hi as usize] = lo;
        lo
    }

    #[inline]
    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra < rb {
            self.parent[rb as usize] = ra;
        } else if rb < ra {
            self.parent[ra as usize] = rb;
        }
    }
}

/// One face-edge incidence, stored in the bucket of its smaller endpoint.
#[derive(Clone, Copy)]
struct Occurrence {
    /// The larger endpoint.
    hi: u32,
    /// The face.
    face: u32,
    /// Global index (into `soup.indices`) of the corner the edge leaves from.
    corner: u32,
}

/// libigl's `doublearea` for one triangle: twice the area, from the three projected areas
/// relative to the third corner, in libigl's order of operations.
#[inline]
fn double_area(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let r = [a[0] - c[0], a[1] - c[1], a[2] - c[2]];
    let s = [b[0] - c[0], b[1] - c[1], b[2] - c[2]];
    let mut sq = 0.0;
    for d in 0..3 {
        let (x, y) = (d, (d + 1) % 3);
        let p = r[x] * s[y] - r[y] * s[x];
        sq += p * p;
    }
    sq.sqrt()
}

/// trimesh's triangle cross product `(b − a) × (c − b)` (numpy's `cross` component order).
#[inline]
fn cross_trimesh(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - b[0], c[1] - b[1], c[2] - b[2]];
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

/// The measures of the fan triangles, summed in face order with compensation: libigl's
/// double areas, trimesh's volume integrand about `origin`, and trimesh's area weights and
/// area-weighted centroids.
struct Measures {
    origin: [f64; 3],
    area2: Sum,
    vol: Sum,
    weight: Sum,
    cen: [Sum; 3],
}

impl Measures {
    fn new(origin: [f64; 3]) -> Self {
        Self {
            origin,
            area2: Sum::default(),
            vol: Sum::default(),
            weight: Sum::default(),
            cen: [Sum::default(); 3],
        }
    }

    /// Adds the triangle `(a, b, c)`; returns whether its double area is zero.
    #[inline]
    fn add(&mut self, a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> bool {
        let o = self.origin;
        let dbl = double_area(a, b, c);
        self.area2.add(dbl);
        let x = cross_trimesh(a, b, c);
        let f1 = ((a[0] - o[0]) + (b[0] - o[0])) + (c[0] - o[0]);
        self.vol.add(x[0] * f1);
        let w = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt() / 2.0;
        self.weight.add(w);
        for (d, s) in self.cen.iter_mut().enumerate() {
            s.add(w * (((a[d] + b[d]) + c[d]) / 3.0));
        }
        dbl <= 0.0
    }

    /// Writes `surface_area`, `volume` and `centroid_area_weighted`.
    fn finish(self, d: &mut Diagnosis) {
        d.surface_area = self.area2.value() / 2.0;
        d.volume = self.vol.value() / 6.0;
        if d.surface_area > 0.0 {
            let w = self.weight.value();
            d.centroid_area_weighted = Some(self.cen.map(|s| s.value() / w));
        }
    }
}

/// The centre of the bounding box of `points`, with numpy's NaN propagation (a NaN in a
/// coordinate makes that coordinate of the centre NaN); the origin when there are none.
fn bbox_centre(points: impl Iterator<Item = [f64; 3]>) -> [f64; 3] {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let mut nan = [false; 3];
    let mut any = false;
    for x in points {
        any = true;
        for d in 0..3 {
            nan[d] |= x[d].is_nan();
            lo[d] = lo[d].min(x[d]);
            hi[d] = hi[d].max(x[d]);
        }
    }
    if !any {
        return [0.0; 3];
    }
    std::array::from_fn(|d| {
        if nan[d] {
            f64::NAN
        } else {
            (lo[d] + hi[d]) / 2.0
        }
    })
}

/// The connected components of a graph given by its edges (node ids arbitrary `u32`):
/// the number of edges of each component, in no particular order.
fn graph_components(edges: &[(u32, u32)]) -> Vec<usize> {
    if edges.is_empty() {
        return Vec::new();
    }
    // compact the nodes so the union-find is as small as the graph
    let mut nodes: Vec<u32> = edges.iter().flat_map(|&(a, b)| [a, b]).collect();
    nodes.sort_unstable();
    nodes.dedup();
    let id = |v: u32| nodes.partition_point(|&n| n < v) as u32;
    let mut uf = UnionFind::new(nodes.len());
    for &(a, b) in edges {
        uf.union(id(a), id(b));
    }
    let mut count = vec![0usize; nodes.len()];
    for &(a, _) in edges {
        count[uf.find(id(a)) as usize] += 1;
    }
    count.into_iter().filter(|&c| c > 0).collect()
}

/// Number of keys equal to an earlier key. Keys are distributed by a counting sort over
/// `n_buckets` buckets (`bucket(k) < n_buckets`, equal keys in the same bucket), then each
/// small bucket is sorted: linear time where a global sort would not be.
fn count_duplicates<K: Ord + Copy>(
    keys: &[K],
    bucket: impl Fn(&K) -> usize,
    n_buckets: usize,
) -> usize {
    let Some(&first) = keys.first() else {
        return 0;
    };
    let mut start = vec![0usize; n_buckets + 1];
    for k in keys {
        start[bucket(k) + 1] += 1;
    }
    for b in 1..start.len() {
        start[b] += start[b - 1];
    }
    let mut sorted = vec![first; keys.len()];
    let mut fill = start.clone();
    for k in keys {
        let b = bucket(k);
        sorted[fill[b]] = *k;
        fill[b] += 1;
    }
    let mut dup = 0;
    for w in start.windows(2) {
        let slice = &mut sorted[w[0]..w[1]];
        if slice.len() > 1 {
            slice.sort_unstable();
            dup += slice.windows(2).filter(|p| p[0] == p[1]).count();
        }
    }
    dup
}

/// The boundary loops from the boundary edges as pairs of vertex fans (`on_fans`) and, where
/// some vertex has several fans, as pairs of vertices (`None`: the fans are the vertices).
fn boundary_loops(d: &mut Diagnosis, on_fans: &[(u32, u32)], on_vertices: Option<&[(u32, u32)]>) {
    let mut lengths = graph_components(on_fans);
    lengths.sort_unstable_by(|a, b| b.cmp(a));
    d.n_boundary_loops = lengths.len();
    d.boundary_loop_lengths = lengths;
    d.n_boundary_components = on_vertices.map_or(d.n_boundary_loops, |e| graph_components(e).len());
}

/// What follows from the counts: unreferenced vertices, mean edge length, the manifold,
/// watertight and winding flags, the Euler characteristic and the genus. `n_part` faces took
/// part; `twice_used` edges were used twice, `twice_consistent` of them once each way.
fn finish_topology(
    d: &mut Diagnosis,
    n_part: usize,
    twice_used: usize,
    twice_consistent: usize,
    edge_len: Sum,
) {
    d.n_unreferenced_vertices = d.n_vertices - d.n_referenced_vertices;
    if d.n_edges > 0 {
        d.mean_unique_edge_length = Some(edge_len.value() / d.n_edges as f64);
    }
    let nonempty = n_part > 0;
    d.is_edge_manifold = d.n_nonmanifold_edges == 0;
    d.is_vertex_manifold = d.n_nonmanifold_vertices == 0;
    d.is_watertight = nonempty && twice_used == d.n_edges;
    d.is_winding_consistent = nonempty && twice_consistent == twice_used;
    d.euler_characteristic = d.n_referenced_vertices as i64 - d.n_edges as i64 + n_part as i64;
    if nonempty && d.is_edge_manifold && d.is_vertex_manifold && d.is_winding_consistent {
        let twice = 2 * d.n_components as i64 - d.euler_characteristic - d.n_boundary_loops as i64;
        if twice % 2 == 0 {
            d.genus = Some(twice / 2);
        }
    }
}

/// The edge counts of the triangle path, gathered vertex by vertex.
#[derive(Default)]
struct EdgeTally {
    twice_used: usize,
    twice_consistent: usize,
    /// What the face pass's sum of edge lengths (each use of an edge, halved) needs added
    /// to count each edge once: gathered at the vertices whose fan is not closed, from
    /// their edges used other than twice (see [`other_fan`]).
    edge_len_fix: Sum,
    /// Boundary edges `(lo, hi)`.
    boundary: Vec<(u32, u32)>,
}

/// Scratch of the per-vertex pass of the triangle path, reused from vertex to vertex.
#[derive(Default)]
struct FanScratch {
    /// The edge ends above the vertex.
    ends: Vec<u32>,
    /// `(end << 32) | (corner << 1) | incoming` for both edges of each corner.
    entries: Vec<u64>,
    /// Union-find of the corners at the vertex.
    parent: Vec<u32>,
    /// The other two corners of the faces whose smallest corner is the vertex.
    faces: Vec<(u32, u32)>,
}

/// Triangles per block of the face pass's plain partial sums (see [`FaceSums`]).
const BLOCK: usize = 128;

/// What the triangle path's face pass gathers: the measures, the sum of the lengths of
/// the three edges of every triangle (each edge of a closed surface twice), and the
/// zero-area triangles.
///
/// Each triangle's terms are summed plainly within a block of [`BLOCK`] triangles and each
/// block's sum is added to a Neumaier sum ([`Sum`]): the error of a block's plain sum is
/// at most `(BLOCK − 1)·u` (`u = 2⁻⁵³`) of the block's sum of absolute terms, and the
/// compensated sum of the blocks adds ~`2u` of the total, so each sum is within
/// `1.5e-14·Σ|terms| + 2.3e-16·|sum|` of the exact sum of its terms (typically `√BLOCK`
/// times less than the first bound). The terms themselves are one cross product per
/// triangle, libigl's `(a − c) × (b − c)`, for all three measures: its norm is libigl's
/// double area exactly (so the zero-area count is libigl's), and it replaces trimesh's
/// `(b − a) × (c − b)` in the volume integrand and the area weights (equal in exact
/// arithmetic, a few ulps apart in floating point). The general path sums trimesh's terms
/// one by one, compensated; the two agree to the bound above plus a few ulps of
/// `Σ|terms|`.
struct FaceSums {
    /// `Σ 2·area`, `Σ 6·volume`, `Σ 2·area·(a + b + c)` (three coordinates), `Σ |a − b|`
    /// over all three edges of each triangle.
    sums: [Sum; 6],
    zero_area: usize,
}

/// Each vertex's number of corners; `None` when a triangle repeats a corner or refers to
/// no vertex.
fn corner_counts(tris: &[[u32; 3]], nv: usize) -> Option<Vec<u32>> {
    let mut count = vec![0u32; nv];
    for &[a, b, c] in tris {
        if a == b || b == c || a == c || a.max(b).max(c) as usize >= nv {
            return None;
        }
        count[a as usize] += 1;
        count[b as usize] += 1;
        count[c as usize] += 1;
    }
    Some(count)
}

/// The face pass of the triangle path (see [`FaceSums`]) over valid triangles (see
/// [`corner_counts`]), which also scatters each corner into its vertex's bucket:
/// `bucket[fill[v]]` gets the face's next and previous vertex after `v`, and `fill[v]`
/// moves on (a counting sort, interleaved with the arithmetic so that the scattered
/// writes overlap it). `origin` is trimesh's reference point of the volume.
fn face_pass(
    tris: &[[u32; 3]],
    pos: &[[f64; 3]],
    origin: [f64; 3],
    fill: &mut [u32],
    bucket: &mut [[u32; 2]],
) -> FaceSums {
    let o = origin;
    let mut sums = [Sum::default(); 6];
    let mut zero_area = 0usize;
    for block in tris.chunks(BLOCK) {
        let mut s = [0.0f64; 6];
        // The square roots' long latency is hidden by taking them one triangle late: each
        // iteration starts the roots of the previous triangle's squares, computes this
        // triangle's, and only then adds the previous one's terms (the same terms in the
        // same order as without the delay; the first "previous" triangle is all zeros,
        // which adds nothing).
        let mut late = Late::default();
        for &[a, b, c] in block {
            let [dbl, l_ab] = sqrt2(late.squares[0]);
            let [l_bc, l_ca] = sqrt2(late.squares[1]);
            for (v, corner) in [(a, [b, c]), (b, [c, a]), (c, [a, b])] {
                let e = &mut fill[v as usize];
                bucket[*e as usize] = corner;
                *e += 1;
            }
            let (pa, pb, pc) = (pos[a as usize], pos[b as usize], pos[c as usize]);
            // libigl's doublearea: the cross product's z, x and y from the third corner
            let r = [pa[0] - pc[0], pa[1] - pc[1], pa[2] - pc[2]];
            let q = [pb[0] - pc[0], pb[1] - pc[1], pb[2] - pc[2]];
            let z = r[0] * q[1] - r[1] * q[0];
            let x = r[1] * q[2] - r[2] * q[1];
            let y = r[2] * q[0] - r[0] * q[2];
            let dsq = (z * z + x * x) + y * y;
            zero_area += usize::from(dsq <= 0.0);
            // all three edges (each edge of a closed surface twice, the two lengths the
            // same bit for bit: a sign does not change a square); `|pb − pc|` and
            // `|pc − pa|` are those of `q` and `r`
            let ab = [pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]];
            let sq = |e: [f64; 3]| (e[0] * e[0] + e[1] * e[1]) + e[2] * e[2];
            s[1] += x * (((pa[0] - o[0]) + (pb[0] - o[0])) + (pc[0] - o[0]));
            late.add_to(&mut s, dbl, (l_ab + l_bc) + l_ca);
            late = Late {
                squares: [[dsq, sq(ab)], [sq(q), sq(r)]],
                corner_sum: [0, 1, 2].map(|d| (pa[d] + pb[d]) + pc[d]),
            };
        }
        let [dbl, l_ab] = sqrt2(late.squares[0]);
        let [l_bc, l_ca] = sqrt2(late.squares[1]);
        late.add_to(&mut s, dbl, (l_ab + l_bc) + l_ca);
        for (t, x) in sums.iter_mut().zip(s) {
            t.add(x);
        }
    }
    FaceSums { sums, zero_area }
}

/// A triangle of the face pass whose square roots are pending (see [`face_pass`]).
#[derive(Default)]
struct Late {
    /// The squares of twice the area and of the edges `ab`; of `bc` and `ca`.
    squares: [[f64; 2]; 2],
    /// `a + b + c`.
    corner_sum: [f64; 3],
}

impl Late {
    /// Adds the triangle's terms but the volume's to the block's sums `s`, given the
    /// roots: twice the area, the sum of the edge lengths.
    #[inline(always)]
    fn add_to(&self, s: &mut [f64; 6], dbl: f64, edges: f64) {
        s[0] += dbl;
        for d in 0..3 {
            s[2 + d] += dbl * self.corner_sum[d];
        }
        s[5] += edges;
    }
}

/// The square roots of two numbers, in one SSE2 instruction on x86-64 (the compiler does
/// not pair them itself; one `sqrtpd` takes as long as one `sqrtsd`).
#[inline(always)]
fn sqrt2(x: [f64; 2]) -> [f64; 2] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_cvtsd_f64, _mm_set_pd, _mm_sqrt_pd, _mm_unpackhi_pd};
        // SAFETY: as in `fan_links_8`: register-only intrinsics of SSE2, which x86-64 has.
        #[allow(unsafe_code)]
        unsafe {
            let r = _mm_sqrt_pd(_mm_set_pd(x[1], x[0]));
            [_mm_cvtsd_f64(r), _mm_cvtsd_f64(_mm_unpackhi_pd(r, r))]
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        x.map(f64::sqrt)
    }
}

/// The diagnosis of a soup of triangles whose corners are all valid and distinct in each
/// face and whose referenced vertices each have one fan; `None` for any other soup, which
/// the general path diagnoses. The same counts, flags and bounding box as the general
/// path; the four sums to rounding (summed in blocks, in face order, from one cross
/// product per triangle: see [`FaceSums`] for the bound).
///
/// Passes: one over the offsets, one over the triangles that validates them and counts
/// each vertex's corners, one over the triangles that sums the measures and the lengths of
/// all three edges (in a closed surface every edge twice, so the sum is halved) and
/// scatters the corners into per-vertex buckets (a counting sort), and one over the
/// vertices that checks that each vertex's faces form one fan. Where that fan is closed
/// (the common case) nothing else is needed: each edge at the vertex is used twice, once
/// each way, and no two of its faces are duplicates (unless it has exactly two). Any other
/// vertex ([`other_fan`]) matches its edges within its bucket and corrects the edge-length
/// sum for its edges used other than twice. With one fan per vertex the faces' components
/// are those of the vertices joined by edges (union-find over vertices, counting the
/// joins) and the boundary loops those of the boundary edges on the vertices; duplicate
/// faces are found in the bucket of their smallest corner.
fn triangles_fast(soup: &PolygonSoup) -> Option<Diagnosis> {
    let (pos, idx, offsets) = (&soup.positions, &soup.indices, &soup.offsets);
    let nv = pos.len();
    let nf = offsets.len().checked_sub(1)?;
    if nf == 0 || idx.len() != 3 * nf || nv >= u32::MAX as usize || idx.len() > u32::MAX as usize {
        return None;
    }
    if offsets
        .iter()
        .enumerate()
        .any(|(f, &o)| o as usize != 3 * f)
    {
        return None;
    }
    let (tris, _) = idx.as_chunks::<3>();
    let mut d = Diagnosis {
        n_vertices: nv,
        n_faces: nf,
        n_triangles: nf,
        polygon_sides_histogram: BTreeMap::from([(3, nf)]),
        ..Diagnosis::default()
    };

    // trimesh's reference point: triangles 0, s, 2s, … with s = T/10 + 1
    let sampled: Vec<[f64; 3]> = tris
        .iter()
        .step_by(nf / 10 + 1)
        .flatten()
        .map(|&v| pos.get(v as usize).copied())
        .collect::<Option<_>>()?;
    let mut end = corner_counts(tris, nv)?;
    // (exclusive prefix) where each vertex's bucket starts
    let mut acc = 0u32;
    for e in &mut end {
        (*e, acc) = (acc, acc + *e);
    }
    // the corners by vertex; `end[v]` moves from the start to the end of `v`'s bucket
    // (8 entries past the last bucket, so that every bucket starts an 8-entry window);
    // 8 bytes a corner in fresh memory, advised for huge pages: the first diagnosis of a
    // process (the CLI's only one) would otherwise take ~6 k page faults here
    let mut bucket = crate::pages::with_huge_capacity(idx.len() + 8);
    bucket.resize(idx.len() + 8, [0u32; 2]);
    let faces = face_pass(
        tris,
        pos,
        bbox_centre(sampled.into_iter()),
        &mut end,
        &mut bucket,
    );
    let [area2, vol6, cx, cy, cz, edge_len2] = faces.sums;
    let area2 = area2.value();
    d.surface_area = area2 / 2.0;
    d.volume = vol6.value() / 6.0;
    if d.surface_area > 0.0 {
        d.centroid_area_weighted = Some([cx, cy, cz].map(|c| c.value() / (3.0 * area2)));
    }
    d.n_faces_zero_area = faces.zero_area;

    let mut vertices = UnionFind::new(nv);
    let mut joins = 0usize;
    let mut tally = EdgeTally::default();
    let mut s = FanScratch::default();
    // the common case in a loop of its own, with few live values: a fan of at most 8
    // faces that is closed; each of its edges is used twice, once each way
    let (mut start, mut referenced, mut closed_edges) = (0usize, 0usize, 0usize);
    for (v32, &e) in (0u32..).zip(&end) {
        let k = e as usize - start;
        if k == 0 {
            continue;
        }
        referenced += 1;
        let window: &[[u32; 2]; 8] = bucket[start..start + 8].try_into().unwrap();
        let corners = &window[..k.min(8)];
        let mut root = vertices.find(v32);
        // two faces back to back, the one closed fan that holds duplicate faces, go the
        // other way
        if k <= 8 && k != 2 && closed_fan_8(window, k) {
            for &[w, _] in corners {
                if w > v32 {
                    closed_edges += 1;
                    root = vertices.join(root, w, &mut joins);
                }
            }
        } else {
            let corners = &bucket[start..start + k];
            if !other_fan(v32, corners, pos, &mut s, &mut d, &mut tally) {
                return None;
            }
            for &w in &s.ends {
                root = vertices.join(root, w, &mut joins);
            }
        }
        start += k;
    }
    d.n_referenced_vertices = referenced;
    d.n_edges += closed_edges;
    tally.twice_used += closed_edges;
    tally.twice_consistent += closed_edges;
    drop(bucket);
    drop(vertices);
    // every join merged two components of referenced vertices
    d.n_components = d.n_referenced_vertices - joins;
    let mut referenced = end;
    // `referenced[v]` ≠ 0 where vertex `v`'s bucket is not empty (it ends after it starts)
    let mut last = 0;
    for r in &mut referenced {
        (*r, last) = (u32::from(*r != last), *r);
    }
    boundary_loops(&mut d, &tally.boundary, None);
    let mut edge_len = Sum::default();
    edge_len.add(edge_len2.value() / 2.0);
    edge_len.add(tally.edge_len_fix.value());
    finish_topology(
        &mut d,
        nf,
        tally.twice_used,
        tally.twice_consistent,
        edge_len,
    );
    vertex_pass(&mut d, pos, &mut referenced);
    Some(d)
}

/// The length of `a − b`.
#[inline]
fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    let dx = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]).sqrt()
}

/// The vertices that are not a closed fan of 3 to 8 faces (the triangle path's loop over
/// the vertices handles those; `corners`: each face's next and previous vertex after
/// `v`): counts the edges `{v, w}`, `w > v`, into `d` and `tally`, lists their `w` in
/// `s.ends`, and counts the duplicate faces. Returns whether the faces form one fan
/// (joined through shared edges at `v`).
///
/// A closed fan of 2 or 9 to 16 faces is recognised as in the loop. Any other (a boundary
/// vertex, an edge used once or more than twice, or in the same direction twice) groups
/// both edges of every corner by their other end, and adds to `tally.edge_len_fix` what
/// makes the face pass's length sum (each use of an edge, halved) count each of its edges
/// once.
#[cold]
#[inline(never)]
fn other_fan(
    v: u32,
    corners: &[[u32; 2]],
    pos: &[[f64; 3]],
    s: &mut FanScratch,
    d: &mut Diagnosis,
    tally: &mut EdgeTally,
) -> bool {
    let closed = match corners.len() {
        ..=8 => {
            let mut window = [[0u32; 2]; 8];
            window[..corners.len()].copy_from_slice(corners);
            closed_fan_8(&window, corners.len())
        }
        9..=16 => closed_fan::<16>(corners),
        _ => false,
    };
    s.ends.clear();
    if closed {
        s.ends
            .extend(corners.iter().map(|c| c[0]).filter(|&w| w > v));
        d.n_edges += s.ends.len();
        tally.twice_used += s.ends.len();
        tally.twice_consistent += s.ends.len();
        // two faces back to back are the only duplicates a closed fan can hold
        if corners.len() == 2 {
            d.n_duplicate_faces += duplicate_faces_at(v, corners, s);
        }
        return true;
    }
    // group both edges of every corner by their other end
    let k = corners.len();
    s.entries.clear();
    for (i, &[next, prev]) in (0u64..).zip(corners) {
        s.entries.push(u64::from(next) << 32 | i << 1);
        s.entries.push(u64::from(prev) << 32 | i << 1 | 1);
    }
    s.entries.sort_unstable();
    s.parent.clear();
    s.parent.extend(0..k as u32);
    let mut fan = UnionFind {
        parent: std::mem::take(&mut s.parent),
    };
    let mut g = 0;
    while g < s.entries.len() {
        let w = (s.entries[g] >> 32) as u32;
        let mut e = g + 1;
        while e < s.entries.len() && (s.entries[e] >> 32) as u32 == w {
            e += 1;
        }
        let group = &s.entries[g..e];
        let corner = |x: u64| (x as u32) >> 1;
        for &x in &group[1..] {
            fan.union(corner(group[0]), corner(x));
        }
        if w > v {
            s.ends.push(w);
            d.n_edges += 1;
            if group.len() != 2 {
                // the face pass counted the edge once per use, halved: count it once
                let len = distance(pos[v as usize], pos[w as usize]);
                tally
                    .edge_len_fix
                    .add((2.0 - group.len() as f64) * len / 2.0);
            }
            match group.len() {
                1 => {
                    d.n_boundary_edges += 1;
                    tally.boundary.push((v, w));
                }
                2 => {
                    tally.twice_used += 1;
                    tally.twice_consistent += usize::from(group[0] & 1 != group[1] & 1);
                }
                _ => d.n_nonmanifold_edges += 1,
            }
        }
        g = e;
    }
    let fans = (0..k as u32).filter(|&i| fan.find(i) == i).count();
    s.parent = fan.parent;
    d.n_duplicate_faces += duplicate_faces_at(v, corners, s);
    fans == 1
}

/// Whether the faces around a vertex (`corners`, at most `N` ≤ 32: each face's next and
/// previous vertex) form the usual closed fan: each face's previous vertex is exactly one
/// face's next vertex, and following those links from the first face visits every face
/// before it returns. Then the next vertices are distinct and each edge at the vertex is
/// used twice, once each way. (`N` is a fixed width, so that the comparisons vectorize.)
#[inline]
fn closed_fan<const N: usize>(corners: &[[u32; 2]]) -> bool {
    let k = corners.len();
    let mut next = [u32::MAX; N]; // u32::MAX is no vertex: the soup has fewer
    for (n, c) in next.iter_mut().zip(corners) {
        *n = c[0];
    }
    let mut link = [0u8; N];
    let mut exact = true;
    for (l, c) in link.iter_mut().zip(corners) {
        // one byte per face, 1 where its next vertex is this face's previous one
        let hits = next.map(|n| u8::from(n == c[1]));
        let mask = hits.chunks(8).rev().fold(0u128, |m, b| {
            m << 64 | u128::from(u64::from_le_bytes(b.try_into().unwrap()))
        });
        exact &= mask.is_power_of_two();
        *l = (mask.trailing_zeros() / 8) as u8;
    }
    if !exact {
        return false;
    }
    let (mut j, mut steps) = (link[0] as usize, 1);
    while j != 0 && steps < k {
        j = link[j] as usize;
        steps += 1;
    }
    j == 0 && steps == k
}

/// [`closed_fan`] for the first `k` ≤ 8 faces of `window` (the others are ignored): on
/// x86-64 each face's previous vertex is compared with the next vertices of all faces in
/// two SSE2 compares and one movemask (written with intrinsics: the compiler's own
/// vectorization of the portable loop computes a popcount per face on the SSE2 baseline,
/// several times the instructions).
///
/// Each face is linked to the first face whose next vertex is its previous one (or to none),
/// and the fan is closed when following the links from face 0 first returns to face 0 at
/// step `k`. That needs no check that the links are unique: the walk then visits all `k`
/// faces, so no face is linked to none; and were two faces' next vertices equal, the later
/// one (not face 0, which is first) would be no face's link and never visited. So the
/// links are a single cycle through all faces, and each edge at the vertex is used twice,
/// once each way.
#[inline]
fn closed_fan_8(window: &[[u32; 2]; 8], k: usize) -> bool {
    // the links in one register, a nibble each (nibble 8 is 8: no face links to itself),
    // so that each step of the walk is a shift and a mask, not a load from memory
    let link = fan_links_8(window, k) | 8 << 32;
    let (mut j, mut steps) = (link & 15, 1);
    while j != 0 && steps < k {
        j = link >> (4 * j) & 15;
        steps += 1;
    }
    j == 0 && steps == k
}

/// For each of the first `k` ≤ 8 faces `i` of `window`, in nibble `i` of the result: the
/// first of those faces whose next vertex is face `i`'s previous vertex, or 8 where there
/// is none (the nibbles from `k` on are 0).
#[cfg(target_arch = "x86_64")]
#[inline]
fn fan_links_8(window: &[[u32; 2]; 8], k: usize) -> u64 {
    use std::arch::x86_64::{
        _mm_cmpeq_epi32, _mm_cmplt_epi32, _mm_movemask_epi8, _mm_or_si128, _mm_packs_epi32,
        _mm_set_epi32, _mm_set1_epi32,
    };
    let n = |i: usize| window[i][0] as i32;
    let mut link = 0u64;
    // SAFETY: these intrinsics compute on registers only (no pointer, no memory access),
    // and SSE2, the one target feature they need, is part of the x86-64 baseline (every
    // x86-64 CPU has it; `target_arch = "x86_64"` implies `target_feature = "sse2"`).
    #[allow(unsafe_code)]
    unsafe {
        // the faces from k on are no face: their next vertex becomes u32::MAX, no vertex
        let kk = _mm_set1_epi32(k as i32 - 1);
        let lo = _mm_or_si128(
            _mm_set_epi32(n(3), n(2), n(1), n(0)),
            _mm_cmplt_epi32(kk, _mm_set_epi32(3, 2, 1, 0)),
        );
        let hi = _mm_or_si128(
            _mm_set_epi32(n(7), n(6), n(5), n(4)),
            _mm_cmplt_epi32(kk, _mm_set_epi32(7, 6, 5, 4)),
        );
        for (i, c) in window[..k].iter().enumerate() {
            let p = _mm_set1_epi32(c[1] as i32);
            // bits 2j and 2j + 1 set where face j's next vertex is this face's previous one
            let eq = _mm_packs_epi32(_mm_cmpeq_epi32(lo, p), _mm_cmpeq_epi32(hi, p));
            let mask = _mm_movemask_epi8(eq) as u32 | 1 << 16;
            link |= u64::from(mask.trailing_zeros() / 2) << (4 * i);
        }
    }
    link
}

/// For each of the first `k` ≤ 8 faces `i` of `window`, in nibble `i` of the result: the
/// first of those faces whose next vertex is face `i`'s previous vertex, or 8 where there
/// is none (the nibbles from `k` on are 0).
#[cfg(not(target_arch = "x86_64"))]
#[inline]
fn fan_links_8(window: &[[u32; 2]; 8], k: usize) -> u64 {
    let faces = &window[..k];
    faces.iter().enumerate().fold(0, |link, (i, c)| {
        let j = faces.iter().position(|d| d[0] == c[1]).unwrap_or(8);
        link | (j as u64) << (4 * i)
    })
}

/// Faces whose smallest corner is `v` and whose other two corners (as a set) are those of
/// an earlier such face.
fn duplicate_faces_at(v: u32, corners: &[[u32; 2]], s: &mut FanScratch) -> usize {
    s.faces.clear();
    for &[n, p] in corners {
        if v < n && v < p {
            s.faces.push((n.min(p), n.max(p)));
        }
    }
    match s.faces.len() {
        0 | 1 => 0,
        2 => usize::from(s.faces[0] == s.faces[1]),
        _ => {
            s.faces.sort_unstable();
            s.faces.windows(2).filter(|w| w[0] == w[1]).count()
        }
    }
}

struct Diagnoser<'s> {
    soup: &'s PolygonSoup,
    /// Whether each face takes part (valid, at least three corners).
    takes_part: Vec<bool>,
    d: Diagnosis,
}

impl<'s> Diagnoser<'s> {
    fn new(soup: &'s PolygonSoup) -> Self {
        Self {
            soup,
            takes_part: Vec::new(),
            d: Diagnosis::default(),
        }
    }

    /// Whether the offsets array is well formed as a whole (and small enough for u32 ids).
    fn offsets_ok(&self) -> bool {
        let o = &self.soup.offsets;
        o.first() == Some(&0)
            && o.last().map(|&l| l as usize) == Some(self.soup.indices.len())
            && o.windows(2).all(|w| w[0] <= w[1])
            && o.len() - 1 < u32::MAX as usize
    }

    #[inline]
    fn face(&self, f: usize) -> &'s [u32] {
        let o = &self.soup.offsets;
        &self.soup.indices[o[f] as usize..o[f + 1] as usize]
    }

    fn run(mut self) -> Diagnosis {
        let soup = self.soup;
        let nv = soup.positions.len();
        let nf = soup.offsets.len().saturating_sub(1);
        self.d.n_vertices = nv;
        self.d.n_faces = nf;
        if !self.offsets_ok() {
            self.d.n_faces_invalid = nf;
            self.d.is_edge_manifold = true;
            self.d.is_vertex_manifold = true;
            vertex_pass(&mut self.d, &soup.positions, &mut vec![0; nv]);
            self.d.n_unreferenced_vertices = nv;
            return self.d;
        }
        let nc = soup.indices.len();

        // ---- pass A over faces: validity, sizes, references, repeated corners ----
        self.takes_part = vec![false; nf];
        let mut referenced = vec![false; nv];
        let mut small_hist = [0usize; 16];
        let mut corners = UnionFind::new(nc);
        // bucket_start[v + 1] counts the edge occurrences whose smaller endpoint is v
        let mut bucket_start = vec![0u32; nv.min(u32::MAX as usize) + 1];
        let mut scratch: Vec<(u32, u32)> = Vec::new();
        let mut n_part = 0usize;
        for f in 0..nf {
            let p = self.face(f);
            let k = p.len();
            if p.iter().any(|&v| v as usize >= nv) {
                self.d.n_faces_invalid += 1;
                continue;
            }
            if k < small_hist.len() {
                small_hist[k] += 1;
            } else {
                *self.d.polygon_sides_histogram.entry(k).or_insert(0) += 1;
            }
            if k < 3 {
                self.d.n_faces_under_3_corners += 1;
                continue;
            }
            self.takes_part[f] = true;
            n_part += 1;
            self.d.n_triangles += k - 2;
            let base = soup.offsets[f];
            let mut repeated = false;
            if k <= 8 {
                for i in 0..k {
                    for j in i + 1..k {
                        if p[i] == p[j] {
                            repeated = true;
                            corners.union(base + i as u32, base + j as u32);
                        }
                    }
                }
            } else {
                scratch.clear();
                scratch.extend(p.iter().enumerate().map(|(i, &v)| (v, i as u32)));
                scratch.sort_unstable();
                for w in scratch.windows(2) {
                    if w[0].0 == w[1].0 {
                        repeated = true;
                        corners.union(base + w[0].1, base + w[1].1);
                    }
                }
            }
            self.d.n_faces_repeated_index += usize::from(repeated);
            for i in 0..k {
                let (a, b) = (p[i], p[(i + 1) % k]);
                referenced[a as usize] = true;
                bucket_start[a.min(b) as usize + 1] += 1;
            }
        }
        for (k, &n) in small_hist.iter().enumerate() {
            if n > 0 {
                self.d.polygon_sides_histogram.insert(k, n);
            }
        }
        for v in 1..bucket_start.len() {
            bucket_start[v] += bucket_start[v - 1];
        }
        let n_occ = *bucket_start.last().unwrap_or(&0) as usize;

        // ---- trimesh's reference point for the volume ----
        let origin = self.volume_origin();

        // ---- pass B over faces: scatter edges, measures of the fan triangles ----
        let mut occ = vec![
            Occurrence {
                hi: 0,
                face: 0,
                corner: 0
            };
            n_occ
        ];
        let mut fill = bucket_start.clone();
        let pos = &soup.positions;
        let mut measures = Measures::new(origin);
        for f in 0..nf {
            if !self.takes_part[f] {
                continue;
            }
            let p = self.face(f);
            let k = p.len();
            let base = soup.offsets[f];
            for i in 0..k {
                let (a, b) = (p[i], p[(i + 1) % k]);
                let lo = a.min(b) as usize;
                occ[fill[lo] as usize] = Occurrence {
                    hi: a.max(b),
                    face: f as u32,
                    corner: base + i as u32,
                };
                fill[lo] += 1;
            }
            let a = pos[p[0] as usize];
            let mut all_zero = true;
            for i in 1..k - 1 {
                let (b, c) = (pos[p[i] as usize], pos[p[i + 1] as usize]);
                all_zero &= measures.add(a, b, c);
            }
            self.d.n_faces_zero_area += usize::from(all_zero);
        }
        drop(fill);
        measures.finish(&mut self.d);

        // ---- pass over the edge buckets ----
        let mut faces = UnionFind::new(nf);
        // boundary edges: (lo, hi) and the corners at lo and hi
        let mut boundary: Vec<[u32; 4]> = Vec::new();
        let mut edge_len = Sum::default();
        let mut twice_used = 0usize;
        let mut twice_consistent = 0usize;
        let next_corner = |f: u32, c: u32| -> u32 {
            if c + 1 == soup.offsets[f as usize + 1] {
                soup.offsets[f as usize]
            } else {
                c + 1
            }
        };
        for lo in 0..bucket_start.len() - 1 {
            let bucket = &mut occ[bucket_start[lo] as usize..bucket_start[lo + 1] as usize];
            if bucket.is_empty() {
                continue;
            }
            // only the grouping by `hi` matters: every result is independent of the
            // order within a group
            bucket.sort_unstable_by_key(|o| o.hi);
            let lo32 = lo as u32;
            let mut g = 0;
            while g < bucket.len() {
                let hi = bucket[g].hi;
                let mut e = g + 1;
                while e < bucket.len() && bucket[e].hi == hi {
                    e += 1;
                }
                let group = &bucket[g..e];
                let ends = |o: &Occurrence| {
                    let c1 = next_corner(o.face, o.corner);
                    if soup.indices[o.corner as usize] == lo32 {
                        (o.corner, c1, true)
                    } else {
                        (c1, o.corner, false)
                    }
                };
                let (lc0, hc0, fwd0) = ends(&group[0]);
                if group.len() == 1 {
                    boundary.push([lo32, hi, lc0, hc0]);
                }
                let mut n_fwd = usize::from(fwd0);
                for o in &group[1..] {
                    faces.union(group[0].face, o.face);
                    let (lc, hc, fwd) = ends(o);
                    corners.union(lc0, lc);
                    corners.union(hc0, hc);
                    n_fwd += usize::from(fwd);
                }
                self.d.n_edges += 1;
                match group.len() {
                    1 => self.d.n_boundary_edges += 1,
                    2 => {
                        twice_used += 1;
                        twice_consistent += usize::from(n_fwd == 1 || hi == lo32);
                    }
                    _ => self.d.n_nonmanifold_edges += 1,
                }
                let (pa, pb) = (pos[lo], pos[hi as usize]);
                let dx = [pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]];
                edge_len.add((dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]).sqrt());
                g = e;
            }
        }
        drop(occ);
        drop(bucket_start);

        // ---- corners: vertex manifoldness; faces: components ----
        let mut first_root = vec![u32::MAX; nv];
        let mut flagged = vec![false; nv];
        for f in 0..nf {
            if !self.takes_part[f] {
                continue;
            }
            let (s, e) = (soup.offsets[f], soup.offsets[f + 1]);
            for c in s..e {
                let v = soup.indices[c as usize] as usize;
                let r = corners.find(c);
                if first_root[v] == u32::MAX {
                    first_root[v] = r;
                } else if first_root[v] != r && !flagged[v] {
                    flagged[v] = true;
                    self.d.n_nonmanifold_vertices += 1;
                }
            }
            if faces.find(f as u32) == f as u32 {
                self.d.n_components += 1;
            }
        }
        drop(first_root);
        drop(flagged);

        // ---- boundary loops: components of the boundary-edge graph, on the vertex fans
        // and on the vertices ----
        let on_fans: Vec<(u32, u32)> = boundary
            .iter()
            .map(|b| (corners.find(b[2]), corners.find(b[3])))
            .collect();
        drop(corners);
        let on_vertices: Vec<(u32, u32)> = boundary.iter().map(|b| (b[0], b[1])).collect();
        boundary_loops(&mut self.d, &on_fans, Some(&on_vertices));

        self.d.n_referenced_vertices = referenced.iter().filter(|&&r| r).count();
        finish_topology(&mut self.d, n_part, twice_used, twice_consistent, edge_len);
        self.d.n_duplicate_faces = self.duplicate_faces();
        let mut marks: Vec<u32> = referenced.iter().map(|&r| u32::from(r)).collect();
        vertex_pass(&mut self.d, &soup.positions, &mut marks);
        self.d
    }

    /// trimesh's reference point for the volume integral: the centre of the bounding box of
    /// the corners of triangles `0, s, 2s, …` with `s = T/10 + 1` (fan order).
    fn volume_origin(&self) -> [f64; 3] {
        let t_all = self.d.n_triangles;
        let step = t_all / 10 + 1;
        let pos = &self.soup.positions;
        let mut sampled = Vec::new();
        let mut next = 0usize; // next sampled triangle
        let mut t0 = 0usize; // first triangle of the current face
        for f in 0..self.takes_part.len() {
            if !self.takes_part[f] {
                continue;
            }
            let p = self.face(f);
            let t1 = t0 + p.len() - 2;
            while next < t1 {
                let i = next - t0 + 1;
                sampled.extend([p[0], p[i], p[i + 1]].map(|v| pos[v as usize]));
                next += step;
            }
            t0 = t1;
        }
        bbox_centre(sampled.into_iter())
    }

    /// Faces taking part whose sorted corners equal those of an earlier face.
    fn duplicate_faces(&self) -> usize {
        let mut small: Vec<([u32; 4], u8)> = Vec::new();
        let mut large: Vec<u32> = Vec::new();
        let mut sorted: Vec<u32> = Vec::new();
        let mut sorted_off: Vec<usize> = Vec::new();
        for f in 0..self.takes_part.len() {
            if !self.takes_part[f] {
                continue;
            }
            let p = self.face(f);
            if p.len() <= 4 {
                let mut key = [0u32; 4];
                key[..p.len()].copy_from_slice(p);
                key[..p.len()].sort_unstable();
                small.push((key, p.len() as u8));
            } else {
                sorted_off.push(sorted.len());
                sorted.extend_from_slice(p);
                let n = sorted.len();
                sorted[n - p.len()..].sort_unstable();
                large.push(large.len() as u32);
            }
        }
        // bucket by the smallest corner (in range: the face takes part)
        let nv = self.soup.positions.len();
        let mut dup = count_duplicates(&small, |k| k.0[0] as usize, nv);
        if !large.is_empty() {
            sorted_off.push(sorted.len());
            let key = |i: u32| &sorted[sorted_off[i as usize]..sorted_off[i as usize + 1]];
            large.sort_unstable_by(|&a, &b| {
                key(a).len().cmp(&key(b).len()).then(key(a).cmp(key(b)))
            });
            dup += large.windows(2).filter(|w| key(w[0]) == key(w[1])).count();
        }
        dup
    }
}

/// Vertex measures: non-finite coordinates, duplicate positions, and the bounding box of the
/// referenced vertices (`marks[v] != 0`) with finite coordinates. `marks` (one entry per
/// vertex) is overwritten: it holds each vertex's filter slot between the two passes.
///
/// Duplicate positions: no hash table over all vertices and no sort. One pass over the
/// vertices marks, in a filter of eight (at least) slots per vertex with two bits each
/// (seen once, seen again) addressed by a hash of the coordinates, which slots were hit
/// more than once, and keeps each vertex's slot in `marks`; a second pass over the slots
/// (not the positions again) lists the vertices in those slots (a duplicate, or one of the
/// ~1/16 that share a slot by chance), and only they go into an exact hash table sized for
/// them. The filter takes 2 MiB for a million vertices and stays in cache where a table of
/// all vertices would not.
fn vertex_pass(d: &mut Diagnosis, pos: &[[f64; 3]], marks: &mut [u32]) {
    debug_assert_eq!(marks.len(), pos.len());
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let mut any = false;
    // at least 32 slots (one word), else 8 per vertex rounded up to a power of two, at
    // most 2^32 (a slot fits in `marks`)
    let bits = (pos.len().next_power_of_two().trailing_zeros() + 3).clamp(5, 32);
    let slot = |h: u64| (h >> (64 - bits)) as u32;
    let mut seen = vec![0u64; 1 << (bits - 5)];
    for (x, m) in pos.iter().zip(marks.iter_mut()) {
        let hash = if x[0].is_finite() && x[1].is_finite() && x[2].is_finite() {
            if *m != 0 {
                any = true;
                // finite: `<` is the minimum (no NaN to propagate)
                for d in 0..3 {
                    lo[d] = if x[d] < lo[d] { x[d] } else { lo[d] };
                    hi[d] = if x[d] > hi[d] { x[d] } else { hi[d] };
                }
            }
            position_hash(x)
        } else {
            d.n_nonfinite_vertices += 1;
            let hash = position_hash(x);
            if position_key(x).is_none() {
                // a NaN equals nothing: its slot is not marked (the table skips it too)
                *m = slot(hash);
                continue;
            }
            hash
        };
        let s = slot(hash);
        *m = s;
        let (w, b) = ((s >> 5) as usize, 2 * (s & 31));
        // bit `b`: seen once; bit `b + 1`: seen again
        seen[w] |= (1 | (seen[w] >> b & 1) << 1) << b;
    }
    let mut hits: Vec<u32> = Vec::new();
    for (v, &s) in (0u32..).zip(marks.iter()) {
        if seen[(s >> 5) as usize] >> (2 * (s & 31) + 1) & 1 != 0 {
            hits.push(v);
        }
    }
    drop(seen);
    d.n_duplicate_vertex_positions = duplicates_among(pos, &hits);
    if any {
        d.bbox_min = Some(lo);
        d.bbox_max = Some(hi);
        let e = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
        d.bbox_diagonal = Some((e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt());
    }
}

/// The bits that decide equality of positions (`==` on each coordinate, so `-0.0` is
/// `0.0`), `None` with a NaN coordinate (NaN equals nothing).
#[inline]
fn position_key(x: &[f64; 3]) -> Option<[u64; 3]> {
    // `c + 0.0` is `c`, except that `-0.0` becomes `0.0`
    let key = [
        (x[0] + 0.0).to_bits(),
        (x[1] + 0.0).to_bits(),
        (x[2] + 0.0).to_bits(),
    ];
    (!(x[0].is_nan() || x[1].is_nan() || x[2].is_nan())).then_some(key)
}

/// A hash of the coordinates' bits (`-0.0` as `0.0`), its high bits the best mixed; equal
/// positions (see [`position_key`]) have equal hashes.
#[inline]
fn position_hash(x: &[f64; 3]) -> u64 {
    // `c + 0.0` is `c`, except that `-0.0` becomes `0.0`
    let k = [
        (x[0] + 0.0).to_bits(),
        (x[1] + 0.0).to_bits(),
        (x[2] + 0.0).to_bits(),
    ];
    (k[0] ^ k[1].rotate_left(21) ^ k[2].rotate_left(42)).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

/// Among the vertices `ids`, those whose position equals (see [`position_key`]) that of an
/// earlier one of them: an open-addressing table of at least twice as many slots as ids,
/// holding the first vertex of each position.
fn duplicates_among(pos: &[[f64; 3]], ids: &[u32]) -> usize {
    let bits = (2 * ids.len()).next_power_of_two().trailing_zeros().max(1);
    let mask = (1usize << bits) - 1;
    let mut table = vec![u32::MAX; 1 << bits];
    let mut dup = 0;
    for &v in ids {
        let Some(k) = position_key(&pos[v as usize]) else {
            continue;
        };
        let h = position_hash(&pos[v as usize]);
        // the filter took the high bits; remix them into the low ones
        let mut i = ((h ^ h >> 29).wrapping_mul(0xBF58_476D_1CE4_E5B9) >> (64 - bits)) as usize;
        loop {
            let t = table[i];
            if t == u32::MAX {
                table[i] = v;
                break;
            }
            if position_key(&pos[t as usize]) == Some(k) {
                dup += 1;
                break;
            }
            i = (i + 1) & mask;
        }
    }
    dup
}

#[cfg(test)]
mod tests {
    use super::*;
    // Every quantity `assert_close!` compares here is of order 1 or more (unit solids, a
    // torus of volume ~30), far from zero: no absolute floor (`abs = 0.0`).
    use egregium_testkit::assert_close;

    // The testkit's shapes are soups of the egregium-core the testkit links (a second copy
    // of this crate in unit tests): move their fields over.
    macro_rules! testkit_shape {
        ($f:ident ( $($a:expr),* )) => {{
            let t = egregium_testkit::$f($($a),*);
            PolygonSoup {
                positions: t.positions,
                indices: t.indices,
                offsets: t.offsets,
                attributes: Default::default(),
            }
        }};
    }
    fn cube_quads() -> PolygonSoup {
        testkit_shape!(cube_quads())
    }
    fn octahedron() -> PolygonSoup {
        testkit_shape!(octahedron())
    }
    fn grid(n: u32, m: u32) -> PolygonSoup {
        testkit_shape!(grid(n, m))
    }
    fn torus(n: u32, m: u32) -> PolygonSoup {
        testkit_shape!(torus(n, m))
    }
    fn icosphere(level: u32) -> PolygonSoup {
        testkit_shape!(icosphere(level, 1.0))
    }

    /// Where the triangle path's diagnosis differs from the general path's: every count,
    /// flag and bounding box must be the same bit for bit (compared through `Debug`, which
    /// writes every `f64` exactly and NaN as NaN); the four sums may differ by rounding
    /// only, being summed in another order (blocks, face order for the edges) from another
    /// cross product (libigl's for trimesh's). The bound of [`FaceSums`] is ~1.5e-14 of the
    /// sum of absolute terms, plus a few ulps of it for the cross product; these allow
    /// 1e-12 of a scale that bounds that sum: the area for itself and for the mean edge
    /// length's numerator (the edge lengths are positive), area × bounding-box diagonal
    /// for the volume (each term is at most 2·area·3·diagonal / 6), the diagonal for the
    /// centroid (a weighted mean of points within the box).
    fn paths_differ(fast: &Diagnosis, general: &Diagnosis) -> Option<String> {
        let strip = |d: &Diagnosis| Diagnosis {
            surface_area: 0.0,
            volume: 0.0,
            centroid_area_weighted: d.centroid_area_weighted.map(|_| [0.0; 3]),
            mean_unique_edge_length: d.mean_unique_edge_length.map(|_| 0.0),
            ..d.clone()
        };
        if format!("{:?}", strip(fast)) != format!("{:?}", strip(general)) {
            return Some(format!("{fast:?}\n  vs\n{general:?}"));
        }
        let diag = general.bbox_diagonal.unwrap_or(0.0);
        let area = general.surface_area;
        let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-12 * scale;
        let mut ok =
            close(fast.surface_area, area, area) && close(fast.volume, general.volume, area * diag);
        if let (Some(a), Some(b)) = (fast.centroid_area_weighted, general.centroid_area_weighted) {
            ok &= (0..3).all(|i| close(a[i], b[i], diag));
        }
        if let (Some(a), Some(b)) = (
            fast.mean_unique_edge_length,
            general.mean_unique_edge_length,
        ) {
            ok &= close(a, b, b);
        }
        (!ok).then(|| format!("measures: {fast:?}\n  vs\n{general:?}"))
    }

    /// Both paths' diagnoses of a triangle soup that the triangle path takes, compared
    /// ([`paths_differ`]).
    fn both_paths(s: &PolygonSoup) -> Diagnosis {
        let fast = triangles_fast(s).expect("the triangle path takes this soup");
        let general = diagnose_general(s);
        if let Some(why) = paths_differ(&fast, &general) {
            panic!("the paths differ: {why}");
        }
        fast
    }

    /// A soup of `tris` over the positions of `base`.
    fn retriangulated(base: &PolygonSoup, tris: &[[u32; 3]]) -> PolygonSoup {
        PolygonSoup::from_triangles(base.positions.clone(), tris)
    }

    /// A cone of `n` triangles around an apex, closed by a fan at the centre of its base
    /// (apex and centre have `n` faces each), with the base ring's vertices first.
    fn double_cone(n: u32) -> PolygonSoup {
        let mut p: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let t = f64::from(i) / f64::from(n) * std::f64::consts::TAU;
                [t.cos(), t.sin(), 0.0]
            })
            .collect();
        p.extend([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]);
        let tris: Vec<[u32; 3]> = (0..n)
            .flat_map(|i| [[i, (i + 1) % n, n], [(i + 1) % n, i, n + 1]])
            .collect();
        PolygonSoup::from_triangles(p, &tris)
    }

    #[test]
    fn triangle_path_agrees_with_the_general_path() {
        // closed, one fan per vertex: the usual case
        for s in [octahedron(), torus(12, 8), icosphere(2)] {
            let d = both_paths(&s);
            assert!(d.is_watertight && d.is_winding_consistent && d.genus.is_some());
        }
        // boundaries; apexes of valence 12 and 40 (past the fixed-width closed-fan test)
        for s in [grid(5, 4), double_cone(12), double_cone(40)] {
            both_paths(&s);
        }
        let (tris, _) = torus(12, 8).fan_triangles();
        let base = torus(12, 8);
        // a flipped face (winding), holes, a doubled face (three faces on its edges and a
        // duplicate), two faces back to back (a closed fan of two at each corner)
        let mut flipped = tris.clone();
        flipped[7].swap(0, 1);
        let holed: Vec<[u32; 3]> = [&tris[2..40], &tris[41..]].concat();
        let mut doubled = tris.clone();
        doubled.push(tris[5]);
        doubled.push([tris[9][0], tris[9][2], tris[9][1]]);
        for t in [flipped, holed, doubled, vec![[0, 1, 2], [0, 2, 1]]] {
            let d = both_paths(&retriangulated(&base, &t));
            assert!(d.n_edges > 0);
        }
        // two components, unreferenced, duplicate, NaN and infinite positions
        let mut two = torus(6, 4);
        let n = two.positions.len() as u32;
        let (oct, _) = octahedron().fan_triangles();
        let mut t2: Vec<[u32; 3]> = two.fan_triangles().0;
        t2.extend(oct.iter().map(|t| t.map(|v| v + n)));
        two.positions.extend(octahedron().positions);
        two.positions
            .extend([[0.0; 3], [f64::NAN, 0.0, 1.0], [f64::INFINITY, 0.0, 0.0]]);
        two.positions[3] = [-0.0, 0.0, 0.0];
        let d = both_paths(&retriangulated(&two, &t2));
        assert_eq!(d.n_components, 2);
        assert!(d.n_unreferenced_vertices == 3 && d.n_nonfinite_vertices == 2);
    }

    #[test]
    fn triangle_path_declines_what_it_cannot_diagnose() {
        let p = vec![[0.0; 3]; 5];
        // a bowtie (two fans at vertex 0), a repeated corner, an invalid corner, a quad
        for faces in [
            vec![vec![0, 1, 2], vec![0, 3, 4]],
            vec![vec![0, 1, 1]],
            vec![vec![0, 1, 7]],
            vec![vec![0, 1, 2, 3]],
            vec![],
        ] {
            let s = PolygonSoup::from_polygons(p.clone(), &faces);
            assert!(triangles_fast(&s).is_none(), "{faces:?}");
        }
    }

    #[test]
    fn unit_cube_of_quads() {
        let d = diagnose(&cube_quads());
        assert_eq!(
            (d.n_vertices, d.n_referenced_vertices, d.n_edges, d.n_faces),
            (8, 8, 12, 6)
        );
        assert_eq!(d.n_triangles, 12);
        assert_eq!(d.polygon_sides_histogram, BTreeMap::from([(4, 6)]));
        assert_eq!((d.euler_characteristic, d.genus), (2, Some(0)));
        assert_eq!(
            (d.n_components, d.n_boundary_edges, d.n_boundary_loops),
            (1, 0, 0)
        );
        assert!(d.is_watertight && d.is_winding_consistent);
        assert!(d.is_edge_manifold && d.is_vertex_manifold);
        assert_eq!(d.surface_area, 6.0);
        assert_close!(d.volume, 1.0, rel = 1e-15, abs = 0.0);
        assert_eq!(d.centroid_area_weighted, Some([0.5; 3]));
        assert_eq!((d.bbox_min, d.bbox_max), (Some([0.0; 3]), Some([1.0; 3])));
        assert_eq!(d.bbox_diagonal, Some(3f64.sqrt()));
        assert_eq!(d.mean_unique_edge_length, Some(1.0));
        assert_eq!(
            (
                d.n_duplicate_faces,
                d.n_faces_zero_area,
                d.n_faces_repeated_index
            ),
            (0, 0, 0)
        );
    }

    #[test]
    fn octahedron_area_and_volume() {
        let d = diagnose(&octahedron());
        // eight equilateral triangles of side √2; volume of the unit-circumradius octahedron
        assert_close!(d.surface_area, 4.0 * 3f64.sqrt(), rel = 1e-15, abs = 0.0);
        assert_close!(d.volume, 4.0 / 3.0, rel = 1e-15, abs = 0.0);
        assert_eq!((d.euler_characteristic, d.genus), (2, Some(0)));
        // symmetric about the origin: the centroid is 0 up to rounding of unit coordinates
        let c = d.centroid_area_weighted.unwrap();
        assert!(c.iter().all(|x| x.abs() < 1e-15), "{c:?}");
    }

    #[test]
    fn grid_has_one_boundary_loop() {
        let d = diagnose(&grid(3, 2));
        assert_eq!((d.n_vertices, d.n_triangles, d.n_edges), (12, 12, 23));
        assert_eq!((d.n_boundary_loops, d.n_boundary_components), (1, 1));
        assert_eq!(d.boundary_loop_lengths, vec![10]);
        assert_eq!(d.n_boundary_edges, 10);
        assert_eq!((d.euler_characteristic, d.genus), (1, Some(0)));
        assert!(!d.is_watertight && d.is_winding_consistent);
        assert_eq!(d.surface_area, 6.0);
        // a planar surface in z = 0 encloses nothing
        assert_eq!(d.volume, 0.0);
        assert_eq!(d.centroid_area_weighted, Some([1.5, 1.0, 0.0]));
    }

    #[test]
    fn torus_has_genus_one() {
        let t = torus(12, 8);
        let d = diagnose(&t);
        assert_eq!((d.euler_characteristic, d.genus), (0, Some(1)));
        assert!(d.is_watertight && d.is_winding_consistent && d.is_vertex_manifold);
        assert_eq!(d.n_edges, 3 * 12 * 8);
        // the volume of a closed surface does not depend on where it is: translate far away
        let mut far = t.clone();
        for p in &mut far.positions {
            p[0] += 1e4;
            p[1] -= 3e4;
        }
        let e = diagnose(&far);
        // the translated coordinates carry ~1e4·2⁻⁵² absolute error each; relative to the
        // volume (~30) and area (~70) that is ~1e-12
        assert_close!(e.volume, d.volume, rel = 1e-10, abs = 0.0);
        assert_close!(e.surface_area, d.surface_area, rel = 1e-10, abs = 0.0);
        // the polyhedral torus is inscribed in the smooth one (2π²Rr² ≈ 39.5)
        assert!(d.volume > 30.0 && d.volume < 2.0 * std::f64::consts::PI.powi(2) * 2.0);
    }

    #[test]
    fn bowtie_vertex_is_nonmanifold() {
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [-1.0, -1.0, 0.0],
        ];
        let d = diagnose(&PolygonSoup::from_triangles(p, &[[0, 1, 2], [0, 3, 4]]));
        assert_eq!(d.n_nonmanifold_vertices, 1);
        assert!(!d.is_vertex_manifold && d.is_edge_manifold);
        assert_eq!(d.n_components, 2);
        // the two triangle boundaries touch at vertex 0: two loops, one boundary graph
        assert_eq!(d.n_boundary_loops, 2);
        assert_eq!(d.boundary_loop_lengths, vec![3, 3]);
        assert_eq!(d.n_boundary_components, 1);
        assert_eq!(d.euler_characteristic, 1);
        assert_eq!(d.genus, None);
    }

    #[test]
    fn three_faces_on_an_edge() {
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 1.0, 0.0],
            [0.5, -1.0, 0.0],
            [0.5, 0.0, 1.0],
        ];
        let s = PolygonSoup::from_triangles(p, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
        let d = diagnose(&s);
        assert_eq!(
            (d.n_nonmanifold_edges, d.n_edges, d.n_boundary_edges),
            (1, 7, 6)
        );
        assert!(!d.is_edge_manifold);
        // libigl's definition: the fans of 0 and 1 all meet at the edge {0, 1}
        assert_eq!(d.n_nonmanifold_vertices, 0);
        assert_eq!(d.n_components, 1);
        assert!(!d.is_watertight);
        // no edge is used exactly twice, so trimesh's winding test has nothing to reject
        assert!(d.is_winding_consistent);
        assert_eq!(d.genus, None);
        assert_eq!(d.n_boundary_loops, 1);
    }

    #[test]
    fn flipped_face_breaks_winding() {
        let mut s = octahedron();
        s.indices.swap(0, 1);
        let d = diagnose(&s);
        assert!(d.is_watertight && !d.is_winding_consistent);
        assert!(d.is_edge_manifold && d.is_vertex_manifold);
        assert_eq!(d.genus, None);
        // one of eight congruent tetrahedra (volume 1/6 each) now counts negatively
        assert_close!(d.volume, 4.0 / 3.0 - 2.0 / 6.0, rel = 1e-15, abs = 0.0);
    }

    #[test]
    fn defects_are_counted() {
        let mut p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 0.0, 0.0],  // collinear with 0 and 1
            [0.0, 1.0, 0.0],  // duplicate position of 2
            [-0.0, 0.0, 0.0], // duplicate position of 0 (0.0 == -0.0)
            [f64::NAN, 0.0, 0.0],
            [f64::NAN, 0.0, 0.0], // NaN equals nothing
            [5.0, 5.0, 5.0],      // unreferenced
        ];
        p.push([9.0, 9.0, f64::INFINITY]);
        let faces: Vec<Vec<u32>> = vec![
            vec![0, 1, 2],
            vec![2, 1, 0],   // duplicate (same vertex multiset), opposite winding
            vec![0, 1, 3],   // zero area
            vec![0, 0, 1],   // repeated index, zero area
            vec![0, 1],      // fewer than three corners
            vec![],          // empty
            vec![1, 2, 100], // out of range: invalid
        ];
        let d = diagnose(&PolygonSoup::from_polygons(p, &faces));
        assert_eq!(d.n_faces, 7);
        assert_eq!(d.n_faces_invalid, 1);
        assert_eq!(d.n_faces_under_3_corners, 2);
        assert_eq!(
            d.polygon_sides_histogram,
            BTreeMap::from([(0, 1), (2, 1), (3, 4)])
        );
        assert_eq!(d.n_triangles, 4);
        assert_eq!(d.n_duplicate_faces, 1);
        assert_eq!(d.n_faces_zero_area, 2);
        assert_eq!(d.n_faces_repeated_index, 1);
        assert_eq!(d.n_duplicate_vertex_positions, 2);
        assert_eq!(d.n_nonfinite_vertices, 3);
        assert_eq!((d.n_referenced_vertices, d.n_unreferenced_vertices), (4, 6));
        // edges {0,1} ×4 (+1 from the repeated face), {1,2} ×2, {0,2} ×2, {1,3}, {0,3}, {0,0}
        assert_eq!(d.n_edges, 6);
        assert_eq!(d.n_nonmanifold_edges, 1);
        assert_eq!(d.n_boundary_edges, 3);
        assert_eq!(d.euler_characteristic, 4 - 6 + 4);
        assert_eq!(d.surface_area, 1.0);
        assert_eq!(d.bbox_max, Some([2.0, 1.0, 0.0]));
    }

    #[test]
    fn large_polygon_with_a_repeated_corner() {
        // a 10-gon visiting vertex 0 twice takes the sorting path for repeated corners
        let mut p: Vec<[f64; 3]> = (0..9)
            .map(|i| {
                let t = i as f64 / 9.0 * std::f64::consts::TAU;
                [t.cos(), t.sin(), 0.0]
            })
            .collect();
        p.push([0.0, 0.0, 1.0]);
        let f: Vec<u32> = vec![0, 1, 2, 3, 4, 0, 5, 6, 7, 8];
        let d = diagnose(&PolygonSoup::from_polygons(p, &[f]));
        assert_eq!(d.n_faces_repeated_index, 1);
        assert_eq!(d.n_triangles, 8);
        assert_eq!(d.n_edges, 10);
        assert_eq!(d.n_nonmanifold_vertices, 0);
        assert_eq!(d.n_unreferenced_vertices, 1);
        assert_eq!(d.n_duplicate_faces, 0);
    }

    #[test]
    fn fan_diagonals_are_not_edges() {
        // Suzanne's folded quads: as polygons they share two edges and nothing is wrong with
        // the topology; their fans share the diagonal {0, 2} and repeat triangle {0, 2, 3}
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [-1.0, 1.0, 0.0],
        ];
        let s = PolygonSoup::from_polygons(p, &[[0, 1, 2, 3], [0, 3, 2, 4]]);
        let d = diagnose(&s);
        assert_eq!(d.n_edges, 6);
        assert_eq!(d.n_nonmanifold_edges, 0);
        assert_eq!(d.n_duplicate_faces, 0);
        assert_eq!(d.euler_characteristic, 5 - 6 + 2);
        assert_eq!(d.n_triangles, 4);
    }

    #[test]
    fn empty_and_malformed_soups() {
        let d = diagnose(&PolygonSoup::new());
        assert_eq!(
            (d.n_vertices, d.n_faces, d.n_edges, d.n_components),
            (0, 0, 0, 0)
        );
        assert_eq!(
            (d.surface_area, d.volume, d.euler_characteristic),
            (0.0, 0.0, 0)
        );
        assert!(d.is_edge_manifold && d.is_vertex_manifold);
        assert!(!d.is_watertight && !d.is_winding_consistent);
        assert!(d.genus.is_none() && d.bbox_min.is_none() && d.centroid_area_weighted.is_none());
        assert!(d.mean_unique_edge_length.is_none() && d.polygon_sides_histogram.is_empty());

        let mut s = cube_quads();
        s.offsets[2] = 100; // not monotone, beyond the corners
        let d = diagnose(&s);
        assert_eq!((d.n_faces, d.n_faces_invalid), (6, 6));
        assert!(d.is_edge_manifold && !d.is_watertight);
        assert_eq!(
            (d.n_edges, d.n_referenced_vertices, d.n_vertices),
            (0, 0, 8)
        );
        assert_eq!(d.bbox_min, None);

        let mut s = cube_quads();
        s.offsets.clear();
        assert_eq!(diagnose(&s).n_faces, 0);
    }

    mod props {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(256))]
            /// Never panics on arbitrary soups, valid or not; counts are consistent.
            #[test]
            fn diagnose_is_total(
                nv in 0usize..12,
                faces in proptest::collection::vec(proptest::collection::vec(0u32..14, 0..7), 0..12),
                break_offsets in any::<bool>(),
            ) {
                let pos = (0..nv).map(|i| [i as f64, (i * i % 5) as f64, (i % 3) as f64]).collect();
                let mut s = PolygonSoup::from_polygons(pos, &faces);
                if break_offsets && s.offsets.len() > 2 {
                    s.offsets.swap(1, 2);
                }
                let d = diagnose(&s);
                prop_assert_eq!(d.n_faces, faces.len());
                prop_assert_eq!(d.n_referenced_vertices + d.n_unreferenced_vertices, nv);
                prop_assert!(d.n_boundary_edges + d.n_nonmanifold_edges <= d.n_edges);
                prop_assert_eq!(d.boundary_loop_lengths.iter().sum::<usize>(), d.n_boundary_edges);
                prop_assert!(d.n_faces_invalid + d.n_faces_under_3_corners <= d.n_faces);
                if s.validate().is_ok() {
                    prop_assert_eq!(d.n_faces_invalid, 0);
                }
            }

            /// The triangle path, where it takes a soup, gives the general path's values
            /// (counts bit for bit, sums to rounding, [`paths_differ`]): a torus with faces removed (holes, sometimes pinched vertices),
            /// flipped (winding), repeated (duplicates, edges used three or four times) and
            /// with flaps on its edges (edges used three times by single fans); and random
            /// triangles over a few vertices.
            #[test]
            fn triangle_path_is_the_general_path(
                drops in proptest::collection::vec(0usize..32, 0..3),
                flips in any::<u32>(),
                repeats in proptest::collection::vec((0usize..32, any::<bool>()), 0..3),
                flaps in proptest::collection::vec((0usize..32, 0usize..3, any::<bool>()), 0..3),
                nv in 3usize..7,
                tris in proptest::collection::vec([0u32..7, 0u32..7, 0u32..7], 1..5),
            ) {
                let mut base = torus(4, 4);
                let (all, _) = base.fan_triangles();
                let flip = |f: [u32; 3], yes: bool| if yes { [f[1], f[0], f[2]] } else { f };
                let mut t: Vec<[u32; 3]> = Vec::new();
                for (i, &f) in all.iter().enumerate() {
                    if !drops.contains(&i) {
                        t.push(flip(f, flips >> i & 1 == 1));
                    }
                }
                t.extend(repeats.iter().map(|&(i, r)| flip(all[i], r)));
                for &(i, k, r) in &flaps {
                    let tip = base.positions.len() as u32;
                    base.positions.push([0.1 * i as f64, 3.0, k as f64]);
                    t.push(flip([all[i][k], all[i][(k + 1) % 3], tip], r));
                }
                let s = retriangulated(&base, &t);
                let fast = triangles_fast(&s);
                // only a removed face can leave a vertex with two fans
                prop_assert!(fast.is_some() || !drops.is_empty());
                if let Some(fast) = fast {
                    prop_assert_eq!(paths_differ(&fast, &diagnose_general(&s)), None);
                }
                let pos: Vec<[f64; 3]> =
                    (0..nv).map(|i| [i as f64, (i * i % 5) as f64, (i % 3) as f64]).collect();
                let s = PolygonSoup::from_triangles(pos, &tris);
                if let Some(fast) = triangles_fast(&s) {
                    prop_assert_eq!(paths_differ(&fast, &diagnose_general(&s)), None);
                }
            }
        }
    }
}
