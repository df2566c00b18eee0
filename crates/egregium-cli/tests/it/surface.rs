//! `egregium surface`: exact geometry at (u, v) against closed forms (torus, sphere pole,
//! cone apex), the tessellation with its exact vertex properties, and one-line errors.

use egregium::core::PropertyData;
use serde_json::Value;

use crate::{TempDir, assert_near, egregium, error_line};

/// The keys `surface --uv --json` prints (issue 14), besides the name, parameters, u, v.
const KEYS: [&str; 11] = [
    "point",
    "normal",
    "first_fundamental_form",
    "second_fundamental_form",
    "shape_operator",
    "k1",
    "k2",
    "d1",
    "d2",
    "mean",
    "gaussian",
];

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The torus ((R + r cos v) cos u, (R + r cos v) sin u, r sin v) with outward normals:
/// K = cos v / (r (R + r cos v)), k1 = 1/r, k2 = cos v/(R + r cos v), E = (R + r cos v)²,
/// G = r², at random parameters, to 1e-12 relative.
#[test]
fn torus_values_are_the_closed_forms() {
    let t = TempDir::new("surface-torus");
    let mut rng = egregium_testkit::Rng(7);
    for _ in 0..6 {
        let (big, r) = (rng.range(1.0, 3.0), rng.range(0.1, 0.9));
        let tau = std::f64::consts::TAU;
        let (u, v) = (rng.range(0.0, tau), rng.range(0.0, tau));
        let params = format!("R={big},r={r}");
        let uv = format!("{u},{v}");
        let run = egregium(
            t.dir(),
            [
                "surface", "torus", "--param", &params, "--uv", &uv, "--json",
            ],
        );
        let j = run.success().json();
        for k in KEYS {
            assert!(j.get(k).is_some(), "missing {k}: {j}");
        }
        assert_eq!(j["regularity"], "regular");
        let rho = big + r * v.cos();
        let k = v.cos() / (r * rho);
        // Relative 1e-12 of the largest curvature: K can pass through 0 (v = π/2).
        assert_near(&j["gaussian"], k, 1e-12 / (r * r), "gaussian");
        assert_near(&j["k1"], 1.0 / r, 1e-12 / r, "k1");
        assert_near(&j["k2"], v.cos() / rho, 1e-12 / r, "k2");
        assert_near(
            &j["mean"],
            0.5 * (1.0 / r + v.cos() / rho),
            1e-12 / r,
            "mean",
        );
        let first = &j["first_fundamental_form"];
        assert_near(&first[0][0], rho * rho, 1e-12 * rho * rho, "E");
        assert_near(&first[1][1], r * r, 1e-12 * r * r, "G");
        assert_near(&first[0][1], 0.0, 1e-12 * rho * r, "F");
        // The shape operator's trace and determinant are 2H and K.
        let s = &j["shape_operator"];
        let (tr, det) = (
            f(&s[0][0]) + f(&s[1][1]),
            f(&s[0][0]) * f(&s[1][1]) - f(&s[0][1]) * f(&s[1][0]),
        );
        assert!((tr - 2.0 * f(&j["mean"])).abs() < 1e-11 / r && (det - k).abs() < 1e-11 / (r * r));
        // Outward: the normal points away from the tube's centre line.
        let (p, n) = (&j["point"], &j["normal"]);
        let centre = [big * u.cos(), big * u.sin(), 0.0];
        let out: f64 = (0..3).map(|a| (f(&p[a]) - centre[a]) * f(&n[a])).sum();
        assert!((out - r).abs() < 1e-12, "{out}");
    }
}

