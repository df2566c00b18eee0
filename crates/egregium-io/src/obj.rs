//! Wavefront OBJ: reader and writer.
//!
//! # What the reader keeps
//!
//! | statement | kept as |
//! |---|---|
//! | `v x y z` | [`PolygonSoup::positions`] |
//! | `v x y z w` | positions + [`vertex_weights`](egregium_core::Attributes::vertex_weights) |
//! | `v x y z r g b` | positions + [`vertex_colors`](egregium_core::Attributes::vertex_colors), alpha 1 |
//! | `v x y z r g b a` | positions + `vertex_colors` with alpha `a` |
//! | `vt u [v [w]]` | [`corner_texcoords`](egregium_core::Attributes::corner_texcoords) values `[u, v, w]` (missing ones 0) |
//! | `vn x y z` | [`corner_normals`](egregium_core::Attributes::corner_normals) values (both: per-vertex attributes instead when they are per vertex, see below) |
//! | `f v`, `f v/vt`, `f v//vn`, `f v/vt/vn` | polygons; the `vt`/`vn` index of every corner (or [`CornerAttribute::NONE`]) |
//! | `o`, `g`, `usemtl` | [`face_objects`](egregium_core::Attributes::face_objects), [`face_groups`](egregium_core::Attributes::face_groups), [`face_materials`](egregium_core::Attributes::face_materials) |
//! | `mtllib a.mtl b.mtl` | [`material_libraries`](egregium_core::Attributes::material_libraries), one entry per file name |
//! | `#` lines before the first statement | [`comments`](egregium_core::Attributes::comments) |
//! | `t NAME nint/nfloat/nstring ARGS…` | [`subdivision_tags`](egregium_core::Attributes::subdivision_tags), in file order (OpenSubdiv's `t crease 2/1/0 V0 V1 S`, `t corner 1/1/0 V S`, `t interpolateboundary 1/0/0 MODE`, any other name) |
//! | `l`, `p`, `s`, `vp`, `cstype`, … any other statement | skipped, one [`WarningKind::Ignored`] warning per keyword (32 keywords, then one for the rest) |
//!
//! A line whose first token does not look like a keyword (an ASCII letter or `_`, then
//! letters, digits or `_`) is an error: that is binary data, UTF-16 without a byte-order
//! mark, or another format, not an OBJ statement egregium merely does not know.
//!
//! Conventions and policies:
//!
//! - **`v` lines.** 3 numbers are `x y z`, 4 are `x y z w`, 6 are `x y z r g b` (the
//!   common extension read by tinyobjloader, MeshLab, CloudCompare), 7 are `x y z r g b a`
//!   (so that RGBA colours of PLY files survive PLY → OBJ → PLY). Any other count is an
//!   error. `w` and colours together cannot be written on one line. Weights are allocated
//!   only when some line has a `w` (vertices without one get 1), colours only when some
//!   line has colours (vertices without get opaque white `[1, 1, 1, 1]`).
//! - **Indices.** 1-based. Negative indices are relative to the number of elements of that
//!   kind read *so far* (so `-1` is the last `v` above the face, also in files that
//!   interleave vertex and face blocks). Index 0, a relative index that reaches before the
//!   first element, an index ≥ `u32::MAX`, or (checked at the end of the file, so that
//!   faces may precede their vertices) a vertex index past the last `v` are errors naming a
//!   line with the bad index.
//! - **`vt` / `vn` indices past the last `vt` / `vn`** (OpenSubdiv's shapes as
//!   tinyobjloader ships them write `f 1/1/1` without `vn` lines; files whose `vn` lines were
//!   commented out): under [`Strictness::Lenient`] (default) those corners are read without
//!   that attribute ([`CornerAttribute::NONE`]) and one [`WarningKind::MissingReference`]
//!   warning per attribute gives the number of corners and the first line; under
//!   [`Strictness::Strict`] they are an error naming the line where the largest such index
//!   first appears.
//! - **Subdivision tags.** `t NAME nint/nfloat/nstring` followed by exactly that many
//!   integers, then floats, then strings (OpenSubdiv's form; ids in them are 0-based and
//!   not checked against the soup). A `t` without name or header, a header that is not three
//!   counts, an argument that is not an integer or number where one is declared, or more
//!   or fewer arguments than declared are errors naming the line. Float arguments follow
//!   the non-finite policy below.
//! - **Polygons** of any size are kept as given. Faces with 1 or 2 corners are kept and
//!   reported with one [`WarningKind::DegenerateFace`] warning (count and first line); a
//!   face with no corner is an error. A corner may omit `vt`/`vn` while others have them
//!   (`f 1/1 2 3`); such corners hold [`CornerAttribute::NONE`]. Empty slots (`1/`, `1//`)
//!   mean "no value".
//! - **Per-vertex normals and texture coordinates.** When the file has exactly as many
//!   `vn` as `v` and every corner's normal index equals its vertex index (`f 1//1 2//2 …`,
//!   or no face at all), the normals are returned as
//!   [`vertex_normals`](egregium_core::Attributes::vertex_normals) instead of corner normals;
//!   likewise `vt` become [`vertex_texcoords`](egregium_core::Attributes::vertex_texcoords)
//!   when, in addition, every `w` is 0. This is what PLY, OFF and most algorithms call
//!   per-vertex data, and what the writer produces from them.
//! - **Groups.** `o`, `g` and `usemtl` label every following face until the next statement
//!   of the same kind. A statement's name is its tokens joined by single spaces (`g a  b` is
//!   the group `a b`; a bare `g` is the group `""`). Names enter the list when the first
//!   face uses them; a label kind is `Some` only when at least one face has a label. Faces
//!   before the first statement have [`FaceLabels::NONE`].
//! - **Comments.** `#` starts a comment anywhere a token may start. Comment lines before
//!   the first statement are kept without the `#`, one following space and a trailing `\r`.
//! - **Text.** A UTF-8 byte-order mark is skipped (with a warning), UTF-16/32 is an error.
//!   CRLF line ends read like LF. A backslash immediately before a line end joins the next
//!   line (comments excepted); error line numbers are those of the line where the statement
//!   starts. Names and comments that are not UTF-8 are decoded lossily.
//! - **Non-finite numbers** (`nan`, `inf`, or a literal that overflows) in `v`, `vt`, `vn`
//!   or `t` follow [`ReadOptions::non_finite`]: an error naming the line, or kept with one
//!   [`WarningKind::NonFinite`] warning.
//! - **Memory.** Nothing is reserved beyond a fixed fraction of the input size; lines of any
//!   length and polygons of any size are handled without fixed buffers.
//!
//! # What the writer writes, and what round-trips
//!
//! The writer keeps vertex order and face order and writes every number as the shortest
//! decimal that reads back as the same `f64`, so read → write → read gives a soup equal
//! (`==`) to the first for every file the reader accepts. It writes, in this order:
//! header comments as `#` lines, one `mtllib` line per library, the `v` lines (with `w`
//! and/or colours as above), the `vt` lines, the `vn` lines, the faces, each preceded
//! by `o`/`g`/`usemtl` statements where its label differs from the previous face's, then the
//! subdivision tags in order (as OpenSubdiv places them: at the end).
//!
//! - Corner attributes are written as they are: every value in order, every corner with its
//!   own `vt`/`vn` index. Per-vertex normals / texture coordinates (from PLY, OFF) are
//!   written as one `vn`/`vt` per vertex, each corner referencing its vertex's, which the
//!   reader turns back into per-vertex data: PLY → OBJ → PLY keeps positions, polygons,
//!   vertex normals, vertex texture coordinates and RGBA vertex colours exactly.
//! - Soups with both a weight ≠ 1 and a colour ≠ opaque white on the same vertex, with both
//!   per-vertex and per-corner normals (or texture coordinates), with a face that has no
//!   label after a face that has one, or with names or file names the reader would read
//!   differently (leading, trailing or repeated white space, a token starting with `#`,
//!   white space in an `mtllib` file name, a tag name or string argument that is not one
//!   token) are refused with [`Error::Unsupported`]: OBJ cannot say that.
//! - Not stored (OBJ has no place for them) and silently dropped: face colours, extra PLY
//!   properties and elements, PLY `obj_info` lines and layout, and the declared scalar
//!   types (PLY `float` comes back as `f64`; values are unchanged).
//! - An empty soup is written as one line end (an empty file is not a valid mesh file).
//! - Hand-made soups may come back in a normalised form that compares unequal: label names
//!   are renumbered in order of first use and unused names dropped; an attribute that is
//!   present but empty (zero vertices), or labels that are all `NONE`, come back as `None`;
//!   line breaks inside a comment start a new comment, and carriage returns ending one are
//!   dropped; weights and colours together on a
//!   soup of one vertex with default values come back as weights only (each attribute needs
//!   a `v` line of its own form to be allocated on reading).

use std::collections::HashMap;
use std::io::Write;

use egregium_core::pages::{push_huge, with_huge_capacity};
use egregium_core::{Attributes, CornerAttribute, FaceLabels, SubdivisionTags};

use crate::error::{Location, STRICT_HINT, Warning, WarningKind};
use crate::text::{SpacedInts, is_space, push_f64, push_u64, show, strip_bom};
use crate::{
    Encoding, Error, Format, Loaded, NonFinite, ParseError, PolygonSoup, ReadOptions, Strictness,
    WriteOptions,
};

/// Sentinel of corner attributes and face labels.
const NONE: u32 = u32::MAX;

/// Largest accepted 1-based index: 0-based indices stay below `u32::MAX - 1`, clear of the
/// `NONE` sentinel.
const MAX_INDEX: u64 = u32::MAX as u64 - 1;

/// Distinct keywords of skipped statements reported one by one; the rest share a warning.
const MAX_IGNORED_KINDS: usize = 32;

/// Reads an OBJ file from bytes. See the [module documentation](self) for what is kept and
/// the policies.
///
/// # Errors
/// A [`ParseError`] at the 1-based line of the offending statement: malformed numbers or
/// index tokens, a wrong number of values on `v`/`vt`/`vn`, an index that is 0, out of range
/// (`vt`/`vn` past the end: under [`Strictness::Strict`] only) or ≥ `u32::MAX`, a face
/// without corners, a malformed `t` tag, a line that is not an OBJ statement, non-finite
/// numbers under [`NonFinite::Reject`]. UTF-16/32 text is an error at byte 0.
pub fn read(bytes: &[u8], opts: &ReadOptions) -> Result<Loaded, ParseError> {
    let mut warnings = Vec::new();
    let body = strip_bom(bytes, &mut warnings)?;
    let mut p = Parser::new(body, opts.non_finite, opts.strictness);
    p.run()?;
    p.finish(warnings)
}

/// How a kind of indexed element (v, vt, vn) is named in messages.
#[derive(Clone, Copy)]
enum Kind {
    Vertex,
    Tex,
    Normal,
}

impl Kind {
    fn what(self) -> &'static str {
        match self {
            Self::Vertex => "vertex",
            Self::Tex => "texture coordinate",
            Self::Normal => "normal",
        }
    }

    fn keyword(self) -> &'static str {
        match self {
            Self::Vertex => "v",
            Self::Tex => "vt",
            Self::Normal => "vn",
        }
    }
}

/// The largest positive index of one kind seen so far and the first line it appeared on
/// (checked against the final count at the end of the file).
#[derive(Default, Clone, Copy)]
struct MaxRef {
    index: u64,
    line: u64,
}

/// Forward references of one attribute kind (`vt` or `vn`): each corner index that was past
/// the elements read so far and larger than every earlier such index, with its line.
///
/// Only these can point past the end of the file, and the first of them above the final
/// count is the first corner that does (every earlier forward reference is smaller), so the
/// lenient reader finds the line to report without keeping a line per corner. The list is
/// empty in files that define `vt` / `vn` before their faces, as writers do.
#[derive(Default)]
struct ForwardRefs(Vec<(u64, u64)>);

impl ForwardRefs {
    /// Records a positive `index` on `line`, `count` elements having been read.
    #[inline]
    fn note(&mut self, index: u64, count: usize, line: u64) {
        if index > count as u64 && self.0.last().is_none_or(|&(i, _)| index > i) {
            self.0.push((index, line));
        }
    }

    /// The first line with an index above `count`.
    fn first_past(&self, count: usize) -> Option<u64> {
        self.0
            .iter()
            .find(|&&(i, _)| i > count as u64)
            .map(|&(_, line)| line)
    }
}

/// State of one kind of face label (`o`, `g` or `usemtl`).
#[derive(Default)]
struct LabelState {
    names: Vec<String>,
    lookup: HashMap<String, u32>,
    labels: Option<Vec<u32>>,
    current: u32,
    pending: Option<String>,
}

impl LabelState {
    fn new() -> Self {
        Self {
            current: NONE,
            ..Self::default()
        }
    }

    /// Labels one more face, given the number of faces before it.
    fn assign(&mut self, n_faces_before: usize) {
        if let Some(name) = self.pending.take() {
            let next = self.names.len() as u32;
            self.current = *self.lookup.entry(name).or_insert_with_key(|k| {
                self.names.push(k.clone());
                next
            });
        }
        match &mut self.labels {
            Some(l) => l.push(self.current),
            None if self.current != NONE => {
                let mut l = vec![NONE; n_faces_before];
                l.push(self.current);
                self.labels = Some(l);
            }
            None => {}
        }
    }

    fn into_labels(self) -> Option<FaceLabels> {
        self.labels.map(|labels| FaceLabels {
            names: self.names,
            labels,
        })
    }
}

/// A count of events and the first line they happened on (for summary warnings).
#[derive(Default, Clone, Copy)]
struct Tally {
    count: u64,
    first_line: u64,
}

