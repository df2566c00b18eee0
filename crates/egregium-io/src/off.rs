//! OFF (Object File Format, Geomview) reader and writer, text only.
//!
//! # Supported
//!
//! - Header keyword `[ST][C][N]OFF` (prefixes in any order, each at most once; a lone
//!   `off` in any case is accepted too): `C` adds a colour to each vertex, `N` a normal,
//!   `ST` texture coordinates. The counts `nv nf [ne]` follow on the keyword's line or on
//!   the next line; `ne` is optional and never checked. A file that starts directly with
//!   the counts (no keyword) is read as plain OFF with a [`WarningKind::Inconsistent`]
//!   warning.
//! - Vertex lines `x y z [nx ny nz] [r g b [a]] [s t]`, in that order (Geomview's); face
//!   lines `n i1 … in [colour]`, indices 0-based. Polygons of any size. The format is read
//!   **line by line**: each vertex and each face is one line (what every writer produces;
//!   Geomview's face colours already require it).
//! - `#` starts a comment anywhere, to the end of the line; blank lines are skipped; CRLF
//!   line ends; a UTF-8 byte-order mark is skipped (reported), UTF-16 is rejected. Comments
//!   before the counts are kept in
//!   [`Attributes::comments`](egregium_core::Attributes::comments) (without `#` and one
//!   following space) and written back.
//!
//! # Colours
//!
//! A colour is 3 (RGB, alpha 1) or 4 (RGBA) numbers. On each line, if every component is
//! written as an integer the colour is read as 0–255 and divided by 255 (a component above
//! 255 is an error); if any component has a decimal point, an exponent or is `nan`/`inf`,
//! all are taken as they are (nominally 0–1, not clamped). This is Geomview's rule. A face
//! line with a single number after its indices gives a colour-map index, which egregium
//! cannot resolve: it is skipped with one [`WarningKind::Ignored`] warning. When only some
//! faces have colours, the others get opaque white and one [`WarningKind::Inconsistent`]
//! warning. Integer colours set
//! [`ScalarTypes::color`](egregium_core::ScalarTypes::color) (vertices) or
//! [`ScalarTypes::face_color`](egregium_core::ScalarTypes::face_color) (faces) to `U8`.
//!
//! # Not supported (an error naming the line)
//!
//! `4OFF` (homogeneous coordinates), `nOFF` (other dimensions) and `OFF BINARY`.
//!
//! # Policies for bad input
//!
//! - An index that is negative, not a number, or not below the vertex count (`u32::MAX`
//!   included) is an error naming the line; so is a face line with fewer indices than it
//!   declares, or with 2 or more than 4 numbers after them, and a vertex line with the wrong
//!   number of values.
//! - Faces with 0, 1 or 2 corners are kept as given, reported by one
//!   [`WarningKind::DegenerateFace`] warning (count and first line).
//! - NaN or infinite positions follow [`ReadOptions::non_finite`].
//! - Declared counts are only a promise: nothing is reserved beyond what the remaining bytes
//!   can hold (a vertex line takes at least 6 bytes, a face line 2), so a small file
//!   declaring 10¹² vertices fails at its end, with the line, without allocating. Counts
//!   above `u32::MAX` are errors. Lines after the last declared face that hold data are
//!   ignored with one [`WarningKind::Inconsistent`] warning.
//!
//! # Writing
//!
//! Keeps vertex and face order. Writes `[ST][C][N]OFF` according to the soup's vertex
//! texture coordinates, colours and normals, face colours after each face's indices, and
//! the comments right after the keyword line (which stays the first line, as many readers
//! require); numbers as the shortest text that reads back as the same `f64`, so
//! read → write → read is exact for everything OFF holds. Colours are written as integers
//! 0–255 when their scalar type is an integer type and every channel is exactly `k/255`,
//! otherwise as floats (always with a decimal point or exponent, so that they read back as
//! floats). `ne` is written as 0. Other attributes (corner normals and texture
//! coordinates, groups, extra properties) cannot be stored in OFF and are not written.

use std::io::Write;

use egregium_core::ScalarType;

use crate::finite::FiniteCheck;
use crate::text::{Cursor, parse_f64, parse_i64, parse_u64, push_f64, push_u64, show};
use crate::{
    Encoding, Error, Format, Loaded, Location, ParseError, PolygonSoup, ReadOptions, Warning,
    WarningKind, WriteOptions,
};

