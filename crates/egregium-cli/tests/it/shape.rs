//! `egregium normalize`, `egregium symmetry` and `egregium align`.

use serde_json::Value;

use crate::{SQUARE_WITH_STRAY_OBJ, TempDir, egregium};

/// A tetrahedron with one normal per corner (`vn`, `f v//vn`), asymmetric enough that the
/// PCA has distinct axes and decided signs.
const TETRA_WITH_NORMALS_OBJ: &str = "v 0 0 0\nv 4 0 0\nv 0 2 0\nv 0 0 1\n\
vn 0 0 -1\nvn 0 -1 0\nvn -1 0 0\nvn 0.2182178902359924 0.4364357804719848 0.8728715609439696\n\
f 1//1 3//1 2//1\nf 1//2 2//2 4//2\nf 1//3 4//3 3//3\nf 2//4 3//4 4//4\n";

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn mat4(v: &Value) -> [[f64; 4]; 4] {
    [0, 1, 2, 3].map(|i| [0, 1, 2, 3].map(|j| f(&v[i][j])))
}

/// The `v` and `vn` lines of an OBJ file.
fn obj_vectors(text: &str, key: &str) -> Vec<[f64; 3]> {
    text.lines()
        .filter_map(|l| l.strip_prefix(key).filter(|r| r.starts_with(' ')))
        .map(|r| {
            let x: Vec<f64> = r.split_whitespace().map(|t| t.parse().unwrap()).collect();
            [x[0], x[1], x[2]]
        })
        .collect()
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn normalize_writes_the_transformed_mesh_with_rotated_normals() {
    let t = TempDir::new("normalize-tetra");
    t.write("tetra.obj", TETRA_WITH_NORMALS_OBJ);
    let r = egregium(
        t.dir(),
        ["normalize", "tetra.obj", "-o", "out.obj", "--json"],
    )
    .success();
    let j = r.json();
    for key in [
        "input",
        "output",
        "center",
        "scale_by",
        "rotate",
        "pca",
        "transform",
        "centroid",
        "scale",
        "rotation",
        "eigenvalues",
        "skewness",
        "sign_rules",
        "sphere",
        "ambiguities",
    ] {
        assert!(j.get(key).is_some(), "no {key:?} in {j}");
    }
    assert_eq!(j["center"], "area");
    assert_eq!(j["ambiguities"], Value::Array(vec![]), "{j}");
    let l: Vec<f64> = (0..3).map(|i| f(&j["eigenvalues"][i])).collect();
    assert!(l[0] > l[1] && l[1] > l[2], "{l:?}");
    let m = mat4(&j["transform"]);
    assert_eq!(m[3], [0.0, 0.0, 0.0, 1.0]);
    let out = std::fs::read_to_string(t.path("out.obj")).unwrap();
    let input = obj_vectors(TETRA_WITH_NORMALS_OBJ, "v");
    let written = obj_vectors(&out, "v");
    assert_eq!(written.len(), 4);
    // every vertex is the 4×4 transform of the input (unit-area result: coordinates O(1),
    // written shortest-round-trip, so 1e-12 is rounding with room)
    for (p, q) in input.iter().zip(&written) {
        let want = [0, 1, 2].map(|i| m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3]);
        assert!(dist(want, *q) < 1e-12, "{want:?} vs {q:?}");
    }
    // the normals are rotated by R (the transform's linear part over its scale)
    let s = f(&j["scale"]);
    let n_in = obj_vectors(TETRA_WITH_NORMALS_OBJ, "vn");
    let n_out = obj_vectors(&out, "vn");
    assert_eq!(n_out.len(), 4);
    for (a, b) in n_in.iter().zip(&n_out) {
        let want = [0, 1, 2].map(|i| (m[i][0] * a[0] + m[i][1] * a[1] + m[i][2] * a[2]) / s);
        assert!(dist(want, *b) < 1e-12, "{want:?} vs {b:?}");
    }
    // the faces keep their corners and normal indices
    assert!(out.contains("f 1//1 3//1 2//1"), "{out}");
    // the result is centred with unit area
    let d = egregium(t.dir(), ["info", "out.obj", "--json"])
        .success()
        .json();
    assert!((f(&d["surface_area"]) - 1.0).abs() < 1e-12);
    for i in 0..3 {
        assert!(f(&d["centroid_area_weighted"][i]).abs() < 1e-12, "{d}");
    }
}