impl Tally {
    fn add(&mut self, line: u64) {
        if self.count == 0 {
            self.first_line = line;
        }
        self.count += 1;
    }
}

/// The OBJ lexer and the soup being built. A dedicated lexer rather than
/// [`text::Cursor`](crate::text) because OBJ needs line continuations inside statements and
/// `#` comments after them; it shares the number parsing and white-space rules.
struct Parser<'a> {
    b: &'a [u8],
    pos: usize,
    /// 1-based line of `pos`.
    line: u64,
    /// 1-based line where the current statement started (used in messages).
    stmt: u64,
    non_finite: NonFinite,
    strictness: Strictness,
    in_header: bool,

    positions: Vec<[f64; 3]>,
    weights: Option<Vec<f64>>,
    colors: Option<Vec<[f64; 4]>>,
    texcoords: Option<Vec<[f64; 3]>>,
    normals: Option<Vec<[f64; 3]>>,
    indices: Vec<u32>,
    offsets: Vec<u32>,
    tex_corners: Option<Vec<u32>>,
    normal_corners: Option<Vec<u32>>,
    max_ref: [MaxRef; 3],
    /// Forward references of `vt` (0) and `vn` (1), kept under [`Strictness::Lenient`].
    forward: [ForwardRefs; 2],
    tags: SubdivisionTags,
    /// Scratch arguments of the `t` statement being read.
    tag_ints: Vec<i64>,
    tag_floats: Vec<f64>,

    labels_active: bool,
    objects: LabelState,
    groups: LabelState,
    materials: LabelState,
    libraries: Vec<String>,
    comments: Vec<String>,

    degenerate: Tally,
    non_finite_seen: Tally,
    ignored: Vec<(String, Tally)>,
    ignored_other: Tally,
}

impl<'a> Parser<'a> {
    fn new(b: &'a [u8], non_finite: NonFinite, strictness: Strictness) -> Self {
        // Estimates only, bounded by a fraction of the input (together < 0.85 × its size):
        // typical triangle meshes (F ≈ 2V, ~30 bytes per `v`, ~22 per `f`) have ~75 bytes
        // per vertex, ~12 per corner, ~37 per face. Excess capacity is released at the end.
        let n = b.len();
        Self {
            b,
            pos: 0,
            line: 1,
            stmt: 1,
            non_finite,
            strictness,
            in_header: true,
            positions: with_huge_capacity(n / 64),
            weights: None,
            colors: None,
            texcoords: None,
            normals: None,
            indices: with_huge_capacity(n / 12),
            offsets: {
                let mut o = with_huge_capacity(n / 32 + 1);
                o.push(0);
                o
            },
            tex_corners: None,
            normal_corners: None,
            max_ref: [MaxRef::default(); 3],
            forward: [ForwardRefs::default(), ForwardRefs::default()],
            tags: SubdivisionTags::default(),
            tag_ints: Vec::new(),
            tag_floats: Vec::new(),
            labels_active: false,
            objects: LabelState::new(),
            groups: LabelState::new(),
            materials: LabelState::new(),
            libraries: Vec::new(),
            comments: Vec::new(),
            degenerate: Tally::default(),
            non_finite_seen: Tally::default(),
            ignored: Vec::new(),
            ignored_other: Tally::default(),
        }
    }

    fn err(&self, reason: impl Into<String>) -> ParseError {
        ParseError::line(self.stmt, reason)
    }

    /// Length of a line continuation starting at the backslash at `p` (`\` + LF, `\` + CRLF,
    /// or `\` as the last byte of the file), if it is one.
    #[inline]
    fn continuation(&self, p: usize) -> Option<usize> {
        match self.b.get(p + 1) {
            Some(b'\n') => Some(2),
            Some(b'\r') if self.b.get(p + 2) == Some(&b'\n') => Some(3),
            None => Some(1),
            _ => None,
        }
    }

    /// Whether a token ends before `p`: white space, line end, end of file or a continuation.
    #[inline]
    fn is_delim(&self, p: usize) -> bool {
        match self.b.get(p) {
            None => true,
            Some(&c) => is_space(c) || c == b'\n' || (c == b'\\' && self.continuation(p).is_some()),
        }
    }

    /// Skips blanks and line continuations (not line ends).
    #[inline]
    fn skip_ws(&mut self) {
        loop {
            while self.pos < self.b.len() && is_space(self.b[self.pos]) {
                self.pos += 1;
            }
            if self.pos < self.b.len()
                && self.b[self.pos] == b'\\'
                && let Some(k) = self.continuation(self.pos)
            {
                self.pos += k;
                if k > 1 {
                    self.line += 1;
                }
                continue;
            }
            return;
        }
    }

    /// Whether the statement ends here (end of file, line end or a comment); call after
    /// [`skip_ws`](Self::skip_ws).
    #[inline]
    fn at_stmt_end(&self) -> bool {
        match self.b.get(self.pos) {
            None => true,
            Some(&c) => c == b'\n' || c == b'#',
        }
    }

    /// Moves past the end of the current line (and its comment, if at one).
    #[inline]
    fn next_line(&mut self) {
        match memchr::memchr(b'\n', &self.b[self.pos..]) {
            Some(i) => {
                self.pos += i + 1;
                self.line += 1;
            }
            None => self.pos = self.b.len(),
        }
    }

