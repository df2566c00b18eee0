//! Signed distance to a triangle mesh: a field whose zero set is the mesh, plugged into
//! [`Grid`] sampling, [`marching_cubes`](crate::marching_cubes()) and
//! [`sphere_trace`](crate::sphere_trace) like any other [`Implicit`].
//!
//! Where it lives: the raw queries (closest point, face, barycentric coordinates; exact and
//! fast winding numbers) are [`egregium_spatial::TriangleBvh`]'s, the one index the
//! workspace shares; the field (a sign policy over those queries, pseudonormals, the
//! [`Implicit`] methods, grids) is here, beside the other fields, so that the SPEC's
//! `{"type": "mesh", "file": ..}` composes with CSG and transforms.
//!
//! - Distance: exact, the Euclidean distance to the closest point of the closest triangle
//!   ([`TriangleBvh::closest_point`], equal to a brute-force scan; ties to the lowest face).
//! - Sign, negative inside (egregium-implicit's `f < 0` inside):
//!   - [`Sign::Winding`] (the default, fast with β = 2): inside where the generalized winding
//!     number has `|w| > ½` (libigl's rule, so an inward-oriented closed mesh has the same
//!     inside). Works on soups with holes, self-intersections and several components: near a
//!     hole `w` passes ½ smoothly, so the inside is closed across it the way a person would.
//!   - [`Sign::Pseudonormal`]: the sign of `(q − c) · n` with `n` the angle-weighted
//!     pseudonormal of the feature (face, edge or vertex) the closest point `c` lies on
//!     (Bærentzen & Aanæs 2005): exact and cheaper, but only meaningful on closed,
//!     consistently oriented, edge-manifold meshes (elsewhere it flips at random).
//! - `|f|` is the unsigned distance, so `|f(p) − f(q)| ≤ |p − q|` wherever the sign does
//!   not change between `p` and `q` and `|f|` is 1-Lipschitz everywhere: sphere tracing,
//!   which steps by `|f|`, never passes the surface ([`Implicit::lipschitz`] is 1).
//!   Where the winding sign flips away from the surface (across a hole), `f` jumps by
//!   `2|f|`; marching cubes then puts a sheet across the hole, closing it.

use egregium_core::PolygonSoup;
use egregium_spatial::{TriangleBvh, Winding};

use crate::error::{Error, Result};
use crate::marching_cubes::{Grid, GridOptions};
use crate::vec::{cross, dot, norm, scale, sub};
use crate::{Bounds, Implicit};

/// How the sign of a mesh's signed distance is decided.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sign {
    /// Inside where `|w| > ½` for the generalized winding number `w` computed this way.
    Winding(Winding),
    /// The angle-weighted pseudonormal at the closest point (closed meshes only).
    Pseudonormal,
}

impl Default for Sign {
    fn default() -> Self {
        Sign::Winding(Winding::default())
    }
}

/// One signed-distance query's answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SdfQuery {
    /// The signed distance: negative inside.
    pub distance: f64,
    /// The generalized winding number at the query (by the field's winding mode: the
    /// sign's own for [`Sign::Winding`], the fast default for [`Sign::Pseudonormal`]).
    pub winding_number: f64,
    /// The closest point of the mesh.
    pub closest: [f64; 3],
    /// The triangle it lies on (index into the triangles given; see
    /// [`MeshSdf::polygon_of`] for a soup's polygons).
    pub face: u32,
    /// Its barycentric coordinates in that triangle.
    pub barycentric: [f64; 3],
}

/// The angle-weighted pseudonormals of a triangle mesh: per face (unit), per edge (sum of
/// the incident faces' unit normals) and per vertex (sum of the incident faces' unit normals
/// times the corner angle).
#[derive(Clone, Debug)]
struct Pseudonormals {
    face: Vec<[f64; 3]>,
    /// Undirected edges `(low, high)`, sorted, and their normals.
    edges: Vec<((u32, u32), [f64; 3])>,
    vertex: Vec<[f64; 3]>,
}

