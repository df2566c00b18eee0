//! Unit tests of the PLY reader and writer.

use egregium_core::{Element, Property, PropertyData, ScalarType};

use super::header::type_name;
use super::{read, write};
use crate::{
    Encoding, Location, NonFinite, ParseError, PolygonSoup, ReadOptions, WarningKind, WriteOptions,
};

const ENCODINGS: [Encoding; 3] = [
    Encoding::Ascii,
    Encoding::BinaryLittleEndian,
    Encoding::BinaryBigEndian,
];

fn rd(bytes: &[u8]) -> Result<crate::Loaded, ParseError> {
    read(bytes, &ReadOptions::default())
}

fn wr(soup: &PolygonSoup, encoding: Encoding) -> Vec<u8> {
    let mut out = Vec::new();
    write(
        &mut out,
        soup,
        &WriteOptions {
            encoding: Some(encoding),
            ..WriteOptions::default()
        },
    )
    .expect("writes");
    out
}

fn format_line(e: Encoding) -> &'static str {
    match e {
        Encoding::Ascii => "ascii",
        Encoding::BinaryLittleEndian => "binary_little_endian",
        Encoding::BinaryBigEndian => "binary_big_endian",
    }
}

/// Binary encoder of test bodies: values given with their type.
fn enc(e: Encoding, vals: &[(ScalarType, f64)]) -> Vec<u8> {
    let be = e == Encoding::BinaryBigEndian;
    let mut out = Vec::new();
    macro_rules! p {
        ($v:expr) => {
            if be {
                out.extend_from_slice(&$v.to_be_bytes())
            } else {
                out.extend_from_slice(&$v.to_le_bytes())
            }
        };
    }
    for &(t, v) in vals {
        match t {
            ScalarType::I8 => p!(v as i8),
            ScalarType::U8 => p!(v as u8),
            ScalarType::I16 => p!(v as i16),
            ScalarType::U16 => p!(v as u16),
            ScalarType::I32 => p!(v as i32),
            ScalarType::U32 => p!(v as u32),
            ScalarType::F32 => p!(v as f32),
            ScalarType::F64 => p!(v),
        }
    }
    out
}

/// Asserts read → write → read is the identity in every encoding and across encodings.
fn assert_round_trips(soup: &PolygonSoup) {
    for e1 in ENCODINGS {
        let a = rd(&wr(soup, e1)).expect("reads back").soup;
        for e2 in ENCODINGS {
            let b = rd(&wr(&a, e2)).expect("reads back").soup;
            assert_eq!(a, b, "{e1:?} → {e2:?}");
        }
    }
}

const ALL_TYPES: [(&str, &str, ScalarType); 8] = [
    ("char", "int8", ScalarType::I8),
    ("uchar", "uint8", ScalarType::U8),
    ("short", "int16", ScalarType::I16),
    ("ushort", "uint16", ScalarType::U16),
    ("int", "int32", ScalarType::I32),
    ("uint", "uint32", ScalarType::U32),
    ("float", "float32", ScalarType::F32),
    ("double", "float64", ScalarType::F64),
];

/// A value that exercises the type: negative where signed, near the top where unsigned.
fn sample(t: ScalarType) -> f64 {
    match t {
        ScalarType::I8 => -100.0,
        ScalarType::U8 => 250.0,
        ScalarType::I16 => -30000.0,
        ScalarType::U16 => 65000.0,
        ScalarType::I32 => -2_000_000_000.0,
        ScalarType::U32 => 4_000_000_000.0,
        ScalarType::F32 => f64::from(0.1f32),
        ScalarType::F64 => 0.1,
    }
}

