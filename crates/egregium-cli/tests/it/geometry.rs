//! `egregium curvature` and `egregium normals`.

use crate::{CUBE_OBJ, SQUARE_WITH_STRAY_OBJ, TempDir, egregium, test_data};

#[test]
fn curvature_csv_has_one_row_per_input_vertex() {
    let t = TempDir::new("curvature-csv");
    t.write("sq.obj", SQUARE_WITH_STRAY_OBJ);
    let r = egregium(t.dir(), ["curvature", "sq.obj"]).success();
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines[0], "vertex,gaussian,mean,angle_defect,area");
    assert_eq!(lines.len(), 1 + 5, "{r:#?}");
    // The flat square: zero curvature inside (no interior vertex here), the boundary
    // corners turn by π/2 (π − Σθ), a quarter of the area each.
    for (v, line) in lines[1..5].iter().enumerate() {
        let c: Vec<&str> = line.split(',').collect();
        assert_eq!(c[0], v.to_string());
        assert_eq!(c[2].parse::<f64>().unwrap(), 0.0, "{line}");
        let d: f64 = c[3].parse().unwrap();
        assert!((d - std::f64::consts::FRAC_PI_2).abs() < 1e-15, "{line}");
        let a: f64 = c[4].parse().unwrap();
        assert!((a - 0.25).abs() < 1e-15, "{line}");
    }
    // The stray vertex: all nan.
    assert_eq!(lines[5], "4,nan,nan,nan,nan");
}

#[test]
fn curvature_json_summary_and_output_file() {
    let t = TempDir::new("curvature-json");
    t.write("cube.obj", CUBE_OBJ);
    let r = egregium(t.dir(), ["curvature", "cube.obj", "-o", "k.csv", "--json"]).success();
    let j = r.json();
    assert_eq!(j["n_vertices"], 8);
    assert_eq!(j["gauss_bonnet"]["euler_characteristic"], 2);
    let err = j["gauss_bonnet"]["error"].as_f64().unwrap();
    assert!(err.abs() < 1e-12, "{j}");
    // Every cube corner: defect π/2.
    let d = &j["angle_defect"];
    for k in ["min", "max", "p50"] {
        assert!((d[k].as_f64().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-14);
    }
    let csv = std::fs::read_to_string(t.path("k.csv")).unwrap();
    assert_eq!(csv.lines().count(), 9);
    assert!(!csv.contains("nan"));
}

#[test]
fn curvature_of_spot_in_loading_order() {
    let t = TempDir::new("curvature-spot");
    let spot = test_data().join("spot.obj");
    egregium(
        t.dir(),
        [
            "curvature".as_ref(),
            spot.as_os_str(),
            "-o".as_ref(),
            "k.csv".as_ref(),
        ],
    )
    .success();
    let csv = std::fs::read_to_string(t.path("k.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2930);
    assert!(rows.iter().enumerate().all(|(i, r)| r[0] == i as f64));
    // Gauss–Bonnet over the rows (closed, χ = 2).
    let total: f64 = rows.iter().map(|r| r[3]).sum();
    assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-9);
    // Mean curvature of the cow is mostly positive (a convex-ish closed surface).
    let pos = rows.iter().filter(|r| r[2] > 0.0).count();
    assert!(pos > 2930 * 3 / 4, "{pos}");
}

#[test]
fn normals_are_written_as_ply_properties() {
    let t = TempDir::new("normals-ply");
    t.write("cube.obj", CUBE_OBJ);
    let r = egregium(
        t.dir(),
        ["normals", "cube.obj", "-o", "n.ply", "--weighting", "angle"],
    )
    .success();
    assert!(r.stdout.contains("8 vertex normals"), "{r:#?}");
    let loaded = egregium::io::read(t.path("n.ply")).unwrap();
    let n = loaded
        .soup
        .attributes
        .vertex_normals
        .expect("normals written");
    assert_eq!(n.len(), 8);
    // Cube corner normals point along the diagonal away from the centre.
    for (p, q) in loaded.soup.positions.iter().zip(&n) {
        for k in 0..3 {
            let want = (p[k] - 0.5).signum() / 3f64.sqrt();
            assert!((q[k] - want).abs() < 1e-12, "{p:?} {q:?}");
        }
    }
}

#[test]
fn normals_of_a_stray_vertex_are_zero_and_noted() {
    let t = TempDir::new("normals-stray");
    t.write("sq.obj", SQUARE_WITH_STRAY_OBJ);
    let r = egregium(t.dir(), ["normals", "sq.obj", "-o", "n.ply"]).success();
    assert!(r.stderr.contains("1 vertices have no normal"), "{r:#?}");
    let n = egregium::io::read(t.path("n.ply"))
        .unwrap()
        .soup
        .attributes
        .vertex_normals
        .unwrap();
    assert_eq!(n[4], [0.0; 3]);
    assert_eq!(n[0], [0.0, 0.0, 1.0]);
}

#[test]
fn curvature_of_a_missing_file_fails_with_one_line() {
    let t = TempDir::new("curvature-missing");
    let r = egregium(t.dir(), ["curvature", "nope.obj"]).failure();
    assert_eq!(r.stderr_lines().len(), 1, "{r:#?}");
}
