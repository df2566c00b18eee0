//! Normalization: invariance under similarity transforms and renumbering, agreement with
//! the peers' PCA, centroids and Voronoi areas, reported ambiguities, error cases.

use egregium_core::PolygonSoup;
use egregium_geom::{MassKind, TriangleMesh};
use egregium_shape::{
    Ambiguity, Center, Error, Moments, NormalizeOptions, Rotate, Scale, SignRule, centroid,
    covariance, enclosed_volume, linalg, normalize, vertex_voronoi_areas,
};
use serde_json::Value;

use crate::{Rng, bbox_diagonal, bent_torus, dist, load, renumber, rotate};

const CENTERS: [Center; 4] = [
    Center::Vertex,
    Center::Area,
    Center::Voronoi,
    Center::Volume,
];
const SCALES: [Scale; 3] = [Scale::Area, Scale::Sphere, Scale::MinSphere];
const MOMENTS: [Moments; 2] = [Moments::Surface, Moments::Vertex];

/// `x ↦ s R x + t` applied to every position, with the vertex renumbering of
/// [`renumber`].
fn transformed(s: &PolygonSoup, rng: &mut Rng) -> (PolygonSoup, Vec<usize>) {
    let r = rng.rotation();
    let scale = 10f64.powf(rng.range(-3.0, 3.0));
    let size = bbox_diagonal(&s.positions) * scale;
    // translations up to 100 sizes away: the coordinates then carry ~100·ε of the size
    let t = [0; 3].map(|_| rng.range(-100.0, 100.0) * size);
    let (mut out, new_of) = renumber(s, rng);
    for p in &mut out.positions {
        let q = rotate(&r, *p);
        *p = [0, 1, 2].map(|i| scale * q[i] + t[i]);
    }
    (out, new_of)
}

fn normalized(s: &PolygonSoup, o: &NormalizeOptions) -> Vec<[f64; 3]> {
    let n = normalize(s, o).unwrap_or_else(|e| panic!("{o:?}: {e}"));
    let mut p = s.positions.clone();
    n.apply(&mut p);
    p
}

/// normalize(T(mesh)) == normalize(mesh) for random similarities T and renumberings, for
/// every centre, scale and PCA measure, on meshes whose normalization has no ambiguity.
fn check_invariance(name: &str, s: &PolygonSoup, seed: u64) {
    let mut rng = Rng(seed);
    let mut worst = 0.0f64;
    for moments in MOMENTS {
        for center in CENTERS {
            for scale in SCALES {
                let o = NormalizeOptions {
                    center,
                    scale,
                    moments,
                    ..Default::default()
                };
                let base = normalize(s, &o).unwrap();
                assert!(
                    base.ambiguities.is_empty(),
                    "{name} {o:?}: the test needs an unambiguous shape: {:?}",
                    base.ambiguities
                );
                let p0 = normalized(s, &o);
                // the normalized shape has unit size (area, sphere radius): its bounding
                // box diagonal is O(1), and 1e-9 of it is the tolerance the issue asks for
                let tol = 1e-9 * bbox_diagonal(&p0);
                for _ in 0..3 {
                    let (t, new_of) = transformed(s, &mut rng);
                    let p1 = normalized(&t, &o);
                    for (old, &new) in new_of.iter().enumerate() {
                        let d = dist(p0[old], p1[new]);
                        worst = worst.max(d / bbox_diagonal(&p0));
                        assert!(
                            d <= tol,
                            "{name} {o:?}: vertex {old} moved by {d:e} > {tol:e}"
                        );
                    }
                }
            }
        }
    }
    eprintln!("{name}: worst normalized-position difference {worst:.2e} of the size");
}

#[test]
fn invariance_spot() {
    check_invariance("spot", &load("spot.obj"), 1);
}

#[test]
fn invariance_fertility() {
    check_invariance("fertility", &load("fertility.off"), 2);
}

