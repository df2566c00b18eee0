//! Built-in curves: line, circle, ellipse, helix, and the cubic Bézier and uniform cubic
//! B-spline curves in the matrix form of Smith §4.1 (`c(t) = T M G`, [`crate::cubic`]).
//!
//! Every analytic built-in is valid for any real `t` (its formula extends beyond the
//! domain); the spline curves clamp `t` to their domain.

use std::f64::consts::TAU;

use crate::cubic::{BEZIER, BSPLINE, blend, power_rows, row_times};
use crate::curve::{Curve, CurveDerivatives};
use crate::error::Error;
use crate::vec::{axpy, finite};

/// Checks that a named parameter is finite and positive.
pub(crate) fn positive(object: &str, name: &str, value: f64) -> Result<f64, Error> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            object: object.to_string(),
            name: name.to_string(),
            value,
            reason: "must be finite and > 0".to_string(),
        })
    }
}

/// Checks that a named parameter is finite.
pub(crate) fn finite_param(object: &str, name: &str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            object: object.to_string(),
            name: name.to_string(),
            value,
            reason: "must be finite".to_string(),
        })
    }
}

/// Checks a parameter interval `[t0, t1]`: finite, `t0 < t1`.
pub(crate) fn interval(object: &str, t0: f64, t1: f64) -> Result<[f64; 2], Error> {
    finite_param(object, "t0", t0)?;
    finite_param(object, "t1", t1)?;
    if t0 < t1 {
        Ok([t0, t1])
    } else {
        Err(Error::InvalidParameter {
            object: object.to_string(),
            name: "t1".to_string(),
            value: t1,
            reason: format!("must exceed t0 = {t0}"),
        })
    }
}

/// The straight line `r(t) = p + t d`, default domain `[0, 1]`. `κ = 0`: its normal is
/// undefined everywhere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    origin: [f64; 3],
    direction: [f64; 3],
    domain: [f64; 2],
}

impl Line {
    /// The line through `origin` with velocity `direction` (not normalised: `|d|` is the
    /// speed), `t ∈ [0, 1]`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite coordinate or a zero direction.
    pub fn new(origin: [f64; 3], direction: [f64; 3]) -> Result<Self, Error> {
        if !finite(origin) || !finite(direction) || direction == [0.0; 3] {
            return Err(Error::InvalidParameter {
                object: "line".into(),
                name: "direction".into(),
                value: crate::vec::norm(direction),
                reason: "origin and direction must be finite and the direction non-zero".into(),
            });
        }
        Ok(Self {
            origin,
            direction,
            domain: [0.0, 1.0],
        })
    }

    /// The same line on `[t0, t1]`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `t0 < t1`, both finite.
    pub fn with_domain(mut self, t0: f64, t1: f64) -> Result<Self, Error> {
        self.domain = interval("line", t0, t1)?;
        Ok(self)
    }
}

impl Curve for Line {
    fn domain(&self) -> [f64; 2] {
        self.domain
    }
    fn derivatives(&self, t: f64) -> CurveDerivatives {
        CurveDerivatives {
            point: axpy(self.origin, t, self.direction),
            d1: self.direction,
            ..Default::default()
        }
    }
}

/// The ellipse `r(t) = (a cos t, b sin t, 0)`, `t ∈ [0, 2π]`, closed; with `a = b` the circle
/// of radius `a` (`κ = 1/a`, `τ = 0`). Counter-clockwise seen from `+z`, so `B = +z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipse {
    a: f64,
    b: f64,
}

impl Ellipse {
    /// The ellipse of semi-axes `a` (along x) and `b` (along y).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless both are finite and > 0.
    pub fn new(a: f64, b: f64) -> Result<Self, Error> {
        Ok(Self {
            a: positive("ellipse", "a", a)?,
            b: positive("ellipse", "b", b)?,
        })
    }

    /// The circle of radius `r` (an ellipse with `a = b = r`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `r` is finite and > 0.
    pub fn circle(r: f64) -> Result<Self, Error> {
        let r = positive("circle", "r", r)?;
        Ok(Self { a: r, b: r })
    }
}

