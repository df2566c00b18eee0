//! `egregium geodesic` and `egregium render --scalar geodesic`.

use crate::{SQUARE_WITH_STRAY_OBJ, TempDir, egregium, test_data};

/// Two disjoint unit squares of two triangles each, and a stray vertex.
const TWO_SQUARES_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
v 5 0 0\nv 6 0 0\nv 6 1 0\nv 5 1 0\nv 9 9 9\n\
f 1 2 3\nf 1 3 4\nf 5 6 7\nf 5 7 8\n";

fn distances(csv: &str) -> Vec<String> {
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("vertex,distance"));
    lines
        .enumerate()
        .map(|(i, l)| {
            let (v, d) = l.split_once(',').unwrap();
            assert_eq!(v, i.to_string());
            d.to_owned()
        })
        .collect()
}

#[test]
fn graph_distances_with_inf_and_nan() {
    let t = TempDir::new("geodesic-graph");
    t.write("two.obj", TWO_SQUARES_OBJ);
    let r = egregium(
        t.dir(),
        ["geodesic", "two.obj", "--source", "0", "--method", "graph"],
    )
    .success();
    let d = distances(&r.stdout);
    // The diagonal 0–2 is an edge of both triangles.
    let want = ["0.0", "1.0", &2f64.sqrt().to_string(), "1.0"];
    assert_eq!(&d[..4], want);
    assert!(d[4..8].iter().all(|x| x == "inf"), "{d:?}");
    assert_eq!(d[8], "nan");
    // Two sources, one per component: all finite but the stray vertex.
    let r = egregium(
        t.dir(),
        [
            "geodesic", "two.obj", "--source", "0,6", "--method", "graph",
        ],
    )
    .success();
    let d = distances(&r.stdout);
    assert_eq!(d[6], "0.0");
    assert_eq!(d[4], 2f64.sqrt().to_string());
}

#[test]
fn heat_distances_of_spot_to_file_and_json() {
    let t = TempDir::new("geodesic-heat");
    let spot = egregium_testkit::spot();
    let r = egregium(
        t.dir(),
        [
            "geodesic".as_ref(),
            spot.as_os_str(),
            "--source".as_ref(),
            "0".as_ref(),
            "-o".as_ref(),
            "d.csv".as_ref(),
            "--json".as_ref(),
        ],
    )
    .success();
    let j = r.json();
    assert_eq!(j["n_vertices"], 2930);
    assert_eq!(j["method"], "heat");
    assert_eq!(j["n_unreachable"], 0);
    assert_eq!(j["n_unreferenced"], 0);
    let d: Vec<f64> = distances(&std::fs::read_to_string(t.path("d.csv")).unwrap())
        .iter()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(d.len(), 2930);
    assert_eq!(d[0], 0.0);
    // Row 1 of the shipped reference: MMP says 0.984 (our heat value within 3 %).
    assert!((d[1] - 0.98406188).abs() < 0.03, "{}", d[1]);
    let max = j["max_distance"].as_f64().unwrap();
    assert_eq!(max, d.iter().copied().fold(0.0, f64::max));
}

/// `--laplacian cotan` and the default robust one: both close to MMP on spot, different
/// (spot is not intrinsic Delaunay), and an unknown name is refused.
#[test]
fn heat_laplacian_choice() {
    let t = TempDir::new("geodesic-laplacian");
    let spot = egregium_testkit::spot();
    let run = |extra: &[&str]| {
        let mut a: Vec<&std::ffi::OsStr> = vec![
            "geodesic".as_ref(),
            spot.as_os_str(),
            "--source".as_ref(),
            "0".as_ref(),
        ];
        a.extend(extra.iter().map(std::ffi::OsStr::new));
        let r = egregium(t.dir(), a).success();
        distances(&r.stdout)
            .iter()
            .map(|x| x.parse::<f64>().unwrap())
            .collect::<Vec<f64>>()
    };
    let robust = run(&[]);
    assert_eq!(robust, run(&["--laplacian", "robust"]));
    let cotan = run(&["--laplacian", "cotan"]);
    assert_ne!(robust, cotan);
    for d in [&robust, &cotan] {
        assert_eq!(d.len(), 2930);
        assert!((d[1] - 0.98406188).abs() < 0.03, "{}", d[1]);
    }
    // geometry-central's Poisson shift with the Neumann heat reproduces potpourri3d.
    let shifted = run(&["--poisson-shift", "1e-6", "--boundary", "neumann"]);
    let reference =
        std::fs::read_to_string(test_data().join("reference/geom/geodesic_spot.csv")).unwrap();
    for line in reference.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (row, pp3d) = (v[0] as usize, v[2]);
        assert!(
            (shifted[row] - pp3d).abs() < 1e-8,
            "{row}: {} {pp3d}",
            shifted[row]
        );
    }
    assert!(
        shifted
            .iter()
            .zip(&robust)
            .any(|(s, r)| (s - r).abs() > 1e-6)
    );
    let bad = [
        "geodesic".as_ref(),
        spot.as_os_str(),
        "--source".as_ref(),
        "0".as_ref(),
        "--laplacian".as_ref(),
        "uniform".as_ref(),
    ];
    egregium(t.dir(), bad).failure();
}

#[test]
fn bad_sources_fail_with_one_line() {
    let t = TempDir::new("geodesic-bad");
    t.write("sq.obj", SQUARE_WITH_STRAY_OBJ);
    let r = egregium(t.dir(), ["geodesic", "sq.obj", "--source", "2,5"]).failure();
    assert_eq!(r.stderr_lines().len(), 1, "{r:#?}");
    assert!(
        r.stderr.contains("sq.obj")
            && r.stderr.contains("source vertex 5")
            && r.stderr.contains("5 vertices"),
        "{r:#?}"
    );
    assert!(r.stdout.is_empty());
    egregium(t.dir(), ["geodesic", "sq.obj", "--source", "x"]).failure();
    egregium(t.dir(), ["geodesic", "sq.obj"]).failure();
    let r = egregium(
        t.dir(),
        ["geodesic", "sq.obj", "--source", "0", "--time-factor", "0"],
    )
    .failure();
    assert!(r.stderr.contains("time factor"), "{r:#?}");
    let r = egregium(
        t.dir(),
        ["geodesic", "sq.obj", "--source", "0", "--poisson-shift=-1"],
    )
    .failure();
    assert!(r.stderr.contains("Poisson shift -1"), "{r:#?}");
}

#[test]
fn render_geodesic_field() {
    let t = TempDir::new("geodesic-render");
    t.write("sq.obj", SQUARE_WITH_STRAY_OBJ);
    let r = egregium(
        t.dir(),
        [
            "render", "sq.obj", "-o", "g.png", "--scalar", "geodesic", "--source", "0", "--size",
            "64x48",
        ],
    )
    .success();
    assert!(r.stdout.contains("viridis"), "{r:#?}");
    assert!(t.path("g.png").is_file());
    let r = egregium(
        t.dir(),
        ["render", "sq.obj", "-o", "g.png", "--scalar", "geodesic"],
    )
    .failure();
    assert!(r.stderr.contains("--source"), "{r:#?}");
}
