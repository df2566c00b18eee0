//! Bézier and bicubic patches on the unit square.
//!
//! - [`BicubicPatch`]: Smith's eq. 4.5 exactly as written, `f(u, v) = U M P Mᵀ Vᵀ` with
//!   `U = [u³ u² u 1]`, `V = [v³ v² v 1]`, `P` the 4×4 control points (eq. 4.6, the first
//!   index with `u`) and `M` the Bézier (eq. 4.8) or uniform B-spline (eq. 4.7) matrix; its
//!   derivatives replace `U` or `V` by their derivatives.
//! - [`BezierPatch`]: a tensor-product Bézier patch of any degrees `(m, n)` (up to
//!   [`MAX_BEZIER_DEGREE`]) evaluated in the Bernstein basis with its derivatives, by de
//!   Casteljau's algorithm ([`BezierPatch::de_casteljau`], the same points), and subdivided
//!   at `(u, v)` by de Casteljau.
//!
//! Control points are row-major: `P[i][j]`, `i` along `u`, `j` along `v`. A Bézier patch
//! passes through its four corner control points and lies in the convex hull of its control
//! points (Smith §4.1; both tested). `(u, v)` is clamped to `[0, 1]²`.

use crate::cubic::{CubicBasis, power_rows, row_times};
use crate::error::Error;
use crate::surface::{Domain, Surface, SurfaceDerivatives};
use crate::vec::{axpy, finite};

/// The highest degree a [`BezierPatch`] (and a `.bpt` patch) may have in each direction:
/// 32, far beyond what modelling uses, so that a file cannot ask for `(m+1)(n+1)` beyond
/// 1089 points per patch.
pub const MAX_BEZIER_DEGREE: usize = 32;

/// A bicubic patch in Smith's matrix form `U M P Mᵀ Vᵀ` (eq. 4.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BicubicPatch {
    /// `P[i][j]`, `i` along `u`.
    pub control: [[[f64; 3]; 4]; 4],
    /// The blending matrix `M`.
    pub basis: CubicBasis,
}

impl BicubicPatch {
    /// The patch of a 4×4 control net in the given basis.
    ///
    /// # Errors
    /// [`Error::InvalidControl`] for a non-finite coordinate.
    pub fn new(control: [[[f64; 3]; 4]; 4], basis: CubicBasis) -> Result<Self, Error> {
        if let Some(k) = control.iter().flatten().position(|p| !finite(*p)) {
            return Err(Error::InvalidControl {
                object: "bicubic patch",
                reason: format!(
                    "control point ({}, {}) has a non-finite coordinate",
                    k / 4,
                    k % 4
                ),
            });
        }
        Ok(Self { control, basis })
    }

    /// `A P B` for the 1×4 row `a = U^(k) M` and the 4×1 column `b = M^T V^(l)ᵀ`.
    #[inline]
    fn contract(&self, a: &[f64; 4], b: &[f64; 4]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (ai, row) in a.iter().zip(&self.control) {
            // (row of P) · b
            let mut r = [0.0; 3];
            for (bj, p) in b.iter().zip(row) {
                r = axpy(r, *bj, *p);
            }
            out = axpy(out, *ai, r);
        }
        out
    }
}

impl Surface for BicubicPatch {
    fn domain(&self) -> Domain {
        Domain::unit()
    }
    /// `U^(k) M P Mᵀ V^(l)ᵀ` for the six `(k, l)` with `k + l ≤ 2`.
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let m = self.basis.matrix();
        let (pu, pv) = (power_rows(u.clamp(0.0, 1.0)), power_rows(v.clamp(0.0, 1.0)));
        // U^(k) M (rows) and, as M^T V^(l)ᵀ = (V^(l) M)ᵀ, the same rows for v.
        let a: [[f64; 4]; 3] = std::array::from_fn(|k| row_times(&pu[k], m));
        let b: [[f64; 4]; 3] = std::array::from_fn(|l| row_times(&pv[l], m));
        SurfaceDerivatives::from_orders(|k, l| self.contract(&a[k], &b[l]))
    }
}

/// A tensor-product Bézier patch of degrees `(m, n)` on `[0, 1]²`.
#[derive(Clone, Debug, PartialEq)]
pub struct BezierPatch {
    degree: [usize; 2],
    control: Vec<[f64; 3]>,
}

impl BezierPatch {
    /// The patch of degrees `(m, n)` with `(m + 1)(n + 1)` control points, row-major
    /// (`control[i (n + 1) + j]`, `i` along `u`).
    ///
    /// # Errors
    /// [`Error::InvalidControl`] for a degree of 0 or above [`MAX_BEZIER_DEGREE`], a wrong
    /// number of points or a non-finite coordinate.
    pub fn new(degree: [usize; 2], control: Vec<[f64; 3]>) -> Result<Self, Error> {
        let [m, n] = degree;
        if !(1..=MAX_BEZIER_DEGREE).contains(&m) || !(1..=MAX_BEZIER_DEGREE).contains(&n) {
            return Err(Error::InvalidControl {
                object: "Bézier patch",
                reason: format!("degrees {m} × {n}; each must be in 1..={MAX_BEZIER_DEGREE}"),
            });
        }
        if control.len() != (m + 1) * (n + 1) {
            return Err(Error::InvalidControl {
                object: "Bézier patch",
                reason: format!(
                    "{} control points for degrees {m} × {n}; {} needed",
                    control.len(),
                    (m + 1) * (n + 1)
                ),
            });
        }
        if let Some(k) = control.iter().position(|p| !finite(*p)) {
            return Err(Error::InvalidControl {
                object: "Bézier patch",
                reason: format!("control point {k} has a non-finite coordinate"),
            });
        }
        Ok(Self { degree, control })
    }

