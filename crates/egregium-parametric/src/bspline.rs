//! Tensor-product B-spline and NURBS surfaces of any degrees (up to [`MAX_SPLINE_DEGREE`]),
//! beyond the seed's bicubic patches.
//!
//! `S(u, v) = Σ_ij N_{i,p}(u) N_{j,q}(v) w_ij P_ij / Σ_ij N_{i,p}(u) N_{j,q}(v) w_ij` with
//! the B-spline basis of the knot vectors (Cox–de Boor; Piegl & Tiller, *The NURBS Book*,
//! A2.1 `FindSpan` and A2.3 `DersBasisFuns`) and, when weights are given, the rational
//! derivatives by the quotient rule (A4.4). Without weights the surface is polynomial.
//!
//! Conventions: control points row-major, `P[i][j] = control[i·n_v + j]`, `i` along `u`;
//! knot vectors of `n + p + 1` non-decreasing values (clamped or not); the domain is
//! `[t_p, t_n]` in each direction and `(u, v)` is clamped to it. At an interior knot the span
//! to its right is used (derivatives there are one-sided when the knot's multiplicity
//! lowers the continuity); at the domain's end the last non-empty span. This is the
//! convention of geomdl, against which the values are tested to 1e-12.

use crate::error::Error;
use crate::surface::{Domain, Surface, SurfaceDerivatives};
use crate::vec::finite;

/// The highest degree of a [`BSplineSurface`] in each direction (32).
pub const MAX_SPLINE_DEGREE: usize = 32;

/// One direction's basis: degree and knots.
#[derive(Clone, Debug, PartialEq)]
struct Basis {
    p: usize,
    knots: Vec<f64>,
    n: usize,
}

impl Basis {
    fn new(dir: &str, p: usize, knots: Vec<f64>, n: usize) -> Result<Self, Error> {
        let bad = |reason: String| Error::InvalidControl {
            object: "B-spline surface",
            reason: format!("{dir}: {reason}"),
        };
        if !(1..=MAX_SPLINE_DEGREE).contains(&p) {
            return Err(bad(format!(
                "degree {p}; must be in 1..={MAX_SPLINE_DEGREE}"
            )));
        }
        if n < p + 1 {
            return Err(bad(format!(
                "{n} control points for degree {p}; at least {} needed",
                p + 1
            )));
        }
        if knots.len() != n + p + 1 {
            return Err(bad(format!(
                "{} knots; n + p + 1 = {} needed",
                knots.len(),
                n + p + 1
            )));
        }
        if let Some(k) = knots.iter().position(|t| !t.is_finite()) {
            return Err(bad(format!("knot {k} is not finite")));
        }
        if let Some(k) = knots.windows(2).position(|w| w[1] < w[0]) {
            return Err(bad(format!("knot {} decreases", k + 1)));
        }
        if knots[p] >= knots[n] {
            return Err(bad(format!(
                "empty domain [t_{p}, t_{n}] = [{}, {}]",
                knots[p], knots[n]
            )));
        }
        Ok(Self { p, knots, n })
    }

    fn domain(&self) -> [f64; 2] {
        [self.knots[self.p], self.knots[self.n]]
    }

