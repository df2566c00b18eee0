//! Surfaces: the exact differential geometry of the built-ins against closed forms at
//! random parameters, to 1e-12 relative; the shape operator's consistency; the documented
//! values at singular points.

use std::f64::consts::{PI, TAU};

use egregium_parametric::{
    Catenoid, Cone, Curve, CurveDerivatives, Cylinder, Ellipsoid, Enneper, Helicoid, LocalGeometry,
    MongePatch, Plane, Regularity, Revolution, Surface, Torus,
};
use egregium_testkit::{Rng, assert_close};

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// A random parameter point strictly inside the domain (the outer 1 % left out).
fn random_uv(s: &dyn Surface, rng: &mut Rng) -> (f64, f64) {
    let d = s.domain();
    let w = |r: [f64; 2], rng: &mut Rng| r[0] + (r[1] - r[0]) * rng.range(0.01, 0.99);
    (w(d.u, rng), w(d.v, rng))
}

/// The curvatures of `g` against the exact principal curvatures `(ka, kb)` (any order), each
/// and H to 1e-12 relative to the curvature scale max(|ka|, |kb|) — the precision of a
/// symmetric 2×2 eigenvalue — and K to 1e-12 relative to its own value.
fn check_curvatures(g: &LocalGeometry, ka: f64, kb: f64, what: &str) {
    let (k1, k2) = (ka.max(kb), ka.min(kb));
    let scale = ka.abs().max(kb.abs());
    assert_eq!(g.regularity, Regularity::Regular, "{what}");
    assert_close!(g.k1, k1, rel = 1e-12, abs = 1e-12 * scale, "{what} k1");
    assert_close!(g.k2, k2, rel = 1e-12, abs = 1e-12 * scale, "{what} k2");
    assert_close!(
        g.mean,
        0.5 * (k1 + k2),
        rel = 1e-12,
        abs = 1e-12 * scale,
        "{what} H"
    );
    assert_close!(g.gaussian, k1 * k2, rel = 1e-12, abs = 0.0, "{what} K");
    // Frame: unit, orthogonal, right-handed (d1, d2, n).
    for (a, b, want) in [
        (g.d1, g.d1, 1.0),
        (g.d2, g.d2, 1.0),
        (g.normal, g.normal, 1.0),
        (g.d1, g.normal, 0.0),
        (g.d1, g.d2, 0.0),
    ] {
        assert_close!(dot(a, b), want, rel = 1e-14, abs = 1e-14, "{what} frame");
    }
    let c = [
        g.d1[1] * g.d2[2] - g.d1[2] * g.d2[1],
        g.d1[2] * g.d2[0] - g.d1[0] * g.d2[2],
        g.d1[0] * g.d2[1] - g.d1[1] * g.d2[0],
    ];
    assert_close!(
        dot(c, g.normal),
        1.0,
        rel = 1e-14,
        abs = 0.0,
        "{what} handedness"
    );
}

/// The sphere: k1 = k2 = H = 1/r, K = 1/r², outward normal, the fundamental forms of
/// spherical coordinates.
#[test]
fn sphere_is_exact() {
    let mut rng = Rng(1);
    for _ in 0..200 {
        let r = rng.range(0.1, 10.0);
        let s = Ellipsoid::sphere(r).unwrap();
        let (u, v) = random_uv(&s, &mut rng);
        let g = s.geometry(u, v);
        check_curvatures(&g, 1.0 / r, 1.0 / r, "sphere");
        for c in 0..3 {
            assert_close!(g.normal[c], g.point[c] / r, rel = 0.0, abs = 1e-15);
        }
        let st = u.sin();
        assert_close!(g.first_form[0][0], r * r, rel = 1e-14, abs = 0.0);
        assert_close!(g.first_form[1][1], r * r * st * st, rel = 1e-14, abs = 0.0);
        assert_close!(g.second_form[0][0], r, rel = 1e-14, abs = 0.0);
        assert_close!(g.second_form[1][1], r * st * st, rel = 1e-14, abs = 0.0);
        assert_close!(g.area_element, r * r * st, rel = 1e-14, abs = 0.0);
        // S = I⁻¹ II = I/r.
        assert_close!(g.shape_operator[0][0], 1.0 / r, rel = 1e-13, abs = 0.0);
        assert_close!(g.shape_operator[0][1], 0.0, rel = 0.0, abs = 1e-13 / r);
    }
}