    /// The bicubic Bézier patch of a 4×4 net.
    pub fn from_bicubic(p: &BicubicPatch) -> Self {
        Self {
            degree: [3, 3],
            control: p.control.iter().flatten().copied().collect(),
        }
    }

    /// The degrees `(m, n)`.
    pub fn degree(&self) -> [usize; 2] {
        self.degree
    }

    /// The control points, row-major.
    pub fn control(&self) -> &[[f64; 3]] {
        &self.control
    }

    /// Control point `P[i][j]`.
    pub fn control_point(&self, i: usize, j: usize) -> [f64; 3] {
        self.control[i * (self.degree[1] + 1) + j]
    }

    /// The 4×4 net as a [`BicubicPatch`] in `basis`, when both degrees are 3.
    pub fn to_bicubic(&self, basis: CubicBasis) -> Option<BicubicPatch> {
        (self.degree == [3, 3]).then(|| BicubicPatch {
            control: std::array::from_fn(|i| std::array::from_fn(|j| self.control_point(i, j))),
            basis,
        })
    }

    /// `S(u, v)` by de Casteljau's algorithm: repeated linear interpolation, first along `v`
    /// in each row, then along `u` (numerically the most stable evaluation).
    pub fn de_casteljau(&self, u: f64, v: f64) -> [f64; 3] {
        let (u, v) = (u.clamp(0.0, 1.0), v.clamp(0.0, 1.0));
        let [m, n] = self.degree;
        let rows: Vec<[f64; 3]> = (0..=m)
            .map(|i| casteljau(&self.control[i * (n + 1)..(i + 1) * (n + 1)], v))
            .collect();
        casteljau(&rows, u)
    }

    /// The two patches of `S` restricted to `[0, t] × [0, 1]` and `[t, 1] × [0, 1]`,
    /// reparametrised to `[0, 1]²` (de Casteljau along `u` in every column).
    pub fn split_u(&self, t: f64) -> (Self, Self) {
        let [m, n] = self.degree;
        let (mut lo, mut hi) = (self.control.clone(), self.control.clone());
        for j in 0..=n {
            let col: Vec<[f64; 3]> = (0..=m).map(|i| self.control_point(i, j)).collect();
            let (a, b) = split_polygon(&col, t.clamp(0.0, 1.0));
            for i in 0..=m {
                lo[i * (n + 1) + j] = a[i];
                hi[i * (n + 1) + j] = b[i];
            }
        }
        (
            Self {
                degree: self.degree,
                control: lo,
            },
            Self {
                degree: self.degree,
                control: hi,
            },
        )
    }

    /// The patch with `u` and `v` exchanged (degrees `(n, m)`, control transposed).
    pub fn transposed(&self) -> Self {
        let [m, n] = self.degree;
        let control = (0..=n)
            .flat_map(|j| (0..=m).map(move |i| (i, j)))
            .map(|(i, j)| self.control_point(i, j))
            .collect();
        Self {
            degree: [n, m],
            control,
        }
    }

    /// The two patches of `S` restricted to `[0, 1] × [0, t]` and `[0, 1] × [t, 1]`.
    pub fn split_v(&self, t: f64) -> (Self, Self) {
        let (a, b) = self.transposed().split_u(t);
        (a.transposed(), b.transposed())
    }

    /// Subdivision at `(u, v)`: the four patches of `[0, u] × [0, v]`, `[u, 1] × [0, v]`,
    /// `[0, u] × [v, 1]` and `[u, 1] × [v, 1]`, each reparametrised to `[0, 1]²`.
    pub fn subdivide(&self, u: f64, v: f64) -> [Self; 4] {
        let (left, right) = self.split_u(u);
        let (a, c) = left.split_v(v);
        let (b, d) = right.split_v(v);
        [a, b, c, d]
    }
}

/// de Casteljau's algorithm on a control polygon at `t` (exactly the end points at `t = 0`
/// and `t = 1`).
pub(crate) fn casteljau(points: &[[f64; 3]], t: f64) -> [f64; 3] {
    let mut w = points.to_vec();
    for r in 1..w.len() {
        for k in 0..w.len() - r {
            w[k] = lerp3(w[k], w[k + 1], t);
        }
    }
    w[0]
}

/// `(1 − t) a + t b`, exactly `a` at `t = 0` and `b` at `t = 1`.
#[inline]
fn lerp3(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    std::array::from_fn(|c| (1.0 - t) * a[c] + t * b[c])
}

