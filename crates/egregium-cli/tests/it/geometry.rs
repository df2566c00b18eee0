//! `egregium curvature` and `egregium normals`.

use crate::{CUBE_OBJ, SQUARE_WITH_STRAY_OBJ, TempDir, egregium, test_data};

#[test]
fn curvature_csv_has_one_row_per_input_vertex() {
    let t = TempDir::new("curvature-csv");
    t.write("sq.obj", SQUARE_WITH_STRAY_OBJ);
    let r = egregium(t.dir(), ["curvature", "sq.obj"]).success();
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(
        lines[0],
        "vertex,gaussian,mean,k1,k2,angle_defect,area,d1x,d1y,d1z,d2x,d2y,d2z,class"
    );
    assert_eq!(lines.len(), 1 + 5, "{r:#?}");
    // The flat square: zero curvature inside (no interior vertex here), the boundary
    // corners turn by π/2 (π − Σθ), a quarter of the area each.
    for (v, line) in lines[1..5].iter().enumerate() {
        let c: Vec<&str> = line.split(',').collect();
        assert_eq!(c[0], v.to_string());
        assert_eq!(c[2].parse::<f64>().unwrap(), 0.0, "{line}");
        // Flat: both principal curvatures 0, planar; d1, d2 in the plane z = 0.
        assert_eq!((c[3], c[4]), ("0.0", "0.0"), "{line}");
        let d: f64 = c[5].parse().unwrap();
        assert!((d - std::f64::consts::FRAC_PI_2).abs() < 1e-15, "{line}");
        let a: f64 = c[6].parse().unwrap();
        assert!((a - 0.25).abs() < 1e-15, "{line}");
        let dz: Vec<f64> = [9, 12].iter().map(|&k| c[k].parse().unwrap()).collect();
        assert_eq!(dz, [0.0, 0.0], "{line}");
        assert_eq!(c[13], "planar");
    }
    // The stray vertex: all nan.
    assert_eq!(
        lines[5],
        "4,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan"
    );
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
    let spot = egregium_testkit::spot();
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
    // The numeric columns (all but the class word).
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').take(13).map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2930);
    assert!(rows.iter().enumerate().all(|(i, r)| r[0] == i as f64));
    // Gauss–Bonnet over the rows (closed, χ = 2).
    let total: f64 = rows.iter().map(|r| r[5]).sum();
    assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-9);
    // Mean curvature of the cow is mostly positive (a convex-ish closed surface).
    let pos = rows.iter().filter(|r| r[2] > 0.0).count();
    assert!(pos > 2930 * 3 / 4, "{pos}");
    // k1 ≥ k2 everywhere, their mean has the sign of H at most vertices (two estimators of
    // one quantity), and the directions are unit and orthogonal.
    let agree = rows
        .iter()
        .filter(|r| (r[3] + r[4]).signum() == r[2].signum())
        .count();
    assert!(agree > 2930 * 9 / 10, "{agree}");
    for r in &rows {
        assert!(r[3] >= r[4]);
        let (d1, d2) = (&r[7..10], &r[10..13]);
        let dot = |a: &[f64], b: &[f64]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        assert!((dot(d1, d1) - 1.0).abs() < 1e-12 && dot(d1, d2).abs() < 1e-12);
    }
}

#[test]
fn curvature_ply_output_carries_the_columns() {
    let t = TempDir::new("curvature-ply");
    t.write("sq.obj", SQUARE_WITH_STRAY_OBJ);
    let r = egregium(t.dir(), ["curvature", "sq.obj", "-o", "k.ply"]).success();
    assert!(r.stdout.contains("k.ply: 5 vertices"), "{r:#?}");
    let loaded = egregium::io::read(t.path("k.ply")).unwrap();
    let a = &loaded.soup.attributes;
    let names: Vec<&str> = a.extra_vertex.iter().map(|p| p.name.as_str()).collect();
    // The CSV's columns, `vertex` implied by the row.
    let csv = egregium(t.dir(), ["curvature", "sq.obj"]).success().stdout;
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').skip(1).collect();
    assert_eq!(names, header);
    let col = |name: &str| match &a.extra_vertex.iter().find(|p| p.name == name).unwrap().data {
        egregium::core::PropertyData::Scalar { values, .. } => values.clone(),
        d => panic!("{name}: {d:?}"),
    };
    // Planar square (code 4) and the stray vertex: NaN values, class code 0.
    assert_eq!(col("class"), [4.0, 4.0, 4.0, 4.0, 0.0]);
    let k1 = col("k1");
    assert!(k1[..4].iter().all(|&k| k == 0.0) && k1[4].is_nan());
    assert!(a.comments.iter().any(|c| c.contains("3 parabolic")));
    assert_eq!(loaded.soup.n_faces(), 2);
}

