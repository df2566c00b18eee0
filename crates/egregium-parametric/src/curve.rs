//! The [`Curve`] trait: a parametric space curve `r(t)` with derivatives up to third order,
//! and what follows from them (Laga §2.1.1): unit tangent, the Frenet–Serret frame,
//! curvature, torsion, arc length, the inverse map `s → t` and arc-length resampling.
//!
//! # Conventions
//! - `κ = |r′ × r″| / |r′|³ ≥ 0`, `τ = (r′ × r″) · r‴ / |r′ × r″|²` (positive for a
//!   right-handed helix `(a cos t, a sin t, b t)` with `b > 0`).
//! - `T = r′/|r′|`, `B = (r′ × r″)/|r′ × r″|`, `N = B × T`: `(T, N, B)` is right-handed and `N`
//!   points to the centre of curvature.
//! - Where `r′ = 0` (a stationary point) the tangent, curvature and everything else are
//!   undefined: [`Frenet::tangent`] and [`Frenet::curvature`] are `None`.
//! - Where `|r′ × r″| ≤ 8ε · |r′| · |r″|` (`ε` the f64 machine epsilon: `r″` vanishes or is
//!   parallel to `r′` to rounding, so `κ = 0` to rounding, as on a line or at an inflection)
//!   `N`, `B` and `τ` are undefined: `None`, and `κ` is reported as exactly 0.
//! - Arc length `s(t) = ∫_{t0}^{t} |r′|` from the start `t0` of the domain, by adaptive
//!   Gauss–Kronrod ([`crate::quadrature`]) to 1e-13 relative.

use crate::error::Error;
use crate::quadrature::{Quadrature, QuadratureOptions, integrate};
use crate::vec::{cross, dot, norm, scale, unit};

/// The most samples [`Curve::resample_by_arc_length`] produces (10⁷), so that a count from
/// user input cannot ask for unbounded memory.
pub const MAX_CURVE_SAMPLES: usize = 10_000_000;

/// A point of a curve and its first three derivatives with respect to the parameter.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct CurveDerivatives {
    /// `r(t)`.
    pub point: [f64; 3],
    /// `r′(t)`.
    pub d1: [f64; 3],
    /// `r″(t)`.
    pub d2: [f64; 3],
    /// `r‴(t)`.
    pub d3: [f64; 3],
}

/// The Frenet–Serret frame and the curvature and torsion at one parameter (see the module's
/// conventions for where each part is undefined).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frenet {
    /// `r(t)`.
    pub point: [f64; 3],
    /// Unit tangent `T`; `None` at a stationary point (`r′ = 0`).
    pub tangent: Option<[f64; 3]>,
    /// Principal normal `N = B × T`, towards the centre of curvature; `None` where `κ = 0` or
    /// at a stationary point.
    pub normal: Option<[f64; 3]>,
    /// Binormal `B = (r′ × r″)/|r′ × r″|`; `None` where `N` is.
    pub binormal: Option<[f64; 3]>,
    /// `κ = |r′ × r″| / |r′|³ ≥ 0` (exactly 0 where `N` is undefined); `None` at a stationary
    /// point.
    pub curvature: Option<f64>,
    /// `τ = (r′ × r″)·r‴ / |r′ × r″|²`; `None` where `N` is undefined.
    pub torsion: Option<f64>,
}

/// One sample of [`Curve::resample_by_arc_length`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArcSample {
    /// The parameter.
    pub t: f64,
    /// Arc length from the start of the domain.
    pub s: f64,
    /// `r(t)`.
    pub point: [f64; 3],
}

/// A parametric curve `r: [t0, t1] → R³` with continuous derivatives up to third order on
/// its domain (piecewise curves such as splines may have jumps in `r‴` or `r″` at their
/// knots: the one-sided value of the segment containing `t` is returned there).
///
/// Implementors provide [`domain`](Self::domain) and [`derivatives`](Self::derivatives); the
/// differential geometry is provided on top. Evaluation outside the domain is allowed where
/// the formula extends (analytic curves) and clamps to the domain otherwise (splines,
/// polylines); each implementor documents which.
pub trait Curve {
    /// The parameter interval `[t0, t1]`, `t0 < t1`.
    fn domain(&self) -> [f64; 2];

