//! Round trips across format pairs: read A → write as B → read back, on every mesh of
//! `tests/data` (and `../shared/meshes` when present). What both formats can hold must come
//! back exactly: vertex order, face order, polygons, and the per-vertex / per-face
//! attributes both formats store. STL holds only triangles of positions, so for STL the
//! fan triangles' corner positions are compared instead (f32-rounded for binary STL).

use std::path::{Path, PathBuf};

use egregium_io::{
    Encoding, Format, Loaded, NonFinite, PolygonSoup, ReadOptions, WriteOptions, read_bytes,
    read_with, write_to,
};

fn meshes() -> Vec<PathBuf> {
    let mut out = egregium_testkit::data_meshes();
    if let Some(d) = egregium_testkit::shared_meshes() {
        for e in std::fs::read_dir(&d)
            .expect("mesh folder is readable")
            .flatten()
        {
            let p = e.path();
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            // igea_loop1 (1 M faces) takes long in debug builds and adds nothing here.
            let big = p.file_name().is_some_and(|n| n == "igea_loop1.ply");
            if Format::from_extension(ext).is_some() && !big {
                out.push(p);
            }
        }
    }
    assert!(!out.is_empty(), "no test meshes found");
    out
}

/// Which per-element attributes a format stores.
#[derive(Clone, Copy)]
struct Holds {
    polygons: bool,
    vertex_normals: bool,
    vertex_colors: bool,
    vertex_texcoords: bool,
    face_colors: bool,
}

fn holds(f: Format) -> Holds {
    match f {
        Format::Obj => Holds {
            polygons: true,
            vertex_normals: true,
            vertex_colors: true,
            vertex_texcoords: true,
            face_colors: false,
        },
        Format::Ply | Format::Off => Holds {
            polygons: true,
            vertex_normals: true,
            vertex_colors: true,
            vertex_texcoords: true,
            face_colors: true,
        },
        Format::Stl => Holds {
            polygons: false,
            vertex_normals: false,
            vertex_colors: false,
            vertex_texcoords: false,
            face_colors: false,
        },
    }
}

fn corner_positions(s: &PolygonSoup, round_f32: bool) -> Vec<[f64; 3]> {
    let (tris, _) = s.fan_triangles();
    tris.iter()
        .flatten()
        .map(|&v| {
            let p = s.positions[v as usize];
            if round_f32 {
                p.map(|x| x as f32 as f64)
            } else {
                p
            }
        })
        .collect()
}

fn check_pair(path: &Path, a: &Loaded, to: Format, encoding: Encoding) {
    let opts = WriteOptions {
        encoding: Some(encoding),
        ..WriteOptions::default()
    };
    let mut bytes = Vec::new();
    write_to(&mut bytes, &a.soup, to, &opts)
        .unwrap_or_else(|e| panic!("{}: writing {to} {encoding:?}: {e}", path.display()));
    let read = ReadOptions {
        non_finite: NonFinite::Keep,
        ..ReadOptions::default()
    };
    let b = read_bytes(&bytes, to, &read)
        .unwrap_or_else(|e| panic!("{}: reading back {to} {encoding:?}: {e}", path.display()))
        .soup;
    let what = format!("{} → {to} {encoding:?}", path.display());
    let (sa, sb) = (&a.soup, &b);
    let both = |f: fn(&Holds) -> bool| f(&holds(a.format)) && f(&holds(to));
    if both(|h| h.polygons) {
        assert_eq!(sa.positions, sb.positions, "{what}: positions");
        assert_eq!(sa.offsets, sb.offsets, "{what}: polygon sizes");
        assert_eq!(sa.indices, sb.indices, "{what}: polygon corners");
    } else {
        let round = to == Format::Stl && encoding != Encoding::Ascii;
        assert_eq!(
            corner_positions(sa, round),
            corner_positions(sb, false),
            "{what}: triangle corner positions"
        );
    }
    let (ta, tb) = (&sa.attributes, &sb.attributes);
    if both(|h| h.vertex_normals) {
        assert_eq!(
            ta.vertex_normals, tb.vertex_normals,
            "{what}: vertex normals"
        );
    }
    if both(|h| h.vertex_colors) {
        assert_eq!(ta.vertex_colors, tb.vertex_colors, "{what}: vertex colours");
    }
    if both(|h| h.vertex_texcoords) {
        assert_eq!(
            ta.vertex_texcoords, tb.vertex_texcoords,
            "{what}: vertex texcoords"
        );
    }
    if both(|h| h.face_colors) {
        assert_eq!(ta.face_colors, tb.face_colors, "{what}: face colours");
    }
}

#[test]
fn every_format_pair_keeps_what_both_hold() {
    let read = ReadOptions {
        non_finite: NonFinite::Keep,
        ..ReadOptions::default()
    };
    let targets = [
        (Format::Obj, Encoding::Ascii),
        (Format::Off, Encoding::Ascii),
        (Format::Ply, Encoding::Ascii),
        (Format::Ply, Encoding::BinaryLittleEndian),
        (Format::Ply, Encoding::BinaryBigEndian),
        (Format::Stl, Encoding::Ascii),
        (Format::Stl, Encoding::BinaryLittleEndian),
    ];
    let mut n = 0;
    for path in meshes() {
        let a = read_with(&path, &read).unwrap_or_else(|e| panic!("{e}"));
        for &(to, enc) in &targets {
            check_pair(&path, &a, to, enc);
            n += 1;
        }
    }
    assert!(n >= 7 * 8, "only {n} round trips ran");
}

