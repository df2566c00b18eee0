//! STL (stereolithography) reader and writer, ASCII and binary.
//!
//! # Reading
//!
//! - **ASCII or binary** is decided by the *size rule*, never by the `solid` prefix (many
//!   binary files, e.g. SolidWorks exports, have a header that starts with `solid`): a file
//!   is binary when it has at least 84 bytes and its length is exactly `84 + 50·n`, where
//!   `n` is the little-endian `u32` facet count at byte 80. The product is computed in `u64`,
//!   so a count whose `84 + 50·n` wraps around 32 bits cannot pass the check, and counts of
//!   2³¹ and more are read as the unsigned numbers they are. When the size rule fails, a
//!   file that starts with `solid` (after an optional UTF-8 byte-order mark and white space)
//!   is read as ASCII; anything else is an error that states the expected and the actual
//!   size. An ASCII parse error after a failed size rule mentions both interpretations.
//! - **Welding.** STL stores every facet with its own three corners. The reader merges
//!   corners with exactly equal coordinates into one vertex (`==` on the numbers, so `+0.0`
//!   and `−0.0` are the same vertex, which keeps the value of its *first* appearance),
//!   numbering vertices in order of first appearance and keeping the facets in file order.
//!   This is the convention of the reference values in `../shared/peers`
//!   (`bunny_binary.stl` welds to 34834 vertices). NaN equals nothing, not even itself, so
//!   under [`NonFinite::Keep`](crate::NonFinite::Keep) every corner with a NaN coordinate becomes a vertex of its
//!   own; infinities weld like any other number. A [`WarningKind::Welded`] warning reports
//!   corners → vertices.
//! - **Binary coordinates** are `f32` and are converted to `f64` exactly. **ASCII
//!   coordinates** are parsed as `f64` (correctly rounded, like the other text formats), so
//!   no digit written in the file is lost; they are welded by `f64` equality.
//! - **Facet normals** are not kept: they are derivable from the corners, and many files
//!   hold zero or stale normals. The writer recomputes them.
//! - **Attribute byte count** (the 2 bytes after each binary facet) is ignored whatever its
//!   value: its use for colours (VisCAM/SolidView, Materialise) is not standard, and other
//!   writers leave garbage in it. Facets are always 50 bytes apart.
//! - **Header.** The 80-byte binary header, cut at its first NUL and trimmed of trailing
//!   white space, is kept (lossy UTF-8) as the first entry of
//!   [`Attributes::comments`](egregium_core::Attributes::comments) when not empty. ASCII:
//!   the name after the first `solid` is kept there.
//! - **ASCII grammar**: `solid [name]`, then facets `facet normal nx ny nz` / `outer loop` /
//!   `vertex x y z` … / `endloop` / `endfacet`, then `endsolid [name]`; keywords are
//!   case-insensitive and tokens may be separated by any white space (CRLF included).
//!   Several solids may follow each other; when there is more than one, each facet's solid
//!   is kept in [`Attributes::face_objects`](egregium_core::Attributes::face_objects). A
//!   loop with **more than three** `vertex` lines is kept as one polygon (non-standard but
//!   written by some tools); fewer than three is an error. A missing final `endsolid` at
//!   the end of the file is accepted with a [`WarningKind::Inconsistent`] warning; a file
//!   that ends inside a facet is an error.
//! - **Limits.** Corner indices are `u32`, so a file with more than `u32::MAX` corners
//!   (more than 1 431 655 765 binary facets, a 71 GB file) is rejected with an error. All
//!   allocations are bounded by the facet count, which the size rule bounds by the file
//!   size.
//!
//! # Writing
//!
//! Binary little-endian by default ([`WriteOptions::encoding`] `None`), or ASCII. STL holds
//! only triangles with their positions: polygons are fan-triangulated from their first
//! corner `(c0,c1,c2), (c0,c2,c3), …`, polygons with fewer than three corners are skipped,
//! and unreferenced vertices and all attributes other than the header comment (and, in
//! ASCII, the solids of [`Attributes::face_objects`](egregium_core::Attributes::face_objects))
//! are lost, because STL cannot hold them. Each facet's normal is computed from its
//! triangle (unit length, the zero vector for a degenerate triangle). Binary STL stores
//! `f32`, so positions are rounded to the nearest `f32`; ASCII writes the shortest decimal
//! text that reads back as the same `f64`. A triangle soup whose vertices are all
//! referenced, pairwise distinct and numbered by first appearance (what the reader
//! produces) reads back identical after a write. ASCII solid names are written as the
//! reader reads them: first line only, control characters (a binary header's NULs) as
//! spaces, trimmed.

