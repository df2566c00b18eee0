//! The [`Surface`] trait: a parametric surface `S(u, v)` with partial derivatives to second
//! order, and its exact differential geometry (Laga §2.1.2) in [`LocalGeometry`].
//!
//! # Conventions
//! - The unit normal is `n = (S_u × S_v) / |S_u × S_v|`. The closed built-ins are
//!   parametrised so that this is the **outward** normal; every other surface documents
//!   where its normal points.
//! - First fundamental form `I = [[E, F], [F, G]]`, `E = S_u·S_u`, `F = S_u·S_v`,
//!   `G = S_v·S_v`. Second fundamental form `II = [[L, M], [M, N]]` with
//!   `L = −S_uu·n`, `M = −S_uv·n`, `N = −S_vv·n` (equivalently `L = S_u·∂_u n`): positive
//!   where the surface bends away from its normal, so that a sphere with outward normals has
//!   `k1 = k2 = H = +1/r` and `K = 1/r²`, as everywhere in egregium (DESIGN.md).
//! - Shape operator `S = I⁻¹ II`, acting on parameter-space coefficients `(du, dv)`. Its
//!   eigenvalues are the principal curvatures `k1 ≥ k2`, `H = (k1 + k2)/2`, `K = k1 k2`.
//!   They are computed from the symmetric matrix of `II` in the orthonormal tangent frame
//!   `(e1, e2) = (S_u/|S_u|, n × e1)` (closed-form 2×2 eigen-decomposition), which is
//!   better conditioned than `I⁻¹ II`.
//! - `d1`, `d2` are the unit principal directions in 3D with `(d1, d2, n)` right-handed; each
//!   is defined up to sign and at an umbilic (`k1 = k2`) the frame returned is `(e1, e2)`.
//! - The area element is `|S_u × S_v| = √(EG − F²)`.
//!
//! # Singular points
//! A point is **singular** for the parametrisation when
//! `|S_u × S_v| ≤ 1e-12 · max(|S_u|, |S_v|)²` (or a derivative is not finite): the tangents
//! are parallel or one vanishes (sphere poles, the cone apex, a collapsed patch edge). There
//! [`Surface::geometry`] does not divide by zero; it returns, in this order:
//! 1. the surface's own [`Surface::exact_limit`] when it has one ([`Regularity::ExactLimit`]:
//!    the sphere's and ellipsoid's poles, exact; or [`Regularity::Singular`]: the cone apex,
//!    where the surface itself has no tangent plane);
//! 2. otherwise the **limit along the approach from the domain interior**
//!    ([`Regularity::ApproachLimit`]): the parameter direction `(a, b)` towards the domain's
//!    centre; the normal is the unit first-order term of `S_u × S_v` along it,
//!    `S_u × (a S_uv + b S_vv) + (a S_uu + b S_uv) × S_v` (exact for a collapsed edge); the
//!    principal curvatures, `H`, `K` and directions are Richardson-extrapolated from regular
//!    points at `δ = 10⁻⁴` and `2·10⁻⁴` of the domain along `(a, b)` (error `O(δ²)`, ~1e-8
//!    relative on smooth surfaces).
//!
//! If even the nudged points are singular the point is reported as [`Regularity::Singular`].
//! At every non-regular point the shape operator in parameter coordinates does not exist
//! (`I` is singular): its four entries are NaN by definition, and so are the curvatures at
//! a [`Regularity::Singular`] point. Nothing else is NaN for finite input.

use crate::vec::{add, axpy, cross, dot, norm, scale, sub, unit};

/// A point of a surface and its partial derivatives to second order.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SurfaceDerivatives {
    /// `S(u, v)`.
    pub point: [f64; 3],
    /// `∂S/∂u`.
    pub du: [f64; 3],
    /// `∂S/∂v`.
    pub dv: [f64; 3],
    /// `∂²S/∂u²`.
    pub duu: [f64; 3],
    /// `∂²S/∂u∂v`.
    pub duv: [f64; 3],
    /// `∂²S/∂v²`.
    pub dvv: [f64; 3],
}

impl SurfaceDerivatives {
    /// The derivatives from `f(k, l) = ∂^(k+l) S / ∂u^k ∂v^l` for the six `k + l ≤ 2`.
    #[inline]
    pub(crate) fn from_orders(f: impl Fn(usize, usize) -> [f64; 3]) -> Self {
        Self {
            point: f(0, 0),
            du: f(1, 0),
            dv: f(0, 1),
            duu: f(2, 0),
            duv: f(1, 1),
            dvv: f(0, 2),
        }
    }
}