/// Lines of a text buffer with `#` comments removed.
struct Lines<'a> {
    bytes: &'a [u8],
    pos: usize,
    /// 1-based number of the line last returned.
    line: u64,
}

impl<'a> Lines<'a> {
    /// The next line that holds data (comment removed, not blank) with its number; comments
    /// met on the way are pushed to `comments` when given.
    fn next_data(&mut self, mut comments: Option<&mut Vec<String>>) -> Option<(u64, &'a [u8])> {
        while self.pos < self.bytes.len() {
            let rest = &self.bytes[self.pos..];
            let end = memchr::memchr(b'\n', rest).unwrap_or(rest.len());
            let line = &rest[..end];
            self.pos += (end + 1).min(rest.len());
            self.line += 1;
            let data = match memchr::memchr(b'#', line) {
                Some(h) => {
                    if let Some(c) = comments.as_deref_mut() {
                        let text = &line[h + 1..];
                        let text = text.strip_prefix(b" ").unwrap_or(text);
                        c.push(String::from_utf8_lossy(text).trim_end().to_string());
                    }
                    &line[..h]
                }
                None => line,
            };
            if !data.trim_ascii().is_empty() {
                return Some((self.line, data));
            }
        }
        None
    }
}

/// Colour components read from a line: values and whether all were integers.
fn parse_color(tokens: &[&[u8]], line: u64) -> Result<([f64; 4], bool), ParseError> {
    let mut ints = [0u64; 4];
    let mut all_int = true;
    for (i, t) in tokens.iter().enumerate() {
        match parse_u64(t) {
            Some(v) => ints[i] = v,
            None => all_int = false,
        }
    }
    let mut c = [1.0; 4];
    if all_int {
        for (i, &v) in ints[..tokens.len()].iter().enumerate() {
            if v > 255 {
                return Err(ParseError::line(
                    line,
                    format!("integer colour component {v} is above 255"),
                ));
            }
            c[i] = v as f64 / 255.0;
        }
    } else {
        for (i, t) in tokens.iter().enumerate() {
            c[i] = parse_f64(t).ok_or_else(|| {
                ParseError::line(line, format!("bad colour component `{}`", show(t)))
            })?;
        }
    }
    Ok((c, all_int))
}

/// What the header keyword declares.
#[derive(Clone, Copy, Default)]
struct Kind {
    st: bool,
    color: bool,
    normal: bool,
}

fn parse_keyword(t: &[u8], line: u64) -> Result<Kind, ParseError> {
    let bad = |why: &str| ParseError::line(line, format!("header keyword `{}`: {why}", show(t)));
    if t.eq_ignore_ascii_case(b"off") {
        return Ok(Kind::default());
    }
    let mut prefix = t
        .strip_suffix(b"OFF")
        .ok_or_else(|| bad("not an OFF keyword"))?;
    let mut k = Kind::default();
    while !prefix.is_empty() {
        let (flag, rest) = if let Some(r) = prefix.strip_prefix(b"ST") {
            (&mut k.st, r)
        } else if let Some(r) = prefix.strip_prefix(b"C") {
            (&mut k.color, r)
        } else if let Some(r) = prefix.strip_prefix(b"N") {
            (&mut k.normal, r)
        } else if prefix.starts_with(b"4") {
            return Err(bad("4OFF (homogeneous coordinates) is not supported"));
        } else if prefix.starts_with(b"n") {
            return Err(bad("nOFF (vertex dimension other than 3) is not supported"));
        } else {
            return Err(bad("unknown prefix (expected ST, C, N before OFF)"));
        };
        if *flag {
            return Err(bad("prefix given twice"));
        }
        *flag = true;
        prefix = rest;
    }
    Ok(k)
}

/// Tokens of a line, at most `N` of them; `Err(())` when there are more.
fn tokens<'a, const N: usize>(c: &mut Cursor<'a>, out: &mut [&'a [u8]; N]) -> Result<usize, usize> {
    let mut n = 0;
    while let Some(t) = c.token() {
        if n == N {
            let mut more = n + 1;
            while c.token().is_some() {
                more += 1;
            }
            return Err(more);
        }
        out[n] = t;
        n += 1;
    }
    Ok(n)
}