impl Pseudonormals {
    fn new(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Self {
        let mut face = Vec::with_capacity(triangles.len());
        let mut vertex = vec![[0.0; 3]; positions.len()];
        let mut edges: Vec<((u32, u32), [f64; 3])> = Vec::with_capacity(3 * triangles.len());
        for t in triangles {
            let p = t.map(|v| positions[v as usize]);
            let n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let l = norm(n);
            let n = if l > 0.0 { scale(n, 1.0 / l) } else { [0.0; 3] };
            face.push(n);
            for k in 0..3 {
                let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
                let (u, v) = (sub(b, a), sub(c, a));
                let angle = norm(cross(u, v)).atan2(dot(u, v));
                let vn = &mut vertex[t[k] as usize];
                for i in 0..3 {
                    vn[i] += angle * n[i];
                }
                let (x, y) = (t[k], t[(k + 1) % 3]);
                if x != y {
                    edges.push(((x.min(y), x.max(y)), n));
                }
            }
        }
        edges.sort_unstable_by_key(|e| e.0);
        let mut merged: Vec<((u32, u32), [f64; 3])> = Vec::with_capacity(edges.len() / 2 + 1);
        for (k, n) in edges {
            match merged.last_mut() {
                Some((mk, mn)) if *mk == k => {
                    for i in 0..3 {
                        mn[i] += n[i];
                    }
                }
                _ => merged.push((k, n)),
            }
        }
        Self {
            face,
            edges: merged,
            vertex,
        }
    }

    /// The pseudonormal of the feature of triangle `tri` (face `f`) holding the point of
    /// barycentric coordinates `b`: a vertex where two weights are 0, an edge where one is.
    fn at(&self, f: usize, tri: [u32; 3], b: [f64; 3]) -> [f64; 3] {
        let zeros = b.iter().filter(|&&x| x == 0.0).count();
        match zeros {
            0 => self.face[f],
            1 => {
                let k = b.iter().position(|&x| x == 0.0).unwrap_or(0);
                let (x, y) = (tri[(k + 1) % 3], tri[(k + 2) % 3]);
                let key = (x.min(y), x.max(y));
                match self.edges.binary_search_by_key(&key, |e| e.0) {
                    Ok(i) => self.edges[i].1,
                    Err(_) => self.face[f],
                }
            }
            _ => {
                let k = b.iter().position(|&x| x != 0.0).unwrap_or(0);
                self.vertex[tri[k] as usize]
            }
        }
    }
}

/// The signed distance to a triangle mesh (see the module's notes for the conventions).
///
/// ```
/// use egregium_implicit::{Implicit, MeshSdf, Sign};
///
/// // an outward-oriented unit cube
/// let p = [[0., 0., 0.], [1., 0., 0.], [1., 1., 0.], [0., 1., 0.],
///          [0., 0., 1.], [1., 0., 1.], [1., 1., 1.], [0., 1., 1.]];
/// let t = [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
///          [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]];
/// let sdf = MeshSdf::new(&p, &t, Sign::default())?;
/// assert!((sdf.value([0.5, 0.5, 0.25]) + 0.25).abs() < 1e-15); // inside: negative
/// let q = sdf.query([2.0, 0.5, 0.5]).unwrap();
/// assert_eq!((q.distance, q.closest), (1.0, [1.0, 0.5, 0.5]));
/// assert!(q.winding_number.abs() < 1e-3);
/// let pn = MeshSdf::new(&p, &t, Sign::Pseudonormal)?;
/// assert_eq!(pn.value([1.5, 1.5, 1.5]), 0.75f64.sqrt()); // nearest a corner: outside
/// # Ok::<(), egregium_implicit::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct MeshSdf {
    bvh: TriangleBvh,
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    /// The polygon each triangle came from ([`MeshSdf::from_soup`]).
    origin: Option<Vec<u32>>,
    sign: Sign,
    /// The winding mode of [`SdfQuery::winding_number`].
    winding: Winding,
    pseudo: Option<Pseudonormals>,
    bounds: Bounds,
}

