//! The build core of [`SurfaceMesh`](super::SurfaceMesh): validation and face skipping,
//! sort-based twin matching with the cut policy, and the fan pass that splits non-manifold
//! vertices.
//!
//! Cache behaviour: no hashing. The directed edges of all kept corners are bucketed by their
//! smaller endpoint with one counting sort (CSR), each bucket (a handful of entries) is sorted
//! by the larger endpoint, and equal keys are the halfedges of one undirected edge. All passes
//! are sequential over faces or vertices; random access is limited to the per-vertex buckets.
//!
//! Fast path ([`match_manifold_triangles`]): for a triangle soup without edge or vertex
//! defects (the common case), one bucket of corners per vertex gives twins and fans at once;
//! any defect sends the build to the general path above, so results never depend on the path.
//! Its two scattered passes (the bucket scatter and the per-vertex pass, whose faces lie far
//! apart in face order on most meshes) prefetch what they touch a few iterations ahead.

use std::borrow::Cow;

use super::prefetch::prefetch;
use super::report::{BuildReport, NonManifoldEdge, SkipReason, SkippedFace, WindingConflict};
use crate::error::Error;
use crate::ids::{FaceId, VertexId};
use crate::soup::PolygonSoup;

/// The private sentinel of every connectivity array.
pub(crate) const NONE: u32 = u32::MAX;

/// The kept faces of a soup, compacted, with the per-vertex counts the later passes need.
pub(crate) struct Prepared<'a> {
    /// Whether every kept face is a triangle (then `offsets` is `0, 3, 6, …`).
    pub all_triangles: bool,
    /// Corners of the kept faces (input vertex ids).
    pub indices: Cow<'a, [u32]>,
    /// Offsets of the kept faces into `indices`.
    pub offsets: Cow<'a, [u32]>,
    /// Kept face → soup face; empty when nothing was skipped (identity).
    pub face_origin: Vec<u32>,
    /// Number of input vertices.
    pub n_vertices: u32,
    /// Number of kept corners around each input vertex (its outgoing face halfedges). The
    /// fast path takes this allocation over and counts it again if it falls back.
    pub deg: Vec<u32>,
    /// Report under construction.
    pub report: BuildReport,
}

impl Prepared<'_> {
    /// Number of kept faces.
    #[inline]
    pub fn n_faces(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Soup face of kept face `f`.
    #[inline]
    pub fn soup_face(&self, f: usize) -> FaceId {
        if self.face_origin.is_empty() {
            FaceId(f as u32)
        } else {
            FaceId(self.face_origin[f])
        }
    }

    /// Soup face holding kept corner `c` (binary search: used on the rare report paths only).
    fn soup_face_of_corner(&self, c: u32) -> FaceId {
        let f = self.offsets.partition_point(|&o| o <= c) - 1;
        self.soup_face(f)
    }
}

/// The first vertex that occurs twice in `p`, if any.
fn repeated_vertex(p: &[u32]) -> Option<u32> {
    if p.len() <= 16 {
        for i in 1..p.len() {
            if p[..i].contains(&p[i]) {
                return Some(p[i]);
            }
        }
        None
    } else {
        let mut s = p.to_vec();
        s.sort_unstable();
        s.windows(2).find(|w| w[0] == w[1]).map(|w| w[0])
    }
}

