//! Local polynomial height-field fits ("jets", Cazals and Pouget, "Estimating differential
//! quantities using polynomial fitting of osculating jets", 2005) at the vertices where
//! Max's normals are one-sided: the boundary vertices.
//!
//! # The fit
//!
//! In the tangent frame `(u, v, n)` of the vertex's Max normal `n` (tilted by O(h) at a
//! boundary, close enough for the surface to be a height field over the tangent plane),
//! the neighbours' offsets `q = p − x` give points `(x, y, z) = (q·u, q·v, q·n)`, and
//! `z = f(x, y)` is fitted in least squares by a polynomial without constant term (the jet
//! interpolates the vertex itself), uniform weights:
//!
//! - degree 3 (9 coefficients) when there are at least [`MIN_POINTS_CUBIC`] points and the
//!   fit is well conditioned: gradient error O(h³), second derivatives O(h²);
//! - else degree 2 (5 coefficients, at least [`MIN_POINTS_QUADRATIC`] points): gradient
//!   O(h²), second derivatives O(h);
//! - else no jet: the caller keeps Max's normal.
//!
//! Coordinates are divided by the neighbourhood's radius first, so every column of the
//! design matrix is O(1) and the conditioning test is invariant under scaling. One
//! Householder QR of the cubic design matrix serves both degrees: the leading 5 × 5 block
//! of its `R` (and of `Qᵀz`) is the QR of the quadratic fit, whose columns come first. A
//! degree is *well conditioned* when `min |R_ii| ≥ RCOND · max |R_ii|` over its columns (a
//! cheap lower bound of the condition number; [`RCOND`]), which rejects the neighbourhoods
//! that are collinear or lie on a curve a cubic can interpolate.
//!
//! # The neighbourhood
//!
//! Rings of the half-edge mesh (so the fit never mixes the two sheets of a split
//! non-manifold vertex or two nearby components): the 1-ring and 2-ring, and the 3-ring when
//! those hold fewer than [`TARGET_POINTS`] points (a boundary 2-ring is half a disc).
//! Gathering stops at [`MAX_POINTS`] points and scans at most [`MAX_POINTS`] halfedges per
//! ring vertex, so a neighbourhood costs O(`MAX_POINTS`²), never O(valence²): the cost is
//! linear in the number of boundary vertices. A vertex of more than [`MAX_POINTS`] edges
//! gets no jet (it keeps Max's normal, which sees its whole fan, where the first
//! [`MAX_POINTS`] neighbours would see an arc of it), and is not expanded when it is a ring
//! vertex (its first neighbours could lie anywhere on its fan): the rim of a huge open fan
//! fits its rim neighbours and the apex, or falls back to Max's normal when they are too
//! few.

use egregium_core::SurfaceMesh;
use egregium_core::VertexId;
use egregium_core::vec3::{dot, norm, sub};

/// Fewest points for the cubic fit: 1.5 × its 9 unknowns, so that a single bad point cannot
/// make the system interpolating.
pub(super) const MIN_POINTS_CUBIC: usize = 14;
/// Fewest points for the quadratic fit: 1.5 × its 5 unknowns, rounded up.
pub(super) const MIN_POINTS_QUADRATIC: usize = 8;
/// Gather the 3-ring when the 1- and 2-rings hold fewer points than this (2 × the cubic's
/// unknowns: a regular boundary vertex has 8–10 points in its 2-ring).
pub(super) const TARGET_POINTS: usize = 40;
/// Cap on the neighbourhood (and on the halfedges scanned per ring vertex).
pub(super) const MAX_POINTS: usize = 64;
/// Lower bound on `min |R_ii| / max |R_ii|` of the scaled least-squares system. Without
/// column pivoting that ratio only bounds the condition number from below, so this rejects
/// the clearly ill-conditioned fits (a ratio under 1e-3), not every one.
pub(super) const RCOND: f64 = 1e-3;
/// Largest gradient accepted: a jet normal more than about 80° from Max's normal means the
/// neighbourhood is not a height field over the frame.
const MAX_SLOPE: f64 = 6.0;

/// Coefficients of the cubic's columns, in the order `x, y, x², xy, y², x³, x²y, xy², y³`.
const N_CUBIC: usize = 9;
/// The quadratic's columns are the first five.
const N_QUADRATIC: usize = 5;

/// A fitted height field `z = f(x, y)` over the frame `(u, v, n)` at a vertex.
#[derive(Clone, Copy, Debug)]
pub(super) struct Jet {
    /// Fitted polynomial degree (2 or 3).
    pub degree: u8,
    /// The frame: tangent `u`, `v` and the normal `n` it was fitted over.
    frame: [[f64; 3]; 3],
    /// `(f_x, f_y)` at the vertex.
    grad: [f64; 2],
    /// `(f_xx, f_xy, f_yy)` at the vertex.
    hess: [f64; 3],
}

