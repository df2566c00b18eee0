//! `egregium spectrum`.

use serde_json::Value;

use crate::{CUBE_OBJ, SQUARE_WITH_STRAY_OBJ, TempDir, egregium, test_data};

fn eigenvalues(j: &Value) -> Vec<f64> {
    j["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

/// The eigenvalues of `tests/data/reference/geom/NAME` (one per line after a header).
fn reference_eigenvalues(name: &str) -> Vec<f64> {
    let csv = test_data().join("reference/geom").join(name);
    std::fs::read_to_string(&csv)
        .unwrap_or_else(|e| panic!("{}: {e}", csv.display()))
        .lines()
        .skip(1)
        .map(|l| l.parse().unwrap())
        .collect()
}

/// `egregium spectrum spot.obj --k 4 --json` with `extra` options, parsed.
fn spot_json(test: &str, extra: &[&str]) -> Value {
    let t = TempDir::new(test);
    let spot = egregium_testkit::spot();
    let mut args: Vec<&std::ffi::OsStr> = vec!["spectrum".as_ref(), spot.as_os_str()];
    for a in ["--k", "4", "--json"].iter().chain(extra) {
        args.push(a.as_ref());
    }
    egregium(t.dir(), args).success().json()
}

#[test]
fn spot_json_matches_scipy() {
    let j = spot_json("spectrum-spot", &[]);
    for key in [
        "input",
        "laplacian",
        "mass",
        "n_vertices",
        "n_components",
        "eigenvalues",
    ] {
        assert!(j.get(key).is_some(), "{key} missing: {j}");
    }
    assert_eq!(j["laplacian"], "cotan");
    assert_eq!(j["mass"], "mixed_voronoi");
    assert_eq!(j["n_vertices"], 2930);
    let v = eigenvalues(&j);
    // scipy eigsh on libigl's matrices (../shared/peers/results/oracle_spot.json).
    let scipy = [1.5918829420690657, 4.637369800372624, 6.737552428974555];
    assert!(v[0].abs() < 1e-9);
    for (a, b) in v[1..].iter().zip(scipy) {
        assert!((a - b).abs() <= 1e-6 * b, "{a} vs {b}");
    }
}

#[test]
fn full_mass_matches_scipy() {
    let j = spot_json("spectrum-full", &["--mass", "full"]);
    assert_eq!(j["mass"], "full");
    let v = eigenvalues(&j);
    // scipy eigsh on libigl's cotmatrix and FULL massmatrix (the reference the geom tests
    // read, made by make_full_mass_reference.py).
    let scipy = reference_eigenvalues("full_mass_eigs_spot.csv");
    assert!(v[0].abs() < 1e-9);
    assert_eq!(v.len(), 4);
    for (a, b) in v[1..].iter().zip(&scipy[1..]) {
        // Measured: at most 2.5e-14 relative.
        assert!((a - b).abs() <= 1e-12 * b, "{a} vs {b}");
    }
}

#[test]
fn eigenvectors_csv_per_input_vertex_with_nan_for_strays() {
    let t = TempDir::new("spectrum-csv");
    t.write("sq.obj", SQUARE_WITH_STRAY_OBJ);
    let r = egregium(t.dir(), ["spectrum", "sq.obj", "--k", "2", "-o", "phi.csv"]).success();
    assert!(r.stdout.contains("eigenvectors -> phi.csv"), "{r:#?}");
    let csv = std::fs::read_to_string(t.path("phi.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "vertex,phi0,phi1");
    assert_eq!(lines.len(), 1 + 5);
    assert_eq!(lines[5], "4,nan,nan");
    // φ0 is constant, M-normalized on a unit-area square: 1 everywhere.
    for l in &lines[1..5] {
        let phi0: f64 = l.split(',').nth(1).unwrap().parse().unwrap();
        assert!((phi0 - 1.0).abs() < 1e-12, "{l}");
    }
}

#[test]
fn robust_laplacian_on_a_cube_and_bad_requests() {
    let t = TempDir::new("spectrum-robust");
    t.write("cube.obj", CUBE_OBJ);
    let r = egregium(
        t.dir(),
        [
            "spectrum",
            "cube.obj",
            "--k",
            "4",
            "--laplacian",
            "robust",
            "--json",
        ],
    )
    .success();
    let j = r.json();
    assert_eq!(j["laplacian"], "robust");
    assert_eq!(j["n_components"], 1);
    // The cube's surface area is 6: the robust mass adds nothing (no mollification needed).
    assert!(
        (j["robust"]["area"].as_f64().unwrap() - 6.0).abs() < 1e-12,
        "{j}"
    );
    let v = eigenvalues(&j);
    assert!(v[0].abs() < 1e-9 && v[1] > 0.1, "{v:?}");
    // More eigenpairs than vertices: exit 2 with one line naming the file.
    let bad = egregium(t.dir(), ["spectrum", "cube.obj", "--k", "9"]).failure();
    assert_eq!(bad.stderr_lines().len(), 1, "{bad:#?}");
    assert!(
        bad.stderr.contains("cube.obj") && bad.stderr.contains("9 eigenpairs"),
        "{bad:#?}"
    );
}

/// cow.obj's pinched vertex: the default operator is that of the file's vertices (scipy's
/// eigsh on libigl's matrices, `operators_cow_eigs.csv`); `--split-non-manifold` takes the
/// half-edge mesh's, where the two fans are separate vertices (3 % lower λ₁) and the
/// eigenvector CSV has one more row (the second fan).
#[test]
fn cow_uses_the_file_operator_unless_split() {
    let t = TempDir::new("spectrum-cow");
    let cow = test_data().join("cow.obj");
    let scipy = reference_eigenvalues("operators_cow_eigs.csv");
    let run = |extra: &[&str]| {
        let mut args: Vec<&std::ffi::OsStr> = vec!["spectrum".as_ref(), cow.as_os_str()];
        for a in ["--k", "4", "--json", "-o", "phi.csv"].iter().chain(extra) {
            args.push(a.as_ref());
        }
        let j = egregium(t.dir(), args).success().json();
        let rows = std::fs::read_to_string(t.dir().join("phi.csv")).unwrap();
        let split = !extra.is_empty();
        assert_eq!(j["vertices"], if split { "split" } else { "file" });
        (eigenvalues(&j), rows.lines().count() - 1)
    };
    let (file, n_file) = run(&[]);
    for (a, b) in file[1..].iter().zip(&scipy[1..4]) {
        assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
    }
    assert_eq!(n_file, 2903);
    let (split, n_split) = run(&["--split-non-manifold"]);
    assert_eq!(n_split, 2904);
    // Measured: 0.0655111 against 0.0673157.
    assert!(split[1] < 0.98 * file[1], "{} vs {}", split[1], file[1]);
}
