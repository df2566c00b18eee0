//! OBJ: the bad-input corpus (`tests/data/bad/obj`, rows of perf-reliability.md §2.2 plus
//! empty file, BOM, UTF-16, `u32::MAX`, faces of 0–2 corners, NaN/Inf), round trips of the
//! repository's and `../shared/meshes`' OBJ files, PLY → OBJ → soup, and the parse timing.

use crate::corpus::{self, keep};
use egregium_io::{
    Format, Loaded, Location, PolygonSoup, ReadOptions, WarningKind, read, read_bytes, read_with,
};

fn bad(name: &str) -> std::path::PathBuf {
    corpus::bad(Format::Obj, name)
}

/// Reads a corpus file that must fail; returns the location and reason.
fn fails(name: &str) -> (Location, String) {
    fails_with(name, &ReadOptions::default())
}

fn fails_with(name: &str, opts: &ReadOptions) -> (Location, String) {
    corpus::fails_with(Format::Obj, name, opts)
}

fn obj_text(soup: &PolygonSoup) -> Vec<u8> {
    corpus::encode(soup, Format::Obj, None)
}

/// read → write → read gives an equal soup, and writing again gives the same bytes.
fn assert_round_trip(l: &Loaded, what: &str) {
    let text = obj_text(&l.soup);
    let back = read_bytes(&text, Format::Obj, &ReadOptions::default())
        .unwrap_or_else(|e| panic!("{what}: written OBJ does not read back: {e}"));
    assert!(back.soup == l.soup, "{what}: round trip changed the soup");
    assert_eq!(obj_text(&back.soup), text, "{what}: second write differs");
}

#[test]
fn empty_file_is_an_error() {
    assert_eq!(fails("empty.obj").0, Location::File);
}

#[test]
fn row01_index_past_end() {
    let (loc, reason) = fails("row01_index_past_end.obj");
    assert_eq!(loc, Location::Line(5));
    assert!(
        reason.contains("vertex index 4") && reason.contains("has 3"),
        "{reason}"
    );
}

#[test]
fn row02_negative_index_before_first_vertex() {
    let (loc, reason) = fails("row02_negative_index_before_first.obj");
    assert_eq!(loc, Location::Line(4));
    assert!(
        reason.contains("-4") && reason.contains("3 read so far"),
        "{reason}"
    );
}

#[test]
fn row03_relative_indices_use_the_running_count() {
    let l = read(bad("row03_interleaved_relative_blocks.obj")).unwrap();
    assert_eq!(l.soup.n_vertices(), 7);
    assert_eq!(l.soup.polygon(0), &[0, 1, 2]);
    assert_eq!(l.soup.polygon(1), &[3, 4, 5]);
    // -1 is vertex 7 (the one just read), -4 is vertex 4: not the first block's.
    assert_eq!(l.soup.polygon(2), &[6, 5, 3]);
    assert!(l.warnings.is_empty());
    assert_round_trip(&l, "row03");
}

#[test]
fn row04_index_zero() {
    let (loc, reason) = fails("row04_zero_based_index.obj");
    assert_eq!(loc, Location::Line(4));
    assert!(reason.contains("index 0"), "{reason}");
}

#[test]
fn row05_line_elements_are_skipped_with_one_warning() {
    let l = read(bad("row05_line_before_face.obj")).unwrap();
    assert_eq!(l.soup.n_faces(), 1);
    assert_eq!(l.soup.polygon(0), &[0, 1, 2]);
    assert_eq!(l.warnings.len(), 1);
    let w = &l.warnings[0];
    assert_eq!(w.kind, WarningKind::Ignored);
    assert_eq!(w.location, Location::Line(4));
    assert!(w.message.starts_with("2 `l`"), "{}", w.message);
}

