//! Agreement with libigl (the peers' oracle, `../shared/peers/oracle.py`).
//!
//! Two sources: `tests/data/reference/geom/<mesh>.json` (shipped; libigl's per-vertex values
//! on a sample of vertices plus the oracle's summaries, made by `tests/make_reference.py`),
//! and the full oracle results of `../shared/peers/results` when that folder exists (matrix
//! and per-vertex summaries over every vertex: spot, fertility, bunny_ascii).

use std::f64::consts::PI;

use egregium_geom::{
    Geometry, MassKind, NormalWeighting, SparseMatrix, TriangleMesh, curvatures, mass_matrix,
};
use serde_json::Value;

use crate::{data_mesh, shared_mesh};

/// Our values in libigl's conventions, per mesh vertex (= input vertex on these meshes).
struct Ours {
    normals_area: Vec<[f64; 3]>,
    normals_angle: Vec<[f64; 3]>,
    voronoi: Vec<f64>,
    /// `2π − Σθ` at every vertex (libigl's convention, boundary vertices included).
    defect_igl: Vec<f64>,
    /// Pointwise Gaussian curvature in libigl's convention (defect_igl / Voronoi area).
    gaussian_igl: Vec<f64>,
    mean: Vec<f64>,
    boundary: Vec<bool>,
}

fn ours(m: &TriangleMesh) -> (Geometry<'_>, Ours) {
    assert_eq!(
        m.mesh.n_vertices(),
        m.n_input_vertices(),
        "no split vertices"
    );
    let g = m.geometry().unwrap();
    let c = curvatures(&g);
    let boundary: Vec<bool> = m
        .mesh
        .vertices()
        .map(|v| m.mesh.is_boundary_vertex(v))
        .collect();
    let defect_igl: Vec<f64> = c
        .angle_defect
        .iter()
        .zip(&boundary)
        .map(|(d, &b)| if b { d + PI } else { *d })
        .collect();
    let gaussian_igl = defect_igl.iter().zip(&c.area).map(|(d, a)| d / a).collect();
    let o = Ours {
        normals_area: g.vertex_normals(NormalWeighting::Area).normals.clone(),
        normals_angle: g.vertex_normals(NormalWeighting::Angle).normals.clone(),
        // The oracle writes NaN for unreferenced vertices; ours have area 0.
        voronoi: c
            .area
            .iter()
            .zip(m.mesh.vertices())
            .map(|(&a, v)| if m.mesh.is_isolated(v) { f64::NAN } else { a })
            .collect(),
        defect_igl,
        gaussian_igl,
        mean: c.mean.clone(),
        boundary,
    };
    (g, o)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |a, v| a.max(v.abs()))
}

/// Tolerances, each with its reason.
/// - Unit normals: 1e-9 absolute (the bound; both are sums of the same terms).
const TOL_NORMAL: f64 = 1e-9;
/// - Vertex areas: 1e-9 relative (libigl computes them from edge lengths with Heron's
///   formula, we from cross products: both accurate to ~1e-15 relative on these meshes).
const TOL_AREA: f64 = 1e-9;
/// - Angle defects: libigl's angles come from `acos` of the law of cosines, whose absolute
///   error is ~ε/sin θ (1e-13 for the smallest angles of these meshes) times the condition
///   of the squared lengths; 1e-9 absolute leaves 1e4 of headroom.
const TOL_DEFECT: f64 = 1e-9;
/// - Mean curvature: H is a difference of neighbouring positions divided by an area, so its
///   rounding error scales with the largest |H| of the mesh, not with H at the vertex:
///   1e-9 of max |H|.
const TOL_MEAN: f64 = 1e-9;