use std::io::Write;

use egregium_core::FaceLabels;

use crate::finite::FiniteCheck;
use crate::text::{Cursor, parse_f64, push_f64, show};
use crate::{
    Encoding, Error, Format, Loaded, Location, ParseError, PolygonSoup, ReadOptions, Warning,
    WarningKind, WriteOptions,
};

/// Size of the binary header plus the facet count.
const HEADER: usize = 84;
/// Size of one binary facet record.
const FACET: usize = 50;
/// Most facets whose corners `u32` indices can number.
const MAX_FACETS: u64 = u32::MAX as u64 / 3;

/// Reads an STL file (ASCII or binary, see the [module docs](self)) from bytes.
///
/// Returns a welded soup: vertices numbered by first appearance, one triangle (or, for
/// ASCII loops of more than three corners, one polygon) per facet in file order.
///
/// # Errors
/// A [`ParseError`] naming the byte offset (binary) or line (ASCII): a file too short or of
/// the wrong size for binary STL that does not start with `solid`; malformed ASCII; a
/// non-finite coordinate under [`NonFinite::Reject`](crate::NonFinite::Reject); more than `u32::MAX` corners.
pub fn read(bytes: &[u8], opts: &ReadOptions) -> Result<Loaded, ParseError> {
    let len = bytes.len() as u64;
    let declared = (bytes.len() >= HEADER)
        .then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64);
    if let Some(n) = declared
        && HEADER as u64 + FACET as u64 * n == len
    {
        return read_binary(bytes, n, opts);
    }
    // Not binary by size: why, in words, for the error messages.
    let why_not_binary = match declared {
        Some(n) => format!(
            "not binary STL either: its facet count {n} needs 84 + 50·{n} = {} bytes, but \
             the file has {len}",
            HEADER as u64 + FACET as u64 * n
        ),
        None => format!(
            "not binary STL either: {len} bytes is less than the 84 of a binary header and \
             facet count"
        ),
    };
    if starts_with_solid(bytes) {
        return read_ascii(bytes, opts).map_err(|e| ParseError {
            location: e.location,
            reason: format!(
                "{} (read as ASCII STL because it starts with `solid`; {why_not_binary})",
                e.reason
            ),
        });
    }
    if bytes.starts_with(b"\xFF\xFE") || bytes.starts_with(b"\xFE\xFF") {
        return Err(ParseError::byte(
            0,
            "UTF-16 or UTF-32 text is not supported; convert the file to UTF-8 or ASCII",
        ));
    }
    match declared {
        Some(n) => Err(ParseError::byte(
            80,
            format!(
                "binary STL size mismatch: the header declares {n} facets, which need \
                 84 + 50·{n} = {} bytes, but the file has {len} bytes (and it does not start \
                 with `solid`, so it is not ASCII STL)",
                HEADER as u64 + FACET as u64 * n
            ),
        )),
        None => Err(ParseError::byte(
            len,
            format!(
                "file of {len} bytes is too short for binary STL (80-byte header and 4-byte \
                 facet count) and does not start with `solid`, so it is not ASCII STL"
            ),
        )),
    }
}