/// Validates the soup, skips faces with fewer than three corners or a repeated vertex, and
/// counts per-vertex degrees.
pub(crate) fn prepare(soup: &PolygonSoup) -> Result<Prepared<'_>, Error> {
    let n_v = soup.positions.len();
    let idx = &soup.indices;
    let offs = &soup.offsets;
    // Split vertices are appended after the input ones: at most one per corner.
    if n_v.saturating_add(idx.len()) >= NONE as usize {
        return Err(Error::TooLarge {
            what: "vertices",
            count: n_v.saturating_add(idx.len()),
        });
    }
    // Entries pack a corner id into 31 bits; halfedges (≤ 2 per corner) must fit in u32.
    if idx.len() >= 1 << 31 {
        return Err(Error::TooLarge {
            what: "polygon corners",
            count: idx.len(),
        });
    }
    if offs.first() != Some(&0) || *offs.last().unwrap_or(&0) as usize != idx.len() {
        return Err(Error::BadOffsets { face: 0 });
    }
    let nv32 = n_v as u32;
    let mut deg = vec![0u32; n_v];
    let mut report = BuildReport::default();
    let skip_repeated = |report: &mut BuildReport, f: usize, v: u32| {
        report.skipped_faces.push(SkippedFace {
            face: FaceId(f as u32),
            reason: SkipReason::RepeatedVertex {
                vertex: VertexId(v),
            },
        });
    };
    // Triangle soups (the common case) take a loop without offsets.
    let all_triangles = idx.len() == 3 * (offs.len() - 1)
        && offs.iter().enumerate().all(|(i, &o)| o as usize == 3 * i);
    if all_triangles {
        for (f, t) in idx.chunks_exact(3).enumerate() {
            let (a, b, c) = (t[0], t[1], t[2]);
            if a.max(b).max(c) >= nv32 {
                return Err(Error::IndexOutOfRange {
                    face: f,
                    vertex: *t.iter().find(|&&v| v >= nv32).unwrap_or(&a),
                    n_vertices: n_v,
                });
            }
            if a == b || b == c || a == c {
                skip_repeated(&mut report, f, if a == b || a == c { a } else { b });
                continue;
            }
            deg[a as usize] += 1;
            deg[b as usize] += 1;
            deg[c as usize] += 1;
        }
    } else {
        for f in 0..offs.len() - 1 {
            let (s, e) = (offs[f] as usize, offs[f + 1] as usize);
            if e < s {
                return Err(Error::BadOffsets { face: f });
            }
            let p = &idx[s..e];
            if let Some(&v) = p.iter().find(|&&v| v >= nv32) {
                return Err(Error::IndexOutOfRange {
                    face: f,
                    vertex: v,
                    n_vertices: n_v,
                });
            }
            if p.len() < 3 {
                report.skipped_faces.push(SkippedFace {
                    face: FaceId(f as u32),
                    reason: SkipReason::TooFewCorners { corners: p.len() },
                });
                continue;
            }
            if let Some(v) = repeated_vertex(p) {
                skip_repeated(&mut report, f, v);
                continue;
            }
            for &a in p {
                deg[a as usize] += 1;
            }
        }
    }
    let (indices, offsets, face_origin) = if report.skipped_faces.is_empty() {
        (
            Cow::Borrowed(&idx[..]),
            Cow::Borrowed(&offs[..]),
            Vec::new(),
        )
    } else {
        let kept = offs.len() - 1 - report.skipped_faces.len();
        let mut ki = Vec::with_capacity(idx.len());
        let mut ko = Vec::with_capacity(kept + 1);
        let mut fo = Vec::with_capacity(kept);
        ko.push(0u32);
        let mut skip = report.skipped_faces.iter().map(|s| s.face.idx()).peekable();
        for f in 0..offs.len() - 1 {
            if skip.peek() == Some(&f) {
                skip.next();
                continue;
            }
            ki.extend_from_slice(&idx[offs[f] as usize..offs[f + 1] as usize]);
            ko.push(ki.len() as u32);
            fo.push(f as u32);
        }
        (Cow::Owned(ki), Cow::Owned(ko), fo)
    };
    report.unreferenced_vertices = deg
        .iter()
        .enumerate()
        .filter(|&(_, &d)| d == 0)
        .map(|(v, _)| VertexId(v as u32))
        .collect();
    Ok(Prepared {
        all_triangles,
        indices,
        offsets,
        face_origin,
        n_vertices: nv32,
        deg,
        report,
    })
}

/// Sorts a small slice in place (insertion sort), a large one with `sort_unstable`.
#[inline]
fn sort_bucket(b: &mut [u64]) {
    if b.len() > 24 {
        b.sort_unstable();
        return;
    }
    for i in 1..b.len() {
        let x = b[i];
        let mut j = i;
        while j > 0 && b[j - 1] > x {
            b[j] = b[j - 1];
            j -= 1;
        }
        b[j] = x;
    }
}

