//! Built-in surfaces with their exact derivatives: plane, sphere, ellipsoid, torus,
//! cylinder, cone, helicoid, catenoid, Enneper's surface, Monge patches `z = f(x, y)` and
//! surfaces of revolution of a [`Curve`].
//!
//! Every parametrisation is written out on its type. The closed ones (sphere, ellipsoid,
//! torus) and the tubes (cylinder, cone, catenoid) have `S_u × S_v` pointing **outward**
//! (away from the axis or centre), so a sphere has `H = +1/r`; the formulas extend beyond the
//! domain, and evaluation there is allowed.

use std::f64::consts::{PI, TAU};

use crate::curve::Curve;
use crate::curves::{finite_param, positive};
use crate::error::Error;
use crate::surface::{
    Domain, DomainEdge, LocalGeometry, Surface, SurfaceDerivatives, known_geometry,
    singular_geometry,
};
use crate::vec::norm;

/// The square `z = 0`, `S(u, v) = (u, v, 0)`, `(u, v) ∈ [−a, a]²`; normal `+z`, every
/// curvature 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    a: f64,
}

impl Plane {
    /// The square of half-width `a`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `a` is finite and > 0.
    pub fn new(a: f64) -> Result<Self, Error> {
        Ok(Self {
            a: positive("plane", "a", a)?,
        })
    }
}

impl Surface for Plane {
    fn domain(&self) -> Domain {
        Domain::rect([-self.a, self.a], [-self.a, self.a])
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        SurfaceDerivatives {
            point: [u, v, 0.0],
            du: [1.0, 0.0, 0.0],
            dv: [0.0, 1.0, 0.0],
            ..Default::default()
        }
    }
}

/// The ellipsoid `S(θ, φ) = (a sin θ cos φ, b sin θ sin φ, c cos θ)`, `u = θ ∈ [0, π]` (polar
/// angle from `+z`), `v = φ ∈ [0, 2π]` (azimuth, periodic); the edges `θ = 0, π` collapse to
/// the poles `(0, 0, ±c)`, where the exact limit is returned: normal `±z`, principal
/// curvatures `c/a²` and `c/b²` along x and y. Outward normal. With `a = b = c = r` the
/// sphere (Smith's and Laga's spherical coordinates), `K = 1/(a²b²c² h⁴)` with
/// `h² = x²/a⁴ + y²/b⁴ + z²/c⁴`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid {
    r: [f64; 3],
}

impl Ellipsoid {
    /// The ellipsoid of semi-axes `a`, `b`, `c` along x, y, z.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless all three are finite and > 0.
    pub fn new(a: f64, b: f64, c: f64) -> Result<Self, Error> {
        Ok(Self {
            r: [
                positive("ellipsoid", "a", a)?,
                positive("ellipsoid", "b", b)?,
                positive("ellipsoid", "c", c)?,
            ],
        })
    }

    /// The sphere of radius `r`: `k1 = k2 = H = 1/r`, `K = 1/r²` everywhere, the poles
    /// included.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `r` is finite and > 0.
    pub fn sphere(r: f64) -> Result<Self, Error> {
        let r = positive("sphere", "r", r)?;
        Ok(Self { r: [r; 3] })
    }

    /// The semi-axes `[a, b, c]`.
    pub fn semi_axes(&self) -> [f64; 3] {
        self.r
    }
}

impl Surface for Ellipsoid {
    fn domain(&self) -> Domain {
        Domain {
            u: [0.0, PI],
            v: [0.0, TAU],
            periodic_u: false,
            periodic_v: true,
            collapsed: [true, true, false, false],
        }
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let [a, b, c] = self.r;
        let (st, ct) = u.sin_cos();
        let (sp, cp) = v.sin_cos();
        SurfaceDerivatives {
            point: [a * st * cp, b * st * sp, c * ct],
            du: [a * ct * cp, b * ct * sp, -c * st],
            dv: [-a * st * sp, b * st * cp, 0.0],
            duu: [-a * st * cp, -b * st * sp, -c * ct],
            duv: [-a * ct * sp, b * ct * cp, 0.0],
            dvv: [-a * st * cp, -b * st * sp, 0.0],
        }
    }
    /// At the poles (the only singular points): normal `±z` (the sign of `cos θ`), `k` = `c/a²`
    /// along x and `c/b²` along y, the larger being `k1`.
    fn exact_limit(&self, u: f64, v: f64) -> Option<LocalGeometry> {
        let [a, b, c] = self.r;
        let d = self.derivatives(u, v);
        let s = if u.cos() >= 0.0 { 1.0 } else { -1.0 };
        let (kx, ky) = (c / (a * a), c / (b * b));
        let (k, d1) = if kx >= ky {
            ((kx, ky), [1.0, 0.0, 0.0])
        } else {
            ((ky, kx), [0.0, 1.0, 0.0])
        };
        Some(known_geometry(&d, [0.0, 0.0, s], k, d1))
    }
}

