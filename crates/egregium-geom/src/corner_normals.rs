//! Per-corner normals with a crease angle (libigl's `per_corner_normals`, the "auto smooth"
//! of modelling tools): every polygon corner averages the normals of the polygons around its
//! vertex that deviate from its own polygon's normal by at most the crease angle, so that
//! smooth regions shade smoothly and edges sharper than the angle stay sharp.
//!
//! Computed on the polygon soup itself (no half-edge structure: non-manifold input is
//! fine), per polygon corner in the soup's order, so the result can be stored as OBJ `vn`
//! corners.

use egregium_core::PolygonSoup;

use crate::Error;
use crate::error::check_position;
use crate::geometry::{DEGENERATE_REL, cross, dot, norm, sub};
use crate::normals::NormalWeighting;

/// Per-corner unit normals and the corners that have none.
#[derive(Clone, Debug, PartialEq)]
pub struct CornerNormals {
    /// One unit normal per polygon corner, in the order of [`PolygonSoup::indices`]; **NaN**
    /// (all three components) for the corners in [`undefined`](Self::undefined), and only
    /// for those.
    pub normals: Vec<[f64; 3]>,
    /// Corners without a normal, ascending: the weighted sum of the normals they average
    /// is zero (every polygon around the vertex degenerate, or normals cancelling).
    pub undefined: Vec<usize>,
}

/// A polygon's unit normal and area, from the cross products of its fan triangles
/// (`(p0, p_i, p_{i+1})`, the project's triangulation): `None` for a degenerate polygon
/// (fewer than three corners, or a total area vector within rounding of zero relative to
/// its fan's edge products).
fn polygon_normal(p: &[[f64; 3]], poly: &[u32]) -> Option<([f64; 3], f64)> {
    let q0 = *p.get(*poly.first()? as usize)?;
    let (mut s, mut scale) = ([0.0; 3], 0.0);
    for w in poly.get(1..)?.windows(2) {
        let (a, b) = (sub(p[w[0] as usize], q0), sub(p[w[1] as usize], q0));
        let c = cross(a, b);
        s = [s[0] + c[0], s[1] + c[1], s[2] + c[2]];
        scale += (dot(a, a) * dot(b, b)).sqrt();
    }
    let n = norm(s);
    if n == 0.0 || n <= DEGENERATE_REL * scale {
        return None;
    }
    Some(([s[0] / n, s[1] / n, s[2] / n], 0.5 * n))
}

/// The interior angle of polygon `poly` at its corner `k`, in `[0, 2π)`: for a polygon of
/// more than three corners, measured counter-clockwise about its unit normal `n` (so a
/// reflex corner of a non-convex polygon gets its angle above π, not the `2π −` that angle
/// between the edge vectors); for a triangle the angle between the edges (`≤ π`, the value
/// [`Geometry::corner_angles`](crate::Geometry::corner_angles) gives).
fn corner_angle(p: &[[f64; 3]], poly: &[u32], k: usize, n: [f64; 3]) -> f64 {
    let d = poly.len();
    let v = p[poly[k] as usize];
    let a = sub(p[poly[(k + d - 1) % d] as usize], v);
    let b = sub(p[poly[(k + 1) % d] as usize], v);
    if d == 3 {
        return norm(cross(a, b)).atan2(dot(a, b));
    }
    // Counter-clockwise about n, the turn from the next edge to the previous one.
    let t = dot(cross(b, a), n).atan2(dot(a, b));
    if t < 0.0 {
        t + std::f64::consts::TAU
    } else {
        t
    }
}