    /// The token at `pos` (for messages), without moving.
    fn token_here(&self) -> &'a [u8] {
        let mut e = self.pos;
        while e < self.b.len() && !self.is_delim(e) {
            e += 1;
        }
        &self.b[self.pos..e.max(self.pos + 1).min(self.b.len())]
    }

    /// The next token of the statement, if any.
    fn token(&mut self) -> Option<&'a [u8]> {
        self.skip_ws();
        if self.at_stmt_end() {
            return None;
        }
        let s = self.pos;
        while !self.is_delim(self.pos) {
            self.pos += 1;
        }
        Some(&self.b[s..self.pos])
    }

    /// Skips the rest of a statement, continuations included.
    fn skip_stmt(&mut self) {
        while self.token().is_some() {}
        self.next_line();
    }

    /// Parses a number token (correctly rounded).
    #[inline]
    fn number(&mut self, what: &str) -> Result<f64, ParseError> {
        match fast_float2::parse_partial::<f64, _>(&self.b[self.pos..]) {
            Ok((x, k)) if k > 0 && self.is_delim(self.pos + k) => {
                self.pos += k;
                Ok(x)
            }
            _ => Err(self.err(format!("bad {what} `{}`", show(self.token_here())))),
        }
    }

    /// Up to `N` numbers up to the end of the statement; returns how many there were, or an
    /// error when there are more.
    #[inline]
    fn numbers<const N: usize>(
        &mut self,
        out: &mut [f64; N],
        keyword: &str,
    ) -> Result<usize, ParseError> {
        let mut n = 0;
        loop {
            self.skip_ws();
            if self.at_stmt_end() {
                break;
            }
            if n == N {
                return Err(self.err(format!(
                    "`{keyword}` has more than {N} numbers (at `{}`)",
                    show(self.token_here())
                )));
            }
            out[n] = self.number("number")?;
            n += 1;
        }
        self.check_finite(&out[..n], keyword)?;
        self.next_line();
        Ok(n)
    }

    /// Applies the non-finite policy to the numbers of one statement.
    fn check_finite(&mut self, x: &[f64], keyword: &str) -> Result<(), ParseError> {
        if x.iter().all(|x| x.is_finite()) {
            return Ok(());
        }
        match self.non_finite {
            NonFinite::Reject => Err(self.err(format!(
                "non-finite number (NaN or infinity) in `{keyword}`{}",
                crate::error::KEEP_HINT
            ))),
            NonFinite::Keep => {
                self.non_finite_seen.add(self.stmt);
                Ok(())
            }
        }
    }

    fn run(&mut self) -> Result<(), ParseError> {
        while self.pos < self.b.len() {
            self.skip_ws();
            self.stmt = self.line;
            let Some(&c) = self.b.get(self.pos) else {
                break;
            };
            match c {
                b'\n' => {
                    self.pos += 1;
                    self.line += 1;
                    continue;
                }
                b'#' => {
                    self.comment();
                    continue;
                }
                // Fast paths for the bulk of large files: `v x y z` and `f a b c …` with
                // plain positive indices. Anything unusual falls back to the general path,
                // which re-reads the statement from its start.
                b'v' if self.b.get(self.pos + 1) == Some(&b' ') => {
                    self.in_header = false;
                    if self.fast_vertex() {
                        continue;
                    }
                }
                b'f' if self.b.get(self.pos + 1) == Some(&b' ') => {
                    self.in_header = false;
                    if self.fast_face() {
                        continue;
                    }
                }
                _ => {}
            }
            let kw = self.token().unwrap_or_default();
            self.in_header = false;
            match kw {
                b"v" => self.vertex()?,
                b"f" => self.face()?,
                b"vt" => self.texcoord()?,
                b"vn" => self.normal()?,
                b"o" | b"g" | b"usemtl" => self.label(kw)?,
                b"mtllib" => self.mtllib(),
                b"t" => self.tag()?,
                _ => self.ignore(kw)?,
            }
        }
        Ok(())
    }

    /// Moves past the line end at `p` (a `\n`, or the end of the file).
    #[inline]
    fn finish_line_at(&mut self, p: usize) {
        if p < self.b.len() {
            self.pos = p + 1;
            self.line += 1;
        } else {
            self.pos = p;
        }
    }

    /// `v x y z` with single-line plain syntax and finite numbers, no weights or colours
    /// seen so far; returns `false` (having changed nothing) for anything else.
    #[inline]
    fn fast_vertex(&mut self) -> bool {
        if self.weights.is_some()
            || self.colors.is_some()
            || self.positions.len() as u64 >= MAX_INDEX
        {
            return false;
        }
        let b = self.b;
        let mut p = self.pos + 2;
        let mut xyz = [0.0; 3];
        for x in &mut xyz {
            while p < b.len() && b[p] == b' ' {
                p += 1;
            }
            match fast_float2::parse_partial::<f64, _>(&b[p..]) {
                Ok((v, n)) if n > 0 => {
                    *x = v;
                    p += n;
                }
                _ => return false,
            }
            if p < b.len() && !matches!(b[p], b' ' | b'\n' | b'\r') {
                return false;
            }
        }
        while p < b.len() && b[p] == b' ' {
            p += 1;
        }
        if p < b.len() && b[p] == b'\r' {
            p += 1;
        }
        if (p < b.len() && b[p] != b'\n') || !xyz.iter().all(|x| x.is_finite()) {
            return false;
        }
        push_huge(&mut self.positions, xyz);
        self.finish_line_at(p);
        true
    }

    /// `f a b c …` with plain positive indices of at most 9 digits on one line; returns
    /// `false` (having changed nothing) for anything else.
    #[inline]
    fn fast_face(&mut self) -> bool {
        let b = self.b;
        let mut p = self.pos + 2;
        let start = self.indices.len();
        let mut max = self.max_ref[Kind::Vertex as usize].index;
        loop {
            while p < b.len() && b[p] == b' ' {
                p += 1;
            }
            if p >= b.len() || b[p] == b'\n' {
                break;
            }
            if b[p] == b'\r' && b.get(p + 1) == Some(&b'\n') {
                p += 1;
                break;
            }
            let s = p;
            let mut v: u64 = 0;
            while p < b.len() {
                let d = b[p].wrapping_sub(b'0');
                if d > 9 {
                    break;
                }
                v = v.wrapping_mul(10).wrapping_add(d as u64);
                p += 1;
            }
            if p == s
                || p - s > 9
                || v == 0
                || (p < b.len() && !matches!(b[p], b' ' | b'\n' | b'\r'))
            {
                self.indices.truncate(start);
                return false;
            }
            max = max.max(v);
            push_huge(&mut self.indices, (v - 1) as u32);
        }
        let n = self.indices.len() - start;
        let Ok(end) = u32::try_from(self.indices.len()) else {
            self.indices.truncate(start);
            return false;
        };
        if n == 0 {
            return false;
        }
        if n < 3 {
            self.degenerate.add(self.stmt);
        }
        let m = &mut self.max_ref[Kind::Vertex as usize];
        if max > m.index {
            *m = MaxRef {
                index: max,
                line: self.stmt,
            };
        }
        for col in [&mut self.tex_corners, &mut self.normal_corners]
            .into_iter()
            .flatten()
        {
            col.resize(col.len() + n, NONE);
        }
        if self.labels_active {
            let n_faces = self.offsets.len() - 1;
            self.objects.assign(n_faces);
            self.groups.assign(n_faces);
            self.materials.assign(n_faces);
        }
        push_huge(&mut self.offsets, end);
        self.finish_line_at(p);
        true
    }

    fn comment(&mut self) {
        let start = self.pos + 1;
        self.next_line();
        if !self.in_header {
            return;
        }
        let mut end = self.pos;
        if end > start && self.b[end - 1] == b'\n' {
            end -= 1;
        }
        let mut t = &self.b[start.min(end)..end];
        // Every trailing CR goes, not just CRLF's: the writer ends each line with LF, so a
        // kept CR would read back as part of a CRLF and the text would not be a fixed point.
        while let Some(rest) = t.strip_suffix(b"\r") {
            t = rest;
        }
        t = t.strip_prefix(b" ").unwrap_or(t);
        self.comments.push(String::from_utf8_lossy(t).into_owned());
    }

    fn vertex(&mut self) -> Result<(), ParseError> {
        let mut v = [0.0; 7];
        let n = self.numbers(&mut v, "v")?;
        if self.positions.len() as u64 >= MAX_INDEX {
            return Err(self.err("more than u32::MAX - 2 vertices"));
        }
        let i = self.positions.len();
        match n {
            3 => {}
            4 => {
                self.weights.get_or_insert_with(|| vec![1.0; i]).push(v[3]);
            }
            6 | 7 => {
                let a = if n == 7 { v[6] } else { 1.0 };
                self.colors
                    .get_or_insert_with(|| vec![[1.0; 4]; i])
                    .push([v[3], v[4], v[5], a]);
            }
            _ => {
                return Err(self.err(format!(
                    "`v` needs 3 (x y z), 4 (x y z w), 6 (x y z r g b) or 7 (x y z r g b a) numbers, found {n}"
                )));
            }
        }
        push_huge(&mut self.positions, [v[0], v[1], v[2]]);
        if n != 4
            && let Some(w) = &mut self.weights
        {
            w.push(1.0);
        }
        if n < 6
            && let Some(c) = &mut self.colors
        {
            c.push([1.0; 4]);
        }
        Ok(())
    }

    fn texcoord(&mut self) -> Result<(), ParseError> {
        let mut t = [0.0; 3];
        let n = self.numbers(&mut t, "vt")?;
        if n == 0 {
            return Err(self.err("`vt` needs 1 to 3 numbers (u [v [w]]), found none"));
        }
        let values = self.texcoords.get_or_insert_with(Vec::new);
        if values.len() as u64 >= MAX_INDEX {
            return Err(self.err("more than u32::MAX - 2 `vt`"));
        }
        values.push(t);
        if self.tex_corners.is_none() {
            self.tex_corners = Some(vec![NONE; self.indices.len()]);
        }
        Ok(())
    }

    fn normal(&mut self) -> Result<(), ParseError> {
        let mut t = [0.0; 3];
        let n = self.numbers(&mut t, "vn")?;
        if n != 3 {
            return Err(self.err(format!("`vn` needs 3 numbers, found {n}")));
        }
        let values = self.normals.get_or_insert_with(Vec::new);
        if values.len() as u64 >= MAX_INDEX {
            return Err(self.err("more than u32::MAX - 2 `vn`"));
        }
        values.push(t);
        if self.normal_corners.is_none() {
            self.normal_corners = Some(vec![NONE; self.indices.len()]);
        }
        Ok(())
    }

    /// Parses an integer index token (optional sign, digits), saturating on overflow.
    #[inline]
    fn raw_index(&mut self, kind: Kind) -> Result<i64, ParseError> {
        let b = self.b;
        let mut p = self.pos;
        let neg = match b.get(p) {
            Some(b'-') => {
                p += 1;
                true
            }
            Some(b'+') => {
                p += 1;
                false
            }
            _ => false,
        };
        let s = p;
        let mut v: u64 = 0;
        while let Some(&c) = b.get(p) {
            let d = c.wrapping_sub(b'0');
            if d > 9 {
                break;
            }
            v = v.saturating_mul(10).saturating_add(d as u64);
            p += 1;
        }
        if p == s {
            return Err(self.err(format!(
                "bad {} index in face corner `{}`",
                kind.what(),
                show(self.corner_token())
            )));
        }
        self.pos = p;
        let v = v.min(1 << 40) as i64;
        Ok(if neg { -v } else { v })
    }

    /// The whole corner token around `pos`, for messages.
    fn corner_token(&self) -> &'a [u8] {
        let mut s = self.pos.min(self.b.len());
        while s > 0 && !self.is_delim(s - 1) {
            s -= 1;
        }
        let mut e = self.pos;
        while e < self.b.len() && !self.is_delim(e) {
            e += 1;
        }
        &self.b[s..e.max(s)]
    }

    /// Resolves a 1-based or relative index against the `count` elements read so far.
    #[inline]
    fn resolve(&mut self, raw: i64, count: usize, kind: Kind) -> Result<u32, ParseError> {
        if raw > 0 {
            let r = raw as u64;
            if r > MAX_INDEX {
                return Err(self.err(format!(
                    "{} index {r} is too large (indices must be below {})",
                    kind.what(),
                    u32::MAX
                )));
            }
            let m = &mut self.max_ref[kind as usize];
            if r > m.index {
                *m = MaxRef {
                    index: r,
                    line: self.stmt,
                };
            }
            if self.strictness == Strictness::Lenient {
                match kind {
                    Kind::Vertex => {}
                    Kind::Tex => self.forward[0].note(r, count, self.stmt),
                    Kind::Normal => self.forward[1].note(r, count, self.stmt),
                }
            }
            Ok((r - 1) as u32)
        } else if raw < 0 {
            let k = raw.unsigned_abs();
            if k > count as u64 {
                return Err(self.err(format!(
                    "relative {} index {raw} reaches before the first `{}` ({count} read so far)",
                    kind.what(),
                    kind.keyword()
                )));
            }
            Ok((count as u64 - k) as u32)
        } else {
            Err(self.err(format!("{} index 0 (OBJ indices start at 1)", kind.what())))
        }
    }

    /// One face corner: `v`, `v/vt`, `v//vn` or `v/vt/vn`.
    #[inline]
    fn corner(&mut self) -> Result<(), ParseError> {
        let raw = self.raw_index(Kind::Vertex)?;
        let v = self.resolve(raw, self.positions.len(), Kind::Vertex)?;
        let mut t = NONE;
        let mut n = NONE;
        if self.b.get(self.pos) == Some(&b'/') {
            self.pos += 1;
            if self.b.get(self.pos) != Some(&b'/') && !self.is_delim(self.pos) {
                let raw = self.raw_index(Kind::Tex)?;
                let count = self.texcoords.as_ref().map_or(0, Vec::len);
                t = self.resolve(raw, count, Kind::Tex)?;
            }
            if self.b.get(self.pos) == Some(&b'/') {
                self.pos += 1;
                if !self.is_delim(self.pos) {
                    let raw = self.raw_index(Kind::Normal)?;
                    let count = self.normals.as_ref().map_or(0, Vec::len);
                    n = self.resolve(raw, count, Kind::Normal)?;
                }
            }
        }
        if !self.is_delim(self.pos) {
            return Err(self.err(format!(
                "bad face corner `{}` (expected v, v/vt, v//vn or v/vt/vn)",
                show(self.corner_token())
            )));
        }
        let before = self.indices.len();
        push_huge(&mut self.indices, v);
        push_corner(&mut self.tex_corners, t, before);
        push_corner(&mut self.normal_corners, n, before);
        Ok(())
    }

    fn face(&mut self) -> Result<(), ParseError> {
        let start = self.indices.len();
        loop {
            self.skip_ws();
            if self.at_stmt_end() {
                break;
            }
            self.corner()?;
        }
        let n = self.indices.len() - start;
        if n == 0 {
            return Err(self.err("face without corners"));
        }
        if n < 3 {
            self.degenerate.add(self.stmt);
        }
        let end = u32::try_from(self.indices.len())
            .map_err(|_| self.err("more than u32::MAX face corners in the file"))?;
        if self.labels_active {
            let n_faces = self.offsets.len() - 1;
            self.objects.assign(n_faces);
            self.groups.assign(n_faces);
            self.materials.assign(n_faces);
        }
        push_huge(&mut self.offsets, end);
        self.next_line();
        Ok(())
    }

    /// The rest of the statement as a name: tokens joined by single spaces.
    fn name(&mut self) -> String {
        let mut s = Vec::new();
        while let Some(t) = self.token() {
            if !s.is_empty() {
                s.push(b' ');
            }
            s.extend_from_slice(t);
        }
        self.next_line();
        String::from_utf8_lossy(&s).into_owned()
    }

    fn label(&mut self, kw: &[u8]) -> Result<(), ParseError> {
        let name = self.name();
        let state = match kw {
            b"o" => &mut self.objects,
            b"g" => &mut self.groups,
            _ => &mut self.materials,
        };
        state.pending = Some(name);
        self.labels_active = true;
        Ok(())
    }

    fn mtllib(&mut self) {
        while let Some(t) = self.token() {
            self.libraries.push(String::from_utf8_lossy(t).into_owned());
        }
        self.next_line();
    }

    /// A subdivision tag in OpenSubdiv's form, `t NAME nint/nfloat/nstring ARGS…`: exactly
    /// the declared numbers of integer, float and string arguments, in that order.
    fn tag(&mut self) -> Result<(), ParseError> {
        const FORM: &str = "OpenSubdiv's form is `t NAME nint/nfloat/nstring ARGS…`, e.g. `t crease 2/1/0 0 1 2.5`";
        let Some(name) = self.token() else {
            return Err(self.err(format!("`t` without a tag name ({FORM})")));
        };
        let name = String::from_utf8_lossy(name);
        let Some(head) = self.token() else {
            return Err(self.err(format!(
                "`t {name}` has no nint/nfloat/nstring header ({FORM})"
            )));
        };
        let counts: Vec<Option<u64>> = head.split(|&c| c == b'/').map(parse_count).collect();
        let [Some(n_int), Some(n_float), Some(n_string)] = counts[..] else {
            return Err(self.err(format!(
                "`t {name}`: bad argument header `{}` (expected three counts nint/nfloat/nstring; {FORM})",
                show(head)
            )));
        };
        let header = format!("`t {name} {n_int}/{n_float}/{n_string}`");
        // Arguments are read until the declared count or the end of the statement, so a
        // huge declared count reserves nothing.
        let mut ints = std::mem::take(&mut self.tag_ints);
        let mut floats = std::mem::take(&mut self.tag_floats);
        ints.clear();
        floats.clear();
        let result = (|| {
            let missing = |p: &Self, what: &str, n: u64, found: usize| {
                p.err(format!(
                    "{header} declares {n} {what} argument(s), the line has {found}"
                ))
            };
            while (ints.len() as u64) < n_int {
                let Some(t) = self.token() else {
                    return Err(missing(self, "integer", n_int, ints.len()));
                };
                let v = parse_int(t).ok_or_else(|| {
                    self.err(format!(
                        "{header}: bad integer argument `{}` (integer {} of {n_int})",
                        show(t),
                        ints.len() + 1
                    ))
                })?;
                ints.push(v);
            }
            while (floats.len() as u64) < n_float {
                self.skip_ws();
                if self.at_stmt_end() {
                    return Err(missing(self, "float", n_float, floats.len()));
                }
                floats.push(self.number("float argument")?);
            }
            self.check_finite(&floats, "t")?;
            // The strings are counted first and read again to be stored, so that no list
            // of them is built (a line of many short strings would cost far more than its
            // bytes).
            let (pos, line) = (self.pos, self.line);
            let mut found = 0u64;
            while found < n_string {
                if self.token().is_none() {
                    return Err(missing(self, "string", n_string, found as usize));
                }
                found += 1;
            }
            if let Some(t) = self.token() {
                return Err(self.err(format!(
                    "{header} has more arguments than its header declares (at `{}`)",
                    show(t)
                )));
            }
            (self.pos, self.line) = (pos, line);
            let mut tags = std::mem::take(&mut self.tags);
            let strings =
                (0..n_string).map(|_| String::from_utf8_lossy(self.token().unwrap_or_default()));
            tags.push_from(&name, &ints, &floats, strings);
            self.tags = tags;
            self.skip_stmt();
            Ok(())
        })();
        self.tag_ints = ints;
        self.tag_floats = floats;
        result
    }

    /// Skips a statement egregium does not keep; fails on lines that are no statement.
    fn ignore(&mut self, kw: &[u8]) -> Result<(), ParseError> {
        let plausible = kw.len() <= 64
            && kw
                .first()
                .is_some_and(|c| c.is_ascii_alphabetic() || *c == b'_')
            && kw.iter().all(|c| c.is_ascii_alphanumeric() || *c == b'_');
        if !plausible {
            return Err(self.err(format!("not an OBJ statement: `{}`", show(kw))));
        }
        let line = self.stmt;
        if let Some((_, t)) = self.ignored.iter_mut().find(|(k, _)| k.as_bytes() == kw) {
            t.add(line);
        } else if self.ignored.len() < MAX_IGNORED_KINDS {
            let mut t = Tally::default();
            t.add(line);
            self.ignored
                .push((String::from_utf8_lossy(kw).into_owned(), t));
        } else {
            self.ignored_other.add(line);
        }
        self.skip_stmt();
        Ok(())
    }

    fn finish(mut self, mut warnings: Vec<Warning>) -> Result<Loaded, ParseError> {
        let counts = [
            self.positions.len(),
            self.texcoords.as_ref().map_or(0, Vec::len),
            self.normals.as_ref().map_or(0, Vec::len),
        ];
        let kinds = [Kind::Vertex, Kind::Tex, Kind::Normal];
        // A vertex index past the last `v` is always an error: there is no geometry to keep.
        // Texture coordinate and normal indices past the end are one under Strict only.
        let fatal = |k: usize| k == 0 || self.strictness == Strictness::Strict;
        let bad = (0..3)
            .filter(|&k| fatal(k) && self.max_ref[k].index > counts[k] as u64)
            .min_by_key(|&k| self.max_ref[k].line);
        if let Some(k) = bad {
            let m = self.max_ref[k];
            return Err(ParseError::line(
                m.line,
                format!(
                    "{} index {} is past the last `{}` (the file has {})",
                    kinds[k].what(),
                    m.index,
                    kinds[k].keyword(),
                    counts[k]
                ),
            ));
        }

        let mut notes = Vec::new();
        for (k, kind) in [(1, Kind::Tex), (2, Kind::Normal)] {
            if self.max_ref[k].index <= counts[k] as u64 {
                continue;
            }
            let column = if k == 1 {
                &mut self.tex_corners
            } else {
                &mut self.normal_corners
            };
            let mut dropped = 0u64;
            for c in column.iter_mut().flatten() {
                if *c != NONE && *c as usize >= counts[k] {
                    *c = NONE;
                    dropped += 1;
                }
            }
            let line = self.forward[k - 1]
                .first_past(counts[k])
                .unwrap_or(self.max_ref[k].line);
            notes.push((
                line,
                WarningKind::MissingReference,
                format!(
                    "{dropped} face corner(s) refer to a {} past the last `{}` (the file has {}): read without one{STRICT_HINT}",
                    kind.what(),
                    kind.keyword(),
                    counts[k]
                ),
            ));
        }
        if self.degenerate.count > 0 {
            notes.push((
                self.degenerate.first_line,
                WarningKind::DegenerateFace,
                format!(
                    "{} face(s) with fewer than 3 corners kept as given",
                    self.degenerate.count
                ),
            ));
        }
        if self.non_finite_seen.count > 0 {
            notes.push((
                self.non_finite_seen.first_line,
                WarningKind::NonFinite,
                format!(
                    "{} statement(s) with NaN or infinite numbers kept",
                    self.non_finite_seen.count
                ),
            ));
        }
        for (kw, t) in &self.ignored {
            notes.push((
                t.first_line,
                WarningKind::Ignored,
                format!("{} `{kw}` statement(s) skipped", t.count),
            ));
        }
        if self.ignored_other.count > 0 {
            notes.push((
                self.ignored_other.first_line,
                WarningKind::Ignored,
                format!(
                    "{} statement(s) of further unknown kinds skipped",
                    self.ignored_other.count
                ),
            ));
        }
        notes.sort_by_key(|n| n.0);
        warnings.extend(notes.into_iter().map(|(line, kind, message)| Warning {
            location: Location::Line(line),
            kind,
            message,
        }));

        let n_v = self.positions.len();
        let mut positions = self.positions;
        let mut indices = self.indices;
        let mut offsets = self.offsets;
        shrink(&mut positions);
        shrink(&mut indices);
        shrink(&mut offsets);
        let per_vertex = |corners: &[u32], n_values: usize| {
            n_values == n_v && corners.iter().zip(&indices).all(|(c, v)| c == v)
        };
        let mut attributes = Attributes {
            vertex_weights: self.weights,
            vertex_colors: self.colors,
            material_libraries: self.libraries,
            comments: self.comments,
            face_objects: self.objects.into_labels(),
            face_groups: self.groups.into_labels(),
            face_materials: self.materials.into_labels(),
            subdivision_tags: self.tags,
            ..Attributes::default()
        };
        if let (Some(values), Some(corners)) = (self.normals, self.normal_corners) {
            if per_vertex(&corners, values.len()) {
                attributes.vertex_normals = Some(values);
            } else {
                attributes.corner_normals = Some(CornerAttribute { values, corners });
            }
        }
        if let (Some(values), Some(corners)) = (self.texcoords, self.tex_corners) {
            if per_vertex(&corners, values.len()) && values.iter().all(|t| t[2].to_bits() == 0) {
                attributes.vertex_texcoords = Some(values.iter().map(|t| [t[0], t[1]]).collect());
            } else {
                attributes.corner_texcoords = Some(CornerAttribute { values, corners });
            }
        }
        Ok(Loaded {
            soup: PolygonSoup {
                positions,
                indices,
                offsets,
                attributes,
            },
            format: Format::Obj,
            encoding: Encoding::Ascii,
            warnings,
        })
    }
}