#[test]
fn every_type_in_both_spellings_and_every_encoding() {
    for (classic, sized, ty) in ALL_TYPES {
        for spelling in [classic, sized] {
            for e in ENCODINGS {
                let v = sample(ty);
                let head = format!(
                    "ply\nformat {} 1.0\nelement vertex 2\nproperty {spelling} x\nproperty {spelling} y\nproperty {spelling} z\nproperty {spelling} q\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n",
                    format_line(e)
                );
                let mut bytes = head.into_bytes();
                if e == Encoding::Ascii {
                    let mut s = String::new();
                    for _ in 0..2 {
                        let mut t = Vec::new();
                        crate::text::push_f64(&mut t, v);
                        let t = String::from_utf8(t).unwrap();
                        s += &format!("1 0 {t} {t}\n");
                    }
                    bytes.extend_from_slice(s.as_bytes());
                } else {
                    for _ in 0..2 {
                        bytes.extend(enc(e, &[(ty, 1.0), (ty, 0.0), (ty, v), (ty, v)]));
                    }
                }
                let l = rd(&bytes).unwrap_or_else(|err| panic!("{spelling} {e:?}: {err:?}"));
                assert_eq!(l.encoding, e);
                assert_eq!(l.soup.positions, vec![[1.0, 0.0, v]; 2], "{spelling} {e:?}");
                let a = &l.soup.attributes;
                assert_eq!(a.scalar_types.position, Some(ty));
                assert_eq!(
                    a.extra_vertex,
                    vec![Property {
                        name: "q".into(),
                        data: PropertyData::Scalar {
                            ty,
                            values: vec![v; 2]
                        }
                    }]
                );
                assert!(l.warnings.is_empty(), "{:?}", l.warnings);
                assert_round_trips(&l.soup);
                // The writer spells types the classic way and keeps them.
                let out = String::from_utf8_lossy(&wr(&l.soup, Encoding::Ascii)).into_owned();
                assert!(out.contains(&format!("property {} q\n", type_name(ty))));
            }
        }
    }
}

#[test]
fn list_counts_of_every_integer_type() {
    for (name, _, ct) in ALL_TYPES.into_iter().filter(|t| t.2.is_integer()) {
        for (iname, _, it) in ALL_TYPES.into_iter().filter(|t| t.2.is_integer()) {
            for e in ENCODINGS {
                let head = format!(
                    "ply\nformat {} 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list {name} {iname} vertex_index\nend_header\n",
                    format_line(e)
                );
                let mut bytes = head.into_bytes();
                if e == Encoding::Ascii {
                    bytes.extend_from_slice(b"0 0 0\n1 0 0\n0 1 0\n0 0 1\n4 0 1 2 3\n3 3 2 1\n");
                } else {
                    bytes.extend(enc(e, &[(ScalarType::F32, 0.0); 3]));
                    bytes.extend(enc(
                        e,
                        &[
                            (ScalarType::F32, 1.0),
                            (ScalarType::F32, 0.0),
                            (ScalarType::F32, 0.0),
                        ],
                    ));
                    bytes.extend(enc(
                        e,
                        &[
                            (ScalarType::F32, 0.0),
                            (ScalarType::F32, 1.0),
                            (ScalarType::F32, 0.0),
                        ],
                    ));
                    bytes.extend(enc(
                        e,
                        &[
                            (ScalarType::F32, 0.0),
                            (ScalarType::F32, 0.0),
                            (ScalarType::F32, 1.0),
                        ],
                    ));
                    bytes.extend(enc(
                        e,
                        &[(ct, 4.0), (it, 0.0), (it, 1.0), (it, 2.0), (it, 3.0)],
                    ));
                    bytes.extend(enc(e, &[(ct, 3.0), (it, 3.0), (it, 2.0), (it, 1.0)]));
                }
                let l = rd(&bytes).unwrap_or_else(|err| panic!("{name} {iname} {e:?}: {err:?}"));
                let s = &l.soup;
                assert_eq!(s.indices, vec![0, 1, 2, 3, 3, 2, 1]);
                assert_eq!(s.offsets, vec![0, 4, 7]);
                assert_eq!(s.attributes.scalar_types.face_list, Some((ct, it)));
                assert_eq!(s.attributes.layout.face_properties, vec!["vertex_index"]);
                assert_round_trips(s);
                let out = String::from_utf8_lossy(&wr(s, Encoding::Ascii)).into_owned();
                assert!(out.contains(&format!(
                    "property list {} {} vertex_index\n",
                    type_name(ct),
                    type_name(it)
                )));
            }
        }
    }
}

