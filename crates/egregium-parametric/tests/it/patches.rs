//! Patches: the matrix form against de Casteljau and the Bernstein basis, the seed's
//! properties (corner interpolation, convex hull), subdivision, the B-spline matrix against
//! the general B-spline, and the general B-splines and NURBS against geomdl's values.

use egregium_parametric::{
    BSplineSurface, BezierPatch, BicubicPatch, CubicBasis, Error, MAX_BEZIER_DEGREE, MongePatch,
    Surface, SurfaceDerivatives,
};
use egregium_testkit::{Rng, assert_close};

fn random_net(rng: &mut Rng) -> [[[f64; 3]; 4]; 4] {
    std::array::from_fn(|_| {
        std::array::from_fn(|_| {
            [
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
            ]
        })
    })
}

fn all(d: &SurfaceDerivatives) -> [[f64; 3]; 6] {
    [d.point, d.du, d.dv, d.duu, d.duv, d.dvv]
}

/// Each derivative of `a` and `b` agrees to `tol` times the a-priori bound of that
/// derivative of a bicubic over a net of coordinates ≤ `size`: the point ≤ size, a first
/// derivative ≤ 3·2·size, a second ≤ 9·4·size (differences of two points are ≤ 2·size) —
/// the scale of the rounding errors of either evaluation.
fn assert_derivatives_close(
    a: &SurfaceDerivatives,
    b: &SurfaceDerivatives,
    size: f64,
    tol: f64,
    what: &str,
) {
    let bound = [1.0, 6.0, 6.0, 36.0, 36.0, 36.0];
    for (k, (x, y)) in all(a).iter().zip(all(b).iter()).enumerate() {
        for c in 0..3 {
            assert_close!(
                x[c],
                y[c],
                rel = 0.0,
                abs = tol * bound[k] * size,
                "{what} derivative {k} coordinate {c}"
            );
        }
    }
}

/// The matrix form U M_Bézier P Mᵀ Vᵀ, de Casteljau and the Bernstein basis agree to 1e-14
/// of each derivative's bound (see `assert_derivatives_close`) on random nets in [−2, 2]³:
/// ~40 ulp, as the power basis's terms `U·M` reach 8 in magnitude where the Bernstein
/// weights sum to 1, and 16 of them are summed.
#[test]
fn matrix_form_equals_de_casteljau_and_bernstein() {
    let mut rng = Rng(41);
    for _ in 0..50 {
        let net = random_net(&mut rng);
        let m = BicubicPatch::new(net, CubicBasis::Bezier).unwrap();
        let b = BezierPatch::from_bicubic(&m);
        for _ in 0..20 {
            let (u, v) = (rng.uniform(), rng.uniform());
            let (x, y) = (m.derivatives(u, v), b.derivatives(u, v));
            assert_derivatives_close(&x, &y, 2.0, 1e-14, "matrix vs Bernstein");
            let c = b.de_casteljau(u, v);
            for (xk, ck) in x.point.iter().zip(c) {
                assert_close!(*xk, ck, rel = 0.0, abs = 1e-14 * 2.0);
            }
        }
    }
}

/// Smith §4.1: a Bézier patch passes through its four corner control points (exactly, by
/// the matrix form and by de Casteljau) and lies in the convex hull of its control points:
/// every point is Σ w_ij P_ij with w_ij = B_i(u) B_j(v) ≥ 0 summing to 1, so no direction
/// separates it from the net (checked on 200 random directions per point).
#[test]
fn bezier_patches_interpolate_corners_and_lie_in_the_convex_hull() {
    let mut rng = Rng(42);
    for _ in 0..20 {
        let net = random_net(&mut rng);
        let m = BicubicPatch::new(net, CubicBasis::Bezier).unwrap();
        let b = BezierPatch::from_bicubic(&m);
        for (u, v, i, j) in [
            (0.0, 0.0, 0, 0),
            (1.0, 0.0, 3, 0),
            (0.0, 1.0, 0, 3),
            (1.0, 1.0, 3, 3),
        ] {
            assert_eq!(m.point(u, v), net[i][j]);
            assert_eq!(b.de_casteljau(u, v), net[i][j]);
        }
        // An interior control point is not interpolated in general.
        assert_ne!(m.point(1.0 / 3.0, 1.0 / 3.0), net[1][1]);
        for _ in 0..30 {
            let (u, v) = (rng.uniform(), rng.uniform());
            let x = m.point(u, v);
            for _ in 0..200 {
                let d = [rng.normal(), rng.normal(), rng.normal()];
                let f = |p: [f64; 3]| d[0] * p[0] + d[1] * p[1] + d[2] * p[2];
                let support = net.iter().flatten().map(|p| f(*p)).fold(f64::MIN, f64::max);
                assert!(
                    f(x) <= support + 1e-14,
                    "a direction separates S({u}, {v}) from the net"
                );
            }
        }
    }
}