/// Per-corner normals with the crease angle `crease` (radians, in `[0, π]`): corner `c` of
/// polygon `f` at vertex `v` gets the normalized sum, over the corners `c'` at `v` (of any
/// polygon `g`, `f` included) with `N_g · N_f ≥ cos(crease)`, of `w(c') N_g`, with `w` the
/// polygon's area, 1, or its interior angle at `c'` (`weighting`; above π at the reflex
/// corner of a non-convex polygon). `crease = π` gives every corner its vertex's normal (for a
/// triangle mesh, [`vertex_normals`](crate::vertex_normals) with the same weighting, except
/// where the sum nearly cancels: `vertex_normals` then has none, see
/// [`CANCELLED`](crate::normals::CANCELLED), while a corner keeps the rounded direction
/// unless the sum is exactly zero); `crease = 0` gives each corner its polygon's normal (and the
/// normals of coplanar neighbours, averaged: the same up to rounding). Polygon normals come
/// from the fan triangles' summed area vector, which is the Newell normal of any polygon;
/// for a non-planar one the "area" weighed is that vector's half length (the area of the
/// polygon projected along its normal). Libigl's `per_corner_normals(V, F, degrees)` is
/// `weighting = Area` (bit-identical on the tests' samples).
///
/// A degenerate polygon (fewer than three corners, or an area vector within rounding of
/// zero, the test [`Geometry`](crate::Geometry) applies to triangles) has no normal to
/// compare with: its corners get their vertex's normal over all non-degenerate polygons,
/// and it adds nothing to any sum.
///
/// Cost: one pass over the polygons, a counting sort of the corners by vertex, and for each
/// corner a pass over the corners at its vertex; at a vertex of more than 48 corners, a
/// k-d tree of its normals instead (about `deg log deg`, where the pass would be `deg²`: a
/// cone of 80 000 sides took 12 s, now 0.07 s), whose sums equal the pass's up to rounding.
///
/// # Errors
/// [`Error::Mesh`] for a structurally invalid soup, [`Error::NonFinitePosition`] or
/// [`Error::CoordinateTooLarge`] naming the first referenced vertex with such a coordinate,
/// [`Error::CreaseAngle`] for a crease angle outside `[0, π]` or NaN.
pub fn corner_normals(
    soup: &PolygonSoup,
    weighting: NormalWeighting,
    crease: f64,
) -> Result<CornerNormals, Error> {
    soup.validate()?;
    if !(0.0..=std::f64::consts::PI).contains(&crease) {
        return Err(Error::CreaseAngle { value: crease });
    }
    let p = &soup.positions;
    let (start, around) = corners_by_vertex(soup);
    for v in 0..soup.n_vertices() {
        if start[v + 1] > start[v] {
            check_position(v as u32, &p[v])?;
        }
    }
    // Per face: unit normal and area, both zero when degenerate.
    let faces: Vec<([f64; 3], f64)> = soup
        .polygons()
        .map(|f| polygon_normal(p, f).unwrap_or(([0.0; 3], 0.0)))
        .collect();
    // Corner → face: `c / 3` for a triangle soup (the common case), else a table.
    let triangles = soup
        .offsets
        .iter()
        .enumerate()
        .all(|(f, &o)| o as usize == 3 * f);
    let face_of: Vec<u32> = if triangles {
        Vec::new()
    } else {
        soup.offsets
            .windows(2)
            .enumerate()
            .flat_map(|(f, w)| std::iter::repeat_n(f as u32, (w[1] - w[0]) as usize))
            .collect()
    };
    // At π every face counts, even an exactly opposite one whose dot rounds below −1.
    let cos_crease = if crease == std::f64::consts::PI {
        f64::NEG_INFINITY
    } else {
        crease.cos()
    };
    let mut normals = vec![[f64::NAN; 3]; soup.indices.len()];
    // Per corner at the current vertex: its face's unit normal (zero if degenerate) and
    // that normal times the corner's weight (zero if degenerate).
    let mut fan: Vec<([f64; 3], [f64; 3])> = Vec::new();
    let mut tree = CapTree::default();
    for v in 0..soup.n_vertices() {
        let cs = &around[start[v] as usize..start[v + 1] as usize];
        fan.clear();
        fan.extend(cs.iter().map(|&c| {
            let f = if triangles {
                c as usize / 3
            } else {
                face_of[c as usize] as usize
            };
            let (n, area) = faces[f];
            let w = match weighting {
                _ if area == 0.0 => 0.0,
                NormalWeighting::Uniform => 1.0,
                NormalWeighting::Area => area,
                NormalWeighting::Angle => {
                    let first = soup.offsets[f];
                    corner_angle(p, soup.polygon(f), (c - first) as usize, n)
                }
            };
            (n, [w * n[0], w * n[1], w * n[2]])
        }));
        // A high-valence vertex (a cone's apex, a fan-triangulated disc) would cost
        // `deg²`: sum over a tree of its normals instead (the same faces counted, summed in
        // another order, so equal up to rounding).
        if fan.len() > CapTree::MIN_FAN {
            tree.build(&fan);
        }
        for (i, &c) in cs.iter().enumerate() {
            let own = fan[i].0;
            // A degenerate face (zero normal) takes every face at the vertex; the corner's
            // own face always counts (dot(N, N) may round below 1).
            let smooth = own == [0.0; 3];
            let s = if fan.len() > CapTree::MIN_FAN {
                let mut s = tree.cap_sum(
                    &fan,
                    own,
                    if smooth {
                        f64::NEG_INFINITY
                    } else {
                        cos_crease
                    },
                );
                if !smooth && dot(own, own) < cos_crease {
                    s = add(s, fan[i].1);
                }
                s
            } else {
                let mut s = [0.0; 3];
                for (j, (n, wn)) in fan.iter().enumerate() {
                    if j == i || smooth || dot(own, *n) >= cos_crease {
                        s = add(s, *wn);
                    }
                }
                s
            };
            let len = norm(s);
            if len > 0.0 && len.is_finite() {
                normals[c as usize] = [s[0] / len, s[1] / len, s[2] / len];
            }
        }
    }
    let undefined = (0..normals.len())
        .filter(|&c| normals[c][0].is_nan())
        .collect();
    Ok(CornerNormals { normals, undefined })
}

