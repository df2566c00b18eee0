//! `egregium points normals` and `egregium points sample`: JSON keys, the files written,
//! orientation on a closed mesh's samples, the errors of bad input and arguments.

use crate::{TempDir, egregium, error_line, test_data};

#[test]
fn sample_then_normals_round_trip_on_a_closed_mesh() {
    let t = TempDir::new("points-sample-normals");
    let mesh = test_data().join("suzanne.obj");
    let mesh = mesh.to_str().unwrap();
    let r = egregium(
        t.dir(),
        [
            "points",
            "sample",
            mesh,
            "-o",
            "s.ply",
            "--count",
            "3000",
            "--method",
            "poisson-disk",
            "--seed",
            "5",
            "--json",
        ],
    )
    .success();
    let j = r.json();
    assert_eq!(j["n_points"], 3000);
    assert_eq!(j["method"], "poisson-disk");
    // the same seed gives the same file
    egregium(
        t.dir(),
        [
            "points",
            "sample",
            mesh,
            "-o",
            "s2.ply",
            "--count",
            "3000",
            "--method",
            "poisson-disk",
            "--seed",
            "5",
        ],
    )
    .success();
    assert_eq!(
        std::fs::read(t.path("s.ply")).unwrap(),
        std::fs::read(t.path("s2.ply")).unwrap()
    );
    let r = egregium(
        t.dir(),
        [
            "points",
            "normals",
            "s.ply",
            "-o",
            "n.csv",
            "--k",
            "12",
            "--orient",
            "viewpoint:0,0,10",
            "--json",
        ],
    )
    .success();
    let j = r.json();
    for key in [
        "input",
        "output",
        "n_points",
        "neighbourhood",
        "orient",
        "n_undetermined",
        "n_flipped",
        "n_components",
        "surface_variation_mean",
        "surface_variation_max",
        "n_faces_ignored",
    ] {
        assert!(j.get(key).is_some(), "missing {key}");
    }
    assert_eq!(
        (j["n_points"].as_u64(), j["neighbourhood"]["k"].as_u64()),
        (Some(3000), Some(12))
    );
    let text = std::fs::read_to_string(t.path("n.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x,y,z,nx,ny,nz,surface_variation"));
    // every normal faces the viewpoint (0, 0, 10)
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let d = v[3] * -v[0] + v[4] * -v[1] + v[5] * (10.0 - v[2]);
        assert!(d >= 0.0, "{l}");
    }
    egregium(
        t.dir(),
        [
            "points", "normals", "s.ply", "-o", "m.ply", "--orient", "mst", "--radius", "0.2",
        ],
    )
    .success();
}

#[test]
fn uniform_samples_of_a_mesh_and_bad_arguments() {
    let t = TempDir::new("points-errors");
    let mesh = test_data().join("cow.obj");
    let mesh = mesh.to_str().unwrap();
    let r = egregium(
        t.dir(),
        ["points", "sample", mesh, "-o", "c.xyz", "--count", "500"],
    )
    .success();
    assert!(r.stdout.contains("uniform samples"), "{}", r.stdout);
    // .xyz with normals: a `# x y z nx ny nz` header, then 500 or 499 rows
    let text = std::fs::read_to_string(t.path("c.xyz")).unwrap();
    assert!(text.starts_with("# x y z nx ny nz\n"));
    assert!((499..=500).contains(&(text.lines().count() - 1)));
    t.write("bad.xyz", "0 0 0\n1 1 1\n2 nan? 2\n");
    let e =
        error_line(egregium(t.dir(), ["points", "normals", "bad.xyz", "-o", "o.ply"]).failure());
    assert!(e.contains("bad.xyz") && e.contains("line 3"), "{e}");
    t.write("nan.xyz", "0 0 0\n1 1 1\n2 nan 2\n");
    let e =
        error_line(egregium(t.dir(), ["points", "normals", "nan.xyz", "-o", "o.ply"]).failure());
    assert!(e.contains("point 2"), "{e}");
    let e = error_line(
        egregium(
            t.dir(),
            ["points", "normals", "c.xyz", "-o", "o.ply", "--k", "0"],
        )
        .failure(),
    );
    assert!(e.contains("k must be at least 1"), "{e}");
    let e = error_line(egregium(t.dir(), ["points", "normals", "c.xyz", "-o", "o.las"]).failure());
    assert!(e.contains("o.las"), "{e}");
    let r = egregium(
        t.dir(),
        [
            "points", "normals", "c.xyz", "-o", "o.ply", "--orient", "up",
        ],
    );
    assert_eq!(r.code, Some(2));
    // a single point: one undetermined normal, written
    t.write("one.xyz", "1 2 3\n");
    let r = egregium(
        t.dir(),
        [
            "points", "normals", "one.xyz", "-o", "o.ply", "--orient", "mst", "--json",
        ],
    )
    .success();
    assert_eq!(r.json()["n_undetermined"], 1);
}
