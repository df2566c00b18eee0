//! `egregium energy`: totals as JSON and text, the per-face CSV, correspondence errors.

use crate::{CUBE_OBJ, TempDir, egregium};

/// The unit cube of `CUBE_OBJ` with x scaled by `s`.
fn cube_stretched(s: f64) -> String {
    CUBE_OBJ
        .lines()
        .map(|l| match l.strip_prefix("v ") {
            Some(r) => {
                let x: Vec<f64> = r.split_whitespace().map(|t| t.parse().unwrap()).collect();
                format!("v {} {} {}", s * x[0], x[1], x[2])
            }
            None => l.to_owned(),
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn json_totals_of_a_stretched_cube() {
    let dir = TempDir::new("energy_json");
    let s = 2.0_f64;
    dir.write("ref.obj", CUBE_OBJ);
    dir.write("def.obj", cube_stretched(s));
    let j = egregium(dir.dir(), ["energy", "ref.obj", "def.obj", "--json"])
        .success()
        .json();
    for k in [
        "reference",
        "deformed",
        "options",
        "n_faces",
        "dropped_faces",
        "totals",
        "counts",
    ] {
        assert!(j.get(k).is_some(), "missing key {k}: {j}");
    }
    assert_eq!(j["n_faces"], 6);
    assert_eq!(j["counts"]["faces"], 12);
    let t = &j["totals"];
    let v = |k: &str| t[k].as_f64().unwrap_or_else(|| panic!("{k}: {t}"));
    // Faces normal to x (area 2) are unchanged; the four others (area 4) have G = diag(s², 1)
    // in a frame along x: metric (s² − 1)², area part ln² s, shape part ln² s / 2.
    let a = 4.0;
    assert!((v("reference_area") - 6.0).abs() < 1e-12);
    assert!((v("metric") - a * (s * s - 1.0).powi(2)).abs() < 1e-12);
    assert!((v("area") - a * s.ln().powi(2)).abs() < 1e-12);
    assert!((v("shape") - a * s.ln().powi(2) / 2.0).abs() < 1e-12);
    // μ = λ = 1: W = ½(s² − 1 − 2 ln s) + ¼(s² − 1 − 2 ln s).
    let w = 0.75 * (s * s - 1.0 - 2.0 * s.ln());
    assert!((v("membrane") - a * w).abs() < 1e-12);
    // A box stays a box: the dihedral angles are kept.
    assert!(v("bending_shell").abs() < 1e-20);
}

#[test]
fn per_face_csv_sums_to_the_totals() {
    let dir = TempDir::new("energy_csv");
    dir.write("ref.obj", CUBE_OBJ);
    dir.write("def.obj", cube_stretched(1.5));
    let run = egregium(
        dir.dir(),
        [
            "energy",
            "ref.obj",
            "def.obj",
            "-o",
            "faces.csv",
            "--mu",
            "2",
        ],
    )
    .success();
    assert!(run.stdout.contains("bending:") && run.stdout.contains("faces.csv"));
    let text = std::fs::read_to_string(dir.path("faces.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "face");
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 6);
    assert!(rows.iter().enumerate().all(|(i, r)| r[0] == i as f64));
    let json = egregium(
        dir.dir(),
        ["energy", "ref.obj", "def.obj", "--json", "--mu", "2"],
    )
    .success()
    .json();
    for k in ["membrane", "metric", "area", "shape", "bending_shell"] {
        let sum: f64 = rows.iter().map(|r| r[col(k)]).sum();
        let total = json["totals"][k].as_f64().unwrap();
        assert!((sum - total).abs() <= 1e-12 * total.abs().max(1.0), "{k}");
    }
    // Faces 0 and 1 (z = 0, z = 1) are stretched along x: det G = s² = 2.25.
    assert!((rows[0][col("det_g")] - 2.25).abs() < 1e-12);
    assert_eq!(json["options"]["mu"], 2.0);
}

#[test]
fn meshes_out_of_correspondence_fail_with_one_line() {
    let dir = TempDir::new("energy_errors");
    dir.write("ref.obj", CUBE_OBJ);
    dir.write("extra.obj", format!("{CUBE_OBJ}v 9 9 9\n"));
    let run = egregium(dir.dir(), ["energy", "ref.obj", "extra.obj"]).failure();
    let lines = run.stderr_lines();
    assert_eq!(lines.len(), 1, "{run:#?}");
    assert!(
        lines[0].contains("8 reference vertices against 9"),
        "{run:#?}"
    );
    assert!(run.stdout.is_empty());
    let run = egregium(
        dir.dir(),
        ["energy", "ref.obj", "ref.obj", "--lambda", "-1"],
    )
    .failure();
    let lines = run.stderr_lines();
    assert_eq!(lines.len(), 1, "{run:#?}");
    assert!(lines[0].contains("lambda = -1"), "{run:#?}");
    egregium(dir.dir(), ["energy", "ref.obj", "missing.obj"]).failure();
}
