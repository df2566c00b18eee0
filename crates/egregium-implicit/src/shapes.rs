//! The built-in fields: quadrics, the quartic torus, superquadrics, planes and boxes. Each
//! has an exact gradient; the polynomial ones an exact Hessian too.

use crate::error::{Error, Result, finite, positive};
use crate::vec::{dot, norm, scale, sub};
use crate::{Bounds, Implicit};

/// The general quadric `a x² + b y² + c z² + d xy + e yz + f zx + g x + h y + i z + j`
/// (coefficients in that order): spheres, ellipsoids, cylinders, cones, hyperboloids,
/// paraboloids. Its value is negative inside when the coefficients are oriented so
/// (`x² + y² + z² − 1` for the unit sphere). Exact gradient and (constant) Hessian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quadric {
    /// `[a, b, c, d, e, f, g, h, i, j]`.
    pub coefficients: [f64; 10],
}

impl Quadric {
    /// The quadric of the 10 coefficients.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a NaN or infinite coefficient, or when all ten are 0.
    pub fn new(coefficients: [f64; 10]) -> Result<Self> {
        for c in coefficients {
            finite("quadric", "coefficient", c)?;
        }
        if coefficients.iter().all(|&c| c == 0.0) {
            return Err(Error::InvalidParameter {
                what: "quadric",
                name: "coefficients",
                value: 0.0,
                reason: "not all zero",
            });
        }
        Ok(Self { coefficients })
    }

    /// The symmetric matrix `M` of the quadratic part (`pᵀ M p`), the linear part `l`, the
    /// constant `j`: `f(p) = pᵀ M p + l·p + j`.
    pub fn parts(&self) -> ([[f64; 3]; 3], [f64; 3], f64) {
        let [a, b, c, d, e, f, g, h, i, j] = self.coefficients;
        (
            [
                [a, 0.5 * d, 0.5 * f],
                [0.5 * d, b, 0.5 * e],
                [0.5 * f, 0.5 * e, c],
            ],
            [g, h, i],
            j,
        )
    }
}

impl Implicit for Quadric {
    fn exact_ray(&self, ray: &crate::Ray, t_min: f64) -> Option<Option<crate::RayHit>> {
        Some(crate::ray::ray_quadric(self, ray, t_min))
    }
    fn value(&self, [x, y, z]: [f64; 3]) -> f64 {
        let [a, b, c, d, e, f, g, h, i, j] = self.coefficients;
        x * (a * x + d * y + f * z + g) + y * (b * y + e * z + h) + z * (c * z + i) + j
    }
    fn gradient(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        let [a, b, c, d, e, f, g, h, i, _] = self.coefficients;
        [
            2.0 * a * x + d * y + f * z + g,
            2.0 * b * y + d * x + e * z + h,
            2.0 * c * z + e * y + f * x + i,
        ]
    }
    fn hessian(&self, _: [f64; 3]) -> [[f64; 3]; 3] {
        let [a, b, c, d, e, f, ..] = self.coefficients;
        [[2.0 * a, d, f], [d, 2.0 * b, e], [f, e, 2.0 * c]]
    }
}

/// The sphere as its signed distance `|p − c| − r`: Lipschitz 1, so it can be sphere-traced.
/// At the centre the gradient is taken as `+z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    center: [f64; 3],
    radius: f64,
}

impl Sphere {
    /// The sphere of `center` and `radius`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite centre or a radius that is not > 0.
    pub fn new(center: [f64; 3], radius: f64) -> Result<Self> {
        for c in center {
            finite("sphere", "center", c)?;
        }
        Ok(Self {
            center,
            radius: positive("sphere", "radius", radius)?,
        })
    }
    /// The quadric `|p − c|² − r²` of the same sphere (for the closed-form ray).
    pub fn quadric(&self) -> Quadric {
        let [x, y, z] = self.center;
        let r = self.radius;
        Quadric {
            coefficients: [
                1.0,
                1.0,
                1.0,
                0.0,
                0.0,
                0.0,
                -2.0 * x,
                -2.0 * y,
                -2.0 * z,
                x * x + y * y + z * z - r * r,
            ],
        }
    }
}