/// References past the last `vt` / `vn` are read without that attribute (with a warning)
/// unless strict; a relative one before the first is malformed either way.
#[test]
fn row06_references_to_missing_texcoords_and_normals() {
    let strict = corpus::strict();
    let (loc, reason) = fails_with("row06_missing_texcoord.obj", &strict);
    assert_eq!(loc, Location::Line(6));
    assert!(reason.contains("texture coordinate index 3"), "{reason}");
    let (loc, reason) = fails_with("row06_missing_normal.obj", &strict);
    assert_eq!(loc, Location::Line(5));
    assert!(reason.contains("normal index 2"), "{reason}");
    let l = read(bad("row06_missing_texcoord.obj")).unwrap();
    let t = l.soup.attributes.corner_texcoords.as_ref().unwrap();
    assert_eq!(t.corners, [0, 1, u32::MAX]);
    assert_eq!(l.warnings.len(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::MissingReference);
    assert_eq!(l.warnings[0].location, Location::Line(6));
    let l = read(bad("row06_missing_normal.obj")).unwrap();
    let n = l.soup.attributes.corner_normals.as_ref().unwrap();
    assert_eq!(n.corners, [0, 0, u32::MAX]);
    assert_eq!(l.warnings[0].location, Location::Line(5));
    assert_round_trip(&l, "row06");
    for opts in [ReadOptions::default(), strict] {
        let (loc, reason) = fails_with("row06_relative_normal_before_first.obj", &opts);
        assert_eq!(loc, Location::Line(4));
        assert!(reason.contains("before the first `vn`"), "{reason}");
    }
}

#[test]
fn malformed_subdivision_tags_name_the_line() {
    for opts in [ReadOptions::default(), corpus::strict()] {
        let (loc, reason) = fails_with("tag_fewer_arguments.obj", &opts);
        assert_eq!(loc, Location::Line(5));
        assert!(
            reason.contains("`t crease 2/1/0` declares 1 float argument(s), the line has 0"),
            "{reason}"
        );
        let (loc, reason) = fails_with("tag_two_counts.obj", &opts);
        assert_eq!(loc, Location::Line(5));
        assert!(reason.contains("bad argument header `2/1`"), "{reason}");
    }
}

#[test]
fn row07_stray_group_as_last_byte() {
    let l = read(bad("row07_stray_g_at_end.obj")).unwrap();
    assert_eq!(l.soup.n_faces(), 1);
    // No face follows the `g`, so no face has a group.
    assert!(l.soup.attributes.face_groups.is_none());
    assert!(l.warnings.is_empty());
}

#[test]
fn row08_long_face_line() {
    let l = read(bad("row08_long_face_line.obj")).unwrap();
    assert_eq!(l.soup.n_faces(), 1);
    assert_eq!(l.soup.polygon(0).len(), 1200);
    assert_eq!(l.soup.polygon(0)[1199], 2);
    assert_round_trip(&l, "row08");
}

#[test]
fn row09_fuzzed_face_tokens() {
    for (name, needle) in [
        ("row09_fuzzed_four_slashes.obj", "1/1/1/1"),
        ("row09_fuzzed_empty_vertex_slot.obj", "/1"),
        ("row09_fuzzed_sign_only.obj", "bad vertex index"),
        ("row09_fuzzed_trailing_garbage.obj", "3x"),
        ("row09_fuzzed_float_index.obj", "2.0"),
        ("row09_fuzzed_huge_index.obj", "too large"),
    ] {
        let (loc, reason) = fails(name);
        let line = if name.contains("four_slashes") { 6 } else { 4 };
        assert_eq!(loc, Location::Line(line), "{name}: {reason}");
        assert!(reason.contains(needle), "{name}: {reason}");
    }
}

#[test]
fn row10_groups_without_vertices_give_an_empty_soup() {
    let l = read(bad("row10_groups_without_vertices.obj")).unwrap();
    assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (0, 0));
    assert!(l.soup.attributes.face_groups.is_none());
    assert!(l.soup.attributes.face_objects.is_none());
    assert!(l.soup.attributes.face_materials.is_none());
    assert!(l.soup.validate().is_ok());
}

