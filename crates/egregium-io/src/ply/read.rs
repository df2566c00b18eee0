//! The PLY reader: header → plan (which property goes where) → one pass over the body.
//!
//! Binary bodies take fast paths for the common layouts: elements whose rows are all
//! scalars (fixed row size, decoded from fixed offsets of each row) and a face element
//! holding one `list uchar int|uint` property (triangles checked and copied three indices
//! at a time). Everything else goes through a generic row reader over a [`Source`], which
//! is the same code for ASCII and binary.

use egregium_core::pages::{advise_huge_pages, push_huge};
use egregium_core::{
    Attributes, Element, Layout, PolygonSoup, Property, PropertyData, ScalarType, ScalarTypes,
};

use super::header::{self, ElementDecl, Header, PropKind, type_name};
use crate::text::{self, Cursor, show};
use crate::{
    Encoding, Format, Loaded, Location, NonFinite, ParseError, ReadOptions, Warning, WarningKind,
};

/// Where a property's values go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Dest {
    Pos(usize),
    Normal(usize),
    Color(usize),
    Tex(usize),
    FaceColor(usize),
    Indices,
    /// Column `j` of the element's extra properties.
    Extra(usize),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    Vertex,
    Face,
    Extra,
}

/// How one element is read.
struct ElemPlan {
    role: Role,
    dests: Vec<Dest>,
    normals: Option<ScalarType>,
    colors: Option<ScalarType>,
    alpha: bool,
    texcoords: Option<ScalarType>,
    position: ScalarType,
    face_list: Option<(ScalarType, ScalarType)>,
}

/// Values of an extra property as they are read.
enum Column {
    Scalar(ScalarType, Vec<f64>),
    List {
        count_ty: ScalarType,
        item_ty: ScalarType,
        offsets: Vec<u32>,
        values: Vec<f64>,
    },
}

impl Column {
    fn into_data(self) -> PropertyData {
        match self {
            Self::Scalar(ty, values) => PropertyData::Scalar { ty, values },
            Self::List {
                count_ty,
                item_ty,
                offsets,
                values,
            } => PropertyData::List {
                count_ty,
                item_ty,
                offsets,
                values,
            },
        }
    }
}

/// First occurrence and number of occurrences of something reported once.
#[derive(Default)]
struct Tally {
    n: u64,
    first: Option<(usize, Location)>,
}

impl Tally {
    fn add(&mut self, index: usize, loc: Location) {
        self.n += 1;
        if self.first.is_none() {
            self.first = Some((index, loc));
        }
    }
}

/// Everything the body fills.
#[derive(Default)]
struct Sink {
    positions: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    colors: Vec<[f64; 4]>,
    texcoords: Vec<[f64; 2]>,
    indices: Vec<u32>,
    offsets: Vec<u32>,
    face_colors: Vec<[f64; 4]>,
    /// Declared number of vertices: face indices must be below it.
    n_vertices: u64,
    reject_non_finite: bool,
    non_finite: Tally,
    degenerate: Tally,
}

/// Adds element, row and property to an error's reason.
fn in_row(e: ParseError, el: &str, row: usize, prop: &str) -> ParseError {
    ParseError {
        location: e.location,
        reason: format!("element `{el}` row {row}, property `{prop}`: {}", e.reason),
    }
}

/// Range of an integer type, as `i64`.
fn int_range(ty: ScalarType) -> (i64, i64) {
    match ty {
        ScalarType::I8 => (i8::MIN.into(), i8::MAX.into()),
        ScalarType::U8 => (0, u8::MAX.into()),
        ScalarType::I16 => (i16::MIN.into(), i16::MAX.into()),
        ScalarType::U16 => (0, u16::MAX.into()),
        ScalarType::I32 => (i32::MIN.into(), i32::MAX.into()),
        ScalarType::U32 => (0, u32::MAX.into()),
        ScalarType::F32 | ScalarType::F64 => (i64::MIN, i64::MAX),
    }
}

/// The first `N` bytes of `b` (the caller has checked the length).
#[inline(always)]
fn arr<const N: usize>(b: &[u8]) -> [u8; N] {
    let mut a = [0u8; N];
    a.copy_from_slice(&b[..N]);
    a
}

macro_rules! from_bytes {
    ($t:ty, $be:expr, $b:expr) => {
        if $be {
            <$t>::from_be_bytes(arr($b))
        } else {
            <$t>::from_le_bytes(arr($b))
        }
    };
}

/// Decodes one value of type `ty` from the start of `b` (at least `ty.size()` bytes).
#[inline(always)]
fn decode<const BE: bool>(ty: ScalarType, b: &[u8]) -> f64 {
    match ty {
        ScalarType::I8 => f64::from(b[0] as i8),
        ScalarType::U8 => f64::from(b[0]),
        ScalarType::I16 => f64::from(from_bytes!(i16, BE, b)),
        ScalarType::U16 => f64::from(from_bytes!(u16, BE, b)),
        ScalarType::I32 => f64::from(from_bytes!(i32, BE, b)),
        ScalarType::U32 => f64::from(from_bytes!(u32, BE, b)),
        ScalarType::F32 => f64::from(from_bytes!(f32, BE, b)),
        ScalarType::F64 => from_bytes!(f64, BE, b),
    }
}

