//! `egregium curve`: the Frenet frame at a parameter against the helix's closed forms, the
//! arc-length samples as CSV, undefined values as `null`, and one-line errors.

use serde_json::Value;

use crate::{TempDir, assert_near, csv_rows, egregium, error_line};

/// The keys `curve --t T --json` prints (issue 14), besides the curve, its parameters and t.
const KEYS: [&str; 7] = [
    "point",
    "tangent",
    "normal",
    "binormal",
    "curvature",
    "torsion",
    "arc_length",
];

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap_or_else(|| panic!("not a vector: {v}"));
    [0, 1, 2].map(|k| a[k].as_f64().unwrap())
}

/// Helix r(t) = (a cos t, a sin t, b t): κ = a/(a²+b²), τ = b/(a²+b²), s = t√(a²+b²), N
/// towards the axis, at random parameters, to 1e-12 relative.
#[test]
fn helix_values_are_the_closed_forms() {
    let t = TempDir::new("curve-helix");
    let mut rng = egregium_testkit::Rng(14);
    for _ in 0..5 {
        let (a, b, s) = (
            rng.range(0.3, 3.0),
            rng.range(-1.0, 1.0),
            rng.range(0.0, 12.0),
        );
        let params = format!("a={a},b={b}");
        let ts = format!("{s}");
        let r = egregium(
            t.dir(),
            ["curve", "helix", "--param", &params, "--t", &ts, "--json"],
        )
        .success();
        let j = r.json();
        for k in KEYS {
            assert!(j.get(k).is_some(), "missing {k}: {j}");
        }
        assert_eq!(j["curve"], "helix");
        // serde_json reads floats to within an ulp, not always exactly.
        assert_near(&j["parameters"]["a"], a, 4.0 * f64::EPSILON * a, "a");
        assert_near(&j["parameters"]["b"], b, 4.0 * f64::EPSILON * b.abs(), "b");
        let c = a * a + b * b;
        // Relative 1e-12: each value is a few roundings from the closed form.
        assert_near(&j["curvature"], a / c, 1e-12 * a / c, "curvature");
        assert_near(&j["torsion"], b / c, 1e-12 * (1.0 / c), "torsion");
        assert_near(
            &j["arc_length"],
            s * c.sqrt(),
            1e-12 * s * c.sqrt(),
            "arc length",
        );
        let p = vec3(&j["point"]);
        let want = [a * s.cos(), a * s.sin(), b * s];
        assert!(
            (0..3).all(|k| (p[k] - want[k]).abs() < 1e-12 * (a + s)),
            "{p:?}"
        );
        let n = vec3(&j["normal"]);
        let axis = [-s.cos(), -s.sin(), 0.0];
        assert!((0..3).all(|k| (n[k] - axis[k]).abs() < 1e-12), "{n:?}");
        let (tg, bn) = (vec3(&j["tangent"]), vec3(&j["binormal"]));
        let dot = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
        assert!(dot(tg, n).abs() < 1e-12 && dot(tg, bn).abs() < 1e-12 && dot(n, bn).abs() < 1e-12);
    }
    // The human report names the curve and shows every key.
    let r = egregium(t.dir(), ["curve", "helix", "--t", "1"]).success();
    assert!(
        r.stdout.starts_with("helix (a = 1, b = 0.2) at t = 1\n"),
        "{r:#?}"
    );
    assert!(r.stdout.contains("  curvature:  0.9615384615\n"), "{r:#?}");
    assert!(r.stdout.contains("  arc length: 1.019803903\n"), "{r:#?}");
}

/// Where κ = 0 the normal, binormal and torsion are `null` (and `n/a` for humans), κ is 0.
#[test]
fn undefined_frame_is_null() {
    let t = TempDir::new("curve-line");
    let r = egregium(
        t.dir(),
        [
            "curve", "line", "--param", "a=3,c=4", "--t", "0.5", "--json",
        ],
    )
    .success();
    let j = r.json();
    for k in ["normal", "binormal", "torsion"] {
        assert!(j[k].is_null(), "{k}: {j}");
    }
    assert_eq!(j["curvature"].as_f64(), Some(0.0));
    assert_near(&j["arc_length"], 2.5, 1e-15, "arc length");
    let tg = vec3(&j["tangent"]);
    assert!(
        (tg[0] - 0.6).abs() < 1e-15 && tg[1] == 0.0 && (tg[2] - 0.8).abs() < 1e-15,
        "{tg:?}"
    );
    let r = egregium(t.dir(), ["curve", "line", "--t", "0.5"]).success();
    assert!(r.stdout.contains("  normal:     n/a\n"), "{r:#?}");
}