#[test]
fn curvature_json_has_principal_statistics_and_classes() {
    let t = TempDir::new("curvature-classes");
    let spot = egregium_testkit::spot();
    let r = egregium(
        t.dir(),
        ["curvature".as_ref(), spot.as_os_str(), "--json".as_ref()],
    )
    .success();
    let j = r.json();
    let c = &j["classes"];
    let total: u64 = [
        "elliptic",
        "hyperbolic",
        "parabolic",
        "planar",
        "umbilic",
        "undefined",
    ]
    .iter()
    .map(|k| c[k].as_u64().unwrap())
    .sum();
    assert_eq!(total, 2930);
    // The cow is mostly convex, with saddles around the ears, legs and horns.
    assert!(
        c["elliptic"].as_u64().unwrap() > c["hyperbolic"].as_u64().unwrap(),
        "{c}"
    );
    assert!(c["hyperbolic"].as_u64().unwrap() > 0, "{c}");
    assert_eq!(c["undefined"], 0);
    let (k1, k2) = (&j["k1"], &j["k2"]);
    assert_eq!(k1["n_finite"], 2930);
    assert!(k1["p50"].as_f64().unwrap() > k2["p50"].as_f64().unwrap());
    assert!(k1["max"].as_f64().unwrap() >= k2["max"].as_f64().unwrap());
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
fn crease_normals_are_obj_corners() {
    let t = TempDir::new("normals-crease");
    t.write("cube.obj", CUBE_OBJ);
    // Below 90° every corner keeps its face's axis: 3 distinct normals at each of the 8
    // vertices; above, the 3 faces at a vertex average to its diagonal: 8 in all.
    for (deg, distinct) in [("80", 24), ("100", 8)] {
        let r = egregium(
            t.dir(),
            ["normals", "cube.obj", "-o", "c.obj", "--crease", deg],
        )
        .success();
        assert!(
            r.stdout
                .contains(&format!("24 corner normals, {distinct} distinct")),
            "{r:#?}"
        );
        let soup = egregium::io::read(t.path("c.obj")).unwrap().soup;
        let cn = soup
            .attributes
            .corner_normals
            .expect("corner normals written");
        assert_eq!(cn.values.len(), distinct);
        assert!(soup.attributes.vertex_normals.is_none());
        for (c, &v) in soup.indices.iter().enumerate() {
            let p = soup.positions[v as usize];
            let n = cn.get(c).unwrap();
            let out = [0, 1, 2].map(|k| (p[k] - 0.5).signum());
            let sharp = (0..3).filter(|&k| n[k].abs() > 1e-12).count();
            assert_eq!(sharp, if deg == "80" { 1 } else { 3 }, "{deg}: {n:?}");
            assert!(
                (0..3).all(|k| n[k] == 0.0 || n[k].signum() == out[k]),
                "{n:?}"
            );
        }
    }
}

/// Corners without a normal (a collinear face alone at its vertices) are counted on stderr
/// and written without a `vn`; the others keep theirs.
#[test]
fn crease_normals_of_a_degenerate_face_are_noted_and_left_out() {
    let t = TempDir::new("normals-crease-degenerate");
    t.write(
        "d.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 6 6 6\nv 7 7 7\nf 1 2 3\nf 4 5 6\n",
    );
    let r = egregium(
        t.dir(),
        ["normals", "d.obj", "-o", "c.obj", "--crease", "30"],
    )
    .success();
    assert!(r.stdout.contains("6 corner normals, 3 distinct"), "{r:#?}");
    assert!(r.stderr.contains("3 corners have no normal"), "{r:#?}");
    let soup = egregium::io::read(t.path("c.obj")).unwrap().soup;
    let cn = soup
        .attributes
        .corner_normals
        .expect("corner normals written");
    for c in 0..3 {
        assert_eq!(cn.get(c).copied(), Some([0.0, 0.0, 1.0]), "corner {c}");
    }
    for c in 3..6 {
        assert_eq!(cn.get(c), None, "corner {c}");
    }
}

#[test]
fn crease_normals_need_obj_and_an_angle_in_range() {
    let t = TempDir::new("normals-crease-bad");
    t.write("cube.obj", CUBE_OBJ);
    let r = egregium(
        t.dir(),
        ["normals", "cube.obj", "-o", "c.ply", "--crease", "20"],
    )
    .failure();
    assert_eq!(r.stderr_lines().len(), 1, "{r:#?}");
    assert!(r.stderr.contains("only OBJ holds"), "{r:#?}");
    let r = egregium(
        t.dir(),
        ["normals", "cube.obj", "-o", "c.obj", "--crease", "181"],
    )
    .failure();
    assert!(r.stderr.contains("0..=180 degrees"), "{r:#?}");
    assert!(!t.path("c.obj").exists() && !t.path("c.ply").exists());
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

#[test]
fn stl_weld_is_no_warning() {
    // The weld is the loading convention, not a defect of the file: no warning line.
    let t = TempDir::new("curvature-stl");
    let stl = test_data().join("torus_binary.stl");
    for cmd in ["curvature", "normals"] {
        let out = t.path("out.ply");
        let mut args = vec![cmd.as_ref(), stl.as_os_str()];
        if cmd == "normals" {
            args.extend(["-o".as_ref(), out.as_os_str()]);
        } else {
            args.push("--json".as_ref());
        }
        let r = egregium(t.dir(), args).success();
        assert!(r.stderr.is_empty(), "{cmd}: {r:#?}");
    }
}

#[test]
fn curvature_boundary_operator_choice() {
    // A unit sphere cap (z > −0.2): k1 = k2 = 1. Only vertices at the boundary change with
    // the operator, and both are within 2 % there at this resolution (measured 1.35 % face
    // average, 1.40 % jet: on a sphere the one-sided average has no bias to lose).
    let sphere = egregium_testkit::icosphere(4, 1.0);
    let mut obj = String::new();
    for p in &sphere.positions {
        obj += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for f in 0..sphere.n_faces() {
        let c = sphere.polygon(f);
        if c.iter().all(|&v| sphere.positions[v as usize][2] > -0.2) {
            obj += &format!("f {} {} {}\n", c[0] + 1, c[1] + 1, c[2] + 1);
        }
    }
    let t = TempDir::new("curvature-boundary-operator");
    t.write("cap.obj", obj);
    let k = |extra: &[&str]| -> Vec<Option<(f64, f64)>> {
        let mut args = vec!["curvature", "cap.obj"];
        args.extend(extra);
        let r = egregium(t.dir(), args).success();
        r.stdout
            .lines()
            .skip(1)
            .map(|l| {
                let c: Vec<f64> = l
                    .split(',')
                    .map(|x| x.parse().unwrap_or(f64::NAN))
                    .collect();
                (!c[3].is_nan()).then_some((c[3], c[4]))
            })
            .collect()
    };
    let average = k(&[]);
    assert_eq!(average, k(&["--boundary-operator", "face-average"]));
    let jet = k(&["--boundary-operator", "jet"]);
    let err = |x: (f64, f64)| (x.0 - 1.0).abs().max((x.1 - 1.0).abs());
    let (mut changed, mut same, mut worst) = (0, 0, [0.0f64; 2]);
    for (a, j) in average.iter().zip(&jet) {
        match (a, j) {
            (Some(a), Some(j)) if a == j => same += 1,
            (Some(a), Some(j)) => {
                changed += 1;
                worst = [worst[0].max(err(*a)), worst[1].max(err(*j))];
            }
            (None, None) => {}
            _ => panic!("{a:?} {j:?}"),
        }
    }
    assert!(changed > 30 && same > 3 * changed, "{changed} {same}");
    assert!(worst[0] < 0.02 && worst[1] < 0.02, "{worst:?}");
}

/// Issue 13, point 1: on meshes with a pinched vertex (cow.obj), a folded pair of faces
/// (suzanne.obj: its area-weighted normal cancels at vertex 137) and two triangles back to
/// back, every vertex with area gets finite values, and the fallbacks and splits are said.
#[test]
fn curvature_is_finite_wherever_there_is_area() {
    let t = TempDir::new("curvature-fallbacks");
    // Two sheets of the same two triangles, opposite windings: every normal cancels.
    t.write(
        "sheets.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0.2\nv 0 1 0\nf 1 2 3\nf 1 3 4\nf 1 3 2\nf 1 4 3\n",
    );
    for (file, n_fallbacks, n_split) in [
        (test_data().join("cow.obj"), 0, 1),
        (test_data().join("suzanne.obj"), 1, 0),
        (t.path("sheets.obj"), 4, 0),
    ] {
        let f = file.to_str().unwrap();
        let csv = egregium(t.dir(), ["curvature", f]).success();
        for row in csv.stdout.lines().skip(1) {
            let cols: Vec<&str> = row.split(',').collect();
            // gaussian, mean, k1, k2 (d1/d2 may be nan only without any face normal)
            for c in &cols[1..5] {
                assert_ne!(*c, "nan", "{f}: {row}");
            }
        }
        let r = egregium(t.dir(), ["curvature", f, "--json"]).success();
        let j = r.json();
        assert_eq!(j["n_normal_fallbacks"], n_fallbacks, "{f}");
        assert_eq!(j["normal_fallbacks"].as_array().unwrap().len(), n_fallbacks);
        assert_eq!(j["n_split_vertices"], n_split, "{f}");
        let said = |what: &str| r.stderr_lines().iter().any(|l| l.contains(what));
        assert_eq!(said("fallback"), n_fallbacks > 0, "{f}: {}", r.stderr);
        assert_eq!(said("split off"), n_split > 0, "{f}: {}", r.stderr);
    }
    let j = egregium(
        t.dir(),
        [
            "curvature",
            test_data().join("suzanne.obj").to_str().unwrap(),
            "--json",
        ],
    )
    .success()
    .json();
    assert_eq!(j["normal_fallbacks"][0]["vertex"], 137);
    assert_eq!(j["normal_fallbacks"][0]["normal"], "largest_face");
}
