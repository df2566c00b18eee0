//! The commands: each reads its input, makes one library call per capability, and prints.

use std::io::{self, Write};
use std::path::Path;

use anyhow::Result;
use egregium::core::diagnosis::{Diagnosis, diagnose};
use egregium::io::{
    Encoding, Format, Loaded, NonFinite, ReadOptions, Warning, WarningKind, WriteOptions,
};
use serde::Serialize;

pub use crate::analyze::analyze;
use crate::args::{ConvertArgs, FormatArg, InfoArgs};
use crate::report::{Section, diagnosis_sections, write_sections};

/// The default mesh of `analyze`: Keenan Crane's "spot" (public domain).
const DEFAULT_MESH: &[u8] = include_bytes!("spot.obj");
/// The name the default mesh goes by in messages and reports.
pub(crate) const DEFAULT_MESH_NAME: &str = "spot.obj (embedded)";

/// Most reader warnings printed one by one; the rest are counted on one line.
const MAX_WARNINGS: usize = 20;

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
    /// Reads a mesh file, by extension unless `format` names one, keeping or rejecting
    /// non-finite coordinates, and reports the reader's warnings on stderr.
    pub(crate) fn read(
        path: &Path,
        format: Option<FormatArg>,
        keep_non_finite: bool,
    ) -> Result<Self> {
        let opts = ReadOptions {
            format: format.map(Format::from),
            non_finite: if keep_non_finite {
                NonFinite::Keep
            } else {
                NonFinite::Reject
            },
        };
        let loaded = egregium::io::read_with(path, &opts)?;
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
/// [`MAX_WARNINGS`] one by one, then how many more there were. Notes on what the loading
/// convention did (the STL weld) are not warnings and are left out.
pub(crate) fn print_warnings<'a>(
    name: &dyn std::fmt::Display,
    warnings: impl IntoIterator<Item = &'a Warning>,
) {
    let mut err = io::stderr().lock();
    let mut n = 0;
    for w in warnings.into_iter().filter(|w| !is_note(w)) {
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

/// Sections of the human report for a diagnosis, from its serialized form.
pub(crate) fn diagnosis_report(d: &Diagnosis) -> Result<Vec<Section>> {
    Ok(diagnosis_sections(&serde_json::to_value(d)?))
}

/// `egregium info`.
pub fn info(args: &InfoArgs, out: &mut dyn Write) -> Result<()> {
    let input = Input::read(&args.file, args.format, args.keep_non_finite)?;
    let diagnosis = diagnose(&input.loaded.soup);
    if args.json {
        // Serialized from the struct itself, so the keys keep their declaration order.
        writeln!(out, "{}", serde_json::to_string_pretty(&diagnosis)?)?;
    } else {
        let mut sections = vec![input.section()];
        sections.extend(diagnosis_report(&diagnosis)?);
        write_sections(out, &sections)?;
    }
    Ok(())
}

/// `egregium convert`.
pub fn convert(args: &ConvertArgs, out: &mut dyn Write) -> Result<()> {
    let input = Input::read(&args.input, args.from, args.keep_non_finite)?;
    let encoding = if args.ascii {
        Some(Encoding::Ascii)
    } else if args.binary {
        Some(Encoding::BinaryLittleEndian)
    } else {
        None
    };
    let opts = WriteOptions {
        format: args.to.map(Format::from),
        encoding,
    };
    // Say what the target format cannot hold before writing it (the writer leaves it out).
    let target = opts.format.or_else(|| Format::from_path(&args.output).ok());
    if let Some(format) = target {
        let mut err = io::stderr().lock();
        for what in egregium::io::dropped_by(format, &input.loaded.soup) {
            // Each entry reads "FORMAT cannot hold …; not written".
            let _ = writeln!(err, "egregium: warning: {}: {what}", args.output.display());
        }
    }
    egregium::io::write(&args.output, &input.loaded.soup, &opts)?;
    let soup = &input.loaded.soup;
    writeln!(
        out,
        "{} -> {}: {}, {}",
        input.name,
        args.output.display(),
        count(soup.n_vertices(), "vertex", "vertices"),
        count(soup.n_faces(), "face", "faces")
    )?;
    Ok(())
}

/// `n thing` or `n things`.
fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}