impl Curve for Ellipse {
    fn domain(&self) -> [f64; 2] {
        [0.0, TAU]
    }
    fn is_closed(&self) -> bool {
        true
    }
    fn derivatives(&self, t: f64) -> CurveDerivatives {
        let (s, c) = t.sin_cos();
        let (a, b) = (self.a, self.b);
        CurveDerivatives {
            point: [a * c, b * s, 0.0],
            d1: [-a * s, b * c, 0.0],
            d2: [-a * c, -b * s, 0.0],
            d3: [a * s, -b * c, 0.0],
        }
    }
}

/// The circular helix `r(t) = (a cos t, a sin t, b t)` of radius `a` and rise `b` per radian,
/// default domain `[0, 4π]` (two turns): `κ = a/(a²+b²)`, `τ = b/(a²+b²)`, `s = t√(a²+b²)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Helix {
    a: f64,
    b: f64,
    domain: [f64; 2],
}

impl Helix {
    /// The helix of radius `a > 0` and rise `b` per radian (any finite sign: `b < 0` is
    /// left-handed, `τ < 0`; `b = 0` is the circle).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `a` is finite and > 0 and `b` finite.
    pub fn new(a: f64, b: f64) -> Result<Self, Error> {
        Ok(Self {
            a: positive("helix", "a", a)?,
            b: finite_param("helix", "b", b)?,
            domain: [0.0, 2.0 * TAU],
        })
    }

    /// The same helix on `[t0, t1]`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `t0 < t1`, both finite.
    pub fn with_domain(mut self, t0: f64, t1: f64) -> Result<Self, Error> {
        self.domain = interval("helix", t0, t1)?;
        Ok(self)
    }
}

impl Curve for Helix {
    fn domain(&self) -> [f64; 2] {
        self.domain
    }
    fn derivatives(&self, t: f64) -> CurveDerivatives {
        let (s, c) = t.sin_cos();
        let a = self.a;
        CurveDerivatives {
            point: [a * c, a * s, self.b * t],
            d1: [-a * s, a * c, self.b],
            d2: [-a * c, -a * s, 0.0],
            d3: [a * s, -a * c, 0.0],
        }
    }
}

/// Checks that every control point is finite.
fn finite_points(object: &'static str, points: &[[f64; 3]]) -> Result<(), Error> {
    match points.iter().position(|p| !finite(*p)) {
        Some(i) => Err(Error::InvalidControl {
            object,
            reason: format!("control point {i} has a non-finite coordinate"),
        }),
        None => Ok(()),
    }
}

/// `T M G` and its derivatives for one cubic segment (`T` the power rows at `t`).
fn cubic_segment(m: &[[f64; 4]; 4], g: &[[f64; 3]; 4], t: f64) -> CurveDerivatives {
    let rows = power_rows(t);
    let d = |k: usize| blend(&row_times(&rows[k], m), g);
    CurveDerivatives {
        point: d(0),
        d1: d(1),
        d2: d(2),
        d3: d(3),
    }
}

/// The cubic Bézier curve `c(t) = T M_Bézier G`, `t ∈ [0, 1]` (Smith eq. 4.8 applied to a
/// curve): passes through the first and last control points, tangent there to the control
/// polygon. `t` is clamped to `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubicBezierCurve {
    control: [[f64; 3]; 4],
}

impl CubicBezierCurve {
    /// The curve of the four control points `P0 … P3`.
    ///
    /// # Errors
    /// [`Error::InvalidControl`] for a non-finite coordinate.
    pub fn new(control: [[f64; 3]; 4]) -> Result<Self, Error> {
        finite_points("cubic Bézier curve", &control)?;
        Ok(Self { control })
    }

    /// The control points.
    pub fn control(&self) -> &[[f64; 3]; 4] {
        &self.control
    }
}

impl Curve for CubicBezierCurve {
    fn domain(&self) -> [f64; 2] {
        [0.0, 1.0]
    }
    fn derivatives(&self, t: f64) -> CurveDerivatives {
        cubic_segment(&BEZIER, &self.control, t.clamp(0.0, 1.0))
    }
}

/// The uniform cubic B-spline curve of `n ≥ 4` control points (`n` segments when closed):
/// segment `i` is `T M_B-spline [P_i P_{i+1} P_{i+2} P_{i+3}]` (Smith eq. 4.7) at the local
/// parameter `t − i`, so `t ∈ [0, n − 3]` (open) or `[0, n]` (closed, indices modulo `n`).
/// C² everywhere; `r‴` jumps at the integer knots (the segment to the right of a knot is
/// used there, the last segment at the end). `t` is clamped to the domain (wrapped when
/// closed).
#[derive(Clone, Debug, PartialEq)]
pub struct CubicBSplineCurve {
    control: Vec<[f64; 3]>,
    closed: bool,
}

