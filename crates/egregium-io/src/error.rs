//! Errors and warnings of the readers and writers.

use std::fmt;
use std::path::PathBuf;

use crate::Format;

/// Appended to the readers' errors about NaN or infinite coordinates.
pub(crate) const KEEP_HINT: &str =
    " (rejected by default; NonFinite::Keep, or --keep-non-finite, keeps it)";

/// Appended to the readers' warnings about what [`Strictness::Lenient`](crate::Strictness)
/// repaired.
pub(crate) const STRICT_HINT: &str = " (Strictness::Strict, or --strict, refuses the file)";

/// Where in a file something was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// A 1-based line of a text file (or text header).
    Line(u64),
    /// A byte offset from the start of the file.
    Byte(u64),
    /// The file as a whole.
    File,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Line(n) => write!(f, "line {n}"),
            Self::Byte(n) => write!(f, "byte {n}"),
            Self::File => f.write_str("whole file"),
        }
    }
}

/// A parse failure inside one format's reader, before the file name is attached.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    /// Where the problem is.
    pub location: Location,
    /// What is wrong, in words.
    pub reason: String,
}

impl ParseError {
    /// A parse error at a 1-based line.
    pub fn line(line: u64, reason: impl Into<String>) -> Self {
        Self {
            location: Location::Line(line),
            reason: reason.into(),
        }
    }

    /// A parse error at a byte offset.
    pub fn byte(offset: u64, reason: impl Into<String>) -> Self {
        Self {
            location: Location::Byte(offset),
            reason: reason.into(),
        }
    }

    /// A parse error about the file as a whole.
    pub fn file(reason: impl Into<String>) -> Self {
        Self {
            location: Location::File,
            reason: reason.into(),
        }
    }
}

/// Why reading or writing failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The file could not be opened, read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// Writing to a caller-supplied stream failed.
    #[error("write failed: {0}")]
    Stream(#[from] std::io::Error),
    /// The file's contents are not valid for its format.
    #[error("{}{reason} ({location})", path_prefix(path))]
    Parse {
        /// The file, when reading from a path.
        path: Option<PathBuf>,
        /// The format it was read as.
        format: Format,
        /// Where the problem is.
        location: Location,
        /// What is wrong.
        reason: String,
    },
    /// The format could not be told from the file name.
    #[error("{}: cannot tell the format from the extension (use one of obj, ply, stl, off, or name the format)", path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The soup holds something the target format cannot store, or is itself invalid.
    #[error("{}cannot write {format}: {reason}", path_prefix(path))]
    Unsupported {
        /// The file, when writing to a path.
        path: Option<PathBuf>,
        /// The target format.
        format: Format,
        /// What cannot be written.
        reason: String,
    },
}

fn path_prefix(path: &Option<PathBuf>) -> String {
    path.as_ref()
        .map(|p| format!("{}: ", p.display()))
        .unwrap_or_default()
}

impl Error {
    /// Attaches a file name to an error that lacks one.
    pub fn with_path(self, p: impl Into<PathBuf>) -> Self {
        match self {
            Self::Parse {
                path: None,
                format,
                location,
                reason,
            } => Self::Parse {
                path: Some(p.into()),
                format,
                location,
                reason,
            },
            Self::Unsupported {
                path: None,
                format,
                reason,
            } => Self::Unsupported {
                path: Some(p.into()),
                format,
                reason,
            },
            Self::Stream(source) => Self::Io {
                path: p.into(),
                source,
            },
            e => e,
        }
    }

    pub(crate) fn parse(format: Format, e: ParseError) -> Self {
        Self::Parse {
            path: None,
            format,
            location: e.location,
            reason: e.reason,
        }
    }
}

/// Something a reader repaired or noticed, by a documented policy, without failing.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// Where it was found.
    pub location: Location,
    /// What it is.
    pub kind: WarningKind,
    /// Details in words.
    pub message: String,
}

/// The kinds of [`Warning`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum WarningKind {
    /// A UTF-8 byte-order mark at the start of a text file was skipped.
    ByteOrderMark,
    /// A face with fewer than three corners was kept as given.
    DegenerateFace,
    /// A statement or property the reader does not interpret was skipped.
    Ignored,
    /// Non-finite coordinates were kept because the options allow them.
    NonFinite,
    /// STL facets were welded into shared vertices.
    Welded,
    /// The data and the declared header disagree in a harmless way (e.g. trailing bytes).
    Inconsistent,
    /// Elements refer to data the file does not hold (OBJ corners whose `vt` / `vn` index
    /// points past the last `vt` / `vn`); the reference was dropped.
    MissingReference,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.message, self.location)
    }
}