/// Compares the per-vertex sample of a shipped reference file.
fn check_sample(name: &str) {
    let path = egregium_testkit::repo_root()
        .join("tests/data/reference/geom")
        .join(format!("{}.json", name.split('.').next().unwrap()));
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(r["mesh"], name);
    let m = data_mesh(name);
    let (g, o) = ours(&m);
    assert_eq!(
        r["n_vertices"].as_u64().unwrap() as usize,
        m.mesh.n_vertices()
    );
    let rows: Vec<usize> = r["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as usize)
        .collect();
    let pv = &r["per_vertex"];
    let hmax = max_abs(&o.mean);
    for (k, &v) in rows.iter().enumerate() {
        for (key, ours) in [
            ("vertex_normals_area", &o.normals_area),
            ("vertex_normals_angle", &o.normals_angle),
        ] {
            for c in 0..3 {
                let e = (ours[v][c] - f(&pv[key][k][c])).abs();
                assert!(e <= TOL_NORMAL, "{name} v{v} {key}: {e}");
            }
        }
        let a = f(&pv["vertex_area_voronoi"][k][0]);
        assert!((o.voronoi[v] - a).abs() <= TOL_AREA * a, "{name} v{v} area");
        let d = f(&pv["gaussian_curvature_angle_defect"][k][0]);
        assert!(
            (o.defect_igl[v] - d).abs() <= TOL_DEFECT,
            "{name} v{v} defect"
        );
        let kk = f(&pv["gaussian_curvature_pointwise"][k][0]);
        // K = defect / area: the defect's absolute error over the area plus the area's
        // relative error.
        let tol_k = TOL_DEFECT / a + TOL_AREA * kk.abs();
        assert!((o.gaussian_igl[v] - kk).abs() <= tol_k, "{name} v{v} K");
        let h = f(&pv["mean_curvature_cotan"][k][0]);
        assert!(
            (o.mean[v] - h).abs() <= TOL_MEAN * hmax,
            "{name} v{v} H {} vs {h}",
            o.mean[v]
        );
    }
    check_matrices(name, &g, &r["matrices"]);
    assert!((g.surface_area() - f(&r["surface_area"])).abs() <= 1e-12 * g.surface_area());
}

/// Compares the oracle's sparse-matrix summaries (libigl's L is the negative of ours).
fn check_matrices(name: &str, g: &Geometry<'_>, mats: &Value) {
    let l = g.cotan_laplacian();
    let s = &mats["cotan_laplacian"];
    assert_eq!(
        l.count_nonzeros() as u64,
        s["nnz"].as_u64().unwrap(),
        "{name} nnz"
    );
    let abs_sum = l.abs_sum();
    // Relative 1e-12: sums of ~1e5 terms of one sign pattern computed in different orders.
    let rel = |ours: f64, key: &str, sign: f64| {
        let t = sign * f(&s[key]);
        assert!(
            (ours - t).abs() <= 1e-12 * t.abs().max(1.0),
            "{name} L {key}: {ours} vs {t}"
        );
    };
    rel(abs_sum, "abs_sum", 1.0);
    rel(l.diagonal().iter().sum(), "trace", -1.0);
    rel(
        l.val().iter().map(|v| v * v).sum::<f64>().sqrt(),
        "frobenius",
        1.0,
    );
    let (mut omin, mut omax, mut npos) = (f64::INFINITY, f64::NEG_INFINITY, 0u64);
    for (i, j, v) in l.to_triplets() {
        if i != j && v != 0.0 {
            omin = omin.min(v);
            omax = omax.max(v);
            npos += u64::from(v > 0.0);
        }
    }
    rel(omin, "offdiag_max", -1.0);
    rel(omax, "offdiag_min", -1.0);
    assert_eq!(
        npos,
        s["n_negative_offdiag"].as_u64().unwrap(),
        "{name} positive offdiag"
    );
    // The sum is a sum of rounding errors: both are tiny against the entries.
    assert!(l.sum().abs() <= 1e-12 * abs_sum && f(&s["sum"]).abs() <= 1e-12 * abs_sum);
    for (key, kind) in [
        ("mass_matrix_voronoi", MassKind::MixedVoronoi),
        ("mass_matrix_barycentric", MassKind::Barycentric),
    ] {
        let mm: SparseMatrix = mass_matrix(g, kind);
        let s = &mats[key];
        assert_eq!(mm.count_nonzeros() as u64, s["nnz"].as_u64().unwrap());
        for (ours, k) in [
            (mm.sum(), "sum"),
            (
                mm.val().iter().map(|v| v * v).sum::<f64>().sqrt(),
                "frobenius",
            ),
            (
                mm.val()
                    .iter()
                    .copied()
                    .filter(|&v| v > 0.0)
                    .fold(f64::INFINITY, f64::min),
                "diag_min",
            ),
            (mm.val().iter().copied().fold(0.0, f64::max), "diag_max"),
        ] {
            let t = f(&s[k]);
            if k == "diag_min" && t == 0.0 {
                continue; // libigl's zero rows of unreferenced vertices
            }
            assert!(
                (ours - t).abs() <= 1e-12 * t,
                "{name} {key} {k}: {ours} vs {t}"
            );
        }
    }
}

#[test]
fn spot_matches_libigl_per_vertex() {
    check_sample("spot.obj");
}

#[test]
fn fertility_matches_libigl_per_vertex() {
    check_sample("fertility.off");
}

/// The l2 norm and sum over the finite rows, as the oracle's summaries have them.
fn l2_sum(rows: impl Iterator<Item = Vec<f64>>) -> (f64, f64, usize) {
    let (mut l2, mut sum, mut n) = (0.0, 0.0, 0);
    for r in rows {
        if r.iter().all(|x| x.is_finite()) {
            l2 += r.iter().map(|x| x * x).sum::<f64>();
            sum += r.iter().sum::<f64>();
            n += 1;
        }
    }
    (l2.sqrt(), sum, n)
}

/// Every vertex through the oracle's summaries, on the meshes of `../shared` with results.
#[test]
fn shared_meshes_match_the_oracle_summaries() {
    let Some(res) = egregium_testkit::shared_peer_results() else {
        eprintln!("../shared/peers/results not found: skipped");
        return;
    };
    for (mesh, file) in [
        ("spot.obj", "oracle_spot.json"),
        ("fertility.off", "oracle_fertility.json"),
        ("bunny_ascii.ply", "oracle_bunny_ascii.json"),
    ] {
        let Some(m) = shared_mesh(mesh) else { continue };
        let doc: Value =
            serde_json::from_str(&std::fs::read_to_string(res.join(file)).unwrap()).unwrap();
        let q = &doc["quantities"];
        let (g, o) = ours(&m);
        let mats = serde_json::json!({
            "cotan_laplacian": q["cotan_laplacian"]["value"],
            "mass_matrix_voronoi": q["mass_matrix_voronoi"]["value"],
            "mass_matrix_barycentric": q["mass_matrix_barycentric"]["value"],
        });
        check_matrices(mesh, &g, &mats);
        let hmax = max_abs(&o.mean);
        // (ours, key, tolerance on l2 and on sum). A summary over N rows accumulates the
        // per-vertex tolerances: l2 within the per-vertex tolerance × √N, the sum × N.
        let n = m.mesh.n_vertices() as f64;
        let vec3 = |x: &Vec<[f64; 3]>| x.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
        let scalar = |x: &Vec<f64>| x.iter().map(|&r| vec![r]).collect::<Vec<_>>();
        for (rows, key, tol) in [
            (vec3(&o.normals_area), "vertex_normals_area", TOL_NORMAL),
            (vec3(&o.normals_angle), "vertex_normals_angle", TOL_NORMAL),
            (
                scalar(&o.voronoi),
                "vertex_area_voronoi",
                TOL_AREA * max_abs(&o.voronoi),
            ),
            (
                scalar(&o.defect_igl),
                "gaussian_curvature_angle_defect",
                TOL_DEFECT,
            ),
            (scalar(&o.mean), "mean_curvature_cotan", TOL_MEAN * hmax),
        ] {
            let s = &q[key]["summary"];
            let (l2, sum, nf) = l2_sum(rows.into_iter());
            assert_eq!(
                nf as u64,
                s["n_finite_rows"].as_u64().unwrap(),
                "{mesh} {key}"
            );
            assert!(
                (l2 - f(&s["l2"])).abs() <= tol * n.sqrt(),
                "{mesh} {key} l2"
            );
            if let Some(ts) = s.get("sum") {
                assert!(
                    (sum - f(ts)).abs() <= tol * n,
                    "{mesh} {key} sum {sum} vs {ts}"
                );
            }
        }
        // Interior vertices: libigl's total over them equals ours (same convention there).
        let interior: f64 = o
            .defect_igl
            .iter()
            .zip(&o.boundary)
            .filter(|(d, b)| !**b && d.is_finite())
            .map(|(d, _)| d)
            .sum();
        let t = f(&q["total_angle_defect_interior"]["value"]);
        assert!(
            (interior - t).abs() <= TOL_DEFECT * n,
            "{mesh} interior defect"
        );
    }
}

/// Reads an oracle CSV dump (`oracle.py MESH --dump DIR --csv`): one row per vertex.
fn read_dump(dir: &std::path::Path, name: &str) -> Vec<Vec<f64>> {
    std::fs::read_to_string(dir.join(format!("{name}.csv")))
        .unwrap_or_else(|e| panic!("{name}.csv: {e}"))
        .lines()
        .map(|l| l.split(',').map(|x| x.trim().parse().unwrap()).collect())
        .collect()
}

/// Every vertex against a full oracle dump: set `EGREGIUM_ORACLE_DUMP=DIR` and
/// `EGREGIUM_ORACLE_MESH=PATH` (the mesh the dump was made from) and run with `--ignored
/// --nocapture`; prints the largest errors. The shipped tests above cover samples.
#[test]
#[ignore = "needs an oracle dump (see the doc comment)"]
fn full_oracle_dump() {
    let dir = std::path::PathBuf::from(std::env::var("EGREGIUM_ORACLE_DUMP").unwrap());
    let mesh = std::path::PathBuf::from(std::env::var("EGREGIUM_ORACLE_MESH").unwrap());
    let m = TriangleMesh::from_soup(&crate::read(&mesh)).unwrap();
    let (_, o) = ours(&m);
    let hmax = max_abs(&o.mean);
    let worst = |name: &str, ours: &dyn Fn(usize) -> Vec<f64>, rel: bool| {
        let d = read_dump(&dir, name);
        let (mut e, mut at) = (0.0f64, 0);
        for (v, r) in d.iter().enumerate() {
            let x = ours(v);
            for (a, b) in x.iter().zip(r) {
                assert_eq!(a.is_nan(), b.is_nan(), "{name} v{v}: {a} vs {b}");
                if b.is_finite() {
                    let err = if rel {
                        (a - b).abs() / b.abs()
                    } else {
                        (a - b).abs()
                    };
                    if err > e {
                        (e, at) = (err, v);
                    }
                }
            }
        }
        println!(
            "{name}: max {} error {e:.3e} at vertex {at}",
            if rel { "rel" } else { "abs" }
        );
        e
    };
    assert!(
        worst(
            "vertex_normals_area",
            &|v| o.normals_area[v].to_vec(),
            false
        ) <= TOL_NORMAL
    );
    assert!(
        worst(
            "vertex_normals_angle",
            &|v| o.normals_angle[v].to_vec(),
            false
        ) <= TOL_NORMAL
    );
    assert!(worst("vertex_area_voronoi", &|v| vec![o.voronoi[v]], true) <= TOL_AREA);
    assert!(
        worst(
            "gaussian_curvature_angle_defect",
            &|v| vec![o.defect_igl[v]],
            false
        ) <= TOL_DEFECT
    );
    worst(
        "gaussian_curvature_pointwise",
        &|v| vec![o.gaussian_igl[v]],
        true,
    );
    assert!(worst("mean_curvature_cotan", &|v| vec![o.mean[v]], false) <= TOL_MEAN * hmax);
    println!("max |H| = {hmax:.3e}");
}