/// A count of a `t` header: decimal digits only (so `-1` or `+1` is no count).
fn parse_count(t: &[u8]) -> Option<u64> {
    if t.is_empty() || !t.iter().all(u8::is_ascii_digit) {
        return None;
    }
    crate::text::parse_u64(t)
}

/// An integer argument of a `t` statement: optional sign, then decimal digits, within `i64`.
fn parse_int(t: &[u8]) -> Option<i64> {
    let (neg, digits) = match t.first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    if digits.is_empty() || !digits.iter().all(u8::is_ascii_digit) {
        return None;
    }
    let mut v: i64 = 0;
    for &d in digits {
        let d = i64::from(d - b'0');
        v = v.checked_mul(10).and_then(|v| {
            if neg {
                v.checked_sub(d)
            } else {
                v.checked_add(d)
            }
        })?;
    }
    Some(v)
}

/// Releases the capacity that the up-front estimate left unused, when it matters.
fn shrink<T>(v: &mut Vec<T>) {
    if v.capacity() - v.len() > v.len() / 4 + 4096 {
        v.shrink_to_fit();
    }
}

/// Pushes one corner's attribute index, allocating the column (all `NONE` so far) when the
/// first value arrives.
#[inline]
fn push_corner(col: &mut Option<Vec<u32>>, i: u32, before: usize) {
    match col {
        Some(c) => c.push(i),
        None if i != NONE => {
            let mut c = vec![NONE; before];
            c.push(i);
            *col = Some(c);
        }
        None => {}
    }
}

// ---------------------------------------------------------------------------------------
// Writer

/// Bytes collected before they are handed to the stream.
const CHUNK: usize = 1 << 20;

/// Writes a soup as OBJ text, keeping vertex and face order, numbers as shortest
/// round-trip decimals. See the [module documentation](self) for what is written and what
/// round-trips exactly.
///
/// # Errors
/// [`Error::Unsupported`] when the soup is invalid, `opts.encoding` asks for binary, or the
/// soup holds what OBJ cannot say (a face without corners, a vertex with both a weight and
/// a colour, both per-vertex and per-corner normals or texture coordinates, a face without
/// label after a labelled one, names the reader would read differently); [`Error::Stream`]
/// when writing fails.
pub fn write(w: &mut dyn Write, soup: &PolygonSoup, opts: &WriteOptions) -> Result<(), Error> {
    let unsupported = |reason: String| Error::Unsupported {
        path: None,
        format: Format::Obj,
        reason,
    };
    if matches!(
        opts.encoding,
        Some(Encoding::BinaryLittleEndian | Encoding::BinaryBigEndian)
    ) {
        return Err(unsupported("OBJ is a text format only".into()));
    }
    soup.validate().map_err(|e| unsupported(e.to_string()))?;
    if let Some(f) = soup.offsets.windows(2).position(|w| w[0] == w[1]) {
        // A bare `f` line is an error to every OBJ reader, this one included.
        return Err(unsupported(format!(
            "face {f} has no corner; OBJ cannot store an empty face"
        )));
    }
    let a = &soup.attributes;
    if a.vertex_normals.is_some() && a.corner_normals.is_some() {
        return Err(unsupported(
            "the soup has both per-vertex and per-corner normals; OBJ holds one set".into(),
        ));
    }
    if a.vertex_texcoords.is_some() && a.corner_texcoords.is_some() {
        return Err(unsupported(
            "the soup has both per-vertex and per-corner texture coordinates; OBJ holds one set"
                .into(),
        ));
    }
    for lib in &a.material_libraries {
        if lib.is_empty() || lib.starts_with('#') || lib.bytes().any(|c| is_space(c) || c == b'\n')
        {
            return Err(unsupported(format!(
                "material library name {lib:?} cannot be written as one `mtllib` token"
            )));
        }
    }
    let label_kinds = [
        ("o", a.face_objects.as_ref()),
        ("g", a.face_groups.as_ref()),
        ("usemtl", a.face_materials.as_ref()),
    ];
    for (kw, labels) in label_kinds {
        for name in labels.iter().flat_map(|l| &l.names) {
            if !is_normal_name(name) {
                return Err(unsupported(format!(
                    "`{kw}` name {name:?} would not read back as written (leading, trailing or repeated white space, line breaks, or a token starting with `#`)"
                )));
            }
        }
    }
    for (i, t) in a.subdivision_tags.iter().enumerate() {
        for (what, word) in
            std::iter::once(("name", t.name)).chain(t.strings().map(|s| ("string", s)))
        {
            if !is_tag_token(word) {
                return Err(unsupported(format!(
                    "subdivision tag {i} (`{}`) has the {what} {word:?}, which is not one OBJ token (empty, white space or a leading `#`)",
                    t.name
                )));
            }
        }
    }
    let forms = vertex_forms(soup).map_err(unsupported)?;

    let mut out: Vec<u8> = Vec::with_capacity(CHUNK + (1 << 16));
    let mut flush = |out: &mut Vec<u8>, force: bool| -> Result<(), Error> {
        if force || out.len() >= CHUNK {
            w.write_all(out)?;
            out.clear();
        }
        Ok(())
    };

    for c in &a.comments {
        for line in c.split('\n') {
            out.push(b'#');
            if !line.is_empty() {
                out.push(b' ');
                out.extend_from_slice(line.as_bytes());
            }
            out.push(b'\n');
        }
        flush(&mut out, false)?;
    }
    for lib in &a.material_libraries {
        out.extend_from_slice(b"mtllib ");
        push_name(&mut out, lib);
    }

    for (i, p) in soup.positions.iter().enumerate() {
        out.extend_from_slice(b"v ");
        push_f64(&mut out, p[0]);
        out.push(b' ');
        push_f64(&mut out, p[1]);
        out.push(b' ');
        push_f64(&mut out, p[2]);
        match forms.get(i).copied().unwrap_or(VForm::Plain) {
            VForm::Plain => {}
            VForm::Weight => {
                let w = a.vertex_weights.as_ref().map_or(1.0, |w| w[i]);
                out.push(b' ');
                push_f64(&mut out, w);
            }
            VForm::Color => {
                let c = a.vertex_colors.as_ref().map_or([1.0; 4], |c| c[i]);
                let n = if c[3].to_bits() == 1f64.to_bits() {
                    3
                } else {
                    4
                };
                for x in &c[..n] {
                    out.push(b' ');
                    push_f64(&mut out, *x);
                }
            }
        }
        out.push(b'\n');
        flush(&mut out, false)?;
    }

    // Texture coordinates and normals: per-corner values as they are, or one per vertex.
    let vertex_uv: Option<Vec<[f64; 3]>> = a
        .vertex_texcoords
        .as_ref()
        .map(|t| t.iter().map(|t| [t[0], t[1], 0.0]).collect());
    let uv_values = a
        .corner_texcoords
        .as_ref()
        .map(|c| &c.values)
        .or(vertex_uv.as_ref());
    for t in uv_values.into_iter().flatten() {
        out.extend_from_slice(b"vt ");
        push_f64(&mut out, t[0]);
        out.push(b' ');
        push_f64(&mut out, t[1]);
        if t[2].to_bits() != 0 {
            out.push(b' ');
            push_f64(&mut out, t[2]);
        }
        out.push(b'\n');
        flush(&mut out, false)?;
    }
    let normal_values = a
        .corner_normals
        .as_ref()
        .map(|c| &c.values)
        .or(a.vertex_normals.as_ref());
    for n in normal_values.into_iter().flatten() {
        out.extend_from_slice(b"vn ");
        push_f64(&mut out, n[0]);
        out.push(b' ');
        push_f64(&mut out, n[1]);
        out.push(b' ');
        push_f64(&mut out, n[2]);
        out.push(b'\n');
        flush(&mut out, false)?;
    }

    // Per corner: the vt / vn index, from the corner attribute or the vertex itself.
    let tex_of = |c: usize, v: u32| -> u32 {
        match (&a.corner_texcoords, &a.vertex_texcoords) {
            (Some(ct), _) => ct.corners[c],
            (None, Some(_)) => v,
            (None, None) => NONE,
        }
    };
    let normal_of = |c: usize, v: u32| -> u32 {
        match (&a.corner_normals, &a.vertex_normals) {
            (Some(cn), _) => cn.corners[c],
            (None, Some(_)) => v,
            (None, None) => NONE,
        }
    };
    // Plain `f a b c` lines (no labels, no `vt` / `vn` indices): the corners from a table of
    // the vertex numbers' text, each converted once.
    let plain = label_kinds.iter().all(|(_, l)| l.is_none())
        && a.corner_texcoords.is_none()
        && a.vertex_texcoords.is_none()
        && a.corner_normals.is_none()
        && a.vertex_normals.is_none();
    let numbers = if plain && soup.n_faces() > 0 {
        SpacedInts::new(1, soup.n_vertices())
    } else {
        None
    };
    if let Some(numbers) = &numbers {
        for w in soup.offsets.windows(2) {
            out.push(b'f');
            for &v in &soup.indices[w[0] as usize..w[1] as usize] {
                numbers.push(&mut out, v as usize);
            }
            out.push(b'\n');
            flush(&mut out, false)?;
        }
    } else {
        let mut current = [NONE; 3];
        for f in 0..soup.n_faces() {
            for (k, (kw, labels)) in label_kinds.iter().enumerate() {
                let Some(l) = labels else { continue };
                let label = l.labels[f];
                if label == current[k] {
                    continue;
                }
                let Some(name) = l.names.get(label as usize) else {
                    return Err(unsupported(format!(
                        "face {f} has no `{kw}` label (or one out of range) after faces that have one; OBJ cannot end a `{kw}`"
                    )));
                };
                out.extend_from_slice(kw.as_bytes());
                if !name.is_empty() {
                    out.push(b' ');
                }
                push_name(&mut out, name);
                current[k] = label;
            }
            out.push(b'f');
            let (s, e) = (soup.offsets[f] as usize, soup.offsets[f + 1] as usize);
            for c in s..e {
                let v = soup.indices[c];
                out.push(b' ');
                push_u64(&mut out, v as u64 + 1);
                let t = tex_of(c, v);
                let n = normal_of(c, v);
                if t != NONE || n != NONE {
                    out.push(b'/');
                    if t != NONE {
                        push_u64(&mut out, t as u64 + 1);
                    }
                    if n != NONE {
                        out.push(b'/');
                        push_u64(&mut out, n as u64 + 1);
                    }
                }
            }
            out.push(b'\n');
            flush(&mut out, false)?;
        }
    }
    // Tags after the faces, as OpenSubdiv writes them (their place in the file carries no
    // meaning; their order does).
    for t in a.subdivision_tags.iter() {
        out.extend_from_slice(b"t ");
        out.extend_from_slice(t.name.as_bytes());
        out.push(b' ');
        push_u64(&mut out, t.ints.len() as u64);
        out.push(b'/');
        push_u64(&mut out, t.floats.len() as u64);
        out.push(b'/');
        push_u64(&mut out, t.strings().len() as u64);
        for &i in t.ints {
            out.push(b' ');
            if i < 0 {
                out.push(b'-');
            }
            push_u64(&mut out, i.unsigned_abs());
        }
        for &x in t.floats {
            out.push(b' ');
            push_f64(&mut out, x);
        }
        for word in t.strings() {
            out.push(b' ');
            out.extend_from_slice(word.as_bytes());
        }
        if out.last() == Some(&b'\\') {
            // Else the backslash would join the next line.
            out.push(b' ');
        }
        out.push(b'\n');
        flush(&mut out, false)?;
    }
    if soup.n_vertices() == 0
        && soup.n_faces() == 0
        && a.comments.is_empty()
        && a.material_libraries.is_empty()
        && a.subdivision_tags.is_empty()
    {
        // Nothing to say; a line end keeps the file from being empty, which readers reject.
        out.push(b'\n');
    }
    flush(&mut out, true)
}

