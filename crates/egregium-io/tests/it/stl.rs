//! STL: the bad-input corpus (`tests/data/bad/stl`, rows of perf-reliability.md §2.2), the
//! real meshes of `../shared/meshes` when present, round trips, and the read + weld timing.

use crate::corpus::{self, keep};
use egregium_io::{
    Encoding, Format, Loaded, Location, PolygonSoup, ReadOptions, WarningKind, read, read_bytes,
    read_with,
};

fn bad(name: &str) -> std::path::PathBuf {
    corpus::bad(Format::Stl, name)
}

/// Reads a corpus file that must fail; returns the location and reason.
fn fails(name: &str) -> (Location, String) {
    corpus::fails_with(Format::Stl, name, &ReadOptions::default())
}

fn binary(soup: &PolygonSoup) -> Vec<u8> {
    corpus::encode(soup, Format::Stl, None)
}

fn ascii(soup: &PolygonSoup) -> Vec<u8> {
    corpus::encode(soup, Format::Stl, Some(Encoding::Ascii))
}

fn reread(bytes: &[u8]) -> Loaded {
    read_bytes(bytes, Format::Stl, &ReadOptions::default()).unwrap()
}

#[test]
fn row18_header_only_is_too_short() {
    let (loc, reason) = fails("row18_header_only_80_bytes.stl");
    assert_eq!(loc, Location::Byte(80));
    assert!(reason.contains("too short for binary STL"), "{reason}");
}

#[test]
fn row18_zero_facets_is_an_empty_mesh() {
    let l = read(bad("row18_no_facets_84_bytes.stl")).unwrap();
    assert_eq!(l.encoding, Encoding::BinaryLittleEndian);
    assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (0, 0));
    assert_eq!(
        l.soup.attributes.comments,
        vec!["empty binary STL".to_string()]
    );
}

#[test]
fn row18_truncated_facets_state_the_expected_size() {
    let (loc, reason) = fails("row18_truncated_facets.stl");
    assert_eq!(loc, Location::Byte(80));
    assert!(
        reason.contains("3 facets") && reason.contains("234 bytes"),
        "{reason}"
    );
    assert!(reason.contains("has 154 bytes"), "{reason}");
}

#[test]
fn row19_count_wrapping_u32_is_not_accepted() {
    // 84 + 50·(2³¹+1) ≡ 134 (mod 2³²), the file size: a 32-bit size check would pass.
    let (loc, reason) = fails("row19_count_overflows_u32.stl");
    assert_eq!(loc, Location::Byte(80));
    assert!(reason.contains("2147483649 facets"), "{reason}");
    assert!(reason.contains("107374182534 bytes"), "{reason}");
}

#[test]
fn row20_count_of_2pow31_is_read_unsigned() {
    let (_, reason) = fails("row20_count_2pow31_unsigned.stl");
    assert!(reason.contains("2147483648 facets"), "{reason}");
    assert!(!reason.contains('-'), "count read as signed: {reason}");
}

#[test]
fn row22_attribute_bytes_are_ignored() {
    let l = read(bad("row22_attribute_bytes_colour_and_garbage.stl")).unwrap();
    assert_eq!(l.soup.n_vertices(), 4);
    assert_eq!(l.soup.indices, vec![0, 1, 2, 1, 3, 2]);
    assert_eq!(l.soup.positions[3], [1.0, 1.0, 0.0]);
}

#[test]
fn row23_binary_with_solid_header_is_binary() {
    let l = read(bad("row23_binary_header_starts_with_solid.stl")).unwrap();
    assert_eq!(l.encoding, Encoding::BinaryLittleEndian);
    assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (4, 2));
    assert_eq!(
        l.soup.attributes.comments,
        vec!["solid square, binary despite the prefix".to_string()]
    );
}

#[test]
fn row23_binary_with_trailing_bytes_explains_both_readings() {
    let (loc, reason) = fails("row23_binary_trailing_bytes.stl");
    assert!(matches!(loc, Location::Line(1)), "{loc:?}");
    assert!(reason.contains("read as ASCII STL"), "{reason}");
    assert!(
        reason.contains("184 bytes, but the file has 187"),
        "{reason}"
    );
}

