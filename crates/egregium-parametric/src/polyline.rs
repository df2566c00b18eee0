//! Polylines and their discrete curvature.
//!
//! The discrete curvature at an interior vertex `i` is the turning angle `θ_i` (the angle
//! between the edge vectors `p_i − p_{i−1}` and `p_{i+1} − p_i`, in `[0, π]`, computed as
//! `atan2(|a × b|, a · b)`) divided by the mean length of its two edges. On points sampled
//! from a smooth curve it converges to `κ`: at second order in the spacing for samples
//! equally spaced in arc length, at first order for unequal spacing (measured in
//! `tests/it/curves.rs`).

use crate::curve::{Curve, CurveDerivatives};
use crate::error::Error;
use crate::quadrature::{Quadrature, QuadratureOptions};
use crate::vec::{axpy, cross, dot, finite, norm, sub};

/// A polyline `p_0 … p_{n−1}`, open or closed, as a [`Curve`] parametrised by vertex index:
/// `r(t)` is linear between `p_i` (at `t = i`) and `p_{i+1}`, `t ∈ [0, n − 1]` (open) or
/// `[0, n]` (closed, back to `p_0`). Between vertices `r″ = 0`, so its Frenet normal is
/// undefined; its curvature lives at the vertices ([`discrete_curvature`](Self::discrete_curvature)).
/// `t` is clamped to the domain (wrapped when closed).
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    points: Vec<[f64; 3]>,
    closed: bool,
}

impl Polyline {
    /// The polyline through `points`; `closed` adds the edge from the last point to the
    /// first.
    ///
    /// # Errors
    /// [`Error::InvalidControl`] with fewer than 2 points (3 when closed) or a non-finite
    /// coordinate.
    pub fn new(points: Vec<[f64; 3]>, closed: bool) -> Result<Self, Error> {
        let min = if closed { 3 } else { 2 };
        if points.len() < min {
            return Err(Error::InvalidControl {
                object: "polyline",
                reason: format!("{} points; at least {min} are needed", points.len()),
            });
        }
        if let Some(i) = points.iter().position(|p| !finite(*p)) {
            return Err(Error::InvalidControl {
                object: "polyline",
                reason: format!("point {i} has a non-finite coordinate"),
            });
        }
        Ok(Self { points, closed })
    }

    /// The vertices.
    pub fn points(&self) -> &[[f64; 3]] {
        &self.points
    }

    /// The number of edges: `n − 1` (open) or `n` (closed).
    pub fn n_edges(&self) -> usize {
        self.points.len() - usize::from(!self.closed)
    }

    /// Turning angle / mean adjacent edge length at each vertex (see the module docs).
    /// `None` at the two ends of an open polyline (one edge only) and where an adjacent edge
    /// has zero length (no direction).
    pub fn discrete_curvature(&self) -> Vec<Option<f64>> {
        let n = self.points.len();
        (0..n)
            .map(|i| {
                if !self.closed && (i == 0 || i == n - 1) {
                    return None;
                }
                let prev = self.points[(i + n - 1) % n];
                let next = self.points[(i + 1) % n];
                let a = sub(self.points[i], prev);
                let b = sub(next, self.points[i]);
                let (la, lb) = (norm(a), norm(b));
                if la == 0.0 || lb == 0.0 {
                    return None;
                }
                let theta = norm(cross(a, b)).atan2(dot(a, b));
                Some(theta / (0.5 * (la + lb)))
            })
            .collect()
    }
}

impl Curve for Polyline {
    fn domain(&self) -> [f64; 2] {
        [0.0, self.n_edges() as f64]
    }
    fn is_closed(&self) -> bool {
        self.closed
    }
    fn derivatives(&self, t: f64) -> CurveDerivatives {
        let n = self.points.len();
        let m = self.n_edges();
        let t = if self.closed {
            t.rem_euclid(m as f64)
        } else {
            t.clamp(0.0, m as f64)
        };
        let i = (t.floor() as usize).min(m - 1);
        let (p, q) = (self.points[i], self.points[(i + 1) % n]);
        let d = sub(q, p);
        CurveDerivatives {
            point: axpy(p, t - i as f64, d),
            d1: d,
            ..Default::default()
        }
    }

    /// Exact: the sum of the edge lengths between `a` and `b` (partial edges included;
    /// the tolerances are not needed, the error is 0). An open polyline has no length
    /// outside its domain (the parameter is clamped there); a closed one counts whole laps
    /// at once, so the work is at most two laps' edges whatever the parameters.
    fn arc_length_with(&self, a: f64, b: f64, _opts: &QuadratureOptions) -> Quadrature {
        let (lo, hi, sign) = if b < a { (b, a, -1.0) } else { (a, b, 1.0) };
        let m = self.n_edges() as f64;
        let (mut s, lo, hi) = if self.closed {
            // Whole laps, then the rest from `lo`'s place on the loop.
            let laps = ((hi - lo) / m).floor();
            let start = lo.rem_euclid(m);
            let rest = ((hi - lo) - laps * m).clamp(0.0, m);
            let lap: f64 = (0..self.points.len())
                .map(|i| {
                    norm(sub(
                        self.points[(i + 1) % self.points.len()],
                        self.points[i],
                    ))
                })
                .sum();
            (
                if laps > 0.0 { laps * lap } else { 0.0 },
                start,
                start + rest,
            )
        } else {
            (0.0, lo.clamp(0.0, m), hi.clamp(0.0, m))
        };
        let mut t = lo;
        let mut evaluations = 0;
        while t < hi {
            let next = (t.floor() + 1.0).min(hi);
            s += (next - t) * norm(self.derivatives(t).d1);
            evaluations += 1;
            t = next;
        }
        Quadrature {
            value: sign * s,
            error: 0.0,
            evaluations,
            converged: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square has turning angle π/2 at each corner over edge length 1.
    #[test]
    fn square_curvature_and_length() {
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let sq = Polyline::new(p.clone(), true).unwrap();
        for k in sq.discrete_curvature() {
            assert!((k.unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        }
        assert_eq!(sq.length(), 4.0);
        assert_eq!(sq.arc_length(0.5, 2.25), 1.75);
        // Laps of the closed square, whatever the size of the parameters (no long loop).
        assert_eq!(sq.arc_length(0.5, 8.5), 8.0);
        assert_eq!(sq.arc_length(1e16, 1e16 + 4.0), 4.0);
        assert!(sq.arc_length(0.0, 1e300).is_finite());
        // An open polyline has no length beyond its ends.
        let open = Polyline::new(p.clone(), false).unwrap();
        assert_eq!(open.arc_length(-5.0, 1e300), 3.0);
        let open = Polyline::new(p.clone(), false).unwrap();
        let k = open.discrete_curvature();
        assert_eq!((k[0], k[3]), (None, None));
        assert_eq!(open.length(), 3.0);
        assert!(Polyline::new(vec![[0.0; 3]], false).is_err());
    }
}
