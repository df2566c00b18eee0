//! PLY: the bad-input corpus (`tests/data/bad/ply`, rows 11–17 and 25 of perf-reliability.md
//! §2.2 plus empty file, BOM, UTF-16, `u32::MAX`, faces of 0–2 corners, header errors),
//! round trips of the repository's and `../shared/meshes`' PLY files in every encoding, and
//! a property test of read → write → read over random soups with random extra properties.

use crate::corpus::{self, keep};
use egregium_core::{Element, Property, PropertyData, ScalarType};
use egregium_io::{
    Encoding, Format, Loaded, Location, PolygonSoup, ReadOptions, WarningKind, WriteOptions, read,
    read_bytes, read_with, write_to,
};
use proptest::prelude::*;

fn bad(name: &str) -> std::path::PathBuf {
    corpus::bad(Format::Ply, name)
}

/// Reads a corpus file that must fail; returns the location and reason.
fn fails_with(name: &str, opts: &ReadOptions) -> (Location, String) {
    corpus::fails_with(Format::Ply, name, opts)
}

fn fails(name: &str) -> (Location, String) {
    fails_with(name, &ReadOptions::default())
}

fn loads(name: &str) -> Loaded {
    read(bad(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Byte offset of the first body byte of a corpus file.
fn body_start(name: &str) -> u64 {
    let bytes = std::fs::read(bad(name)).unwrap();
    let at = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .or_else(|| {
            bytes
                .windows(12)
                .position(|w| w == b"end_header\r\n")
                .map(|i| i + 1)
        })
        .expect("has end_header");
    at as u64 + 11
}

fn encode(soup: &PolygonSoup, encoding: Encoding) -> Vec<u8> {
    let mut out = Vec::new();
    let opts = WriteOptions {
        encoding: Some(encoding),
        ..WriteOptions::default()
    };
    write_to(&mut out, soup, Format::Ply, &opts).expect("writes");
    out
}

const ENCODINGS: [Encoding; 3] = [
    Encoding::Ascii,
    Encoding::BinaryLittleEndian,
    Encoding::BinaryBigEndian,
];

/// read → write → read is the identity in every encoding, and a second write is the same
/// bytes.
fn assert_round_trips(soup: &PolygonSoup, what: &str) {
    for e in ENCODINGS {
        let bytes = encode(soup, e);
        let back = read_bytes(&bytes, Format::Ply, &keep())
            .unwrap_or_else(|err| panic!("{what} {e:?}: written PLY does not read back: {err}"));
        assert!(
            back.soup == *soup,
            "{what} {e:?}: round trip changed the soup"
        );
        assert_eq!(back.encoding, e);
        assert!(
            encode(&back.soup, e) == bytes,
            "{what} {e:?}: second write differs"
        );
    }
}

#[test]
fn empty_file() {
    let (loc, reason) = fails("empty.ply");
    assert_eq!(loc, Location::File);
    assert!(reason.contains("empty"), "{reason}");
}

#[test]
fn byte_order_mark_is_skipped() {
    let l = loads("bom_utf8.ply");
    assert_eq!(l.warnings[0].kind, WarningKind::ByteOrderMark);
    assert_eq!(l.soup.n_vertices(), 3);
    assert_eq!(l.soup.indices, [0, 1, 2]);
}

#[test]
fn utf16_is_refused() {
    let (loc, reason) = fails("utf16.ply");
    assert_eq!(loc, Location::Byte(0));
    assert!(reason.contains("UTF-16"), "{reason}");
}

#[test]
fn row11_truncated_body() {
    let (loc, reason) = fails("row11_truncated_body.ply");
    // The second face starts after 3 × 12 bytes of vertices and a 13-byte triangle.
    assert_eq!(
        loc,
        Location::Byte(body_start("row11_truncated_body.ply") + 36 + 13)
    );
    assert!(
        reason.contains("row 1") && reason.contains("only 8 remain"),
        "{reason}"
    );
    let (loc, reason) = fails("row11_truncated_ascii.ply");
    assert_eq!(loc, Location::Line(12));
    assert!(
        reason.contains("end of file") && reason.contains("row 4"),
        "{reason}"
    );
}

#[test]
fn row12_billions_declared_fail_before_any_allocation() {
    let (loc, reason) = fails("row12_billions_declared.ply");
    assert_eq!(
        loc,
        Location::Byte(body_start("row12_billions_declared.ply"))
    );
    assert!(reason.contains("3000000000 rows"), "{reason}");
    let (loc, reason) = fails("row12_billions_declared_ascii.ply");
    // Line 11 is where the face rows would start.
    assert_eq!(loc, Location::Line(11));
    assert!(reason.contains("4000000000 rows"), "{reason}");
}

#[test]
fn row13_list_counts_of_uint_and_ushort_are_capped() {
    let start = body_start("row13_list_count_uint.ply");
    let (loc, reason) = fails("row13_list_count_uint.ply");
    assert_eq!(loc, Location::Byte(start + 36));
    assert!(reason.contains("list length 4294967295"), "{reason}");
    let (loc, reason) = fails("row13_list_count_ushort.ply");
    assert_eq!(
        loc,
        Location::Byte(body_start("row13_list_count_ushort.ply") + 36)
    );
    assert!(reason.contains("list length 65535"), "{reason}");
}

#[test]
fn row14_huge_list_is_capped_by_the_remaining_bytes() {
    let (loc, reason) = fails("row14_huge_list.ply");
    assert_eq!(loc, Location::Byte(body_start("row14_huge_list.ply") + 12));
    assert!(
        reason.contains("`weights`") && reason.contains("only 8 remain"),
        "{reason}"
    );
}

#[test]
fn row15_crlf_header_before_binary_body() {
    let l = loads("row15_crlf_binary.ply");
    assert_eq!(l.soup.positions[0], [10.0, 13.0, 1.5]);
    assert_eq!(l.soup.indices, [0, 1, 2]);
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
}

#[test]
fn row16_element_declared_twice() {
    let (loc, reason) = fails("row16_element_twice.ply");
    assert_eq!(loc, Location::Line(7));
    assert!(reason.contains("declared twice"), "{reason}");
}

#[test]
fn row17_ascii_row_with_more_values_than_properties() {
    let (loc, reason) = fails("row17_ascii_extra_values.ply");
    assert_eq!(loc, Location::Line(9));
    assert!(reason.contains("more values than properties"), "{reason}");
}

#[test]
fn row25_non_finite_positions() {
    let (loc, reason) = fails("row25_nan_inf.ply");
    assert_eq!(loc, Location::Line(11));
    assert!(reason.contains("vertex 1"), "{reason}");
    let l = read_with(bad("row25_nan_inf.ply"), &keep()).unwrap();
    assert!(l.soup.positions[1][0].is_nan() && l.soup.positions[2][1] == f64::NEG_INFINITY);
    assert_eq!(l.warnings.len(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::NonFinite);
    assert_eq!(l.warnings[0].location, Location::Line(11));

    let start = body_start("row25_nan_inf_binary.ply");
    let (loc, reason) = fails("row25_nan_inf_binary.ply");
    assert_eq!(loc, Location::Byte(start + 12));
    assert!(reason.contains("vertex 1"), "{reason}");
    let l = read_with(bad("row25_nan_inf_binary.ply"), &keep()).unwrap();
    assert!(l.soup.positions[2][2].is_nan());
    assert!(l.warnings[0].message.starts_with("2 vertices"));
}

#[test]
fn index_u32_max_negative_and_out_of_range() {
    let start = body_start("index_u32_max.ply");
    let (loc, reason) = fails("index_u32_max.ply");
    assert_eq!(loc, Location::Byte(start + 36 + 13 + 1 + 4));
    assert!(
        reason.contains("face 1, corner 1") && reason.contains("vertex 4294967295"),
        "{reason}"
    );
    let (loc, reason) = fails("index_negative.ply");
    assert_eq!(loc, Location::Line(14));
    assert!(
        reason.contains("face 1, corner 1") && reason.contains("negative"),
        "{reason}"
    );
    let (loc, reason) = fails("index_out_of_range.ply");
    assert_eq!(loc, Location::Line(13));
    assert!(
        reason.contains("face 0, corner 3 refers to vertex 3"),
        "{reason}"
    );
}

#[test]
fn faces_with_0_to_2_corners_are_kept_with_one_warning() {
    let l = loads("faces_0_to_2_corners.ply");
    assert_eq!(l.soup.offsets, [0, 0, 1, 3, 6]);
    assert_eq!(l.warnings.len(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::DegenerateFace);
    assert_eq!(l.warnings[0].location, Location::Line(13));
    assert!(l.warnings[0].message.starts_with("3 faces"));
}

#[test]
fn non_integer_value_for_an_integer_property() {
    let (loc, reason) = fails("non_integer_value.ply");
    assert_eq!(loc, Location::Line(10));
    assert!(
        reason.contains("`quality`") && reason.contains("not an integer"),
        "{reason}"
    );
}

#[test]
fn header_errors_name_the_line() {
    for (name, line, what) in [
        ("missing_end_header.ply", 6, "end_header"),
        ("unknown_format.ply", 2, "unknown PLY format"),
        ("bad_version.ply", 2, "version"),
        ("missing_vertex_element.ply", 5, "no `vertex` element"),
        ("not_ply.ply", 1, "not a PLY file"),
    ] {
        let (loc, reason) = fails(name);
        assert_eq!(loc, Location::Line(line), "{name}: {reason}");
        assert!(reason.contains(what), "{name}: {reason}");
    }
}

#[test]
fn trailing_bytes_are_reported() {
    let l = loads("trailing_bytes.ply");
    assert_eq!(l.soup.n_vertices(), 3);
    assert_eq!(l.warnings.len(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::Inconsistent);
    assert_eq!(
        l.warnings[0].location,
        Location::Byte(body_start("trailing_bytes.ply") + 36)
    );
}

#[test]
fn repository_ply_files_round_trip() {
    let path = egregium_testkit::data("patch_holes.ply");
    let l = read(&path).unwrap();
    assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (45, 56));
    assert_eq!(l.soup.attributes.extra_vertex[0].name, "quality");
    assert_round_trips(&l.soup, "patch_holes.ply");
}

#[test]
fn shared_meshes_round_trip() {
    let Some(dir) = egregium_testkit::shared_meshes() else {
        return;
    };
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap().flatten() {
        let path = e.path();
        if path.extension().and_then(|e| e.to_str()) != Some("ply") {
            continue;
        }
        let l = read(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            l.warnings.is_empty(),
            "{}: {:?}",
            path.display(),
            l.warnings
        );
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        match name.as_str() {
            "bunny_ascii.ply" => {
                assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (35947, 69451));
                let extras: Vec<_> = l
                    .soup
                    .attributes
                    .extra_vertex
                    .iter()
                    .map(|p| &p.name)
                    .collect();
                assert_eq!(extras, ["confidence", "intensity"]);
            }
            "horse_binary.ply" => {
                assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (48485, 96966));
                assert_eq!(
                    l.soup.attributes.vertex_normals.as_ref().map(Vec::len),
                    Some(48485)
                );
            }
            "igea.ply" => assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (134345, 268686)),
            "igea_loop1.ply" => {
                assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (537374, 1074744));
            }
            _ => {}
        }
        assert_eq!(
            l.soup.attributes.scalar_types.position,
            Some(ScalarType::F32),
            "{name}"
        );
        assert_round_trips(&l.soup, &name);
        n += 1;
    }
    assert!(n >= 4, "only {n} PLY files in {}", dir.display());
}

/// A scalar type and values that it holds exactly.
fn typed_values(n: usize) -> impl Strategy<Value = (ScalarType, Vec<f64>)> {
    prop_oneof![
        Just(ScalarType::I8),
        Just(ScalarType::U8),
        Just(ScalarType::I16),
        Just(ScalarType::U16),
        Just(ScalarType::I32),
        Just(ScalarType::U32),
        Just(ScalarType::F32),
        Just(ScalarType::F64),
    ]
    .prop_flat_map(move |ty| {
        let v = match ty {
            ScalarType::I8 => (-128i64..128).prop_map(|v| v as f64).boxed(),
            ScalarType::U8 => (0i64..256).prop_map(|v| v as f64).boxed(),
            ScalarType::I16 => (-32768i64..32768).prop_map(|v| v as f64).boxed(),
            ScalarType::U16 => (0i64..65536).prop_map(|v| v as f64).boxed(),
            ScalarType::I32 => any::<i32>().prop_map(f64::from).boxed(),
            ScalarType::U32 => any::<u32>().prop_map(f64::from).boxed(),
            ScalarType::F32 => any::<f32>()
                .prop_filter("finite", |x| x.is_finite())
                .prop_map(f64::from)
                .boxed(),
            ScalarType::F64 => any::<f64>()
                .prop_filter("finite", |x| x.is_finite())
                .boxed(),
        };
        (Just(ty), proptest::collection::vec(v, n))
    })
}

fn int_type() -> impl Strategy<Value = ScalarType> {
    prop_oneof![
        Just(ScalarType::U8),
        Just(ScalarType::I16),
        Just(ScalarType::U32),
        Just(ScalarType::I32)
    ]
}

/// A property of `n` entries named `name`: scalar, or a list of 0–3 items.
fn property(name: String, n: usize) -> impl Strategy<Value = Property> {
    (
        typed_values(3 * n),
        proptest::collection::vec(0u32..4, n),
        any::<bool>(),
        int_type(),
    )
        .prop_map(move |((ty, values), lens, list, count_ty)| {
            let data = if list {
                let mut offsets = vec![0u32];
                for l in &lens {
                    offsets.push(offsets.last().unwrap() + l);
                }
                let total = *offsets.last().unwrap() as usize;
                PropertyData::List {
                    count_ty,
                    item_ty: ty,
                    offsets,
                    values: values[..total].to_vec(),
                }
            } else {
                PropertyData::Scalar {
                    ty,
                    values: values[..n].to_vec(),
                }
            };
            Property {
                name: name.clone(),
                data,
            }
        })
}

fn soup_strategy() -> impl Strategy<Value = PolygonSoup> {
    (1usize..12, 0usize..10).prop_flat_map(|(nv, nf)| {
        let coord = any::<f64>().prop_filter("finite", |x| x.is_finite());
        (
            proptest::collection::vec([coord.clone(), coord.clone(), coord], nv),
            proptest::collection::vec(proptest::collection::vec(0..nv as u32, 0..7), nf),
            proptest::option::of(proptest::collection::vec(
                [-1.0f64..1.0, -1.0..1.0, -1.0..1.0],
                nv,
            )),
            proptest::option::of(proptest::collection::vec(
                [0u8..=255, 0..=255, 0..=255, 0..=255],
                nv,
            )),
            proptest::option::of(proptest::collection::vec([0.0f64..1.0, 0.0..1.0], nv)),
            proptest::option::of(proptest::collection::vec(
                [0u8..=255, 0..=255, 0..=255, 0..=255],
                nf,
            )),
            proptest::collection::vec(property(String::new(), nv), 0..3),
            proptest::collection::vec(property(String::new(), nf), 0..3),
            proptest::collection::vec(
                (0usize..4).prop_flat_map(|n| {
                    (
                        Just(n),
                        proptest::collection::vec(property(String::new(), n), 0..3),
                    )
                }),
                0..3,
            ),
        )
            .prop_map(
                |(positions, polys, normals, colors, tex, fcolors, ev, ef, ee)| {
                    let mut s = PolygonSoup::from_polygons(positions, &polys);
                    let a = &mut s.attributes;
                    a.vertex_normals = normals;
                    let rgba = |c: [u8; 4]| c.map(|x| f64::from(x) / 255.0);
                    a.vertex_colors = colors.map(|c| c.into_iter().map(rgba).collect());
                    a.vertex_texcoords = tex;
                    a.face_colors = fcolors.map(|c| c.into_iter().map(rgba).collect());
                    let named = |props: Vec<Property>, stem: &str| -> Vec<Property> {
                        props
                            .into_iter()
                            .enumerate()
                            .map(|(i, p)| Property {
                                name: format!("{stem}{i}"),
                                ..p
                            })
                            .collect()
                    };
                    a.extra_vertex = named(ev, "vq");
                    a.extra_face = named(ef, "fq");
                    a.extra_elements = ee
                        .into_iter()
                        .enumerate()
                        .map(|(i, (count, props))| Element {
                            name: format!("extra{i}"),
                            count,
                            properties: named(props, "p"),
                        })
                        .collect();
                    a.comments = vec!["random soup".into()];
                    s
                },
            )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Writing a random soup and reading it back keeps every value exactly, in every
    /// encoding; and read → write → read is the identity, across encodings too.
    #[test]
    fn random_soups_round_trip(soup in soup_strategy()) {
        for e1 in ENCODINGS {
            let a = read_bytes(&encode(&soup, e1), Format::Ply, &keep()).unwrap().soup;
            prop_assert_eq!(&a.positions, &soup.positions);
            prop_assert_eq!(&a.indices, &soup.indices);
            prop_assert_eq!(&a.offsets, &soup.offsets);
            let (x, y) = (&a.attributes, &soup.attributes);
            prop_assert_eq!(&x.vertex_normals, &y.vertex_normals);
            prop_assert_eq!(&x.vertex_colors, &y.vertex_colors);
            prop_assert_eq!(&x.vertex_texcoords, &y.vertex_texcoords);
            prop_assert_eq!(&x.face_colors, &y.face_colors);
            prop_assert_eq!(&x.extra_vertex, &y.extra_vertex);
            prop_assert_eq!(&x.extra_face, &y.extra_face);
            prop_assert_eq!(&x.extra_elements, &y.extra_elements);
            prop_assert_eq!(&x.comments, &y.comments);
            for e2 in ENCODINGS {
                let b = read_bytes(&encode(&a, e2), Format::Ply, &keep()).unwrap().soup;
                prop_assert_eq!(&b, &a);
            }
        }
    }
}

#[test]
fn fuzz_found_extra_element_with_billions_of_rows() {
    // Found by `cargo fuzz run read_ply`: extra-property columns were reserved from the
    // declared count (8e9) before the count was checked against the file size. Now nothing
    // is reserved before the body is read, and the short vertex row is reported.
    let (loc, reason) = fails("fuzz_billions_in_extra_element.ply");
    assert_eq!(loc, Location::Line(11), "{reason}");
    assert!(
        reason.contains("row 0, property `z`: missing value"),
        "{reason}"
    );
}