/// Matches the face halfedges of the kept corners into undirected edges under the cut
/// policy, calling `emit(c, partner)` once per resulting edge, in lexicographic order of the
/// edge's (smaller, larger) input vertex pair, the halfedge of the earliest face first.
/// `partner` is the opposite face corner, or [`NONE`] when the edge is a boundary edge (of
/// the input or created by a cut). Records non-manifold edges, winding conflicts and the
/// number of cut edges in the report.
///
/// Corner `c` denotes the directed edge from `indices[c]` to the next corner of its face.
pub(crate) fn match_edges(prep: &mut Prepared<'_>, mut emit: impl FnMut(u32, u32)) {
    let n_v = prep.n_vertices as usize;
    let idx = &prep.indices[..];
    // CSR start of each vertex's bucket of undirected-edge entries (keyed by the smaller
    // endpoint); `n_vertices + 1` entries.
    let mut bucket_start = vec![0u32; n_v + 1];
    for w in prep.offsets.windows(2) {
        let (s, e) = (w[0] as usize, w[1] as usize);
        for c in s..e {
            let b = if c + 1 == e { idx[s] } else { idx[c + 1] };
            bucket_start[idx[c].min(b) as usize] += 1;
        }
    }
    let mut acc = 0u32;
    for c in bucket_start.iter_mut() {
        let n = *c;
        *c = acc;
        acc += n;
    }
    let n = acc as usize;
    let mut entries = vec![0u64; n];
    {
        let mut cursor = bucket_start[..n_v].to_vec();
        let mut push = |c: usize, a: u32, b: u32| {
            let (lo, hi, dir) = (a.min(b), a.max(b), u64::from(a > b));
            let pos = &mut cursor[lo as usize];
            entries[*pos as usize] = (u64::from(hi) << 32) | ((c as u64) << 1) | dir;
            *pos += 1;
        };
        if prep.all_triangles {
            for (f, t) in idx.chunks_exact(3).enumerate() {
                let s = 3 * f;
                push(s, t[0], t[1]);
                push(s + 1, t[1], t[2]);
                push(s + 2, t[2], t[0]);
            }
        } else {
            for w in prep.offsets.windows(2) {
                let (s, e) = (w[0] as usize, w[1] as usize);
                for c in s..e {
                    let b = if c + 1 == e { idx[s] } else { idx[c + 1] };
                    push(c, idx[c], b);
                }
            }
        }
    }
    let corner = |x: u64| ((x & 0xffff_ffff) >> 1) as u32;
    let dir = |x: u64| x & 1;
    let mut rare: Vec<(u32, usize, usize)> = Vec::new();
    for (lo, w) in bucket_start.windows(2).enumerate() {
        let (s, e) = (w[0] as usize, w[1] as usize);
        let bucket = &mut entries[s..e];
        sort_bucket(bucket);
        let len = bucket.len();
        let mut i = 0;
        while i < len {
            let x = bucket[i];
            let same = |y: u64| (x ^ y) >> 32 == 0;
            if i + 1 == len || !same(bucket[i + 1]) {
                emit(corner(x), NONE);
                i += 1;
                continue;
            }
            let y = bucket[i + 1];
            if (i + 2 == len || !same(bucket[i + 2])) && dir(x) != dir(y) {
                emit(corner(x), corner(y));
                i += 2;
                continue;
            }
            // Rare: winding conflict or non-manifold edge. The first face keeps the edge
            // together with the first later face of opposite direction (if any); every
            // other face gets its own copy of the edge (a cut).
            let mut j = i + 2;
            while j < len && same(bucket[j]) {
                j += 1;
            }
            let g = &bucket[i..j];
            let d0 = dir(g[0]);
            let mate = g[1..].iter().position(|&y| dir(y) != d0).map(|k| k + 1);
            emit(corner(g[0]), mate.map_or(NONE, |k| corner(g[k])));
            for (k, &y) in g.iter().enumerate().skip(1) {
                if Some(k) != mate {
                    emit(corner(y), NONE);
                }
            }
            prep.report.n_cut_edges += g.len() - 1 - usize::from(mate.is_some());
            rare.push((lo as u32, s + i, s + j));
            i = j;
        }
    }
    for (lo, s, e) in rare {
        let g = &entries[s..e];
        let hi = (g[0] >> 32) as u32;
        if g.len() == 2 {
            let (a, b) = if dir(g[0]) == 0 { (lo, hi) } else { (hi, lo) };
            prep.report.winding_conflicts.push(WindingConflict {
                vertices: [VertexId(a), VertexId(b)],
                faces: [
                    prep.soup_face_of_corner(corner(g[0])),
                    prep.soup_face_of_corner(corner(g[1])),
                ],
            });
        } else {
            prep.report.non_manifold_edges.push(NonManifoldEdge {
                vertices: [VertexId(lo), VertexId(hi)],
                faces: g
                    .iter()
                    .map(|&x| prep.soup_face_of_corner(corner(x)))
                    .collect(),
            });
        }
    }
}