/// An edge of the rectangular parameter domain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DomainEdge {
    /// `u = u0`.
    UMin = 0,
    /// `u = u1`.
    UMax = 1,
    /// `v = v0`.
    VMin = 2,
    /// `v = v1`.
    VMax = 3,
}

/// The rectangular parameter domain `[u0, u1] × [v0, v1]` and its topology: which
/// directions wrap around (the surface is periodic: `S(u0, v) = S(u1, v)`) and which edges
/// collapse to a single point (sphere poles, the cone apex). Tessellation welds by these.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    /// `[u0, u1]`, `u0 < u1`.
    pub u: [f64; 2],
    /// `[v0, v1]`, `v0 < v1`.
    pub v: [f64; 2],
    /// `S(u0, v) = S(u1, v)` for every `v`.
    pub periodic_u: bool,
    /// `S(u, v0) = S(u, v1)` for every `u`.
    pub periodic_v: bool,
    /// Whether each edge (indexed by [`DomainEdge`] as `usize`) maps to one point.
    pub collapsed: [bool; 4],
}

impl Domain {
    /// The open (non-periodic, nothing collapsed) rectangle.
    pub fn rect(u: [f64; 2], v: [f64; 2]) -> Self {
        Self {
            u,
            v,
            periodic_u: false,
            periodic_v: false,
            collapsed: [false; 4],
        }
    }

    /// The unit square `[0, 1]²` of patches.
    pub fn unit() -> Self {
        Self::rect([0.0, 1.0], [0.0, 1.0])
    }

    /// Whether `edge` collapses to a point.
    pub fn is_collapsed(&self, edge: DomainEdge) -> bool {
        self.collapsed[edge as usize]
    }
}

/// How the values of a [`LocalGeometry`] were obtained (see the module's "Singular points").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Regularity {
    /// `S_u × S_v ≠ 0`: everything from the derivatives at the point.
    Regular,
    /// The parametrisation is singular but the surface is smooth there and the surface's
    /// own formula gave the exact values (sphere and ellipsoid poles).
    ExactLimit,
    /// The parametrisation is singular; the values are the limits along the approach from
    /// the domain interior (normal exact to first order, curvatures extrapolated).
    ApproachLimit,
    /// The surface has no tangent plane (the cone apex): the normal is the limit along the
    /// approach direction, the curvatures and the shape operator are NaN.
    Singular,
}

impl Regularity {
    /// A short lower-case name for reports (`regular`, `exact limit`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Regular => "regular",
            Self::ExactLimit => "exact limit",
            Self::ApproachLimit => "approach limit",
            Self::Singular => "singular",
        }
    }
}

/// The differential geometry of a surface at one parameter point (the module's
/// conventions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalGeometry {
    /// `S(u, v)`.
    pub point: [f64; 3],
    /// Unit normal `(S_u × S_v)/|S_u × S_v|` (its limit at a singular point).
    pub normal: [f64; 3],
    /// `[[E, F], [F, G]]`.
    pub first_form: [[f64; 2]; 2],
    /// `[[L, M], [M, N]]`, `L = −S_uu·n` (positive on a sphere with outward normal).
    pub second_form: [[f64; 2]; 2],
    /// `I⁻¹ II` in parameter coordinates (NaN where `I` is singular).
    pub shape_operator: [[f64; 2]; 2],
    /// The larger principal curvature.
    pub k1: f64,
    /// The smaller principal curvature.
    pub k2: f64,
    /// Unit 3D direction of `k1`.
    pub d1: [f64; 3],
    /// Unit 3D direction of `k2`, `n × d1`.
    pub d2: [f64; 3],
    /// Mean curvature `(k1 + k2)/2`.
    pub mean: f64,
    /// Gaussian curvature `k1 k2`.
    pub gaussian: f64,
    /// `|S_u × S_v|` (0 at a singular point).
    pub area_element: f64,
    /// How the values were obtained.
    pub regularity: Regularity,
}

