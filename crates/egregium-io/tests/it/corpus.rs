//! Helpers shared by the per-format modules: the bad-input corpus under
//! `tests/data/bad/FMT/`, reading it with the error checked, and encoding soups.

use egregium_io::{
    Encoding, Error, Format, Location, NonFinite, PolygonSoup, ReadOptions, Strictness,
    WriteOptions, read_with, write_to,
};

/// A corpus file of `format`.
pub fn bad(format: Format, name: &str) -> std::path::PathBuf {
    egregium_testkit::data(&format!("bad/{}/{name}", format.extension()))
}

/// Read options that keep non-finite coordinates.
pub fn keep() -> ReadOptions {
    ReadOptions {
        non_finite: NonFinite::Keep,
        ..ReadOptions::default()
    }
}

/// Read options that refuse what the lenient readers repair.
pub fn strict() -> ReadOptions {
    ReadOptions {
        strictness: Strictness::Strict,
        ..ReadOptions::default()
    }
}

/// Reads a corpus file that must fail; checks that the error is a parse error of `format`
/// naming the file, and that its message shows the file and the location. Returns the
/// location and reason.
pub fn fails_with(format: Format, name: &str, opts: &ReadOptions) -> (Location, String) {
    let path = bad(format, name);
    match read_with(&path, opts) {
        Err(e @ Error::Parse { .. }) => {
            let shown = e.to_string();
            let Error::Parse {
                path: Some(p),
                format: f,
                location,
                reason,
            } = e
            else {
                panic!("{name}: error without a path: {shown}");
            };
            assert_eq!(f, format, "{name}: read as the wrong format");
            assert_eq!(p, path);
            assert!(
                shown.contains(name) && shown.contains(&location.to_string()),
                "{name}: message lacks the file or location: {shown}"
            );
            (location, reason)
        }
        Err(e) => panic!("{name}: unexpected error {e}"),
        Ok(l) => panic!("{name}: read {} faces, expected an error", l.soup.n_faces()),
    }
}

/// The soup written as `format` with `encoding` (`None`: the format's default).
pub fn encode(soup: &PolygonSoup, format: Format, encoding: Option<Encoding>) -> Vec<u8> {
    let mut out = Vec::new();
    let opts = WriteOptions {
        encoding,
        ..WriteOptions::default()
    };
    write_to(&mut out, soup, format, &opts).unwrap();
    out
}