/// Whether the bytes start with `solid` (any case) after an optional UTF-8 BOM and white
/// space.
fn starts_with_solid(bytes: &[u8]) -> bool {
    let b = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let start = b
        .iter()
        .position(|c| !c.is_ascii_whitespace())
        .unwrap_or(b.len());
    b[start..]
        .get(..5)
        .is_some_and(|p| p.eq_ignore_ascii_case(b"solid"))
}

/// Bit pattern of a coordinate for hashing, with `−0.0` mapped to `+0.0` so that equal
/// numbers hash equal.
#[inline]
fn key(x: f64) -> u64 {
    if x == 0.0 { 0 } else { x.to_bits() }
}

#[inline]
fn has_nan(p: &[f64; 3]) -> bool {
    p[0].is_nan() || p[1].is_nan() || p[2].is_nan()
}

/// Welds points by exact equality (`==` on `f64`; binary STL's `f32` values convert to
/// `f64` exactly, so this is `f32` equality for them), numbering them by first appearance.
///
/// An open-addressing hash table (linear probing, load ≤ 5/8) of 4-byte vertex numbers
/// beside the points themselves, which are the output positions (no key is stored twice).
/// The table lookups are random accesses and dominate the time (one cache miss per
/// corner), so the table is kept as small as the load bound allows. (Measured and dropped:
/// a software prefetch of the slots a few facets ahead, and a small direct-mapped cache of
/// recent vertices; neither was faster on `igea_loop1`.)
struct Welder {
    table: Vec<u32>,
    shift: u32,
    points: Vec<[f64; 3]>,
    /// Points with a NaN coordinate (never in the table).
    n_nan: usize,
}

const EMPTY: u32 = u32::MAX;

impl Welder {
    /// A welder sized for about `expected` distinct points (it grows beyond).
    fn new(expected: usize) -> Self {
        // Load at most 5/8 for `expected` points.
        let bits = (expected.max(8) * 8 / 5)
            .next_power_of_two()
            .trailing_zeros();
        Self {
            table: vec![EMPTY; 1 << bits],
            shift: 64 - bits,
            points: Vec::with_capacity(expected),
            n_nan: 0,
        }
    }

    #[inline]
    fn hash(p: &[f64; 3]) -> u64 {
        let h = key(p[0]).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ key(p[1])
                .wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
                .rotate_left(21)
            ^ key(p[2])
                .wrapping_mul(0x1656_67B1_9E37_79F9)
                .rotate_left(42);
        (h ^ (h >> 29)).wrapping_mul(0xBF58_476D_1CE4_E5B9)
    }

    #[inline]
    fn slot(&self, p: &[f64; 3]) -> usize {
        (Self::hash(p) >> self.shift) as usize
    }

    /// The number of `p`, a new one when it was not seen before.
    #[inline]
    fn insert(&mut self, p: [f64; 3]) -> u32 {
        // The caller keeps the number of corners (so of points) below u32::MAX.
        let new_id = self.points.len() as u32;
        if has_nan(&p) {
            self.points.push(p);
            self.n_nan += 1;
            return new_id;
        }
        let mask = self.table.len() - 1;
        let mut i = self.slot(&p);
        loop {
            let id = self.table[i];
            if id == EMPTY {
                self.table[i] = new_id;
                self.points.push(p);
                if (self.points.len() - self.n_nan) * 8 > self.table.len() * 5 {
                    self.grow();
                }
                return new_id;
            }
            if self.points[id as usize] == p {
                return id;
            }
            i = (i + 1) & mask;
        }
    }

    fn grow(&mut self) {
        let bits = self.table.len().trailing_zeros() + 1;
        self.table = vec![EMPTY; 1 << bits];
        self.shift = 64 - bits;
        let mask = self.table.len() - 1;
        for (id, p) in self.points.iter().enumerate() {
            if has_nan(p) {
                continue;
            }
            let mut i = self.slot(p);
            while self.table[i] != EMPTY {
                i = (i + 1) & mask;
            }
            self.table[i] = id as u32;
        }
    }
}

#[inline]
fn f32_at(b: &[u8], o: usize) -> f32 {
    f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]])
}