/// The interior (face) halfedge structure the fan pass walks, and what it writes back.
///
/// Ids passed in are face halfedges; `twin` answers [`NONE`] where the halfedge has no face
/// on the other side.
pub(crate) trait FanGraph {
    /// Previous halfedge in the face.
    fn prev(&self, h: u32) -> u32;
    /// Next halfedge in the face.
    fn next(&self, h: u32) -> u32;
    /// The opposite face halfedge, or [`NONE`].
    fn twin(&self, h: u32) -> u32;
    /// Face halfedge `h` leaves mesh vertex `w` (called only for split vertices' fans).
    fn set_member(&mut self, h: u32, w: u32);
    /// The fan of mesh vertex `w` is complete: `start` is its clockwise-most outgoing face
    /// halfedge (`None` if the fan is closed), `end` its counter-clockwise-most one (any
    /// member if closed). Vertex `w` may be new (`w == number of vertices so far`).
    fn set_fan(&mut self, w: u32, start: Option<u32>, end: u32);
    /// Size of the face halfedge id space (for the visited set).
    fn n_ids(&self) -> usize;
}

/// Splits every vertex whose faces form several fans into one vertex per fan, and tells the
/// graph each fan's extremes. Returns the input vertex of each appended vertex.
///
/// Pass 1 visits the vertices in the order of their first corner (faces in order), so that
/// the walks follow the face order's memory locality, and checks with one walk each that a
/// vertex has a single fan. Vertices with several fans are then processed in corner order:
/// the fan holding the vertex's first corner (in face order) keeps the input id, every
/// further fan gets a new id, appended in the order of its first corner.
pub(crate) fn split_fans<G: FanGraph>(
    g: &mut G,
    prep: &mut Prepared<'_>,
    corner_halfedge: impl Fn(u32) -> u32,
) -> Vec<u32> {
    const SEEN: u32 = 1 << 31;
    let n_v = prep.n_vertices as usize;
    // 0: fine, 1: several fans, not yet claimed, 2: several fans, input id claimed.
    let mut multi: Vec<u8> = Vec::new();
    for c in 0..prep.indices.len() as u32 {
        let v = prep.indices[c as usize] as usize;
        let d = prep.deg[v];
        if d & SEEN != 0 {
            continue;
        }
        prep.deg[v] = d | SEEN;
        let h0 = corner_halfedge(c);
        // Counter-clockwise (h -> twin(prev(h))) to the end of the fan or back to h0.
        let mut count = 1u32;
        let mut h = h0;
        let mut end = None;
        while count <= d {
            let t = g.twin(g.prev(h));
            if t == NONE {
                end = Some(h);
                break;
            }
            if t == h0 {
                break;
            }
            h = t;
            count += 1;
        }
        let mut start = None;
        if end.is_some() {
            // Clockwise (h -> next(twin(h))) to the start of the fan.
            let mut h = h0;
            while count <= d {
                let t = g.twin(h);
                if t == NONE {
                    start = Some(h);
                    break;
                }
                h = g.next(t);
                count += 1;
            }
        }
        if count == d && (end.is_none() || start.is_some()) {
            g.set_fan(v as u32, start, end.unwrap_or(h0));
        } else {
            debug_assert!(count < d, "fan walk overran the vertex degree");
            if multi.is_empty() {
                multi = vec![0u8; n_v];
            }
            multi[v] = 1;
            prep.report.non_manifold_vertices.push(VertexId(v as u32));
        }
    }
    for d in &mut prep.deg {
        *d &= !SEEN;
    }
    prep.report.non_manifold_vertices.sort_unstable();
    let mut origin = Vec::new();
    if multi.is_empty() {
        return origin;
    }
    let mut visited = vec![0u64; g.n_ids().div_ceil(64)];
    let mut next_id = prep.n_vertices;
    for c in 0..prep.indices.len() as u32 {
        let v = prep.indices[c as usize];
        if multi[v as usize] == 0 {
            continue;
        }
        let h = corner_halfedge(c);
        if visited[h as usize / 64] >> (h % 64) & 1 != 0 {
            continue;
        }
        let w = if multi[v as usize] == 1 {
            multi[v as usize] = 2;
            v
        } else {
            origin.push(v);
            next_id += 1;
            next_id - 1
        };
        let cap = prep.deg[v as usize];
        // Clockwise to the start, if the fan is open.
        let mut s = h;
        let mut open = false;
        for _ in 0..cap {
            let t = g.twin(s);
            if t == NONE {
                open = true;
                break;
            }
            let n = g.next(t);
            if n == h {
                break;
            }
            s = n;
        }
        let start = if open { s } else { h };
        let mut x = start;
        let mut steps = 0;
        let end = loop {
            visited[x as usize / 64] |= 1 << (x % 64);
            g.set_member(x, w);
            steps += 1;
            let t = g.twin(g.prev(x));
            if t == NONE || t == start || steps >= cap {
                debug_assert!(
                    t == NONE || t == start,
                    "fan walk overran the vertex degree"
                );
                break x;
            }
            x = t;
        };
        g.set_fan(w, open.then_some(start), end);
    }
    origin
}