#[test]
fn invariance_bent_torus() {
    check_invariance("bent torus", &bent_torus(), 3);
}

#[test]
fn normalized_shape_is_canonical() {
    let s = load("fertility.off");
    for moments in MOMENTS {
        let o = NormalizeOptions {
            moments,
            ..Default::default()
        };
        let n = normalize(&s, &o).unwrap();
        assert!((linalg::det(&n.rotation) - 1.0).abs() < 1e-14);
        let mut t = s.clone();
        n.apply_to_soup(&mut t);
        // unit area, centred at the origin (area centroid), covariance diagonal with the
        // eigenvalues times s² in descending order: the principal axes are x, y, z
        let c = centroid(&t, Center::Area).unwrap();
        assert!(c.iter().all(|x| x.abs() < 1e-13), "{c:?}");
        let (_, cov) = covariance(&t, moments).unwrap();
        let l = n.eigenvalues.unwrap();
        let s2 = n.scale * n.scale;
        for i in 0..3 {
            // relative to the largest variance (the entries are O(1e-1) after unit area)
            assert!(
                (cov[i][i] - s2 * l[i]).abs() < 1e-12 * s2 * l[0],
                "{cov:?} {l:?}"
            );
            for j in 0..3 {
                if i != j {
                    assert!(cov[i][j].abs() < 1e-12 * s2 * l[0], "{cov:?}");
                }
            }
        }
        // the sign rule: positive skewness along x and y
        assert_eq!(
            n.sign_rules,
            [
                SignRule::ThirdMoment,
                SignRule::ThirdMoment,
                SignRule::Determinant
            ]
        );
        assert!(n.skewness.unwrap().iter().all(|&k| k > 1e-3));
        // the 4×4 matrix is the same map
        let p = s.positions[17];
        let q = n.transform_point(p);
        for i in 0..3 {
            let m = &n.transform[i];
            let r = m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3];
            assert!((r - q[i]).abs() < 1e-13, "{r} {}", q[i]);
        }
    }
}