/// Subdivision at (u0, v0): the four sub-patches reproduce the patch on their quarter,
/// reparametrised (to 1e-14 of the net).
#[test]
fn subdivision_reproduces_the_patch() {
    let mut rng = Rng(43);
    let b = BezierPatch::new(
        [3, 2],
        (0..12)
            .map(|_| [rng.normal(), rng.normal(), rng.normal()])
            .collect(),
    )
    .unwrap();
    let (u0, v0) = (0.3, 0.65);
    let parts = b.subdivide(u0, v0);
    let maps = [
        (0.0, u0, 0.0, v0),
        (u0, 1.0, 0.0, v0),
        (0.0, u0, v0, 1.0),
        (u0, 1.0, v0, 1.0),
    ];
    for (p, (ua, ub, va, vb)) in parts.iter().zip(maps) {
        assert_eq!(p.degree(), [3, 2]);
        for _ in 0..20 {
            let (s, t) = (rng.uniform(), rng.uniform());
            let x = p.de_casteljau(s, t);
            let y = b.de_casteljau(ua + (ub - ua) * s, va + (vb - va) * t);
            for k in 0..3 {
                assert_close!(x[k], y[k], rel = 0.0, abs = 1e-14);
            }
        }
    }
    // The sub-patches meet at the subdivision point, a control point of all four.
    assert_eq!(parts[0].control_point(3, 2), parts[3].control_point(0, 0));
}

/// The seed's B-spline matrix (eq. 4.7) is the general B-spline on the uniform knots
/// −3 … 4 restricted to [0, 1]², derivatives included.
#[test]
fn bspline_matrix_equals_the_general_bspline() {
    let mut rng = Rng(44);
    for _ in 0..20 {
        let net = random_net(&mut rng);
        let m = BicubicPatch::new(net, CubicBasis::BSpline).unwrap();
        let g = BSplineSurface::from_uniform_bicubic(&net).unwrap();
        for _ in 0..20 {
            let (u, v) = (rng.uniform(), rng.uniform());
            assert_derivatives_close(
                &m.derivatives(u, v),
                &g.derivatives(u, v),
                2.0,
                1e-14,
                "matrix vs general",
            );
        }
    }
}

/// A bicubic Bézier patch that is exactly the paraboloid (u, v, u² + v²) (x² in the cubic
/// Bernstein basis is 0, 0, 1/3, 1) has its exact curvatures, to 1e-12.
#[test]
fn patch_curvatures_are_exact() {
    let a = [0.0, 0.0, 1.0 / 3.0, 1.0];
    let net = std::array::from_fn(|i| {
        std::array::from_fn(|j| [i as f64 / 3.0, j as f64 / 3.0, a[i] + a[j]])
    });
    let p = BicubicPatch::new(net, CubicBasis::Bezier).unwrap();
    let m = MongePatch::new(
        |x, y| [x * x + y * y, 2.0 * x, 2.0 * y, 2.0, 0.0, 2.0],
        [0.0, 1.0],
        [0.0, 1.0],
    )
    .unwrap();
    let mut rng = Rng(45);
    for _ in 0..100 {
        let (u, v) = (rng.uniform(), rng.uniform());
        let (g, h) = (p.geometry(u, v), m.geometry(u, v));
        for (x, y) in [
            (g.k1, h.k1),
            (g.k2, h.k2),
            (g.mean, h.mean),
            (g.gaussian, h.gaussian),
        ] {
            assert_close!(x, y, rel = 1e-12, abs = 0.0);
        }
        // Upward normal (S_u × S_v with S_u ≈ x, S_v ≈ y): the paraboloid bends away from it.
        assert!(g.normal[2] > 0.0 && g.mean < 0.0);
    }
}

/// geomdl's reference values (tests/make_patch_reference.py): points and every derivative
/// to second order of B-spline and NURBS surfaces (clamped, unclamped, double knots,
/// degrees 1–5) to 1e-12 relative to the derivative's size over the case.
#[test]
fn bsplines_and_nurbs_match_geomdl() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/reference/patches_geomdl.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    let fv = |v: &serde_json::Value| v.as_array().unwrap().iter().map(f).collect::<Vec<f64>>();
    let mut n_checked = 0;
    for case in json["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let deg = fv(&case["degree"]);
        let n = fv(&case["n"]);
        let control: Vec<[f64; 3]> = case["control"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                let p = fv(p);
                [p[0], p[1], p[2]]
            })
            .collect();
        let (degree, n) = (
            [deg[0] as usize, deg[1] as usize],
            [n[0] as usize, n[1] as usize],
        );
        let (ku, kv) = (fv(&case["knots_u"]), fv(&case["knots_v"]));
        let s = if case["weights"].is_null() {
            BSplineSurface::new(degree, n, ku, kv, control).unwrap()
        } else {
            BSplineSurface::rational(degree, n, ku, kv, control, fv(&case["weights"])).unwrap()
        };
        let samples = case["samples"].as_array().unwrap();
        let keys = ["00", "10", "01", "20", "11", "02"];
        // The scale of each derivative over the case.
        let scale: Vec<f64> = keys
            .iter()
            .map(|k| {
                samples
                    .iter()
                    .flat_map(|x| fv(&x["skl"][k]))
                    .fold(0.0f64, |m, v| m.max(v.abs()))
            })
            .collect();
        for x in samples {
            let d = s.derivatives(f(&x["u"]), f(&x["v"]));
            for (k, (key, got)) in keys.iter().zip(all(&d)).enumerate() {
                let want = fv(&x["skl"][key]);
                for c in 0..3 {
                    assert_close!(
                        got[c],
                        want[c],
                        rel = 1e-12,
                        abs = 1e-12 * scale[k],
                        "{name} S_{key} at ({}, {})",
                        x["u"],
                        x["v"]
                    );
                }
            }
            n_checked += 1;
        }
    }
    assert_eq!(n_checked, 180);
}

