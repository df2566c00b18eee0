//! OFF: the bad-input corpus (`tests/data/bad/off`), the real `fertility.off` when
//! `../shared/meshes` is present, and round trips (fixed and property-based).

use crate::corpus;
use egregium_core::ScalarType;
use egregium_io::{
    Encoding, Error, Format, Loaded, Location, NonFinite, PolygonSoup, ReadOptions, WarningKind,
    WriteOptions, read, read_bytes, read_with, write_to,
};
use proptest::prelude::*;

fn bad(name: &str) -> std::path::PathBuf {
    corpus::bad(Format::Off, name)
}

/// Reads a corpus file that must fail; returns the location and reason.
fn fails(name: &str) -> (Location, String) {
    corpus::fails_with(Format::Off, name, &ReadOptions::default())
}

fn write(soup: &PolygonSoup) -> Vec<u8> {
    corpus::encode(soup, Format::Off, None)
}

fn reread(bytes: &[u8]) -> Loaded {
    read_bytes(bytes, Format::Off, &ReadOptions::default()).unwrap()
}

#[test]
fn corpus_errors_name_the_line() {
    for (file, loc, what) in [
        ("empty_file.off", Location::File, "empty file"),
        (
            "comments_and_blank_lines_only.off",
            Location::Line(4),
            "no OFF header",
        ),
        ("utf16_text.off", Location::Byte(0), "UTF-16"),
        (
            "index_u32_max.off",
            Location::Line(6),
            "vertex index 4294967295 out of range",
        ),
        (
            "index_negative.off",
            Location::Line(6),
            "negative vertex index `-1`",
        ),
        (
            "index_out_of_range.off",
            Location::Line(6),
            "vertex index 3 out of range",
        ),
        ("nan_coordinate.off", Location::Line(4), "non-finite"),
        ("inf_coordinate.off", Location::Line(5), "non-finite"),
        (
            "huge_declared_counts.off",
            Location::Line(4),
            "file ends after 2 of the 4000000000 declared vertices",
        ),
        (
            "counts_above_u32.off",
            Location::Line(1),
            "exceeds u32::MAX",
        ),
        (
            "truncated_vertices.off",
            Location::Line(4),
            "after 2 of the 4 declared vertices",
        ),
        (
            "truncated_faces.off",
            Location::Line(6),
            "after 1 of the 2 declared faces",
        ),
        (
            "face_fewer_indices_than_declared.off",
            Location::Line(6),
            "declares 4 corners but the line has only 3 indices",
        ),
        (
            "face_two_extra_values.off",
            Location::Line(6),
            "2 values after its 3 indices",
        ),
        (
            "vertex_too_many_values.off",
            Location::Line(4),
            "vertex line has 4 values, expected 3",
        ),
        ("color_above_255.off", Location::Line(4), "256 is above 255"),
        ("unsupported_4off.off", Location::Line(1), "4OFF"),
        (
            "unsupported_binary.off",
            Location::Line(1),
            "OFF BINARY is not supported",
        ),
        ("bad_keyword.off", Location::Line(1), "not an OFF keyword"),
        (
            "huge_corner_count.off",
            Location::Line(6),
            "declares 1000000000000 corners but the line has only 3",
        ),
    ] {
        let (l, reason) = fails(file);
        assert_eq!(l, loc, "{file}: {reason}");
        assert!(reason.contains(what), "{file}: {reason}");
    }
}

#[test]
fn non_finite_kept_on_request() {
    let opts = ReadOptions {
        non_finite: NonFinite::Keep,
        ..ReadOptions::default()
    };
    let l = read_with(bad("nan_coordinate.off"), &opts).unwrap();
    assert!(l.soup.positions[1][1].is_nan());
    let w = l
        .warnings
        .iter()
        .find(|w| w.kind == WarningKind::NonFinite)
        .unwrap();
    assert_eq!(w.location, Location::Line(4));
}

#[test]
fn degenerate_faces_are_kept_and_reported() {
    let l = read(bad("faces_with_0_1_2_corners.off")).unwrap();
    let polys: Vec<&[u32]> = l.soup.polygons().collect();
    assert_eq!(polys, vec![&[][..], &[0][..], &[0, 1][..], &[0, 1, 2][..]]);
    let w: Vec<_> = l
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::DegenerateFace)
        .collect();
    assert_eq!(w.len(), 1, "one summarising warning");
    assert_eq!(w[0].location, Location::Line(6));
    assert!(w[0].message.starts_with("3 faces"), "{}", w[0].message);
    // And they survive a round trip.
    assert_eq!(reread(&write(&l.soup)).soup, l.soup);
}