/// The torus of the issue: K = cos v / (r (R + r cos v)), k = 1/r along the tube's circle,
/// H = (R + 2r cos v)/(2r(R + r cos v)); invariant under scaling by 1e±8.
#[test]
fn torus_is_exact() {
    let mut rng = Rng(2);
    for _ in 0..300 {
        let r = rng.range(0.1, 2.0);
        let big = r * rng.range(1.1, 5.0);
        for scale in [1.0, 1e8, 1e-8] {
            let (rs, bs) = (r * scale, big * scale);
            let t = Torus::new(bs, rs).unwrap();
            let (u, v) = random_uv(&t, &mut rng);
            let g = t.geometry(u, v);
            let w = bs + rs * v.cos();
            check_curvatures(&g, 1.0 / rs, v.cos() / w, "torus");
            assert_close!(g.gaussian, v.cos() / (rs * w), rel = 1e-12, abs = 0.0);
            assert_close!(
                g.mean,
                (bs + 2.0 * rs * v.cos()) / (2.0 * rs * w),
                rel = 1e-12,
                abs = 0.0
            );
            // The direction of 1/r (k1 where cos v / w < 1/r, always on a ring torus) is the
            // tube's circle, S_v.
            let sv = t.derivatives(u, v).dv;
            let n = dot(sv, sv).sqrt();
            assert_close!(dot(g.d1, sv).abs() / n, 1.0, rel = 1e-12, abs = 0.0);
        }
    }
}

/// The ellipsoid: K = 1/(a²b²c² h⁴), H = (a²+b²+c² − |x|²)/(2a²b²c² h³),
/// h² = x²/a⁴ + y²/b⁴ + z²/c⁴; normal ∥ (x/a², y/b², z/c²).
#[test]
fn ellipsoid_is_exact() {
    let mut rng = Rng(3);
    for _ in 0..300 {
        let (a, b, c) = (
            rng.range(0.2, 5.0),
            rng.range(0.2, 5.0),
            rng.range(0.2, 5.0),
        );
        let e = Ellipsoid::new(a, b, c).unwrap();
        let (u, v) = random_uv(&e, &mut rng);
        let g = e.geometry(u, v);
        let [x, y, z] = g.point;
        let h = (x * x / a.powi(4) + y * y / b.powi(4) + z * z / c.powi(4)).sqrt();
        let abc2 = (a * b * c).powi(2);
        let k = 1.0 / (abc2 * h.powi(4));
        let hm = (a * a + b * b + c * c - x * x - y * y - z * z) / (2.0 * abc2 * h.powi(3));
        // k1,2 = H ± √(H² − K) in closed form; the precision is that of the 2×2 eigenvalues.
        let dsc = (hm * hm - k).max(0.0).sqrt();
        check_curvatures(&g, hm + dsc, hm - dsc, "ellipsoid");
        assert_close!(g.gaussian, k, rel = 1e-12, abs = 0.0);
        assert_close!(g.mean, hm, rel = 1e-12, abs = 0.0);
        let n = [x / (a * a), y / (b * b), z / (c * c)];
        assert_close!(
            dot(n, g.normal) / dot(n, n).sqrt(),
            1.0,
            rel = 1e-14,
            abs = 0.0
        );
    }
}

/// The minimal surfaces: H = 0 to 1e-12 of the curvature scale, and their K in closed form.
#[test]
fn minimal_surfaces_have_zero_mean_curvature() {
    let mut rng = Rng(4);
    for _ in 0..300 {
        let c = rng.range(0.1, 3.0) * if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
        let hel = Helicoid::new(c, 3.0).unwrap();
        let (u, v) = random_uv(&hel, &mut rng);
        let k = -c * c / (c * c + u * u).powi(2);
        check_curvatures(&hel.geometry(u, v), (-k).sqrt(), -(-k).sqrt(), "helicoid");
        let cat = Catenoid::new(c.abs(), 4.0).unwrap();
        let (u, v) = random_uv(&cat, &mut rng);
        let k = -1.0 / (c * c * (v / c.abs()).cosh().powi(4));
        check_curvatures(&cat.geometry(u, v), (-k).sqrt(), -(-k).sqrt(), "catenoid");
        let enn = Enneper::new(2.0).unwrap();
        let (u, v) = random_uv(&enn, &mut rng);
        let w = 1.0 + u * u + v * v;
        let g = enn.geometry(u, v);
        check_curvatures(&g, 2.0 / (w * w), -2.0 / (w * w), "enneper");
        assert_close!(g.first_form[0][0], w * w, rel = 1e-14, abs = 0.0);
        assert_close!(g.first_form[0][1], 0.0, rel = 0.0, abs = 1e-14 * w * w);
    }
}