    /// `r` and its first three derivatives at `t`.
    fn derivatives(&self, t: f64) -> CurveDerivatives;

    /// Whether `r(t0) = r(t1)` by construction (a circle, a closed polyline): samplers then
    /// do not repeat the end point.
    fn is_closed(&self) -> bool {
        false
    }

    /// The smallest parameter greater than `t` strictly inside the domain where some
    /// derivative up to the third may jump (a knot of a piecewise curve), or `None`. Arc
    /// lengths are integrated piece by piece between these breaks: quadrature across a jump
    /// in a derivative of `|r′|` loses accuracy that its error estimate need not show.
    /// Smooth curves keep the default, `None`.
    fn next_break(&self, t: f64) -> Option<f64> {
        let _ = t;
        None
    }

    /// `r(t)`.
    fn point(&self, t: f64) -> [f64; 3] {
        self.derivatives(t).point
    }

    /// The Frenet–Serret frame, curvature and torsion at `t` (see the module's conventions).
    fn frenet(&self, t: f64) -> Frenet {
        frenet_of(&self.derivatives(t))
    }

    /// `κ(t)`, `None` at a stationary point (see [`Frenet::curvature`]).
    fn curvature(&self, t: f64) -> Option<f64> {
        self.frenet(t).curvature
    }

    /// `τ(t)`, `None` where the normal is undefined (see [`Frenet::torsion`]).
    fn torsion(&self, t: f64) -> Option<f64> {
        self.frenet(t).torsion
    }

    /// Arc length `∫_a^b |r′(t)| dt` (negative when `b < a`), to 1e-13 relative by adaptive
    /// Gauss–Kronrod; see [`arc_length_with`](Self::arc_length_with) for the error estimate.
    fn arc_length(&self, a: f64, b: f64) -> f64 {
        self.arc_length_with(a, b, &QuadratureOptions::default())
            .value
    }

    /// [`arc_length`](Self::arc_length) with explicit tolerances, returning the estimate
    /// and whether it converged (piece by piece between [`next_break`](Self::next_break)s:
    /// the values, errors and evaluations are summed, `converged` is that of all pieces).
    fn arc_length_with(&self, a: f64, b: f64, opts: &QuadratureOptions) -> Quadrature {
        let (lo, hi, sign) = if b < a { (b, a, -1.0) } else { (a, b, 1.0) };
        let speed = |t: f64| norm(self.derivatives(t).d1);
        let mut total = Quadrature {
            value: 0.0,
            error: 0.0,
            evaluations: 0,
            converged: true,
        };
        let mut sum = egregium_core::sum::Sum::default();
        let mut t = lo;
        while t < hi {
            let next = self
                .next_break(t)
                .filter(|&k| k > t && k < hi)
                .unwrap_or(hi);
            let q = integrate(speed, t, next, opts);
            sum.add(q.value);
            total.error += q.error;
            total.evaluations += q.evaluations;
            total.converged &= q.converged;
            t = next;
        }
        total.value = sign * sum.value();
        total
    }

    /// The length of the whole domain.
    fn length(&self) -> f64 {
        let [t0, t1] = self.domain();
        self.arc_length(t0, t1)
    }

    /// The parameter `t` at arc length `s` from the start of the domain: the inverse of
    /// `s(t) = ∫_{t0}^t |r′|`, by Newton's method on `s(t) − s` safeguarded by bisection
    /// (converges at stationary points too, where Newton alone would not).
    ///
    /// # Errors
    /// [`Error::ArcLengthOutOfRange`] when `s` is not in `[0, length]` (or not finite).
    fn parameter_at_length(&self, s: f64) -> Result<f64, Error> {
        let [t0, t1] = self.domain();
        let length = self.length();
        if !(0.0..=length).contains(&s) {
            return Err(Error::ArcLengthOutOfRange { s, length });
        }
        Ok(solve_length(self, (t0, 0.0), (t1, length), s))
    }