impl MeshSdf {
    /// The signed distance to the triangles `triangles` of `positions`, signed as `sign`
    /// says. O(n log n) (plus the pseudonormals for [`Sign::Pseudonormal`]; the winding
    /// number's expansions are built on the first query). Degenerate triangles are kept
    /// (their edges are still closest points; they add nothing to the winding number and
    /// have no normal): a mesh of degenerate triangles only is a set of segments, with
    /// every point outside.
    ///
    /// # Errors
    /// [`Error::Empty`] without triangles; [`Error::Spatial`] for an index past the last
    /// vertex or a used vertex with a non-finite coordinate (naming it).
    pub fn new(positions: &[[f64; 3]], triangles: &[[u32; 3]], sign: Sign) -> Result<Self> {
        if triangles.is_empty() {
            return Err(Error::Empty {
                what: "mesh signed distance",
                items: "triangle",
            });
        }
        let bvh = TriangleBvh::new(positions, triangles)?;
        let bounds = {
            let b = bvh.bvh().bounds();
            [b.min, b.max]
        };
        let pseudo = (sign == Sign::Pseudonormal).then(|| Pseudonormals::new(positions, triangles));
        Ok(Self {
            bvh,
            positions: positions.to_vec(),
            triangles: triangles.to_vec(),
            origin: None,
            sign,
            winding: match sign {
                Sign::Winding(w) => w,
                Sign::Pseudonormal => Winding::default(),
            },
            pseudo,
            bounds,
        })
    }

    /// The signed distance to a polygon soup, its polygons fan-triangulated from their
    /// first corner (egregium's convention); [`polygon_of`](Self::polygon_of) maps a
    /// triangle back to its polygon.
    ///
    /// # Errors
    /// As [`MeshSdf::new`] (a soup of points or segments has no triangle).
    pub fn from_soup(soup: &PolygonSoup, sign: Sign) -> Result<Self> {
        let (tris, origin) = soup.fan_triangles();
        let mut s = Self::new(&soup.positions, &tris, sign)?;
        s.origin = Some(origin);
        Ok(s)
    }

    /// The polygon triangle `face` came from (itself unless built by
    /// [`from_soup`](Self::from_soup)).
    ///
    /// # Panics
    /// For a face past the last triangle.
    pub fn polygon_of(&self, face: u32) -> u32 {
        match &self.origin {
            Some(o) => o[face as usize],
            None => {
                assert!(
                    (face as usize) < self.triangles.len(),
                    "face {face} out of range"
                );
                face
            }
        }
    }

    /// The field with `mode` as the winding mode of [`SdfQuery::winding_number`] (with
    /// [`Sign::Winding`] the sign's mode too).
    pub fn with_winding(mut self, mode: Winding) -> Self {
        self.winding = mode;
        if let Sign::Winding(_) = self.sign {
            self.sign = Sign::Winding(mode);
        }
        self
    }

    /// The sign policy.
    pub fn sign(&self) -> Sign {
        self.sign
    }

    /// The triangles.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The index over the triangles (closest points, rays, winding numbers).
    pub fn bvh(&self) -> &TriangleBvh {
        &self.bvh
    }

    /// The generalized winding number at `q` computed as `mode` says (`None` for a
    /// non-finite query).
    pub fn winding_number(&self, q: [f64; 3], mode: Winding) -> Option<f64> {
        self.bvh.winding_number_with(q, mode)
    }

    /// Distance, winding number, closest point and face at `q`; `None` for a non-finite
    /// query.
    pub fn query(&self, q: [f64; 3]) -> Option<SdfQuery> {
        let c = self.bvh.closest_point(q)?;
        let w = self.bvh.winding_number_with(q, self.winding)?;
        let inside = match self.sign {
            Sign::Winding(_) => w.abs() > 0.5,
            Sign::Pseudonormal => self.pseudonormal_inside(q, &c),
        };
        let d = c.distance();
        Some(SdfQuery {
            distance: if inside { -d } else { d },
            winding_number: w,
            closest: c.point,
            face: c.face,
            barycentric: c.barycentric,
        })
    }

