//! `egregium analyze`: the main job. Without `-o` it prints the analysis (text, or JSON with
//! `--json`); with `-o DIR` it writes the report folder:
//!
//! - `report.json`: the members of `analyze --json` (`input`, `diagnosis`, `curvature`,
//!   `normalization`, `symmetry`, `failures`), then `pictures` and `viewer`;
//! - `report.html`: one self-contained page (no network: pictures as `data:` URIs, script
//!   and styles inline, the mesh inlined as base64) with the tables, the pictures and an
//!   interactive WebGL viewer;
//! - the PNG pictures (see [`pictures`]).
//!
//! A step that fails (e.g. curvature undefined on a soup that cannot be built) is listed in
//! `failures` and shown in the page; only reading the input and writing the folder are fatal.

mod encode;
mod html;
mod json;
mod pictures;
mod viewer;

use std::io::{self, Write};
use std::path::Path;

use anyhow::{Context, Result};
use egregium::core::diagnosis::{Diagnosis, diagnose};
use egregium_geom::SoupCurvatures;
use egregium_shape::{
    Normalization, NormalizeOptions, Symmetry, SymmetryOptions, normalize, symmetry,
};
use serde::Serialize;

use crate::args::AnalyzeArgs;
use crate::curvature_summary::CurvatureSummary;
use crate::input::{Input, InputSummary, ReadArgs, non_finite};
use crate::progress::Progress;
use crate::report::{Section, diagnosis_report, format_value, write_sections};

pub use viewer::MAX_VIEWER_TRIANGLES;

/// What `analyze` found, as `analyze --json` prints it: `input`, then one member per
/// capability; a capability that failed is `null` and named in `failures`.
#[derive(Debug, Serialize)]
pub struct Analysis {
    /// What was analysed.
    pub input: InputSummary,
    /// The topology and defect diagnosis (the keys of `info --json`).
    pub diagnosis: Diagnosis,
    /// The curvature summary and Gauss–Bonnet check (the keys of `curvature --json`);
    /// `null` when the curvatures cannot be computed (the reason is in `failures`).
    pub curvature: Option<CurvatureSummary>,
    /// egregium-shape's `normalize` with its default options (the members of
    /// `normalize --json`'s normalization: `transform`, `eigenvalues`, `ambiguities`, …);
    /// `null` when the shape cannot be normalized (the reason is in `failures`).
    pub normalization: Option<Normalization>,
    /// egregium-shape's `symmetry` with its default options (the members of
    /// `symmetry --json`: `planes` by decreasing score, `center`, `sigma`); `null` when it
    /// cannot be computed (the reason is in `failures`).
    pub symmetry: Option<Symmetry>,
    /// The steps that failed, in order: `{ "step": …, "message": … }`.
    pub failures: Vec<Failure>,
}

/// A step of the analysis that could not be done.
#[derive(Clone, Debug, Serialize)]
pub struct Failure {
    /// Which step: `curvature`, `normalization`, `symmetry`, `picture`.
    pub step: &'static str,
    /// Why, one line.
    pub message: String,
}

impl Analysis {
    /// Analyses a loaded mesh; returns the per-vertex curvatures too (for the pictures and
    /// the viewer) when they could be computed.
    fn run(input: &Input, progress: &mut Progress) -> (Self, Option<SoupCurvatures>) {
        let soup = &input.loaded.soup;
        let mut failures = Vec::new();
        progress.step("diagnosis");
        let diagnosis = diagnose(soup);
        progress.step("curvature");
        let curvatures = egregium_geom::soup_curvatures(soup)
            .map_err(|e| failures.push(Failure::new("curvature", &e)))
            .ok();
        progress.step("normalization");
        let normalization = normalize(soup, &NormalizeOptions::default())
            .map_err(|e| failures.push(Failure::new("normalization", &e)))
            .ok();
        progress.step("symmetry");
        let symmetry = symmetry(soup, &SymmetryOptions::default())
            .map_err(|e| failures.push(Failure::new("symmetry", &e)))
            .ok();
        for f in &failures {
            progress.note(&format!(
                "egregium: note: {}: no {}: {}",
                input.name, f.step, f.message
            ));
        }
        let analysis = Self {
            input: input.summary(),
            diagnosis,
            curvature: curvatures
                .as_ref()
                .map(|sc| CurvatureSummary::new(input.name.clone(), sc)),
            normalization,
            symmetry,
            failures,
        };
        (analysis, curvatures)
    }
}

impl Failure {
    fn new(step: &'static str, e: &dyn std::fmt::Display) -> Self {
        Self {
            step,
            message: e.to_string(),
        }
    }
}