/// Appends a name and its line end, keeping a trailing backslash from reading as a line
/// continuation.
fn push_name(out: &mut Vec<u8>, name: &str) {
    out.extend_from_slice(name.as_bytes());
    if name.ends_with('\\') {
        out.push(b' ');
    }
    out.push(b'\n');
}

/// Whether the reader reads `word` back as one token of a `t` statement: not empty, no white
/// space or line break, no leading `#` (a comment).
fn is_tag_token(word: &str) -> bool {
    !word.is_empty() && !word.starts_with('#') && !word.bytes().any(|c| is_space(c) || c == b'\n')
}

/// Whether the reader reads `name` back as itself: tokens separated by single spaces, no
/// other white space, no token starting with `#`.
fn is_normal_name(name: &str) -> bool {
    let mut normal = Vec::with_capacity(name.len());
    for t in name
        .as_bytes()
        .split(|&c| is_space(c) || c == b'\n')
        .filter(|t| !t.is_empty())
    {
        if t[0] == b'#' {
            return false;
        }
        if !normal.is_empty() {
            normal.push(b' ');
        }
        normal.extend_from_slice(t);
    }
    normal == name.as_bytes()
}

/// How one `v` line is written.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum VForm {
    /// `v x y z`
    Plain,
    /// `v x y z w`
    Weight,
    /// `v x y z r g b [a]`
    Color,
}

