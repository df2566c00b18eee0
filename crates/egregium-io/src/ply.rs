//! PLACEHOLDER: being written (see issue 2). Replace this whole file.

use std::io::Write;

use crate::{Error, Loaded, ParseError, PolygonSoup, ReadOptions, WriteOptions};

/// Reads the format from bytes.
///
/// # Errors
/// A [`ParseError`] naming the line or byte offset.
pub fn read(_bytes: &[u8], _opts: &ReadOptions) -> Result<Loaded, ParseError> {
    Err(ParseError::file("reader not implemented yet"))
}

/// Writes the soup.
///
/// # Errors
/// [`Error::Stream`] when writing fails.
pub fn write(_w: &mut dyn Write, _soup: &PolygonSoup, _opts: &WriteOptions) -> Result<(), Error> {
    Ok(())
}