    /// The span `s` with `t_s ≤ t < t_{s+1}`, `p ≤ s ≤ n − 1` (A2.1; the end of the domain
    /// goes to the last non-empty span).
    fn span(&self, t: f64) -> usize {
        let (p, n, k) = (self.p, self.n, &self.knots);
        if t >= k[n] {
            let mut s = n - 1;
            while s > p && k[s] >= k[n] {
                s -= 1;
            }
            return s;
        }
        if t <= k[p] {
            let mut s = p;
            while s + 1 < n && k[s + 1] <= t {
                s += 1;
            }
            return s;
        }
        // Binary search for the largest s in [p, n − 1] with k[s] ≤ t.
        let (mut lo, mut hi) = (p, n);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if k[mid] <= t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// The non-zero basis functions `N_{s−p+r, p}(t)`, `r = 0..=p`, and their derivatives up
    /// to order `d` (≤ 2) into `out[k][r]` (A2.3); returns the span `s`.
    fn ders(&self, t: f64, d: usize, out: &mut [[f64; MAX_SPLINE_DEGREE + 1]; 3]) -> usize {
        let p = self.p;
        let s = self.span(t);
        let k = &self.knots;
        let mut ndu = [[0.0f64; MAX_SPLINE_DEGREE + 1]; MAX_SPLINE_DEGREE + 1];
        let mut left = [0.0f64; MAX_SPLINE_DEGREE + 1];
        let mut right = [0.0f64; MAX_SPLINE_DEGREE + 1];
        ndu[0][0] = 1.0;
        for j in 1..=p {
            left[j] = t - k[s + 1 - j];
            right[j] = k[s + j] - t;
            let mut saved = 0.0;
            for r in 0..j {
                ndu[j][r] = right[r + 1] + left[j - r];
                let temp = ndu[r][j - 1] / ndu[j][r];
                ndu[r][j] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            ndu[j][j] = saved;
        }
        for j in 0..=p {
            out[0][j] = ndu[j][p];
        }
        let d = d.min(p);
        let mut a = [[0.0f64; MAX_SPLINE_DEGREE + 1]; 2];
        for r in 0..=p {
            let (mut s1, mut s2) = (0usize, 1usize);
            a[0][0] = 1.0;
            for kk in 1..=d {
                let mut dd = 0.0;
                let rk = r as isize - kk as isize;
                let pk = p - kk;
                if r >= kk {
                    a[s2][0] = a[s1][0] / ndu[pk + 1][rk as usize];
                    dd = a[s2][0] * ndu[rk as usize][pk];
                }
                let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
                let j2 = if r as isize - 1 <= pk as isize {
                    kk - 1
                } else {
                    p - r
                };
                for j in j1..=j2 {
                    let idx = (rk + j as isize) as usize;
                    a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                    dd += a[s2][j] * ndu[idx][pk];
                }
                if r <= pk {
                    a[s2][kk] = -a[s1][kk - 1] / ndu[pk + 1][r];
                    dd += a[s2][kk] * ndu[r][pk];
                }
                out[kk][r] = dd;
                std::mem::swap(&mut s1, &mut s2);
            }
        }
        let mut f = p as f64;
        for (kk, row) in out.iter_mut().enumerate().take(d + 1).skip(1) {
            for x in &mut row[..=p] {
                *x *= f;
            }
            f *= (p - kk) as f64;
        }
        for row in out.iter_mut().skip(d + 1) {
            row[..=p].fill(0.0);
        }
        s
    }
}

/// A tensor-product B-spline surface, rational (NURBS) when it has weights.
#[derive(Clone, Debug, PartialEq)]
pub struct BSplineSurface {
    bu: Basis,
    bv: Basis,
    control: Vec<[f64; 3]>,
    weights: Option<Vec<f64>>,
}

impl BSplineSurface {
    /// The polynomial B-spline surface of degrees `(p, q)` with `n_u × n_v` control points
    /// (row-major) and the knot vectors `knots_u` (`n_u + p + 1` values) and `knots_v`.
    ///
    /// # Errors
    /// [`Error::InvalidControl`] naming the problem: a degree of 0 or above
    /// [`MAX_SPLINE_DEGREE`], too few control points, a wrong count of points or knots,
    /// decreasing or non-finite knots, an empty domain, a non-finite coordinate.
    pub fn new(
        degree: [usize; 2],
        n: [usize; 2],
        knots_u: Vec<f64>,
        knots_v: Vec<f64>,
        control: Vec<[f64; 3]>,
    ) -> Result<Self, Error> {
        let bu = Basis::new("u", degree[0], knots_u, n[0])?;
        let bv = Basis::new("v", degree[1], knots_v, n[1])?;
        if control.len() != n[0] * n[1] {
            return Err(Error::InvalidControl {
                object: "B-spline surface",
                reason: format!(
                    "{} control points; {} × {} needed",
                    control.len(),
                    n[0],
                    n[1]
                ),
            });
        }
        if let Some(k) = control.iter().position(|p| !finite(*p)) {
            return Err(Error::InvalidControl {
                object: "B-spline surface",
                reason: format!("control point {k} has a non-finite coordinate"),
            });
        }
        Ok(Self {
            bu,
            bv,
            control,
            weights: None,
        })
    }

    /// The NURBS surface: [`new`](Self::new) with one weight per control point.
    ///
    /// # Errors
    /// As [`new`](Self::new), and [`Error::InvalidControl`] for a wrong number of weights or
    /// a weight that is not finite and > 0.
    pub fn rational(
        degree: [usize; 2],
        n: [usize; 2],
        knots_u: Vec<f64>,
        knots_v: Vec<f64>,
        control: Vec<[f64; 3]>,
        weights: Vec<f64>,
    ) -> Result<Self, Error> {
        let mut s = Self::new(degree, n, knots_u, knots_v, control)?;
        if weights.len() != s.control.len() {
            return Err(Error::InvalidControl {
                object: "NURBS surface",
                reason: format!(
                    "{} weights for {} control points",
                    weights.len(),
                    s.control.len()
                ),
            });
        }
        if let Some(k) = weights.iter().position(|w| !(w.is_finite() && *w > 0.0)) {
            return Err(Error::InvalidControl {
                object: "NURBS surface",
                reason: format!("weight {k} = {} must be finite and > 0", weights[k]),
            });
        }
        s.weights = Some(weights);
        Ok(s)
    }

    /// The uniform bicubic B-spline patch of Smith's eq. 4.7 over one knot span as a
    /// general B-spline: the 4×4 net with the knots `−3, −2, …, 4` in both directions, so
    /// the domain is `[0, 1]²`.
    pub fn from_uniform_bicubic(control: &[[[f64; 3]; 4]; 4]) -> Result<Self, Error> {
        let knots: Vec<f64> = (-3..=4).map(f64::from).collect();
        Self::new(
            [3, 3],
            [4, 4],
            knots.clone(),
            knots,
            control.iter().flatten().copied().collect(),
        )
    }

    /// The degrees `(p, q)`.
    pub fn degree(&self) -> [usize; 2] {
        [self.bu.p, self.bv.p]
    }

    /// Whether the surface has weights (is a NURBS).
    pub fn is_rational(&self) -> bool {
        self.weights.is_some()
    }

    /// Homogeneous partial derivatives `A_{kl}` (weighted points and weights) for `k + l ≤ 2`
    /// at `(u, v)`, in the order `00, 10, 01, 20, 11, 02`.
    // The loop indices address the same column of several basis arrays at once.
    #[allow(clippy::needless_range_loop)]
    fn homogeneous(&self, u: f64, v: f64) -> [[f64; 4]; 6] {
        let mut nu = [[0.0; MAX_SPLINE_DEGREE + 1]; 3];
        let mut nv = [[0.0; MAX_SPLINE_DEGREE + 1]; 3];
        let su = self.bu.ders(u, 2, &mut nu);
        let sv = self.bv.ders(v, 2, &mut nv);
        let (p, q, ncol) = (self.bu.p, self.bv.p, self.bv.n);
        let orders = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)];
        let mut out = [[0.0; 4]; 6];
        for a in 0..=p {
            let i = su - p + a;
            // Row sums Σ_b N_b^(l)(v) w P for l = 0, 1, 2.
            let mut row = [[0.0; 4]; 3];
            for b in 0..=q {
                let k = i * ncol + sv - q + b;
                let w = self.weights.as_ref().map_or(1.0, |w| w[k]);
                let c = self.control[k];
                let h = [c[0] * w, c[1] * w, c[2] * w, w];
                for (l, r) in row.iter_mut().enumerate() {
                    for c in 0..4 {
                        r[c] += nv[l][b] * h[c];
                    }
                }
            }
            for (o, &(kk, l)) in out.iter_mut().zip(&orders) {
                for c in 0..4 {
                    o[c] += nu[kk][a] * row[l][c];
                }
            }
        }
        out
    }