/// Reads an OFF file from bytes (see the [module docs](self) for the supported variants and
/// the policies).
///
/// # Errors
/// A [`ParseError`] naming the line: a missing or unsupported header, bad or missing counts,
/// a malformed vertex or face line, an index out of range, a file that ends before the
/// declared vertices and faces, or a non-finite position under [`NonFinite::Reject`](crate::NonFinite::Reject).
pub fn read(bytes: &[u8], opts: &ReadOptions) -> Result<Loaded, ParseError> {
    let mut warnings = Vec::new();
    let text = crate::text::strip_bom(bytes, &mut warnings)?;
    let mut lines = Lines {
        bytes: text,
        pos: 0,
        line: 0,
    };
    let mut soup = PolygonSoup::new();
    let mut comments = Vec::new();

    // Header keyword, then the counts (on the same line or the next data line).
    let (line, data) = lines
        .next_data(Some(&mut comments))
        .ok_or_else(|| ParseError::line(lines.line.max(1), "no OFF header (file is blank)"))?;
    let mut c = Cursor {
        bytes: data,
        pos: 0,
        line,
    };
    let first = c.token().unwrap_or_default();
    let kind = if first.first().is_some_and(u8::is_ascii_digit) {
        warnings.push(Warning {
            location: Location::Line(line),
            kind: WarningKind::Inconsistent,
            message: "no OFF header keyword; read as plain OFF".into(),
        });
        c.pos = 0;
        Kind::default()
    } else {
        let k = parse_keyword(first, line)?;
        if c.at_line_end() {
            let (line, data) = lines
                .next_data(Some(&mut comments))
                .ok_or_else(|| ParseError::line(lines.line, "file ends before the counts line"))?;
            c = Cursor {
                bytes: data,
                pos: 0,
                line,
            };
        }
        k
    };
    let mut counts = [&b""[..]; 3];
    let n_counts = match tokens(&mut c, &mut counts) {
        Ok(n) if n >= 2 => n,
        Ok(_) | Err(_) => {
            let t = c.bytes;
            if t.windows(6).any(|w| w.eq_ignore_ascii_case(b"binary")) {
                return Err(c.error("OFF BINARY is not supported"));
            }
            return Err(c.error(format!(
                "expected the counts `nv nf [ne]`, found `{}`",
                show(t.trim_ascii())
            )));
        }
    };
    let count = |i: usize, what: &str| -> Result<u64, ParseError> {
        let v = parse_u64(counts[i])
            .ok_or_else(|| ParseError::line(c.line, format!("bad {what} `{}`", show(counts[i]))))?;
        if v > u32::MAX as u64 {
            return Err(ParseError::line(
                c.line,
                format!("{what} {v} exceeds u32::MAX, the most egregium's indices can number"),
            ));
        }
        Ok(v)
    };
    let nv = count(0, "vertex count")?;
    let nf = count(1, "face count")?;
    if n_counts == 3 {
        count(2, "edge count")?;
    }
    soup.attributes.comments = comments;

    // Reserve no more than the remaining bytes can hold.
    let remaining = text.len() - lines.pos;
    let nv_cap = (nv as usize).min(remaining / 6);
    soup.positions.reserve(nv_cap);
    let mut normals = Vec::with_capacity(if kind.normal { nv_cap } else { 0 });
    let mut colors = Vec::with_capacity(if kind.color { nv_cap } else { 0 });
    let mut texcoords = Vec::with_capacity(if kind.st { nv_cap } else { 0 });
    let mut vertex_colors_int = true;
    let n_values = 3 + if kind.normal { 3 } else { 0 };
    let n_extra = if kind.st { 2 } else { 0 };
    let mut finite = FiniteCheck::new(opts.non_finite);

    for i in 0..nv {
        let (line, data) = lines.next_data(None).ok_or_else(|| {
            ParseError::line(
                lines.line,
                format!("file ends after {i} of the {nv} declared vertices"),
            )
        })?;
        let mut c = Cursor {
            bytes: data,
            pos: 0,
            line,
        };
        let mut t = [&b""[..]; 12];
        let n = tokens(&mut c, &mut t).unwrap_or_else(|more| more);
        let n_color = n.saturating_sub(n_values + n_extra);
        let ok = n >= n_values + n_extra
            && if kind.color {
                n_color == 3 || n_color == 4
            } else {
                n_color == 0
            };
        if !ok {
            let expected = match (kind.color, n_values + n_extra) {
                (true, k) => format!("{} or {}", k + 3, k + 4),
                (false, k) => k.to_string(),
            };
            return Err(ParseError::line(
                line,
                format!("vertex line has {n} values, expected {expected}"),
            ));
        }
        let num = |k: usize, what: &str| {
            parse_f64(t[k])
                .ok_or_else(|| ParseError::line(line, format!("bad {what} `{}`", show(t[k]))))
        };
        let p = [
            num(0, "x coordinate")?,
            num(1, "y coordinate")?,
            num(2, "z coordinate")?,
        ];
        finite.check(p, Location::Line(line), String::new)?;
        soup.positions.push(p);
        if kind.normal {
            normals.push([num(3, "normal")?, num(4, "normal")?, num(5, "normal")?]);
        }
        if kind.color {
            let (col, int) = parse_color(&t[n_values..n_values + n_color], line)?;
            vertex_colors_int &= int;
            colors.push(col);
        }
        if kind.st {
            let k = n_values + n_color;
            texcoords.push([
                num(k, "texture coordinate")?,
                num(k + 1, "texture coordinate")?,
            ]);
        }
    }

    let remaining = text.len() - lines.pos;
    soup.offsets.reserve((nf as usize).min(remaining / 2));
    soup.indices.reserve((3 * nf as usize).min(remaining / 2));
    let mut face_colors: Option<Vec<[f64; 4]>> = None;
    let mut face_colors_int = true;
    let mut n_uncolored = 0usize;
    let mut n_colormap = 0usize;
    let mut first_colormap = 0u64;
    let mut n_degenerate = 0usize;
    let mut first_degenerate = 0u64;
    const WHITE: [f64; 4] = [1.0; 4];

    for f in 0..nf {
        let (line, data) = lines.next_data(None).ok_or_else(|| {
            ParseError::line(
                lines.line,
                format!("file ends after {f} of the {nf} declared faces"),
            )
        })?;
        let mut c = Cursor {
            bytes: data,
            pos: 0,
            line,
        };
        let n = c.u64("face corner count")?;
        for k in 0..n {
            let t = c.token().ok_or_else(|| {
                ParseError::line(
                    line,
                    format!("face declares {n} corners but the line has only {k} indices"),
                )
            })?;
            let Some(i) = parse_u64(t) else {
                let why = if parse_i64(t).is_some() {
                    "negative vertex index"
                } else {
                    "bad vertex index"
                };
                return Err(ParseError::line(
                    line,
                    format!("{why} `{}` (indices are 0-based)", show(t)),
                ));
            };
            if i >= nv {
                return Err(ParseError::line(
                    line,
                    format!("vertex index {i} out of range: the file has {nv} vertices"),
                ));
            }
            if soup.indices.len() >= u32::MAX as usize {
                return Err(ParseError::line(line, "more than u32::MAX face corners"));
            }
            soup.indices.push(i as u32);
        }
        soup.offsets.push(soup.indices.len() as u32);
        if n < 3 {
            if n_degenerate == 0 {
                first_degenerate = line;
            }
            n_degenerate += 1;
        }
        let mut t = [&b""[..]; 4];
        match tokens(&mut c, &mut t) {
            Ok(0) => {
                if let Some(fc) = face_colors.as_mut() {
                    fc.push(WHITE);
                    n_uncolored += 1;
                }
            }
            Ok(1) => {
                if parse_u64(t[0]).is_none() {
                    return Err(ParseError::line(
                        line,
                        format!("bad colour-map index `{}` after the face", show(t[0])),
                    ));
                }
                if n_colormap == 0 {
                    first_colormap = line;
                }
                n_colormap += 1;
                if let Some(fc) = face_colors.as_mut() {
                    fc.push(WHITE);
                    n_uncolored += 1;
                }
            }
            Ok(k @ (3 | 4)) => {
                let (col, int) = parse_color(&t[..k], line)?;
                face_colors_int &= int;
                let fc = face_colors.get_or_insert_with(|| {
                    n_uncolored = f as usize;
                    let mut v = Vec::with_capacity((nf as usize).min(remaining / 8));
                    v.resize(f as usize, WHITE);
                    v
                });
                fc.push(col);
            }
            Ok(k) | Err(k) => {
                return Err(ParseError::line(
                    line,
                    format!(
                        "face line has {k} values after its {n} indices; expected none, a \
                         colour-map index, or an RGB or RGBA colour"
                    ),
                ));
            }
        }
    }
    if let Some((line, _)) = lines.next_data(None) {
        warnings.push(Warning {
            location: Location::Line(line),
            kind: WarningKind::Inconsistent,
            message: format!("data after the {nf} declared faces ignored"),
        });
    }
    warnings.extend(finite.warning("vertices", ""));
    if n_degenerate > 0 {
        warnings.push(Warning {
            location: Location::Line(first_degenerate),
            kind: WarningKind::DegenerateFace,
            message: format!("{n_degenerate} faces with fewer than 3 corners kept as given"),
        });
    }
    if n_colormap > 0 {
        warnings.push(Warning {
            location: Location::Line(first_colormap),
            kind: WarningKind::Ignored,
            message: format!("{n_colormap} face colour-map indices ignored"),
        });
    }
    if n_uncolored > 0 {
        warnings.push(Warning {
            location: Location::File,
            kind: WarningKind::Inconsistent,
            message: format!("{n_uncolored} faces without a colour given opaque white"),
        });
    }
    let a = &mut soup.attributes;
    if kind.normal {
        a.vertex_normals = Some(normals);
    }
    if kind.color {
        if vertex_colors_int && nv > 0 {
            a.scalar_types.color = Some(ScalarType::U8);
        }
        a.vertex_colors = Some(colors);
    }
    if kind.st {
        a.vertex_texcoords = Some(texcoords);
    }
    if let Some(fc) = face_colors {
        if face_colors_int {
            a.scalar_types.face_color = Some(ScalarType::U8);
        }
        a.face_colors = Some(fc);
    }
    Ok(Loaded {
        soup,
        format: Format::Off,
        encoding: Encoding::Ascii,
        warnings,
    })
}