/// The reference values of the peers for the meshes in tests/data (copied into
/// `tests/data/oracle_shape.json` so that the test runs on a fresh clone).
fn reference() -> Value {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/oracle_shape.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn vec3(v: &Value) -> [f64; 3] {
    [0, 1, 2].map(|i| v[i].as_f64().unwrap())
}

/// Compares our PCA, centroids and Voronoi areas with the oracle's values `q` (keys of
/// `oracle.py`) for the soup `s`.
fn check_against_oracle(name: &str, s: &PolygonSoup, q: &dyn Fn(&str) -> Option<Value>) {
    let size = bbox_diagonal(&s.positions);
    // worst deviations seen: centroid (of the size), eigenvalue (of λ₀), axis
    let mut worst = [0.0f64; 3];
    // centroids: points, compared to 1e-9 of the size (the peers sum differently; the
    // agreement observed is ~1e-15)
    for (key, center) in [
        ("pca_vertex_mean", Center::Vertex),
        ("centroid_area_weighted", Center::Area),
        ("center_of_mass_volume", Center::Volume),
    ] {
        // the solid centroid only where the surface is closed; the others always
        let v = match q(key).filter(|v| !v.is_null()) {
            Some(v) => v,
            None if center == Center::Volume => continue,
            None => panic!("{name}: the oracle has no {key}"),
        };
        {
            let c = centroid(s, center).unwrap();
            let d = dist(c, vec3(&v));
            worst[0] = worst[0].max(d / size);
            assert!(d <= 1e-9 * size, "{name} {key}: {c:?} vs {v} ({d:e})");
        }
    }
    if let Some(v) = q("volume") {
        let vol = enclosed_volume(s).unwrap();
        let want = v.as_f64().unwrap();
        assert!(
            (vol - want).abs() <= 1e-9 * want.abs(),
            "{name}: volume {vol} vs {want}"
        );
    }
    for (prefix, moments) in [
        ("pca_vertex", Moments::Vertex),
        ("pca_surface", Moments::Surface),
    ] {
        let required = |key: String| q(&key).unwrap_or_else(|| panic!("{name}: no {key}"));
        let ev = required(format!("{prefix}_eigenvalues"));
        let ax = required(format!("{prefix}_axes"));
        let (_, cov) = covariance(s, moments).unwrap();
        let e = linalg::symmetric_eigen(&cov);
        let l0 = ev[0].as_f64().unwrap();
        for i in 0..3 {
            let want = ev[i].as_f64().unwrap();
            worst[1] = worst[1].max((e.values[i] - want).abs() / l0);
            // relative to the largest eigenvalue: the smaller ones are differences of the
            // same sums and carry its absolute rounding
            assert!(
                (e.values[i] - want).abs() <= 1e-9 * l0,
                "{name} {prefix} λ{i}: {} vs {want}",
                e.values[i]
            );
            // the oracle's sign rule differs (largest component positive): up to sign
            let a = vec3(&ax[i]);
            let v = e.vectors[i];
            let d = dist(v, a).min(dist(v, a.map(|x| -x)));
            worst[2] = worst[2].max(d);
            assert!(
                d <= 1e-9,
                "{name} {prefix} axis {i}: {v:?} vs {a:?} ({d:e})"
            );
        }
        // the normalization's axes are the same up to sign
        let n = normalize(
            s,
            &NormalizeOptions {
                moments,
                ..Default::default()
            },
        )
        .unwrap();
        for i in 0..3 {
            let a = vec3(&ax[i]);
            let v = n.rotation[i];
            assert!(dist(v, a).min(dist(v, a.map(|x| -x))) <= 1e-9);
        }
    }
    eprintln!(
        "{name}: worst centroid {:.1e} of the size, eigenvalue {:.1e} of λ₀, axis {:.1e}",
        worst[0], worst[1], worst[2]
    );
}

/// Compares our mixed Voronoi areas with the oracle's summary of libigl's
/// `massmatrix(VORONOI)` diagonal (`n_finite_rows`, `sum`, `l2`, `min`, `max`), over the
/// referenced vertices (libigl's rows of unreferenced vertices are NaN), and their sum
/// with the surface area.
fn check_voronoi_summary(name: &str, s: &PolygonSoup, summary: &Value, area: f64) {
    let mut referenced = vec![false; s.positions.len()];
    for f in s.polygons().filter(|f| f.len() >= 3) {
        for &v in f {
            referenced[v as usize] = true;
        }
    }
    let w: Vec<f64> = vertex_voronoi_areas(s)
        .unwrap()
        .into_iter()
        .zip(&referenced)
        .filter_map(|(w, &r)| r.then_some(w))
        .collect();
    let want = |key: &str| {
        summary[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{name}: no voronoi {key}"))
    };
    assert_eq!(
        w.len() as f64,
        want("n_finite_rows"),
        "{name}: referenced vertices"
    );
    let sum: f64 = w.iter().sum();
    let l2 = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (lo, hi) = w
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    // Positive sizes, far from zero: relative only. 1e-12: libigl sums in another order and
    // writes the Voronoi formula from edge lengths (measured: ≤ 3.5e-15 on these meshes,
    // 2.2e-14 for the sum of igea_loop1's 537 k areas).
    for (key, ours) in [("sum", sum), ("l2", l2), ("min", lo), ("max", hi)] {
        egregium_testkit::assert_close!(ours, want(key), rel = 1e-12, abs = 0.0, "{name} {key}");
    }
    egregium_testkit::assert_close!(sum, area, rel = 1e-12, abs = 0.0, "{name} area");
}

#[test]
fn agrees_with_the_oracle_on_tests_data() {
    let r = reference();
    for (name, m) in r["meshes"].as_object().unwrap() {
        let s = load(m["file"].as_str().unwrap());
        check_against_oracle(name, &s, &|k| m.get(k).cloned());
        // mixed Voronoi areas: the oracle keeps their summary statistics
        let area = m["surface_area"].as_f64().unwrap();
        check_voronoi_summary(name, &s, &m["vertex_area_voronoi"], area);
    }
}

/// The same comparison on the larger meshes of `../shared` when they are there (bunny: an
/// open scan with 1113 unreferenced vertices; igea_loop1: 1 M faces). Without `../shared`
/// it says that it skipped; with it, every oracle's mesh must load and be compared.
#[test]
fn agrees_with_the_oracle_on_shared_meshes() {
    let (Some(results), Some(meshes)) = (
        egregium_testkit::shared_peer_results(),
        egregium_testkit::shared_meshes(),
    ) else {
        eprintln!(
            "agrees_with_the_oracle_on_shared_meshes: SKIPPED: ../shared/peers/results or \
             ../shared/meshes is not there"
        );
        return;
    };
    let mut checked = Vec::new();
    let entries =
        std::fs::read_dir(&results).unwrap_or_else(|e| panic!("{}: {e}", results.display()));
    for entry in entries {
        let path = entry.unwrap().path();
        let fname = path.file_name().unwrap().to_string_lossy().into_owned();
        if !fname.starts_with("oracle_") {
            continue;
        }
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let d: Value = serde_json::from_str(&text).unwrap();
        let file = d["mesh"]["file"].as_str().unwrap();
        let loaded = egregium_io::read(meshes.join(file)).unwrap_or_else(|e| panic!("{e}"));
        let qs = &d["quantities"];
        let watertight = qs["is_watertight"]["value"].as_bool() == Some(true);
        check_against_oracle(file, &loaded.soup, &|k| {
            if k == "volume" && !watertight {
                return None;
            }
            qs.get(k).map(|v| v["value"].clone())
        });
        let area = qs["surface_area"]["value"].as_f64().unwrap();
        check_voronoi_summary(
            file,
            &loaded.soup,
            &qs["vertex_area_voronoi"]["summary"],
            area,
        );
        checked.push(file.to_owned());
    }
    assert!(
        !checked.is_empty(),
        "no oracle_*.json in {}",
        results.display()
    );
    eprintln!("compared with the oracle: {checked:?}");
}

#[test]
fn symmetric_shapes_report_their_ambiguities() {
    // the octahedron: all three eigenvalues equal
    let n = normalize(
        &egregium_testkit::octahedron(),
        &NormalizeOptions::default(),
    )
    .unwrap();
    let close: Vec<_> = n
        .ambiguities
        .iter()
        .filter(|a| matches!(a, Ambiguity::CloseEigenvalues { .. }))
        .collect();
    assert_eq!(close.len(), 2, "{:?}", n.ambiguities);
    // a 3 × 2 × 1 box: distinct axes, but every third moment and extent is symmetric, so the
    // signs fall back to the component convention, and that is reported
    let mut b = egregium_testkit::cube_quads();
    for p in &mut b.positions {
        *p = [3.0 * p[0], 2.0 * p[1], p[2]];
    }
    let n = normalize(&b, &NormalizeOptions::default()).unwrap();
    assert_eq!(
        n.sign_rules,
        [
            SignRule::Component,
            SignRule::Component,
            SignRule::Determinant
        ]
    );
    assert_eq!(n.ambiguities.len(), 2, "{:?}", n.ambiguities);
    assert!(n.ambiguities.iter().all(|a| matches!(
        a,
        Ambiguity::SignUndetermined {
            resolved_by: SignRule::Component,
            ..
        }
    )));
    let l = n.eigenvalues.unwrap();
    assert!(l[0] > l[1] && l[1] > l[2]);
    // a box with a spike on one side: the third moment decides the first axis
    let mut s = b.clone();
    s.positions.push([4.0, 1.0, 0.5]);
    // replace the +x face (1,2,6,5 in testkit's numbering? find it) by a pyramid
    let faces: Vec<Vec<u32>> = s.polygons().map(<[u32]>::to_vec).collect();
    let plus_x = faces
        .iter()
        .position(|f| f.iter().all(|&v| s.positions[v as usize][0] == 3.0))
        .unwrap();
    let mut nf: Vec<Vec<u32>> = Vec::new();
    for (i, f) in faces.iter().enumerate() {
        if i == plus_x {
            for k in 0..4 {
                nf.push(vec![f[k], f[(k + 1) % 4], 8]);
            }
        } else {
            nf.push(f.clone());
        }
    }
    let s = PolygonSoup::from_polygons(s.positions, &nf);
    let n = normalize(&s, &NormalizeOptions::default()).unwrap();
    assert_eq!(n.sign_rules[0], SignRule::ThirdMoment, "{n:?}");
    // the spike is on +x: the first axis points to it
    assert!(n.rotation[0][0] > 0.99, "{:?}", n.rotation);
    assert!(centroid(&s, Center::Volume).is_ok());
}

#[test]
fn centroids_of_simple_solids() {
    // a tetrahedron: the solid centroid is the mean of the corners, the surface centroid
    // the area-weighted mean of the face centroids
    let p = vec![
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [0.0, 3.0, 0.0],
        [0.0, 0.0, 4.0],
    ];
    let t = PolygonSoup::from_triangles(p, &[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]);
    let c = centroid(&t, Center::Volume).unwrap();
    assert!(dist(c, [0.5, 0.75, 1.0]) < 1e-15, "{c:?}");
    assert!((enclosed_volume(&t).unwrap() - 4.0).abs() < 1e-14);
    let c = centroid(&t, Center::Vertex).unwrap();
    assert_eq!(c, [0.5, 0.75, 1.0]);
    // faces: xy 3 at (2/3, 1, 0), xz 4 at (2/3, 0, 4/3), yz 6 at (0, 1, 4/3), slanted
    // ½‖(−2,3,0)×(−2,0,4)‖ = ½‖(12, 8, 6)‖ = √61 at (2/3, 1, 4/3)
    let a = [3.0, 4.0, 6.0, 61f64.sqrt()];
    let cs = [
        [2.0 / 3.0, 1.0, 0.0],
        [2.0 / 3.0, 0.0, 4.0 / 3.0],
        [0.0, 1.0, 4.0 / 3.0],
        [2.0 / 3.0, 1.0, 4.0 / 3.0],
    ];
    let total: f64 = a.iter().sum();
    let want = [0, 1, 2].map(|d| (0..4).map(|k| a[k] * cs[k][d]).sum::<f64>() / total);
    let c = centroid(&t, Center::Area).unwrap();
    assert!(dist(c, want) < 1e-15, "{c:?} {want:?}");
    // the unit cube of quads (fan-triangulated): every centroid is the centre. In each
    // quad the two right-angle corners get A/2 of their triangle and the two diagonal
    // corners A/4 of each of theirs, so every vertex gets 1/4 per face, 3/4 in all
    let cube = egregium_testkit::cube_quads();
    let w = vertex_voronoi_areas(&cube).unwrap();
    assert_eq!(w, vec![0.75; 8]);
    for center in CENTERS {
        let c = centroid(&cube, center).unwrap();
        assert!(dist(c, [0.5; 3]) < 1e-15, "{center:?}: {c:?}");
    }
    // inward winding: negative volume, same solid centroid
    let mut inward = t.clone();
    for k in 0..4 {
        inward.indices.swap(3 * k + 1, 3 * k + 2);
    }
    assert!((enclosed_volume(&inward).unwrap() + 4.0).abs() < 1e-14);
    assert!(dist(centroid(&inward, Center::Volume).unwrap(), [0.5, 0.75, 1.0]) < 1e-15);
}

#[test]
fn scales_are_unit_after_normalization() {
    let s = bent_torus();
    for scale in SCALES {
        let o = NormalizeOptions {
            scale,
            rotate: Rotate::None,
            ..Default::default()
        };
        let n = normalize(&s, &o).unwrap();
        assert_eq!(n.rotation, linalg::IDENTITY);
        assert_eq!(n.eigenvalues, None);
        let mut t = s.clone();
        n.apply_to_soup(&mut t);
        let size = match scale {
            Scale::Area => {
                // the area scales by s²
                let d = egregium_core::diagnose(&t);
                d.surface_area
            }
            Scale::Sphere => t
                .positions
                .iter()
                .map(|p| dist(*p, [0.0; 3]))
                .fold(0.0, f64::max),
            Scale::MinSphere => {
                egregium_shape::min_enclosing_sphere(&t.positions)
                    .unwrap()
                    .radius
            }
            Scale::None => unreachable!(),
        };
        assert!((size - 1.0).abs() < 1e-12, "{scale:?}: {size}");
    }
    // no scaling: the scale is 1 and the shape keeps its size
    let o = NormalizeOptions {
        scale: Scale::None,
        ..Default::default()
    };
    assert_eq!(normalize(&s, &o).unwrap().scale, 1.0);
}

#[test]
fn normals_are_rotated_with_the_shape() {
    let mut s = bent_torus();
    // per-vertex "normals": the outward radial direction of the torus tube is not needed;
    // any direction field checks that normals get R and nothing else
    let dirs: Vec<[f64; 3]> = (0..s.n_vertices())
        .map(|i| {
            let t = i as f64 * 0.37;
            [t.cos(), t.sin(), 0.0]
        })
        .collect();
    s.attributes.vertex_normals = Some(dirs.clone());
    let n = normalize(&s, &NormalizeOptions::default()).unwrap();
    let mut t = s.clone();
    n.apply_to_soup(&mut t);
    for (a, b) in dirs
        .iter()
        .zip(t.attributes.vertex_normals.as_ref().unwrap())
    {
        assert!(dist(rotate(&n.rotation, *a), *b) < 1e-15);
        assert!((dist(*b, [0.0; 3]) - 1.0).abs() < 1e-15);
    }
}

#[test]
fn errors_name_what_is_wrong() {
    // open surface: no solid centroid
    let g = egregium_testkit::grid(3, 2);
    let o = NormalizeOptions {
        center: Center::Volume,
        ..Default::default()
    };
    assert!(matches!(
        normalize(&g, &o),
        Err(Error::NotClosed {
            problem: "a boundary edge",
            ..
        })
    ));
    // a closed but flat surface: two triangles back to back enclose nothing
    let flat = PolygonSoup::from_triangles(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2], [0, 2, 1]],
    );
    assert!(matches!(
        normalize(&flat, &o),
        Err(Error::ZeroVolume { .. })
    ));
    // two faces wound the same way on an edge
    let mut bad = egregium_testkit::octahedron();
    bad.indices.swap(0, 1);
    assert!(matches!(
        normalize(&bad, &o),
        Err(Error::NotClosed {
            problem: "wound the same way by both faces",
            ..
        })
    ));
    // no area
    let line = PolygonSoup::from_triangles(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        &[[0, 1, 2]],
    );
    assert!(matches!(
        normalize(&line, &NormalizeOptions::default()),
        Err(Error::Empty { .. })
    ));
    // out-of-range index and non-finite coordinates
    let mut oob = egregium_testkit::octahedron();
    oob.indices[4] = 99;
    assert!(matches!(
        normalize(&oob, &NormalizeOptions::default()),
        Err(Error::InvalidSoup(_))
    ));
    let mut nan = egregium_testkit::octahedron();
    nan.positions[3][1] = f64::NAN;
    assert_eq!(
        normalize(&nan, &NormalizeOptions::default()),
        Err(Error::NonFinite { vertex: 3 })
    );
    // an unreferenced non-finite vertex does not matter; an unreferenced far vertex does
    // not change the sphere scale either
    let mut stray = egregium_testkit::octahedron();
    stray.positions.push([f64::INFINITY, 0.0, 0.0]);
    let o = NormalizeOptions {
        scale: Scale::Sphere,
        center: Center::Vertex,
        ..Default::default()
    };
    let n = normalize(&stray, &o).unwrap();
    assert!((n.scale - 1.0).abs() < 1e-15 && dist(n.centroid, [0.0; 3]) < 1e-16);
}

mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// Never panics on arbitrary soups — out-of-range indices, short and degenerate
        /// faces, repeated corners, NaN, huge or coincident coordinates — with any options;
        /// when it succeeds the transform is finite and the rotation proper.
        #[test]
        fn normalize_is_total(
            coords in proptest::collection::vec(
                prop_oneof![
                    4 => -10.0f64..10.0,
                    1 => Just(0.0),
                    1 => Just(f64::NAN),
                    1 => Just(1e300),
                ],
                0..36,
            ),
            faces in proptest::collection::vec(proptest::collection::vec(0u32..14, 0..6), 0..10),
            c in 0usize..4, sc in 0usize..4, m in 0usize..2, rot in any::<bool>(),
        ) {
            let pos: Vec<[f64; 3]> = coords.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
            let s = PolygonSoup::from_polygons(pos, &faces);
            let o = NormalizeOptions {
                center: CENTERS[c],
                scale: [Scale::Area, Scale::Sphere, Scale::MinSphere, Scale::None][sc],
                moments: MOMENTS[m],
                rotate: if rot { Rotate::Pca } else { Rotate::None },
                ..Default::default()
            };
            if let Ok(n) = normalize(&s, &o) {
                prop_assert!(n.transform.iter().flatten().all(|x| x.is_finite()), "{n:?}");
                prop_assert!((linalg::det(&n.rotation) - 1.0).abs() < 1e-9, "{n:?}");
            }
        }
    }
}

