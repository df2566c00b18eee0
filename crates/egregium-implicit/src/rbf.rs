//! Radial basis function interpolation and surface fitting.
//!
//! An RBF interpolant is `s(x) = Σᵢ wᵢ φ(‖x − cᵢ‖) + p(x)` over centres `cᵢ`, with `p` a
//! polynomial of degree 0 or 1 (or none), fitted so that `s(cᵢ) = fᵢ` (plus `λ wᵢ` with a
//! smoothing `λ`) and `Σᵢ wᵢ q(cᵢ) = 0` for every polynomial `q` of that degree: the
//! symmetric system `[Φ + λI, P; Pᵀ, 0] [w; a] = [f; 0]`, as SciPy's `RBFInterpolator`
//! poses it, solved densely by a Bunch–Kaufman `LBLᵀ` factorization (symmetric
//! indefinite: half the flops of LU). The interpolant does not depend on the
//! sign of `φ`, so `r` here and SciPy's `−r` give the same `s`.
//!
//! Kernels ([`RbfKernel`]): `r` (biharmonic in 3D: the minimiser of the bending energy
//! ∫‖∇²s‖²), `r³` (triharmonic), thin-plate `r² log r`, Gaussian `exp(−(εr)²)`,
//! multiquadric `√(1 + (εr)²)`, and Wendland's compact C² kernel `(1 − r/ρ)⁴₊ (4r/ρ + 1)`,
//! whose evaluation visits only the centres within `ρ` through a k-d tree. `r`, `r³` and
//! thin-plate need the linear polynomial (degree 1) for a well-posed system in general;
//! the others are positive definite (multiquadric: with a constant).
//!
//! [`Rbf::surface`] fits an implicit surface to oriented points (Carr et al. 2001): value
//! 0 at each point and `±δ` at `p ± δ n`, with `δ` shrunk per point until the off-surface
//! point's nearest data point is its own, so the field is positive outside (along the
//! normals) and negative inside, as every [`Implicit`] of this crate.
//!
//! The dense solve takes `(n + 4)²` doubles and `O(n³)` time: [`MAX_DENSE_CENTRES`] caps
//! it before anything is allocated.

use egregium_spatial::KdTree;

use crate::error::{Error, Result};
use crate::{Bounds, Implicit};

/// Most centres of a dense fit (the matrix then takes 800 MB).
pub const MAX_DENSE_CENTRES: usize = 10_000;

/// A radial kernel `φ(r)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RbfKernel {
    /// `r` (polyharmonic, biharmonic in 3D; SciPy's `linear` is `−r`).
    Linear,
    /// `r³` (SciPy's `cubic`).
    Cubic,
    /// `r² log r` (SciPy's `thin_plate_spline`).
    ThinPlate,
    /// `exp(−(ε r)²)`.
    Gaussian {
        /// The shape parameter `ε > 0`.
        epsilon: f64,
    },
    /// `√(1 + (ε r)²)` (SciPy's `multiquadric` is its negative).
    Multiquadric {
        /// The shape parameter `ε > 0`.
        epsilon: f64,
    },
    /// Wendland's C² kernel `(1 − r/ρ)⁴ (4 r/ρ + 1)` for `r < ρ`, 0 beyond.
    Wendland {
        /// The support radius `ρ > 0`.
        radius: f64,
    },
}

impl RbfKernel {
    fn check(self) -> Result<Self> {
        let bad = |name, value: f64| {
            Err(Error::InvalidParameter {
                what: "RBF kernel",
                name,
                value,
                reason: "must be positive and finite",
            })
        };
        match self {
            RbfKernel::Gaussian { epsilon } | RbfKernel::Multiquadric { epsilon }
                if !(epsilon.is_finite() && epsilon > 0.0) =>
            {
                bad("epsilon", epsilon)
            }
            RbfKernel::Wendland { radius } if !(radius.is_finite() && radius > 0.0) => {
                bad("radius", radius)
            }
            k => Ok(k),
        }
    }