/// de Casteljau's subdivision of a control polygon at `t`: the polygons of `[0, t]` and
/// `[t, 1]` (the left and right edges of the triangle of intermediate points).
fn split_polygon(points: &[[f64; 3]], t: f64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let n = points.len();
    let mut w = points.to_vec();
    let mut left = vec![w[0]; n];
    let mut right = vec![w[n - 1]; n];
    for r in 1..n {
        for k in 0..n - r {
            w[k] = lerp3(w[k], w[k + 1], t);
        }
        left[r] = w[0];
        right[n - 1 - r] = w[n - 1 - r];
    }
    (left, right)
}

/// The Bernstein polynomials `B_{i,n}(t)`, `i = 0..=n`, and their first and second
/// derivatives, into `out[0..3][0..=n]`.
pub(crate) fn bernstein(n: usize, t: f64, out: &mut [Vec<f64>; 3]) {
    // B_{i,n-k} for the orders needed, by the triangle B_{i,r} = (1−t) B_{i,r−1} + t B_{i−1,r−1}.
    let basis = |deg: usize| -> Vec<f64> {
        let mut b = vec![0.0; deg + 1];
        b[0] = 1.0;
        for r in 1..=deg {
            for i in (0..=r).rev() {
                let left = if i > 0 { b[i - 1] } else { 0.0 };
                b[i] = (1.0 - t) * b[i] + t * left;
            }
        }
        b
    };
    for o in out.iter_mut() {
        o.clear();
        o.resize(n + 1, 0.0);
    }
    out[0].copy_from_slice(&basis(n));
    // B'_{i,n} = n (B_{i−1,n−1} − B_{i,n−1}); B''_{i,n} = n(n−1)(B_{i−2} − 2B_{i−1} + B_i)_{n−2}.
    let b1 = basis(n - 1);
    let at = |b: &[f64], i: isize| {
        if i >= 0 && (i as usize) < b.len() {
            b[i as usize]
        } else {
            0.0
        }
    };
    for (i, o) in out[1].iter_mut().enumerate() {
        let ii = i as isize;
        *o = n as f64 * (at(&b1, ii - 1) - at(&b1, ii));
    }
    if n >= 2 {
        let b2 = basis(n - 2);
        let c = (n * (n - 1)) as f64;
        for (i, o) in out[2].iter_mut().enumerate() {
            let ii = i as isize;
            *o = c * (at(&b2, ii - 2) - 2.0 * at(&b2, ii - 1) + at(&b2, ii));
        }
    }
}

/// `Σ_ij a_i b_j P_ij` over a row-major net with `nv` columns.
pub(crate) fn tensor(control: &[[f64; 3]], nv: usize, a: &[f64], b: &[f64]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (i, ai) in a.iter().enumerate() {
        if *ai == 0.0 {
            continue;
        }
        let mut r = [0.0; 3];
        for (j, bj) in b.iter().enumerate() {
            r = axpy(r, *bj, control[i * nv + j]);
        }
        out = axpy(out, *ai, r);
    }
    out
}

impl Surface for BezierPatch {
    fn domain(&self) -> Domain {
        Domain::unit()
    }
    /// In the Bernstein basis with its derivatives.
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let [m, n] = self.degree;
        let mut bu: [Vec<f64>; 3] = Default::default();
        let mut bv: [Vec<f64>; 3] = Default::default();
        bernstein(m, u.clamp(0.0, 1.0), &mut bu);
        bernstein(n, v.clamp(0.0, 1.0), &mut bv);
        SurfaceDerivatives::from_orders(|k, l| tensor(&self.control, n + 1, &bu[k], &bv[l]))
    }
}

/// Scales every control point (for tests of invariance).
#[cfg(test)]
pub(crate) fn scaled(p: &BezierPatch, s: f64) -> BezierPatch {
    BezierPatch {
        degree: p.degree,
        control: p.control.iter().map(|c| crate::vec::scale(*c, s)).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Subdividing the polygon of a cubic reproduces it on each half.
    #[test]
    fn polygon_split_reproduces_the_curve() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 2.0, 0.0],
            [3.0, 2.0, 1.0],
            [4.0, 0.0, 0.0],
        ];
        let (a, b) = split_polygon(&p, 0.3);
        for s in [0.0, 0.25, 0.5, 1.0] {
            let (x, y) = (casteljau(&a, s), casteljau(&p, 0.3 * s));
            let (z, w) = (casteljau(&b, s), casteljau(&p, 0.3 + 0.7 * s));
            for c in 0..3 {
                assert!((x[c] - y[c]).abs() < 1e-15 && (z[c] - w[c]).abs() < 1e-14);
            }
        }
        let q = BezierPatch::new([1, 2], (0..6).map(|k| [k as f64, 0.0, 1.0]).collect()).unwrap();
        let s = scaled(&q, 2.0);
        assert_eq!(s.de_casteljau(1.0, 1.0), [10.0, 0.0, 2.0]);
    }
}