impl Jet {
    /// The unit normal of the fitted surface at the vertex, on the side of the frame's `n`.
    pub fn normal(&self) -> [f64; 3] {
        let [u, v, n] = self.frame;
        let [a, b] = self.grad;
        let m = [
            n[0] - a * u[0] - b * v[0],
            n[1] - a * u[1] - b * v[1],
            n[2] - a * u[2] - b * v[2],
        ];
        let l = norm(m);
        [m[0] / l, m[1] / l, m[2] / l]
    }

    /// The second fundamental form `(II(e1,e1), II(e1,e2), II(e2,e2))` of the fitted surface
    /// at the vertex in the orthonormal tangent basis `(e1, e2)` of [`normal`](Self::normal),
    /// with the module's sign (positive on a sphere with outward normals).
    ///
    /// With `r_x = (1, 0, f_x)`, `r_y = (0, 1, f_y)`, first fundamental form `G` and
    /// `II = −Hess f / w` (`w = √(1 + f_x² + f_y²)`), a tangent vector `e` has parameter
    /// coordinates `G⁻¹ Jᵀ e` (`J = [r_x r_y]`), so the form in the basis is `Cᵀ II C`
    /// with `C = G⁻¹ Jᵀ [e1 e2]`.
    pub fn second_form(&self, e1: [f64; 3], e2: [f64; 3]) -> [f64; 3] {
        let [u, v, n] = self.frame;
        let [a, b] = self.grad;
        let w2 = 1.0 + a * a + b * b;
        let w = w2.sqrt();
        // Jᵀ e for a tangent e given in world coordinates: (e·r_x, e·r_y) in the frame.
        let jt = |e: [f64; 3]| {
            let (x, y, z) = (dot(e, u), dot(e, v), dot(e, n));
            (x + a * z, y + b * z)
        };
        // G⁻¹ = [[1 + b², −ab], [−ab, 1 + a²]] / w².
        let ginv = |(p, q): (f64, f64)| {
            (
                ((1.0 + b * b) * p - a * b * q) / w2,
                (-a * b * p + (1.0 + a * a) * q) / w2,
            )
        };
        let c1 = ginv(jt(e1));
        let c2 = ginv(jt(e2));
        let [fxx, fxy, fyy] = self.hess;
        let form = |s: (f64, f64), t: (f64, f64)| {
            -(fxx * s.0 * t.0 + fxy * (s.0 * t.1 + s.1 * t.0) + fyy * s.1 * t.1) / w
        };
        [form(c1, c1), form(c1, c2), form(c2, c2)]
    }
}

/// The column-major least-squares system: the cubic's columns, then the right-hand side.
type Design = [[f64; MAX_POINTS]; N_CUBIC + 1];

/// Reusable buffers for [`Fitter::fit`] (no per-fit allocation or zeroing: every entry read
/// is written first): the visited marks, the gathered neighbours, their frame coordinates
/// and the least-squares system.
pub(super) struct Fitter {
    /// `mark[w] == stamp` when `w` is in the current neighbourhood.
    mark: Vec<u32>,
    stamp: u32,
    ring: Vec<u32>,
    pts: Vec<[f64; 3]>,
    design: Box<Design>,
}

impl Fitter {
    /// Buffers for a mesh of `n` vertices.
    pub fn new(n: usize) -> Self {
        Self {
            mark: vec![0; n],
            stamp: 0,
            ring: Vec::with_capacity(MAX_POINTS + 1),
            pts: Vec::with_capacity(MAX_POINTS),
            design: Box::new([[0.0; MAX_POINTS]; N_CUBIC + 1]),
        }
    }