/// A parametric surface `S: [u0, u1] × [v0, v1] → R³`, twice continuously differentiable on
/// its domain. Implementors provide [`domain`](Self::domain) and
/// [`derivatives`](Self::derivatives) (and, optionally, exact values at singular points);
/// the geometry is provided. Evaluation outside the domain is allowed where the formula
/// extends (analytic surfaces) and clamps otherwise (patches); each implementor says which.
pub trait Surface {
    /// The parameter domain and its topology.
    fn domain(&self) -> Domain;

    /// `S` and its partial derivatives to second order at `(u, v)`.
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives;

    /// `S(u, v)`.
    fn point(&self, u: f64, v: f64) -> [f64; 3] {
        self.derivatives(u, v).point
    }

    /// The exact geometry at a point where the parametrisation is singular, when the surface
    /// knows it (see the module's "Singular points"); `None` (the default) lets
    /// [`geometry`](Self::geometry) take the limit along the approach from the interior.
    fn exact_limit(&self, u: f64, v: f64) -> Option<LocalGeometry> {
        let _ = (u, v);
        None
    }

    /// The differential geometry at `(u, v)`: regular formulas, or the documented result at
    /// a singular point.
    fn geometry(&self, u: f64, v: f64) -> LocalGeometry {
        let d = self.derivatives(u, v);
        if let Some(g) = regular_geometry(&d) {
            return g;
        }
        self.exact_limit(u, v)
            .unwrap_or_else(|| approach_limit(self, u, v, &d))
    }
}

/// The geometry from the derivatives at a regular point; `None` at a singular one.
pub fn regular_geometry(d: &SurfaceDerivatives) -> Option<LocalGeometry> {
    let f = Frame::new(d)?;
    let (k1, k2, d1) = principal(f.w00, f.w01, f.w11, f.e1, f.e2);
    let [[e, ff], [_, g]] = f.first;
    let [[l, m], [_, nn]] = f.second;
    let det = e * g - ff * ff;
    let shape = [
        [(g * l - ff * m) / det, (g * m - ff * nn) / det],
        [(e * m - ff * l) / det, (e * nn - ff * m) / det],
    ];
    Some(LocalGeometry {
        point: d.point,
        normal: f.n,
        first_form: f.first,
        second_form: f.second,
        shape_operator: shape,
        k1,
        k2,
        d1,
        d2: cross(f.n, d1),
        mean: 0.5 * (f.w00 + f.w11),
        gaussian: k1 * k2,
        area_element: f.area,
        regularity: Regularity::Regular,
    })
}

/// The normal and curvatures of [`regular_geometry`] without the directions, the forms and
/// the shape operator (what a tessellation stores): the same operations, so the same bits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Curvatures {
    pub normal: [f64; 3],
    pub k1: f64,
    pub k2: f64,
    pub mean: f64,
    pub gaussian: f64,
}

/// [`Curvatures`] at a regular point; `None` at a singular one (where
/// [`regular_geometry`] is `None`).
#[inline]
pub(crate) fn regular_curvatures(d: &SurfaceDerivatives) -> Option<Curvatures> {
    let f = Frame::new(d)?;
    let (k1, k2) = eigenvalues(f.w00, f.w01, f.w11);
    Some(Curvatures {
        normal: f.n,
        k1,
        k2,
        mean: 0.5 * (f.w00 + f.w11),
        gaussian: k1 * k2,
    })
}

/// What [`regular_geometry`] derives from the derivatives before the principal directions.
struct Frame {
    n: [f64; 3],
    e1: [f64; 3],
    e2: [f64; 3],
    area: f64,
    first: [[f64; 2]; 2],
    second: [[f64; 2]; 2],
    /// II in the orthonormal frame `(e1, e2)`: `[[w00, w01], [w01, w11]]`.
    w00: f64,
    w01: f64,
    w11: f64,
}

