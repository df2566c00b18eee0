//! The PLY header: parsing, and the scalar type names.

use egregium_core::ScalarType;

use crate::error::{Location, STRICT_HINT, Warning, WarningKind};
use crate::text::show;
use crate::{Encoding, ParseError, Strictness};

/// Skipped header lines reported one by one; the rest share a warning.
const MAX_SKIPPED_REPORTED: u64 = 16;

/// What a property holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum PropKind {
    /// One value per row.
    Scalar(ScalarType),
    /// A list per row: `(count type, item type)`.
    List(ScalarType, ScalarType),
}

/// One `property` line.
#[derive(Clone, Debug)]
pub(super) struct PropDecl {
    pub name: String,
    pub kind: PropKind,
}

impl PropDecl {
    /// The scalar type, for scalar properties.
    pub fn scalar(&self) -> Option<ScalarType> {
        match self.kind {
            PropKind::Scalar(t) => Some(t),
            PropKind::List(..) => None,
        }
    }
}

/// One `element` line with its properties.
#[derive(Clone, Debug)]
pub(super) struct ElementDecl {
    pub name: String,
    pub count: usize,
    pub props: Vec<PropDecl>,
    /// Header line of the `element` statement.
    pub line: u64,
}

impl ElementDecl {
    /// Index of the property called `name`.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.props.iter().position(|p| p.name == name)
    }

    /// Smallest number of bytes a binary row can take (lists empty).
    pub fn min_row_bytes(&self) -> usize {
        self.props
            .iter()
            .map(|p| match p.kind {
                PropKind::Scalar(t) => t.size(),
                PropKind::List(c, _) => c.size(),
            })
            .sum()
    }

    /// Whether every property is a scalar (rows of fixed size).
    pub fn all_scalar(&self) -> bool {
        self.props
            .iter()
            .all(|p| matches!(p.kind, PropKind::Scalar(_)))
    }
}

/// A parsed header.
#[derive(Clone, Debug)]
pub(super) struct Header {
    pub encoding: Encoding,
    pub elements: Vec<ElementDecl>,
    pub comments: Vec<String>,
    pub obj_info: Vec<String>,
    /// Offset of the first body byte in the bytes given to [`parse`].
    pub body: usize,
    /// Line number of `end_header`.
    pub end_line: u64,
}

/// The scalar type a PLY type name stands for (both spellings).
pub(super) fn scalar_type(name: &[u8]) -> Option<ScalarType> {
    Some(match name {
        b"char" | b"int8" => ScalarType::I8,
        b"uchar" | b"uint8" => ScalarType::U8,
        b"short" | b"int16" => ScalarType::I16,
        b"ushort" | b"uint16" => ScalarType::U16,
        b"int" | b"int32" => ScalarType::I32,
        b"uint" | b"uint32" => ScalarType::U32,
        b"float" | b"float32" => ScalarType::F32,
        b"double" | b"float64" => ScalarType::F64,
        _ => return None,
    })
}

/// The classic (most widely read) spelling of a scalar type.
pub(super) fn type_name(t: ScalarType) -> &'static str {
    match t {
        ScalarType::I8 => "char",
        ScalarType::U8 => "uchar",
        ScalarType::I16 => "short",
        ScalarType::U16 => "ushort",
        ScalarType::I32 => "int",
        ScalarType::U32 => "uint",
        ScalarType::F32 => "float",
        ScalarType::F64 => "double",
    }
}

fn is_blank(b: u8) -> bool {
    b == b' ' || b == b'\t'
}

/// Splits a header line into blank-separated tokens.
fn tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|&b| is_blank(b)).filter(|t| !t.is_empty())
}

/// Text after a keyword and one blank, verbatim (lossy UTF-8).
fn after_keyword(line: &[u8], keyword: &str) -> String {
    let rest = &line[keyword.len()..];
    let rest = match rest.first() {
        Some(&b) if is_blank(b) => &rest[1..],
        _ => rest,
    };
    String::from_utf8_lossy(rest).into_owned()
}

fn name_of(t: &[u8]) -> String {
    String::from_utf8_lossy(t).into_owned()
}

