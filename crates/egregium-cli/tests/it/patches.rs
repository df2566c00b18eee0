//! `egregium patches`: the teapot's report (its known structure), the welded mesh as OBJ
//! and PLY, the per-patch samples, --flip and --basis, and the bad-`.bpt` corpus.

use std::path::PathBuf;

use crate::{TempDir, csv_rows, egregium, error_line};

/// The repository's corrected teapot (the shared copy lost its minus signs).
fn teapot() -> PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../egregium-parametric/tests/data/teapot.bpt")
}

fn teapot_text() -> String {
    std::fs::read_to_string(teapot()).unwrap()
}

/// The report's keys (issue 14) and the teapot's known structure: 32 patches; at 16 steps
/// 32·17² grid points less the welded ones, 32·2·16² − 8·16 triangles (the fans at the lid's
/// and the bottom's centres); 6 boundary loops (rim, lid edge, the handle's and the spout's
/// two ends); 52 shared, 16 open and 8 collapsed edges, C⁰ at rounding, G¹ to 2e-6°.
#[test]
fn teapot_report_has_its_known_structure() {
    let t = TempDir::new("patches-report");
    let tp = teapot().display().to_string();
    let j = egregium(t.dir(), ["patches", &tp, "--json"])
        .success()
        .json();
    for k in [
        "n_patches",
        "n_vertices",
        "n_triangles",
        "is_watertight",
        "n_boundary_loops",
        "surface_area",
        "bbox_min",
        "bbox_max",
        "continuity",
    ] {
        assert!(j.get(k).is_some(), "missing {k}: {j}");
    }
    assert_eq!(j["n_patches"], 32);
    assert_eq!(j["steps"], 16);
    assert_eq!(j["n_vertices"], 8257);
    assert_eq!(j["n_triangles"], 32 * 2 * 16 * 16 - 8 * 16);
    assert_eq!(j["is_watertight"], false);
    assert_eq!(j["n_boundary_loops"], 6);
    assert_eq!(j["bbox_min"], serde_json::json!([-3.0, -2.0, 0.0]));
    assert_eq!(j["bbox_max"][2], 3.15);
    // The area converges to the surface's from below (inscribed triangles).
    let area = j["surface_area"].as_f64().unwrap();
    assert!((52.0..53.0).contains(&area), "{area}");
    assert!(
        j["volume"].as_f64().unwrap() < 0.0,
        "the teapot's patches face inwards"
    );
    let c = &j["continuity"];
    assert_eq!(
        (
            &c["n_shared_edges"],
            &c["n_open_edges"],
            &c["n_collapsed_edges"],
            &c["n_ambiguous_edges"]
        ),
        (
            &serde_json::json!(52),
            &serde_json::json!(16),
            &serde_json::json!(8),
            &serde_json::json!(0)
        )
    );
    assert!(c["c0_max_gap"].as_f64().unwrap() < 1e-15, "{c}");
    assert!(c["g1_max_angle_deg"].as_f64().unwrap() < 2e-6, "{c}");
    assert!(
        (c["c1_max_jump"].as_f64().unwrap() - 2.19375).abs() < 1e-12,
        "{c}"
    );
    // Flipped, the same surface faces outwards.
    let f = egregium(t.dir(), ["patches", &tp, "--flip", "--json"])
        .success()
        .json();
    assert!(f["volume"].as_f64().unwrap() > 0.0);
    assert_eq!(
        (&f["n_vertices"], &f["surface_area"]),
        (&j["n_vertices"], &j["surface_area"])
    );
    // The human report.
    let r = egregium(t.dir(), ["patches", &tp, "--steps", "4"]).success();
    for line in [
        "Patches\n",
        "  patches:                32\n",
        "  shared edges:           52\n",
        "  watertight:             no\n",
    ] {
        assert!(r.stdout.contains(line), "{line:?}: {r:#?}");
    }
    // The B-spline reading is another surface: its patches no longer meet.
    let b = egregium(t.dir(), ["patches", &tp, "--basis", "bspline", "--json"])
        .success()
        .json();
    assert_eq!(b["basis"], "bspline");
    assert!(
        b["continuity"]["n_shared_edges"].as_u64().unwrap() < 52,
        "{b}"
    );
}

/// `-o OUT.obj` writes positions and triangles (with --normals the exact normals), `-o
/// OUT.ply` also the curvature properties; one line on stdout; the files read back with
/// the counts of the report.
#[test]
fn tessellation_is_written() {
    let t = TempDir::new("patches-mesh");
    let tp = teapot().display().to_string();
    let r = egregium(t.dir(), ["patches", &tp, "--steps", "8", "-o", "t.obj"]).success();
    assert_eq!(
        r.stdout,
        format!(
            "{tp} -> t.obj: 32 patches, 8 steps per patch edge, 2081 vertices, 4032 triangles\n"
        )
    );
    let obj = std::fs::read_to_string(t.path("t.obj")).unwrap();
    let count = |p: &str| obj.lines().filter(|l| l.starts_with(p)).count();
    assert_eq!((count("v "), count("vn "), count("f ")), (2081, 0, 4032));
    egregium(
        t.dir(),
        ["patches", &tp, "--steps", "8", "-o", "t.obj", "--normals"],
    )
    .success();
    let obj = std::fs::read_to_string(t.path("t.obj")).unwrap();
    assert_eq!(obj.lines().filter(|l| l.starts_with("vn ")).count(), 2081);
    let r = egregium(
        t.dir(),
        ["patches", &tp, "--steps", "8", "-o", "t.ply", "--json"],
    )
    .success();
    assert_eq!(
        r.json()["n_vertices"],
        2081,
        "--json with -o still prints the report"
    );
    let soup = egregium::io::read(t.path("t.ply")).unwrap().soup;
    let names: Vec<&str> = soup
        .attributes
        .extra_vertex
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(names, ["k1", "k2", "mean", "gaussian"]);
    let info = egregium(t.dir(), ["info", "t.ply", "--json"])
        .success()
        .json();
    assert_eq!(
        (&info["n_boundary_loops"], &info["is_edge_manifold"]),
        (&serde_json::json!(6), &serde_json::json!(true))
    );
    assert_eq!(info["n_faces_zero_area"], 0);
}