/// Cylinder, cone and plane: one principal curvature vanishes (K = 0 exactly or to
/// rounding), the other is 1/r and h/(r v √(r²+h²)), with the outward normals.
#[test]
fn developable_surfaces_are_exact() {
    let mut rng = Rng(5);
    for _ in 0..200 {
        let (r, h) = (rng.range(0.1, 5.0), rng.range(0.1, 5.0));
        let cyl = Cylinder::new(r, h).unwrap();
        let (u, v) = random_uv(&cyl, &mut rng);
        let g = cyl.geometry(u, v);
        assert_close!(g.k1, 1.0 / r, rel = 1e-14, abs = 0.0);
        assert_close!(g.k2, 0.0, rel = 0.0, abs = 1e-14 / r);
        assert_close!(
            dot(g.normal, [u.cos(), u.sin(), 0.0]),
            1.0,
            rel = 1e-15,
            abs = 0.0
        );
        let cone = Cone::new(r, h).unwrap();
        let (u, v) = random_uv(&cone, &mut rng);
        let g = cone.geometry(u, v);
        let k1 = h / (r * v * r.hypot(h));
        assert_close!(g.k1, k1, rel = 1e-13, abs = 0.0);
        assert_close!(g.k2, 0.0, rel = 0.0, abs = 1e-13 * k1);
        assert_close!(g.mean, 0.5 * k1, rel = 1e-13, abs = 0.0);
        // Outward: the normal points away from the axis.
        assert!(dot(g.normal, [u.cos(), u.sin(), 0.0]) > 0.0);
    }
    let g = Plane::new(2.0).unwrap().geometry(0.3, -1.2);
    assert_eq!(
        (g.k1, g.k2, g.mean, g.gaussian, g.normal),
        (0.0, 0.0, 0.0, 0.0, [0.0, 0.0, 1.0])
    );
}

/// A Monge patch with a non-orthogonal parametrisation (F ≠ 0): the shape operator
/// I⁻¹ II has trace 2H and determinant K; d1 in parameter coordinates is its eigenvector
/// of k1; K = (f_xx f_yy − f_xy²)/(1 + f_x² + f_y²)². The upper half sphere as a height
/// field has the sphere's curvature.
#[test]
fn monge_patches_and_the_shape_operator() {
    let f = |x: f64, y: f64| {
        let (a, b) = (0.7, 1.3);
        [
            (a * x).sin() * (b * y).cos() + x * y,
            a * (a * x).cos() * (b * y).cos() + y,
            -b * (a * x).sin() * (b * y).sin() + x,
            -a * a * (a * x).sin() * (b * y).cos(),
            -a * b * (a * x).cos() * (b * y).sin() + 1.0,
            -b * b * (a * x).sin() * (b * y).cos(),
        ]
    };
    let m = MongePatch::new(f, [-2.0, 2.0], [-2.0, 2.0]).unwrap();
    let mut rng = Rng(6);
    for _ in 0..300 {
        let (x, y) = random_uv(&m, &mut rng);
        let g = m.geometry(x, y);
        let j = f(x, y);
        let w = 1.0 + j[1] * j[1] + j[2] * j[2];
        let k = (j[3] * j[5] - j[4] * j[4]) / (w * w);
        let scale = g.k1.abs().max(g.k2.abs());
        assert_close!(g.gaussian, k, rel = 1e-12, abs = 1e-12 * scale * scale);
        let s = g.shape_operator;
        assert_close!(
            s[0][0] + s[1][1],
            2.0 * g.mean,
            rel = 1e-12,
            abs = 1e-12 * scale
        );
        assert_close!(
            s[0][0] * s[1][1] - s[0][1] * s[1][0],
            g.gaussian,
            rel = 1e-11,
            abs = 1e-12 * scale * scale
        );
        // d1 = α S_u + β S_v with S_u = (1, 0, f_x), S_v = (0, 1, f_y): α = d1.x, β = d1.y.
        let (al, be) = (g.d1[0], g.d1[1]);
        let sa = [s[0][0] * al + s[0][1] * be, s[1][0] * al + s[1][1] * be];
        assert_close!(sa[0], g.k1 * al, rel = 1e-11, abs = 1e-12 * scale);
        assert_close!(sa[1], g.k1 * be, rel = 1e-11, abs = 1e-12 * scale);
    }
    let r: f64 = 2.0;
    let cap = MongePatch::new(
        |x: f64, y: f64| {
            let q = (r * r - x * x - y * y).sqrt();
            let q3 = q * q * q;
            [
                q,
                -x / q,
                -y / q,
                -(r * r - y * y) / q3,
                -x * y / q3,
                -(r * r - x * x) / q3,
            ]
        },
        [-1.0, 1.0],
        [-1.0, 1.0],
    )
    .unwrap();
    check_curvatures(&cap.geometry(0.3, -0.6), 1.0 / r, 1.0 / r, "spherical cap");
}