/// Parses the header of `bytes` (which start at `ply`, after any byte-order mark).
///
/// A line whose first word is no PLY keyword is an error under [`Strictness::Strict`];
/// under [`Strictness::Lenient`] it is skipped with a [`WarningKind::Ignored`] warning naming
/// it (Blender 2.47 wrote `Created by Blender3D 247 …` without `comment`), the first
/// [`MAX_SKIPPED_REPORTED`] one by one and the rest counted in one more.
pub(super) fn parse(
    bytes: &[u8],
    strictness: Strictness,
    warnings: &mut Vec<Warning>,
) -> Result<Header, ParseError> {
    let mut skipped = 0u64;
    let mut first_unreported = 0u64;
    let mut pos = 0usize;
    let mut line_no = 0u64;
    let mut encoding = None;
    let mut elements: Vec<ElementDecl> = Vec::new();
    let mut comments = Vec::new();
    let mut obj_info = Vec::new();
    loop {
        if pos >= bytes.len() {
            return Err(ParseError::line(
                line_no.max(1),
                "the header ends without `end_header`",
            ));
        }
        line_no += 1;
        let (line, next) = match memchr::memchr(b'\n', &bytes[pos..]) {
            Some(i) => (&bytes[pos..pos + i], pos + i + 1),
            None => (&bytes[pos..], bytes.len()),
        };
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        pos = next;
        if line_no == 1 {
            if tokens(line).collect::<Vec<_>>() != [b"ply"] {
                return Err(ParseError::line(
                    1,
                    format!(
                        "not a PLY file: the first line is `{}`, not `ply`",
                        show(line)
                    ),
                ));
            }
            continue;
        }
        let mut tok = tokens(line);
        let Some(keyword) = tok.next() else {
            continue; // blank header line
        };
        let err = |msg: String| ParseError::line(line_no, msg);
        match keyword {
            b"comment" => comments.push(after_keyword(line, "comment")),
            b"obj_info" => obj_info.push(after_keyword(line, "obj_info")),
            b"format" => {
                if encoding.is_some() {
                    return Err(err("a second `format` line".into()));
                }
                let (Some(f), Some(v), None) = (tok.next(), tok.next(), tok.next()) else {
                    return Err(err(format!(
                        "malformed format line `{}`: expected `format ascii|binary_little_endian|binary_big_endian 1.0`",
                        show(line)
                    )));
                };
                let e = match f {
                    b"ascii" => Encoding::Ascii,
                    b"binary_little_endian" => Encoding::BinaryLittleEndian,
                    b"binary_big_endian" => Encoding::BinaryBigEndian,
                    _ => return Err(err(format!("unknown PLY format `{}`", show(f)))),
                };
                if v != b"1.0" && v != b"1" {
                    return Err(err(format!(
                        "unsupported PLY version `{}` (only 1.0 exists)",
                        show(v)
                    )));
                }
                encoding = Some(e);
            }
            b"element" => {
                let (Some(name), Some(count), None) = (tok.next(), tok.next(), tok.next()) else {
                    return Err(err(format!(
                        "malformed element line `{}`: expected `element NAME COUNT`",
                        show(line)
                    )));
                };
                let count = crate::text::parse_u64(count)
                    .and_then(|c| usize::try_from(c).ok())
                    .ok_or_else(|| err(format!("bad element count `{}`", show(count))))?;
                let name = name_of(name);
                if let Some(first) = elements.iter().find(|e| e.name == name) {
                    return Err(err(format!(
                        "element `{name}` declared twice (first on line {})",
                        first.line
                    )));
                }
                elements.push(ElementDecl {
                    name,
                    count,
                    props: Vec::new(),
                    line: line_no,
                });
            }
            b"property" => {
                let Some(element) = elements.last_mut() else {
                    return Err(err("a property before any element".into()));
                };
                let parts: Vec<&[u8]> = tok.collect();
                let ty = |t: &[u8]| {
                    scalar_type(t).ok_or_else(|| err(format!("unknown type `{}`", show(t))))
                };
                let (kind, name) = match parts.as_slice() {
                    [b"list", c, i, name] => {
                        let c = ty(c)?;
                        if !c.is_integer() {
                            return Err(err(format!(
                                "list count type `{}` is not an integer type",
                                type_name(c)
                            )));
                        }
                        (PropKind::List(c, ty(i)?), *name)
                    }
                    [t, name] if *t != b"list" => (PropKind::Scalar(ty(t)?), *name),
                    _ => {
                        return Err(err(format!(
                            "malformed property line `{}`: expected `property TYPE NAME` or `property list COUNT_TYPE ITEM_TYPE NAME`",
                            show(line)
                        )));
                    }
                };
                let name = name_of(name);
                if element.find(&name).is_some() {
                    return Err(err(format!(
                        "property `{name}` declared twice in element `{}`",
                        element.name
                    )));
                }
                element.props.push(PropDecl { name, kind });
            }
            b"end_header" => {
                if tok.next().is_some() {
                    return Err(err(format!(
                        "unexpected text after `end_header`: `{}`",
                        show(line)
                    )));
                }
                let Some(encoding) = encoding else {
                    return Err(err("the header has no `format` line".into()));
                };
                if !elements.iter().any(|e| e.name == "vertex") {
                    return Err(err("the header declares no `vertex` element".into()));
                }
                if skipped > MAX_SKIPPED_REPORTED {
                    warnings.push(Warning {
                        location: Location::Line(first_unreported),
                        kind: WarningKind::Ignored,
                        message: format!(
                            "{} more header lines that are no PLY keyword skipped",
                            skipped - MAX_SKIPPED_REPORTED
                        ),
                    });
                }
                return Ok(Header {
                    encoding,
                    elements,
                    comments,
                    obj_info,
                    body: pos,
                    end_line: line_no,
                });
            }
            _ if strictness == Strictness::Strict => {
                return Err(err(format!("unknown header line `{}`", show(line))));
            }
            _ => {
                skipped += 1;
                if skipped <= MAX_SKIPPED_REPORTED {
                    warnings.push(Warning {
                        location: Location::Line(line_no),
                        kind: WarningKind::Ignored,
                        message: format!(
                            "header line `{}` is no PLY keyword (`comment` missing?): skipped{STRICT_HINT}",
                            show(line)
                        ),
                    });
                } else if skipped == MAX_SKIPPED_REPORTED + 1 {
                    first_unreported = line_no;
                }
            }
        }
    }
}
