//! Reading the commands' mesh files: the one loader every command uses, with `--format`,
//! `--strict` and (where a command offers it) `--keep-non-finite`, and the one way the
//! reader's warnings are printed.

use std::io::{self, Write};
use std::path::Path;

use anyhow::Result;
use clap::Args;
use egregium::io::{
    Encoding, Format, Loaded, NonFinite, ReadOptions, Strictness, Warning, WarningKind,
};
use serde::Serialize;

use crate::args::FormatArg;
use crate::report::Section;

/// The default mesh of `analyze`: Keenan Crane's "spot" (public domain).
const DEFAULT_MESH: &[u8] = include_bytes!("spot.obj");
/// The name the default mesh goes by in messages and reports.
pub(crate) const DEFAULT_MESH_NAME: &str = "spot.obj (embedded)";

/// Most reader warnings printed one by one; the rest are counted on one line.
const MAX_WARNINGS: usize = 20;

/// `--format FMT` and `--strict`: how every command that reads mesh files reads them.
#[derive(Debug, Default, Args)]
pub struct ReadArgs {
    /// Read the mesh file(s) as this format instead of the one the extension names.
    #[arg(long, value_name = "FMT")]
    pub format: Option<FormatArg>,
    /// Refuse, with an error naming the line, what other loaders accept and egregium
    /// otherwise reads with a warning: OBJ `vt`/`vn` indices past the last `vt`/`vn`, PLY
    /// header lines that are no PLY keyword.
    #[arg(long)]
    pub strict: bool,
}

impl ReadArgs {
    /// The reader options these arguments ask for, with the command's non-finite policy.
    pub(crate) fn options(&self, non_finite: NonFinite) -> ReadOptions {
        ReadOptions {
            format: self.format.map(Format::from),
            non_finite,
            strictness: if self.strict {
                Strictness::Strict
            } else {
                Strictness::Lenient
            },
        }
    }
}

/// Reads a mesh file as `args` say, rejecting non-finite coordinates (the commands without
/// `--keep-non-finite`), and prints the reader's warnings.
pub(crate) fn load(path: &Path, args: &ReadArgs) -> Result<Loaded> {
    Ok(Input::read(path, args, NonFinite::Reject)?.loaded)
}

/// The non-finite policy of `--keep-non-finite` (commands without the flag reject).
pub(crate) fn non_finite(keep: bool) -> NonFinite {
    if keep {
        NonFinite::Keep
    } else {
        NonFinite::Reject
    }
}

/// A mesh as loaded, with the name it goes by in messages.
pub struct Input {
    /// The file name as given, or the default mesh's name.
    pub name: String,
    /// Whether this is the embedded default mesh.
    pub embedded: bool,
    /// What the reader produced.
    pub loaded: Loaded,
}

impl Input {
    /// Reads a mesh file as `args` say, with the given non-finite policy, and prints the
    /// reader's warnings on stderr.
    pub(crate) fn read(path: &Path, args: &ReadArgs, non_finite: NonFinite) -> Result<Self> {
        let loaded = egregium::io::read_with(path, &args.options(non_finite))?;
        let input = Self {
            name: path.display().to_string(),
            embedded: false,
            loaded,
        };
        input.warn();
        Ok(input)
    }

    /// The embedded default mesh.
    pub(crate) fn default_mesh() -> Result<Self> {
        let loaded = egregium::io::read_bytes(DEFAULT_MESH, Format::Obj, &ReadOptions::default())
            .map_err(|e| e.with_path(DEFAULT_MESH_NAME))?;
        let input = Self {
            name: DEFAULT_MESH_NAME.to_owned(),
            embedded: true,
            loaded,
        };
        input.warn();
        Ok(input)
    }

    /// Prints the reader's warnings on stderr, one line each, at most [`MAX_WARNINGS`].
    fn warn(&self) {
        print_warnings(&self.name, self.warnings());
    }

    /// The reader's warnings, less its notes on what the loading convention did (the STL
    /// weld), which the report shows instead: they are no defect of the file.
    fn warnings(&self) -> impl Iterator<Item = &Warning> {
        self.loaded.warnings.iter().filter(|w| !is_note(w))
    }

    /// What the analysis reports about its input.
    pub(crate) fn summary(&self) -> InputSummary {
        InputSummary {
            file: self.name.clone(),
            embedded: self.embedded,
            format: self.loaded.format.extension(),
            encoding: encoding_key(self.loaded.encoding),
            n_warnings: self.warnings().count(),
        }
    }

    /// The "Input" section of a human report.
    pub(crate) fn section(&self) -> Section {
        let section = Section::new("Input")
            .line("file", &self.name)
            .line(
                "format",
                format!(
                    "{} ({})",
                    self.loaded.format,
                    encoding_name(self.loaded.encoding)
                ),
            )
            .line("reader warnings", self.warnings().count().to_string());
        self.loaded
            .warnings
            .iter()
            .filter(|w| is_note(w))
            .fold(section, |s, w| s.line("note", &w.message))
    }
}

/// Whether a reader warning only notes what the loading convention did.
fn is_note(w: &Warning) -> bool {
    w.kind == WarningKind::Welded
}

/// The input of an analysis, as `analyze --json` prints it.
#[derive(Debug, Serialize)]
pub struct InputSummary {
    /// The file name as given, or the default mesh's name.
    pub file: String,
    /// Whether this is the embedded default mesh.
    pub embedded: bool,
    /// The format read, as its extension (`obj`, `ply`, `stl`, `off`).
    pub format: &'static str,
    /// `ascii`, `binary_little_endian` or `binary_big_endian`.
    pub encoding: &'static str,
    /// How many warnings the reader reported.
    pub n_warnings: usize,
}

/// Prints reader warnings on stderr: `egregium: warning: FILE: message (line N)`, the first
/// [`MAX_WARNINGS`] one by one, then how many more there were.
pub(crate) fn print_warnings<'a>(name: &str, warnings: impl IntoIterator<Item = &'a Warning>) {
    let mut err = io::stderr().lock();
    let mut n = 0;
    for w in warnings {
        if n < MAX_WARNINGS {
            let _ = writeln!(err, "egregium: warning: {name}: {w}");
        }
        n += 1;
    }
    if n > MAX_WARNINGS {
        let _ = writeln!(
            err,
            "egregium: warning: {name}: {} more warnings not shown ({n} in all)",
            n - MAX_WARNINGS
        );
    }
}

fn encoding_name(e: Encoding) -> &'static str {
    match e {
        Encoding::Ascii => "ASCII",
        Encoding::BinaryLittleEndian => "binary little-endian",
        Encoding::BinaryBigEndian => "binary big-endian",
    }
}

fn encoding_key(e: Encoding) -> &'static str {
    match e {
        Encoding::Ascii => "ascii",
        Encoding::BinaryLittleEndian => "binary_little_endian",
        Encoding::BinaryBigEndian => "binary_big_endian",
    }
}
