//! `egregium sdf`: the CSV columns and values (a unit cube of quads: distances known in
//! closed form), the .npy grid read back byte by byte, the SPEC's mesh type through
//! `egregium implicit`, and the errors naming file and line.

use crate::{CUBE_OBJ, TempDir, egregium, error_line};

fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

#[test]
fn sdf_query_writes_the_issues_columns() {
    let t = TempDir::new("sdf-query");
    t.write("cube.obj", CUBE_OBJ);
    t.write(
        "q.csv",
        "x,y,z\n0.5,0.5,0.25\n\n2,0.5,0.5\n1.5,1.5,1.5\n0.5,0.5,1\n",
    );
    for extra in [
        &[][..],
        &["--exact"],
        &["--sign", "pseudonormal"],
        &["--sign", "pseudonormal", "--exact"],
        &["--beta", "4", "--threads", "1"],
    ] {
        let mut args = vec!["sdf", "cube.obj", "--query", "q.csv", "-o", "out.csv"];
        args.extend_from_slice(extra);
        let r = egregium(t.dir(), &args).success();
        assert!(
            r.stdout.contains("4 points, 1 inside"),
            "{extra:?}: {}",
            r.stdout
        );
        let csv = std::fs::read_to_string(t.path("out.csv")).unwrap();
        assert_eq!(
            csv.lines().next().unwrap(),
            "x,y,z,distance,winding_number,closest_x,closest_y,closest_z,face"
        );
        let r = rows(&csv);
        assert_eq!(r.len(), 4);
        let num = |i: usize, j: usize| r[i][j].parse::<f64>().unwrap();
        // inside, 0.25 below the bottom face (polygon 0, z = 0): negative, w = 1
        assert_eq!(num(0, 3), -0.25, "{extra:?}");
        assert!((num(0, 4) - 1.0).abs() < 1e-3);
        assert_eq!((num(0, 5), num(0, 6), num(0, 7)), (0.5, 0.5, 0.0));
        assert_eq!(r[0][8], "0");
        // outside, 1 from the face x = 1 (polygon 5: "f 2 3 7 6")
        assert_eq!((num(1, 3), r[1][8].as_str()), (1.0, "5"));
        assert!(num(1, 4).abs() < 1e-3);
        // nearest the corner (1, 1, 1)
        assert_eq!(num(2, 3), 0.75f64.sqrt());
        assert_eq!((num(2, 5), num(2, 6), num(2, 7)), (1.0, 1.0, 1.0));
        // on the top face: distance 0
        assert_eq!(num(3, 3), 0.0);
        if extra.contains(&"--exact") {
            assert!((num(0, 4) - 1.0).abs() < 1e-14 && num(1, 4).abs() < 1e-14);
        }
    }
}