    /// Evaluates points and first derivatives on the tensor grid `us × vs` (polynomial
    /// surfaces; a NURBS is evaluated point by point): `points[i·|vs| + j] = S(us[i], vs[j])`,
    /// likewise `du`, `dv`. The buffers are resized to `|us|·|vs|`. The basis is computed
    /// once per grid line and the control net contracted in two passes (along `u` once per
    /// row, then along `v` per point), so a bicubic grid costs 36 multiply-adds per point.
    #[allow(clippy::needless_range_loop)] // indices address several basis arrays at once
    pub fn evaluate_grid(&self, us: &[f64], vs: &[f64], out: &mut GridDerivatives) {
        let total = us.len() * vs.len();
        out.points.resize(total, [0.0; 3]);
        out.du.resize(total, [0.0; 3]);
        out.dv.resize(total, [0.0; 3]);
        if self.weights.is_some() {
            for (i, &u) in us.iter().enumerate() {
                for (j, &v) in vs.iter().enumerate() {
                    let d = self.derivatives(u, v);
                    let k = i * vs.len() + j;
                    (out.points[k], out.du[k], out.dv[k]) = (d.point, d.du, d.dv);
                }
            }
            return;
        }
        let (p, q, ncol) = (self.bu.p, self.bv.p, self.bv.n);
        // The v basis of every column of the grid: span and (N, N′).
        let mut basis = [[0.0; MAX_SPLINE_DEGREE + 1]; 3];
        let vb: Vec<(
            usize,
            [f64; MAX_SPLINE_DEGREE + 1],
            [f64; MAX_SPLINE_DEGREE + 1],
        )> = vs
            .iter()
            .map(|&v| {
                let s = self.bv.ders(v, 1, &mut basis);
                (s - q, basis[0], basis[1])
            })
            .collect();
        // Per row: the control net contracted along u, value and derivative, per column.
        let mut q0 = vec![[0.0; 3]; ncol];
        let mut q1 = vec![[0.0; 3]; ncol];
        for (i, &u) in us.iter().enumerate() {
            let su = self.bu.ders(u, 1, &mut basis) - p;
            q0.fill([0.0; 3]);
            q1.fill([0.0; 3]);
            for a in 0..=p {
                let (n0, n1) = (basis[0][a], basis[1][a]);
                let row = &self.control[(su + a) * ncol..(su + a + 1) * ncol];
                for ((x0, x1), c) in q0.iter_mut().zip(q1.iter_mut()).zip(row) {
                    for k in 0..3 {
                        x0[k] += n0 * c[k];
                        x1[k] += n1 * c[k];
                    }
                }
            }
            let base = i * vs.len();
            let pts = &mut out.points[base..base + vs.len()];
            let dus = &mut out.du[base..base + vs.len()];
            let dvs = &mut out.dv[base..base + vs.len()];
            for (((pt, du), dv), (sv, m0, m1)) in pts.iter_mut().zip(dus).zip(dvs).zip(&vb) {
                let (mut a, mut b, mut c) = ([0.0; 3], [0.0; 3], [0.0; 3]);
                for r in 0..=q {
                    let (x0, x1) = (q0[sv + r], q1[sv + r]);
                    for k in 0..3 {
                        a[k] += m0[r] * x0[k];
                        b[k] += m0[r] * x1[k];
                        c[k] += m1[r] * x0[k];
                    }
                }
                (*pt, *du, *dv) = (a, b, c);
            }
        }
    }
}