impl Frame {
    #[inline]
    fn new(d: &SurfaceDerivatives) -> Option<Self> {
        let c = cross(d.du, d.dv);
        let area = norm(c);
        let (lu, lv) = (norm(d.du), norm(d.dv));
        let scale2 = lu.max(lv) * lu.max(lv);
        // Written so that a NaN anywhere makes the point singular.
        let regular = area > 1e-12 * scale2 && area.is_finite();
        if !regular {
            return None;
        }
        let n = scale(c, 1.0 / area);
        let (e, f, g) = (lu * lu, dot(d.du, d.dv), lv * lv);
        let (l, m, nn) = (-dot(d.duu, n), -dot(d.duv, n), -dot(d.dvv, n));
        // II in the orthonormal frame e1 = S_u/|S_u|, e2 = n × e1: W = J⁻ᵀ II J⁻¹ with
        // J = [[|S_u|, S_v·e1], [0, S_v·e2]].
        let e1 = scale(d.du, 1.0 / lu);
        let e2 = cross(n, e1);
        let (a12, a22) = (dot(d.dv, e1), dot(d.dv, e2));
        let (p, q, r) = (1.0 / lu, -a12 / (lu * a22), 1.0 / a22);
        Some(Self {
            n,
            e1,
            e2,
            area,
            first: [[e, f], [f, g]],
            second: [[l, m], [m, nn]],
            w00: l * p * p,
            w01: p * (l * q + m * r),
            w11: q * (l * q + m * r) + r * (m * q + nn * r),
        })
    }
}

/// Eigenvalues `k1 ≥ k2` of the symmetric `[[a, b], [b, c]]`.
#[inline]
fn eigenvalues(a: f64, b: f64, c: f64) -> (f64, f64) {
    let h = 0.5 * (a + c);
    let d = hypot(0.5 * (a - c), b);
    (h + d, h - d)
}

/// `√(x² + y²)`: directly where the squares can neither overflow nor lose precision to
/// underflow (within ~1 ulp, as `f64::hypot`), scaled by the larger magnitude otherwise,
/// and `f64::hypot`'s rules for infinities and NaN. The libm call `f64::hypot` makes was a
/// tenth of a patch network's tessellation time.
#[inline]
fn hypot(x: f64, y: f64) -> f64 {
    let m = x.abs().max(y.abs());
    // m = 0 also when one of x, y is NaN and the other 0: the sum keeps the NaN.
    if (1e-150..1e150).contains(&m) || m == 0.0 {
        (x * x + y * y).sqrt()
    } else if m.is_finite() {
        let (p, q) = (x / m, y / m);
        m * (p * p + q * q).sqrt()
    } else {
        x.hypot(y)
    }
}

/// Eigenvalues `k1 ≥ k2` of the symmetric `[[a, b], [b, c]]` and the unit eigenvector of
/// `k1` in the frame `(e1, e2)`.
fn principal(a: f64, b: f64, c: f64, e1: [f64; 3], e2: [f64; 3]) -> (f64, f64, [f64; 3]) {
    let (k1, k2) = eigenvalues(a, b, c);
    // The eigenvector angle θ = ½ atan2(2b, a − c); at an umbilic (d = 0) θ = 0: e1.
    let theta = 0.5 * (2.0 * b).atan2(a - c);
    let (s, co) = theta.sin_cos();
    (k1, k2, axpy(scale(e1, co), s, e2))
}

/// The shape operator of a non-regular point: undefined.
const NAN2: [[f64; 2]; 2] = [[f64::NAN; 2]; 2];

/// The limit along the approach from the domain interior (module docs, case 2).
fn approach_limit<S: Surface + ?Sized>(
    s: &S,
    u: f64,
    v: f64,
    d: &SurfaceDerivatives,
) -> LocalGeometry {
    let dom = s.domain();
    let (wu, wv) = (dom.u[1] - dom.u[0], dom.v[1] - dom.v[0]);
    let centre = (0.5 * (dom.u[0] + dom.u[1]), 0.5 * (dom.v[0] + dom.v[1]));
    // Direction to the centre in domain-relative units, the larger component 1.
    let (mut a, mut b) = ((centre.0 - u) / wu, (centre.1 - v) / wv);
    let big = a.abs().max(b.abs());
    if big > 0.0 && big.is_finite() {
        (a, b) = (a / big, b / big);
    } else {
        (a, b) = (1.0, 0.0);
    }
    let (a, b) = (a * wu, b * wv);
    let first = cross(d.du, axpy(scale(d.duv, a), b, d.dvv));
    let second = cross(axpy(scale(d.duu, a), b, d.duv), d.dv);
    let at = |delta: f64| regular_geometry(&s.derivatives(u + delta * a, v + delta * b));
    let (g1, g2) = (at(1e-4), at(2e-4));
    let normal = unit(add(first, second))
        .or_else(|| g1.map(|g| g.normal))
        .unwrap_or([f64::NAN; 3]);
    let mut out = singular_geometry(d, normal);
    out.second_form = second_form_along(d, normal);
    out.regularity = Regularity::ApproachLimit;
    if let (Some(g1), Some(g2)) = (g1, g2) {
        let rich = |x: f64, y: f64| 2.0 * x - y;
        out.k1 = rich(g1.k1, g2.k1);
        out.k2 = rich(g1.k2, g2.k2);
        out.mean = rich(g1.mean, g2.mean);
        out.gaussian = rich(g1.gaussian, g2.gaussian);
        // d1 from the nearer point, projected on the limit tangent plane.
        let p = sub(g1.d1, scale(normal, dot(g1.d1, normal)));
        if let Some(d1) = unit(p) {
            out.d1 = d1;
            out.d2 = cross(normal, d1);
        }
    } else {
        // No regular point nearby either: the surface has no tangent plane here.
        out.regularity = Regularity::Singular;
        out.second_form = NAN2;
    }
    out
}