/// A soup carrying every attribute that several formats share goes through each of them.
#[test]
fn shared_attributes_survive_every_text_and_binary_format() {
    let mut s = egregium_testkit::cube_quads();
    let n = s.n_vertices();
    s.attributes.vertex_normals = Some(
        (0..n)
            .map(|i| [i as f64 * 0.25 - 1.0, 0.5, 0.125])
            .collect(),
    );
    // Colours that are not multiples of 1/255: formats must not quantise them.
    s.attributes.vertex_colors = Some((0..n).map(|i| [0.1 * i as f64, 0.3, 0.7, 1.0]).collect());
    s.attributes.vertex_texcoords = Some(
        (0..n)
            .map(|i| [i as f64 / 8.0, 1.0 - i as f64 / 8.0])
            .collect(),
    );
    let a = Loaded {
        soup: s,
        format: Format::Ply,
        encoding: Encoding::BinaryLittleEndian,
        warnings: Vec::new(),
    };
    for (to, enc) in [
        (Format::Obj, Encoding::Ascii),
        (Format::Off, Encoding::Ascii),
        (Format::Ply, Encoding::Ascii),
        (Format::Ply, Encoding::BinaryBigEndian),
    ] {
        check_pair(Path::new("cube"), &a, to, enc);
    }
}

#[test]
fn an_empty_soup_is_refused_by_every_writer() {
    for f in Format::ALL {
        let mut out = Vec::new();
        let e = write_to(&mut out, &PolygonSoup::new(), f, &WriteOptions::default())
            .expect_err("an empty soup would write a file no reader accepts");
        assert!(e.to_string().contains("empty"), "{f}: {e}");
        assert!(out.is_empty());
    }
}

/// PLY and OFF keep faces without corners as given; OBJ has no way to say one, so writing
/// such a soup as OBJ is refused instead of producing a file that does not read back.
#[test]
fn an_empty_face_read_from_ply_is_refused_by_the_obj_writer() {
    let ply = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
                property float z\nelement face 2\nproperty list uchar int vertex_indices\n\
                end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n";
    let l = read_bytes(ply, Format::Ply, &ReadOptions::default()).expect("valid PLY");
    assert_eq!(l.soup.n_faces(), 2);
    let e = write_to(
        &mut Vec::new(),
        &l.soup,
        Format::Obj,
        &WriteOptions::default(),
    )
    .expect_err("OBJ cannot hold an empty face");
    assert!(e.to_string().contains("face 1 has no corner"), "{e}");
    for f in [Format::Ply, Format::Off] {
        let mut out = Vec::new();
        write_to(&mut out, &l.soup, f, &WriteOptions::default()).expect("PLY and OFF hold it");
        let back = read_bytes(&out, f, &ReadOptions::default()).expect("reads back");
        assert_eq!(back.soup.offsets, l.soup.offsets, "{f}");
    }
}

/// A binary STL header with control bytes (as binary files often have) becomes a solid name
/// the ASCII reader accepts: found by the `stl` property test.
#[test]
fn binary_header_with_control_bytes_converts_to_ascii_stl() {
    let mut s = egregium_testkit::octahedron();
    s.attributes.comments = vec!["made by\0\u{1} tool\u{7f}".into()];
    let ascii = Some(Encoding::Ascii);
    let text = crate::corpus::encode(&s, Format::Stl, ascii);
    let back = read_bytes(&text, Format::Stl, &ReadOptions::default()).expect("reads back");
    assert_eq!(back.soup.attributes.comments, ["made by   tool"]);
    assert_eq!(crate::corpus::encode(&back.soup, Format::Stl, ascii), text);
}

/// A write the format refuses leaves an existing file as it was and no partial file.
#[test]
fn a_refused_write_leaves_the_target_untouched() {
    let dir = std::env::temp_dir().join(format!("egregium-write-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("kept.off");
    std::fs::write(&out, b"old contents").unwrap();
    let binary = WriteOptions {
        encoding: Some(Encoding::BinaryLittleEndian),
        ..WriteOptions::default()
    };
    let e = egregium_io::write(&out, &egregium_testkit::octahedron(), &binary)
        .expect_err("OFF is text only");
    assert!(e.to_string().contains("kept.off"), "{e}");
    assert_eq!(std::fs::read(&out).unwrap(), b"old contents");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
    assert_eq!(left.len(), 1, "a partial file was left behind");
    egregium_io::write(
        &out,
        &egregium_testkit::octahedron(),
        &WriteOptions::default(),
    )
    .unwrap();
    let (back, octa) = (
        egregium_io::read(&out).unwrap().soup,
        egregium_testkit::octahedron(),
    );
    assert_eq!(
        (back.positions, back.indices),
        (octa.positions, octa.indices)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