impl Implicit for Sphere {
    fn exact_ray(&self, ray: &crate::Ray, t_min: f64) -> Option<Option<crate::RayHit>> {
        // the same zero set as its quadric's
        Some(crate::ray::ray_quadric(&self.quadric(), ray, t_min))
    }
    fn value(&self, p: [f64; 3]) -> f64 {
        norm(sub(p, self.center)) - self.radius
    }
    fn gradient(&self, p: [f64; 3]) -> [f64; 3] {
        let d = sub(p, self.center);
        let n = norm(d);
        if n > 0.0 {
            scale(d, 1.0 / n)
        } else {
            [0.0, 0.0, 1.0]
        }
    }
    fn hessian(&self, p: [f64; 3]) -> [[f64; 3]; 3] {
        let d = sub(p, self.center);
        let n = norm(d);
        let mut m = [[0.0; 3]; 3];
        if n > 0.0 {
            for i in 0..3 {
                for j in 0..3 {
                    let id = if i == j { 1.0 } else { 0.0 };
                    m[i][j] = (id - d[i] * d[j] / (n * n)) / n;
                }
            }
        }
        m
    }
    fn lipschitz(&self) -> Option<f64> {
        Some(1.0)
    }
    fn bounds(&self) -> Option<Bounds> {
        let (c, r) = (self.center, self.radius);
        Some([
            [c[0] - r, c[1] - r, c[2] - r],
            [c[0] + r, c[1] + r, c[2] + r],
        ])
    }
}

/// The ellipsoid `(x/a)² + (y/b)² + (z/c)² − 1` centred at the origin (move it with
/// [`Transformed`](crate::Transformed)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid {
    axes: [f64; 3],
    q: Quadric,
}

impl Ellipsoid {
    /// The ellipsoid of semi-axes `a, b, c`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless all three are finite and > 0.
    pub fn new(a: f64, b: f64, c: f64) -> Result<Self> {
        let axes = [
            positive("ellipsoid", "a", a)?,
            positive("ellipsoid", "b", b)?,
            positive("ellipsoid", "c", c)?,
        ];
        let mut k = [0.0; 10];
        for i in 0..3 {
            k[i] = 1.0 / (axes[i] * axes[i]);
        }
        k[9] = -1.0;
        Ok(Self {
            axes,
            q: Quadric { coefficients: k },
        })
    }
    /// The same surface as a general quadric.
    pub fn quadric(&self) -> Quadric {
        self.q
    }
}

/// The value, gradient and Hessian of a shape stored as its quadric `q`.
macro_rules! quadric_derivatives {
    () => {
        fn value(&self, p: [f64; 3]) -> f64 {
            self.q.value(p)
        }
        fn gradient(&self, p: [f64; 3]) -> [f64; 3] {
            self.q.gradient(p)
        }
        fn hessian(&self, p: [f64; 3]) -> [[f64; 3]; 3] {
            self.q.hessian(p)
        }
    };
}

impl Implicit for Ellipsoid {
    fn exact_ray(&self, ray: &crate::Ray, t_min: f64) -> Option<Option<crate::RayHit>> {
        // the same zero set as its quadric's
        Some(crate::ray::ray_quadric(&self.quadric(), ray, t_min))
    }
    quadric_derivatives!();
    fn bounds(&self) -> Option<Bounds> {
        let a = self.axes;
        Some([[-a[0], -a[1], -a[2]], a])
    }
}

/// The infinite circular cylinder about the z axis as its signed distance
/// `√(x² + y²) − r` (Lipschitz 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    radius: f64,
}

impl Cylinder {
    /// The cylinder of `radius` about the z axis.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `radius` is finite and > 0.
    pub fn new(radius: f64) -> Result<Self> {
        Ok(Self {
            radius: positive("cylinder", "radius", radius)?,
        })
    }
}

impl Implicit for Cylinder {
    fn value(&self, [x, y, _]: [f64; 3]) -> f64 {
        x.hypot(y) - self.radius
    }
    fn gradient(&self, [x, y, _]: [f64; 3]) -> [f64; 3] {
        let r = x.hypot(y);
        if r > 0.0 {
            [x / r, y / r, 0.0]
        } else {
            [1.0, 0.0, 0.0]
        }
    }
    fn hessian(&self, [x, y, _]: [f64; 3]) -> [[f64; 3]; 3] {
        let r = x.hypot(y);
        if r == 0.0 {
            return [[0.0; 3]; 3];
        }
        let r3 = r * r * r;
        [
            [y * y / r3, -x * y / r3, 0.0],
            [-x * y / r3, x * x / r3, 0.0],
            [0.0, 0.0, 0.0],
        ]
    }
    fn lipschitz(&self) -> Option<f64> {
        Some(1.0)
    }
}

/// The double cone `x² + y² − tan²α z²` about the z axis with apex at the origin and
/// half-angle `α` (a quadric; negative inside).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    q: Quadric,
}