const RICH: &str = "ply\r
format ascii 1.0\r
comment made by hand\r
obj_info  two blanks kept\r
element vertex 3\r
property float confidence\r
property double z\r
property double y\r
property double x\r
property uchar red\r
property uchar green\r
property uchar blue\r
property float nx\r
property float ny\r
property float nz\r
property float s\r
property float t\r
property list uchar short neighbours\r
element edge 2\r
property int vertex1\r
property int vertex2\r
property list ushort float weights\r
element face 2\r
property int flags\r
property list uchar uint vertex_indices\r
property float red\r
property float green\r
property float blue\r
property float alpha\r
element material 1\r
end_header\r
0.5 3 2 1 255 0 51 0 0 1 0.25 0.75 2 1 2\r
0.25 0 0 0 0 0 0 0 1 0 0 0 0\r
\r
1 1 1 1 0 0 0 1 0 0 0 0 1 0\r
0 1 2 1.5 -2.5\r
1 2 0\r
7 3 0 1 2 0.5 0.25 1 0.125\r
-1 2 2 1 0 0 0 0\r
";

#[test]
fn known_and_extra_properties_and_elements_are_kept_in_order() {
    let l = rd(RICH.as_bytes()).expect("reads");
    let s = &l.soup;
    assert_eq!(s.positions, vec![[1.0, 2.0, 3.0], [0.0; 3], [1.0; 3]]);
    let a = &s.attributes;
    assert_eq!(a.comments, vec!["made by hand"]);
    assert_eq!(a.obj_info, vec![" two blanks kept"]);
    assert_eq!(
        a.vertex_colors.as_ref().unwrap()[0],
        [1.0, 0.0, 51.0 / 255.0, 1.0]
    );
    assert_eq!(a.vertex_normals.as_ref().unwrap()[1], [0.0, 1.0, 0.0]);
    assert_eq!(a.vertex_texcoords.as_ref().unwrap()[0], [0.25, 0.75]);
    assert_eq!(a.scalar_types.position, Some(ScalarType::F64));
    assert_eq!(a.scalar_types.color, Some(ScalarType::U8));
    assert_eq!(a.scalar_types.face_color, Some(ScalarType::F32));
    assert_eq!(a.face_colors.as_ref().unwrap()[0], [0.5, 0.25, 1.0, 0.125]);
    assert_eq!(
        s.polygons().collect::<Vec<_>>(),
        vec![&[0, 1, 2][..], &[2, 1]]
    );
    assert_eq!(
        a.layout.elements,
        vec!["vertex", "edge", "face", "material"]
    );
    assert_eq!(
        a.layout.vertex_properties[..4],
        ["confidence", "z", "y", "x"]
    );
    let names: Vec<_> = a.extra_vertex.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["confidence", "neighbours"]);
    assert_eq!(
        a.extra_vertex[1].data,
        PropertyData::List {
            count_ty: ScalarType::U8,
            item_ty: ScalarType::I16,
            offsets: vec![0, 2, 2, 3],
            values: vec![1.0, 2.0, 0.0]
        }
    );
    assert_eq!(
        a.extra_face[0].data,
        PropertyData::Scalar {
            ty: ScalarType::I32,
            values: vec![7.0, -1.0]
        }
    );
    assert_eq!(
        a.extra_elements[0],
        Element {
            name: "edge".into(),
            count: 2,
            properties: vec![
                Property {
                    name: "vertex1".into(),
                    data: PropertyData::Scalar {
                        ty: ScalarType::I32,
                        values: vec![0.0, 1.0]
                    }
                },
                Property {
                    name: "vertex2".into(),
                    data: PropertyData::Scalar {
                        ty: ScalarType::I32,
                        values: vec![1.0, 2.0]
                    }
                },
                Property {
                    name: "weights".into(),
                    data: PropertyData::List {
                        count_ty: ScalarType::U16,
                        item_ty: ScalarType::F32,
                        offsets: vec![0, 2, 2],
                        values: vec![1.5, -2.5]
                    }
                },
            ]
        }
    );
    assert_eq!(a.extra_elements[1].count, 1);
    assert_eq!(
        l.warnings.iter().map(|w| w.kind).collect::<Vec<_>>(),
        [WarningKind::DegenerateFace]
    );
    assert_round_trips(s);
    // The header written back follows the file's order.
    let out = String::from_utf8_lossy(&wr(s, Encoding::Ascii)).into_owned();
    let body_start = out.find("end_header").unwrap();
    let props: Vec<&str> = out[..body_start]
        .lines()
        .filter(|l| l.starts_with("property") || l.starts_with("element"))
        .collect();
    let expected: Vec<String> = RICH[..RICH.find("end_header").unwrap()]
        .lines()
        .map(|l| l.trim_end_matches('\r'))
        .filter(|l| l.starts_with("property") || l.starts_with("element"))
        .map(String::from)
        .collect();
    assert_eq!(props, expected);
}