/// `--samples N -o OUT.csv`: N × N rows per patch; the corners are the corner control points
/// (a Bézier patch interpolates them), and the normals are unit.
#[test]
fn samples_are_written_per_patch() {
    let t = TempDir::new("patches-samples");
    let tp = teapot().display().to_string();
    let r = egregium(t.dir(), ["patches", &tp, "--samples", "3", "-o", "s.csv"]).success();
    assert!(
        r.stdout
            .contains("-> s.csv: 3x3 samples per patch, 288 rows"),
        "{r:#?}"
    );
    let rows = csv_rows(&t.path("s.csv"), "patch,u,v,x,y,z,nx,ny,nz,mean,gaussian");
    assert_eq!(rows.len(), 32 * 9);
    let text = teapot_text();
    let p00: Vec<f64> = text
        .lines()
        .nth(2)
        .unwrap()
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(&rows[0][..6], &[0.0, 0.0, 0.0, p00[0], p00[1], p00[2]]);
    assert_eq!((rows[4][1], rows[4][2]), (0.5, 0.5));
    for row in &rows {
        let n = (row[6] * row[6] + row[7] * row[7] + row[8] * row[8]).sqrt();
        assert!((n - 1.0).abs() < 1e-12, "{row:?}");
        assert!(row[9].is_finite() && row[10].is_finite(), "{row:?}");
    }
    let e = error_line(egregium(
        t.dir(),
        ["patches", &tp, "--samples", "1", "-o", "s.csv"],
    ));
    assert!(e.contains("--samples 1: must be at least 2"), "{e}");
    let e = error_line(egregium(
        t.dir(),
        ["patches", &tp, "--samples", "100000", "-o", "s.csv"],
    ));
    assert!(e.contains("n² · patches ≤ 16777216"), "{e}");
}

/// The bad-`.bpt` corpus: a wrong count (too many, too few), a degree over the cap, a
/// non-finite coordinate, trailing garbage, a huge declared count: one line naming the file
/// and the line, exit 2.
#[test]
fn bad_bpt_files_name_the_line() {
    let t = TempDir::new("patches-bad");
    let text = teapot_text();
    let lines: Vec<&str> = text.lines().collect();
    let with = |k: usize, line: &str| {
        let mut l = lines.clone();
        l[k] = line;
        l.join("\n") + "\n"
    };
    for (name, body, says) in [
        (
            "count33.bpt",
            with(0, "33"),
            "bpt line 546: unexpected end of file: expected the degrees of patch 33 of 33",
        ),
        (
            "count31.bpt",
            with(0, "31"),
            "bpt line 529: trailing data after the last of the 31 patches",
        ),
        (
            "huge.bpt",
            with(0, "18446744073709551615"),
            "bpt line 546: unexpected end of file: expected the degrees of patch 33 of \
             18446744073709551615",
        ),
        (
            "degree.bpt",
            with(1, "40 3"),
            "bpt line 2: degree `40` is not an integer in 1..=32",
        ),
        (
            "nan.bpt",
            with(4, "1 nan 2"),
            "bpt line 5: coordinate `nan` is not finite",
        ),
        (
            "inf.bpt",
            with(4, "1 1e999 2"),
            "bpt line 5: coordinate `1e999` is not finite",
        ),
        (
            "garbage.bpt",
            format!("{text}garbage\n"),
            "bpt line 546: trailing data after the last of the 32 patches",
        ),
        (
            "empty.bpt",
            String::new(),
            "bpt line 1: unexpected end of file: expected the number of patches",
        ),
    ] {
        t.write(name, body);
        let e = error_line(egregium(t.dir(), ["patches", name]));
        assert_eq!(e, format!("egregium: {name}: {says}"), "{name}");
    }
    t.write("none.bpt", "0\n");
    let e = error_line(egregium(t.dir(), ["patches", "none.bpt"]));
    assert_eq!(e, "egregium: none.bpt: the file has no patches");
    let e = error_line(egregium(t.dir(), ["patches", "missing.bpt"]));
    assert!(e.starts_with("egregium: missing.bpt: "), "{e}");
    let tp = teapot().display().to_string();
    let e = error_line(egregium(t.dir(), ["patches", &tp, "--steps", "0"]));
    assert!(e.contains("steps per patch edge = 0 is invalid"), "{e}");
    let e = error_line(egregium(t.dir(), ["patches", &tp, "--steps", "100000"]));
    assert!(e.contains("(steps + 1)² · patches ≤ 16777216"), "{e}");
    t.write(
        "quad.bpt",
        "1\n2 2\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 1\n2 1 0\n0 2 0\n1 2 0\n2 2 0\n",
    );
    let e = error_line(egregium(
        t.dir(),
        ["patches", "quad.bpt", "--basis", "bspline"],
    ));
    assert!(
        e.contains("the B-spline basis needs bicubic patches"),
        "{e}"
    );
    // A biquadratic patch is fine in the Bézier basis.
    let j = egregium(t.dir(), ["patches", "quad.bpt", "--steps", "2", "--json"])
        .success()
        .json();
    assert_eq!(
        (&j["n_vertices"], &j["n_triangles"]),
        (&serde_json::json!(9), &serde_json::json!(8))
    );
}