    /// `n` samples equally spaced in arc length from the start to the end of the domain
    /// (both included for an open curve; for a closed one the end, equal to the start, is
    /// left out and the spacing is `length / n`). Each parameter is found by Newton from
    /// the previous one, integrating only the new piece, so the cost is O(n).
    ///
    /// # Errors
    /// [`Error::InvalidCount`] when `n` is below 2 (open) or 1 (closed), or above
    /// [`MAX_CURVE_SAMPLES`].
    fn resample_by_arc_length(&self, n: usize) -> Result<Vec<ArcSample>, Error> {
        let closed = self.is_closed();
        let min = if closed { 1 } else { 2 };
        if n < min || n > MAX_CURVE_SAMPLES {
            return Err(Error::InvalidCount {
                what: "samples",
                value: n,
                reason: format!("must be in {min}..={MAX_CURVE_SAMPLES}"),
            });
        }
        let [t0, t1] = self.domain();
        let length = self.length();
        let steps = if closed { n } else { n - 1 };
        let mut out = Vec::with_capacity(n);
        out.push(ArcSample {
            t: t0,
            s: 0.0,
            point: self.point(t0),
        });
        let mut prev = (t0, 0.0);
        for k in 1..n {
            let s = if !closed && k == n - 1 {
                length
            } else {
                length * k as f64 / steps as f64
            };
            let t = if !closed && k == n - 1 {
                t1
            } else {
                solve_length(self, prev, (t1, length), s)
            };
            prev = (t, s);
            out.push(ArcSample {
                t,
                s,
                point: self.point(t),
            });
        }
        Ok(out)
    }
}

/// The Frenet frame from the derivatives (the module's conventions).
pub fn frenet_of(d: &CurveDerivatives) -> Frenet {
    let speed = norm(d.d1);
    let mut out = Frenet {
        point: d.point,
        tangent: None,
        normal: None,
        binormal: None,
        curvature: None,
        torsion: None,
    };
    let Some(t) = unit(d.d1) else {
        return out;
    };
    out.tangent = Some(t);
    let c = cross(d.d1, d.d2);
    let cn = norm(c);
    if cn <= 8.0 * f64::EPSILON * speed * norm(d.d2) || cn == 0.0 {
        out.curvature = Some(0.0);
        return out;
    }
    let b = scale(c, 1.0 / cn);
    out.curvature = Some(cn / (speed * speed * speed));
    out.binormal = Some(b);
    out.normal = Some(cross(b, t));
    out.torsion = Some(dot(c, d.d3) / (cn * cn));
    out
}

/// The `t` in `[lo.0, hi.0]` with `s(t) = s`, given `s(lo.0) = lo.1` and `s(hi.0) = hi.1`
/// (`lo.1 ≤ s ≤ hi.1`): Newton steps from the linear guess, each integrating from the
/// nearest point known, kept inside the bracket by bisection.
fn solve_length<C: Curve + ?Sized>(c: &C, lo: (f64, f64), hi: (f64, f64), s: f64) -> f64 {
    let (mut a, mut b) = (lo, hi);
    if s <= a.1 {
        return a.0;
    }
    if s >= b.1 {
        return b.0;
    }
    let opts = QuadratureOptions::default();
    let mut t = a.0 + (b.0 - a.0) * ((s - a.1) / (b.1 - a.1));
    for _ in 0..200 {
        // s(t) from the bracket end nearer to t.
        let st = if t - a.0 <= b.0 - t {
            a.1 + c.arc_length_with(a.0, t, &opts).value
        } else {
            b.1 - c.arc_length_with(t, b.0, &opts).value
        };
        let f = st - s;
        if f == 0.0 {
            return t;
        }
        if f < 0.0 {
            a = (t, st);
        } else {
            b = (t, st);
        }
        let speed = norm(c.derivatives(t).d1);
        let newton = t - f / speed;
        // Converged when s is met to 1e-15 of the total length or the Newton step is at
        // the rounding level of t: the (bracketed) Newton point is the answer.
        let tiny = 4.0 * f64::EPSILON * t.abs().max(b.0.abs()).max(a.0.abs());
        if f.abs() <= 1e-15 * hi.1.abs() || (newton - t).abs() <= tiny {
            return if newton.is_finite() {
                newton.clamp(a.0, b.0)
            } else {
                t
            };
        }
        t = if newton.is_finite() && newton > a.0 && newton < b.0 {
            newton
        } else {
            0.5 * (a.0 + b.0)
        };
    }
    t
}