    /// `φ(r)`, `φ′(r)/r` and `φ″(r)` (the pieces of the gradient and Hessian; the middle
    /// one stays finite at `r = 0` wherever the kernel is differentiable there).
    #[inline]
    fn eval(self, r: f64) -> (f64, f64, f64) {
        match self {
            RbfKernel::Linear => (r, if r > 0.0 { 1.0 / r } else { 0.0 }, 0.0),
            RbfKernel::Cubic => (r * r * r, 3.0 * r, 6.0 * r),
            RbfKernel::ThinPlate => {
                if r > 0.0 {
                    let l = r.ln();
                    (r * r * l, 2.0 * l + 1.0, 2.0 * l + 3.0)
                } else {
                    (0.0, 0.0, 0.0)
                }
            }
            RbfKernel::Gaussian { epsilon } => {
                let e2 = epsilon * epsilon;
                let g = (-e2 * r * r).exp();
                (g, -2.0 * e2 * g, (4.0 * e2 * e2 * r * r - 2.0 * e2) * g)
            }
            RbfKernel::Multiquadric { epsilon } => {
                let e2 = epsilon * epsilon;
                let q = (1.0 + e2 * r * r).sqrt();
                (q, e2 / q, e2 / (q * q * q))
            }
            RbfKernel::Wendland { radius } => {
                let t = r / radius;
                if t >= 1.0 {
                    return (0.0, 0.0, 0.0);
                }
                let u = 1.0 - t;
                let r2 = radius * radius;
                (
                    u.powi(4) * (4.0 * t + 1.0),
                    -20.0 * u.powi(3) / r2,
                    20.0 * u * u * (4.0 * t - 1.0) / r2,
                )
            }
        }
    }

    fn support(self) -> Option<f64> {
        match self {
            RbfKernel::Wendland { radius } => Some(radius),
            _ => None,
        }
    }
}

/// The polynomial added to the kernels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RbfPolynomial {
    /// None.
    None,
    /// A constant.
    Constant,
    /// `a + b·x` (degree 1).
    #[default]
    Linear,
}

impl RbfPolynomial {
    fn terms(self) -> usize {
        match self {
            RbfPolynomial::None => 0,
            RbfPolynomial::Constant => 1,
            RbfPolynomial::Linear => 4,
        }
    }
}

/// Options of [`Rbf::fit`] and [`Rbf::surface`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RbfOptions {
    /// The kernel.
    pub kernel: RbfKernel,
    /// The polynomial.
    pub polynomial: RbfPolynomial,
    /// `λ ≥ 0` added to the kernel matrix's diagonal: 0 interpolates, larger smooths.
    pub smoothing: f64,
}

impl Default for RbfOptions {
    fn default() -> Self {
        Self {
            kernel: RbfKernel::Linear,
            polynomial: RbfPolynomial::Linear,
            smoothing: 0.0,
        }
    }
}

/// A fitted RBF interpolant (an [`Implicit`] field).
#[derive(Clone, Debug)]
pub struct Rbf {
    centres: Vec<[f64; 3]>,
    weights: Vec<f64>,
    /// The polynomial's coefficients in the shifted and scaled monomials
    /// `1, (x − o)/s, (y − o)/s, (z − o)/s`.
    poly: [f64; 4],
    n_poly: usize,
    origin: [f64; 3],
    scale: f64,
    kernel: RbfKernel,
    tree: Option<KdTree>,
    bounds: Bounds,
}