/// The torus `S(u, v) = ((R + r cos v) cos u, (R + r cos v) sin u, r sin v)`, `u` around the
/// z axis, `v` around the tube, both in `[0, 2π]` and periodic; outward normal;
/// `K = cos v / (r (R + r cos v))`, `H = (R + 2r cos v) / (2r (R + r cos v))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torus {
    big: f64,
    small: f64,
}

impl Torus {
    /// The ring torus of major radius `R` and minor radius `r`, `R > r > 0`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless both are finite and `R > r > 0` (a horn or spindle
    /// torus has singular points the parametrisation cannot resolve).
    pub fn new(big: f64, small: f64) -> Result<Self, Error> {
        let small = positive("torus", "r", small)?;
        let big = positive("torus", "R", big)?;
        if big <= small {
            return Err(Error::InvalidParameter {
                object: "torus".into(),
                name: "R".into(),
                value: big,
                reason: format!("must exceed r = {small}"),
            });
        }
        Ok(Self { big, small })
    }
}

impl Surface for Torus {
    fn domain(&self) -> Domain {
        Domain {
            u: [0.0, TAU],
            v: [0.0, TAU],
            periodic_u: true,
            periodic_v: true,
            collapsed: [false; 4],
        }
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let (big, r) = (self.big, self.small);
        let (su, cu) = u.sin_cos();
        let (sv, cv) = v.sin_cos();
        let w = big + r * cv;
        SurfaceDerivatives {
            point: [w * cu, w * su, r * sv],
            du: [-w * su, w * cu, 0.0],
            dv: [-r * sv * cu, -r * sv * su, r * cv],
            duu: [-w * cu, -w * su, 0.0],
            duv: [r * sv * su, -r * sv * cu, 0.0],
            dvv: [-r * cv * cu, -r * cv * su, -r * sv],
        }
    }
}

/// The cylinder `S(u, v) = (r cos u, r sin u, v)`, `u ∈ [0, 2π]` periodic, `v ∈ [0, h]`;
/// outward normal, `k1 = 1/r`, `k2 = 0`, `H = 1/(2r)`, `K = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    r: f64,
    h: f64,
}

impl Cylinder {
    /// The cylinder of radius `r` and height `h`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless both are finite and > 0.
    pub fn new(r: f64, h: f64) -> Result<Self, Error> {
        Ok(Self {
            r: positive("cylinder", "r", r)?,
            h: positive("cylinder", "h", h)?,
        })
    }
}

impl Surface for Cylinder {
    fn domain(&self) -> Domain {
        Domain {
            u: [0.0, TAU],
            v: [0.0, self.h],
            periodic_u: true,
            periodic_v: false,
            collapsed: [false; 4],
        }
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let r = self.r;
        let (s, c) = u.sin_cos();
        SurfaceDerivatives {
            point: [r * c, r * s, v],
            du: [-r * s, r * c, 0.0],
            dv: [0.0, 0.0, 1.0],
            duu: [-r * c, -r * s, 0.0],
            ..Default::default()
        }
    }
}

/// The cone `S(u, v) = (r v cos u, r v sin u, h v)` with its apex at the origin, radius `r` at
/// height `h`: `u ∈ [0, 2π]` periodic, `v ∈ [0, 1]`, the edge `v = 0` collapsed to the apex.
/// Outward (away from the axis) normal `(h cos u, h sin u, −r)/√(r² + h²)`; `k1 = h/(r v
/// √(r² + h²))`, `k2 = 0`, `K = 0`. The apex has no tangent plane: its geometry is
/// [`Regularity::Singular`](crate::surface::Regularity::Singular) with the normal of the
/// generator `u` (the limit along it) and NaN curvatures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    r: f64,
    h: f64,
}

impl Cone {
    /// The cone of base radius `r` and height `h`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless both are finite and > 0.
    pub fn new(r: f64, h: f64) -> Result<Self, Error> {
        Ok(Self {
            r: positive("cone", "r", r)?,
            h: positive("cone", "h", h)?,
        })
    }
}

impl Surface for Cone {
    fn domain(&self) -> Domain {
        Domain {
            u: [0.0, TAU],
            v: [0.0, 1.0],
            periodic_u: true,
            periodic_v: false,
            collapsed: [false, false, true, false],
        }
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let (r, h) = (self.r, self.h);
        let (s, c) = u.sin_cos();
        SurfaceDerivatives {
            point: [r * v * c, r * v * s, h * v],
            du: [-r * v * s, r * v * c, 0.0],
            dv: [r * c, r * s, h],
            duu: [-r * v * c, -r * v * s, 0.0],
            duv: [-r * s, r * c, 0.0],
            dvv: [0.0; 3],
        }
    }
    fn exact_limit(&self, u: f64, v: f64) -> Option<LocalGeometry> {
        let (r, h) = (self.r, self.h);
        let (s, c) = u.sin_cos();
        let l = r.hypot(h);
        Some(singular_geometry(
            &self.derivatives(u, v),
            [h * c / l, h * s / l, -r / l],
        ))
    }
}

