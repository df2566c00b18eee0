//! Readers and writers for OBJ, PLY, STL and OFF.
//!
//! Every reader produces a [`PolygonSoup`] that keeps what the file holds: vertices in file
//! order (unreferenced ones included), polygons of any size in file order, and the attributes
//! the format carries (see [`egregium_core::Attributes`]). Every writer consumes one and keeps
//! vertex and face order, so that read → write → read is the identity on everything both
//! formats can hold.
//!
//! Bad input never panics: readers return [`Error::Parse`] naming the line or byte offset,
//! or repair by a documented policy and report a [`Warning`]. Declared counts are capped by
//! what the remaining bytes can hold before anything is reserved.
//!
//! ```
//! use egregium_io::{Format, ReadOptions, WarningKind, read_bytes};
//!
//! // An OBJ whose corner refers to a texture coordinate the file does not have: read
//! // leniently (the geometry loads, the attribute is dropped with one warning) ...
//! let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/2\n";
//! let loaded = read_bytes(obj, Format::Obj, &ReadOptions::default())?;
//! assert_eq!((loaded.soup.n_vertices(), loaded.soup.n_faces()), (3, 1));
//! assert!(loaded.warnings.iter().any(|w| w.kind == WarningKind::MissingReference));
//! // ... or strictly, where it is an error naming the line.
//! let strict = ReadOptions { strictness: egregium_io::Strictness::Strict, ..ReadOptions::default() };
//! let err = read_bytes(obj, Format::Obj, &strict).unwrap_err();
//! assert!(err.to_string().contains("line 5"), "{err}");
//! # Ok::<(), egregium_io::Error>(())
//! ```

pub mod atomic;
mod dropped;
pub mod error;
mod finite;
pub mod npy;
pub mod obj;
pub mod off;
pub mod ply;
pub mod stl;
mod text;

use std::io::{Read, Write};
use std::path::Path;

pub use dropped::dropped_by;
pub use egregium_core::PolygonSoup;
pub use error::{Error, Location, ParseError, Warning, WarningKind};

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Wavefront OBJ.
    Obj,
    /// Stanford PLY.
    Ply,
    /// STL (stereolithography).
    Stl,
    /// Object File Format (OFF, COFF, NOFF).
    Off,
}

impl Format {
    /// All formats.
    pub const ALL: [Format; 4] = [Format::Obj, Format::Ply, Format::Stl, Format::Off];

    /// The format named by a file extension (case-insensitive), if known.
    pub fn from_extension(ext: &str) -> Option<Self> {
        match ext.to_ascii_lowercase().as_str() {
            "obj" => Some(Self::Obj),
            "ply" => Some(Self::Ply),
            "stl" => Some(Self::Stl),
            "off" | "coff" | "noff" => Some(Self::Off),
            _ => None,
        }
    }

    /// The format of a path, from its extension.
    ///
    /// # Errors
    /// [`Error::UnknownFormat`] when the extension is missing or unknown.
    pub fn from_path(path: &Path) -> Result<Self, Error> {
        path.extension()
            .and_then(|e| e.to_str())
            .and_then(Self::from_extension)
            .ok_or_else(|| Error::UnknownFormat {
                path: path.to_path_buf(),
            })
    }

    /// The usual lower-case extension.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Obj => "obj",
            Self::Ply => "ply",
            Self::Stl => "stl",
            Self::Off => "off",
        }
    }
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Obj => "OBJ",
            Self::Ply => "PLY",
            Self::Stl => "STL",
            Self::Off => "OFF",
        })
    }
}

/// How a file's data is encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Encoding {
    /// Text.
    Ascii,
    /// Binary, little-endian.
    BinaryLittleEndian,
    /// Binary, big-endian (PLY only).
    BinaryBigEndian,
}

/// What to do with NaN or infinite coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NonFinite {
    /// Fail with a parse error naming the line or byte offset (default): non-finite
    /// positions poison every measure computed from them.
    #[default]
    Reject,
    /// Keep them as read and report one [`WarningKind::NonFinite`] warning.
    Keep,
}

/// What to do with the departures from a format that real files have and other loaders
/// accept (tinyobjloader, MeshLab, Open3D): read them by a documented repair with one
/// warning, or refuse them.
///
/// The departures, each reported with the line of its first occurrence:
/// - OBJ corners whose `vt` or `vn` index points past the file's last `vt` / `vn` line
///   (OpenSubdiv's shapes as tinyobjloader ships them, files whose `vn` lines were
///   commented out): the geometry is read and those corners lose that attribute
///   ([`WarningKind::MissingReference`], one warning per attribute with the count).
/// - PLY header lines whose first word is no PLY keyword (Blender 2.47 wrote
///   `Created by Blender3D 247 …` without `comment`): skipped ([`WarningKind::Ignored`],
///   one warning per line).
///
/// Everything else that is malformed is an error whatever the setting.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Strictness {
    /// Repair them and warn (default): nothing the file holds is lost except what it
    /// refers to and does not hold, or text that is no statement of the format.
    #[default]
    Lenient,
    /// Fail with a parse error naming the line.
    Strict,
}