/// Decodes one integer of integer type `ty` from the start of `b`.
#[inline(always)]
fn decode_int<const BE: bool>(ty: ScalarType, b: &[u8]) -> i64 {
    match ty {
        ScalarType::I8 => i64::from(b[0] as i8),
        ScalarType::U8 => i64::from(b[0]),
        ScalarType::I16 => i64::from(from_bytes!(i16, BE, b)),
        ScalarType::U16 => i64::from(from_bytes!(u16, BE, b)),
        ScalarType::I32 => i64::from(from_bytes!(i32, BE, b)),
        ScalarType::U32 => i64::from(from_bytes!(u32, BE, b)),
        // Not reached: the header only admits integer count types and integer index lists.
        ScalarType::F32 | ScalarType::F64 => decode::<BE>(ty, b) as i64,
    }
}

/// A stream of values: the ASCII rows or the binary body.
trait Source {
    /// Before each row (ASCII: skips blank lines, fails at the end of the file).
    fn start_row(&mut self) -> Result<(), ParseError>;
    /// After each row (ASCII: the line must end here).
    fn end_row(&mut self) -> Result<(), ParseError>;
    /// One value of type `ty`, as `f64`.
    fn scalar(&mut self, ty: ScalarType) -> Result<f64, ParseError>;
    /// One integer of integer type `ty`.
    fn int(&mut self, ty: ScalarType) -> Result<i64, ParseError>;
    /// Where the next value starts.
    fn loc(&self) -> Location;
    /// A list length of type `ty` whose items take `item_size` bytes each in binary:
    /// non-negative, and small enough for what remains of the file.
    fn count(&mut self, ty: ScalarType, item_size: usize) -> Result<usize, ParseError>;
}

/// The binary body.
struct Bin<'a, const BE: bool> {
    b: &'a [u8],
    pos: usize,
    /// Bytes before `b[0]` in the file (a byte-order mark).
    base: u64,
}

impl<const BE: bool> Bin<'_, BE> {
    fn at(&self, pos: usize) -> Location {
        Location::Byte(self.base + pos as u64)
    }

    fn remaining(&self) -> usize {
        self.b.len() - self.pos
    }

    fn truncated(&self, pos: usize) -> ParseError {
        ParseError {
            location: self.at(pos),
            reason: "unexpected end of file: the header declares more data than the file holds"
                .into(),
        }
    }
}

impl<const BE: bool> Source for Bin<'_, BE> {
    #[inline]
    fn start_row(&mut self) -> Result<(), ParseError> {
        Ok(())
    }

    #[inline]
    fn end_row(&mut self) -> Result<(), ParseError> {
        Ok(())
    }

    #[inline]
    fn scalar(&mut self, ty: ScalarType) -> Result<f64, ParseError> {
        let n = ty.size();
        if self.remaining() < n {
            return Err(self.truncated(self.pos));
        }
        let v = decode::<BE>(ty, &self.b[self.pos..]);
        self.pos += n;
        Ok(v)
    }

    #[inline]
    fn int(&mut self, ty: ScalarType) -> Result<i64, ParseError> {
        let n = ty.size();
        if self.remaining() < n {
            return Err(self.truncated(self.pos));
        }
        let v = decode_int::<BE>(ty, &self.b[self.pos..]);
        self.pos += n;
        Ok(v)
    }

    #[inline]
    fn loc(&self) -> Location {
        self.at(self.pos)
    }

    #[inline]
    fn count(&mut self, ty: ScalarType, item_size: usize) -> Result<usize, ParseError> {
        let start = self.pos;
        let n = self.int(ty)?;
        if n < 0 {
            return Err(ParseError {
                location: self.at(start),
                reason: format!("negative list length {n}"),
            });
        }
        let need = (n as u128) * (item_size as u128);
        if need > self.remaining() as u128 {
            return Err(ParseError {
                location: self.at(start),
                reason: format!(
                    "list length {n} needs {need} bytes, but only {} remain",
                    self.remaining()
                ),
            });
        }
        Ok(n as usize)
    }
}

/// The ASCII body: one row per line.
struct Txt<'a> {
    c: Cursor<'a>,
}