#[test]
fn sdf_grid_writes_a_fortran_order_npy() {
    let t = TempDir::new("sdf-grid");
    t.write("cube.obj", CUBE_OBJ);
    let r = egregium(
        t.dir(),
        [
            "sdf",
            "cube.obj",
            "--grid",
            "5",
            "--bounds",
            "-1,-1,-1,3,3,3",
            "-o",
            "g.npy",
        ],
    )
    .success();
    assert!(r.stdout.contains("5³ signed distances"), "{}", r.stdout);
    let b = std::fs::read(t.path("g.npy")).unwrap();
    assert_eq!(&b[..8], b"\x93NUMPY\x01\x00");
    let hlen = u16::from_le_bytes([b[8], b[9]]) as usize;
    assert_eq!((10 + hlen) % 64, 0);
    let header = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
    assert!(header.starts_with("{'descr': '<f8', 'fortran_order': True, 'shape': (5, 5, 5), }"));
    assert!(header.ends_with('\n'));
    let data: Vec<f64> = b[10 + hlen..]
        .chunks(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(data.len(), 125);
    // spacing 1: a[i, j, k] at (-1 + i, -1 + j, -1 + k), i fastest in the file
    let at = |i: usize, j: usize, k: usize| data[i + 5 * (j + 5 * k)];
    assert_eq!(at(1, 1, 1), 0.0); // the corner (0, 0, 0)
    assert_eq!(at(0, 1, 1), 1.0); // (-1, 0, 0): 1 from the corner
    assert_eq!(at(4, 1, 1), 2.0); // (3, 0, 0): 2 from the corner (1, 0, 0)
    assert_eq!(at(2, 1, 1), 0.0); // (1, 0, 0), a corner
    assert_eq!(at(0, 0, 0), 3f64.sqrt());
    // a grid past the cap is refused before the mesh is even read
    let e = error_line(egregium(
        t.dir(),
        ["sdf", "missing.obj", "--grid", "1000000", "-o", "g.npy"],
    ));
    assert!(e.contains("--grid 1000000") && e.contains("cap"), "{e}");
    let e = error_line(egregium(
        t.dir(),
        ["sdf", "cube.obj", "--grid", "8", "-o", "g.csv"],
    ));
    assert!(e.contains(".npy"), "{e}");
}

#[test]
fn sdf_errors_name_the_file_and_line() {
    let t = TempDir::new("sdf-errors");
    t.write("cube.obj", CUBE_OBJ);
    t.write("bad.csv", "x,y,z\n0,0,0\n1,2\n");
    let e = error_line(egregium(
        t.dir(),
        ["sdf", "cube.obj", "--query", "bad.csv", "-o", "o.csv"],
    ));
    assert!(e.contains("bad.csv: line 3: expected 3"), "{e}");
    t.write("nan.csv", "0,0,0\n1,nan,2\n");
    let e = error_line(egregium(
        t.dir(),
        ["sdf", "cube.obj", "--query", "nan.csv", "-o", "o.csv"],
    ));
    assert!(e.contains("nan.csv: line 2: column y is \"nan\""), "{e}");
    t.write("q.csv", "0,0,0\n");
    let e = error_line(egregium(
        t.dir(),
        [
            "sdf", "cube.obj", "--query", "q.csv", "-o", "o.csv", "--beta", "0.5",
        ],
    ));
    assert!(e.contains("--beta") && e.contains("beta"), "{e}");
    t.write("points.obj", "v 0 0 0\nv 1 0 0\n");
    let e = error_line(egregium(
        t.dir(),
        ["sdf", "points.obj", "--query", "q.csv", "-o", "o.csv"],
    ));
    assert!(e.contains("points.obj") && e.contains("no triangle"), "{e}");
    let e = error_line(egregium(
        t.dir(),
        ["sdf", "cube.obj", "--query", "none.csv", "-o", "o.csv"],
    ));
    assert!(e.contains("none.csv"), "{e}");
    assert!(!t.path("o.csv").exists());
}

#[test]
fn the_spec_mesh_type_polygonizes_a_mesh() {
    let t = TempDir::new("sdf-spec");
    std::fs::create_dir_all(t.path("sub")).unwrap();
    t.write("sub/cube.obj", CUBE_OBJ);
    // relative to the SPEC's folder; a CSG of the mesh and a sphere
    t.write(
        "sub/m.json",
        r#"{"type": "difference", "children": [{"type": "mesh", "file": "cube.obj"},
            {"type": "sphere", "center": [1, 1, 1], "radius": 0.5}]}"#,
    );
    let r = egregium(
        t.dir(),
        [
            "implicit",
            "sub/m.json",
            "-o",
            "m.obj",
            "--resolution",
            "48",
            "--bounds",
            "-0.2,-0.2,-0.2,1.2,1.2,1.2",
            "--json",
        ],
    )
    .success();
    let j = r.json();
    assert_eq!(j["is_watertight"], true, "{j}");
    let v = j["volume"].as_f64().unwrap();
    // the cube less an eighth of the ball: 1 − π/48 ≈ 0.9345 (marching cubes rounds the
    // cube's edges by about a cell, 0.03)
    assert!(
        (v - (1.0 - std::f64::consts::PI / 48.0)).abs() < 0.03,
        "{v}"
    );
    t.write(
        "sub/bad.json",
        r#"{"type": "mesh", "file": "cube.obj", "sign": "parity"}"#,
    );
    let e = error_line(egregium(
        t.dir(),
        ["implicit", "sub/bad.json", "-o", "m.obj"],
    ));
    assert!(e.contains("$.sign: expected"), "{e}");
}
