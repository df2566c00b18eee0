//! The topology and defect diagnosis of a [`PolygonSoup`] as given, before any repair.
//!
//! [`diagnose`] makes a few sequential passes over the soup: one over the faces (validity,
//! polygon sizes, referenced vertices, repeated corners), one that scatters every face edge
//! into a bucket of its smaller endpoint and accumulates the measures of the fan triangles,
//! one over the buckets (edge matching by sorting each small bucket, union-find of faces and
//! of corners), and one over the corners (vertex manifoldness). No hashing: edges are matched
//! by a counting sort on the smaller endpoint, duplicate faces and positions by a counting
//! sort into small buckets (smallest corner; a hash of the coordinate bits) sorted one by one.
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
/// and vertices (plus the sorting of small buckets): about 0.3 s of one core for the
/// 1.07 M triangles of `igea_loop1.ply` in a release build.
///
/// An empty soup gives zero counts, `false` for `is_watertight` and
/// `is_winding_consistent`, `None` for the genus, centroid, bounding box and mean edge
/// length.
pub fn diagnose(soup: &PolygonSoup) -> Diagnosis {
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
            self.vertex_pass(&[]);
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
        let (mut area2, mut vol) = (Sum::default(), Sum::default());
        let mut cen = [Sum::default(); 3];
        let mut weight = Sum::default();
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
                let dbl = double_area(a, b, c);
                all_zero &= dbl <= 0.0;
                area2.add(dbl);
                let x = cross_trimesh(a, b, c);
                let f1 = ((a[0] - origin[0]) + (b[0] - origin[0])) + (c[0] - origin[0]);
                vol.add(x[0] * f1);
                let w = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt() / 2.0;
                weight.add(w);
                for (d, s) in cen.iter_mut().enumerate() {
                    s.add(w * (((a[d] + b[d]) + c[d]) / 3.0));
                }
            }
            self.d.n_faces_zero_area += usize::from(all_zero);
        }
        drop(fill);
        self.d.surface_area = area2.value() / 2.0;
        self.d.volume = vol.value() / 6.0;
        if self.d.surface_area > 0.0 {
            let w = weight.value();
            self.d.centroid_area_weighted = Some(cen.map(|s| s.value() / w));
        }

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
        if self.d.n_edges > 0 {
            self.d.mean_unique_edge_length = Some(edge_len.value() / self.d.n_edges as f64);
        }
        let nonempty = n_part > 0;
        self.d.is_edge_manifold = self.d.n_nonmanifold_edges == 0;
        self.d.is_watertight = nonempty && twice_used == self.d.n_edges;
        self.d.is_winding_consistent = nonempty && twice_consistent == twice_used;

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
        self.d.is_vertex_manifold = self.d.n_nonmanifold_vertices == 0;

        // ---- boundary loops: components of the boundary-edge graph, on the vertex fans
        // and on the vertices ----
        let on_fans: Vec<(u32, u32)> = boundary
            .iter()
            .map(|b| (corners.find(b[2]), corners.find(b[3])))
            .collect();
        drop(corners);
        let mut lengths = graph_components(&on_fans);
        lengths.sort_unstable_by(|a, b| b.cmp(a));
        self.d.n_boundary_loops = lengths.len();
        self.d.boundary_loop_lengths = lengths;
        let on_vertices: Vec<(u32, u32)> = boundary.iter().map(|b| (b[0], b[1])).collect();
        self.d.n_boundary_components = graph_components(&on_vertices).len();

        // ---- Euler characteristic and genus ----
        self.d.n_referenced_vertices = referenced.iter().filter(|&&r| r).count();
        self.d.n_unreferenced_vertices = nv - self.d.n_referenced_vertices;
        self.d.euler_characteristic =
            self.d.n_referenced_vertices as i64 - self.d.n_edges as i64 + n_part as i64;
        if nonempty
            && self.d.is_edge_manifold
            && self.d.is_vertex_manifold
            && self.d.is_winding_consistent
        {
            let twice = 2 * self.d.n_components as i64
                - self.d.euler_characteristic
                - self.d.n_boundary_loops as i64;
            if twice % 2 == 0 {
                self.d.genus = Some(twice / 2);
            }
        }

        self.d.n_duplicate_faces = self.duplicate_faces();
        self.vertex_pass(&referenced);
        self.d
    }

    /// trimesh's reference point for the volume integral: the centre of the bounding box of
    /// the corners of triangles `0, s, 2s, …` with `s = T/10 + 1` (fan order).
    fn volume_origin(&self) -> [f64; 3] {
        let t_all = self.d.n_triangles;
        if t_all == 0 {
            return [0.0; 3];
        }
        let step = t_all / 10 + 1;
        let pos = &self.soup.positions;
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        let mut nan = [false; 3];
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
                for v in [p[0], p[i], p[i + 1]] {
                    let x = pos[v as usize];
                    for d in 0..3 {
                        // numpy's min/max propagate NaN
                        nan[d] |= x[d].is_nan();
                        lo[d] = lo[d].min(x[d]);
                        hi[d] = hi[d].max(x[d]);
                    }
                }
                next += step;
            }
            t0 = t1;
        }
        std::array::from_fn(|d| {
            if nan[d] {
                f64::NAN
            } else {
                (lo[d] + hi[d]) / 2.0
            }
        })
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

    /// Vertex measures: non-finite coordinates, duplicate positions, bounding box.
    fn vertex_pass(&mut self, referenced: &[bool]) {
        let pos = &self.soup.positions;
        let canon = |x: f64| if x == 0.0 { 0u64 } else { x.to_bits() };
        let mut keys: Vec<[u64; 3]> = Vec::with_capacity(pos.len());
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        let mut any = false;
        for (v, x) in pos.iter().enumerate() {
            let finite = x.iter().all(|c| c.is_finite());
            if !finite {
                self.d.n_nonfinite_vertices += 1;
            }
            if !x.iter().any(|c| c.is_nan()) {
                keys.push(x.map(canon));
            }
            if finite && referenced.get(v) == Some(&true) {
                any = true;
                for d in 0..3 {
                    lo[d] = lo[d].min(x[d]);
                    hi[d] = hi[d].max(x[d]);
                }
            }
        }
        // bucket by a hash of the bits: equal keys share a bucket, buckets are small
        let bits = keys.len().next_power_of_two().trailing_zeros();
        let hash = |k: &[u64; 3]| {
            let h = (k[0] ^ k[1].rotate_left(21) ^ k[2].rotate_left(42))
                .wrapping_mul(0x9E37_79B9_7F4A_7C15);
            if bits == 0 {
                0
            } else {
                (h >> (64 - bits)) as usize
            }
        };
        self.d.n_duplicate_vertex_positions = count_duplicates(&keys, hash, 1 << bits);
        if any {
            self.d.bbox_min = Some(lo);
            self.d.bbox_max = Some(hi);
            let e = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
            self.d.bbox_diagonal = Some((e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt());
        }
    }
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
        }
    }
}