impl Cone {
    /// The cone of half-angle `alpha` radians, `0 < α < π/2`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] outside that range.
    pub fn new(alpha: f64) -> Result<Self> {
        if !(alpha > 0.0 && alpha < std::f64::consts::FRAC_PI_2) {
            return Err(Error::InvalidParameter {
                what: "cone",
                name: "alpha",
                value: alpha,
                reason: "must be in (0, π/2)",
            });
        }
        let t = alpha.tan();
        Ok(Self {
            q: Quadric {
                coefficients: [1.0, 1.0, -t * t, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            },
        })
    }
    /// The same surface as a general quadric.
    pub fn quadric(&self) -> Quadric {
        self.q
    }
}

impl Implicit for Cone {
    quadric_derivatives!();
}

/// The torus about the z axis as the quartic `(|p|² + R² − r²)² − 4R²(x² + y²)`, `R > r > 0`
/// (Smith §4.1): exact gradient and Hessian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torus {
    big: f64,
    small: f64,
}

impl Torus {
    /// The torus of major radius `big` and tube radius `small`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `big > small > 0`, both finite.
    pub fn new(big: f64, small: f64) -> Result<Self> {
        let small = positive("torus", "r", small)?;
        let big = positive("torus", "R", big)?;
        if big <= small {
            return Err(Error::InvalidParameter {
                what: "torus",
                name: "R",
                value: big,
                reason: "must be > r (a ring torus)",
            });
        }
        Ok(Self { big, small })
    }

    /// The major radius `R` and the tube radius `r`.
    pub fn radii(&self) -> (f64, f64) {
        (self.big, self.small)
    }
}

impl Implicit for Torus {
    fn exact_ray(&self, ray: &crate::Ray, t_min: f64) -> Option<Option<crate::RayHit>> {
        Some(crate::ray::ray_torus(self, ray, t_min))
    }
    fn value(&self, [x, y, z]: [f64; 3]) -> f64 {
        let (r2, rr2) = (self.big * self.big, self.small * self.small);
        let xy = x * x + y * y;
        let s = xy + z * z + r2 - rr2;
        s * s - 4.0 * r2 * xy
    }
    fn gradient(&self, p: [f64; 3]) -> [f64; 3] {
        let (r2, rr2) = (self.big * self.big, self.small * self.small);
        let s = dot(p, p) + r2 - rr2;
        [
            4.0 * s * p[0] - 8.0 * r2 * p[0],
            4.0 * s * p[1] - 8.0 * r2 * p[1],
            4.0 * s * p[2],
        ]
    }
    fn hessian(&self, p: [f64; 3]) -> [[f64; 3]; 3] {
        let (r2, rr2) = (self.big * self.big, self.small * self.small);
        let s = dot(p, p) + r2 - rr2;
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = 8.0 * p[i] * p[j];
            }
            m[i][i] += 4.0 * s - if i < 2 { 8.0 * r2 } else { 0.0 };
        }
        m
    }
    fn bounds(&self) -> Option<Bounds> {
        let (a, r) = (self.big + self.small, self.small);
        Some([[-a, -a, -r], [a, a, r]])
    }
}

/// Barr's superquadric `(|x/a|^{2/e2} + |y/b|^{2/e2})^{e2/e1} + |z/c|^{2/e1} − 1`: `e1`
/// shapes the z profile, `e2` the horizontal sections (1, 1 is the ellipsoid; small values
/// tend to a box). Exact gradient; the Hessian is the central-difference default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Superquadric {
    axes: [f64; 3],
    e1: f64,
    e2: f64,
}

impl Superquadric {
    /// The superquadric of semi-axes `axes` and exponents `e1`, `e2`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless all are finite and > 0.
    pub fn new(axes: [f64; 3], e1: f64, e2: f64) -> Result<Self> {
        for a in axes {
            positive("superquadric", "axis", a)?;
        }
        Ok(Self {
            axes,
            e1: positive("superquadric", "e1", e1)?,
            e2: positive("superquadric", "e2", e2)?,
        })
    }
}

impl Implicit for Superquadric {
    fn value(&self, [x, y, z]: [f64; 3]) -> f64 {
        let [a, b, c] = self.axes;
        let (p, q) = (2.0 / self.e2, 2.0 / self.e1);
        let u = (x / a).abs().powf(p) + (y / b).abs().powf(p);
        u.powf(self.e2 / self.e1) + (z / c).abs().powf(q) - 1.0
    }
    fn gradient(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        let [a, b, c] = self.axes;
        let (p, q) = (2.0 / self.e2, 2.0 / self.e1);
        let (ax, ay, az) = ((x / a).abs(), (y / b).abs(), (z / c).abs());
        let u = ax.powf(p) + ay.powf(p);
        // d/dx u^{e2/e1} = (2/e1) u^{e2/e1 − 1} |x/a|^{p − 1} sgn(x) / a
        let outer = if u > 0.0 {
            q * u.powf(self.e2 / self.e1 - 1.0)
        } else {
            0.0
        };
        let part = |t: f64, s: f64, len: f64| {
            if t > 0.0 {
                t.powf(p - 1.0) * s.signum() / len
            } else {
                0.0
            }
        };
        let gz = if az > 0.0 {
            q * az.powf(q - 1.0) * z.signum() / c
        } else {
            0.0
        };
        [outer * part(ax, x, a), outer * part(ay, y, b), gz]
    }
    fn bounds(&self) -> Option<Bounds> {
        let a = self.axes;
        Some([[-a[0], -a[1], -a[2]], a])
    }
}

