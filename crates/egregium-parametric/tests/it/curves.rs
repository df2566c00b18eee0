//! Curves: analytic curvature, torsion and arc length; the inverse arc-length map and
//! resampling; the matrix-form splines; polyline curvature converging to κ.

use egregium_parametric::{
    CubicBSplineCurve, CubicBezierCurve, Curve, Ellipse, Error, Helix, Line, Polyline,
};
use egregium_testkit::{Rng, assert_close};

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The helix of the issue: κ = a/(a²+b²), τ = b/(a²+b²), s = t√(a²+b²), at random radii,
/// rises (both signs) and parameters, to 1e-12 relative; the frame is orthonormal,
/// right-handed, and N points to the axis.
#[test]
fn helix_curvature_torsion_and_arc_length_are_exact() {
    let mut rng = Rng(14);
    for _ in 0..200 {
        let (a, b) = (rng.range(0.1, 10.0), rng.range(-5.0, 5.0));
        let t = rng.range(-20.0, 20.0);
        let h = Helix::new(a, b).unwrap().with_domain(-30.0, 30.0).unwrap();
        let f = h.frenet(t);
        let c = a * a + b * b;
        assert_close!(f.curvature.unwrap(), a / c, rel = 1e-12, abs = 0.0);
        assert_close!(
            f.torsion.unwrap(),
            b / c,
            rel = 1e-12,
            abs = 0.0,
            "a {a} b {b}"
        );
        // Arc length from 0 (a full-precision quadrature of a constant speed) and from the
        // start of the domain.
        assert_close!(h.arc_length(0.0, t), t * c.sqrt(), rel = 1e-12, abs = 0.0);
        assert_close!(
            h.arc_length(-30.0, t),
            (t + 30.0) * c.sqrt(),
            rel = 1e-12,
            abs = 0.0
        );
        let (tt, n, bb) = (f.tangent.unwrap(), f.normal.unwrap(), f.binormal.unwrap());
        for (x, y, want) in [
            (tt, tt, 1.0),
            (n, n, 1.0),
            (bb, bb, 1.0),
            (tt, n, 0.0),
            (n, bb, 0.0),
        ] {
            assert_close!(dot(x, y), want, rel = 1e-15, abs = 1e-15);
        }
        let (s, co) = t.sin_cos();
        assert_close!(n[0], -co, rel = 0.0, abs = 1e-15);
        assert_close!(n[1], -s, rel = 0.0, abs = 1e-15);
        assert_close!(n[2], 0.0, rel = 0.0, abs = 1e-15);
    }
}

/// The ellipse perimeter by the Gauss–Kummer series `π(a+b) Σ C(½,n)² hⁿ`,
/// `h = ((a−b)/(a+b))²`, summed to convergence.
fn ellipse_perimeter(a: f64, b: f64) -> f64 {
    let h = ((a - b) / (a + b)).powi(2);
    let (mut sum, mut c, mut hn) = (1.0, 1.0, 1.0);
    for n in 1..400 {
        // C(½, n) = C(½, n−1)·(½ − n + 1)/n
        c *= (0.5 - (n as f64 - 1.0)) / n as f64;
        hn *= h;
        sum += c * c * hn;
    }
    std::f64::consts::PI * (a + b) * sum
}

/// Adaptive Gauss–Kronrod meets 1e-12 relative on an elliptic integral (eccentric ellipses
/// up to a/b = 20), and the quarter arcs are a quarter by symmetry.
#[test]
fn ellipse_arc_length_matches_the_gauss_kummer_series() {
    for (a, b) in [(2.0, 1.0), (1.0, 3.0), (5.0, 0.25), (1.0, 1.0)] {
        let e = Ellipse::new(a, b).unwrap();
        let p = ellipse_perimeter(a, b);
        assert_close!(e.length(), p, rel = 1e-12, abs = 0.0, "a {a} b {b}");
        let q = e.arc_length(0.0, std::f64::consts::FRAC_PI_2);
        assert_close!(q, p / 4.0, rel = 1e-12, abs = 0.0);
        let k = e.frenet(0.0);
        // At (a, 0): κ = a/b², the normal points to −x, the binormal is +z.
        assert_close!(k.curvature.unwrap(), a / (b * b), rel = 1e-14, abs = 0.0);
        assert_eq!(k.normal.unwrap(), [-1.0, 0.0, 0.0]);
        assert_eq!(k.binormal.unwrap(), [0.0, 0.0, 1.0]);
        assert_eq!(k.torsion, Some(0.0));
    }
}