/// The grid evaluation equals point-by-point evaluation (points, S_u, S_v) bit for bit in
/// structure and to rounding in value, rational surfaces included.
#[test]
fn grid_evaluation_equals_pointwise() {
    let mut rng = Rng(46);
    let knots = vec![0.0, 0.0, 0.0, 0.0, 0.3, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0];
    let ctrl: Vec<[f64; 3]> = (0..49)
        .map(|_| [rng.normal(), rng.normal(), rng.normal()])
        .collect();
    let w: Vec<f64> = (0..49).map(|_| rng.range(0.5, 2.0)).collect();
    let poly =
        BSplineSurface::new([3, 3], [7, 7], knots.clone(), knots.clone(), ctrl.clone()).unwrap();
    let rat = BSplineSurface::rational([3, 3], [7, 7], knots.clone(), knots, ctrl, w).unwrap();
    let us: Vec<f64> = (0..=20).map(|i| i as f64 / 20.0).collect();
    let vs: Vec<f64> = (0..=13).map(|i| i as f64 / 13.0).collect();
    for s in [&poly, &rat] {
        let mut g = Default::default();
        s.evaluate_grid(&us, &vs, &mut g);
        let g: egregium_parametric::GridDerivatives = g;
        assert_eq!(g.points.len(), us.len() * vs.len());
        for (i, &u) in us.iter().enumerate() {
            for (j, &v) in vs.iter().enumerate() {
                let d = s.derivatives(u, v);
                let k = i * vs.len() + j;
                for c in 0..3 {
                    assert_close!(g.points[k][c], d.point[c], rel = 0.0, abs = 1e-14);
                    assert_close!(g.du[k][c], d.du[c], rel = 0.0, abs = 1e-12);
                    assert_close!(g.dv[k][c], d.dv[c], rel = 0.0, abs = 1e-12);
                }
            }
        }
    }
}

/// Invalid nets are errors naming the problem, never panics.
#[test]
fn invalid_patches_are_errors() {
    let bad = |r: Result<BezierPatch, Error>| matches!(r, Err(Error::InvalidControl { .. }));
    assert!(bad(BezierPatch::new([0, 3], vec![[0.0; 3]; 4])));
    assert!(bad(BezierPatch::new(
        [MAX_BEZIER_DEGREE + 1, 1],
        vec![[0.0; 3]; 2 * (MAX_BEZIER_DEGREE + 2)]
    )));
    assert!(bad(BezierPatch::new([3, 3], vec![[0.0; 3]; 15])));
    assert!(bad(BezierPatch::new([1, 1], vec![[0.0, f64::NAN, 0.0]; 4])));
    let k = vec![0.0, 0.0, 1.0, 1.0];
    let e = BSplineSurface::new(
        [1, 1],
        [2, 2],
        k.clone(),
        vec![0.0, 1.0, 0.5, 1.0],
        vec![[0.0; 3]; 4],
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid B-spline surface: v: knot 2 decreases"
    );
    assert!(
        BSplineSurface::new([1, 1], [2, 2], k.clone(), vec![0.0; 4], vec![[0.0; 3]; 4]).is_err()
    );
    assert!(
        BSplineSurface::new([2, 1], [2, 2], vec![0.0; 5], k.clone(), vec![[0.0; 3]; 4]).is_err()
    );
    assert!(
        BSplineSurface::rational(
            [1, 1],
            [2, 2],
            k.clone(),
            k.clone(),
            vec![[0.0; 3]; 4],
            vec![1.0, 0.0, 1.0, 1.0]
        )
        .is_err()
    );
    assert!(
        BSplineSurface::rational(
            [1, 1],
            [2, 2],
            k.clone(),
            k,
            vec![[0.0; 3]; 4],
            vec![1.0; 3]
        )
        .is_err()
    );
    assert!(BicubicPatch::new([[[f64::INFINITY; 3]; 4]; 4], CubicBasis::Bezier).is_err());
}