impl Txt<'_> {
    /// Whether the byte at `i` ends a token.
    #[inline(always)]
    fn ends_token(&self, i: usize) -> bool {
        self.c
            .bytes
            .get(i)
            .is_none_or(|&b| b == b'\n' || text::is_space(b))
    }

    /// The next token as a plain decimal integer (`-`? digits, at most 18), without a
    /// separate scan for the token's end; `None` leaves the cursor for the careful path.
    #[inline(always)]
    fn fast_int(&mut self) -> Option<i64> {
        self.c.skip_spaces();
        let b = self.c.bytes;
        let mut i = self.c.pos;
        let neg = b.get(i) == Some(&b'-');
        i += usize::from(neg);
        let start = i;
        let mut v: i64 = 0;
        while let Some(&c) = b.get(i) {
            let d = c.wrapping_sub(b'0');
            if d > 9 {
                break;
            }
            // Wraps only past 18 digits, which are refused below.
            v = v.wrapping_mul(10).wrapping_add(i64::from(d));
            i += 1;
        }
        if i == start || i - start > 18 || !self.ends_token(i) {
            return None;
        }
        self.c.pos = i;
        Some(if neg { -v } else { v })
    }

    /// The next token as a float, parsed in place; `None` leaves the cursor for the
    /// careful path.
    #[inline(always)]
    fn fast_float<T: fast_float2::FastFloat>(&mut self) -> Option<T> {
        self.c.skip_spaces();
        let rest = &self.c.bytes[self.c.pos..];
        let (x, n) = fast_float2::parse_partial::<T, _>(rest).ok()?;
        if n == 0 || !self.ends_token(self.c.pos + n) {
            return None;
        }
        self.c.pos += n;
        Some(x)
    }

    fn token(&mut self) -> Result<&[u8], ParseError> {
        let line = self.c.line;
        self.c.token().ok_or_else(|| {
            ParseError::line(
                line,
                "missing value: the row has fewer values than the element has properties",
            )
        })
    }

    /// Skips blank lines; whether anything but white space remains.
    fn skip_blank(&mut self) -> bool {
        loop {
            self.c.skip_spaces();
            if self.c.at_end() {
                return false;
            }
            if self.c.bytes[self.c.pos] == b'\n' {
                self.c.next_line();
            } else {
                return true;
            }
        }
    }
}

impl Source for Txt<'_> {
    fn start_row(&mut self) -> Result<(), ParseError> {
        if self.skip_blank() {
            Ok(())
        } else {
            Err(self
                .c
                .error("unexpected end of file: the header declares more rows than the file holds"))
        }
    }

    fn end_row(&mut self) -> Result<(), ParseError> {
        let line = self.c.line;
        if !self.c.at_line_end() {
            let extra = self.c.token().unwrap_or_default();
            return Err(ParseError::line(
                line,
                format!(
                    "more values than properties: `{}` after the last property",
                    show(extra)
                ),
            ));
        }
        self.c.next_line();
        Ok(())
    }

    #[inline]
    fn scalar(&mut self, ty: ScalarType) -> Result<f64, ParseError> {
        match ty {
            ScalarType::F32 => {
                if let Some(x) = self.fast_float::<f32>() {
                    return Ok(f64::from(x));
                }
                let line = self.c.line;
                let t = self.token()?;
                text::parse_f32(t)
                    .map(f64::from)
                    .ok_or_else(|| ParseError::line(line, format!("bad number `{}`", show(t))))
            }
            ScalarType::F64 => {
                if let Some(x) = self.fast_float::<f64>() {
                    return Ok(x);
                }
                let line = self.c.line;
                let t = self.token()?;
                text::parse_f64(t)
                    .ok_or_else(|| ParseError::line(line, format!("bad number `{}`", show(t))))
            }
            _ => self.int(ty).map(|v| v as f64),
        }
    }

    #[inline]
    fn int(&mut self, ty: ScalarType) -> Result<i64, ParseError> {
        let (lo, hi) = int_range(ty);
        let at = self.c.pos;
        if let Some(v) = self.fast_int() {
            if v >= lo && v <= hi {
                return Ok(v);
            }
            self.c.pos = at; // the careful path reports it
        }
        let line = self.c.line;
        let t = self.token()?;
        let v = text::parse_i64(t).ok_or_else(|| {
            ParseError::line(
                line,
                format!("`{}` is not an integer (type `{}`)", show(t), type_name(ty)),
            )
        })?;
        if v < lo || v > hi {
            return Err(ParseError::line(
                line,
                format!("{v} is out of range for type `{}`", type_name(ty)),
            ));
        }
        Ok(v)
    }

    fn loc(&self) -> Location {
        Location::Line(self.c.line)
    }

    fn count(&mut self, ty: ScalarType, _item_size: usize) -> Result<usize, ParseError> {
        let line = self.c.line;
        let n = self.int(ty)?;
        if n < 0 {
            return Err(ParseError::line(line, format!("negative list length {n}")));
        }
        // Each item takes at least two bytes of the rest of the file.
        let left = self.c.bytes.len() - self.c.pos;
        if n as u128 > (left as u128) / 2 + 1 {
            return Err(ParseError::line(
                line,
                format!("list length {n} is larger than the rest of the file can hold"),
            ));
        }
        Ok(n as usize)
    }
}

/// Finds a group of scalar properties of one type, all present.
fn group(el: &ElementDecl, names: &[&str]) -> Option<(Vec<usize>, ScalarType)> {
    let mut idx = Vec::with_capacity(names.len());
    let mut ty = None;
    for n in names {
        let i = el.find(n)?;
        let t = el.props[i].scalar()?;
        if *ty.get_or_insert(t) != t {
            return None;
        }
        idx.push(i);
    }
    Some((idx, ty?))
}

/// Adds `alpha` to a colour group when it is a scalar of the same type.
fn alpha_of(el: &ElementDecl, ty: ScalarType) -> Option<usize> {
    let i = el.find("alpha")?;
    (el.props[i].scalar() == Some(ty)).then_some(i)
}

const TEXCOORD_NAMES: [[&str; 2]; 3] = [["u", "v"], ["s", "t"], ["texture_u", "texture_v"]];