impl Rbf {
    /// Fits `s(cᵢ) = values[i]` over the centres (see the [module](self) docs).
    ///
    /// # Errors
    /// [`Error::Rbf`] for no centre, lengths that differ, non-finite centres or values,
    /// fewer centres than the polynomial has terms, more than [`MAX_DENSE_CENTRES`],
    /// repeated centres (naming the two), or a singular system (centres on one plane with
    /// the linear polynomial); [`Error::InvalidParameter`] for a bad kernel parameter or
    /// smoothing.
    pub fn fit(centres: &[[f64; 3]], values: &[f64], opts: &RbfOptions) -> Result<Self> {
        let kernel = opts.kernel.check()?;
        if !(opts.smoothing.is_finite() && opts.smoothing >= 0.0) {
            return Err(Error::InvalidParameter {
                what: "RBF",
                name: "smoothing",
                value: opts.smoothing,
                reason: "must be finite and ≥ 0",
            });
        }
        let n = centres.len();
        let m = opts.polynomial.terms();
        let fail = |s: String| Err(Error::Rbf(s));
        if n == 0 {
            return fail("no centre to fit".into());
        }
        if values.len() != n {
            return fail(format!("{} values for {n} centres", values.len()));
        }
        if n > MAX_DENSE_CENTRES {
            return fail(format!(
                "{n} centres: the dense solver takes at most {MAX_DENSE_CENTRES}"
            ));
        }
        if n < m {
            return fail(format!(
                "{n} centres cannot fix a polynomial of {m} terms: give more or a lower degree"
            ));
        }
        if let Some(i) = centres
            .iter()
            .position(|c| !c.iter().all(|x| x.is_finite()))
        {
            return fail(format!("centre {i} is not finite: {:?}", centres[i]));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return fail(format!("value {i} is not finite: {}", values[i]));
        }
        // repeated centres make two equal rows (a singular system, or one the factorization
        // may solve by accident): refused by name
        let mut seen = std::collections::HashMap::with_capacity(n);
        for (i, c) in centres.iter().enumerate() {
            let key = c.map(|x| (x + 0.0).to_bits());
            if let Some(j) = seen.insert(key, i) {
                return fail(format!(
                    "centres {j} and {i} coincide at {c:?}: the system is singular"
                ));
            }
        }
        let (lo, hi) = bounds_of(centres);
        let origin = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
        let scale = (0..3)
            .map(|k| 0.5 * (hi[k] - lo[k]))
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let size = n + m;
        let mut a = faer::Mat::<f64>::zeros(size, size);
        for i in 0..n {
            for j in 0..=i {
                let (phi, _, _) = kernel.eval(dist(centres[i], centres[j]));
                a[(i, j)] = phi;
                a[(j, i)] = phi;
            }
            a[(i, i)] += opts.smoothing;
            let q = monomials(centres[i], origin, scale);
            for k in 0..m {
                a[(i, n + k)] = q[k];
                a[(n + k, i)] = q[k];
            }
        }
        let mut rhs = faer::Mat::<f64>::zeros(size, 1);
        for (i, &v) in values.iter().enumerate() {
            rhs[(i, 0)] = v;
        }
        use faer::linalg::solvers::Solve;
        // symmetric indefinite (a saddle point with the polynomial): Bunch–Kaufman LBLᵀ,
        // half the flops of LU
        let x = a.lblt(faer::Side::Lower).solve(&rhs);
        // a singular system shows as non-finite entries or a solution that does not solve
        let residual = &a * &x - &rhs;
        let (r, b) = (residual.norm_l2(), rhs.norm_l2().max(1.0));
        if (0..size).any(|i| !x[(i, 0)].is_finite()) || r.is_nan() || r > 1e-6 * b {
            return fail(format!(
                "the system is singular: repeated centres{}",
                if m == 4 {
                    ", or all centres on one plane with the linear polynomial"
                } else {
                    ""
                }
            ));
        }
        let weights: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
        let mut poly = [0.0; 4];
        for k in 0..m {
            poly[k] = x[(n + k, 0)];
        }
        let tree = kernel.support().map(|_| KdTree::new(centres)).transpose()?;
        Ok(Self {
            centres: centres.to_vec(),
            weights,
            poly,
            n_poly: m,
            origin,
            scale,
            kernel,
            tree,
            bounds: [lo, hi],
        })
    }

    /// Fits an implicit surface to `points` with outward unit `normals` (Carr et al.
    /// 2001): 0 at the points, `+δ` at `p + δ n` and `−δ` at `p − δ n`, with `δ` 1 % of
    /// the bounding-box diagonal, halved for a point until its off-surface points' nearest
    /// data point is itself. `3n` centres.
    ///
    /// # Errors
    /// As [`Rbf::fit`] for `3 · points.len()` centres; [`Error::Rbf`] for lengths that
    /// differ or a normal that is not of unit length (within 1e-6).
    pub fn surface(points: &[[f64; 3]], normals: &[[f64; 3]], opts: &RbfOptions) -> Result<Self> {
        if points.len() != normals.len() {
            return Err(Error::Rbf(format!(
                "{} normals for {} points",
                normals.len(),
                points.len()
            )));
        }
        if let Some(i) = normals.iter().position(|n| {
            (dot(*n, *n).sqrt() - 1.0).abs() > 1e-6 || !n.iter().all(|x| x.is_finite())
        }) {
            return Err(Error::Rbf(format!(
                "normal {i} is not a unit vector: {:?}",
                normals[i]
            )));
        }
        if points.is_empty() {
            return Err(Error::Rbf("no point to fit".into()));
        }
        if 3 * points.len() > MAX_DENSE_CENTRES {
            return Err(Error::Rbf(format!(
                "{} points make {} centres: the dense solver takes at most {MAX_DENSE_CENTRES}",
                points.len(),
                3 * points.len()
            )));
        }
        let tree = KdTree::new(points)?;
        let (lo, hi) = bounds_of(points);
        let diag = dist(lo, hi).max(f64::MIN_POSITIVE);
        let mut centres = points.to_vec();
        let mut values = vec![0.0; points.len()];
        for (i, (&p, &n)) in points.iter().zip(normals).enumerate() {
            let mut delta = 0.01 * diag;
            for _ in 0..30 {
                let ok = [-1.0, 1.0].iter().all(|s| {
                    let q = [0, 1, 2].map(|k| p[k] + s * delta * n[k]);
                    tree.nearest(q).is_some_and(|nb| nb.index as usize == i)
                });
                if ok {
                    break;
                }
                delta *= 0.5;
            }
            for s in [-1.0, 1.0] {
                centres.push([0, 1, 2].map(|k| p[k] + s * delta * n[k]));
                values.push(s * delta);
            }
        }
        Self::fit(&centres, &values, opts)
    }

