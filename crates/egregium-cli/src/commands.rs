//! `egregium info` and `egregium convert`: the diagnosis of a file, and a conversion.

use std::io::{self, Write};

use anyhow::Result;
use egregium::core::diagnosis::diagnose;
use egregium::io::{Encoding, Format, WriteOptions};

use crate::args::{ConvertArgs, InfoArgs};
use crate::input::{Input, ReadArgs, non_finite};
use crate::report::{diagnosis_report, write_sections};

/// `egregium info`.
pub fn info(args: &InfoArgs, out: &mut dyn Write) -> Result<()> {
    let input = Input::read(&args.file, &args.read, non_finite(args.keep_non_finite))?;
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
    let read = ReadArgs {
        format: args.from,
        strict: args.strict,
    };
    let input = Input::read(&args.input, &read, non_finite(args.keep_non_finite))?;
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