/// `egregium analyze`.
pub fn analyze(args: &AnalyzeArgs, out: &mut dyn Write) -> Result<()> {
    let input = match &args.file {
        Some(path) => {
            let read = ReadArgs {
                format: args.format,
                strict: args.strict,
            };
            Input::read(path, &read, non_finite(args.keep_non_finite))?
        }
        None => {
            let _ = writeln!(
                io::stderr(),
                "egregium: no FILE given: analysing the embedded default mesh spot.obj"
            );
            Input::default_mesh()?
        }
    };
    let mut progress = Progress::new("analyze");
    let (analysis, curvatures) = Analysis::run(&input, &mut progress);
    match &args.output {
        Some(dir) => write_report(
            dir,
            args,
            &input,
            analysis,
            curvatures.as_ref(),
            &mut progress,
            out,
        ),
        None if args.json => {
            progress.done();
            writeln!(out, "{}", serde_json::to_string_pretty(&analysis)?)?;
            Ok(())
        }
        None => {
            progress.done();
            let mut sections = vec![input.section()];
            sections.extend(diagnosis_report(&analysis.diagnosis)?);
            sections.extend(analysis.curvature.as_ref().map(CurvatureSummary::section));
            if let Some(n) = &analysis.normalization {
                sections.push(normalization_section(n)?);
            }
            sections.extend(analysis.symmetry.as_ref().map(symmetry_section));
            if !analysis.failures.is_empty() {
                let failed = Section::new("Failed steps");
                sections.push(
                    analysis
                        .failures
                        .iter()
                        .fold(failed, |s, f| s.line(f.step, &f.message)),
                );
            }
            write_sections(out, &sections)?;
            Ok(())
        }
    }
}

/// The normalization as report lines: every member of its JSON form (key, value), in key
/// order; the page draws `transform` as a matrix instead.
fn normalization_section(n: &Normalization) -> Result<Section> {
    let mut s = Section::new("Normalization");
    if let serde_json::Value::Object(map) = serde_json::to_value(n)? {
        for (key, v) in &map {
            s = s.line(key.replace('_', " "), format_value(v));
        }
    }
    Ok(s)
}

/// The symmetry planes as report lines: one per plane (normal, offset, score), the centre
/// and the score's distance scale.
fn symmetry_section(s: &Symmetry) -> Section {
    let v3 = |v: [f64; 3]| format!("{:.6} {:.6} {:.6}", v[0], v[1], v[2]);
    let planes = s
        .planes
        .iter()
        .enumerate()
        .fold(Section::new("Symmetry"), |sec, (i, p)| {
            sec.line(
                format!("plane {i}"),
                format!(
                    "normal {}, offset {:.6e}, score {:.4}",
                    v3(p.plane.normal),
                    p.plane.offset,
                    p.score
                ),
            )
        });
    planes
        .line("centre of symmetry", v3(s.center))
        .line("sigma (score distance scale)", format!("{:.3e}", s.sigma))
}

/// Writes the report folder and says on stdout what was written.
fn write_report(
    dir: &Path,
    args: &AnalyzeArgs,
    input: &Input,
    mut analysis: Analysis,
    curvatures: Option<&SoupCurvatures>,
    progress: &mut Progress,
    out: &mut dyn Write,
) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let soup = &input.loaded.soup;
    let fields = viewer::fields(soup, curvatures);
    let pictures = pictures::render_all(soup, &analysis.diagnosis, &fields, progress);
    for p in &pictures {
        match &p.png {
            Ok(bytes) => {
                let path = dir.join(&p.file);
                std::fs::write(&path, bytes)
                    .with_context(|| format!("{}: cannot write", path.display()))?;
            }
            Err(e) => analysis.failures.push(Failure::new("picture", e)),
        }
    }
    progress.step("viewer data");
    let mesh = viewer::ViewerMesh::new(soup, &fields, args.viewer_max_triangles);
    let report = json::Report::new(&analysis, &pictures, &mesh.info);
    let report_json = serde_json::to_string_pretty(&report)?;
    let json_path = dir.join("report.json");
    std::fs::write(&json_path, format!("{report_json}\n"))
        .with_context(|| format!("{}: cannot write", json_path.display()))?;
    progress.step("page");
    let page = html::page(input, &analysis, &pictures, &mesh)?;
    let html_path = dir.join("report.html");
    std::fs::write(&html_path, page)
        .with_context(|| format!("{}: cannot write", html_path.display()))?;
    progress.done();
    if args.json {
        writeln!(out, "{report_json}")?;
    } else {
        let written = pictures.iter().filter(|p| p.png.is_ok()).count();
        writeln!(
            out,
            "{} -> {}: report.html, report.json and {written} pictures",
            input.name,
            dir.display()
        )?;
    }
    Ok(())
}