#[test]
fn crlf_header_before_a_binary_body_starts_at_the_right_byte() {
    for e in [Encoding::BinaryLittleEndian, Encoding::BinaryBigEndian] {
        let mut bytes = format!(
            "ply\r\nformat {} 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n",
            format_line(e)
        )
        .into_bytes();
        let f = ScalarType::F32;
        bytes.extend(enc(e, &[(f, 10.0), (f, 13.0), (f, 1.5)]));
        bytes.extend(enc(e, &[(f, 0.0); 3]));
        bytes.extend(enc(e, &[(f, 1.0); 3]));
        bytes.extend(enc(
            e,
            &[
                (ScalarType::U8, 3.0),
                (ScalarType::I32, 0.0),
                (ScalarType::I32, 1.0),
                (ScalarType::I32, 2.0),
            ],
        ));
        let l = rd(&bytes).expect("reads");
        assert_eq!(l.soup.positions[0], [10.0, 13.0, 1.5]);
        assert_eq!(l.soup.indices, [0, 1, 2]);
        assert!(l.warnings.is_empty());
    }
}

#[test]
fn byte_order_mark_is_skipped_and_offsets_count_it() {
    let mut bytes = b"\xEF\xBB\xBFply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n".to_vec();
    let header = bytes.len() as u64;
    bytes.extend(enc(
        Encoding::BinaryLittleEndian,
        &[(ScalarType::F32, 1.0); 2],
    ));
    let e = rd(&bytes).unwrap_err();
    assert_eq!(e.location, Location::Byte(header), "{e:?}");
    bytes.extend(enc(Encoding::BinaryLittleEndian, &[(ScalarType::F32, 1.0)]));
    let l = rd(&bytes).expect("reads");
    assert_eq!(l.warnings[0].kind, WarningKind::ByteOrderMark);
    assert_eq!(l.soup.positions, [[1.0; 3]]);
    assert_eq!(l.soup.attributes.layout.elements, ["vertex"]);
    // Without polygons and without a face element, none is written back.
    assert_round_trips(&l.soup);
    assert!(!String::from_utf8_lossy(&wr(&l.soup, Encoding::Ascii)).contains("face"));
}