/// Largest vertex degree (kept corners at a vertex) the manifold fast path handles; a vertex
/// with more sends the whole build to the general path.
const FAST_MAX_DEG: usize = 64;

/// Flag of [`ManifoldTriangles::fan`] entries whose fan is open (the vertex is on the boundary).
pub(crate) const OPEN: u32 = 1 << 31;

/// The twins and fans of a triangle soup without defects, from [`match_manifold_triangles`].
pub(crate) struct ManifoldTriangles {
    /// Corner → opposite corner (the other face's corner of the same edge, reversed), or
    /// [`NONE`] on the boundary. Corner `c` denotes the directed edge from `indices[c]` to the
    /// next corner of its face. Its capacity has room for [`boundary_room`] more entries.
    pub partner: Vec<u32>,
    /// Per input vertex: [`NONE`] if isolated; for a closed fan its first corner (in face
    /// order); for an open fan [`OPEN`] | the corner before its counter-clockwise-most corner
    /// (whose edge, into the vertex, has no partner). Held in the allocation that was
    /// [`Prepared::deg`].
    pub fan: Vec<u32>,
    /// Number of corners without a partner.
    pub n_boundary: u32,
    /// The corners without a partner (one per open fan, its clockwise-most corner), in vertex
    /// order.
    pub boundary: Vec<u32>,
    /// The corner buckets' allocation (one `u32` per corner, contents dead), handed on so that
    /// the caller can reuse its already touched pages instead of faulting in fresh ones; with
    /// the same room as `partner`.
    pub scratch: Vec<u32>,
}

/// The corner before corner `c` in its triangle.
#[inline]
fn tri_prev(c: u32) -> u32 {
    if c.is_multiple_of(3) { c + 2 } else { c - 1 }
}