/// Options of the readers.
#[derive(Clone, Debug, Default)]
pub struct ReadOptions {
    /// Read as this format instead of the one the extension names.
    pub format: Option<Format>,
    /// Policy for NaN and infinite coordinates.
    pub non_finite: NonFinite,
    /// Policy for the departures from the format that other loaders accept.
    pub strictness: Strictness,
}

/// Options of the writers.
#[derive(Clone, Debug, Default)]
pub struct WriteOptions {
    /// Write as this format instead of the one the extension names.
    pub format: Option<Format>,
    /// Text or binary; `None` takes the format's default (OBJ and OFF: text; PLY and STL:
    /// binary little-endian). OBJ and OFF are text only.
    pub encoding: Option<Encoding>,
}

/// A soup as read from a file, with what the reader noticed.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The shape, as the file holds it.
    pub soup: PolygonSoup,
    /// The format it was read as.
    pub format: Format,
    /// How its data was encoded.
    pub encoding: Encoding,
    /// Repairs and notices, in file order.
    pub warnings: Vec<Warning>,
}

/// Reads a mesh file, choosing the format by extension.
///
/// # Errors
/// [`Error::Io`] when the file cannot be read, [`Error::UnknownFormat`] for an unknown
/// extension, [`Error::Parse`] naming the file and line or byte offset for bad contents.
pub fn read(path: impl AsRef<Path>) -> Result<Loaded, Error> {
    read_with(path, &ReadOptions::default())
}

/// Reads a mesh file with options.
///
/// # Errors
/// As [`read`].
pub fn read_with(path: impl AsRef<Path>, opts: &ReadOptions) -> Result<Loaded, Error> {
    let path = path.as_ref();
    let format = match opts.format {
        Some(f) => f,
        None => Format::from_path(path)?,
    };
    let bytes = read_file(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read_bytes(&bytes, format, opts).map_err(|e| e.with_path(path))
}

/// The bytes of the file at `path`, as `std::fs::read` gives them, in a buffer sized from
/// the file's length (`OutOfMemory` if that cannot be had) and advised for huge pages.
fn read_file(path: &Path) -> std::io::Result<Vec<u8>> {
    let mut file = std::fs::File::open(path)?;
    let len = file.metadata().map_or(0, |m| m.len());
    let mut bytes = Vec::new();
    usize::try_from(len)
        .ok()
        .and_then(|n| bytes.try_reserve_exact(n.saturating_add(1)).ok())
        .ok_or(std::io::ErrorKind::OutOfMemory)?;
    egregium_core::pages::advise_huge_pages(&mut bytes);
    file.read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// Reads a mesh from bytes in memory (`opts.format` is ignored: `format` says what it is).
///
/// # Errors
/// [`Error::Parse`] (without a path) for bad contents.
pub fn read_bytes(bytes: &[u8], format: Format, opts: &ReadOptions) -> Result<Loaded, Error> {
    if bytes.is_empty() {
        return Err(Error::parse(format, ParseError::file("empty file")));
    }
    let r = match format {
        Format::Obj => obj::read(bytes, opts),
        Format::Ply => ply::read(bytes, opts),
        Format::Stl => stl::read(bytes, opts),
        Format::Off => off::read(bytes, opts),
    };
    r.map_err(|e| Error::parse(format, e))
}

/// Writes a soup to a file, choosing the format by extension.
///
/// The file is written under a temporary name beside `path` and moved into place when
/// complete ([`atomic::write_atomically`]), so a failed write (a soup the format cannot
/// hold, a full disk) leaves any existing file untouched and no partial file behind.
///
/// # Errors
/// [`Error::Io`] when the file cannot be written, [`Error::UnknownFormat`] for an unknown
/// extension, [`Error::Unsupported`] when the soup is invalid or holds what the format
/// cannot store.
pub fn write(path: impl AsRef<Path>, soup: &PolygonSoup, opts: &WriteOptions) -> Result<(), Error> {
    let path = path.as_ref();
    let format = match opts.format {
        Some(f) => f,
        None => Format::from_path(path)?,
    };
    let io_err = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    atomic::write_atomically(path, io_err, |w| {
        write_to(w, soup, format, opts).map_err(|e| e.with_path(path))
    })
}

/// Writes a soup to a stream in the given format (`opts.format` is ignored).
///
/// # Errors
/// [`Error::Stream`] when writing fails, [`Error::Unsupported`] when the soup is invalid,
/// empty (no vertex and no face), or holds what the format cannot store.
pub fn write_to(
    w: &mut dyn Write,
    soup: &PolygonSoup,
    format: Format,
    opts: &WriteOptions,
) -> Result<(), Error> {
    soup.validate().map_err(|e| Error::Unsupported {
        path: None,
        format,
        reason: e.to_string(),
    })?;
    // An empty file is not a mesh to any reader, so an empty soup is not written.
    if soup.n_vertices() == 0 && soup.n_faces() == 0 {
        return Err(Error::Unsupported {
            path: None,
            format,
            reason: "the soup is empty: no vertex and no face to write".into(),
        });
    }
    match format {
        Format::Obj => obj::write(w, soup, opts),
        Format::Ply => ply::write(w, soup, opts),
        Format::Stl => stl::write(w, soup, opts),
        Format::Off => off::write(w, soup, opts),
    }
}