/// Whether colours can be written as integers 0–255 and read back exactly.
fn int_colors(ty: Option<ScalarType>, colors: &[[f64; 4]]) -> bool {
    ty.is_some_and(ScalarType::is_integer)
        && colors.iter().flatten().all(|&v| {
            (0.0..=1.0).contains(&v) && ((v * 255.0).round() / 255.0).to_bits() == v.to_bits()
        })
}

/// Appends a colour as ` r g b a`, as integers or as floats that cannot be mistaken for
/// integers.
fn push_color(out: &mut Vec<u8>, c: &[f64; 4], as_int: bool) {
    for &v in c {
        out.push(b' ');
        if as_int {
            push_u64(out, (v * 255.0).round() as u64);
        } else if v.is_finite() {
            // ryu always writes a `.` or an exponent.
            out.extend_from_slice(ryu::Buffer::new().format_finite(v).as_bytes());
        } else {
            push_f64(out, v);
        }
    }
}

/// Writes the soup as OFF text (see the [module docs](self) for what is written and how).
///
/// # Errors
/// [`Error::Unsupported`] when a binary encoding is asked for (OFF is written as text only);
/// [`Error::Stream`] when writing fails.
pub fn write(w: &mut dyn Write, soup: &PolygonSoup, opts: &WriteOptions) -> Result<(), Error> {
    if !matches!(opts.encoding, None | Some(Encoding::Ascii)) {
        return Err(Error::Unsupported {
            path: None,
            format: Format::Off,
            reason: "binary OFF is not supported; OFF is written as text".into(),
        });
    }
    let a = &soup.attributes;
    let mut out = Vec::with_capacity(1 << 16);
    let normals = a.vertex_normals.as_deref();
    let colors = a.vertex_colors.as_deref();
    let texcoords = a.vertex_texcoords.as_deref();
    if texcoords.is_some() {
        out.extend_from_slice(b"ST");
    }
    if colors.is_some() {
        out.push(b'C');
    }
    if normals.is_some() {
        out.push(b'N');
    }
    out.extend_from_slice(b"OFF\n");
    // Comments after the keyword: many readers (libigl's readOFF among them) need `OFF` on
    // the first line.
    for c in &a.comments {
        for l in c.split('\n') {
            out.extend_from_slice(b"# ");
            out.extend_from_slice(l.trim_end().as_bytes());
            out.push(b'\n');
        }
    }
    push_u64(&mut out, soup.n_vertices() as u64);
    out.push(b' ');
    push_u64(&mut out, soup.n_faces() as u64);
    out.extend_from_slice(b" 0\n");
    let vc_int = colors.is_some_and(|c| int_colors(a.scalar_types.color, c));
    for (i, p) in soup.positions.iter().enumerate() {
        push_f64(&mut out, p[0]);
        for &x in &p[1..] {
            out.push(b' ');
            push_f64(&mut out, x);
        }
        if let Some(n) = normals {
            for x in n[i] {
                out.push(b' ');
                push_f64(&mut out, x);
            }
        }
        if let Some(c) = colors {
            push_color(&mut out, &c[i], vc_int);
        }
        if let Some(t) = texcoords {
            for x in t[i] {
                out.push(b' ');
                push_f64(&mut out, x);
            }
        }
        out.push(b'\n');
        if out.len() >= 1 << 16 {
            w.write_all(&out)?;
            out.clear();
        }
    }
    let face_colors = a.face_colors.as_deref();
    let fc_int = face_colors.is_some_and(|c| int_colors(a.scalar_types.face_color, c));
    for (f, p) in soup.polygons().enumerate() {
        push_u64(&mut out, p.len() as u64);
        for &i in p {
            out.push(b' ');
            push_u64(&mut out, i as u64);
        }
        if let Some(c) = face_colors {
            push_color(&mut out, &c[f], fc_int);
        }
        out.push(b'\n');
        if out.len() >= 1 << 16 {
            w.write_all(&out)?;
            out.clear();
        }
    }
    w.write_all(&out)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kw(t: &str) -> Result<(bool, bool, bool), ParseError> {
        parse_keyword(t.as_bytes(), 1).map(|k| (k.st, k.color, k.normal))
    }

    #[test]
    fn keywords() {
        assert_eq!(kw("OFF").unwrap(), (false, false, false));
        assert_eq!(kw("off").unwrap(), (false, false, false));
        assert_eq!(kw("COFF").unwrap(), (false, true, false));
        assert_eq!(kw("NOFF").unwrap(), (false, false, true));
        assert_eq!(kw("CNOFF").unwrap(), (false, true, true));
        assert_eq!(kw("NCOFF").unwrap(), (false, true, true));
        assert_eq!(kw("STCNOFF").unwrap(), (true, true, true));
        for bad in ["CCOFF", "4OFF", "nOFF", "XOFF", "OF", "PLY"] {
            assert!(kw(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn colour_rule_integers_or_floats() {
        let c = |s: &[&str]| {
            let t: Vec<&[u8]> = s.iter().map(|x| x.as_bytes()).collect();
            parse_color(&t, 1)
        };
        assert_eq!(
            c(&["255", "0", "51"]).unwrap(),
            ([1.0, 0.0, 0.2, 1.0], true)
        );
        assert_eq!(
            c(&["1", "0", "0.5", "1"]).unwrap(),
            ([1.0, 0.0, 0.5, 1.0], false)
        );
        assert_eq!(c(&["1", "1", "1e0"]).unwrap(), ([1.0; 4], false));
        assert!(c(&["256", "0", "0"]).is_err());
        assert!(c(&["1", "x", "0"]).is_err());
    }

    #[test]
    fn colours_are_written_so_that_they_read_back() {
        for (ty, c, expect_int) in [
            (Some(ScalarType::U8), [1.0, 0.0, 51.0 / 255.0, 1.0], true),
            (Some(ScalarType::U8), [0.5, 0.0, 0.0, 1.0], false),
            (None, [1.0, 0.0, 0.0, 1.0], false),
        ] {
            let as_int = int_colors(ty, &[c]);
            assert_eq!(as_int, expect_int);
            let mut out = Vec::new();
            push_color(&mut out, &c, as_int);
            let text = String::from_utf8(out).unwrap();
            let t: Vec<&[u8]> = text.split_whitespace().map(str::as_bytes).collect();
            assert_eq!(parse_color(&t, 1).unwrap(), (c, as_int), "{text}");
        }
    }

    #[test]
    fn reservations_are_capped_by_the_bytes() {
        // 10¹⁰ faces declared: above u32::MAX, an error before anything is reserved.
        let e = read(b"OFF\n3 10000000000\n", &ReadOptions::default()).unwrap_err();
        assert!(e.reason.contains("exceeds u32::MAX"), "{}", e.reason);
        // u32::MAX of each: fails at the end of the data, having reserved little.
        let e = read(
            b"OFF 4294967295 4294967295 0\n0 0 0\n",
            &ReadOptions::default(),
        )
        .unwrap_err();
        assert_eq!(e.location, Location::Line(2));
    }
}