/// The header as a comment: lossy UTF-8, cut at the first NUL, trailing white space removed.
fn header_comment(header: &[u8]) -> Option<String> {
    let cut = header.iter().position(|&b| b == 0).unwrap_or(header.len());
    let s = String::from_utf8_lossy(&header[..cut]);
    let s = s.trim_end();
    (!s.is_empty()).then(|| s.to_string())
}

fn welded_warning(corners: usize, facets: usize, vertices: usize) -> Warning {
    Warning {
        location: Location::File,
        kind: WarningKind::Welded,
        message: format!(
            "welded {corners} corners of {facets} facets into {vertices} vertices (exact \
             coordinate equality, numbered by first appearance)"
        ),
    }
}

/// The warning about kept non-finite corners.
fn non_finite_warning(finite: &FiniteCheck) -> Option<Warning> {
    finite.warning("corners", " (NaN corners are not welded)")
}

fn too_many_facets(n: u64) -> String {
    format!(
        "{n} facets have more than u32::MAX corners, more than egregium's u32 indices can \
         number (at most {MAX_FACETS} facets)"
    )
}

fn read_binary(bytes: &[u8], n: u64, opts: &ReadOptions) -> Result<Loaded, ParseError> {
    if n > MAX_FACETS {
        return Err(ParseError::byte(80, too_many_facets(n)));
    }
    // The size rule bounds n by the file size, so these allocations are at most a small
    // multiple of it (about 0.5 + 0.24 + 0.08 bytes of output per input byte).
    let n = n as usize;
    // A closed triangle mesh has about half as many vertices as triangles; a little more
    // with boundaries.
    let mut welder = Welder::new(n / 2 + n / 16 + 16);
    let mut indices = Vec::with_capacity(3 * n);
    let mut finite = FiniteCheck::new(opts.non_finite);
    let corner = |rec: &[u8], o: usize| {
        [
            f32_at(rec, o) as f64,
            f32_at(rec, o + 4) as f64,
            f32_at(rec, o + 8) as f64,
        ]
    };
    for (f, rec) in bytes[HEADER..].chunks_exact(FACET).enumerate() {
        for k in 0..3 {
            let o = 12 + 12 * k;
            let p = corner(rec, o);
            let at = Location::Byte((HEADER + FACET * f + o) as u64);
            finite.check(p, at, || format!(" in corner {k} of facet {f}"))?;
            indices.push(welder.insert(p));
        }
    }
    let offsets = (0..=n as u32).map(|f| 3 * f).collect();
    let mut soup = PolygonSoup {
        positions: welder.points,
        indices,
        offsets,
        ..PolygonSoup::new()
    };
    soup.attributes
        .comments
        .extend(header_comment(&bytes[..80]));
    let mut warnings = vec![welded_warning(3 * n, n, soup.positions.len())];
    warnings.extend(non_finite_warning(&finite));
    Ok(Loaded {
        soup,
        format: Format::Stl,
        encoding: Encoding::BinaryLittleEndian,
        warnings,
    })
}

/// The next white-space separated token, on this line or a following one.
#[inline]
fn next_token<'a>(c: &mut Cursor<'a>) -> Option<&'a [u8]> {
    loop {
        if let Some(t) = c.token() {
            return Some(t);
        }
        if c.at_end() {
            return None;
        }
        c.next_line();
    }
}

/// Expects the keyword `kw` (any case) as the next token.
fn expect(c: &mut Cursor<'_>, kw: &str, context: &str) -> Result<(), ParseError> {
    match next_token(c) {
        Some(t) if t.eq_ignore_ascii_case(kw.as_bytes()) => Ok(()),
        Some(t) => Err(c.error(format!("expected `{kw}` {context}, found `{}`", show(t)))),
        None => Err(c.error(format!("file ends where `{kw}` {context} was expected"))),
    }
}