/// The corners at each vertex (CSR: vertex `v`'s are `around[start[v]..start[v + 1]]`, in
/// corner order).
fn corners_by_vertex(soup: &PolygonSoup) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; soup.n_vertices() + 1];
    for &v in &soup.indices {
        start[v as usize + 1] += 1;
    }
    for v in 0..soup.n_vertices() {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut around = vec![0u32; soup.indices.len()];
    for (c, &v) in soup.indices.iter().enumerate() {
        around[fill[v as usize] as usize] = c as u32;
        fill[v as usize] += 1;
    }
    (start, around)
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// A k-d tree over the unit normals of one vertex's fan, each node holding the bounding box
/// of its normals and the sum of their weighted normals, for the sums over a spherical cap
/// `{n : c · n ≥ cos}` in about `O(log deg)` nodes instead of `deg` terms. A node whose box
/// lies inside the cap adds its sum; one outside is skipped; the others are opened. The box
/// bounds are computed with the same operations as `dot(c, n)` (products then sums, in the
/// same order; rounding is monotone), so a box is inside (outside) only if every normal's
/// own test says so: the faces counted are exactly those of the direct loop.
#[derive(Default)]
struct CapTree {
    /// Fan entries, permuted so that every node's are contiguous.
    order: Vec<u32>,
    nodes: Vec<CapNode>,
    /// The nodes still to visit in [`cap_sum`](Self::cap_sum), kept between calls.
    stack: Vec<u32>,
}

struct CapNode {
    /// `order[lo..hi]` are this node's entries.
    lo: u32,
    hi: u32,
    min: [f64; 3],
    max: [f64; 3],
    /// Σ of the entries' weighted normals.
    sum: [f64; 3],
    /// Index of the first child (the second follows its subtree); 0 for a leaf.
    left: u32,
    right: u32,
}

impl CapTree {
    /// Fans up to this size are summed directly (they are most vertices of most meshes,
    /// and their sums are then bit-identical to libigl's).
    const MIN_FAN: usize = 48;
    const LEAF: usize = 8;

    fn build(&mut self, fan: &[([f64; 3], [f64; 3])]) {
        self.order.clear();
        self.order.extend(0..fan.len() as u32);
        self.nodes.clear();
        self.node(fan, 0, fan.len());
    }

    /// Builds the node over `order[lo..hi]` and its subtree; returns its index.
    fn node(&mut self, fan: &[([f64; 3], [f64; 3])], lo: usize, hi: usize) -> u32 {
        let (mut min, mut max, mut sum) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3], [0.0; 3]);
        for &j in &self.order[lo..hi] {
            let (n, wn) = fan[j as usize];
            for k in 0..3 {
                min[k] = min[k].min(n[k]);
                max[k] = max[k].max(n[k]);
            }
            sum = add(sum, wn);
        }
        let id = self.nodes.len() as u32;
        self.nodes.push(CapNode {
            lo: lo as u32,
            hi: hi as u32,
            min,
            max,
            sum,
            left: 0,
            right: 0,
        });
        if hi - lo > Self::LEAF {
            let axis = (0..3)
                .max_by(|&a, &b| (max[a] - min[a]).total_cmp(&(max[b] - min[b])))
                .unwrap_or(0);
            let mid = lo + (hi - lo) / 2;
            self.order[lo..hi].select_nth_unstable_by(mid - lo, |&a, &b| {
                fan[a as usize].0[axis].total_cmp(&fan[b as usize].0[axis])
            });
            let left = self.node(fan, lo, mid);
            let right = self.node(fan, mid, hi);
            let node = &mut self.nodes[id as usize];
            (node.left, node.right) = (left, right);
        }
        id
    }

    /// `Σ wn` over the fan entries with `dot(c, n) ≥ cos`.
    fn cap_sum(&mut self, fan: &[([f64; 3], [f64; 3])], c: [f64; 3], cos: f64) -> [f64; 3] {
        let mut s = [0.0; 3];
        self.stack.clear();
        self.stack.push(0);
        while let Some(id) = self.stack.pop() {
            let node = &self.nodes[id as usize];
            let (mut lo, mut hi) = (0.0, 0.0);
            for (k, ck) in c.iter().enumerate() {
                let (a, b) = (ck * node.min[k], ck * node.max[k]);
                lo += a.min(b);
                hi += a.max(b);
            }
            if hi < cos {
                continue;
            }
            if lo >= cos {
                s = add(s, node.sum);
            } else if node.left == 0 {
                for &j in &self.order[node.lo as usize..node.hi as usize] {
                    let (n, wn) = fan[j as usize];
                    if dot(c, n) >= cos {
                        s = add(s, wn);
                    }
                }
            } else {
                let (l, r) = (node.left, node.right);
                self.stack.push(r);
                self.stack.push(l);
            }
        }
        s
    }
}
