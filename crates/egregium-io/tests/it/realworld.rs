//! Real-world files that other loaders read though they break the format's letter
//! (`tests/data/realworld`): read with one warning per repair under the default
//! `Strictness::Lenient`, refused under `Strictness::Strict`; OBJ subdivision tags read as
//! data and written back; and every OpenSubdiv shape of `../shared/data` (when present).

use crate::corpus::{encode, strict};
use egregium_core::SubdivisionTags;
use egregium_io::{
    Error, Format, Loaded, Location, ReadOptions, WarningKind, dropped_by, read, read_bytes,
    read_with,
};

fn fixture(name: &str) -> std::path::PathBuf {
    egregium_testkit::data(&format!("realworld/{name}"))
}

/// The strict reader's error on a fixture: its location and reason.
fn strict_error(name: &str) -> (Location, String) {
    match read_with(fixture(name), &strict()) {
        Err(Error::Parse {
            location, reason, ..
        }) => (location, reason),
        other => panic!("{name}: expected a parse error under Strict, got {other:?}"),
    }
}

/// The warnings of one kind: (line, message).
fn warnings_of(l: &Loaded, kind: WarningKind) -> Vec<(Location, String)> {
    l.warnings
        .iter()
        .filter(|w| w.kind == kind)
        .map(|w| (w.location, w.message.clone()))
        .collect()
}

/// OBJ → OBJ → soup is the identity.
fn assert_obj_round_trip(l: &Loaded, what: &str) {
    let text = encode(&l.soup, Format::Obj, None);
    let back = read_bytes(&text, Format::Obj, &ReadOptions::default())
        .unwrap_or_else(|e| panic!("{what}: written OBJ does not read back: {e}"));
    assert!(
        back.soup == l.soup,
        "{what}: OBJ round trip changed the soup"
    );
    assert!(back.warnings.is_empty(), "{what}: {:?}", back.warnings);
}

#[test]
fn normals_named_but_never_defined() {
    let l = read(fixture("vn_past_end.obj")).unwrap();
    assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (5, 5));
    assert_eq!(l.soup.polygon(4), &[4, 3, 2, 1]);
    let a = &l.soup.attributes;
    assert!(a.corner_normals.is_none() && a.vertex_normals.is_none());
    // `v/vt` with vt i at vertex i: per-vertex texture coordinates, kept.
    assert_eq!(a.vertex_texcoords.as_ref().unwrap()[1], [0.0, -2.0]);
    assert_eq!(a.subdivision_tags.len(), 5);
    let w = warnings_of(&l, WarningKind::MissingReference);
    assert_eq!(w.len(), 1, "{:?}", l.warnings);
    assert_eq!(w[0].0, Location::Line(14));
    assert!(
        w[0].1
            .starts_with("16 face corner(s) refer to a normal past the last `vn` (the file has 0)"),
        "{}",
        w[0].1
    );
    assert_obj_round_trip(&l, "vn_past_end");
    let (loc, reason) = strict_error("vn_past_end.obj");
    assert_eq!(loc, Location::Line(16));
    assert!(
        reason.contains("normal index 5 is past the last `vn` (the file has 0)"),
        "{reason}"
    );
}

#[test]
fn texture_coordinates_past_the_end() {
    let l = read(fixture("vt_past_end.obj")).unwrap();
    assert_eq!(l.soup.n_faces(), 2);
    let t = l.soup.attributes.corner_texcoords.as_ref().unwrap();
    assert_eq!(t.values.len(), 3);
    assert_eq!(t.corners, [0, 1, 2, 0, u32::MAX, u32::MAX]);
    let w = warnings_of(&l, WarningKind::MissingReference);
    assert_eq!(w.len(), 1, "{:?}", l.warnings);
    assert_eq!(w[0].0, Location::Line(11));
    assert!(
        w[0].1
            .starts_with("2 face corner(s) refer to a texture coordinate"),
        "{}",
        w[0].1
    );
    assert_eq!(l.warnings.len(), 1);
    assert_obj_round_trip(&l, "vt_past_end");
    let (loc, reason) = strict_error("vt_past_end.obj");
    assert_eq!(loc, Location::Line(11));
    assert!(reason.contains("texture coordinate index 5"), "{reason}");
}

#[test]
fn normals_commented_out() {
    let l = read(fixture("vn_commented_out.obj")).unwrap();
    assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (8, 6));
    assert_eq!(l.soup.polygon(5), &[1, 2, 6, 5]);
    assert!(l.soup.attributes.corner_normals.is_none());
    assert_eq!(l.warnings.len(), 1, "{:?}", l.warnings);
    assert_eq!(l.warnings[0].location, Location::Line(16));
    assert!(
        l.warnings[0].message.starts_with("24 face corner(s)"),
        "{:?}",
        l.warnings
    );
    let (loc, _) = strict_error("vn_commented_out.obj");
    assert_eq!(loc, Location::Line(21));
}