fn number(c: &mut Cursor<'_>, what: &str) -> Result<f64, ParseError> {
    match next_token(c) {
        Some(t) => parse_f64(t).ok_or_else(|| c.error(format!("bad {what} `{}`", show(t)))),
        None => Err(c.error(format!("file ends where a {what} was expected"))),
    }
}

fn read_ascii(bytes: &[u8], opts: &ReadOptions) -> Result<Loaded, ParseError> {
    let mut warnings = Vec::new();
    let text = crate::text::strip_bom(bytes, &mut warnings)?;
    let mut c = Cursor::new(text);
    // A facet of the shortest form `facet normal 0 0 0 outer loop vertex 0 0 0 (×3) endloop
    // endfacet` has more than 60 bytes; reserve for that many, bounded by the file size.
    let expected = text.len() / 64 + 1;
    let mut welder = Welder::new(expected / 2 + 1);
    let mut soup = PolygonSoup::new();
    soup.indices.reserve(3 * expected);
    soup.offsets.reserve(expected);
    let mut solid_names: Vec<String> = Vec::new();
    let mut solid_of_face: Vec<u32> = Vec::new();
    let mut finite = FiniteCheck::new(opts.non_finite);

    expect(&mut c, "solid", "at the start of an ASCII STL file")?;
    'solids: loop {
        let line = c.line;
        let name = c.rest_of_line().trim_ascii();
        if name.iter().any(|&b| b < 0x20 && b != b'\t' && b != b'\r') {
            // Typically a binary file whose header starts with `solid` but whose size is
            // off: reading on would misread it as an empty ASCII solid.
            return Err(ParseError::line(
                line,
                "the `solid` line holds binary data (control bytes such as NUL)",
            ));
        }
        let name = String::from_utf8_lossy(name).into_owned();
        let solid = solid_names.len() as u32;
        solid_names.push(name);
        // Facets of this solid.
        loop {
            let Some(t) = next_token(&mut c) else {
                warnings.push(Warning {
                    location: Location::Line(c.line),
                    kind: WarningKind::Inconsistent,
                    message: "file ends without `endsolid`".into(),
                });
                break 'solids;
            };
            if t.eq_ignore_ascii_case(b"endsolid") {
                c.rest_of_line();
                break;
            }
            if !t.eq_ignore_ascii_case(b"facet") {
                return Err(c.error(format!(
                    "expected `facet` or `endsolid`, found `{}`",
                    show(t)
                )));
            }
            let facet_line = c.line;
            expect(&mut c, "normal", "after `facet`")?;
            for _ in 0..3 {
                number(&mut c, "normal component")?;
            }
            expect(&mut c, "outer", "after the facet normal")?;
            expect(&mut c, "loop", "after `outer`")?;
            let start = soup.indices.len();
            loop {
                let t = next_token(&mut c).ok_or_else(|| {
                    c.error("file ends inside a facet (expected `vertex` or `endloop`)")
                })?;
                if t.eq_ignore_ascii_case(b"endloop") {
                    break;
                }
                if !t.eq_ignore_ascii_case(b"vertex") {
                    return Err(c.error(format!(
                        "expected `vertex` or `endloop`, found `{}`",
                        show(t)
                    )));
                }
                let line = c.line;
                let p = [
                    number(&mut c, "vertex coordinate")?,
                    number(&mut c, "vertex coordinate")?,
                    number(&mut c, "vertex coordinate")?,
                ];
                finite.check(p, Location::Line(line), String::new)?;
                if soup.indices.len() >= u32::MAX as usize {
                    return Err(ParseError::line(line, "more than u32::MAX corners"));
                }
                soup.indices.push(welder.insert(p));
            }
            let k = soup.indices.len() - start;
            if k < 3 {
                return Err(ParseError::line(
                    facet_line,
                    format!("facet has {k} vertices; a facet needs at least 3"),
                ));
            }
            expect(&mut c, "endfacet", "after `endloop`")?;
            soup.offsets.push(soup.indices.len() as u32);
            solid_of_face.push(solid);
        }
        match next_token(&mut c) {
            None => break,
            Some(t) if t.eq_ignore_ascii_case(b"solid") => continue,
            Some(t) => {
                return Err(c.error(format!(
                    "expected `solid` or the end of the file after `endsolid`, found `{}`",
                    show(t)
                )));
            }
        }
    }
    let n_faces = soup.n_faces();
    let n_corners = soup.indices.len();
    soup.positions = welder.points;
    warnings.push(welded_warning(n_corners, n_faces, soup.positions.len()));
    warnings.extend(non_finite_warning(&finite));
    if !solid_names[0].is_empty() {
        soup.attributes.comments.push(solid_names[0].clone());
    }
    if solid_names.len() > 1 {
        soup.attributes.face_objects = Some(labels(&solid_names, &solid_of_face));
    }
    Ok(Loaded {
        soup,
        format: Format::Stl,
        encoding: Encoding::Ascii,
        warnings,
    })
}