impl ElemPlan {
    fn new(role: Role, el: &ElementDecl) -> Self {
        Self {
            role,
            dests: vec![Dest::Extra(usize::MAX); el.props.len()],
            normals: None,
            colors: None,
            alpha: false,
            texcoords: None,
            position: ScalarType::F64,
            face_list: None,
        }
    }

    /// Numbers the properties without a known destination as extra columns.
    fn number_extras(&mut self) {
        let mut j = 0;
        for d in &mut self.dests {
            if let Dest::Extra(k) = d {
                *k = j;
                j += 1;
            }
        }
    }

    fn vertex(el: &ElementDecl) -> Result<Self, ParseError> {
        let mut plan = Self::new(Role::Vertex, el);
        let mut types = [ScalarType::F64; 3];
        for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
            let i = el.find(name).ok_or_else(|| {
                ParseError::line(
                    el.line,
                    format!("the vertex element has no property `{name}`"),
                )
            })?;
            types[k] = el.props[i].scalar().ok_or_else(|| {
                ParseError::line(el.line, format!("vertex property `{name}` is a list"))
            })?;
            plan.dests[i] = Dest::Pos(k);
        }
        // Mixed types are recorded as double, which holds every one of them exactly.
        plan.position = if types[1] == types[0] && types[2] == types[0] {
            types[0]
        } else {
            ScalarType::F64
        };
        if let Some((idx, ty)) = group(el, &["nx", "ny", "nz"]) {
            for (k, i) in idx.into_iter().enumerate() {
                plan.dests[i] = Dest::Normal(k);
            }
            plan.normals = Some(ty);
        }
        if let Some((idx, ty)) = group(el, &["red", "green", "blue"]) {
            for (k, i) in idx.into_iter().enumerate() {
                plan.dests[i] = Dest::Color(k);
            }
            if let Some(i) = alpha_of(el, ty) {
                plan.dests[i] = Dest::Color(3);
                plan.alpha = true;
            }
            plan.colors = Some(ty);
        }
        if let Some((idx, ty)) = TEXCOORD_NAMES.iter().find_map(|names| group(el, names)) {
            for (k, i) in idx.into_iter().enumerate() {
                plan.dests[i] = Dest::Tex(k);
            }
            plan.texcoords = Some(ty);
        }
        plan.number_extras();
        Ok(plan)
    }

    /// The face plan, or `None` when the element has no integer index list.
    fn face(el: &ElementDecl) -> Option<Self> {
        let mut plan = Self::new(Role::Face, el);
        let i = ["vertex_indices", "vertex_index"].iter().find_map(|n| {
            let i = el.find(n)?;
            match el.props[i].kind {
                PropKind::List(c, t) if t.is_integer() => Some((i, c, t)),
                _ => None,
            }
        });
        let (i, c, t) = i?;
        plan.dests[i] = Dest::Indices;
        plan.face_list = Some((c, t));
        if let Some((idx, ty)) = group(el, &["red", "green", "blue"]) {
            for (k, i) in idx.into_iter().enumerate() {
                plan.dests[i] = Dest::FaceColor(k);
            }
            if let Some(i) = alpha_of(el, ty) {
                plan.dests[i] = Dest::FaceColor(3);
                plan.alpha = true;
            }
            plan.colors = Some(ty);
        }
        plan.number_extras();
        Some(plan)
    }

    fn extra(el: &ElementDecl) -> Self {
        let mut plan = Self::new(Role::Extra, el);
        plan.number_extras();
        plan
    }
}

/// Empty columns for the extra properties of an element (room is reserved by [`reserve`]
/// once the declared count has been checked against the file size).
fn columns(el: &ElementDecl, plan: &ElemPlan) -> Vec<Column> {
    el.props
        .iter()
        .zip(&plan.dests)
        .filter(|(_, d)| matches!(d, Dest::Extra(_)))
        .map(|(p, _)| match p.kind {
            PropKind::Scalar(t) => Column::Scalar(t, Vec::new()),
            PropKind::List(c, t) => Column::List {
                count_ty: c,
                item_ty: t,
                offsets: vec![0],
                values: Vec::new(),
            },
        })
        .collect()
}

/// One row's known values, before they are pushed.
struct Row {
    p: [f64; 3],
    n: [f64; 3],
    c: [f64; 4],
    t: [f64; 2],
}

impl Row {
    const NEW: Self = Self {
        p: [0.0; 3],
        n: [0.0; 3],
        c: [0.0, 0.0, 0.0, 1.0],
        t: [0.0; 2],
    };

    #[inline(always)]
    fn set(&mut self, d: Dest, v: f64, cols: &mut [Column]) {
        match d {
            Dest::Pos(k) => self.p[k] = v,
            Dest::Normal(k) => self.n[k] = v,
            Dest::Color(k) | Dest::FaceColor(k) => self.c[k] = v,
            Dest::Tex(k) => self.t[k] = v,
            Dest::Extra(j) => {
                if let Some(Column::Scalar(_, values)) = cols.get_mut(j) {
                    values.push(v);
                }
            }
            Dest::Indices => {}
        }
    }
}