#[test]
fn ply_header_line_without_comment() {
    let l = read(fixture("blender247_header.ply")).unwrap();
    assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (8, 6));
    assert_eq!(l.soup.polygon(1), &[4, 5, 6, 7]);
    assert_eq!(l.warnings.len(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::Ignored);
    assert_eq!(l.warnings[0].location, Location::Line(3));
    assert!(
        l.warnings[0].message.contains("`Created by Blender3D 247"),
        "{}",
        l.warnings[0].message
    );
    let (loc, reason) = strict_error("blender247_header.ply");
    assert_eq!(loc, Location::Line(3));
    assert!(reason.contains("unknown header line"), "{reason}");
}

/// The `t` lines of an OBJ text, parsed independently of the reader: white-space separated
/// tokens, the counts of the `a/b/c` header taken in order.
fn tag_lines(text: &str) -> SubdivisionTags {
    let mut tags = SubdivisionTags::default();
    for l in text.lines().filter_map(|l| l.strip_prefix("t ")) {
        let tok: Vec<&str> = l.split_whitespace().collect();
        let n: Vec<usize> = tok[1].split('/').map(|c| c.parse().unwrap()).collect();
        let (ints, rest) = tok[2..].split_at(n[0]);
        let (floats, strings) = rest.split_at(n[1]);
        assert_eq!(strings.len(), n[2], "{l}");
        let ints: Vec<i64> = ints.iter().map(|x| x.parse().unwrap()).collect();
        let floats: Vec<f64> = floats.iter().map(|x| x.parse().unwrap()).collect();
        tags.push(tok[0], &ints, &floats, strings);
    }
    tags
}

#[test]
fn subdivision_tags_are_data_that_round_trip() {
    let path = fixture("subdivision_tags.obj");
    let l = read(&path).unwrap();
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    let mut expected = SubdivisionTags::default();
    expected.push("crease", &[0, 1], &[2.5], &[]);
    expected.push("crease", &[2, 3, 5, 4], &[10.0], &[]);
    expected.push("corner", &[7], &[3.5], &[]);
    expected.push("interpolateboundary", &[1], &[], &[]);
    expected.push("facevaryinginterpolateboundary", &[1], &[], &[]);
    expected.push("creasemethod", &[], &[], &["chaikin"]);
    expected.push("hole", &[5], &[], &[]);
    expected.push("vertexedit", &[1, 4, 1, 0], &[0.0, 0.0, 1.0], &["add", "P"]);
    let tags = &l.soup.attributes.subdivision_tags;
    assert_eq!(tags, &expected);
    assert_eq!(
        tag_lines(&std::fs::read_to_string(&path).unwrap()),
        expected
    );
    assert_obj_round_trip(&l, "subdivision_tags");
    // Formats without a place for them say so, and do not write them.
    for f in [Format::Ply, Format::Off, Format::Stl] {
        let d = dropped_by(f, &l.soup);
        assert!(
            d.iter().any(|d| d == &format!("{f} cannot hold 8 subdivision tags (OBJ `t`); not written")),
            "{f}: {d:?}"
        );
        let back = read_bytes(&encode(&l.soup, f, None), f, &ReadOptions::default()).unwrap();
        assert!(back.soup.attributes.subdivision_tags.is_empty());
    }
    assert!(dropped_by(Format::Obj, &l.soup).is_empty());
}

/// Every OpenSubdiv regression shape loads, its tags are the file's `t` lines, and OBJ →
/// OBJ keeps the soup (tags included) exactly.
#[test]
fn every_opensubdiv_shape_loads_and_round_trips() {
    let Some(dir) = egregium_testkit::shared_data().map(|d| d.join("subdivision/opensubdiv"))
    else {
        eprintln!("skipped: ../shared/data not present");
        return;
    };
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "obj"))
        .collect();
    paths.sort();
    // The README names 87 + 31 + 4 shapes: a folder with fewer is not the data we mean.
    assert_eq!(paths.len(), 122, "{}", dir.display());
    let mut n_tags = 0;
    for p in &paths {
        let name = p.display();
        let l = read(p).unwrap_or_else(|e| panic!("{e}"));
        assert!(l.soup.n_faces() > 0, "{name}");
        let expected = tag_lines(&std::fs::read_to_string(p).unwrap());
        assert_eq!(l.soup.attributes.subdivision_tags, expected, "{name}");
        n_tags += expected.len();
        assert!(
            l.warnings.iter().all(|w| w.kind == WarningKind::Ignored),
            "{name}: {:?}",
            l.warnings
        );
        assert_obj_round_trip(&l, &name.to_string());
    }
    // 1 379 creases, 62 boundary rules, 41 corners and 25 other tags (`grep -c '^t '`).
    assert_eq!(n_tags, 1507);
}