    fn pseudonormal_inside(&self, q: [f64; 3], c: &egregium_spatial::ClosestPoint) -> bool {
        let Some(p) = &self.pseudo else { return false };
        let f = c.face as usize;
        let n = p.at(f, self.triangles[f], c.barycentric);
        dot(sub(q, c.point), n) < 0.0
    }

    /// The signed distance and the closest point (`None` for a non-finite query), computing
    /// only what the sign needs.
    fn signed(&self, q: [f64; 3]) -> Option<(f64, egregium_spatial::ClosestPoint)> {
        let c = self.bvh.closest_point(q)?;
        let inside = match self.sign {
            Sign::Winding(w) => self.bvh.winding_number_with(q, w)?.abs() > 0.5,
            Sign::Pseudonormal => self.pseudonormal_inside(q, &c),
        };
        let d = c.distance();
        Some((if inside { -d } else { d }, c))
    }

    /// [`query`](Self::query) at every point, in their order, on `threads` worker threads
    /// (0: [`std::thread::available_parallelism`]). The points are visited along a Morton
    /// curve (neighbours in space one after the other, so the index stays in cache: 1.4×
    /// on 100 k random points about the bunny); the results do not depend on the order or
    /// the number of threads.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first point with a non-finite coordinate
    /// (`name = "point"`, `value` its index), before any work.
    pub fn query_batch(&self, points: &[[f64; 3]], threads: usize) -> Result<Vec<SdfQuery>> {
        check_points(points)?;
        Ok(coherent_map(points, threads, |p| {
            self.query(p).expect("finite points have an answer")
        }))
    }

    /// The signed distances at every point (as [`Implicit::value`], computing only what
    /// the sign needs), like [`query_batch`](Self::query_batch).
    ///
    /// # Errors
    /// As [`query_batch`](Self::query_batch).
    pub fn signed_distances(&self, points: &[[f64; 3]], threads: usize) -> Result<Vec<f64>> {
        check_points(points)?;
        Ok(coherent_map(points, threads, |p| self.value(p)))
    }

    /// The winding numbers at every point by `mode`, like
    /// [`query_batch`](Self::query_batch).
    ///
    /// # Errors
    /// As [`query_batch`](Self::query_batch).
    pub fn winding_numbers(
        &self,
        points: &[[f64; 3]],
        mode: Winding,
        threads: usize,
    ) -> Result<Vec<f64>> {
        check_points(points)?;
        Ok(coherent_map(points, threads, |p| {
            self.bvh.winding_number_with(p, mode).unwrap_or(f64::NAN)
        }))
    }

    /// The signed distances on a dense grid of `dims` samples spanning `bounds`, corners
    /// included (x fastest, [`Grid`]'s layout: sample `(i, j, k)` at
    /// `min + (i, j, k) ⊙ spacing` is `values[i + nx (j + ny k)]`), on `threads` threads
    /// (0: all), each taking whole z-slices.
    ///
    /// # Errors
    /// As [`Grid::check`] (the memory cap is checked before anything is allocated).
    pub fn grid(
        &self,
        bounds: Bounds,
        dims: [usize; 3],
        opts: &GridOptions,
        threads: usize,
    ) -> Result<Grid> {
        Grid::check(bounds, dims, opts)?;
        let [nx, ny, nz] = dims;
        let s: [f64; 3] =
            std::array::from_fn(|a| (bounds[1][a] - bounds[0][a]) / (dims[a] - 1) as f64);
        let at = |i: usize, a: usize| bounds[0][a] + i as f64 * s[a];
        let slices = par_chunks(nz, threads, |k0, k1| {
            let mut v = Vec::with_capacity((k1 - k0) * nx * ny);
            for k in k0..k1 {
                let z = at(k, 2);
                for j in 0..ny {
                    let y = at(j, 1);
                    v.extend((0..nx).map(|i| self.value([at(i, 0), y, z])));
                }
            }
            v
        });
        Grid::from_values(bounds, dims, slices.concat())
    }
}

/// The number of worker threads `threads` asks for (0: all the machine has).
fn worker_count(threads: usize) -> usize {
    if threads == 0 {
        std::thread::available_parallelism().map_or(1, |t| t.get())
    } else {
        threads
    }
}