    /// The centres.
    pub fn centres(&self) -> &[[f64; 3]] {
        &self.centres
    }

    /// The kernel weights `wᵢ`, one per centre.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Calls `f(i, r, d)` for the centres that matter at `x` (all, or those within a
    /// compact kernel's support), with `d = x − cᵢ` and `r = ‖d‖`.
    fn each(&self, x: [f64; 3], mut f: impl FnMut(usize, f64, [f64; 3])) {
        let mut visit = |i: usize| {
            let d = sub(x, self.centres[i]);
            f(i, dot(d, d).sqrt(), d);
        };
        match (&self.tree, self.kernel.support()) {
            (Some(tree), Some(rho)) => {
                for nb in tree.within_radius(x, rho) {
                    visit(nb.index as usize);
                }
            }
            _ => (0..self.centres.len()).for_each(visit),
        }
    }

    fn poly_value(&self, x: [f64; 3]) -> f64 {
        let q = monomials(x, self.origin, self.scale);
        (0..self.n_poly).map(|k| self.poly[k] * q[k]).sum()
    }
}

impl Implicit for Rbf {
    fn value(&self, x: [f64; 3]) -> f64 {
        let mut s = self.poly_value(x);
        self.each(x, |i, r, _| s += self.weights[i] * self.kernel.eval(r).0);
        s
    }

    fn gradient(&self, x: [f64; 3]) -> [f64; 3] {
        let mut g = if self.n_poly == 4 {
            [1, 2, 3].map(|k| self.poly[k] / self.scale)
        } else {
            [0.0; 3]
        };
        self.each(x, |i, r, d| {
            let (_, dr, _) = self.kernel.eval(r);
            for k in 0..3 {
                g[k] += self.weights[i] * dr * d[k];
            }
        });
        g
    }

    fn hessian(&self, x: [f64; 3]) -> [[f64; 3]; 3] {
        // ∇²φ(‖d‖) = φ″ n nᵀ + (φ′/r)(I − n nᵀ), n = d/r
        let mut h = [[0.0; 3]; 3];
        self.each(x, |i, r, d| {
            let (_, dr, d2) = self.kernel.eval(r);
            let w = self.weights[i];
            for a in 0..3 {
                for b in 0..3 {
                    let nn = if r > 0.0 { d[a] * d[b] / (r * r) } else { 0.0 };
                    let eye = if a == b { 1.0 } else { 0.0 };
                    h[a][b] += w * (d2 * nn + dr * (eye - nn));
                }
            }
        });
        h
    }

    fn bounds(&self) -> Option<Bounds> {
        Some(self.bounds)
    }
}

fn monomials(x: [f64; 3], o: [f64; 3], s: f64) -> [f64; 4] {
    [1.0, (x[0] - o[0]) / s, (x[1] - o[1]) / s, (x[2] - o[2]) / s]
}

