//! The diagnosis of real meshes against the peers' reference values.
//!
//! `tests/data/reference/<mesh>.json` holds, for each mesh, the values that
//! `../shared/peers/oracle.py` (libigl 2.6.3, trimesh 5.2.4) computes (`oracle`) and the
//! keys where our value differs by definition, with our value and why (`differs`); see
//! `tests/data/reference/README.md`. Meshes are read from `tests/data` (always) and from
//! `../shared/meshes` (when that folder exists).
//!
//! Counts and flags must agree exactly, bounding boxes bit for bit, scalar measures to
//! 1e-9 relative. The centroid is compared to 1e-9 of the bounding-box diagonal: it is a
//! point, and on a symmetric mesh (the torus) its components are ~1e-9 of the mesh size,
//! pure rounding noise of a sum over thousands of triangles, so a relative test per
//! component would test the noise.

use std::path::{Path, PathBuf};

use egregium::core::diagnosis::{Diagnosis, diagnose};
use serde_json::{Value, json};

/// Relative tolerance of the measures: the peers evaluate the same per-triangle formulas
/// (we mirror their operation order), the sums differ only in rounding (pairwise in numpy,
/// compensated here), ~1e-16 relative on these meshes.
const REL: f64 = 1e-9;

struct Reference {
    name: String,
    mesh: String,
    oracle: serde_json::Map<String, Value>,
    differs: serde_json::Map<String, Value>,
}

fn references() -> Vec<Reference> {
    let dir = egregium_testkit::data("reference");
    let mut out: Vec<Reference> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "json").then_some(p)
        })
        .map(|p| {
            let v: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap())
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            Reference {
                name: p.file_stem().unwrap().to_string_lossy().into_owned(),
                mesh: v["mesh"].as_str().unwrap().to_owned(),
                oracle: v["oracle"].as_object().unwrap().clone(),
                differs: v["differs"].as_object().unwrap().clone(),
            }
        })
        .collect();
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

/// Where the mesh of a reference is: `tests/data`, else `../shared/meshes`.
fn locate(mesh: &str) -> Option<PathBuf> {
    let local = egregium_testkit::data(mesh);
    if local.is_file() {
        return Some(local);
    }
    let shared = egregium_testkit::shared_meshes()?.join(mesh);
    shared.is_file().then_some(shared)
}

fn as_f64s(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().map(|x| x.as_f64().unwrap()).collect(),
        x => vec![x.as_f64().unwrap()],
    }
}