    /// The jet of vertex `v` over the frame `(u, v, n)` of its normal `n`, `None` when no
    /// degree is possible or well conditioned, or `v` has more than [`MAX_POINTS`] edges
    /// (see the module documentation).
    pub fn fit(
        &mut self,
        mesh: &SurfaceMesh,
        positions: &[[f64; 3]],
        v: VertexId,
        frame: [[f64; 3]; 3],
    ) -> Option<Jet> {
        // A fan too large for the neighbourhood keeps Max's normal, which sees all of it.
        if mesh.outgoing_halfedges(v).nth(MAX_POINTS).is_some() {
            return None;
        }
        self.gather(mesh, v);
        let x0 = positions[v.idx()];
        let [u, t, n] = frame;
        let m = self.ring.len() - 1;
        self.pts.clear();
        let mut r2 = 0.0f64;
        for &w in &self.ring[1..] {
            let q = sub(positions[w as usize], x0);
            let p = [dot(q, u), dot(q, t), dot(q, n)];
            // Squares, not `hypot` (a libm call per point): they overflow only for
            // coordinates beyond 1e150.
            r2 = r2.max(p[0] * p[0] + p[1] * p[1]);
            self.pts.push(p);
        }
        let radius = r2.sqrt();
        if !(radius > 0.0 && radius.is_finite()) {
            return None;
        }
        let cols = if m >= MIN_POINTS_CUBIC {
            N_CUBIC
        } else if m >= MIN_POINTS_QUADRATIC {
            N_QUADRATIC
        } else {
            return None;
        };
        let (c, degree) = solve_scaled(&self.pts, radius, cols, &mut self.design)?;
        let grad = [c[0], c[1]];
        // Written so that a NaN fails too (`f64::max` would drop it).
        if !(c.iter().all(|x| x.is_finite())
            && grad[0].abs() <= MAX_SLOPE
            && grad[1].abs() <= MAX_SLOPE)
        {
            return None;
        }
        // f(x, y) = s · g(x/s, y/s): first derivatives unchanged, second ones divided by s.
        let hess = [2.0 * c[2] / radius, c[3] / radius, 2.0 * c[4] / radius];
        Some(Jet {
            degree,
            frame,
            grad,
            hess,
        })
    }

    /// Fills `ring` with `v` followed by its 1-, 2- (and maybe 3-) ring vertices.
    fn gather(&mut self, mesh: &SurfaceMesh, v: VertexId) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.mark.fill(0);
            self.stamp = 1;
        }
        self.ring.clear();
        self.ring.push(v.0);
        self.mark[v.idx()] = self.stamp;
        let mut start = 0;
        for depth in 1..=3 {
            if depth == 3 && self.ring.len() > TARGET_POINTS {
                break;
            }
            let end = self.ring.len();
            for i in start..end {
                let c = VertexId(self.ring[i]);
                // A ring vertex of huge valence is fitted but not expanded: the first
                // MAX_POINTS of its neighbours could be anywhere on its fan.
                if i > 0 && mesh.outgoing_halfedges(c).nth(MAX_POINTS).is_some() {
                    continue;
                }
                for h in mesh.outgoing_halfedges(c).take(MAX_POINTS) {
                    if self.ring.len() > MAX_POINTS {
                        return;
                    }
                    let w = mesh.head(h);
                    if self.mark[w.idx()] != self.stamp {
                        self.mark[w.idx()] = self.stamp;
                        self.ring.push(w.0);
                    }
                }
            }
            start = end;
        }
    }
}