/// Where κ = 0 the normal, binormal and torsion are undefined (None), κ is exactly 0; at a
/// stationary point even the tangent is.
#[test]
fn undefined_frames_are_none() {
    let l = Line::new([1.0, 2.0, 3.0], [0.0, 0.0, 2.0]).unwrap();
    let f = l.frenet(0.3);
    assert_eq!(f.tangent, Some([0.0, 0.0, 1.0]));
    assert_eq!(
        (f.curvature, f.normal, f.binormal, f.torsion),
        (Some(0.0), None, None, None)
    );
    assert_eq!(l.length(), 2.0);
    // A cubic Bézier with P0 = P1 is stationary at t = 0.
    let p = [
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [2.0, 0.0, 0.0],
    ];
    let c = CubicBezierCurve::new(p).unwrap();
    let f = c.frenet(0.0);
    assert_eq!((f.tangent, f.curvature, f.normal), (None, None, None));
    // An S-curve's inflection: r″ ∥ r′ at the midpoint of a symmetric Bézier.
    let s = [
        [0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [2.0, -1.0, 0.0],
        [3.0, 0.0, 0.0],
    ];
    let f = CubicBezierCurve::new(s).unwrap().frenet(0.5);
    assert_eq!((f.curvature, f.normal), (Some(0.0), None));
}

/// `parameter_at_length` inverts the arc length to 1e-12 on an ellipse, a Bézier curve
/// (whose speed is far from constant) and a closed B-spline; out-of-range lengths are
/// errors.
#[test]
fn the_inverse_arc_length_map_inverts() {
    let bez = CubicBezierCurve::new([
        [0.0, 0.0, 0.0],
        [0.1, 3.0, 0.0],
        [4.0, 3.0, 1.0],
        [4.0, 0.0, -1.0],
    ])
    .unwrap();
    let bsp = CubicBSplineCurve::closed(vec![
        [1.0, 0.0, 0.0],
        [0.0, 2.0, 0.5],
        [-1.0, 0.0, 0.0],
        [0.0, -1.0, -0.5],
        [0.5, -0.5, 0.0],
    ])
    .unwrap();
    let ell = Ellipse::new(3.0, 0.5).unwrap();
    let curves: [&dyn Curve; 3] = [&bez, &bsp, &ell];
    let mut rng = Rng(7);
    for c in curves {
        let [t0, t1] = c.domain();
        for _ in 0..50 {
            let t = rng.range(t0, t1);
            let s = c.arc_length(t0, t);
            let back = c.parameter_at_length(s).unwrap();
            assert_close!(back, t, rel = 1e-12, abs = 1e-12 * (t1 - t0));
        }
        let l = c.length();
        assert_eq!(c.parameter_at_length(0.0).unwrap(), t0);
        assert_eq!(c.parameter_at_length(l).unwrap(), t1);
        assert!(matches!(
            c.parameter_at_length(l * 1.01),
            Err(Error::ArcLengthOutOfRange { .. })
        ));
        assert!(c.parameter_at_length(-1e-9).is_err());
        assert!(c.parameter_at_length(f64::NAN).is_err());
    }
}

/// Resampled points are equally spaced in arc length (each piece L/(n−1), or L/n when
/// closed, to 1e-12 relative); counts out of range are errors.
#[test]
fn resampling_is_equal_in_arc_length() {
    let bez = CubicBezierCurve::new([
        [0.0, 0.0, 0.0],
        [0.0, 3.0, 0.0],
        [4.0, 3.0, 1.0],
        [4.0, 0.0, -1.0],
    ])
    .unwrap();
    let ell = Ellipse::new(3.0, 0.5).unwrap();
    for (c, closed) in [(&bez as &dyn Curve, false), (&ell, true)] {
        let n = 37;
        let s = c.resample_by_arc_length(n).unwrap();
        assert_eq!(s.len(), n);
        let l = c.length();
        let step = if closed {
            l / n as f64
        } else {
            l / (n - 1) as f64
        };
        for w in s.windows(2) {
            assert_close!(c.arc_length(w[0].t, w[1].t), step, rel = 1e-12, abs = 0.0);
            assert_eq!(w[1].point, c.point(w[1].t));
        }
        if !closed {
            assert_eq!(s[n - 1].t, c.domain()[1]);
        }
        assert!(c.resample_by_arc_length(0).is_err());
        assert!(c.resample_by_arc_length(usize::MAX).is_err());
    }
    assert!(bez.resample_by_arc_length(1).is_err());
}

/// The matrix forms against independent formulas: the Bézier curve against the Bernstein
/// sum, the B-spline curve C² across its knots and equal to the Bézier curve of its
/// segment's Bézier points (Böhm's conversion).
#[test]
fn matrix_form_splines_agree_with_independent_formulas() {
    let p = [
        [0.0, 0.0, 0.0],
        [1.0, 2.0, 0.5],
        [3.0, 2.0, 1.0],
        [4.0, -1.0, 0.0],
        [6.0, 0.0, 2.0],
    ];
    let bez = CubicBezierCurve::new([p[0], p[1], p[2], p[3]]).unwrap();
    for t in [0.0, 0.2, 0.5, 0.77, 1.0] {
        let s = 1.0 - t;
        let w = [s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t];
        let x = bez.point(t);
        for c in 0..3 {
            let want: f64 = (0..4).map(|i| w[i] * p[i][c]).sum();
            assert_close!(x[c], want, rel = 1e-15, abs = 1e-15);
        }
    }
    let bsp = CubicBSplineCurve::new(p.to_vec()).unwrap();
    assert_eq!(bsp.domain(), [0.0, 2.0]);
    // C² at the knot t = 1: the last segment-0 value equals the first of segment 1.
    let left = bsp.derivatives(1.0 - 1e-9);
    let right = bsp.derivatives(1.0);
    for c in 0..3 {
        assert_close!(left.point[c], right.point[c], rel = 0.0, abs = 1e-8);
        assert_close!(left.d1[c], right.d1[c], rel = 0.0, abs = 1e-7);
        assert_close!(left.d2[c], right.d2[c], rel = 0.0, abs = 1e-7);
    }
    // Segment 0 as a Bézier curve: b0 = (P0+4P1+P2)/6, b1 = (2P1+P2)/3, b2 = (P1+2P2)/3,
    // b3 = (P1+4P2+P3)/6.
    let comb = |w: [f64; 4]| std::array::from_fn(|c| (0..4).map(|i| w[i] * p[i][c]).sum::<f64>());
    let b = [
        comb([1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0, 0.0]),
        comb([0.0, 2.0 / 3.0, 1.0 / 3.0, 0.0]),
        comb([0.0, 1.0 / 3.0, 2.0 / 3.0, 0.0]),
        comb([0.0, 1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0]),
    ];
    let as_bez = CubicBezierCurve::new(b).unwrap();
    for t in [0.0, 0.3, 0.9] {
        let (x, y) = (bsp.derivatives(t), as_bez.derivatives(t));
        for c in 0..3 {
            assert_close!(x.point[c], y.point[c], rel = 1e-14, abs = 1e-14);
            assert_close!(x.d3[c], y.d3[c], rel = 1e-13, abs = 1e-13);
        }
    }
}

/// Max |κ_discrete − κ| over the interior vertices of `points` sampled at parameters `ts`.
fn polyline_error(c: &dyn Curve, ts: &[f64]) -> f64 {
    let pts: Vec<[f64; 3]> = ts.iter().map(|&t| c.point(t)).collect();
    let pl = Polyline::new(pts, false).unwrap();
    let k = pl.discrete_curvature();
    (1..ts.len() - 1)
        .map(|i| (k[i].unwrap() - c.curvature(ts[i]).unwrap()).abs())
        .fold(0.0, f64::max)
}

/// The least-squares slope of log(error) against log(h).
pub fn observed_order(h: &[f64], err: &[f64]) -> f64 {
    let n = h.len() as f64;
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// The polyline curvature converges to κ: at second order where the spacing is equal in
/// arc length or varies smoothly (the helix at equal t; an eccentric ellipse resampled by
/// arc length and at equal t), at first order where it jumps (the ellipse with steps
/// alternating h and 2h in t). Measured orders: 2.00, 2.00, 1.98 and 1.00.
#[test]
fn polyline_curvature_converges_to_kappa() {
    let helix = Helix::new(1.5, 0.4).unwrap();
    let ell = Ellipse::new(2.0, 0.7).unwrap();
    let mut h = vec![];
    let mut err = [vec![], vec![], vec![], vec![]];
    for n in [64usize, 128, 256, 512] {
        let [t0, t1] = helix.domain();
        let ts: Vec<f64> = (0..=n)
            .map(|i| t0 + (t1 - t0) * i as f64 / n as f64)
            .collect();
        err[0].push(polyline_error(&helix, &ts));
        let arc: Vec<f64> = ell
            .resample_by_arc_length(n)
            .unwrap()
            .iter()
            .map(|s| s.t)
            .collect();
        err[1].push(polyline_error(&ell, &arc));
        // Equal steps in t from t = 0.3, so that the extremes of κ are not sample points.
        let tt: Vec<f64> = (0..=n).map(|i| 0.3 + 6.0 * i as f64 / n as f64).collect();
        err[2].push(polyline_error(&ell, &tt));
        // Steps h, 2h, h, 2h, …: the vertex's two edges differ by a factor 2 everywhere.
        let step = 6.0 / (1.5 * n as f64);
        let alt: Vec<f64> = (0..=n)
            .map(|i| 0.3 + step * (1.5 * (i / 2 * 2) as f64 + (i % 2) as f64))
            .collect();
        err[3].push(polyline_error(&ell, &alt));
        h.push(1.0 / n as f64);
    }
    let orders: Vec<f64> = err.iter().map(|e| observed_order(&h, e)).collect();
    let want = [(1.95, 2.05), (1.9, 2.1), (1.9, 2.1), (0.9, 1.1)];
    for (k, (o, (lo, hi))) in orders.iter().zip(want).enumerate() {
        assert!((lo..hi).contains(o), "case {k}: order {o} ({:?})", err[k]);
    }
    assert!(err[0][3] < 2e-5 && err[1][3] < 5e-3, "{err:?}");
}