/// Fast path of the build for the common case: all kept faces are triangles, every edge has
/// one face or two of opposite direction, and every vertex has a single fan (and degree at
/// most [`FAST_MAX_DEG`]). Returns `None` as soon as any of this fails; the caller then runs
/// the general path ([`match_edges`], [`split_fans`]), which this result equals otherwise.
///
/// The fan takes over the allocation of `prep.deg` (its pages are already touched); on
/// failure `prep.deg` is counted again, so the general path finds it as [`prepare`] left it.
/// `partner` and `scratch` come with room for the boundary
/// halfedges the half-edge build appends ([`boundary_room`]), which the caller gives back.
///
/// One counting sort buckets the corners by their vertex (in face order within a bucket), and
/// each bucket alone then gives both the twins and the fan: corner `j` at `v` leaves along
/// `v → w_j` (`w_j` its next corner's vertex) and corner `i` at `v` arrives along `u_i → v`
/// (`u_i` its previous corner's vertex). The twin of `v → w_j` is the edge `w_j → v` of the
/// corner `i` with `u_i == w_j`, the clockwise neighbour of `j` in the fan. With the `w` and
/// the `u` of a bucket each distinct, every edge at `v` is manifold and these links form
/// disjoint paths and cycles; one path or one cycle covering the bucket is a single fan.
/// All random access is thus limited to one bucket and the faces around its vertex.
pub(crate) fn match_manifold_triangles(prep: &mut Prepared<'_>) -> Option<ManifoldTriangles> {
    debug_assert!(prep.all_triangles);
    let room = boundary_room(prep.n_vertices as usize - prep.report.unreferenced_vertices.len());
    let deg = std::mem::take(&mut prep.deg);
    let m = match_in_buckets(&prep.indices, deg, room);
    if m.is_none() {
        let mut deg = vec![0u32; prep.n_vertices as usize];
        for &v in prep.indices.iter() {
            deg[v as usize] += 1;
        }
        prep.deg = deg;
    }
    m
}

/// Room for boundary halfedges to reserve in the arrays the half-edge build extends, for a
/// mesh of `v_ref` referenced vertices, before their number is known: with a fan per vertex,
/// at most one per vertex, and on a typical mesh the boundary is a few curves of O(√V)
/// vertices (a square grid has 4√V). So `8√V + 64`, at most `v_ref`: a grown array would be
/// copied into fresh pages (or its capacity doubled), while an untouched tail costs no page
/// faults, and only this much of it is wasted (and given back) on a closed mesh. A longer
/// boundary gets fresh arrays of the exact length once counted (their old entries are no
/// longer needed then, so nothing is copied).
pub(super) fn boundary_room(v_ref: usize) -> usize {
    (8 * v_ref.isqrt() + 64).min(v_ref)
}

/// Buckets the corners of triangles `idx` by their vertex with a counting sort, in face order
/// within each bucket. `pos` holds the vertex degrees on entry and each bucket's start on
/// return (bucket `v` ends where bucket `v + 1` starts, the last one at `idx.len()`).
///
/// An entry is `4f + k` for corner `k` of face `f`: shifts give both back, where a corner id
/// would need a division by 3. [`prepare`] caps the corners below 2³¹, so `4f + k` fits.
/// `bucket` (`idx.len()` entries) receives the entries.
#[inline(never)]
fn bucket_corners(idx: &[u32], pos: &mut [u32], bucket: &mut [u32]) {
    // Inclusive prefix sums (each bucket's end); the scatter runs over the corners backwards
    // and decrements, which leaves each bucket's start and its corners in face order.
    let mut acc = 0u32;
    for p in pos.iter_mut() {
        acc += *p;
        *p = acc;
    }
    let tris = idx.as_chunks::<3>().0;
    let scatter = |pos: &mut [u32], bucket: &mut [u32], f: usize| {
        let x = 4 * f as u32;
        for k in (0..3).rev() {
            let p = &mut pos[tris[f][k] as usize];
            *p -= 1;
            bucket[*p as usize] = x + k as u32;
        }
    };
    let split = tris.len().min(SCATTER_AHEAD);
    for f in (split..tris.len()).rev() {
        // The scattered write of each corner misses the cache (vertex order is not face
        // order): start loading the slots of a face some way ahead. Its vertices' cursors
        // then point at most a few entries past their slots, in the same line or the next.
        for &w in &tris[f - SCATTER_AHEAD] {
            prefetch(bucket, (pos[w as usize] as usize).wrapping_sub(1));
        }
        scatter(pos, bucket, f);
    }
    for f in (0..split).rev() {
        scatter(pos, bucket, f);
    }
}

/// How many faces ahead [`bucket_corners`] prefetches its scattered writes (chosen on
/// igea_loop1, where the scatter then took 15–20 % fewer perf samples; 16 to 48 did alike).
const SCATTER_AHEAD: usize = 32;

/// How many bucket entries ahead [`match_fans`] prefetches the faces of an entry (about 12
/// vertices; chosen on igea_loop1, where the pass then took 30–40 % fewer perf samples; 8 to
/// 24 vertices did alike).
const FAN_AHEAD: usize = 72;