/// At the sphere's pole the parametrisation is singular: the exact limit, with the shape
/// operator null; at the cone's apex there is no tangent plane: curvatures null.
#[test]
fn singular_points_are_documented_limits() {
    let t = TempDir::new("surface-singular");
    let j = egregium(
        t.dir(),
        [
            "surface", "sphere", "--param", "r=2", "--uv", "0,1", "--json",
        ],
    )
    .success()
    .json();
    assert_eq!(j["regularity"], "exact_limit");
    assert!(j["shape_operator"].is_null(), "{j}");
    for k in ["k1", "k2", "mean"] {
        assert_near(&j[k], 0.5, 1e-15, k);
    }
    assert_near(&j["gaussian"], 0.25, 1e-15, "gaussian");
    assert_eq!(j["normal"], serde_json::json!([0.0, 0.0, 1.0]));
    let j = egregium(t.dir(), ["surface", "cone", "--uv", "1,0", "--json"])
        .success()
        .json();
    assert_eq!(j["regularity"], "singular");
    for k in [
        "k1",
        "k2",
        "d1",
        "d2",
        "mean",
        "gaussian",
        "second_fundamental_form",
        "shape_operator",
    ] {
        assert!(j[k].is_null(), "{k}: {j}");
    }
    assert_eq!(j["point"], serde_json::json!([0.0, 0.0, 0.0]));
    // Minimal surfaces: H = 0.
    for name in ["helicoid", "catenoid", "enneper"] {
        let j = egregium(t.dir(), ["surface", name, "--uv", "0.3,0.2", "--json"])
            .success()
            .json();
        assert_near(&j["mean"], 0.0, 1e-12 * f(&j["k1"]).abs(), name);
    }
    let r = egregium(t.dir(), ["surface", "sphere", "--uv", "0,0"]).success();
    assert!(
        r.stdout.starts_with("sphere (r = 1) at (u, v) = (0, 0)\n"),
        "{r:#?}"
    );
    assert!(
        r.stdout.contains("  shape operator:          n/a\n"),
        "{r:#?}"
    );
    assert!(
        r.stdout
            .contains("  first fundamental form:  [[1, 0], [0, 0]]\n"),
        "{r:#?}"
    );
}

/// `--grid NU,NV -o OUT.ply`: a watertight torus whose vertex properties are the exact
/// curvatures at the vertices; OBJ gets normals only with --normals.
#[test]
fn grid_writes_the_mesh_with_exact_properties() {
    let t = TempDir::new("surface-grid");
    let r = egregium(
        t.dir(),
        [
            "surface",
            "torus",
            "--param",
            "R=2,r=0.5",
            "--grid",
            "24,12",
            "-o",
            "t.ply",
        ],
    )
    .success();
    assert_eq!(
        r.stdout,
        "torus (R = 2, r = 0.5): 24x12 grid -> t.ply: 288 vertices, 576 triangles (exact \
         normals and k1, k2, mean, gaussian as vertex properties)\n"
    );
    let loaded = egregium::io::read(t.path("t.ply")).unwrap();
    let soup = &loaded.soup;
    let prop = |name: &str| -> Vec<f64> {
        let p = soup.attributes.extra_vertex.iter().find(|p| p.name == name);
        match &p.unwrap_or_else(|| panic!("no {name}")).data {
            PropertyData::Scalar { values, .. } => values.clone(),
            PropertyData::List { .. } => panic!("{name} is a list"),
        }
    };
    let (k, h) = (prop("gaussian"), prop("mean"));
    assert!(soup.attributes.vertex_normals.is_some());
    for (i, p) in soup.positions.iter().enumerate() {
        // v from the position: the angle around the tube.
        let v = p[2].atan2(p[0].hypot(p[1]) - 2.0);
        let rho = 2.0 + 0.5 * v.cos();
        assert!(
            (k[i] - v.cos() / (0.5 * rho)).abs() < 1e-12,
            "vertex {i}: {}",
            k[i]
        );
        assert!(
            (h[i] - 0.5 * (2.0 + v.cos() / rho)).abs() < 1e-12,
            "vertex {i}: {}",
            h[i]
        );
    }
    let info = egregium(t.dir(), ["info", "t.ply", "--json"])
        .success()
        .json();
    assert_eq!(
        (info["is_watertight"].as_bool(), info["genus"].as_i64()),
        (Some(true), Some(1))
    );
    // OBJ: positions and triangles; with --normals also `vn`.
    for (extra, vn) in [(None, 0), (Some("--normals"), 288)] {
        let mut args = vec!["surface", "torus", "--grid", "24,12", "-o", "t.obj"];
        args.extend(extra);
        egregium(t.dir(), args).success();
        let obj = std::fs::read_to_string(t.path("t.obj")).unwrap();
        assert_eq!(obj.lines().filter(|l| l.starts_with("v ")).count(), 288);
        assert_eq!(obj.lines().filter(|l| l.starts_with("vn ")).count(), vn);
        assert_eq!(obj.lines().filter(|l| l.starts_with("f ")).count(), 576);
    }
}