/// Colour channels in [0, 1]: integer channels divided by 255.
#[inline(always)]
fn scaled_color(mut c: [f64; 4], ty: ScalarType, alpha: bool) -> [f64; 4] {
    if ty.is_integer() {
        let n = if alpha { 4 } else { 3 };
        for x in &mut c[..n] {
            *x /= 255.0;
        }
    }
    c
}

impl Sink {
    /// Pushes a finished row of a vertex or face element.
    #[inline(always)]
    fn finish(
        &mut self,
        plan: &ElemPlan,
        row: &Row,
        index: usize,
        loc: impl Fn() -> Location,
    ) -> Result<(), ParseError> {
        match plan.role {
            Role::Vertex => {
                if !(row.p[0].is_finite() && row.p[1].is_finite() && row.p[2].is_finite()) {
                    if self.reject_non_finite {
                        return Err(ParseError {
                            location: loc(),
                            reason: format!(
                                "vertex {index} has a NaN or infinite coordinate {:?} (rejected by default; NonFinite::Keep, or --keep-non-finite, keeps it)",
                                row.p
                            ),
                        });
                    }
                    self.non_finite.add(index, loc());
                }
                self.positions.push(row.p);
                if plan.normals.is_some() {
                    self.normals.push(row.n);
                }
                if let Some(ty) = plan.colors {
                    self.colors.push(scaled_color(row.c, ty, plan.alpha));
                }
                if plan.texcoords.is_some() {
                    self.texcoords.push(row.t);
                }
            }
            Role::Face => {
                if let Some(ty) = plan.colors {
                    self.face_colors.push(scaled_color(row.c, ty, plan.alpha));
                }
            }
            Role::Extra => {}
        }
        Ok(())
    }

    /// Closes a polygon: records its end, counts it when degenerate.
    #[inline(always)]
    fn end_polygon(&mut self, face: usize, loc: Location) -> Result<(), ParseError> {
        let end = u32::try_from(self.indices.len()).map_err(|_| ParseError {
            location: loc,
            reason: format!("face {face}: more than u32::MAX polygon corners in all"),
        })?;
        let start = *self.offsets.last().unwrap_or(&0);
        if end - start < 3 {
            self.degenerate.add(face, loc);
        }
        self.offsets.push(end);
        Ok(())
    }

    fn bad_index(&self, face: usize, corner: usize, v: i64, loc: Location) -> ParseError {
        let what = if v < 0 {
            "a negative vertex index".to_string()
        } else {
            format!(
                "vertex {v}, but there are only {} vertices",
                self.n_vertices
            )
        };
        ParseError {
            location: loc,
            reason: format!("face {face}, corner {corner} refers to {what}"),
        }
    }
}

/// Reads the rows of one element through the generic [`Source`].
fn read_rows<S: Source>(
    src: &mut S,
    el: &ElementDecl,
    plan: &ElemPlan,
    cols: &mut [Column],
    sink: &mut Sink,
) -> Result<(), ParseError> {
    for r in 0..el.count {
        let row_loc = src.loc();
        src.start_row()
            .map_err(|e| in_row(e, &el.name, r, &el.props[0].name))?;
        let row_loc = match row_loc {
            Location::Byte(_) => row_loc,
            _ => src.loc(),
        };
        let mut row = Row::NEW;
        for (p, &d) in el.props.iter().zip(&plan.dests) {
            let ctx = |e| in_row(e, &el.name, r, &p.name);
            match p.kind {
                PropKind::Scalar(ty) => {
                    let v = src.scalar(ty).map_err(ctx)?;
                    row.set(d, v, cols);
                }
                PropKind::List(ct, it) => {
                    let n = src.count(ct, it.size()).map_err(ctx)?;
                    if d == Dest::Indices {
                        let limit = sink.n_vertices as i64;
                        for k in 0..n {
                            let loc = src.loc();
                            let v = src.int(it).map_err(ctx)?;
                            if !(0..limit).contains(&v) {
                                return Err(sink.bad_index(r, k, v, loc));
                            }
                            push_huge(&mut sink.indices, v as u32);
                        }
                        sink.end_polygon(r, row_loc)?;
                    } else if let Dest::Extra(j) = d
                        && let Some(Column::List {
                            offsets, values, ..
                        }) = cols.get_mut(j)
                    {
                        for _ in 0..n {
                            values.push(src.scalar(it).map_err(ctx)?);
                        }
                        let end = u32::try_from(values.len()).map_err(|_| {
                            ctx(ParseError {
                                location: row_loc,
                                reason: "more than u32::MAX list items in all".into(),
                            })
                        })?;
                        offsets.push(end);
                    }
                }
            }
        }
        src.end_row()
            .map_err(|e| in_row(e, &el.name, r, &el.props[el.props.len() - 1].name))?;
        sink.finish(plan, &row, r, || row_loc)?;
    }
    Ok(())
}