/// `--samples N -o OUT.csv`: N rows equally spaced in arc length, with κ and τ per row.
#[test]
fn samples_are_equally_spaced_in_arc_length() {
    let t = TempDir::new("curve-samples");
    let r = egregium(
        t.dir(),
        [
            "curve",
            "circle",
            "--param",
            "r=2",
            "--samples",
            "8",
            "-o",
            "c.csv",
        ],
    )
    .success();
    assert!(
        r.stdout
            .contains("8 samples equally spaced in arc length -> c.csv"),
        "{r:#?}"
    );
    let rows = csv_rows(&t.path("c.csv"), "t,s,x,y,z,curvature,torsion");
    assert_eq!(
        rows.len(),
        8,
        "a closed curve leaves its end (its start) out"
    );
    let step = 2.0 * std::f64::consts::PI * 2.0 / 8.0;
    for (k, row) in rows.iter().enumerate() {
        assert!(
            (row[1] - k as f64 * step).abs() < 1e-12,
            "s of row {k}: {row:?}"
        );
        assert!(
            (row[2].hypot(row[3]) - 2.0).abs() < 1e-12 && row[4] == 0.0,
            "{row:?}"
        );
        assert!(
            (row[5] - 0.5).abs() < 1e-14 && row[6].abs() < 1e-14,
            "κ, τ: {row:?}"
        );
    }
    // To stdout without -o; an open curve includes both ends; a line's τ is nan.
    let r = egregium(t.dir(), ["curve", "line", "--samples", "3"]).success();
    assert_eq!(
        r.stdout,
        "t,s,x,y,z,curvature,torsion\n0.0,0.0,0.0,0.0,0.0,0.0,nan\n0.5,0.5,0.5,0.0,0.0,0.0,nan\n\
         1.0,1.0,1.0,0.0,0.0,0.0,nan\n"
    );
}

/// Unknown names and parameters list the valid ones; bad values and counts say why; all
/// one line, exit 2.
#[test]
fn bad_arguments_are_one_line_errors() {
    let t = TempDir::new("curve-errors");
    let e = error_line(egregium(t.dir(), ["curve", "spiral", "--t", "1"]));
    assert_eq!(
        e,
        "egregium: unknown curve `spiral`; valid names: line, circle, ellipse, helix"
    );
    let e = error_line(egregium(
        t.dir(),
        ["curve", "helix", "--param", "r=1", "--t", "1"],
    ));
    assert_eq!(
        e,
        "egregium: helix has no parameter `r`; valid parameters: a, b"
    );
    let e = error_line(egregium(
        t.dir(),
        ["curve", "helix", "--param", "a=-1", "--t", "1"],
    ));
    assert!(e.contains("parameter `a` = -1 is invalid"), "{e}");
    let e = error_line(egregium(t.dir(), ["curve", "helix", "--t", "13"]));
    assert!(
        e.contains("t = 13 is outside the domain [0, 12.56637"),
        "{e}"
    );
    let e = error_line(egregium(t.dir(), ["curve", "helix", "--t", "nan"]));
    assert!(e.contains("t = NaN is outside the domain"), "{e}");
    let e = error_line(egregium(t.dir(), ["curve", "helix", "--samples", "1"]));
    assert!(
        e.contains("samples = 1 is invalid: must be in 2..=10000000"),
        "{e}"
    );
    let e = error_line(egregium(
        t.dir(),
        ["curve", "helix", "--samples", "20000000"],
    ));
    assert!(e.contains("must be in 2..=10000000"), "{e}");
    // Usage errors (clap's, exit 2): neither --t nor --samples, both, --json or -o with the
    // other one, a malformed --param.
    egregium(t.dir(), ["curve", "helix"]).failure();
    egregium(t.dir(), ["curve", "helix", "--t", "1", "--samples", "3"]).failure();
    egregium(t.dir(), ["curve", "helix", "--samples", "3", "--json"]).failure();
    egregium(t.dir(), ["curve", "helix", "--t", "1", "-o", "x.csv"]).failure();
    let r = egregium(t.dir(), ["curve", "helix", "--param", "a", "--t", "1"]).failure();
    assert!(r.stderr.contains("expected NAME=VALUE"), "{r:#?}");
    // --help lists the curves with their parameters.
    let r = egregium(t.dir(), ["curve", "--help"]).success();
    assert!(r.stdout.contains("helix") && r.stdout.contains("b = 0.2 (rise per radian)"));
}