/// The helicoid `S(u, v) = (u cos v, u sin v, c v)`, `u ∈ [−r, r]`, `v ∈ [−π, π]`: a minimal
/// surface (`H = 0`), `K = −c²/(c² + u²)²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Helicoid {
    c: f64,
    r: f64,
}

impl Helicoid {
    /// The helicoid of rise `c` per radian (non-zero, either sign) and half-width `r`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `c` is finite and non-zero and `r` finite and > 0.
    pub fn new(c: f64, r: f64) -> Result<Self, Error> {
        let c = finite_param("helicoid", "c", c)?;
        if c == 0.0 {
            return Err(Error::InvalidParameter {
                object: "helicoid".into(),
                name: "c".into(),
                value: c,
                reason: "must be non-zero (c = 0 is a doubly covered plane)".into(),
            });
        }
        Ok(Self {
            c,
            r: positive("helicoid", "r", r)?,
        })
    }
}

impl Surface for Helicoid {
    fn domain(&self) -> Domain {
        Domain::rect([-self.r, self.r], [-PI, PI])
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let (s, co) = v.sin_cos();
        SurfaceDerivatives {
            point: [u * co, u * s, self.c * v],
            du: [co, s, 0.0],
            dv: [-u * s, u * co, self.c],
            duu: [0.0; 3],
            duv: [-s, co, 0.0],
            dvv: [-u * co, -u * s, 0.0],
        }
    }
}

/// The catenoid `S(u, v) = (c cosh(v/c) cos u, c cosh(v/c) sin u, v)`, `u ∈ [0, 2π]`
/// periodic, `v ∈ [−h/2, h/2]`: a minimal surface (`H = 0`), `K = −1/(c² cosh⁴(v/c))`, normal
/// away from the axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Catenoid {
    c: f64,
    h: f64,
}

impl Catenoid {
    /// The catenoid of waist radius `c` and height `h`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless both are finite and > 0.
    pub fn new(c: f64, h: f64) -> Result<Self, Error> {
        Ok(Self {
            c: positive("catenoid", "c", c)?,
            h: positive("catenoid", "h", h)?,
        })
    }
}

impl Surface for Catenoid {
    fn domain(&self) -> Domain {
        Domain {
            u: [0.0, TAU],
            v: [-0.5 * self.h, 0.5 * self.h],
            periodic_u: true,
            periodic_v: false,
            collapsed: [false; 4],
        }
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let c = self.c;
        let (ch, sh) = ((v / c).cosh(), (v / c).sinh());
        let (s, co) = u.sin_cos();
        SurfaceDerivatives {
            point: [c * ch * co, c * ch * s, v],
            du: [-c * ch * s, c * ch * co, 0.0],
            dv: [sh * co, sh * s, 1.0],
            duu: [-c * ch * co, -c * ch * s, 0.0],
            duv: [-sh * s, sh * co, 0.0],
            dvv: [ch * co / c, ch * s / c, 0.0],
        }
    }
}

/// Enneper's surface `S(u, v) = (u − u³/3 + u v², v − v³/3 + v u², u² − v²)`,
/// `(u, v) ∈ [−r, r]²`: a minimal surface (`H = 0`), `K = −4/(1 + u² + v²)⁴`, conformal
/// (`E = G = (1 + u² + v²)²`, `F = 0`). Self-intersecting for `r > √3`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Enneper {
    r: f64,
}

impl Enneper {
    /// Enneper's surface over `[−r, r]²`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `r` is finite and > 0.
    pub fn new(r: f64) -> Result<Self, Error> {
        Ok(Self {
            r: positive("enneper", "r", r)?,
        })
    }
}

impl Surface for Enneper {
    fn domain(&self) -> Domain {
        Domain::rect([-self.r, self.r], [-self.r, self.r])
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let (u2, v2) = (u * u, v * v);
        SurfaceDerivatives {
            point: [
                u - u2 * u / 3.0 + u * v2,
                v - v2 * v / 3.0 + v * u2,
                u2 - v2,
            ],
            du: [1.0 - u2 + v2, 2.0 * u * v, 2.0 * u],
            dv: [2.0 * u * v, 1.0 - v2 + u2, -2.0 * v],
            duu: [-2.0 * u, 2.0 * v, 2.0],
            duv: [2.0 * v, 2.0 * u, 0.0],
            dvv: [2.0 * u, -2.0 * v, -2.0],
        }
    }
}