/// Binary rows of fixed size (all properties scalar), decoded at fixed offsets.
fn read_fixed<const BE: bool>(
    src: &mut Bin<'_, BE>,
    el: &ElementDecl,
    plan: &ElemPlan,
    cols: &mut [Column],
    sink: &mut Sink,
) -> Result<(), ParseError> {
    let row_size = el.min_row_bytes();
    // Checked by the caller: count × row_size ≤ remaining.
    let len = el.count * row_size;
    let data = &src.b[src.pos..src.pos + len];
    let mut layout = Vec::with_capacity(el.props.len());
    let mut off = 0;
    for (p, &d) in el.props.iter().zip(&plan.dests) {
        let ty = p.scalar().unwrap_or(ScalarType::U8);
        layout.push((off, ty, d));
        off += ty.size();
    }
    // Positions stored as three floats: decode them directly, the rest through the table.
    let pos_f32 = (plan.role == Role::Vertex && plan.position == ScalarType::F32).then(|| {
        let mut o = [0usize; 3];
        for &(off, _, d) in &layout {
            if let Dest::Pos(k) = d {
                o[k] = off;
            }
        }
        o
    });
    if pos_f32.is_some() {
        layout.retain(|&(_, _, d)| !matches!(d, Dest::Pos(_)));
    }
    let start = src.pos;
    if let (Some([a, b, c]), true) = (pos_f32, layout.is_empty()) {
        // Only `float x y z` (in any order, with no other property): the positions stay in
        // registers from the bytes to the vector.
        for (r, bytes) in data.chunks_exact(row_size).enumerate() {
            let p = [
                f64::from(from_bytes!(f32, BE, &bytes[a..])),
                f64::from(from_bytes!(f32, BE, &bytes[b..])),
                f64::from(from_bytes!(f32, BE, &bytes[c..])),
            ];
            if !(p[0].is_finite() && p[1].is_finite() && p[2].is_finite()) {
                let row = Row { p, ..Row::NEW };
                sink.finish(plan, &row, r, || src.at(start + r * row_size))?;
            } else {
                sink.positions.push(p);
            }
        }
        src.pos += len;
        return Ok(());
    }
    for (r, bytes) in data.chunks_exact(row_size.max(1)).enumerate() {
        let mut row = Row::NEW;
        if let Some([a, b, c]) = pos_f32 {
            row.p = [
                f64::from(from_bytes!(f32, BE, &bytes[a..])),
                f64::from(from_bytes!(f32, BE, &bytes[b..])),
                f64::from(from_bytes!(f32, BE, &bytes[c..])),
            ];
        }
        for &(off, ty, d) in &layout {
            row.set(d, decode::<BE>(ty, &bytes[off..]), cols);
        }
        sink.finish(plan, &row, r, || src.at(start + r * row_size))?;
    }
    src.pos += len;
    Ok(())
}

/// A face element of one `list uchar int|uint` property: the usual triangle mesh layout.
fn read_faces_u8<const BE: bool>(
    src: &mut Bin<'_, BE>,
    el: &ElementDecl,
    item: ScalarType,
    sink: &mut Sink,
) -> Result<(), ParseError> {
    let b = src.b;
    let mut p = src.pos;
    // Negative `int` indices read as u32 are at least 2^31: excluded by the limit.
    let limit = if item == ScalarType::I32 {
        sink.n_vertices.min(1 << 31)
    } else {
        sink.n_vertices
    };
    let idx = |q: usize| from_bytes!(u32, BE, &b[q..]);
    let mut f = 0;
    while f < el.count {
        // A run of valid triangles, 13 bytes each: no per-face length or bounds checks.
        let run = (el.count - f).min((b.len() - p) / 13);
        let base = sink.indices.len();
        if u32::try_from(base + 3 * run).is_ok() {
            // Local vectors: their lengths stay in registers.
            let mut indices = std::mem::take(&mut sink.indices);
            let mut offsets = std::mem::take(&mut sink.offsets);
            let mut k = 0;
            for t in b[p..p + 13 * run].chunks_exact(13) {
                let i0 = from_bytes!(u32, BE, &t[1..]);
                let i1 = from_bytes!(u32, BE, &t[5..]);
                let i2 = from_bytes!(u32, BE, &t[9..]);
                if t[0] != 3 || u64::from(i0.max(i1).max(i2)) >= limit {
                    break;
                }
                indices.extend_from_slice(&[i0, i1, i2]);
                k += 1;
                offsets.push((base + 3 * k) as u32);
            }
            sink.indices = indices;
            sink.offsets = offsets;
            f += k;
            p += 13 * k;
            if f == el.count {
                break;
            }
        }
        // One face of any other kind (or an error).
        let Some(&n) = b.get(p) else {
            return Err(in_row(src.truncated(p), &el.name, f, &el.props[0].name));
        };
        let n = usize::from(n);
        let need = 1 + 4 * n;
        if b.len() - p < need {
            return Err(in_row(
                ParseError {
                    location: src.at(p),
                    reason: format!(
                        "list length {n} needs {} bytes, but only {} remain",
                        4 * n,
                        b.len() - p - 1
                    ),
                },
                &el.name,
                f,
                &el.props[0].name,
            ));
        }
        for k in 0..n {
            let q = p + 1 + 4 * k;
            let v = idx(q);
            if u64::from(v) >= limit {
                let v = if item == ScalarType::I32 {
                    i64::from(v as i32)
                } else {
                    i64::from(v)
                };
                return Err(sink.bad_index(f, k, v, src.at(q)));
            }
            push_huge(&mut sink.indices, v);
        }
        sink.end_polygon(f, src.at(p))?;
        p += need;
        f += 1;
    }
    src.pos = p;
    Ok(())
}