#[test]
fn bom_crlf_and_comments() {
    let l = read(bad("bom_crlf_comments.off")).unwrap();
    assert_eq!(l.soup.n_vertices(), 4);
    assert_eq!(l.soup.polygon(0), &[0, 1, 2, 3]);
    assert_eq!(l.soup.positions[3], [0.0, 1.0, 0.0]);
    assert_eq!(
        l.soup.attributes.comments,
        vec!["a square".to_string(), "counts next".to_string()]
    );
    assert!(
        l.warnings
            .iter()
            .any(|w| w.kind == WarningKind::ByteOrderMark)
    );
}

#[test]
fn variants_colours_and_counts_on_the_keyword_line() {
    let text = "CNOFF 3 2\n\
                0 0 0  0 0 1  255 0 0\n\
                1 0 0  0 0 1  0.5 0.25 0 0.5\n\
                0 1 0  0 0 1  0 0 255 128 # comment\n\
                3 0 1 2 0 255 0\n\
                3 2 1 0 7\n";
    let l = reread(text.as_bytes());
    let a = &l.soup.attributes;
    assert_eq!(a.vertex_normals.as_ref().unwrap()[2], [0.0, 0.0, 1.0]);
    let c = a.vertex_colors.as_ref().unwrap();
    assert_eq!(c[0], [1.0, 0.0, 0.0, 1.0]);
    assert_eq!(c[1], [0.5, 0.25, 0.0, 0.5]);
    assert_eq!(c[2], [0.0, 0.0, 1.0, 128.0 / 255.0]);
    // Mixed integer and float lines: the type is not an integer one.
    assert_eq!(a.scalar_types.color, None);
    let fc = a.face_colors.as_ref().unwrap();
    assert_eq!(fc[0], [0.0, 1.0, 0.0, 1.0]);
    assert_eq!(fc[1], [1.0; 4], "colour-map index: white");
    assert_eq!(a.scalar_types.face_color, Some(ScalarType::U8));
    let kinds: Vec<_> = l.warnings.iter().map(|w| w.kind).collect();
    assert!(kinds.contains(&WarningKind::Ignored), "{kinds:?}");
    assert!(kinds.contains(&WarningKind::Inconsistent), "{kinds:?}");
    // Integer face colours are written back as integers.
    let out = String::from_utf8(write(&l.soup)).unwrap();
    assert!(out.starts_with("CNOFF\n3 2 0\n"), "{out}");
    assert!(out.contains("\n3 0 1 2 0 255 0 255\n"), "{out}");
    assert_eq!(reread(out.as_bytes()).soup, l.soup);
}

#[test]
fn texture_coordinates_with_st() {
    let text = "STCOFF\n3 1 0\n0 0 0 1 1 1 0.5 0.25\n1 0 0 255 255 255 0 0.0 1e-3\n0 1 0 1 1 1 1 0 0\n3 0 1 2\n";
    let l = reread(text.as_bytes());
    let t = l.soup.attributes.vertex_texcoords.as_ref().unwrap();
    assert_eq!(t[1], [0.0, 1e-3]);
    assert_eq!(
        l.soup.attributes.vertex_colors.as_ref().unwrap()[1],
        [1.0, 1.0, 1.0, 0.0]
    );
    assert_eq!(reread(&write(&l.soup)).soup, l.soup);
}

#[test]
fn missing_keyword_reads_as_plain_off() {
    let l = reread(b"3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    assert_eq!(l.soup.n_faces(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::Inconsistent);
}

#[test]
fn binary_off_is_not_written() {
    let opts = WriteOptions {
        encoding: Some(Encoding::BinaryLittleEndian),
        ..WriteOptions::default()
    };
    let r = write_to(
        &mut Vec::new(),
        &egregium_testkit::octahedron(),
        Format::Off,
        &opts,
    );
    assert!(matches!(r, Err(Error::Unsupported { .. })), "{r:?}");
}

#[test]
fn fertility_reads_and_round_trips() {
    let Some(dir) = egregium_testkit::shared_meshes() else {
        eprintln!("skipped: ../shared/meshes not found");
        return;
    };
    let l = read(dir.join("fertility.off")).unwrap();
    assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (4494, 9000));
    assert!(l.soup.is_triangle_mesh());
    assert_eq!(reread(&write(&l.soup)).soup, l.soup);
    // OFF → STL → OFF keeps positions (they are f32 values) and faces: fertility's
    // vertices are all referenced, so welding renumbers them by first appearance.
    let mut stl = Vec::new();
    write_to(&mut stl, &l.soup, Format::Stl, &WriteOptions::default()).unwrap();
    let s = read_bytes(&stl, Format::Stl, &ReadOptions::default())
        .unwrap()
        .soup;
    assert_eq!(s.n_vertices(), 4494);
    for (f, p) in s.polygons().enumerate() {
        for (k, &v) in p.iter().enumerate() {
            let orig = l.soup.positions[l.soup.polygon(f)[k] as usize];
            assert_eq!(s.positions[v as usize], orig.map(|x| x as f32 as f64));
        }
    }
}