#[test]
fn voronoi_areas_are_geoms_mixed_voronoi_mass() {
    // One definition: on meshes without split vertices the soup's Voronoi areas are
    // egregium-geom's lumped mass bit for bit (the same triangles in the same order, the
    // same per-triangle split and degeneracy rule).
    for name in [
        "spot.obj",
        "spot_quad.obj",
        "fertility.off",
        "torus_binary.stl",
    ] {
        let s = load(name);
        let tm = TriangleMesh::from_soup(&s).unwrap();
        assert_eq!(
            tm.mesh.n_vertices(),
            s.positions.len(),
            "{name}: no split vertex"
        );
        let g = tm.geometry().unwrap();
        let ours = vertex_voronoi_areas(&s).unwrap();
        assert!(ours == g.vertex_areas(MassKind::MixedVoronoi), "{name}");
    }
}

#[test]
fn a_degenerate_triangle_gives_thirds() {
    // A needle whose sine (2e-17) is below geom's 8ε: its cotangents are rounding noise, so
    // it gives a third of its area to each corner, not A/2 to the nearly flat corner (the
    // rule of the obtuse triangles, which shape used to apply here).
    let s = PolygonSoup::from_triangles(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1e-17, 0.0]],
        &[[0, 1, 2]],
    );
    let w = vertex_voronoi_areas(&s).unwrap();
    let area = 0.5e-17;
    for x in w {
        // areas of 5e-18: compared relative to themselves, no floor
        egregium_testkit::assert_close!(x, area / 3.0, rel = 1e-15, abs = 0.0);
    }
    // a non-finite corner is an error, not NaN (or silently zero) areas
    let mut bad = s.clone();
    bad.positions[2][1] = f64::NAN;
    assert_eq!(
        vertex_voronoi_areas(&bad),
        Err(Error::NonFinite { vertex: 2 })
    );
}
