//! `egregium info`.

use serde_json::json;

use crate::{
    CUBE_OBJ, SQUARE_WITH_STRAY_OBJ, TempDir, assert_diagnosis_keys, assert_near, egregium,
    test_data,
};

#[test]
fn json_of_a_generated_cube_has_every_key_and_the_right_values() {
    let t = TempDir::new("info-cube");
    t.write("cube.obj", CUBE_OBJ);
    let r = egregium(t.dir(), ["info", "cube.obj", "--json"]).success();
    assert!(r.stderr.is_empty(), "{r:#?}");
    // Keys in the order the Diagnosis declares them, not sorted.
    assert!(
        r.stdout.starts_with("{\n  \"n_vertices\": 8,\n"),
        "{}",
        r.stdout
    );
    let d = r.json();
    assert_diagnosis_keys(&d, "cube.obj");
    assert_eq!(d["n_vertices"], 8);
    assert_eq!(d["n_referenced_vertices"], 8);
    assert_eq!(d["n_unreferenced_vertices"], 0);
    assert_eq!(d["n_faces"], 6);
    assert_eq!(d["n_triangles"], 12);
    assert_eq!(d["n_edges"], 12);
    assert_eq!(d["n_boundary_edges"], 0);
    assert_eq!(d["n_components"], 1);
    assert_eq!(d["euler_characteristic"], 2);
    assert_eq!(d["genus"], 0);
    assert_eq!(d["is_watertight"], true);
    assert_eq!(d["is_winding_consistent"], true);
    // Unit-sized shape with exact coordinates: 1e-12 leaves room for rounding only.
    assert_near(&d["surface_area"], 6.0, 1e-12, "area");
    assert_near(&d["volume"], 1.0, 1e-12, "volume");
    for i in 0..3 {
        assert_near(&d["centroid_area_weighted"][i], 0.5, 1e-12, "centroid");
    }
    assert_eq!(d["bbox_min"], json!([0.0, 0.0, 0.0]));
    assert_eq!(d["bbox_max"], json!([1.0, 1.0, 1.0]));
}

#[test]
fn json_counts_boundaries_and_unreferenced_vertices() {
    let t = TempDir::new("info-square");
    t.write("square.obj", SQUARE_WITH_STRAY_OBJ);
    let d = egregium(t.dir(), ["info", "square.obj", "--json"])
        .success()
        .json();
    assert_diagnosis_keys(&d, "square.obj");
    assert_eq!(d["n_vertices"], 5);
    assert_eq!(d["n_referenced_vertices"], 4);
    assert_eq!(d["n_unreferenced_vertices"], 1);
    assert_eq!(d["n_edges"], 5);
    assert_eq!(d["n_boundary_edges"], 4);
    assert_eq!(d["n_boundary_loops"], 1);
    assert_eq!(d["boundary_loop_lengths"], json!([4]));
    assert_eq!(d["euler_characteristic"], 1);
    assert_eq!(d["is_watertight"], false);
    assert_near(&d["surface_area"], 1.0, 1e-12, "area");
}

#[test]
fn json_has_every_key_on_the_test_meshes() {
    let dir = test_data();
    let mut n = 0;
    for path in egregium_testkit::data_meshes() {
        let r = egregium(&dir, ["info".as_ref(), path.as_os_str(), "--json".as_ref()]);
        // Test meshes may be deliberately dirty, but they must load.
        let r = r.success();
        assert_diagnosis_keys(&r.json(), &path.display().to_string());
        n += 1;
    }
    assert!(n > 0, "no meshes in {}", dir.display());
}

#[test]
fn human_report_groups_the_keys_under_headings() {
    let t = TempDir::new("info-human");
    t.write("cube.obj", CUBE_OBJ);
    let r = egregium(t.dir(), ["info", "cube.obj"]).success();
    let headings: Vec<&str> = r
        .stdout
        .lines()
        .filter(|l| !l.is_empty() && !l.starts_with(' '))
        .collect();
    // Keys the CLI does not know yet follow under "Other".
    let known = headings.strip_suffix(&["Other"]).unwrap_or(&headings);
    assert_eq!(
        known,
        ["Input", "Counts", "Topology", "Defects", "Geometry"],
        "{r:#?}"
    );
    let value_of = |label: &str| {
        r.stdout
            .lines()
            .find_map(|l| l.trim_start().strip_prefix(&format!("{label}:")))
            .map(str::trim)
            .unwrap_or_else(|| panic!("no {label:?} line in {}", r.stdout))
            .to_owned()
    };
    assert_eq!(value_of("vertices"), "8");
    assert_eq!(value_of("faces"), "6");
    assert_eq!(value_of("genus"), "0");
    assert_eq!(value_of("watertight"), "yes");
    assert_eq!(value_of("volume (signed)"), "1");
    assert_eq!(value_of("file"), "cube.obj");
    // Values are aligned: every "label: value" line has its value in the same column.
    let columns: std::collections::BTreeSet<usize> = r
        .stdout
        .lines()
        .filter(|l| l.starts_with("  "))
        .map(|l| {
            let colon = l.find(": ").expect("label: value");
            colon + l[colon + 1..].find(|c: char| c != ' ').expect("a value") + 1
        })
        .collect();
    assert_eq!(columns.len(), 1, "values not aligned:\n{}", r.stdout);
}

#[test]
fn format_option_overrides_the_extension() {
    let t = TempDir::new("info-format");
    t.write("cube.txt", CUBE_OBJ);
    let d = egregium(t.dir(), ["info", "cube.txt", "--format", "obj", "--json"])
        .success()
        .json();
    assert_eq!(d["n_vertices"], 8);
}

#[test]
fn non_finite_coordinates_fail_unless_kept() {
    let t = TempDir::new("info-nan");
    t.write("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\nf 1 2 3\n");
    let r = egregium(t.dir(), ["info", "nan.obj", "--json"]).failure();
    assert_eq!(r.stderr_lines().len(), 1, "{r:#?}");
    assert!(r.stderr.trim_end().ends_with("(line 4)"), "{r:#?}");
    let r = egregium(t.dir(), ["info", "nan.obj", "--json", "--keep-non-finite"]).success();
    assert!(
        r.stderr.starts_with("egregium: warning: nan.obj: "),
        "kept with a warning: {r:#?}"
    );
    let d = r.json();
    assert_eq!(d["n_vertices"], 4);
    assert_eq!(d["n_nonfinite_vertices"], 1);
}