fn arb_soup() -> impl Strategy<Value = PolygonSoup> {
    (
        1usize..12, // an empty soup is not writable (write_to refuses it)
        any::<(bool, bool, bool, bool, bool)>(),
        0usize..4,
    )
        .prop_flat_map(
            |(nv, (normals, colors, texcoords, face_colors, int_colors), n_comments)| {
                let coord = prop_oneof![
                    any::<f64>().prop_filter("finite", |x| x.is_finite()),
                    -10.0f64..10.0,
                ];
                let channel = if int_colors {
                    (0u32..=255).prop_map(|k| k as f64 / 255.0).boxed()
                } else {
                    (0.0f64..=1.0).boxed()
                };
                let nfaces = if nv == 0 { 0..1usize } else { 0..10usize };
                (
                    proptest::collection::vec([coord.clone(), coord.clone(), coord.clone()], nv),
                    proptest::collection::vec(
                        proptest::collection::vec(0..nv.max(1) as u32, 0..7),
                        nfaces,
                    ),
                    proptest::collection::vec([coord.clone(), coord.clone(), coord.clone()], nv),
                    proptest::collection::vec(
                        [
                            channel.clone(),
                            channel.clone(),
                            channel.clone(),
                            channel.clone(),
                        ],
                        nv,
                    ),
                    proptest::collection::vec([coord.clone(), coord], nv),
                    proptest::collection::vec(
                        [channel.clone(), channel.clone(), channel.clone(), channel],
                        0..10,
                    ),
                    proptest::collection::vec("[ -~]{0,20}", n_comments),
                )
                    .prop_map(move |(p, f, n, c, t, fc, comments)| {
                        let mut soup = PolygonSoup::from_polygons(p, &f);
                        let a = &mut soup.attributes;
                        a.vertex_normals = normals.then_some(n);
                        a.vertex_colors = colors.then_some(c);
                        a.vertex_texcoords = texcoords.then_some(t);
                        // OFF has face colours only on faces: none to write without faces.
                        if face_colors && soup.n_faces() > 0 {
                            let mut fc = fc;
                            fc.resize(soup.n_faces(), [1.0; 4]);
                            soup.attributes.face_colors = Some(fc);
                        }
                        let a = &mut soup.attributes;
                        // The reader reports integer colours as U8 when there is one to see.
                        if int_colors {
                            a.scalar_types.color = (colors && nv > 0).then_some(ScalarType::U8);
                            a.scalar_types.face_color =
                                a.face_colors.as_ref().map(|_| ScalarType::U8);
                        }
                        // Trailing white space of a comment is not kept by the format.
                        a.comments = comments
                            .into_iter()
                            .map(|c| c.trim_end().to_string())
                            .collect();
                        soup
                    })
            },
        )
}

proptest! {
    #[test]
    fn off_round_trip_is_exact(soup in arb_soup()) {
        let back = reread(&write(&soup)).soup;
        prop_assert_eq!(back, soup);
    }
}

/// A valid COFF file with face colours, to mutate.
const SEED: &str = "# seed\nCOFF\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n\
                    1 1 0 0 0 255 255\n0 1 0 1 1 1 1\n3 0 1 2 0.5 0.5 0.5\n4 0 1 2 3\n";

proptest! {
    /// Any bytes, and any single-byte edit of a valid file, give a valid soup or an error;
    /// a soup that is read is written and read back identically.
    #[test]
    fn arbitrary_and_mutated_bytes_never_panic(
        junk in proptest::collection::vec(any::<u8>(), 0..200),
        at in 0usize..SEED.len(),
        byte in any::<u8>(),
    ) {
        let mut mutated = SEED.as_bytes().to_vec();
        mutated[at] = byte;
        for bytes in [junk, mutated] {
            let opts = ReadOptions { non_finite: NonFinite::Keep, ..ReadOptions::default() };
            if let Ok(l) = read_bytes(&bytes, Format::Off, &opts) {
                prop_assert!(l.soup.validate().is_ok());
                let back = read_bytes(&write(&l.soup), Format::Off, &opts).unwrap();
                // NaN != NaN: compare the text instead of the soups.
                prop_assert_eq!(write(&back.soup), write(&l.soup));
            }
        }
    }
}