/// Face labels from the solid names (distinct names in order of first appearance).
fn labels(solid_names: &[String], solid_of_face: &[u32]) -> FaceLabels {
    let mut names: Vec<String> = Vec::new();
    let mut map = Vec::with_capacity(solid_names.len());
    for s in solid_names {
        let i = match names.iter().position(|n| n == s) {
            Some(i) => i,
            None => {
                names.push(s.clone());
                names.len() - 1
            }
        };
        map.push(i as u32);
    }
    FaceLabels {
        names,
        labels: solid_of_face.iter().map(|&s| map[s as usize]).collect(),
    }
}

/// Unit normal of a triangle, the zero vector when degenerate or non-finite.
fn normal(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if l > 0.0 && l.is_finite() {
        [n[0] / l, n[1] / l, n[2] / l]
    } else {
        [0.0; 3]
    }
}

/// The header / solid name: first line of the first comment.
fn first_comment(soup: &PolygonSoup) -> &str {
    soup.attributes
        .comments
        .first()
        .and_then(|c| c.lines().next())
        .unwrap_or("")
        .trim_end()
}

/// Writes the soup as STL: binary little-endian unless `opts.encoding` is
/// [`Encoding::Ascii`]. See the [module docs](self) for what STL can hold (triangles from a
/// fan triangulation, no attributes) and how normals and the header are written.
///
/// # Errors
/// [`Error::Unsupported`] for big-endian binary or more than `u32::MAX` triangles in
/// binary; [`Error::Stream`] when writing fails.
pub fn write(w: &mut dyn Write, soup: &PolygonSoup, opts: &WriteOptions) -> Result<(), Error> {
    let unsupported = |reason: String| Error::Unsupported {
        path: None,
        format: Format::Stl,
        reason,
    };
    match opts.encoding {
        None | Some(Encoding::BinaryLittleEndian) => {}
        Some(Encoding::Ascii) => return write_ascii(w, soup),
        Some(Encoding::BinaryBigEndian) => {
            return Err(unsupported("binary STL is little-endian only".into()));
        }
    }
    let n_tris: u64 = soup
        .polygons()
        .map(|p| p.len().saturating_sub(2) as u64)
        .sum();
    let n_tris = u32::try_from(n_tris)
        .map_err(|_| unsupported(format!("{n_tris} triangles exceed binary STL's u32 count")))?;
    let mut header = [0u8; 80];
    let name = first_comment(soup);
    let mut cut = name.len().min(80);
    while !name.is_char_boundary(cut) {
        cut -= 1;
    }
    header[..cut].copy_from_slice(&name.as_bytes()[..cut]);
    let mut out = Vec::with_capacity(1 << 16);
    out.extend_from_slice(&header);
    out.extend_from_slice(&n_tris.to_le_bytes());
    let pos = &soup.positions;
    for p in soup.polygons() {
        for k in 1..p.len().saturating_sub(1) {
            let t = [
                pos[p[0] as usize],
                pos[p[k] as usize],
                pos[p[k + 1] as usize],
            ];
            for x in normal(t[0], t[1], t[2])
                .into_iter()
                .chain(t.into_iter().flatten())
            {
                out.extend_from_slice(&(x as f32).to_le_bytes());
            }
            out.extend_from_slice(&[0, 0]);
            if out.len() >= 1 << 16 {
                w.write_all(&out)?;
                out.clear();
            }
        }
    }
    w.write_all(&out)?;
    Ok(())
}