#[test]
fn bad_arguments_are_one_line_errors() {
    let t = TempDir::new("surface-errors");
    let e = error_line(egregium(t.dir(), ["surface", "tours", "--uv", "0,0"]));
    assert!(
        e.starts_with(
            "egregium: unknown surface `tours`; valid names: plane, sphere, ellipsoid, torus"
        ),
        "{e}"
    );
    let e = error_line(egregium(
        t.dir(),
        ["surface", "torus", "--param", "a=1", "--uv", "0,0"],
    ));
    assert_eq!(
        e,
        "egregium: torus has no parameter `a`; valid parameters: R, r"
    );
    let e = error_line(egregium(
        t.dir(),
        ["surface", "torus", "--param", "r=2", "--uv", "0,0"],
    ));
    assert_eq!(
        e,
        "egregium: torus: parameter `R` = 1 is invalid: must exceed r = 2"
    );
    let e = error_line(egregium(t.dir(), ["surface", "torus", "--uv", "0,7"]));
    assert!(e.contains("v = 7 is outside the domain [0, 6.28318"), "{e}");
    let e = error_line(egregium(
        t.dir(),
        ["surface", "torus", "--grid", "2,8", "-o", "t.ply"],
    ));
    assert!(
        e.contains("grid steps in u = 2 is invalid: must be ≥ 3 along a periodic direction"),
        "{e}"
    );
    // A grid beyond the cap is refused before anything is allocated.
    let e = error_line(egregium(
        t.dir(),
        ["surface", "plane", "--grid", "100000,100000", "-o", "t.ply"],
    ));
    assert!(e.contains("(nu + 1)(nv + 1) must be ≤ 16777216"), "{e}");
    assert!(!t.path("t.ply").exists());
    let e = error_line(egregium(
        t.dir(),
        ["surface", "plane", "--grid", "4,4", "-o", "t.xyz"],
    ));
    assert!(e.contains("t.xyz"), "{e}");
    // Usage errors: --grid without -o, -o or --normals without --grid, --json with --grid,
    // --uv malformed, neither --uv nor --grid.
    egregium(t.dir(), ["surface", "plane", "--grid", "4,4"]).failure();
    egregium(t.dir(), ["surface", "plane", "--uv", "0,0", "-o", "x.ply"]).failure();
    egregium(t.dir(), ["surface", "plane", "--uv", "0,0", "--normals"]).failure();
    egregium(
        t.dir(),
        ["surface", "plane", "--grid", "4,4", "-o", "x.ply", "--json"],
    )
    .failure();
    let r = egregium(t.dir(), ["surface", "plane", "--uv", "1"]).failure();
    assert!(r.stderr.contains("expected U,V"), "{r:#?}");
    egregium(t.dir(), ["surface", "plane"]).failure();
    let r = egregium(t.dir(), ["surface", "--help"]).success();
    assert!(
        r.stdout.contains("torus") && r.stdout.contains("R = 1 (major radius)"),
        "{r:#?}"
    );
}
