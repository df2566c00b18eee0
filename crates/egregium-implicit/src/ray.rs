//! Ray casting of implicit surfaces: the closed form for quadrics, sphere tracing for
//! fields with a Lipschitz bound.

use crate::error::{Error, Result, finite};
use crate::vec::{add, dot, mat_vec, norm, scale};
use crate::{Implicit, Quadric};

/// A ray `o + t d`, `t ≥ 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin.
    pub origin: [f64; 3],
    /// Direction (any non-zero length; `t` is in its units).
    pub direction: [f64; 3],
}

impl Ray {
    /// The ray from `origin` along `direction`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite coordinate or a zero direction.
    pub fn new(origin: [f64; 3], direction: [f64; 3]) -> Result<Self> {
        for c in origin.iter().chain(direction.iter()) {
            finite("ray", "coordinate", *c)?;
        }
        if norm(direction) == 0.0 {
            return Err(Error::InvalidParameter {
                what: "ray",
                name: "direction",
                value: 0.0,
                reason: "must be non-zero",
            });
        }
        Ok(Self { origin, direction })
    }
    /// `o + t d`.
    pub fn at(&self, t: f64) -> [f64; 3] {
        add(self.origin, scale(self.direction, t))
    }
}

/// Where a ray meets a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// The ray parameter.
    pub t: f64,
    /// The point.
    pub point: [f64; 3],
    /// Whether the ray only touches the surface there (a double root: tangent).
    pub tangent: bool,
}

/// The first intersection of `ray` with the quadric at `t ≥ t_min`: substituting the ray
/// gives `A t² + B t + C` with `A = dᵀMd`, `B = 2 dᵀMo + l·d`, `C = f(o)`; Smith's three
/// cases are the sign of `Δ = B² − 4AC` (miss, tangent, two hits). The roots are taken in
/// the stable form `q = −(B + sgn(B)√Δ)/2`, `t = q/A` and `C/q` (no cancellation), a
/// vanishing `A` leaves the linear root `−C/B`. `Δ` within `4 ε (B² + 4|AC|)` of zero counts
/// as a tangent (the double root `−B/2A`).
pub fn ray_quadric(q: &Quadric, ray: &Ray, t_min: f64) -> Option<RayHit> {
    let (m, l, _) = q.parts();
    let (o, d) = (ray.origin, ray.direction);
    let md = mat_vec(&m, d);
    let a = dot(d, md);
    let b = 2.0 * dot(o, md) + dot(l, d);
    let c = q.value(o);
    let scale_ad = a
        .abs()
        .max(dot(d, d) * m.iter().flatten().fold(0.0f64, |x, y| x.max(y.abs())));
    let mut roots = [f64::NAN; 2];
    let mut tangent = false;
    if a.abs() <= 1e-14 * scale_ad || a == 0.0 {
        if b != 0.0 {
            roots[0] = -c / b;
        }
    } else {
        let disc = b * b - 4.0 * a * c;
        let tol = 4.0 * f64::EPSILON * (b * b + 4.0 * (a * c).abs());
        if disc.abs() <= tol {
            roots[0] = -b / (2.0 * a);
            tangent = true;
        } else if disc > 0.0 {
            let sq = disc.sqrt();
            let qq = -0.5 * (b + if b >= 0.0 { sq } else { -sq });
            roots = [qq / a, c / qq];
            if roots[0] > roots[1] {
                roots.swap(0, 1);
            }
        }
    }
    roots
        .into_iter()
        .filter(|t| t.is_finite() && *t >= t_min)
        .min_by(|x, y| x.total_cmp(y))
        .map(|t| RayHit {
            t,
            point: ray.at(t),
            tangent,
        })
}

/// Sphere tracing (Hart 1996) of a field with a global Lipschitz bound `L`: from `t = 0`,
/// step by `f / (L |d|)` (a step that cannot cross the surface) until `f < tol` or
/// `t > t_max` or `max_steps` steps. The ray must start outside (`f > 0`); `None` on a
/// miss, or when the field has no Lipschitz bound.
pub fn sphere_trace(
    field: &(impl Implicit + ?Sized),
    ray: &Ray,
    t_max: f64,
    tol: f64,
    max_steps: usize,
) -> Option<RayHit> {
    let l = field.lipschitz()? * norm(ray.direction);
    let mut t = 0.0;
    for _ in 0..max_steps {
        let p = ray.at(t);
        let f = field.value(p);
        if f.is_nan() {
            return None;
        }
        if f < tol {
            return Some(RayHit {
                t,
                point: p,
                tangent: false,
            });
        }
        t += f / l;
        if t > t_max {
            return None;
        }
    }
    None
}