#[test]
fn row25_non_finite_binary_is_rejected_at_its_byte() {
    let (loc, reason) = fails("row25_nan_binary.stl");
    // Facet 1 starts at 84 + 50; its corner 2 at 12 + 24 further on.
    assert_eq!(loc, Location::Byte(84 + 50 + 36));
    assert!(reason.contains("NaN"), "{reason}");
    let (loc, _) = fails("row25_inf_binary.stl");
    assert_eq!(loc, Location::Byte(84 + 12));
}

#[test]
fn row25_non_finite_kept_on_request_nan_not_welded() {
    let l = read_with(bad("row25_nan_binary.stl"), &keep()).unwrap();
    // Corners: tri1 (3 new), then (1,0,0) old, (1,1,0) new, (NaN,1,0) new.
    assert_eq!(l.soup.indices, vec![0, 1, 2, 1, 3, 4]);
    assert!(l.soup.positions[4][0].is_nan());
    assert!(l.warnings.iter().any(|w| w.kind == WarningKind::NonFinite
        && w.location == Location::Byte(84 + 50 + 36)));
    // Two NaN corners with the same bits are still two vertices.
    let mut soup = PolygonSoup::from_triangles(
        vec![[f64::NAN, 0.0, 0.0], [1.0, 0.0, 0.0], [f64::NAN, 0.0, 0.0]],
        &[[0, 1, 2], [0, 1, 2]],
    );
    soup.attributes.comments.clear();
    let l = read_bytes(&binary(&soup), Format::Stl, &keep()).unwrap();
    assert_eq!(l.soup.indices, vec![0, 1, 2, 3, 1, 4]);
    let l = read_with(bad("row25_inf_binary.stl"), &keep()).unwrap();
    assert_eq!(l.soup.indices, vec![0, 1, 2, 1, 3, 2]);
    assert_eq!(l.soup.positions[0][0], f64::INFINITY);
    // Infinity equals itself and welds.
    let soup = PolygonSoup::from_triangles(
        vec![
            [f64::INFINITY, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        &[[0, 1, 2], [0, 2, 3]],
    );
    let l = read_bytes(&binary(&soup), Format::Stl, &keep()).unwrap();
    assert_eq!(l.soup, soup);
}

#[test]
fn row25_non_finite_ascii_is_rejected_at_its_line() {
    let (loc, reason) = fails("row25_nan_ascii.stl");
    assert_eq!(loc, Location::Line(12));
    assert!(reason.contains("non-finite"), "{reason}");
    let (loc, _) = fails("row25_inf_ascii.stl");
    assert_eq!(loc, Location::Line(12));
    let l = read_with(bad("row25_inf_ascii.stl"), &keep()).unwrap();
    assert_eq!(l.soup.positions[3], [1.0, f64::NEG_INFINITY, 0.0]);
}

#[test]
fn row26_coincident_corners_and_signed_zeros_weld() {
    let l = read(bad("row26_coincident_and_signed_zero.stl")).unwrap();
    assert_eq!(l.soup.n_vertices(), 3);
    assert_eq!(l.soup.indices, vec![0, 1, 2, 0, 0, 0, 1, 2, 2]);
    // The first appearance's value is kept: +0.0.
    assert!(
        l.soup
            .positions
            .iter()
            .flatten()
            .all(|x| x.is_sign_positive())
    );
    let w = l
        .warnings
        .iter()
        .find(|w| w.kind == WarningKind::Welded)
        .unwrap();
    assert!(
        w.message.contains("9 corners of 3 facets into 3 vertices"),
        "{}",
        w.message
    );
}

#[test]
fn ascii_errors_name_the_line() {
    for (file, line, what) in [
        (
            "ascii_missing_endloop.stl",
            7,
            "expected `vertex` or `endloop`, found `endfacet`",
        ),
        ("ascii_two_vertices.stl", 2, "facet has 2 vertices"),
        ("ascii_bad_number.stl", 12, "bad vertex coordinate `1,5`"),
        (
            "ascii_ends_inside_facet.stl",
            12,
            "file ends inside a facet",
        ),
    ] {
        let (loc, reason) = fails(file);
        assert_eq!(loc, Location::Line(line), "{file}: {reason}");
        assert!(reason.contains(what), "{file}: {reason}");
        assert!(reason.contains("not binary STL either"), "{file}: {reason}");
    }
}

#[test]
fn utf16_and_unknown_bytes_are_rejected() {
    let (loc, reason) = fails("utf16_text.stl");
    assert_eq!(loc, Location::Byte(0));
    assert!(reason.contains("UTF-16"), "{reason}");
    let (loc, reason) = fails("not_stl_at_all.stl");
    assert_eq!(loc, Location::Byte(80));
    assert!(
        reason.contains("size mismatch") && reason.contains("has 88 bytes"),
        "{reason}"
    );
}

#[test]
fn ascii_bom_crlf_uppercase_three_digit_exponents() {
    let l = read(bad("bom_crlf_uppercase_exponents.stl")).unwrap();
    assert_eq!(l.encoding, Encoding::Ascii);
    assert_eq!(l.soup.positions[0], [3.274081e-33, 0.0, 0.0]);
    assert_eq!(l.soup.attributes.comments, vec!["Part 1".to_string()]);
    assert!(
        l.warnings
            .iter()
            .any(|w| w.kind == WarningKind::ByteOrderMark)
    );
}

/// Whether two soups hold the same triangles corner by corner (positions compared
/// exactly), whatever the vertex numbering.
fn same_geometry(a: &PolygonSoup, b: &PolygonSoup) -> bool {
    a.n_faces() == b.n_faces()
        && a.polygons().zip(b.polygons()).all(|(p, q)| {
            p.len() == q.len()
                && p.iter()
                    .zip(q)
                    .all(|(&i, &j)| a.positions[i as usize] == b.positions[j as usize])
        })
}

#[test]
fn binary_round_trip_is_exact() {
    // The octahedron is not numbered by first appearance: the first read renumbers it...
    let soup = egregium_testkit::octahedron();
    let l = reread(&binary(&soup));
    assert!(same_geometry(&l.soup, &soup));
    assert_ne!(l.soup.positions, soup.positions);
    // ...and from then on read → write → read is the identity.
    let l2 = reread(&binary(&l.soup));
    assert_eq!(l2.soup, l.soup);
    // A soup numbered by first appearance round-trips from the start.
    let soup = PolygonSoup::from_triangles(
        vec![
            [0.5, 0.25, -1.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [3.0, 2.0, 1.0],
        ],
        &[[0, 1, 2], [2, 1, 3], [3, 0, 2]],
    );
    assert_eq!(reread(&binary(&soup)).soup, soup);
}

#[test]
fn ascii_round_trip_is_exact_in_f64() {
    let mut soup = PolygonSoup::from_triangles(
        vec![
            [0.1, 0.2, 0.3],
            [1.0 / 3.0, -0.0, 1e-300],
            [5.0, 6.0, 7.0],
            [-1.5, 2.5, 3e10],
        ],
        &[[0, 1, 2], [2, 1, 3]],
    );
    soup.attributes.comments.push("my part".into());
    let l = reread(&ascii(&soup));
    assert_eq!(l.encoding, Encoding::Ascii);
    assert_eq!(l.soup, soup);
}

#[test]
fn polygons_are_fan_triangulated_and_normals_computed() {
    let soup = egregium_testkit::cube_quads();
    let out = binary(&soup);
    assert_eq!(out.len(), 84 + 50 * 12);
    let l = reread(&out);
    assert_eq!(l.soup.n_faces(), 12);
    assert_eq!(l.soup.n_vertices(), 8);
    // First quad [0,3,2,1] of the cube: triangles (0,3,2), (0,2,1), normal −z.
    let f32_at = |o: usize| f32::from_le_bytes(out[o..o + 4].try_into().unwrap());
    assert_eq!([f32_at(84), f32_at(88), f32_at(92)], [0.0, 0.0, -1.0]);
    let p = |i: usize| soup.positions[soup.polygon(0)[i] as usize];
    assert_eq!(l.soup.positions[l.soup.polygon(1)[2] as usize], p(3));
}

#[test]
fn multiple_ascii_solids_are_kept_as_objects() {
    let text = "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
                vertex 0 1 0\nendloop\nendfacet\nendsolid a\nsolid b\nfacet normal 0 0 1\n\
                outer loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nvertex 0.5 2 0\n\
                endloop\nendfacet\nendsolid b\n";
    let l = reread(text.as_bytes());
    assert_eq!(l.soup.polygon(1), &[1, 3, 2, 4]);
    let o = l.soup.attributes.face_objects.as_ref().unwrap();
    assert_eq!(o.names, vec!["a".to_string(), "b".to_string()]);
    assert_eq!(o.labels, vec![0, 1]);
    // Written back as two solids (the quad as two triangles).
    let back = reread(&ascii(&l.soup));
    assert_eq!(
        back.soup.attributes.face_objects.unwrap().labels,
        vec![0, 1, 1]
    );
}

fn shared(name: &str) -> Option<Vec<u8>> {
    let dir = egregium_testkit::shared_meshes()?;
    std::fs::read(dir.join(name)).ok()
}

#[test]
fn shared_meshes_weld_to_the_reference_vertex_counts() {
    for (name, v, f, enc) in [
        (
            "bunny_binary.stl",
            34834,
            69451,
            Encoding::BinaryLittleEndian,
        ),
        ("torus_binary.stl", 4350, 8700, Encoding::BinaryLittleEndian),
        ("adis16480_ascii.stl", 3672, 7436, Encoding::Ascii),
    ] {
        let Some(bytes) = shared(name) else {
            eprintln!("skipped: ../shared/meshes/{name} not found");
            continue;
        };
        let l = reread(&bytes);
        assert_eq!(l.encoding, enc, "{name}");
        assert_eq!((l.soup.n_vertices(), l.soup.n_faces()), (v, f), "{name}");
        l.soup.validate().unwrap();
        // Round trips. ASCII keeps every f64; binary stores f32, so an ASCII file's
        // positions come back rounded to f32 (and still weld the same way).
        assert_eq!(
            reread(&ascii(&l.soup)).soup,
            l.soup,
            "{name} ASCII round trip"
        );
        let b = reread(&binary(&l.soup)).soup;
        if enc == Encoding::Ascii {
            assert_eq!(b.indices, l.soup.indices, "{name} binary round trip");
            let rounded: Vec<_> = l
                .soup
                .positions
                .iter()
                .map(|p| p.map(|x| x as f32 as f64))
                .collect();
            assert_eq!(b.positions, rounded, "{name} binary round trip");
        } else {
            assert!(b == l.soup, "{name} binary round trip");
        }
    }
    if let Some(bytes) = shared("torus_binary.stl") {
        let l = reread(&bytes);
        assert!(l.soup.attributes.comments[0].starts_with("solid torus"));
    }
}

/// A cheap multiply-xor hasher for the std `HashMap` comparison in [`stl_timing`].
#[derive(Default)]
struct MulHasher(u64);

impl std::hash::Hasher for MulHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u64(*b as u64);
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(21) ^ x).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

/// The corners of a binary STL as f32 bit patterns (−0.0 as +0.0), for the comparisons.
fn corner_keys(bytes: &[u8]) -> impl Iterator<Item = [u32; 3]> + '_ {
    bytes[84..].chunks_exact(50).flat_map(|r| {
        (0..3).map(move |k| {
            let at = |o: usize| {
                let x = f32::from_le_bytes(r[o..o + 4].try_into().unwrap());
                if x == 0.0 { 0 } else { x.to_bits() }
            };
            let o = 12 + 12 * k;
            [at(o), at(o + 4), at(o + 8)]
        })
    })
}

/// Read + weld time of a 1M-triangle binary STL (`igea_loop1.ply` converted), beside a
/// weld with `std::collections::HashMap` and a cheap hasher and an unwelded pass over the
/// same corners (the floor: reading and storing them), interleaved so that load on the
/// machine hits all three alike. Run with `cargo test --release -p egregium-io --test it
/// -- --ignored --nocapture stl_timing`; set `EGREGIUM_STL_BENCH` to time another binary
/// STL file and `EGREGIUM_BENCH_REPS` for the number of repetitions (best of them is shown).
#[test]
#[ignore = "timing; run in release"]
fn stl_timing() {
    use std::collections::HashMap;
    use std::hash::BuildHasherDefault;
    use std::time::Instant;
    let path = std::env::var("EGREGIUM_STL_BENCH")
        .unwrap_or_else(|_| "/tmp/stlwork/igea_loop1.stl".into());
    let Ok(bytes) = std::fs::read(&path) else {
        eprintln!("skipped: {path} not found");
        return;
    };
    let reps: usize = std::env::var("EGREGIUM_BENCH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7);
    let n = (bytes.len() - 84) / 50;
    let mut best = [f64::INFINITY; 3];
    let mut v = [0; 3];
    for _ in 0..reps {
        let t = Instant::now();
        let l = reread(&bytes);
        best[0] = best[0].min(t.elapsed().as_secs_f64());
        v[0] = l.soup.n_vertices();
        drop(l);

        let t = Instant::now();
        let mut map: HashMap<[u32; 3], u32, BuildHasherDefault<MulHasher>> =
            HashMap::with_capacity_and_hasher(n / 2 + n / 16, Default::default());
        let mut pos: Vec<[f64; 3]> = Vec::with_capacity(n / 2 + n / 16);
        let mut idx = Vec::with_capacity(3 * n);
        for k in corner_keys(&bytes) {
            let next = pos.len() as u32;
            let id = *map.entry(k).or_insert_with(|| {
                pos.push(k.map(|b| f32::from_bits(b) as f64));
                next
            });
            idx.push(id);
        }
        best[1] = best[1].min(t.elapsed().as_secs_f64());
        v[1] = pos.len();
        drop((map, pos, idx));

        let t = Instant::now();
        let pos: Vec<[f64; 3]> = corner_keys(&bytes)
            .map(|k| k.map(|b| f32::from_bits(b) as f64))
            .collect();
        let idx: Vec<u32> = (0..pos.len() as u32).collect();
        best[2] = best[2].min(t.elapsed().as_secs_f64());
        v[2] = idx.len();
        drop((pos, idx));
    }
    assert_eq!(v[0], v[1], "both welds agree");
    for (what, (t, v)) in [
        "egregium stl::read (welded)",
        "std HashMap weld (cheap hasher)",
        "unwelded corners (floor)",
    ]
    .iter()
    .zip(best.iter().zip(v))
    {
        eprintln!(
            "{path}: {n} facets, {what}: {v} vertices, best of {reps}: {:.1} ms ({:.1} \
             Mfacets/s)",
            t * 1e3,
            n as f64 / t / 1e6
        );
    }
}

proptest::proptest! {
    /// Any bytes, and any single-byte edit of a valid binary or ASCII file, give a valid
    /// soup or an error; a soup that is read is written and read back to the same bytes.
    #[test]
    fn arbitrary_and_mutated_bytes_never_panic(
        junk in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..300),
        at in 0usize..1000,
        byte in proptest::prelude::any::<u8>(),
    ) {
        let soup = egregium_testkit::octahedron();
        for seed in [binary(&soup), ascii(&soup)] {
            let mut mutated = seed.clone();
            let i = at % mutated.len();
            mutated[i] = byte;
            for bytes in [&junk, &mutated] {
                if let Ok(l) = read_bytes(bytes, Format::Stl, &keep()) {
                    proptest::prop_assert!(l.soup.validate().is_ok());
                    let w = ascii(&l.soup);
                    let back = read_bytes(&w, Format::Stl, &keep()).unwrap();
                    proptest::prop_assert_eq!(ascii(&back.soup), w);
                }
            }
        }
    }
}