#[test]
fn row25_non_finite_numbers() {
    for (name, line) in [
        ("row25_nan_coordinate.obj", 4),
        ("row25_inf_coordinate.obj", 4),
        ("row25_inf_normal.obj", 4),
    ] {
        let (loc, reason) = fails(name);
        assert_eq!(loc, Location::Line(line), "{name}");
        assert!(reason.contains("non-finite"), "{name}: {reason}");
    }
    let l = read_with(bad("row25_inf_coordinate.obj"), &keep()).unwrap();
    assert_eq!(l.soup.positions[3][1], f64::NEG_INFINITY);
    assert_eq!(
        l.soup.positions[4][0],
        f64::INFINITY,
        "1e999 overflows to inf"
    );
    assert_eq!(l.warnings.len(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::NonFinite);
    assert_eq!(l.warnings[0].location, Location::Line(4));
    let l = read_with(bad("row25_nan_coordinate.obj"), &keep()).unwrap();
    assert!(l.soup.positions[3][0].is_nan());
    // Written as `nan`, read back as NaN.
    let back = read_bytes(&obj_text(&l.soup), Format::Obj, &keep()).unwrap();
    assert!(back.soup.positions[3][0].is_nan());
}

#[test]
fn index_equal_to_u32_max() {
    let (loc, reason) = fails("index_u32_max.obj");
    assert_eq!(loc, Location::Line(4));
    assert!(
        reason.contains("4294967295") && reason.contains("too large"),
        "{reason}"
    );
    let (loc, reason) = fails("index_u32_max_minus_one.obj");
    assert_eq!(loc, Location::Line(4));
    assert!(reason.contains("past the last"), "{reason}");
}

#[test]
fn faces_with_zero_one_two_corners() {
    let (loc, reason) = fails("face_zero_corners.obj");
    assert_eq!(loc, Location::Line(5));
    assert!(reason.contains("without corners"), "{reason}");
    let l = read(bad("face_one_and_two_corners.obj")).unwrap();
    assert_eq!(l.soup.n_faces(), 3);
    assert_eq!(l.soup.polygon(0), &[0]);
    assert_eq!(l.soup.polygon(2), &[1, 2]);
    assert_eq!(l.warnings.len(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::DegenerateFace);
    assert_eq!(l.warnings[0].location, Location::Line(4));
    assert!(
        l.warnings[0].message.starts_with("2 face"),
        "{}",
        l.warnings[0].message
    );
    assert_round_trip(&l, "0-2 corners");
}

#[test]
fn utf8_bom_and_crlf() {
    let l = read(bad("utf8_bom_crlf.obj")).unwrap();
    assert_eq!(l.warnings.len(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::ByteOrderMark);
    assert_eq!(
        l.soup.attributes.comments,
        vec!["made on Windows".to_string()]
    );
    assert_eq!(l.soup.positions[1], [1.0, 0.0, 0.0]);
    assert_eq!(l.soup.polygon(0), &[0, 1, 2]);
    assert_round_trip(&l, "BOM");
}

#[test]
fn utf16_is_an_error() {
    assert_eq!(fails("utf16le_bom.obj").0, Location::Byte(0));
    let (loc, reason) = fails("utf16le_no_bom.obj");
    assert_eq!(loc, Location::Line(1));
    assert!(reason.contains("not an OBJ statement"), "{reason}");
}

#[test]
fn binary_garbage_is_an_error() {
    let (loc, reason) = fails("not_obj_binary_garbage.obj");
    assert_eq!(loc, Location::Line(4));
    assert!(reason.contains("not an OBJ statement"), "{reason}");
}

#[test]
fn continuation_lines_count_physical_lines() {
    let (loc, reason) = fails("continuation_lines.obj");
    assert_eq!(loc, Location::Line(9), "{reason}");
    let text = std::fs::read(bad("continuation_lines.obj")).unwrap();
    let cut = text.len() - b"f 1 2 x\n".len();
    let l = read_bytes(&text[..cut], Format::Obj, &ReadOptions::default()).unwrap();
    assert_eq!(
        l.soup.positions,
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    );
    assert_eq!(l.soup.polygon(0), &[0, 1, 2]);
}

#[test]
fn embedded_spot_round_trips() {
    // The repository's own copy (the CLI's default mesh): present on a fresh clone.
    let path = egregium_testkit::repo_root().join("crates/egregium-cli/src/spot.obj");
    let l = read(&path).unwrap();
    assert_eq!(l.soup.n_vertices(), 2930);
    assert_eq!(l.soup.n_faces(), 5856);
    let t = l.soup.attributes.corner_texcoords.as_ref().unwrap();
    assert_eq!(t.values.len(), 3225);
    assert!(t.corners.iter().all(|&c| c != u32::MAX));
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    assert_round_trip(&l, "spot.obj");
}

#[test]
fn shared_obj_meshes_round_trip() {
    let Some(dir) = egregium_testkit::shared_meshes() else {
        eprintln!("../shared/meshes not present: skipped");
        return;
    };
    // (file, V, stored faces, triangles after fan triangulation) from the folder's README.
    for (name, v, f, tris) in [
        ("spot.obj", 2930, 5856, 5856),
        ("spot_quad.obj", 2930, 2928, 5856),
        ("cow.obj", 2903, 5804, 5804),
        ("armadillo.obj", 43243, 86482, 86482),
        ("face.obj", 25905, 51712, 51712),
        ("suzanne.obj", 507, 500, 968),
        ("truck.obj", 2956, 4770, 4770),
    ] {
        let l = read(dir.join(name)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(l.soup.n_vertices(), v, "{name}");
        assert_eq!(l.soup.n_faces(), f, "{name}");
        assert_eq!(l.soup.fan_triangles().0.len(), tris, "{name}");
        assert!(l.warnings.is_empty(), "{name}: {:?}", l.warnings);
        assert!(l.soup.validate().is_ok(), "{name}");
        assert_round_trip(&l, name);
        if name == "suzanne.obj" {
            // `f 1//1 …` with one `vn` per `v`: per-vertex normals.
            let n = l.soup.attributes.vertex_normals.as_ref().unwrap();
            assert_eq!(n.len(), 507);
            assert_eq!(n[0], [0.744549, -0.641131, 0.186007]);
        }
        if name == "cow.obj" {
            assert_eq!(
                l.soup.attributes.comments[2],
                "OBJ File Generated by Meshlab"
            );
        }
    }
}

#[test]
fn ply_to_obj_keeps_what_obj_holds() {
    let Some(dir) = egregium_testkit::shared_meshes() else {
        eprintln!("../shared/meshes not present: skipped");
        return;
    };
    // Binary PLY with per-vertex normals: positions, faces and normals survive PLY → OBJ.
    let ply = read(dir.join("horse_binary.ply")).unwrap().soup;
    let obj = read_bytes(&obj_text(&ply), Format::Obj, &ReadOptions::default())
        .unwrap()
        .soup;
    assert_eq!(obj.positions, ply.positions);
    assert_eq!(obj.indices, ply.indices);
    assert_eq!(obj.offsets, ply.offsets);
    assert!(ply.attributes.vertex_normals.is_some());
    assert_eq!(obj.attributes.vertex_normals, ply.attributes.vertex_normals);
    assert_eq!(obj.attributes.vertex_colors, ply.attributes.vertex_colors);
}

/// Parse speed on a large OBJ. Not run by default (timing); run with
/// `EGREGIUM_OBJ_BENCH=path/to/big.obj cargo test --release -p egregium-io --test it -- --ignored obj_parse_speed --nocapture`.
#[test]
#[ignore = "timing; needs EGREGIUM_OBJ_BENCH"]
fn obj_parse_speed() {
    let Ok(path) = std::env::var("EGREGIUM_OBJ_BENCH") else {
        eprintln!("EGREGIUM_OBJ_BENCH not set");
        return;
    };
    let bytes = std::fs::read(&path).unwrap();
    let mut best = f64::INFINITY;
    let mut faces = 0;
    for _ in 0..7 {
        let t = std::time::Instant::now();
        let l = read_bytes(&bytes, Format::Obj, &ReadOptions::default()).unwrap();
        best = best.min(t.elapsed().as_secs_f64());
        faces = l.soup.n_faces();
    }
    let mb = bytes.len() as f64 / 1e6;
    eprintln!(
        "{path}: {mb:.1} MB, {faces} faces, best {:.1} ms = {:.0} MB/s",
        best * 1e3,
        mb / best
    );
    let soup = read_bytes(&bytes, Format::Obj, &ReadOptions::default())
        .unwrap()
        .soup;
    let mut best_w = f64::INFINITY;
    let mut n = 0;
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let text = obj_text(&soup);
        best_w = best_w.min(t.elapsed().as_secs_f64());
        n = text.len();
    }
    eprintln!(
        "write: {:.1} MB in {:.1} ms = {:.0} MB/s",
        n as f64 / 1e6,
        best_w * 1e3,
        n as f64 / 1e6 / best_w
    );
}