/// The values of a height function and its partial derivatives at `(x, y)`:
/// `[f, f_x, f_y, f_xx, f_xy, f_yy]`.
pub type HeightJet = [f64; 6];

/// A Monge patch (height field) `S(x, y) = (x, y, f(x, y))` over a rectangle, from a closure
/// returning `f` with its derivatives to second order ([`HeightJet`]). Normal
/// `(−f_x, −f_y, 1)/√(1 + f_x² + f_y²)` (upward); `K = (f_xx f_yy − f_xy²)/(1 + f_x² + f_y²)²`.
/// Never singular. The closure is trusted to be consistent (its derivatives those of its
/// `f`) and is evaluated outside the rectangle when asked.
pub struct MongePatch<F> {
    f: F,
    domain: Domain,
}

impl<F: Fn(f64, f64) -> HeightJet> MongePatch<F> {
    /// The patch of `f` over `[x0, x1] × [y0, y1]`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless the bounds are finite with `x0 < x1`, `y0 < y1`.
    pub fn new(f: F, x: [f64; 2], y: [f64; 2]) -> Result<Self, Error> {
        let x = crate::curves::interval("Monge patch", x[0], x[1])?;
        let y = crate::curves::interval("Monge patch", y[0], y[1])?;
        Ok(Self {
            f,
            domain: Domain::rect(x, y),
        })
    }
}

impl<F: Fn(f64, f64) -> HeightJet> Surface for MongePatch<F> {
    fn domain(&self) -> Domain {
        self.domain
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let [f, fx, fy, fxx, fxy, fyy] = (self.f)(u, v);
        SurfaceDerivatives {
            point: [u, v, f],
            du: [1.0, 0.0, fx],
            dv: [0.0, 1.0, fy],
            duu: [0.0, 0.0, fxx],
            duv: [0.0, 0.0, fxy],
            dvv: [0.0, 0.0, fyy],
        }
    }
}

impl<F> std::fmt::Debug for MongePatch<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MongePatch")
            .field("domain", &self.domain)
            .finish_non_exhaustive()
    }
}

/// The surface of revolution of a profile curve about the z axis: the profile is the
/// curve's `(x(t), y(t))` read as (distance from the axis ρ, height z) — its z coordinate is
/// ignored — and `S(t, φ) = (ρ(t) cos φ, ρ(t) sin φ, z(t))`, `u = t` on the curve's domain
/// (periodic when the curve is closed), `v = φ ∈ [0, 2π]` periodic.
///
/// The normal `S_u × S_v = ρ (−z′ cos φ, −z′ sin φ, ρ′)` points away from the axis where the
/// profile runs downward (`z′ < 0`) at `ρ > 0`: a profile from the north pole to the south
/// pole, `(r sin t, r cos t)`, gives the sphere with its outward normal. An end of the
/// profile on the axis (`|ρ| ≤ 1e-12 · |(ρ, z)|`) is a collapsed edge, where the geometry
/// is the approach limit.
#[derive(Clone, Debug)]
pub struct Revolution<C> {
    profile: C,
}

impl<C: Curve> Revolution<C> {
    /// The surface of revolution of `profile`.
    pub fn new(profile: C) -> Self {
        Self { profile }
    }

    /// The profile curve.
    pub fn profile(&self) -> &C {
        &self.profile
    }

    fn on_axis(&self, t: f64) -> bool {
        let p = self.profile.point(t);
        p[0].abs() <= 1e-12 * norm([p[0], p[1], 0.0])
    }
}

impl<C: Curve> Surface for Revolution<C> {
    fn domain(&self) -> Domain {
        let [t0, t1] = self.profile.domain();
        let mut collapsed = [false; 4];
        collapsed[DomainEdge::UMin as usize] = self.on_axis(t0);
        collapsed[DomainEdge::UMax as usize] = self.on_axis(t1);
        Domain {
            u: [t0, t1],
            v: [0.0, TAU],
            periodic_u: self.profile.is_closed(),
            periodic_v: true,
            collapsed,
        }
    }
    fn derivatives(&self, u: f64, v: f64) -> SurfaceDerivatives {
        let c = self.profile.derivatives(u);
        let (s, co) = v.sin_cos();
        let (x, x1, x2) = (c.point[0], c.d1[0], c.d2[0]);
        SurfaceDerivatives {
            point: [x * co, x * s, c.point[1]],
            du: [x1 * co, x1 * s, c.d1[1]],
            dv: [-x * s, x * co, 0.0],
            duu: [x2 * co, x2 * s, c.d2[1]],
            duv: [-x1 * s, x1 * co, 0.0],
            dvv: [-x * co, -x * s, 0.0],
        }
    }
}