#[test]
fn normalize_options_and_human_output() {
    let t = TempDir::new("normalize-options");
    let spot = egregium_testkit::spot();
    let spot = spot.to_str().unwrap();
    let r = egregium(
        t.dir(),
        [
            "normalize",
            spot,
            "-o",
            "n.ply",
            "--center",
            "volume",
            "--scale",
            "minsphere",
            "--pca",
            "vertex",
        ],
    )
    .success();
    assert!(r.stdout.contains("eigenvalues:"), "{r:#?}");
    assert!(r.stdout.contains("ambiguities: none"), "{r:#?}");
    // the minimal enclosing sphere of the result has unit radius: its bounding box fits
    // in [-1, 1]³ about the sphere's centre, and its diagonal is at most 2√3
    let d = egregium(t.dir(), ["info", "n.ply", "--json"])
        .success()
        .json();
    let diag = f(&d["bbox_diagonal"]);
    assert!(diag > 1.0 && diag <= 2.0 * 3f64.sqrt(), "{diag}");
    let r = egregium(
        t.dir(),
        [
            "normalize",
            spot,
            "-o",
            "m.obj",
            "--rotate",
            "none",
            "--scale",
            "none",
            "--json",
        ],
    )
    .success();
    let j = r.json();
    assert_eq!(j["eigenvalues"], Value::Null);
    assert_eq!(f(&j["scale"]), 1.0);
    assert_eq!(j["rotation"][0][0], 1.0);
}

#[test]
fn normalize_errors_are_one_line() {
    let t = TempDir::new("normalize-errors");
    t.write("square.obj", SQUARE_WITH_STRAY_OBJ);
    let r = egregium(
        t.dir(),
        [
            "normalize",
            "square.obj",
            "-o",
            "o.obj",
            "--center",
            "volume",
        ],
    )
    .failure();
    let lines = r.stderr_lines();
    assert_eq!(lines.len(), 1, "{r:#?}");
    assert!(
        lines[0].starts_with("egregium: square.obj: the surface does not enclose a solid"),
        "{r:#?}"
    );
    assert!(!t.path("o.obj").exists());
    // -o is required
    egregium(t.dir(), ["normalize", "square.obj"]).failure();
}

#[test]
fn align_recovers_a_normalization() {
    let t = TempDir::new("align-spot");
    let spot = egregium_testkit::spot();
    let spot = spot.to_str().unwrap();
    // a normalized copy is a similar copy in vertex correspondence
    let n = egregium(t.dir(), ["normalize", spot, "-o", "n.obj", "--json"])
        .success()
        .json();
    let r = egregium(
        t.dir(),
        [
            "align", "n.obj", spot, "--scale", "-o", "back.obj", "--json",
        ],
    )
    .success();
    let j = r.json();
    assert_eq!(j["n_points"], 2930);
    assert_eq!(j["reflected"], false);
    // the fit undoes the normalization: scale 1/s, residual at the rounding of the
    // written coordinates (spot is ~1 unit)
    assert!((f(&j["scale"]) * f(&n["scale"]) - 1.0).abs() < 1e-12, "{j}");
    assert!(f(&j["rms"]) < 1e-13, "{j}");
    assert!(f(&j["kendall_distance"]) < 1e-12, "{j}");
    let a = egregium(t.dir(), ["info", "back.obj", "--json"])
        .success()
        .json();
    let b = egregium(t.dir(), ["info", spot, "--json"]).success().json();
    for i in 0..3 {
        assert!(
            (f(&a["centroid_area_weighted"][i]) - f(&b["centroid_area_weighted"][i])).abs() < 1e-12
        );
    }
    // without --scale the sizes differ: a large residual, the same Kendall distance
    let j = egregium(t.dir(), ["align", "n.obj", spot, "--json"])
        .success()
        .json();
    assert_eq!(f(&j["scale"]), 1.0);
    assert!(f(&j["rms"]) > 1e-3, "{j}");
    assert!(f(&j["kendall_distance"]) < 1e-12);
    let r = egregium(t.dir(), ["align", "n.obj", spot]).success();
    assert!(r.stdout.contains("kendall distance:"), "{r:#?}");
}

#[test]
fn align_needs_correspondence() {
    let t = TempDir::new("align-mismatch");
    t.write("square.obj", SQUARE_WITH_STRAY_OBJ);
    t.write("tetra.obj", TETRA_WITH_NORMALS_OBJ);
    let r = egregium(t.dir(), ["align", "square.obj", "tetra.obj"]).failure();
    let lines = r.stderr_lines();
    assert_eq!(lines.len(), 1, "{r:#?}");
    assert!(
        lines[0].contains("not in correspondence: 5 points against 4"),
        "{r:#?}"
    );
}

/// A tetrahedron symmetric under `x → −x` only (the apex leans towards +y).
const MIRROR_TETRA_OBJ: &str = "v -1 0 0\nv 1 0 0\nv 0 2 0\nv 0 0.5 3\n\
f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";