/// Chooses each vertex's line form so that weights and colours both read back: with only
/// one of them every line carries it; with both, a vertex carries the one that differs from
/// its default (a weight ≠ 1 or a colour ≠ opaque white), and if no vertex forces a form
/// that the attribute needs to be allocated at all, the first vertices with default values
/// carry it.
fn vertex_forms(soup: &PolygonSoup) -> Result<Vec<VForm>, String> {
    let a = &soup.attributes;
    let n = soup.n_vertices();
    match (&a.vertex_weights, &a.vertex_colors) {
        (None, None) => Ok(Vec::new()),
        (Some(_), None) => Ok(vec![VForm::Weight; n]),
        (None, Some(_)) => Ok(vec![VForm::Color; n]),
        (Some(w), Some(c)) => {
            let one = 1f64.to_bits();
            let mut forms = Vec::with_capacity(n);
            let (mut any_w, mut any_c) = (false, false);
            for i in 0..n {
                let has_w = w[i].to_bits() != one;
                let has_c = c[i].iter().any(|x| x.to_bits() != one);
                forms.push(match (has_w, has_c) {
                    (true, true) => {
                        return Err(format!(
                            "vertex {i} has both a weight w ≠ 1 and a colour; an OBJ `v` line holds one of them"
                        ));
                    }
                    (true, false) => {
                        any_w = true;
                        VForm::Weight
                    }
                    (false, true) => {
                        any_c = true;
                        VForm::Color
                    }
                    (false, false) => VForm::Plain,
                });
            }
            for (needed, form) in [(!any_w, VForm::Weight), (!any_c, VForm::Color)] {
                if needed && let Some(f) = forms.iter_mut().find(|f| **f == VForm::Plain) {
                    *f = form;
                }
            }
            Ok(forms)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_str(s: &str) -> Result<Loaded, ParseError> {
        read(s.as_bytes(), &ReadOptions::default())
    }

    fn ok(s: &str) -> Loaded {
        read_str(s).unwrap_or_else(|e| panic!("{e:?} reading {s:?}"))
    }

    fn strict() -> ReadOptions {
        ReadOptions {
            strictness: Strictness::Strict,
            ..ReadOptions::default()
        }
    }

    fn err_line(s: &str) -> (u64, String) {
        err_line_with(s, &ReadOptions::default())
    }

    fn err_line_with(s: &str, opts: &ReadOptions) -> (u64, String) {
        match read(s.as_bytes(), opts) {
            Ok(l) => panic!("expected an error, read {:?}", l.soup),
            Err(e) => match e.location {
                Location::Line(n) => (n, e.reason),
                other => panic!("expected a line, got {other:?}: {}", e.reason),
            },
        }
    }

    fn write_vec(soup: &PolygonSoup) -> Vec<u8> {
        let mut out = Vec::new();
        write(&mut out, soup, &WriteOptions::default()).expect("writes");
        out
    }

    /// read → write → read is the identity.
    fn round_trip(s: &str) -> Loaded {
        let first = ok(s);
        let text = write_vec(&first.soup);
        let second = read(&text, &ReadOptions::default()).expect("written file reads");
        assert_eq!(
            first.soup,
            second.soup,
            "round trip of {s:?} via {:?}",
            String::from_utf8_lossy(&text)
        );
        first
    }

    #[test]
    fn plain_triangles_and_polygons() {
        let l = round_trip("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 2 3 4\n");
        assert_eq!(l.soup.n_vertices(), 4);
        assert_eq!(l.soup.polygon(0), &[0, 1, 2]);
        assert_eq!(l.soup.polygon(1), &[0, 1, 2, 3]);
        assert_eq!(l.soup.positions[2], [1.0, 1.0, 0.0]);
        assert!(l.warnings.is_empty());
        assert_eq!(l.format, Format::Obj);
        assert_eq!(l.encoding, Encoding::Ascii);
        assert_eq!(l.soup.attributes, Attributes::default());
    }

    #[test]
    fn numbers_are_correctly_rounded() {
        let l = ok("v 0.1 -2.5e-33 3.274081e-033\nv 1e308 -0 +5\n");
        assert_eq!(l.soup.positions[0], [0.1, -2.5e-33, 3.274081e-33]);
        assert_eq!(l.soup.positions[1][0], 1e308);
        assert!(l.soup.positions[1][1].is_sign_negative());
        assert_eq!(l.soup.positions[1][2], 5.0);
    }

    #[test]
    fn vertex_weights_only_when_present() {
        let l = round_trip("v 1 2 3\nv 4 5 6 0.5\nv 7 8 9\n");
        assert_eq!(l.soup.attributes.vertex_weights, Some(vec![1.0, 0.5, 1.0]));
        assert!(l.soup.attributes.vertex_colors.is_none());
        assert!(ok("v 1 2 3\n").soup.attributes.vertex_weights.is_none());
    }

    #[test]
    fn vertex_colours_rgb_and_rgba() {
        let l = round_trip("v 0 0 0\nv 1 2 3 0.5 0.25 1\nv 1 2 3 0.1 0.2 0.3 0.4\n");
        assert_eq!(
            l.soup.attributes.vertex_colors,
            Some(vec![
                [1.0, 1.0, 1.0, 1.0],
                [0.5, 0.25, 1.0, 1.0],
                [0.1, 0.2, 0.3, 0.4]
            ])
        );
        assert!(l.soup.attributes.vertex_weights.is_none());
    }

    #[test]
    fn weights_and_colours_mixed_round_trip() {
        // Both attributes with only default values on the lines that allocate them.
        round_trip("v 1 2 3 1\nv 1 2 3 1 1 1\n");
        round_trip("v 1 2 3 0.5\nv 1 2 3 1 1 1\nv 0 0 0\n");
        round_trip("v 1 2 3 1\nv 1 2 3 0.2 0.3 0.4\n");
        let l = round_trip("v 1 2 3 2\nv 1 2 3 0.2 0.3 0.4 0.5\n");
        assert_eq!(l.soup.attributes.vertex_weights, Some(vec![2.0, 1.0]));
        assert_eq!(
            l.soup.attributes.vertex_colors,
            Some(vec![[1.0; 4], [0.2, 0.3, 0.4, 0.5]])
        );
    }

    #[test]
    fn weight_and_colour_on_one_vertex_is_refused_by_the_writer() {
        let mut soup = PolygonSoup::from_triangles(vec![[0.0; 3]], &[]);
        soup.attributes.vertex_weights = Some(vec![0.5]);
        soup.attributes.vertex_colors = Some(vec![[0.1, 0.2, 0.3, 1.0]]);
        let e = write(&mut Vec::new(), &soup, &WriteOptions::default()).unwrap_err();
        assert!(matches!(e, Error::Unsupported { .. }), "{e}");
    }

    #[test]
    fn wrong_number_of_v_values() {
        for (s, n) in [
            ("v 1 2\n", "found 2"),
            ("v 1 2 3 4 5\n", "found 5"),
            ("v\n", "found 0"),
        ] {
            let (line, reason) = err_line(&format!("# c\n{s}"));
            assert_eq!(line, 2, "{s}");
            assert!(reason.contains(n), "{reason}");
        }
        let (line, reason) = err_line("v 1 2 3\nv 1 2 3 4 5 6 7 8\n");
        assert_eq!(line, 2);
        assert!(reason.contains("more than 7"), "{reason}");
        assert_eq!(err_line("vn 1 2\n").0, 1);
        assert_eq!(err_line("vn 1 2 3 4\n").0, 1);
        assert_eq!(err_line("\nvt\n").0, 2);
        assert_eq!(err_line("vt 1 2 3 4\n").0, 1);
    }

    #[test]
    fn bad_numbers_name_the_line() {
        for s in [
            "v 1 2 x\n",
            "v 1,5 2 3\n",
            "v 1 2 3x\n",
            "v 1 2 3#c\n",
            "vt 0.5.5\n",
        ] {
            let (line, reason) = err_line(&format!("v 0 0 0\n\n{s}"));
            assert_eq!(line, 3, "{s}: {reason}");
            assert!(reason.contains("bad"), "{reason}");
        }
    }

    #[test]
    fn texcoords_and_normals_per_corner() {
        let s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1\nvt 0.5 1 0.25\nvn 0 0 1\n\
                 f 1/1 2/2 3/3\nf 1//1 2//1 3//1\nf 1/3/1 2/2/1 3/1/1\nf 1 2/1 3//1\n";
        let l = round_trip(s);
        let a = &l.soup.attributes;
        let t = a.corner_texcoords.as_ref().unwrap();
        assert_eq!(t.values, vec![[0.0; 3], [1.0, 0.0, 0.0], [0.5, 1.0, 0.25]]);
        assert_eq!(
            t.corners,
            vec![0, 1, 2, NONE, NONE, NONE, 2, 1, 0, NONE, 0, NONE]
        );
        let n = a.corner_normals.as_ref().unwrap();
        assert_eq!(n.values, vec![[0.0, 0.0, 1.0]]);
        assert_eq!(
            n.corners,
            vec![NONE, NONE, NONE, 0, 0, 0, 0, 0, 0, NONE, NONE, 0]
        );
        assert!(a.vertex_normals.is_none() && a.vertex_texcoords.is_none());
    }

    #[test]
    fn fast_and_general_paths_agree() {
        // Plain lines take the fast path, the others the general one; mixing must keep the
        // corner columns aligned and give the same values.
        let l = round_trip(
            "v 0 0 0\nvt 0 0\nvn 0 0 1\nf 1 1 1\nf 1/1 1 1//1\nf 1 1 1\nv 1 2 3 # c\nv\t4 5 6\n",
        );
        let a = &l.soup.attributes;
        let t = &a.corner_texcoords.as_ref().unwrap().corners;
        assert_eq!(t, &[NONE, NONE, NONE, 0, NONE, NONE, NONE, NONE, NONE]);
        let n = &a.corner_normals.as_ref().unwrap().corners;
        assert_eq!(n, &[NONE, NONE, NONE, NONE, NONE, 0, NONE, NONE, NONE]);
        assert_eq!(l.soup.positions[1..], [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
        // Ten-digit indices, leading zeros, a sign, CR line ends: general path, same result.
        let fast = ok("v 0 0 0\nv 1 0 0\nf 1 2 1\n").soup;
        for s in [
            "v 0 0 0\nv 1 0 0\nf 0000000001 2 1\n",
            "v 0 0 0\nv 1 0 0\nf +1 2 1\n",
            "v 0 0 0\r\nv 1 0 0\r\nf 1 2 1\r\n",
            "v 0 0 0\nv 1 0 0\nf 1 2 1 \r\n",
            "v 0 0 0\nv 1 0 0\nf 1\t2 1\n",
            "v +0 0 0e0\nv 1 0. 0\nf -2 -1 1\n",
        ] {
            assert_eq!(ok(s).soup, fast, "{s:?}");
        }
        // Index maxima are tracked on both paths.
        assert_eq!(err_line("v 0 0 0\nf 1 1 2\nf 1/1 1 1\n").0, 2);
        assert_eq!(err_line("v 0 0 0\nvt 0 0\nf 1/1 1 1\nf 1 1 2\n").0, 4);
    }

    #[test]
    fn empty_slots_mean_no_value() {
        let l = ok("v 0 0 0\nvt 1 1\nf 1/ 1// 1/1/\n");
        let t = l.soup.attributes.corner_texcoords.as_ref().unwrap();
        assert_eq!(t.corners, vec![NONE, NONE, 0]);
        assert!(l.soup.attributes.corner_normals.is_none());
    }

    #[test]
    fn per_vertex_normals_and_texcoords_are_recognised() {
        let s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 1 0\nvn 1 0 0\nvt 0 0\nvt 1 0\nvt 0 1\n\
                 f 1/1/1 2/2/2 3/3/3\n";
        let l = round_trip(s);
        let a = &l.soup.attributes;
        assert_eq!(
            a.vertex_normals,
            Some(vec![[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
        );
        assert_eq!(
            a.vertex_texcoords,
            Some(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
        );
        assert!(a.corner_normals.is_none() && a.corner_texcoords.is_none());
        // Not per vertex: a permuted reference, a missing one, a non-zero w.
        let a = ok("v 0 0 0\nv 1 0 0\nvn 0 0 1\nvn 0 1 0\nf 1//2 2//1\n")
            .soup
            .attributes;
        assert!(a.corner_normals.is_some() && a.vertex_normals.is_none());
        let a = ok("v 0 0 0\nv 1 0 0\nvn 0 0 1\nvn 0 1 0\nf 1//1 2\n")
            .soup
            .attributes;
        assert!(a.corner_normals.is_some());
        let a = ok("v 0 0 0\nvt 0 0 1\nf 1/1\n").soup.attributes;
        assert!(a.corner_texcoords.is_some() && a.vertex_texcoords.is_none());
        // A point cloud with one normal per vertex.
        let a = round_trip("v 0 0 0\nvn 1 0 0\n").soup.attributes;
        assert_eq!(a.vertex_normals, Some(vec![[1.0, 0.0, 0.0]]));
    }

    #[test]
    fn vertex_attributes_from_other_formats_are_written_per_vertex() {
        let mut soup = PolygonSoup::from_triangles(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            &[[0, 1, 2]],
        );
        soup.attributes.vertex_normals = Some(vec![[0.0, 0.0, 1.0]; 3]);
        soup.attributes.vertex_texcoords = Some(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
        soup.attributes.vertex_colors = Some(vec![[1.0, 0.0, 0.0, 0.5]; 3]);
        let text = write_vec(&soup);
        let s = String::from_utf8(text.clone()).unwrap();
        assert!(s.contains("f 1/1/1 2/2/2 3/3/3\n"), "{s}");
        assert!(s.contains("v 0 0 0 1 0 0 0.5\n"), "{s}");
        let back = read(&text, &ReadOptions::default()).unwrap().soup;
        assert_eq!(back, soup);
        // Extra PLY data and face colours are not stored.
        soup.attributes.face_colors = Some(vec![[1.0; 4]]);
        let back = read(&write_vec(&soup), &ReadOptions::default())
            .unwrap()
            .soup;
        assert!(back.attributes.face_colors.is_none());
    }

    #[test]
    fn both_kinds_of_normals_are_refused() {
        let mut soup = PolygonSoup::from_triangles(vec![[0.0; 3]], &[[0, 0, 0]]);
        soup.attributes.vertex_normals = Some(vec![[0.0; 3]]);
        soup.attributes.corner_normals = Some(CornerAttribute {
            values: vec![[0.0; 3]],
            corners: vec![0; 3],
        });
        assert!(matches!(
            write(&mut Vec::new(), &soup, &WriteOptions::default()),
            Err(Error::Unsupported { .. })
        ));
    }

    #[test]
    fn negative_indices_follow_the_running_count() {
        // trimesh#2556: interleaved blocks, each face relative to the vertices read so far.
        let s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf -3 -2 -1\n\
                 vt 0 0\nf -1/-1 -2/-1 -3/-1\n";
        let l = round_trip(s);
        assert_eq!(l.soup.polygon(0), &[0, 1, 2]);
        assert_eq!(l.soup.polygon(1), &[3, 4, 5]);
        assert_eq!(l.soup.polygon(2), &[5, 4, 3]);
        assert_eq!(
            l.soup.attributes.corner_texcoords.as_ref().unwrap().corners,
            vec![NONE, NONE, NONE, NONE, NONE, NONE, 0, 0, 0]
        );
    }

    #[test]
    fn index_errors_name_the_line() {
        let (l, r) = err_line("v 0 0 0\nv 1 0 0\nf -1 -2 -3\n");
        assert_eq!(l, 3);
        assert!(r.contains("before the first"), "{r}");
        let (l, r) = err_line("v 0 0 0\n# x\nf 0 1 1\n");
        assert_eq!(l, 3);
        assert!(r.contains("index 0"), "{r}");
        let (l, r) = err_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\nf 1 2 3\n");
        assert_eq!(l, 5);
        assert!(r.contains("past the last"), "{r}");
        let (l, r) = err_line_with("v 0 0 0\nvt 0 0\nf 1/1 1/2 1/1\n", &strict());
        assert_eq!(l, 3);
        assert!(r.contains("texture coordinate index 2"), "{r}");
        let (l, r) = err_line_with("v 0 0 0\nf 1//1 1//1 1//1\n", &strict());
        assert_eq!(l, 2);
        assert!(r.contains("normal index 1"), "{r}");
        // Strict or not, a vertex index past the end is an error, and it is reported even
        // when a `vn` index past the end comes first.
        let (l, r) = err_line("v 0 0 0\nf 1//1 1//1 1//1\nf 1 1 2\n");
        assert_eq!(l, 3);
        assert!(r.contains("vertex index 2"), "{r}");
        let (l, r) = err_line_with("v 0 0 0\nf 1//1 1//1 1//1\nf 1 1 2\n", &strict());
        assert_eq!(l, 2);
        assert!(r.contains("normal index 1"), "{r}");
        let (l, r) = err_line("v 0 0 0\nf 1/-1 1 1\n");
        assert_eq!(l, 2);
        assert!(r.contains("before the first `vt`"), "{r}");
        let (l, r) = err_line("v 0 0 0\nf 1 1 4294967295\n");
        assert_eq!(l, 2);
        assert!(r.contains("too large"), "{r}");
        let (l, r) = err_line("v 0 0 0\nf 1 1 4294967294\n");
        assert_eq!(l, 2);
        assert!(r.contains("past the last"), "{r}");
        let (l, r) = err_line("v 0 0 0\nf 1 1 99999999999999999999999999\n");
        assert_eq!(l, 2);
        assert!(r.contains("too large"), "{r}");
        let (l, _) = err_line("v 0 0 0\nf 1 1 -99999999999999999999999999\n");
        assert_eq!(l, 2);
    }

    #[test]
    fn attribute_indices_past_the_end_are_dropped_with_one_warning_each() {
        // Normals referenced but never defined (OpenSubdiv's `f 1/1/1` without `vn`), and
        // one `vt` of two past the end.
        let s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n\
                 f 1/1/1 2/1/2 3/1/3\nf 1/1 2/2 3/1\nf 1/1/3 2/2/1 3/2/2\n";
        let l = ok(s);
        assert_eq!(l.soup.polygon(2), &[0, 1, 2]);
        let a = &l.soup.attributes;
        assert!(a.corner_normals.is_none() && a.vertex_normals.is_none());
        let t = a.corner_texcoords.as_ref().unwrap();
        assert_eq!(t.values, vec![[0.0; 3]]);
        assert_eq!(t.corners, vec![0, 0, 0, 0, NONE, 0, 0, NONE, NONE]);
        let w: Vec<_> = l
            .warnings
            .iter()
            .map(|w| (w.kind, w.location, w.message.clone()))
            .collect();
        assert_eq!(w.len(), 2, "{w:?}");
        assert_eq!(w[0].0, WarningKind::MissingReference);
        assert_eq!(w[0].1, Location::Line(5));
        assert!(
            w[0].2.starts_with(
                "6 face corner(s) refer to a normal past the last `vn` (the file has 0)"
            ),
            "{}",
            w[0].2
        );
        assert_eq!(w[1].1, Location::Line(6));
        assert!(
            w[1].2.starts_with(
                "3 face corner(s) refer to a texture coordinate past the last `vt` (the file has 1)"
            ),
            "{}",
            w[1].2
        );
        assert!(w.iter().all(|w| w.2.contains("--strict")), "{w:?}");
        // What was read writes and reads back as itself.
        round_trip(s);
        let (line, r) = err_line_with(s, &strict());
        assert_eq!(line, 5);
        assert!(r.contains("normal index 3 is past the last `vn`"), "{r}");
    }

    #[test]
    fn the_first_line_past_the_end_is_reported_when_faces_precede_their_values() {
        // Faces before the `vt` lines: indices 2 and 3 are forward references when read;
        // with two `vt` only index 3 is past the end, first on line 2 (not on line 1, where
        // the then-largest index 2 appeared, nor on line 4, whose index 5 is the largest).
        let s =
            "f 1/2 1/1 1/1\nf 1/3 1/1 1/1\nf 1/2 1/1 1/1\nf 1/5 1/3 1/1\nv 0 0 0\nvt 0 0\nvt 1 1\n";
        let l = ok(s);
        assert_eq!(l.warnings.len(), 1, "{:?}", l.warnings);
        assert_eq!(l.warnings[0].location, Location::Line(2));
        assert!(
            l.warnings[0].message.starts_with("3 face corner(s)"),
            "{:?}",
            l.warnings
        );
        let t = l.soup.attributes.corner_texcoords.as_ref().unwrap();
        assert_eq!(t.corners[..6], [1, 0, 0, NONE, 0, 0]);
        assert_eq!(t.corners[9..], [NONE, NONE, 0]);
        // Commented-out `vn` lines: the normals are gone, the geometry stays.
        let l = ok("v 0 0 0\nv 1 0 0\nv 0 1 0\n# vn 0 0 1\nf 1//1 2//1 3//1\n");
        assert_eq!(l.soup.n_faces(), 1);
        assert_eq!(l.warnings[0].location, Location::Line(5));
        assert_eq!(
            err_line_with("v 0 0 0\n# vn 0 0 1\nf 1//1 1//1 1//1\n", &strict()).0,
            3
        );
    }

    #[test]
    fn subdivision_tags_are_kept_in_order() {
        let s = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n\
                 t crease 2/1/0 0 1 2.5\nt corner 1/1/0 3 10\nt interpolateboundary 1/0/0 1\n\
                 t creasemethod 0/0/1 chaikin\nt vertexedit 3/2/2 -1 +2 3 0.0 -1e-3 add P\n\
                 t hole 0/0/0\nt  crease  2/1/0\t1 2   3.0 # sharp\nt a\\ 0/0/1 b\\ \n";
        let l = round_trip(s);
        assert!(l.warnings.is_empty(), "{:?}", l.warnings);
        let mut expected = SubdivisionTags::default();
        expected.push("crease", &[0, 1], &[2.5], &[]);
        expected.push("corner", &[3], &[10.0], &[]);
        expected.push("interpolateboundary", &[1], &[], &[]);
        expected.push("creasemethod", &[], &[], &["chaikin"]);
        expected.push("vertexedit", &[-1, 2, 3], &[0.0, -1e-3], &["add", "P"]);
        expected.push("hole", &[], &[], &[]);
        expected.push("crease", &[1, 2], &[3.0], &[]);
        expected.push("a\\", &[], &[], &["b\\"]);
        assert_eq!(l.soup.attributes.subdivision_tags, expected);
        // Written after the faces in OpenSubdiv's form.
        let text = String::from_utf8(write_vec(&l.soup)).unwrap();
        assert!(
            text.ends_with(
                "f 1 2 3 4\nt crease 2/1/0 0 1 2.5\nt corner 1/1/0 3 10\n\
                 t interpolateboundary 1/0/0 1\nt creasemethod 0/0/1 chaikin\n\
                 t vertexedit 3/2/2 -1 2 3 0 -0.001 add P\nt hole 0/0/0\nt crease 2/1/0 1 2 3\n\
                 t a\\ 0/0/1 b\\ \n"
            ),
            "{text}"
        );
        // A file of tags only is not empty when written.
        let l = round_trip("t interpolateboundary 1/0/0 2\n");
        assert_eq!(l.soup.attributes.subdivision_tags.len(), 1);
    }

    #[test]
    fn malformed_tags_are_errors_naming_the_line() {
        for (bad, needle) in [
            ("t", "without a tag name"),
            ("t # c", "without a tag name"),
            ("t crease", "no nint/nfloat/nstring header"),
            ("t crease 2/1 0 1 2", "bad argument header `2/1`"),
            ("t crease 2/1/0/0 0 1 2", "bad argument header"),
            ("t crease 2/-1/0 0 1", "bad argument header"),
            ("t crease a/1/0 0 1 2", "bad argument header"),
            (
                "t crease 2/1/0 0 1",
                "declares 1 float argument(s), the line has 0",
            ),
            (
                "t crease 2/1/0 0",
                "declares 2 integer argument(s), the line has 1",
            ),
            (
                "t crease 2/1/0 0 1.5 2",
                "bad integer argument `1.5` (integer 2 of 2)",
            ),
            ("t crease 2/1/0 0 1 x", "bad float argument `x`"),
            (
                "t crease 2/1/0 0 1 2 3",
                "more arguments than its header declares (at `3`)",
            ),
            (
                "t creasemethod 0/0/1",
                "declares 1 string argument(s), the line has 0",
            ),
            ("t x 1/0/0 99999999999999999999", "bad integer argument"),
            ("t x 99999999999999999999/0/0 1", "bad argument header"),
            (
                "t x 4000000000/0/0 1",
                "declares 4000000000 integer argument(s), the line has 1",
            ),
            ("t corner 1/1/0 0 nan", "non-finite"),
        ] {
            let (l, r) = err_line(&format!("v 0 0 0\n{bad}\nf 1 1 1\n"));
            assert_eq!(l, 2, "{bad}: {r}");
            assert!(r.contains(needle), "{bad}: {r}");
        }
        // Strictness does not change what a malformed tag is.
        assert_eq!(err_line_with("t crease 2/1/0 0 1\n", &strict()).0, 1);
        let keep = ReadOptions {
            non_finite: NonFinite::Keep,
            ..ReadOptions::default()
        };
        let l = read(b"t corner 1/1/0 0 inf\n", &keep).unwrap();
        assert_eq!(
            l.soup.attributes.subdivision_tags.get(0).floats,
            [f64::INFINITY]
        );
        assert_eq!(l.warnings[0].kind, WarningKind::NonFinite);
    }

    #[test]
    fn tags_the_writer_cannot_express_are_refused() {
        for (name, strings) in [
            ("", &[][..]),
            ("a b", &[]),
            ("#a", &[]),
            ("a", &["x y"]),
            ("a", &[""]),
            ("a", &["#x"]),
            ("a", &["x\ny"]),
        ] {
            let mut soup = PolygonSoup::from_triangles(vec![[0.0; 3]], &[[0, 0, 0]]);
            soup.attributes
                .subdivision_tags
                .push(name, &[1], &[], strings);
            let e = write(&mut Vec::new(), &soup, &WriteOptions::default()).unwrap_err();
            assert!(
                matches!(&e, Error::Unsupported { reason, .. } if reason.contains("subdivision tag 0")),
                "{name:?} {strings:?}: {e}"
            );
        }
    }

    #[test]
    fn faces_may_precede_their_vertices() {
        let l = round_trip("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
        assert_eq!(l.soup.polygon(0), &[0, 1, 2]);
    }

    #[test]
    fn malformed_corners_are_errors() {
        for bad in [
            "f 1/1/1/1 1 1",
            "f /1 1 1",
            "f 1 a 1",
            "f 1 1.5 1",
            "f 1 - 1",
            "f 1 1x 1",
            "f 1//a 1 1",
            "f 1/a 1 1",
            "f 1 1 1,",
        ] {
            let (l, r) = err_line(&format!("v 0 0 0\nvt 0 0\nvn 0 0 1\n{bad}\n"));
            assert_eq!(l, 4, "{bad}: {r}");
        }
    }

    #[test]
    fn face_sizes_zero_one_two() {
        let (l, r) = err_line("v 0 0 0\nf\n");
        assert_eq!(l, 2);
        assert!(r.contains("without corners"), "{r}");
        assert_eq!(err_line("v 0 0 0\nf # comment\n").0, 2);
        let l = round_trip("v 0 0 0\nv 1 0 0\nf 1\nf 1 2 1\nf 1 2\n");
        assert_eq!(l.soup.polygon(0), &[0]);
        assert_eq!(l.soup.polygon(2), &[0, 1]);
        assert_eq!(l.warnings.len(), 1);
        assert_eq!(l.warnings[0].kind, WarningKind::DegenerateFace);
        assert_eq!(l.warnings[0].location, Location::Line(3));
        assert!(
            l.warnings[0].message.starts_with("2 face"),
            "{:?}",
            l.warnings
        );
    }

    #[test]
    fn a_million_corner_polygon() {
        let mut s = String::from("v 0 0 0\nv 1 0 0\nf");
        for i in 0..1_000_000 {
            s.push_str(if i % 2 == 0 { " 1" } else { " -1" });
        }
        s.push('\n');
        let l = ok(&s);
        assert_eq!(l.soup.n_faces(), 1);
        assert_eq!(l.soup.polygon(0).len(), 1_000_000);
        assert_eq!(l.soup.polygon(0)[..3], [0, 1, 0]);
    }

    #[test]
    fn groups_objects_materials() {
        let s = "mtllib a.mtl  b.mtl\nv 0 0 0\nf 1 1 1\no  body  part\ng g1 g2\nusemtl red\nf 1 1 1\n\
                 g g3\nf 1 1 1\ng g1   g2\nusemtl\nf 1 1 1\ng unused\no unused\n";
        let l = round_trip(s);
        let a = &l.soup.attributes;
        assert_eq!(a.material_libraries, vec!["a.mtl", "b.mtl"]);
        let o = a.face_objects.as_ref().unwrap();
        assert_eq!(o.names, vec!["body part"]);
        assert_eq!(o.labels, vec![NONE, 0, 0, 0]);
        let g = a.face_groups.as_ref().unwrap();
        assert_eq!(g.names, vec!["g1 g2", "g3"]);
        assert_eq!(g.labels, vec![NONE, 0, 1, 0]);
        let m = a.face_materials.as_ref().unwrap();
        assert_eq!(m.names, vec!["red", ""]);
        assert_eq!(m.labels, vec![NONE, 0, 0, 1]);
        assert_eq!(m.name(3), Some(""));
        // No face after the statements: nothing allocated.
        let a = ok("v 0 0 0\ng a\no b\nusemtl c\n").soup.attributes;
        assert!(a.face_groups.is_none() && a.face_objects.is_none() && a.face_materials.is_none());
    }

    #[test]
    fn writer_refuses_labels_it_cannot_express() {
        let mut soup = PolygonSoup::from_triangles(vec![[0.0; 3]], &[[0, 0, 0], [0, 0, 0]]);
        soup.attributes.face_groups = Some(FaceLabels {
            names: vec!["a".into()],
            labels: vec![0, NONE],
        });
        assert!(matches!(
            write(&mut Vec::new(), &soup, &WriteOptions::default()),
            Err(Error::Unsupported { .. })
        ));
        for name in [" a", "a ", "a  b", "a\tb", "a #b", "a\nb"] {
            soup.attributes.face_groups = Some(FaceLabels {
                names: vec![name.into()],
                labels: vec![0, 0],
            });
            assert!(
                matches!(
                    write(&mut Vec::new(), &soup, &WriteOptions::default()),
                    Err(Error::Unsupported { .. })
                ),
                "{name:?}"
            );
        }
        soup.attributes.face_groups = None;
        soup.attributes.material_libraries = vec!["my file.mtl".into()];
        assert!(write(&mut Vec::new(), &soup, &WriteOptions::default()).is_err());
        soup.attributes.material_libraries = vec![];
        let binary = WriteOptions {
            encoding: Some(Encoding::BinaryLittleEndian),
            ..WriteOptions::default()
        };
        assert!(write(&mut Vec::new(), &soup, &binary).is_err());
    }

    #[test]
    fn names_ending_in_backslash_survive() {
        let mut soup = PolygonSoup::from_triangles(vec![[0.0; 3]], &[[0, 0, 0]]);
        soup.attributes.face_groups = Some(FaceLabels {
            names: vec!["dir\\".into()],
            labels: vec![0],
        });
        soup.attributes.material_libraries = vec!["c:\\x\\".into()];
        let back = read(&write_vec(&soup), &ReadOptions::default())
            .unwrap()
            .soup;
        assert_eq!(back, soup);
    }

    #[test]
    fn comments_ending_in_carriage_returns_are_a_fixed_point() {
        // Found by `arbitrary_bytes_never_panic`: "#\r\r" kept a CR that the written
        // "# \r\n" then lost as a CRLF.
        for s in ["#\r\r", "#\r\r\n", "# a\r\r\n", "#a\rb\n"] {
            let l = read(s.as_bytes(), &ReadOptions::default()).unwrap();
            let text = write_vec(&l.soup);
            let back = read(&text, &ReadOptions::default()).unwrap();
            assert_eq!(back.soup, l.soup, "{s:?}");
            assert_eq!(write_vec(&back.soup), text, "{s:?}");
        }
        let l = read(b"#a\rb\r\n", &ReadOptions::default()).unwrap();
        assert_eq!(l.soup.attributes.comments, ["a\rb"]);
    }

    #[test]
    fn header_comments_are_kept() {
        let s = "####\n#\n# OBJ File Generated by Meshlab\r\n#  indented\n\n# still header\nv 0 0 0 # trailing\n# body comment\nf 1 1 1 #x\n";
        let l = round_trip(s);
        assert_eq!(
            l.soup.attributes.comments,
            vec![
                "###",
                "",
                "OBJ File Generated by Meshlab",
                " indented",
                "still header"
            ]
        );
        assert_eq!(l.soup.n_faces(), 1);
    }

    #[test]
    fn ignored_statements_warn_once_per_kind() {
        let s = "v 0 0 0\nl 1\ns 1\nf 1 1 1\ns off\nl 1 1\np 1\nvp 0.5\ncstype bspline\nf 1 1 1\n";
        let l = ok(s);
        assert_eq!(l.soup.n_faces(), 2);
        let w: Vec<_> = l
            .warnings
            .iter()
            .map(|w| (w.kind, w.location, w.message.clone()))
            .collect();
        assert_eq!(
            w,
            vec![
                (
                    WarningKind::Ignored,
                    Location::Line(2),
                    "2 `l` statement(s) skipped".to_string()
                ),
                (
                    WarningKind::Ignored,
                    Location::Line(3),
                    "2 `s` statement(s) skipped".to_string()
                ),
                (
                    WarningKind::Ignored,
                    Location::Line(7),
                    "1 `p` statement(s) skipped".to_string()
                ),
                (
                    WarningKind::Ignored,
                    Location::Line(8),
                    "1 `vp` statement(s) skipped".to_string()
                ),
                (
                    WarningKind::Ignored,
                    Location::Line(9),
                    "1 `cstype` statement(s) skipped".to_string()
                ),
            ]
        );
    }

    #[test]
    fn many_unknown_keywords_share_a_warning() {
        let mut s = String::new();
        for i in 0..100 {
            s.push_str(&format!("kw{i} 1 2\n"));
        }
        let l = ok(&s);
        assert_eq!(l.warnings.len(), MAX_IGNORED_KINDS + 1);
        let last = l.warnings.last().unwrap();
        assert_eq!(last.location, Location::Line(MAX_IGNORED_KINDS as u64 + 1));
        assert!(last.message.starts_with("68 "), "{}", last.message);
    }

    #[test]
    fn garbage_lines_are_errors() {
        let (l, r) = err_line("v 0 0 0\n\n3.5 1 2\n");
        assert_eq!(l, 3);
        assert!(r.contains("not an OBJ statement"), "{r}");
        assert_eq!(err_line("v 0 0 0\n\x00\x01\x02\n").0, 2);
        // UTF-16 without a byte-order mark: NUL bytes inside the first keyword.
        let utf16: Vec<u8> = "v 1 2 3\n".bytes().flat_map(|b| [b, 0]).collect();
        assert!(read(&utf16, &ReadOptions::default()).is_err());
    }

    #[test]
    fn continuation_crlf_bom() {
        let s =
            "\u{feff}v 1 \\\n 2 3\r\nv 4 5 6\\\r\n\r\nv 7 8 9\r\nf 1 \\\n2 \\\r\n3\r\nf 1 2 x\n";
        let (line, _) = err_line(s);
        assert_eq!(line, 9);
        let s = &s[..s.len() - "f 1 2 x\n".len()];
        let l = ok(s);
        assert_eq!(l.warnings.len(), 1);
        assert_eq!(l.warnings[0].kind, WarningKind::ByteOrderMark);
        assert_eq!(
            l.soup.positions,
            vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]]
        );
        assert_eq!(l.soup.polygon(0), &[0, 1, 2]);
        // A continuation splits the line, so line numbers count physical lines.
        let (line, _) = err_line("v 1 \\\n2 3\nv 1 2 \\\nx\n");
        assert_eq!(line, 3);
        // A backslash that is not at a line end is part of the token.
        assert_eq!(err_line("v 1 2\\ 3\n").0, 1);
        // A backslash as the last byte of the file.
        assert_eq!(ok("v 1 2 3\\").soup.positions, vec![[1.0, 2.0, 3.0]]);
        assert!(read(b"\xFF\xFEv\x00", &ReadOptions::default()).is_err());
    }

    #[test]
    fn stray_statement_without_final_newline() {
        let l = ok("v 0 0 0\nf 1 1 1\ng");
        assert_eq!(l.soup.n_faces(), 1);
        assert!(l.soup.attributes.face_groups.is_none());
        assert_eq!(ok("v 0 0 0\nf 1 1 1").soup.n_faces(), 1);
        assert_eq!(ok("v 0 0 0\nf 1 1 1\n#").soup.n_faces(), 1);
        assert_eq!(err_line("v 0 0 0\nf").0, 2);
        let l = ok("v 0 0 0\nf 1/");
        assert_eq!(l.soup.polygon(0), &[0]);
        assert_eq!(l.warnings[0].location, Location::Line(2));
        assert_eq!(ok("v 0 0 0\nf 1 1 1/").soup.n_faces(), 1);
    }

    #[test]
    fn long_lines() {
        let mut s = String::from("# ");
        s.push_str(&"x".repeat(100_000));
        s.push_str("\nv 0 0 0");
        s.push_str(&" ".repeat(5000));
        s.push_str("\ng ");
        s.push_str(&"n".repeat(5000));
        s.push_str("\nf 1 1 1\n");
        let l = round_trip(&s);
        assert_eq!(l.soup.attributes.comments[0].len(), 100_000);
        assert_eq!(
            l.soup.attributes.face_groups.as_ref().unwrap().names[0].len(),
            5000
        );
    }

    #[test]
    fn non_finite_policy() {
        for bad in [
            "v nan 0 0",
            "v 0 inf 0",
            "v 0 0 -inf",
            "v 0 0 1e999",
            "vn nan 0 0",
            "vt inf",
        ] {
            let (l, r) = err_line(&format!("v 0 0 0\n{bad}\n"));
            assert_eq!(l, 2, "{bad}");
            assert!(r.contains("non-finite"), "{r}");
        }
        let keep = ReadOptions {
            non_finite: NonFinite::Keep,
            ..ReadOptions::default()
        };
        let l = read(b"v 0 0 0\nv nan 1 2\nv inf -inf 0\n", &keep).unwrap();
        assert!(l.soup.positions[1][0].is_nan());
        assert_eq!(l.soup.positions[2][1], f64::NEG_INFINITY);
        assert_eq!(l.warnings.len(), 1);
        assert_eq!(l.warnings[0].kind, WarningKind::NonFinite);
        assert_eq!(l.warnings[0].location, Location::Line(2));
        assert!(l.warnings[0].message.starts_with("2 "));
        let text = write_vec(&l.soup);
        let back = read(&text, &keep).unwrap();
        assert!(back.soup.positions[1][0].is_nan());
        assert_eq!(back.soup.positions[2], l.soup.positions[2]);
    }

    #[test]
    fn files_without_geometry() {
        let l = ok("g a\no b\ng\n");
        assert_eq!(l.soup.n_vertices(), 0);
        assert_eq!(l.soup.n_faces(), 0);
        assert_eq!(ok("\n\n  \n").soup.n_vertices(), 0);
        assert_eq!(ok("\u{feff}").warnings.len(), 1);
    }

    #[test]
    fn empty_soup_is_written_as_a_non_empty_file() {
        // The file of corpus row 10 reads as an empty soup; what is written must read back
        // through `read_bytes`, which rejects empty input.
        let l = ok("g a\no b\nusemtl m\ng\n");
        let text = write_vec(&l.soup);
        assert_eq!(text, b"\n");
        let back = crate::read_bytes(&text, Format::Obj, &ReadOptions::default()).unwrap();
        assert_eq!(back.soup, l.soup);
    }

    /// Plain faces (their corners from the table of numbers) and labelled ones (converted
    /// corner by corner) write the same `f` lines, at every change of digit count.
    #[test]
    fn plain_and_labelled_faces_write_the_same_corners() {
        let n = 10_050u32;
        let positions = vec![[0.5, -1.0, 2.0]; n as usize];
        let mut faces = vec![];
        for v in [0, 8, 9, 98, 99, 998, 999, 9_998, 9_999, n - 3] {
            faces.push([v, v + 1, v + 2]);
        }
        let mut soup = PolygonSoup::from_triangles(positions, &faces);
        soup.push_polygon(&[0, 9, 99, 999, 9_999]);
        let lines = |text: &[u8]| -> Vec<String> {
            String::from_utf8(text.to_vec())
                .unwrap()
                .lines()
                .filter(|l| l.starts_with("f "))
                .map(str::to_owned)
                .collect()
        };
        let want: Vec<String> = soup
            .polygons()
            .map(|p| {
                let corners: Vec<String> = p.iter().map(|v| (v + 1).to_string()).collect();
                format!("f {}", corners.join(" "))
            })
            .collect();
        assert_eq!(lines(&write_vec(&soup)), want);
        soup.attributes.face_groups = Some(FaceLabels {
            labels: vec![0; soup.n_faces()],
            names: vec!["g0".into()],
        });
        assert_eq!(lines(&write_vec(&soup)), want);
    }

    #[test]
    fn writer_emits_large_blocks() {
        struct Counting(Vec<usize>);
        impl Write for Counting {
            fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
                self.0.push(buf.len());
                Ok(buf.len())
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        let n = 100_000;
        let soup = PolygonSoup::from_triangles(
            (0..n).map(|i| [i as f64 * 0.1, 0.5, -1.25]).collect(),
            &(0..n as u32 - 2)
                .map(|i| [i, i + 1, i + 2])
                .collect::<Vec<_>>(),
        );
        let mut w = Counting(Vec::new());
        write(&mut w, &soup, &WriteOptions::default()).unwrap();
        let total: usize = w.0.iter().sum();
        assert!(total > 3 * CHUNK);
        assert!(w.0.len() <= total / CHUNK + 1, "{} writes", w.0.len());
        assert!(w.0[..w.0.len() - 1].iter().all(|&s| s >= CHUNK));
    }

    #[test]
    fn failing_stream_is_an_error() {
        struct Broken;
        impl Write for Broken {
            fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
                Err(std::io::Error::other("disk full"))
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        let soup = PolygonSoup::from_triangles(vec![[0.0; 3]], &[[0, 0, 0]]);
        assert!(matches!(
            write(&mut Broken, &soup, &WriteOptions::default()),
            Err(Error::Stream(_))
        ));
    }

    mod props {
        use super::*;
        use proptest::collection::vec;
        use proptest::prelude::*;

        fn finite() -> impl Strategy<Value = f64> {
            prop_oneof![
                -1e3f64..1e3,
                any::<f64>().prop_filter("finite", |x| x.is_finite()),
                Just(0.0),
                Just(-0.0),
                Just(1.0),
            ]
        }

        fn labels(n_faces: usize) -> impl Strategy<Value = Option<FaceLabels>> {
            let name = prop_oneof![
                Just(String::new()),
                "[a-z]{1,5}",
                "[a-zA-Z0-9_.]{1,4}( [a-z\\\\é]{1,3}){0,2}",
            ];
            (
                any::<bool>(),
                0..=n_faces,
                vec(name, 1..4),
                vec(any::<prop::sample::Index>(), n_faces),
            )
                .prop_map(move |(on, start, names, picks)| {
                    if !on || start == n_faces {
                        return None;
                    }
                    // Canonical form: names in order of first use, NONE only before the first.
                    let mut l = FaceLabels::default();
                    let mut raw = Vec::new();
                    for (f, p) in picks.iter().enumerate() {
                        if f < start {
                            l.labels.push(NONE);
                            continue;
                        }
                        let name = &names[p.index(names.len())];
                        let i = match raw.iter().position(|n| n == name) {
                            Some(i) => i,
                            None => {
                                raw.push(name.clone());
                                raw.len() - 1
                            }
                        };
                        l.labels.push(i as u32);
                    }
                    l.names = raw;
                    Some(l)
                })
        }

        fn corner_attr(
            n_corners: usize,
            dims3: bool,
        ) -> impl Strategy<Value = Option<CornerAttribute<[f64; 3]>>> {
            (
                any::<bool>(),
                vec([finite(), finite(), finite()], 1..6),
                vec(any::<Option<prop::sample::Index>>(), n_corners),
            )
                .prop_map(move |(on, mut values, picks)| {
                    if !on {
                        return None;
                    }
                    if !dims3 {
                        // Texture coordinates: w is often absent (0).
                        for v in values.iter_mut().step_by(2) {
                            v[2] = 0.0;
                        }
                    }
                    let corners = picks
                        .iter()
                        .map(|p| p.map_or(NONE, |i| i.index(values.len()) as u32))
                        .collect();
                    Some(CornerAttribute { values, corners })
                })
        }

        fn soup() -> impl Strategy<Value = PolygonSoup> {
            (1usize..12, vec(1usize..7, 0..10)).prop_flat_map(|(n_v, sizes)| {
                let n_corners: usize = sizes.iter().sum();
                let n_faces = sizes.len();
                (
                    vec([finite(), finite(), finite()], n_v),
                    vec(0..n_v as u32, n_corners),
                    prop_oneof![Just(0u8), Just(1u8), Just(2u8), Just(3u8)],
                    vec(prop_oneof![Just(1.0), finite()], n_v),
                    vec(
                        prop_oneof![
                            Just([1.0; 4]),
                            (finite(), finite(), finite()).prop_map(|(r, g, b)| [r, g, b, 1.0]),
                            [finite(), finite(), finite(), finite()]
                        ],
                        n_v,
                    ),
                    corner_attr(n_corners, false),
                    corner_attr(n_corners, true),
                    (labels(n_faces), labels(n_faces), labels(n_faces)),
                    (
                        vec("[ -~]{0,12}", 0..3),
                        vec("[a-zA-Z0-9_./]{1,8}", 0..3),
                        any::<bool>(),
                    ),
                    vec(
                        (
                            "[a-z_][a-z0-9\\\\]{0,7}",
                            vec(any::<i64>(), 0..3),
                            vec(finite(), 0..3),
                            vec("[!-~&&[^#]][!-~]{0,5}", 0..3),
                        ),
                        0..4,
                    ),
                )
                    .prop_map(
                        move |(
                            positions,
                            indices,
                            vmode,
                            weights,
                            colors,
                            tex,
                            normals,
                            (o, g, m),
                            (comments, libs, per_vertex),
                            tags,
                        )| {
                            let mut soup = PolygonSoup {
                                positions,
                                ..PolygonSoup::new()
                            };
                            let mut at = 0;
                            for s in &sizes {
                                soup.push_polygon(&indices[at..at + s]);
                                at += s;
                            }
                            let a = &mut soup.attributes;
                            match vmode {
                                1 => a.vertex_weights = Some(weights),
                                2 => a.vertex_colors = Some(colors),
                                3 if soup.positions.len() >= 2 => {
                                    // Both: each vertex carries at most one non-default value.
                                    let (w, c): (Vec<_>, Vec<_>) = weights
                                        .iter()
                                        .zip(&colors)
                                        .enumerate()
                                        .map(
                                            |(i, (&w, &c))| {
                                                if i % 2 == 0 { (w, [1.0; 4]) } else { (1.0, c) }
                                            },
                                        )
                                        .unzip();
                                    a.vertex_weights = Some(w);
                                    a.vertex_colors = Some(c);
                                }
                                _ => {}
                            }
                            if per_vertex {
                                let n = soup.positions.len();
                                a.vertex_normals = normals.map(|c| {
                                    (0..n).map(|i| c.values[i % c.values.len()]).collect()
                                });
                                a.vertex_texcoords = tex.map(|c| {
                                    (0..n)
                                        .map(|i| {
                                            let t = c.values[i % c.values.len()];
                                            [t[0], t[1]]
                                        })
                                        .collect()
                                });
                            } else {
                                a.corner_texcoords = tex;
                                a.corner_normals = normals;
                            }
                            a.face_objects = o;
                            a.face_groups = g;
                            a.face_materials = m;
                            a.comments = comments;
                            a.material_libraries = libs;
                            for (name, ints, floats, strings) in &tags {
                                let strings: Vec<&str> =
                                    strings.iter().map(String::as_str).collect();
                                a.subdivision_tags.push(name, ints, floats, &strings);
                            }
                            soup
                        },
                    )
            })
        }

        /// Whether the reader's per-vertex recognition would turn these corner data into
        /// per-vertex data (then the soup is not in the reader's canonical form).
        fn looks_per_vertex(soup: &PolygonSoup) -> bool {
            let a = &soup.attributes;
            let pv = |c: &CornerAttribute<[f64; 3]>| {
                c.values.len() == soup.n_vertices()
                    && c.corners.iter().zip(&soup.indices).all(|(c, v)| c == v)
            };
            a.corner_normals.as_ref().is_some_and(pv) || a.corner_texcoords.as_ref().is_some_and(pv)
        }

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(256))]

            #[test]
            fn write_read_is_identity(soup in soup()) {
                prop_assume!(!looks_per_vertex(&soup));
                let text = write_vec(&soup);
                let back = read(&text, &ReadOptions::default());
                let back = back.map_err(|e| TestCaseError::fail(format!("{e:?} in {}", String::from_utf8_lossy(&text))))?;
                prop_assert_eq!(&back.soup, &soup, "{}", String::from_utf8_lossy(&text));
                // And the written text is a fixed point.
                prop_assert_eq!(write_vec(&back.soup), text);
            }

            #[test]
            fn arbitrary_bytes_never_panic(bytes in vec(prop_oneof![
                Just(b'v'), Just(b'f'), Just(b't'), Just(b'n'), Just(b' '), Just(b'\n'),
                Just(b'/'), Just(b'-'), Just(b'\\'), Just(b'#'), Just(b'g'), Just(b'\r'),
                b'0'..=b'9', any::<u8>()
            ], 0..200)) {
                let keep = ReadOptions { non_finite: NonFinite::Keep, ..ReadOptions::default() };
                if let Ok(l) = read(&bytes, &keep) {
                    prop_assert!(l.soup.validate().is_ok());
                    let text = write_vec(&l.soup);
                    let back = crate::read_bytes(&text, Format::Obj, &keep);
                    prop_assert!(back.is_ok(), "{:?}", back);
                    let back = back.unwrap().soup;
                    prop_assert_eq!(write_vec(&back), text);
                    if !format!("{:?}", l.soup).contains("NaN") {
                        prop_assert_eq!(back, l.soup);
                    }
                }
            }
        }
    }
}