fn push_xyz(out: &mut Vec<u8>, p: [f64; 3]) {
    for x in p {
        out.push(b' ');
        push_f64(out, x);
    }
}

/// A name as the ASCII reader reads it back: its first line, control characters (binary
/// headers often hold NULs) turned into spaces, trimmed.
fn solid_name(s: &str) -> String {
    let line = s.lines().next().unwrap_or("");
    let clean: String = line
        .chars()
        .map(|c| if c.is_control() && c != '\t' { ' ' } else { c })
        .collect();
    clean.trim().to_string()
}

fn write_ascii(w: &mut dyn Write, soup: &PolygonSoup) -> Result<(), Error> {
    let default_name = solid_name(first_comment(soup));
    let objects = soup.attributes.face_objects.as_ref();
    let name_of = |f: usize| -> String {
        objects
            .and_then(|o| o.name(f))
            .map_or_else(|| default_name.clone(), solid_name)
    };
    let label_of = |f: usize| objects.map_or(FaceLabels::NONE, |o| o.labels[f]);
    let mut out = Vec::with_capacity(1 << 16);
    let pos = &soup.positions;
    let n = soup.n_faces();
    let mut f = 0;
    // One solid per run of faces with the same object label (one solid in all without
    // labels).
    loop {
        let name = if n == 0 {
            default_name.clone()
        } else {
            name_of(f)
        };
        let label = if n == 0 {
            FaceLabels::NONE
        } else {
            label_of(f)
        };
        out.extend_from_slice(b"solid ");
        out.extend_from_slice(name.as_bytes());
        out.push(b'\n');
        while f < n && label_of(f) == label {
            let p = soup.polygon(f);
            for k in 1..p.len().saturating_sub(1) {
                let t = [
                    pos[p[0] as usize],
                    pos[p[k] as usize],
                    pos[p[k + 1] as usize],
                ];
                out.extend_from_slice(b"  facet normal");
                push_xyz(&mut out, normal(t[0], t[1], t[2]));
                out.extend_from_slice(b"\n    outer loop\n");
                for v in t {
                    out.extend_from_slice(b"      vertex");
                    push_xyz(&mut out, v);
                    out.push(b'\n');
                }
                out.extend_from_slice(b"    endloop\n  endfacet\n");
            }
            if out.len() >= 1 << 16 {
                w.write_all(&out)?;
                out.clear();
            }
            f += 1;
        }
        out.extend_from_slice(b"endsolid ");
        out.extend_from_slice(name.as_bytes());
        out.push(b'\n');
        if f >= n {
            break;
        }
    }
    w.write_all(&out)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welder_numbers_by_first_appearance_and_grows() {
        let mut w = Welder::new(1);
        let n = 10_000u32;
        // Every point twice, interleaved: numbers follow the first appearance.
        for i in 0..n {
            assert_eq!(w.insert([i as f64, 0.5, -1.0]), i);
            if i > 0 {
                assert_eq!(w.insert([(i - 1) as f64, 0.5, -1.0]), i - 1);
            }
        }
        assert_eq!(w.points.len(), n as usize);
        assert!(w.table.len() * 5 >= w.points.len() * 8, "load bound kept");
    }

    #[test]
    fn welder_signed_zero_equal_nan_never() {
        let mut w = Welder::new(4);
        assert_eq!(w.insert([0.0, -0.0, 1.0]), 0);
        assert_eq!(w.insert([-0.0, 0.0, 1.0]), 0);
        assert!(
            w.points[0][1].is_sign_negative(),
            "first appearance's value kept"
        );
        let nan = [f64::NAN, 0.0, 0.0];
        assert_eq!(w.insert(nan), 1);
        assert_eq!(w.insert(nan), 2);
        assert_eq!(w.insert([f64::INFINITY; 3]), 3);
        assert_eq!(w.insert([f64::INFINITY; 3]), 3);
    }

    #[test]
    fn solid_prefix_detection() {
        assert!(starts_with_solid(b"solid x"));
        assert!(starts_with_solid(b"\xEF\xBB\xBF \r\n SOLID"));
        assert!(!starts_with_solid(b"soli"));
        assert!(!starts_with_solid(b"\0solid"));
    }

    #[test]
    fn header_comment_cuts_at_nul_and_trims() {
        let mut h = [b' '; 80];
        h[..5].copy_from_slice(b"abc \0");
        h[5] = b'x';
        assert_eq!(header_comment(&h).as_deref(), Some("abc"));
        assert_eq!(header_comment(&[0; 80]), None);
        assert_eq!(header_comment(&[b' '; 80]), None);
    }

    #[test]
    fn facet_normals() {
        let n = normal([0.0; 3], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]);
        assert_eq!(n, [0.0, 0.0, 1.0]);
        assert_eq!(normal([1.0; 3], [1.0; 3], [2.0; 3]), [0.0; 3]);
        assert_eq!(normal([f64::NAN; 3], [1.0; 3], [2.0; 3]), [0.0; 3]);
    }

    #[test]
    fn size_rule_is_computed_without_overflow() {
        // Count u32::MAX with only the header: 84 + 50·(2³²−1) does not fit 32 bits.
        let mut b = vec![0u8; 84];
        b[80..84].copy_from_slice(&u32::MAX.to_le_bytes());
        let e = read(&b, &ReadOptions::default()).unwrap_err();
        assert_eq!(e.location, Location::Byte(80));
        assert!(e.reason.contains("4294967295 facets"), "{}", e.reason);
        assert!(e.reason.contains("214748364834 bytes"), "{}", e.reason);
    }

    #[test]
    fn ascii_loop_with_more_than_three_vertices_is_a_polygon() {
        let t = b"solid\nfacet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 1 1 0 \
                  vertex 0 1 0 endloop endfacet endsolid";
        let l = read(t, &ReadOptions::default()).unwrap();
        assert_eq!(l.soup.polygon(0), &[0, 1, 2, 3]);
        assert!(l.soup.attributes.comments.is_empty());
        // The missing newline after `endsolid` is fine; a missing `endsolid` warns.
        let t = b"solid s\nfacet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 1 1 0 \
                  endloop endfacet\n";
        let l = read(t, &ReadOptions::default()).unwrap();
        assert!(
            l.warnings
                .iter()
                .any(|w| w.kind == WarningKind::Inconsistent)
        );
        assert_eq!(l.soup.attributes.comments, vec!["s".to_string()]);
    }

    #[test]
    fn writer_skips_polygons_below_three_corners_and_keeps_the_header() {
        let mut soup = PolygonSoup::from_polygons(
            vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            &[vec![0, 1, 2], vec![0, 1], vec![]],
        );
        soup.attributes.comments.push("é".repeat(50));
        let mut out = Vec::new();
        write(&mut out, &soup, &WriteOptions::default()).unwrap();
        assert_eq!(out.len(), 84 + 50);
        let back = read(&out, &ReadOptions::default()).unwrap();
        // 50 two-byte characters cut to 80 bytes at a character boundary.
        assert_eq!(back.soup.attributes.comments, vec!["é".repeat(40)]);
        assert_eq!(back.soup.n_faces(), 1);
        let big = WriteOptions {
            encoding: Some(Encoding::BinaryBigEndian),
            ..WriteOptions::default()
        };
        assert!(matches!(
            write(&mut Vec::new(), &soup, &big),
            Err(Error::Unsupported { .. })
        ));
    }
}