#[test]
fn symmetry_finds_the_mirror_plane() {
    let t = TempDir::new("symmetry-tetra");
    t.write("tetra.obj", MIRROR_TETRA_OBJ);
    let j = egregium(t.dir(), ["symmetry", "tetra.obj", "--json"])
        .success()
        .json();
    assert_eq!(j["input"], "tetra.obj");
    let planes = j["planes"].as_array().unwrap();
    assert_eq!(planes.len(), 3);
    let n0 = [0, 1, 2].map(|i| f(&planes[0]["plane"]["normal"][i]));
    // the x = 0 plane, to well under a degree (1e-3 rad) and 1e-3 of the size
    assert!(dist(n0, [1.0, 0.0, 0.0]) < 1e-3, "{n0:?}");
    assert!(f(&planes[0]["plane"]["offset"]).abs() < 1e-3);
    assert!(f(&planes[0]["score"]) > 0.95);
    // the other two are not symmetries of the tetrahedron
    assert!(f(&planes[1]["score"]) < 0.8, "{j}");
    assert!(f(&planes[0]["score"]) >= f(&planes[1]["score"]));
    assert!(f(&planes[1]["score"]) >= f(&planes[2]["score"]));
    let c = [0, 1, 2].map(|i| f(&j["center"][i]));
    assert!(c[0].abs() < 1e-3, "{c:?}");
    assert!(f(&j["sigma"]) > 0.0);

    let r = egregium(t.dir(), ["symmetry", "tetra.obj"]).success();
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines[0], "tetra.obj: 4 vertices, 4 faces");
    assert!(lines[1].starts_with("plane 0: normal "), "{}", r.stdout);
    assert!(lines[1].contains(", score 0.99"), "{}", r.stdout);
    assert!(lines[4].starts_with("centre of symmetry: "), "{}", r.stdout);
}

#[test]
fn symmetry_sample_count_is_limited() {
    let t = TempDir::new("symmetry-samples");
    t.write("tetra.obj", MIRROR_TETRA_OBJ);
    // one above egregium_shape::MAX_SAMPLES: refused before sampling, naming both counts
    let run = egregium(t.dir(), ["symmetry", "tetra.obj", "--samples", "5000001"]).failure();
    assert_eq!(
        run.stderr_lines(),
        ["egregium: tetra.obj: 5000001 surface samples asked for: at most 5000000 are drawn"],
        "{run:#?}"
    );
    assert!(run.stdout.is_empty(), "{run:#?}");
    // a count within the limit is used: the plane is still found
    let j = egregium(
        t.dir(),
        ["symmetry", "tetra.obj", "--samples", "5000", "--json"],
    )
    .success()
    .json();
    let n0 = [0, 1, 2].map(|i| f(&j["planes"][0]["plane"]["normal"][i]));
    assert!(dist(n0, [1.0, 0.0, 0.0]) < 1e-2, "{n0:?}");
}

#[test]
fn normalize_by_symmetry_puts_the_mirror_normal_on_x() {
    let t = TempDir::new("normalize-symmetry");
    t.write("tetra.obj", MIRROR_TETRA_OBJ);
    let j = egregium(
        t.dir(),
        [
            "normalize",
            "tetra.obj",
            "-o",
            "out.obj",
            "--rotate",
            "symmetry",
            "--json",
        ],
    )
    .success()
    .json();
    assert_eq!(j["rotate"], "symmetry");
    let e0 = [0, 1, 2].map(|i| f(&j["rotation"][0][i]));
    // the mirror normal, whichever sign the determinant gave it
    assert!(e0[0].abs() > 1.0 - 1e-6, "{e0:?}");
    assert_eq!(j["sign_rules"][0], "determinant");
    assert!(j["eigenvalues"].is_null());
    assert_eq!(j["symmetry"]["planes"].as_array().unwrap().len(), 3);
    let out = std::fs::read_to_string(t.path("out.obj")).unwrap();
    // the mirror pair (±1, 0, 0) lands on x ↦ −x of each other
    let v = obj_vectors(&out, "v");
    assert!((v[0][0] + v[1][0]).abs() < 1e-3 && (v[0][1] - v[1][1]).abs() < 1e-3);
}

#[test]
fn symmetry_errors_are_one_line() {
    let t = TempDir::new("symmetry-errors");
    t.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    let r = egregium(t.dir(), ["symmetry", "flat.obj"]).failure();
    let lines = r.stderr_lines();
    assert_eq!(lines.len(), 1, "{r:#?}");
    assert!(
        lines[0].starts_with("egregium: flat.obj: the shape is empty"),
        "{r:#?}"
    );
    egregium(t.dir(), ["symmetry", "missing.obj"]).failure();
}