/// `f(start, end)` over `threads` contiguous ranges splitting `0..n`, in order.
fn par_chunks<T: Send>(n: usize, threads: usize, f: impl Fn(usize, usize) -> T + Sync) -> Vec<T> {
    let t = worker_count(threads).clamp(1, n.max(1));
    let bounds: Vec<(usize, usize)> = (0..t).map(|i| (i * n / t, (i + 1) * n / t)).collect();
    if t == 1 {
        return vec![f(0, n)];
    }
    std::thread::scope(|scope| {
        let handles: Vec<_> = bounds
            .iter()
            .map(|&(a, b)| {
                let f = &f;
                scope.spawn(move || f(a, b))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    })
}

/// `f` at every point, results in the points' order, computed along a Morton curve over the
/// points' box (10 bits per axis) on `threads` threads.
fn coherent_map<T: Send + Copy>(
    points: &[[f64; 3]],
    threads: usize,
    f: impl Fn([f64; 3]) -> T + Sync,
) -> Vec<T> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    let scale: [f64; 3] = std::array::from_fn(|i| {
        let e = hi[i] - lo[i];
        if e > 0.0 && e.is_finite() {
            1023.0 / e
        } else {
            0.0
        }
    });
    let morton = |p: &[f64; 3]| {
        let mut code = 0u32;
        for i in 0..3 {
            let v = (((p[i] - lo[i]) * scale[i]) as u32).min(1023);
            for bit in 0..10 {
                code |= ((v >> bit) & 1) << (3 * bit + i);
            }
        }
        code
    };
    let mut order: Vec<(u32, u32)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| (morton(p), i as u32))
        .collect();
    order.sort_unstable();
    let parts = par_chunks(order.len(), threads, |a, b| {
        order[a..b]
            .iter()
            .map(|&(_, i)| f(points[i as usize]))
            .collect::<Vec<T>>()
    });
    let mut out: Vec<Option<T>> = vec![None; points.len()];
    for (&(_, i), v) in order.iter().zip(parts.into_iter().flatten()) {
        out[i as usize] = Some(v);
    }
    out.into_iter()
        .map(|v| v.expect("every point visited"))
        .collect()
}

/// The first point with a non-finite coordinate, as an error; more points than u32 ids.
fn check_points(points: &[[f64; 3]]) -> Result<()> {
    if points.len() > u32::MAX as usize {
        return Err(Error::InvalidParameter {
            what: "mesh signed distance",
            name: "points",
            value: points.len() as f64,
            reason: "at most 2³² − 1 points in one batch",
        });
    }
    match points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        None => Ok(()),
        Some(i) => Err(Error::InvalidParameter {
            what: "mesh signed distance",
            name: "point",
            value: i as f64,
            reason: "a point (index given as the value) has a non-finite coordinate",
        }),
    }
}

impl Implicit for MeshSdf {
    /// The signed distance, negative inside; NaN for a non-finite point.
    fn value(&self, p: [f64; 3]) -> f64 {
        self.signed(p).map_or(f64::NAN, |s| s.0)
    }

    /// `±(p − c) / |p − c|` with `c` the closest point (the exact gradient of the distance
    /// wherever the closest point is unique); on the surface the face's normal.
    fn gradient(&self, p: [f64; 3]) -> [f64; 3] {
        let Some((d, c)) = self.signed(p) else {
            return [f64::NAN; 3];
        };
        if d != 0.0 {
            return scale(sub(p, c.point), 1.0 / d);
        }
        let t = self.triangles[c.face as usize].map(|v| self.positions[v as usize]);
        let n = cross(sub(t[1], t[0]), sub(t[2], t[0]));
        let l = norm(n);
        if l > 0.0 { scale(n, 1.0 / l) } else { [0.0; 3] }
    }

    fn lipschitz(&self) -> Option<f64> {
        Some(1.0)
    }

    /// The box of the triangles' corners: the inside of a closed mesh (and, in practice,
    /// the `|w| > ½` region of a soup) lies within it.
    fn bounds(&self) -> Option<Bounds> {
        Some(self.bounds)
    }
}