/// Output buffers of [`BSplineSurface::evaluate_grid`] (reused across calls).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GridDerivatives {
    /// `S` at each grid point, row-major (`u` outer).
    pub points: Vec<[f64; 3]>,
    /// `∂S/∂u`.
    pub du: Vec<[f64; 3]>,
    /// `∂S/∂v`.
    pub dv: Vec<[f64; 3]>,
}

impl Surface for BSplineSurface {
    fn domain(&self) -> Domain {
        Domain::rect(self.bu.domain(), self.bv.domain())
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let [u0, u1] = self.bu.domain();
        let [v0, v1] = self.bv.domain();
        let a = self.homogeneous(u.clamp(u0, u1), v.clamp(v0, v1));
        // The quotient rule (A4.4) for k + l ≤ 2: S = A/w and
        // S_kl = (A_kl − Σ_{(i,j) ≠ (0,0)} C(k,i) C(l,j) w_ij S_{k−i,l−j}) / w.
        let w = |o: usize| a[o][3];
        let p = |o: usize| [a[o][0], a[o][1], a[o][2]];
        let w0 = w(0);
        let div = |x: [f64; 3]| [x[0] / w0, x[1] / w0, x[2] / w0];
        let lin =
            |x: [f64; 3], s: f64, y: [f64; 3]| [x[0] - s * y[0], x[1] - s * y[1], x[2] - s * y[2]];
        let s00 = div(p(0));
        let s10 = div(lin(p(1), w(1), s00));
        let s01 = div(lin(p(2), w(2), s00));
        let s20 = div(lin(lin(p(3), 2.0 * w(1), s10), w(3), s00));
        let s02 = div(lin(lin(p(5), 2.0 * w(2), s01), w(5), s00));
        let s11 = div(lin(lin(lin(p(4), w(1), s01), w(2), s10), w(4), s00));
        SurfaceDerivatives {
            point: s00,
            du: s10,
            dv: s01,
            duu: s20,
            duv: s11,
            dvv: s02,
        }
    }
}