/// `[[L, M], [M, N]]` with respect to the normal `n`.
fn second_form_along(d: &SurfaceDerivatives, n: [f64; 3]) -> [[f64; 2]; 2] {
    let m = -dot(d.duv, n);
    [[-dot(d.duu, n), m], [m, -dot(d.dvv, n)]]
}

/// The geometry of a point of a surface with no tangent plane: the given normal, NaN
/// curvatures (see [`Regularity::Singular`]).
pub fn singular_geometry(d: &SurfaceDerivatives, normal: [f64; 3]) -> LocalGeometry {
    let e = dot(d.du, d.du);
    let f = dot(d.du, d.dv);
    let g = dot(d.dv, d.dv);
    LocalGeometry {
        point: d.point,
        normal,
        first_form: [[e, f], [f, g]],
        second_form: NAN2,
        shape_operator: NAN2,
        k1: f64::NAN,
        k2: f64::NAN,
        d1: [f64::NAN; 3],
        d2: [f64::NAN; 3],
        mean: f64::NAN,
        gaussian: f64::NAN,
        area_element: norm(cross(d.du, d.dv)),
        regularity: Regularity::Singular,
    }
}

/// The exact geometry at a point whose normal, principal curvatures and directions are
/// known (used by built-ins at the poles of their parametrisation): `d2 = n × d1`, the
/// forms from the derivatives (`I` singular), the shape operator NaN.
pub fn known_geometry(
    d: &SurfaceDerivatives,
    normal: [f64; 3],
    (k1, k2): (f64, f64),
    d1: [f64; 3],
) -> LocalGeometry {
    let mut g = singular_geometry(d, normal);
    g.second_form = second_form_along(d, normal);
    g.k1 = k1;
    g.k2 = k2;
    g.d1 = d1;
    g.d2 = cross(normal, d1);
    g.mean = 0.5 * (k1 + k2);
    g.gaussian = k1 * k2;
    g.regularity = Regularity::ExactLimit;
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `hypot` agrees with `f64::hypot` to an ulp at every scale, and on the edge values.
    #[test]
    fn hypot_matches_libm() {
        let mut rng = egregium_testkit::Rng(14);
        for _ in 0..200_000 {
            let e = rng.below(600) as i32 - 300;
            let x = rng.range(-0.5, 0.5) * 10f64.powi(e);
            let y = rng.range(-0.5, 0.5) * 10f64.powi(e + rng.below(7) as i32 - 3);
            let (a, b) = (hypot(x, y), x.hypot(y));
            assert!(
                (a - b).abs() <= 2.0 * f64::EPSILON * b,
                "{x:e} {y:e}: {a:e} {b:e}"
            );
        }
        assert_eq!(hypot(0.0, 0.0), 0.0);
        assert_eq!(hypot(-3.0, 4.0), 5.0);
        assert!(hypot(f64::NAN, 0.0).is_nan() && hypot(0.0, f64::NAN).is_nan());
        assert!(hypot(f64::NAN, 1.0).is_nan());
        assert_eq!(hypot(f64::INFINITY, f64::NAN), f64::INFINITY);
        assert_eq!(hypot(f64::MAX, f64::MAX), f64::INFINITY);
        assert_eq!(hypot(1e300, 1e300), 1e300 * 2f64.sqrt());
        assert!(hypot(5e-324, 5e-324) > 0.0);
    }
}