/// Compares one mesh; returns the list of disagreements (empty when all agree) and the
/// worst relative error of each measure.
fn compare(r: &Reference, path: &Path) -> (Vec<String>, Vec<(&'static str, f64)>) {
    let loaded = egregium::io::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let d: Diagnosis = diagnose(&loaded.soup);
    let ours = serde_json::to_value(&d).unwrap();
    let o = &r.oracle;
    let mut bad = Vec::new();
    let mut errs = Vec::new();
    let triangles_only = d.polygon_sides_histogram.keys().all(|&k| k == 3);
    let edge_manifold_oracle = o["is_edge_manifold"].as_bool().unwrap();

    // (our key, the oracle key that holds the same quantity), by definition
    let mut pairs: Vec<(&str, &str)> = vec![
        ("n_vertices", "n_vertices"),
        ("n_referenced_vertices", "n_referenced_vertices"),
        ("n_unreferenced_vertices", "n_unreferenced_vertices"),
        ("n_triangles", "n_faces"),
        ("n_boundary_edges", "n_boundary_edges"),
        ("n_nonmanifold_edges", "n_nonmanifold_edges"),
        ("n_nonmanifold_vertices", "n_nonmanifold_vertices"),
        ("n_components", "n_components"),
        ("euler_characteristic", "euler_characteristic"),
        ("is_edge_manifold", "is_edge_manifold"),
        ("is_vertex_manifold", "is_vertex_manifold"),
        ("is_watertight", "is_watertight"),
        ("is_winding_consistent", "is_winding_consistent"),
        ("n_faces_zero_area", "n_faces_zero_area"),
        ("n_faces_repeated_index", "n_faces_repeated_index"),
        ("n_duplicate_faces", "n_duplicate_faces"),
        (
            "n_duplicate_vertex_positions",
            "n_duplicate_vertex_positions",
        ),
        ("bbox_min", "bbox_min"),
        ("bbox_max", "bbox_max"),
    ];
    // stored faces and their edges: the oracle parses polygons of OBJ and OFF files; PLY
    // and STL files here hold triangles, where its triangle counts are the same thing
    if o.contains_key("n_polygons") {
        pairs.push(("n_faces", "n_polygons"));
        pairs.push(("n_edges", "n_polygon_edges"));
        pairs.push(("polygon_sides_histogram", "polygon_sides_histogram"));
    } else {
        assert!(triangles_only, "{}: oracle has no polygon counts", r.name);
        pairs.push(("n_faces", "n_faces"));
        pairs.push(("n_edges", "n_edges"));
    }
    // the oracle's loops: libigl's on edge-manifold meshes, components of the boundary
    // graph on vertices otherwise
    if edge_manifold_oracle {
        pairs.push(("n_boundary_loops", "n_boundary_loops"));
        pairs.push(("boundary_loop_lengths", "boundary_loop_lengths"));
    } else {
        pairs.push(("n_boundary_components", "n_boundary_loops"));
    }
    for (ours_key, oracle_key) in pairs {
        let expected = match r.differs.get(ours_key) {
            Some(diff) => {
                // a documented difference must still be a difference
                if diff["value"] == o[oracle_key] {
                    bad.push(format!("{ours_key}: documented as differing, but agrees"));
                }
                diff["value"].clone()
            }
            None => o[oracle_key].clone(),
        };
        if ours[ours_key] != expected {
            bad.push(format!(
                "{ours_key}: ours {} expected {expected}",
                ours[ours_key]
            ));
        }
    }
    // genus: the oracle reports the formula always, with genus_valid
    let genus_oracle = if o["genus_valid"].as_bool().unwrap() {
        json!(o["genus"].as_f64().unwrap() as i64)
    } else {
        Value::Null
    };
    let genus_expected = r
        .differs
        .get("genus")
        .map_or(genus_oracle, |v| v["value"].clone());
    if ours["genus"] != genus_expected {
        bad.push(format!(
            "genus: ours {} expected {genus_expected}",
            ours["genus"]
        ));
    }

    // measures
    let mut measure = |key: &'static str, oracle_key: &str, scale: Option<f64>| {
        let (a, b) = (as_f64s(&ours[key]), as_f64s(&o[oracle_key]));
        let mut worst = 0.0f64;
        for (x, y) in a.iter().zip(&b) {
            let s = scale.unwrap_or(y.abs());
            worst = worst.max((x - y).abs() / s);
        }
        if a.len() != b.len() || worst > REL {
            bad.push(format!(
                "{key}: ours {a:?} oracle {b:?} (error {worst:.3e})"
            ));
        }
        errs.push((key, worst));
    };
    measure("surface_area", "surface_area", None);
    measure("volume", "volume", None);
    measure("bbox_diagonal", "bbox_diagonal", None);
    let diag = d.bbox_diagonal.unwrap();
    measure(
        "centroid_area_weighted",
        "centroid_area_weighted",
        Some(diag),
    );
    // over unique edges: the oracle's include the fan diagonals of polygon meshes
    if triangles_only {
        measure("mean_unique_edge_length", "mean_unique_edge_length", None);
    }
    (bad, errs)
}

#[test]
fn diagnosis_agrees_with_the_peers() {
    let refs = references();
    let mut checked = Vec::new();
    let mut failures = Vec::new();
    let mut worst: Vec<(&'static str, f64)> = Vec::new();
    for r in &refs {
        let Some(path) = locate(&r.mesh) else {
            continue;
        };
        let (bad, errs) = compare(r, &path);
        for (k, e) in errs {
            match worst.iter_mut().find(|(n, _)| *n == k) {
                Some(w) => w.1 = w.1.max(e),
                None => worst.push((k, e)),
            }
        }
        if !bad.is_empty() {
            failures.push(format!("{}:\n  {}", r.name, bad.join("\n  ")));
        }
        checked.push(r.name.clone());
    }
    eprintln!("checked {} meshes: {checked:?}", checked.len());
    eprintln!("worst relative error per measure: {worst:?}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // every mesh shipped in tests/data with a reference was compared
    for name in [
        "spot",
        "spot_quad",
        "fertility",
        "suzanne",
        "truck",
        "cow",
        "torus_binary",
        "bowtie",
        "patch_holes",
    ] {
        assert!(checked.iter().any(|c| c == name), "{name} not checked");
    }
    if egregium_testkit::shared_meshes().is_some() {
        assert_eq!(checked.len(), refs.len(), "a shared mesh was not found");
    }
}

#[test]
fn json_keys_are_the_documented_ones() {
    let soup = egregium::io::read(egregium_testkit::data("spot_quad.obj"))
        .unwrap()
        .soup;
    let v = serde_json::to_value(diagnose(&soup)).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    // the keys issue 2 requires of `egregium info --json`
    for k in egregium_testkit::DIAGNOSIS_KEYS {
        assert!(keys.contains(&k), "missing key {k}");
    }
    assert_eq!(v["polygon_sides_histogram"], json!({"4": 2928}));
    assert_eq!(v["genus"], json!(0));
}