fn bounds_of(p: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for q in p {
        for k in 0..3 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    (lo, hi)
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = sub(a, b);
    dot(d, d).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GridOptions, check_gradient, polygonize};

    fn cloud(n: usize, seed: u64) -> Vec<[f64; 3]> {
        let mut rng = egregium_core::rng::SplitMix64::new(seed);
        (0..n)
            .map(|_| [rng.uniform(), rng.uniform(), rng.uniform()])
            .collect()
    }

    fn f(p: [f64; 3]) -> f64 {
        (3.0 * p[0]).sin() + p[1] * p[1] - 0.5 * p[2]
    }

    const KERNELS: [RbfKernel; 6] = [
        RbfKernel::Linear,
        RbfKernel::Cubic,
        RbfKernel::ThinPlate,
        RbfKernel::Gaussian { epsilon: 2.0 },
        RbfKernel::Multiquadric { epsilon: 1.5 },
        RbfKernel::Wendland { radius: 0.8 },
    ];

    #[test]
    fn interpolates_reproduces_linear_data_and_has_exact_derivatives() {
        let c = cloud(150, 1);
        let v: Vec<f64> = c.iter().map(|&p| f(p)).collect();
        let lin: Vec<f64> = c.iter().map(|p| 2.0 - p[0] + 3.0 * p[2]).collect();
        let probes = cloud(20, 9);
        for kernel in KERNELS {
            let opts = RbfOptions {
                kernel,
                ..RbfOptions::default()
            };
            let s = Rbf::fit(&c, &v, &opts).unwrap();
            for (p, want) in c.iter().zip(&v) {
                assert!((s.value(*p) - want).abs() < 1e-8, "{kernel:?}");
            }
            // degree 1 reproduces linear data: the kernel weights vanish
            let l = Rbf::fit(&c, &lin, &opts).unwrap();
            for p in &probes {
                assert!(
                    (l.value(*p) - (2.0 - p[0] + 3.0 * p[2])).abs() < 1e-7,
                    "{kernel:?}"
                );
            }
            let probes: Vec<[f64; 3]> = probes.iter().map(|p| p.map(|x| x * 0.9 + 0.05)).collect();
            assert!(check_gradient(&s, &probes) < 1e-5, "{kernel:?}");
            // the exact Hessian against central differences of the exact gradient
            for p in &probes {
                let h = s.hessian(*p);
                let e = 1e-6;
                for b in 0..3 {
                    let (mut a1, mut a2) = (*p, *p);
                    a1[b] += e;
                    a2[b] -= e;
                    let (g1, g2) = (s.gradient(a1), s.gradient(a2));
                    for a in 0..3 {
                        let fd = (g1[a] - g2[a]) / (2.0 * e);
                        assert!(
                            (h[a][b] - fd).abs() < 1e-4 * (1.0 + fd.abs()),
                            "{kernel:?} {a}{b}: {} vs {fd}",
                            h[a][b]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn a_sphere_from_oriented_points() {
        // 200 points on the unit sphere with outward normals
        let n = 200;
        let pts: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let z = 1.0 - (2 * i + 1) as f64 / n as f64;
                let r = (1.0 - z * z).sqrt();
                let phi = i as f64 * 2.399963229728653;
                [r * phi.cos(), r * phi.sin(), z]
            })
            .collect();
        let s = Rbf::surface(&pts, &pts, &RbfOptions::default()).unwrap();
        assert!(s.value([0.0; 3]) < 0.0 && s.value([1.5, 0.0, 0.0]) > 0.0);
        let mesh = polygonize(&s, [[-1.3; 3], [1.3; 3]], [40; 3], &GridOptions::default()).unwrap();
        let d = egregium_core::diagnose(&mesh);
        assert!(d.is_watertight && d.genus == Some(0), "{d:?}");
        for p in &mesh.positions {
            let r = dot(*p, *p).sqrt();
            assert!((r - 1.0).abs() < 0.02, "{r}");
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        let c = cloud(10, 2);
        let v = vec![1.0; 10];
        let o = RbfOptions::default();
        assert!(Rbf::fit(&[], &[], &o).is_err());
        assert!(Rbf::fit(&c, &v[..9], &o).is_err());
        assert!(
            Rbf::fit(&c[..3], &v[..3], &o)
                .unwrap_err()
                .to_string()
                .contains("4 terms")
        );
        let mut dup = c.clone();
        dup[1] = dup[0];
        assert!(
            Rbf::fit(&dup, &v, &o)
                .unwrap_err()
                .to_string()
                .contains("singular")
        );
        let flat: Vec<[f64; 3]> = c.iter().map(|p| [p[0], p[1], 0.0]).collect();
        assert!(
            Rbf::fit(&flat, &v, &o)
                .unwrap_err()
                .to_string()
                .contains("plane")
        );
        let mut nan = c.clone();
        nan[4][1] = f64::NAN;
        assert!(
            Rbf::fit(&nan, &v, &o)
                .unwrap_err()
                .to_string()
                .contains("centre 4")
        );
        let g = RbfOptions {
            kernel: RbfKernel::Gaussian { epsilon: 0.0 },
            ..o
        };
        assert!(Rbf::fit(&c, &v, &g).is_err());
        let big = vec![[0.0; 3]; MAX_DENSE_CENTRES + 1];
        let e = Rbf::fit(&big, &vec![0.0; big.len()], &o).unwrap_err();
        assert!(e.to_string().contains("at most"));
        assert!(
            Rbf::surface(&c, &c, &o)
                .unwrap_err()
                .to_string()
                .contains("unit")
        );
    }
}