/// Reads a binary body.
fn read_binary<const BE: bool>(
    src: &mut Bin<'_, BE>,
    h: &Header,
    plans: &[ElemPlan],
    cols: &mut [Vec<Column>],
    sink: &mut Sink,
) -> Result<(), ParseError> {
    for ((el, plan), cols) in h.elements.iter().zip(plans).zip(cols.iter_mut()) {
        let min = el.min_row_bytes();
        if min == 0 {
            continue; // rows without properties occupy no bytes
        }
        if (el.count as u128) * (min as u128) > src.remaining() as u128 {
            return Err(ParseError {
                location: src.loc(),
                reason: format!(
                    "element `{}` declares {} rows of at least {min} bytes, but only {} bytes remain",
                    el.name,
                    el.count,
                    src.remaining()
                ),
            });
        }
        reserve(el, plan, cols, sink, src.remaining() / 4);
        if el.all_scalar() {
            read_fixed(src, el, plan, cols, sink)?;
        } else if let (Role::Face, [p]) = (plan.role, el.props.as_slice())
            && let PropKind::List(ScalarType::U8, it @ (ScalarType::I32 | ScalarType::U32)) = p.kind
        {
            read_faces_u8(src, el, it, sink)?;
        } else {
            read_rows(src, el, plan, cols, sink)?;
        }
    }
    Ok(())
}

/// Reserves room for an element's values, once its count has been checked against the
/// remaining bytes; `max_corners` caps the corner guess.
fn reserve(
    el: &ElementDecl,
    plan: &ElemPlan,
    cols: &mut [Column],
    sink: &mut Sink,
    max_corners: usize,
) {
    let n = el.count;
    for c in cols {
        match c {
            Column::Scalar(_, v) => v.reserve_exact(n),
            Column::List { offsets, .. } => offsets.reserve_exact(n),
        }
    }
    match plan.role {
        Role::Vertex => {
            sink.positions.reserve_exact(n);
            advise_huge_pages(&mut sink.positions);
            if plan.normals.is_some() {
                sink.normals.reserve_exact(n);
            }
            if plan.colors.is_some() {
                sink.colors.reserve_exact(n);
            }
            if plan.texcoords.is_some() {
                sink.texcoords.reserve_exact(n);
            }
        }
        Role::Face => {
            sink.offsets.reserve_exact(n);
            sink.indices.reserve(n.saturating_mul(3).min(max_corners));
            advise_huge_pages(&mut sink.offsets);
            advise_huge_pages(&mut sink.indices);
            if plan.colors.is_some() {
                sink.face_colors.reserve_exact(n);
            }
        }
        Role::Extra => {}
    }
}

/// Reads an ASCII body.
fn read_ascii(
    src: &mut Txt<'_>,
    h: &Header,
    plans: &[ElemPlan],
    cols: &mut [Vec<Column>],
    sink: &mut Sink,
) -> Result<(), ParseError> {
    for ((el, plan), cols) in h.elements.iter().zip(plans).zip(cols.iter_mut()) {
        let tokens = el.props.len();
        if tokens == 0 {
            continue; // rows without properties occupy no lines
        }
        // Each value takes at least one character and one separator.
        let left = src.c.bytes.len() - src.c.pos;
        if (el.count as u128) * (2 * tokens as u128) > left as u128 + 1 {
            return Err(src.c.error(format!(
                "element `{}` declares {} rows of {tokens} values, but only {left} bytes remain",
                el.name, el.count
            )));
        }
        reserve(el, plan, cols, sink, left / 2);
        read_rows(src, el, plan, cols, sink)?;
    }
    Ok(())
}

pub(super) fn read(bytes: &[u8], opts: &ReadOptions) -> Result<Loaded, ParseError> {
    let mut warnings = Vec::new();
    let b = text::strip_bom(bytes, &mut warnings)?;
    let base = (bytes.len() - b.len()) as u64;
    let h = header::parse(b, opts.strictness, &mut warnings)?;

    let mut plans = Vec::with_capacity(h.elements.len());
    let mut sink = Sink {
        reject_non_finite: opts.non_finite == NonFinite::Reject,
        ..Sink::default()
    };
    for el in &h.elements {
        let plan = match el.name.as_str() {
            "vertex" => {
                if u32::try_from(el.count).is_err() {
                    return Err(ParseError::line(
                        el.line,
                        format!("{} vertices exceed the u32 index range", el.count),
                    ));
                }
                sink.n_vertices = el.count as u64;
                ElemPlan::vertex(el)?
            }
            "face" => ElemPlan::face(el).unwrap_or_else(|| {
                warnings.push(Warning {
                    location: Location::Line(el.line),
                    kind: WarningKind::Ignored,
                    message: "the face element has no integer `vertex_indices` list: kept as an extra element, no polygons read".into(),
                });
                ElemPlan::extra(el)
            }),
            _ => ElemPlan::extra(el),
        };
        plans.push(plan);
    }
    sink.offsets.push(0);
    let mut cols: Vec<Vec<Column>> = h
        .elements
        .iter()
        .zip(&plans)
        .map(|(el, plan)| {
            if el.props.is_empty() {
                Vec::new()
            } else {
                columns(el, plan)
            }
        })
        .collect();

    match h.encoding {
        Encoding::Ascii => {
            let mut src = Txt {
                c: Cursor {
                    bytes: b,
                    pos: h.body,
                    line: h.end_line + 1,
                },
            };
            read_ascii(&mut src, &h, &plans, &mut cols, &mut sink)?;
            if src.skip_blank() {
                warnings.push(Warning {
                    location: src.loc(),
                    kind: WarningKind::Inconsistent,
                    message: "text after the last element ignored".into(),
                });
            }
        }
        Encoding::BinaryLittleEndian => {
            let mut src = Bin::<false> {
                b,
                pos: h.body,
                base,
            };
            read_binary(&mut src, &h, &plans, &mut cols, &mut sink)?;
            trailing(&src, &mut warnings);
        }
        Encoding::BinaryBigEndian => {
            let mut src = Bin::<true> {
                b,
                pos: h.body,
                base,
            };
            read_binary(&mut src, &h, &plans, &mut cols, &mut sink)?;
            trailing(&src, &mut warnings);
        }
    }
    Ok(assemble(h, plans, cols, sink, warnings))
}