/// The half-space `n·p − d ≤ 0` (`n` normalized on construction): its signed distance,
/// Lipschitz 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    normal: [f64; 3],
    offset: f64,
}

impl Plane {
    /// The plane `normal · p = offset · |normal|` (the normal is normalized, the offset is
    /// the distance from the origin along it).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a zero or non-finite normal or offset.
    pub fn new(normal: [f64; 3], offset: f64) -> Result<Self> {
        let n = norm(normal);
        positive("plane", "|normal|", n)?;
        Ok(Self {
            normal: scale(normal, 1.0 / n),
            offset: finite("plane", "offset", offset)?,
        })
    }
}

impl Implicit for Plane {
    fn value(&self, p: [f64; 3]) -> f64 {
        dot(self.normal, p) - self.offset
    }
    fn gradient(&self, _: [f64; 3]) -> [f64; 3] {
        self.normal
    }
    fn hessian(&self, _: [f64; 3]) -> [[f64; 3]; 3] {
        [[0.0; 3]; 3]
    }
    fn lipschitz(&self) -> Option<f64> {
        Some(1.0)
    }
}

/// The axis-aligned box of `center` and half-extents as its exact signed distance
/// (Lipschitz 1); the gradient is exact wherever the distance is differentiable (inside, the
/// normal of the nearest face, ties to the lowest axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxShape {
    center: [f64; 3],
    half: [f64; 3],
}

impl BoxShape {
    /// The box of `center` and `half_extents`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite centre or a half-extent not > 0.
    pub fn new(center: [f64; 3], half_extents: [f64; 3]) -> Result<Self> {
        for c in center {
            finite("box", "center", c)?;
        }
        for h in half_extents {
            positive("box", "half_extent", h)?;
        }
        Ok(Self {
            center,
            half: half_extents,
        })
    }
    fn q(&self, p: [f64; 3]) -> [f64; 3] {
        let d = sub(p, self.center);
        [
            d[0].abs() - self.half[0],
            d[1].abs() - self.half[1],
            d[2].abs() - self.half[2],
        ]
    }
}

impl Implicit for BoxShape {
    fn value(&self, p: [f64; 3]) -> f64 {
        let q = self.q(p);
        let out = [q[0].max(0.0), q[1].max(0.0), q[2].max(0.0)];
        norm(out) + q[0].max(q[1]).max(q[2]).min(0.0)
    }
    fn gradient(&self, p: [f64; 3]) -> [f64; 3] {
        let q = self.q(p);
        let d = sub(p, self.center);
        let sign = |i: usize| if d[i] < 0.0 { -1.0 } else { 1.0 };
        let out = [q[0].max(0.0), q[1].max(0.0), q[2].max(0.0)];
        let n = norm(out);
        if n > 0.0 {
            return [
                out[0] / n * sign(0),
                out[1] / n * sign(1),
                out[2] / n * sign(2),
            ];
        }
        let mut k = 0;
        for i in 1..3 {
            if q[i] > q[k] {
                k = i;
            }
        }
        let mut g = [0.0; 3];
        g[k] = sign(k);
        g
    }
    fn hessian(&self, p: [f64; 3]) -> [[f64; 3]; 3] {
        let q = self.q(p);
        let out = [q[0].max(0.0), q[1].max(0.0), q[2].max(0.0)];
        let n = norm(out);
        let mut m = [[0.0; 3]; 3];
        if n > 0.0 {
            let d = sub(p, self.center);
            let s = |i: usize| if d[i] < 0.0 { -1.0 } else { 1.0 };
            let g = [out[0] / n * s(0), out[1] / n * s(1), out[2] / n * s(2)];
            for i in 0..3 {
                for j in 0..3 {
                    let a = if i == j && q[i] > 0.0 { 1.0 } else { 0.0 };
                    let b = if q[i] > 0.0 && q[j] > 0.0 {
                        g[i] * g[j]
                    } else {
                        0.0
                    };
                    m[i][j] = (a - b) / n;
                }
            }
        }
        m
    }
    fn lipschitz(&self) -> Option<f64> {
        Some(1.0)
    }
    fn bounds(&self) -> Option<Bounds> {
        let (c, h) = (self.center, self.half);
        Some([
            [c[0] - h[0], c[1] - h[1], c[2] - h[2]],
            [c[0] + h[0], c[1] + h[1], c[2] + h[2]],
        ])
    }
}