/// Least squares of `z` on the first `cols` monomials of `(x, y) / s` for the points, by
/// Householder QR; returns the coefficients (of the scaled variables, padded with zeros)
/// and the degree, the cubic falling back to the quadratic when ill conditioned.
fn solve_scaled(
    pts: &[[f64; 3]],
    s: f64,
    cols: usize,
    a: &mut Design,
) -> Option<([f64; N_CUBIC], u8)> {
    let m = pts.len();
    for (i, p) in pts.iter().enumerate() {
        let (x, y) = (p[0] / s, p[1] / s);
        let row = [
            x,
            y,
            x * x,
            x * y,
            y * y,
            x * x * x,
            x * x * y,
            x * y * y,
            y * y * y,
        ];
        for (j, r) in row.iter().take(cols).enumerate() {
            a[j][i] = *r;
        }
        a[N_CUBIC][i] = p[2] / s;
    }
    let mut diag = [0.0f64; N_CUBIC];
    for j in 0..cols {
        let (head, tail) = a.split_at_mut(j + 1);
        let col = &mut head[j][..m];
        let nrm = col[j..].iter().map(|x| x * x).sum::<f64>().sqrt();
        if nrm == 0.0 {
            diag[j] = 0.0;
            continue;
        }
        let alpha = if col[j] > 0.0 { -nrm } else { nrm };
        col[j] -= alpha;
        let vv: f64 = col[j..].iter().map(|x| x * x).sum();
        for k in (j + 1..cols).chain(std::iter::once(N_CUBIC)) {
            let other = &mut tail[k - j - 1][..m];
            let f = 2.0
                * col[j..]
                    .iter()
                    .zip(&other[j..])
                    .map(|(p, q)| p * q)
                    .sum::<f64>()
                / vv;
            for (o, p) in other[j..].iter_mut().zip(&col[j..]) {
                *o -= f * p;
            }
        }
        diag[j] = alpha;
    }
    let conditioned = |k: usize| {
        let big = diag[..k].iter().fold(0.0f64, |b, d| b.max(d.abs()));
        let small = diag[..k].iter().fold(f64::INFINITY, |b, d| b.min(d.abs()));
        big > 0.0 && small >= RCOND * big
    };
    let k = if cols == N_CUBIC && conditioned(N_CUBIC) {
        N_CUBIC
    } else if conditioned(N_QUADRATIC) {
        N_QUADRATIC
    } else {
        return None;
    };
    // Back substitution on the leading k × k block (R's off-diagonal entries are above the
    // diagonal of the reflected columns).
    let mut c = [0.0f64; N_CUBIC];
    for i in (0..k).rev() {
        let mut r = a[N_CUBIC][i];
        for j in i + 1..k {
            r -= a[j][i] * c[j];
        }
        c[i] = r / diag[i];
    }
    Some((c, if k == N_CUBIC { 3 } else { 2 }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of `z = f(x, y)` on two rings of a hexagonal stencil (one-sided when `half`).
    fn stencil(f: impl Fn(f64, f64) -> f64, h: f64, half: bool) -> Vec<[f64; 3]> {
        let mut p = Vec::new();
        for ring in 1..=3 {
            for k in 0..6 * ring {
                let a = k as f64 / (6 * ring) as f64 * std::f64::consts::TAU;
                if half && a.sin() < -1e-9 {
                    continue;
                }
                let r = ring as f64 * h;
                let (x, y) = (r * a.cos(), r * a.sin());
                p.push([x, y, f(x, y)]);
            }
        }
        p
    }

    #[test]
    fn cubics_are_reproduced_exactly() {
        let f = |x: f64, y: f64| {
            0.3 * x - 0.2 * y + 0.5 * x * x - 0.25 * x * y + 0.1 * y * y + 0.05 * x * x * x
                - 0.02 * x * y * y
        };
        for half in [false, true] {
            let p = stencil(f, 0.1, half);
            let s = 0.3;
            let (c, deg) = solve_scaled(
                &p,
                s,
                N_CUBIC,
                &mut Box::new([[0.0; MAX_POINTS]; N_CUBIC + 1]),
            )
            .unwrap();
            assert_eq!(deg, 3);
            // Scaled coefficients: c_j = coef · s^(order − 1).
            let want = [
                0.3,
                -0.2,
                0.5 * s,
                -0.25 * s,
                0.1 * s,
                0.05 * s * s,
                0.0,
                -0.02 * s * s,
                0.0,
            ];
            for (a, b) in c.iter().zip(want) {
                assert!((a - b).abs() < 1e-13, "{c:?}");
            }
        }
    }

    /// A fan of `k` triangles around apex 0 over a half-disc, rim vertices `1..=k + 1`
    /// alternating between radii 1 and 0.7 (so the rim is no circle), on `z = (x² + y²) / 2`.
    fn half_fan(k: u32) -> (SurfaceMesh, Vec<[f64; 3]>) {
        let mut positions = vec![[0.0; 3]];
        for i in 0..=k {
            let a = std::f64::consts::PI * i as f64 / k as f64;
            let r = if i % 2 == 0 { 1.0 } else { 0.7 };
            positions.push([r * a.cos(), r * a.sin(), 0.5 * r * r]);
        }
        let tris: Vec<[u32; 3]> = (1..=k).map(|i| [0, i, i + 1]).collect();
        let soup = egregium_core::PolygonSoup::from_triangles(positions.clone(), &tris);
        (SurfaceMesh::from_soup(&soup).unwrap().0, positions)
    }

    const UP: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

    #[test]
    fn a_fan_beyond_max_points_edges_gets_no_jet() {
        // The apex of k triangles has k + 1 edges (the last one on the boundary).
        let (mesh, p) = half_fan(MAX_POINTS as u32 - 1);
        let mut fitter = Fitter::new(p.len());
        assert!(fitter.fit(&mesh, &p, VertexId(0), UP).is_some());
        let (mesh, p) = half_fan(MAX_POINTS as u32);
        let mut fitter = Fitter::new(p.len());
        assert!(fitter.fit(&mesh, &p, VertexId(0), UP).is_none());
    }

    #[test]
    fn a_huge_fan_in_the_ring_is_not_expanded() {
        // Rim vertex 50 sees the apex (101 edges) in its first ring; expanding the apex would
        // add up to MAX_POINTS rim vertices from anywhere on the half-disc.
        let (mesh, p) = half_fan(100);
        let mut fitter = Fitter::new(p.len());
        fitter.gather(&mesh, VertexId(50));
        let mut ring = fitter.ring.clone();
        ring.sort_unstable();
        assert_eq!(ring, [0, 47, 48, 49, 50, 51, 52, 53]);
    }

    #[test]
    fn collinear_points_are_rejected() {
        let p: Vec<[f64; 3]> = (1..=20).map(|i| [i as f64, 0.0, 0.1 * i as f64]).collect();
        let mut a = Box::new([[0.0; MAX_POINTS]; N_CUBIC + 1]);
        assert!(solve_scaled(&p, 20.0, N_CUBIC, &mut a).is_none());
    }
}