fn trailing<const BE: bool>(src: &Bin<'_, BE>, warnings: &mut Vec<Warning>) {
    let n = src.remaining();
    if n > 0 {
        warnings.push(Warning {
            location: src.loc(),
            kind: WarningKind::Inconsistent,
            message: format!("{n} bytes after the last element ignored"),
        });
    }
}

/// Builds the soup from what was read.
fn assemble(
    h: Header,
    plans: Vec<ElemPlan>,
    cols: Vec<Vec<Column>>,
    sink: Sink,
    mut warnings: Vec<Warning>,
) -> Loaded {
    let mut attributes = Attributes {
        comments: h.comments,
        obj_info: h.obj_info,
        ..Attributes::default()
    };
    let mut st = ScalarTypes::default();
    let mut layout = Layout::default();
    for ((el, plan), cols) in h.elements.into_iter().zip(plans).zip(cols) {
        layout.elements.push(el.name.clone());
        let names: Vec<String> = el
            .props
            .iter()
            .zip(&plan.dests)
            .filter(|(_, d)| matches!(d, Dest::Extra(_)))
            .map(|(p, _)| p.name.clone())
            .collect();
        let props: Vec<Property> = names
            .into_iter()
            .zip(cols)
            .map(|(name, c)| Property {
                name,
                data: c.into_data(),
            })
            .collect();
        match plan.role {
            Role::Vertex => {
                layout.vertex_properties = el.props.into_iter().map(|p| p.name).collect();
                st.position = Some(plan.position);
                st.normal = plan.normals;
                st.color = plan.colors;
                st.texcoord = plan.texcoords;
                attributes.extra_vertex = props;
            }
            Role::Face => {
                layout.face_properties = el.props.into_iter().map(|p| p.name).collect();
                st.face_list = plan.face_list;
                st.face_color = plan.colors;
                attributes.extra_face = props;
            }
            Role::Extra => attributes.extra_elements.push(Element {
                name: el.name,
                count: el.count,
                properties: props,
            }),
        }
        if plan.role == Role::Vertex {
            if plan.normals.is_some() {
                attributes.vertex_normals = Some(Vec::new());
            }
            if plan.colors.is_some() {
                attributes.vertex_colors = Some(Vec::new());
            }
            if plan.texcoords.is_some() {
                attributes.vertex_texcoords = Some(Vec::new());
            }
        } else if plan.role == Role::Face && plan.colors.is_some() {
            attributes.face_colors = Some(Vec::new());
        }
    }
    if attributes.vertex_normals.is_some() {
        attributes.vertex_normals = Some(sink.normals);
    }
    if attributes.vertex_colors.is_some() {
        attributes.vertex_colors = Some(sink.colors);
    }
    if attributes.vertex_texcoords.is_some() {
        attributes.vertex_texcoords = Some(sink.texcoords);
    }
    if attributes.face_colors.is_some() {
        attributes.face_colors = Some(sink.face_colors);
    }
    attributes.scalar_types = st;
    attributes.layout = layout;
    if let Some((f, loc)) = sink.degenerate.first {
        warnings.push(Warning {
            location: loc,
            kind: WarningKind::DegenerateFace,
            message: format!(
                "{} faces with fewer than 3 corners kept as given (the first is face {f})",
                sink.degenerate.n
            ),
        });
    }
    if let Some((v, loc)) = sink.non_finite.first {
        warnings.push(Warning {
            location: loc,
            kind: WarningKind::NonFinite,
            message: format!(
                "{} vertices with NaN or infinite coordinates kept (the first is vertex {v})",
                sink.non_finite.n
            ),
        });
    }
    Loaded {
        soup: PolygonSoup {
            positions: sink.positions,
            indices: sink.indices,
            offsets: sink.offsets,
            attributes,
        },
        format: Format::Ply,
        encoding: h.encoding,
        warnings,
    }
}