#[test]
fn ascii_float_values_round_like_binary_floats() {
    // 0.1 as float differs from 0.1 as double; ASCII float properties read as float.
    let l = rd(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty double z\nend_header\n0.1 16777217 0.1\n").expect("reads");
    assert_eq!(l.soup.positions[0], [f64::from(0.1f32), 16777216.0, 0.1]);
    assert_eq!(
        l.soup.attributes.scalar_types.position,
        Some(ScalarType::F64)
    );
    assert_round_trips(&l.soup);
}

fn err_of(text: &str) -> ParseError {
    rd(text.as_bytes()).expect_err("must fail")
}

#[test]
fn header_lines_that_are_no_keyword_are_skipped_unless_strict() {
    // Blender 2.47's exporter wrote its banner without `comment`.
    let text = "ply\nformat ascii 1.0\nCreated by Blender3D 247 - www.blender.org, source file: 'a.blend'\n\
                element vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
                element face 1\nproperty list uchar uint vertex_indices\nbogus\nend_header\n\
                0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let l = rd(text.as_bytes()).expect("reads");
    assert_eq!(l.soup.polygon(0), &[0, 1, 2]);
    assert!(l.soup.attributes.comments.is_empty());
    let w: Vec<_> = l.warnings.iter().map(|w| (w.kind, w.location)).collect();
    assert_eq!(
        w,
        [
            (WarningKind::Ignored, Location::Line(3)),
            (WarningKind::Ignored, Location::Line(10))
        ]
    );
    assert!(
        l.warnings[0].message.starts_with(
            "header line `Created by Blender3D 247 - www.blender.o…` is no PLY keyword"
        ),
        "{}",
        l.warnings[0].message
    );
    assert!(
        l.warnings[1].message.contains("`bogus`"),
        "{}",
        l.warnings[1].message
    );
    let strict = ReadOptions {
        strictness: crate::Strictness::Strict,
        ..ReadOptions::default()
    };
    let e = read(text.as_bytes(), &strict).expect_err("strict refuses");
    assert_eq!(e.location, Location::Line(3));
    assert!(
        e.reason
            .contains("unknown header line `Created by Blender3D"),
        "{e:?}"
    );
    // Malformed keyword lines stay errors in either mode.
    let e = err_of("ply\nformat ascii 1.0\nelement vertex\nend_header\n");
    assert_eq!(e.location, Location::Line(3));
    // Many such lines: 16 named, the rest counted in one warning at the first of them.
    let mut many = String::from("ply\nformat ascii 1.0\n");
    for i in 0..20 {
        many.push_str(&format!("junk {i}\n"));
    }
    many.push_str(
        "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
    );
    let l = rd(many.as_bytes()).expect("reads");
    assert_eq!(l.warnings.len(), 17);
    let last = l.warnings.last().unwrap();
    assert_eq!(last.location, Location::Line(19));
    assert!(
        last.message.starts_with("4 more header lines"),
        "{}",
        last.message
    );
}

#[test]
fn header_errors_name_the_line() {
    let cases: [(&str, u64, &str); 9] = [
        ("plx\nformat ascii 1.0\n", 1, "not a PLY"),
        ("ply\nformat ascii 2.0\nend_header\n", 2, "version"),
        (
            "ply\nformat utf8 1.0\nend_header\n",
            2,
            "unknown PLY format",
        ),
        (
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
            4,
            "end_header",
        ),
        (
            "ply\nformat ascii 1.0\nelement face 0\nend_header\n",
            4,
            "no `vertex`",
        ),
        (
            "ply\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
            6,
            "no `format`",
        ),
        (
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty half y\nend_header\n",
            5,
            "unknown type",
        ),
        (
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\nend_header\n",
            4,
            "not an integer",
        ),
        (
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n",
            5,
            "declared twice",
        ),
    ];
    for (text, line, what) in cases {
        let e = err_of(text);
        assert_eq!(e.location, Location::Line(line), "{text:?}: {e:?}");
        assert!(e.reason.contains(what), "{text:?}: {e:?}");
    }
    let e = err_of(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
    );
    assert!(e.reason.contains("no property `z`"), "{e:?}");
}

const TRI_HEAD: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";

#[test]
fn ascii_body_errors_name_the_line() {
    let cases: [(&str, u64, &str); 7] = [
        ("3 0 1 2 7\n", 13, "more values than properties"),
        ("3 0 1\n", 13, "fewer values"),
        ("3 0 1 3\n", 13, "corner 2 refers to vertex 3"),
        ("3 0 -1 2\n", 13, "negative vertex index"),
        ("3 0 1.0 2\n", 13, "not an integer"),
        ("-3 0 1 2\n", 13, "-3 is out of range for type `uchar`"),
        (
            "3 0 1 4294967295\n",
            13,
            "4294967295 is out of range for type `int`",
        ),
    ];
    for (face, line, what) in cases {
        let e = err_of(&format!("{TRI_HEAD}{face}"));
        assert_eq!(e.location, Location::Line(line), "{face:?}: {e:?}");
        assert!(e.reason.contains(what), "{face:?}: {e:?}");
        assert!(
            e.reason.contains("element `face` row 0") || e.reason.starts_with("face 0, corner"),
            "{e:?}"
        );
    }
    let e = err_of(&TRI_HEAD[..TRI_HEAD.len() - 6]);
    assert!(e.reason.contains("declares 3 rows"), "{e:?}");
    let e = err_of(&format!("{TRI_HEAD}256 0 1 2\n"));
    assert!(e.reason.contains("out of range for type `uchar`"), "{e:?}");
}

#[test]
fn trailing_data_is_reported() {
    let l = rd(format!("{TRI_HEAD}3 0 1 2\n\n  \n1 2 3\n").as_bytes()).expect("reads");
    assert_eq!(l.warnings.len(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::Inconsistent);
    assert_eq!(l.warnings[0].location, Location::Line(16));
    let l = rd(format!("{TRI_HEAD}3 0 1 2\n\n").as_bytes()).expect("reads");
    assert!(l.warnings.is_empty());
}

#[test]
fn non_finite_positions_follow_the_policy() {
    let text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nend_header\n0 0 0\nnan 0 0\n0 inf 0\n";
    let e = err_of(text);
    assert_eq!(e.location, Location::Line(9));
    assert!(e.reason.contains("vertex 1"), "{e:?}");
    let keep = ReadOptions {
        non_finite: NonFinite::Keep,
        ..ReadOptions::default()
    };
    let l = read(text.as_bytes(), &keep).expect("kept");
    assert!(l.soup.positions[1][0].is_nan());
    assert_eq!(l.soup.positions[2][1], f64::INFINITY);
    assert_eq!(l.warnings.len(), 1);
    assert_eq!(l.warnings[0].kind, WarningKind::NonFinite);
    assert!(l.warnings[0].message.starts_with("2 vertices"));
    // Binary: the byte offset of the row.
    let soup = l.soup;
    let bin = wr(&soup, Encoding::BinaryLittleEndian);
    let e = rd(&bin).unwrap_err();
    let header = bin.len() - 3 * 24;
    assert_eq!(e.location, Location::Byte((header + 24) as u64));
    let back = read(&bin, &keep).expect("kept").soup;
    assert!(back.positions[1][0].is_nan() && back.positions[2][1] == f64::INFINITY);
}

#[test]
fn binary_counts_are_checked_before_reserving() {
    for e in [Encoding::BinaryLittleEndian, Encoding::BinaryBigEndian] {
        let head = format!(
            "ply\nformat {} 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
            format_line(e)
        );
        let mut bytes = head.clone().into_bytes();
        bytes.extend([0u8; 40]);
        let err = rd(&bytes).unwrap_err();
        assert_eq!(err.location, Location::Byte(head.len() as u64));
        assert!(err.reason.contains("4000000000 rows"), "{err:?}");
    }
}

#[test]
fn binary_list_lengths_are_capped_by_the_remaining_bytes() {
    for (ct, n) in [
        (ScalarType::U32, 4e9),
        (ScalarType::U16, 65535.0),
        (ScalarType::I32, -5.0),
    ] {
        let mut bytes = format!(
            "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list {} int vertex_indices\nend_header\n",
            type_name(ct)
        )
        .into_bytes();
        bytes.extend(enc(
            Encoding::BinaryLittleEndian,
            &[(ScalarType::F32, 0.0); 3],
        ));
        let at = bytes.len() as u64;
        bytes.extend(enc(
            Encoding::BinaryLittleEndian,
            &[(ct, n), (ScalarType::I32, 0.0)],
        ));
        let err = rd(&bytes).unwrap_err();
        assert_eq!(err.location, Location::Byte(at), "{err:?}");
        let what = if n < 0.0 { "negative" } else { "only" };
        assert!(err.reason.contains(what), "{err:?}");
    }
}

#[test]
fn binary_face_errors_name_face_and_offset() {
    let soup = PolygonSoup::from_polygons(vec![[0.0; 3]; 3], &[vec![0, 1, 2], vec![2, 1, 0, 1]]);
    for e in [Encoding::BinaryLittleEndian, Encoding::BinaryBigEndian] {
        let good = wr(&soup, e);
        let faces_at = good.len() - (13 + 17);
        for (face, corner, value, what) in [
            (0usize, 1usize, 3i32, "vertex 3"),
            (1, 3, -1, "negative"),
            (1, 0, i32::MAX, "vertex 2147483647"),
        ] {
            let mut bad = good.clone();
            let at = faces_at + face * 13 + 1 + 4 * corner;
            let v = if e == Encoding::BinaryBigEndian {
                value.to_be_bytes()
            } else {
                value.to_le_bytes()
            };
            bad[at..at + 4].copy_from_slice(&v);
            let err = rd(&bad).unwrap_err();
            assert_eq!(err.location, Location::Byte(at as u64), "{err:?}");
            assert!(
                err.reason
                    .contains(&format!("face {face}, corner {corner}"))
                    && err.reason.contains(what),
                "{err:?}"
            );
        }
        // Truncated body: the offset where the data ends.
        let err = rd(&good[..good.len() - 2]).unwrap_err();
        assert_eq!(
            err.location,
            Location::Byte(faces_at as u64 + 13),
            "{err:?}"
        );
        // Trailing bytes.
        let mut more = good.clone();
        more.extend_from_slice(b"\n\n");
        let l = rd(&more).unwrap();
        assert_eq!(l.warnings[0].kind, WarningKind::Inconsistent);
        assert_eq!(l.warnings[0].location, Location::Byte(good.len() as u64));
    }
}

#[test]
fn degenerate_faces_are_kept_with_one_warning() {
    let soup = PolygonSoup::from_polygons(
        vec![[0.0; 3]; 3],
        &[vec![], vec![1], vec![1, 2], vec![0, 1, 2]],
    );
    for e in ENCODINGS {
        let l = rd(&wr(&soup, e)).unwrap();
        assert_eq!(l.soup.offsets, soup.offsets);
        assert_eq!(l.warnings.len(), 1);
        assert_eq!(l.warnings[0].kind, WarningKind::DegenerateFace);
        assert!(l.warnings[0].message.starts_with("3 faces"));
    }
}

#[test]
fn writer_widens_and_refuses_what_does_not_fit() {
    // Integer positions that stop being integral are written as double.
    let l = rd(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty int y\nproperty int z\nproperty uchar q\nend_header\n1 2 3 4\n").unwrap();
    assert_eq!(
        l.soup.attributes.scalar_types.position,
        Some(ScalarType::I32)
    );
    assert_round_trips(&l.soup);
    let mut s = l.soup;
    s.positions[0][1] = 2.5;
    let back = rd(&wr(&s, Encoding::BinaryBigEndian)).unwrap().soup;
    assert_eq!(back.positions, s.positions);
    assert_eq!(back.attributes.scalar_types.position, Some(ScalarType::F64));
    // An extra value out of its type's range is refused.
    if let PropertyData::Scalar { values, .. } = &mut s.attributes.extra_vertex[0].data {
        values[0] = 256.0;
    }
    let mut out = Vec::new();
    let err = write(&mut out, &s, &WriteOptions::default()).unwrap_err();
    assert!(
        err.to_string()
            .contains("`q`, row 0: 256 does not fit type `uchar`"),
        "{err}"
    );
    // Long polygons widen a uchar count.
    let big: Vec<u32> = (0..300).collect();
    let mut s = PolygonSoup::from_polygons(vec![[0.0; 3]; 300], &[big]);
    s.attributes.scalar_types.face_list = Some((ScalarType::U8, ScalarType::U8));
    let back = rd(&wr(&s, Encoding::Ascii)).unwrap().soup;
    assert_eq!(back.indices, s.indices);
    assert_eq!(
        back.attributes.scalar_types.face_list,
        Some((ScalarType::U16, ScalarType::U16))
    );
}

#[test]
fn edited_soups_follow_the_layout_where_it_still_applies() {
    let mut s = rd(RICH.as_bytes()).expect("reads").soup;
    let a = &mut s.attributes;
    a.vertex_normals = None;
    a.vertex_colors.as_mut().unwrap()[2][3] = 0.0; // needs alpha now
    a.extra_vertex.push(Property {
        name: "label".into(),
        data: PropertyData::Scalar {
            ty: ScalarType::U16,
            values: vec![1.0, 2.0, 3.0],
        },
    });
    let text = wr(&s, Encoding::Ascii);
    let text = String::from_utf8_lossy(&text);
    let vertex_props: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("element vertex"))
        .skip(1)
        .take_while(|l| l.starts_with("property"))
        .map(|l| l.rsplit(' ').next().unwrap())
        .collect();
    assert_eq!(
        vertex_props,
        [
            "confidence",
            "z",
            "y",
            "x",
            "red",
            "green",
            "blue",
            "s",
            "t",
            "neighbours",
            "alpha",
            "label"
        ]
    );
    let back = rd(text.as_bytes()).expect("reads").soup;
    assert_eq!(back.positions, s.positions);
    assert_eq!(back.attributes.vertex_normals, None);
    assert_eq!(back.attributes.vertex_colors, s.attributes.vertex_colors);
    assert_eq!(back.attributes.extra_vertex, s.attributes.extra_vertex);
    assert_round_trips(&back);
}

#[test]
fn long_integers_fail_cleanly() {
    // Found by fuzzing: a 30-digit integer overflowed the in-place digit loop.
    let e = err_of(&format!("{TRI_HEAD}3 0 1 000000000000000000000000000002\n"));
    assert_eq!(e.location, Location::Line(13));
    let l = rd(format!("{TRI_HEAD}3 0 1 00000000000000002\n").as_bytes()).expect("17 digits");
    assert_eq!(l.soup.indices, [0, 1, 2]);
    let e = err_of(&format!("{TRI_HEAD}3 0 1 99999999999999999999999999\n"));
    assert!(e.reason.contains("not an integer"), "{e:?}");
}