/// The profile (r sin t, r cos t), t ∈ [0, π], north pole to south pole.
#[derive(Debug)]
struct Meridian(f64);

impl Curve for Meridian {
    fn domain(&self) -> [f64; 2] {
        [0.0, PI]
    }
    fn derivatives(&self, t: f64) -> CurveDerivatives {
        let (s, c) = t.sin_cos();
        let r = self.0;
        CurveDerivatives {
            point: [r * s, r * c, 0.0],
            d1: [r * c, -r * s, 0.0],
            d2: [-r * s, -r * c, 0.0],
            d3: [-r * c, r * s, 0.0],
        }
    }
}

/// A surface of revolution of a meridian is the sphere, parameter for parameter, with the
/// outward normal; its poles are collapsed edges where the approach limit gives the exact
/// normal and k = 1/r to 1e-7 (Richardson at δ = 1e-4: O(δ²)).
#[test]
fn revolution_of_a_meridian_is_the_sphere() {
    let r = 1.7;
    let rev = Revolution::new(Meridian(r));
    let sph = Ellipsoid::sphere(r).unwrap();
    let d = rev.domain();
    assert!(d.periodic_v && d.collapsed[0] && d.collapsed[1] && !d.collapsed[2]);
    let mut rng = Rng(8);
    for _ in 0..100 {
        let (u, v) = random_uv(&rev, &mut rng);
        let (a, b) = (rev.geometry(u, v), sph.geometry(u, v));
        for c in 0..3 {
            assert_close!(a.point[c], b.point[c], rel = 0.0, abs = 1e-15 * r);
            assert_close!(a.normal[c], b.normal[c], rel = 0.0, abs = 1e-15);
        }
        check_curvatures(&a, 1.0 / r, 1.0 / r, "revolution");
    }
    for (u, z) in [(0.0, 1.0), (PI, -1.0)] {
        let g = rev.geometry(u, 0.4);
        assert_eq!(g.regularity, Regularity::ApproachLimit);
        assert_close!(g.normal[2], z, rel = 1e-15, abs = 0.0);
        for k in [g.k1, g.k2, g.mean] {
            assert_close!(k, 1.0 / r, rel = 1e-7, abs = 0.0);
        }
        assert_close!(g.gaussian, 1.0 / (r * r), rel = 1e-7, abs = 0.0);
        assert!(g.shape_operator[0][0].is_nan());
        assert_close!(dot(g.d1, g.normal), 0.0, rel = 0.0, abs = 1e-12);
    }
}

/// The documented values at singular points: the sphere's and ellipsoid's poles are exact
/// limits; the cone apex is singular with a unit normal and NaN curvatures; nothing panics
/// and nothing else is NaN.
#[test]
fn singular_points_have_documented_values() {
    let s = Ellipsoid::sphere(2.0).unwrap();
    for (u, z) in [(0.0, 1.0), (PI, -1.0)] {
        let g = s.geometry(u, 1.0);
        assert_eq!(g.regularity, Regularity::ExactLimit);
        assert_eq!(
            (g.normal, g.k1, g.k2, g.mean, g.gaussian),
            ([0.0, 0.0, z], 0.5, 0.5, 0.5, 0.25)
        );
        assert!(g.d1.iter().chain(&g.d2).all(|x| x.is_finite()));
        assert!(g.shape_operator[1][1].is_nan() && g.area_element < 1e-15);
    }
    let e = Ellipsoid::new(1.0, 2.0, 3.0).unwrap();
    let g = e.geometry(0.0, 0.0);
    assert_eq!((g.k1, g.k2, g.d1), (3.0, 0.75, [1.0, 0.0, 0.0]));
    // Against a regular point very near the pole.
    let near = e.geometry(1e-5, 0.0);
    assert_close!(near.k1, 3.0, rel = 1e-8, abs = 0.0);
    let cone = Cone::new(1.0, 2.0).unwrap();
    let g = cone.geometry(0.5, 0.0);
    assert_eq!(g.regularity, Regularity::Singular);
    assert_close!(dot(g.normal, g.normal), 1.0, rel = 1e-15, abs = 0.0);
    let side = cone.geometry(0.5, 0.5).normal;
    assert_close!(dot(g.normal, side), 1.0, rel = 1e-15, abs = 0.0);
    assert!(g.k1.is_nan() && g.gaussian.is_nan() && g.point == [0.0; 3]);
    // Torus at all corners of its domain is regular.
    let t = Torus::new(2.0, 1.0).unwrap();
    for (u, v) in [(0.0, 0.0), (TAU, TAU), (0.0, PI)] {
        assert_eq!(t.geometry(u, v).regularity, Regularity::Regular);
    }
}
