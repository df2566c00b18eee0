//! Stanford PLY, ASCII and binary (little- and big-endian), reader and writer.
//!
//! # Supported
//! - `format ascii 1.0`, `format binary_little_endian 1.0`, `format binary_big_endian 1.0`;
//!   a UTF-8 byte-order mark before `ply` is skipped (with a warning), UTF-16 is refused;
//!   header lines may end in `\n` or `\r\n` (the binary body starts right after the `\n`
//!   of `end_header`).
//! - Every scalar type in both spellings: `char`/`int8`, `uchar`/`uint8`, `short`/`int16`,
//!   `ushort`/`uint16`, `int`/`int32`, `uint`/`uint32`, `float`/`float32`,
//!   `double`/`float64`. Lists with a count of any integer type and items of any type.
//! - `comment` lines go to [`Attributes::comments`](egregium_core::Attributes), `obj_info`
//!   lines to `Attributes::obj_info` (text after the keyword and one blank, verbatim).
//!
//! # Mapping to the soup
//! - Element `vertex`: `x y z` → positions (required; any scalar type, integers too; if the
//!   three differ in type they are recorded as `double`, which holds all of them exactly);
//!   `nx ny nz` → `vertex_normals`; `red green blue [alpha]` → `vertex_colors` (integer
//!   channels divided by 255, floats as they are, alpha 1 when absent); the first complete
//!   pair of `u v`, `s t`, `texture_u texture_v` → `vertex_texcoords`. A group whose members
//!   are not all present, scalar and of one type is not mapped: its properties stay extras.
//! - Element `face`: the first integer list named `vertex_indices` or `vertex_index` →
//!   polygons; `red green blue [alpha]` → `face_colors`. A `face` element without such a
//!   list is kept whole as an extra element (with a [`WarningKind::Ignored`](crate::WarningKind::Ignored) warning).
//! - Every other vertex or face property → `extra_vertex` / `extra_face`, every other
//!   element (`edge`, `material`, `tristrips` …) → `extra_elements`, with values as `f64`
//!   and their declared types. The types of the known properties are recorded in
//!   `Attributes::scalar_types`, the declaration order of elements and of vertex and face
//!   properties (names as in the file) in `Attributes::layout`.
//! - Values are converted exactly: ASCII `float` values are parsed as 32-bit floats
//!   (correctly rounded), so ASCII, little- and big-endian files with the same header hold
//!   identical soups.
//!
//! # Writing
//! The writer reproduces the recorded layout: elements and properties in the recorded order
//! under their recorded names, each with its recorded type (types spelled `char` … `double`),
//! then whatever the soup holds that the layout does not mention, in the default order
//! (`x y z nx ny nz red green blue [alpha] u v`, extras; `vertex_indices`, `red green blue`,
//! extras; `vertex`, `face`, extra elements). So read → write → read gives an identical
//! [`PolygonSoup`], in every encoding and across encodings. Known properties whose recorded
//! type cannot hold the current values exactly (integer positions no longer integral, a
//! polygon longer than the count type allows) are widened (`double`, `int`, `uint`); float
//! values are rounded to `float` where that is the recorded type. Extra properties must fit
//! their declared type; otherwise the writer fails with [`Error::Unsupported`]. Types the
//! soup does not record default to `double`, colours to `uchar`, the face list to
//! `list uchar int`. Integer colour types are written as `round(255 c)`, clamped to the
//! type's range. Attributes PLY has no standard place for (OBJ's per-corner texture
//! coordinates and normals, vertex weights `w`, face groups, objects and materials) are
//! not written.
//!
//! # Policies for bad input
//! Errors name the line (header, ASCII body) or the byte offset (binary body):
//! a malformed `format`, `element` or `property` line, an unknown format or version; a missing `end_header`, `format` line or
//! `vertex` element; an element or property declared twice; an element count the remaining
//! bytes cannot hold (checked before anything is reserved: rows of fixed size need
//! `count × row size` bytes, rows with lists at least `count × minimum row size`); a list
//! count that is negative or larger than the remaining bytes can hold; a truncated body; an
//! ASCII row with more or fewer values than properties, or a non-integer value for an
//! integer property; a face index that is negative or not below the vertex count (the
//! error names the face and the offset or line); more than `u32::MAX` vertices or corners.
//! A header line whose first word is no PLY keyword (Blender 2.47's `Created by Blender3D 247
//! …` without `comment`) is skipped with one [`WarningKind::Ignored`](crate::WarningKind::Ignored)
//! warning naming it under [`Strictness::Lenient`](crate::Strictness) (the default), and is an
//! error under `Strictness::Strict`.
//! Repaired or kept, with one summarising [`Warning`](crate::Warning): faces with 0–2 corners
//! ([`WarningKind::DegenerateFace`](crate::WarningKind::DegenerateFace)); NaN or infinite positions under
//! [`NonFinite::Keep`](crate::NonFinite) ([`WarningKind::NonFinite`](crate::WarningKind::NonFinite); rejected by default);
//! bytes or text after the last element ([`WarningKind::Inconsistent`](crate::WarningKind::Inconsistent)). Elements without
//! properties occupy no bytes and no lines.

mod header;
mod read;
#[cfg(test)]
mod tests;
mod write;

use std::io::Write;

use crate::{Error, Loaded, ParseError, PolygonSoup, ReadOptions, WriteOptions};

/// Reads a PLY file (ASCII or binary) from bytes.
///
/// Vertices and faces keep file order; see the [module documentation](self) for how
/// properties map onto the soup and which inputs are repaired or rejected.
///
/// # Errors
/// A [`ParseError`] naming the header line, ASCII line or binary byte offset of the first
/// problem: malformed header, truncated body, a declared count the file cannot hold, bad
/// values, face indices out of range, or NaN/Inf positions under the default
/// [`NonFinite::Reject`](crate::NonFinite) policy.
pub fn read(bytes: &[u8], opts: &ReadOptions) -> Result<Loaded, ParseError> {
    read::read(bytes, opts)
}

/// Writes a soup as PLY: binary little-endian unless `opts.encoding` says otherwise.
///
/// The recorded layout (element and property order, names and types, see
/// [`Attributes::layout`](egregium_core::Attributes) and `scalar_types`) is reproduced, so
/// that reading the output gives back the soup that was read.
///
/// # Errors
/// [`Error::Unsupported`] when the soup cannot be written as PLY (an extra value that does
/// not fit its declared type, a list longer than its count type allows, clashing or
/// malformed names, a comment with a line break, an invalid soup);
/// [`Error::Stream`] when writing fails.
pub fn write(w: &mut dyn Write, soup: &PolygonSoup, opts: &WriteOptions) -> Result<(), Error> {
    write::write(w, soup, opts)
}