/// [`match_manifold_triangles`] on the triangles `idx`, with the vertex degrees in `pos`
/// (whose allocation becomes the fan); `partner` and the bucket get capacity for `room`
/// more entries.
fn match_in_buckets(idx: &[u32], mut pos: Vec<u32>, room: usize) -> Option<ManifoldTriangles> {
    let n_c = idx.len();
    // Zeroed allocations (not `with_capacity` and `resize`) leave fresh pages to the kernel
    // until written, the room included; the vectors are cut to `n_c` once the passes, which
    // see slices only, are done.
    let mut bucket = vec![0u32; n_c + room];
    bucket_corners(idx, &mut pos, &mut bucket[..n_c]);
    // Every corner's partner is written once, from the bucket of its vertex.
    let mut partner = vec![0u32; n_c + room];
    let (n_boundary, boundary) = match_fans(idx, &mut pos, &bucket[..n_c], &mut partner[..n_c])?;
    partner.truncate(n_c);
    bucket.truncate(n_c);
    Some(ManifoldTriangles {
        partner,
        fan: pos,
        n_boundary,
        boundary,
        scratch: bucket,
    })
}

/// The per-vertex pass of [`match_in_buckets`]: writes every corner's partner and replaces
/// each bucket start in `pos` by the vertex's fan entry. Returns the number of corners
/// without a partner and their list; `None` on any defect.
///
/// Not inlined (nor is [`bucket_corners`]): the caller's vectors, whose capacities now differ
/// from their lengths, then take no registers from the hot loops; inlined, the loops spilled
/// and reloaded pointers, +10 M instructions (2.4 %) on igea_loop1 under callgrind.
#[inline(never)]
fn match_fans(
    idx: &[u32],
    pos: &mut [u32],
    bucket: &[u32],
    partner: &mut [u32],
) -> Option<(u32, Vec<u32>)> {
    let n_c = idx.len();
    let tris = idx.as_chunks::<3>().0;
    let mut scratch = FanScratch::new(pos.len());
    let (mut boundary, mut n_boundary) = (Vec::new(), 0u32);
    for v in 0..pos.len() {
        let s = pos[v] as usize;
        let e = pos.get(v + 1).map_or(n_c, |&e| e as usize);
        // Bucket v is read before its start is overwritten by the fan of v.
        pos[v] = if s == e {
            NONE
        } else {
            let b = &bucket[s..e];
            // A bucket's faces are scattered over `tris` and `partner` (face order is not
            // vertex order), and `fan` reads the one and writes the other: start loading
            // those of as many entries a few buckets on (near the end, the last ones again).
            let p = (s + FAN_AHEAD).min(n_c - b.len());
            for &y in &bucket[p..p + b.len()] {
                let g = (y >> 2) as usize;
                prefetch(tris, g);
                prefetch(partner, 3 * g);
            }
            let (fan, start) = scratch.fan(b, tris, partner)?;
            if start != NONE {
                n_boundary += 1;
                boundary.push(start);
            }
            fan
        };
    }
    Some((n_boundary, boundary))
}

/// Position of the next and of the previous corner of corner `k` in its triangle (index 3 is
/// never used).
const NEXT: [usize; 4] = [1, 2, 0, 0];
const PREV: [usize; 4] = [2, 0, 1, 0];

/// Mask of an index into the per-bucket arrays (at most [`FAST_MAX_DEG`] entries).
const ENTRY: usize = FAST_MAX_DEG - 1;

/// Per-bucket scratch of the fast path, reused for every vertex.
struct FanScratch {
    /// Per entry of the bucket: its corner, `w` (its next corner's vertex), `u` (its previous
    /// corner's vertex) and its previous corner (whose edge is `u → v`).
    cs: [u32; FAST_MAX_DEG],
    ws: [u32; FAST_MAX_DEG],
    us: [u32; FAST_MAX_DEG],
    cps: [u32; FAST_MAX_DEG],
    /// Clockwise neighbour (index in the bucket) of each entry, if any.
    pred: [u8; FAST_MAX_DEG],
    /// Per input vertex `u`: 1 + the index of the bucket entry arriving from `u`, 0 if none;
    /// all zero between buckets.
    from: Vec<u8>,
}