impl CubicBSplineCurve {
    /// The open curve of the control points.
    ///
    /// # Errors
    /// [`Error::InvalidControl`] with fewer than 4 points or a non-finite coordinate.
    pub fn new(control: Vec<[f64; 3]>) -> Result<Self, Error> {
        Self::build(control, false)
    }

    /// The closed (periodic) curve of the control points.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn closed(control: Vec<[f64; 3]>) -> Result<Self, Error> {
        Self::build(control, true)
    }

    fn build(control: Vec<[f64; 3]>, closed: bool) -> Result<Self, Error> {
        if control.len() < 4 {
            return Err(Error::InvalidControl {
                object: "uniform cubic B-spline curve",
                reason: format!("{} control points; at least 4 are needed", control.len()),
            });
        }
        finite_points("uniform cubic B-spline curve", &control)?;
        Ok(Self { control, closed })
    }

    /// The number of segments: `n − 3` (open) or `n` (closed).
    pub fn n_segments(&self) -> usize {
        if self.closed {
            self.control.len()
        } else {
            self.control.len() - 3
        }
    }
}

impl Curve for CubicBSplineCurve {
    fn domain(&self) -> [f64; 2] {
        [0.0, self.n_segments() as f64]
    }
    fn is_closed(&self) -> bool {
        self.closed
    }
    /// The integer knots `1 … segments − 1`, where `r‴` jumps.
    fn next_break(&self, t: f64) -> Option<f64> {
        let k = t.floor() + 1.0;
        (k >= 1.0 && k < self.n_segments() as f64).then_some(k)
    }
    fn derivatives(&self, t: f64) -> CurveDerivatives {
        let n = self.control.len();
        let segs = self.n_segments();
        let t = if self.closed {
            t.rem_euclid(segs as f64)
        } else {
            t.clamp(0.0, segs as f64)
        };
        let i = (t.floor() as usize).min(segs - 1);
        let g = std::array::from_fn(|k| self.control[(i + k) % n]);
        cubic_segment(&BSPLINE, &g, t - i as f64)
    }
}

/// `s · p` for each point (used by tests of scaling invariance).
#[cfg(test)]
pub(crate) fn scaled(points: &[[f64; 3]], s: f64) -> Vec<[f64; 3]> {
    points.iter().map(|p| crate::vec::scale(*p, s)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Bézier curve interpolates its end points with the control polygon's tangents.
    #[test]
    fn bezier_curve_interpolates_its_ends() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 2.0, 0.0],
            [3.0, 2.0, 1.0],
            [4.0, 0.0, 0.0],
        ];
        let c = CubicBezierCurve::new(p).unwrap();
        assert_eq!(c.point(0.0), p[0]);
        assert_eq!(c.point(1.0), p[3]);
        assert_eq!(c.derivatives(0.0).d1, [3.0, 6.0, 0.0]);
    }

    /// Scaling the control points scales the curve: κ scales by 1/s.
    #[test]
    fn bspline_curvature_scales_inversely() {
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 2.0, 0.0],
            [3.0, 2.0, 1.0],
            [4.0, 0.0, 0.0],
            [5.0, 1.0, 2.0],
        ];
        let a = CubicBSplineCurve::new(p.clone()).unwrap();
        let b = CubicBSplineCurve::new(scaled(&p, 1e8)).unwrap();
        let (ka, kb) = (a.curvature(1.3).unwrap(), b.curvature(1.3).unwrap());
        assert!((ka / kb / 1e8 - 1.0).abs() < 1e-13);
    }

    #[test]
    fn invalid_parameters_are_errors() {
        assert!(Helix::new(0.0, 1.0).is_err());
        assert!(Helix::new(1.0, f64::NAN).is_err());
        assert!(Ellipse::new(1.0, -1.0).is_err());
        assert!(CubicBSplineCurve::new(vec![[0.0; 3]; 3]).is_err());
        assert!(CubicBezierCurve::new([[0.0, f64::INFINITY, 0.0]; 4]).is_err());
        assert!(Line::new([0.0; 3], [0.0; 3]).is_err());
    }
}