impl FanScratch {
    fn new(n_vertices: usize) -> Self {
        FanScratch {
            cs: [0; FAST_MAX_DEG],
            ws: [0; FAST_MAX_DEG],
            us: [0; FAST_MAX_DEG],
            cps: [0; FAST_MAX_DEG],
            pred: [0; FAST_MAX_DEG],
            from: vec![0; n_vertices],
        }
    }

    /// The twins of the corners of bucket `b` (entries `4f + k`, see [`bucket_corners`];
    /// written to `partner` by corner id `3f + k`) and the vertex's fan entry, with its
    /// corner without a partner (the clockwise-most of an open fan; [`NONE`] if the fan is
    /// closed); `None` on any defect (the scratch is then left dirty: the fast path is
    /// abandoned).
    #[inline]
    fn fan(&mut self, b: &[u32], tris: &[[u32; 3]], partner: &mut [u32]) -> Option<(u32, u32)> {
        let d = b.len();
        if d > FAST_MAX_DEG {
            return None;
        }
        for (i, &x) in b.iter().enumerate() {
            let (f, k) = (x >> 2, (x & 3) as usize);
            let c = 3 * f + k as u32;
            let t = &tris[f as usize];
            let u = t[PREV[k]];
            let slot = &mut self.from[u as usize];
            if *slot != 0 {
                // Two corners arrive from `u`: the edge `u → v` is not manifold.
                return None;
            }
            *slot = i as u8 + 1;
            let i = i & ENTRY;
            self.cs[i] = c;
            self.ws[i] = t[NEXT[k]];
            self.us[i] = u;
            self.cps[i] = 3 * f + PREV[k] as u32;
        }
        // The clockwise neighbour of entry j is the entry i arriving from w_j (u_i == w_j);
        // `is_pred`: entries that are some entry's clockwise neighbour. An entry that is the
        // neighbour of two (an edge traversed twice in one direction) needs no test here: the
        // walk below then cannot cover the bucket (a cycle through all entries, or a path
        // through all of them ending at the one without neighbour, makes the links one-to-one).
        let mut is_pred = 0u64;
        let mut n_start = 0;
        let mut start = 0;
        for j in 0..d {
            let j = j & ENTRY;
            let c = self.cs[j] as usize;
            match self.from[self.ws[j] as usize] {
                0 => {
                    partner[c] = NONE;
                    n_start += 1;
                    start = j;
                }
                s => {
                    let i = (s as usize - 1) & ENTRY;
                    is_pred |= 1 << i;
                    self.pred[j] = i as u8;
                    partner[c] = self.cps[i];
                }
            }
        }
        // The links form paths and cycles; walk clockwise through the one holding entry 0
        // (closed: all entries have a clockwise neighbour) or through the single path, from
        // its counter-clockwise-most entry (the one that is nobody's clockwise neighbour) to
        // `start`. It must cover the bucket. The walk clears the `from` slot of each entry it
        // visits: all of them when it covers the bucket, and otherwise the fast path is
        // abandoned anyway.
        let (first, last) = match n_start {
            0 => (0, 0),
            1 => ((!is_pred).trailing_zeros() as usize, start),
            _ => return None,
        };
        let clear = |from: &mut [u8], x: usize| from[self.us[x & ENTRY] as usize] = 0;
        let mut x = first;
        let mut count = 1;
        clear(&mut self.from, x);
        if n_start == 0 {
            // Closed: back at entry 0 after exactly d steps.
            x = self.pred[x] as usize;
            while x != last && count <= d {
                clear(&mut self.from, x);
                x = self.pred[x & ENTRY] as usize;
                count += 1;
            }
        } else {
            // Open: from the counter-clockwise-most entry to `start`, d entries in all.
            while x != last && count <= d {
                x = self.pred[x & ENTRY] as usize;
                clear(&mut self.from, x);
                count += 1;
            }
        }
        let out = if n_start == 0 {
            self.cs[0]
        } else {
            OPEN | tri_prev(self.cs[first & ENTRY])
        };
        (count == d).then_some((out, if n_start == 0 { NONE } else { self.cs[start] }))
    }
}
